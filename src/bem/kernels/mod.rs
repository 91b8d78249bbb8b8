//! Time-stepping kernels of the 3D elastodynamic time-domain BEM (paper Eq. 1): the Stokes
//! fundamental solution of the full space integrated in closed form against constant-in-time
//! tractions and linear-in-time displacements, and the elastostatic Kelvin kernels they tend to.
//!
//! # Fundamental solution
//!
//! For a unit impulse δ(t) in direction k at the source point ξ, with r_vec = x − ξ, r = |r_vec|,
//! γ_i = (x_i − ξ_i)/r, c1 = C_p, c2 = C_s, H_j = H(t − r/c_j), δ_j = δ(t − r/c_j)
//! (shared/references.md §5; Domínguez, *Boundary Elements in Dynamics*, 1993, ch. 4):
//!
//! ```text
//! u*_ik = 1/(4πρ) { (3γ_iγ_k − δ_ik)(t/r³)[H1 − H2] + γ_iγ_k δ1/(c1²r) − (γ_iγ_k − δ_ik) δ2/(c2²r) }
//! ```
//!
//! Written as u*_ik = a(r, t) δ_ik + b(r, t) γ_iγ_k, Hooke's law σ_ij = λ δ_ij u_l,l + μ(u_i,j + u_j,i)
//! with derivatives with respect to the field point x (∂_j r = γ_j, ∂_j γ_i = (δ_ij − γ_iγ_j)/r) and
//! p_i = σ_ij n_j give the traction kernel (a' = ∂a/∂r at fixed t, ∂r/∂n = γ_j n_j):
//!
//! ```text
//! p*_ik = μ(a' + b/r)(∂r/∂n δ_ik + γ_i n_k) + 2μ(b' − 2b/r) ∂r/∂n γ_iγ_k
//!       + [2μ b/r + λ(a' + b' + 2b/r)] n_i γ_k
//! ```
//!
//! which with the static a = (3 − 4ν)/(16πμ(1 − ν)r), b = 1/(16πμ(1 − ν)r) is the classical Kelvin
//! traction. Because the time weights below do not depend on x, the time integral commutes with
//! ∂/∂r: every kernel is this same formula applied to the time-integrated a, b and their
//! r-derivatives, which are closed form in the retarded times τ_j = r/(c_j Δt). In the time domain
//! a' and b' carry δ'(t − r/c_j) terms; integrated against the hat they sample its slope, which is
//! where the ∂/∂r of a hat value at τ_j comes from.
//!
//! # Time interpolation and lags (Marrero & Domínguez, EABE 27 (2003) 1021-1034; Galvín &
//! Domínguez 2007)
//!
//! Tractions are constant over step m, τ ∈ ((m−1)Δt, mΔt]; displacements are linear,
//! u(τ) = Σ_m u^m φ_m(τ) with φ_m the hat centred at mΔt on [(m−1)Δt, (m+1)Δt]. Collocation at
//! t_n = nΔt. With the **lag** q = n − m (q = 0 is the current step, m = n) and the elapsed time
//! s = t_n − τ, σ = s/Δt:
//!
//! ```text
//! G_q = ∫ u*(s) ds over s ∈ (qΔt, (q+1)Δt]          (box weight in σ on (q, q+1])
//! H_q = ∫ p*(s) Λ(s/Δt − q) ds,  Λ(z) = max(0, 1 − |z|)   (hat weight centred at σ = q)
//! ```
//!
//! so G^{n,m} = G_{n−m} and H^{n,m} = H_{n−m} of paper Eq. 1; the damping factor
//! exp[−2πα(n − m)Δt] of Eq. 1 is applied by the caller, these kernels are undamped.
//!
//! The boundary integral equation at collocation time t_n, with the outward normal of the soil at
//! x, reads in this module's index order
//!
//! ```text
//! c_ki(ξ) u_i^n(ξ) + Σ_q ∫_Γ H_q,ik(x − ξ, n(x)) u_i^{n−q}(x) dΓ = Σ_q ∫_Γ G_q,ik(x − ξ) p_i^{n−q}(x) dΓ
//! ```
//!
//! (summed over the response component i; one equation per load direction k), so the system-matrix
//! block of collocation node ξ and field node x is the **transpose** of the returned array.
//!
//! # Breakpoint convention
//!
//! A wavefront that arrives exactly at a step boundary (τ_j an integer) is counted in the step that
//! ends there: the box weight is 1 on (q, q+1] and the hat's slope at a corner is its left-hand
//! slope. With this convention both static identities below hold for every r, including the
//! breakpoints.
//!
//! # Properties (each a unit test below)
//!
//! - Σ_q G_q = Kelvin displacement and Σ_q H_q = Kelvin traction (Σ_q Λ(σ − q) = 1 for σ ≥ 0).
//! - If r ≤ C_s Δt the whole response lies in the current step: G_0 and H_0 are the Kelvin kernels
//!   and every history lag vanishes. For G this is immediate; for H it holds with the same bound
//!   because the first time moment ∫ s u*(s) ds = (2/c2³ + 1/c1³)/(12πρ) δ_ik does not depend on x,
//!   so ∫ s p* ds = 0 and the linear part of the hat integrates to zero. The public kernels return
//!   the Kelvin kernels (and exact zeros) there, so the singular integrals are elastostatic ones.
//! - Compact support: lag q is non-zero only for ⌈τ1⌉ − 1 ≤ q ≤ ⌈τ2⌉ − 1 (G) and
//!   ⌈τ1⌉ − 1 ≤ q ≤ ⌈τ2⌉ (H, the hat spans two steps); see [`nonzero_lags`].
//!
//! # Cost
//!
//! One kernel is one square root, about 40 (G) or 90 (H) flops and a handful of comparisons, no
//! allocation and no loop over time: the retarded-time integrals are evaluated in closed form.
//! Lags outside the support return zero after computing r and two divisions, so a caller may
//! loop over [`nonzero_lags`] of the largest distance of an element pair and pay almost nothing
//! for the empty lags. For many lags of the same pair the geometry (r, γ, ∂r/∂n) is recomputed per
//! call; that is a few percent of the cost.

use std::f64::consts::PI;
use std::ops::RangeInclusive;

/// Homogeneous isotropic elastic full space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Medium {
    /// Shear-wave speed C_s = c2 [m/s].
    pub cs: f64,
    /// Compressional-wave speed C_p = c1 [m/s].
    pub cp: f64,
    /// Density ρ [kg/m³].
    pub rho: f64,
}

/// The paper's soil (shared/references.md §5: C_s = 400 m/s, C_p = 799.4 m/s), with the density
/// the bundled cases assume (1900 kg/m³; the paper gives none): the medium of the tests, checks
/// and benches.
pub const PAPER_SOIL: Medium = Medium {
    cs: 400.0,
    cp: 799.4,
    rho: 1900.0,
};

impl Medium {
    /// Shear modulus μ = ρ C_s² [Pa].
    #[inline]
    pub fn shear_modulus(&self) -> f64 {
        self.rho * self.cs * self.cs
    }

    /// Lamé's first parameter λ = ρ (C_p² − 2 C_s²) [Pa].
    #[inline]
    pub fn lame_lambda(&self) -> f64 {
        self.rho * (self.cp * self.cp - 2.0 * self.cs * self.cs)
    }

    /// Poisson's ratio ν = (C_p² − 2C_s²) / (2(C_p² − C_s²)) [-] (0.3330 for the paper's soil,
    /// C_s = 400 m/s, C_p = 799.4 m/s).
    #[inline]
    pub fn poisson(&self) -> f64 {
        let cp2 = self.cp * self.cp;
        let cs2 = self.cs * self.cs;
        (cp2 - 2.0 * cs2) / (2.0 * (cp2 - cs2))
    }
}

/// Distance r = |r_vec| [m], computed exactly as the kernels compute it. Pass this value to
/// [`nonzero_lags`] so that the lag range and the kernels agree to the last bit at breakpoints.
#[inline]
pub fn distance(r_vec: [f64; 3]) -> f64 {
    (r_vec[0] * r_vec[0] + r_vec[1] * r_vec[1] + r_vec[2] * r_vec[2]).sqrt()
}

/// Retarded times in steps: (τ1, τ2) = (r/(C_p Δt), r/(C_s Δt)).
#[inline]
fn retarded_steps(medium: &Medium, r: f64, dt: f64) -> (f64, f64) {
    (r / (medium.cp * dt), r / (medium.cs * dt))
}

/// First and last lag of a support: (⌈τ1⌉ − 1, ⌈τ2⌉ − 1), saturating at 0 for r = 0.
#[inline]
fn step_of(tau: f64) -> usize {
    // tau ≥ 0; ceil is exact, so q < τ ≤ q + 1 holds exactly for the returned q when τ > 0.
    (tau.ceil() as usize).saturating_sub(1)
}

/// The lags q whose kernels are not identically zero at distance r [m] for step dt [s]: the
/// union of the G support ⌈τ1⌉ − 1 ..= ⌈τ2⌉ − 1 and the H support ⌈τ1⌉ − 1 ..= ⌈τ2⌉, with
/// τ_j = r/(c_j Δt); that is, the steps (q, q+1] (in elapsed time over Δt) that overlap
/// [r/c1, r/c2], plus one more for the hat's rising half. Kernels of lags outside this range are
/// exactly zero. G is zero at the last lag of the range. If r ≤ C_s Δt the range is `0..=0`.
///
/// For a mesh of diameter D the longest range ends at ⌈D/(C_s Δt)⌉ (shared/references.md §5).
/// Compute r with [`distance`].
#[inline]
pub fn nonzero_lags(medium: &Medium, r: f64, dt: f64) -> RangeInclusive<usize> {
    let (tau_p, tau_s) = retarded_steps(medium, r, dt);
    if tau_s <= 1.0 {
        return 0..=0;
    }
    step_of(tau_p)..=step_of(tau_s) + 1
}

/// Geometry of one field point relative to one source point.
#[derive(Clone, Copy)]
struct Geometry {
    r: f64,
    gamma: [f64; 3],
}

#[inline]
fn geometry(r_vec: [f64; 3]) -> Geometry {
    let r = distance(r_vec);
    let inv = 1.0 / r;
    Geometry {
        r,
        gamma: [r_vec[0] * inv, r_vec[1] * inv, r_vec[2] * inv],
    }
}

/// A time weight in normalised elapsed time σ = s/Δt: its value W(σ), its left-hand slope
/// W'(σ⁻), and its first moment ∫_{lo}^{hi} σ W(σ) dσ (lo ≤ hi).
trait TimeWeight: Copy {
    fn value(self, sigma: f64) -> f64;
    fn slope(self, sigma: f64) -> f64;
    fn moment_between(self, lo: f64, hi: f64) -> f64;
}

/// The constant-traction weight of lag q: 1 on (q, q+1].
#[derive(Clone, Copy)]
struct StepWeight {
    lag: f64,
}

impl TimeWeight for StepWeight {
    #[inline]
    fn value(self, sigma: f64) -> f64 {
        if sigma > self.lag && sigma <= self.lag + 1.0 {
            1.0
        } else {
            0.0
        }
    }

    #[inline]
    fn slope(self, _sigma: f64) -> f64 {
        // Never needed: G uses no r-derivative.
        0.0
    }

    #[inline]
    fn moment_between(self, lo: f64, hi: f64) -> f64 {
        // ∫ (q + y) dy over the clipped local interval y = σ − q ∈ [0, 1].
        let ya = (lo - self.lag).clamp(0.0, 1.0);
        let yb = (hi - self.lag).clamp(0.0, 1.0);
        (yb - ya) * (self.lag + 0.5 * (ya + yb))
    }
}

/// The linear-displacement weight of lag q: the hat Λ(σ − q) on [q − 1, q + 1].
#[derive(Clone, Copy)]
struct HatWeight {
    lag: f64,
}

impl TimeWeight for HatWeight {
    #[inline]
    fn value(self, sigma: f64) -> f64 {
        (1.0 - (sigma - self.lag).abs()).max(0.0)
    }

    #[inline]
    fn slope(self, sigma: f64) -> f64 {
        let z = sigma - self.lag;
        if z > -1.0 && z <= 0.0 {
            1.0
        } else if z > 0.0 && z <= 1.0 {
            -1.0
        } else {
            0.0
        }
    }

    #[inline]
    fn moment_between(self, lo: f64, hi: f64) -> f64 {
        // Each linear piece in a local coordinate measured from where the piece's integrand has
        // no large constant, so no digits are lost when the interval is short (τ ≪ 1 or a
        // wavefront just past a corner); factored as (y_b − y_a)·(…) for the same reason.
        let q = self.lag;
        // Rising half, σ = q − 1 + u, W = u: ∫ (q − 1 + u) u du (empty for q = 0, since σ > 0).
        let ua = (lo - (q - 1.0)).clamp(0.0, 1.0);
        let ub = (hi - (q - 1.0)).clamp(0.0, 1.0);
        let rising = (ub - ua) * (0.5 * (q - 1.0) * (ua + ub) + (ua * ua + ua * ub + ub * ub) / 3.0);
        // Falling half, σ = q + y, W = 1 − y: ∫ (q + y)(1 − y) dy.
        let ya = (lo - q).clamp(0.0, 1.0);
        let yb = (hi - q).clamp(0.0, 1.0);
        let falling = (yb - ya) * (q + 0.5 * (1.0 - q) * (ya + yb) - (ya * ya + ya * yb + yb * yb) / 3.0);
        rising + falling
    }
}

/// Time-weighted radial functions, all multiplied by 4πρ: ∫ a w ds, ∫ b w ds and their
/// r-derivatives, with u*_ik = a δ_ik + b γ_iγ_k.
#[derive(Clone, Copy, Debug)]
struct Radial {
    a: f64,
    b: f64,
    da: f64,
    db: f64,
}

/// Closed-form time integrals of the radial functions against weight `w` (module docs):
///
/// ```text
/// I_T = ∫ (s/r³)[H1 − H2] w ds = (Δt²/r³) ∫_{τ1}^{τ2} σ W(σ) dσ,   I_j = ∫ δ_j w ds / r = W(τ_j)/r
/// 4πρ a = −I_T + I_2/c2²,   4πρ b = 3 I_T + I_1/c1² − I_2/c2²
/// ∂I_T/∂r = −3 I_T/r + [W(τ2)/c2² − W(τ1)/c1²]/r²,   ∂I_j/∂r = [−W(τ_j) + τ_j W'(τ_j)]/r²
/// ```
#[inline]
fn radial<W: TimeWeight>(medium: &Medium, r: f64, dt: f64, w: W) -> Radial {
    let (tau_p, tau_s) = retarded_steps(medium, r, dt);
    let inv_cp2 = 1.0 / (medium.cp * medium.cp);
    let inv_cs2 = 1.0 / (medium.cs * medium.cs);
    let inv_r = 1.0 / r;
    let inv_r2 = inv_r * inv_r;
    let w_p = w.value(tau_p);
    let w_s = w.value(tau_s);
    let i_t = dt * dt * inv_r2 * inv_r * w.moment_between(tau_p, tau_s);
    let i_p = w_p * inv_r;
    let i_s = w_s * inv_r;
    let di_t = -3.0 * i_t * inv_r + (w_s * inv_cs2 - w_p * inv_cp2) * inv_r2;
    let di_p = (-w_p + tau_p * w.slope(tau_p)) * inv_r2;
    let di_s = (-w_s + tau_s * w.slope(tau_s)) * inv_r2;
    Radial {
        a: -i_t + i_s * inv_cs2,
        b: 3.0 * i_t + i_p * inv_cp2 - i_s * inv_cs2,
        da: -di_t + di_s * inv_cs2,
        db: 3.0 * di_t + di_p * inv_cp2 - di_s * inv_cs2,
    }
}

/// Displacement kernel (a δ_ik + b γ_iγ_k)/(4πρ) from the radial integrals.
#[inline]
fn displacement_from_radial(medium: &Medium, geo: &Geometry, rad: &Radial) -> [[f64; 3]; 3] {
    let scale = 1.0 / (4.0 * PI * medium.rho);
    let g = &geo.gamma;
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let diag = if i == k { rad.a } else { 0.0 };
            *entry = scale * (diag + rad.b * (g[i] * g[k]));
        }
    }
    out
}

/// Traction kernel from the radial integrals (module docs). μ/ρ = c2², λ/ρ = c1² − 2c2², so ρ
/// cancels against the 1/(4πρ) of u*.
#[inline]
fn traction_from_radial(medium: &Medium, geo: &Geometry, normal: [f64; 3], rad: &Radial) -> [[f64; 3]; 3] {
    let mu = medium.cs * medium.cs;
    let lambda = medium.cp * medium.cp - 2.0 * mu;
    let b_over_r = rad.b / geo.r;
    let g = &geo.gamma;
    let dr_dn = g[0] * normal[0] + g[1] * normal[1] + g[2] * normal[2];
    let c_shear = mu * (rad.da + b_over_r);
    let c_triple = 2.0 * mu * (rad.db - 2.0 * b_over_r) * dr_dn;
    let c_normal = 2.0 * mu * b_over_r + lambda * (rad.da + rad.db + 2.0 * b_over_r);
    let scale = 1.0 / (4.0 * PI);
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let diag = if i == k { dr_dn } else { 0.0 };
            *entry =
                scale * (c_shear * (diag + g[i] * normal[k]) + c_triple * g[i] * g[k] + c_normal * normal[i] * g[k]);
        }
    }
    out
}

/// Displacement kernel of lag `lag` [m/N]:
/// G_q,ik(r_vec) = ∫_{(qΔt, (q+1)Δt]} u*_ik(x, ξ, s) ds, the displacement in direction i at x of a
/// unit force in direction k at ξ held constant over one step of length dt [s], observed q steps
/// after that step ended (q = 0: the current step, m = n in paper Eq. 1). `r_vec` = x − ξ [m],
/// r > 0.
///
/// Closed form (module docs): (a δ_ik + b γ_iγ_k)/(4πρ) with the step-weighted radial integrals.
/// Symmetric in i, k and even in r_vec. Exactly zero outside ⌈τ1⌉ − 1 ≤ q ≤ ⌈τ2⌉ − 1; for
/// r ≤ C_s Δt it is [`kelvin_displacement`] at q = 0 and zero otherwise.
#[inline]
pub fn g_kernel(medium: &Medium, r_vec: [f64; 3], dt: f64, lag: usize) -> [[f64; 3]; 3] {
    let geo = geometry(r_vec);
    let (tau_p, tau_s) = retarded_steps(medium, geo.r, dt);
    if tau_s <= 1.0 {
        return if lag == 0 {
            kelvin_displacement(medium, r_vec)
        } else {
            [[0.0; 3]; 3]
        };
    }
    if lag < step_of(tau_p) || lag > step_of(tau_s) {
        return [[0.0; 3]; 3];
    }
    let rad = radial(medium, geo.r, dt, StepWeight { lag: lag as f64 });
    displacement_from_radial(medium, &geo, &rad)
}

/// Traction kernel of lag `lag` [1/m²]:
/// H_q,ik(r_vec, n) = ∫ p*_ik(x, ξ, s) Λ(s/Δt − q) ds, the traction component i at x, on the
/// surface with unit normal `normal` at x (the outward normal of the soil in the BIE), of the
/// displacement field of a unit impulse in direction k at ξ, weighted with the hat of the nodal
/// displacement q steps back (q = 0: u^n itself). `r_vec` = x − ξ [m], r > 0, dt [s].
///
/// p*_ik = σ_ij(u*_·k) n_j with derivatives with respect to x; closed form in the module docs.
/// Odd in r_vec, linear in `normal`. Exactly zero outside ⌈τ1⌉ − 1 ≤ q ≤ ⌈τ2⌉; for r ≤ C_s Δt it
/// is [`kelvin_traction`] at q = 0 and zero otherwise.
#[inline]
pub fn h_kernel(medium: &Medium, r_vec: [f64; 3], normal: [f64; 3], dt: f64, lag: usize) -> [[f64; 3]; 3] {
    let geo = geometry(r_vec);
    let (tau_p, tau_s) = retarded_steps(medium, geo.r, dt);
    if tau_s <= 1.0 {
        return if lag == 0 {
            kelvin_traction(medium, r_vec, normal)
        } else {
            [[0.0; 3]; 3]
        };
    }
    if lag < step_of(tau_p) || lag > step_of(tau_s) + 1 {
        return [[0.0; 3]; 3];
    }
    let rad = radial(medium, geo.r, dt, HatWeight { lag: lag as f64 });
    traction_from_radial(medium, &geo, normal, &rad)
}

/// Kelvin's elastostatic displacement kernel [m/N], the time integral of u* over all time:
/// U_ik = [(3 − 4ν)δ_ik + γ_iγ_k] / (16πμ(1 − ν)r), displacement i at x of a unit static force
/// in direction k at ξ; `r_vec` = x − ξ [m], r > 0.
#[inline]
pub fn kelvin_displacement(medium: &Medium, r_vec: [f64; 3]) -> [[f64; 3]; 3] {
    let geo = geometry(r_vec);
    let nu = medium.poisson();
    let scale = 1.0 / (16.0 * PI * medium.shear_modulus() * (1.0 - nu) * geo.r);
    let g = &geo.gamma;
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let diag = if i == k { 3.0 - 4.0 * nu } else { 0.0 };
            *entry = scale * (diag + (g[i] * g[k]));
        }
    }
    out
}

/// Kelvin's elastostatic traction kernel [1/m²] on the surface with unit normal n at x:
/// P_ik = −1/(8π(1 − ν)r²) { ∂r/∂n [(1 − 2ν)δ_ik + 3γ_iγ_k] + (1 − 2ν)(γ_i n_k − γ_k n_i) },
/// i the traction component, k the force direction, `r_vec` = x − ξ [m], r > 0 (Brebbia &
/// Domínguez, *Boundary Elements: An Introductory Course*, with their load index first swapped to
/// second). Equal to Σ_q H_q.
#[inline]
pub fn kelvin_traction(medium: &Medium, r_vec: [f64; 3], normal: [f64; 3]) -> [[f64; 3]; 3] {
    let geo = geometry(r_vec);
    let nu = medium.poisson();
    let one_m2nu = 1.0 - 2.0 * nu;
    let scale = -1.0 / (8.0 * PI * (1.0 - nu) * geo.r * geo.r);
    let g = &geo.gamma;
    let dr_dn = g[0] * normal[0] + g[1] * normal[1] + g[2] * normal[2];
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            let diag = if i == k { one_m2nu } else { 0.0 };
            *entry = scale * (dr_dn * (diag + 3.0 * g[i] * g[k]) + one_m2nu * (g[i] * normal[k] - g[k] * normal[i]));
        }
    }
    out
}

#[cfg(test)]
// Index loops mirror the tensor notation of the formulas being checked.
#[allow(clippy::needless_range_loop)]
mod tests;
