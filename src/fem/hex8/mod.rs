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
mod tests;
