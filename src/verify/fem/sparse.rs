//! The sparse path against the dense one: modes and Newmark histories, on a clamped slab
//! of hexahedra.

use faer::{Col, Par};

use super::TWO_PI;
use super::elements::solid_box;
use crate::fem::assembly::assemble;
use crate::fem::damping::Rayleigh;
use crate::fem::model::Model;
use crate::fem::modes::{SubspaceSettings, lowest_modes};
use crate::fem::newmark::{Newmark, NewmarkParams};
use crate::fem::sparse::{
    SparseFactor, SparseMatrix, SparseNewmark, assemble_sparse, combine, lowest_modes_sparse, rayleigh_sparse,
    sparse_mul,
};
use crate::verify::{Check, Measure, NotRun, Settings, Step, check, nan_max};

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

pub(super) const SPARSE: &[&str] = &["fem.sparse_modes_match_dense", "fem.sparse_newmark_matches_dense"];

pub(super) fn sparse_path(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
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
