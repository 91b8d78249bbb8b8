//! The analyses a case declares, run on the models built from it, and their results as files
//! (CSV, JSON, SVG, VTU) and a printed summary. [`run_case`] computes everything before a single
//! file is written, so a failing analysis leaves no partial output.

pub mod beam;
pub mod eurocode;
pub mod modal;
pub mod passage;
mod passage_output;
pub mod plan;
pub mod receptance;

use crate::foundation::soil;

use std::fmt::{self, Write as _};

use serde_json::json;

use crate::bridge::model::{BridgeModel, BuildError, Parts};
use crate::case::{Analysis, Case, SoilSetting};
use crate::fem::model::{Dofs, FemError};
use crate::foundation::FoundationError;
use crate::interaction::passage::PassageError;
use crate::output::{csv, svg, vtu};
use crate::train::TrainError;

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

/// Everything a run produces: files (name in the output folder, contents) and the printed text.
#[derive(Clone, Debug, Default)]
pub struct RunOutput {
    pub files: Vec<(String, Vec<u8>)>,
    pub text: String,
    pub summary: serde_json::Map<String, serde_json::Value>,
}

impl RunOutput {
    /// An output with the line saying so when a case has nothing to run.
    fn starting(analyses: usize) -> Self {
        let mut out = Self::default();
        if analyses == 0 {
            let _ = writeln!(out.text, "nothing to run: the case declares no analysis");
        }
        out
    }

    fn file(&mut self, name: impl Into<String>, contents: impl Into<Vec<u8>>) {
        self.files.push((name.into(), contents.into()));
    }

    /// Adds `summary.json` (every analysis's entry) and returns the output.
    fn finished(mut self) -> Result<Self, AnalysisError> {
        let summary = serde_json::Value::Object(self.summary.clone());
        self.file(
            "summary.json",
            serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n",
        );
        Ok(self)
    }
}

/// How many deck modes get a picture.
const PICTURES: usize = 4;

/// Runs every analysis of a case. `log` receives progress lines as the work goes on.
pub fn run_case(case: &Case, log: &mut dyn FnMut(&str)) -> Result<RunOutput, AnalysisError> {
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
) -> Result<RunOutput, RunError> {
    let mut case = case.clone();
    let mut out = RunOutput::starting(case.analyses.len());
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
                    let _ = writeln!(out.text, "resolution: {d}");
                }
            }
        }
        let case = &case;
        let analysis = &case.analyses[index];
        match analysis {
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
                modes_output(case, label, a, &s, &fit, *count, *max_frequency, &mut out);
                if *convergence {
                    log("modes: mesh convergence, solving the coarse and the fine mesh");
                    let levels = modal::convergence(case, Parts::default(), &[0.5, 1.0, 2.0])?;
                    convergence_output(label, &levels, &mut out);
                    mesh_f1 = mesh_error(&levels);
                }
                if *soil != SoilSetting::Off {
                    modes_on_soil(case, label, a, &s, &fit, &mut soil_cache, log, &mut out)?;
                }
                modal_cache = Some(s);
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
                let mut fixed = None;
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
                    receptance_output(label, "fixed base", &r, &mut out);
                    receptance_error_output(label, &error, mesh_f1.as_ref(), &mut out);
                    fixed = Some(r);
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
                    receptance_output(&format!("{label}-soil"), "on the soil", &r, &mut out);
                    if let Some(f) = &fixed {
                        ssi_comparison(label, f, &r, &mut out);
                    }
                }
            }
            Analysis::Passage { label, speeds, options } => {
                let a = get_model(case, &mut assembled, log)?;
                let (s, fit) = damping_modes(case, a, &mut modal_cache, "passage", log)?;
                passage_output::passage_analysis(
                    case,
                    label,
                    speeds,
                    options,
                    a,
                    s,
                    &fit,
                    &mut soil_cache,
                    log,
                    &mut out,
                )?;
            }
            Analysis::Sweep {
                label,
                speeds,
                options,
                limit,
            } => {
                let a = get_model(case, &mut assembled, log)?;
                let (s, fit) = damping_modes(case, a, &mut modal_cache, "sweep", log)?;
                passage_output::sweep_analysis(
                    case,
                    label,
                    *speeds,
                    options,
                    *limit,
                    a,
                    s,
                    &fit,
                    &mut soil_cache,
                    log,
                    &mut out,
                )?;
            }
            Analysis::Eurocode(check) => {
                let a = get_model(case, &mut assembled, log)?;
                let (s, fit) = damping_modes(case, a, &mut modal_cache, "eurocode", log)?;
                eurocode::eurocode_analysis(case, check, a, s, &fit, log, &mut out)?;
            }
        }
    }
    Ok(out.finished()?)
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

#[allow(clippy::too_many_arguments)]
fn modes_output(
    case: &Case,
    label: &str,
    a: &modal::Assembled,
    s: &modal::ModalSolution,
    fit: &modal::DampingFit,
    count: usize,
    max_frequency: Option<f64>,
    out: &mut RunOutput,
) {
    let c = a.counts;
    let shown: Vec<usize> = (0..s.frequencies.len())
        .filter(|&m| m < count || max_frequency.is_some_and(|f| s.frequencies[m] <= f))
        .collect();
    let t = &mut out.text;
    let _ = writeln!(
        t,
        "\nanalysis {label}: {} modes of the fixed-base model ({} DOFs: {} nodes, {} solids, {} beams, {} springs)",
        shown.len(),
        c.dofs,
        c.nodes,
        c.solids,
        c.beams,
        c.springs
    );
    let _ = writeln!(
        t,
        "  {:>4}  {:>9}  {:>4}  {:<46} {:>5}  {:>6} {:>6} {:>6} {:>6}",
        "mode", "f (Hz)", "deck", "shape", "fit", "deck", "track", "rails", "abut."
    );
    for &m in &shown {
        let i = &s.info[m];
        let _ = writeln!(
            t,
            "  {:>4}  {:>9.3}  {:>4}  {:<46} {:>5.2}  {:>5.0}% {:>5.0}% {:>5.0}% {:>5.0}%",
            m + 1,
            s.frequencies[m],
            i.deck_number.map_or(String::from("-"), |d| d.to_string()),
            i.kind.to_string(),
            i.fit,
            100.0 * i.shares[0],
            100.0 * i.shares[1],
            100.0 * i.shares[2],
            100.0 * i.shares[3],
        );
    }
    let _ = writeln!(
        t,
        "  Rayleigh damping, ζ = {} % at deck modes {} and {} ({:.3} Hz, {:.3} Hz): α0 = {:.6} 1/s, α1 = {:.6e} s",
        100.0 * fit.zeta,
        fit.modes[0],
        fit.modes[1],
        fit.frequencies[0],
        fit.frequencies[1],
        fit.alpha0,
        fit.alpha1
    );

    // Files.
    let modes_col: Vec<f64> = shown.iter().map(|&m| (m + 1) as f64).collect();
    let freq: Vec<f64> = shown.iter().map(|&m| s.frequencies[m]).collect();
    let deck: Vec<f64> = shown
        .iter()
        .map(|&m| s.info[m].deck_number.map_or(f64::NAN, |d| d as f64))
        .collect();
    let share = |p: usize| -> Vec<f64> { shown.iter().map(|&m| s.info[m].shares[p]).collect() };
    let (s0, s1, s2, s3) = (share(0), share(1), share(2), share(3));
    out.files.push((
        format!("{label}.csv"),
        csv::table(
            &[
                "mode",
                "frequency_hz",
                "deck_mode",
                "share_deck",
                "share_ballast_sleepers",
                "share_rails",
                "share_abutments",
            ],
            &[&modes_col, &freq, &deck, &s0, &s1, &s2, &s3],
        )
        .into_bytes(),
    ));
    let bm = &a.bridge;
    let points: Vec<[f64; 3]> = bm.model.nodes.iter().map(|n| n.x).collect();
    let hexes: Vec<[usize; 8]> = bm.model.solids.iter().map(|e| e.nodes).collect();
    let lines: Vec<[usize; 2]> = bm.model.beams.iter().map(|b| b.nodes).collect();
    let mesh = vtu::VtuMesh {
        points: &points,
        hexes: &hexes,
        lines: &lines,
    };
    // Nodal displacements of every mode that is written or pictured, computed once each.
    let pictured: Vec<(usize, usize)> = (1..=PICTURES).filter_map(|n| s.deck_mode(n).map(|m| (n, m))).collect();
    let mut wanted: Vec<usize> = shown.iter().copied().chain(pictured.iter().map(|&(_, m)| m)).collect();
    wanted.sort_unstable();
    wanted.dedup();
    let displacements: std::collections::HashMap<usize, Vec<[f64; 3]>> = wanted
        .iter()
        .map(|&m| (m, node_displacements(bm, &a.system.dofs, s.shapes.as_ref(), m)))
        .collect();
    let mut collection = Vec::new();
    let mut names = Vec::new();
    for &m in &shown {
        let d = &displacements[&m];
        let name = format!("{label}-{:02}.vtu", m + 1);
        out.files.push((
            name.clone(),
            vtu::unstructured_grid(&mesh, &[("mode_shape", d)], &[], &[]).into_bytes(),
        ));
        names.push(name);
    }
    for (i, &m) in shown.iter().enumerate() {
        collection.push(((m + 1) as f64, names[i].as_str()));
    }
    let pvd = vtu::pvd_collection(&collection);
    out.file(format!("{label}.pvd"), pvd);

    // Pictures of the first deck modes: the deck's outline and its deformed shape.
    let deck_hexes: Vec<[usize; 8]> = bm.solids_of[&crate::bridge::Part::Deck]
        .iter()
        .map(|&e| bm.model.solids[e].nodes)
        .collect();
    let edges = svg::boundary_edges(&deck_hexes);
    let size = case.bridge.span.max(case.bridge.slab.width);
    for &(n, m) in &pictured {
        let d = &displacements[&m];
        let peak = d
            .iter()
            .enumerate()
            .filter(|(i, _)| bm.part[*i] == crate::bridge::Part::Deck)
            .map(|(_, v)| crate::vec3::norm(*v))
            .fold(0.0, f64::max);
        let scale = if peak > 0.0 { 0.08 * size / peak } else { 0.0 };
        let title = format!(
            "deck mode {n} (mode {}): {:.2} Hz, {}",
            m + 1,
            s.frequencies[m],
            s.info[m].kind
        );
        out.file(
            format!("{label}-deck-{n}.svg"),
            svg::mesh_picture(&title, &points, &edges, Some(d), scale, svg::View::Isometric),
        );
    }

    out.summary.insert(
        label.to_string(),
        json!({
            "kind": "modes",
            "model": c,
            "modes": shown.iter().map(|&m| json!({
                "mode": m + 1,
                "frequency_hz": s.frequencies[m],
                "deck_mode": s.info[m].deck_number,
                "shape": s.info[m].kind.to_string(),
                "fit": s.info[m].fit,
                "energy_shares": {
                    "deck": s.info[m].shares[0],
                    "ballast_sleepers": s.info[m].shares[1],
                    "rails": s.info[m].shares[2],
                    "abutments": s.info[m].shares[3],
                },
            })).collect::<Vec<_>>(),
            "rayleigh": fit,
        }),
    );
}

fn convergence_output(label: &str, levels: &[modal::Level], out: &mut RunOutput) {
    let t = &mut out.text;
    let _ = writeln!(
        t,
        "  mesh convergence (mesh sizes divided by the refinement, layers multiplied):"
    );
    let _ = writeln!(
        t,
        "  {:>10} {:>8}  {:>10} {:>10} {:>10} {:>10}",
        "refinement", "DOFs", "deck 1 Hz", "deck 2 Hz", "deck 3 Hz", "deck 4 Hz"
    );
    for l in levels {
        let f = l.deck_frequencies;
        let _ = writeln!(
            t,
            "  {:>10} {:>8}  {:>10.3} {:>10.3} {:>10.3} {:>10.3}",
            format!("×{}", l.refine),
            l.counts.dofs,
            f[0],
            f[1],
            f[2],
            f[3]
        );
    }
    if let [.., a, b] = levels {
        let change = (a.deck_frequencies[0] - b.deck_frequencies[0]).abs() / b.deck_frequencies[0];
        let _ = writeln!(
            t,
            "  f1 changes by {:.2} % between the two finest meshes ({})",
            100.0 * change,
            if change < 0.01 {
                "converged to 1 %"
            } else {
                "not converged to 1 %: refine the mesh"
            }
        );
    }
    let refine: Vec<f64> = levels.iter().map(|l| l.refine).collect();
    let dofs: Vec<f64> = levels.iter().map(|l| l.counts.dofs as f64).collect();
    let cols: Vec<Vec<f64>> = (0..4)
        .map(|n| levels.iter().map(|l| l.deck_frequencies[n]).collect())
        .collect();
    out.files.push((
        format!("{label}-convergence.csv"),
        csv::table(
            &[
                "refinement",
                "dofs",
                "deck_mode_1_hz",
                "deck_mode_2_hz",
                "deck_mode_3_hz",
                "deck_mode_4_hz",
            ],
            &[&refine, &dofs, &cols[0], &cols[1], &cols[2], &cols[3]],
        )
        .into_bytes(),
    ));
    if let Some(serde_json::Value::Object(m)) = out.summary.get_mut(label) {
        m.insert("convergence".into(), json!(levels));
    }
}

fn receptance_output(label: &str, what: &str, r: &receptance::Receptance, out: &mut RunOutput) {
    let id = &r.identified;
    let rf = &r.reference;
    let t = &mut out.text;
    let _ = writeln!(
        t,
        "\nanalysis {label} ({what}): impulse on both rails at midspan, {} steps of {} s",
        r.steps,
        r.time.get(1).copied().unwrap_or(0.0)
    );
    if let Some(s) = &r.soil {
        let _ = writeln!(
            t,
            "  soil: {} boundary elements, {} nodes, β = {:.3}, {} lags, {:.0} MB of lag matrices",
            s.elements,
            s.nodes,
            s.beta,
            s.lags,
            s.lag_bytes as f64 / 1e6
        );
    }
    for (p, h) in &r.histories {
        let peak = h.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let _ = writeln!(t, "  {:<28} peak |u_z| = {:.4e} m", p.name, peak);
    }
    let opt = |v: Option<f64>, scale: f64| v.map_or("-".to_string(), |v| format!("{:.3}", v * scale));
    let _ = writeln!(
        t,
        "  first mode      modal (fixed base) {:.3} Hz   spectrum peak {} Hz   free decay {} Hz",
        rf.frequency,
        opt(Some(id.peak_frequency).filter(|f| f.is_finite()), 1.0),
        opt(id.decay_frequency, 1.0)
    );
    if !id.peak_frequency.is_finite() {
        let _ = writeln!(
            t,
            "  note: the record's spectrum has no peak near f1 (a record of {:.2} s resolves {:.1} Hz): lengthen `duration`",
            r.time.last().copied().unwrap_or(0.0),
            1.0 / r.time.last().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE)
        );
    }
    let _ = writeln!(
        t,
        "  damping ratio   Rayleigh {:.3} %   with dashpots {:.3} %   free decay {} %   half-power {} %",
        100.0 * rf.rayleigh_zeta,
        100.0 * rf.modal_zeta,
        opt(id.decay_zeta, 100.0),
        opt(id.half_power_zeta, 100.0)
    );
    // Too short a record for the free-decay fit: three peaks after the filter's settling at
    // both ends (`signal::identify::free_decay_filtered`, cutoff 1.5 f1).
    let needed = r.pulse + (2.0 * crate::signal::identify::FREE_DECAY_FILTER_SETTLING / 1.5 + 2.0) / rf.frequency;
    let decay_note = id.decay_frequency.is_none().then(|| {
        format!(
            "the record is too short for the free-decay fit of f1 and ζ: it needs about {:.2} s (three periods of f1 after \
             the pulse and the filter's settling at both ends); make `duration` {:.2} s or longer",
            needed - r.pulse,
            needed.max(r.time.last().copied().unwrap_or(0.0))
        )
    });
    if let Some(note) = &decay_note {
        let _ = writeln!(t, "  note: {note}");
    }
    if let Some((_, h)) = r.histories.first() {
        let peak = h.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let tail = h.len().saturating_sub(h.len() / 10);
        let end = h[tail..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if peak > 0.0 && end > 0.05 * peak {
            let _ = writeln!(
                t,
                "  note: the record ends at {:.0} % of its peak, so the half-power estimate is biased high; trust the free decay, or lengthen `duration`",
                100.0 * end / peak
            );
        }
    }
    let mut headers = vec!["time_s".to_string(), "force_per_rail_n".to_string()];
    headers.extend(r.histories.iter().map(|(p, _)| format!("{}_uz_m", p.name)));
    let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
    let mut cols: Vec<&[f64]> = vec![&r.time, &r.force];
    cols.extend(r.histories.iter().map(|(_, h)| h.as_slice()));
    out.file(format!("{label}.csv"), csv::table(&header_refs, &cols));
    // The spectrum up to 100 Hz (the paper's band of interest), per unit load.
    let keep = r.spectrum.frequency.iter().take_while(|f| **f <= 100.0).count();
    let freq = &r.spectrum.frequency[..keep];
    let amp = &r.spectrum.amplitude[..keep];
    out.file(
        format!("{label}-spectrum.csv"),
        csv::table(&["frequency_hz", "amplitude_m_s"], &[freq, amp]),
    );
    let mut plot = svg::Plot::new(
        format!(
            "Receptance: {} under the impulse",
            r.histories.first().map_or("", |h| &h.0.name)
        ),
        "time (s)",
        "vertical displacement (m)",
    );
    for (p, h) in &r.histories {
        plot.series
            .push(svg::Series::line(p.name.clone(), r.time.clone(), h.clone()));
    }
    out.file(format!("{label}.svg"), svg::render(&plot));
    let mut spec = svg::Plot::new("Receptance: amplitude spectrum", "frequency (Hz)", "|U(f)| (m·s)");
    spec.series.push(svg::Series::line(
        r.histories.first().map_or(String::new(), |h| h.0.name.clone()),
        freq.to_vec(),
        amp.to_vec(),
    ));
    spec.vlines
        .push((rf.frequency, format!("modal f1 = {:.2} Hz", rf.frequency)));
    out.file(format!("{label}-spectrum.svg"), svg::render(&spec));
    let mut entry = json!({
            "kind": "receptance",
            "base": what,
            "soil": r.soil,
            "steps": r.steps,
            "identified": id,
            "modal": rf,
            "peaks": r.histories.iter().map(|(p, h)| json!({
                "point": p.name,
                "peak_abs_uz_m": h.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            })).collect::<Vec<_>>(),
    });
    if let (Some(note), Some(m)) = (decay_note, entry.as_object_mut()) {
        m.insert("not_identified".into(), json!(note));
    }
    out.summary.insert(label.to_string(), entry);
}

/// The numerical error of a receptance's results, from the same record at dt/2: 4/3 of each
/// difference (Richardson for the average-acceleration scheme, of order 2).
#[derive(Clone, Debug, serde::Serialize)]
struct ReceptanceError {
    refined_dt_s: f64,
    peak_frequency_hz: f64,
    decay_frequency_hz: Option<f64>,
    decay_zeta: Option<f64>,
    peak_abs_uz_m: f64,
    seconds: f64,
}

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

/// The mesh part of the first deck mode's error, from the three meshes of `convergence`
/// (refinements ×0.5, ×1, ×2, sizes h, h/2 and h/4 of the coarse one): with the observed order
/// p = log₂((f_½ − f_1)/(f_1 − f_2)) the case mesh's error is |f_1 − f_2| · 2^p/(2^p − 1)
/// (Richardson: f ≈ f_∞ + C h^p). Where the differences do not shrink like a power of h (of
/// opposite signs, or p < 0.5) no order is trusted and the error is twice the larger difference.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
struct MeshError {
    f1_hz: f64,
    observed_order: Option<f64>,
}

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

fn receptance_error_output(label: &str, e: &ReceptanceError, mesh: Option<&MeshError>, out: &mut RunOutput) {
    let opt =
        |v: Option<f64>, scale: f64, unit: &str| v.map_or("-".to_string(), |v| format!("± {:.1e}{unit}", v * scale));
    let _ = writeln!(
        out.text,
        "  numerical error (the record again at dt/2 = {}, Richardson, {:.1} s): free decay f1 {}, ζ {}, \
         spectrum peak ± {:.1e} Hz, peak |u_z| ± {:.1e} m",
        plan::seconds_text(e.refined_dt_s),
        e.seconds,
        opt(e.decay_frequency_hz, 1.0, " Hz"),
        opt(e.decay_zeta, 100.0, " points"),
        e.peak_frequency_hz,
        e.peak_abs_uz_m
    );
    match mesh {
        Some(m) => {
            let _ = writeln!(
                out.text,
                "  mesh error of f1 (the modes' convergence meshes{}): ± {:.2e} Hz",
                m.observed_order
                    .map_or(", no steady order: twice the larger change".to_string(), |p| format!(
                        ", observed order {p:.2}"
                    )),
                m.f1_hz
            );
        }
        None => {
            let _ = writeln!(
                out.text,
                "  mesh error of f1: not estimated (a `modes` analysis with `convergence = true` before this one gives it)"
            );
        }
    }
    if let Some(entry) = out.summary.get_mut(label).and_then(|v| v.as_object_mut()) {
        entry.insert("numerical_error".into(), json!(e));
        entry.insert("mesh_error".into(), json!(mesh));
    }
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
fn ssi_comparison(label: &str, fixed: &receptance::Receptance, soil: &receptance::Receptance, out: &mut RunOutput) {
    let (f0, f1) = (fixed.identified.decay_frequency, soil.identified.decay_frequency);
    let (z0, z1) = (fixed.identified.decay_zeta, soil.identified.decay_zeta);
    let t = &mut out.text;
    let _ = writeln!(t, "\nanalysis {label}: soil-structure interaction (free decay)");
    let opt = |v: Option<f64>, scale: f64| v.map_or("-".to_string(), |v| format!("{:.3}", v * scale));
    let _ = writeln!(
        t,
        "  f1     fixed base {} Hz   on the soil {} Hz",
        opt(f0, 1.0),
        opt(f1, 1.0)
    );
    if let (Some(a), Some(b)) = (f0, f1) {
        let _ = writeln!(t, "  shift  {:+.3} Hz ({:+.2} %)", b - a, 100.0 * (b - a) / a);
    }
    let _ = writeln!(
        t,
        "  ζ      fixed base {} %   on the soil {} %",
        opt(z0, 100.0),
        opt(z1, 100.0)
    );
    let peak = |r: &receptance::Receptance| {
        r.histories
            .first()
            .map_or(0.0, |(_, h)| h.iter().fold(0.0f64, |m, v| m.max(v.abs())))
    };
    let _ = writeln!(
        t,
        "  peak   fixed base {:.4e} m   on the soil {:.4e} m",
        peak(fixed),
        peak(soil)
    );
    out.summary.insert(
        format!("{label}-ssi"),
        json!({
            "kind": "soil-structure interaction",
            "fixed_f1_hz": f0,
            "soil_f1_hz": f1,
            "fixed_zeta": z0,
            "soil_zeta": z1,
        }),
    );
}

/// `modes` with the soil: the fixed-base modes stand; the first mode's frequency and damping on
/// the soil are identified from a receptance (the case's own on the soil if it has one, else the
/// paper's: −1 N on both rails at midspan for 0.045 s, 1 s at 1 ms).
#[allow(clippy::too_many_arguments)]
fn modes_on_soil(
    case: &Case,
    label: &str,
    a: &modal::Assembled,
    s: &modal::ModalSolution,
    fit: &modal::DampingFit,
    cache: &mut soil::SoilCache,
    log: &mut dyn FnMut(&str),
    out: &mut RunOutput,
) -> Result<(), AnalysisError> {
    let own = case
        .analyses
        .iter()
        .any(|x| matches!(x, Analysis::Receptance { soil, .. } if *soil != SoilSetting::Off));
    if own {
        let _ = writeln!(
            out.text,
            "  on the soil: the first mode's frequency and damping are identified by the receptance on the soil (below)"
        );
        return Ok(());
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
    ssi_comparison(label, &fixed, &soil, out);
    Ok(())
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
