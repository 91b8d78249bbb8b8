//! Before anything is built: whether a case's analyses are resolved enough to be right, and what
//! they will cost. `hst check`, `hst show` and `hst run` all plan a case; a refusal names the
//! value's position, the admissible range and the reason, and nothing is computed.
//!
//! **Resolution rules** (README, "What `check` refuses"), each derived from what the step has to
//! resolve:
//!
//! - *The counted band.* EN 1990 A2.4.4.2.1 counts the deck acceleration up to
//!   f_c = max(30 Hz, 1.5 f1, f3). A step needs dt ≤ 1 / (20 f_c): at 20 steps a period, Newmark's
//!   average-acceleration scheme lengthens the period by (ωΔt)²/12 = π²/(3·20²) = 0.82 %, and a
//!   peak read from samples misses the true one by at most 1 − cos(π/20) = 1.2 % (the exact
//!   single-degree-of-freedom march of the beam's modal path has only the second). On a beam f1
//!   and f3 are known when the case is read; on the 3D deck only after its modes, so `check`
//!   applies f_c ≥ 30 Hz and `run` the deck's own f_c once the modes are solved.
//! - *The crossing of an element.* A wheel takes at least 4 steps to cross one rail element or
//!   sleeper bay (the beam's FE path: one element): dt ≤ l / (4 v_max). The passing frequency
//!   v/l of the elements then lies below half the Nyquist frequency, so the parametric excitation
//!   by the discrete supports cannot alias into the band. The beam's modal path has no elements.
//! - *The pulse* of a receptance: dt ≤ T/10, and T a whole number of steps (the trapezoidal rule
//!   then delivers the impulse P₀T exactly; see `receptance::pulse`) or dt ≤ T/50 (the impulse
//!   within 1 %). The record must hold the pulse and a free decay: duration ≥ T + 10 dt. A
//!   record too short for the free-decay fit (three peaks after the filter has settled, about
//!   7.3/f1 after the pulse) says so beside the missing values.
//! - *Elements of a beam*: 4 Euler-Bernoulli elements per half wave of the highest counted mode
//!   (j half waves on a span: 4 j elements), where the cubic elements' frequency is within
//!   0.05 % of the closed form (`tests::four_elements_per_half_wave`).
//! - *The modal cutoff* of the deck's modal path is at least the band (30 Hz at `check`, f_c at
//!   `run`): below it, counted modes would be missing.
//! - *The check's speeds*: `from` below 1.2 × `line_speed`.
//!
//! A default that breaks a rule is replaced by the largest admissible value (rounded down to
//! 1, 2 or 5 × 10ⁿ) and the run says so; a written value that breaks one is refused.
//!
//! **Budgets.** The time steps of every passage (the train's crossing of the model plus the free
//! vibration, over dt), their memory (the histories a passage keeps, times the passages running
//! at once), the model's size (nodes and DOFs estimated from the mesh before it is built) and the
//! modes' memory are estimated from the resolved case; beyond `--max-memory` (80 % of the
//! machine's memory by default) or the step budget (`MAX_PASSAGE_STEPS` a passage,
//! `MAX_ANALYSIS_STEPS` an analysis) the case is refused, naming the value that drives the cost.

use std::fmt::Write as _;

use crate::case::{Analysis, BeamCase, Case, EurocodeCheck, SolverChoice, Spans, sweep_speeds};
use crate::dsl::ast::Span;
use crate::dsl::diagnostic::{Diagnostic, Kind};
use crate::eurocode::counted_frequency;
use crate::train::Train;

mod beam;
mod deck;
pub mod ground;
mod soil;
mod steps;

pub use beam::plan_beam;
use deck::set_dt;
pub use deck::{model_size, plan_deck, plan_deck_band};
pub use soil::ELEMENTS_PER_WAVELENGTH;
use soil::{ground_receivers, soil_rules, soil_storage};
use steps::{Model, resolve_stepping, stepping};

/// Steps a period of the band's upper frequency.
pub const STEPS_PER_PERIOD: f64 = 20.0;
/// Steps while a wheel crosses one element or sleeper bay.
pub const STEPS_PER_CROSSING: f64 = 4.0;
/// Steps of the receptance's pulse (at least).
pub const STEPS_PER_PULSE: f64 = 10.0;
/// Steps of a pulse that is not a whole number of steps.
pub const STEPS_PER_UNEVEN_PULSE: f64 = 50.0;
/// Euler-Bernoulli elements a half wave of the highest counted mode.
pub const ELEMENTS_PER_HALF_WAVE: usize = 4;
/// The lowest upper frequency of the EN 1990 A2 band, Hz.
pub const LOWEST_BAND: f64 = 30.0;
/// Time steps of one passage at most.
pub const MAX_PASSAGE_STEPS: f64 = 2e7;
/// Time steps of one analysis (all its passages) at most.
pub const MAX_ANALYSIS_STEPS: f64 = 2e9;
/// Nodes of a 3D model at most (about 3 GB of sparse factor at the paper case's fill).
pub const MAX_NODES: f64 = 2e6;

/// Seconds of one time step on one core, by path, for the time estimates (release build,
/// BENCHMARKS.md): the bundled beam's check (1.2e7 steps of 3 modes and about 50 axles in 2.2 s
/// on two cores); an HSLM-A4 sweep on the paper bridge's reduced path (2e6 steps in 20.1 s on two
/// cores); a passage on its full path (about 4000 steps in 22 s), scaled with the DOFs.
const BEAM_MODAL_STEP: f64 = 0.4e-6;
const DECK_MODAL_STEP: f64 = 20e-6;
const DECK_FULL_STEP: f64 = 5.5e-3;
/// The paper bridge's estimated DOFs (`model_size`), the full path's reference size
/// (`tests::calibrated_on_the_paper_bridge`).
const DECK_REFERENCE_DOFS: f64 = 39317.0;
/// Bytes of the model an estimated DOF: the paper's bridge (15 638 DOFs, estimated
/// `DECK_REFERENCE_DOFS`) peaked at 1.40 GB for its modes and an HSLM-A4 sweep on the modal path
/// with its error estimate (three prepared paths; `/usr/bin/time -v`, BENCHMARKS.md).
const MEMORY_PER_ESTIMATED_DOF: f64 = 1.40e9 / DECK_REFERENCE_DOFS;

/// Where a refused value is: a key of the `index`-th analysis, or of a block by its path.
#[derive(Clone, Debug, PartialEq)]
pub enum Place {
    Analysis(usize),
    Block(&'static str),
}

/// A value the plan refuses.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    pub place: Place,
    /// The key whose value is refused; its block if `None` or not written.
    pub key: Option<&'static str>,
    /// Too coarse to be right, or too costly to run.
    pub over_budget: bool,
    pub message: String,
    pub label: String,
    pub help: String,
}

impl Refusal {
    fn resolution(place: Place, key: &'static str, message: String, label: &str, help: String) -> Self {
        Self {
            place,
            key: Some(key),
            over_budget: false,
            message,
            label: label.to_string(),
            help,
        }
    }

    /// `dt` written coarser than `admissible` for `reason`.
    fn coarse_step(index: usize, dt: f64, admissible: f64, reason: &str) -> Self {
        Self::resolution(
            Place::Analysis(index),
            "dt",
            format!("dt = {} is too coarse: {reason}", seconds_text(dt)),
            "too coarse",
            format!("write `dt = {}` or less", seconds_text(round_down(admissible))),
        )
    }

    /// `modal_cutoff` below the band `band` (Hz), `what` naming it.
    fn cutoff_below(index: usize, cutoff: f64, band: f64, what: &str) -> Self {
        Self::resolution(
            Place::Analysis(index),
            "modal_cutoff",
            format!("modal_cutoff = {cutoff} Hz is below {what}: counted modes would be missing"),
            "below the band",
            format!("write `modal_cutoff = {:.0} Hz` or more", band.ceil()),
        )
    }

    /// `layout = lattice` where no lattice of at least element_size/4 (m) puts every edge of the
    /// `what` (footings, loads) on element sides.
    fn no_lattice(e: &crate::bem::element::NoLattice, what: &str, element_size: f64) -> Self {
        Self::resolution(
            Place::Block("soil.mesh"),
            "layout",
            format!("`layout = lattice` does not fit these {what}: {e}"),
            "no uniform lattice",
            format!(
                "write `layout = fitted`, or give {what} whose edges lie whole multiples of one spacing apart (the lattice may be as fine as element_size/{} = {} m)",
                crate::bem::element::LATTICE_REFINEMENT,
                element_size / crate::bem::element::LATTICE_REFINEMENT
            ),
        )
    }

    fn budget(place: Place, key: Option<&'static str>, message: String, label: &str, help: String) -> Self {
        Self {
            place,
            key,
            over_budget: true,
            message,
            label: label.to_string(),
            help,
        }
    }

    /// The span the refusal points at.
    pub fn span(&self, spans: &Spans) -> Span {
        let block = match &self.place {
            Place::Analysis(i) => spans.analysis(*i),
            Place::Block(path) => spans.block(path, 0),
        };
        match (block, self.key) {
            (Some(b), Some(k)) => b.key_or_block(k),
            (Some(b), None) => b.anchor.clone(),
            (None, _) => 0..0,
        }
    }

    /// The refusal as a located diagnostic.
    pub fn diagnostic(&self, spans: &Spans) -> Diagnostic {
        let kind = if self.over_budget {
            Kind::OverBudget
        } else {
            Kind::UnderResolved
        };
        Diagnostic::new(kind, self.message.clone(), self.span(spans), self.label.clone()).with_help(self.help.clone())
    }
}

/// What a run may use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Bytes.
    pub max_memory: f64,
}

impl Limits {
    /// 80 % of the machine's memory (`/proc/meminfo`; 8 GiB where it cannot be read).
    pub fn of_machine() -> Self {
        let total = std::fs::read_to_string("/proc/meminfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("MemTotal:"))
                    .and_then(|l| l.split_whitespace().nth(1))
                    .and_then(|kb| kb.parse::<f64>().ok())
            })
            .map_or(8.0 * 1024.0 * 1024.0 * 1024.0, |kb| kb * 1024.0);
        Self {
            max_memory: 0.8 * total,
        }
    }
}

/// An analysis's estimated cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub label: String,
    pub passages: usize,
    /// Time steps of all its passages.
    pub steps: f64,
    /// The longest passage's steps.
    pub longest: f64,
    /// Bytes of the model and one passage (each passage running at the same time adds its
    /// history: `passage_memory`).
    pub memory: f64,
    /// Bytes of one passage's history.
    pub passage_memory: f64,
    /// Seconds of time stepping on one core (a rough guide: `BEAM_MODAL_STEP` …).
    pub seconds: f64,
    /// Whether the analysis also runs on the soil.
    pub soil: bool,
    /// Whether its memory and time include the soil's lag matrices and history sums.
    pub soil_counted: bool,
}

/// The plan of a case: refusals, the defaults it set, the estimates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    pub refusals: Vec<Refusal>,
    /// One line per default replaced by an admissible value.
    pub defaults: Vec<String>,
    /// Other estimates `hst show` prints (the soil's storage).
    pub notes: Vec<String>,
    pub estimates: Vec<Estimate>,
}

impl Plan {
    /// `hst show`'s table of the estimates and the defaults set.
    pub fn text(&self, limits: &Limits) -> String {
        let mut out = String::new();
        if self.estimates.is_empty() && self.defaults.is_empty() && self.notes.is_empty() {
            return out;
        }
        let _ = writeln!(
            out,
            "\nestimated cost (limit: {} of memory, {:.0e} steps a passage, {:.0e} an analysis)",
            bytes_text(limits.max_memory),
            MAX_PASSAGE_STEPS,
            MAX_ANALYSIS_STEPS
        );
        for e in &self.estimates {
            let _ = writeln!(
                out,
                "  {:<20} {:>7} passages, {:>10.3e} steps (longest {:.3e}), {}, memory {}{}",
                e.label,
                e.passages,
                e.steps,
                e.longest,
                match (e.seconds > 0.0, e.soil && !e.soil_counted) {
                    (true, false) => format!("{} on one core", duration_text(e.seconds)),
                    (true, true) => format!(
                        "{} on one core on the fixed base (the soil not counted)",
                        duration_text(e.seconds)
                    ),
                    (false, _) => "time not estimated".to_string(),
                },
                bytes_text(e.memory),
                if e.passages > 1 {
                    format!(" (+{} a passage running beside)", bytes_text(e.passage_memory))
                } else {
                    String::new()
                }
            );
        }
        for d in self.notes.iter().chain(&self.defaults) {
            let _ = writeln!(out, "  {d}");
        }
        out
    }
}

/// "40 s", "12 min", "3.5 h": a rough duration.
pub fn duration_text(s: f64) -> String {
    if s < 1.0 {
        "under 1 s".to_string()
    } else if s < 120.0 {
        format!("about {s:.0} s")
    } else if s < 7200.0 {
        format!("about {:.0} min", s / 60.0)
    } else {
        format!("about {:.1} h", s / 3600.0)
    }
}

/// "1.5 GB".
pub fn bytes_text(b: f64) -> String {
    if b >= 1e15 || !b.is_finite() {
        format!("{b:.1e} bytes")
    } else if b >= 1e12 {
        format!("{:.1} TB", b / 1e12)
    } else if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", (b / 1e3).max(1.0))
    }
}

/// The largest of 1, 2, 5 × 10ⁿ not above `x` (x > 0).
pub fn round_down(x: f64) -> f64 {
    if !(x > 0.0) || !x.is_finite() {
        return x;
    }
    let decade = 10f64.powf(x.log10().floor());
    let m = x / decade;
    let lead = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    // Guard against the decade's round-off putting the result a hair above x.
    let r = lead * decade;
    if r > x { r * (1.0 - 1e-12) } else { r }
}

/// "1 ms", "0.5 ms", "20 µs".
pub fn seconds_text(s: f64) -> String {
    if s >= 1e4 || (s > 0.0 && s < 1e-6) {
        format!("{s:e} s")
    } else if s >= 1.0 {
        format!("{} s", trim(s))
    } else if s >= 1e-4 {
        format!("{} ms", trim(s * 1e3))
    } else {
        format!("{} µs", trim(s * 1e6))
    }
}

fn trim(x: f64) -> String {
    let s = format!("{x:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Plans a resolved case of either kind, replacing inadmissible defaults in it.
pub fn plan(loaded: &mut crate::case::Loaded, limits: &Limits) -> Plan {
    match loaded {
        crate::case::Loaded::Deck(r) => plan_deck(&mut r.case, &r.spans, limits),
        crate::case::Loaded::Beam(r) => plan_beam(&mut r.case, &r.spans, limits),
        crate::case::Loaded::Ground(r) => ground::plan_ground(&mut r.case, &r.spans, limits),
    }
}

/// Parses, resolves and plans a case file's text: what `hst check` does. The refusals come as
/// located diagnostics, after any of the resolution's.
pub fn load_planned(source: &str, limits: &Limits) -> Result<(crate::case::Loaded, Plan), Vec<Diagnostic>> {
    let mut loaded = crate::case::load_any(source)?;
    let plan = plan(&mut loaded, limits);
    if plan.refusals.is_empty() {
        return Ok((loaded, plan));
    }
    let mut diags: Vec<Diagnostic> = plan.refusals.iter().map(|r| r.diagnostic(loaded.spans())).collect();
    diags.sort_by_key(Diagnostic::offset);
    Err(diags)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The deck's own band, known at `run`: a band of 60 Hz needs dt ≤ 1/1200 s. The small
    /// bridge's receptance writes `dt = 1 ms`: refused at its line; its passage and sweep take
    /// the default 1 ms: replaced by 0.5 ms, and said so. A modal cutoff below the band is refused.
    #[test]
    fn the_decks_own_band_refines_defaults_and_refuses_written_steps() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cases/small-bridge.hst");
        let text = std::fs::read_to_string(path).unwrap();
        let r = crate::case::load(&text).unwrap();
        let mut case = r.case.clone();
        let plan = plan_deck_band(&mut case, &r.spans, 60.0);
        assert_eq!(plan.refusals.len(), 1, "{plan:?}");
        let refusal = &plan.refusals[0];
        assert_eq!(refusal.key, Some("dt"));
        let span = refusal.span(&r.spans);
        assert_eq!(&text[span], "1 ms");
        assert!(refusal.help.contains("0.5 ms"), "{}", refusal.help);
        let dts: Vec<f64> = case
            .analyses
            .iter()
            .filter_map(|a| match a {
                Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => Some(options.dt),
                _ => None,
            })
            .collect();
        assert_eq!(dts, [0.5e-3, 0.5e-3]);
        assert_eq!(plan.defaults.len(), 2, "{:?}", plan.defaults);
        // The band of 30 Hz leaves everything as it is.
        let mut same = r.case.clone();
        let plan = plan_deck_band(&mut same, &r.spans, 30.0);
        assert!(plan.refusals.is_empty() && plan.defaults.is_empty());
        assert_eq!(same, r.case);
        // A cutoff below the band: the sweep's modal path at 100 Hz under a band of 120 Hz.
        let mut high = r.case.clone();
        let plan = plan_deck_band(&mut high, &r.spans, 120.0);
        assert!(plan.refusals.iter().any(|x| x.key == Some("modal_cutoff")), "{plan:?}");
    }

    /// The time and memory constants are calibrated on the paper's bridge: its estimated DOFs
    /// are `DECK_REFERENCE_DOFS` (within 1 DOF), so the estimate of its model is the 1.40 GB
    /// measured. Changing `model_size` shows here, and the constants are measured again.
    #[test]
    fn calibrated_on_the_paper_bridge() {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper-12m.hst")).unwrap();
        let case = crate::case::load(&text).unwrap().case;
        let (_, dofs) = model_size(&case);
        assert!((dofs - DECK_REFERENCE_DOFS).abs() < 1.0, "{dofs}");
    }

    #[test]
    fn round_down_to_one_two_five() {
        assert_eq!(round_down(1.0e-3), 1.0e-3);
        assert_eq!(round_down(1.11e-3), 1.0e-3);
        assert!((round_down(0.83e-3) - 0.5e-3).abs() < 1e-15);
        assert!((round_down(4.9) - 2.0).abs() < 1e-15);
        assert!((round_down(7.0) - 5.0).abs() < 1e-15);
        for x in [1e-9, 3.3e-7, 0.7, 12.0, 1e5] {
            let r = round_down(x);
            assert!(r <= x && r > 0.19 * x, "{x} → {r}");
        }
    }

    /// The derivation of the band rule: at 20 steps a period the average-acceleration scheme's
    /// period error (ωΔt)²/12 is 0.82 % and a sampled peak's 1 − cos(π/20) is 1.2 %.
    #[test]
    fn twenty_steps_a_period_bound_the_errors() {
        let w_dt = std::f64::consts::TAU / STEPS_PER_PERIOD;
        assert!((w_dt * w_dt / 12.0 - 0.0082).abs() < 1e-4);
        assert!((1.0 - (std::f64::consts::PI / STEPS_PER_PERIOD).cos() - 0.0123).abs() < 1e-4);
    }

    /// The derivation of the elements rule: 4 Euler-Bernoulli elements a half wave give each
    /// counted mode of a simply supported span within 0.05 % of the closed form j² f1.
    #[test]
    fn four_elements_per_half_wave() {
        let (l, m, ei): (f64, f64, f64) = (15.0, 15e3, 7.69e9);
        let f1 = std::f64::consts::PI / (2.0 * l * l) * (ei / m).sqrt();
        for j in 1..=5usize {
            let n = ELEMENTS_PER_HALF_WAVE * j;
            let b = crate::eurocode::fe_beam::FeBeam::new(&[l], m, ei, n).unwrap();
            let f = b.modes(j).unwrap().frequencies();
            let err = f[j - 1] / ((j * j) as f64 * f1) - 1.0;
            assert!(err.abs() < 5e-4, "mode {j} on {n} elements: {err:e}");
        }
    }

    /// A slip of value or unit in an abutment is refused at its key with the admissible range,
    /// before any model is built: a wall 1e-9 m high (elements 1e9 times longer than high), a
    /// footing 2 mm thick (500 times), and a footing 1e6 m long (a model of 1e8 nodes, pointed at
    /// the footing, not at the mesh). At the limit of 100 a part is admitted.
    #[test]
    fn abutment_slips_are_refused_at_their_key() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/small-fixed.hst");
        let text = std::fs::read_to_string(path).unwrap();
        let limits = Limits { max_memory: 16e9 };
        let refused = |from: &str, to: &str| {
            assert!(text.contains(from), "{from}");
            let edited = text.replace(from, to);
            let diags = load_planned(&edited, &limits).err().unwrap_or_default();
            let at = edited.find(to).unwrap() + to.find('=').unwrap() + 2;
            (diags, at)
        };
        for (from, to, needle) in [
            (
                "wall_height = 2 m",
                "wall_height = 1e-9 m",
                "1000000000 times longer than high",
            ),
            (
                "footing_thickness = 1 m",
                "footing_thickness = 2 mm",
                "500 times longer than thick",
            ),
            (
                "footing_length = 3 m",
                "footing_length = 1e6 m",
                "`footing_length` is 1000000 m",
            ),
        ] {
            let (diags, at) = refused(from, to);
            assert_eq!(diags.len(), 1, "{to}: {diags:?}");
            assert!(diags[0].message.contains(needle), "{}", diags[0].message);
            assert_eq!(diags[0].offset(), at, "{to}: {}", diags[0].message);
        }
        // abutment_size = 1 m: a 1 cm footing is at the limit, and admitted.
        let (diags, _) = refused("footing_thickness = 1 m", "footing_thickness = 1 cm");
        assert!(diags.is_empty(), "{diags:?}");
    }
}
