//! Passages on a pair of rails standing in for a bridge: the coupled step against Frýba's
//! closed form (full and modal), the multibody train on a rigid track against its static axle
//! loads, and the energy balance of an undamped passage.

use crate::case::{BogieType, Car, CarEnd, TrainSpec, VehicleModel};
use crate::excitation::unevenness::Profile;
use crate::fem::beam::Section;
use crate::fem::model::{BeamElement, Model};
use crate::fem::modes::SubspaceSettings;
use crate::fem::sparse::{SparseMatrix, assemble_sparse, combine, lowest_modes_sparse};
use crate::interaction::contact::{Law, PAPER_HERTZ_STIFFNESS};
use crate::interaction::passage::{self, History, Rails, Setup};
use crate::interaction::structure::{FullStructure, ModalStructure, Structure};
use crate::interaction::vehicle::{Vehicle, VehicleStepper};
use crate::output::svg::{Plot, Series, Style};
use crate::train::{self, Train};
use crate::verify::reference::SimplySupportedBeam;
use crate::verify::{Check, Measure, NotRun, Settings, Step, check, history_error, max_abs_nan, nan_max, recorded};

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

pub(super) const FRYBA: &[&str] = &["passage.fryba_full", "passage.fryba_modal"];

/// One force P crossing the pair of rails at α = 0.6, undamped: the full and the modal path
/// against Frýba's series.
pub(super) fn fryba(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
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

pub(super) fn rigid_track_ids() -> Vec<String> {
    let mut ids = vec![rigid_track_id(RIGID_TRACK_CASES[0]), RIGID_TRACK_TOTAL.into()];
    ids.extend(RIGID_TRACK_CASES[1..].iter().map(|s| rigid_track_id(s)));
    ids
}

/// The paper's train at 80 m/s on a rigid, smooth track: nothing should move, at either vehicle
/// level and with either contact law.
pub(super) fn rigid_track(out: &mut Vec<Check>) -> Result<(), NotRun> {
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

pub(super) const ENERGY: &str = "passage.energy_balance";

/// The energy balance of an undamped passage with unevenness; its error at two steps.
pub(super) fn energy(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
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
