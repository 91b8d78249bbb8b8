//! Time integration: Rayleigh damping against its two target ratios, Newmark's order of
//! accuracy and its energy balance.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Col, Mat, Par};

use super::{EI, MASS, SPAN, TWO_PI, convergence_plot, simply_supported};
use crate::fem::assembly::assemble;
use crate::fem::damping::Rayleigh;
use crate::fem::modes::dense_modes;
use crate::fem::moving::BeamLine;
use crate::fem::newmark::{Newmark, NewmarkParams};
use crate::output::svg::{Plot, Series, Style};
use crate::verify::reference;
use crate::verify::{Check, Measure, NotRun, Step, check, nan_max};

pub(super) const RAYLEIGH: &[&str] = &[
    "fem.rayleigh_coefficients",
    "fem.rayleigh_modal_damping",
    "fem.rayleigh_exact_at_mode_4",
];

pub(super) fn rayleigh(out: &mut Vec<Check>) -> Result<(), NotRun> {
    let (model, _) = simply_supported(16, SPAN, EI, MASS);
    let sys = assemble(&model).step("assembly")?;
    let modes = dense_modes(sys.k.as_ref(), sys.m.as_ref(), 6).step("the modes")?;
    let (wi, wj) = (modes.omega[0], modes.omega[3]);
    let r = Rayleigh::from_two_modes(0.02, wi, 0.02, wj);
    let (a0, a1) = reference::rayleigh_coefficients(0.02, wi, 0.02, wj);
    out.push(check(
        "fem.rayleigh_coefficients",
        &format!(
            "α0 = {:.4} 1/s and α1 = {:.4e} s from ζ = 2 % at modes 1 and 4",
            r.alpha0, r.alpha1
        ),
        "paper Eq. 5, α0 = 2ζω_iω_j/(ω_i+ω_j), α1 = 2ζ/(ω_i+ω_j)",
        (r.alpha0 - a0).abs() / a0 + (r.alpha1 - a1).abs() / a1,
        0.0,
        "",
        Measure::Absolute,
        1e-14,
        "the same formula evaluated twice, round-off",
    ));
    // Damping of each mode from the complex eigenvalues of the damped system (state space).
    let c = r.matrix(sys.m.as_ref(), sys.k.as_ref(), sys.c.as_ref());
    let n = sys.dofs.len();
    let minv = sys.m.as_ref().partial_piv_lu().inverse();
    let mk = &minv * &sys.k;
    let mc = &minv * &c;
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(i == j - n)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    });
    let eigs = a.eigenvalues().step("the eigenvalues of the state matrix")?;
    let mut zetas: Vec<(f64, f64)> = eigs
        .iter()
        .filter(|l| l.im > 0.0)
        .map(|l| {
            let w = (l.re * l.re + l.im * l.im).sqrt();
            (w, -l.re / w)
        })
        .collect();
    zetas.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut worst = 0.0f64;
    for &(w, z) in zetas.iter().take(6) {
        worst = nan_max(worst, (z - reference::rayleigh_zeta(a0, a1, w)).abs());
    }
    // A backward-stable eigensolver moves each eigenvalue by about ε‖A‖; ζ = −Re λ/|λ| of the
    // lowest mode moves by that over |λ_1|. Ten times that is the tolerance.
    let norm_a = a.norm_l2();
    let lambda1 = zetas.first().map_or(1.0, |x| x.0);
    let tolerance = 10.0 * f64::EPSILON * norm_a / lambda1;
    let mut plot = Plot::new(
        "Rayleigh damping of the beam: ζ = 2 % at modes 1 and 4",
        "frequency (Hz)",
        "damping ratio ζ (%)",
    );
    let tau = std::f64::consts::TAU;
    let top = zetas.iter().take(6).next_back().map_or(1.0, |x| x.0);
    let curve: Vec<f64> = (1..=200).map(|i| top * 1.1 * i as f64 / 200.0).collect();
    plot.series.push(Series {
        label: "hst, complex eigenvalues of the damped beam".into(),
        x: zetas.iter().take(6).map(|x| x.0 / tau).collect(),
        y: zetas.iter().take(6).map(|x| 100.0 * x.1).collect(),
        style: Style::Points,
    });
    plot.series.push(Series {
        label: "ζ(ω) = α0/(2ω) + α1ω/2 (paper Eq. 4)".into(),
        x: curve.iter().map(|w| w / tau).collect(),
        y: curve
            .iter()
            .map(|&w| 100.0 * reference::rayleigh_zeta(a0, a1, w))
            .collect(),
        style: Style::Dashed,
    });
    plot.y_range = Some((0.0, 10.0));
    plot.hlines.push((2.0, "the target, 2 %".into()));
    out.push(check(
        "fem.rayleigh_modal_damping",
        "damping ratio of the 6 lowest modes from the complex eigenvalues of the damped beam (worst absolute difference)",
        "ζ(ω) = α0/(2ω) + α1ω/2 (paper Eq. 4): Rayleigh damping leaves the modes uncoupled",
        worst,
        0.0,
        "",
        Measure::Absolute,
        tolerance,
        "10 ε ‖A‖ / |λ_1|: the eigenvalue perturbation of a backward-stable solver on the 2n state matrix",
    ).with_plot(plot));
    let z4 = zetas.get(3).map_or(f64::NAN, |x| x.1);
    out.push(check(
        "fem.rayleigh_exact_at_mode_4",
        "damping ratio of mode 4 from the complex eigenvalues",
        "ζ = 2 % exactly at the two chosen modes",
        z4,
        0.02,
        "",
        Measure::Absolute,
        tolerance,
        "10 ε ‖A‖ / |λ_1|, as above",
    ));
    Ok(())
}

pub(super) const NEWMARK: &[&str] = &["fem.newmark_order_sdof", "fem.newmark_order_beam", "fem.newmark_energy"];

pub(super) fn newmark(out: &mut Vec<Check>) -> Result<(), NotRun> {
    // A single DOF, m = 1, k = (2π)², free vibration from u = 1: exact cos(2πt), compared at
    // t = 1.25 T where the phase error shows linearly (at t = T it would show squared).
    let error_at = |dt: f64| -> f64 {
        let k = Mat::<f64>::from_fn(1, 1, |_, _| TWO_PI * TWO_PI);
        let m = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
        let c = Mat::<f64>::zeros(1, 1);
        let f = Col::<f64>::zeros(1);
        let Ok(mut nm) = Newmark::new(
            k.as_ref(),
            m.as_ref(),
            c.as_ref(),
            dt,
            NewmarkParams::default(),
            Col::from_fn(1, |_| 1.0),
            Col::zeros(1),
            &f,
            Par::Seq,
        ) else {
            return f64::NAN;
        };
        let steps = (1.25 / dt).round() as usize;
        for _ in 0..steps {
            nm.step(&f);
        }
        (nm.u[0] - (TWO_PI * nm.time).cos()).abs()
    };
    let (e1, e2, e3) = (error_at(0.01), error_at(0.005), error_at(0.0025));
    let order = ((e1 / e2).log2() + (e2 / e3).log2()) / 2.0;
    let plot = convergence_plot(
        "Newmark, one degree of freedom: displacement error at 1.25 periods",
        "time step Δt (s)",
        "|u − cos 2πt|",
        &[0.01, 0.005, 0.0025],
        &[e1, e2, e3],
        2.0,
        "Δt² (second order)",
    );
    out.push(check(
        "fem.newmark_order_sdof",
        &format!("observed order of the displacement error at 1.25 periods, Δt = T/100, T/200, T/400 (errors {e1:.2e}, {e2:.2e}, {e3:.2e})"),
        "average acceleration is second order (Newmark 1959; Hughes, The FEM, §9.1)",
        order,
        2.0,
        "",
        Measure::Absolute,
        0.05,
        "asymptotic range: the ratio is 4 to within 2 %",
    ).with_plot(plot));
    // The beam: free vibration from a mix of its modes 1 and 3 (1 mm and 0.3 mm at their
    // peaks), against modal superposition of the same discrete system, exact in time.
    let (model, nodes) = simply_supported(16, SPAN, EI, MASS);
    let sys = assemble(&model).step("assembly")?;
    let line = BeamLine::new(&model, &sys.dofs, &nodes).step("the beam line")?;
    let n = sys.dofs.len();
    let modes = dense_modes(sys.k.as_ref(), sys.m.as_ref(), 3).step("the modes")?;
    let scale1 = 1e-3 / line.displacement(SPAN / 2.0, &modes.shapes.col(0).to_owned());
    let scale3 = 0.3e-3 / line.displacement(SPAN / 2.0, &modes.shapes.col(2).to_owned());
    let u0 = Col::<f64>::from_fn(n, |i| scale1 * modes.shapes[(i, 0)] + scale3 * modes.shapes[(i, 2)]);
    let t_end = 0.1;
    // Midspan deflection of the exact solution at time t.
    let mid1 = line.displacement(SPAN / 2.0, &Col::<f64>::from_fn(n, |i| scale1 * modes.shapes[(i, 0)]));
    let mid3 = line.displacement(SPAN / 2.0, &Col::<f64>::from_fn(n, |i| scale3 * modes.shapes[(i, 2)]));
    let exact_mid = |t: f64| mid1 * (modes.omega[0] * t).cos() + mid3 * (modes.omega[2] * t).cos();
    let zero = Col::<f64>::zeros(n);
    // The largest error over the history, relative to the initial midspan deflection.
    let err = |dt: f64| -> f64 {
        let Ok(mut nm) = Newmark::new(
            sys.k.as_ref(),
            sys.m.as_ref(),
            sys.c.as_ref(),
            dt,
            NewmarkParams::default(),
            u0.clone(),
            Col::zeros(n),
            &zero,
            Par::Seq,
        ) else {
            return f64::NAN;
        };
        let mut worst = 0.0f64;
        for _ in 0..(t_end / dt).round() as usize {
            nm.step(&zero);
            worst = nan_max(worst, (line.displacement(SPAN / 2.0, &nm.u) - exact_mid(nm.time)).abs());
        }
        worst / (mid1 + mid3).abs()
    };
    let t3 = TWO_PI / modes.omega[2];
    let (b1, b2, b3) = (err(t3 / 200.0), err(t3 / 400.0), err(t3 / 800.0));
    let order = ((b1 / b2).log2() + (b2 / b3).log2()) / 2.0;
    let plot = convergence_plot(
        "Newmark, beam in free vibration in modes 1 and 3: largest midspan error over 0.1 s",
        "time step Δt (s)",
        "largest |w − w_exact| / w(0)",
        &[t3 / 200.0, t3 / 400.0, t3 / 800.0],
        &[b1, b2, b3],
        2.0,
        "Δt² (second order)",
    );
    out.push(check(
        "fem.newmark_order_beam",
        &format!("observed order on the 16-element beam in free vibration in modes 1 and 3, largest midspan error over 0.1 s, Δt = T3/200, /400, /800 (errors {b1:.2e}, {b2:.2e}, {b3:.2e})"),
        "modal superposition of the same discrete system, exact in time",
        order,
        2.0,
        "",
        Measure::Absolute,
        0.1,
        "asymptotic range: at 200 steps or more per period of the faster mode the ratio is 4 within 7 %",
    ).with_plot(plot));
    // Energy: undamped free vibration conserves ½vᵀMv + ½uᵀKu exactly (average acceleration).
    let energy = |u: &Col<f64>, v: &Col<f64>| -> f64 {
        let ku = &sys.k * u;
        let mv = &sys.m * v;
        0.5 * (u.transpose() * &ku + v.transpose() * &mv)
    };
    let e0 = energy(&u0, &Col::zeros(n));
    let drift = Newmark::new(
        sys.k.as_ref(),
        sys.m.as_ref(),
        sys.c.as_ref(),
        1e-3,
        NewmarkParams::default(),
        u0.clone(),
        Col::zeros(n),
        &zero,
        Par::Seq,
    )
    .map(|mut nm| {
        let mut worst = 0.0f64;
        for _ in 0..2000 {
            nm.step(&zero);
            worst = nan_max(worst, (energy(&nm.u, &nm.v) - e0).abs() / e0);
        }
        worst
    })
    .unwrap_or(f64::NAN);
    out.push(check(
        "fem.newmark_energy",
        "largest relative change of the energy over 2000 undamped free steps of the beam",
        "average acceleration conserves the energy of a linear undamped system exactly",
        drift,
        0.0,
        "",
        Measure::Absolute,
        1e-10,
        "round-off accumulating over 2000 steps",
    ));
    Ok(())
}
