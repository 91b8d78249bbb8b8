//! The analyses a case declares, run on the models built from it. [`run_case`] returns their
//! results ([`results::CaseResults`]) and writes nothing: `output::report::render` makes the
//! files (CSV, JSON, SVG, VTU) and the printed summary from them, so everything is computed before
//! a single file is written and a failing analysis leaves no partial output.

pub mod beam;
mod error;
pub mod eurocode;
pub mod ground;
pub mod modal;
pub mod passage;
mod passage_run;
pub mod plan;
pub mod receptance;
pub mod results;
mod structure;

use structure::CaseStructure;
mod sweep;

/// The helpers of the passage drivers that the eurocode and beam drivers use, under the name of
/// the module they came from.
mod passage_output {
    pub(super) use super::passage_run::{RICHARDSON_2, build_train, case_train, halved_step, refinements};
}

use crate::foundation::soil;

use crate::bridge::model::{BridgeModel, Parts};
use crate::case::{Analysis, Case, SoilSetting};
use crate::fem::model::Dofs;

pub use error::{AnalysisError, RunError};

pub use results::{
    CaseResults, Entry, FixedReceptance, MeshError, ModesOnSoil, ModesResult, ReceptanceError, ReceptanceResult,
    SsiComparison,
};

/// How many deck modes get a picture.
const PICTURES: usize = 4;

/// Runs every analysis of a case. `log` receives progress lines as the work goes on.
pub fn run_case(case: &Case, log: &mut dyn FnMut(&str)) -> Result<CaseResults, AnalysisError> {
    run_case_with(case, None, log).map_err(|e| match e {
        RunError::Analysis(e) => e,
        RunError::Refused(r) => AnalysisError::Refused(r),
    })
}

/// Runs every analysis of a case of either kind (the 3D deck or a beam) and returns their typed
/// results; `log` receives progress lines as the work goes on. A deck's values the band refuses
/// once its modes are known are located by the case's spans.
pub fn run(loaded: &crate::case::Loaded, log: &mut dyn FnMut(&str)) -> Result<CaseResults, RunError> {
    match loaded {
        crate::case::Loaded::Deck(d) => run_case_with(&d.case, Some(&d.spans), log),
        crate::case::Loaded::Beam(b) => beam::run_beam_case(&b.case, log).map_err(RunError::Analysis),
        crate::case::Loaded::Ground(g) => ground::run_ground_case(&g.case, log).map_err(RunError::Analysis),
    }
}

/// The one loop over a case's analyses, on any structure: its notes, then each analysis's result
/// in order, with `before_stepping` before the first that steps in time (any but `modes`).
pub(crate) fn drive(structure: &mut dyn CaseStructure, log: &mut dyn FnMut(&str)) -> Result<CaseResults, RunError> {
    let mut results = CaseResults::default();
    results.entries.extend(structure.notes().into_iter().map(Entry::Note));
    let mut stepped = false;
    for index in 0..structure.analyses().len() {
        if !stepped && !matches!(structure.analyses()[index], Analysis::Modes { .. }) {
            stepped = true;
            structure.before_stepping(&mut results, log)?;
        }
        let entry = structure.run(index, log)?;
        results.entries.push(entry);
    }
    Ok(results)
}

/// What the analyses of one run share, each built or solved when the first analysis needs it:
/// the assembled model, the modes that set the damping, the soil's kernels, and the mesh part of
/// f1's error from a `modes` analysis's convergence meshes (if one ran).
#[derive(Default)]
struct Shared {
    assembled: Option<modal::Assembled>,
    modal_cache: Option<modal::ModalSolution>,
    soil_cache: soil::SoilCache,
    mesh_f1: Option<MeshError>,
}

/// [`run_case`] with the case's spans, so that a value the deck's band refuses is located (a
/// default is replaced by an admissible value; without spans every value counts as a default).
pub fn run_case_with(
    case: &Case,
    spans: Option<&crate::case::Spans>,
    log: &mut dyn FnMut(&str),
) -> Result<CaseResults, RunError> {
    let mut deck = DeckRun {
        case: case.clone(),
        spans,
        shared: Shared::default(),
    };
    drive(&mut deck, log)
}

/// The 3D deck as its analyses run on it: the case (its steps set by the deck's band once the
/// modes are known), its spans, and what the analyses share.
struct DeckRun<'s> {
    case: Case,
    spans: Option<&'s crate::case::Spans>,
    shared: Shared,
}

impl CaseStructure for DeckRun<'_> {
    fn analyses(&self) -> &[Analysis] {
        &self.case.analyses
    }

    /// The band of the deck's own modes (solved now as the first analysis that steps in time
    /// would) sets the admissible step of it and all after it.
    fn before_stepping(&mut self, results: &mut CaseResults, log: &mut dyn FnMut(&str)) -> Result<(), RunError> {
        check_band(&mut self.case, self.spans, &mut self.shared, results, log)
    }

    fn run(&mut self, index: usize, log: &mut dyn FnMut(&str)) -> Result<Entry, AnalysisError> {
        run_analysis(&self.case, &self.case.analyses[index], &mut self.shared, log)
    }
}

/// Solves the deck's own modes (as the first analysis that steps in time would) and plans the
/// deck's band from them: a refused value stops the run, a default chosen is noted.
fn check_band(
    case: &mut Case,
    spans: Option<&crate::case::Spans>,
    shared: &mut Shared,
    results: &mut CaseResults,
    log: &mut dyn FnMut(&str),
) -> Result<(), RunError> {
    let Shared {
        assembled, modal_cache, ..
    } = shared;
    let a = get_model(case, assembled, log)?;
    let (s, _) = damping_modes(case, a, modal_cache, "the time step", log)?;
    if s.deck_mode(1).is_some() {
        let band = passage::acceleration_cutoff(s);
        let empty = crate::case::Spans::default();
        let p = plan::plan_deck_band(case, spans.unwrap_or(&empty), band);
        if !p.refusals.is_empty() {
            return Err(RunError::Refused(p.refusals));
        }
        for d in &p.defaults {
            results.entries.push(Entry::Note(format!("resolution: {d}")));
        }
    }
    Ok(())
}

/// One analysis of the case, on the model, modes and soil the run shares.
fn run_analysis(
    case: &Case,
    analysis: &Analysis,
    shared: &mut Shared,
    log: &mut dyn FnMut(&str),
) -> Result<Entry, AnalysisError> {
    let Shared {
        assembled,
        modal_cache,
        soil_cache,
        mesh_f1,
    } = shared;
    let entry = match analysis {
        Analysis::Modes {
            label,
            count,
            max_frequency,
            convergence,
            soil,
        } => {
            let a = get_model(case, assembled, log)?;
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
                *mesh_f1 = mesh_error(&levels);
                r.convergence = Some(levels);
            }
            if *soil != SoilSetting::Off {
                r.soil = Some(modes_on_soil(case, a, &s, &fit, soil_cache, log)?);
            }
            *modal_cache = Some(s);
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
            let a = get_model(case, assembled, log)?;
            if modal_cache.is_none() {
                log("receptance: solving for the modes that set the damping");
                *modal_cache = Some(modal::solve_until_deck_mode(a, 12, case.bridge.damping.modes[1], 96)?);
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
                    soil_cache,
                    log,
                )?;
                result.ssi = result.fixed.as_ref().map(|f| ssi_comparison(&f.record, &r));
                result.soil = Some(r);
            }
            Entry::Receptance(Box::new(result))
        }
        Analysis::Passage { label, speeds, options } => {
            let a = get_model(case, assembled, log)?;
            let (s, fit) = damping_modes(case, a, modal_cache, "passage", log)?;
            let r = passage_run::passage_analysis(case, label, speeds, options, a, s, &fit, soil_cache, log)?;
            Entry::Passage(Box::new(r))
        }
        Analysis::Sweep {
            label,
            speeds,
            options,
            limit,
        } => {
            let a = get_model(case, assembled, log)?;
            let (s, fit) = damping_modes(case, a, modal_cache, "sweep", log)?;
            let r = sweep::sweep_analysis(case, label, *speeds, options, *limit, a, s, &fit, soil_cache, log)?;
            Entry::Sweep(Box::new(r))
        }
        Analysis::Eurocode(check) => {
            let a = get_model(case, assembled, log)?;
            let (s, fit) = damping_modes(case, a, modal_cache, "eurocode", log)?;
            let deck = eurocode::Deck {
                case,
                a,
                modes: s,
                fit: &fit,
            };
            Entry::Eurocode(Box::new(eurocode::check(&deck, case.train.as_ref(), check, log)?))
        }
    };
    Ok(entry)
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
    let e = |a: f64, b: f64| passage_output::RICHARDSON_2 * (a - b).abs();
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
