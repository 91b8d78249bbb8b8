//! Moving loads on FE beams: Frýba's moving force, a row of forces at resonance and
//! cancellation, a moving load on a Winkler foundation, a moving mass at rest.

use faer::linalg::solvers::Solve;
use faer::{Col, Par};

use super::{EI, MASS, SPAN, beam_line, passage, simply_supported};
use crate::fem::assembly::assemble;
use crate::fem::damping::Rayleigh;
use crate::fem::model::PointMass;
use crate::fem::model::Spring;
use crate::fem::moving::BeamLine;
use crate::fem::newmark::{MassAt, MassWorkspace, Newmark, NewmarkParams};
use crate::output::svg::{Plot, Series, Style};
use crate::signal::filter::lowpass_zero_phase;
use crate::verify::reference::{self, SimplySupportedBeam, WinklerBeam};
use crate::verify::{Check, Measure, NotRun, Settings, Step, check, history_error, nan_max, nan_min};

/// The speeds (α = c / 2 f1 L) and damping ratios of the Frýba histories.
const FRYBA_ALPHAS: [f64; 3] = [0.1, 0.6, 1.2];
const FRYBA_ZETAS: [f64; 2] = [0.0, 0.02];

fn fryba_id(quantity: &str, alpha: f64, zeta: f64) -> String {
    format!("fem.fryba_{quantity}_alpha{alpha}_zeta{zeta}")
}

pub(super) fn moving_force_ids() -> Vec<String> {
    let mut ids = Vec::new();
    for alpha in FRYBA_ALPHAS {
        for zeta in FRYBA_ZETAS {
            ids.push(fryba_id("deflection", alpha, zeta));
            ids.push(fryba_id("acceleration", alpha, zeta));
        }
    }
    ids.push("fem.dynamic_amplification".into());
    ids
}

pub(super) fn moving_force(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let n = if settings.quick { 20 } else { 40 };
    let p = 100e3;
    let beam_zeta = |zeta: f64| {
        // The FE gets Rayleigh damping with ζ at modes 1 and 3; the reference the same ζ(ω_j) per mode.
        let exact = SimplySupportedBeam {
            span: SPAN,
            ei: EI,
            mass_per_length: MASS,
            zeta: vec![],
            modes: 1,
        };
        let r = Rayleigh::from_two_modes(zeta, exact.omega(1), zeta, exact.omega(3));
        // Modes up to 60, stopping before Rayleigh damping makes them overdamped.
        let modes = (1..=60).take_while(|&j| r.zeta(exact.omega(j)) < 0.9).count();
        let z: Vec<f64> = (1..=modes).map(|j| r.zeta(exact.omega(j))).collect();
        (
            r,
            SimplySupportedBeam {
                span: SPAN,
                ei: EI,
                mass_per_length: MASS,
                zeta: z,
                modes,
            },
        )
    };
    let f1 = SimplySupportedBeam {
        span: SPAN,
        ei: EI,
        mass_per_length: MASS,
        zeta: vec![],
        modes: 1,
    }
    .frequency(1);
    for alpha in FRYBA_ALPHAS {
        for zeta in FRYBA_ZETAS {
            let c = alpha * 2.0 * f1 * SPAN;
            let (r, exact) = beam_zeta(zeta);
            let t_on = SPAN / c;
            let t_end = t_on + 2.0 / f1;
            let dt = (1.0 / f1) / 2000.0;
            let hist = passage(n, &[(0.0, p)], c, (zeta > 0.0).then_some(r), t_end, dt)?;
            let w_ref: Vec<f64> = hist
                .iter()
                .map(|h| exact.moving_force(p, c, SPAN / 2.0, h.0).0)
                .collect();
            let w: Vec<f64> = hist.iter().map(|h| h.1).collect();
            // Accelerations up to max(30 Hz, 1.5 f1, f3) (EN 1991-2 §6.4.6.3), both low-passed
            // alike (zero-phase Butterworth): above it the mesh's modes are not the beam's.
            let cutoff = 30f64.max(1.5 * f1).max(9.0 * f1);
            let a_ref: Vec<f64> = hist
                .iter()
                .map(|h| exact.moving_force(p, c, SPAN / 2.0, h.0).2)
                .collect();
            let a: Vec<f64> = hist.iter().map(|h| h.2).collect();
            let a_ref = lowpass_zero_phase(&a_ref, dt, cutoff, 4);
            let a = lowpass_zero_phase(&a, dt, cutoff, 4);
            let t: Vec<f64> = hist.iter().map(|h| h.0).collect();
            let history_plot = |quantity: &str, unit: &str, scale: f64, computed: &[f64], reference: &[f64]| {
                let mut plot = Plot::new(
                    format!("Frýba's moving force: midspan {quantity}, α = {alpha}, ζ = {zeta}"),
                    "time (s)",
                    format!("midspan {quantity}, downwards ({unit})"),
                );
                let scaled = |v: &[f64]| v.iter().map(|x| x * scale).collect::<Vec<f64>>();
                plot.series.push(Series::line(
                    format!("finite elements ({n} beams, Newmark)"),
                    t.clone(),
                    scaled(computed),
                ));
                plot.series.push(Series {
                    label: "Frýba (1972), modal closed form".into(),
                    x: t.clone(),
                    y: scaled(reference),
                    style: Style::Dashed,
                });
                plot.vlines.push((t_on, "the force leaves the span".into()));
                plot
            };
            let deflection_plot = history_plot("deflection", "mm", 1e3, &w, &w_ref);
            let acceleration_plot = history_plot("acceleration", "m/s²", 1.0, &a, &a_ref);
            out.push(check(
                &fryba_id("deflection", alpha, zeta),
                &format!("midspan deflection history, one moving force, α = {alpha}, ζ = {zeta} ({n} elements, T1/2000 steps, on the span and 2 periods after)"),
                "Frýba (1972) modal closed form, 60 modes (fewer where Rayleigh damping makes them overdamped), the FE's Rayleigh ζ(ω_j) per mode",
                history_error(&w, &w_ref),
                0.0,
                "",
                Measure::Absolute,
                5e-4,
                "max |w − w_ref| / max |w_ref|: Newmark's period error (ωΔt)²/12 at T1/2000 is 1e-5 for mode 1 and 8e-4 for mode 3 per radian, whose share of the deflection is about 1 %",
            ).with_plot(deflection_plot));
            out.push(check(
                &fryba_id("acceleration", alpha, zeta),
                &format!("midspan acceleration history, the same passage, both low-passed at max(30 Hz, 1.5 f1, f3) = {cutoff:.0} Hz"),
                "Frýba (1972) modal closed form, as above, filtered alike (zero-phase Butterworth, order 4)",
                history_error(&a, &a_ref),
                0.0,
                "",
                Measure::Absolute,
                5e-3,
                "max |a − a_ref| / max |a_ref|: mode 3's Newmark phase drift ω3 t (ω3Δt)²/12 reaches about 1e-3 by the end; the filter treats both alike",
            ).with_plot(acceleration_plot));
        }
    }
    // Dynamic amplification against α (undamped), FE against the closed form.
    let mut worst = 0.0f64;
    for &alpha in &[0.2, 0.4, 0.6, 0.8, 1.0] {
        let c = alpha * 2.0 * f1 * SPAN;
        let hist = passage(n, &[(0.0, 1.0)], c, None, SPAN / c + 1.5 / f1, (1.0 / f1) / 400.0)?;
        let exact = SimplySupportedBeam {
            span: SPAN,
            ei: EI,
            mass_per_length: MASS,
            zeta: vec![],
            modes: 60,
        };
        let daf = hist.iter().fold(0.0, |m, h| nan_max(m, h.1)) / exact.static_midspan(1.0);
        let daf_ref = reference::dynamic_amplification(alpha, 0.0, 60);
        worst = nan_max(worst, (daf - daf_ref).abs() / daf_ref);
    }
    out.push(check(
        "fem.dynamic_amplification",
        "undamped dynamic amplification of midspan deflection at α = 0.2, 0.4, 0.6, 0.8, 1.0 (worst relative difference)",
        "Frýba's closed form (references.md §3), max over the whole history / PL³/48EI",
        worst,
        0.0,
        "",
        Measure::Absolute,
        5e-3,
        "both sample the history; the maxima agree to the deflection histories' accuracy",
    ));
    Ok(())
}

pub(super) fn row_of_forces_ids() -> Vec<String> {
    let mut ids: Vec<String> = (1..=3).map(|i| format!("fem.row_of_forces_resonance_{i}")).collect();
    ids.push("fem.cancellation_speed".into());
    ids
}

pub(super) fn row_of_forces(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let n = if settings.quick { 10 } else { 20 };
    let exact = SimplySupportedBeam {
        span: SPAN,
        ei: EI,
        mass_per_length: MASS,
        zeta: vec![],
        modes: 1,
    };
    let f1 = exact.frequency(1);
    let zeta = 0.02;
    let r = Rayleigh::from_two_modes(zeta, exact.omega(1), zeta, exact.omega(3));
    // Ten equal forces d apart (a train of bogies).
    let d = 18.7;
    let loads: Vec<(f64, f64)> = (0..10).map(|k| (k as f64 * d, 100e3)).collect();
    let peak_acc = |c: f64| -> Result<f64, NotRun> {
        let t_end = (9.0 * d + SPAN) / c + 0.5;
        Ok(passage(n, &loads, c, Some(r), t_end, (1.0 / f1) / 100.0)?
            .iter()
            .fold(0.0, |m, h| nan_max(m, h.2.abs())))
    };
    for i in 1..=3usize {
        let v = reference::resonance_speed(f1, d, i);
        let step = 0.01 * v;
        let speeds: Vec<f64> = (-6..=6).map(|k| v + k as f64 * step).collect();
        let acc: Vec<f64> = speeds.iter().map(|&c| peak_acc(c)).collect::<Result<_, _>>()?;
        let best = acc
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |x| x.0);
        out.push(check(
            &format!("fem.row_of_forces_resonance_{i}"),
            &format!("speed of the peak of max midspan acceleration, 10 forces 18.7 m apart, ζ = 2 %, near V = f1 d / {i} ({:.1} m/s), steps of 1 %", v),
            "V_{1,i} = f1 d / i (paper Eq. 19; Frýba 2001)",
            speeds[best],
            v,
            "m/s",
            Measure::Absolute,
            step * 1.01,
            "within one speed step of the sweep",
        ));
    }
    // Cancellation: one force leaves (almost) no free vibration at v = 2 f1 L / (2k − 1).
    let free_amplitude = |c: f64| -> Result<f64, NotRun> {
        let t_on = SPAN / c;
        Ok(
            passage(n, &[(0.0, 100e3)], c, None, t_on + 2.0 / f1, (1.0 / f1) / 200.0)?
                .iter()
                .filter(|h| h.0 > t_on)
                .fold(0.0, |m, h| nan_max(m, h.1.abs())),
        )
    };
    let v2 = reference::cancellation_speed(f1, SPAN, 2);
    let at = free_amplitude(v2)?;
    let around = nan_min(free_amplitude(0.8 * v2)?, free_amplitude(1.25 * v2)?);
    out.push(check(
        "fem.cancellation_speed",
        &format!("free-vibration amplitude after one force at v = 2 f1 L / 3 ({v2:.1} m/s), relative to the smaller one at 0.8 v and 1.25 v"),
        "cancellation of the free vibration of mode 1 (references.md §3)",
        at / around,
        0.0,
        "",
        Measure::Absolute,
        0.1,
        "mode 1 cancels exactly; the small rest is mode 3 (amplitude ~ (f1/f3)² of mode 1)",
    ));
    Ok(())
}

pub(super) const WINKLER: &str = "fem.winkler_moving_load";

pub(super) fn winkler(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    // A rail (UIC60) on a continuous foundation of 50 MN/m², damped; the load moves at half the
    // critical speed. Springs and dashpots at the nodes (h k, h c) stand for the foundation.
    let (ei, m, kf, cf) = (6.45e6, 60.3, 5e7, 5e4);
    let wb = WinklerBeam {
        ei,
        mass_per_length: m,
        foundation: kf,
        damping: cf,
    };
    let v = 0.5 * wb.critical_speed();
    let h: f64 = if settings.quick { 0.1 } else { 0.05 };
    let length: f64 = 40.0;
    let n = (length / h).round() as usize;
    let (mut model, nodes) = beam_line(n, 0.0, h, ei, m);
    for (i, &nd) in nodes.iter().enumerate() {
        let w = if i == 0 || i == n { 0.5 } else { 1.0 };
        model.springs.push(Spring {
            a: (nd, 2),
            b: None,
            k: w * h * kf,
            c: w * h * cf,
        });
    }
    let sys = assemble(&model).step("assembly")?;
    let line = BeamLine::new(&model, &sys.dofs, &nodes).step("the beam line")?;
    let p = 100e3;
    let x0 = 8.0;
    let size = sys.dofs.len();
    let mut f = Col::<f64>::zeros(size);
    line.add_force(x0, -p, &mut f);
    // Start from the static deflection, so the transient is only the static-to-moving difference.
    let u0 = sys.k.as_ref().partial_piv_lu().solve(&f);
    let dt = h / v / 4.0;
    let mut nm = Newmark::new(
        sys.k.as_ref(),
        sys.m.as_ref(),
        sys.c.as_ref(),
        dt,
        NewmarkParams::default(),
        u0,
        Col::zeros(size),
        &f,
        Par::Seq,
    )
    .step("the Newmark integrator")?;
    let travel = 22.0;
    let steps = (travel / v / dt).round() as usize;
    for s in 1..=steps {
        f.fill(0.0);
        line.add_force(x0 + v * s as f64 * dt, -p, &mut f);
        nm.step(&f);
    }
    let x_load = x0 + v * nm.time;
    let mut worst = 0.0f64;
    let peak = wb.static_deflection(p, 0.0);
    for k in -40..=40 {
        let xi = k as f64 * 0.1;
        let w = -line.displacement(x_load + xi, &nm.u);
        worst = nan_max(worst, (w - wb.moving(p, v, xi)).abs() / peak);
    }
    out.push(check(
        WINKLER,
        &format!("deflection of a damped rail on a Winkler foundation, load at v = v_cr/2 = {v:.0} m/s, ξ in [−4, 4] m after 22 m of travel, elements of {h} m"),
        "steady state by the inverse Fourier transform of P/(EIκ⁴ − mv²κ² + k − icvκ) (references.md §3)",
        worst,
        0.0,
        "",
        Measure::Absolute,
        0.02,
        "relative to the static peak Pβ/2k: the lumped foundation (O(h²)), Δt = h/4v and the decayed start-up transient",
    ));
    Ok(())
}

pub(super) const MOVING_MASS: &str = "fem.moving_mass_at_rest";

pub(super) fn moving_mass(out: &mut Vec<Check>) -> Result<(), NotRun> {
    // A 2 t mass with its weight standing at midspan (a node), suddenly loaded: the Woodbury
    // moving-mass step against a model with the same mass lumped on the node.
    let (mass, g) = (2000.0, 9.81);
    let (model, nodes) = simply_supported(16, SPAN, EI, MASS);
    let mid = nodes[8];
    let mut lumped = model.clone();
    lumped.masses.push(PointMass { at: (mid, 2), mass });
    let sys = assemble(&model).step("assembly")?;
    let sys_l = assemble(&lumped).step("assembly with the lumped mass")?;
    let line = BeamLine::new(&model, &sys.dofs, &nodes).step("the beam line")?;
    let n = sys.dofs.len();
    let mut f = Col::<f64>::zeros(n);
    line.add_force(SPAN / 2.0, -mass * g, &mut f);
    let mut weights = Vec::new();
    line.weights(SPAN / 2.0, &mut weights);
    let masses = [MassAt { mass, weights }];
    let dt = 1e-3;
    let zero = Col::<f64>::zeros(n);
    // Both start at rest with the load on: the moving-mass run gets its initial acceleration
    // from the beam alone, the lumped one from beam + mass, so start both from the static state.
    let u_static = sys.k.as_ref().partial_piv_lu().solve(&f);
    let mut a = Newmark::new(
        sys.k.as_ref(),
        sys.m.as_ref(),
        sys.c.as_ref(),
        dt,
        NewmarkParams::default(),
        u_static.clone(),
        zero.clone(),
        &f,
        Par::Seq,
    )
    .step("the Newmark integrator")?;
    let mut b = Newmark::new(
        sys_l.k.as_ref(),
        sys_l.m.as_ref(),
        sys_l.c.as_ref(),
        dt,
        NewmarkParams::default(),
        u_static,
        zero.clone(),
        &f,
        Par::Seq,
    )
    .step("the Newmark integrator with the lumped mass")?;
    // Then a sudden extra downward force of 10 kN at midspan sets both vibrating.
    let mut f2 = f.clone();
    line.add_force(SPAN / 2.0, -1e4, &mut f2);
    let mut z = MassWorkspace::default();
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for _ in 0..500 {
        a.step_with_masses(&f2, &masses, &mut z);
        b.step(&f2);
        let (wa, wb) = (line.displacement(SPAN / 2.0, &a.u), line.displacement(SPAN / 2.0, &b.u));
        worst = nan_max(worst, (wa - wb).abs());
        scale = nan_max(scale, wb.abs());
    }
    out.push(check(
        MOVING_MASS,
        "a mass standing at a node, integrated as a moving mass (Woodbury on the stored factor), against the same mass lumped on the node, 500 steps",
        "the lumped-mass model, factorised directly (a second method)",
        worst / scale,
        0.0,
        "",
        Measure::Absolute,
        1e-10,
        "the same equations solved two ways: round-off of the capacitance solve",
    ));
    Ok(())
}
