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
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let shown = format!("tests/errors/{name}.hst");
    // As the command line reads a file: a file that is not UTF-8 is shown in its lossy text.
    let limits = hst::analysis::plan::Limits { max_memory: 16e9 };
    let (source, mut diags) = match hst::dsl::source::decode(bytes) {
        Ok(source) => match hst::analysis::plan::load_planned(&source, &limits) {
            Ok(_) => panic!("{shown} loaded without error, but it should fail"),
            Err(d) => (source, d),
        },
        Err(e) => (e.lossy, vec![e.diagnostic]),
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
    over_budget_soil_mesh => [OverBudget];
    over_budget_soil_lags => [OverBudget];
    over_budget_soil_cp => [OverBudget];
    under_resolved_soil_element => [UnderResolved];
    under_resolved_soil_lattice => [UnderResolved];
    // The half-space as a case (issue 20, item 3).
    ground_duration_past_window => [UnderResolved];
    ground_pulse_without_length => [MissingKey];
    ground_patch_one_size => [Conflict];
    ground_loads_touching => [UnderResolved];
    ground_beside_bridge => [Conflict];
    ground_with_a_train => [Conflict];
    ground_without_receiver => [MissingKey];
    ground_table_mismatch => [Conflict];
    ground_too_many_nodes => [OverBudget];
    // Ground receivers in a passage on the soil (issue 20, item 4).
    ground_receiver_off_the_soil_mesh => [UnderResolved];
    ground_receivers_without_boundary_elements => [Conflict, Conflict];
    ground_receiver_on_a_beam => [Conflict];
    ground_receiver_undefined => [UnresolvedReference];
    // What once broke the front end (issue 18).
    /// 65 levels of parentheses: stopped before the recursive-descent grammar.
    too_deep_parentheses => [TooDeep];
    /// Not UTF-8: an input error at the byte, shown in the lossy text.
    encoding_latin1_comment => [Encoding];
    /// Finite as written, infinite in SI: checked after the unit.
    out_of_range_overflow_after_unit => [OutOfRange];
    out_of_range_unit_factor => [OutOfRange];
    out_of_range_huge_whole_number => [OutOfRange];
    /// `GPascal` → `GPa`; the file's lines end with CR LF.
    unknown_unit_spelt_out => [UnknownUnit];
    /// A line of 300 characters is shown clipped around the key.
    unknown_key_on_a_long_line => [UnknownKey];
    /// Lines ending with a lone CR are counted as lines.
    unknown_key_cr_line_endings => [UnknownKey];
    /// A byte-order mark at the start is skipped, not a syntax error at 1:1.
    unknown_key_after_a_byte_order_mark => [UnknownKey];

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
    Kind::TooDeep,
    Kind::Encoding,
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
        | Kind::OverBudget
        | Kind::TooDeep
        | Kind::Encoding => {}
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

// Inputs that broke the front end (issue 18): an error past column 65 536, deep nesting, many
// errors, long lines, the three line endings. Each is loaded and rendered as `hst check` does.

/// Stack of the threads below: 2 MiB, the default of a test thread and a quarter of the command
/// line's main thread.
const SMALL_STACK: usize = 2 << 20;

/// Loads and renders `source` on a thread with [`SMALL_STACK`]; the diagnostics and the text.
fn load_and_render(source: String) -> (Vec<Diagnostic>, String) {
    std::thread::Builder::new()
        .stack_size(SMALL_STACK)
        .spawn(move || {
            let diags = hst::case::load_any(&source).err().unwrap_or_default();
            let text = render_all(&diags, "t.hst", &source, Style::Plain, WIDTH);
            (diags, text)
        })
        .expect("a thread starts")
        .join()
        .expect("no panic, no stack overflow")
}

/// The longest line of a rendered text, in characters.
fn widest(text: &str) -> usize {
    text.lines().map(|l| l.chars().count()).max().unwrap_or(0)
}

#[test]
fn an_error_past_column_65536_is_shown_clipped_at_its_column() {
    let source = format!("beam {{ span = 15 m{}spam = 1 }}\n", " ".repeat(70_000));
    let (diags, text) = load_and_render(source.clone());
    let d = diags
        .iter()
        .find(|d| d.kind == Kind::UnknownKey)
        .expect("the unknown key");
    let (line, col) = hst::dsl::diagnostic::line_col(&source, d.offset());
    assert_eq!((line, col), (1, 70_019));
    assert!(text.contains("t.hst:1:70019: unknown key `spam`"), "{text}");
    assert!(text.contains("…") && text.contains("spam = 1 }"), "{text}");
    assert!(widest(&text) < 250, "a line of {} characters in\n{text}", widest(&text));
}

#[test]
fn deep_nesting_is_a_located_error_not_a_stack_overflow() {
    for n in [65, 7000, 100_000] {
        for (what, source) in [
            ("blocks", format!("beam {}{}\n", "a { ".repeat(n), "}".repeat(n))),
            (
                "lists",
                format!("beam {{ spans = {}1{} }}\n", "[".repeat(n), "]".repeat(n)),
            ),
            ("open lists", format!("beam {{ spans = {}\n", "[".repeat(n))),
            (
                "parentheses",
                format!("beam {{ span = {}1{} m }}\n", "(".repeat(n), ")".repeat(n)),
            ),
            ("minus signs", format!("beam {{ span = ({}1) m }}\n", "- ".repeat(n))),
        ] {
            let (diags, text) = load_and_render(source.clone());
            let kinds: Vec<Kind> = diags.iter().map(|d| d.kind).collect();
            assert_eq!(kinds, [Kind::TooDeep], "{n} {what}: {text}");
            // The error points at the opener of level 65.
            let at = diags[0].offset();
            let level = |i: usize| source[..=i].bytes().filter(|b| b"{[(-".contains(b)).count();
            assert_eq!(level(at), 65, "{n} {what}: at byte {at}");
            assert!(text.len() < 2000 && widest(&text) < 250, "{n} {what}:\n{text}");
        }
    }
}

#[test]
fn sixty_four_levels_parse_format_and_resolve() {
    let n = hst::dsl::parse::MAX_DEPTH;
    for (what, source) in [
        (
            "blocks",
            format!("beam {}{}\n", "a { ".repeat(n - 1), "}".repeat(n - 1)),
        ),
        (
            "lists",
            format!("beam {{ spans = {}15 m{} }}\n", "[".repeat(n - 1), "]".repeat(n - 1)),
        ),
        (
            "parentheses",
            format!("beam {{ span = {}15{} m }}\n", "(".repeat(n - 1), ")".repeat(n - 1)),
        ),
        (
            "minus signs",
            format!("beam {{ span = ({}15) m }}\n", "- ".repeat(n - 2)),
        ),
    ] {
        let copy = source.clone();
        let (diags, _) = load_and_render(source);
        assert!(
            diags.iter().all(|d| d.kind != Kind::TooDeep && d.kind != Kind::Syntax),
            "{what}: {diags:?}"
        );
        std::thread::Builder::new()
            .stack_size(SMALL_STACK)
            .spawn(move || {
                let file = hst::dsl::parse::parse(&copy).expect("parses");
                let once = hst::dsl::format::format_file(&file);
                let again = hst::dsl::parse::parse(&once).expect("the formatted text parses");
                assert_eq!(hst::dsl::format::format_file(&again), once);
            })
            .expect("a thread starts")
            .join()
            .unwrap_or_else(|_| panic!("{what}: formatting {n} levels failed"));
    }
}

#[test]
fn many_errors_take_linear_time_and_print_the_first_50() {
    // 16 000 unknown keys took 10 s (quadratic: each rendering scanned the file from its start);
    // now well under a second. The bound is generous: it catches quadratic time, not slowness.
    let source: String = (0..16_000).map(|i| format!("k{i} = 1\n")).collect();
    let started = std::time::Instant::now();
    let (diags, text) = load_and_render(source);
    let seconds = started.elapsed().as_secs_f64();
    assert!(seconds < 5.0, "{} diagnostics in {seconds:.1} s", diags.len());
    assert!(diags.len() > 16_000);
    let shown = text.matches("error: hst::").count();
    assert_eq!(shown, hst::dsl::diagnostic::MAX_SHOWN);
    let more = diags.len() - shown;
    assert!(text.contains(&format!("\n… and {more} more errors\n")), "{text}");
    assert!(text.ends_with(&format!("t.hst: {} errors\n", diags.len())), "{text}");
    assert!(text.len() < 50_000, "{} bytes", text.len());
}

#[test]
fn duplicate_keys_on_one_line_print_kilobytes() {
    // 2000 duplicates on one line of 22 kB printed 89 MB: every diagnostic drew the whole line.
    let source = format!("bridge {{ {}}}\n", "span = 1 m ".repeat(2000));
    let (diags, text) = load_and_render(source);
    assert!(diags.iter().filter(|d| d.kind == Kind::DuplicateKey).count() == 1999);
    assert!(text.len() < 100_000, "{} bytes", text.len());
    assert!(widest(&text) < 250, "a line of {} characters", widest(&text));
    // Both values are in view: the first and the repeated one, far along the line.
    assert!(text.contains("first value") && text.contains("second value"), "{text}");
}

#[test]
fn the_three_line_endings_render_alike() {
    let lf = "case \"x\"\n\nbeam {\n  span = 15 m\n  mass = 1e306 t/m\n  spam = 2\n}\n";
    let (_, expected) = load_and_render(lf.to_string());
    assert!(
        expected.contains("t.hst:5:10:") && expected.contains("t.hst:6:3:"),
        "{expected}"
    );
    for eol in ["\r\n", "\r"] {
        let (_, text) = load_and_render(lf.replace('\n', eol));
        assert_eq!(text, expected, "{eol:?}");
    }
}
