//! Checks of train passages (module `interaction`, `analysis::passage`): the coupled step against
//! Frýba's closed form on a pair of simply supported rails, the multibody train on a rigid track
//! against its static axle loads, the energy balance of an undamped passage, the reduced (modal)
//! path against the full path on the paper's track-bridge, the transmitted load of the moving
//! force and multibody models at the bogie and axle passing frequencies (paper Fig. 9), and the
//! sweep's resonance peak at V = f1 d / 2 (paper Eq. 19).

use std::f64::consts::PI;

use super::reference::SimplySupportedBeam;
use super::{
    Check, Measure, NotRun, Settings, Step, check, failed, group, history_error, max_abs_nan, nan_max, recorded,
};
use crate::analysis::modal::{Assembled, DampingFit, ModalSolution, assemble_case, damping_fit, solve_until_deck_mode};
use crate::analysis::passage::{Prepared, SoilModel, Solver, acceleration_cutoff, case_options, transmitted_load};
use crate::bridge::model::Parts;
use crate::case::{BogieType, Car, CarEnd, Case, PassageOptions, TrainSpec, VehicleModel};
use crate::excitation::unevenness::Profile;
use crate::fem::beam::Section;
use crate::fem::model::{BeamElement, Model};
use crate::fem::modes::SubspaceSettings;
use crate::fem::sparse::{SparseMatrix, assemble_sparse, combine, lowest_modes_sparse};
use crate::foundation::footings::FootingResponse;
use crate::interaction::contact::{Law, PAPER_HERTZ_STIFFNESS};
use crate::interaction::passage::{self, History, Rails, Setup};
use crate::interaction::structure::{FullStructure, ModalStructure, Structure};
use crate::interaction::vehicle::{Vehicle, VehicleStepper};
use crate::output::svg::{Plot, Series, Style};
use crate::signal::octave::{band_of, third_octave};
use crate::train::{self, Train};

/// The pair of rails standing in for a bridge: each a simply supported Euler-Bernoulli beam with
/// half the bridge's EI and mass, so that a train's axle (half its load on each) sees the beam of
/// `BRIDGE_EI`, `BRIDGE_MASS`.
const BRIDGE_EI: f64 = 1.0e10;
const BRIDGE_MASS: f64 = 1.0e4;

fn rail_section(ei: f64, mass: f64) -> Section {
    let young = 2.1e11;
    let i = ei / young;
    Section {
        young,
        shear_modulus: 8.1e10,
        density: 7850.0,
        area: mass / 7850.0,
        iy: i,
        iz: i,
        torsion: 2.0 * i,
        shear_area: None,
        mass_per_length: Some(mass),
    }
}

/// Two rails 1.5 m apart along x ∈ [0, span], `n` elements each, vertical bending only; simply
/// supported at both ends, or (with `fixed`) held at every node (a rigid track).
fn two_rails(n: usize, span: f64, fixed: bool) -> (Model, [Vec<usize>; 2]) {
    let mut model = Model::default();
    let mut rails = [Vec::new(), Vec::new()];
    for (r, y) in [0.75, -0.75].into_iter().enumerate() {
        let nodes: Vec<usize> = (0..=n)
            .map(|i| model.add_frame_node([span * i as f64 / n as f64, y, 0.0]))
            .collect();
        for w in nodes.windows(2) {
            model.beams.push(BeamElement {
                nodes: [w[0], w[1]],
                section: rail_section(BRIDGE_EI / 2.0, BRIDGE_MASS / 2.0),
                up: [0.0, 0.0, 1.0],
            });
        }
        for &nd in &nodes {
            for c in [0, 1, 3, 5] {
                model.fix(nd, c);
            }
            if fixed {
                model.fix(nd, 2);
                model.fix(nd, 4);
            }
        }
        model.fix(nodes[0], 2);
        model.fix(nodes[n], 2);
        rails[r] = nodes;
    }
    (model, rails)
}

/// The rails with the wheels on them over their whole length and a rigid track beyond.
fn whole_rails(model: &Model, dofs: &crate::fem::model::Dofs, rails: &[Vec<usize>; 2]) -> Rails {
    let mut r = Rails::new(model, dofs, rails).expect("rail lines");
    r.joins = r.extent();
    r.end_flexibility = [[0.0; 2]; 2];
    r
}

pub fn checks(settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    group(&mut out, FRYBA, |out| fryba(out, settings));
    group(&mut out, &beam_equivalent_ids(), |out| beam_equivalent(out, settings));
    group(&mut out, &rigid_track_ids(), rigid_track);
    group(&mut out, &[ENERGY], |out| energy(out, settings));
    group(&mut out, BRIDGE, |out| bridge(out, settings));
    group(&mut out, &soil_ids(), |out| soil(out, settings));
    out
}

const SOIL_AT_REST: &str = "passage.soil_starts_at_rest";

/// The speeds of the reduced path against the full one on the soil.
const SOIL_SPEEDS: [&str; 2] = ["resonance", "away"];

fn soil_reduced_id(name: &str) -> String {
    format!("passage.soil_reduced_vs_full_{name}")
}

fn soil_ids() -> Vec<String> {
    let mut ids = vec![SOIL_AT_REST.to_string()];
    ids.extend(SOIL_SPEEDS.map(soil_reduced_id));
    ids
}

/// On the soil: the static start is at rest (the soil's history filled with its static state),
/// and the deck's response to a passage against the fixed base.
fn soil(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let id = SOIL_AT_REST;
    let (case, mut options) = bridge_case(settings)?;
    let block = case.soil.as_ref().step("finding the case's soil")?;
    let (_, modes, fit) = crate::analysis::passage::modal_setup(&case).step("the fixed-base modes")?;
    let parts = Parts {
        soil: true,
        ..Parts::default()
    };
    let a = assemble_case(&case, parts).step("the model's assembly on the soil")?;
    let tr = train::build(case.train.as_ref().step("finding the case's train")?).step("building the train")?;
    let mut coupling =
        crate::foundation::soil::couple(&a.bridge, &a.system.dofs, block, options.dt).step("coupling the soil")?;
    let response = FootingResponse::new(
        &mut coupling,
        &a.bridge.foundations,
        &a.system.dofs,
        Default::default(),
        &|_| {},
    );
    options.free_vibration = 0.0;
    let p = Prepared::new_on_soil(
        &a,
        &modes,
        &fit,
        &tr,
        &options,
        SoilModel::BoundaryElements(coupling),
        Solver::Full,
    )
    .step("the passage's set-up on the soil")?;
    // The train standing on the bridge's approach: nothing moves but what the start itself would
    // set going.
    let steps = 200;
    let speed = 0.0;
    // The reduced path runs whether the start at rest could be checked or not.
    recorded(out, &[id], |out| {
        let r = p
            .run_steps(speed, steps, None)
            .step("the passage standing at the start")?;
        starts_at_rest(out, id, &p, &r, steps);
        Ok(())
    });
    reduced_soil(out, &options, (&a, &modes, &fit, &tr), &p, response)
}

/// The check of the soil's static start from the passage `r` of `steps` steps at speed 0.
fn starts_at_rest(
    out: &mut Vec<Check>,
    id: &str,
    p: &Prepared<'_>,
    r: &crate::analysis::passage::Passage,
    steps: usize,
) {
    let h = &r.history;
    let n = steps.min(h.time.len());
    let mut drift = 0.0f64;
    let mut scale = 0.0f64;
    for o in &h.outputs {
        scale = nan_max(scale, o[0][0].abs());
        for k in 0..n {
            drift = nan_max(drift, (o[0][k] - o[0][0]).abs());
        }
    }
    out.push(check(
        id,
        &format!(
            "largest change of the deck's displacement at the output points over {n} steps of {} s with the paper's multibody train standing at its start on the model on the soil, from the static state",
            p.dt
        ),
        "a static state: the structure in equilibrium with K + Tᵀ S_∞ T and the soil's history filled with the marching's own static limit (bem::coupling::StaticLimit), so nothing moves",
        drift / scale,
        0.0,
        "",
        Measure::Absolute,
        1e-6,
        "relative to the static displacement: round-off of the coupled step and of the static solve; before the static solve was refined (Woodbury on the nearly singular K of free footings loses digits) this was 1.2e-4, the structure settling to the true equilibrium",
    ));
}

/// The reduced path on the soil (modes of the structure on the soil's static stiffness, the soil
/// reduced to the footings' rigid motions and convolved) against the full path on the boundary
/// elements, at and away from V_1,2, moving forces of the train's first ten axles (a short train
/// keeps the boundary elements' passages to a minute on the test case).
fn reduced_soil(
    out: &mut Vec<Check>,
    options: &PassageOptions,
    (a, modes, fit, tr): (&Assembled, &ModalSolution, &DampingFit, &Train),
    full: &Prepared<'_>,
    response: Result<FootingResponse, crate::foundation::FoundationError>,
) -> Result<(), NotRun> {
    let id = soil_reduced_id;
    let response = response.step("the soil reduced to the footings")?;
    let (length, settled, skew) = (response.length(), response.settled, response.skew);
    let modal = Prepared::new_on_soil(
        a,
        modes,
        fit,
        tr,
        options,
        SoilModel::Footings(response),
        Solver::Modal {
            cutoff: options.modal_cutoff,
        },
    )
    .step("the reduced path's set-up on the soil")?;
    let short = Train {
        name: format!("{} (first ten axles, moving forces)", tr.name),
        axles: tr.axles.iter().take(10).cloned().collect(),
        multibody: None,
        ..tr.clone()
    };
    let (vf, sf) = full
        .other_level(&short, VehicleModel::Force)
        .step("the short train's moving forces on the full path")?;
    let (vm, sm) = modal
        .other_level(&short, VehicleModel::Force)
        .step("the short train's moving forces on the reduced path")?;
    let m1 = modes.deck_mode(1).step("finding the first deck mode")?;
    let v12 = modes.frequencies[m1] * tr.characteristic_distance() / 2.0;
    for (name, v) in SOIL_SPEEDS.into_iter().zip([v12, 0.8 * v12]) {
        let steps = full.steps_for(v, short.axle_span());
        let (rf, rm) = match (
            full.run_with(&vf, &sf, &[], v, steps, None),
            modal.run_with(&vm, &sm, &[], v, steps, None),
        ) {
            (Ok(f), Ok(m)) => (f, m),
            (Err(e), _) | (_, Err(e)) => {
                out.push(failed(
                    &id(name),
                    "a passage on the soil",
                    &format!("a passage failed: {e}"),
                ));
                continue;
            }
        };
        out.push(reduced_against_full(
            &id(name),
            &format!(
                "max |a| at {} in the band up to {:.0} Hz, the first ten axles as moving forces at {v:.2} m/s ({}), on the soil: the reduced path ({}; the soil's step response over {length} steps, settled to {settled:.1e}, skew part {skew:.1e} dropped) against the full path on the boundary elements",
                options.points[0].name,
                full.cutoff,
                if name == "resonance" { "V_1,2 = f1 d / 2 of the fixed base" } else { "0.8 V_1,2" },
                modal.solver_name(),
            ),
            "the full path with the boundary elements marched in every step (the reference on the soil)",
            (&rm, &rf),
            "the issue's requirement for the reduced path (2 %); it holds three approximations, each measured on the test case with the multibody train at 80 m/s: the footings taken as rigid for the soil (0.2 %), the step response's tail (settled to 1e-3) and the modes up to the cut-off (0.2 %)",
        ));
    }
    Ok(())
}

/// The speeds of the mode-acceleration checks.
const MODE_ACCELERATION_SPEEDS: [&str; 3] = ["resonance", "away", "slow"];

fn mode_acceleration_id(name: &str) -> String {
    format!("passage.moving_forces_mode_acceleration_{name}")
}

fn beam_equivalent_ids() -> Vec<String> {
    MODE_ACCELERATION_SPEEDS.map(mode_acceleration_id).to_vec()
}

/// Moving forces on the paper's track-bridge against the mode-acceleration solution (Williams
/// 1945; Craig & Kurdila, *Fundamentals of Structural Dynamics*, §14.4): the deck's first mode
/// dynamic, every other mode quasi-static. The quasi-static part is the output's static influence
/// line along the rails, one static solve by reciprocity (K u = e_out gives the output's
/// deflection under a unit load anywhere); the first mode's dynamic increment is a single degree
/// of freedom under the mode's own generalised force Σ P φ1(x_a(t)), integrated exactly for a
/// force linear between samples (`signal::sdof::sdof_piecewise_linear`), not by the Newmark
/// scheme under test. The loads are placed on the rails exactly as the passage places them
/// (the rails' shape functions, half the axle load per wheel, the preload beyond the model's
/// ends).
///
/// The first version of this check compared with Frýba's simply supported beam with the 3D
/// model's first mode (its frequency, modal mass and damping). That reference held within 5 %
/// on the coarse test deck but not on the paper's refined one (6.5 % at 0.8 V_1,2, 8.4 % at
/// 0.6): a 3D deck's midspan deflection is not one sine mode (the bearings' compliance, the
/// slab's transverse bending under the rails, the higher modes' static share). The beam's value
/// is still reported beside.
fn beam_equivalent(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let (case, mut options) = bridge_case(settings)?;
    options.free_vibration = 0.5;
    options.model = VehicleModel::Force;
    let id = mode_acceleration_id;
    let what = "moving forces against the mode-acceleration solution";
    let a = assemble_case(&case, Parts::default()).step("the model's assembly")?;
    let tr = train::build(case.train.as_ref().step("finding the case's train")?).step("building the train")?;
    let modes = solve_until_deck_mode(&a, 12, case.bridge.damping.modes[1], 96).step("the modes")?;
    let point = options
        .points
        .first()
        .cloned()
        .step("finding the case's output point")?;
    let fit = damping_fit(&case.bridge, &modes).step("the damping fit")?;
    let m1 = modes.deck_mode(1).step("finding the first deck mode")?;
    let (phi, omega, zeta, dof) =
        mode_at(&a, &modes, &fit, m1, &point).step("finding the first mode at the output point")?;
    let p = Prepared::new(&a, &modes, &fit, &tr, &options, Solver::Full).step("the passage's set-up")?;
    let n = a.system.dofs.len();
    // The output's static influence line: u = K⁻¹ e_out, read along the rails.
    let factor = crate::fem::sparse::SparseFactor::new(&a.system.k).step("the static factor of K")?;
    let mut influence = faer::Col::<f64>::zeros(n);
    influence[dof] = 1.0;
    factor.solve_col_in_place(&mut influence);
    let influence: Vec<f64> = (0..n).map(|i| influence[i]).collect();
    // Frýba's one-mode beam, for comparison only.
    let span = a.bridge.span;
    let mass = 2.0 / (span * phi[dof] * phi[dof]);
    let k = PI * PI / (span * span);
    let beam = SimplySupportedBeam {
        span,
        ei: mass * (omega / k).powi(2),
        mass_per_length: mass,
        zeta: vec![zeta],
        modes: 1,
    };
    let loads: Vec<(f64, f64)> = p.vehicle.axles.iter().map(|x| (x.offset, x.static_load)).collect();
    let x_bearing = a.bridge.model_x(0.0);
    let v12 = modes.frequencies[m1] * tr.characteristic_distance() / 2.0;
    for (name, v) in MODE_ACCELERATION_SPEEDS.into_iter().zip([v12, 0.8 * v12, 0.6 * v12]) {
        let r = match p.run(v, None) {
            Ok(r) => r,
            Err(e) => {
                out.push(failed(&id(name), what, &format!("the passage failed: {e}")));
                continue;
            }
        };
        let u = &r.history.outputs[0][0];
        let u0 = u[0];
        let computed = u.iter().fold(0.0, |m, x| nan_max(m, (x - u0).abs()));
        let reference = mode_acceleration(&p, v, r.history.time.len(), &influence, &phi, phi[dof], omega, zeta);
        let r0 = reference.first().copied().unwrap_or(0.0);
        let expected = reference.iter().fold(0.0, |m, x| nan_max(m, (x - r0).abs()));
        // The first axle enters the span at t₀ = (x_bearing − start)/v.
        let t0 = (x_bearing - p.start) / v;
        let fryba = r
            .history
            .time
            .iter()
            .map(|&t| {
                if t >= t0 {
                    beam.moving_forces(&loads, v, 0.5 * span, t - t0).0.abs()
                } else {
                    0.0
                }
            })
            .fold(0.0, nan_max);
        let label = match name {
            "resonance" => "V_1,2",
            "away" => "0.8 V_1,2",
            _ => "0.6 V_1,2",
        };
        let mut plot = Plot::new(
            format!("Moving forces at {v:.2} m/s ({label}): the deck's midspan"),
            "time (s)",
            "change of the vertical displacement (mm)",
        );
        plot.series.push(Series::line(
            "hst, full path (3D track-bridge)",
            r.history.time.clone(),
            u.iter().map(|x| 1e3 * (x - u0)).collect(),
        ));
        plot.series.push(Series {
            label: "mode acceleration: first mode exact, the others quasi-static".into(),
            x: r.history.time.clone(),
            y: reference.iter().map(|x| 1e3 * (x - r0)).collect(),
            style: Style::Dashed,
        });
        out.push(
            check(
                &id(name),
                &format!(
                    "max |u| at {} (change from the start), the train's {} axle loads as moving forces at {v:.2} m/s ({label}) on the 3D \
                     track-bridge (full path, fixed base); Frýba's one-mode beam with the same mode ({:.3} Hz, modal mass {:.0} kg, \
                     ζ {:.3} %) gives {:.3} mm ({:+.1} %)",
                    point.name,
                    loads.len(),
                    modes.frequencies[m1],
                    mass * span / 2.0,
                    100.0 * zeta,
                    1e3 * fryba,
                    100.0 * (fryba / computed - 1.0),
                ),
                "mode acceleration (Williams 1945): the model's static influence line of the output along the rails (one \
                 static solve, by reciprocity) plus the first deck mode's dynamic increment, a single degree of freedom \
                 under Σ P φ1(x_a(t)) integrated exactly (Nigam & Jennings 1969) at a tenth of the passage's step",
                computed,
                expected,
                "m",
                Measure::Relative,
                0.02,
                "what the reference leaves out: the dynamic increment of the modes above the first, whose quasi-static \
                 share of the midspan deflection is under 10 % and whose dynamic amplification is (f/f_j)² ≈ 0.2 at the \
                 loads' dominant frequency near f1 and f_j ≥ 2 f1 for the bending modes (the torsional mode is not seen on \
                 the centreline); the Newmark step's period error at 1 ms (under 0.1 % for the first mode)",
            )
            .with_plot(plot),
        );
    }
    Ok(())
}

/// The generalised force Σ_wheels F_w vᵀN(x_w) of each vector v (over the model's DOFs) at
/// `samples` times kΔ from t = 0, every wheel force F_w = −P/2 (downwards, z up) placed on the
/// rails as the passage places it: the rails' shape functions, and beyond the model's ends the
/// preload on the end node within `PRELOAD`.
fn wheel_forces(p: &Prepared, speed: f64, step: f64, samples: usize, vectors: &[&[f64]]) -> Vec<Vec<f64>> {
    let mut weights = Vec::new();
    let mut out = vec![Vec::with_capacity(samples); vectors.len()];
    let mut sums = vec![0.0; vectors.len()];
    for k in 0..samples {
        let front = p.start + speed * k as f64 * step;
        p.wheel_sums(&p.vehicle, front, vectors, &mut weights, &mut sums);
        for (o, &sum) in out.iter_mut().zip(&sums) {
            o.push(sum);
        }
    }
    out
}

/// Sub-steps of the exact single degrees of freedom per step of a passage: their force is linear
/// between these samples.
const SUB: usize = 10;

/// The mode-acceleration history of the output at the `samples` times of a passage (step p.dt):
/// Σ_wheels F_w IL(x_w) − φ_out F1/ω² + φ_out q, with F1 = Σ_wheels F_w φ1(x_w) and
/// q̈ + 2ζωq̇ + ω²q = F1 from the static state, marched exactly at a tenth of the passage's step.
#[allow(clippy::too_many_arguments)]
fn mode_acceleration(
    p: &Prepared,
    speed: f64,
    samples: usize,
    influence: &[f64],
    phi: &[f64],
    phi_out: f64,
    omega: f64,
    zeta: f64,
) -> Vec<f64> {
    let fine = p.dt / SUB as f64;
    let fine_samples = (samples.max(1) - 1) * SUB + 1;
    let forces = wheel_forces(p, speed, fine, fine_samples, &[influence, phi]);
    let (statics, force) = (&forces[0], &forces[1]);
    let q0 = force[0] / (omega * omega);
    let (q, _) = crate::signal::sdof::sdof_piecewise_linear(omega, zeta, fine, force, q0, 0.0);
    (0..samples)
        .map(|k| statics[k * SUB] - phi_out * force[k * SUB] / (omega * omega) + phi_out * q[k * SUB])
        .collect()
}

/// The output's acceleration at the `samples` times of a passage by modal superposition of the
/// given modes (shape, ω, ζ, the shape at the output), each an exact single degree of freedom
/// under its own generalised force, from the static state.
fn modal_acceleration(p: &Prepared, speed: f64, samples: usize, modes: &[(Vec<f64>, f64, f64, f64)]) -> Vec<f64> {
    let fine = p.dt / SUB as f64;
    let fine_samples = (samples.max(1) - 1) * SUB + 1;
    let vectors: Vec<&[f64]> = modes.iter().map(|m| m.0.as_slice()).collect();
    let forces = wheel_forces(p, speed, fine, fine_samples, &vectors);
    let mut a = vec![0.0; samples];
    for ((_, omega, zeta, at_out), force) in modes.iter().zip(&forces) {
        let q0 = force[0] / (omega * omega);
        let (_, acc) = crate::signal::sdof::sdof_piecewise_linear(*omega, *zeta, fine, force, q0, 0.0);
        for (k, ak) in a.iter_mut().enumerate() {
            *ak += at_out * acc[k * SUB];
        }
    }
    a
}

/// Mode `m1` at the output point: its M-normalised shape, ω, ζ = φᵀCφ/2ω with the case's
/// Rayleigh damping and the model's dashpots (their coupling of the modes left out), and the
/// output's DOF.
fn mode_at(
    a: &Assembled,
    modes: &ModalSolution,
    fit: &DampingFit,
    m1: usize,
    point: &crate::case::Point,
) -> Option<(Vec<f64>, f64, f64, usize)> {
    let node = a.bridge.locate(point)?;
    let dof = a.system.dofs.index((node, 2)).ok().flatten()?;
    let n = a.system.dofs.len();
    let phi: Vec<f64> = (0..n).map(|i| modes.shapes[(i, m1)]).collect();
    let c = crate::fem::sparse::rayleigh_sparse(&fit.rayleigh(), &a.system.m, &a.system.k, &a.system.c);
    let mut cphi = vec![0.0; n];
    crate::fem::sparse::sparse_mul(&c, &phi, &mut cphi);
    let omega = modes.omega[m1];
    let zeta = phi.iter().zip(&cphi).map(|(x, y)| x * y).sum::<f64>() / (2.0 * omega);
    Some((phi, omega, zeta, dof))
}

const FRYBA: &[&str] = &["passage.fryba_full", "passage.fryba_modal"];

/// One force P crossing the pair of rails at α = 0.6, undamped: the full and the modal path
/// against Frýba's series.
fn fryba(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let span = 20.0;
    let n = if settings.quick { 20 } else { 40 };
    let beam = SimplySupportedBeam {
        span,
        ei: BRIDGE_EI,
        mass_per_length: BRIDGE_MASS,
        zeta: vec![],
        modes: 60,
    };
    let f1 = beam.frequency(1);
    let alpha = 0.6;
    let speed = alpha * 2.0 * f1 * span;
    let dt = 1.0 / f1 / 2000.0;
    let t_end = span / speed + 2.0 / f1;
    let p = 100e3;
    let (model, rails) = two_rails(n, span, false);
    let sys = assemble_sparse(&model).step("assembly")?;
    let rl = whole_rails(&model, &sys.dofs, &rails);
    let mid = sys
        .dofs
        .index((rails[0][n / 2], 2))
        .ok()
        .flatten()
        .step("finding the rails' midspan DOF")?;
    let train = train::build(&TrainSpec::PointForces {
        name: "one force".into(),
        positions: vec![0.0],
        loads: vec![p],
    })
    .expect("one force");
    let vehicle = Vehicle::new(&train, VehicleModel::Force).expect("force level");
    let stepper = VehicleStepper::new(&vehicle, dt, Default::default()).expect("no coordinates");
    let setup = Setup {
        speed,
        start: 0.0,
        dt,
        steps: (t_end / dt).round() as usize,
        law: Law::Linear {
            k: PAPER_HERTZ_STIFFNESS,
        },
        unevenness: None,
        record: vec![],
        energy: false,
    };
    let reference: Vec<f64> = (0..=setup.steps)
        .map(|i| -beam.moving_force(p, speed, span / 2.0, i as f64 * dt).0)
        .collect();
    // No damping: the rails have no dashpots, and no Rayleigh term is added.
    let zero: SparseMatrix = combine(&[(0.0, &sys.c)]);
    let fryba_plot = |path: &str, computed: &[f64]| {
        let mut plot = Plot::new(
            format!("One force crossing two rails of beams at α = {alpha}, {path}: midspan deflection"),
            "time (s)",
            "midspan vertical displacement (mm)",
        );
        let t: Vec<f64> = (0..computed.len()).map(|i| i as f64 * dt).collect();
        plot.series.push(Series::line(
            format!("hst, {path}"),
            t.clone(),
            computed.iter().map(|w| w * 1e3).collect(),
        ));
        plot.series.push(Series {
            label: "Frýba (1972), modal closed form".into(),
            x: t,
            y: reference.iter().map(|w| w * 1e3).collect(),
            style: Style::Dashed,
        });
        plot.vlines.push((span / speed, "the force leaves the span".into()));
        plot
    };
    // Each path is checked whether the other runs or not.
    recorded(out, &["passage.fryba_full"], |out| {
        let full = FullStructure::new(&sys.k, &sys.m, zero.clone(), dt, rl.dofs().to_vec(), vec![mid])
            .step("the full structure")?;
        let h = passage::run(&full, &rl, &vehicle, &stepper, &setup).step("the passage on the full path")?;
        out.push(check(
                "passage.fryba_full",
                &format!(
                    "midspan deflection history, one force of {} kN (half on each of two rails, {n} elements each) crossing at α = {alpha}, undamped, full path, T1/2000 steps",
                    p / 1e3
                ),
                "Frýba (1972) modal closed form, 60 modes (shared/references.md §3)",
                history_error(&h.outputs[0][0], &reference),
                0.0,
                "",
                Measure::Absolute,
                5e-4,
                "max |w − w_ref| / max |w_ref|, as fem.fryba_deflection: Newmark's period error at T1/2000 on the modes that carry the deflection",
            ).with_plot(fryba_plot("full path", &h.outputs[0][0])));
        Ok(())
    });
    let count = 24;
    recorded(out, &["passage.fryba_modal"], |out| {
        let (modes, _) =
            lowest_modes_sparse(&sys.k, &sys.m, count, SubspaceSettings::default()).step("the rails' modes")?;
        let modal = ModalStructure::new(
            &sys.k,
            &zero,
            modes.shapes.as_ref(),
            &modes.omega,
            dt,
            rl.dofs().to_vec(),
            vec![mid],
        )
        .step("the modal structure")?;
        let h = passage::run(&modal, &rl, &vehicle, &stepper, &setup).step("the passage on the reduced path")?;
        out.push(check(
            "passage.fryba_modal",
            &format!(
                "the same passage on the reduced path: the lowest {count} modes (up to {:.0} Hz, the first 12 of each rail) with the rails' residual flexibility",
                modes.omega.last().copied().unwrap_or(0.0) / std::f64::consts::TAU
            ),
            "Frýba (1972) modal closed form, 60 modes",
            history_error(&h.outputs[0][0], &reference),
            0.0,
            "",
            Measure::Absolute,
            1e-3,
            "the full path's 5e-4 plus the residual flexibility's quasi-static stand-in for modes 13-60 (their dynamic share at α = 0.6 is below 1e-4 of the deflection)",
        ).with_plot(fryba_plot("reduced path", &h.outputs[0][0])));
        Ok(())
    });
    Ok(())
}

/// The vehicle levels and contact laws of the rigid track (id suffixes).
const RIGID_TRACK_CASES: [&str; 3] = ["", "_mass", "_hertz"];
const RIGID_TRACK_TOTAL: &str = "passage.rigid_track_total_load";

fn rigid_track_id(suffix: &str) -> String {
    format!("passage.rigid_track_static_loads{suffix}")
}

fn rigid_track_ids() -> Vec<String> {
    let mut ids = vec![rigid_track_id(RIGID_TRACK_CASES[0]), RIGID_TRACK_TOTAL.into()];
    ids.extend(RIGID_TRACK_CASES[1..].iter().map(|s| rigid_track_id(s)));
    ids
}

/// The paper's train at 80 m/s on a rigid, smooth track: nothing should move, at either vehicle
/// level and with either contact law.
fn rigid_track(out: &mut Vec<Check>) -> Result<(), NotRun> {
    let (model, rails) = two_rails(4, 20.0, true);
    let dofs = crate::fem::model::Dofs::new(&model).step("the rails' DOFs")?;
    let rl = Rails::new(&model, &dofs, &rails).expect("rails");
    let tr = train::build(&TrainSpec::Library("paper_hst".into())).step("building the paper's train")?;
    let dt = 1e-3;
    let wheel_loads: Vec<f64> = tr.axles.iter().flat_map(|a| [a.static_load / 2.0; 2]).collect();
    let cases = [
        (
            RIGID_TRACK_CASES[0],
            VehicleModel::Multibody,
            Law::Linear {
                k: PAPER_HERTZ_STIFFNESS,
            },
        ),
        (
            RIGID_TRACK_CASES[1],
            VehicleModel::Mass,
            Law::Linear {
                k: PAPER_HERTZ_STIFFNESS,
            },
        ),
        (
            RIGID_TRACK_CASES[2],
            VehicleModel::Multibody,
            Law::hertz_tangent_at(PAPER_HERTZ_STIFFNESS, &wheel_loads),
        ),
    ];
    for (suffix, level, law) in cases {
        let id = rigid_track_id(suffix);
        // The first case also checks the total load; each case runs whether the others do or not.
        let ids = if suffix.is_empty() {
            vec![id.clone(), RIGID_TRACK_TOTAL.into()]
        } else {
            vec![id.clone()]
        };
        recorded(out, &ids, |out| {
            let vehicle = Vehicle::new(&tr, level).step("the train at this vehicle level")?;
            let stepper = VehicleStepper::new(&vehicle, dt, Default::default())
                .step("the train's stepper (its effective matrix is not positive definite)")?;
            let hertz = matches!(law, Law::Hertz { .. });
            let setup = Setup {
                speed: 80.0,
                start: 5.0,
                dt,
                steps: 2000,
                law,
                unevenness: None,
                record: vec![],
                energy: false,
            };
            let h = passage::run(&Rigid, &rl, &vehicle, &stepper, &setup).step("the passage")?;
            let worst = h
                .axle_forces
                .iter()
                .zip(&tr.axles)
                .map(|(f, a)| {
                    f.iter()
                        .fold(0.0, |m, x| nan_max(m, (x - a.static_load).abs() / a.static_load))
                })
                .fold(0.0, nan_max);
            out.push(check(
            &id,
            &format!(
                "contact force of every axle of the paper's train ({}, {} contact) at every step of 2 s at 80 m/s on a rigid smooth track, from the static state of the coupled solve",
                if level == VehicleModel::Mass { "moving masses" } else { "multibody" },
                if hertz { "Hertz" } else { "linear" }
            ),
            "the static axle loads of the train on a rigid track (train.statics, checked against hand statics in the train family)",
            worst,
            0.0,
            "",
            Measure::Absolute,
            1e-9,
            "max over axles and steps of |F − P| / P: with nothing to excite it the train stays in equilibrium; only round-off of the contact solve (and Newton's 1e-10 tolerance for Hertz) remains",
        ));
            if suffix.is_empty() {
                out.push(check(
                RIGID_TRACK_TOTAL,
                "sum of the contact forces at the end of that passage",
                "the train's weight, g Σ (bodies + bogies + 2 wheelsets), from the masses of Table 1",
                h.axle_forces.iter().map(|f| f.last().copied().unwrap_or(0.0)).sum::<f64>(),
                tr.total_mass() * crate::train::multibody::GRAVITY,
                "N",
                Measure::Relative,
                1e-9,
                "equilibrium of the whole train; round-off of the train's static solve and of the contact solve, as the check above",
            ));
            }
            Ok(())
        });
    }
    Ok(())
}

/// A rigid track: no rail DOFs, nothing moves.
struct Rigid;

impl Structure for Rigid {
    type State = ();
    fn rail_dofs(&self) -> &[usize] {
        &[]
    }
    fn static_flexibility(&self, _: usize, _: usize) -> f64 {
        0.0
    }
    fn step_flexibility(&self, _: usize, _: usize) -> f64 {
        0.0
    }
    fn static_state(&self, _: &[(usize, f64)]) {}
    fn predict(&self, _: &mut ()) {}
    fn predicted(&self, _: &(), _: usize) -> f64 {
        0.0
    }
    fn finish(&self, _: &mut (), _: &[(usize, f64)]) {}
    fn output_count(&self) -> usize {
        0
    }
    fn output(&self, _: &(), _: usize) -> [f64; 3] {
        [0.0; 3]
    }
    fn rail_displacement(&self, _: &(), _: usize) -> f64 {
        0.0
    }
    fn energy(&self, _: &()) -> Option<f64> {
        Some(0.0)
    }
}

/// A traction car of Table 1 on its own two bogies, suspensions undamped.
fn undamped_car() -> Train {
    let bogie = BogieType {
        name: "motor".into(),
        mass: 2380.0,
        pitch_inertia: 1.48e3,
        wheelset_mass: 2048.0,
        wheelbase: 3.0,
        k1: 2.45e6,
        c1: 0.0,
        k2: 2.45e6,
        c2: 0.0,
    };
    let car = Car {
        name: "traction".into(),
        mass: 55790.0,
        pitch_inertia: 1.15e6,
        length: 22.15,
        bogie_distance: 14.0,
        front: CarEnd::Bogie(bogie.clone()),
        rear: CarEnd::Bogie(bogie),
        front_overhang: None,
    };
    train::from_cars("one car", "Table 1, undamped", Vec::new(), &[car]).expect("one car")
}

const ENERGY: &str = "passage.energy_balance";

/// The energy balance of an undamped passage with unevenness; its error at two steps.
fn energy(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let span = 60.0;
    let n = if settings.quick { 60 } else { 120 };
    let (model, rails) = two_rails(n, span, false);
    let sys = assemble_sparse(&model).step("assembly")?;
    let rl = whole_rails(&model, &sys.dofs, &rails);
    let tr = undamped_car();
    let vehicle = Vehicle::new(&tr, VehicleModel::Multibody).step("the car's multibody level")?;
    let profile = Profile::new(&crate::case::Unevenness {
        psd: crate::case::Psd::PowerLaw {
            s0: 2.0 * std::f64::consts::PI * 1e-8,
            k0: 1.0,
            w: 3.5,
        },
        band: [std::f64::consts::TAU / 50.0, std::f64::consts::TAU / 1.0],
        harmonics: 200,
        seed: 3,
        amplitudes: crate::case::Amplitudes::Deterministic,
    });
    // No damping: the rails have no dashpots, and no Rayleigh term is added.
    let zero: SparseMatrix = combine(&[(0.0, &sys.c)]);
    let speed = 40.0;
    let run = |dt: f64| -> Result<(f64, passage::Energy), NotRun> {
        let stepper = VehicleStepper::new(&vehicle, dt, Default::default()).step("the car's stepper")?;
        let full = FullStructure::new(&sys.k, &sys.m, zero.clone(), dt, rl.dofs().to_vec(), vec![])
            .step("the full structure")?;
        let setup = Setup {
            speed,
            start: 30.0,
            dt,
            steps: (0.5 / dt).round() as usize,
            law: Law::Linear {
                k: PAPER_HERTZ_STIFFNESS,
            },
            unevenness: Some(&profile),
            record: vec![],
            energy: true,
        };
        let h: History = passage::run(&full, &rl, &vehicle, &stepper, &setup).step("the passage")?;
        let e = h.energy.step("the passage's energy record")?;
        let scale = max_abs_nan(&[e.structure, e.vehicle, e.contact, e.moving]);
        Ok(((e.structure + e.vehicle + e.contact - e.moving).abs() / scale, e))
    };
    let dt = 1e-3;
    let (coarse, e) = run(dt)?;
    out.push(check(
        ENERGY,
        &format!(
            "undamped rails and car, unevenness (λ 1-50 m), {speed} m/s for 0.5 s, Δt = {dt} s: ΔE_structure + ΔE_train + ΔE_contact − ∫ΣF v ∂(u_r + r)/∂x dt (ΔE: {:.1}, {:.1}, {:.2} J; work {:.1} J)",
            e.structure, e.vehicle, e.contact, e.moving
        ),
        "conservation of energy: the contact forces are internal except for the work of the moving contact along the deformed, uneven rail",
        coarse,
        0.0,
        "",
        Measure::Absolute,
        2e-3,
        "relative to the largest term: the trapezoidal rule balances each side's energy exactly, so what remains is the quadrature of the moving term and the finite-difference slope of the unevenness (about 3e-5 here); a force applied with the wrong weights, sign or time level breaks the balance by the size of the terms",
    ));
    Ok(())
}

/// The case of the paper with its passage options; in quick mode the small test case's mesh
/// (`tests/cases/small-bridge.hst`). A case that does not load, or has no passage, is a
/// [`NotRun`]: the checks fail with the reason rather than run quietly on another model.
fn bridge_case(settings: Settings) -> Result<(Case, PassageOptions), NotRun> {
    let case = if settings.quick {
        crate::case::load(include_str!("../../../tests/cases/small-bridge.hst"))
            .step("loading tests/cases/small-bridge.hst")?
            .case
    } else {
        super::bridge::paper_case()
    };
    let options = case_options(&case, false).step("finding the case's passage")?;
    Ok((case, options))
}

/// The reference of the reduced path on the fixed base.
const FULL_PATH: &str = "the full (physical-coordinate) path on the same model and train";

/// The reduced path's band-limited peak acceleration at the first output point against the full
/// path's (`reference` names it), within the reduced path's 2 %.
fn reduced_against_full(
    id: &str,
    what: &str,
    reference: &str,
    (reduced, full): (&crate::analysis::passage::Passage, &crate::analysis::passage::Passage),
    why: &str,
) -> Check {
    check(
        id,
        what,
        reference,
        reduced.peaks[0].acceleration_filtered,
        full.peaks[0].acceleration_filtered,
        "m/s²",
        Measure::Relative,
        0.02,
        why,
    )
}

const BRIDGE: &[&str] = &[
    "passage.modal_vs_full_resonance",
    "passage.modal_vs_full_away",
    HSLM_MODAL,
    FIG9[0],
    FIG9[1],
    FIG9[2],
    SWEEP,
];
const HSLM_MODAL: &str = "passage.hslm_modal_vs_full";
const FIG9: [&str; 3] = [
    "passage.fig9_bogie_passing",
    "passage.fig9_axle_passing",
    "passage.fig9_differ_above",
];
const SWEEP: &str = "passage.sweep_peak_speed";

/// On the paper's track-bridge: the modal path against the full one at and away from resonance,
/// the moving-force and multibody loads at the passing frequencies, the sweep's peak.
fn bridge(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let (case, mut options) = bridge_case(settings)?;
    options.free_vibration = 0.5;
    let a = assemble_case(&case, Parts::default()).step("the model's assembly")?;
    let modes = solve_until_deck_mode(&a, 12, case.bridge.damping.modes[1], 96).step("the modes")?;
    let fit = damping_fit(&case.bridge, &modes).step("the damping fit")?;
    let tr = train::build(case.train.as_ref().step("finding the case's train")?).step("building the train")?;
    let m1 = modes.deck_mode(1).step("finding the first deck mode")?;
    let f1 = modes.frequencies[m1];
    // The paper's d (§4.3): the Jacobs bogies 18.7 m apart, the coach length of Fig. 8.
    let d = 18.7;
    let v12 = f1 * d / 2.0;
    let full = Prepared::new(&a, &modes, &fit, &tr, &options, Solver::Full).step("the full path's set-up")?;
    let modal = Prepared::new(&a, &modes, &fit, &tr, &options, Solver::Modal { cutoff: 100.0 })
        .step("the reduced path's set-up")?;
    let cutoff = acceleration_cutoff(&modes);
    let on = OnBridge {
        case: &case,
        options: &options,
        a: &a,
        modes: &modes,
        fit: &fit,
        tr: &tr,
        f1,
        v12,
        full: &full,
        modal: &modal,
        cutoff,
    };
    modal_against_full(out, &on);
    hslm_modal_against_full(out, &on);
    fig9_passing_frequencies(out, &on);
    sweep_peak(out, &on);
    Ok(())
}

/// The paper's track-bridge with both paths prepared: what the checks of [`bridge`] share.
struct OnBridge<'a, 'p> {
    case: &'a Case,
    options: &'a PassageOptions,
    a: &'a Assembled,
    modes: &'a ModalSolution,
    fit: &'a DampingFit,
    tr: &'a Train,
    /// The first deck mode's frequency, Hz.
    f1: f64,
    /// The paper's V_1,2 = f1 d / 2 (Eq. 19), m/s.
    v12: f64,
    full: &'a Prepared<'p>,
    modal: &'a Prepared<'p>,
    /// The upper frequency of the acceleration band, Hz.
    cutoff: f64,
}

/// The reduced path against the full one, multibody train on a smooth track, at V_1,2 and at
/// 0.8 V_1,2.
fn modal_against_full(out: &mut Vec<Check>, on: &OnBridge) {
    let OnBridge {
        options,
        a,
        v12,
        full,
        modal,
        cutoff,
        ..
    } = *on;
    for (name, v) in [("resonance", v12), ("away", 0.8 * v12)] {
        let id = format!("passage.modal_vs_full_{name}");
        let (rf, rm) = match (full.run(v, None), modal.run(v, None)) {
            (Ok(f), Ok(m)) => (f, m),
            (Err(e), _) | (_, Err(e)) => {
                out.push(failed(
                    &id,
                    "the reduced path against the full one",
                    &format!("a passage failed: {e}"),
                ));
                continue;
            }
        };
        out.push(reduced_against_full(
            &id,
            &format!(
                "max |a| at {} in the band up to {cutoff:.0} Hz, multibody train at {v:.2} m/s ({}), smooth track: reduced path ({}) against the full path ({} DOFs)",
                options.points[0].name,
                if name == "resonance" { "V_1,2 = f1 d / 2" } else { "0.8 V_1,2" },
                modal.solver_name(),
                a.counts.dofs
            ),
            FULL_PATH,
            (&rm, &rf),
            "the issue's requirement for the reduced path (2 %); measured 0.0-0.1 % on the paper case at 60, 80 and 87.9 m/s",
        ));
    }
}

/// The EN 1991-2 check's passages, an HSLM-A train as moving forces at resonance: the reduced
/// path against the full one.
fn hslm_modal_against_full(out: &mut Vec<Check>, on: &OnBridge) {
    let OnBridge {
        options,
        a,
        f1,
        full,
        modal,
        cutoff,
        ..
    } = *on;
    // The EN 1991-2 check's passages: an HSLM-A train (400 m, 50 axles) as moving forces at
    // f1·D/2 on both paths, as `analysis eurocode` runs them (another vehicle on the prepared
    // model, its own number of steps).
    recorded(out, &[HSLM_MODAL], |out| {
        let hslm = train::build(&TrainSpec::Library("hslm_a7".into())).step("building HSLM-A7")?;
        let (fv, fs) = full
            .other_level(&hslm, VehicleModel::Force)
            .step("HSLM-A7's moving forces on the full path")?;
        let (mv, ms) = modal
            .other_level(&hslm, VehicleModel::Force)
            .step("HSLM-A7's moving forces on the reduced path")?;
        let v = f1 * crate::train::library::HSLM_A[6].1 / 2.0;
        let length = hslm.axles.iter().fold(0.0, |m, x| nan_max(m, x.position));
        let steps = full.steps_for(v, length);
        let rf = full
            .run_with(&fv, &fs, &[], v, steps, None)
            .step("the full path's passage")?;
        let rm = modal
            .run_with(&mv, &ms, &[], v, steps, None)
            .step("the reduced path's passage")?;
        out.push(reduced_against_full(
            HSLM_MODAL,
            &format!(
                "max |a| at {} in the band up to {cutoff:.0} Hz, HSLM-A7 ({} axles, {length:.1} m) as moving forces at \
                     f1·D/2 = {v:.2} m/s, {steps} steps: reduced path ({}) against the full path ({} DOFs)",
                options.points[0].name,
                hslm.axles.len(),
                modal.solver_name(),
                a.counts.dofs
            ),
            FULL_PATH,
            (&rm, &rf),
            "the issue's requirement for the reduced path (2 %), here on a train twice the paper's and at resonance, \
                 where the build-up over 13 coaches amplifies any error in the modal damping or frequency",
        ));
        Ok(())
    });
}

/// Paper Fig. 9: the transmitted load of the moving forces against the multibody train at the
/// bogie and axle passing frequencies, and their difference above 63 Hz.
fn fig9_passing_frequencies(out: &mut Vec<Check>, on: &OnBridge) {
    let OnBridge { case, a, tr, modal, .. } = *on;
    // Fig. 9: the load passing one sleeper bay at midspan, moving forces against the multibody
    // train, at 80 m/s with unevenness.
    let profile = case.unevenness.as_ref().map(Profile::new);
    let v = 80.0;
    recorded(out, &FIG9, |out| {
        let mb = modal.run(v, profile.as_ref()).step("the multibody passage")?;
        let (fv, fs) = modal
            .other_level(tr, VehicleModel::Force)
            .step("the train's moving forces")?;
        let mf = modal
            .run_vehicle(&fv, &fs, &[], v, None)
            .step("the moving-force passage")?;
        let (lb, la) = tr.layout_lengths().step("the train's bogie and axle distances")?;
        let offsets: Vec<f64> = modal.vehicle.axles.iter().map(|x| x.offset).collect();
        let s = case.track.sleeper.spacing;
        let dt = modal.dt;
        // Every axle sees the same unevenness at a given point, so the load at one point carries
        // that point's irregularity in every pulse (at the paper case's midspan all 26 axles are
        // unloaded, to 0.3-0.9 of their static loads): the band powers are averaged over the
        // sleeper bays of the deck.
        let sections: Vec<f64> = a
            .bridge
            .sleepers
            .iter()
            .copied()
            .filter(|x| *x > a.bridge.model_x(0.0) && *x < a.bridge.model_x(a.bridge.span))
            .collect();
        let bands = |p: &crate::analysis::passage::Passage| -> crate::signal::octave::ThirdOctave {
            let mut acc: Option<crate::signal::octave::ThirdOctave> = None;
            for &x in &sections {
                let series = transmitted_load(p, modal.start, &offsets, x, s);
                let b = third_octave(&series, dt, 1.0, 250.0);
                match &mut acc {
                    None => acc = Some(b),
                    Some(t) => t
                        .rms
                        .iter_mut()
                        .zip(&b.rms)
                        .for_each(|(x, y)| *x = (*x * *x + y * y).sqrt()),
                }
            }
            let mut t = acc.expect("the deck has sleepers");
            let n = sections.len() as f64;
            t.rms.iter_mut().for_each(|x| *x /= n.sqrt());
            t
        };
        let (bm, bf) = (bands(&mb), bands(&mf));
        let at = |b: &crate::signal::octave::ThirdOctave, f: f64| {
            let c = band_of(f).centre;
            b.bands
                .iter()
                .position(|x| (x.centre - c).abs() < 1e-9 * c)
                .map_or(0.0, |i| b.rms[i])
        };
        for (id, (name, f)) in FIG9.into_iter().zip([("bogie", v / lb), ("axle", v / la)]) {
            out.push(check(
                id,
                &format!(
                    "one-third octave band at f = v/{:.1} m = {f:.1} Hz of the load passing a sleeper bay (averaged over the {} bays of the deck), multibody train with unevenness, {v} m/s",
                    if name == "bogie" { lb } else { la },
                    sections.len()
                ),
                "the same band of the moving force model (paper Fig. 9: the two agree at the bogie and axle passing frequencies)",
                at(&bm, f),
                at(&bf, f),
                "N",
                Measure::Relative,
                0.25,
                "±2 dB: the quasi-static load dominates these bands; the dynamic load adds to them, by less than the static one",
            ));
        }
        let above: Vec<f64> = bm
            .bands
            .iter()
            .zip(bm.rms.iter().zip(&bf.rms))
            .filter(|(x, (m, f))| x.centre >= 63.0 && **m > 0.0 && **f > 0.0)
            .map(|(_, (m, f))| (20.0 * (m / f).log10()).abs())
            .collect();
        let mean_db = above.iter().sum::<f64>() / above.len().max(1) as f64;
        out.push(check(
            FIG9[2],
            &format!(
                "mean |level difference| between the multibody and the moving-force load over the {} bands from 63 Hz up (the same averaged load)",
                above.len()
            ),
            "paper Fig. 9 and conclusion 1: the moving force model misses the high-frequency content of the load (the vehicle's inertia, the unevenness)",
            mean_db,
            3.0,
            "dB",
            Measure::Absolute,
            0.0,
            "one-sided: the two must differ by at least 3 dB on average above 63 Hz, against the ±2 dB agreement at the passing frequencies; the error is the shortfall below 3 dB",
        ));
        if let Some(c) = out.last_mut() {
            c.error = nan_max(3.0 - mean_db, 0.0);
            c.passed = mean_db >= 3.0;
        }
        Ok(())
    });
}

/// The speed of the sweep's peak near V_1,2 against modal superposition.
fn sweep_peak(out: &mut Vec<Check>, on: &OnBridge) {
    let OnBridge {
        options,
        a,
        modes,
        fit,
        tr,
        f1,
        v12,
        modal,
        ..
    } = *on;
    // The sweep's peak near V_1,2.
    let step = 0.5;
    let speeds: Vec<f64> = (-8..=8)
        .map(|i| (v12 / step).round() * step + i as f64 * step)
        .collect();
    // Moving forces: the wheelsets' mass on the deck would lower the loaded bridge's frequency
    // (by about 1.6 % on the small test case's coarse deck), which Eq. 19 leaves out.
    recorded(out, &[SWEEP], |out| {
        let (fv, fs) = modal
            .other_level(tr, VehicleModel::Force)
            .step("the train's moving forces")?;
        let results: Vec<_> = {
            use rayon::prelude::*;
            speeds
                .par_iter()
                .map(|&v| modal.run_vehicle(&fv, &fs, &[], v, None))
                .collect::<Result<Vec<_>, _>>()
                .step("a passage of the sweep")?
        };
        // The reference: modal superposition of the modes up to the acceleration band's upper
        // frequency, each an exact single degree of freedom under its own generalised force, over
        // the same speeds. Eq. 19's V_1,2 is the first-order estimate of the peak: the spectrum of
        // one crossing slopes across the resonance, and the higher modes add to the acceleration.
        let cutoff = acceleration_cutoff(modes);
        let point = options.points.first().step("finding the case's output point")?;
        let (mode_peak, band_modes) = {
            let band: Vec<(Vec<f64>, f64, f64, f64)> = (0..modes.omega.len())
                .filter(|&j| modes.frequencies[j] <= cutoff)
                .filter_map(|j| mode_at(a, modes, fit, j, point).map(|(phi, w, z, dof)| (phi.clone(), w, z, phi[dof])))
                .collect();
            let curve: Vec<(f64, f64)> = {
                use rayon::prelude::*;
                speeds
                    .par_iter()
                    .map(|&v| {
                        let samples = modal.steps_for(v, modal.train_length) + 1;
                        let acc = modal_acceleration(modal, v, samples, &band);
                        (v, acc.iter().fold(0.0, |m, x| nan_max(m, x.abs())))
                    })
                    .collect()
            };
            (curve, band.len())
        };
        {
            let reference_best = mode_peak
                .iter()
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .map_or(f64::NAN, |x| x.0);
            let best = results
                .iter()
                .max_by(|x, y| {
                    x.peaks[0]
                        .acceleration_filtered
                        .total_cmp(&y.peaks[0].acceleration_filtered)
                })
                .map_or(0.0, |r| r.speed);
            let mut plot = Plot::new(
                format!(
                    "Sweep: peak deck acceleration at {} against speed",
                    options.points[0].name
                ),
                "train speed (m/s)",
                "max |a| (m/s², low-passed)",
            );
            plot.series.push(Series::line(
                "hst, moving forces, reduced path",
                results.iter().map(|r| r.speed).collect(),
                results.iter().map(|r| r.peaks[0].acceleration_filtered).collect(),
            ));
            plot.series.push(Series {
                label: format!("modal superposition of the {band_modes} modes up to {cutoff:.0} Hz, each exact"),
                x: mode_peak.iter().map(|x| x.0).collect(),
                y: mode_peak.iter().map(|x| x.1).collect(),
                style: Style::Dashed,
            });
            plot.vlines.push((v12, format!("V_1,2 = f1·d/2 = {v12:.2} m/s")));
            out.push(check(
            SWEEP,
            &format!(
                "speed of the largest max |a| at {} of a sweep every {step} m/s from {:.1} to {:.1} m/s (moving forces of the paper's train, reduced path); \
                 V_1,2 = f1 d / 2 (paper Eq. 19, f1 = {f1:.3} Hz, d = 18.7 m) is {v12:.2} m/s, {:+.2} % from the peak",
                options.points[0].name,
                speeds[0],
                speeds[speeds.len() - 1],
                100.0 * (v12 / best - 1.0)
            ),
            &format!(
                "the speed of the largest max |a| over the same speeds by modal superposition of the {band_modes} modes up \
                 to {cutoff:.0} Hz, each a single degree of freedom under Σ P φ_j(x_a(t)) integrated exactly (Nigam & \
                 Jennings 1969), unfiltered. Eq. 19's V_1,2 is the first-order estimate of the peak: the spectrum of one \
                 crossing slopes across the resonance, and the higher modes add to the acceleration"
            ),
            best,
            reference_best,
            "m/s",
            Measure::Absolute,
            step,
            "one speed step: both are read on the same grid, and near the peak neighbouring speeds differ by less than \
             the higher modes add to the band-limited acceleration",
        ).with_plot(plot));
        }
        Ok(())
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::verify::max_abs_nan as max_abs;

    #[test]
    fn a_check_from_a_nan_history_fails() {
        let reference = [0.0, 1.0, -2.0];
        assert_eq!(history_error(&[0.0, 1.5, -2.0], &reference), 0.25);
        for computed in [[f64::NAN; 3], [0.0, 1.0, f64::NAN]] {
            let e = history_error(&computed, &reference);
            assert!(e.is_nan(), "{e}");
            assert!(!check("passage.a", "", "", e, 0.0, "", Measure::Absolute, 1e-3, "").passed);
        }
        assert!(max_abs(&[1.0, f64::NAN]).is_nan());
    }

    /// The quick setting runs on the small test case, the full one on the paper's (no quiet
    /// switch of model: a case that does not load fails the checks).
    #[test]
    fn the_bridge_case_is_the_one_of_its_setting() {
        let (quick, _) = bridge_case(Settings { quick: true }).unwrap();
        let small = crate::case::load(include_str!("../../../tests/cases/small-bridge.hst"))
            .unwrap()
            .case;
        assert_eq!(format!("{quick:?}"), format!("{small:?}"));
        let (full, _) = bridge_case(Settings { quick: false }).unwrap();
        assert_eq!(format!("{full:?}"), format!("{:?}", super::super::bridge::paper_case()));
        assert_ne!(format!("{quick:?}"), format!("{full:?}"));
    }
}
