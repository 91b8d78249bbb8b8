//! The boundary elements checked on their own: the time-stepping kernels against the static
//! Kelvin solution they must sum to, and the time marching against Lamb's problem for a patch
//! step load (Kausel's closed form, `verify::lamb`, convolved over the same interpolated load).

use super::{Check, Measure, NotRun, Settings, Step, check, group, nan_max, timed};
use crate::bem::element::{AdaptiveRule, SurfaceMesh, gauss_legendre, surface_mesh, surface_point};
use crate::bem::kernels::{
    Medium, PAPER_SOIL, distance, g_kernel, h_kernel, kelvin_displacement, kelvin_traction, nonzero_lags,
};
use crate::bem::marching::{Marching, default_rule};
use crate::output::svg::{Plot, Series, Style};
use crate::verify::lamb::patch_vertical;

const SOIL: Medium = PAPER_SOIL;

type Mat3 = [[f64; 3]; 3];

/// Largest |entry| of a 3 × 3 kernel.
pub(crate) fn max_abs(m: &Mat3) -> f64 {
    m.iter().flatten().fold(0.0, |acc, v| nan_max(acc, v.abs()))
}

/// Largest |entry difference| of two 3 × 3 kernels.
pub(crate) fn max_diff(a: &Mat3, b: &Mat3) -> f64 {
    let mut d: f64 = 0.0;
    for i in 0..3 {
        for k in 0..3 {
            d = nan_max(d, (a[i][k] - b[i][k]).abs());
        }
    }
    d
}

/// Runs the family.
pub fn checks(settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    timed(&mut out, lag_sums);
    group(&mut out, &LAMB_PATCH.map(|(id, _)| id), |out| lamb_patch(out, settings));
    out
}

/// Unit vectors: the axes, the face and body diagonals and two skew directions.
fn directions() -> Vec<[f64; 3]> {
    let raw = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 1.0, 0.0],
        [0.0, -1.0, 1.0],
        [1.0, -1.0, -1.0],
        [0.3, 0.8, -0.5],
        [-0.9, 0.2, 0.4],
    ];
    raw.iter()
        .map(|v| {
            let n = distance(*v);
            [v[0] / n, v[1] / n, v[2] / n]
        })
        .collect()
}

/// Σ_q G_q and Σ_q H_q against the Kelvin kernels over distances from inside C_sΔt (where only
/// the current step is non-zero) to 40 m (about 60 lags), on the paper's soil and a ν = 1/4
/// medium, plus three points whose wavefronts fall exactly on step boundaries.
fn lag_sums(out: &mut Vec<Check>) {
    let quarter = Medium {
        cs: 250.0,
        cp: 250.0 * 3f64.sqrt(),
        rho: 1700.0,
    };
    let dt = 0.002;
    let dirs = directions();
    let mut points = Vec::new();
    for medium in [SOIL, quarter] {
        for (i, &r) in [0.05, 0.3, 0.9, 2.5, 7.0, 15.0, 40.0].iter().enumerate() {
            for (j, d) in dirs.iter().enumerate() {
                let normal = dirs[(i + j + 3) % dirs.len()];
                points.push((medium, dt, [r * d[0], r * d[1], r * d[2]], normal));
            }
        }
    }
    // C_s Δt = 1 m exactly and r = 3 m: τ2 = 3, the wavefront on a step boundary.
    let exact_steps = Medium {
        cs: 4.0,
        cp: 8.0,
        rho: 2000.0,
    };
    for r_vec in [[3.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.6, 0.8]] {
        points.push((exact_steps, 0.25, r_vec, [0.6, 0.0, 0.8]));
    }
    let (mut worst_g, mut worst_h): (f64, f64) = (0.0, 0.0);
    let mut lags = 0;
    for (medium, dt, r_vec, normal) in &points {
        let (mut sum_g, mut sum_h) = ([[0.0; 3]; 3], [[0.0; 3]; 3]);
        for lag in nonzero_lags(medium, distance(*r_vec), *dt) {
            let (g, h) = (
                g_kernel(medium, *r_vec, *dt, lag),
                h_kernel(medium, *r_vec, *normal, *dt, lag),
            );
            for i in 0..3 {
                for k in 0..3 {
                    sum_g[i][k] += g[i][k];
                    sum_h[i][k] += h[i][k];
                }
            }
            lags += 1;
        }
        let kg = kelvin_displacement(medium, *r_vec);
        let kh = kelvin_traction(medium, *r_vec, *normal);
        worst_g = nan_max(worst_g, max_diff(&sum_g, &kg) / max_abs(&kg));
        worst_h = nan_max(worst_h, max_diff(&sum_h, &kh) / max_abs(&kh));
    }
    let what = |kernel: &str| {
        format!(
            "largest relative difference between the sum over all lags of the time-stepping kernel {kernel} and the \
             static Kelvin kernel, at {} points from 0.05 m to 40 m on two media ({lags} lag kernels), three of them \
             with wavefronts exactly on step boundaries",
            points.len()
        )
    };
    let why = "up to ~60 lags whose terms reach ~τ times the sum, each exact to a few ε; the breakpoint convention \
               must keep every δ and δ' in exactly one lag";
    out.push(check(
        "bem.lag_sums_kelvin_g",
        &what("G"),
        "∫₀^∞ u* dt is the elastostatic Kelvin solution (references.md §5) and Σ_q Λ(σ − q) = 1: the sum of the \
         lags is Kelvin's displacement kernel (closed form)",
        worst_g,
        0.0,
        "",
        Measure::Absolute,
        1e-11,
        why,
    ));
    out.push(check(
        "bem.lag_sums_kelvin_h",
        &what("H"),
        "the same for the traction kernel: Kelvin's traction (closed form)",
        worst_h,
        0.0,
        "",
        Measure::Absolute,
        1e-11,
        why,
    ));
}

/// Square mesh of 1 m elements over [−half, half]², the 1 m × 1 m patch centred on one element.
#[cfg(test)]
pub(crate) fn lamb_mesh(half: f64) -> SurfaceMesh {
    lamb_mesh_of(half, 1.0)
}

/// Square mesh of elements of side `size` over [−half, half]², the 1 m × 1 m patch on its centre.
fn lamb_mesh_of(half: f64, size: f64) -> SurfaceMesh {
    surface_mesh(0.0, &[([-0.5, 0.5], [-0.5, 0.5])], &[], half - 0.5, size)
}

/// Nodal tractions of a downward pressure q on the patch |x|, |y| ≤ 0.5: p_z = −q at the
/// patch's nodes (continuous interpolation: it tapers to zero over the ring of elements around).
pub(crate) fn patch_tractions(mesh: &SurfaceMesh, q: f64) -> Vec<f64> {
    let mut p = vec![0.0; 3 * mesh.nodes.len()];
    for (a, x) in mesh.nodes.iter().enumerate() {
        if x[0].abs() <= 0.5 + 1e-9 && x[1].abs() <= 0.5 + 1e-9 {
            p[3 * a + 2] = -q;
        }
    }
    p
}

/// Quadrature of the Lamb checks: at most 2 halvings at the wavefronts. On the Lamb mesh the
/// responses at depth 2, 3, 4 and 6 agree to 0.5 % of the peak (`bem::marching`'s `explore` with
/// DEPTH=…), far below the discretisation error, and depth 2 assembles ~8× faster than 4.
pub(crate) fn lamb_rule() -> AdaptiveRule {
    AdaptiveRule {
        max_depth: 2,
        ..default_rule()
    }
}

/// Lamb's problem for the interpolated load: the patch element exactly (one square), the
/// tapering ring as `sub`×`sub` uniform squares per element at the interpolated cell average.
pub(crate) fn lamb_reference(mesh: &SurfaceMesh, p: &[f64], sub: usize, x_obs: [f64; 2], t: f64) -> f64 {
    lamb_reference_in(&SOIL, mesh, p, sub, x_obs, t)
}

/// [`lamb_reference`] on the half-space of `medium`.
pub(crate) fn lamb_reference_in(
    medium: &Medium,
    mesh: &SurfaceMesh,
    p: &[f64],
    sub: usize,
    x_obs: [f64; 2],
    t: f64,
) -> f64 {
    let g = medium.shear_modulus();
    let nu = medium.poisson();
    let gauss = gauss_legendre(3);
    let mut total = 0.0;
    for e in 0..mesh.elements.len() {
        let coords = mesh.element_coords(e);
        let nodal: Vec<f64> = mesh.elements[e].iter().map(|&b| -p[3 * b + 2]).collect();
        if nodal.iter().all(|&v| v == 0.0) {
            continue;
        }
        let side = coords[1][0] - coords[0][0];
        if nodal.iter().all(|&v| v == nodal[0]) {
            let c = coords[8];
            total += patch_vertical(nodal[0], side, g, nu, medium.cs, [x_obs[0] - c[0], x_obs[1] - c[1]], t);
            continue;
        }
        let h = 2.0 / sub as f64;
        for i in 0..sub {
            for j in 0..sub {
                let (xi, eta) = (-1.0 + (i as f64 + 0.5) * h, -1.0 + (j as f64 + 0.5) * h);
                // Cell average of the biquadratic load (3×3 Gauss is exact), so the total load is exact.
                let mut value = 0.0;
                for (&s, &ws) in gauss.points().iter().zip(gauss.weights()) {
                    for (&t, &wt) in gauss.points().iter().zip(gauss.weights()) {
                        let pt = surface_point(&coords, xi + 0.5 * h * s, eta + 0.5 * h * t);
                        let at: f64 = pt.shape.iter().zip(&nodal).map(|(n, v)| n * v).sum();
                        value += 0.25 * ws * wt * at;
                    }
                }
                let c = surface_point(&coords, xi, eta).position;
                total += patch_vertical(
                    value,
                    side / sub as f64,
                    g,
                    nu,
                    medium.cs,
                    [x_obs[0] - c[0], x_obs[1] - c[1]],
                    t,
                );
            }
        }
    }
    total
}

/// The reference Richardson-extrapolated from 4×4 and 8×8 sub-squares per tapering element (cell
/// averages: the error is O(h²); 4/8/16 give a static centre value of 1.6414, 1.6525, 1.6554
/// nm/Pa, so the extrapolation is good to ~0.05 %).
fn extrapolated_reference(mesh: &SurfaceMesh, p: &[f64], x_obs: [f64; 2], t: f64) -> f64 {
    (4.0 * lamb_reference(mesh, p, 8, x_obs, t) - lamb_reference(mesh, p, 4, x_obs, t)) / 3.0
}

/// The observation points of the Lamb checks: (id, point on the surface).
const LAMB_PATCH: [(&str, [f64; 2]); 2] = [
    ("bem.lamb_patch_centre", [0.0, 0.0]),
    ("bem.lamb_patch_offset", [1.0, 0.0]),
];

/// Lamb's problem for a patch step load: 5 m × 5 m mesh of 1 m elements (the full setting: 0.5 m),
/// load p_z = −q on the nodes of the 1 m × 1 m patch (tapering to zero over the ring of elements
/// around it; the reference convolves the same interpolated load), β = C_pΔt/l = 0.5.
///
/// Window: the truncation is felt at an observation point once a P wave has gone from the load
/// (which reaches |x| = 0.5 m + l) to the mesh edge (|x| = 2.5 m) and back to it:
/// t_w = (2 m − l + d_edge)/C_p; with 1 m elements 4.4 ms (7 steps) at the centre and 3.1 ms (5
/// steps) at (1, 0), with 0.5 m elements 16 and 12 steps. Over the window the centre goes from
/// rest through the P, S and Rayleigh arrivals to within 1.5 % of static, so the whole transient
/// is compared. The figure goes on past the window, where the truncated mesh is no longer Lamb's
/// half-space.
fn lamb_patch(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let half = 2.5;
    let size = if settings.quick { 1.0 } else { 0.5 };
    let mesh = lamb_mesh_of(half, size);
    let beta = 0.5;
    let dt = beta * size / SOIL.cp;
    let mut bem = Marching::with_rule(&mesh, SOIL, dt, 0.0, &lamb_rule());
    let p = patch_tractions(&mesh, 1.0);
    let window = |x_obs: [f64; 2]| {
        let d_edge = half - x_obs[0].abs().max(x_obs[1].abs());
        ((half - 0.5 - size + d_edge) / (SOIL.cp * dt) + 1e-9).floor() as usize
    };
    let cases = LAMB_PATCH.map(|(id, x_obs)| (id, x_obs, window(x_obs)));
    let ids = cases
        .iter()
        .map(|(_, o, _)| mesh.node_at(o[0], o[1]))
        .collect::<Option<Vec<usize>>>()
        .step("finding the observation nodes on the mesh")?;
    let shown = (12.0 / size) as usize;
    // At rest before the load: both start at zero.
    let mut histories = vec![(vec![0.0], vec![0.0], vec![0.0]); cases.len()];
    for n in 1..=shown {
        let u = bem.step(&p).to_vec();
        let t = n as f64 * dt;
        for (c, &a) in ids.iter().enumerate() {
            histories[c].0.push(t);
            histories[c].1.push(-u[3 * a + 2]);
            histories[c].2.push(extrapolated_reference(&mesh, &p, cases[c].1, t));
        }
    }
    for (c, (id, x_obs, window)) in cases.iter().enumerate() {
        let (t, computed, reference) = &histories[c];
        let (mut error, mut norm) = (0.0, 0.0);
        for (u, r) in computed.iter().zip(reference).skip(1).take(*window) {
            error += (u - r).powi(2);
            norm += r * r;
        }
        let relative = (error / norm).sqrt();
        let ms: Vec<f64> = t.iter().map(|t| t * 1e3).collect();
        let nm = |v: &[f64]| v.iter().map(|u| u * 1e9).collect::<Vec<f64>>();
        let mut plot = Plot::new(
            format!(
                "Lamb's problem, patch step load 1 Pa, u_z at ({}, {}) m",
                x_obs[0], x_obs[1]
            ),
            "time (ms)",
            "vertical displacement, downwards (nm)",
        );
        plot.series.push(Series::line(
            format!("boundary elements ({size} m elements, β = {beta})"),
            ms.clone(),
            nm(computed),
        ));
        plot.series.push(Series {
            label: "Lamb's problem (Kausel's closed form over the patch)".into(),
            x: ms.clone(),
            y: nm(reference),
            style: Style::Dashed,
        });
        plot.vlines.push((*window as f64 * dt * 1e3, "mesh edge felt".into()));
        out.push(
            check(
                id,
                &format!(
                    "relative L2 error of the vertical displacement history at ({}, {}) m under a 1 m × 1 m patch \
                     step load, first {window} steps (until the mesh edge is felt), 5 m × 5 m mesh of {size} m elements \
                     ({} nodes), β = {beta}",
                    x_obs[0],
                    x_obs[1],
                    mesh.nodes.len()
                ),
                "Lamb's problem: Kausel's closed form (verify::lamb, itself checked against Pekeris 1955) convolved \
                 over the same interpolated load, Richardson from 4 and 8 sub-squares",
                relative,
                0.0,
                "",
                Measure::Absolute,
                0.04,
                "with 1 m elements the response rises over 3-4 steps with C_sΔt = 0.25 m and 0.5 m node spacing: \
                 linear-in-time and quadratic-in-space interpolation errors of 1-3 % (1.3 % and 2.8 %; halving l at \
                 the same β, the full setting, halves them); the quadrature adds < 0.5 %, the reference < 0.05 %",
            )
            .with_plot(plot),
        );
    }
    Ok(())
}
