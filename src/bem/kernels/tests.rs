use super::*;

type Mat = [[f64; 3]; 3];
const ZERO: Mat = [[0.0; 3]; 3];

const SOIL: Medium = PAPER_SOIL;
/// A second medium, ν = 1/4 (C_p = √3 C_s), so no identity holds only for one ν.
fn quarter() -> Medium {
    Medium {
        cs: 250.0,
        cp: 250.0 * 3f64.sqrt(),
        rho: 1700.0,
    }
}
/// Time step of the tests [s]: C_s Δt = 0.8 m, C_p Δt ≈ 1.6 m for the paper's soil.
const DT: f64 = 0.002;

/// xorshift64*, seeded: reproducible random points without a dependency.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn unit(&mut self) -> [f64; 3] {
        loop {
            let v = [
                2.0 * self.uniform() - 1.0,
                2.0 * self.uniform() - 1.0,
                2.0 * self.uniform() - 1.0,
            ];
            let n = distance(v);
            if n > 0.1 && n < 1.0 {
                return [v[0] / n, v[1] / n, v[2] / n];
            }
        }
    }
    fn point(&mut self, r_min: f64, r_max: f64) -> [f64; 3] {
        let r = r_min + (r_max - r_min) * self.uniform();
        let u = self.unit();
        [r * u[0], r * u[1], r * u[2]]
    }
}

use crate::verify::bem::{max_abs, max_diff};
fn add(a: &mut Mat, b: &Mat) {
    for i in 0..3 {
        for k in 0..3 {
            a[i][k] += b[i][k];
        }
    }
}

/// The closed-form kernels without the near-field shortcut and the lag early exit.
fn general_g(medium: &Medium, r_vec: [f64; 3], dt: f64, lag: usize) -> Mat {
    let geo = geometry(r_vec);
    displacement_from_radial(medium, &geo, &radial(medium, geo.r, dt, StepWeight { lag: lag as f64 }))
}
fn general_h(medium: &Medium, r_vec: [f64; 3], normal: [f64; 3], dt: f64, lag: usize) -> Mat {
    let geo = geometry(r_vec);
    traction_from_radial(
        medium,
        &geo,
        normal,
        &radial(medium, geo.r, dt, HatWeight { lag: lag as f64 }),
    )
}
/// ∫ u*(s) Λ(s/Δt − q) ds: the displacement integral whose x-gradient, through Hooke's law,
/// must be H_q.
fn hat_displacement(medium: &Medium, r_vec: [f64; 3], dt: f64, lag: usize) -> Mat {
    let geo = geometry(r_vec);
    displacement_from_radial(medium, &geo, &radial(medium, geo.r, dt, HatWeight { lag: lag as f64 }))
}

/// Traction p_ik = λ n_i u_lk,l + μ (u_ik,j + u_jk,i) n_j of the displacement kernel `field`,
/// differentiated by central differences in x with step h [m].
fn fd_traction(medium: &Medium, field: impl Fn([f64; 3]) -> Mat, r_vec: [f64; 3], normal: [f64; 3], h: f64) -> Mat {
    // grad[j][i][k] = ∂u_ik/∂x_j
    let mut grad = [ZERO; 3];
    for (j, g) in grad.iter_mut().enumerate() {
        let mut plus = r_vec;
        let mut minus = r_vec;
        plus[j] += h;
        minus[j] -= h;
        let (up, um) = (field(plus), field(minus));
        for i in 0..3 {
            for k in 0..3 {
                g[i][k] = (up[i][k] - um[i][k]) / (2.0 * h);
            }
        }
    }
    let (mu, lambda) = (medium.shear_modulus(), medium.lame_lambda());
    let mut p = ZERO;
    for k in 0..3 {
        let div = grad[0][0][k] + grad[1][1][k] + grad[2][2][k];
        for i in 0..3 {
            let mut shear = 0.0;
            for j in 0..3 {
                shear += (grad[j][i][k] + grad[i][j][k]) * normal[j];
            }
            p[i][k] = lambda * normal[i] * div + mu * shear;
        }
    }
    p
}

/// Distance of the retarded times τ_j from the nearest step boundary (the kernels' kinks).
fn kink_distance(medium: &Medium, r: f64, dt: f64) -> f64 {
    let (a, b) = retarded_steps(medium, r, dt);
    (a - a.round()).abs().min((b - b.round()).abs())
}

#[test]
fn medium_constants() {
    // shared/references.md §5: C_s = 400, C_p = 799.4 m/s ⇒ ν = 0.3330.
    assert!((SOIL.poisson() - 0.3330).abs() < 5e-5, "{}", SOIL.poisson());
    assert!((quarter().poisson() - 0.25).abs() < 1e-14);
    assert_eq!(SOIL.shear_modulus(), 1900.0 * 400.0 * 400.0);
    let (mu, lambda, nu) = (SOIL.shear_modulus(), SOIL.lame_lambda(), SOIL.poisson());
    // ν = λ / (2(λ + μ)), to round-off.
    assert!((nu - lambda / (2.0 * (lambda + mu))).abs() < 1e-15);
}

/// Test 1. The traction kernel against Hooke's law applied to a central finite difference of
/// the hat-weighted displacement integral ∫u* Λ ds (which has no δ' terms), at random points,
/// normals and every non-zero lag; and the static Kelvin pair the same way.
/// Tolerance 1e-6 relative: O(h²) truncation with h = 2e-5 m against kink distances ≥ 1e-3
/// steps (≥ 0.8 mm) and r ≥ 0.3 m, plus round-off ε r/h ≈ 1e-10.
#[test]
fn traction_matches_finite_difference_of_displacement() {
    let mut rng = Rng(0x5eed_0001);
    let h = 2e-5;
    let mut worst: f64 = 0.0;
    let mut checked = 0;
    for medium in [SOIL, quarter()] {
        let mut points = 0;
        while points < 12 {
            let r_vec = rng.point(0.3, 20.0);
            let r = distance(r_vec);
            if kink_distance(&medium, r, DT) < 1e-3 {
                continue;
            }
            points += 1;
            let normal = rng.unit();
            for lag in nonzero_lags(&medium, r, DT) {
                let exact = h_kernel(&medium, r_vec, normal, DT, lag);
                let fd = fd_traction(&medium, |x| hat_displacement(&medium, x, DT, lag), r_vec, normal, h);
                let scale = max_abs(&exact).max(max_abs(&kelvin_traction(&medium, r_vec, normal)));
                worst = worst.max(max_diff(&exact, &fd) / scale);
                checked += 1;
            }
            let kelvin = kelvin_traction(&medium, r_vec, normal);
            let fd = fd_traction(&medium, |x| kelvin_displacement(&medium, x), r_vec, normal, h);
            worst = worst.max(max_diff(&kelvin, &fd) / max_abs(&kelvin));
        }
    }
    println!("test 1: {checked} kernels, max relative error {worst:.2e}");
    assert!(checked > 100, "{checked}");
    assert!(worst < 1e-6, "max relative error {worst:e}");
}

// Test 2, Σ_q G_q and Σ_q H_q against the Kelvin kernels, is the verification check
// `bem.lag_sums_kelvin_g` / `_h` (verify::bem).

/// Test 3. For r ≤ C_s Δt the current-step kernels are the Kelvin kernels and every history lag
/// vanishes: exactly in the public kernels (they return the Kelvin kernels there), and to
/// round-off (1e-13 relative) in the general closed form, including H_1 = 0, which holds only
/// because ∫ s p* ds = 0. Just beyond r = C_s Δt it fails: the bound is sharp.
#[test]
fn near_field_kernels_are_elastostatic() {
    let mut rng = Rng(0x5eed_0003);
    let mut worst: f64 = 0.0;
    for medium in [SOIL, quarter()] {
        let c2dt = medium.cs * DT;
        for trial in 0..30 {
            // The last trial sits exactly on the bound r = C_s Δt.
            let r_vec = if trial == 29 {
                let u = rng.unit();
                [c2dt * u[0], c2dt * u[1], c2dt * u[2]]
            } else {
                rng.point(0.01 * c2dt, c2dt)
            };
            let r = distance(r_vec);
            let normal = rng.unit();
            assert_eq!(nonzero_lags(&medium, r, DT), 0..=0);
            if r > c2dt {
                continue; // the unit vector's round-off pushed it just outside
            }
            let kg = kelvin_displacement(&medium, r_vec);
            let kh = kelvin_traction(&medium, r_vec, normal);
            assert_eq!(g_kernel(&medium, r_vec, DT, 0), kg);
            assert_eq!(h_kernel(&medium, r_vec, normal, DT, 0), kh);
            for lag in 1..4 {
                assert_eq!(g_kernel(&medium, r_vec, DT, lag), ZERO);
                assert_eq!(h_kernel(&medium, r_vec, normal, DT, lag), ZERO);
            }
            worst = worst.max(max_diff(&general_g(&medium, r_vec, DT, 0), &kg) / max_abs(&kg));
            worst = worst.max(max_diff(&general_h(&medium, r_vec, normal, DT, 0), &kh) / max_abs(&kh));
            worst = worst.max(max_abs(&general_g(&medium, r_vec, DT, 1)) / max_abs(&kg));
            worst = worst.max(max_abs(&general_h(&medium, r_vec, normal, DT, 1)) / max_abs(&kh));
        }
        // Sharpness: 5 % beyond C_s Δt the history lag 1 is O(1), not round-off.
        let r_vec = [1.05 * c2dt, 0.0, 0.0];
        let normal = [0.6, 0.0, 0.8];
        let kg = kelvin_displacement(&medium, r_vec);
        let kh = kelvin_traction(&medium, r_vec, normal);
        assert!(max_abs(&g_kernel(&medium, r_vec, DT, 1)) > 1e-3 * max_abs(&kg));
        assert!(max_abs(&h_kernel(&medium, r_vec, normal, DT, 1)) > 1e-2 * max_abs(&kh));
        assert_eq!(nonzero_lags(&medium, 1.05 * c2dt, DT), 0..=2);
    }
    println!("test 3: general closed form vs Kelvin, max relative error {worst:.2e}");
    assert!(worst < 1e-13, "{worst:e}");
}

/// Test 4. Causality and compact support: the general closed form (without the early exit)
/// is exactly zero for every lag outside `nonzero_lags` (before the P wave arrives, and after
/// the S wave and the hat have passed), and the range is tight: G and H are non-zero at its
/// first lag, H at its last, and G exactly zero at its last. Pinned counters for the paper's
/// soil.
#[test]
fn kernels_vanish_outside_their_support() {
    // τ1 = 10/(799.4·0.002) = 6.255, τ2 = 12.5 ⇒ lags 6..=13: 8 kernels, 7 for G.
    assert_eq!(nonzero_lags(&SOIL, 10.0, DT), 6..=13);
    // Mesh diameter D = 30 m: the last lag is ⌈D/(C_s Δt)⌉ = 38 (shared/references.md §5).
    assert_eq!(*nonzero_lags(&SOIL, 30.0, DT).end(), 38);
    let mut rng = Rng(0x5eed_0004);
    for medium in [SOIL, quarter()] {
        for _ in 0..40 {
            let r_vec = rng.point(medium.cs * DT * 1.001, 30.0);
            let r = distance(r_vec);
            let normal = rng.unit();
            let lags = nonzero_lags(&medium, r, DT);
            let (lo, hi) = (*lags.start(), *lags.end());
            for lag in (0..lo).chain(hi + 1..hi + 6) {
                assert_eq!(general_g(&medium, r_vec, DT, lag), ZERO, "G lag {lag} of {lags:?}");
                assert_eq!(
                    general_h(&medium, r_vec, normal, DT, lag),
                    ZERO,
                    "H lag {lag} of {lags:?}"
                );
                assert_eq!(g_kernel(&medium, r_vec, DT, lag), ZERO);
                assert_eq!(h_kernel(&medium, r_vec, normal, DT, lag), ZERO);
            }
            assert_eq!(general_g(&medium, r_vec, DT, hi), ZERO);
            assert_eq!(g_kernel(&medium, r_vec, DT, hi), ZERO);
            assert_ne!(g_kernel(&medium, r_vec, DT, lo), ZERO);
            assert_ne!(h_kernel(&medium, r_vec, normal, DT, lo), ZERO);
            assert_ne!(h_kernel(&medium, r_vec, normal, DT, hi), ZERO);
            // The public kernels are the general closed form inside the support.
            for lag in lags {
                assert_eq!(g_kernel(&medium, r_vec, DT, lag), general_g(&medium, r_vec, DT, lag));
                assert_eq!(
                    h_kernel(&medium, r_vec, normal, DT, lag),
                    general_h(&medium, r_vec, normal, DT, lag)
                );
            }
        }
    }
}

/// Test 5. Symmetry and reciprocity: G_ik = G_ki and G(−r) = G(r) (exactly: u*_ik(x, ξ) =
/// u*_ki(ξ, x)); H(−r, n) = −H(r, n) and H linear in n (exactly up to 1 ulp-level round-off);
/// rotation covariance G(Rr) = R G Rᵀ, H(Rr, Rn) = R H Rᵀ to 1e-12 relative.
#[test]
fn symmetry_reciprocity_and_frame_invariance() {
    let mut rng = Rng(0x5eed_0005);
    let mut worst: f64 = 0.0;
    for medium in [SOIL, quarter()] {
        for _ in 0..20 {
            let r_vec = rng.point(0.1, 25.0);
            let neg = [-r_vec[0], -r_vec[1], -r_vec[2]];
            let n1 = rng.unit();
            let n2 = rng.unit();
            let (alpha, beta) = (0.7, -1.3);
            let n12 = [
                alpha * n1[0] + beta * n2[0],
                alpha * n1[1] + beta * n2[1],
                alpha * n1[2] + beta * n2[2],
            ];
            // Rotation by angle θ about a random axis (Rodrigues).
            let axis = rng.unit();
            let theta = 2.0 * PI * rng.uniform();
            let (s, c) = theta.sin_cos();
            let mut rot = ZERO;
            for i in 0..3 {
                for j in 0..3 {
                    let cross = match (i, j) {
                        (0, 1) => -axis[2],
                        (0, 2) => axis[1],
                        (1, 0) => axis[2],
                        (1, 2) => -axis[0],
                        (2, 0) => -axis[1],
                        (2, 1) => axis[0],
                        _ => 0.0,
                    };
                    rot[i][j] = if i == j { c } else { 0.0 } + s * cross + (1.0 - c) * axis[i] * axis[j];
                }
            }
            let apply = |v: [f64; 3]| {
                let mut out = [0.0; 3];
                for i in 0..3 {
                    out[i] = rot[i][0] * v[0] + rot[i][1] * v[1] + rot[i][2] * v[2];
                }
                out
            };
            let conjugate = |m: &Mat| {
                let mut out = ZERO;
                for i in 0..3 {
                    for k in 0..3 {
                        for a in 0..3 {
                            for b in 0..3 {
                                out[i][k] += rot[i][a] * m[a][b] * rot[k][b];
                            }
                        }
                    }
                }
                out
            };
            for lag in nonzero_lags(&medium, distance(r_vec), DT) {
                let g = g_kernel(&medium, r_vec, DT, lag);
                let h = h_kernel(&medium, r_vec, n1, DT, lag);
                for i in 0..3 {
                    for k in 0..3 {
                        assert_eq!(g[i][k], g[k][i]);
                    }
                }
                assert_eq!(g_kernel(&medium, neg, DT, lag), g);
                let scale_h = max_abs(&h).max(1e-300);
                let h_neg = h_kernel(&medium, neg, n1, DT, lag);
                let mut sum = h;
                add(&mut sum, &h_neg);
                worst = worst.max(max_abs(&sum) / scale_h);
                let mut lin = h_kernel(&medium, r_vec, n2, DT, lag);
                for row in lin.iter_mut() {
                    for v in row.iter_mut() {
                        *v *= beta;
                    }
                }
                for i in 0..3 {
                    for k in 0..3 {
                        lin[i][k] += alpha * h[i][k];
                    }
                }
                let h12 = h_kernel(&medium, r_vec, n12, DT, lag);
                worst = worst.max(max_diff(&h12, &lin) / max_abs(&h12).max(scale_h));
                let g_rot = g_kernel(&medium, apply(r_vec), DT, lag);
                let h_rot = h_kernel(&medium, apply(r_vec), apply(n1), DT, lag);
                // Rotation moves r by round-off; away from kinks that changes the kernel by
                // round-off only.
                if kink_distance(&medium, distance(r_vec), DT) > 1e-9 {
                    worst = worst.max(max_diff(&g_rot, &conjugate(&g)) / max_abs(&g).max(1e-300));
                    worst = worst.max(max_diff(&h_rot, &conjugate(&h)) / scale_h);
                }
            }
        }
    }
    println!("test 5: max relative error {worst:.2e}");
    assert!(worst < 1e-12, "{worst:e}");
}

/// 3-point Gauss-Legendre on [a, b]: exact for the piecewise quadratic integrands below.
fn gauss3(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let x = (0.6f64).sqrt();
    half * (5.0 / 9.0 * f(mid - half * x) + 8.0 / 9.0 * f(mid) + 5.0 / 9.0 * f(mid + half * x))
}

/// Test 6. The kernels against numerical quadrature in time of the time-domain solution:
/// u* as printed in shared/references.md §5 and its traction in the time domain,
///
/// 4πρ p* = P_R t [H1 − H2] + P_1 δ1 + P_2 δ2 + P_1' δ1' + P_2' δ2',
///
/// where each P is the Hooke map of (a', b/r, b') of one term: R: (3/r⁴, 3/r⁴, −9/r⁴);
/// δ1: (1, 1, −4)/(c1²r²); δ2: (−2, −1, 4)/(c2²r²); δ1': (0, 0, −1)/(c1³r); δ2': (−1, 0, 1)/(c2³r)
/// (∂_r H(t − r/c) = −δ(t − r/c)/c, ∂_r δ(t − r/c) = −δ'(t − r/c)/c). The regular part is
/// integrated by Gauss-Legendre on the pieces between step boundaries; ∫δ_j w = w(t_j) and
/// ∫δ_j' w = −w'(t_j) with w' a one-sided difference quotient of the hat. Tolerance 1e-10
/// relative to the largest kernel of the pair: the quadrature is exact for these polynomials,
/// the difference quotient (step 1e-4 Δt) is exact away from kinks (random points ≥ 1e-3 steps
/// from them) up to round-off ε/1e-4.
#[test]
fn kernels_match_time_domain_quadrature() {
    let mut rng = Rng(0x5eed_0006);
    let (mut worst_g, mut worst_h): (f64, f64) = (0.0, 0.0);
    for medium in [SOIL, quarter()] {
        let (c1, c2) = (medium.cp, medium.cs);
        let mut points = 0;
        while points < 15 {
            let r_vec = rng.point(0.2, 25.0);
            let r = distance(r_vec);
            if kink_distance(&medium, r, DT) < 1e-3 {
                continue;
            }
            points += 1;
            let normal = rng.unit();
            let gamma = [r_vec[0] / r, r_vec[1] / r, r_vec[2] / r];
            let (t1, t2) = (r / c1, r / c2);
            let four_pi_rho = 4.0 * PI * medium.rho;
            // u* = S t [H1 − H2] + D1 δ1 + D2 δ2 (references.md §5, literally).
            let (mut s_mat, mut d1, mut d2) = (ZERO, ZERO, ZERO);
            for i in 0..3 {
                for k in 0..3 {
                    let delta = if i == k { 1.0 } else { 0.0 };
                    let gg = gamma[i] * gamma[k];
                    s_mat[i][k] = (3.0 * gg - delta) / (r * r * r) / four_pi_rho;
                    d1[i][k] = gg / (c1 * c1 * r) / four_pi_rho;
                    d2[i][k] = -(gg - delta) / (c2 * c2 * r) / four_pi_rho;
                }
            }
            let geo = geometry(r_vec);
            let hooke = |da: f64, b_over_r: f64, db: f64| {
                traction_from_radial(
                    &medium,
                    &geo,
                    normal,
                    &Radial {
                        a: 0.0,
                        b: b_over_r * r,
                        da,
                        db,
                    },
                )
            };
            let (r2, r4) = (r * r, r * r * r * r);
            let p_reg = hooke(3.0 / r4, 3.0 / r4, -9.0 / r4);
            let p_d1 = hooke(1.0 / (c1 * c1 * r2), 1.0 / (c1 * c1 * r2), -4.0 / (c1 * c1 * r2));
            let p_d2 = hooke(-2.0 / (c2 * c2 * r2), -1.0 / (c2 * c2 * r2), 4.0 / (c2 * c2 * r2));
            let p_dd1 = hooke(0.0, 0.0, -1.0 / (c1 * c1 * c1 * r));
            let p_dd2 = hooke(-1.0 / (c2 * c2 * c2 * r), 0.0, 1.0 / (c2 * c2 * c2 * r));
            for lag in nonzero_lags(&medium, r, DT) {
                let q = lag as f64;
                // G: the box (qΔt, (q+1)Δt].
                let (lo, hi) = (q * DT, (q + 1.0) * DT);
                let smooth = gauss3(|t| t, t1.max(lo), t2.min(hi));
                let in_box = |t: f64| if t > lo && t <= hi { 1.0 } else { 0.0 };
                let mut g_ref = ZERO;
                for i in 0..3 {
                    for k in 0..3 {
                        g_ref[i][k] = s_mat[i][k] * smooth + d1[i][k] * in_box(t1) + d2[i][k] * in_box(t2);
                    }
                }
                let g = g_kernel(&medium, r_vec, DT, lag);
                worst_g = worst_g.max(max_diff(&g, &g_ref) / max_abs(&g).max(max_abs(&g_ref)));
                // H: the hat centred at qΔt.
                let hat = |t: f64| (1.0 - (t / DT - q).abs()).max(0.0);
                let eps = 1e-4 * DT;
                let hat_slope = |t: f64| (hat(t) - hat(t - eps)) / eps;
                let mut smooth_h = 0.0;
                for piece in -1..1 {
                    let (a, b) = ((q + piece as f64) * DT, (q + piece as f64 + 1.0) * DT);
                    smooth_h += gauss3(|t| t * hat(t), t1.max(a), t2.min(b));
                }
                let mut h_ref = ZERO;
                for i in 0..3 {
                    for k in 0..3 {
                        h_ref[i][k] = p_reg[i][k] * smooth_h + p_d1[i][k] * hat(t1) + p_d2[i][k] * hat(t2)
                            - p_dd1[i][k] * hat_slope(t1)
                            - p_dd2[i][k] * hat_slope(t2);
                    }
                }
                let h = h_kernel(&medium, r_vec, normal, DT, lag);
                worst_h = worst_h.max(max_diff(&h, &h_ref) / max_abs(&h).max(max_abs(&h_ref)));
            }
        }
    }
    println!("test 6: max relative error, G {worst_g:.2e}, H {worst_h:.2e}");
    assert!(worst_g < 1e-10, "G: {worst_g:e}");
    assert!(worst_h < 1e-10, "H: {worst_h:e}");
}
