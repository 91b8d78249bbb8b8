use super::*;
use crate::case::derived::rayleigh_speed;

const NUS: [f64; 5] = [0.2, 0.25, 0.3, 0.333, 0.4];

fn cp_over_cs(nu: f64) -> f64 {
    (2.0 * (1.0 - nu) / (1.0 - 2.0 * nu)).sqrt()
}

#[test]
fn rayleigh_ratio_matches_references_and_derived() {
    // ν = 1/4: x_R = (3 + √3)/4 exactly, C_R/C_s = √(2 − 2/√3).
    assert!((rayleigh_speed_ratio(0.25) - (2.0 - 2.0 / 3.0_f64.sqrt()).sqrt()).abs() < 1e-15);
    // references.md §5, printed to 6 decimals.
    assert!((rayleigh_speed_ratio(0.25) - 0.919402).abs() < 5e-7);
    assert!((rayleigh_speed_ratio(0.333) - 0.932476).abs() < 5e-7);
    // crate::case::derived::rayleigh_speed solves the unsquared equation by bisection in ξ.
    for nu in [0.0, 0.1, 0.2, 0.25, 0.2631, 0.3, 0.333, 0.4, 0.45, 0.49] {
        let other = rayleigh_speed(1.0, cp_over_cs(nu));
        assert!((rayleigh_speed_ratio(nu) - other).abs() < 1e-13, "ν = {nu}");
    }
    assert!(rayleigh_speed_ratio(0.6).is_nan());
}

#[test]
fn cubic_roots_are_roots_and_change_type_near_0_2631() {
    for nu in [0.1, 0.25, 0.26, 0.27, 0.333, 0.45] {
        let lamb = LambVertical::new(nu).unwrap();
        let k = lamb.kappa;
        for z in lamb.spurious_roots() {
            let p = ((16.0 * (1.0 - k) * z - 8.0 * (3.0 - 2.0 * k)) * z + 8.0) * z - 1.0;
            assert!(p.norm() < 1e-13, "ν = {nu}: |p| = {}", p.norm());
            // The spurious roots satisfy (1 − 2x)² + 4x√(x − κ)√(x − 1) = 0 (module docs).
            let spur = (1.0 - 2.0 * z).powi(2) + 4.0 * z * (z - k).sqrt() * (z - 1.0).sqrt();
            assert!(spur.norm() < 1e-12, "ν = {nu}: {spur}");
        }
        let complex = lamb.spurious_roots()[0].im != 0.0;
        assert_eq!(complex, nu > 0.2631, "ν = {nu}");
    }
    // ν = 1/4: roots 1/4 and (3 − √3)/4.
    let [a, b] = LambVertical::new(0.25).unwrap().spurious_roots();
    let (lo, hi) = if a.re < b.re { (a.re, b.re) } else { (b.re, a.re) };
    assert!((lo - 0.25).abs() < 1e-14 && (hi - (3.0 - 3.0_f64.sqrt()) / 4.0).abs() < 1e-14);
}

/// Dimensionless times spanning the four regimes at ν = 1/4 (τ_P = 0.57735, τ_R = 1.08766).
fn taus() -> Vec<f64> {
    let mut v: Vec<f64> = (0..600).map(|i| 0.3 + 2.7 * i as f64 / 600.0).collect();
    v.extend([
        0.5773502692,
        0.57736,
        0.999999,
        1.0,
        1.000001,
        1.05,
        1.08,
        1.087,
        1.0876,
        1.0878,
        1.09,
        1.2,
    ]);
    v
}

#[test]
fn kausel_equals_pekeris_at_quarter() {
    // Pekeris 1955 (surds, by hand) against the general closed form (numerical roots).
    let lamb = LambVertical::new(0.25).unwrap();
    let mut max_diff: f64 = 0.0;
    for tau in taus() {
        let (k, p) = (lamb.displacement_factor(tau), pekeris_factor(tau));
        let gap = (tau - lamb.tau_r).abs();
        // Both evaluate 1/√(τ_R² − τ²): relative rounding ~1e-16/gap.
        let tol = 1e-13 * (1.0 + k.abs()) / gap.min(1.0);
        assert!((k - p).abs() <= tol, "τ = {tau}: {k} vs {p}");
        if gap > 1e-3 {
            max_diff = nan_max(max_diff, (k - p).abs());
        }
    }
    eprintln!("max |Kausel − Pekeris| (|τ − τ_R| > 1e-3): {max_diff:e}");
    assert!(max_diff < 1e-13, "{max_diff}");
    // Near the singular arrival, from both sides.
    for eps in [1e-4, 1e-6, 1e-8] {
        let below = lamb.tau_r - eps;
        let (k, p) = (lamb.displacement_factor(below), pekeris_factor(below));
        assert!(((k - p) / p).abs() < 1e-16 / eps + 1e-12, "τ_R − {eps}: {k} vs {p}");
        assert!(k < -1.0, "upward singularity: {k}");
        assert!((lamb.displacement_factor(lamb.tau_r + eps) / (3.0 / (8.0 * PI)) - 1.0).abs() < 1e-14);
    }
    // Dimensional form: P = 1e5 N, G = 50 MPa, r = 7 m, C_s = 160 m/s.
    let (p, g, r, cs) = (1e5, 5e7, 7.0, 160.0);
    for t in [0.01, 0.03, 0.04, 0.045, 0.05, 0.1] {
        let a = pekeris_vertical(p, g, r, cs, t);
        let b = kausel_vertical(p, g, 0.25, r, cs, t);
        assert!((a - b).abs() < 1e-13 * boussinesq_vertical(p, g, 0.25, r), "t = {t}");
    }
    assert_eq!(pekeris_vertical(p, g, r, cs, 0.1), boussinesq_vertical(p, g, 0.25, r));
}

#[test]
fn pekeris_is_continuous_at_p_and_s_arrivals() {
    let s3 = 3.0_f64.sqrt();
    // Zero at τ_P: the bracket is 6 − 6 + √12 − √12.
    assert!(pekeris_factor(1.0 / s3 + 1e-14).abs() < 1e-10);
    assert!(pekeris_factor(1.0 / s3 - 1e-14) == 0.0);
    // Equal limits at τ_S = 1.
    assert!((pekeris_factor(1.0 - 1e-12) - pekeris_factor(1.0)).abs() < 1e-9);
    // The displacement moves upward (against the load) between P and S.
    assert!(pekeris_factor(0.8) < 0.0 && pekeris_factor(1.0) < 0.0);
}

#[test]
fn late_time_is_boussinesq_for_every_nu() {
    // Kausel's closed form after the Rayleigh arrival: the spurious-root terms must cancel.
    for nu in NUS.into_iter().chain([0.0, 0.1, 0.26309, 0.2632, 0.45]) {
        let lamb = LambVertical::new(nu).unwrap();
        for tau in [lamb.tau_r, lamb.tau_r + 1e-9, 1.2, 2.0, 10.0, 1e3] {
            let w = lamb.displacement_factor(tau);
            let expected = (1.0 - nu) / (2.0 * PI);
            assert!(
                ((w - expected) / expected).abs() < 1e-12,
                "ν = {nu}, τ = {tau}: {w} vs {expected}"
            );
        }
        let (p, g, r, cs) = (2e3, 8e7, 3.0, 200.0);
        let u = kausel_vertical(p, g, nu, r, cs, 2.0 * r / cs);
        assert!((u / boussinesq_vertical(p, g, nu, r) - 1.0).abs() < 1e-12);
    }
}

#[test]
fn quadrature_matches_closed_form() {
    // Cagniard–de Hoop integral by quadrature (no cubic, no partial fractions) against Eq. 2.
    let mut report = Vec::new();
    for nu in NUS.into_iter().chain([0.0, 0.26309, 0.45]) {
        let lamb = LambVertical::new(nu).unwrap();
        let mut max_diff: f64 = 0.0;
        let mut samples: Vec<f64> = (1..60)
            .map(|i| lamb.tau_p + (1.6 - lamb.tau_p) * i as f64 / 60.0)
            .collect();
        samples.extend([0.999, 1.0, 1.001, lamb.tau_r - 1e-3, lamb.tau_r + 1e-2, 3.0, 20.0]);
        for tau in samples {
            if (tau - lamb.tau_r).abs() < 1e-4 {
                continue;
            }
            let (c, qd) = (lamb.displacement_factor(tau), cagniard_de_hoop_factor(nu, tau));
            let tol = 1e-11 * (1.0 + c.abs());
            assert!(
                (c - qd).abs() <= tol,
                "ν = {nu}, τ = {tau}: closed {c} vs quadrature {qd}"
            );
            max_diff = nan_max(max_diff, (c - qd).abs());
        }
        report.push((nu, max_diff));
    }
    eprintln!("max |closed − quadrature| per ν: {report:?}");
}

#[test]
fn quadrature_alone_gives_boussinesq_late() {
    // The late-time constancy is a property of integral (1) itself.
    for nu in NUS {
        let gamma = 1.0 / rayleigh_speed_ratio(nu);
        for tau in [gamma + 0.02, 1.5, 4.0, 50.0] {
            let w = cagniard_de_hoop_factor(nu, tau);
            let expected = (1.0 - nu) / (2.0 * PI);
            assert!((w - expected).abs() < 1e-11, "ν = {nu}, τ = {tau}: {w}");
        }
    }
    assert!(cagniard_de_hoop_factor(0.25, 1.0 / rayleigh_speed_ratio(0.25)).is_nan());
}

#[test]
fn closed_form_robust_at_double_root() {
    // ν_c where the spurious roots coincide (discriminant zero): bisection on the root type.
    let (mut lo, mut hi) = (0.25, 0.27);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if LambVertical::new(mid).unwrap().spurious_roots()[0].im == 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!((lo - 0.2631).abs() < 1e-4, "ν_c = {lo}");
    for nu in [lo, hi, lo - 1e-9, hi + 1e-9] {
        let lamb = LambVertical::new(nu).unwrap();
        for tau in [0.7, 0.9, 1.04, 1.5] {
            let (c, qd) = (lamb.displacement_factor(tau), cagniard_de_hoop_factor(nu, tau));
            assert!(
                c.is_finite() && (c - qd).abs() < 1e-11,
                "ν = {nu}, τ = {tau}: {c} vs {qd}"
            );
        }
    }
}

#[test]
fn radial_factor_matches_quadrature_of_w() {
    // Ω(τ_m) = ∫_{τ_m}^∞ w/τ² dτ: closed form against tanh-sinh of the closed-form w.
    for nu in [0.25, 0.3, 0.4] {
        let lamb = LambVertical::new(nu).unwrap();
        let tail = lamb.static_factor() / lamb.tau_r;
        let w_over = |tau: f64| lamb.displacement_factor(tau) / (tau * tau);
        for tau_m in [0.1, lamb.tau_p, 0.6, 0.8, 1.0, 1.05, lamb.tau_r - 1e-3] {
            let lo = tau_m.max(lamb.tau_p);
            let mut num = tail;
            if lo < 1.0 {
                num += tanh_sinh(lo, 1.0, 1e-13, |t, _, _| w_over(t));
            }
            // w ~ (τ_R − τ)^(−1/2): with τ = τ_R − v² the integrand 2v·w/τ² is regular in v;
            // composite Gauss–Legendre (4 panels × 24 points) over v ∈ [0, √(τ_R − max(τ_m, 1))].
            let v_max = (lamb.tau_r - lo.max(1.0)).sqrt();
            let gl = gauss_legendre(24);
            for panel in 0..4 {
                let (v0, v1) = (v_max * panel as f64 / 4.0, v_max * (panel + 1) as f64 / 4.0);
                for &(x, wt) in &gl {
                    let v = 0.5 * (v0 + v1) + 0.5 * (v1 - v0) * x;
                    num += 0.5 * (v1 - v0) * wt * 2.0 * v * w_over(lamb.tau_r - v * v);
                }
            }
            let closed = lamb.radial_factor(tau_m);
            eprintln!(
                "Ω: ν = {nu}, τ_m = {tau_m}: relative difference {:e}",
                (closed - num).abs() / tail
            );
            assert!(
                (closed - num).abs() < 1e-6 * tail,
                "ν = {nu}, τ_m = {tau_m}: {closed} vs {num}"
            );
        }
        assert_eq!(lamb.radial_factor(2.0), lamb.static_factor() / 2.0);
    }
}

#[test]
fn square_settlement_reproduces_references() {
    // references.md §5: centre 0.5611, corner 0.2806 (·(1 − ν)qb/G). The exact corner value
    // is 0.2805494, i.e. 0.2805 to 4 decimals: the printed 0.2806 is half the rounded centre
    // value, so the corner tolerance is 0.6 units of the 4th decimal.
    let (centre, corner) = uniform_square_settlement(1.0, 1.0, 1.0, 0.0);
    assert!((centre - 0.5611).abs() < 5e-5, "{centre}");
    assert!(
        (corner - 0.2806).abs() < 6e-5 && (corner - 0.28055).abs() < 1e-6,
        "{corner}"
    );
    let (q, b, g, nu) = (5e4, 2.0, 3e7, 0.333);
    let (c, k) = uniform_square_settlement(q, b, g, nu);
    let scale = (1.0 - nu) * q * b / g;
    assert!((c / scale - 0.561099).abs() < 1e-6 && (k / scale - 0.280549).abs() < 1e-6);
    // The triangle formula at the centre and the corners.
    assert!((uniform_square_settlement_at(q, b, g, nu, [0.0, 0.0]) - c).abs() < 1e-15 * c);
    for x in [[1.0, 1.0], [-1.0, 1.0], [1.0, -1.0]] {
        assert!((uniform_square_settlement_at(q, b, g, nu, x) - k).abs() < 1e-14 * k);
    }
}

/// ∫∫ dA/ρ over the square by composite Gauss–Legendre (8×8 cells, 16 points): an independent
/// check of the triangle formula where the integrand is smooth (x outside the square).
fn brute_inverse_distance(side: f64, x: [f64; 2]) -> f64 {
    let gl = gauss_legendre(16);
    let cells = 8;
    let hc = side / cells as f64;
    let mut sum = 0.0;
    for i in 0..cells {
        for j in 0..cells {
            let (cx, cy) = (-0.5 * side + (i as f64 + 0.5) * hc, -0.5 * side + (j as f64 + 0.5) * hc);
            for &(u, wu) in &gl {
                for &(v, wv) in &gl {
                    let (px, py) = (cx + 0.5 * hc * u, cy + 0.5 * hc * v);
                    sum += wu * wv * 0.25 * hc * hc / ((px - x[0]).hypot(py - x[1]));
                }
            }
        }
    }
    sum
}

#[test]
fn square_integral_matches_brute_force_outside() {
    for x in [[1.5, 0.3], [0.7, 0.0], [-0.9, 1.4], [3.0, -2.0]] {
        let exact = square_inverse_distance_integral(1.0, x);
        let brute = brute_inverse_distance(1.0, x);
        assert!((exact - brute).abs() < 1e-10 * exact, "{x:?}: {exact} vs {brute}");
    }
}

#[test]
fn rigid_foundation_stiffnesses() {
    let (g, nu) = (4e7, 0.3);
    assert!((rigid_circle_stiffness(g, nu, 1.5) - 4.0 * g * 1.5 / 0.7).abs() < 1e-6);
    let (lo, hi) = rigid_square_stiffness_range(g, nu, 1.0);
    assert!((lo - 4.5 * g / 0.7).abs() < 1e-6 && (hi - 4.7 * g / 0.7).abs() < 1e-6);
    // A circle of the square's area (a = 2B/√π) gives 4.51·GB/(1 − ν): inside the range.
    let equal_area = rigid_circle_stiffness(g, nu, 2.0 / PI.sqrt());
    assert!(equal_area > lo && equal_area < hi);
}

#[test]
fn patch_late_time_is_static_and_early_time_zero() {
    let (q, side, g, nu, cs) = (1e4, 1.0, 5e7, 0.333, 400.0);
    for x in [[0.0_f64, 0.0], [0.5, 0.5], [0.2, -0.1], [1.5, 0.3], [-2.0, 3.0]] {
        let far = (x[0].abs() + 0.5).hypot(x[1].abs() + 0.5);
        let t_static = 1.01 * far / (cs * rayleigh_speed_ratio(nu));
        let u = patch_vertical(q, side, g, nu, cs, x, t_static);
        let expected = uniform_square_settlement_at(q, side, g, nu, x);
        assert!(((u - expected) / expected).abs() < 1e-11, "{x:?}: {u} vs {expected}");
    }
    // Before the P wave from the nearest point of the patch arrives: zero.
    let cp = cs * cp_over_cs(nu);
    // (For a point outside, the signed triangles cancel only to rounding.)
    let early = patch_vertical(q, side, g, nu, cs, [1.5, 0.0], 0.99 / cp);
    assert!(
        early.abs() < 1e-12 * uniform_square_settlement_at(q, side, g, nu, [1.5, 0.0]),
        "{early}"
    );
    assert_eq!(patch_vertical(q, side, g, nu, cs, [0.0, 0.0], 0.0), 0.0);
}

/// Midpoint sum of the point solution over the patch (n × n cells).
fn patch_midpoint(lamb: &LambVertical, side: f64, x: [f64; 2], t: f64, n: usize) -> f64 {
    let h = side / n as f64;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (px, py) = (-0.5 * side + (i as f64 + 0.5) * h, -0.5 * side + (j as f64 + 0.5) * h);
            let r = (px - x[0]).hypot(py - x[1]);
            sum += h * h / r * lamb.displacement_factor(t / r);
        }
    }
    sum
}

#[test]
fn patch_converges_to_midpoint_convolution_before_rayleigh() {
    // End-to-end against a midpoint sum of the point solution (q = G = C_s = 1), x = (2.8, 0.3),
    // patch distances ρ ∈ [2.3, 3.40]. At t = 1.6 the P circle (radius t/τ_P = 2.99) crosses
    // the patch, at t = 2.35 the S circle (radius 2.35); the Rayleigh circle (radius t/τ_R)
    // stays short of the patch, so the kernel is bounded with square-root kinks and the
    // midpoint sum converges. Assert that the error falls with n and ends below 1e-4.
    let (side, nu) = (1.0, 0.3);
    let lamb = LambVertical::new(nu).unwrap();
    let x = [2.8, 0.3];
    for t in [1.6, 2.35] {
        assert!(t < 0.97 * lamb.tau_r * 2.3);
        let exact = patch_vertical(1.0, side, 1.0, nu, 1.0, x, t);
        let errors: Vec<f64> = [25, 100, 400]
            .iter()
            .map(|&n| ((patch_midpoint(&lamb, side, x, t, n) - exact) / exact).abs())
            .collect();
        eprintln!("t = {t}: patch {exact:e}, midpoint relative errors {errors:?}");
        assert!(
            errors[1] < errors[0] && errors[2] < errors[1] && errors[2] < 1e-4,
            "{errors:?}"
        );
    }
}

#[test]
fn patch_near_midpoint_convolution_across_rayleigh() {
    // The Rayleigh circle crosses the patch: the kernel has an integrable (ρ − C_R t)^(−1/2)
    // ring and the midpoint sum converges slowly and unevenly; 2 % at n = 800.
    let (side, nu) = (1.0, 0.3);
    let lamb = LambVertical::new(nu).unwrap();
    let (x, t) = ([1.2, 0.4], 1.3);
    let exact = patch_vertical(1.0, side, 1.0, nu, 1.0, x, t);
    let error = ((patch_midpoint(&lamb, side, x, t, 800) - exact) / exact).abs();
    assert!(error < 2e-2, "{error}");
}

#[test]
fn rationalised_denominator_is_rayleigh_times_conjugate() {
    // D(x) = (1 − 2x)⁴ − 16x²(x − κ)(x − 1) = −p(x) = R(s)·R̄(s), used by the quadrature above s = 1.
    for nu in [0.0, 0.25, 0.4] {
        let k = kappa_of(nu);
        for s in [0.7, 0.95, 1.02, 1.3, 2.0] {
            let x: f64 = s * s;
            let d = (1.0 - 2.0 * x).powi(4) - 16.0 * x * x * (x - k) * (x - 1.0);
            assert!((d + rayleigh_cubic(k, x)).abs() < 1e-12 * (1.0 + d.abs()));
            let eta_a = Complex64::new(x - k, 0.0).sqrt() * Complex64::i();
            let eta_b = if s < 1.0 {
                Complex64::new((1.0 - x).sqrt(), 0.0)
            } else {
                Complex64::new(0.0, (x - 1.0).sqrt())
            };
            let r = (1.0 - 2.0 * x).powi(2) + 4.0 * x * eta_a * eta_b;
            let r_conj = (1.0 - 2.0 * x).powi(2) - 4.0 * x * eta_a * eta_b;
            assert!((r * r_conj - d).norm() < 1e-12 * (1.0 + d.abs()), "ν = {nu}, s = {s}");
        }
    }
}

#[test]
fn checks_pass() {
    for c in checks(Settings { quick: true }) {
        assert!(c.passed, "{c:?}");
    }
}
