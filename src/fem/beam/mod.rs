//! A 3D two-node beam element (Euler-Bernoulli, optionally with Timoshenko shear deformation)
//! and cubic Hermite shape functions for loads at an arbitrary point of an element.
//!
//! # Conventions
//!
//! * DOF order per node: (u_x, u_y, u_z, θ_x, θ_y, θ_z), element DOFs 0..6 node 1, 6..12 node 2.
//!   The global matrices are in global axes; the `local_*` matrices in the element's local axes
//!   (see [`local_axes`]).
//! * Rotations are right-handed about the axes. Hence in the local x-y plane θ_z = +dv/dx, and in
//!   the local x-z plane **θ_y = −dw/dx** (a positive θ_y turns +z towards +x).
//! * Bending in the local x-y plane (v, θ_z) uses `iz` and the shear area in y; bending in the
//!   local x-z plane (w, θ_y) uses `iy` and the shear area in z.
//!
//! # Theory choices
//!
//! * `shear_area == None`: classical Euler-Bernoulli element. Cubic Hermite stiffness and
//!   consistent mass (Przemieniecki 1968, Cook et al. 2002), **no rotary inertia** of the section.
//! * `shear_area == Some(..)`: Timoshenko element with the shear factor
//!   Φ = 12EI/(G·A_s·L²) (Przemieniecki 1968, beam-element stiffness with shear) and the *full* Timoshenko consistent mass:
//!   translational part and rotary-inertia (ρI) part, both with Φ (Przemieniecki 1968, beam-element inertia with shear and rotary inertia;
//!   identical to integrating the interdependent interpolation functions of Friedman & Kosmatka
//!   1993 — a test checks this by quadrature). So a Timoshenko element includes shear deformation
//!   *and* rotary inertia; with Φ → 0 it reduces to a Rayleigh beam.
//! * Translational mass per length m = `mass_per_length` if given, else `density·area`.
//!   `density` is always used for the section inertias: torsional (polar) inertia ρ(Iy+Iz) and,
//!   for Timoshenko, rotary inertia ρIy, ρIz.
//! * Axial: linear, EA/L and m·L/6·[2 1; 1 2]. Torsion: linear, GJ/L and ρ(Iy+Iz)·L/6·[2 1; 1 2].
//!
//! All functions are allocation-free and return fixed-size arrays.

#![allow(clippy::needless_range_loop)] // index loops read like the matrix formulas

use std::fmt;

use crate::vec3::{cross, dot, norm, scale, sub};

/// Section and material of a beam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Young's modulus E, Pa.
    pub young: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Density ρ, kg/m³. Used for the translational mass when `mass_per_length` is None, and
    /// always for the torsional inertia ρ(Iy+Iz) and (Timoshenko only) the rotary inertia ρI.
    pub density: f64,
    /// Cross-section area, m².
    pub area: f64,
    /// Second moments of area about the local y and z axes (bending in the local x-z plane uses
    /// iy, in the x-y plane iz), m⁴.
    pub iy: f64,
    pub iz: f64,
    /// Torsion constant J, m⁴.
    pub torsion: f64,
    /// Shear areas for Timoshenko (None = Euler-Bernoulli, no shear deformation and no rotary
    /// inertia): A·κ for shear in local y and z, m². Must be positive when given.
    pub shear_area: Option<(f64, f64)>,
    /// Mass per length if it is not density·area (rails: given directly), kg/m. Overrides only the
    /// translational mass; the section inertias still use `density`.
    pub mass_per_length: Option<f64>,
}

impl Section {
    /// Translational mass per length, kg/m: `mass_per_length`, else `density·area`.
    pub fn linear_mass(&self) -> f64 {
        self.mass_per_length.unwrap_or(self.density * self.area)
    }

    /// Timoshenko shear factors (Φ_y, Φ_z) for an element of the given length:
    /// Φ_y = 12·E·Iz/(G·A_sy·L²) (bending in the x-y plane), Φ_z = 12·E·Iy/(G·A_sz·L²)
    /// (bending in the x-z plane). (0, 0) for Euler-Bernoulli.
    pub fn shear_factors(&self, length: f64) -> (f64, f64) {
        match self.shear_area {
            None => (0.0, 0.0),
            Some((a_y, a_z)) => {
                let l2 = length * length;
                (
                    12.0 * self.young * self.iz / (self.shear_modulus * a_y * l2),
                    12.0 * self.young * self.iy / (self.shear_modulus * a_z * l2),
                )
            }
        }
    }
}

/// Errors of the element geometry.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BeamError {
    /// The two nodes coincide (or the length is not a positive number).
    ZeroLength,
    /// `up` is zero or (numerically) parallel to the element axis.
    UpParallelToAxis,
}

impl fmt::Display for BeamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BeamError::ZeroLength => f.write_str("the beam element has zero length (its two nodes coincide)"),
            BeamError::UpParallelToAxis => f.write_str(
                "the beam element's orientation vector `up` is zero or parallel to its axis: give an `up` across it",
            ),
        }
    }
}

impl std::error::Error for BeamError {}

/// Local axes, returned as rows [e_x, e_y, e_z] (unit vectors in global coordinates), i.e. the
/// rotation R with local = R·global.
///
/// x from node 1 to node 2; `up` a vector not parallel to x giving the local x-z plane (local z =
/// component of `up` normal to x; local y = z × x, so (x, y, z) is right-handed). For a rail along
/// global x with `up` = global z, local = global.
///
/// Errors: [`BeamError::ZeroLength`] if the nodes coincide (or coordinates are not finite);
/// [`BeamError::UpParallelToAxis`] if the component of `up` normal to x is ≤ 1e-10·|up| (angle
/// below ~1e-10 rad) or `up` is zero.
pub fn local_axes(p1: [f64; 3], p2: [f64; 3], up: [f64; 3]) -> Result<[[f64; 3]; 3], BeamError> {
    let d = sub(p2, p1);
    let l = norm(d);
    if !(l > 0.0 && l.is_finite()) {
        return Err(BeamError::ZeroLength);
    }
    let ex = scale(d, 1.0 / l);
    let up_norm = norm(up);
    let z = sub(up, scale(ex, dot(up, ex)));
    let zn = norm(z);
    if !(up_norm > 0.0 && zn > 1e-10 * up_norm) {
        return Err(BeamError::UpParallelToAxis);
    }
    let ez = scale(z, 1.0 / zn);
    let ey = cross(ez, ex);
    Ok([ex, ey, ez])
}

/// Element DOFs of the two bending planes in the order (w1, θ1, w2, θ2) with the sign that maps
/// the element rotation DOF onto θ = dw/ds: x-y plane (v, θ_z), θ_z = +dv/dx; x-z plane
/// (w, θ_y), θ_y = −dw/dx.
const PLANE_XY: ([usize; 4], [f64; 4]) = ([1, 5, 7, 11], [1.0, 1.0, 1.0, 1.0]);
const PLANE_XZ: ([usize; 4], [f64; 4]) = ([2, 4, 8, 10], [1.0, -1.0, 1.0, -1.0]);

fn scatter(k: &mut [[f64; 12]; 12], kb: &[[f64; 4]; 4], plane: ([usize; 4], [f64; 4])) {
    let (dofs, signs) = plane;
    for a in 0..4 {
        for b in 0..4 {
            k[dofs[a]][dofs[b]] += signs[a] * signs[b] * kb[a][b];
        }
    }
}

fn scatter_bar(k: &mut [[f64; 12]; 12], i: usize, j: usize, diag: f64, off: f64) {
    k[i][i] += diag;
    k[j][j] += diag;
    k[i][j] += off;
    k[j][i] += off;
}

/// Planar bending stiffness for (w1, θ1, w2, θ2), θ = dw/ds, with shear factor Φ
/// (Przemieniecki 1968; Φ = 0: Euler-Bernoulli).
fn bending_stiffness(ei: f64, l: f64, phi: f64) -> [[f64; 4]; 4] {
    let c = ei / (l * l * l * (1.0 + phi));
    let l2 = l * l;
    let a = 12.0 * c;
    let b = 6.0 * l * c;
    let d = (4.0 + phi) * l2 * c;
    let e = (2.0 - phi) * l2 * c;
    [[a, b, -a, b], [b, d, -b, e], [-a, -b, a, -b], [b, e, -b, d]]
}

/// Planar bending consistent mass for (w1, θ1, w2, θ2), θ = dw/ds.
/// `m`: translational mass per length; `rho_i`: ρI (rotary inertia per length, used only when
/// `timoshenko`); `phi`: shear factor.
fn bending_mass(m: f64, rho_i: f64, l: f64, phi: f64, timoshenko: bool) -> [[f64; 4]; 4] {
    let l2 = l * l;
    if !timoshenko {
        // Euler-Bernoulli consistent mass, m·L/420 [156 22L 54 −13L; ...] (Przemieniecki 1968).
        let c = m * l / 420.0;
        return [
            [156.0 * c, 22.0 * l * c, 54.0 * c, -13.0 * l * c],
            [22.0 * l * c, 4.0 * l2 * c, 13.0 * l * c, -3.0 * l2 * c],
            [54.0 * c, 13.0 * l * c, 156.0 * c, -22.0 * l * c],
            [-13.0 * l * c, -3.0 * l2 * c, -22.0 * l * c, 4.0 * l2 * c],
        ];
    }
    let p = phi;
    let p2 = p * p;
    let q = (1.0 + p) * (1.0 + p);
    // Translational inertia (Przemieniecki 1968).
    let ct = m * l / q;
    let t11 = (13.0 / 35.0 + 7.0 / 10.0 * p + p2 / 3.0) * ct;
    let t12 = (11.0 / 210.0 + 11.0 / 120.0 * p + p2 / 24.0) * l * ct;
    let t13 = (9.0 / 70.0 + 3.0 / 10.0 * p + p2 / 6.0) * ct;
    let t14 = -(13.0 / 420.0 + 3.0 / 40.0 * p + p2 / 24.0) * l * ct;
    let t22 = (1.0 / 105.0 + p / 60.0 + p2 / 120.0) * l2 * ct;
    let t24 = -(1.0 / 140.0 + p / 60.0 + p2 / 120.0) * l2 * ct;
    // Rotary inertia (Przemieniecki 1968).
    let cr = rho_i / (l * q);
    let r11 = 6.0 / 5.0 * cr;
    let r12 = (1.0 / 10.0 - p / 2.0) * l * cr;
    let r22 = (2.0 / 15.0 + p / 6.0 + p2 / 3.0) * l2 * cr;
    let r24 = (-1.0 / 30.0 - p / 6.0 + p2 / 6.0) * l2 * cr;
    [
        [t11 + r11, t12 + r12, t13 - r11, t14 + r12],
        [t12 + r12, t22 + r22, -t14 - r12, t24 + r24],
        [t13 - r11, -t14 - r12, t11 + r11, -t12 - r12],
        [t14 + r12, t24 + r24, -t12 - r12, t22 + r22],
    ]
}

/// Local 12×12 stiffness: axial EA/L, torsion GJ/L, bending in both planes, with the Timoshenko
/// factor Φ = 12EI/(G·A_s·L²) when `shear_area` is Some (Przemieniecki 1968 / Cook et al.).
pub fn local_stiffness(section: &Section, length: f64) -> [[f64; 12]; 12] {
    let l = length;
    let mut k = [[0.0; 12]; 12];
    let ea = section.young * section.area / l;
    scatter_bar(&mut k, 0, 6, ea, -ea);
    let gj = section.shear_modulus * section.torsion / l;
    scatter_bar(&mut k, 3, 9, gj, -gj);
    let (phi_y, phi_z) = section.shear_factors(l);
    scatter(
        &mut k,
        &bending_stiffness(section.young * section.iz, l, phi_y),
        PLANE_XY,
    );
    scatter(
        &mut k,
        &bending_stiffness(section.young * section.iy, l, phi_z),
        PLANE_XZ,
    );
    k
}

/// Local 12×12 consistent mass.
///
/// Axial m·L/6·[2 1; 1 2] (m = [`Section::linear_mass`]); torsional ρ(Iy+Iz)·L/6·[2 1; 1 2];
/// bending: Euler-Bernoulli consistent mass m·L/420·[156 22L 54 −13L; …] without rotary inertia
/// when `shear_area` is None, else the full Przemieniecki Timoshenko consistent mass
/// (translational + rotary inertia ρI, both with Φ). See the module docs.
pub fn local_mass(section: &Section, length: f64) -> [[f64; 12]; 12] {
    let l = length;
    let m = section.linear_mass();
    let mut k = [[0.0; 12]; 12];
    scatter_bar(&mut k, 0, 6, m * l / 3.0, m * l / 6.0);
    let jp = section.density * (section.iy + section.iz);
    scatter_bar(&mut k, 3, 9, jp * l / 3.0, jp * l / 6.0);
    let timo = section.shear_area.is_some();
    let (phi_y, phi_z) = section.shear_factors(l);
    let rho = section.density;
    scatter(&mut k, &bending_mass(m, rho * section.iz, l, phi_y, timo), PLANE_XY);
    scatter(&mut k, &bending_mass(m, rho * section.iy, l, phi_z, timo), PLANE_XZ);
    k
}

/// Tᵀ·k·T with T = blockdiag(R, R, R, R), exactly symmetrised.
fn to_global(k: &[[f64; 12]; 12], r: &[[f64; 3]; 3]) -> [[f64; 12]; 12] {
    let mut out = [[0.0; 12]; 12];
    for bi in 0..4 {
        for bj in 0..4 {
            let mut tmp = [[0.0; 3]; 3]; // K_IJ · R
            for a in 0..3 {
                for j in 0..3 {
                    let mut s = 0.0;
                    for b in 0..3 {
                        s += k[3 * bi + a][3 * bj + b] * r[b][j];
                    }
                    tmp[a][j] = s;
                }
            }
            for i in 0..3 {
                for j in 0..3 {
                    let mut s = 0.0;
                    for a in 0..3 {
                        s += r[a][i] * tmp[a][j];
                    }
                    out[3 * bi + i][3 * bj + j] = s;
                }
            }
        }
    }
    for i in 0..12 {
        for j in (i + 1)..12 {
            let s = 0.5 * (out[i][j] + out[j][i]);
            out[i][j] = s;
            out[j][i] = s;
        }
    }
    out
}

/// Global stiffness Tᵀ·k·T with T = blockdiag(R, R, R, R), R rows = local axes.
pub fn stiffness(section: &Section, p1: [f64; 3], p2: [f64; 3], up: [f64; 3]) -> Result<[[f64; 12]; 12], BeamError> {
    let r = local_axes(p1, p2, up)?;
    Ok(to_global(&local_stiffness(section, norm(sub(p2, p1))), &r))
}

/// Global consistent mass Tᵀ·m·T with T = blockdiag(R, R, R, R), R rows = local axes.
pub fn mass(section: &Section, p1: [f64; 3], p2: [f64; 3], up: [f64; 3]) -> Result<[[f64; 12]; 12], BeamError> {
    let r = local_axes(p1, p2, up)?;
    Ok(to_global(&local_mass(section, norm(sub(p2, p1))), &r))
}

/// Cubic Hermite shape functions for deflection in one bending plane at ξ = s/L ∈ [0, 1] on an
/// element of length L, for the DOFs (w1, θ1, w2, θ2) where θ = dw/ds:
/// N1 = 1 − 3ξ² + 2ξ³, N2 = L(ξ − 2ξ² + ξ³), N3 = 3ξ² − 2ξ³, N4 = L(−ξ² + ξ³).
/// (ξ outside [0, 1] extrapolates.)
pub fn hermite(xi: f64, length: f64) -> [f64; 4] {
    let x2 = xi * xi;
    let x3 = x2 * xi;
    [
        1.0 - 3.0 * x2 + 2.0 * x3,
        length * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        length * (x3 - x2),
    ]
}

/// d/ds of [`hermite`] (s = ξ·L).
pub fn hermite_d1(xi: f64, length: f64) -> [f64; 4] {
    let x2 = xi * xi;
    [
        6.0 * (x2 - xi) / length,
        1.0 - 4.0 * xi + 3.0 * x2,
        6.0 * (xi - x2) / length,
        3.0 * x2 - 2.0 * xi,
    ]
}

/// d²/ds² of [`hermite`] (s = ξ·L).
pub fn hermite_d2(xi: f64, length: f64) -> [f64; 4] {
    let l2 = length * length;
    [
        (12.0 * xi - 6.0) / l2,
        (6.0 * xi - 4.0) / length,
        (6.0 - 12.0 * xi) / l2,
        (6.0 * xi - 2.0) / length,
    ]
}

/// The 12-entry global load vector (consistent, work-equivalent) of a point force `force_z`
/// acting in the **+global-z** direction (so a downward wheel load is negative) at distance `s`
/// from node 1 along an element that lies along global x with `up` = +z (local = global).
///
/// Entries: `f[2] = N1·F`, `f[4] = −N2·F`, `f[8] = N3·F`, `f[10] = −N4·F`, others 0 — the minus signs because
/// θ_y = −dw_z/dx. E.g. an upward force at mid-element gives M_y1 = −F·L/8, M_y2 = +F·L/8.
/// Uses the cubic Hermite (Euler-Bernoulli) interpolation also for Timoshenko elements.
/// `s` should lie in [0, L]; outside, the cubic is extrapolated.
pub fn point_force_z(length: f64, s: f64, force_z: f64) -> [f64; 12] {
    let n = hermite(s / length, length);
    let mut f = [0.0; 12];
    f[2] = n[0] * force_z;
    f[4] = -n[1] * force_z;
    f[8] = n[2] * force_z;
    f[10] = -n[3] * force_z;
    f
}

/// The vertical (global z) displacement at `s` from node 1, interpolated from the element's 12
/// global DOFs (element along global x, `up` = +z) with the cubic Hermite functions:
/// w(s) = N1·u_z1 − N2·θ_y1 + N3·u_z2 − N4·θ_y2. Matches [`point_force_z`]:
/// Σ point_force_z(L, s, F)·u = F·displacement_z(L, s, u).
pub fn displacement_z(length: f64, s: f64, dofs: &[f64; 12]) -> f64 {
    let n = hermite(s / length, length);
    n[0] * dofs[2] - n[1] * dofs[4] + n[2] * dofs[8] - n[3] * dofs[10]
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    const E: f64 = 210e9;
    const G: f64 = 81e9;

    /// UIC60 rail: EI_y = 6.45e6 N·m², 60.3 kg/m (EN 13674-1); iz, J indicative.
    fn rail() -> Section {
        Section {
            young: E,
            shear_modulus: G,
            density: 7850.0,
            area: 76.70e-4,
            iy: 6.45e6 / E,
            iz: 5.13e-6,
            torsion: 2.0e-6,
            shear_area: None,
            mass_per_length: Some(60.3),
        }
    }

    /// Deep rectangular steel section b × h = 0.5 m × 1.0 m, κ = 5/6.
    fn deep(timoshenko: bool) -> Section {
        let (b, h) = (0.5, 1.0);
        let a = b * h;
        Section {
            young: E,
            shear_modulus: G,
            density: 7850.0,
            area: a,
            iy: b * h * h * h / 12.0,
            iz: h * b * b * b / 12.0,
            torsion: 0.0286,
            shear_area: if timoshenko {
                Some((5.0 / 6.0 * a, 5.0 / 6.0 * a))
            } else {
                None
            },
            mass_per_length: None,
        }
    }

    fn timo_rail() -> Section {
        Section {
            shear_area: Some((0.4 * 76.7e-4, 0.5 * 76.7e-4)),
            ..rail()
        }
    }

    const P1: [f64; 3] = [0.3, -1.2, 2.0];
    const P2: [f64; 3] = [1.1, 0.4, 2.9];
    const UP: [f64; 3] = [0.2, -0.5, 1.0];

    fn dm(k: &[[f64; 12]; 12]) -> DMatrix<f64> {
        DMatrix::from_fn(12, 12, |i, j| k[i][j])
    }

    fn max_abs(k: &[[f64; 12]; 12]) -> f64 {
        k.iter().flatten().fold(0.0_f64, |a, &b| a.max(b.abs()))
    }

    /// Simple LCG in [-1, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    /// Eigenvalues of K x = λ M x, ascending (Cholesky reduction).
    fn gen_eigenvalues(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
        let l = m.clone().cholesky().expect("mass positive definite").l();
        let linv = l.try_inverse().unwrap();
        let a = &linv * k * linv.transpose();
        let a = (&a + a.transpose()) * 0.5;
        let mut ev: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().copied().collect();
        ev.sort_by(|a, b| a.partial_cmp(b).unwrap());
        ev
    }

    /// Simply supported beam along global x of `n_el` elements; returns the circular
    /// frequencies of the bending plane ('z': DOFs u_z, θ_y; 'y': u_y, θ_z).
    fn ss_omegas(section: &Section, span: f64, n_el: usize, plane: char) -> Vec<f64> {
        let nn = n_el + 1;
        let mut kg = DMatrix::<f64>::zeros(6 * nn, 6 * nn);
        let mut mg = DMatrix::<f64>::zeros(6 * nn, 6 * nn);
        let h = span / n_el as f64;
        for e in 0..n_el {
            let p1 = [e as f64 * h, 0.0, 0.0];
            let p2 = [(e + 1) as f64 * h, 0.0, 0.0];
            let ke = stiffness(section, p1, p2, [0.0, 0.0, 1.0]).unwrap();
            let me = mass(section, p1, p2, [0.0, 0.0, 1.0]).unwrap();
            for i in 0..12 {
                for j in 0..12 {
                    kg[(6 * e + i, 6 * e + j)] += ke[i][j];
                    mg[(6 * e + i, 6 * e + j)] += me[i][j];
                }
            }
        }
        let (w, th) = if plane == 'z' { (2, 4) } else { (1, 5) };
        let mut keep = Vec::new();
        for node in 0..nn {
            if node != 0 && node != n_el {
                keep.push(6 * node + w);
            }
            keep.push(6 * node + th);
        }
        let n = keep.len();
        let k = DMatrix::from_fn(n, n, |i, j| kg[(keep[i], keep[j])]);
        let m = DMatrix::from_fn(n, n, |i, j| mg[(keep[i], keep[j])]);
        gen_eigenvalues(&k, &m).into_iter().map(f64::sqrt).collect()
    }

    /// Cantilever, node 1 clamped: global displacement of node 2 under the global load `f`.
    fn cantilever_tip(k: &[[f64; 12]; 12], f: [f64; 6]) -> [f64; 6] {
        let k22 = DMatrix::from_fn(6, 6, |i, j| k[6 + i][6 + j]);
        let u = k22.lu().solve(&DVector::from_row_slice(&f)).unwrap();
        [u[0], u[1], u[2], u[3], u[4], u[5]]
    }

    fn rot(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
        [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    /// Definition of local_axes: along x with up = z is the identity; a skew frame is
    /// orthonormal and right-handed with z in the plane of (x, up); error cases.
    #[test]
    fn local_axes_definition_and_errors() {
        let r = local_axes([0.0; 3], [5.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap();
        assert_eq!(r, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
        let r = local_axes(P1, P2, UP).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let d = dot(r[i], r[j]) - if i == j { 1.0 } else { 0.0 };
                assert!(d.abs() < 1e-15);
            }
        }
        let c = cross(r[0], r[1]);
        for i in 0..3 {
            assert!((c[i] - r[2][i]).abs() < 1e-15);
        }
        assert!(dot(r[2], UP) > 0.0);
        assert!(dot(r[1], UP).abs() < 1e-15); // up lies in the local x-z plane
        assert_eq!(local_axes(P1, P1, UP), Err(BeamError::ZeroLength));
        assert_eq!(local_axes(P1, P2, sub(P2, P1)), Err(BeamError::UpParallelToAxis));
        assert_eq!(local_axes(P1, P2, [0.0; 3]), Err(BeamError::UpParallelToAxis));
        for e in [BeamError::ZeroLength, BeamError::UpParallelToAxis] {
            crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
        }
        // Element along x, up = z: global matrices equal the local ones.
        let s = timo_rail();
        let kg = stiffness(&s, [1.0, 2.0, 3.0], [3.5, 2.0, 3.0], [0.0, 0.0, 2.0]).unwrap();
        assert_eq!(kg, local_stiffness(&s, 2.5));
    }

    /// Symmetry of k and m (local and global, skew element, EB and Timoshenko).
    #[test]
    fn matrices_symmetric() {
        for s in [rail(), timo_rail(), deep(true)] {
            let mats = [
                local_stiffness(&s, 0.6),
                local_mass(&s, 0.6),
                stiffness(&s, P1, P2, UP).unwrap(),
                mass(&s, P1, P2, UP).unwrap(),
            ];
            for k in &mats {
                let tol = 1e-14 * max_abs(k);
                for i in 0..12 {
                    for j in 0..12 {
                        assert!((k[i][j] - k[j][i]).abs() <= tol, "asymmetric at {i},{j}");
                    }
                }
            }
        }
    }

    /// Completeness (Cook et al. 2002): a free element has exactly 6 zero-energy modes, and
    /// the rigid translations/rotations u = t + ω×p, θ = ω are in the null space. The mass matrix
    /// is positive definite and the global spectrum equals the local one (rotation invariance).
    #[test]
    fn rigid_body_modes_skew_element() {
        for s in [rail(), timo_rail()] {
            let k = stiffness(&s, P1, P2, UP).unwrap();
            let kmax = max_abs(&k);
            let mut ev: Vec<f64> = dm(&k).symmetric_eigen().eigenvalues.iter().copied().collect();
            ev.sort_by(|a, b| a.partial_cmp(b).unwrap());
            let top = ev[11];
            for &e in &ev[..6] {
                assert!(e.abs() < 1e-12 * top, "{e} vs {top}");
            }
            assert!(ev[6] > 1e-8 * top);
            let mut evl: Vec<f64> = dm(&local_stiffness(&s, norm(sub(P2, P1))))
                .symmetric_eigen()
                .eigenvalues
                .iter()
                .copied()
                .collect();
            evl.sort_by(|a, b| a.partial_cmp(b).unwrap());
            for i in 6..12 {
                assert!(close(ev[i], evl[i], 1e-10));
            }
            let mut rng = Lcg(7);
            for _ in 0..5 {
                let t = [rng.next(), rng.next(), rng.next()];
                let w = [rng.next(), rng.next(), rng.next()];
                let mut r = [0.0; 12];
                for (n, p) in [P1, P2].iter().enumerate() {
                    let u = cross(w, *p);
                    for c in 0..3 {
                        r[6 * n + c] = t[c] + u[c];
                        r[6 * n + 3 + c] = w[c];
                    }
                }
                let rn = r.iter().map(|x| x * x).sum::<f64>().sqrt();
                for i in 0..12 {
                    let f: f64 = (0..12).map(|j| k[i][j] * r[j]).sum();
                    assert!(f.abs() < 1e-12 * kmax * rn);
                }
            }
            let mg = mass(&s, P1, P2, UP).unwrap();
            assert!(dm(&mg).symmetric_eigen().eigenvalues.min() > 0.0);
        }
    }

    /// Cantilever with tip force P and tip moment M (Gere & Timoshenko, Mechanics of Materials):
    /// δ = PL³/3EI, θ = PL²/2EI; δ = ML²/2EI, θ = ML/EI. Exact with one cubic element. Skew
    /// element, both bending planes; checks θ_y = −dw/dx, θ_z = +dv/dx.
    #[test]
    fn cantilever_tip_euler_bernoulli() {
        let s = rail();
        let l = norm(sub(P2, P1));
        let r = local_axes(P1, P2, UP).unwrap();
        let k = stiffness(&s, P1, P2, UP).unwrap();
        let p = -1.0e5;
        for (axis, ei, rot_axis, rot_sign) in [(2usize, E * s.iy, 1usize, -1.0), (1, E * s.iz, 2, 1.0)] {
            let fg = scale(r[axis], p);
            let u = cantilever_tip(&k, [fg[0], fg[1], fg[2], 0.0, 0.0, 0.0]);
            let ul = rot(&r, [u[0], u[1], u[2]]);
            let tl = rot(&r, [u[3], u[4], u[5]]);
            assert!(close(ul[axis], p * l.powi(3) / (3.0 * ei), 1e-9), "{ul:?}");
            assert!(close(tl[rot_axis], rot_sign * p * l * l / (2.0 * ei), 1e-9), "{tl:?}");
            // tip moment about the rotation axis
            let mm = 2.0e4;
            let mg = scale(r[rot_axis], mm);
            let u = cantilever_tip(&k, [0.0, 0.0, 0.0, mg[0], mg[1], mg[2]]);
            let ul = rot(&r, [u[0], u[1], u[2]]);
            let tl = rot(&r, [u[3], u[4], u[5]]);
            assert!(close(tl[rot_axis], mm * l / ei, 1e-9));
            assert!(close(ul[axis], rot_sign * mm * l * l / (2.0 * ei), 1e-9));
        }
    }

    /// Timoshenko cantilever (Timoshenko & Gere): δ = PL³/3EI + PL/(G·A_s), section rotation
    /// θ = PL²/2EI; exact with one element.
    #[test]
    fn cantilever_tip_timoshenko() {
        let s = Section {
            shear_area: Some((0.1, 0.4)),
            ..deep(true)
        };
        let (ay, az) = s.shear_area.unwrap();
        let l = norm(sub(P2, P1));
        let r = local_axes(P1, P2, UP).unwrap();
        let k = stiffness(&s, P1, P2, UP).unwrap();
        let p = 3.0e4;
        for (axis, ei, a_s, rot_axis, rot_sign) in [(2usize, E * s.iy, az, 1usize, -1.0), (1, E * s.iz, ay, 2, 1.0)] {
            let fg = scale(r[axis], p);
            let u = cantilever_tip(&k, [fg[0], fg[1], fg[2], 0.0, 0.0, 0.0]);
            let ul = rot(&r, [u[0], u[1], u[2]]);
            let tl = rot(&r, [u[3], u[4], u[5]]);
            let eb = p * l.powi(3) / (3.0 * ei);
            let shear = p * l / (G * a_s);
            assert!(shear > 0.05 * eb); // the test exercises a visible shear part
            assert!(close(ul[axis], eb + shear, 1e-9), "{} vs {}", ul[axis], eb + shear);
            assert!(close(tl[rot_axis], rot_sign * p * l * l / (2.0 * ei), 1e-9));
        }
    }

    /// Bar and shaft: δ = FL/EA, φ = TL/GJ.
    #[test]
    fn axial_and_torsion() {
        let s = rail();
        let l = norm(sub(P2, P1));
        let r = local_axes(P1, P2, UP).unwrap();
        let k = stiffness(&s, P1, P2, UP).unwrap();
        let f = scale(r[0], 2.0e5);
        let u = cantilever_tip(&k, [f[0], f[1], f[2], 0.0, 0.0, 0.0]);
        let ul = rot(&r, [u[0], u[1], u[2]]);
        assert!(close(ul[0], 2.0e5 * l / (E * s.area), 1e-10));
        assert!(ul[1].abs() < 1e-9 * ul[0] && ul[2].abs() < 1e-9 * ul[0]);
        let t = scale(r[0], 1.5e3);
        let u = cantilever_tip(&k, [0.0, 0.0, 0.0, t[0], t[1], t[2]]);
        let tl = rot(&r, [u[3], u[4], u[5]]);
        assert!(close(tl[0], 1.5e3 * l / (G * s.torsion), 1e-10));
    }

    /// Kinetic energy of rigid motions: translation in any direction gives rᵀMr = m·L (m =
    /// mass_per_length when given); spin about the axis gives ρ(Iy+Iz)·L; rotation about a
    /// transverse axis through node 1 gives m·L³/3 (EB) or m·L³/3 + ρI·L (Timoshenko, rotary
    /// inertia) — exact because the interpolations contain rigid motions.
    #[test]
    fn rigid_motion_masses() {
        let l = norm(sub(P2, P1));
        let r = local_axes(P1, P2, UP).unwrap();
        let energy = |mg: &[[f64; 12]; 12], v: &[f64; 12]| -> f64 {
            (0..12)
                .map(|i| (0..12).map(|j| v[i] * mg[i][j] * v[j]).sum::<f64>())
                .sum()
        };
        for (s, m) in [(rail(), 60.3), (timo_rail(), 60.3), (deep(false), 7850.0 * 0.5)] {
            let mg = mass(&s, P1, P2, UP).unwrap();
            let mut rng = Lcg(11);
            for _ in 0..4 {
                let d = [rng.next(), rng.next(), rng.next()];
                let d = scale(d, 1.0 / norm(d));
                let mut v = [0.0; 12];
                v[..3].copy_from_slice(&d);
                v[6..9].copy_from_slice(&d);
                assert!(close(energy(&mg, &v), m * l, 1e-12));
            }
            let mut v = [0.0; 12];
            v[3..6].copy_from_slice(&r[0]);
            v[9..12].copy_from_slice(&r[0]);
            assert!(close(energy(&mg, &v), s.density * (s.iy + s.iz) * l, 1e-12));
            // rotation about local y through node 1: u = ω×(p − p1) = −s·e_z for ω = e_y
            for (axis, i_rot) in [(1usize, s.iy), (2, s.iz)] {
                let w = r[axis];
                let u2 = cross(w, sub(P2, P1));
                let mut v = [0.0; 12];
                v[3..6].copy_from_slice(&w);
                v[6..9].copy_from_slice(&u2);
                v[9..12].copy_from_slice(&w);
                let rotary = if s.shear_area.is_some() {
                    s.density * i_rot * l
                } else {
                    0.0
                };
                assert!(close(energy(&mg, &v), m * l.powi(3) / 3.0 + rotary, 1e-12));
            }
        }
        // The rail's translational mass is the given 60.3 kg/m, not ρA = 60.2 kg/m.
        assert!((rail().density * rail().area - 60.3).abs() > 0.05);
    }

    /// Timoshenko stiffness and mass = integrals of the interdependent interpolation functions
    /// (Friedman & Kosmatka 1993; Przemieniecki 1968): K = ∫EIψ'ψ'ᵀ + GA_s γγᵀ ds,
    /// M = ∫ mN_wN_wᵀ + ρI N_ψN_ψᵀ ds (5-point Gauss, exact for these polynomials).
    #[test]
    fn timoshenko_matrices_match_quadrature() {
        let s = deep(true);
        let l = 1.3;
        let (_, az) = s.shear_area.unwrap();
        let (_, phi) = s.shear_factors(l);
        assert!(phi > 0.5);
        let c = 1.0 / (1.0 + phi);
        let gp = [
            (0.0, 128.0 / 225.0),
            (
                -(5.0 - 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
                (322.0 + 13.0 * 70f64.sqrt()) / 900.0,
            ),
            (
                (5.0 - 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
                (322.0 + 13.0 * 70f64.sqrt()) / 900.0,
            ),
            (
                -(5.0 + 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
                (322.0 - 13.0 * 70f64.sqrt()) / 900.0,
            ),
            (
                (5.0 + 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
                (322.0 - 13.0 * 70f64.sqrt()) / 900.0,
            ),
        ];
        let mut kq = [[0.0; 4]; 4];
        let mut mq = [[0.0; 4]; 4];
        let (m, ei, rho_i, gas) = (s.linear_mass(), E * s.iy, s.density * s.iy, G * az);
        for (t, wgt) in gp {
            let x = 0.5 * (t + 1.0);
            let ds = 0.5 * wgt * l;
            let nw = [
                c * (1.0 - 3.0 * x * x + 2.0 * x.powi(3) + phi * (1.0 - x)),
                c * l * (x - 2.0 * x * x + x.powi(3) + 0.5 * phi * (x - x * x)),
                c * (3.0 * x * x - 2.0 * x.powi(3) + phi * x),
                c * l * (-x * x + x.powi(3) - 0.5 * phi * (x - x * x)),
            ];
            let npsi = [
                c * 6.0 * (x * x - x) / l,
                c * (1.0 - 4.0 * x + 3.0 * x * x + phi * (1.0 - x)),
                c * 6.0 * (x - x * x) / l,
                c * (-2.0 * x + 3.0 * x * x + phi * x),
            ];
            let dpsi = [
                c * 6.0 * (2.0 * x - 1.0) / (l * l),
                c * (-4.0 + 6.0 * x - phi) / l,
                c * 6.0 * (1.0 - 2.0 * x) / (l * l),
                c * (-2.0 + 6.0 * x + phi) / l,
            ];
            let dw = [
                c * (-6.0 * x + 6.0 * x * x - phi) / l,
                c * (1.0 - 4.0 * x + 3.0 * x * x + 0.5 * phi * (1.0 - 2.0 * x)),
                c * (6.0 * x - 6.0 * x * x + phi) / l,
                c * (-2.0 * x + 3.0 * x * x - 0.5 * phi * (1.0 - 2.0 * x)),
            ];
            for a in 0..4 {
                for b in 0..4 {
                    let ga = dw[a] - npsi[a];
                    let gb = dw[b] - npsi[b];
                    kq[a][b] += ds * (ei * dpsi[a] * dpsi[b] + gas * ga * gb);
                    mq[a][b] += ds * (m * nw[a] * nw[b] + rho_i * npsi[a] * npsi[b]);
                }
            }
        }
        let kl = local_stiffness(&s, l);
        let ml = local_mass(&s, l);
        let (dofs, signs) = PLANE_XZ;
        for a in 0..4 {
            for b in 0..4 {
                let (i, j) = (dofs[a], dofs[b]);
                let sg = signs[a] * signs[b];
                assert!((kl[i][j] - sg * kq[a][b]).abs() < 1e-12 * max_abs(&kl), "k {a}{b}");
                assert!((ml[i][j] - sg * mq[a][b]).abs() < 1e-12 * max_abs(&ml), "m {a}{b}");
            }
        }
    }

    /// Simply supported EB beam (rail, span 10 m): ω_n = (nπ/L)²√(EI/m), i.e.
    /// f_n = n²π/(2L²)·√(EI/m) (Clough & Penzien). Consistent-mass Hermite elements converge
    /// from above with order h⁴ in frequency; observed order log2(e_N/e_2N) for N = 4, 8, 16.
    #[test]
    fn simply_supported_euler_bernoulli_convergence() {
        let s = rail();
        let span = 10.0;
        for (plane, i) in [('z', s.iy), ('y', s.iz)] {
            let exact = |n: f64| (n * std::f64::consts::PI / span).powi(2) * (E * i / 60.3).sqrt();
            let mut errs = [[0.0; 3]; 3];
            for (k, n_el) in [4usize, 8, 16].into_iter().enumerate() {
                let om = ss_omegas(&s, span, n_el, plane);
                for mode in 0..3 {
                    let ex = exact((mode + 1) as f64);
                    errs[k][mode] = (om[mode] - ex) / ex;
                    assert!(errs[k][mode] > 0.0, "consistent mass is an upper bound");
                }
            }
            for mode in 0..3 {
                let p1 = (errs[0][mode] / errs[1][mode]).log2();
                let p2 = (errs[1][mode] / errs[2][mode]).log2();
                println!(
                    "plane {plane} mode {}: f_exact = {:.4} Hz, rel err N=4 {:.3e}, N=8 {:.3e}, \
                     N=16 {:.3e}; order {p1:.3}, {p2:.3}",
                    mode + 1,
                    exact((mode + 1) as f64) / (2.0 * std::f64::consts::PI),
                    errs[0][mode],
                    errs[1][mode],
                    errs[2][mode]
                );
                assert!((3.8..4.2).contains(&p2), "order {p2}");
            }
            assert!(errs[2][0] < 2e-6);
        }
    }

    /// Consistent load at the end nodes is the nodal force only.
    #[test]
    fn point_force_at_nodes() {
        let f0 = point_force_z(2.0, 0.0, -7.0);
        let f1 = point_force_z(2.0, 2.0, -7.0);
        for i in 0..12 {
            assert_eq!(f0[i], if i == 2 { -7.0 } else { 0.0 });
            assert_eq!(f1[i], if i == 8 { -7.0 } else { 0.0 });
        }
        // Mid-element upward force: nodal forces F/2, moments M_y1 = −FL/8, M_y2 = +FL/8.
        let f = point_force_z(2.0, 1.0, 8.0);
        assert_eq!([f[2], f[4], f[8], f[10]], [4.0, -2.0, 4.0, 2.0]);
    }

    /// Work identity Σ point_force_z·u = F·displacement_z(u) for random u and s.
    #[test]
    fn work_identity() {
        let mut rng = Lcg(3);
        for _ in 0..100 {
            let l = 0.3 + 2.0 * rng.next().abs();
            let s = l * 0.5 * (rng.next() + 1.0);
            let fz = 1e5 * rng.next();
            let mut u = [0.0; 12];
            for x in &mut u {
                *x = rng.next();
            }
            let f = point_force_z(l, s, fz);
            let w: f64 = (0..12).map(|i| f[i] * u[i]).sum();
            let rhs = fz * displacement_z(l, s, &u);
            assert!((w - rhs).abs() <= 1e-12 * fz.abs() * (1.0 + l));
        }
        // Sign: rigid rotation θ_y = −0.01 (dw/dx = +0.01) about node 1 raises the point at s.
        let mut u = [0.0; 12];
        u[4] = -0.01;
        u[10] = -0.01;
        u[8] = 0.01 * 3.0;
        assert!((displacement_z(3.0, 1.2, &u) - 0.012).abs() < 1e-15);
    }

    /// One-element EB cantilever with an interior point load P at a (Roark; Gere): tip
    /// deflection P·a²(3L − a)/(6EI), tip slope P·a²/(2EI). Hermite elements with consistent
    /// loads are nodally exact (Tong 1969), so this checks the θ_y sign of point_force_z against
    /// the stiffness.
    #[test]
    fn cantilever_interior_point_load_nodally_exact() {
        let s = rail();
        let (l, a, p) = (2.4, 0.9, -8.0e4);
        let ei = E * s.iy;
        let k = local_stiffness(&s, l);
        let f = point_force_z(l, a, p);
        let u = cantilever_tip(&k, [f[6], f[7], f[8], f[9], f[10], f[11]]);
        assert!(close(u[2], p * a * a * (3.0 * l - a) / (6.0 * ei), 1e-10));
        assert!(close(u[4], -p * a * a / (2.0 * ei), 1e-10));
    }

    /// Hermite functions: nodal values, N1 + N3 = 1 (and derivatives sum to 0), exact
    /// reproduction of cubics, derivatives vs central differences.
    #[test]
    fn hermite_properties() {
        let l = 1.7;
        assert_eq!(hermite(0.0, l), [1.0, 0.0, 0.0, 0.0]);
        assert_eq!(hermite(1.0, l), [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(hermite_d1(0.0, l), [0.0, 1.0, 0.0, 0.0]);
        assert_eq!(hermite_d1(1.0, l), [0.0, 0.0, 0.0, 1.0]);
        let (c0, c1, c2, c3) = (0.3, -1.1, 0.7, 2.3);
        let w = |s: f64| c0 + c1 * s + c2 * s * s + c3 * s * s * s;
        let dw = |s: f64| c1 + 2.0 * c2 * s + 3.0 * c3 * s * s;
        let d = [w(0.0), dw(0.0), w(l), dw(l)];
        for k in 0..=20 {
            let xi = k as f64 / 20.0;
            let n = hermite(xi, l);
            let n1 = hermite_d1(xi, l);
            let n2 = hermite_d2(xi, l);
            assert!((n[0] + n[2] - 1.0).abs() < 1e-15);
            assert!((n1[0] + n1[2]).abs() < 1e-14 && (n2[0] + n2[2]).abs() < 1e-14);
            let s = xi * l;
            let wi: f64 = (0..4).map(|i| n[i] * d[i]).sum();
            let dwi: f64 = (0..4).map(|i| n1[i] * d[i]).sum();
            let d2wi: f64 = (0..4).map(|i| n2[i] * d[i]).sum();
            assert!((wi - w(s)).abs() < 1e-12);
            assert!((dwi - dw(s)).abs() < 1e-12);
            assert!((d2wi - (2.0 * c2 + 6.0 * c3 * s)).abs() < 1e-11);
            let h = 1e-5;
            let (np, nm) = (hermite(xi + h / l, l), hermite(xi - h / l, l));
            let (n1p, n1m) = (hermite_d1(xi + h / l, l), hermite_d1(xi - h / l, l));
            for i in 0..4 {
                assert!(((np[i] - nm[i]) / (2.0 * h) - n1[i]).abs() < 1e-8);
                assert!(((n1p[i] - n1m[i]) / (2.0 * h) - n2[i]).abs() < 1e-7);
            }
        }
    }

    /// Deep simply supported beam (b×h = 0.5×1 m, L = 8 m, L/h = 8, κ = 5/6). Reference: the
    /// exact Timoshenko SS frequency (Timoshenko 1921; Han, Benaroya & Wei 1999), lower root of
    /// ρAρI ω⁴ − ω²[ρA·EIα² + ρA·κGA + ρI·κGA·α²] + κGA·EI·α⁴ = 0, α = nπ/L;
    /// and to leading order f_T/f_EB ≈ 1/√(1 + (nπr/L)²(1 + E/(κG))), r² = I/A.
    /// Tolerances: Timoshenko FE (40 elements) vs exact within 2e-5·n⁴ relative (observed
    /// 9.7e-6, 1.3e-4, 5.5e-4 for n = 1, 2, 3) with observed order ≈ 2 between N = 20 and 40 —
    /// the interdependent-interpolation element has constant shear strain per element, so with
    /// distributed inertia its frequencies converge as h², not h⁴ (its Rayleigh limit, Φ → 0,
    /// converges as h⁴); EB FE vs Euler-Bernoulli exact 1e-5; FE ratio vs leading-order formula
    /// within 1.2·ε²(1 + E/κG)², ε = (nπr/L)² (the neglected second-order term).
    #[test]
    fn timoshenko_deep_beam_frequencies() {
        let span = 8.0;
        let st = deep(true);
        let se = deep(false);
        let (a, i) = (st.area, st.iy);
        let kga = G * st.shear_area.unwrap().1;
        let (ra, ri) = (st.density * a, st.density * i);
        let om_t = ss_omegas(&st, span, 40, 'z');
        let om_t20 = ss_omegas(&st, span, 20, 'z');
        let om_e = ss_omegas(&se, span, 40, 'z');
        for n in 1..=3 {
            let al = n as f64 * std::f64::consts::PI / span;
            let qa = ra * ri;
            let qb = ra * E * i * al * al + ra * kga + ri * kga * al * al;
            let qc = kga * E * i * al.powi(4);
            let exact_t = (2.0 * qc / (qb + (qb * qb - 4.0 * qa * qc).sqrt())).sqrt();
            let exact_e = al * al * (E * i / ra).sqrt();
            let eps = al * al * i / a;
            let coef = 1.0 + E / (5.0 / 6.0 * G);
            let approx = 1.0 / (1.0 + eps * coef).sqrt();
            let ratio = om_t[n - 1] / om_e[n - 1];
            println!(
                "n={n}: f_T FE {:.4} Hz, exact {:.4} Hz (rel {:.2e}); f_EB FE {:.4} Hz; \
                 ratio FE {ratio:.5}, exact {:.5}, leading-order {approx:.5}",
                om_t[n - 1] / (2.0 * std::f64::consts::PI),
                exact_t / (2.0 * std::f64::consts::PI),
                (om_t[n - 1] - exact_t) / exact_t,
                om_e[n - 1] / (2.0 * std::f64::consts::PI),
                exact_t / exact_e,
            );
            let (e20, e40) = ((om_t20[n - 1] - exact_t) / exact_t, (om_t[n - 1] - exact_t) / exact_t);
            let order = (e20 / e40).log2();
            println!("     Timoshenko rel err N=20 {e20:.3e}, N=40 {e40:.3e}, order {order:.3}");
            assert!(e40 > 0.0 && e40 < 2e-5 * (n as f64).powi(4));
            assert!((1.8..2.2).contains(&order));
            assert!(close(om_e[n - 1], exact_e, 1e-5));
            assert!(ratio < 1.0);
            assert!((ratio - approx).abs() < 1.2 * (eps * coef).powi(2), "{ratio} {approx}");
        }
    }
}
