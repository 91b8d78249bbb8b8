//! Snapshot tests of the rendered diagnostics: one small case file per error under
//! `tests/errors/`, each a minimal valid case with one thing changed, and its rendered message
//! (plain theme, width 100) in `tests/snapshots/`.
//!
//! Each test checks that the file fails to load, that exactly the listed kinds are reported (in
//! source order), and that the rendered text matches its snapshot. `every_kind_is_shown` fails
//! when a `Kind` has no file showing it; `every_error_file_is_tested` fails on a file in
//! `tests/errors/` that has no test.
//!
//! Accept changed or new snapshots with `INSTA_UPDATE=always cargo test --test diagnostics` and
//! read the `.snap` diff before committing it.

use std::collections::BTreeSet;
use std::path::PathBuf;

use hst::dsl::diagnostic::{Diagnostic, Kind, Style, render_all};

const WIDTH: usize = 100;

fn errors_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests").join("errors")
}

/// The file's text, its name as shown in messages, and the diagnostics in source order.
fn load_errors(name: &str) -> (String, String, Vec<Diagnostic>) {
    let path = errors_dir().join(format!("{name}.hst"));
    let source = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let shown = format!("tests/errors/{name}.hst");
    let limits = hst::analysis::plan::Limits { max_memory: 16e9 };
    let mut diags = match hst::analysis::plan::load_planned(&source, &limits) {
        Ok(_) => panic!("{shown} loaded without error, but it should fail"),
        Err(d) => d,
    };
    diags.sort_by_key(Diagnostic::offset);
    (source, shown, diags)
}

/// Loads `tests/errors/NAME.hst`, checks the kinds reported, and snapshots the rendered text.
fn check(name: &str, expected: &[Kind]) {
    let (source, shown, diags) = load_errors(name);
    let kinds: Vec<Kind> = diags.iter().map(|d| d.kind).collect();
    assert!(
        kinds.contains(&expected[0]),
        "{shown}: expected a {:?} diagnostic, got {kinds:?}",
        expected[0]
    );
    assert_eq!(kinds, expected, "{shown}: the kinds reported (in source order)");
    let rendered = render_all(&diags, &shown, &source, Style::Plain, WIDTH);
    // Every located diagnostic names the file with line and column.
    for d in diags.iter().filter(|d| !d.labels.is_empty()) {
        let (line, col) = hst::dsl::diagnostic::line_col(&source, d.offset());
        let location = format!("{shown}:{line}:{col}:");
        assert!(rendered.contains(&location), "{shown}: `{location}` not in\n{rendered}");
    }
    insta::assert_snapshot!(name, rendered);
}

/// `name => [kinds…];` makes one test per file and the list [`CASES`]. The kinds are exactly
/// those reported, in source order; the first is the one the file is meant to show.
macro_rules! cases {
    ($($(#[$meta:meta])* $name:ident => [$($kind:ident),+ $(,)?];)+) => {
        /// Every error file and the kinds it reports.
        const CASES: &[(&str, &[Kind])] = &[$((stringify!($name), &[$(Kind::$kind),+])),+];
        $(
            $(#[$meta])*
            #[test]
            fn $name() {
                check(stringify!($name), &[$(Kind::$kind),+]);
            }
        )+
    };
}

cases! {
    // Syntax errors (the parser stops at the first one).
    syntax_colon_instead_of_equals => [Syntax];
    syntax_unclosed_brace => [Syntax];
    syntax_stray_comma => [Syntax];
    syntax_missing_value => [Syntax];
    syntax_missing_value_before_next_key => [Syntax];
    syntax_list_without_comma => [Syntax];
    syntax_unit_with_spaces => [Syntax];

    // Unknown blocks and keys.
    /// A misspelt required block is not reported missing too: the did-you-mean says it all.
    unknown_block_typo => [UnknownBlock];
    unknown_block_optional_typo => [UnknownBlock];
    unknown_analysis_kind => [UnknownBlock];
    /// A misspelt required key is not reported missing too.
    unknown_key_typo => [UnknownKey];
    key_written_as_block => [UnknownBlock];
    block_written_as_key => [UnknownKey];

    // Missing keys and blocks.
    missing_key => [MissingKey];
    missing_block => [MissingBlock];

    // Duplicates.
    duplicate_key => [DuplicateKey];
    duplicate_block => [DuplicateBlock];
    duplicate_name => [DuplicateName];
    duplicate_analysis_label => [DuplicateName];

    // Block names.
    block_name_missing => [BlockName];
    /// The wrongly named block is still read: nothing else is reported.
    block_name_unexpected => [BlockName];
    block_name_analysis_without_kind => [BlockName];

    // Units and dimensions.
    unknown_unit_case => [UnknownUnit];
    unknown_unit_garbage => [UnknownUnit];
    unknown_unit_ns_for_damping => [UnknownUnit];
    wrong_dimension_stiffness => [WrongDimension];
    wrong_dimension_time_for_length => [WrongDimension];
    wrong_dimension_missing_unit => [WrongDimension];

    // Wrong types.
    wrong_type_list_for_number => [WrongType];
    wrong_type_number_for_name => [WrongType];
    wrong_type_sweep_without_step => [WrongType];

    // Out of range.
    out_of_range_negative_length => [OutOfRange];
    out_of_range_zero_modulus => [OutOfRange];
    out_of_range_zero_mass => [OutOfRange];
    out_of_range_zero_count => [OutOfRange];
    out_of_range_poisson => [OutOfRange];
    out_of_range_soil_poisson => [OutOfRange];
    out_of_range_soil_cp => [OutOfRange];
    out_of_range_damping_ratio => [OutOfRange];
    out_of_range_empty_range => [OutOfRange];
    out_of_range_reversed_range => [OutOfRange];
    out_of_range_zero_step => [OutOfRange];
    out_of_range_zero_time_step => [OutOfRange];
    out_of_range_negative_time_step => [OutOfRange];
    out_of_range_damping_modes => [OutOfRange];
    out_of_range_division_by_zero => [OutOfRange];

    // Conflicts.
    conflict_soil_cp_and_nu => [Conflict];
    conflict_ballast_wider_than_slab => [Conflict];
    conflict_sleeper_longer_than_ballast => [Conflict];
    conflict_sleeper_shorter_than_rail_spacing => [Conflict];
    conflict_footing_shorter_than_wall => [Conflict];
    conflict_abutment_narrower_than_deck => [Conflict];
    conflict_train_library_and_block => [Conflict];
    conflict_band_and_wavelengths => [Conflict];
    conflict_class_with_power_law => [Conflict];
    conflict_power_law_key_with_iso => [Conflict];

    // References and what an analysis needs.
    unresolved_material => [UnresolvedReference];
    unresolved_point => [UnresolvedReference];
    unknown_output_point => [UnknownLibraryItem];
    analysis_soil_without_soil_block => [MissingBlock];
    // A bridge described as a beam.
    beam_beside_bridge => [Conflict];
    beam_span_and_spans => [Conflict];
    beam_without_stiffness => [MissingKey];
    beam_ei_and_f1 => [Conflict];
    beam_point_off_the_beam => [OutOfRange];
    beam_point_on_a_rail => [Conflict, Conflict];
    beam_with_vehicles => [Conflict, Conflict, Conflict];
    beam_too_many_elements => [OutOfRange];
    eurocode_trains_listed_wrongly => [UnknownLibraryItem, UnknownLibraryItem];
    analysis_unevenness_without_block => [MissingBlock];
    passage_without_train => [MissingBlock];

    // Library items and choice words.
    unknown_library_train => [UnknownLibraryItem];
    library_prefix_missing => [UnknownLibraryItem];
    unknown_rail_profile => [UnknownLibraryItem];
    unknown_choice_word => [UnknownWord];

    // Trains: layout and vehicle level.
    train_shared_without_neighbour => [Conflict];
    train_no_bogie_at_junction => [Conflict];
    train_articulated_overhang => [Conflict];
    train_axles_overlap => [OutOfRange];
    train_axle_count_mismatch => [Conflict];
    train_point_forces_not_increasing => [OutOfRange];
    train_model_needs_vehicles => [Conflict];
    train_unknown_library_typo => [UnknownLibraryItem];

    // What the plan refuses after resolution (`analysis::plan`): too coarse, or too costly.
    under_resolved_beam_time_step => [UnderResolved];
    under_resolved_check_speeds => [UnderResolved];
    over_budget_free_vibration => [OverBudget];
    over_budget_slow_speed => [OverBudget];

    // All errors of a file in one pass, in source order.
    several_errors => [UnknownUnit, OutOfRange, UnresolvedReference, OutOfRange, UnknownKey, MissingBlock];
}

/// Every kind of error. The `match` in `_exhaustive` stops compiling when a kind is added, so that
/// it is added here too (and then `every_kind_is_shown` asks for a file showing it).
const ALL_KINDS: &[Kind] = &[
    Kind::Syntax,
    Kind::UnknownBlock,
    Kind::UnknownKey,
    Kind::MissingKey,
    Kind::MissingBlock,
    Kind::DuplicateKey,
    Kind::DuplicateBlock,
    Kind::DuplicateName,
    Kind::BlockName,
    Kind::UnknownUnit,
    Kind::WrongDimension,
    Kind::WrongType,
    Kind::OutOfRange,
    Kind::Conflict,
    Kind::UnresolvedReference,
    Kind::UnknownLibraryItem,
    Kind::UnknownWord,
    Kind::UnderResolved,
    Kind::OverBudget,
];

fn _exhaustive(kind: Kind) {
    match kind {
        Kind::Syntax
        | Kind::UnknownBlock
        | Kind::UnknownKey
        | Kind::MissingKey
        | Kind::MissingBlock
        | Kind::DuplicateKey
        | Kind::DuplicateBlock
        | Kind::DuplicateName
        | Kind::BlockName
        | Kind::UnknownUnit
        | Kind::WrongDimension
        | Kind::WrongType
        | Kind::OutOfRange
        | Kind::Conflict
        | Kind::UnresolvedReference
        | Kind::UnknownLibraryItem
        | Kind::UnknownWord
        | Kind::UnderResolved
        | Kind::OverBudget => {}
    }
}

#[test]
fn every_kind_is_shown() {
    let mut shown = BTreeSet::new();
    for (name, _) in CASES {
        let (_, _, diags) = load_errors(name);
        shown.extend(diags.iter().map(|d| d.kind));
    }
    let missing: Vec<Kind> = ALL_KINDS.iter().copied().filter(|k| !shown.contains(k)).collect();
    assert!(
        missing.is_empty(),
        "no file in tests/errors/ shows these kinds: {missing:?}"
    );
}

#[test]
fn every_error_file_is_tested() {
    let listed: BTreeSet<&str> = CASES.iter().map(|(n, _)| *n).collect();
    assert_eq!(listed.len(), CASES.len(), "a case is listed twice");
    let mut files = BTreeSet::new();
    for entry in std::fs::read_dir(errors_dir()).expect("tests/errors/ exists") {
        let path = entry.expect("readable entry").path();
        if path.extension().is_some_and(|e| e == "hst") {
            files.insert(path.file_stem().unwrap().to_string_lossy().into_owned());
        }
    }
    let untested: Vec<&String> = files.iter().filter(|f| !listed.contains(f.as_str())).collect();
    assert!(
        untested.is_empty(),
        "files in tests/errors/ without a test: {untested:?}"
    );
    let absent: Vec<&&str> = listed.iter().filter(|n| !files.contains(**n)).collect();
    assert!(absent.is_empty(), "tests without a file in tests/errors/: {absent:?}");
}
