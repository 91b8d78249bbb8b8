use super::*;

/// A 20 m span with f1 = 5 Hz, m = 15 t/m.
fn beam(zeta: Vec<f64>, modes: usize) -> SimplySupportedBeam {
    let span: f64 = 20.0;
    let m = 1.5e4;
    let f1 = 5.0;
    let r = 2.0 * span * span * f1 / PI; // √(EI/m)
    SimplySupportedBeam {
        span,
        ei: m * r * r,
        mass_per_length: m,
        zeta,
        modes,
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Reference: references.md §3, f_n = n²π/(2L²)·√(EI/m); and the mode shape sin(jπx/L)
/// satisfying EI φ'''' = m ω² φ (finite differences).
#[test]
fn omega_formula() {
    let b = beam(vec![], 5);
    assert!(rel(b.frequency(1), 5.0) < 1e-14);
    for j in 1..=6usize {
        let f_ref = (j * j) as f64 * PI / (2.0 * b.span * b.span) * (b.ei / b.mass_per_length).sqrt();
        assert!(rel(b.frequency(j), f_ref) < 1e-14, "f_{j}");
        assert!(rel(b.omega(j), 2.0 * PI * f_ref) < 1e-14);
        assert!(rel(b.omega(j), (j * j) as f64 * b.omega(1)) < 1e-14);
        // EI φ'''' − m ω² φ = 0 by a 5-point fourth difference at x = 0.37 L.
        let phi = |x: f64| (j as f64 * PI * x / b.span).sin();
        let x = 0.37 * b.span;
        let h = 0.01;
        let d4 = (phi(x + 2.0 * h) - 4.0 * phi(x + h) + 6.0 * phi(x) - 4.0 * phi(x - h) + phi(x - 2.0 * h)) / h.powi(4);
        let lhs = b.ei * d4;
        let rhs = b.mass_per_length * b.omega(j).powi(2) * phi(x);
        assert!(rel(lhs, rhs) < 1e-4, "mode {j}: {lhs} vs {rhs}");
    }
    assert!(rel(b.static_midspan(1e5), 1e5 * 8000.0 / (48.0 * b.ei)) < 1e-15);
}

/// The numerical helpers: 16-point Gauss-Legendre is exact for degree 31; E(z) continuous
/// across the |z| = 0.5 switch.
#[test]
fn helpers() {
    let (x, w) = gauss_legendre16();
    assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
    for p in 0..32 {
        let num: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum();
        let exact = if p % 2 == 1 { 0.0 } else { 2.0 / (p as f64 + 1.0) };
        assert!((num - exact).abs() < 1e-14, "degree {p}: {num} vs {exact}");
    }
    for &(re, im) in &[(0.3, 0.39), (-0.2, 0.45), (0.0, 0.4999), (0.1, -0.48)] {
        let z = C64::new(re, im);
        let direct = (z.exp() - C64::new(1.0, 0.0)) / z;
        assert!((exprel(z) - direct).abs() < 1e-14);
    }
    assert!((exprel(C64::new(0.0, 0.0)) - C64::new(1.0, 0.0)).abs() == 0.0);
}

/// Second formula for the modal response: Frýba's closed form against the Duhamel integral
/// in E(z) form, and both against RK4 integration of the modal equation (ODE of references.md §3).
#[test]
fn modal_closed_form_vs_duhamel_vs_rk4() {
    // (ω, ζ, Ω): off resonance, damped, near resonance, exact undamped resonance.
    let cases = [
        (10.0, 0.0, 3.0),
        (10.0, 0.05, 6.0),
        (10.0, 0.02, 10.0),
        (10.0, 0.3, 25.0),
        (10.0, 0.0, 10.0),
        (10.0, 1e-5, 10.0 * (1.0 + 1e-6)),
    ];
    for &(om, z, big) in &cases {
        let t_exit = 2.0;
        let m = Mode::from_parameters(om, z, big, t_exit);
        let closed_ok = matches!(m.on, OnSpan::Closed { .. });
        // RK4 of q̈ + 2ζω q̇ + ω² q = sin Ωt from rest.
        let dt = 1e-4;
        let rhs = |t: f64, q: f64, v: f64| (v, (big * t).sin() - 2.0 * z * om * v - om * om * q);
        let (mut q, mut v, mut t) = (0.0, 0.0, 0.0);
        let scale = 1.0 / (om * om);
        let mut worst: f64 = 0.0;
        for step in 1..=20000 {
            let (k1q, k1v) = rhs(t, q, v);
            let (k2q, k2v) = rhs(t + dt / 2.0, q + dt / 2.0 * k1q, v + dt / 2.0 * k1v);
            let (k3q, k3v) = rhs(t + dt / 2.0, q + dt / 2.0 * k2q, v + dt / 2.0 * k2v);
            let (k4q, k4v) = rhs(t + dt, q + dt * k3q, v + dt * k3v);
            q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            t = step as f64 * dt;
            if step % 500 == 0 {
                let (qd, vd) = m.on_span_duhamel(t);
                worst = nan_max(nan_max(worst, (qd - q).abs() / scale), (vd - v).abs() / (scale * om));
                if closed_ok {
                    let (qc, vc) = m.on_span_closed(t);
                    worst = nan_max(nan_max(worst, (qc - q).abs() / scale), (vc - v).abs() / (scale * om));
                    assert!((qc - qd).abs() / scale < 1e-12, "closed vs Duhamel q at {t}");
                    assert!((vc - vd).abs() / (scale * om) < 1e-12, "closed vs Duhamel v");
                }
            }
        }
        assert!(worst < 1e-9, "case {:?}: RK4 difference {worst}", (om, z, big));
    }
    // Exact undamped resonance: q = (sin ωt − ωt cos ωt)/(2ω²).
    let m = Mode::from_parameters(10.0, 0.0, 10.0, 2.0);
    assert!(matches!(m.on, OnSpan::Duhamel));
    for &t in &[0.01f64, 0.3, 1.7] {
        let exact = ((10.0 * t).sin() - 10.0 * t * (10.0 * t).cos()) / 200.0;
        assert!((m.on_span(t).0 - exact).abs() < 1e-15, "t = {t}");
    }
}

/// Frýba 1972 / references.md §3: the response is continuous (w, ẇ, and ẅ since sin jπ = 0)
/// when the load leaves the span at t = L/c.
#[test]
fn continuity_at_exit() {
    let b = beam(vec![0.02, 0.01, 0.03, 0.0, 0.02, 0.01], 6);
    let p = 1.7e5;
    for &alpha in &[0.15, 0.6, 1.0, 1.7] {
        let c = alpha * 2.0 * b.frequency(1) * b.span;
        let t_exit = b.span / c;
        for &x in &[0.5 * b.span, 0.3 * b.span] {
            let eps = 1e-11 * t_exit;
            let lo = b.moving_force(p, c, x, t_exit - eps);
            let hi = b.moving_force(p, c, x, t_exit + eps);
            let at = b.moving_force(p, c, x, t_exit);
            let ws = b.static_midspan(p);
            let w1 = b.omega(1);
            assert!((hi.0 - lo.0).abs() < 1e-9 * ws, "w jump at alpha {alpha}");
            assert!((hi.1 - lo.1).abs() < 1e-8 * ws * w1, "w' jump at alpha {alpha}");
            assert!((hi.2 - lo.2).abs() < 1e-6 * ws * w1 * w1, "w'' jump at alpha {alpha}");
            assert!((at.0 - lo.0).abs() < 1e-9 * ws);
        }
    }
    // Before entry: zero.
    assert_eq!(b.moving_force(p, 50.0, 10.0, -1e-3), (0.0, 0.0, 0.0));
}

/// ẇ and ẅ against centred finite differences of w and ẇ, on and off the span.
#[test]
fn derivatives_by_finite_differences() {
    let b = beam(vec![0.02, 0.01, 0.03, 0.0, 0.02, 0.01, 0.0, 0.05], 8);
    let p = 1.0e5;
    let ws = b.static_midspan(p);
    let w1 = b.omega(1);
    let mut worst_v: f64 = 0.0;
    let mut worst_a: f64 = 0.0;
    for &alpha in &[0.2, 0.55, 1.0] {
        let c = alpha * 2.0 * b.frequency(1) * b.span;
        let t_exit = b.span / c;
        let h = 1e-6 / b.frequency(8);
        for &frac in &[0.13, 0.5, 0.87, 1.3, 2.9] {
            let t = frac * t_exit;
            for &x in &[0.5 * b.span, 0.21 * b.span] {
                let (_, v, a) = b.moving_force(p, c, x, t);
                let (wp, vp, _) = b.moving_force(p, c, x, t + h);
                let (wm, vm, _) = b.moving_force(p, c, x, t - h);
                worst_v = nan_max(worst_v, ((wp - wm) / (2.0 * h) - v).abs() / (ws * w1));
                worst_a = nan_max(worst_a, ((vp - vm) / (2.0 * h) - a).abs() / (ws * w1 * w1));
            }
        }
    }
    eprintln!("FD: worst velocity error {worst_v:.2e}, acceleration {worst_a:.2e} (scaled)");
    assert!(worst_v < 1e-6 && worst_a < 1e-5);
}

/// Superposition: one load with zero offset is moving_force; an offset d delays by d/c.
#[test]
fn row_superposition() {
    let b = beam(vec![0.02; 5], 5);
    let c = 60.0;
    for &t in &[0.05, 0.2, 0.45, 0.9] {
        let one = b.moving_force(2e5, c, 7.0, t);
        let row = b.moving_forces(&[(0.0, 2e5)], c, 7.0, t);
        assert_eq!(one, row);
        let d = 5.0;
        let delayed = b.moving_forces(&[(d, 2e5)], c, 7.0, t + d / c);
        assert!((delayed.0 - one.0).abs() <= 1e-12 * one.0.abs().max(1e-6));
        let two = b.moving_forces(&[(0.0, 2e5), (d, 1e5)], c, 7.0, t);
        let sum = one.0 + b.moving_force(1e5, c, 7.0, t - d / c).0;
        assert!((two.0 - sum).abs() < 1e-15);
    }
}

/// Frýba 1972: a very slow load (α → 0) at midspan gives the static P L³/(48 EI). The modal
/// static series 96/π⁴ Σ_{odd j ≤ n} j⁻⁴ converges like 1/j⁴: error 1.45 % (1 mode), 0.23 %
/// (3 modes), 0.08 % (5 modes). The dynamic part is O(α).
#[test]
fn slow_load_static_limit() {
    let p = 1e5;
    let mut errors = Vec::new();
    for &(alpha, modes) in &[(1e-3, 5usize), (1e-6, 1), (1e-6, 3), (1e-6, 5), (1e-6, 9)] {
        let b = beam(vec![], modes);
        let c = alpha * 2.0 * b.frequency(1) * b.span;
        let t = 0.5 * b.span / c;
        let w = b.moving_force(p, c, 0.5 * b.span, t).0;
        let err = rel(w, b.static_midspan(p));
        // Static modal series truncation.
        let series: f64 = (1..=modes)
            .filter(|j| j % 2 == 1)
            .map(|j| 1.0 / (j as f64).powi(4))
            .sum();
        let trunc = 1.0 - 96.0 / PI.powi(4) * series;
        errors.push((alpha, modes, err, trunc));
        if alpha < 1e-5 {
            assert!((err - trunc).abs() < 1e-5, "{modes} modes: {err} vs series {trunc}");
        }
    }
    eprintln!("slow load (alpha, modes, error, series truncation): {errors:?}");
    assert!(errors[0].2 < 5e-3);
}

/// references.md §3: the undamped DAF of midspan deflection peaks near α ≈ 0.6 at about 1.73.
#[test]
fn daf_peak() {
    let mut out = Vec::new();
    for &modes in &[1usize, 5] {
        let f = |a: f64| dynamic_amplification(a, 0.0, modes);
        // Coarse scan, then golden section in α.
        let mut best = (0.0, f64::NEG_INFINITY);
        let mut a = 0.40;
        while a <= 0.90 + 1e-12 {
            let v = f(a);
            if v > best.1 {
                best = (a, v);
            }
            a += 0.02;
        }
        let (am, vm) = golden_max(&f, best.0 - 0.02, best.0 + 0.02, 1e-5);
        out.push((modes, am, vm, f(0.6)));
        assert!(rel(vm, 1.73) < 0.01, "{modes} modes: max DAF {vm} at alpha {am}");
        assert!(rel(f(0.6), 1.73) < 0.01);
    }
    eprintln!("DAF (modes, alpha at max, max, DAF(0.6)): {out:?}");
    // Slow limit of the DAF: → 1 (+O(α)).
    let slow = dynamic_amplification(0.01, 0.0, 9);
    eprintln!("DAF(alpha = 0.01, 9 modes) = {slow}");
    assert!((slow - 1.0).abs() < 0.02);
    // The refined maximum against brute-force dense sampling.
    let alpha = 0.37;
    let b = SimplySupportedBeam {
        span: 1.0,
        ei: 1.0,
        mass_per_length: 1.0,
        zeta: vec![],
        modes: 3,
    };
    let c = alpha * 2.0 * b.frequency(1);
    let t_end = 1.0 / c + 1.0 / b.frequency(1);
    let n = 400_000;
    let dense = (0..=n)
        .map(|i| b.moving_force(1.0, c, 0.5, t_end * i as f64 / n as f64).0)
        .fold(f64::NEG_INFINITY, nan_max)
        / b.static_midspan(1.0);
    let daf = dynamic_amplification(alpha, 0.0, 3);
    assert!(daf >= dense - 1e-12 && daf - dense < 1e-7, "{daf} vs dense {dense}");
    // Damping lowers it.
    assert!(dynamic_amplification(0.6, 0.05, 3) < dynamic_amplification(0.6, 0.0, 3));
}

/// Amplitude of the single-mode free vibration, referred to the time t, from w and ẇ at midspan.
fn amplitude(b: &SimplySupportedBeam, state: (f64, f64, f64)) -> f64 {
    let z = b.zeta.first().copied().unwrap_or(0.0);
    let om = b.omega(1);
    let sigma = z * om;
    let wd = om * (1.0 - z * z).sqrt();
    (state.0 * state.0 + ((state.1 + sigma * state.0) / wd).powi(2)).sqrt()
}

/// references.md §3 (row of forces): at V_{1,i} = f1 d / i the free-vibration amplitude after N
/// loads is |1 − e^{−2πζiN}|/|1 − e^{−2πζi}| times that of one load.
#[test]
fn row_of_loads_at_resonance() {
    let d = 18.7;
    let n = 10;
    let mut out = Vec::new();
    for &(zeta, i) in &[(0.01, 1usize), (0.02, 1), (0.01, 2), (0.0, 1)] {
        let b = beam(vec![zeta], 1);
        let v = resonance_speed(b.frequency(1), d, i);
        let loads: Vec<(f64, f64)> = (0..n).map(|k| (k as f64 * d, 1.5e5)).collect();
        let t_exit = b.span / v;
        let single = amplitude(&b, b.moving_force(1.5e5, v, 0.5 * b.span, t_exit));
        let t_last = (n - 1) as f64 * d / v + t_exit;
        let row = amplitude(&b, b.moving_forces(&loads, v, 0.5 * b.span, t_last));
        let ratio = row / single;
        let x = 2.0 * PI * zeta * i as f64;
        let expected = if zeta == 0.0 {
            n as f64
        } else {
            (1.0 - (-x * n as f64).exp()).abs() / (1.0 - (-x).exp()).abs()
        };
        out.push((zeta, i, ratio, expected));
        assert!(rel(ratio, expected) < 0.02, "zeta {zeta}, i {i}: {ratio} vs {expected}");
    }
    eprintln!("row of 10 loads at resonance (zeta, i, ratio, formula): {out:?}");
}

/// ERRI D214 / references.md §3: the undamped single-mode free vibration left by one load is
/// 2Fα|cos(π/2α)|/(ω²|1 − α²|) (a second formula); it vanishes at v_k = 2 f1 L/(2k − 1), k ≥ 2,
/// and tends to Fπ/(2ω²) at k = 1 (α = 1).
#[test]
fn cancellation_speeds() {
    let b = beam(vec![], 1);
    let p = 1e5;
    let f = 2.0 * p / (b.mass_per_length * b.span);
    let om = b.omega(1);
    let scale = f / (om * om);
    let residual = |v: f64| amplitude(&b, b.moving_force(p, v, 0.5 * b.span, b.span / v));
    let mut out = Vec::new();
    for k in 2..=6 {
        let v = cancellation_speed(b.frequency(1), b.span, k);
        let r = residual(v) / scale;
        out.push((k, v, r));
        assert!(r < 1e-12, "k = {k}: residual {r}");
    }
    let r1 = residual(cancellation_speed(b.frequency(1), b.span, 1)) / scale;
    out.push((1, cancellation_speed(b.frequency(1), b.span, 1), r1));
    assert!((r1 - PI / 2.0).abs() < 1e-12, "k = 1: {r1}");
    for &alpha in &[0.2, 0.45, 0.7, 0.999, 1.3, 2.5] {
        let v = alpha * 2.0 * b.frequency(1) * b.span;
        let formula = 2.0 * alpha * (PI / (2.0 * alpha)).cos().abs() / (1.0 - alpha * alpha).abs();
        assert!((residual(v) / scale - formula).abs() < 1e-10, "alpha {alpha}");
    }
    eprintln!("cancellation (k, v, residual / (F/ω²)): {out:?}");
    // Resonance speeds: the time between loads is i periods.
    assert!(rel(18.7 / resonance_speed(4.0, 18.7, 3), 3.0 / 4.0) < 1e-15);
}

/// Paper Eqs. 3-5: ζ(ω_i) = ζ_i and ζ(ω_j) = ζ_j; the equal-ζ closed form; the minimum
/// √(α0α1) at √(α0/α1).
#[test]
fn rayleigh() {
    let (wi, wj) = (2.0 * PI * 3.1, 2.0 * PI * 30.0);
    let (a0, a1) = rayleigh_coefficients(0.02, wi, 0.035, wj);
    assert!(rel(rayleigh_zeta(a0, a1, wi), 0.02) < 1e-14);
    assert!(rel(rayleigh_zeta(a0, a1, wj), 0.035) < 1e-14);
    let z = 0.025;
    let (b0, b1) = rayleigh_coefficients(z, wi, z, wj);
    assert!(rel(b0, 2.0 * z * wi * wj / (wi + wj)) < 1e-14);
    assert!(rel(b1, 2.0 * z / (wi + wj)) < 1e-14);
    assert!(rel(rayleigh_zeta(b0, b1, wi), z) < 1e-14 && rel(rayleigh_zeta(b0, b1, wj), z) < 1e-14);
    let w_min = (b0 / b1).sqrt();
    let z_min = rayleigh_zeta(b0, b1, w_min);
    assert!(rel(z_min, (b0 * b1).sqrt()) < 1e-14);
    for &f in &[0.9, 0.99, 1.01, 1.1] {
        assert!(rayleigh_zeta(b0, b1, w_min * f) > z_min);
    }
    assert!(rayleigh_zeta(b0, b1, 0.5 * (wi + wj)) < z && rayleigh_zeta(b0, b1, 2.0 * wj) > z);
}

fn track() -> WinklerBeam {
    WinklerBeam {
        ei: 6.42e6,
        mass_per_length: 120.0,
        foundation: 2.5e7,
        damping: 0.0,
    }
}

/// Hetényi 1946: ∫ k w dξ = P (numerically); EI w'''' + k w = 0 off the load and the shear jump
/// EI[w''']₀₋^₀₊ = P.
#[test]
fn winkler_static() {
    let t = track();
    let p = 1e5;
    let beta = t.beta();
    let lim = 40.0 / beta;
    // Symmetric: integrate [0, lim] with panels of Gauss-Legendre.
    let f = |x: f64| t.foundation * t.static_deflection(p, x);
    let half = adaptive_gl(&f, 0.0, lim, 1e-9 * p);
    assert!(rel(2.0 * half, p) < 1e-10, "∫kw = {}", 2.0 * half);
    assert!(t.static_deflection(p, 1.3) == t.static_deflection(p, -1.3));
    let w0 = p * beta / (2.0 * t.foundation);
    assert!(rel(t.static_deflection(p, 0.0), w0) < 1e-15);
    let h = 1e-2;
    for &xi in &[0.4, 1.1, 2.5, -0.7] {
        let w = |x: f64| t.static_deflection(p, x);
        let d4 = (w(xi + 2.0 * h) - 4.0 * w(xi + h) + 6.0 * w(xi) - 4.0 * w(xi - h) + w(xi - 2.0 * h)) / h.powi(4);
        assert!((t.ei * d4 + t.foundation * w(xi)).abs() < 1e-4 * t.foundation * w0);
    }
}

/// Third derivative (dimensionless, W = w/(Pβ/2k), u = βξ) at u by a centred difference.
fn d3(f: &dyn Fn(f64) -> f64, u: f64, h: f64) -> f64 {
    (f(u + 2.0 * h) - 2.0 * f(u + h) + 2.0 * f(u - h) - f(u - 2.0 * h)) / (2.0 * h.powi(3))
}

/// Kenney 1954 / references.md §3: the undamped closed form satisfies W''''/4 + α²W'' + W = 0
/// off the load with the jump ΔW''' = 8 (i.e. EI Δw''' = P), is symmetric, → static as v → 0.
#[test]
fn winkler_undamped_closed_form() {
    let t = track();
    let p = 1e5;
    let beta = t.beta();
    let w0 = p * beta / (2.0 * t.foundation);
    let vcr = t.critical_speed();
    for &alpha in &[0.3, 0.7, 0.95] {
        let v = alpha * vcr;
        let big_w = |u: f64| t.moving_undamped(p, v, u / beta).unwrap() / w0;
        let h = 1e-2;
        for &u in &[0.5, 1.7, -0.9, -3.0] {
            let d4 = (big_w(u + 2.0 * h) - 4.0 * big_w(u + h) + 6.0 * big_w(u) - 4.0 * big_w(u - h)
                + big_w(u - 2.0 * h))
                / h.powi(4);
            let d2 = (big_w(u + h) - 2.0 * big_w(u) + big_w(u - h)) / (h * h);
            let res = d4 / 4.0 + alpha * alpha * d2 + big_w(u);
            assert!(res.abs() < 1e-3, "alpha {alpha} u {u}: residual {res}");
            assert!((big_w(u) - big_w(-u)).abs() < 1e-15);
        }
        // One-sided third derivatives at 0+ and 0-: centred differences at 4h and 8h from
        // the load, extrapolated linearly to 0.
        let hh = 1e-3;
        let side = |sg: f64| 2.0 * d3(&big_w, sg * 4.0 * hh, hh) - d3(&big_w, sg * 8.0 * hh, hh);
        let jump = side(1.0) - side(-1.0);
        assert!((jump - 8.0).abs() < 1e-3, "alpha {alpha}: jump {jump}");
    }
    assert!(t.moving_undamped(p, vcr, 0.0).is_none());
    assert!(t.moving_undamped(p, 1.2 * vcr, 0.0).is_none());
    // v → 0: static (difference O(α²)).
    for &xi in &[0.0, 0.8, -2.0, 5.0] {
        let v = 1e-4 * vcr;
        let d = t.moving_undamped(p, v, xi).unwrap() - t.static_deflection(p, xi);
        assert!(d.abs() < 1e-7 * w0, "xi {xi}: {d}");
    }
}

/// Residue sum: w/(Pβ/2k) = 2i Σ_{Im r > 0} e^{iru}/Q'(r) for u ≥ 0 and −2i Σ_{Im r < 0} for
/// u < 0, with r the roots of Q(s) = s⁴/4 − α²s² + 1 − iγs (Durand-Kerner, Newton polish).
fn winkler_residues(alpha: f64, gamma: f64, u: f64) -> f64 {
    // Monic 4Q: s⁴ − 4α² s² − 4iγ s + 4.
    let coef = [
        C64::new(4.0, 0.0),
        C64::new(0.0, -4.0 * gamma),
        C64::new(-4.0 * alpha * alpha, 0.0),
        C64::new(0.0, 0.0),
    ];
    let poly = |s: C64| -> C64 {
        let mut acc = C64::new(1.0, 0.0);
        for k in (0..4).rev() {
            acc = acc * s + coef[k];
        }
        acc
    };
    let dpoly = |s: C64| -> C64 {
        // 4s³ + 3a3 s² + 2a2 s + a1
        C64::new(4.0, 0.0) * s * s * s + coef[3] * s * s * 3.0 + coef[2] * s * 2.0 + coef[1]
    };
    let mut r = [
        C64::new(0.4, 0.9),
        C64::new(0.4, 0.9),
        C64::new(0.4, 0.9),
        C64::new(0.4, 0.9),
    ];
    let mut z = C64::new(1.0, 0.0);
    for ri in r.iter_mut() {
        *ri = z;
        z = z * C64::new(0.4, 0.9);
    }
    for _ in 0..500 {
        for i in 0..4 {
            let mut den = C64::new(1.0, 0.0);
            for j in 0..4 {
                if i != j {
                    den = den * (r[i] - r[j]);
                }
            }
            r[i] = r[i] - poly(r[i]) / den;
        }
    }
    for ri in r.iter_mut() {
        for _ in 0..5 {
            *ri = *ri - poly(*ri) / dpoly(*ri);
        }
    }
    let mut sum = C64::new(0.0, 0.0);
    for ri in r {
        // Q'(r) = dpoly(r)/4.
        let dq = dpoly(ri) / 4.0;
        let upper = ri.im > 0.0;
        if (u >= 0.0) == upper {
            sum = sum + (C64::new(0.0, 1.0) * ri * u).exp() / dq;
        }
    }
    let i2 = if u >= 0.0 {
        C64::new(0.0, 2.0)
    } else {
        C64::new(0.0, -2.0)
    };
    let w = i2 * sum;
    assert!(w.im.abs() < 1e-9, "residue sum not real: {w:?}");
    w.re
}

/// The quadrature of `moving` against (a) the undamped closed form with c = 0 and c = 0⁺,
/// (b) the residue sum for damped cases, to 1e-8 of Pβ/2k.
#[test]
fn winkler_moving_quadrature() {
    let base = track();
    let p = 1e5;
    let beta = base.beta();
    let w0 = p * beta / (2.0 * base.foundation);
    let vcr = base.critical_speed();
    let mut worst_cf: f64 = 0.0;
    for &alpha in &[0.1, 0.5, 0.8, 0.95, 0.99] {
        let v = alpha * vcr;
        for &damping in &[0.0, 1e-9] {
            let t = WinklerBeam {
                damping,
                ..base.clone()
            };
            for &u in &[0.0, 0.3, -0.3, 1.0, -2.2, 4.0, 9.5, -15.0] {
                let xi = u / beta;
                let q = t.moving(p, v, xi);
                let cf = t.moving_undamped(p, v, xi).unwrap();
                worst_cf = nan_max(worst_cf, (q - cf).abs() / w0);
            }
        }
    }
    let mut worst_res: f64 = 0.0;
    for &alpha in &[0.2, 0.6, 0.9, 1.0, 1.4] {
        for &gamma in &[0.01, 0.1, 0.5, 2.0] {
            let v = alpha * vcr;
            let damping = gamma * base.foundation / (v * beta);
            let t = WinklerBeam {
                damping,
                ..base.clone()
            };
            for &u in &[0.0, 0.5, -0.5, 2.0, -3.0, 7.0, -12.0] {
                let q = t.moving(p, v, u / beta) / w0;
                let r = winkler_residues(alpha, gamma, u);
                worst_res = nan_max(worst_res, (q - r).abs());
            }
        }
    }
    // And the residue sum against the undamped closed form (γ = 0, α < 1).
    let mut worst_rc: f64 = 0.0;
    for &alpha in &[0.3, 0.9] {
        for &u in &[0.0, 1.0, -2.0] {
            let cf = base.moving_undamped(p, alpha * vcr, u / beta).unwrap() / w0;
            worst_rc = nan_max(worst_rc, (winkler_residues(alpha, 0.0, u) - cf).abs());
        }
    }
    eprintln!(
        "Winkler quadrature: vs closed form {worst_cf:.2e}, vs residues {worst_res:.2e}; residues vs closed form {worst_rc:.2e} (of Pβ/2k)"
    );
    assert!(worst_cf < 1e-8 && worst_res < 1e-8 && worst_rc < 1e-10);
    // v = 0 is static.
    assert!((base.moving(p, 0.0, 0.7) - base.static_deflection(p, 0.7)).abs() < 1e-15 * w0);
}

/// The damped steady state satisfies W''''/4 + α²W'' − γW' + W = 0 off the load (the
/// physical sign of c ∂w/∂t = −c v w') and lags: the peak is behind the load (ξ < 0).
#[test]
fn winkler_damped_lags() {
    let base = track();
    let p = 1e5;
    let beta = base.beta();
    let w0 = p * beta / (2.0 * base.foundation);
    let vcr = base.critical_speed();
    let mut peaks = Vec::new();
    for &(alpha, gamma) in &[(0.5, 0.2), (0.8, 0.5), (0.3, 0.05)] {
        let v = alpha * vcr;
        let damping = gamma * base.foundation / (v * beta);
        let t = WinklerBeam {
            damping,
            ..base.clone()
        };
        let big_w = |u: f64| t.moving(p, v, u / beta) / w0;
        let h = 0.05;
        for &u in &[1.0, -1.3, 2.4] {
            let d4 = (big_w(u + 2.0 * h) - 4.0 * big_w(u + h) + 6.0 * big_w(u) - 4.0 * big_w(u - h)
                + big_w(u - 2.0 * h))
                / h.powi(4);
            let d2 = (big_w(u + h) - 2.0 * big_w(u) + big_w(u - h)) / (h * h);
            let d1 = (big_w(u + h) - big_w(u - h)) / (2.0 * h);
            let res = d4 / 4.0 + alpha * alpha * d2 - gamma * d1 + big_w(u);
            let wrong = d4 / 4.0 + alpha * alpha * d2 + gamma * d1 + big_w(u);
            assert!(res.abs() < 3e-3, "residual {res} at u {u}");
            assert!(wrong.abs() > 10.0 * res.abs());
        }
        let (u_peak, w_peak) = golden_max(&big_w, -1.5, 0.5, 1e-7);
        peaks.push((alpha, gamma, u_peak / beta, w_peak));
        assert!(u_peak < -1e-3, "peak at u = {u_peak}");
        assert!(big_w(u_peak) > big_w(0.0));
    }
    eprintln!("damped Winkler peaks (alpha, gamma, xi_peak m, w_peak/(Pβ/2k)): {peaks:?}");
}

/// Performance: 50 loads × 20 modes for 2000 time steps.
#[test]
fn row_performance() {
    let b = beam(vec![0.01; 20], 20);
    let loads: Vec<(f64, f64)> = (0..50).map(|k| (k as f64 * 4.0, 1.7e5)).collect();
    let start = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..2000 {
        acc += b.moving_forces(&loads, 80.0, 10.0, i as f64 * 1e-3).0;
    }
    let el = start.elapsed().as_secs_f64();
    eprintln!("2000 calls of moving_forces (50 loads, 20 modes): {el:.3} s ({acc:.3e})");
    assert!(acc.is_finite());
}

#[test]
fn timoshenko_tends_to_euler_bernoulli_for_a_slender_beam() {
    // A slender steel beam (L/h = 1000): shear and rotary inertia vanish.
    let (h, b, l) = (0.01, 0.02, 10.0);
    let beam = TimoshenkoBeam {
        span: l,
        young: 210e9,
        shear_modulus: 81e9,
        density: 7850.0,
        area: b * h,
        second_moment: b * h.powi(3) / 12.0,
        shear_area: 5.0 / 6.0 * b * h,
    };
    let eb = SimplySupportedBeam {
        span: l,
        ei: beam.young * beam.second_moment,
        mass_per_length: beam.density * beam.area,
        zeta: vec![],
        modes: 1,
    };
    // First-order correction for rotary inertia and shear: ω/ω_EB ≈ 1 − ½k²(I/A)(1 + E/κG).
    let k = PI / l;
    let leading = 1.0
        - 0.5 * k * k * beam.second_moment / beam.area
            * (1.0 + beam.young * beam.area / (beam.shear_modulus * beam.shear_area));
    let ratio = beam.omega(1) / eb.omega(1);
    assert!((ratio - leading).abs() < 1e-10, "{ratio} {leading}");
    assert!(ratio < 1.0);
    // A deep beam is softer: h = L/5.
    let deep = TimoshenkoBeam {
        second_moment: b * 2.0f64.powi(3) / 12.0,
        area: b * 2.0,
        shear_area: 5.0 / 6.0 * b * 2.0,
        ..beam
    };
    let eb_deep = deep.young * deep.second_moment;
    let w_eb = (PI / l).powi(2) * (eb_deep / (deep.density * deep.area)).sqrt();
    assert!(deep.omega(1) < 0.95 * w_eb);
    assert_eq!(eccentric_support_factor(12.0, 0.0), 1.0);
    assert!((eccentric_support_factor(12.0, 0.6785) - 0.9699).abs() < 1e-4);
}
