//! The track-bridge against its equivalent beam: the mode-acceleration reference of each
//! mode under the wheel forces of the passage.

use std::f64::consts::PI;

use super::{bridge_case, mode_acceleration, mode_at};
use crate::analysis::modal::{assemble_case, damping_fit, solve_until_deck_mode};
use crate::analysis::passage::{Prepared, Solver};
use crate::bridge::model::Parts;
use crate::case::VehicleModel;
use crate::output::svg::{Plot, Series, Style};
use crate::train::{self};
use crate::verify::reference::SimplySupportedBeam;
use crate::verify::{Check, Measure, NotRun, Settings, Step, check, failed, nan_max};

/// The speeds of the mode-acceleration checks.
const MODE_ACCELERATION_SPEEDS: [&str; 3] = ["resonance", "away", "slow"];

fn mode_acceleration_id(name: &str) -> String {
    format!("passage.moving_forces_mode_acceleration_{name}")
}

pub(super) fn beam_equivalent_ids() -> Vec<String> {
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
pub(super) fn beam_equivalent(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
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
