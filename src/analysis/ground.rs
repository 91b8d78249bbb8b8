//! A case of the half-space alone (`analysis ground`): the case's loads and receivers put on the
//! soil's mesh ([`crate::bem::ground`]), the boundary elements marched with every traction
//! prescribed, each receiver's histories. The plan ([`super::plan::ground`]) has already checked
//! that the run ends within every receiver's window.

use crate::bem::ground::{self, Ground, GroundError, LoadShape, SurfaceLoad, TimeFunction};
use crate::bem::kernels::Medium;
use crate::bem::lags::Storage;
use crate::case::{GroundAnalysis, GroundCase, LoadHistory, Receiver, SoilLayout};

use super::AnalysisError;
use super::results::{CaseResults, Entry, GroundReceiverResult, GroundResult};

/// The boundary elements' setting of a ground case: its medium, step and storage.
pub(crate) struct Setting {
    pub medium: Medium,
    pub dt: f64,
    pub storage: Storage,
}

pub(crate) fn setting(case: &GroundCase) -> Setting {
    let soil = &case.soil;
    Setting {
        medium: Medium {
            cs: soil.cs,
            cp: soil.cp,
            rho: soil.rho,
        },
        dt: soil.beta * soil.element_size / soil.cp,
        storage: match soil.layout {
            SoilLayout::Fitted => Storage::Pairs,
            SoilLayout::Lattice => Storage::Lattice,
        },
    }
}

/// The case's loads as the boundary elements take them.
pub(crate) fn surface_loads(case: &GroundCase) -> Vec<SurfaceLoad> {
    case.loads
        .iter()
        .map(|l| SurfaceLoad {
            shape: if l.size[0] > 0.0 {
                LoadShape::Patch {
                    x: [l.x - 0.5 * l.size[0], l.x + 0.5 * l.size[0]],
                    y: [l.y - 0.5 * l.size[1], l.y + 0.5 * l.size[1]],
                }
            } else {
                LoadShape::Point([l.x, l.y])
            },
            component: l.direction,
            force: l.force,
            time: match &l.history {
                LoadHistory::Step => TimeFunction::Step,
                LoadHistory::Pulse { length } => TimeFunction::Pulse { length: *length },
                LoadHistory::Harmonic { frequency } => TimeFunction::Harmonic { frequency: *frequency },
                LoadHistory::Table { times, values } => TimeFunction::Table {
                    times: times.clone(),
                    values: values.clone(),
                },
            },
        })
        .collect()
}

/// Why a ground analysis's problem cannot be posed on its mesh.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Posing {
    Lattice(crate::bem::element::NoLattice),
    Ground(GroundError),
}

/// The problem of one analysis: the mesh over the loads and its receivers, the loads' patterns,
/// the receivers located; and each receiver's window (s).
pub(crate) fn pose(case: &GroundCase, receivers: &[Receiver], s: &Setting) -> Result<(Ground, Vec<f64>), Posing> {
    let loads = surface_loads(case);
    let points: Vec<[f64; 2]> = receivers.iter().map(|r| [r.x, r.y]).collect();
    let mesh = ground::ground_mesh(&loads, &points, case.soil.extent, case.soil.element_size, s.storage)
        .map_err(Posing::Lattice)?;
    let problem = Ground::new(mesh, loads, &points).map_err(Posing::Ground)?;
    let windows = problem
        .receivers
        .iter()
        .map(|at| ground::window(&problem.mesh, &problem.patterns, at, s.medium.cp))
        .collect();
    Ok((problem, windows))
}

/// Runs every analysis of a ground case (the plan has set each `duration`).
pub fn run_ground_case(case: &GroundCase, log: &mut dyn FnMut(&str)) -> Result<CaseResults, AnalysisError> {
    let mut results = CaseResults::default();
    let s = setting(case);
    results.entries.push(Entry::Note(format!(
        "half-space: C_s = {} m/s, C_p = {:.1} m/s (ν = {:.4}), ρ = {} kg/m³; boundary elements of {} m, β = {}, Δt = {:.4} ms",
        case.soil.cs,
        case.soil.cp,
        case.soil.nu,
        case.soil.rho,
        case.soil.element_size,
        case.soil.beta,
        s.dt * 1e3
    )));
    for load in case.loads.iter().filter(|l| l.size[0] <= 0.0) {
        results.entries.push(Entry::Note(format!(
            "load `{}` is a point load: the traction F·N_a/∫N_a round its node narrows with the elements, so the \
             histories near its S and Rayleigh arrivals depend on element_size (a true point load's are singular \
             there); the field after them is resolved. For a transient, use a patch",
            load.name
        )));
    }
    for analysis in &case.analyses {
        results
            .entries
            .push(Entry::Ground(Box::new(run_one(case, analysis, &s, log)?)));
    }
    Ok(results)
}

fn run_one(
    case: &GroundCase,
    analysis: &GroundAnalysis,
    s: &Setting,
    log: &mut dyn FnMut(&str),
) -> Result<GroundResult, AnalysisError> {
    let (problem, windows) = pose(case, &analysis.receivers, s)
        .map_err(|e| AnalysisError::Other(format!("the half-space cannot be posed: {e:?}")))?;
    let shortest = windows.iter().copied().fold(f64::INFINITY, f64::min);
    let duration = analysis.duration.unwrap_or(shortest);
    let steps = ground::steps_for(duration, s.dt) as usize;
    log(&format!(
        "{}: assembling the boundary elements of {} nodes",
        analysis.label,
        problem.mesh.nodes.len()
    ));
    let mut marching = ground::marching(&problem, s.medium, s.dt, case.soil.damping, s.storage, steps)
        .ok_or_else(|| AnalysisError::Other("the soil's mesh is not a uniform lattice".into()))?;
    log(&format!("{}: marching {steps} steps", analysis.label));
    let histories = problem.march(&mut marching, steps, &mut |_| {});
    let receivers = analysis
        .receivers
        .iter()
        .zip(&windows)
        .zip(histories.displacement)
        .map(|((r, &window), displacement)| {
            let velocity = ground::velocities(&displacement, s.dt);
            GroundReceiverResult {
                name: r.name.clone(),
                x_m: r.x,
                y_m: r.y,
                window_s: window,
                peak_displacement_m: peaks(&displacement),
                peak_velocity_m_s: peaks(&velocity),
                displacement_m: displacement,
                velocity_m_s: velocity,
            }
        })
        .collect();
    let mesh = &problem.mesh;
    Ok(GroundResult {
        label: analysis.label.clone(),
        layout: match s.storage {
            Storage::Pairs => "fitted".into(),
            Storage::Lattice => "lattice".into(),
        },
        nodes: mesh.nodes.len(),
        elements: mesh.elements.len(),
        mesh_x_m: [mesh.x_lines[0], mesh.x_lines[mesh.x_lines.len() - 1]],
        mesh_y_m: [mesh.y_lines[0], mesh.y_lines[mesh.y_lines.len() - 1]],
        dt_s: s.dt,
        steps,
        loads: case.loads.iter().map(|l| l.name.clone()).collect(),
        receivers,
    })
}

/// The largest |value| of each component.
fn peaks(history: &[[f64; 3]]) -> [f64; 3] {
    let mut out = [0.0_f64; 3];
    for v in history {
        for k in 0..3 {
            out[k] = out[k].max(v[k].abs());
        }
    }
    out
}
