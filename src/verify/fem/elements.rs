//! The FE elements' own checks: beam frequencies and their convergence, a solid beam, the
//! solid patch test, and the partial eigensolver.

use faer::Col;
use faer::linalg::solvers::Solve;

use super::{EI, MASS, SPAN, TWO_PI, convergence_plot, frequencies, simply_supported};
use crate::fem::assembly::assemble;
use crate::fem::mesh::{Solid, add_box};
use crate::fem::model::{Model, Spring};
use crate::fem::modes::{SubspaceSettings, lowest_modes};
use crate::verify::reference::{self, SimplySupportedBeam};
use crate::verify::{Check, Measure, NotRun, Settings, Step, check, nan_max};

pub(super) const BEAM_FREQUENCIES: &[&str] = &[
    "fem.ss_beam_frequency_1",
    "fem.ss_beam_frequency_2",
    "fem.ss_beam_frequency_3",
    "fem.ss_beam_frequency_4",
    "fem.ss_beam_frequency_5",
    "fem.ss_beam_convergence_order",
];

pub(super) fn beam_frequencies(out: &mut Vec<Check>) -> Result<(), NotRun> {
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
pub(super) fn solid_box(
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

pub(super) const SOLID_BEAM: &str = "fem.solid_beam_frequency";
pub(super) const PATCH_TEST: &str = "fem.solid_patch_test";

pub(super) fn solid_beam(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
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

pub(super) fn patch_test(out: &mut Vec<Check>) -> Result<(), NotRun> {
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

pub(super) const SUBSPACE: &str = "fem.subspace_iteration";

pub(super) fn partial_eigen(out: &mut Vec<Check>) -> Result<(), NotRun> {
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
