//! Checks of the finite-element core against closed forms (`verify::reference`): beam and solid
//! frequencies and their convergence, the solid patch test, Frýba's moving force, a row of
//! forces at resonance and cancellation, Rayleigh damping, Newmark's order and energy, and a
//! moving load on a beam on a Winkler foundation.

use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Col, Mat, Par};

use super::reference::{self, SimplySupportedBeam, WinklerBeam};
use super::{Check, Measure, NotRun, Settings, Step, check, group, history_error, nan_max, nan_min};
use crate::fem::assembly::{System, assemble};
use crate::fem::damping::Rayleigh;
use crate::fem::mesh::{Solid, add_box};
use crate::fem::model::PointMass;
use crate::fem::model::{Model, Spring};
use crate::fem::modes::{SubspaceSettings, dense_modes, lowest_modes};
use crate::fem::moving::BeamLine;
use crate::fem::newmark::{MassAt, MassWorkspace, Newmark, NewmarkParams};
use crate::fem::sparse::{
    SparseFactor, SparseMatrix, SparseNewmark, assemble_sparse, combine, lowest_modes_sparse, rayleigh_sparse,
    sparse_mul,
};
use crate::output::svg::{Plot, Series, Style};
use crate::signal::filter::lowpass_zero_phase;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;
/// A deck-like beam: the paper's 12 m span, EI and mass of its slab-on-beams section.
const SPAN: f64 = 12.0;
const EI: f64 = 7.2e9;
const MASS: f64 = 7156.0;

/// A beam along x from `x0`, `n` elements of length `h`, vertical bending only (u_x, u_y, θ_x, θ_z
/// fixed at every node). Returns the model and its nodes.
fn beam_line(n: usize, x0: f64, h: f64, ei: f64, mass: f64) -> (Model, Vec<usize>) {
    let xs: Vec<f64> = (0..=n).map(|i| x0 + i as f64 * h).collect();
    crate::eurocode::fe_beam::line_model(&xs, ei, mass)
}

/// A simply supported beam of `n` elements (the model of `eurocode::fe_beam`).
fn simply_supported(n: usize, span: f64, ei: f64, mass: f64) -> (Model, Vec<usize>) {
    crate::eurocode::fe_beam::beam_model(&[span], ei, mass, n)
}

/// The lowest `count` frequencies by the dense solver; a [`NotRun`] if it fails or gives fewer
/// (an empty list would make a largest error over it 0).
fn frequencies(sys: &System, count: usize) -> Result<Vec<f64>, NotRun> {
    let f = dense_modes(sys.k.as_ref(), sys.m.as_ref(), count)
        .step("the dense modes")?
        .frequencies();
    if f.len() < count {
        return Err(NotRun(format!(
            "the dense modes gave {} of {count} frequencies",
            f.len()
        )));
    }
    Ok(f)
}

/// History of a row of forces (distance behind the first, force N downwards) crossing a simply
/// supported FE beam at speed c: (t, midspan deflection downwards, midspan acceleration downwards).
fn passage(
    n: usize,
    loads: &[(f64, f64)],
    c: f64,
    rayleigh: Option<Rayleigh>,
    t_end: f64,
    dt: f64,
) -> Result<Vec<(f64, f64, f64)>, NotRun> {
    beam_passage((n, SPAN, EI, MASS), loads, c, rayleigh, t_end, dt)
}

/// [`passage`] on a beam of `n` Euler-Bernoulli elements, span, EI and mass per length given:
/// the FE path of `eurocode::fe_beam` (Newmark, average acceleration), the first force entering
/// the span at t = 0, `t_end / dt` steps; the [`NotRun`] of the beam or the passage that failed.
pub(crate) fn beam_passage(
    (n, span, ei, mass): (usize, f64, f64, f64),
    loads: &[(f64, f64)],
    c: f64,
    rayleigh: Option<Rayleigh>,
    t_end: f64,
    dt: f64,
) -> Result<Vec<(f64, f64, f64)>, NotRun> {
    let beam = crate::eurocode::fe_beam::FeBeam::new(&[span], mass, ei, n).step("the FE beam")?;
    let steps = (t_end / dt).round() as usize;
    let damping = rayleigh.unwrap_or(Rayleigh {
        alpha0: 0.0,
        alpha1: 0.0,
    });
    let r = beam
        .passage_steps(damping, loads, c, &[span / 2.0], dt, steps)
        .step(&format!("the FE beam's passage at {c} m/s"))?;
    Ok((0..r[0].time.len())
        .map(|k| (r[0].time[k], r[0].deflection[k], r[0].acceleration[k]))
        .collect())
}

/// A log-log convergence plot: the errors against the step or mesh size, and the line of the
/// expected order through the finest point (`order` is the slope: 2 for Δt², −4 for h⁴ against
/// the element count).
pub(crate) fn convergence_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    errors: &[f64],
    order: f64,
    expected: &str,
) -> Plot {
    let mut plot = Plot::new(title, x_label, y_label);
    plot.x_log = true;
    plot.y_log = true;
    plot.series.push(Series {
        label: "computed".into(),
        x: x.to_vec(),
        y: errors.to_vec(),
        style: Style::Points,
    });
    if let (Some(&x_last), Some(&e_last)) = (x.last(), errors.last()) {
        let slope: Vec<f64> = x.iter().map(|&xi| e_last * (xi / x_last).powf(order)).collect();
        plot.series.push(Series {
            label: format!("expected order: {expected}"),
            x: x.to_vec(),
            y: slope,
            style: Style::Dashed,
        });
    }
    plot
}

pub fn checks(settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    group(&mut out, BEAM_FREQUENCIES, beam_frequencies);
    group(&mut out, &[SOLID_BEAM], |out| solid_beam(out, settings));
    group(&mut out, &[PATCH_TEST], patch_test);
    group(&mut out, &moving_force_ids(), |out| moving_force(out, settings));
    group(&mut out, &row_of_forces_ids(), |out| row_of_forces(out, settings));
    group(&mut out, RAYLEIGH, rayleigh);
    group(&mut out, NEWMARK, newmark);
    group(&mut out, &[WINKLER], |out| winkler(out, settings));
    group(&mut out, &[SUBSPACE], partial_eigen);
    group(&mut out, &[MOVING_MASS], moving_mass);
    group(&mut out, SPARSE, |out| sparse_path(out, settings));
    out
}

const BEAM_FREQUENCIES: &[&str] = &[
    "fem.ss_beam_frequency_1",
    "fem.ss_beam_frequency_2",
    "fem.ss_beam_frequency_3",
    "fem.ss_beam_frequency_4",
    "fem.ss_beam_frequency_5",
    "fem.ss_beam_convergence_order",
];

fn beam_frequencies(out: &mut Vec<Check>) -> Result<(), NotRun> {
    let exact = SimplySupportedBeam {
        span: SPAN,
        ei: EI,
        mass_per_length: MASS,
        zeta: vec![],
        modes: 1,
    };
    // Five modes at 32 elements; the consistent-mass Hermite beam errs by about (nπh/L)⁴/720.
    let (model, _) = simply_supported(32, SPAN, EI, MASS);
    let f = frequencies(&assemble(&model).step("the assembly")?, 5)?;
    for n in 1..=5 {
        let estimate = (n as f64 * std::f64::consts::PI / 32.0).powi(4) / 720.0;
        out.push(check(
            &format!("fem.ss_beam_frequency_{n}"),
            &format!("frequency of mode {n} of a simply supported beam of 32 Euler-Bernoulli elements"),
            "f_n = n²π/(2L²)·√(EI/m) (references.md §3)",
            f[n - 1],
            exact.frequency(n),
            "Hz",
            Measure::Relative,
            (2.0 * estimate).max(1e-12),
            "twice the leading discretisation error (nπh/L)⁴/720 of the consistent-mass Hermite beam",
        ));
    }
    // Observed order of convergence of mode 3 from 4, 8, 16 elements.
    let err = |n: usize| -> Result<f64, NotRun> {
        let (model, _) = simply_supported(n, SPAN, EI, MASS);
        let f = frequencies(&assemble(&model).step(&format!("the assembly of {n} elements"))?, 3)?;
        Ok((f[2] - exact.frequency(3)).abs() / exact.frequency(3))
    };
    let (e4, e8, e16) = (err(4)?, err(8)?, err(16)?);
    let order = ((e8 / e16).log2() + (e4 / e8).log2()) / 2.0;
    let plot = convergence_plot(
        "Simply supported beam, mode 3: frequency error against the mesh",
        "elements along the span",
        "relative error of f3",
        &[4.0, 8.0, 16.0],
        &[e4, e8, e16],
        -4.0,
        "h⁴ (Strang & Fix)",
    );
    out.push(check(
        "fem.ss_beam_convergence_order",
        &format!(
            "observed order of the mode-3 frequency error with 4, 8, 16 elements (errors {e4:.2e}, {e8:.2e}, {e16:.2e})"
        ),
        "consistent-mass Hermite elements converge like h⁴ in frequency (Strang & Fix)",
        order,
        4.0,
        "",
        Measure::Absolute,
        0.3,
        "the asymptotic rate is approached from the coarse side; ±0.3 accepts pre-asymptotic meshes",
    ).with_plot(plot));
    Ok(())
}

/// A box of hexahedra `nx × ny × nz` over [0, lx] × [0, ly] × [0, lz], alone in a model.
fn solid_box(
    nx: usize,
    ny: usize,
    nz: usize,
    l: [f64; 3],
    young: f64,
    poisson: f64,
    density: f64,
) -> (Model, impl Fn(usize, usize, usize) -> usize) {
    let mut model = Model::default();
    let grid = add_box(
        &mut model,
        [0.0; 3],
        l,
        [nx, ny, nz],
        Solid {
            young,
            poisson,
            density,
        },
    );
    (model, move |i, j, k| grid.node(i, j, k))
}

const SOLID_BEAM: &str = "fem.solid_beam_frequency";
const PATCH_TEST: &str = "fem.solid_patch_test";

fn solid_beam(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    // Simply supported beam of solids: L = 10 m, 0.5 × 1 m section, ν = 0, supports on the
    // end faces' mid-height lines (u_z = 0), one end also held along x and the centreline across.
    let (len, b, h) = (10.0, 0.5, 1.0);
    let (young, rho) = (3.0e10, 2500.0);
    let nx = if settings.quick { 20 } else { 40 };
    let (ny, nz) = (1, 4);
    let (mut model, id) = solid_box(nx, ny, nz, [len, b, h], young, 0.0, rho);
    for j in 0..=ny {
        model.fix(id(0, j, nz / 2), 2);
        model.fix(id(nx, j, nz / 2), 2);
        model.fix(id(0, j, nz / 2), 0);
    }
    for i in [0, nx] {
        for k in 0..=nz {
            model.fix(id(i, 0, k), 1);
        }
    }
    let sys = assemble(&model).step("the assembly")?;
    let (modes, _) =
        lowest_modes(sys.k.as_ref(), sys.m.as_ref(), 6, SubspaceSettings::default()).step("the subspace iteration")?;
    // The lowest vertical bending mode: the one whose shape is mostly u_z (lateral bending
    // has the lower stiffness b < h and comes first).
    let bending = (0..modes.omega.len())
        .find(|&j| {
            let (mut z, mut y) = (0.0, 0.0);
            for i in 0..sys.dofs.len() {
                let v = modes.shapes[(i, j)].powi(2);
                match sys.dofs.owner(i).1 {
                    2 => z += v,
                    1 => y += v,
                    _ => {}
                }
            }
            z > 2.0 * y
        })
        .map(|j| modes.omega[j] / TWO_PI)
        .step("finding a vertical bending mode among the lowest 6")?;
    let i = b * h.powi(3) / 12.0;
    let f_eb = reference::SimplySupportedBeam {
        span: len,
        ei: young * i,
        mass_per_length: rho * b * h,
        zeta: vec![],
        modes: 1,
    }
    .frequency(1);
    // Timoshenko correction for mode 1: r² = I/A, κ = 5/6, G = E/2 (ν = 0).
    let r2 = i / (b * h);
    let shear = (std::f64::consts::PI / len).powi(2) * r2 * (1.0 + young / (5.0 / 6.0 * young / 2.0));
    let f_t = f_eb / (1.0 + shear).sqrt();
    out.push(check(
        "fem.solid_beam_frequency",
        &format!("first vertical bending frequency of a simply supported beam of {nx}×{ny}×{nz} incompatible-mode hexahedra (L/h = 10)"),
        "Euler-Bernoulli f1 with Timoshenko's shear and rotary-inertia correction 1/√(1 + (π r/L)²(1 + E/κG)), κ = 5/6",
        bending,
        f_t,
        "Hz",
        Measure::Relative,
        0.01,
        "the issue's 1 % at this stated mesh: the element bends exactly, the rest is the mesh along the span and the correction's own approximation",
    ));
    Ok(())
}

fn patch_test(out: &mut Vec<Check>) -> Result<(), NotRun> {
    // Patch test: a 2×2×2 patch of the unit cube with the centre node moved; boundary nodes
    // follow a linear field, interior free; the interior must follow it exactly.
    let (mut model, id) = solid_box(2, 2, 2, [1.0, 1.0, 1.0], 2.0e11, 0.3, 7800.0);
    let centre = id(1, 1, 1);
    model.nodes[centre].x = [0.43, 0.58, 0.55];
    let field = |x: [f64; 3]| -> [f64; 3] {
        [
            1e-3 * x[0] + 2e-4 * x[1] - 3e-4 * x[2] + 1e-5,
            -5e-4 * x[0] + 7e-4 * x[1] + 1e-4 * x[2],
            3e-4 * x[0] - 2e-4 * x[1] + 4e-4 * x[2] - 2e-5,
        ]
    };
    // Impose the boundary values with stiff springs to the ground carrying the matching force.
    let penalty = 1e20;
    let mut loads = Vec::new();
    for (n, node) in model.nodes.clone().iter().enumerate() {
        if n == centre {
            continue;
        }
        let u = field(node.x);
        for (c, uc) in u.iter().enumerate() {
            model.springs.push(Spring {
                a: (n, c),
                b: None,
                k: penalty,
                c: 0.0,
            });
            loads.push(((n, c), penalty * uc));
        }
    }
    let sys = assemble(&model).step("the assembly")?;
    let mut f = Col::<f64>::zeros(sys.dofs.len());
    for (d, v) in &loads {
        if let Ok(Some(i)) = sys.dofs.index(*d) {
            f[i] += v;
        }
    }
    let x = sys.k.as_ref().partial_piv_lu().solve(&f);
    let u = field(model.nodes[centre].x);
    let mut e = 0.0;
    for (c, uc) in u.iter().enumerate() {
        let i = sys
            .dofs
            .index((centre, c))
            .ok()
            .flatten()
            .step("finding the centre node's degrees of freedom")?;
        e = nan_max(e, (x[i] - uc).abs());
    }
    let err = e / 1e-3;
    out.push(check(
        "fem.solid_patch_test",
        "patch test: a distorted 8-element patch under a linear displacement field reproduces it at the free interior node",
        "constant strain is represented exactly (Irons' patch test; Taylor et al. 1976 for incompatible modes)",
        err,
        0.0,
        "",
        Measure::Absolute,
        1e-8,
        "error relative to the field's scale; the 1e20 penalty springs leave 1e-9-level residues",
    ));
    Ok(())
}

/// The speeds (α = c / 2 f1 L) and damping ratios of the Frýba histories.
const FRYBA_ALPHAS: [f64; 3] = [0.1, 0.6, 1.2];
const FRYBA_ZETAS: [f64; 2] = [0.0, 0.02];

fn fryba_id(quantity: &str, alpha: f64, zeta: f64) -> String {
    format!("fem.fryba_{quantity}_alpha{alpha}_zeta{zeta}")
}

fn moving_force_ids() -> Vec<String> {
    let mut ids = Vec::new();
    for alpha in FRYBA_ALPHAS {
        for zeta in FRYBA_ZETAS {
            ids.push(fryba_id("deflection", alpha, zeta));
            ids.push(fryba_id("acceleration", alpha, zeta));
        }
    }
    ids.push("fem.dynamic_amplification".into());
    ids
}

fn moving_force(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let n = if settings.quick { 20 } else { 40 };
    let p = 100e3;
    let beam_zeta = |zeta: f64| {
        // The FE gets Rayleigh damping with ζ at modes 1 and 3; the reference the same ζ(ω_j) per mode.
        let exact = SimplySupportedBeam {
            span: SPAN,
            ei: EI,
            mass_per_length: MASS,
            zeta: vec![],
            modes: 1,
        };
        let r = Rayleigh::from_two_modes(zeta, exact.omega(1), zeta, exact.omega(3));
        // Modes up to 60, stopping before Rayleigh damping makes them overdamped.
        let modes = (1..=60).take_while(|&j| r.zeta(exact.omega(j)) < 0.9).count();
        let z: Vec<f64> = (1..=modes).map(|j| r.zeta(exact.omega(j))).collect();
        (
            r,
            SimplySupportedBeam {
                span: SPAN,
                ei: EI,
                mass_per_length: MASS,
                zeta: z,
                modes,
            },
        )
    };
    let f1 = SimplySupportedBeam {
        span: SPAN,
        ei: EI,
        mass_per_length: MASS,
        zeta: vec![],
        modes: 1,
    }
    .frequency(1);
    for alpha in FRYBA_ALPHAS {
        for zeta in FRYBA_ZETAS {
            let c = alpha * 2.0 * f1 * SPAN;
            let (r, exact) = beam_zeta(zeta);
            let t_on = SPAN / c;
            let t_end = t_on + 2.0 / f1;
            let dt = (1.0 / f1) / 2000.0;
            let hist = passage(n, &[(0.0, p)], c, (zeta > 0.0).then_some(r), t_end, dt)?;
            let w_ref: Vec<f64> = hist
                .iter()
                .map(|h| exact.moving_force(p, c, SPAN / 2.0, h.0).0)
                .collect();
            let w: Vec<f64> = hist.iter().map(|h| h.1).collect();
            // Accelerations up to max(30 Hz, 1.5 f1, f3) (EN 1991-2 §6.4.6.3), both low-passed
            // alike (zero-phase Butterworth): above it the mesh's modes are not the beam's.
            let cutoff = 30f64.max(1.5 * f1).max(9.0 * f1);
            let a_ref: Vec<f64> = hist
                .iter()
                .map(|h| exact.moving_force(p, c, SPAN / 2.0, h.0).2)
                .collect();
            let a: Vec<f64> = hist.iter().map(|h| h.2).collect();
            let a_ref = lowpass_zero_phase(&a_ref, dt, cutoff, 4);
            let a = lowpass_zero_phase(&a, dt, cutoff, 4);
            let t: Vec<f64> = hist.iter().map(|h| h.0).collect();
            let history_plot = |quantity: &str, unit: &str, scale: f64, computed: &[f64], reference: &[f64]| {
                let mut plot = Plot::new(
                    format!("Frýba's moving force: midspan {quantity}, α = {alpha}, ζ = {zeta}"),
                    "time (s)",
                    format!("midspan {quantity}, downwards ({unit})"),
                );
                let scaled = |v: &[f64]| v.iter().map(|x| x * scale).collect::<Vec<f64>>();
                plot.series.push(Series::line(
                    format!("finite elements ({n} beams, Newmark)"),
                    t.clone(),
                    scaled(computed),
                ));
                plot.series.push(Series {
                    label: "Frýba (1972), modal closed form".into(),
                    x: t.clone(),
                    y: scaled(reference),
                    style: Style::Dashed,
                });
                plot.vlines.push((t_on, "the force leaves the span".into()));
                plot
            };
            let deflection_plot = history_plot("deflection", "mm", 1e3, &w, &w_ref);
            let acceleration_plot = history_plot("acceleration", "m/s²", 1.0, &a, &a_ref);
            out.push(check(
                &fryba_id("deflection", alpha, zeta),
                &format!("midspan deflection history, one moving force, α = {alpha}, ζ = {zeta} ({n} elements, T1/2000 steps, on the span and 2 periods after)"),
                "Frýba (1972) modal closed form, 60 modes (fewer where Rayleigh damping makes them overdamped), the FE's Rayleigh ζ(ω_j) per mode",
                history_error(&w, &w_ref),
                0.0,
                "",
                Measure::Absolute,
                5e-4,
                "max |w − w_ref| / max |w_ref|: Newmark's period error (ωΔt)²/12 at T1/2000 is 1e-5 for mode 1 and 8e-4 for mode 3 per radian, whose share of the deflection is about 1 %",
            ).with_plot(deflection_plot));
            out.push(check(
                &fryba_id("acceleration", alpha, zeta),
                &format!("midspan acceleration history, the same passage, both low-passed at max(30 Hz, 1.5 f1, f3) = {cutoff:.0} Hz"),
                "Frýba (1972) modal closed form, as above, filtered alike (zero-phase Butterworth, order 4)",
                history_error(&a, &a_ref),
                0.0,
                "",
                Measure::Absolute,
                5e-3,
                "max |a − a_ref| / max |a_ref|: mode 3's Newmark phase drift ω3 t (ω3Δt)²/12 reaches about 1e-3 by the end; the filter treats both alike",
            ).with_plot(acceleration_plot));
        }
    }
    // Dynamic amplification against α (undamped), FE against the closed form.
    let mut worst = 0.0f64;
    for &alpha in &[0.2, 0.4, 0.6, 0.8, 1.0] {
        let c = alpha * 2.0 * f1 * SPAN;
        let hist = passage(n, &[(0.0, 1.0)], c, None, SPAN / c + 1.5 / f1, (1.0 / f1) / 400.0)?;
        let exact = SimplySupportedBeam {
            span: SPAN,
            ei: EI,
            mass_per_length: MASS,
            zeta: vec![],
            modes: 60,
        };
        let daf = hist.iter().fold(0.0, |m, h| nan_max(m, h.1)) / exact.static_midspan(1.0);
        let daf_ref = reference::dynamic_amplification(alpha, 0.0, 60);
        worst = nan_max(worst, (daf - daf_ref).abs() / daf_ref);
    }
    out.push(check(
        "fem.dynamic_amplification",
        "undamped dynamic amplification of midspan deflection at α = 0.2, 0.4, 0.6, 0.8, 1.0 (worst relative difference)",
        "Frýba's closed form (references.md §3), max over the whole history / PL³/48EI",
        worst,
        0.0,
        "",
        Measure::Absolute,
        5e-3,
        "both sample the history; the maxima agree to the deflection histories' accuracy",
    ));
    Ok(())
}

fn row_of_forces_ids() -> Vec<String> {
    let mut ids: Vec<String> = (1..=3).map(|i| format!("fem.row_of_forces_resonance_{i}")).collect();
    ids.push("fem.cancellation_speed".into());
    ids
}

fn row_of_forces(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let n = if settings.quick { 10 } else { 20 };
    let exact = SimplySupportedBeam {
        span: SPAN,
        ei: EI,
        mass_per_length: MASS,
        zeta: vec![],
        modes: 1,
    };
    let f1 = exact.frequency(1);
    let zeta = 0.02;
    let r = Rayleigh::from_two_modes(zeta, exact.omega(1), zeta, exact.omega(3));
    // Ten equal forces d apart (a train of bogies).
    let d = 18.7;
    let loads: Vec<(f64, f64)> = (0..10).map(|k| (k as f64 * d, 100e3)).collect();
    let peak_acc = |c: f64| -> Result<f64, NotRun> {
        let t_end = (9.0 * d + SPAN) / c + 0.5;
        Ok(passage(n, &loads, c, Some(r), t_end, (1.0 / f1) / 100.0)?
            .iter()
            .fold(0.0, |m, h| nan_max(m, h.2.abs())))
    };
    for i in 1..=3usize {
        let v = reference::resonance_speed(f1, d, i);
        let step = 0.01 * v;
        let speeds: Vec<f64> = (-6..=6).map(|k| v + k as f64 * step).collect();
        let acc: Vec<f64> = speeds.iter().map(|&c| peak_acc(c)).collect::<Result<_, _>>()?;
        let best = acc
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(0, |x| x.0);
        out.push(check(
            &format!("fem.row_of_forces_resonance_{i}"),
            &format!("speed of the peak of max midspan acceleration, 10 forces 18.7 m apart, ζ = 2 %, near V = f1 d / {i} ({:.1} m/s), steps of 1 %", v),
            "V_{1,i} = f1 d / i (paper Eq. 19; Frýba 2001)",
            speeds[best],
            v,
            "m/s",
            Measure::Absolute,
            step * 1.01,
            "within one speed step of the sweep",
        ));
    }
    // Cancellation: one force leaves (almost) no free vibration at v = 2 f1 L / (2k − 1).
    let free_amplitude = |c: f64| -> Result<f64, NotRun> {
        let t_on = SPAN / c;
        Ok(
            passage(n, &[(0.0, 100e3)], c, None, t_on + 2.0 / f1, (1.0 / f1) / 200.0)?
                .iter()
                .filter(|h| h.0 > t_on)
                .fold(0.0, |m, h| nan_max(m, h.1.abs())),
        )
    };
    let v2 = reference::cancellation_speed(f1, SPAN, 2);
    let at = free_amplitude(v2)?;
    let around = nan_min(free_amplitude(0.8 * v2)?, free_amplitude(1.25 * v2)?);
    out.push(check(
        "fem.cancellation_speed",
        &format!("free-vibration amplitude after one force at v = 2 f1 L / 3 ({v2:.1} m/s), relative to the smaller one at 0.8 v and 1.25 v"),
        "cancellation of the free vibration of mode 1 (references.md §3)",
        at / around,
        0.0,
        "",
        Measure::Absolute,
        0.1,
        "mode 1 cancels exactly; the small rest is mode 3 (amplitude ~ (f1/f3)² of mode 1)",
    ));
    Ok(())
}

const RAYLEIGH: &[&str] = &[
    "fem.rayleigh_coefficients",
    "fem.rayleigh_modal_damping",
    "fem.rayleigh_exact_at_mode_4",
];

fn rayleigh(out: &mut Vec<Check>) -> Result<(), NotRun> {
    let (model, _) = simply_supported(16, SPAN, EI, MASS);
    let sys = assemble(&model).step("assembly")?;
    let modes = dense_modes(sys.k.as_ref(), sys.m.as_ref(), 6).step("the modes")?;
    let (wi, wj) = (modes.omega[0], modes.omega[3]);
    let r = Rayleigh::from_two_modes(0.02, wi, 0.02, wj);
    let (a0, a1) = reference::rayleigh_coefficients(0.02, wi, 0.02, wj);
    out.push(check(
        "fem.rayleigh_coefficients",
        &format!(
            "α0 = {:.4} 1/s and α1 = {:.4e} s from ζ = 2 % at modes 1 and 4",
            r.alpha0, r.alpha1
        ),
        "paper Eq. 5, α0 = 2ζω_iω_j/(ω_i+ω_j), α1 = 2ζ/(ω_i+ω_j)",
        (r.alpha0 - a0).abs() / a0 + (r.alpha1 - a1).abs() / a1,
        0.0,
        "",
        Measure::Absolute,
        1e-14,
        "the same formula evaluated twice, round-off",
    ));
    // Damping of each mode from the complex eigenvalues of the damped system (state space).
    let c = r.matrix(sys.m.as_ref(), sys.k.as_ref(), sys.c.as_ref());
    let n = sys.dofs.len();
    let minv = sys.m.as_ref().partial_piv_lu().inverse();
    let mk = &minv * &sys.k;
    let mc = &minv * &c;
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(i == j - n)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    });
    let eigs = a.eigenvalues().step("the eigenvalues of the state matrix")?;
    let mut zetas: Vec<(f64, f64)> = eigs
        .iter()
        .filter(|l| l.im > 0.0)
        .map(|l| {
            let w = (l.re * l.re + l.im * l.im).sqrt();
            (w, -l.re / w)
        })
        .collect();
    zetas.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut worst = 0.0f64;
    for &(w, z) in zetas.iter().take(6) {
        worst = nan_max(worst, (z - reference::rayleigh_zeta(a0, a1, w)).abs());
    }
    // A backward-stable eigensolver moves each eigenvalue by about ε‖A‖; ζ = −Re λ/|λ| of the
    // lowest mode moves by that over |λ_1|. Ten times that is the tolerance.
    let norm_a = a.norm_l2();
    let lambda1 = zetas.first().map_or(1.0, |x| x.0);
    let tolerance = 10.0 * f64::EPSILON * norm_a / lambda1;
    let mut plot = Plot::new(
        "Rayleigh damping of the beam: ζ = 2 % at modes 1 and 4",
        "frequency (Hz)",
        "damping ratio ζ (%)",
    );
    let tau = std::f64::consts::TAU;
    let top = zetas.iter().take(6).next_back().map_or(1.0, |x| x.0);
    let curve: Vec<f64> = (1..=200).map(|i| top * 1.1 * i as f64 / 200.0).collect();
    plot.series.push(Series {
        label: "hst, complex eigenvalues of the damped beam".into(),
        x: zetas.iter().take(6).map(|x| x.0 / tau).collect(),
        y: zetas.iter().take(6).map(|x| 100.0 * x.1).collect(),
        style: Style::Points,
    });
    plot.series.push(Series {
        label: "ζ(ω) = α0/(2ω) + α1ω/2 (paper Eq. 4)".into(),
        x: curve.iter().map(|w| w / tau).collect(),
        y: curve
            .iter()
            .map(|&w| 100.0 * reference::rayleigh_zeta(a0, a1, w))
            .collect(),
        style: Style::Dashed,
    });
    plot.y_range = Some((0.0, 10.0));
    plot.hlines.push((2.0, "the target, 2 %".into()));
    out.push(check(
        "fem.rayleigh_modal_damping",
        "damping ratio of the 6 lowest modes from the complex eigenvalues of the damped beam (worst absolute difference)",
        "ζ(ω) = α0/(2ω) + α1ω/2 (paper Eq. 4): Rayleigh damping leaves the modes uncoupled",
        worst,
        0.0,
        "",
        Measure::Absolute,
        tolerance,
        "10 ε ‖A‖ / |λ_1|: the eigenvalue perturbation of a backward-stable solver on the 2n state matrix",
    ).with_plot(plot));
    let z4 = zetas.get(3).map_or(f64::NAN, |x| x.1);
    out.push(check(
        "fem.rayleigh_exact_at_mode_4",
        "damping ratio of mode 4 from the complex eigenvalues",
        "ζ = 2 % exactly at the two chosen modes",
        z4,
        0.02,
        "",
        Measure::Absolute,
        tolerance,
        "10 ε ‖A‖ / |λ_1|, as above",
    ));
    Ok(())
}

const NEWMARK: &[&str] = &["fem.newmark_order_sdof", "fem.newmark_order_beam", "fem.newmark_energy"];

fn newmark(out: &mut Vec<Check>) -> Result<(), NotRun> {
    // A single DOF, m = 1, k = (2π)², free vibration from u = 1: exact cos(2πt), compared at
    // t = 1.25 T where the phase error shows linearly (at t = T it would show squared).
    let error_at = |dt: f64| -> f64 {
        let k = Mat::<f64>::from_fn(1, 1, |_, _| TWO_PI * TWO_PI);
        let m = Mat::<f64>::from_fn(1, 1, |_, _| 1.0);
        let c = Mat::<f64>::zeros(1, 1);
        let f = Col::<f64>::zeros(1);
        let Ok(mut nm) = Newmark::new(
            k.as_ref(),
            m.as_ref(),
            c.as_ref(),
            dt,
            NewmarkParams::default(),
            Col::from_fn(1, |_| 1.0),
            Col::zeros(1),
            &f,
            Par::Seq,
        ) else {
            return f64::NAN;
        };
        let steps = (1.25 / dt).round() as usize;
        for _ in 0..steps {
            nm.step(&f);
        }
        (nm.u[0] - (TWO_PI * nm.time).cos()).abs()
    };
    let (e1, e2, e3) = (error_at(0.01), error_at(0.005), error_at(0.0025));
    let order = ((e1 / e2).log2() + (e2 / e3).log2()) / 2.0;
    let plot = convergence_plot(
        "Newmark, one degree of freedom: displacement error at 1.25 periods",
        "time step Δt (s)",
        "|u − cos 2πt|",
        &[0.01, 0.005, 0.0025],
        &[e1, e2, e3],
        2.0,
        "Δt² (second order)",
    );
    out.push(check(
        "fem.newmark_order_sdof",
        &format!("observed order of the displacement error at 1.25 periods, Δt = T/100, T/200, T/400 (errors {e1:.2e}, {e2:.2e}, {e3:.2e})"),
        "average acceleration is second order (Newmark 1959; Hughes, The FEM, §9.1)",
        order,
        2.0,
        "",
        Measure::Absolute,
        0.05,
        "asymptotic range: the ratio is 4 to within 2 %",
    ).with_plot(plot));
    // The beam: free vibration from a mix of its modes 1 and 3 (1 mm and 0.3 mm at their
    // peaks), against modal superposition of the same discrete system, exact in time.
    let (model, nodes) = simply_supported(16, SPAN, EI, MASS);
    let sys = assemble(&model).step("assembly")?;
    let line = BeamLine::new(&model, &sys.dofs, &nodes).step("the beam line")?;
    let n = sys.dofs.len();
    let modes = dense_modes(sys.k.as_ref(), sys.m.as_ref(), 3).step("the modes")?;
    let scale1 = 1e-3 / line.displacement(SPAN / 2.0, &modes.shapes.col(0).to_owned());
    let scale3 = 0.3e-3 / line.displacement(SPAN / 2.0, &modes.shapes.col(2).to_owned());
    let u0 = Col::<f64>::from_fn(n, |i| scale1 * modes.shapes[(i, 0)] + scale3 * modes.shapes[(i, 2)]);
    let t_end = 0.1;
    // Midspan deflection of the exact solution at time t.
    let mid1 = line.displacement(SPAN / 2.0, &Col::<f64>::from_fn(n, |i| scale1 * modes.shapes[(i, 0)]));
    let mid3 = line.displacement(SPAN / 2.0, &Col::<f64>::from_fn(n, |i| scale3 * modes.shapes[(i, 2)]));
    let exact_mid = |t: f64| mid1 * (modes.omega[0] * t).cos() + mid3 * (modes.omega[2] * t).cos();
    let zero = Col::<f64>::zeros(n);
    // The largest error over the history, relative to the initial midspan deflection.
    let err = |dt: f64| -> f64 {
        let Ok(mut nm) = Newmark::new(
            sys.k.as_ref(),
            sys.m.as_ref(),
            sys.c.as_ref(),
            dt,
            NewmarkParams::default(),
            u0.clone(),
            Col::zeros(n),
            &zero,
            Par::Seq,
        ) else {
            return f64::NAN;
        };
        let mut worst = 0.0f64;
        for _ in 0..(t_end / dt).round() as usize {
            nm.step(&zero);
            worst = nan_max(worst, (line.displacement(SPAN / 2.0, &nm.u) - exact_mid(nm.time)).abs());
        }
        worst / (mid1 + mid3).abs()
    };
    let t3 = TWO_PI / modes.omega[2];
    let (b1, b2, b3) = (err(t3 / 200.0), err(t3 / 400.0), err(t3 / 800.0));
    let order = ((b1 / b2).log2() + (b2 / b3).log2()) / 2.0;
    let plot = convergence_plot(
        "Newmark, beam in free vibration in modes 1 and 3: largest midspan error over 0.1 s",
        "time step Δt (s)",
        "largest |w − w_exact| / w(0)",
        &[t3 / 200.0, t3 / 400.0, t3 / 800.0],
        &[b1, b2, b3],
        2.0,
        "Δt² (second order)",
    );
    out.push(check(
        "fem.newmark_order_beam",
        &format!("observed order on the 16-element beam in free vibration in modes 1 and 3, largest midspan error over 0.1 s, Δt = T3/200, /400, /800 (errors {b1:.2e}, {b2:.2e}, {b3:.2e})"),
        "modal superposition of the same discrete system, exact in time",
        order,
        2.0,
        "",
        Measure::Absolute,
        0.1,
        "asymptotic range: at 200 steps or more per period of the faster mode the ratio is 4 within 7 %",
    ).with_plot(plot));
    // Energy: undamped free vibration conserves ½vᵀMv + ½uᵀKu exactly (average acceleration).
    let energy = |u: &Col<f64>, v: &Col<f64>| -> f64 {
        let ku = &sys.k * u;
        let mv = &sys.m * v;
        0.5 * (u.transpose() * &ku + v.transpose() * &mv)
    };
    let e0 = energy(&u0, &Col::zeros(n));
    let drift = Newmark::new(
        sys.k.as_ref(),
        sys.m.as_ref(),
        sys.c.as_ref(),
        1e-3,
        NewmarkParams::default(),
        u0.clone(),
        Col::zeros(n),
        &zero,
        Par::Seq,
    )
    .map(|mut nm| {
        let mut worst = 0.0f64;
        for _ in 0..2000 {
            nm.step(&zero);
            worst = nan_max(worst, (energy(&nm.u, &nm.v) - e0).abs() / e0);
        }
        worst
    })
    .unwrap_or(f64::NAN);
    out.push(check(
        "fem.newmark_energy",
        "largest relative change of the energy over 2000 undamped free steps of the beam",
        "average acceleration conserves the energy of a linear undamped system exactly",
        drift,
        0.0,
        "",
        Measure::Absolute,
        1e-10,
        "round-off accumulating over 2000 steps",
    ));
    Ok(())
}

const WINKLER: &str = "fem.winkler_moving_load";

fn winkler(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    // A rail (UIC60) on a continuous foundation of 50 MN/m², damped; the load moves at half the
    // critical speed. Springs and dashpots at the nodes (h k, h c) stand for the foundation.
    let (ei, m, kf, cf) = (6.45e6, 60.3, 5e7, 5e4);
    let wb = WinklerBeam {
        ei,
        mass_per_length: m,
        foundation: kf,
        damping: cf,
    };
    let v = 0.5 * wb.critical_speed();
    let h: f64 = if settings.quick { 0.1 } else { 0.05 };
    let length: f64 = 40.0;
    let n = (length / h).round() as usize;
    let (mut model, nodes) = beam_line(n, 0.0, h, ei, m);
    for (i, &nd) in nodes.iter().enumerate() {
        let w = if i == 0 || i == n { 0.5 } else { 1.0 };
        model.springs.push(Spring {
            a: (nd, 2),
            b: None,
            k: w * h * kf,
            c: w * h * cf,
        });
    }
    let sys = assemble(&model).step("assembly")?;
    let line = BeamLine::new(&model, &sys.dofs, &nodes).step("the beam line")?;
    let p = 100e3;
    let x0 = 8.0;
    let size = sys.dofs.len();
    let mut f = Col::<f64>::zeros(size);
    line.add_force(x0, -p, &mut f);
    // Start from the static deflection, so the transient is only the static-to-moving difference.
    let u0 = sys.k.as_ref().partial_piv_lu().solve(&f);
    let dt = h / v / 4.0;
    let mut nm = Newmark::new(
        sys.k.as_ref(),
        sys.m.as_ref(),
        sys.c.as_ref(),
        dt,
        NewmarkParams::default(),
        u0,
        Col::zeros(size),
        &f,
        Par::Seq,
    )
    .step("the Newmark integrator")?;
    let travel = 22.0;
    let steps = (travel / v / dt).round() as usize;
    for s in 1..=steps {
        f.fill(0.0);
        line.add_force(x0 + v * s as f64 * dt, -p, &mut f);
        nm.step(&f);
    }
    let x_load = x0 + v * nm.time;
    let mut worst = 0.0f64;
    let peak = wb.static_deflection(p, 0.0);
    for k in -40..=40 {
        let xi = k as f64 * 0.1;
        let w = -line.displacement(x_load + xi, &nm.u);
        worst = nan_max(worst, (w - wb.moving(p, v, xi)).abs() / peak);
    }
    out.push(check(
        WINKLER,
        &format!("deflection of a damped rail on a Winkler foundation, load at v = v_cr/2 = {v:.0} m/s, ξ in [−4, 4] m after 22 m of travel, elements of {h} m"),
        "steady state by the inverse Fourier transform of P/(EIκ⁴ − mv²κ² + k − icvκ) (references.md §3)",
        worst,
        0.0,
        "",
        Measure::Absolute,
        0.02,
        "relative to the static peak Pβ/2k: the lumped foundation (O(h²)), Δt = h/4v and the decayed start-up transient",
    ));
    Ok(())
}

const SUBSPACE: &str = "fem.subspace_iteration";

fn partial_eigen(out: &mut Vec<Check>) -> Result<(), NotRun> {
    // The lowest modes of a 200-element beam by subspace iteration against the dense solver.
    let (model, _) = simply_supported(200, SPAN, EI, MASS);
    let sys = assemble(&model).step("assembly")?;
    let dense = frequencies(&sys, 10)?;
    let (m, iterations) =
        lowest_modes(sys.k.as_ref(), sys.m.as_ref(), 10, SubspaceSettings::default()).step("the subspace iteration")?;
    let f = m.frequencies();
    if f.len() != dense.len() {
        return Err(NotRun(format!(
            "the subspace iteration gave {} frequencies, the dense solver {}",
            f.len(),
            dense.len()
        )));
    }
    let worst = f.iter().zip(&dense).map(|(a, b)| (a - b).abs() / b).fold(0.0, nan_max);
    out.push(check(
        SUBSPACE,
        &format!("10 lowest frequencies of a 200-element beam (400 DOFs) by shift-invert subspace iteration ({iterations} iterations)"),
        "the dense Cholesky-reduction solver on the same matrices (a second method)",
        worst,
        0.0,
        "",
        Measure::Absolute,
        1e-9,
        "the iteration stops at a 1e-10 relative change of ω²; both solvers are accurate to round-off relative to the lowest modes",
    ));
    Ok(())
}

const MOVING_MASS: &str = "fem.moving_mass_at_rest";

fn moving_mass(out: &mut Vec<Check>) -> Result<(), NotRun> {
    // A 2 t mass with its weight standing at midspan (a node), suddenly loaded: the Woodbury
    // moving-mass step against a model with the same mass lumped on the node.
    let (mass, g) = (2000.0, 9.81);
    let (model, nodes) = simply_supported(16, SPAN, EI, MASS);
    let mid = nodes[8];
    let mut lumped = model.clone();
    lumped.masses.push(PointMass { at: (mid, 2), mass });
    let sys = assemble(&model).step("assembly")?;
    let sys_l = assemble(&lumped).step("assembly with the lumped mass")?;
    let line = BeamLine::new(&model, &sys.dofs, &nodes).step("the beam line")?;
    let n = sys.dofs.len();
    let mut f = Col::<f64>::zeros(n);
    line.add_force(SPAN / 2.0, -mass * g, &mut f);
    let mut weights = Vec::new();
    line.weights(SPAN / 2.0, &mut weights);
    let masses = [MassAt { mass, weights }];
    let dt = 1e-3;
    let zero = Col::<f64>::zeros(n);
    // Both start at rest with the load on: the moving-mass run gets its initial acceleration
    // from the beam alone, the lumped one from beam + mass, so start both from the static state.
    let u_static = sys.k.as_ref().partial_piv_lu().solve(&f);
    let mut a = Newmark::new(
        sys.k.as_ref(),
        sys.m.as_ref(),
        sys.c.as_ref(),
        dt,
        NewmarkParams::default(),
        u_static.clone(),
        zero.clone(),
        &f,
        Par::Seq,
    )
    .step("the Newmark integrator")?;
    let mut b = Newmark::new(
        sys_l.k.as_ref(),
        sys_l.m.as_ref(),
        sys_l.c.as_ref(),
        dt,
        NewmarkParams::default(),
        u_static,
        zero.clone(),
        &f,
        Par::Seq,
    )
    .step("the Newmark integrator with the lumped mass")?;
    // Then a sudden extra downward force of 10 kN at midspan sets both vibrating.
    let mut f2 = f.clone();
    line.add_force(SPAN / 2.0, -1e4, &mut f2);
    let mut z = MassWorkspace::default();
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for _ in 0..500 {
        a.step_with_masses(&f2, &masses, &mut z);
        b.step(&f2);
        let (wa, wb) = (line.displacement(SPAN / 2.0, &a.u), line.displacement(SPAN / 2.0, &b.u));
        worst = nan_max(worst, (wa - wb).abs());
        scale = nan_max(scale, wb.abs());
    }
    out.push(check(
        MOVING_MASS,
        "a mass standing at a node, integrated as a moving mass (Woodbury on the stored factor), against the same mass lumped on the node, 500 steps",
        "the lumped-mass model, factorised directly (a second method)",
        worst / scale,
        0.0,
        "",
        Measure::Absolute,
        1e-10,
        "the same equations solved two ways: round-off of the capacitance solve",
    ));
    Ok(())
}

/// A deck-like slab of concrete, 12 × 7 × 1 m in `nx × ny × nz` hexahedra, clamped at both ends.
fn clamped_slab(nx: usize, ny: usize, nz: usize) -> (Model, impl Fn(usize, usize, usize) -> usize) {
    let (mut model, id) = solid_box(nx, ny, nz, [12.0, 7.0, 1.0], 3.1e10, 0.2, 2500.0);
    for k in 0..=nz {
        for j in 0..=ny {
            model.fix_node(id(0, j, k));
            model.fix_node(id(nx, j, k));
        }
    }
    (model, id)
}

/// Hager's estimate of ‖A⁻¹‖₁ for a symmetric A from its factor (Higham, *Accuracy and
/// Stability of Numerical Algorithms*, Alg. 15.1): a lower bound, exact in most cases.
fn inverse_norm_1(factor: &SparseFactor) -> f64 {
    let n = factor.dim();
    let mut x = Col::<f64>::from_fn(n, |_| 1.0 / n as f64);
    let mut estimate = 0.0;
    for _ in 0..5 {
        let mut y = x.clone();
        factor.solve_col_in_place(&mut y);
        estimate = (0..n).map(|i| y[i].abs()).sum::<f64>();
        let mut z = Col::<f64>::from_fn(n, |i| if y[i] >= 0.0 { 1.0 } else { -1.0 });
        factor.solve_col_in_place(&mut z);
        let (j, zmax) = (0..n)
            .map(|i| (i, z[i].abs()))
            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        let ztx: f64 = (0..n).map(|i| z[i] * x[i]).sum();
        if zmax <= ztx {
            break;
        }
        x = Col::zeros(n);
        x[j] = 1.0;
    }
    estimate
}

/// ‖A‖₁, the largest column sum of |a_ij|.
fn norm_1(a: &SparseMatrix) -> f64 {
    (0..a.ncols())
        .map(|j| a.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, nan_max)
}

const SPARSE: &[&str] = &["fem.sparse_modes_match_dense", "fem.sparse_newmark_matches_dense"];

fn sparse_path(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    // Modes: the 12 lowest of the slab, sparse block Lanczos against the dense subspace iteration.
    let (nx, ny, nz) = if settings.quick { (24, 6, 4) } else { (40, 8, 4) };
    let (model, _) = clamped_slab(nx, ny, nz);
    let dense = assemble(&model).step("dense assembly")?;
    let sparse = assemble_sparse(&model).step("sparse assembly")?;
    let n = sparse.dofs.len();
    let count = 12;
    let reference = lowest_modes(dense.k.as_ref(), dense.m.as_ref(), count, SubspaceSettings::default()).ok();
    drop(dense);
    let computed = lowest_modes_sparse(&sparse.k, &sparse.m, count, SubspaceSettings::default()).ok();
    let (mut worst_f, mut worst_mac) = (f64::NAN, f64::NAN);
    let (mut iterations, mut solves) = (0, 0);
    if let (Some((r, it_r)), Some((c, it_c))) = (&reference, &computed) {
        (iterations, solves) = (*it_r, *it_c);
        worst_f = (0..count)
            .map(|j| (c.omega[j] - r.omega[j]).abs() / r.omega[j])
            .fold(0.0, nan_max);
        // MAC against M: (φᵀ M ψ)² / (φᵀ M φ · ψᵀ M ψ).
        let mut mr = vec![0.0; n];
        worst_mac = 0.0;
        for j in 0..count {
            let (phi, psi): (Vec<f64>, Vec<f64>) = (0..n).map(|i| (c.shapes[(i, j)], r.shapes[(i, j)])).unzip();
            sparse_mul(&sparse.m, &psi, &mut mr);
            let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            let mut mc = vec![0.0; n];
            sparse_mul(&sparse.m, &phi, &mut mc);
            let mac = dot(&phi, &mr).powi(2) / (dot(&phi, &mc) * dot(&psi, &mr));
            worst_mac = nan_max(worst_mac, 1.0 - mac);
        }
    }
    out.push(check(
        "fem.sparse_modes_match_dense",
        &format!(
            "{count} lowest frequencies of a {nx}×{ny}×{nz} hexahedron slab ({n} DOFs) by sparse shift-invert block Lanczos ({solves} block solves; shapes: worst 1 − MAC {worst_mac:.1e})"
        ),
        &format!(
            "the dense shift-invert subspace iteration `lowest_modes` on the same matrices in faer::Mat ({iterations} iterations): a second method"
        ),
        worst_f,
        0.0,
        "",
        Measure::Absolute,
        1e-9,
        "both stop at a 1e-10 relative change of ω²; the subspace iteration converges linearly, so its remaining error can be several times its last change (×9 at a convergence ratio of 0.9); stopped at 1e-14 the two agree to 5e-13 (round-off), and the Lanczos result is within 5e-13 of the dense Cholesky reduction already at 1e-10",
    ));

    // Newmark: the slab with Rayleigh damping (2 % at 30 and 120 Hz) under a half-sine pulse of
    // 100 kN at the centre of its top face.
    let (nx, ny, nz) = if settings.quick { (16, 4, 4) } else { (24, 6, 4) };
    let (model, id) = clamped_slab(nx, ny, nz);
    let dense = assemble(&model).step("dense assembly")?;
    let sparse = assemble_sparse(&model).step("sparse assembly")?;
    let n = sparse.dofs.len();
    let centre = sparse
        .dofs
        .index((id(nx / 2, ny / 2, nz), 2))
        .ok()
        .flatten()
        .step("the slab's centre DOF")?;
    let r = Rayleigh::from_two_modes(0.02, TWO_PI * 30.0, 0.02, TWO_PI * 120.0);
    let c_dense = r.matrix(dense.m.as_ref(), dense.k.as_ref(), dense.c.as_ref());
    let c_sparse = rayleigh_sparse(&r, &sparse.m, &sparse.k, &sparse.c);
    let (dt, steps, pulse) = (2.5e-4, 200, 5e-3);
    let force = |t: f64, f: &mut Col<f64>| {
        f.fill(0.0);
        if t < pulse {
            f[centre] = -1e5 * (std::f64::consts::PI * t / pulse).sin();
        }
    };
    let mut f = Col::<f64>::zeros(n);
    force(0.0, &mut f);
    let zero = Col::<f64>::zeros(n);
    let dense_nm = Newmark::new(
        dense.k.as_ref(),
        dense.m.as_ref(),
        c_dense.as_ref(),
        dt,
        NewmarkParams::default(),
        zero.clone(),
        zero.clone(),
        &f,
        Par::Seq,
    );
    let sparse_nm = SparseNewmark::new(
        &sparse.k,
        &sparse.m,
        &c_sparse,
        dt,
        NewmarkParams::default(),
        zero.clone(),
        zero.clone(),
        &f,
    );
    let (worst, bound) = match (dense_nm, sparse_nm) {
        (Ok(mut a), Ok(mut b)) => {
            let (mut worst, mut scale) = (0.0f64, 0.0f64);
            for s in 1..=steps {
                force(s as f64 * dt, &mut f);
                a.step(&f);
                b.step(&f);
                for i in 0..n {
                    worst = nan_max(worst, (b.u[i] - a.u[i]).abs());
                    scale = nan_max(scale, a.u[i].abs());
                }
            }
            // Round-off: each step's two solves of K̂ differ by up to ε κ(K̂) (backward stable,
            // different orderings); the scheme does not amplify (|eigenvalues| ≤ 1), so the
            // differences add up over the steps.
            let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
            let khat = combine(&[(1.0, &sparse.k), (a0, &sparse.m), (a1, &c_sparse)]);
            let kappa = SparseFactor::new(&khat).map_or(f64::NAN, |fac| norm_1(&khat) * inverse_norm_1(&fac));
            (worst / scale, steps as f64 * f64::EPSILON * kappa)
        }
        _ => (f64::NAN, 0.0),
    };
    out.push(check(
        "fem.sparse_newmark_matches_dense",
        &format!(
            "displacements of a {nx}×{ny}×{nz} hexahedron slab ({n} DOFs, Rayleigh damping) under a 5 ms half-sine pulse, {steps} Newmark steps of {dt} s on sparse matrices (largest difference over all DOFs and steps, relative to the largest displacement)"
        ),
        "the dense Newmark integrator on faer::Mat (dense Cholesky of K̂): the same scheme, a second implementation",
        worst,
        0.0,
        "",
        Measure::Absolute,
        bound,
        &format!("N ε κ₁(K̂) = {steps} · ε · {:.2e}: the solves' round-off (κ₁ by Hager's estimate) added over the steps", bound / (steps as f64 * f64::EPSILON)),
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A history that came out NaN is an error of NaN, and its check fails (`f64::max` gave 0
    /// for an all-NaN history, and the largest finite difference for a partly NaN one).
    #[test]
    fn a_check_from_a_nan_history_fails() {
        let reference = [0.0, 1.0, -2.0];
        assert_eq!(history_error(&[0.0, 1.5, -2.0], &reference), 0.25);
        for computed in [[f64::NAN; 3], [0.0, 1.0, f64::NAN]] {
            let e = history_error(&computed, &reference);
            assert!(e.is_nan(), "{e}");
            assert!(!check("fem.a", "", "", e, 0.0, "", Measure::Absolute, 1e-3, "").passed);
        }
        assert!(history_error(&[0.0, 1.0, -2.0], &[0.0, f64::NAN, 1.0]).is_nan());
    }

    /// A solver that gives fewer frequencies than asked is a step that failed, not an empty list
    /// whose largest error is 0.
    #[test]
    fn too_few_frequencies_is_a_failed_step() {
        let (model, _) = simply_supported(2, SPAN, EI, MASS);
        let sys = assemble(&model).unwrap();
        let dofs = sys.dofs.len();
        assert_eq!(frequencies(&sys, 2).map(|f| f.len()), Ok(2));
        let e = frequencies(&sys, dofs + 5);
        assert!(e.is_err(), "{e:?}");
    }
}
