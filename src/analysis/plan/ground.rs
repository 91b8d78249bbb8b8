//! The plan of a case of the half-space alone: its mesh and each receiver's window before
//! anything is integrated. A `duration` past the shortest window is refused (the truncated mesh
//! is then no longer the half-space) with the `extent` that would hold it; left out, it is set to
//! that window. The boundary elements' storage is estimated from the mesh and refused beyond the
//! memory limit.

use super::*;
use crate::analysis::ground::{Posing, Setting, pose, setting};
use crate::bem::ground::GroundError;
use crate::bem::ground::{steps_for, window_steps};
use crate::bem::lags::Storage;
use crate::case::GroundCase;

/// Plans a ground case, setting each analysis's `duration` left out to its window.
pub fn plan_ground(case: &mut GroundCase, _spans: &Spans, limits: &Limits) -> Plan {
    let mut plan = Plan::default();
    let soil = case.soil.clone();
    if !(soil.extent > 0.0) {
        plan.refusals.push(Refusal::resolution(
            Place::Block("soil.mesh"),
            "extent",
            "a half-space case needs free surface around its loads and receivers: `extent` = 0 m".into(),
            "no free surface",
            "write `extent` of a few elements or more; each receiver's window grows with it".into(),
        ));
        return plan;
    }
    let s = setting(case);
    for index in 0..case.analyses.len() {
        if !plan_analysis(case, index, &s, limits, &mut plan) {
            break;
        }
    }
    plan
}

/// Plans the `index`-th analysis into `plan`; false when the rest cannot be planned either (the
/// loads fit no lattice).
fn plan_analysis(case: &mut GroundCase, index: usize, s: &Setting, limits: &Limits, plan: &mut Plan) -> bool {
    let soil = case.soil.clone();
    let analysis = &case.analyses[index];
    // Before the mesh is made: its nodes are at least those of elements of `element_size`
    // over the region, and the step's dense system alone holds 2 (3N)² numbers.
    let nodes = fewest_nodes(case, &analysis.receivers);
    let dense = 16.0 * 9.0 * nodes * nodes;
    if !(dense <= limits.max_memory) {
        plan.refusals.push(Refusal::budget(
            Place::Block("soil.mesh"),
            Some("element_size"),
            format!(
                "the soil's surface over the loads and receivers would have at least {nodes:.3e} nodes, whose dense \
                 step system alone needs {}, over the limit of {}",
                bytes_text(dense),
                bytes_text(limits.max_memory)
            ),
            "too many nodes",
            "use a coarser `element_size`, a smaller `extent`, or receivers nearer the loads".into(),
        ));
        return true;
    }
    let (problem, windows) = match pose(case, &analysis.receivers, s) {
        Ok(p) => p,
        Err(Posing::Lattice(e)) => {
            plan.refusals.push(Refusal::no_lattice(&e, "loads", soil.element_size));
            return false;
        }
        Err(Posing::Ground(GroundError::Touching { first, second })) => {
            plan.refusals.push(Refusal::resolution(
                Place::Analysis(index),
                "receivers",
                format!(
                    "loads `{}` and `{}` share boundary elements' nodes: the traction of one would act on the other's elements",
                    case.loads[first].name, case.loads[second].name
                ),
                "loads touch",
                "move them at least one element apart, or make them one patch".into(),
            ));
            return true;
        }
        Err(Posing::Ground(GroundError::NotOnMesh { .. } | GroundError::ReceiverOffMesh { .. })) => {
            plan.refusals.push(Refusal::resolution(
                Place::Analysis(index),
                "receivers",
                "a load or a receiver could not be put on the soil's mesh".into(),
                "off the mesh",
                "give patches of positive size, and points the mesh can reach".into(),
            ));
            return true;
        }
    };
    let (shortest, at) = windows.iter().enumerate().fold(
        (f64::INFINITY, 0),
        |(w, i), (j, &v)| if v < w { (v, j) } else { (w, i) },
    );
    let admissible = window_steps(shortest, s.dt) as f64 * s.dt;
    let receiver = &analysis.receivers[at].name;
    if !(admissible > 0.0) {
        plan.refusals.push(Refusal::resolution(
            Place::Block("soil.mesh"),
            "extent",
            format!(
                "at receiver `{receiver}` the mesh's edge is felt within the first step of {}: nothing of the half-space would be computed",
                seconds_text(s.dt)
            ),
            "too little free surface",
            "enlarge `extent` (a few elements at least)".into(),
        ));
        return true;
    }
    match analysis.duration {
        Some(d) if d > admissible * (1.0 + 1e-9) => {
            // The window grows by about 2/C_p per metre of extent (to the edge and back).
            let more = (d - admissible) * s.medium.cp / 2.0;
            let needed = ((soil.extent + more) / soil.element_size).ceil() * soil.element_size;
            plan.refusals.push(Refusal::resolution(
                Place::Analysis(index),
                "duration",
                format!(
                    "duration = {} runs past the half-space's window: at receiver `{receiver}` the mesh's edge is felt after {} (a P wave from a load to the edge and back)",
                    seconds_text(d),
                    seconds_text(admissible)
                ),
                "past the window",
                format!(
                    "write `duration = {}` or less, or enlarge `soil.mesh.extent` to about {needed} m",
                    seconds_text(admissible)
                ),
            ));
            return true;
        }
        Some(_) => {}
        None => {
            plan.defaults.push(format!(
                "analysis {}: duration = {} (until the mesh's edge is felt at receiver `{receiver}`)",
                analysis.label,
                seconds_text(admissible)
            ));
            case.analyses[index].duration = Some(admissible);
        }
    }
    let analysis = &case.analyses[index];
    let steps = steps_for(analysis.duration.unwrap_or(admissible), s.dt);
    if !(steps <= MAX_PASSAGE_STEPS) {
        plan.refusals.push(Refusal::budget(
            Place::Block("soil"),
            Some("beta"),
            format!(
                "the analysis would take {steps:.3e} steps of {}, more than {MAX_PASSAGE_STEPS:.0e}",
                seconds_text(s.dt)
            ),
            "too many steps",
            "write a larger `beta` (0.5 is usual) or a shorter `duration`".into(),
        ));
        return true;
    }
    let memory = storage_bytes(&problem.mesh, &s.medium, s.dt, s.storage);
    plan.estimates.push(Estimate {
        label: analysis.label.clone(),
        passages: 1,
        steps,
        longest: steps,
        memory,
        passage_memory: 0.0,
        seconds: 0.0,
        soil: true,
        soil_counted: true,
    });
    if !(memory <= limits.max_memory) {
        plan.refusals.push(Refusal::budget(
            Place::Block("soil.mesh"),
            Some("element_size"),
            format!(
                "the boundary elements of {} nodes would hold about {}, over the limit of {}",
                problem.mesh.nodes.len(),
                bytes_text(memory),
                bytes_text(limits.max_memory)
            ),
            "too much memory",
            "use `layout = lattice`, a coarser `element_size`, or fewer receivers far from the loads".into(),
        ));
    }
    true
}

/// The nodes of a mesh of elements of `element_size` over the loads and receivers grown by
/// `extent`: no mesh of the case has fewer (the fitted one divides each gap into elements of at
/// most that size, the lattice's spacing is at most that).
fn fewest_nodes(case: &GroundCase, receivers: &[crate::case::Receiver]) -> f64 {
    let soil = &case.soil;
    let span = |axis: usize| {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for l in &case.loads {
            let (c, w) = if axis == 0 { (l.x, l.size[0]) } else { (l.y, l.size[1]) };
            lo = lo.min(c - 0.5 * w);
            hi = hi.max(c + 0.5 * w);
        }
        for r in receivers {
            let c = if axis == 0 { r.x } else { r.y };
            lo = lo.min(c);
            hi = hi.max(c);
        }
        hi - lo + 2.0 * soil.extent
    };
    let lines = |axis: usize| 2.0 * (span(axis) / soil.element_size).ceil().max(1.0) + 1.0;
    lines(0) * lines(1)
}

/// Bytes of the lags and the dense LU of ½I + H⁰ (twice (3N)², the matrix and its factors).
fn storage_bytes(
    mesh: &crate::bem::element::SurfaceMesh,
    medium: &crate::bem::kernels::Medium,
    dt: f64,
    storage: Storage,
) -> f64 {
    let dofs = 3.0 * mesh.nodes.len() as f64;
    let lags = match storage {
        Storage::Pairs => crate::bem::marching::estimated_entries(mesh, medium, dt),
        Storage::Lattice => {
            crate::bem::lattice::estimated_entries(mesh, medium, dt).unwrap_or(f64::INFINITY)
                + crate::bem::lattice::spectral_entries(mesh, medium, dt, 1.0).unwrap_or(f64::INFINITY)
        }
    };
    8.0 * (lags + 2.0 * dofs * dofs)
}
