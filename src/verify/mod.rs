//! The verification suite: each check compares a computed value with an independent reference
//! (a closed form, a standard, the paper's printed equation, a second method), with a tolerance
//! and the reason for it. `cargo test` runs every check at the quick setting
//! (`tests/verification.rs`); `hst verify` runs them and writes `report.md`, `report.json` and
//! the figures of the checks that have one (`figures/<id>.svg`: the computed curve against its
//! reference).
//!
//! A family is a module whose `checks` function returns [`Check`] records, listed in
//! [`FAMILIES`]; the family runs its computations through [`timed`], so each check carries the
//! run time of the computation that produced it. Every check also belongs to one of the
//! [`TOPICS`], the report's index by physical capability.

pub mod bem;
pub mod bridge;
pub mod eurocode;
pub mod fem;
pub mod halfspace;
mod impedance;
pub mod lamb;
pub mod passage;
pub mod reference;
mod report;
pub mod rigid_footing;
pub mod soil;
pub mod train;
pub mod unevenness;

use std::time::Instant;

use serde::Serialize;

use crate::output::svg::Plot;

pub use report::{figures, report_json, report_markdown, seconds_text, summary_table};

/// How the error of a check is measured.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// |computed − reference| / |reference|
    Relative,
    /// |computed − reference|
    Absolute,
    /// computed and reference must be equal (counts)
    Exact,
}

/// One verification check and its outcome.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Stable id, `family.name`.
    pub id: String,
    pub family: String,
    /// What is checked, in a sentence.
    pub what: String,
    /// The reference and its source.
    pub reference: String,
    pub computed: f64,
    pub expected: f64,
    /// Unit of computed and expected (SI), or "" for a number.
    pub unit: String,
    pub measure: Measure,
    pub error: f64,
    pub tolerance: f64,
    /// Why this tolerance.
    pub tolerance_reason: String,
    pub passed: bool,
    /// Seconds taken by the computation that produced it ([`timed`]); checks computed together
    /// share it.
    pub seconds: f64,
    /// The topic of [`TOPICS`] it belongs to (from its id, [`topic_of`]); "" if none.
    pub topic: &'static str,
    /// The figure's file, relative to the report's folder, if it has one.
    pub figure: Option<String>,
    /// The figure: the computed curve against its reference.
    #[serde(skip)]
    pub plot: Option<Box<Plot>>,
    /// Why the check was not computed, if it was not (it then fails): the step that failed and its
    /// error ([`NotRun`]), or that a pinned check was not produced at all ([`MISSING`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub not_run: Option<String>,
}

impl Check {
    /// The check with a figure, written as `figures/<id>.svg` beside the report.
    pub fn with_plot(mut self, plot: Plot) -> Self {
        self.figure = Some(format!("figures/{}.svg", file_stem(&self.id)));
        self.plot = Some(Box::new(plot));
        self
    }
}

/// `id` with every character other than letters, digits, `.`, `_` and `-` replaced by `_`.
fn file_stem(id: &str) -> String {
    id.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Runs `f`, which pushes checks onto `out`, and gives each check it pushed the run time of `f`.
pub fn timed(out: &mut Vec<Check>, f: impl FnOnce(&mut Vec<Check>)) {
    let first = out.len();
    let start = Instant::now();
    f(out);
    let seconds = start.elapsed().as_secs_f64();
    for c in &mut out[first..] {
        c.seconds = seconds;
    }
}

/// A physical capability the checks verify, as the verification issue lists them.
pub struct Topic {
    pub name: &'static str,
    pub doc: &'static str,
}

/// The topics, in report order.
pub const TOPICS: &[Topic] = &[
    Topic {
        name: "moving_load",
        doc: "moving-load analytic solutions (Frýba's beam, the beam on a Winkler foundation, a moving mass)",
    },
    Topic {
        name: "damping",
        doc: "modal damping: Rayleigh's α0, α1 and the damping identified from a receptance",
    },
    Topic {
        name: "resonance",
        doc: "resonance and cancellation speeds V = f·d/i",
    },
    Topic {
        name: "unevenness",
        doc: "track unevenness: PSD statistics, Gaussianity",
    },
    Topic {
        name: "elements",
        doc: "finite elements, mesh convergence and eigensolvers, the bridge model",
    },
    Topic {
        name: "newmark",
        doc: "Newmark time integration: order, energy, the sparse step",
    },
    Topic {
        name: "train",
        doc: "the multibody train and its loads",
    },
    Topic {
        name: "bem",
        doc: "boundary elements: kernels, Lamb's problem, static limits, stability",
    },
    Topic {
        name: "coupling",
        doc: "coupling: structure with soil, train with structure",
    },
    Topic {
        name: "reduced",
        doc: "the reduced paths against their reference paths",
    },
    Topic {
        name: "eurocode",
        doc: "the EN 1991-2 dynamic check: Table 6.6, Δζ, the simplified methods DER and LIR",
    },
];

/// Id prefixes and their topic; the first that matches wins.
const TOPIC_PREFIXES: &[(&str, &str)] = &[
    ("fem.fryba_", "moving_load"),
    ("fem.dynamic_amplification", "moving_load"),
    ("fem.winkler_", "moving_load"),
    ("fem.moving_mass", "moving_load"),
    ("passage.fryba_", "moving_load"),
    ("passage.moving_forces_", "moving_load"),
    ("fem.rayleigh_", "damping"),
    ("bridge.receptance_damping", "damping"),
    ("fem.row_of_forces_resonance", "resonance"),
    ("fem.cancellation_speed", "resonance"),
    ("passage.sweep_peak", "resonance"),
    ("unevenness.", "unevenness"),
    ("fem.newmark_", "newmark"),
    ("fem.sparse_newmark", "newmark"),
    ("fem.", "elements"),
    ("bridge.", "elements"),
    ("train.", "train"),
    ("passage.rigid_track", "train"),
    ("passage.fig9_", "train"),
    ("lamb.", "bem"),
    ("bem.", "bem"),
    ("halfspace.", "bem"),
    ("soil.rigid_square", "bem"),
    ("soil.beta_stability", "bem"),
    ("soil.static_limit", "bem"),
    ("soil.coupled_block", "coupling"),
    ("soil.", "coupling"),
    ("passage.energy_balance", "coupling"),
    ("passage.soil_starts_at_rest", "coupling"),
    ("passage.modal_vs_full", "reduced"),
    ("passage.soil_reduced_vs_full", "reduced"),
    ("passage.hslm_modal_vs_full", "reduced"),
    ("eurocode.", "eurocode"),
];

/// The topic of a check id, "" if none matches.
pub fn topic_of(id: &str) -> &'static str {
    TOPIC_PREFIXES
        .iter()
        .find(|(prefix, _)| id.starts_with(prefix))
        .map_or("", |&(_, topic)| topic)
}

/// Settings of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Test-sized settings (what `cargo test` uses); the full setting refines meshes and steps.
    pub quick: bool,
}

/// The larger of `a` and `b`, NaN if either is NaN: the maximum to reduce an error or a compared
/// value with (`fold(0.0, nan_max)`, `worst = nan_max(worst, e)`). `f64::max` returns the other
/// operand when one is NaN, so the largest error over a result that came out NaN would be finite
/// and could pass. Without a NaN it is `a.max(b)`, bit for bit.
pub fn nan_max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { a.max(b) }
}

/// The smaller of `a` and `b`, NaN if either is NaN (the [`nan_max`] of a minimum).
pub fn nan_min(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() { f64::NAN } else { a.min(b) }
}

/// max |a − b| / max |b| of two histories, NaN if either holds one.
pub(crate) fn history_error(computed: &[f64], reference: &[f64]) -> f64 {
    computed
        .iter()
        .zip(reference)
        .fold(0.0, |m, (a, b)| nan_max(m, (a - b).abs()))
        / max_abs_nan(reference)
}

/// The largest |x| of `xs` ([`nan_max`]): 0 for none, NaN if one is NaN.
pub fn max_abs_nan<'a>(xs: impl IntoIterator<Item = &'a f64>) -> f64 {
    xs.into_iter().fold(0.0, |m, x| nan_max(m, x.abs()))
}

/// Builds a check from a computed and a reference value. It fails if its error or its computed
/// value is NaN.
#[allow(clippy::too_many_arguments)]
pub fn check(
    id: &str,
    what: &str,
    reference: &str,
    computed: f64,
    expected: f64,
    unit: &str,
    measure: Measure,
    tolerance: f64,
    tolerance_reason: &str,
) -> Check {
    let error = match measure {
        Measure::Relative => (computed - expected).abs() / expected.abs(),
        Measure::Absolute => (computed - expected).abs(),
        Measure::Exact => (computed - expected).abs(),
    };
    let passed = match measure {
        Measure::Exact => computed == expected,
        _ => error <= tolerance,
    };
    let family = id.split('.').next().unwrap_or(id).to_string();
    Check {
        id: id.to_string(),
        family,
        what: what.to_string(),
        reference: reference.to_string(),
        computed,
        expected,
        unit: unit.to_string(),
        measure,
        error,
        tolerance,
        tolerance_reason: tolerance_reason.to_string(),
        // NaN never passes.
        passed: passed && !error.is_nan() && !computed.is_nan(),
        seconds: 0.0,
        topic: topic_of(id),
        figure: None,
        plot: None,
        not_run: None,
    }
}

/// A check that could not be computed: it fails (its computed value is NaN), and says why, in
/// its reference and in [`Check::not_run`].
pub fn failed(id: &str, what: &str, why: &str) -> Check {
    let mut c = check(
        id,
        what,
        &format!("not computed: {why}"),
        f64::NAN,
        0.0,
        "",
        Measure::Absolute,
        0.0,
        "a check that cannot run fails",
    );
    c.not_run = Some(why.to_string());
    c
}

/// Why a group of checks could not be computed: the step that failed and its error, as
/// "assembly failed: the mass matrix is not positive definite: …". A check function that stops
/// early returns it, and [`recorded`] turns it into a failed check for each check it did not push.
#[derive(Clone, Debug, PartialEq)]
pub struct NotRun(pub String);

/// The text of an error in a [`NotRun`]: its message for users (`Display`).
pub trait Reason {
    fn reason(&self) -> String;
}

impl Reason for crate::fem::model::FemError {
    fn reason(&self) -> String {
        self.to_string()
    }
}

impl Reason for crate::analysis::AnalysisError {
    fn reason(&self) -> String {
        self.to_string()
    }
}

impl Reason for crate::bridge::model::BuildError {
    fn reason(&self) -> String {
        self.to_string()
    }
}

/// faer's error, which has no `Display`.
impl Reason for faer::linalg::evd::EvdError {
    fn reason(&self) -> String {
        match self {
            faer::linalg::evd::EvdError::NoConvergence => "the eigendecomposition did not converge".to_string(),
        }
    }
}

impl Reason for crate::train::TrainError {
    fn reason(&self) -> String {
        self.to_string()
    }
}

impl Reason for crate::foundation::FoundationError {
    fn reason(&self) -> String {
        self.to_string()
    }
}

impl Reason for crate::interaction::passage::PassageError {
    fn reason(&self) -> String {
        self.to_string()
    }
}

impl Reason for Vec<crate::dsl::diagnostic::Diagnostic> {
    fn reason(&self) -> String {
        let messages: Vec<&str> = self.iter().map(|d| d.message.as_str()).collect();
        messages.join("; ")
    }
}

impl Reason for String {
    fn reason(&self) -> String {
        self.clone()
    }
}

/// A step a group of checks needs: its value, or the [`NotRun`] "`what` failed: <error>" (an
/// `Option`: "`what` failed"), for `?`.
pub trait Step<T> {
    fn step(self, what: &str) -> Result<T, NotRun>;
}

impl<T, E: Reason> Step<T> for Result<T, E> {
    fn step(self, what: &str) -> Result<T, NotRun> {
        self.map_err(|e| NotRun(format!("{what} failed: {}", e.reason())))
    }
}

impl<T> Step<T> for Option<T> {
    fn step(self, what: &str) -> Result<T, NotRun> {
        self.ok_or_else(|| NotRun(format!("{what} failed")))
    }
}

/// Runs `f`, which pushes the checks `ids` onto `out`. If it stops with a [`NotRun`], or ends
/// without pushing some of them, each one it did not push is pushed as [`failed`] with the
/// reason: a check that cannot run fails in the report under its own id instead of vanishing.
pub fn recorded<S: AsRef<str>>(out: &mut Vec<Check>, ids: &[S], f: impl FnOnce(&mut Vec<Check>) -> Result<(), NotRun>) {
    let first = out.len();
    let why = match f(out) {
        Ok(()) => NotRun("the computation ended without producing it".into()),
        Err(e) => e,
    };
    let pushed: Vec<String> = out[first..].iter().map(|c| c.id.clone()).collect();
    for id in ids.iter().map(AsRef::as_ref) {
        if !pushed.iter().any(|p| p == id) {
            out.push(failed(id, "the check could not be computed", &why.0));
        }
    }
}

/// [`recorded`] under [`timed`]: runs the group of checks `ids` that `f` pushes, timed, and
/// records each one it could not produce as failed.
pub fn group<S: AsRef<str>>(out: &mut Vec<Check>, ids: &[S], f: impl FnOnce(&mut Vec<Check>) -> Result<(), NotRun>) {
    timed(out, |out| recorded(out, ids, f));
}

/// The reason of a pinned check a run did not produce (see [`pinned_ids`]).
pub const MISSING: &str = "missing: this pinned check was not produced";

/// The start of the reason of a check id a run produced more than once.
pub const DUPLICATED: &str = "duplicated: this check id was produced";

/// The pinned check ids at the quick setting, in run order: the insta snapshot that
/// `tests/verification.rs` writes from a run of every family, so a check is added or removed
/// deliberately (`cargo insta accept`, or edit the file).
const PINNED_QUICK: &str = include_str!("../../tests/snapshots/verification__check_ids.snap");

/// The check ids the full setting runs besides the quick ones: the HSLM-A trains the quick
/// setting leaves out of `eurocode.hslm_a*_modal_vs_fe` (`eurocode::hslm_trains`).
pub const FULL_ONLY: &[&str] = &[
    "eurocode.hslm_a2_modal_vs_fe",
    "eurocode.hslm_a3_modal_vs_fe",
    "eurocode.hslm_a4_modal_vs_fe",
    "eurocode.hslm_a6_modal_vs_fe",
    "eurocode.hslm_a7_modal_vs_fe",
    "eurocode.hslm_a8_modal_vs_fe",
    "eurocode.hslm_a9_modal_vs_fe",
];

/// The body of an insta snapshot: the lines after its `---` header.
fn snapshot_body(snap: &str) -> impl Iterator<Item = &str> {
    let mut dashes = 0;
    snap.lines()
        .skip_while(move |line| {
            if line.trim() == "---" {
                dashes += 1;
                return true;
            }
            dashes < 2
        })
        .map(str::trim)
        .filter(|line| !line.is_empty())
}

/// The pinned ids of a setting (all families, or the one named `only`): every check a run must
/// produce. [`run_reporting`] fails a run that does not produce one of them.
pub fn pinned_ids(settings: Settings, only: Option<&str>) -> Vec<&'static str> {
    let full = if settings.quick { &[][..] } else { FULL_ONLY };
    snapshot_body(PINNED_QUICK)
        .chain(full.iter().copied())
        .filter(|id| only.is_none_or(|o| family_of(id) == o))
        .collect()
}

fn family_of(id: &str) -> &str {
    id.split('.').next().unwrap_or(id)
}

/// The failed checks that keep a run honest about its pinned ids: one for each of `pinned` not
/// among `produced` ([`MISSING`]), one for each id produced more than once ([`DUPLICATED`]).
pub fn pinning_failures(pinned: &[&str], produced: &[Check]) -> Vec<Check> {
    let mut out: Vec<Check> = pinned
        .iter()
        .filter(|id| !produced.iter().any(|c| c.id == **id))
        .map(|id| failed(id, "a pinned check", MISSING))
        .collect();
    let mut seen: Vec<&str> = Vec::new();
    for c in produced {
        let times = produced.iter().filter(|d| d.id == c.id).count();
        if times > 1 && !seen.contains(&c.id.as_str()) {
            seen.push(&c.id);
            out.push(failed(&c.id, "a check id", &format!("{DUPLICATED} {times} times")));
        }
    }
    out
}

/// Whether a check is one of [`pinning_failures`] rather than a check a family produced.
pub fn is_pinning_failure(c: &Check) -> bool {
    c.not_run
        .as_deref()
        .is_some_and(|why| why == MISSING || why.starts_with(DUPLICATED))
}

/// A family of checks: its name and the function that runs them.
pub struct Family {
    pub name: &'static str,
    pub doc: &'static str,
    pub run: fn(Settings) -> Vec<Check>,
}

/// Every family, in report order.
pub const FAMILIES: &[Family] = &[
    Family {
        name: "train",
        doc: "multibody train (paper Eqs. 6-14): matrices, statics, frequencies, articulation, HSLM-A layouts",
        run: train::checks,
    },
    Family {
        name: "fem",
        doc: "finite-element core (paper Eqs. 2-5): elements, convergence, moving loads, damping, Newmark, modes",
        run: fem::checks,
    },
    Family {
        name: "bridge",
        doc: "the bridge and track model (paper §4.1): mass, deck against beam theory, mesh convergence, receptance",
        run: bridge::checks,
    },
    Family {
        name: "bem",
        doc: "the boundary elements' time-stepping kernels against the static Kelvin solution, and the marching against Lamb's problem for a patch step load",
        run: bem::checks,
    },
    Family {
        name: "lamb",
        doc: "the half-space references the soil will be checked against: Rayleigh speed, Lamb's problem (Pekeris, Kausel, Cagniard-de Hoop quadrature), Boussinesq and the uniform square",
        run: lamb::checks,
    },
    Family {
        name: "halfspace",
        doc: "the half-space as a case of its own (`analysis ground`): a patch step load's surface displacement at 1, 2 and 3 m against Lamb's problem (Kausel's closed form over the patch) for ν = 0.2, 0.25, 1/3 and 0.4, and with Barkan's damping against the damped closed form",
        run: halfspace::checks,
    },
    Family {
        name: "soil",
        doc: "the boundary-element soil under prescribed footprints and coupled to finite elements (paper Eq. 1, §2): rigid footing stiffness and impedances, stability over β, an FE block on the soil",
        run: soil::checks,
    },
    Family {
        name: "unevenness",
        doc: "track unevenness (paper Eqs. 17-18): variance and mean over a period, Welch PSD against χ² bands, Gaussianity of the ensemble as harmonics grow",
        run: unevenness::checks,
    },
    Family {
        name: "passage",
        doc: "train passages (paper §§3-4.3): the coupled step against Frýba, the train on a rigid track, the energy balance, the reduced path against the full path, moving forces against the multibody train (Fig. 9), the resonance peak (Eq. 19)",
        run: passage::checks,
    },
    Family {
        name: "eurocode",
        doc: "the EN 1991-2 dynamic check's rules and simplified methods: Table 6.6 and Δζ against the formulas, DER and LIR against the exact residual vibration of one load",
        run: eurocode::checks,
    },
];

/// The outcome of a run: the checks, and each family's run time.
pub struct Run {
    pub settings: Settings,
    pub checks: Vec<Check>,
    /// (family, seconds), in the order run.
    pub family_seconds: Vec<(&'static str, f64)>,
}

impl Run {
    /// Checks passed.
    pub fn passed(&self) -> usize {
        self.checks.iter().filter(|c| c.passed).count()
    }
}

/// Runs the families (all, or the one named `only`), each check timed.
pub fn run_timed(settings: Settings, only: Option<&str>) -> Run {
    run_reporting(settings, only, &mut |_, _| {})
}

/// As [`run_timed`], calling `done` after each family with its name and its checks. A pinned
/// check ([`pinned_ids`]) the family did not produce is added as failed ([`MISSING`]), and so is
/// an id it produced twice, so `hst verify` fails when a check vanishes.
pub fn run_reporting(settings: Settings, only: Option<&str>, done: &mut dyn FnMut(&str, &[Check])) -> Run {
    run_families(
        FAMILIES,
        settings,
        only,
        &|family| pinned_ids(settings, Some(family)),
        done,
    )
}

/// [`run_reporting`] over `families`, each checked against its ids in `pinned`.
fn run_families(
    families: &[Family],
    settings: Settings,
    only: Option<&str>,
    pinned: &dyn Fn(&str) -> Vec<&'static str>,
    done: &mut dyn FnMut(&str, &[Check]),
) -> Run {
    let mut checks = Vec::new();
    let mut family_seconds = Vec::new();
    for fam in families.iter().filter(|f| only.is_none_or(|o| o == f.name)) {
        let start = Instant::now();
        let first = checks.len();
        checks.extend((fam.run)(settings));
        let failures = pinning_failures(&pinned(fam.name), &checks[first..]);
        checks.extend(failures);
        family_seconds.push((fam.name, start.elapsed().as_secs_f64()));
        done(fam.name, &checks[first..]);
    }
    Run {
        settings,
        checks,
        family_seconds,
    }
}

/// Runs the families (all, or the one named `only`).
pub fn run(settings: Settings, only: Option<&str>) -> Vec<Check> {
    run_timed(settings, only).checks
}

#[cfg(test)]
mod tests;
