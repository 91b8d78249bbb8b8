//! Independent references for the boundary-element soil (references.md §5): Lamb's problem for a
//! vertical step point load on the surface of an elastic half-space, and static surface loads.
//!
//! Nothing here uses the BEM code. Conventions, everywhere in this module:
//!
//! * SI units; G shear modulus (Pa), ν Poisson's ratio, C_s = √(G/ρ) shear-wave speed (m/s),
//!   κ = C_s²/C_p² = (1 − 2ν)/(2(1 − ν)), C_R the Rayleigh-wave speed;
//! * a load P > 0 (N) or a pressure q > 0 (Pa) acts **downward** (into the half-space) and a
//!   displacement is **positive downward**, so the static (Boussinesq) settlement is positive;
//! * the load is a step P·H(t) applied at t = 0; τ = C_s t / r is the dimensionless time, with
//!   arrivals τ_P = √κ, τ_S = 1 and τ_R = C_s/C_R.
//!
//! # Lamb's problem: the integral and its closed form (derivation used here)
//!
//! With z downward, potentials φ, ψ and a Hankel transform in r, the vertical surface displacement
//! under a harmonic point load P e^{iωt} is
//! u_z = −(P/2πG) ∫₀^∞ k_s² ν_p J₀(kr) k dk / F(k), F = (2k² − k_s²)² − 4k²ν_pν_s,
//! ν_{p,s} = √(k² − k_{p,s}²) (its ω → 0 limit is Boussinesq's P(1 − ν)/(2πGr)). The
//! Cagniard–de Hoop inversion (Laplace transform in t, Cartesian wavenumbers, the contour wrapped
//! around the branch cut of ν_p; the half-residues of the Rayleigh pole on the two lips of the cut
//! cancel, leaving a principal value) gives, for the step load,
//!
//! u_z(r, t) = −(P/(π² G r)) · PV ∫_{√κ}^{τ} Re[ √(s² − κ) / R(s) ] · s ds / √(τ² − s²),      (1)
//!
//! R(s) = (1 − 2s²)² + 4s²·η_α·η_β, η_α = i√(s² − κ), η_β = √(1 − s²) (s < 1) or i√(s² − 1)
//! (s > 1), s being the horizontal slowness in units of 1/C_s. [`cagniard_de_hoop_factor`]
//! evaluates (1) by quadrature. Rationalising, Re[√(s² − κ)/R] = √(s² − κ)·[(1 − 2s²)² +
//! H(s − 1)·4s²√(s² − κ)√(s² − 1)] / D(s²) with the *same* denominator on both sides of s = 1,
//!
//! D(x) = (1 − 2x)⁴ − 16x²(x − κ)(x − 1) = −[16(1 − κ)x³ − 8(3 − 2κ)x² + 8x − 1],
//!
//! i.e. minus Kausel's Rayleigh cubic, with roots x_R = τ_R² and two spurious roots x₁, x₂ (real
//! and below κ for ν < 0.2631, a complex pair above). Partial fractions and the elementary
//! integral ∫_a^T √(x − a)/((x − c)√(T − x)) dx = π[1 − √(c − a)/√(c − T)] (principal roots;
//! its principal value is π for real c in (a, T)) give, with T = τ²,
//!
//! u_z = (P/(G r))·w(τ),  w(τ) = −(1/2π)·Σ_j [ A_j·(1 − S_j(κ)) + H(τ − 1)·B_j·(1 − S_j(1)) ],  (2)
//!
//! A_j = (1 − 2x_j)²/D′(x_j), B_j = 4x_j(x_j − κ)/D′(x_j), S_j(a) = √(x_j − a)/√(x_j − T), and
//! S_R = 0 once τ ≥ τ_R. This is the structure of Kausel's closed form ("Lamb's problem at its
//! simplest", Proc. R. Soc. A 469, 2013, 20120462) and, for ν = 1/4, Pekeris's ("The seismic
//! surface pulse", PNAS 41, 1955, 469-480), see [`pekeris_vertical`]. For τ > τ_R the spurious
//! roots satisfy (1 − 2x)² + 4x√(x − κ)√(x − 1) = 0, their terms cancel and w equals the
//! Boussinesq value (1 − ν)/(2π) exactly.

use std::f64::consts::PI;

use rustfft::num_complex::Complex64;

use super::{Check, Measure, Settings, check, nan_max, timed};
use crate::output::svg::{Plot, Series, Style};

/// κ = C_s²/C_p² = (1 − 2ν)/(2(1 − ν)).
fn kappa_of(nu: f64) -> f64 {
    (1.0 - 2.0 * nu) / (2.0 * (1.0 - nu))
}

/// Kausel's Rayleigh cubic p(x) = 16(1 − κ)x³ − 8(3 − 2κ)x² + 8x − 1, x = (C_s/c)².
fn rayleigh_cubic(kappa: f64, x: f64) -> f64 {
    ((16.0 * (1.0 - kappa) * x - 8.0 * (3.0 - 2.0 * kappa)) * x + 8.0) * x - 1.0
}

/// The Rayleigh root x_R = (C_s/C_R)² of the cubic: its only real root above 1 (p(1) = −1 < 0,
/// p(4) = 671 − 768κ > 0 for κ < 3/4; the spurious roots lie below κ). Bisection to machine
/// precision.
fn rayleigh_root(kappa: f64) -> f64 {
    let (mut lo, mut hi) = (1.0_f64, 4.0_f64);
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if rayleigh_cubic(kappa, mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// C_R/C_s, the exact root of the Rayleigh equation (2 − ξ²)² = 4√(1 − κξ²)√(1 − ξ²) for Poisson's
/// ratio ν, found as 1/√x_R with x_R the root above 1 of Kausel's cubic
/// 16(1 − κ)x³ − 8(3 − 2κ)x² + 8x − 1 = 0 (the Rayleigh equation squared, in x = 1/ξ²).
///
/// ν = 1/4 gives √(2 − 2/√3) = 0.919402, ν = 0.333 gives 0.932476 (references.md §5). Returns NaN
/// unless −1 < ν ≤ 0.5.
pub fn rayleigh_speed_ratio(nu: f64) -> f64 {
    if !(nu > -1.0 && nu <= 0.5) {
        return f64::NAN;
    }
    1.0 / rayleigh_root(kappa_of(nu)).sqrt()
}

/// Boussinesq's static vertical surface displacement at distance r (m) from a vertical point load
/// P (N, downward) on a half-space: u_z = P(1 − ν)/(2πGr), positive downward (Boussinesq 1885;
/// Johnson, *Contact Mechanics*, 1985, Eq. 3.22 with z = 0).
pub fn boussinesq_vertical(p: f64, g: f64, nu: f64, r: f64) -> f64 {
    p * (1.0 - nu) / (2.0 * PI * g * r)
}

/// Vertical surface displacement of a half-space with ν = 1/4 under a vertical step point load
/// P·H(t) (N, downward) at distance r (m), time t (s); positive downward (Pekeris 1955, PNAS 41,
/// 469-480). With τ = C_s t/r, γ² = (3 + √3)/4 (γ = τ_R = 1.087664):
///
/// * τ < 1/√3: u_z = 0;
/// * 1/√3 ≤ τ < 1: u_z = P/(32πGr)·[6 − √3/√(τ² − 1/4) + √(3√3 − 5)/√(τ² − (3 − √3)/4)
///   − √(3√3 + 5)/√(γ² − τ²)];
/// * 1 ≤ τ < γ: u_z = P/(16πGr)·[6 − √(3√3 + 5)/√(γ² − τ²)]  (→ −∞, i.e. upward, as τ → γ);
/// * τ ≥ γ: u_z = 3P/(8πGr), the Boussinesq value P(1 − ν)/(2πGr).
///
/// The numbers come from the cubic's roots at κ = 1/3, 32x³ − 56x² + 24x − 3 = (4x − 1)(8x² −
/// 12x + 3), x = 1/4, (3 ∓ √3)/4, and residues worked out by hand in surds (module docs, Eq. 2),
/// not by the numerical root finder of [`kausel_vertical`]. The displacement starts from zero at
/// the P arrival, moves *upward* (against the load), is singular like (τ_R − τ)^(−1/2) just
/// before the Rayleigh arrival and is exactly static after it. At τ = τ_R exactly the right limit
/// (static) is returned.
pub fn pekeris_vertical(p: f64, g: f64, r: f64, cs: f64, t: f64) -> f64 {
    p / (g * r) * pekeris_factor(cs * t / r)
}

/// Pekeris's dimensionless displacement w(τ) = u_z·G·r/P for ν = 1/4 (see [`pekeris_vertical`]).
fn pekeris_factor(tau: f64) -> f64 {
    let s3 = 3.0_f64.sqrt();
    let gamma2 = (3.0 + s3) / 4.0;
    let t2 = tau * tau;
    if tau.is_nan() {
        f64::NAN
    } else if tau < 1.0 / s3 {
        0.0
    } else if tau < 1.0 {
        (6.0 - s3 / (t2 - 0.25).sqrt() + (3.0 * s3 - 5.0).sqrt() / (t2 - (3.0 - s3) / 4.0).sqrt()
            - (3.0 * s3 + 5.0).sqrt() / (gamma2 - t2).sqrt())
            / (32.0 * PI)
    } else if t2 < gamma2 {
        (6.0 - (3.0 * s3 + 5.0).sqrt() / (gamma2 - t2).sqrt()) / (16.0 * PI)
    } else {
        3.0 / (8.0 * PI)
    }
}

/// Lamb's problem for any ν: roots and residues of the closed form (module docs, Eq. 2), built
/// once per Poisson's ratio and reused for many times and distances.
#[derive(Clone, Debug, PartialEq)]
pub struct LambVertical {
    /// Poisson's ratio ν.
    pub nu: f64,
    /// κ = C_s²/C_p².
    pub kappa: f64,
    /// τ_P = C_s/C_p = √κ.
    pub tau_p: f64,
    /// τ_R = C_s/C_R = √x_R.
    pub tau_r: f64,
    /// x_R = τ_R², the Rayleigh root of the cubic.
    x_r: f64,
    /// D′(x_R), D = −p the denominator of the rationalised integrand.
    slope_r: f64,
    /// The two spurious roots of the cubic (real with zero imaginary part, or a conjugate pair).
    pair: [Complex64; 2],
}

/// A_j numerator (1 − 2x)².
fn numerator_a(z: Complex64) -> Complex64 {
    let w = 1.0 - 2.0 * z;
    w * w
}

/// B_j numerator 4x(x − κ).
fn numerator_b(z: Complex64, kappa: f64) -> Complex64 {
    4.0 * z * (z - kappa)
}

/// E(z; a, τ) = −1/τ + √(z − a)√(z − τ²)/(zτ), an antiderivative in τ of (1 − S(a))/τ² with
/// S(a) = √(z − a)/√(z − τ²): used for the radial integral of the patch.
fn antiderivative(z: Complex64, a: f64, tau: f64) -> Complex64 {
    -1.0 / tau + (z - a).sqrt() * (z - tau * tau).sqrt() / (z * tau)
}

impl LambVertical {
    /// The roots for Poisson's ratio ν; `None` unless 0 ≤ ν < 0.5 (the range checked here).
    pub fn new(nu: f64) -> Option<Self> {
        if !(0.0..0.5).contains(&nu) {
            return None;
        }
        let kappa = kappa_of(nu);
        let x_r = rayleigh_root(kappa);
        // Deflate p(x) = (x − x_R)(c3·x² + b1·x + b0).
        let c3 = 16.0 * (1.0 - kappa);
        let b1 = -8.0 * (3.0 - 2.0 * kappa) + c3 * x_r;
        let b0 = 8.0 + b1 * x_r;
        let disc = b1 * b1 - 4.0 * c3 * b0;
        let pair = if disc >= 0.0 {
            let qq = -0.5 * (b1 + b1.signum() * disc.sqrt());
            [Complex64::new(qq / c3, 0.0), Complex64::new(b0 / qq, 0.0)]
        } else {
            let (re, im) = (-b1 / (2.0 * c3), (-disc).sqrt() / (2.0 * c3));
            [Complex64::new(re, im), Complex64::new(re, -im)]
        };
        // D′(x_R) = −p′(x_R).
        let slope_r = -(3.0 * c3 * x_r * x_r - 16.0 * (3.0 - 2.0 * kappa) * x_r + 8.0);
        Some(Self {
            nu,
            kappa,
            tau_p: kappa.sqrt(),
            tau_r: x_r.sqrt(),
            x_r,
            slope_r,
            pair,
        })
    }

    /// The two spurious roots of the Rayleigh cubic (for the report and tests).
    pub fn spurious_roots(&self) -> [Complex64; 2] {
        self.pair
    }

    /// Σ over the spurious roots of f(x_j)/D′(x_j) = [h(x₁) − h(x₂)]/(x₁ − x₂) with
    /// h(z) = f(z)/(−16(1 − κ)(z − x_R)); `branch` is the left end of f's branch cut [branch, ∞)
    /// on the real axis. Near the double root (ν ≈ 0.2631) the divided difference cancels badly,
    /// so it is then evaluated as (1/2πi)∮ h(z)/((z − x₁)(z − x₂)) dz on a circle around both
    /// roots (trapezoid rule, 64 points: geometric convergence, error < 2⁻⁶⁴).
    fn pair_sum(&self, branch: f64, f: impl Fn(Complex64) -> Complex64) -> f64 {
        let [x1, x2] = self.pair;
        let lead = -16.0 * (1.0 - self.kappa);
        let h = |z: Complex64| f(z) / (lead * (z - self.x_r));
        let delta = x1 - x2;
        let mid = 0.5 * (x1 + x2);
        let dist = if mid.re < branch {
            (mid - branch).norm().min(mid.norm())
        } else {
            mid.im.abs()
        };
        if delta.norm() < 0.25 * dist {
            let rho = 0.5 * dist;
            let n = 64;
            let mut sum = Complex64::new(0.0, 0.0);
            for k in 0..n {
                let e = Complex64::from_polar(1.0, 2.0 * PI * k as f64 / n as f64);
                let z = mid + rho * e;
                sum += h(z) * rho * e / ((z - x1) * (z - x2));
            }
            (sum / n as f64).re
        } else {
            ((h(x1) - h(x2)) / delta).re
        }
    }

    /// The Boussinesq value of the dimensionless displacement, (1 − ν)/(2π).
    pub fn static_factor(&self) -> f64 {
        (1.0 - self.nu) / (2.0 * PI)
    }

    /// The dimensionless vertical displacement w(τ) = u_z·G·r/P of Eq. 2 (module docs), τ = C_s t/r.
    /// Zero for τ ≤ τ_P; the static value (1 − ν)/(2π) for τ ≥ τ_R (at τ_R exactly, the right limit).
    pub fn displacement_factor(&self, tau: f64) -> f64 {
        if tau.is_nan() {
            return f64::NAN;
        }
        if tau <= self.tau_p {
            return 0.0;
        }
        let t2 = tau * tau;
        let past_rayleigh = tau >= self.tau_r;
        // x_R − T computed as (τ_R − τ)(τ_R + τ), exact zero at the arrival.
        let gap = (self.tau_r - tau) * (self.tau_r + tau);
        let rayleigh = |a: f64| {
            if past_rayleigh {
                1.0
            } else {
                1.0 - ((self.x_r - a) / gap).sqrt()
            }
        };
        let xr = Complex64::new(self.x_r, 0.0);
        let ratio = |z: Complex64, a: f64| (z - a).sqrt() / (z - t2).sqrt();
        let kappa = self.kappa;
        let mut sum = numerator_a(xr).re / self.slope_r * rayleigh(kappa)
            + self.pair_sum(kappa, |z| numerator_a(z) * (1.0 - ratio(z, kappa)));
        if tau > 1.0 {
            sum += numerator_b(xr, kappa).re / self.slope_r * rayleigh(1.0)
                + self.pair_sum(1.0, |z| numerator_b(z, kappa) * (1.0 - ratio(z, 1.0)));
        }
        -sum / (2.0 * PI)
    }

    /// Ω(τ_m) = ∫_{τ_m}^∞ w(τ)/τ² dτ, closed form through the antiderivative
    /// ∫ dτ/(τ²√(c − τ²)) = −√(c − τ²)/(cτ). A disc sector of radius ρ_m under a unit pressure step
    /// displaces its apex by ∫₀^{ρ_m} w(C_s t/ρ)/(Gρ)·ρ dρ = (C_s t/G)·Ω(C_s t/ρ_m) per radian of
    /// opening ([`patch_vertical`]).
    /// For τ_m ≥ τ_R it is w_∞/τ_m (static).
    pub fn radial_factor(&self, tau_m: f64) -> f64 {
        let w_inf = self.static_factor();
        let gamma = self.tau_r;
        if tau_m >= gamma {
            return w_inf / tau_m;
        }
        let kappa = self.kappa;
        let lo_a = tau_m.max(self.tau_p);
        let lo_b = tau_m.max(1.0);
        let rayleigh = |a: f64, lo: f64| {
            // E_R(γ) − E_R(lo); √(x_R − τ²) = 0 at τ = γ.
            let e_lo = -1.0 / lo + (self.x_r - a).sqrt() * ((gamma - lo) * (gamma + lo)).sqrt() / (self.x_r * lo);
            -1.0 / gamma - e_lo
        };
        let xr = Complex64::new(self.x_r, 0.0);
        let sum = numerator_a(xr).re / self.slope_r * rayleigh(kappa, lo_a)
            + self.pair_sum(kappa, |z| {
                numerator_a(z) * (antiderivative(z, kappa, gamma) - antiderivative(z, kappa, lo_a))
            })
            + numerator_b(xr, kappa).re / self.slope_r * rayleigh(1.0, lo_b)
            + self.pair_sum(1.0, |z| {
                numerator_b(z, kappa) * (antiderivative(z, 1.0, gamma) - antiderivative(z, 1.0, lo_b))
            });
        w_inf / gamma - sum / (2.0 * PI)
    }
}

/// Vertical surface displacement (m, positive downward) at distance r (m) and time t (s) due to a
/// vertical step point load P·H(t) (N, downward) on a half-space of shear modulus G (Pa), Poisson's
/// ratio ν (0 ≤ ν < 0.5) and shear-wave speed C_s (m/s): Kausel's closed form (Proc. R. Soc. A
/// 469, 2013, 20120462), module docs Eq. 2, with complex roots of the Rayleigh cubic above
/// ν ≈ 0.2631. Zero before the P arrival r/C_p, singular (upward) just before r/C_R, and exactly
/// Boussinesq's P(1 − ν)/(2πGr) from r/C_R on. NaN for ν outside [0, 0.5).
pub fn kausel_vertical(p: f64, g: f64, nu: f64, r: f64, cs: f64, t: f64) -> f64 {
    match LambVertical::new(nu) {
        Some(lamb) => p / (g * r) * lamb.displacement_factor(cs * t / r),
        None => f64::NAN,
    }
}

/// The dimensionless displacement w(τ) = u_z·G·r/P by adaptive quadrature of the Cagniard–de Hoop
/// integral (module docs, Eq. 1). Below s = 1 the complex Rayleigh function R(s) is evaluated
/// directly; above, where R is real and has its Rayleigh zero, it is evaluated as
/// D(s²)/[(1 − 2s²)² + 4s²√(s² − κ)√(s² − 1)] with D = −(x − x_R)q(x) so that the principal value is
/// not spoiled by rounding (the identity D = R·R̄ is tested). Neither the spurious roots, the
/// partial fractions nor the closed-form integrals of Eq. 2 are used. Tanh-sinh quadrature on
/// [√κ, 1], [1, τ] (endpoint singularities 1/√(τ² − s²) and the square-root branch points); for
/// τ > τ_R the principal value at s = τ_R is taken by folding [τ_R − δ, τ_R + δ] onto [0, δ]
/// (24-point Gauss–Legendre). NaN at τ = τ_R exactly and for ν outside [0, 0.5). Accuracy ~1e-14
/// absolute, degrading to ~1e-9 at |τ − τ_R| = 1e-6.
pub fn cagniard_de_hoop_factor(nu: f64, tau: f64) -> f64 {
    if !(0.0..0.5).contains(&nu) || tau.is_nan() {
        return f64::NAN;
    }
    let kappa = kappa_of(nu);
    let a = kappa.sqrt();
    let gamma = 1.0 / rayleigh_speed_ratio(nu);
    if tau <= a {
        return 0.0;
    }
    if tau == gamma {
        return f64::NAN;
    }
    // Above s = 1, R(s) is real and vanishes at s = τ_R; evaluated directly it has an absolute
    // rounding error ~1e-16 there, which spoils the principal value. So there R is computed as
    // D(s²)/[(1 − 2s²)² + 4s²√(s² − κ)√(s² − 1)] with D(x) = (1 − 2x)⁴ − 16x²(x − κ)(x − 1)
    // (an identity, tested) factored as −(x − x_R)·q(x), x − x_R = (s − τ_R)(s + τ_R).
    let x_r = gamma * gamma;
    let d3 = -16.0 * (1.0 - kappa);
    let q1 = 8.0 * (3.0 - 2.0 * kappa) + d3 * x_r;
    let q0 = -8.0 + q1 * x_r;
    // Integrand of Eq. 1 given s and accurate distances s − a, s − 1, τ − s, s − τ_R.
    let integrand = |s: f64, s_minus_a: f64, s_minus_1: f64, tau_minus_s: f64, s_minus_gamma: f64| {
        let alpha = (s_minus_a * (s + a)).sqrt();
        let w = 1.0 - 2.0 * s * s;
        let x = s * s;
        let real_part = if s_minus_1 < 0.0 {
            let eta_a = Complex64::new(0.0, alpha);
            let eta_b = Complex64::new((-s_minus_1 * (1.0 + s)).sqrt(), 0.0);
            let rayleigh = w * w + 4.0 * s * s * eta_a * eta_b;
            (eta_a / rayleigh).im
        } else {
            let beta = (s_minus_1 * (1.0 + s)).sqrt();
            let conjugate = w * w + 4.0 * x * alpha * beta;
            let d = (s_minus_gamma * (s + gamma)) * ((d3 * x + q1) * x + q0);
            alpha * conjugate / d
        };
        real_part * s / (tau_minus_s * (tau + s)).sqrt()
    };
    let tol = 1e-13;
    let mut total = 0.0;
    let upper = tau.min(1.0);
    total += tanh_sinh(a, upper, tol, |s, dl, dr| {
        let s_minus_1 = if upper == 1.0 { -dr } else { s - 1.0 };
        let tau_minus_s = if upper == tau { dr } else { tau - s };
        integrand(s, dl, s_minus_1, tau_minus_s, s - gamma)
    });
    if tau > 1.0 {
        if tau < gamma {
            total += tanh_sinh(1.0, tau, tol, |s, dl, dr| integrand(s, s - a, dl, dr, s - gamma));
        } else {
            let delta = 0.5 * (gamma - 1.0).min(tau - gamma);
            total += tanh_sinh(1.0, gamma - delta, tol, |s, dl, _| {
                integrand(s, s - a, dl, tau - s, s - gamma)
            });
            // PV ∫_{γ−δ}^{γ+δ} f = ∫_0^δ [f(γ + u) + f(γ − u)] du: the pole cancels.
            let fold: f64 = gauss_legendre(24)
                .iter()
                .map(|&(x, wt)| {
                    let u = 0.5 * delta * (1.0 + x);
                    let (sp, sm) = (gamma + u, gamma - u);
                    0.5 * delta
                        * wt
                        * (integrand(sp, sp - a, sp - 1.0, tau - sp, u) + integrand(sm, sm - a, sm - 1.0, tau - sm, -u))
                })
                .sum();
            total += fold;
            total += tanh_sinh(gamma + delta, tau, tol, |s, _, dr| {
                integrand(s, s - a, s - 1.0, dr, s - gamma)
            });
        }
    }
    -total / (PI * PI)
}

/// Tanh-sinh (double-exponential) quadrature of f over [p, q]; f receives (x, x − p, q − x) with
/// the distances to the ends computed without cancellation, so endpoint singularities can be
/// evaluated accurately. Step halving until two levels agree to `tol` relative to ∫|f|.
fn tanh_sinh(p: f64, q: f64, tol: f64, f: impl Fn(f64, f64, f64) -> f64) -> f64 {
    let half = 0.5 * (q - p);
    if half <= 0.0 {
        return 0.0;
    }
    let t_max = 4.5;
    let node = |t: f64| -> (f64, f64) {
        let y = 0.5 * PI * t.sinh();
        let cy = y.cosh();
        let weight = 0.5 * PI * t.cosh() / (cy * cy);
        // 1 − tanh|y| without cancellation.
        let comp = half * 2.0 / (1.0 + (2.0 * y.abs()).exp());
        let value = if t >= 0.0 {
            f(q - comp, 2.0 * half - comp, comp)
        } else {
            f(p + comp, comp, 2.0 * half - comp)
        };
        (weight * value, weight * value.abs())
    };
    let (mut sum, mut abs_sum) = node(0.0);
    // Adds the nodes ±k·h for k = 1, 1 + stride, … up to t_max (stride 2 after a halving adds
    // only the new midpoints).
    let mut add = |h: f64, stride: usize| {
        let mut k = 1;
        while k as f64 * h <= t_max {
            for t in [k as f64 * h, -(k as f64) * h] {
                let (v, a) = node(t);
                sum += v;
                abs_sum += a;
            }
            k += stride;
        }
        (sum, abs_sum)
    };
    let mut h = 0.5;
    let (first, _) = add(h, 1);
    let mut estimate = h * half * first;
    for _level in 0..10 {
        h *= 0.5;
        let (sum, abs_sum) = add(h, 2);
        let new = h * half * sum;
        let converged = (new - estimate).abs() <= tol * h * half * abs_sum;
        estimate = new;
        if converged {
            break;
        }
    }
    estimate
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton iteration on P_n).
pub(crate) fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let kf = k as f64;
                    let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-15 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// The edges of the square [−b/2, b/2]² seen from x: for each edge (counter-clockwise) the signed
/// distance d from x to the edge line (positive when x is on the inner side) and the coordinates
/// s_A < s_B of the edge ends along the edge, measured from the foot of the perpendicular.
fn square_edges(side: f64, x: [f64; 2]) -> [(f64, f64, f64); 4] {
    let h = 0.5 * side;
    let corners = [[-h, -h], [h, -h], [h, h], [-h, h]];
    std::array::from_fn(|i| {
        let (a, b) = (corners[i], corners[(i + 1) % 4]);
        let e = [(b[0] - a[0]) / side, (b[1] - a[1]) / side];
        let n_out = [e[1], -e[0]];
        let (ax, ay) = (a[0] - x[0], a[1] - x[1]);
        let (bx, by) = (b[0] - x[0], b[1] - x[1]);
        (
            ax * n_out[0] + ay * n_out[1],
            ax * e[0] + ay * e[1],
            bx * e[0] + by * e[1],
        )
    })
}

/// ∫∫ dA/ρ over the square [−b/2, b/2]² (m), ρ the distance to x, exactly: the square is the signed
/// sum of the four triangles (x, A, B), and a triangle of height d subtends
/// ∫ d·secθ dθ = d·[asinh(s/d)] between its ends.
fn square_inverse_distance_integral(side: f64, x: [f64; 2]) -> f64 {
    super::rigid_footing::rectangle_inverse_distance_integral(side, side, x)
}

/// Static settlement (m, positive downward) at a surface point x = [x, y] (m, from the centre) of a
/// half-space under a flexible uniform pressure q (Pa, downward) on the square [−b/2, b/2]²: the
/// Boussinesq kernel integrated exactly, u = q(1 − ν)/(2πG)·∫∫ dA/ρ (see
/// [`uniform_square_settlement`]). Valid inside, on and outside the square.
pub fn uniform_square_settlement_at(q: f64, b: f64, g: f64, nu: f64, x: [f64; 2]) -> f64 {
    q * (1.0 - nu) / (2.0 * PI * g) * square_inverse_distance_integral(b, x)
}

/// Static settlement (m, downward) of the centre and of a corner of a flexible uniform pressure q
/// (Pa) on a square of side b (m) on a half-space (G in Pa, ν):
///
/// * centre: u = (2/π)·ln(1 + √2)·(1 − ν)qb/G = 0.561099·(1 − ν)qb/G,
/// * corner: u = (1/π)·ln(1 + √2)·(1 − ν)qb/G = 0.280549·(1 − ν)qb/G,
///
/// from u = q(1 − ν)/(2πG)·∫∫ dA/ρ: from the centre the square is 8 right triangles of height b/2
/// and base b/2, each giving (b/2)·asinh(1); from a corner, 2 triangles of height and base b.
/// references.md §5 quotes 0.5611 and 0.2806 (e.g. Poulos & Davis 1974, Table 3.1 for the corner
/// and superposition for the centre).
pub fn uniform_square_settlement(q: f64, b: f64, g: f64, nu: f64) -> (f64, f64) {
    let factor = (1.0 + 2.0_f64.sqrt()).ln() / PI * (1.0 - nu) * q * b / g;
    (2.0 * factor, factor)
}

/// Static vertical stiffness (N/m) of a rigid circular foundation of radius a (m) on a half-space:
/// K_v = 4Ga/(1 − ν), exact (Boussinesq 1885; Sneddon 1946).
pub fn rigid_circle_stiffness(g: f64, nu: f64, a: f64) -> f64 {
    4.0 * g * a / (1.0 - nu)
}

/// Range (N/m) of the static vertical stiffness of a rigid square foundation of half-width B (m)
/// on a half-space: (4.5, 4.7)·G·B/(1 − ν). No closed form exists; Gazetas (1991, "Formulas and
/// charts for impedances of surface and embedded foundations", J. Geotech. Eng. 117) gives
/// K_z = 2GL/(1 − ν)·(0.73 + 1.54χ^0.75) = 4.54·GB/(1 − ν) for the square (χ = 1), and Pais &
/// Kausel (1988, "Approximate formulas for dynamic stiffnesses of rigid foundations", Soil Dyn.
/// Earthq. Eng. 7) K_z = GB/(1 − ν)·(3.1(L/B)^0.75 + 1.6) = 4.7·GB/(1 − ν).
pub fn rigid_square_stiffness_range(g: f64, nu: f64, half_width: f64) -> (f64, f64) {
    let unit = g * half_width / (1.0 - nu);
    (4.5 * unit, 4.7 * unit)
}

/// Vertical surface displacement (m, positive downward) at x_obs = [x, y] (m, from the patch
/// centre) and time t (s) under a uniform vertical pressure step q·H(t) (Pa, downward) on the
/// square [−side/2, side/2]², for a half-space (G in Pa, ν in [0, 0.5), C_s in m/s): the
/// convolution of Kausel's point solution over the patch,
///
/// u = q ∫∫ w(C_s t/ρ)/(Gρ) dA = (q/G)·Σ_edges sign(d)·∫_{θ_A}^{θ_B} C_s t·Ω(C_s t cosθ/|d|) dθ,
///
/// in polar coordinates about x_obs over the four signed triangles (x_obs, A, B) (height d, edge at
/// ρ = |d|/cosθ). The radial integral Ω is closed form ([`LambVertical::radial_factor`]); the
/// angular one is tanh-sinh on pieces split where the edge crosses the P, S and Rayleigh circles
/// (ρ = C_p t, C_s t, C_R t), at which Ω has square-root cusps. Once C_R t exceeds the distance to
/// the farthest corner the value equals [`uniform_square_settlement_at`] exactly. NaN for ν
/// outside [0, 0.5).
pub fn patch_vertical(q: f64, side: f64, g: f64, nu: f64, cs: f64, x_obs: [f64; 2], t: f64) -> f64 {
    let Some(lamb) = LambVertical::new(nu) else {
        return f64::NAN;
    };
    if t <= 0.0 {
        return 0.0;
    }
    let ct = cs * t;
    let mut total = 0.0;
    for (d, sa, sb) in square_edges(side, x_obs) {
        let da = d.abs();
        if da <= 1e-14 * side {
            continue;
        }
        let (th_a, th_b) = (sa.atan2(da), sb.atan2(da));
        let mut cuts = vec![th_a, th_b];
        for tau_k in [lamb.tau_p, 1.0, lamb.tau_r] {
            let c = da * tau_k / ct;
            if c < 1.0 {
                let phi = c.acos();
                cuts.extend([-phi, phi].into_iter().filter(|&th| th > th_a && th < th_b));
            }
        }
        cuts.sort_by(f64::total_cmp);
        let integral: f64 = cuts
            .windows(2)
            .map(|w| {
                tanh_sinh(w[0], w[1], 1e-12, |th, _, _| {
                    ct * lamb.radial_factor(ct * th.cos() / da)
                })
            })
            .sum();
        total += d.signum() * integral;
    }
    q / g * total
}

/// Verification checks of this module's references against each other and the literature, for the
/// report (not yet listed in `FAMILIES`).
pub fn checks(_settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    timed(&mut out, all);
    out
}

/// Every check of the family: they take milliseconds, so they are timed together.
fn all(out: &mut Vec<Check>) {
    out.push(check(
        "lamb.rayleigh_ratio_nu_0.333",
        "C_R/C_s, exact root of the Rayleigh cubic, ν = 0.333",
        "references.md §5: 0.932476",
        rayleigh_speed_ratio(0.333),
        0.932476,
        "",
        Measure::Absolute,
        5e-7,
        "reference printed to 6 decimals",
    ));
    let quarter = LambVertical::new(0.25).expect("ν = 1/4 is in range");
    let pekeris_max = (1..400)
        .map(|i| 0.5 + 1.5 * i as f64 / 400.0)
        .filter(|tau| (tau - quarter.tau_r).abs() > 1e-3)
        .map(|tau| (pekeris_factor(tau) - quarter.displacement_factor(tau)).abs())
        .fold(0.0, nan_max);
    let taus: Vec<f64> = (1..400)
        .map(|i| 0.5 + 1.5 * i as f64 / 400.0)
        .filter(|tau| (tau - quarter.tau_r).abs() > 1e-3)
        .collect();
    let mut plot = Plot::new(
        "Lamb's problem, point step load, ν = 1/4: surface displacement",
        "τ = C_s t / r",
        "w = u_z G r / P",
    );
    plot.series.push(Series::line(
        "Kausel's closed form (hst)",
        taus.clone(),
        taus.iter().map(|&t| quarter.displacement_factor(t)).collect(),
    ));
    plot.series.push(Series {
        label: "Pekeris (1955), closed form in surds".into(),
        x: taus.clone(),
        y: taus.iter().map(|&t| pekeris_factor(t)).collect(),
        style: Style::Dashed,
    });
    plot.y_range = Some((-0.3, 0.3));
    plot.vlines.push((quarter.tau_r, "Rayleigh wave".into()));
    out.push(
        check(
            "lamb.kausel_vs_pekeris",
            "max |w_Kausel − w_Pekeris| over τ ∈ (0.5, 2), ν = 1/4 (w = u_z G r/P)",
            "Pekeris 1955 closed form in surds",
            pekeris_max,
            0.0,
            "",
            Measure::Absolute,
            1e-11,
            "rounding near the Rayleigh singularity (|τ − τ_R| ≥ 1e-3)",
        )
        .with_plot(plot),
    );
    let (centre, _) = uniform_square_settlement(1.0, 1.0, 1.0, 0.0);
    out.push(check(
        "lamb.square_centre",
        "centre settlement of a uniform square load, /((1 − ν)qb/G)",
        "references.md §5: 0.5611",
        centre,
        0.5611,
        "",
        Measure::Absolute,
        5e-5,
        "reference printed to 4 digits",
    ));
}

#[cfg(test)]
mod tests;
