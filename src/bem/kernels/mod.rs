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
mod tests {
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
}
