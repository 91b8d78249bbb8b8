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

/// The time-stepping settings of one analysis, as the plan sees them.
struct Stepping {
    index: usize,
    label: String,
    /// The speeds, m/s.
    speeds: Vec<f64>,
    /// Speed key for messages (`speeds`, `line_speed`).
    speed_key: &'static str,
    dt: f64,
    dt_given: bool,
    free: f64,
    solver: SolverChoice,
    /// Lengths of the trains, m.
    trains: Vec<f64>,
    /// Values recorded per step of one passage (for its memory).
    per_step: usize,
    /// Whether it runs on the soil too.
    soil: bool,
}

/// What the model a case runs on resolves.
struct Model {
    /// The band's upper frequency, or its lower bound (the deck at check time), Hz.
    band: f64,
    /// Whether `band` is the model's own (a beam) or only the bound of 30 Hz.
    band_known: bool,
    /// The shortest element or sleeper bay a wheel crosses, m; None on the beam's modal path.
    element: Option<f64>,
    /// The length a train crosses before the free vibration, m (the model's track).
    length: f64,
    /// Bytes the model holds while passages run.
    memory: f64,
    /// The word for the element in messages.
    element_word: &'static str,
    /// Seconds of one step on one core.
    step_seconds: f64,
}

/// Plans a resolved case of either kind, replacing inadmissible defaults in it.
pub fn plan(loaded: &mut crate::case::Loaded, limits: &Limits) -> Plan {
    match loaded {
        crate::case::Loaded::Deck(r) => plan_deck(&mut r.case, &r.spans, limits),
        crate::case::Loaded::Beam(r) => plan_beam(&mut r.case, &r.spans, limits),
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
    let spans = match &loaded {
        crate::case::Loaded::Deck(r) => &r.spans,
        crate::case::Loaded::Beam(r) => &r.spans,
    };
    let mut diags: Vec<Diagnostic> = plan.refusals.iter().map(|r| r.diagnostic(spans)).collect();
    diags.sort_by_key(Diagnostic::offset);
    Err(diags)
}

/// Plans a beam case, replacing inadmissible defaults in `case`.
pub fn plan_beam(case: &mut BeamCase, spans: &Spans, limits: &Limits) -> Plan {
    let mut plan = Plan::default();
    let beam = case.beam.clone();
    let span_min = beam.spans.iter().fold(f64::INFINITY, |m, &l| m.min(l));
    // The frequencies: closed form for one span (f_j = j² f1), the FE modes for several.
    let frequencies: Vec<f64> = match beam.spans.as_slice() {
        [l] => {
            let f1 = std::f64::consts::PI / (2.0 * l * l) * (beam.ei / beam.mass_per_length).sqrt();
            (1..=64).map(|j| (j * j) as f64 * f1).collect()
        }
        _ => match crate::eurocode::fe_beam::FeBeam::new(
            &beam.spans,
            beam.mass_per_length,
            beam.ei,
            beam.elements_per_span,
        )
        .and_then(|b| b.modes(usize::MAX))
        {
            Ok(m) => m.frequencies(),
            Err(_) => Vec::new(),
        },
    };
    let Some(&f1) = frequencies.first() else {
        return plan;
    };
    let f3 = frequencies.get(2).copied().unwrap_or(f64::INFINITY);
    let band = counted_frequency(f1, if f3.is_finite() { f3 } else { 0.0 });
    let counted = frequencies.iter().filter(|&&f| f <= band * (1.0 + 1e-9)).count().max(1);
    // Half waves of the highest counted mode on one span: on one span its index; on several,
    // the counted modes shared out over the spans (each span's j-th group of modes has j half
    // waves in it).
    let half_waves = counted.div_ceil(beam.spans.len());
    let needed = ELEMENTS_PER_HALF_WAVE * half_waves;
    let fe_used = beam.spans.len() > 1
        || case.analyses.iter().any(|a| match a {
            Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => options.solver == SolverChoice::Full,
            Analysis::Eurocode(c) => c.solver == SolverChoice::Full,
            _ => false,
        });
    if fe_used && beam.elements_per_span < needed {
        let given = spans.block("beam", 0).is_some_and(|b| b.given("elements"));
        if given {
            plan.refusals.push(Refusal::resolution(
                Place::Block("beam"),
                "elements",
                format!(
                    "{} elements a span cannot resolve the counted modes: the band max(30 Hz, 1.5 f1, f3) = {band:.1} Hz \
                     holds {counted} modes, {half_waves} half waves on a span, and each needs {ELEMENTS_PER_HALF_WAVE} elements",
                    beam.elements_per_span
                ),
                "too few elements",
                format!("write `elements = {needed}` or more"),
            ));
        } else {
            plan.defaults.push(format!(
                "beam.elements = {needed} (the default 20 a span is too few for {half_waves} half waves of the band's \
                 highest mode: {ELEMENTS_PER_HALF_WAVE} a half wave)"
            ));
            case.beam.elements_per_span = needed;
        }
    }
    let elements = case.beam.elements_per_span as f64;
    let dofs = 2.0 * (elements * beam.spans.len() as f64 + 1.0);
    let length: f64 = case.beam.spans.iter().sum();
    let train = case.train.clone();
    for (index, analysis) in case.analyses.iter_mut().enumerate() {
        let Some(mut s) = stepping(index, analysis, train.as_ref(), &mut plan, spans) else {
            continue;
        };
        let model = Model {
            band,
            band_known: true,
            element: (s.solver == SolverChoice::Full).then_some(span_min / elements),
            length,
            // The FE path's dense matrices (K, M, C and the factor); the modal path's modes.
            memory: 4.0 * 8.0 * dofs * dofs,
            element_word: "element",
            // The FE path's dense Newmark step grows with the square of the DOFs (42 for 20
            // elements, about the modal path's cost there).
            step_seconds: match s.solver {
                SolverChoice::Modal => BEAM_MODAL_STEP,
                SolverChoice::Full => BEAM_MODAL_STEP * (dofs / 42.0).powi(2),
            },
        };
        if let Some(dt) = resolve_stepping(&mut s, &model, &mut plan, limits) {
            set_dt(analysis, dt);
        }
    }
    plan
}

/// Plans a 3D deck case at check time (the band's lower bound), replacing inadmissible defaults.
pub fn plan_deck(case: &mut Case, spans: &Spans, limits: &Limits) -> Plan {
    let mut plan = Plan::default();
    let (nodes, dofs) = model_size(case);
    if !(nodes <= MAX_NODES) {
        plan.refusals.push(Refusal::budget(
            Place::Block("bridge.mesh"),
            Some(mesh_driver(case)),
            format!(
                "the mesh would have about {nodes:.3e} nodes, more than the {MAX_NODES:.0e} this machine can factorise"
            ),
            "mesh too fine",
            "coarsen the mesh: larger `element_size` and `across`, fewer layers".into(),
        ));
        return plan;
    }
    let model_memory = dofs * MEMORY_PER_ESTIMATED_DOF;
    soil_rules(case, spans, limits, &mut plan);
    let element = case.bridge.mesh.element_size.min(case.track.sleeper.spacing);
    let length = case.bridge.span + 2.0 * case.track.approach;
    let train = case.train.clone();
    for (index, analysis) in case.analyses.iter_mut().enumerate() {
        match analysis {
            Analysis::Modes { label, count, .. } => {
                // Subspace iteration on 2p vectors, a few blocks of them.
                let memory = model_memory + 6.0 * 8.0 * dofs * 2.0 * (*count as f64);
                if memory > limits.max_memory {
                    plan.refusals.push(Refusal::budget(
                        Place::Analysis(index),
                        Some("count"),
                        format!(
                            "{count} modes of a model of up to about {dofs:.0} DOFs need about {}, more than --max-memory ({})",
                            bytes_text(memory),
                            bytes_text(limits.max_memory)
                        ),
                        "too many modes",
                        "ask for fewer modes (the lowest dozens are what the analyses use), or raise --max-memory".into(),
                    ));
                } else if (*count as f64) > dofs {
                    plan.refusals.push(Refusal::budget(
                        Place::Analysis(index),
                        Some("count"),
                        format!("{count} modes are more than the model's degrees of freedom (at most about {dofs:.0})"),
                        "more modes than DOFs",
                        "ask for fewer modes".into(),
                    ));
                }
                plan.estimates.push(Estimate {
                    label: label.clone(),
                    passages: 0,
                    steps: 0.0,
                    longest: 0.0,
                    memory,
                    passage_memory: 0.0,
                    seconds: 0.0,
                    soil: false,
                    soil_counted: false,
                });
            }
            Analysis::Receptance {
                label,
                pulse,
                duration,
                dt,
                soil,
                ..
            } => {
                let block = spans.analysis(index);
                let dt_given = block.is_some_and(|b| b.given("dt"));
                let mut admissible = 1.0 / (STEPS_PER_PERIOD * LOWEST_BAND);
                let whole = (*pulse / *dt - (*pulse / *dt).round()).abs() < 1e-6;
                let pulse_steps = if whole { STEPS_PER_PULSE } else { STEPS_PER_UNEVEN_PULSE };
                let reason_pulse = *pulse / pulse_steps < admissible;
                admissible = admissible.min(*pulse / pulse_steps);
                if *dt > admissible * (1.0 + 1e-9) {
                    let reason = if reason_pulse {
                        format!(
                            "the pulse of {} needs at least {pulse_steps:.0} steps{}",
                            seconds_text(*pulse),
                            if whole {
                                ""
                            } else {
                                " when it is not a whole number of steps"
                            }
                        )
                    } else {
                        format!("the band up to at least {LOWEST_BAND} Hz needs {STEPS_PER_PERIOD:.0} steps a period")
                    };
                    if dt_given {
                        plan.refusals
                            .push(Refusal::coarse_step(index, *dt, admissible, &reason));
                    } else {
                        let new = round_down(admissible);
                        // A whole number of steps in the pulse if it can be.
                        let k = (*pulse / new).ceil();
                        let new = *pulse / k;
                        plan.defaults
                            .push(format!("{label}: dt = {} ({reason})", seconds_text(new)));
                        *dt = new;
                    }
                }
                if *duration < *pulse + 10.0 * *dt {
                    plan.refusals.push(Refusal::resolution(
                        Place::Analysis(index),
                        "duration",
                        format!(
                            "duration = {} leaves no free vibration after the pulse of {}: the frequency and damping \
                             are identified from it",
                            seconds_text(*duration),
                            seconds_text(*pulse)
                        ),
                        "too short",
                        format!(
                            "write `duration = {}` or more (1 s by default)",
                            seconds_text(*pulse + 10.0 * *dt)
                        ),
                    ));
                }
                let steps = *duration / *dt;
                if steps > MAX_PASSAGE_STEPS {
                    plan.refusals.push(Refusal::budget(
                        Place::Analysis(index),
                        Some("duration"),
                        format!(
                            "{steps:.3e} time steps (duration {} / dt {}) are more than the {MAX_PASSAGE_STEPS:.0e} a history may have",
                            seconds_text(*duration),
                            seconds_text(*dt)
                        ),
                        "too many steps",
                        "shorten `duration` or lengthen `dt`".into(),
                    ));
                }
                plan.estimates.push(Estimate {
                    label: label.clone(),
                    passages: 1,
                    steps,
                    longest: steps,
                    memory: model_memory + steps * 8.0 * 8.0,
                    passage_memory: steps * 8.0 * 8.0,
                    seconds: steps * DECK_FULL_STEP * dofs / DECK_REFERENCE_DOFS,
                    soil: *soil != crate::case::SoilSetting::Off,
                    soil_counted: false,
                });
            }
            _ => {
                let Some(mut s) = stepping(index, analysis, train.as_ref(), &mut plan, spans) else {
                    continue;
                };
                let model = Model {
                    band: LOWEST_BAND,
                    band_known: false,
                    element: Some(element),
                    length,
                    memory: model_memory,
                    element_word: "rail element or sleeper bay",
                    step_seconds: match s.solver {
                        SolverChoice::Modal => DECK_MODAL_STEP,
                        SolverChoice::Full => DECK_FULL_STEP * dofs / DECK_REFERENCE_DOFS,
                    },
                };
                if let Some(cutoff) = modal_cutoff_of(analysis)
                    && cutoff < LOWEST_BAND
                {
                    let what = format!("the band the acceleration is counted in (at least {LOWEST_BAND} Hz)");
                    plan.refusals
                        .push(Refusal::cutoff_below(index, cutoff, LOWEST_BAND, &what));
                }
                if let Some(dt) = resolve_stepping(&mut s, &model, &mut plan, limits) {
                    set_dt(analysis, dt);
                }
            }
        }
    }
    soil_storage(case, limits, &mut plan);
    plan
}

/// Boundary elements a Rayleigh wavelength at the band's upper frequency (at least).
pub const ELEMENTS_PER_WAVELENGTH: f64 = 4.0;

/// The soil's rules, for a case whose analyses stand on it: the element against the Rayleigh
/// wavelength at the band's lower bound (30 Hz: a quadratic element spans a quarter wavelength,
/// 8 node intervals a wavelength), and a lower bound of the lag matrices' memory from the nodes
/// round one footing (18 entries a node pair, at least one lag), so a mesh far too fine is
/// refused before it is made.
fn soil_rules(case: &mut Case, spans: &Spans, limits: &Limits, plan: &mut Plan) {
    let on_soil = case.analyses.iter().any(|a| match a {
        Analysis::Modes { soil, .. } | Analysis::Receptance { soil, .. } => *soil != crate::case::SoilSetting::Off,
        Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => {
            options.soil != crate::case::SoilSetting::Off
        }
        Analysis::Eurocode(_) => false,
    });
    let Some(soil) = case.soil.as_mut() else { return };
    if !on_soil {
        return;
    }
    let rayleigh = crate::case::derived::rayleigh_speed(soil.cs, soil.cp);
    let admissible = rayleigh / (ELEMENTS_PER_WAVELENGTH * LOWEST_BAND);
    let given = spans.block("soil.mesh", 0).is_some_and(|b| b.given("element_size"));
    if soil.element_size > admissible * (1.0 + 1e-9) {
        let reason = format!(
            "the Rayleigh wave ({rayleigh:.0} m/s) is {:.2} m long at {LOWEST_BAND} Hz, and a wavelength needs              {ELEMENTS_PER_WAVELENGTH:.0} elements",
            rayleigh / LOWEST_BAND
        );
        if given {
            plan.refusals.push(Refusal::resolution(
                Place::Block("soil.mesh"),
                "element_size",
                format!(
                    "element_size = {} m is too coarse for this soil: {reason}",
                    soil.element_size
                ),
                "too coarse",
                format!("write `element_size = {:.2} m` or less", admissible),
            ));
            return;
        }
        let new = round_down(admissible);
        plan.defaults
            .push(format!("soil.mesh.element_size = {new} m ({reason})"));
        soil.element_size = new;
    }
    // Nodes of one footprint's patch of 9-node elements (footing and free surface round it): a
    // lower bound of the mesh's, which holds two.
    let a = &case.bridge.abutment;
    let h = soil.element_size;
    let side = |l: f64| 2.0 * ((l + 2.0 * soil.extent) / h).ceil() + 1.0;
    let patch = side(a.footing_length) * side(a.width);
    let at_least = 8.0 * 18.0 * patch * patch;
    let refuse = |plan: &mut Plan, bytes: f64, how: &str, why: String| {
        plan.refusals.push(Refusal::budget(
            Place::Block("soil.mesh"),
            Some("element_size"),
            format!(
                "the soil's lag matrices and their assembly would need {how} {}{why}, more than --max-memory ({})",
                bytes_text(bytes),
                bytes_text(limits.max_memory)
            ),
            "too fine for this machine",
            "larger `element_size` or a smaller `extent` (the storage grows nearly like the fifth power of 1/size), or raise --max-memory".into(),
        ));
    };
    if !(at_least <= limits.max_memory) {
        refuse(
            plan,
            at_least,
            "at least",
            format!(" ({patch:.3e} nodes round each footing)"),
        );
    }
}

/// Peak memory of a run on the soil beyond the model, over its lag matrices' bytes: while they
/// are assembled each collocation row is built and copied once (`bem::marching::assemble_lags`).
/// BENCHMARKS.md measured peaks of 1.8 to 3.3 times the lag matrices with the model (1.4 GB)
/// included; 2 × the lags + the model is above all four.
const SOIL_PEAK_FACTOR: f64 = 2.0;
/// Bytes of lag matrices one core reads a second in the history sum (BENCHMARKS.md: 10 GB/s).
const SOIL_BYTES_PER_SECOND: f64 = 1e10;
/// Seconds of assembly a byte of lag matrices on one core (BENCHMARKS.md: the paper's soil, 1.46
/// GB, in about 100 s on two cores with its model).
const SOIL_ASSEMBLY_SECONDS_PER_BYTE: f64 = 1.4e-7;
/// Lags a node pair holds on average beyond which the step, not the mesh, drives the storage.
const MANY_LAGS: f64 = 1000.0;

/// The soil's storage at the step of each analysis on it: the boundary-element mesh is made from
/// the footings' footprints (`bridge::model::footprints`, what the built model's footings give)
/// and its lag matrices counted (`bem::marching::estimated_entries`, within 10 % of the
/// assembly's); the memory and time of the analysis include them, and an analysis whose storage
/// exceeds --max-memory is refused, naming what drives it: the analysis's step if it is finer
/// than the soil's own, C_p if a pair holds more than `MANY_LAGS` lags, else the element size.
fn soil_storage(case: &Case, limits: &Limits, plan: &mut Plan) {
    use crate::case::SoilSetting::Off;
    let Some(soil) = case.soil.as_ref() else { return };
    if plan.refusals.iter().any(|r| r.place == Place::Block("soil.mesh")) {
        return;
    }
    // (analysis, its step, whether it marches the boundary elements every step)
    let on_soil: Vec<(usize, f64, bool)> = case
        .analyses
        .iter()
        .enumerate()
        .filter_map(|(i, a)| match a {
            // The receptance `modes` runs on the soil (`analysis::modes_on_soil`).
            Analysis::Modes { soil, .. } if *soil != Off => Some((i, 1e-3, true)),
            Analysis::Receptance { soil, dt, .. } if *soil != Off => Some((i, *dt, true)),
            Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } if options.soil != Off => {
                Some((i, options.dt, options.solver == SolverChoice::Full))
            }
            _ => None,
        })
        .collect();
    if on_soil.is_empty() {
        return;
    }
    let footprints = crate::bridge::model::footprints(&case.bridge);
    let mesh = crate::bem::element::surface_mesh(0.0, &footprints, &[], soil.extent, soil.element_size);
    let medium = crate::bem::kernels::Medium {
        cs: soil.cs,
        cp: soil.cp,
        rho: soil.rho,
    };
    let own = soil.beta * soil.element_size / soil.cp;
    let nodes = mesh.nodes.len() as f64;
    let mut noted = Vec::new();
    for (index, dt, marching) in on_soil {
        let step = crate::analysis::soil::coupled_step(soil, dt);
        let bytes = 8.0 * crate::bem::marching::estimated_entries(&mesh, &medium, step);
        let lags = bytes / (8.0 * 18.0 * nodes * nodes);
        if !noted.contains(&step.to_bits()) {
            noted.push(step.to_bits());
            plan.notes.push(format!(
                "soil: {} boundary nodes, step {}, about {lags:.0} lags a node pair: lag matrices about {}",
                mesh.nodes.len(),
                seconds_text(step),
                bytes_text(bytes)
            ));
        }
        let label = case.analyses[index].label();
        let Some(e) = plan.estimates.iter_mut().find(|e| e.label == label) else {
            continue;
        };
        e.memory += SOIL_PEAK_FACTOR * bytes;
        // The assembly, then every coupled step's history sum: each step of the full path, or
        // the reduced path's step response of the footings (at most `Settings::max_steps`).
        let coupled_steps = if marching {
            e.steps.max(1000.0) * (dt / step)
        } else {
            crate::analysis::footings::Settings::default().max_steps as f64
        };
        e.seconds += bytes * SOIL_ASSEMBLY_SECONDS_PER_BYTE + coupled_steps * bytes / SOIL_BYTES_PER_SECOND;
        e.soil_counted = true;
        if e.memory <= limits.max_memory {
            continue;
        }
        let need = format!(
            "{label} on the soil would need about {} ({} of lag matrices: {} boundary nodes, {lags:.0} lags a pair at the step {}), more than --max-memory ({})",
            bytes_text(e.memory),
            bytes_text(bytes),
            mesh.nodes.len(),
            seconds_text(step),
            bytes_text(limits.max_memory)
        );
        let refusal = if dt < own {
            Refusal::budget(
                Place::Analysis(index),
                Some("dt"),
                need,
                "step finer than the soil needs",
                format!(
                    "the soil's own step is β·h/C_p = {}: a coarser `dt` (down to it) keeps fewer lags",
                    seconds_text(own)
                ),
            )
        } else if lags > MANY_LAGS {
            Refusal::budget(
                Place::Block("soil"),
                Some("cp"),
                need,
                "too fast for this mesh",
                format!(
                    "the step β·h/C_p = {} is so short that the waves take about {lags:.0} steps between two nodes: is C_p = {} m/s right (ν = {:.3})?",
                    seconds_text(own),
                    soil.cp,
                    crate::case::derived::poisson_from_speeds(soil.cs, soil.cp)
                ),
            )
        } else {
            Refusal::budget(
                Place::Block("soil.mesh"),
                Some("element_size"),
                need,
                "too fine for this machine",
                "larger `element_size` or a smaller `extent` (the storage grows nearly like the fifth power of 1/size), or raise --max-memory".into(),
            )
        };
        // One refusal a value: every analysis on the soil shares its storage.
        if !plan
            .refusals
            .iter()
            .any(|r| r.place == refusal.place && r.key == refusal.key)
        {
            plan.refusals.push(refusal);
        }
    }
}

/// The rules the deck's own band sets once its modes are known (`run`): the step and the modal
/// cutoff against f_c (Hz). Defaults are refined as at check time; refusals are returned.
pub fn plan_deck_band(case: &mut Case, spans: &Spans, band: f64) -> Plan {
    let mut plan = Plan::default();
    let admissible = 1.0 / (STEPS_PER_PERIOD * band);
    for (index, analysis) in case.analyses.iter_mut().enumerate() {
        let given = spans.analysis(index).is_some_and(|b| b.given("dt"));
        let label = analysis.label().to_string();
        let (dt, cutoff) = match analysis {
            Analysis::Receptance { dt, .. } => (dt, None),
            Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => {
                let cutoff = (options.solver == SolverChoice::Modal).then_some(options.modal_cutoff);
                (&mut options.dt, cutoff)
            }
            Analysis::Eurocode(c) => {
                let cutoff = (c.solver == SolverChoice::Modal).then_some(c.modal_cutoff);
                (&mut c.dt, cutoff)
            }
            Analysis::Modes { .. } => continue,
        };
        if let Some(cutoff) = cutoff
            && cutoff < band
        {
            let what = format!("this bridge's band max(30 Hz, 1.5 f1, f3) = {band:.1} Hz");
            plan.refusals.push(Refusal::cutoff_below(index, cutoff, band, &what));
        }
        if *dt > admissible * (1.0 + 1e-9) {
            let reason = format!(
                "this bridge's band max(30 Hz, 1.5 f1, f3) = {band:.1} Hz needs {STEPS_PER_PERIOD:.0} steps a period"
            );
            if given {
                plan.refusals
                    .push(Refusal::coarse_step(index, *dt, admissible, &reason));
            } else {
                let new = round_down(admissible);
                plan.defaults
                    .push(format!("{label}: dt = {} ({reason})", seconds_text(new)));
                *dt = new;
            }
        }
    }
    plan
}

/// The modal cutoff of an analysis on the deck's reduced path (Hz), None on the full path.
fn modal_cutoff_of(a: &Analysis) -> Option<f64> {
    let (solver, cutoff) = match a {
        Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => (options.solver, options.modal_cutoff),
        Analysis::Eurocode(c) => (c.solver, c.modal_cutoff),
        _ => return None,
    };
    (solver == SolverChoice::Modal).then_some(cutoff)
}

fn set_dt(a: &mut Analysis, dt: f64) {
    match a {
        Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => options.dt = dt,
        Analysis::Eurocode(c) => c.dt = dt,
        Analysis::Receptance { dt: d, .. } => *d = dt,
        Analysis::Modes { .. } => {}
    }
}

/// The time-stepping settings of a passage, sweep or eurocode analysis (None for the others).
fn stepping(
    index: usize,
    analysis: &Analysis,
    train: Option<&crate::case::TrainSpec>,
    plan: &mut Plan,
    spans: &Spans,
) -> Option<Stepping> {
    let dt_given = spans.analysis(index).is_some_and(|b| b.given("dt"));
    let length_of = |t: &Train| t.axle_span();
    match analysis {
        Analysis::Passage { label, options, .. } | Analysis::Sweep { label, options, .. } => {
            let speeds = match analysis {
                Analysis::Sweep { speeds, .. } => sweep_speeds(*speeds),
                Analysis::Passage { speeds, .. } => speeds.clone(),
                _ => Vec::new(),
            };
            let (trains, per_step) = match train.map(crate::train::build) {
                Some(Ok(t)) => (
                    vec![length_of(&t)],
                    1 + 3 * options.points.len() + 2 * t.axles.len() + 4 * (t.axles.len() + 4),
                ),
                _ => (Vec::new(), 1 + 3 * options.points.len()),
            };
            Some(Stepping {
                index,
                label: label.clone(),
                speeds,
                speed_key: "speeds",
                dt: options.dt,
                dt_given,
                free: options.free_vibration,
                solver: options.solver,
                trains,
                per_step,
                soil: options.soil != crate::case::SoilSetting::Off,
            })
        }
        Analysis::Eurocode(c) => {
            let check: &EurocodeCheck = c;
            if !(check.from <= 1.2 * check.line_speed) {
                plan.refusals.push(Refusal::resolution(
                    Place::Analysis(index),
                    "from",
                    format!(
                        "from = {} m/s is above 1.2 × line_speed = {:.2} m/s: the check has no speeds",
                        check.from,
                        1.2 * check.line_speed
                    ),
                    "above the range",
                    "lower `from` (40 m/s by default) or raise `line_speed`".into(),
                ));
                return None;
            }
            let trains = super::eurocode::trains(train, &check.trains).ok()?;
            let lengths: Vec<f64> = trains.iter().map(|(t, _)| length_of(t)).collect();
            // The speeds before the refinement round f1·D/i (a few more a train).
            let count = ((1.2 * check.line_speed - check.from) / check.step + 1e-9).floor() + 2.0;
            if !(count <= 1e6) {
                plan.refusals.push(Refusal::budget(
                    Place::Analysis(index),
                    Some(if check.line_speed > 200.0 {
                        "line_speed"
                    } else {
                        "speed_step"
                    }),
                    format!(
                        "the check would run {count:.3e} speeds ({} to {} m/s every {} m/s) for each train",
                        check.from,
                        1.2 * check.line_speed,
                        check.step
                    ),
                    "too many speeds",
                    "a line speed of a railway (at most a few hundred km/h) and a `speed_step` of about 2.5 m/s".into(),
                ));
                return None;
            }
            let speeds = crate::eurocode::check_speeds(check.from, check.line_speed, check.step, 1, &[], &[]);
            let per_step = 1 + 2 * check.points.len();
            Some(Stepping {
                index,
                label: check.label.clone(),
                speeds,
                speed_key: "line_speed",
                dt: check.dt,
                dt_given,
                free: check.free_vibration,
                solver: check.solver,
                trains: lengths,
                per_step,
                soil: false,
            })
        }
        _ => None,
    }
}

/// Applies the band and crossing rules and the budgets to one analysis; the dt to use if a
/// default was replaced.
fn resolve_stepping(s: &mut Stepping, model: &Model, plan: &mut Plan, limits: &Limits) -> Option<f64> {
    let v_max = s.speeds.iter().fold(0.0f64, |m, &v| m.max(v));
    let v_min = s.speeds.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    let place = Place::Analysis(s.index);
    let mut admissible = 1.0 / (STEPS_PER_PERIOD * model.band);
    let mut reason = if model.band_known {
        format!(
            "the band max(30 Hz, 1.5 f1, f3) = {:.1} Hz needs {STEPS_PER_PERIOD:.0} steps a period",
            model.band
        )
    } else {
        format!("the band up to at least {LOWEST_BAND} Hz needs {STEPS_PER_PERIOD:.0} steps a period")
    };
    if let Some(l) = model.element {
        let crossing = l / (STEPS_PER_CROSSING * v_max);
        if crossing < admissible {
            admissible = crossing;
            reason = format!(
                "a wheel at {v_max} m/s crosses a {} of {l:.3} m in {}, which needs {STEPS_PER_CROSSING:.0} steps",
                model.element_word,
                seconds_text(l / v_max)
            );
        }
    }
    let mut replaced = None;
    let crossing_rules = model
        .element
        .is_some_and(|l| l / (STEPS_PER_CROSSING * v_max) <= admissible * (1.0 + 1e-12));
    if s.dt > admissible * (1.0 + 1e-9) {
        if s.dt_given {
            plan.refusals.push(Refusal::resolution(
                place.clone(),
                "dt",
                format!(
                    "dt = {} is too coarse for `analysis {}`: {reason}",
                    seconds_text(s.dt),
                    s.label
                ),
                "too coarse",
                format!("write `dt = {}` or less", seconds_text(round_down(admissible))),
            ));
            return None;
        }
        let new = round_down(admissible);
        plan.defaults
            .push(format!("{}: dt = {} ({reason})", s.label, seconds_text(new)));
        s.dt = new;
        replaced = Some(new);
    }
    // Budgets: steps of the longest passage and of all of them, and memory.
    let longest_train = s.trains.iter().fold(0.0f64, |m, &l| m.max(l));
    let crossing_time = (model.length + longest_train) / v_min;
    let longest = (crossing_time + s.free) / s.dt;
    let mut total = 0.0;
    for &l in &s.trains {
        for &v in &s.speeds {
            total += ((model.length + l) / v + s.free) / s.dt;
        }
    }
    let passages = s.speeds.len() * s.trains.len().max(1);
    let threads = rayon::current_num_threads() as f64;
    let passage_memory = longest * 8.0 * s.per_step as f64;
    let memory = model.memory + passage_memory * threads.min(passages as f64);
    plan.estimates.push(Estimate {
        label: s.label.clone(),
        passages,
        steps: total,
        longest,
        memory: model.memory + passage_memory,
        passage_memory,
        seconds: total * model.step_seconds,
        soil: s.soil,
        soil_counted: false,
    });
    // The value that drives the cost: the free vibration, the slowest speed, the train's length
    // or the step.
    let driver = || -> (Option<&'static str>, String) {
        if s.free > crossing_time {
            (
                Some("free_vibration"),
                format!("free_vibration = {}", seconds_text(s.free)),
            )
        } else if longest_train > 10.0 * model.length.max(400.0) {
            (None, format!("a train {longest_train:.3e} m long"))
        } else if v_min < 10.0 {
            (Some(s.speed_key), format!("the speed {v_min} m/s"))
        } else if replaced.is_some() && crossing_rules {
            (
                Some(s.speed_key),
                format!("dt = {}, which the speed {v_max} m/s asks for", seconds_text(s.dt)),
            )
        } else {
            (Some("dt"), format!("dt = {}", seconds_text(s.dt)))
        }
    };
    if !(longest <= MAX_PASSAGE_STEPS) {
        let (key, what) = driver();
        plan.refusals.push(Refusal::budget(
            place,
            key,
            format!(
                "one passage would take {longest:.3e} time steps ({what}), more than the {MAX_PASSAGE_STEPS:.0e} a passage may have"
            ),
            "too many steps",
            "shorten the free vibration, raise the lowest speed, shorten the train or lengthen dt".into(),
        ));
    } else if !(total <= MAX_ANALYSIS_STEPS) {
        plan.refusals.push(Refusal::budget(
            place,
            Some(s.speed_key),
            format!(
                "the analysis would take {total:.3e} time steps in {passages} passages, more than the {MAX_ANALYSIS_STEPS:.0e} an analysis may have"
            ),
            "too many steps",
            "fewer speeds (a larger step or a narrower range) or fewer trains".into(),
        ));
    } else if !(memory <= limits.max_memory) {
        let (key, what) = driver();
        plan.refusals.push(Refusal::budget(
            place,
            key,
            format!(
                "the analysis would need about {} ({what}), more than --max-memory ({})",
                bytes_text(memory),
                bytes_text(limits.max_memory)
            ),
            "too much memory",
            "shorten the passages or raise --max-memory".into(),
        ));
    }
    replaced
}

/// Nodes and DOFs of the 3D model, estimated from its mesh before it is built (an upper bound
/// of the structured grid: lines along at the element size and at every sleeper, lines across
/// at the division and at every beam face, the layers of slab, beams and ballast).
pub fn model_size(case: &Case) -> (f64, f64) {
    let b = &case.bridge;
    let t = &case.track;
    let m = &b.mesh;
    let length = b.span + 2.0 * (b.overhang + t.approach);
    // Lines along: the element size and the sleepers' positions (which mostly coincide).
    let along = length / m.element_size.min(t.sleeper.spacing) + 4.0;
    let slab_across = b.slab.width / m.across + 2.0 * b.beams.count as f64 + 4.0;
    let beam_across = 4.0 * b.beams.count as f64;
    let ballast_across = t.ballast.width / m.across + 4.0;
    let deck = along
        * (slab_across * (m.slab_layers as f64 + 1.0)
            + beam_across * m.beam_layers as f64
            + ballast_across * m.ballast_layers as f64
            + 4.0);
    let nodes = deck + abutment_nodes(case);
    (nodes, 3.0 * nodes)
}

/// Nodes of the two abutments, at most (`bridge::model::add_abutment`): the footing's box and
/// the wall's. Along the footing its 5 breakpoints (ends, wall faces, bearing line), across the
/// width its edges and the bearings' lines, up the footing and the wall, each gap divided to
/// `abutment_size`: n gaps of total L hold at most L/h + n + 1 lines.
fn abutment_nodes(case: &Case) -> f64 {
    let b = &case.bridge;
    let (a, h) = (&b.abutment, b.mesh.abutment_size);
    let bearing_lines = b.beams.count as f64 * (b.beams.width / b.mesh.across + 2.0);
    let y = a.width / h + bearing_lines + 2.0;
    let footing = (a.footing_length / h + 5.0) * y * (a.footing_thickness / h + 2.0);
    let wall = (a.wall_thickness / h + 3.0) * y * (a.wall_height / h + 1.0);
    2.0 * (footing + wall)
}

/// The mesh key that makes the model largest.
fn mesh_driver(case: &Case) -> &'static str {
    let (nodes, _) = model_size(case);
    if abutment_nodes(case) > 0.5 * nodes {
        return "abutment_size";
    }
    let m = &case.bridge.mesh;
    let layers = [
        (m.slab_layers, "slab_layers"),
        (m.beam_layers, "beam_layers"),
        (m.ballast_layers, "ballast_layers"),
    ];
    let (n, key) = layers
        .iter()
        .max_by_key(|(n, _)| *n)
        .copied()
        .unwrap_or((0, "slab_layers"));
    if n > 64 {
        key
    } else if case.bridge.span / m.element_size > case.bridge.slab.width / m.across {
        "element_size"
    } else {
        "across"
    }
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
}
