//! The soil's rules: the element against the Rayleigh wavelength and the lag matrices' storage.

use super::*;

/// Boundary elements a Rayleigh wavelength at the band's upper frequency (at least).
pub const ELEMENTS_PER_WAVELENGTH: f64 = 4.0;

/// The soil's rules, for a case whose analyses stand on it: the element against the Rayleigh
/// wavelength at the band's lower bound (30 Hz: a quadratic element spans a quarter wavelength,
/// 8 node intervals a wavelength), and a lower bound of the lag matrices' memory from the nodes
/// round one footing (18 entries a node pair, at least one lag), so a mesh far too fine is
/// refused before it is made.
pub(super) fn soil_rules(case: &mut Case, spans: &Spans, limits: &Limits, plan: &mut Plan) {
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
    if soil.layout == crate::case::SoilLayout::Lattice {
        let footprints = crate::bridge::model::footprints(&case.bridge);
        if let Err(e) = crate::bem::element::lattice_mesh(0.0, &footprints, soil.extent, soil.element_size) {
            plan.refusals
                .push(Refusal::no_lattice(&e, "footings", soil.element_size));
            return;
        }
    }
    // Nodes of one footprint's patch of 9-node elements (footing and free surface round it): a
    // lower bound of the mesh's, which holds two.
    let a = &case.bridge.abutment;
    let h = soil.element_size;
    let side = |l: f64| 2.0 * ((l + 2.0 * soil.extent) / h).ceil() + 1.0;
    let patch = side(a.footing_length) * side(a.width);
    // Per node pair, 18 numbers a pair; on a lattice, 162 per offset of a node from an element
    // (about as many as nodes, four classes of node).
    let at_least = match soil.layout {
        crate::case::SoilLayout::Fitted => 8.0 * 18.0 * patch * patch,
        crate::case::SoilLayout::Lattice => 8.0 * 162.0 * patch,
    };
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

/// The ground receivers of the passages on the soil's boundary elements: each must lie on the
/// soil's mesh, the footprints' box grown by the mesh's `extent`. A receiver beyond it is refused with
/// the extent that would hold it (the mesh is not grown: its storage grows like the fifth power
/// of its size).
pub(super) fn ground_receivers(case: &Case, plan: &mut Plan) {
    let footprints = crate::bridge::model::footprints(&case.bridge);
    let lo = |k: usize| {
        footprints
            .iter()
            .map(|f| [f.0, f.1][k][0])
            .fold(f64::INFINITY, f64::min)
    };
    let hi = |k: usize| {
        footprints
            .iter()
            .map(|f| [f.0, f.1][k][1])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    for (index, analysis) in case.analyses.iter().enumerate() {
        let Analysis::Passage { options, .. } = analysis else {
            continue;
        };
        // Without the soil or on the modal path the receivers are refused where the case is read.
        let on_ground = options.soil != crate::case::SoilSetting::Off && options.solver == SolverChoice::Full;
        if options.receivers.is_empty() || !on_ground {
            continue;
        }
        let mut refuse = |message: String, label: &str, help: String| {
            plan.refusals.push(Refusal::resolution(
                Place::Analysis(index),
                "receivers",
                message,
                label,
                help,
            ));
        };
        let Some(soil) = &case.soil else { continue };
        for rec in &options.receivers {
            let x = rec.x + case.bridge.overhang;
            let beyond = (lo(0) - x).max(x - hi(0)).max(lo(1) - rec.y).max(rec.y - hi(1));
            if beyond > soil.extent + 1e-9 {
                refuse(
                    format!(
                        "receiver `{}` (x = {} m, y = {} m) is {:.2} m beyond the footings' footprints, off the soil's mesh, which reaches {} m beyond them (`extent`)",
                        rec.name, rec.x, rec.y, beyond, soil.extent
                    ),
                    "off the soil's mesh",
                    format!(
                        "write `extent = {} m` or more in `soil.mesh` (the soil's storage grows with it), or move the receiver closer",
                        (beyond * 2.0).ceil() / 2.0
                    ),
                );
            }
        }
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
/// On a lattice: seconds of assembly a byte of its storage (table and spectra), and its bytes a
/// coupled step takes a second (BENCHMARKS.md: the paper's soil at 2 m, 222 MB, assembled in 8
/// s and stepped in 14.6 ms on two cores: the FFT reads each kernel once per 8 steps).
const SOIL_LATTICE_ASSEMBLY_SECONDS_PER_BYTE: f64 = 4e-8;
const SOIL_LATTICE_BYTES_PER_SECOND: f64 = 1.5e10;
/// Lags a node pair holds on average beyond which the step, not the mesh, drives the storage.
const MANY_LAGS: f64 = 1000.0;

/// The soil's storage at the step of each analysis on it: the boundary-element mesh is made from
/// the footings' footprints (`bridge::model::footprints`, what the built model's footings give)
/// and its lag matrices counted (`bem::marching::estimated_entries`, within 10 % of the
/// assembly's); the memory and time of the analysis include them, and an analysis whose storage
/// exceeds --max-memory is refused, naming what drives it: the analysis's step if it is finer
/// than the soil's own, C_p if a pair holds more than `MANY_LAGS` lags, else the element size.
pub(super) fn soil_storage(case: &Case, limits: &Limits, plan: &mut Plan) {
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
    // A lattice that does not fit is refused by `soil_rules`.
    let Ok(mesh) = crate::foundation::soil::mesh_of_footprints(0.0, &footprints, soil) else {
        return;
    };
    let own = soil.beta * soil.element_size / soil.cp;
    let nodes = mesh.nodes.len() as f64;
    // The lag matrices' bytes of each coupled step, counted once however many analyses share it.
    let mut counted: Vec<(u64, f64)> = Vec::new();
    for (index, dt, marching) in on_soil {
        let step = crate::foundation::soil::coupled_step(soil, dt);
        let known = counted.iter().find(|(s, _)| *s == step.to_bits()).map(|(_, b)| *b);
        let bytes = known.unwrap_or_else(|| 8.0 * crate::foundation::soil::estimated_entries(&mesh, soil, step));
        // Lags a node pair (per pair), or an offset (on a lattice: 4 classes × 2Ex × 2Ey of them).
        let lattice = soil.layout == crate::case::SoilLayout::Lattice;
        let lags = if lattice {
            let medium = crate::bem::kernels::Medium {
                cs: soil.cs,
                cp: soil.cp,
                rho: soil.rho,
            };
            crate::bem::lattice::estimated_entries(&mesh, &medium, step).unwrap_or(bytes / 8.0) / (162.0 * 4.0 * nodes)
        } else {
            bytes / (8.0 * 18.0 * nodes * nodes)
        };
        if known.is_none() {
            counted.push((step.to_bits(), bytes));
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
            crate::foundation::footings::Settings::default().max_steps as f64
        };
        e.seconds += if lattice {
            bytes * SOIL_LATTICE_ASSEMBLY_SECONDS_PER_BYTE + coupled_steps * bytes / SOIL_LATTICE_BYTES_PER_SECOND
        } else {
            bytes * SOIL_ASSEMBLY_SECONDS_PER_BYTE + coupled_steps * bytes / SOIL_BYTES_PER_SECOND
        };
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
