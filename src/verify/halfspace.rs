//! The half-space as a problem of its own (issue 20, item 3), checked against Lamb's problem for
//! several media: `bem::ground` (the machinery of a `ground` case: its mesh covering the
//! receivers, its loads carried by their own elements, its receivers interpolated, its window)
//! under a vertical step load on a 1 m × 1 m patch, the vertical displacement at 1, 2 and 3 m
//! from the patch's centre against Kausel's closed form convolved over the same uniform patch
//! (`verify::lamb::patch_vertical`, itself checked against Pekeris 1955), for ν = 0.2, 0.25, 1/3
//! and 0.4; at ν = 1/3 with Barkan's material damping (Eq. 1, α = 5 Hz) against the same closed
//! form damped (`barkan`); and the horizontal loads by reciprocity with the vertical (Betti).
//!
//! Each history is compared over its window (until the mesh's edge is felt, `bem::ground::window`),
//! which the extent is chosen to make long enough for the Rayleigh wave from the patch's far
//! edge to have passed the farthest receiver at ν = 0.4 (the slowest Rayleigh wave relative to
//! C_p). Two norms per receiver: the relative L2 error of the history, and its RMS error over the
//! static (Boussinesq) value there.

mod barkan;

use super::bem::lamb_reference_in;
use super::lamb::{boussinesq_vertical, patch_vertical, uniform_square_settlement_at};
use super::{Check, Measure, NotRun, Settings, Step, check, group};
use crate::bem::ground::{self, Ground, LoadShape, SurfaceLoad, TimeFunction};
use crate::bem::kernels::Medium;
use crate::bem::lags::Storage;
use crate::output::svg::{Plot, Series, Style};

/// The media: ν and its id text.
const MEDIA: [(f64, &str); 4] = [(0.2, "0.2"), (0.25, "0.25"), (1.0 / 3.0, "1/3"), (0.4, "0.4")];

/// The medium of the damped check (`barkan`): the paper's soil's ν.
const BARKAN_NU: f64 = 1.0 / 3.0;

/// The receivers' distances from the patch's centre along x, m.
const RADII: [f64; 3] = [1.0, 2.0, 3.0];

/// Free surface beyond the patch and the receivers, m: at ν = 0.4 the window at 3 m (by the edges
/// y = ±(0.5 + extent)) is √(2.5² + (0.5 + 2·extent)²) ≈ 9.8 m of P-wave travel, past the Rayleigh
/// wave from the patch's far edge, 3.5 m·C_p/C_R = 9.1 m.
const EXTENT: f64 = 4.5;

/// The shear-wave speed of every medium (the paper's soil), m/s, and its density, kg/m³.
const CS: f64 = 400.0;
const RHO: f64 = 1900.0;

fn medium(nu: f64) -> Medium {
    Medium {
        cs: CS,
        cp: CS * (2.0 * (1.0 - nu) / (1.0 - 2.0 * nu)).sqrt(),
        rho: RHO,
    }
}

fn ids(nu_text: &str) -> Vec<String> {
    let tag = nu_text.replace('/', "_");
    RADII
        .iter()
        .flat_map(|r| ["l2", "rms"].map(|n| format!("halfspace.lamb_nu_{tag}_r{r}_{n}")))
        .collect()
}

/// The family: per medium, one marching of the patch and its three receivers.
pub fn checks(settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    let mut paper_soil = None;
    for (nu, text) in MEDIA {
        group(&mut out, &ids(text), |out| {
            let run = lamb_family(out, settings, nu, text)?;
            if nu == BARKAN_NU {
                paper_soil = Some(run);
            }
            Ok(())
        });
    }
    group(&mut out, &barkan::ids(), |out| {
        barkan::checks(out, settings, paper_soil)
    });
    group(&mut out, &[RECIPROCITY], reciprocity);
    group(&mut out, &POINT_TAIL, |out| point_tail(out, settings));
    out
}

const POINT_TAIL: [&str; 2] = [
    "halfspace.point_load_nu_0.25_r1_tail",
    "halfspace.point_load_nu_0.25_r2_tail",
];

/// The point load (F·N_a/∫N_a round the node) at ν = 1/4: its history near the S and Rayleigh
/// arrivals is not resolved at any element size, since the load narrows with the elements and a
/// true point load's vertical displacement is singular at the Rayleigh arrival (Pekeris 1955);
/// measured errors of 12-45 % (L2) that do not fall from 1 m to 0.5 m. What is resolved is the
/// field after the waves have passed: the mean of the last quarter of each window, at 1 and 2 m,
/// against Lamb's problem convolved over the same traction (Richardson from 4 and 8 sub-squares an
/// element), over the static value.
fn point_tail(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let size = if settings.quick { 1.0 } else { 0.5 };
    let run = lamb_run(medium(0.25), size, Storage::Lattice, true, 0.0)?;
    for (id, (window, computed, reference, stat)) in POINT_TAIL.iter().zip(&run.receivers) {
        let from = (3 * window).div_ceil(4);
        let mean = |v: &[f64]| v[from..=*window].iter().sum::<f64>() / (window + 1 - from) as f64;
        let value = (mean(computed) - mean(reference)).abs() / stat;
        out.push(check(
            id,
            &format!(
                "the mean vertical displacement over steps {from}-{window} (after the waves, before the mesh edge \
                 is felt) under a point step load, ν = 1/4, over the static value; lattice of {size} m elements \
                 ({} nodes)",
                run.nodes
            ),
            "Lamb's problem: Kausel's closed form convolved over the point load's traction F·N_a/∫N_a, \
             Richardson from 4 and 8 sub-squares an element",
            value,
            0.0,
            "",
            Measure::Absolute,
            0.05,
            "the patch checks' static level is within about 1 % (their RMS errors fall to 1.4-4 % once the \
             waves have passed); the point load's late field is the same discretisation's, 5 % allows the \
             residual ringing of its unresolved Rayleigh arrival in the mean",
        ));
    }
    Ok(())
}

const RECIPROCITY: &str = "halfspace.reciprocity_horizontal_vertical";

/// Betti's reciprocal theorem for the horizontal loads, which Lamb's vertical solution does not
/// reach: two 1 m patches 2 m apart (centres (0, 0) and (2, 0)), ν = 1/4, 1 m elements (each
/// patch one element). A unit step traction along x on the first, and along z on the second: the
/// mean u_z over the second under the first equals the mean u_x over the first under the second,
/// at every time (both are the same convolution of the half-space's Green's function). Collocation
/// boundary elements are not symmetric, so the two agree only to the discretisation error; a sign
/// or a component mixed up in a horizontal load would be of the order of the signal.
fn reciprocity(out: &mut Vec<Check>) -> Result<(), NotRun> {
    let soil = medium(0.25);
    let patch = |x: f64, component: usize| SurfaceLoad {
        shape: LoadShape::Patch {
            x: [x - 0.5, x + 0.5],
            y: [-0.5, 0.5],
        },
        component,
        force: 1.0,
        time: TimeFunction::Step,
    };
    let loads = vec![patch(0.0, 0), patch(2.0, 2)];
    let mesh = ground::ground_mesh(&loads, &[], EXTENT, 1.0, Storage::Lattice)
        .ok()
        .step("meshing the half-space")?;
    let mut problem = Ground::new(mesh, loads, &[[0.0, 0.0], [2.0, 0.0]])
        .ok()
        .step("putting the patches on the mesh")?;
    // Each receiver the mean over its patch's one element: the weights ∫N_b dA / A.
    for (at, pattern) in problem.receivers.iter_mut().zip(&problem.patterns) {
        let e = (0..pattern.elements.len())
            .find(|&e| pattern.elements[e])
            .step("the patch's element")?;
        let coords = problem.mesh.element_coords(e);
        at.element = e;
        at.weights = std::array::from_fn(|b| ground::shape_integral(&coords, b));
    }
    let dt = 0.5 / soil.cp;
    let window = problem
        .receivers
        .iter()
        .map(|at| ground::window(&problem.mesh, &problem.patterns, at, soil.cp))
        .fold(f64::INFINITY, f64::min);
    let steps = ground::window_steps(window, dt);
    let mut run = |active: usize| -> Result<Vec<Vec<[f64; 3]>>, NotRun> {
        for (k, load) in problem.loads.iter_mut().enumerate() {
            load.force = if k == active { 1.0 } else { 0.0 };
        }
        let mut marching = ground::marching(&problem, soil, dt, 0.0, Storage::Lattice, steps)
            .step("assembling the boundary elements")?;
        Ok(problem.march(&mut marching, steps, &mut |_| {}).displacement)
    };
    let horizontal = run(0)?;
    let vertical = run(1)?;
    // u_z at the second patch under the first's x load; u_x at the first under the second's z load.
    let a: Vec<f64> = horizontal[1].iter().map(|u| u[2]).collect();
    let b: Vec<f64> = vertical[0].iter().map(|u| u[0]).collect();
    let (l2, _) = norms(&a, &b, 1.0);
    let ms: Vec<f64> = (0..=steps).map(|n| n as f64 * dt * 1e3).collect();
    let mut plot = Plot::new(
        "Reciprocity, ν = 1/4: two 1 m patches 2 m apart, unit step tractions",
        "time (ms)",
        "mean displacement over the patch (pm per N)",
    );
    let pm = |v: &[f64]| v.iter().map(|u| u * 1e12).collect::<Vec<f64>>();
    plot.series.push(Series::line(
        "u_z at (2, 0) under an x load at (0, 0)",
        ms.clone(),
        pm(&a),
    ));
    plot.series.push(Series {
        label: "u_x at (0, 0) under a z load at (2, 0)".into(),
        x: ms,
        y: pm(&b),
        style: Style::Dashed,
    });
    out.push(
        check(
            RECIPROCITY,
            &format!(
                "relative L2 difference of the two reciprocal histories over {steps} steps (until the mesh edge is \
                 felt), lattice of 1 m elements ({} nodes), β = 0.5",
                problem.mesh.nodes.len()
            ),
            "Betti's reciprocal theorem (elastodynamic, for loads applied at rest)",
            l2,
            0.0,
            "",
            Measure::Absolute,
            RECIPROCITY_TOLERANCE,
            RECIPROCITY_WHY,
        )
        .with_plot(plot),
    );
    Ok(())
}

const RECIPROCITY_TOLERANCE: f64 = 0.1;
const RECIPROCITY_WHY: &str = "collocation boundary elements are not symmetric, so reciprocity holds to the discretisation \
     error of this mesh (measured 1.1 %; the Lamb checks at 2 m on it are within 5-8 %), while a horizontal load \
     along the wrong axis or with the wrong sign would differ by the whole signal (100-200 %)";

/// One medium's run: the displacement histories and their references over each window.
pub(crate) struct LambRun {
    pub dt: f64,
    pub nodes: usize,
    /// Per receiver: steps in its window, computed and reference downward displacement (m) from
    /// step 0, and the static value there (m).
    pub receivers: Vec<(usize, Vec<f64>, Vec<f64>, f64)>,
}

/// Marches a step load of 1 kN (downward: a 1 m patch, or with `point` a point load at the
/// origin) on `medium` with elements of `size` (m) in `storage` and reads the three receivers over
/// their windows, beside Lamb's problem for the same traction. `alpha` is the material damping of
/// the marching (Eq. 1, 1/s); the reference is the undamped one.
pub(crate) fn lamb_run(
    medium: Medium,
    size: f64,
    storage: Storage,
    point: bool,
    alpha: f64,
) -> Result<LambRun, NotRun> {
    let force = 1e3;
    let load = SurfaceLoad {
        shape: if point {
            LoadShape::Point([0.0, 0.0])
        } else {
            LoadShape::Patch {
                x: [-0.5, 0.5],
                y: [-0.5, 0.5],
            }
        },
        component: 2,
        force: -force,
        time: TimeFunction::Step,
    };
    let points: Vec<[f64; 2]> = RADII.iter().map(|&r| [r, 0.0]).collect();
    let mesh = ground::ground_mesh(std::slice::from_ref(&load), &points, EXTENT, size, storage)
        .ok()
        .step("meshing the half-space")?;
    let problem = Ground::new(mesh, vec![load], &points)
        .ok()
        .step("putting the load and the receivers on the mesh")?;
    let dt = 0.5 * size / medium.cp;
    let windows: Vec<usize> = problem
        .receivers
        .iter()
        .map(|at| ground::window_steps(ground::window(&problem.mesh, &problem.patterns, at, medium.cp), dt))
        .collect();
    let steps = windows.iter().copied().max().unwrap_or(0);
    let mut marching =
        ground::marching(&problem, medium, dt, alpha, storage, steps).step("assembling the boundary elements")?;
    let histories = problem.march(&mut marching, steps, &mut |_| {});
    let (g, nu) = (medium.shear_modulus(), medium.poisson());
    // The point load's nodal tractions, N/m² (p_z < 0 downward), for the sub-square reference.
    let tractions: Vec<f64> = problem.patterns[0].tractions.iter().map(|p| -force * p).collect();
    let receivers = points
        .iter()
        .zip(&windows)
        .zip(&histories.displacement)
        .map(|((&x, &window), history)| {
            let computed: Vec<f64> = history.iter().take(window + 1).map(|u| -u[2]).collect();
            let reference: Vec<f64> = (0..=window)
                .map(|n| {
                    let t = n as f64 * dt;
                    if point {
                        let fine = lamb_reference_in(&medium, &problem.mesh, &tractions, 8, x, t);
                        let coarse = lamb_reference_in(&medium, &problem.mesh, &tractions, 4, x, t);
                        (4.0 * fine - coarse) / 3.0
                    } else {
                        patch_vertical(force, 1.0, g, nu, medium.cs, x, t)
                    }
                })
                .collect();
            let stat = if point {
                boussinesq_vertical(force, g, nu, x[0].hypot(x[1]))
            } else {
                uniform_square_settlement_at(force, 1.0, g, nu, x)
            };
            (window, computed, reference, stat)
        })
        .collect();
    Ok(LambRun {
        dt,
        nodes: problem.mesh.nodes.len(),
        receivers,
    })
}

/// The relative L2 error of a history and its RMS error over `scale`, steps 1..=window.
pub(crate) fn norms(computed: &[f64], reference: &[f64], scale: f64) -> (f64, f64) {
    let (mut error, mut norm) = (0.0, 0.0);
    let count = computed.len().saturating_sub(1).max(1) as f64;
    for (u, r) in computed.iter().zip(reference).skip(1) {
        error += (u - r).powi(2);
        norm += r * r;
    }
    ((error / norm).sqrt(), (error / count).sqrt() / scale.abs())
}

fn lamb_family(out: &mut Vec<Check>, settings: Settings, nu: f64, text: &str) -> Result<LambRun, NotRun> {
    let size = if settings.quick { 1.0 } else { 0.5 };
    let soil = medium(nu);
    let run = lamb_run(soil, size, Storage::Lattice, false, 0.0)?;
    let tag = text.replace('/', "_");
    for (r, (window, computed, reference, stat)) in RADII.iter().zip(&run.receivers) {
        let (l2, rms) = norms(computed, reference, *stat);
        let what = |norm: &str| {
            format!(
                "{norm} of the vertical displacement history at {r} m from the centre of a 1 m × 1 m patch step \
                 load, ν = {text}, first {window} steps (until the mesh edge is felt), lattice of {size} m elements \
                 ({} nodes), β = 0.5",
                run.nodes
            )
        };
        let reference_text = "Lamb's problem: Kausel's closed form (verify::lamb, checked against Pekeris 1955) \
                              convolved exactly over the uniform patch";
        let ms: Vec<f64> = (0..=*window).map(|n| n as f64 * run.dt * 1e3).collect();
        let mut plot = Plot::new(
            format!("Lamb's problem, ν = {text}, 1 kN step on a 1 m patch: u_z at {r} m"),
            "time (ms)",
            "vertical displacement, downwards (nm)",
        );
        let nm = |v: &[f64]| v.iter().map(|u| u * 1e9).collect::<Vec<f64>>();
        plot.series.push(Series::line(
            format!("ground case ({size} m elements)"),
            ms.clone(),
            nm(computed),
        ));
        plot.series.push(Series {
            label: "Lamb's problem (Kausel's closed form over the patch)".into(),
            x: ms,
            y: nm(reference),
            style: Style::Dashed,
        });
        out.push(
            check(
                &format!("halfspace.lamb_nu_{tag}_r{r}_l2"),
                &what("relative L2 error"),
                reference_text,
                l2,
                0.0,
                "",
                Measure::Absolute,
                L2_TOLERANCE,
                L2_WHY,
            )
            .with_plot(plot),
        );
        out.push(check(
            &format!("halfspace.lamb_nu_{tag}_r{r}_rms"),
            &what("RMS error over the static (Boussinesq) value"),
            reference_text,
            rms,
            0.0,
            "",
            Measure::Absolute,
            RMS_TOLERANCE,
            RMS_WHY,
        ));
    }
    Ok(run)
}

/// Relative L2 error allowed at either setting.
const L2_TOLERANCE: f64 = 0.2;
const L2_WHY: &str = "the S and Rayleigh arrivals of the 1 m patch span 3-5 steps at β = 0.5 with 1 m elements and arrive \
     about one step early in the boundary elements' history; over a window that starts at rest the relative L2 norm \
     weighs that phase error against a small signal: measured 2-3 % at 1 m, 4-8 % at 2 m, 10-16 % at 3 m from the \
     centre (1 m elements), 2 %, 4-5 % and 8-17 % with 0.5 m; at 3 m and ν = 0.4 it does not shrink (0.161, 0.165: \
     the arrival stays 1-1.5 steps early), an open finding of issue 20";
/// RMS error over the static value allowed: the quick setting (1 m elements) and the full (0.5 m).
const RMS_TOLERANCE: f64 = 0.1;
const RMS_WHY: &str = "the error measured against the static value, which the history reaches within its window: with 1 m \
     elements 2-8 %, with 0.5 m 1.4-4.4 % (first order in the element size, as the footprints' edges converge); \
     the tolerance is the coarse mesh's error bound at 3 m, the farthest receiver";
#[cfg(test)]
mod tests {
    use super::*;

    /// The errors at 1 m and 0.5 m elements and the run times, per medium (run with
    /// `cargo test --release -- --ignored --nocapture halfspace_explore`).
    #[test]
    #[ignore = "a report of minutes"]
    fn halfspace_explore() {
        let sizes: Vec<f64> = std::env::var("SIZES")
            .map(|s| s.split(',').map(|v| v.parse().unwrap()).collect())
            .unwrap_or(vec![1.0, 0.5]);
        let only = std::env::var("NU").ok();
        for (nu, text) in MEDIA
            .into_iter()
            .filter(|(_, t)| only.as_deref().is_none_or(|o| o == *t))
        {
            for &size in &sizes {
                let start = std::time::Instant::now();
                let run = lamb_run(medium(nu), size, Storage::Lattice, std::env::var("POINT").is_ok(), 0.0).unwrap();
                if std::env::var("PRINT").is_ok() {
                    for (w, c, r, st) in &run.receivers {
                        println!("window {w} static {st:.4e}");
                        for n in 0..=*w {
                            println!("{n:3} {:.4e} {:.4e}", c[n], r[n]);
                        }
                    }
                }
                let rows: Vec<String> = run
                    .receivers
                    .iter()
                    .map(|(w, c, r, s)| {
                        let (l2, rms) = norms(c, r, *s);
                        format!("{w} steps: L2 {l2:.4}, rms/static {rms:.4}")
                    })
                    .collect();
                println!(
                    "ν = {text}, {size} m, {} nodes, {:.1} s: {}",
                    run.nodes,
                    start.elapsed().as_secs_f64(),
                    rows.join("; ")
                );
            }
        }
    }
}
