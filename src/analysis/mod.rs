//! The analyses a case declares, run on the models built from it. [`run_case`] returns their
//! results ([`results::CaseResults`]) and writes nothing: `output::report::render` makes the
//! files (CSV, JSON, SVG, VTU) and the printed summary from them, so everything is computed before
//! a single file is written and a failing analysis leaves no partial output. The eurocode
//! analysis and the beam's still write their own bytes ([`results::Written`]) until they are on
//! the results layer.

pub mod beam;
pub mod eurocode;
pub mod modal;
pub mod passage;
mod passage_run;
pub mod plan;
pub mod receptance;
pub mod results;
mod sweep;

/// The helpers of the passage drivers that the eurocode and beam drivers use, under the name of
/// the module they came from.
mod passage_output {
    pub(super) use super::passage_run::{build_train, case_train, refinements};
    pub(super) use super::sweep::resonance_speeds;
    // A speed in a file name belongs to the output; the beam's drivers still write their files.
    pub(super) use crate::output::report::speed_tag;
}

use crate::foundation::soil;

use std::fmt;

use crate::bridge::model::{BridgeModel, BuildError, Parts};
use crate::case::{Analysis, Case, SoilSetting};
use crate::fem::model::{Dofs, FemError};
use crate::foundation::FoundationError;
use crate::interaction::passage::PassageError;
use crate::train::TrainError;

pub use results::{
    CaseResults, Entry, FixedReceptance, MeshError, ModesOnSoil, ModesResult, ReceptanceError, ReceptanceResult,
    SsiComparison,
};

/// Why an analysis could not run: the lower layer's error with the step it stopped, or a
/// one-off reason of the analysis itself.
#[derive(Clone, Debug, PartialEq)]
pub enum AnalysisError {
    /// The bridge model cannot be built from the case's geometry.
    Build(BuildError),
    /// The soil cannot be coupled to the footings, or reduced to them.
    Foundation(FoundationError),
    /// The case's (or a library) train cannot be built.
    Train(TrainError),
    /// A finite-element step failed; `what` names it for the message "`what` failed: …"
    /// ("the eigen solver", "assembling the model").
    Fem { what: &'static str, source: FemError },
    /// A passage of the train over the bridge model failed at `speed`, m/s; `on_footings` if
    /// it ran on the soil reduced to the footings (a soil mesh too coarse for the step is a
    /// cause of divergence there).
    Passage {
        speed: f64,
        on_footings: bool,
        source: PassageError,
    },
    /// A passage over the beam of a beam case failed at `speed`, m/s.
    BeamPassage { speed: f64, source: FemError },
    /// Values the band of the deck's own modes refuses (a run without the case's spans: see
    /// [`run_case_with`] for the located refusals).
    Refused(Vec<plan::Refusal>),
    /// A reason of one analysis that no lower error carries, as a sentence.
    Other(String),
}

impl fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Build(e) => write!(f, "cannot build the model: {e}"),
            Self::Foundation(e) => write!(f, "{e}"),
            Self::Train(e) => write!(f, "the train cannot be built: {e}"),
            Self::Fem { what, source } => write!(f, "{what} failed: {source}"),
            Self::Passage {
                speed,
                on_footings,
                source: PassageError::Diverged { time, displacement },
            } => write!(
                f,
                "the passage at {speed} m/s diverged: a deck point moved {displacement:.3e} m at t = {time:.3} s, \
                 so the model is unstable at this time step{}",
                if *on_footings {
                    " (on the soil reduced to the footings: a soil mesh too coarse for the time step gives a \
                     response that is not dissipative; refine `element_size` or enlarge `extent`)"
                } else {
                    ""
                }
            ),
            Self::Passage { speed, source, .. } => write!(f, "the passage at {speed} m/s failed: {source}"),
            Self::BeamPassage { speed, source } => write!(f, "the beam's passage at {speed} m/s failed: {source}"),
            Self::Refused(refusals) => write_refusals(f, refusals),
            Self::Other(why) => f.write_str(why),
        }
    }
}

/// The refused values as "message (help)", separated by "; ".
fn write_refusals(f: &mut fmt::Formatter<'_>, refusals: &[plan::Refusal]) -> fmt::Result {
    for (i, r) in refusals.iter().enumerate() {
        if i > 0 {
            f.write_str("; ")?;
        }
        write!(f, "{} ({})", r.message, r.help)?;
    }
    Ok(())
}

impl std::error::Error for AnalysisError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Build(e) => Some(e),
            Self::Foundation(e) => Some(e),
            Self::Train(e) => Some(e),
            Self::Fem { source, .. } | Self::BeamPassage { source, .. } => Some(source),
            Self::Passage { source, .. } => Some(source),
            Self::Refused(_) | Self::Other(_) => None,
        }
    }
}

impl From<BuildError> for AnalysisError {
    fn from(e: BuildError) -> Self {
        AnalysisError::Build(e)
    }
}

impl From<FoundationError> for AnalysisError {
    fn from(e: FoundationError) -> Self {
        AnalysisError::Foundation(e)
    }
}

impl From<TrainError> for AnalysisError {
    fn from(e: TrainError) -> Self {
        AnalysisError::Train(e)
    }
}

/// The bytes of an analysis not yet on the results layer (`results::Written`), under the name
/// its writers use.
pub(crate) type RunOutput = results::Written;

/// How many deck modes get a picture.
const PICTURES: usize = 4;

/// Runs every analysis of a case. `log` receives progress lines as the work goes on.
pub fn run_case(case: &Case, log: &mut dyn FnMut(&str)) -> Result<CaseResults, AnalysisError> {
    run_case_with(case, None, log).map_err(|e| match e {
        RunError::Analysis(e) => e,
        RunError::Refused(r) => AnalysisError::Refused(r),
    })
}

/// Why a run stopped: an analysis failed, or the deck's own band refused a value once its modes
/// were known (`plan::plan_deck_band`).
#[derive(Clone, Debug, PartialEq)]
pub enum RunError {
    /// An analysis failed.
    Analysis(AnalysisError),
    /// The deck's band refused these values (each located by the case's spans).
    Refused(Vec<plan::Refusal>),
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunError::Analysis(e) => write!(f, "{e}"),
            RunError::Refused(r) => write_refusals(f, r),
        }
    }
}

impl std::error::Error for RunError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            RunError::Analysis(e) => Some(e),
            RunError::Refused(_) => None,
        }
    }
}

impl From<AnalysisError> for RunError {
    fn from(e: AnalysisError) -> Self {
        RunError::Analysis(e)
    }
}

/// [`run_case`] with the case's spans, so that a value the deck's band refuses is located (a
/// default is replaced by an admissible value; without spans every value counts as a default).
pub fn run_case_with(
    case: &Case,
    spans: Option<&crate::case::Spans>,
    log: &mut dyn FnMut(&str),
) -> Result<CaseResults, RunError> {
    let mut case = case.clone();
    let mut results = CaseResults::default();
    let mut assembled = None;
    let mut modal_cache: Option<modal::ModalSolution> = None;
    let mut soil_cache = soil::SoilCache::default();
    // The mesh part of f1's error, from a `modes` analysis's convergence meshes (if one ran).
    let mut mesh_f1: Option<MeshError> = None;
    let mut band_checked = false;
    for index in 0..case.analyses.len() {
        if !band_checked && !matches!(case.analyses[index], Analysis::Modes { .. }) {
            // The first analysis that steps in time: the band of the deck's own modes (solved
            // now as that analysis would) sets the admissible step of it and all after it.
            band_checked = true;
            let a = get_model(&case, &mut assembled, log)?;
            let (s, _) = damping_modes(&case, a, &mut modal_cache, "the time step", log)?;
            if s.deck_mode(1).is_some() {
                let band = passage::acceleration_cutoff(s);
                let empty = crate::case::Spans::default();
                let p = plan::plan_deck_band(&mut case, spans.unwrap_or(&empty), band);
                if !p.refusals.is_empty() {
                    return Err(RunError::Refused(p.refusals));
                }
                for d in &p.defaults {
                    results.entries.push(Entry::Note(format!("resolution: {d}")));
                }
            }
        }
        let case = &case;
        let analysis = &case.analyses[index];
        let entry = match analysis {
            Analysis::Modes {
                label,
                count,
                max_frequency,
                convergence,
                soil,
            } => {
                let a = get_model(case, &mut assembled, log)?;
                log(&format!("modes: solving for the {count} lowest modes"));
                let mut s = modal::solve_until_deck_mode(a, *count, case.bridge.damping.modes[1], 96)?;
                if let Some(fmax) = max_frequency {
                    while s.frequencies.last().is_some_and(|f| f <= fmax) && s.frequencies.len() < 200 {
                        let n = 2 * s.frequencies.len();
                        log(&format!(
                            "modes: all {} modes are below {fmax} Hz, solving for {n}",
                            n / 2
                        ));
                        s = modal::solve(a, n)?;
                    }
                }
                let fit = modal::damping_fit(&case.bridge, &s)?;
                let mut r = modes_result(case, label, a, &s, &fit, *count, *max_frequency);
                if *convergence {
                    log("modes: mesh convergence, solving the coarse and the fine mesh");
                    let levels = modal::convergence(case, Parts::default(), &[0.5, 1.0, 2.0])?;
                    mesh_f1 = mesh_error(&levels);
                    r.convergence = Some(levels);
                }
                if *soil != SoilSetting::Off {
                    r.soil = Some(modes_on_soil(case, a, &s, &fit, &mut soil_cache, log)?);
                }
                modal_cache = Some(s);
                Entry::Modes(Box::new(r))
            }
            Analysis::Receptance {
                label,
                load,
                pulse,
                duration,
                dt,
                soil,
                points,
            } => {
                let a = get_model(case, &mut assembled, log)?;
                if modal_cache.is_none() {
                    log("receptance: solving for the modes that set the damping");
                    modal_cache = Some(modal::solve_until_deck_mode(a, 12, case.bridge.damping.modes[1], 96)?);
                }
                let s = modal_cache
                    .as_ref()
                    .ok_or_else(|| AnalysisError::Other("no modes".into()))?;
                let fit = modal::damping_fit(&case.bridge, s)?;
                let reference = receptance::modal_reference(a, s, &fit)?;
                let mut result = ReceptanceResult {
                    label: label.clone(),
                    fixed: None,
                    soil: None,
                    ssi: None,
                };
                if *soil != SoilSetting::On {
                    log(&format!(
                        "receptance: {} steps of {} s on {} DOFs",
                        (duration / dt).round(),
                        dt,
                        a.counts.dofs
                    ));
                    let r = receptance::run(a, &reference, &fit, *load, *pulse, *duration, *dt, points, None)?;
                    // The numerical error: the same record at dt/2 (Richardson, order 2).
                    log("receptance: the error estimate at dt/2");
                    let started = std::time::Instant::now();
                    let half = receptance::run(a, &reference, &fit, *load, *pulse, *duration, dt / 2.0, points, None)?;
                    let error = receptance_error(&r, &half, *dt, started.elapsed().as_secs_f64());
                    result.fixed = Some(FixedReceptance {
                        record: r,
                        error,
                        mesh_error: mesh_f1.clone(),
                    });
                }
                if *soil != SoilSetting::Off {
                    let r = soil_receptance(
                        case,
                        &reference,
                        &fit,
                        [*load, *pulse, *duration, *dt],
                        points,
                        &mut soil_cache,
                        log,
                    )?;
                    result.ssi = result.fixed.as_ref().map(|f| ssi_comparison(&f.record, &r));
                    result.soil = Some(r);
                }
                Entry::Receptance(Box::new(result))
            }
            Analysis::Passage { label, speeds, options } => {
                let a = get_model(case, &mut assembled, log)?;
                let (s, fit) = damping_modes(case, a, &mut modal_cache, "passage", log)?;
                let r = passage_run::passage_analysis(case, label, speeds, options, a, s, &fit, &mut soil_cache, log)?;
                Entry::Passage(Box::new(r))
            }
            Analysis::Sweep {
                label,
                speeds,
                options,
                limit,
            } => {
                let a = get_model(case, &mut assembled, log)?;
                let (s, fit) = damping_modes(case, a, &mut modal_cache, "sweep", log)?;
                let r = sweep::sweep_analysis(case, label, *speeds, options, *limit, a, s, &fit, &mut soil_cache, log)?;
                Entry::Sweep(Box::new(r))
            }
            Analysis::Eurocode(check) => {
                let a = get_model(case, &mut assembled, log)?;
                let (s, fit) = damping_modes(case, a, &mut modal_cache, "eurocode", log)?;
                Entry::Eurocode(Box::new(eurocode::eurocode_analysis(case, check, a, s, &fit, log)?))
            }
        };
        results.entries.push(entry);
    }
    Ok(results)
}
/// The modes that set the damping (solved once per case) and the damping fit on them.
fn damping_modes<'a>(
    case: &Case,
    a: &modal::Assembled,
    cache: &'a mut Option<modal::ModalSolution>,
    what: &str,
    log: &mut dyn FnMut(&str),
) -> Result<(&'a modal::ModalSolution, modal::DampingFit), AnalysisError> {
    if cache.is_none() {
        log(&format!("{what}: solving for the modes that set the damping"));
        *cache = Some(modal::solve_until_deck_mode(a, 12, case.bridge.damping.modes[1], 96)?);
    }
    let s = cache.as_ref().ok_or_else(|| AnalysisError::Other("no modes".into()))?;
    let fit = modal::damping_fit(&case.bridge, s)?;
    Ok((s, fit))
}

fn get_model<'a>(
    case: &Case,
    cache: &'a mut Option<modal::Assembled>,
    log: &mut dyn FnMut(&str),
) -> Result<&'a modal::Assembled, AnalysisError> {
    if cache.is_none() {
        log("building and assembling the bridge and track model");
        *cache = Some(modal::assemble_case(case, Parts::default())?);
    }
    cache.as_ref().ok_or_else(|| AnalysisError::Other("no model".into()))
}

/// Displacement of every node (translations) in a mode's shape.
fn node_displacements(bm: &BridgeModel, dofs: &Dofs, shapes: faer::MatRef<f64>, col: usize) -> Vec<[f64; 3]> {
    (0..bm.model.nodes.len())
        .map(|n| {
            let mut d = [0.0; 3];
            for (c, v) in d.iter_mut().enumerate() {
                if let Ok(Some(i)) = dofs.index((n, c)) {
                    *v = shapes[(i, col)];
                }
            }
            d
        })
        .collect()
}

/// The result of a `modes` analysis: the modes shown (the `count` lowest, and all up to
/// `max_frequency`), their shapes on the mesh and the pictures of the first deck modes.
fn modes_result(
    case: &Case,
    label: &str,
    a: &modal::Assembled,
    s: &modal::ModalSolution,
    fit: &modal::DampingFit,
    count: usize,
    max_frequency: Option<f64>,
) -> ModesResult {
    let shown: Vec<usize> = (0..s.frequencies.len())
        .filter(|&m| m < count || max_frequency.is_some_and(|f| s.frequencies[m] <= f))
        .collect();
    let modes = shown
        .iter()
        .map(|&m| results::ModeRow {
            mode: m + 1,
            frequency_hz: s.frequencies[m],
            deck_mode: s.info[m].deck_number,
            shape: s.info[m].kind.to_string(),
            fit: s.info[m].fit,
            shares: s.info[m].shares,
        })
        .collect();
    let bm = &a.bridge;
    let mesh = results::Mesh {
        points: bm.model.nodes.iter().map(|n| n.x).collect(),
        hexes: bm.model.solids.iter().map(|e| e.nodes).collect(),
        lines: bm.model.beams.iter().map(|b| b.nodes).collect(),
    };
    // Nodal displacements of every mode that is written or pictured, computed once each.
    let pictured: Vec<(usize, usize)> = (1..=PICTURES).filter_map(|n| s.deck_mode(n).map(|m| (n, m))).collect();
    let mut wanted: Vec<usize> = shown.iter().copied().chain(pictured.iter().map(|&(_, m)| m)).collect();
    wanted.sort_unstable();
    wanted.dedup();
    let mut displacements: std::collections::HashMap<usize, Vec<[f64; 3]>> = wanted
        .iter()
        .map(|&m| (m, node_displacements(bm, &a.system.dofs, s.shapes.as_ref(), m)))
        .collect();
    let pictures = pictured
        .iter()
        .map(|&(n, m)| {
            let d = displacements[&m].clone();
            let deck_peak = d
                .iter()
                .enumerate()
                .filter(|(i, _)| bm.part[*i] == crate::bridge::Part::Deck)
                .map(|(_, v)| crate::vec3::norm(*v))
                .fold(0.0, f64::max);
            results::DeckPicture {
                deck_mode: n,
                mode: m + 1,
                frequency_hz: s.frequencies[m],
                shape: s.info[m].kind.to_string(),
                displacements: d,
                deck_peak,
            }
        })
        .collect();
    let shapes = shown
        .iter()
        .map(|m| displacements.remove(m).unwrap_or_default())
        .collect();
    ModesResult {
        label: label.to_string(),
        counts: a.counts,
        modes,
        rayleigh: fit.clone(),
        mesh,
        shapes,
        deck_hexes: bm.solids_of[&crate::bridge::Part::Deck]
            .iter()
            .map(|&e| bm.model.solids[e].nodes)
            .collect(),
        deck_size: case.bridge.span.max(case.bridge.slab.width),
        pictures,
        convergence: None,
        soil: None,
    }
}

/// The numerical error of a receptance record `r` from the same record `half` at dt/2.
fn receptance_error(
    r: &receptance::Receptance,
    half: &receptance::Receptance,
    dt: f64,
    seconds: f64,
) -> ReceptanceError {
    let e = |a: f64, b: f64| 4.0 / 3.0 * (a - b).abs();
    let peak = |r: &receptance::Receptance| {
        r.histories
            .first()
            .map_or(f64::NAN, |(_, h)| h.iter().fold(0.0f64, |m, v| m.max(v.abs())))
    };
    let (a, b) = (&r.identified, &half.identified);
    ReceptanceError {
        refined_dt_s: dt / 2.0,
        peak_frequency_hz: e(a.peak_frequency, b.peak_frequency),
        decay_frequency_hz: a.decay_frequency.zip(b.decay_frequency).map(|(x, y)| e(x, y)),
        decay_zeta: a.decay_zeta.zip(b.decay_zeta).map(|(x, y)| e(x, y)),
        peak_abs_uz_m: e(peak(r), peak(half)),
        seconds,
    }
}

/// The mesh part of the first deck mode's error from the three convergence meshes
/// ([`MeshError`]).
fn mesh_error(levels: &[modal::Level]) -> Option<MeshError> {
    let [coarse, case, fine] = levels else { return None };
    let (a, b, c) = (
        coarse.deck_frequencies[0],
        case.deck_frequencies[0],
        fine.deck_frequencies[0],
    );
    if !(a.is_finite() && b.is_finite() && c.is_finite()) {
        return None;
    }
    let (d1, d2) = (a - b, b - c);
    let ratio = d1 / d2;
    let order = (ratio > 0.0)
        .then(|| ratio.log2())
        .filter(|p| *p >= 0.5 && p.is_finite());
    let f1_hz = match order {
        Some(p) => d2.abs() * 2f64.powf(p) / (2f64.powf(p) - 1.0),
        None => 2.0 * d1.abs().max(d2.abs()),
    };
    Some(MeshError {
        f1_hz,
        observed_order: order,
    })
}

/// The receptance on the soil (the model rebuilt with free footing bases), with the fixed-base
/// modal values as its reference. `run` is load, pulse, duration and step.
fn soil_receptance(
    case: &Case,
    reference: &receptance::ModalReference,
    fit: &modal::DampingFit,
    run: [f64; 4],
    points: &[crate::case::Point],
    cache: &mut soil::SoilCache,
    log: &mut dyn FnMut(&str),
) -> Result<receptance::Receptance, AnalysisError> {
    let [load, pulse, duration, dt] = run;
    let soil = case
        .soil
        .as_ref()
        .ok_or_else(|| AnalysisError::Other("the case has no `soil` block".into()))?;
    log("receptance: building the model on the soil");
    let a = modal::assemble_case(
        case,
        Parts {
            soil: true,
            ..Parts::default()
        },
    )?;
    log("receptance: the boundary elements of the soil (assembled once per case, shared by its analyses)");
    let mut coupling = soil::couple_cached(cache, &a.bridge, &a.system.dofs, soil, dt)?;
    log(&format!(
        "receptance: soil of {} nodes, {} lags, {:.0} MB; {} steps of {} s",
        coupling.mesh.nodes.len(),
        coupling.interface.lag_count(),
        coupling.lag_bytes() as f64 / 1e6,
        (duration / coupling.dt).round(),
        coupling.dt
    ));
    receptance::run(
        &a,
        reference,
        fit,
        load,
        pulse,
        duration,
        dt,
        points,
        Some(&mut coupling),
    )
}

/// The fixed-base and soil receptances side by side: the paper's frequency shift and damping.
fn ssi_comparison(fixed: &receptance::Receptance, soil: &receptance::Receptance) -> SsiComparison {
    SsiComparison {
        fixed_f1_hz: fixed.identified.decay_frequency,
        soil_f1_hz: soil.identified.decay_frequency,
        fixed_zeta: fixed.identified.decay_zeta,
        soil_zeta: soil.identified.decay_zeta,
        fixed_peak_m: fixed.first_peak().unwrap_or(0.0),
        soil_peak_m: soil.first_peak().unwrap_or(0.0),
    }
}

/// `modes` with the soil: the fixed-base modes stand; the first mode's frequency and damping on
/// the soil are identified from a receptance (the case's own on the soil if it has one, else the
/// paper's: −1 N on both rails at midspan for 0.045 s, 1 s at 1 ms).
fn modes_on_soil(
    case: &Case,
    a: &modal::Assembled,
    s: &modal::ModalSolution,
    fit: &modal::DampingFit,
    cache: &mut soil::SoilCache,
    log: &mut dyn FnMut(&str),
) -> Result<ModesOnSoil, AnalysisError> {
    let own = case
        .analyses
        .iter()
        .any(|x| matches!(x, Analysis::Receptance { soil, .. } if *soil != SoilSetting::Off));
    if own {
        return Ok(ModesOnSoil::ByReceptance);
    }
    let point = crate::case::Point {
        name: "deck.midspan".into(),
        x: case.bridge.span / 2.0,
        y: 0.0,
        surface: crate::case::Surface::Deck,
    };
    let run = [-1.0, 0.045, 1.0, 1e-3];
    let reference = receptance::modal_reference(a, s, fit)?;
    log("modes: the receptance on the fixed base, for the soil's comparison");
    let fixed = receptance::run(
        a,
        &reference,
        fit,
        run[0],
        run[1],
        run[2],
        run[3],
        std::slice::from_ref(&point),
        None,
    )?;
    let soil = soil_receptance(case, &reference, fit, run, std::slice::from_ref(&point), cache, log)?;
    Ok(ModesOnSoil::Compared(ssi_comparison(&fixed, &soil)))
}

#[cfg(test)]
mod error_tests {
    use std::error::Error as _;

    use super::*;

    /// Every variant reads as a sentence, with the lower error's own sentence in it.
    #[test]
    fn analysis_errors_read_as_sentences() {
        let refusal = plan::Refusal {
            place: plan::Place::Analysis(0),
            key: Some("dt"),
            over_budget: false,
            message: "the time step is too coarse for the deck's band".into(),
            label: "too coarse".into(),
            help: "make `dt` 1 ms or less".into(),
        };
        let errors = [
            AnalysisError::Build(BuildError::SleeperOffGrid),
            AnalysisError::Foundation(FoundationError::NoFootings),
            AnalysisError::Train(TrainError::Singular),
            AnalysisError::Fem {
                what: "the eigen solver",
                source: FemError::NoConvergence { iterations: 40 },
            },
            AnalysisError::Passage {
                speed: 80.0,
                on_footings: true,
                source: PassageError::Diverged {
                    time: 0.5,
                    displacement: 2e3,
                },
            },
            AnalysisError::Passage {
                speed: 80.0,
                on_footings: false,
                source: PassageError::Statics("the static system of train and track is singular".into()),
            },
            AnalysisError::BeamPassage {
                speed: 60.0,
                source: FemError::NotPositiveDefinite { what: "beam stiffness" },
            },
            AnalysisError::Refused(vec![refusal.clone(), refusal]),
            AnalysisError::Other("the case has no `soil` block".into()),
        ];
        for e in &errors {
            let text = e.to_string();
            crate::error_text::assert_sentence(&text, &format!("{e:?}"));
            if let Some(source) = e.source() {
                let lower = source.to_string();
                let diverged = matches!(
                    e,
                    AnalysisError::Passage {
                        source: PassageError::Diverged { .. },
                        ..
                    }
                );
                assert!(diverged || text.ends_with(&lower), "`{text}` without `{lower}`");
            }
        }
        assert!(errors[4].to_string().starts_with(
            "the passage at 80 m/s diverged: a deck point moved 2.000e3 m at t = 0.500 s, so the model is unstable"
        ));
        assert_eq!(
            errors[5].to_string(),
            "the passage at 80 m/s failed: the static system of train and track is singular"
        );
    }

    /// A FemError wrapped with its step: the message says both, and `source()` gives the
    /// FemError back.
    #[test]
    fn a_fem_error_is_read_back_through_source() {
        let fem = FemError::NotPositiveDefinite { what: "mass matrix" };
        let e = AnalysisError::Fem {
            what: "the eigen solver",
            source: fem.clone(),
        };
        assert_eq!(
            e.to_string(),
            "the eigen solver failed: the mass matrix is not positive definite: the model has a mechanism \
             (a part free to move) or a zero mass"
        );
        let source = e.source().and_then(|s| s.downcast_ref::<FemError>());
        assert_eq!(source, Some(&fem));
        // Through a run's error too, and `?` makes the typed variants.
        let run = RunError::from(e);
        let inner = run
            .source()
            .and_then(|s| s.source())
            .and_then(|s| s.downcast_ref::<FemError>());
        assert_eq!(inner, Some(&fem));
        fn step(built: Result<(), BuildError>) -> Result<(), AnalysisError> {
            built?;
            Ok(())
        }
        assert_eq!(
            step(Err(BuildError::RailOffGrid)),
            Err(AnalysisError::Build(BuildError::RailOffGrid))
        );
        assert_eq!(
            AnalysisError::from(FoundationError::NotLevel).to_string(),
            FoundationError::NotLevel.to_string()
        );
    }
}

#[cfg(test)]
mod mesh_error_tests {
    use super::*;

    fn levels(f: [f64; 3]) -> Vec<modal::Level> {
        [0.5, 1.0, 2.0]
            .iter()
            .zip(f)
            .map(|(&refine, f1)| modal::Level {
                refine,
                counts: Default::default(),
                deck_frequencies: [f1, f64::NAN, f64::NAN, f64::NAN],
            })
            .collect()
    }

    /// f = 10 Hz + 0.8 h² on h = 1, ½, ¼: the case mesh (h = ½) is 0.2 Hz off, and Richardson
    /// with the observed order 2 says so; with h¹ the observed order is 1 and the error 0.4 Hz.
    /// Changes of opposite sign give no order and twice the larger change.
    #[test]
    fn mesh_error_from_three_meshes() {
        let e = mesh_error(&levels([10.8, 10.2, 10.05])).unwrap();
        assert!(
            (e.f1_hz - 0.2).abs() < 1e-12 && (e.observed_order.unwrap() - 2.0).abs() < 1e-12,
            "{e:?}"
        );
        let e = mesh_error(&levels([10.8, 10.4, 10.2])).unwrap();
        assert!(
            (e.f1_hz - 0.4).abs() < 1e-12 && (e.observed_order.unwrap() - 1.0).abs() < 1e-12,
            "{e:?}"
        );
        let e = mesh_error(&levels([10.0, 10.3, 10.1])).unwrap();
        assert!(e.observed_order.is_none() && (e.f1_hz - 0.6).abs() < 1e-12, "{e:?}");
    }
}
