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
mod tests;
