//! 8-node hexahedral solid with incompatible (bubble) modes — Wilson (1973) with the
//! Taylor, Beresford & Wilson (1976) correction — linear elastic, isotropic, small strain.
//!
//! # Why
//! Deck slabs, beams, ballast and abutments are meshed with only one or two elements through
//! the thickness. The plain trilinear hexahedron locks in bending (spurious shear strain), the
//! incompatible-modes element reproduces pure bending exactly on rectangular meshes.
//!
//! # Units
//! Any consistent set; with SI: coordinates and displacements in m, `young` in Pa (N/m²),
//! `density` in kg/m³, stiffness in N/m, mass in kg, volume in m³, strain dimensionless.
//!
//! # Node and DOF order
//! Natural coordinates (ξ, η, ζ) ∈ [−1, 1]³. Nodes 0–3: bottom face ζ = −1, counter-clockwise
//! seen from +ζ, (ξ, η) = (−1,−1), (1,−1), (1,1), (−1,1); nodes 4–7: top face ζ = +1 in the
//! same order (see [`NODE_NATURAL`]). For a right-handed, non-inverted element
//! det J = det ∂x/∂ξ > 0. DOFs are node-major, (u_x, u_y, u_z) per node: index `3*node + c`.
//!
//! # Formulation (exactly what is implemented)
//! * Compatible field: u = Σᵢ Nᵢ(ξ) uᵢ, Nᵢ = ⅛(1 + ξξᵢ)(1 + ηηᵢ)(1 + ζζᵢ); geometry is
//!   interpolated with the same Nᵢ. Jacobian J(ξ)ₘⱼ = ∂xⱼ/∂ξₘ = Σᵢ ∂Nᵢ/∂ξₘ xᵢⱼ,
//!   j(ξ) = det J(ξ), ∇ₓNᵢ = J⁻¹ ∇_ξ Nᵢ.
//! * Incompatible field: u_a = Σₖ Pₖ(ξ) αₖ with the three bubbles P₁ = 1 − ξ², P₂ = 1 − η²,
//!   P₃ = 1 − ζ², one per displacement component: 9 internal parameters, ordered
//!   α[3k + c] = mode k (ξ, η, ζ), component c (x, y, z).
//! * Taylor correction: the bubble gradients use the Jacobian at the element centre,
//!   J₀ = J(0), j₀ = det J₀, and are scaled by j₀/j(ξ):
//!   ∇ₓPₖ(ξ) := (j₀ / j(ξ)) · J₀⁻¹ ∇_ξ Pₖ(ξ), with ∇_ξ Pₖ = −2 ξₖ eₖ.
//!   The incompatible strain ε_a = B_a(ξ) α is built from these gradients. Then
//!   ∫ ∇ₓPₖ dV = ∫ (j₀/j) J₀⁻¹ ∇_ξ Pₖ j dξ = j₀ J₀⁻¹ ∫_{[−1,1]³} ∇_ξ Pₖ dξ = 0 for *any* element
//!   shape (the 2×2×2 rule integrates it exactly), so a constant stress does no work on the bubbles,
//!   α = 0 under a linear displacement field and the patch test is passed on distorted
//!   meshes. The integrals are therefore (2×2×2 Gauss, unit weights):
//!   - K_uu = Σ_g B_uᵀ D B_u j(ξ_g)
//!   - K_ua = Σ_g B_uᵀ D B̂_a j₀               (B̂_a: J₀⁻¹ gradients without the j₀/j factor)
//!   - K_aa = Σ_g B̂_aᵀ D B̂_a j₀² / j(ξ_g)
//!
//!   i.e. the terms coupling to the modes carry the centre determinant j₀ as the brief asks;
//!   the consistent (variational, enhanced-strain form of Simo & Rifai 1990) K_aa carries
//!   j₀²/j, which equals j₀ for parallelepipeds (constant j). The element is frame invariant.
//! * Static condensation: K = K_uu − K_ua K_aa⁻¹ K_au, done as K_aa = L Lᵀ (Cholesky),
//!   Y = L⁻¹ K_au, K = K_uu − YᵀY (symmetric by construction).
//! * Isotropic material: with λ = Eν/((1+ν)(1−2ν)) and μ = E/(2(1+ν)), the 3×3 block for
//!   two fields with gradients g, h is λ g hᵀ + μ h gᵀ + μ (g·h) I, which is identical to
//!   BᵀDB with [`elasticity`] but far cheaper (checked in the tests).
//! * Mass: consistent ∫ρ NᵀN dV of the trilinear functions only (bubbles carry no mass),
//!   2×2×2 Gauss (exact for parallelepipeds; total mass exact for any shape).
//!
//! # Validity and errors
//! j is checked at the 8 Gauss points (indices 0–7, same order as the nodes with ±1/√3) and at
//! the centre (index 8); it must be finite and > 0, otherwise
//! [`Hex8Error::NonPositiveJacobian`]. NaN/inf coordinates therefore give an error, never a
//! panic. Nothing in this module allocates except the returned `Box`.

#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use std::fmt;

/// Number of nodes.
pub const NODES: usize = 8;
/// Number of DOFs: 3 translations per node, index `3*node + component`.
pub const DOFS: usize = 24;
/// Number of condensed incompatible-mode parameters (3 bubbles × 3 components).
pub const INCOMPATIBLE_MODES: usize = 9;

/// Natural coordinates (ξ, η, ζ) of the nodes, in node order: bottom face ζ = −1
/// counter-clockwise seen from +ζ, then the top face ζ = +1 in the same order.
pub const NODE_NATURAL: [[f64; 3]; 8] = [
    [-1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, -1.0],
    [-1.0, -1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0],
];

/// 1/√3, abscissa of the 2-point Gauss rule (weights 1).
const GAUSS: f64 = 0.577_350_269_189_625_8;

/// Errors of the element routines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Hex8Error {
    /// det J is not finite and positive (inverted, degenerate, or NaN/inf coordinates).
    /// `gauss_point` 0–7 are the 2×2×2 Gauss points (node order, ±1/√3), 8 is the element
    /// centre ξ = 0, 9 is the evaluation point of [`strain_at`].
    NonPositiveJacobian { gauss_point: usize, det: f64 },
    /// Requires finite E > 0 and −1 < ν < 0.5.
    InvalidMaterial { young: f64, poisson: f64 },
    /// Requires a finite density ≥ 0.
    InvalidDensity { density: f64 },
    /// The 9×9 incompatible-mode stiffness K_aa is not numerically positive definite
    /// (only possible for absurdly distorted or ill-scaled elements).
    SingularIncompatibleModes,
}

impl fmt::Display for Hex8Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Hex8Error::NonPositiveJacobian { gauss_point, det } => {
                let at = match gauss_point {
                    0..=7 => format!("Gauss point {}", gauss_point + 1),
                    8 => "the centre".to_string(),
                    _ => "the evaluation point".to_string(),
                };
                write!(
                    f,
                    "the hexahedron is inverted or degenerate (its Jacobian determinant is {det:e} at {at}): \
                     check the order of its nodes and that its coordinates are finite"
                )
            }
            Hex8Error::InvalidMaterial { young, poisson } => write!(
                f,
                "the solid's material is invalid (E = {young} Pa, ν = {poisson}): E must be positive and ν \
                 between −1 and 0.5"
            ),
            Hex8Error::InvalidDensity { density } => write!(
                f,
                "the solid's density {density} kg/m³ is invalid: it must be a finite number, zero or more"
            ),
            Hex8Error::SingularIncompatibleModes => f.write_str(
                "the hexahedron's incompatible-mode stiffness is not positive definite: the element is badly \
                 distorted or its dimensions are ill-scaled",
            ),
        }
    }
}

impl std::error::Error for Hex8Error {}

/// Isotropic elasticity matrix D (6×6) with σ = D ε, Voigt order xx, yy, zz, xy, yz, zx and
/// engineering shear strains γ = 2ε. With λ = Eν/((1+ν)(1−2ν)), μ = E/(2(1+ν)):
/// D = [[λ+2μ, λ, λ], [λ, λ+2μ, λ], [λ, λ, λ+2μ]] ⊕ diag(μ, μ, μ). Units of `young`.
/// No validation (ν = 0.5 gives infinite entries).
pub fn elasticity(young: f64, poisson: f64) -> [[f64; 6]; 6] {
    let (lam, mu) = lame(young, poisson);
    let mut d = [[0.0; 6]; 6];
    for i in 0..3 {
        for j in 0..3 {
            d[i][j] = lam;
        }
        d[i][i] = lam + 2.0 * mu;
        d[i + 3][i + 3] = mu;
    }
    d
}

/// Stiffness (24×24, units of `young`·length) with the 9 incompatible modes condensed out
/// statically: K = K_uu − K_ua K_aa⁻¹ K_au, 2×2×2 Gauss, Taylor-corrected modes (module doc).
/// Symmetric, positive semi-definite with exactly the 6 rigid-body modes in its null space.
pub fn stiffness(coords: &[[f64; 3]; 8], young: f64, poisson: f64) -> Result<Box<[[f64; 24]; 24]>, Hex8Error> {
    let (lam, mu) = checked_lame(young, poisson)?;
    let geo = Geometry::new(coords)?;
    let mut k = Box::new([[0.0; 24]; 24]);
    let mut kua = [[0.0; 9]; 24];
    let mut kaa = [[0.0; 9]; 9];
    geo.kuu(lam, mu, &mut k);
    geo.kua_kaa(lam, mu, &mut kua, &mut kaa);
    cholesky9(&mut kaa)?;
    // Y = L⁻¹ K_au (9×24), stored column-wise per DOF: y[p][r].
    let mut y = [[0.0; 9]; 24];
    for p in 0..24 {
        y[p] = forward9(&kaa, &kua[p]);
    }
    for p in 0..24 {
        for q in p..24 {
            let mut s = 0.0;
            for r in 0..9 {
                s += y[p][r] * y[q][r];
            }
            k[p][q] -= s;
            k[q][p] = k[p][q];
        }
    }
    Ok(k)
}

/// Plain trilinear stiffness K_uu = Σ_g B_uᵀ D B_u j (no incompatible modes), 2×2×2 Gauss.
/// For comparison in tests and benchmarks; locks in bending.
pub fn stiffness_trilinear(
    coords: &[[f64; 3]; 8],
    young: f64,
    poisson: f64,
) -> Result<Box<[[f64; 24]; 24]>, Hex8Error> {
    let (lam, mu) = checked_lame(young, poisson)?;
    let geo = Geometry::new(coords)?;
    let mut k = Box::new([[0.0; 24]; 24]);
    geo.kuu(lam, mu, &mut k);
    Ok(k)
}

/// Consistent mass matrix M = ∫ρ NᵀN dV (24×24, units of `density`·length³) of the trilinear
/// shape functions (incompatible modes carry no mass), 2×2×2 Gauss:
/// M[3i+c][3j+c] = Σ_g ρ Nᵢ Nⱼ j, zero between different components.
pub fn mass(coords: &[[f64; 3]; 8], density: f64) -> Result<Box<[[f64; 24]; 24]>, Hex8Error> {
    if !(density.is_finite() && density >= 0.0) {
        return Err(Hex8Error::InvalidDensity { density });
    }
    let geo = Geometry::new(coords)?;
    let mut m = Box::new([[0.0; 24]; 24]);
    for g in 0..8 {
        let n = shape(gauss_point(g));
        let w = density * geo.det[g];
        for i in 0..8 {
            for j in i..8 {
                let v = w * n[i] * n[j];
                for c in 0..3 {
                    m[3 * i + c][3 * j + c] += v;
                }
            }
        }
    }
    for i in 0..8 {
        for j in (i + 1)..8 {
            for c in 0..3 {
                m[3 * j + c][3 * i + c] = m[3 * i + c][3 * j + c];
            }
        }
    }
    Ok(m)
}

/// Volume V = Σ_g j(ξ_g) by 2×2×2 Gauss (exact for trilinear geometry, since j is at most
/// quadratic in each natural coordinate). Unchecked: an inverted element gives a negative or
/// meaningless value, NaN coordinates give NaN.
pub fn volume(coords: &[[f64; 3]; 8]) -> f64 {
    (0..8)
        .map(|g| det3(&jacobian(coords, &shape_derivs(gauss_point(g)))))
        .sum()
}

/// Strain (Voigt: ε_xx, ε_yy, ε_zz, γ_xy, γ_yz, γ_zx) at the element centre ξ = 0 from nodal
/// displacements `u` (DOF order of the module). This is the compatible strain B_u(0) u plus the
/// incompatible strain B_a(0) α with α = −K_aa⁻¹ K_au u from the same condensation; since
/// ∇_ξ Pₖ = −2ξₖ eₖ vanishes at ξ = 0 the incompatible part is identically zero there, so it is
/// not computed (the test `centre_strain_equals_full_recovery` checks this against
/// [`strain_at`]). `young`/`poisson` are validated only, for API symmetry.
pub fn centre_strain(coords: &[[f64; 3]; 8], young: f64, poisson: f64, u: &[f64; 24]) -> Result<[f64; 6], Hex8Error> {
    checked_lame(young, poisson)?;
    let geo = Geometry::new(coords)?;
    let dn = shape_derivs([0.0; 3]);
    let mut eps = [0.0; 6];
    for i in 0..8 {
        let g = mat_vec(&geo.jinv0, &dn[i]);
        add_strain(&mut eps, &g, &[u[3 * i], u[3 * i + 1], u[3 * i + 2]]);
    }
    Ok(eps)
}

/// Strain (Voigt, as [`centre_strain`]) at natural coordinates `xi` (normally inside
/// [−1, 1]³, e.g. the Gauss points for stress output): B_u(ξ) u + B_a(ξ) α with the condensed
/// incompatible parameters α = −K_aa⁻¹ K_au u recovered exactly as in [`stiffness`].
/// Costs about as much as one stiffness evaluation.
pub fn strain_at(
    coords: &[[f64; 3]; 8],
    young: f64,
    poisson: f64,
    u: &[f64; 24],
    xi: [f64; 3],
) -> Result<[f64; 6], Hex8Error> {
    let (lam, mu) = checked_lame(young, poisson)?;
    let geo = Geometry::new(coords)?;
    let mut kua = [[0.0; 9]; 24];
    let mut kaa = [[0.0; 9]; 9];
    geo.kua_kaa(lam, mu, &mut kua, &mut kaa);
    cholesky9(&mut kaa)?;
    // f = K_au u; α = −L⁻ᵀ L⁻¹ f.
    let mut f = [0.0; 9];
    for p in 0..24 {
        for r in 0..9 {
            f[r] += kua[p][r] * u[p];
        }
    }
    let z = forward9(&kaa, &f);
    let alpha = backward9(&kaa, &z).map(|v| -v);

    let j = jacobian(coords, &shape_derivs(xi));
    let det = det3(&j);
    if !(det.is_finite() && det > 0.0) {
        return Err(Hex8Error::NonPositiveJacobian { gauss_point: 9, det });
    }
    let jinv = inv3(&j, det);
    let dn = shape_derivs(xi);
    let mut eps = [0.0; 6];
    for i in 0..8 {
        let g = mat_vec(&jinv, &dn[i]);
        add_strain(&mut eps, &g, &[u[3 * i], u[3 * i + 1], u[3 * i + 2]]);
    }
    let scale = geo.det0 / det;
    for k in 0..3 {
        let g = bubble_grad(&geo.jinv0, xi, k, scale);
        add_strain(&mut eps, &g, &[alpha[3 * k], alpha[3 * k + 1], alpha[3 * k + 2]]);
    }
    Ok(eps)
}

// ---------------------------------------------------------------------------------------------
// Internals (fixed-size arrays only).

/// Per-element geometry at the 8 Gauss points and the centre.
struct Geometry {
    /// j(ξ_g).
    det: [f64; 8],
    /// ∇ₓNᵢ at Gauss point g: dndx[g][i][c].
    dndx: [[[f64; 3]; 8]; 8],
    /// j₀ = det J(0).
    det0: f64,
    /// J(0)⁻¹.
    jinv0: [[f64; 3]; 3],
}

impl Geometry {
    fn new(coords: &[[f64; 3]; 8]) -> Result<Self, Hex8Error> {
        let mut det = [0.0; 8];
        let mut dndx = [[[0.0; 3]; 8]; 8];
        for g in 0..8 {
            let dn = shape_derivs(gauss_point(g));
            let j = jacobian(coords, &dn);
            let d = det3(&j);
            if !(d.is_finite() && d > 0.0) {
                return Err(Hex8Error::NonPositiveJacobian { gauss_point: g, det: d });
            }
            let jinv = inv3(&j, d);
            det[g] = d;
            for i in 0..8 {
                dndx[g][i] = mat_vec(&jinv, &dn[i]);
            }
        }
        let j0 = jacobian(coords, &shape_derivs([0.0; 3]));
        let det0 = det3(&j0);
        if !(det0.is_finite() && det0 > 0.0) {
            return Err(Hex8Error::NonPositiveJacobian {
                gauss_point: 8,
                det: det0,
            });
        }
        Ok(Geometry {
            det,
            dndx,
            det0,
            jinv0: inv3(&j0, det0),
        })
    }

    /// Adds K_uu into `k` (which must be zero on entry).
    fn kuu(&self, lam: f64, mu: f64, k: &mut [[f64; 24]; 24]) {
        for g in 0..8 {
            let (lw, mw) = (lam * self.det[g], mu * self.det[g]);
            let d = &self.dndx[g];
            for i in 0..8 {
                for j in i..8 {
                    let b = pair_block(&d[i], &d[j], lw, mw);
                    for a in 0..3 {
                        for c in 0..3 {
                            k[3 * i + a][3 * j + c] += b[a][c];
                        }
                    }
                }
            }
        }
        for i in 0..8 {
            for j in (i + 1)..8 {
                for a in 0..3 {
                    for c in 0..3 {
                        k[3 * j + c][3 * i + a] = k[3 * i + a][3 * j + c];
                    }
                }
            }
        }
    }

    /// Fills K_ua (stored as kua[dof][mode]) and K_aa (both must be zero on entry).
    fn kua_kaa(&self, lam: f64, mu: f64, kua: &mut [[f64; 9]; 24], kaa: &mut [[f64; 9]; 9]) {
        for g in 0..8 {
            let xi = gauss_point(g);
            let scale = self.det0 / self.det[g];
            let bub = [0, 1, 2].map(|k| bubble_grad(&self.jinv0, xi, k, scale));
            let (lw, mw) = (lam * self.det[g], mu * self.det[g]);
            for i in 0..8 {
                for (k, bk) in bub.iter().enumerate() {
                    let b = pair_block(&self.dndx[g][i], bk, lw, mw);
                    for a in 0..3 {
                        for c in 0..3 {
                            kua[3 * i + a][3 * k + c] += b[a][c];
                        }
                    }
                }
            }
            for k in 0..3 {
                for l in 0..3 {
                    let b = pair_block(&bub[k], &bub[l], lw, mw);
                    for a in 0..3 {
                        for c in 0..3 {
                            kaa[3 * k + a][3 * l + c] += b[a][c];
                        }
                    }
                }
            }
        }
        // Exact symmetry of K_aa.
        for r in 0..9 {
            for s in (r + 1)..9 {
                let v = 0.5 * (kaa[r][s] + kaa[s][r]);
                kaa[r][s] = v;
                kaa[s][r] = v;
            }
        }
    }
}

fn lame(young: f64, poisson: f64) -> (f64, f64) {
    let lam = young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
    let mu = young / (2.0 * (1.0 + poisson));
    (lam, mu)
}

fn checked_lame(young: f64, poisson: f64) -> Result<(f64, f64), Hex8Error> {
    if !(young.is_finite() && young > 0.0 && poisson > -1.0 && poisson < 0.5) {
        return Err(Hex8Error::InvalidMaterial { young, poisson });
    }
    Ok(lame(young, poisson))
}

/// Gauss point g of the 2×2×2 rule, in node order.
fn gauss_point(g: usize) -> [f64; 3] {
    let p = NODE_NATURAL[g];
    [p[0] * GAUSS, p[1] * GAUSS, p[2] * GAUSS]
}

/// Trilinear shape functions Nᵢ(ξ).
fn shape(xi: [f64; 3]) -> [f64; 8] {
    let mut n = [0.0; 8];
    for (i, p) in NODE_NATURAL.iter().enumerate() {
        n[i] = 0.125 * (1.0 + xi[0] * p[0]) * (1.0 + xi[1] * p[1]) * (1.0 + xi[2] * p[2]);
    }
    n
}

/// ∂Nᵢ/∂ξₘ: dn[i][m].
fn shape_derivs(xi: [f64; 3]) -> [[f64; 3]; 8] {
    let mut dn = [[0.0; 3]; 8];
    for (i, p) in NODE_NATURAL.iter().enumerate() {
        let a = 1.0 + xi[0] * p[0];
        let b = 1.0 + xi[1] * p[1];
        let c = 1.0 + xi[2] * p[2];
        dn[i] = [0.125 * p[0] * b * c, 0.125 * a * p[1] * c, 0.125 * a * b * p[2]];
    }
    dn
}

/// J[m][j] = ∂xⱼ/∂ξₘ.
fn jacobian(coords: &[[f64; 3]; 8], dn: &[[f64; 3]; 8]) -> [[f64; 3]; 3] {
    let mut j = [[0.0; 3]; 3];
    for i in 0..8 {
        for m in 0..3 {
            for c in 0..3 {
                j[m][c] += dn[i][m] * coords[i][c];
            }
        }
    }
    j
}

fn det3(a: &[[f64; 3]; 3]) -> f64 {
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
}

/// Inverse from the cofactors, `det` = det3(a) (checked non-zero by the caller).
fn inv3(a: &[[f64; 3]; 3], det: f64) -> [[f64; 3]; 3] {
    let r = 1.0 / det;
    [
        [
            r * (a[1][1] * a[2][2] - a[1][2] * a[2][1]),
            r * (a[0][2] * a[2][1] - a[0][1] * a[2][2]),
            r * (a[0][1] * a[1][2] - a[0][2] * a[1][1]),
        ],
        [
            r * (a[1][2] * a[2][0] - a[1][0] * a[2][2]),
            r * (a[0][0] * a[2][2] - a[0][2] * a[2][0]),
            r * (a[0][2] * a[1][0] - a[0][0] * a[1][2]),
        ],
        [
            r * (a[1][0] * a[2][1] - a[1][1] * a[2][0]),
            r * (a[0][1] * a[2][0] - a[0][0] * a[2][1]),
            r * (a[0][0] * a[1][1] - a[0][1] * a[1][0]),
        ],
    ]
}

fn mat_vec(a: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    ]
}

/// Taylor-corrected physical gradient of bubble k at ξ: scale · J₀⁻¹ (−2ξₖ eₖ),
/// scale = j₀/j(ξ).
fn bubble_grad(jinv0: &[[f64; 3]; 3], xi: [f64; 3], k: usize, scale: f64) -> [f64; 3] {
    let s = -2.0 * xi[k] * scale;
    [jinv0[0][k] * s, jinv0[1][k] * s, jinv0[2][k] * s]
}

/// Isotropic 3×3 block ∫ (B_gᵀ D B_h) for fields with gradients g (row) and h (column):
/// λ g hᵀ + μ h gᵀ + μ (g·h) I, with lw = λ·weight, mw = μ·weight.
#[inline(always)]
fn pair_block(g: &[f64; 3], h: &[f64; 3], lw: f64, mw: f64) -> [[f64; 3]; 3] {
    let dot = mw * (g[0] * h[0] + g[1] * h[1] + g[2] * h[2]);
    let mut b = [[0.0; 3]; 3];
    for a in 0..3 {
        for c in 0..3 {
            b[a][c] = lw * g[a] * h[c] + mw * g[c] * h[a];
        }
        b[a][a] += dot;
    }
    b
}

/// Adds the Voigt strain of the field (gradient g) ⊗ (vector d).
fn add_strain(eps: &mut [f64; 6], g: &[f64; 3], d: &[f64; 3]) {
    eps[0] += g[0] * d[0];
    eps[1] += g[1] * d[1];
    eps[2] += g[2] * d[2];
    eps[3] += g[1] * d[0] + g[0] * d[1];
    eps[4] += g[2] * d[1] + g[1] * d[2];
    eps[5] += g[0] * d[2] + g[2] * d[0];
}

/// In-place Cholesky A = L Lᵀ (lower triangle overwritten by L).
fn cholesky9(a: &mut [[f64; 9]; 9]) -> Result<(), Hex8Error> {
    for j in 0..9 {
        let orig = a[j][j];
        let mut d = orig;
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if !(d.is_finite() && d > 1e-13 * orig.abs()) {
            return Err(Hex8Error::SingularIncompatibleModes);
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in (j + 1)..9 {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    Ok(())
}

/// Solves L y = b.
fn forward9(l: &[[f64; 9]; 9], b: &[f64; 9]) -> [f64; 9] {
    let mut y = [0.0; 9];
    for r in 0..9 {
        let mut s = b[r];
        for k in 0..r {
            s -= l[r][k] * y[k];
        }
        y[r] = s / l[r][r];
    }
    y
}

/// Solves Lᵀ x = y.
fn backward9(l: &[[f64; 9]; 9], y: &[f64; 9]) -> [f64; 9] {
    let mut x = [0.0; 9];
    for r in (0..9).rev() {
        let mut s = y[r];
        for k in (r + 1)..9 {
            s -= l[k][r] * x[k];
        }
        x[r] = s / l[r][r];
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn unit_cube() -> [[f64; 3]; 8] {
        NODE_NATURAL.map(|p| [0.5 * (p[0] + 1.0), 0.5 * (p[1] + 1.0), 0.5 * (p[2] + 1.0)])
    }

    /// A general distorted (non-parallelepiped, warped faces) hexahedron.
    fn distorted() -> [[f64; 3]; 8] {
        [
            [0.0, 0.0, 0.0],
            [2.1, 0.2, -0.1],
            [2.4, 1.7, 0.3],
            [-0.2, 1.3, 0.1],
            [0.3, -0.1, 1.2],
            [1.8, 0.1, 0.9],
            [2.2, 1.9, 1.6],
            [0.1, 1.5, 1.1],
        ]
    }

    fn to_dmatrix(a: &[[f64; 24]; 24]) -> DMatrix<f64> {
        DMatrix::from_fn(24, 24, |i, j| a[i][j])
    }

    fn max_abs(a: &[[f64; 24]; 24]) -> f64 {
        a.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()))
    }

    fn assert_symmetric(a: &[[f64; 24]; 24]) {
        let s = max_abs(a);
        for i in 0..24 {
            for j in 0..24 {
                assert!((a[i][j] - a[j][i]).abs() <= 1e-12 * s, "asymmetric at {i},{j}");
            }
        }
    }

    fn zero_eigenvalues(a: &[[f64; 24]; 24]) -> (usize, f64, f64) {
        let e = to_dmatrix(a).symmetric_eigen().eigenvalues;
        let emax = e.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let emin = e.iter().fold(f64::INFINITY, |m, &v| m.min(v));
        let nz = e.iter().filter(|v| v.abs() < 1e-10 * emax).count();
        // smallest non-zero eigenvalue, relative
        let smallest_pos = e
            .iter()
            .filter(|v| v.abs() >= 1e-10 * emax)
            .fold(f64::INFINITY, |m, &v| m.min(v));
        (nz, emin / emax, smallest_pos / emax)
    }

    /// Reference: the K of an element must be symmetric and PSD with a 6-dimensional null
    /// space (rigid-body modes); M symmetric positive definite (Bathe, FE Procedures, §4.2).
    #[test]
    fn symmetry_and_rigid_body_eigenvalues() {
        for (name, c) in [("cube", unit_cube()), ("distorted", distorted())] {
            for (kind, k) in [
                ("incompatible", stiffness(&c, 210e9, 0.3).unwrap()),
                ("trilinear", stiffness_trilinear(&c, 210e9, 0.3).unwrap()),
            ] {
                assert_symmetric(&k);
                let (nz, rel_min, rel_pos) = zero_eigenvalues(&k);
                println!(
                    "{name} {kind}: zero eigenvalues = {nz}, min/max = {rel_min:e}, smallest nonzero/max = {rel_pos:e}"
                );
                assert_eq!(nz, 6, "{name} {kind}");
                assert!(rel_min > -1e-12, "{name} {kind} not PSD");
                assert!(rel_pos > 1e-6, "{name} {kind}: spurious near-zero mode");
            }
            let m = mass(&c, 7850.0).unwrap();
            assert_symmetric(&m);
            let e = to_dmatrix(&m).symmetric_eigen().eigenvalues;
            assert!(e.iter().all(|&v| v > 0.0), "{name}: M not positive definite");
        }
    }

    /// Reference: Σᵢⱼ M_ij over one direction = ∫ρ (ΣNᵢ)(ΣNⱼ) dV = ρV (partition of unity).
    /// Volumes: parallelepiped |a·(b×c)|; frustum of a square pyramid h/3 (A₁ + A₂ + √(A₁A₂)).
    #[test]
    fn mass_and_volume() {
        for c in [unit_cube(), distorted()] {
            let rho = 2500.0;
            let m = mass(&c, rho).unwrap();
            let v = volume(&c);
            for comp in 0..3 {
                let mut s = 0.0;
                for i in 0..8 {
                    for j in 0..8 {
                        s += m[3 * i + comp][3 * j + comp];
                    }
                }
                assert!((s - rho * v).abs() <= 1e-12 * rho * v, "total mass {s} vs {}", rho * v);
            }
            // no coupling between components
            assert_eq!(m[0][1], 0.0);
        }
        // parallelepiped o + s₁a + s₂b + s₃c
        let (o, a, b, cc) = ([0.3, -0.2, 1.0], [2.0, 0.3, 0.1], [0.5, 1.5, -0.2], [0.2, 0.4, 0.9]);
        let pp = NODE_NATURAL.map(|p| {
            let s = [0.5 * (p[0] + 1.0), 0.5 * (p[1] + 1.0), 0.5 * (p[2] + 1.0)];
            [0, 1, 2].map(|d| o[d] + s[0] * a[d] + s[1] * b[d] + s[2] * cc[d])
        });
        let cross = [
            b[1] * cc[2] - b[2] * cc[1],
            b[2] * cc[0] - b[0] * cc[2],
            b[0] * cc[1] - b[1] * cc[0],
        ];
        let exact = (a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]).abs();
        let v = volume(&pp);
        println!("parallelepiped volume {v} exact {exact}");
        assert!((v - exact).abs() < 1e-13 * exact);
        // frustum: bottom square side 2 centred at origin, top side 1, height h
        let h = 1.7;
        let fr = NODE_NATURAL.map(|p| {
            let half = if p[2] < 0.0 { 1.0 } else { 0.5 };
            [p[0] * half, p[1] * half, if p[2] < 0.0 { 0.0 } else { h }]
        });
        let exact = h / 3.0 * (4.0 + 1.0 + 2.0);
        let v = volume(&fr);
        println!("frustum volume {v} exact {exact}");
        assert!((v - exact).abs() < 1e-13 * exact);
    }

    /// The block formula λghᵀ + μhgᵀ + μ(g·h)I must equal BᵀDB with `elasticity` (trilinear
    /// part) — ties the cheap implementation to the textbook one.
    #[test]
    fn block_formula_matches_btdb() {
        let c = distorted();
        let (e, nu) = (30e9, 0.2);
        let d = elasticity(e, nu);
        let k = stiffness_trilinear(&c, e, nu).unwrap();
        let mut kr = [[0.0; 24]; 24];
        for g in 0..8 {
            let dn = shape_derivs(gauss_point(g));
            let j = jacobian(&c, &dn);
            let det = det3(&j);
            let ji = inv3(&j, det);
            let mut b = [[0.0; 24]; 6];
            for i in 0..8 {
                let gr = mat_vec(&ji, &dn[i]);
                for comp in 0..3 {
                    let mut unit = [0.0; 3];
                    unit[comp] = 1.0;
                    let mut eps = [0.0; 6];
                    add_strain(&mut eps, &gr, &unit);
                    for r in 0..6 {
                        b[r][3 * i + comp] = eps[r];
                    }
                }
            }
            for p in 0..24 {
                for q in 0..24 {
                    let mut s = 0.0;
                    for r in 0..6 {
                        for t in 0..6 {
                            s += b[r][p] * d[r][t] * b[t][q];
                        }
                    }
                    kr[p][q] += s * det;
                }
            }
        }
        let s = max_abs(&k);
        for p in 0..24 {
            for q in 0..24 {
                assert!((k[p][q] - kr[p][q]).abs() < 1e-13 * s);
            }
        }
    }

    /// MacNeal & Harder (1985), "A proposed standard set of problems to test finite element
    /// accuracy", Fin. Elem. Anal. Des. 1, 3–20: unit cube patch of 7 distorted hexahedra;
    /// the inner node coordinates are those of the paper.
    fn macneal_harder_patch() -> (Vec<[f64; 3]>, Vec<[usize; 8]>) {
        let mut x: Vec<[f64; 3]> = unit_cube().to_vec(); // nodes 0–7: outer corners
        x.extend_from_slice(&[
            [0.249, 0.342, 0.192],
            [0.826, 0.288, 0.288],
            [0.850, 0.649, 0.263],
            [0.273, 0.750, 0.230],
            [0.320, 0.186, 0.643],
            [0.677, 0.305, 0.683],
            [0.788, 0.693, 0.644],
            [0.165, 0.745, 0.702],
        ]); // nodes 8–15: inner, same corner correspondence
        let (o, i) = (|k: usize| k, |k: usize| k + 8);
        let elems = vec![
            [i(0), i(1), i(2), i(3), i(4), i(5), i(6), i(7)], // centre
            [o(0), o(1), o(2), o(3), i(0), i(1), i(2), i(3)], // z = 0
            [i(4), i(5), i(6), i(7), o(4), o(5), o(6), o(7)], // z = 1
            [o(0), o(1), i(1), i(0), o(4), o(5), i(5), i(4)], // y = 0
            [i(3), i(2), o(2), o(3), i(7), i(6), o(6), o(7)], // y = 1
            [o(0), i(0), i(3), o(3), o(4), i(4), i(7), o(7)], // x = 0
            [i(1), o(1), o(2), i(2), i(5), o(5), o(6), i(6)], // x = 1
        ];
        (x, elems)
    }

    fn elem_coords(x: &[[f64; 3]], e: &[usize; 8]) -> [[f64; 3]; 8] {
        e.map(|n| x[n])
    }

    fn assemble(
        x: &[[f64; 3]],
        elems: &[[usize; 8]],
        f: impl Fn(&[[f64; 3]; 8]) -> Box<[[f64; 24]; 24]>,
    ) -> DMatrix<f64> {
        let n = 3 * x.len();
        let mut k = DMatrix::zeros(n, n);
        for e in elems {
            let ke = f(&elem_coords(x, e));
            for a in 0..24 {
                for b in 0..24 {
                    k[(3 * e[a / 3] + a % 3, 3 * e[b / 3] + b % 3)] += ke[a][b];
                }
            }
        }
        k
    }

    /// Solves K u = f with the DOFs in `fixed` prescribed to `u_fixed`; returns the full u.
    fn solve_prescribed(k: &DMatrix<f64>, f: &DVector<f64>, fixed: &[usize], u_fixed: &[f64]) -> DVector<f64> {
        let n = k.nrows();
        let mut is_fixed = vec![None; n];
        for (p, &d) in fixed.iter().enumerate() {
            is_fixed[d] = Some(u_fixed[p]);
        }
        let free: Vec<usize> = (0..n).filter(|&d| is_fixed[d].is_none()).collect();
        let kff = DMatrix::from_fn(free.len(), free.len(), |a, b| k[(free[a], free[b])]);
        let rhs = DVector::from_fn(free.len(), |a, _| {
            let mut s = f[free[a]];
            for (d, v) in is_fixed.iter().enumerate() {
                if let Some(v) = v {
                    s -= k[(free[a], d)] * v;
                }
            }
            s
        });
        let uf = kff.lu().solve(&rhs).expect("singular");
        let mut u = DVector::zeros(n);
        for d in 0..n {
            u[d] = is_fixed[d].unwrap_or(0.0);
        }
        for (a, &d) in free.iter().enumerate() {
            u[d] = uf[a];
        }
        u
    }

    /// Patch test (Irons; MacNeal & Harder 1985 7-element patch): boundary nodes get
    /// u = A x + b, the interior nodes must reproduce it and all strains equal sym(A).
    #[test]
    fn patch_test_macneal_harder() {
        let (x, elems) = macneal_harder_patch();
        let vol: f64 = elems.iter().map(|e| volume(&elem_coords(&x, e))).sum();
        assert!((vol - 1.0).abs() < 1e-13, "patch volume {vol}");
        // O(1) field (the problem is linear) so that the 1e-10 tolerance is a relative one.
        let a = [[1.0, 2.0, -0.5], [0.7, -1.1, 0.3], [-0.4, 0.9, 1.3]];
        let bvec = [0.2, -0.1, 0.05];
        let lin = |p: [f64; 3]| [0, 1, 2].map(|r| a[r][0] * p[0] + a[r][1] * p[1] + a[r][2] * p[2] + bvec[r]);
        let eps_exact = [
            a[0][0],
            a[1][1],
            a[2][2],
            a[0][1] + a[1][0],
            a[1][2] + a[2][1],
            a[2][0] + a[0][2],
        ];
        let (e, nu) = (1.0e6, 0.25);
        let fixed: Vec<usize> = (0..24).collect(); // outer corner nodes 0–7
        let u_fixed: Vec<f64> = (0..8).flat_map(|n| lin(x[n])).collect();
        for (kind, incompatible) in [("incompatible", true), ("trilinear", false)] {
            let k = assemble(&x, &elems, |c| {
                if incompatible {
                    stiffness(c, e, nu).unwrap()
                } else {
                    stiffness_trilinear(c, e, nu).unwrap()
                }
            });
            let u = solve_prescribed(&k, &DVector::zeros(48), &fixed, &u_fixed);
            let mut err_u: f64 = 0.0;
            for n in 8..16 {
                let ex = lin(x[n]);
                for c in 0..3 {
                    err_u = err_u.max((u[3 * n + c] - ex[c]).abs());
                }
            }
            let mut err_eps: f64 = 0.0;
            for el in &elems {
                let c = elem_coords(&x, el);
                let mut ue = [0.0; 24];
                for a in 0..24 {
                    ue[a] = u[3 * el[a / 3] + a % 3];
                }
                let mut strains = vec![centre_strain(&c, e, nu, &ue).unwrap()];
                if incompatible {
                    for g in 0..8 {
                        strains.push(strain_at(&c, e, nu, &ue, gauss_point(g)).unwrap());
                    }
                }
                for s in strains {
                    for r in 0..6 {
                        err_eps = err_eps.max((s[r] - eps_exact[r]).abs());
                    }
                }
            }
            println!("patch test {kind}: max |u - u_exact| = {err_u:e}, max |eps - eps_exact| = {err_eps:e} (|A| ~ 1)");
            assert!(err_u < 1e-10, "{kind}: displacement error {err_u}");
            assert!(err_eps < 1e-10, "{kind}: strain error {err_eps}");
        }
    }

    /// Shows the need for the Taylor correction: with the bubble gradients taken from the local
    /// J(ξ) (original Wilson 1973 element), the same patch fails.
    #[test]
    fn patch_test_fails_without_taylor_correction() {
        fn wilson_uncorrected(c: &[[f64; 3]; 8], e: f64, nu: f64) -> Box<[[f64; 24]; 24]> {
            let (lam, mu) = lame(e, nu);
            let geo = Geometry::new(c).unwrap();
            let mut k = Box::new([[0.0; 24]; 24]);
            geo.kuu(lam, mu, &mut k);
            let mut kua = [[0.0; 9]; 24];
            let mut kaa = [[0.0; 9]; 9];
            for g in 0..8 {
                let xi = gauss_point(g);
                let j = jacobian(c, &shape_derivs(xi));
                let ji = inv3(&j, det3(&j));
                let bub = [0, 1, 2].map(|k| bubble_grad(&ji, xi, k, 1.0));
                let (lw, mw) = (lam * geo.det[g], mu * geo.det[g]);
                for i in 0..8 {
                    for (kk, bk) in bub.iter().enumerate() {
                        let b = pair_block(&geo.dndx[g][i], bk, lw, mw);
                        for a in 0..3 {
                            for cc in 0..3 {
                                kua[3 * i + a][3 * kk + cc] += b[a][cc];
                            }
                        }
                    }
                }
                for kk in 0..3 {
                    for l in 0..3 {
                        let b = pair_block(&bub[kk], &bub[l], lw, mw);
                        for a in 0..3 {
                            for cc in 0..3 {
                                kaa[3 * kk + a][3 * l + cc] += b[a][cc];
                            }
                        }
                    }
                }
            }
            cholesky9(&mut kaa).unwrap();
            let y: Vec<[f64; 9]> = (0..24).map(|p| forward9(&kaa, &kua[p])).collect();
            for p in 0..24 {
                for q in 0..24 {
                    k[p][q] -= (0..9).map(|r| y[p][r] * y[q][r]).sum::<f64>();
                }
            }
            k
        }
        let (x, elems) = macneal_harder_patch();
        let a = [[1.0, 2.0, -0.5], [0.7, -1.1, 0.3], [-0.4, 0.9, 1.3]];
        let lin = |p: [f64; 3]| [0, 1, 2].map(|r| a[r][0] * p[0] + a[r][1] * p[1] + a[r][2] * p[2]);
        let k = assemble(&x, &elems, |c| wilson_uncorrected(c, 1.0e6, 0.25));
        let fixed: Vec<usize> = (0..24).collect();
        let u_fixed: Vec<f64> = (0..8).flat_map(|n| lin(x[n])).collect();
        let u = solve_prescribed(&k, &DVector::zeros(48), &fixed, &u_fixed);
        let err = (8..16)
            .flat_map(|n| (0..3).map(move |c| (n, c)))
            .map(|(n, c)| (u[3 * n + c] - lin(x[n])[c]).abs())
            .fold(0.0_f64, f64::max);
        println!("uncorrected Wilson element, patch displacement error = {err:e} (|u| ~ 1)");
        assert!(err > 1e-4);
    }

    /// Cantilever 10×1×1 elements (L = 10, 1×1 section, E = 1, ν = 0), clamped at x = 0,
    /// end couple M at x = L. Euler–Bernoulli: w(L) = M L² / (2 E I), I = 1/12 — exact for
    /// the incompatible element on a regular mesh (Wilson et al. 1973).
    #[test]
    fn cantilever_pure_bending() {
        let ne = 10;
        let mut x = Vec::new();
        for i in 0..=ne {
            for (y, z) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
                x.push([i as f64, y, z]);
            }
        }
        // section node s (0..4) at station i: 4*i + s; s order (y,z) = (0,0),(1,0),(1,1),(0,1)
        let elems: Vec<[usize; 8]> = (0..ne)
            .map(|i| {
                let (a, b) = (4 * i, 4 * (i + 1));
                // ξ ∥ x, η ∥ y, ζ ∥ z
                [a, b, b + 1, a + 1, a + 3, b + 3, b + 2, a + 2]
            })
            .collect();
        let (e, nu) = (1.0, 0.0);
        let fcouple = 1.0; // nodal ±F in x at z = 1 / z = 0: M = Σ F_x (z − ½)·... about −y
        let moment = 4.0 * fcouple * 0.5;
        let n = 3 * x.len();
        let mut f = DVector::zeros(n);
        for s in 0..4 {
            let node = 4 * ne + s;
            // top fibres (z = 1) compressed, bottom stretched → tip deflects +z
            f[3 * node] = if x[node][2] > 0.5 { -fcouple } else { fcouple };
        }
        let fixed: Vec<usize> = (0..12).collect();
        let exact = moment * 10.0_f64.powi(2) / (2.0 * e * (1.0 / 12.0));
        let mut ratios = Vec::new();
        for incompatible in [true, false] {
            let k = assemble(&x, &elems, |c| {
                if incompatible {
                    stiffness(c, e, nu).unwrap()
                } else {
                    stiffness_trilinear(c, e, nu).unwrap()
                }
            });
            let u = solve_prescribed(&k, &f, &fixed, &[0.0; 12]);
            let tip: f64 = (0..4).map(|s| u[3 * (4 * ne + s) + 2]).sum::<f64>() / 4.0;
            ratios.push(tip / exact);
        }
        println!(
            "cantilever tip deflection / (M L²/2EI) = {exact}: incompatible {:.12}, trilinear {:.6}",
            ratios[0], ratios[1]
        );
        assert!((ratios[0] - 1.0).abs() < 1e-2);
        assert!(
            (ratios[0] - 1.0).abs() < 1e-9,
            "pure bending should be exact: {}",
            ratios[0]
        );
        assert!(ratios[1] < 0.9, "trilinear should lock: {}", ratios[1]);
    }

    /// Rigid translation and infinitesimal rigid rotation u = ω × x produce no nodal force.
    #[test]
    fn rigid_body_gives_zero_force() {
        for c in [unit_cube(), distorted()] {
            for k in [
                stiffness(&c, 210e9, 0.3).unwrap(),
                stiffness_trilinear(&c, 210e9, 0.3).unwrap(),
            ] {
                let kmax = max_abs(&k);
                let trans = [0.3, -1.2, 0.7];
                let omega = [0.4, 0.9, -0.6];
                let mut ut = [0.0; 24];
                let mut ur = [0.0; 24];
                for i in 0..8 {
                    let p = c[i];
                    let r = [
                        omega[1] * p[2] - omega[2] * p[1],
                        omega[2] * p[0] - omega[0] * p[2],
                        omega[0] * p[1] - omega[1] * p[0],
                    ];
                    for d in 0..3 {
                        ut[3 * i + d] = trans[d];
                        ur[3 * i + d] = r[d];
                    }
                }
                for u in [ut, ur] {
                    let umax = u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                    let fmax = (0..24)
                        .map(|p| (0..24).map(|q| k[p][q] * u[q]).sum::<f64>().abs())
                        .fold(0.0_f64, f64::max);
                    println!("rigid-body |K u|max / (|K|max |u|max) = {:e}", fmax / (kmax * umax));
                    assert!(fmax <= 1e-12 * kmax * umax, "rigid force {fmax:e}");
                }
            }
        }
    }

    /// Frame invariance: rotating the element by R gives K' = T K Tᵀ (T = diag(R)).
    #[test]
    fn frame_invariance() {
        let c = distorted();
        let (s, co) = (0.6_f64.sin(), 0.6_f64.cos());
        let rz = [[co, -s, 0.0], [s, co, 0.0], [0.0, 0.0, 1.0]];
        let rx = [[1.0, 0.0, 0.0], [0.0, 0.8, -0.6], [0.0, 0.6, 0.8]];
        let mut r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                r[i][j] = (0..3).map(|k| rz[i][k] * rx[k][j]).sum();
            }
        }
        let cr = c.map(|p| mat_vec(&r, &p));
        let k = stiffness(&c, 1.0, 0.3).unwrap();
        let kr = stiffness(&cr, 1.0, 0.3).unwrap();
        let s = max_abs(&k);
        for p in 0..24 {
            for q in 0..24 {
                let (np, a) = (p / 3, p % 3);
                let (nq, b) = (q / 3, q % 3);
                let mut v = 0.0;
                for i in 0..3 {
                    for j in 0..3 {
                        v += r[a][i] * k[3 * np + i][3 * nq + j] * r[b][j];
                    }
                }
                assert!((v - kr[p][q]).abs() < 1e-12 * s);
            }
        }
    }

    /// The incompatible element is softer than the trilinear one: K_tri − K is PSD
    /// (condensation subtracts K_ua K_aa⁻¹ K_au ≽ 0).
    #[test]
    fn incompatible_is_softer() {
        let c = distorted();
        let k = stiffness(&c, 1.0, 0.3).unwrap();
        let kt = stiffness_trilinear(&c, 1.0, 0.3).unwrap();
        let d = DMatrix::from_fn(24, 24, |i, j| kt[i][j] - k[i][j]);
        let e = d.symmetric_eigen().eigenvalues;
        assert!(e.iter().all(|&v| v > -1e-12 * max_abs(&kt)));
    }

    #[test]
    fn centre_strain_equals_full_recovery() {
        let c = distorted();
        let u: [f64; 24] = std::array::from_fn(|i| ((i * 7 + 3) % 11) as f64 * 1e-3 - 5e-3);
        let a = centre_strain(&c, 1.0, 0.3, &u).unwrap();
        let b = strain_at(&c, 1.0, 0.3, &u, [0.0; 3]).unwrap();
        for r in 0..6 {
            assert!((a[r] - b[r]).abs() < 1e-15, "{a:?} {b:?}");
        }
    }

    /// Inverted/degenerate/NaN elements and invalid material must give errors, not panics.
    #[test]
    fn bad_input_errors() {
        let mut inv = unit_cube();
        inv.swap(0, 4);
        inv.swap(1, 5);
        inv.swap(2, 6);
        inv.swap(3, 7); // mirrored: det < 0 everywhere
        assert!(matches!(
            stiffness(&inv, 1.0, 0.3),
            Err(Hex8Error::NonPositiveJacobian { gauss_point: 0, .. })
        ));
        assert!(matches!(mass(&inv, 1.0), Err(Hex8Error::NonPositiveJacobian { .. })));
        let flat = unit_cube().map(|p| [p[0], p[1], 0.0]);
        assert!(matches!(
            stiffness(&flat, 1.0, 0.3),
            Err(Hex8Error::NonPositiveJacobian { .. })
        ));
        let mut nan = unit_cube();
        nan[3][1] = f64::NAN;
        assert!(stiffness(&nan, 1.0, 0.3).is_err());
        assert!(stiffness_trilinear(&nan, 1.0, 0.3).is_err());
        assert!(mass(&nan, 1.0).is_err());
        assert!(centre_strain(&nan, 1.0, 0.3, &[0.0; 24]).is_err());
        assert!(volume(&nan).is_nan());
        let mut inf = unit_cube();
        inf[6][2] = f64::INFINITY;
        assert!(stiffness(&inf, 1.0, 0.3).is_err());
        let c = unit_cube();
        for (e, nu) in [
            (f64::NAN, 0.3),
            (1.0, f64::NAN),
            (1.0, 0.5),
            (0.0, 0.3),
            (-1.0, 0.3),
            (1.0, -1.0),
        ] {
            assert!(matches!(stiffness(&c, e, nu), Err(Hex8Error::InvalidMaterial { .. })));
        }
        assert!(matches!(mass(&c, f64::NAN), Err(Hex8Error::InvalidDensity { .. })));
        assert!(matches!(mass(&c, -1.0), Err(Hex8Error::InvalidDensity { .. })));
        // NaN displacements give NaN strain, not a panic
        let s = centre_strain(&c, 1.0, 0.3, &[f64::NAN; 24]).unwrap();
        assert!(s.iter().all(|v| v.is_nan()));
        let _ = format!("{}", Hex8Error::SingularIncompatibleModes);
    }

    #[test]
    fn errors_read_as_sentences() {
        for e in [
            Hex8Error::NonPositiveJacobian {
                gauss_point: 0,
                det: -1.0,
            },
            Hex8Error::NonPositiveJacobian {
                gauss_point: 8,
                det: f64::NAN,
            },
            Hex8Error::NonPositiveJacobian {
                gauss_point: 9,
                det: 0.0,
            },
            Hex8Error::InvalidMaterial {
                young: -1.0,
                poisson: 0.3,
            },
            Hex8Error::InvalidDensity { density: -1.0 },
            Hex8Error::SingularIncompatibleModes,
        ] {
            crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
        }
        assert!(
            Hex8Error::NonPositiveJacobian {
                gauss_point: 0,
                det: -1.0
            }
            .to_string()
            .contains("at Gauss point 1")
        );
    }
}
