//! The lowest modes by shift-invert block Lanczos on the sparse factor of K − σM.

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

use super::{SparseFactor, SparseMatrix, combine, sparse_mul_mat};
use crate::fem::model::FemError;
use crate::fem::modes::{Modes, SubspaceSettings, dense_modes};

/// A seeded pseudorandom number in [−½, ½) (splitmix64): starting and replacement vectors that
/// are the same on every run.
fn pseudorandom(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

/// Block size and basis capacity of the Krylov search with the guard block p in a problem of
/// order n (p < n): blocks of ⌈p/2⌉ vectors, at most 12 (the solve's cost per vector is lowest
/// with many right-hand sides, but each block adds a step's worth of vectors), and room for
/// 2p + 4 blocks. On solid boxes of 11 k and 21 k DOFs with 20-60 modes, blocks of 6 to 19
/// and rooms of 3 to 6 blocks change the time by less than ±20 %.
fn krylov_shape(p: usize, n: usize) -> (usize, usize) {
    let block = p.div_ceil(2).clamp(1, 12).min(n - p);
    let capacity = (2 * p + 4 * block).min(n);
    (block, capacity)
}

/// The `count` lowest modes of K φ = ω² M φ (M-normalised, lowest first) and the number of
/// block solves taken, by shift-invert block Lanczos on the sparse factor of K − σM.
///
/// The algorithm is the dense `lowest_modes` accelerated:
/// - the same shift σ (`settings.shift`, below the lowest ω²), factor of K − σM and guard block
///   p = min(2q, q + 8): the Rayleigh-Ritz keeps p vectors so the q wanted ones converge at the
///   rate of the (p+1)-th;
/// - the same starting vectors (Bathe: the diagonal of M, unit vectors at the largest
///   m_ii/k_ii), the last one replaced by a seeded pseudorandom vector that has a component
///   along every mode;
/// - the search space is the block Krylov space of T = (K − σM)⁻¹M: each step solves for one
///   block of b = min(⌈p/2⌉, 12) vectors, M-orthogonalises it against the whole basis (two
///   passes of block classical Gram-Schmidt) and appends it; a full basis (2p + 4b vectors)
///   is first compressed to its p best Ritz vectors (thick restart: the block was
///   orthogonalised against the whole basis before, so the Ritz vectors' images stay in the
///   new basis and the Krylov structure survives);
/// - the Rayleigh-Ritz step is the dense `dense_modes` on H = VᵀM T V (computed from the
///   solves, VᵀM W with W = T V, never with a product by K, as the dense iteration's Yᵀ M X)
///   and G = VᵀMV: θ = 1/(ω² − σ). A product by K would cancel: for a low mode |K||φ| can be
///   up to ω²_max/ω² times Kφ, and the lowest frequencies would lose that many ulps;
/// - converged when every wanted ω² − σ changes by less than `settings.tolerance` (relative)
///   between two steps (the dense iteration's test) *and* every wanted pair has a residual
///   ‖Kφ − ω²Mφ‖ / ‖Kφ‖ below √tolerance (the eigenvalue error is of the order of the squared
///   residual) or below the round-off floor 10³ε‖K‖∞‖φ‖/‖Kφ‖ of the residual itself. The
///   residual test catches a basis whose Ritz values have stalled on vectors that are not
///   eigenvectors (it found a broken restart while this was written).
///
/// `settings.max_iterations` bounds the number of block solves. For n ≤ 64 or p = n the dense
/// `dense_modes` is used (0 solves). The factorisation, solves and dense products run on one
/// thread (`Par::Seq`): faer's parallel solves and products with one column split their sums by
/// the number of threads, and the modes would change in the last bits with it (ARCHITECTURE
/// "Bit-identical on any thread count"); the factorisation is a small part of the work.
pub fn lowest_modes_sparse(
    k: &SparseMatrix,
    m: &SparseMatrix,
    count: usize,
    settings: SubspaceSettings,
) -> Result<(Modes, usize), FemError> {
    let n = k.nrows();
    let q = count.min(n);
    let p = (2 * q).min(q + 8).min(n);
    if p == n || n <= 64 {
        return dense_modes(k.to_dense().as_ref(), m.to_dense().as_ref(), q).map(|modes| (modes, 0));
    }
    let (block, capacity) = krylov_shape(p, n);
    block_lanczos(k, m, q, p, block, capacity, settings)
}

/// The Krylov search of [`lowest_modes_sparse`] with an explicit block size and capacity
/// (q ≤ p < capacity ≤ n, block ≤ capacity − p).
fn block_lanczos(
    k: &SparseMatrix,
    m: &SparseMatrix,
    q: usize,
    p: usize,
    block: usize,
    capacity: usize,
    settings: SubspaceSettings,
) -> Result<(Modes, usize), FemError> {
    let n = k.nrows();
    if q == 0 {
        return Ok((
            Modes {
                omega: Vec::new(),
                shapes: Mat::zeros(n, 0),
            },
            0,
        ));
    }
    let par = Par::Seq;
    let sigma = settings.shift;
    let factor = {
        let shifted = combine(&[(1.0, k), (-sigma, m)]);
        SparseFactor::with_settings(&shifted, "shifted stiffness K − σM", par)?
    };
    let diagonal = |a: &SparseMatrix, i: usize| a.get(i, i).copied().unwrap_or(0.0);
    let mut random_state = 0x5EED_u64;

    let mut basis = Basis::new(n, capacity);
    // Starting block (Bathe): the diagonal of M, unit vectors at the largest m_ii/k_ii, and a
    // pseudorandom vector last.
    let mut start = Mat::<f64>::zeros(n, block);
    let mut ratio: Vec<(f64, usize)> = (0..n)
        .map(|i| (diagonal(m, i) / diagonal(k, i).abs().max(f64::MIN_POSITIVE), i))
        .collect();
    ratio.sort_by(|a, b| b.0.total_cmp(&a.0));
    for i in 0..n {
        start[(i, 0)] = diagonal(m, i);
    }
    for j in 1..block {
        start[(ratio[j - 1].1, j)] = 1.0;
    }
    if block > 1 {
        for i in 0..n {
            start[(i, block - 1)] = pseudorandom(&mut random_state);
        }
    }
    drop(ratio);
    let (v0, mv0) = basis.orthonormalise(m, start.as_ref(), &mut random_state, par);
    if v0.ncols() == 0 {
        return Err(FemError::NotPositiveDefinite { what: "mass matrix" });
    }
    basis.push(v0.as_ref(), mv0.as_ref(), par);

    let k_norm = (0..n)
        .map(|j| k.val_of_col(j).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut shifted_old: Vec<f64> = Vec::new();
    for iteration in 1..=settings.max_iterations {
        // W = T V_last = (K − σM)⁻¹ M V_last, and its column of H = Vᵀ M W.
        let (last, size) = basis.last;
        let mut w = basis.mv.as_ref().subcols(last, size).to_owned();
        factor.solve_in_place(w.as_mut());
        basis.add_h_columns(w.as_ref(), par);
        // Rayleigh-Ritz on the whole basis.
        let ritz = basis.ritz(p)?;
        // The change is measured on ω² − σ, the eigenvalues of the shifted problem (as in the
        // dense iteration): well defined for rigid-body modes (ω² = 0) too.
        let shifted: Vec<f64> = ritz.omega.iter().map(|w| w * w).collect();
        let lambda: Vec<f64> = shifted.iter().map(|l| l + sigma).collect();
        let changed = shifted.len() < p
            || shifted_old.len() < q
            || (0..q).any(|j| ((shifted[j] - shifted_old[j]) / shifted[j]).abs() >= settings.tolerance);
        let full = basis.size == n;
        if !changed || full {
            let shapes = basis.ritz_vectors(&ritz, q, par);
            if full || residuals_small(k, m, &shapes, &lambda[..q], sigma, k_norm, settings.tolerance) {
                let omega = lambda[..q].iter().map(|l| l.max(0.0).sqrt()).collect();
                return Ok((Modes { omega, shapes }, iteration));
            }
        }
        shifted_old = shifted;
        // The next block: W orthogonalised against the whole basis (before a restart, so that
        // the kept Ritz vectors' images stay in the new basis: T Y ⊂ span(Y, W)).
        let (w, mw) = basis.orthonormalise(m, w.as_ref(), &mut random_state, par);
        if w.ncols() == 0 {
            // Nothing independent of the basis, not even random vectors: unreachable below
            // n columns (and n columns are caught above).
            return Err(FemError::NoConvergence { iterations: iteration });
        }
        if basis.size + w.ncols() > capacity {
            basis.restart(&ritz, p.min(basis.size), par);
        }
        basis.push(w.as_ref(), mw.as_ref(), par);
    }
    Err(FemError::NoConvergence {
        iterations: settings.max_iterations,
    })
}

/// For every column: ‖Kφ_j − λ_j Mφ_j‖ / s_j ≤ max(√tolerance, 10³ ε ‖K‖∞ ‖φ_j‖ / s_j) with
/// s_j = max(‖Kφ_j‖, |σ| ‖Mφ_j‖) (the |σ| term keeps the rigid-body modes of a free structure,
/// Kφ = 0, measurable). The second bound is the round-off in computing Kφ itself, so the test
/// never asks for less than the arithmetic can give.
fn residuals_small(
    k: &SparseMatrix,
    m: &SparseMatrix,
    shapes: &Mat<f64>,
    lambda: &[f64],
    sigma: f64,
    k_norm: f64,
    tolerance: f64,
) -> bool {
    let (n, q) = (shapes.nrows(), shapes.ncols());
    let mut kx = Mat::<f64>::zeros(n, q);
    let mut mx = Mat::<f64>::zeros(n, q);
    sparse_mul_mat(k, shapes.as_ref(), kx.as_mut());
    sparse_mul_mat(m, shapes.as_ref(), mx.as_mut());
    (0..q).all(|j| {
        let (kj, mj, xj) = (kx.col_as_slice(j), mx.col_as_slice(j), shapes.col_as_slice(j));
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let residual = kj
            .iter()
            .zip(mj)
            .map(|(a, b)| (a - lambda[j] * b).powi(2))
            .sum::<f64>()
            .sqrt();
        let scale = norm(kj).max(sigma.abs() * norm(mj)).max(f64::MIN_POSITIVE);
        let floor = 1e3 * f64::EPSILON * k_norm * norm(xj) / scale;
        residual / scale <= tolerance.sqrt().max(floor)
    })
}

/// The search basis V (M-orthonormal columns), M V, H = Vᵀ M T V and G = Vᵀ M V.
struct Basis {
    v: Mat<f64>,
    mv: Mat<f64>,
    h: Mat<f64>,
    g: Mat<f64>,
    /// Columns in use.
    size: usize,
    /// The last block appended (first column, columns), whose T-image is computed next.
    last: (usize, usize),
}

impl Basis {
    fn new(n: usize, capacity: usize) -> Basis {
        Basis {
            v: Mat::zeros(n, capacity),
            mv: Mat::zeros(n, capacity),
            h: Mat::zeros(capacity, capacity),
            g: Mat::zeros(capacity, capacity),
            size: 0,
            last: (0, 0),
        }
    }

    /// M-orthonormalises the columns of `w` against the basis and among themselves; returns
    /// them and their products with M. Against the basis: two passes of block classical
    /// Gram-Schmidt (products of n × size by size × b matrices); within the block: two passes
    /// of modified Gram-Schmidt. M x is computed afresh after the projections rather than
    /// updated: the projection cancels most of W = T V (all of it along converged modes), and
    /// the update M x − (M V) c would carry the absolute error of M V into a small result (the
    /// error then doubles at every step). A column that the projection cancels (its norm falls
    /// below 10⁻⁸ of what it was: it lies in the span) is replaced once by a pseudorandom
    /// vector, then dropped.
    fn orthonormalise(
        &self,
        m: &SparseMatrix,
        w: MatRef<'_, f64>,
        random_state: &mut u64,
        par: Par,
    ) -> (Mat<f64>, Mat<f64>) {
        let n = self.v.nrows();
        let b = w.ncols();
        let mut x = w.to_owned();
        let mut before: Vec<f64> = (0..b).map(|j| x.col(j).norm_l2()).collect();
        self.project_out(&mut x, par);
        let mut mx = Mat::<f64>::zeros(n, b);
        sparse_mul_mat(m, x.as_ref(), mx.as_mut());
        let mut accepted = 0;
        for j in 0..b {
            for attempt in 0..2 {
                if attempt == 1 {
                    // Replace the column by a pseudorandom one, projected like the block.
                    let mut r = Mat::<f64>::from_fn(n, 1, |_, _| pseudorandom(random_state));
                    before[j] = r.col(0).norm_l2();
                    self.project_out(&mut r, par);
                    let mut mr = Mat::<f64>::zeros(n, 1);
                    sparse_mul_mat(m, r.as_ref(), mr.as_mut());
                    x.as_mut().subcols_mut(j, 1).copy_from(&r);
                    mx.as_mut().subcols_mut(j, 1).copy_from(&mr);
                }
                // Against the columns accepted from this block (now at 0..accepted).
                for _ in 0..2 {
                    for i in 0..accepted {
                        let c = dot(mx.col_as_slice(i), x.col_as_slice(j));
                        let (xi, xj) = two_columns(&mut x, i, j);
                        xj.iter_mut().zip(xi.iter()).for_each(|(a, b)| *a -= c * b);
                        let (mi, mj) = two_columns(&mut mx, i, j);
                        mj.iter_mut().zip(mi.iter()).for_each(|(a, b)| *a -= c * b);
                    }
                }
                let norm = dot(x.col_as_slice(j), mx.col_as_slice(j)).max(0.0).sqrt();
                let independent = x.col(j).norm_l2() > 1e-8 * before[j];
                if norm.is_finite() && norm > 0.0 && independent {
                    for i in 0..n {
                        x[(i, accepted)] = x[(i, j)] / norm;
                        mx[(i, accepted)] = mx[(i, j)] / norm;
                    }
                    accepted += 1;
                    break;
                }
            }
        }
        let x = x.as_ref().subcols(0, accepted).to_owned();
        // M x afresh for the basis (the block's own updates above cancel too).
        let mut mx = Mat::<f64>::zeros(n, accepted);
        sparse_mul_mat(m, x.as_ref(), mx.as_mut());
        (x, mx)
    }

    /// x ← x − V (M V)ᵀ x, twice, V the basis.
    fn project_out(&self, x: &mut Mat<f64>, par: Par) {
        if self.size == 0 {
            return;
        }
        let v = self.v.as_ref().subcols(0, self.size);
        let mv = self.mv.as_ref().subcols(0, self.size);
        for _ in 0..2 {
            let mut c = Mat::<f64>::zeros(self.size, x.ncols());
            matmul(c.as_mut(), Accum::Replace, mv.transpose(), x.as_ref(), 1.0, par);
            matmul(x.as_mut(), Accum::Add, v, c.as_ref(), -1.0, par);
        }
    }

    /// Appends M-orthonormal columns `w` (with `mw` = M w) as the last block, and their G.
    fn push(&mut self, w: MatRef<'_, f64>, mw: MatRef<'_, f64>, par: Par) {
        let start = self.size;
        let added = w.ncols();
        let end = start + added;
        self.v.as_mut().subcols_mut(start, added).copy_from(w);
        self.mv.as_mut().subcols_mut(start, added).copy_from(mw);
        // G for the new columns, computed rather than assumed to be I.
        let mut g_new = Mat::<f64>::zeros(end, added);
        matmul(
            g_new.as_mut(),
            Accum::Replace,
            self.mv.as_ref().subcols(0, end).transpose(),
            w,
            1.0,
            par,
        );
        for c in 0..added {
            for r in 0..end {
                self.g[(r, start + c)] = g_new[(r, c)];
                self.g[(start + c, r)] = g_new[(r, c)];
            }
        }
        self.size = end;
        self.last = (start, added);
    }

    /// Sets the columns of H for the last block from its image W = T V_last: H[:, last] = Vᵀ M W
    /// (and the rows by symmetry).
    fn add_h_columns(&mut self, w: MatRef<'_, f64>, par: Par) {
        let (start, size) = self.last;
        let end = self.size;
        let mut h_new = Mat::<f64>::zeros(end, size);
        matmul(
            h_new.as_mut(),
            Accum::Replace,
            self.mv.as_ref().subcols(0, end).transpose(),
            w,
            1.0,
            par,
        );
        for c in 0..size {
            for r in 0..end {
                // Within the block, the average of the two triangles (equal in exact arithmetic).
                let value = if r >= start {
                    0.5 * (h_new[(r, c)] + h_new[(start + c, r - start)])
                } else {
                    h_new[(r, c)]
                };
                self.h[(r, start + c)] = value;
                self.h[(start + c, r)] = value;
            }
        }
    }

    /// The Ritz pairs on the basis: dense_modes(G, H, ·) solves G s = ω² H s, ω² = 1/θ = λ − σ,
    /// lowest first; its shapes are H-normalised (sᵀHs = 1), hence sᵀGs = ω².
    fn ritz(&self, p: usize) -> Result<Modes, FemError> {
        let s = self.size;
        let h = self.h.as_ref().submatrix(0, 0, s, s);
        let g = self.g.as_ref().submatrix(0, 0, s, s);
        dense_modes(g, h, p.min(s)).map_err(|_| FemError::NoConvergence { iterations: 0 })
    }

    /// The first `q` Ritz vectors V s_j / ω_j (M-normalised).
    fn ritz_vectors(&self, ritz: &Modes, q: usize, par: Par) -> Mat<f64> {
        let s = self.size;
        let q = q.min(ritz.omega.len());
        let z = Mat::<f64>::from_fn(s, q, |i, j| ritz.shapes[(i, j)] / ritz.omega[j]);
        let mut x = Mat::<f64>::zeros(self.v.nrows(), q);
        matmul(
            x.as_mut(),
            Accum::Replace,
            self.v.as_ref().subcols(0, s),
            z.as_ref(),
            1.0,
            par,
        );
        x
    }

    /// Thick restart: the basis becomes its `keep` best Ritz vectors (H and G transformed
    /// alike); the last block is left to be appended by the caller.
    fn restart(&mut self, ritz: &Modes, keep: usize, par: Par) {
        let s = self.size;
        let keep = keep.min(ritz.omega.len());
        let z = Mat::<f64>::from_fn(s, keep, |i, j| ritz.shapes[(i, j)] / ritz.omega[j]);
        let n = self.v.nrows();
        let mut v = Mat::<f64>::zeros(n, keep);
        let mut mv = Mat::<f64>::zeros(n, keep);
        matmul(
            v.as_mut(),
            Accum::Replace,
            self.v.as_ref().subcols(0, s),
            z.as_ref(),
            1.0,
            par,
        );
        matmul(
            mv.as_mut(),
            Accum::Replace,
            self.mv.as_ref().subcols(0, s),
            z.as_ref(),
            1.0,
            par,
        );
        let transform = |a: MatRef<'_, f64>| -> Mat<f64> {
            let az = a * &z;
            let mut out = z.transpose() * &az;
            for j in 0..keep {
                for i in 0..j {
                    let x = 0.5 * (out[(i, j)] + out[(j, i)]);
                    out[(i, j)] = x;
                    out[(j, i)] = x;
                }
            }
            out
        };
        let h = transform(self.h.as_ref().submatrix(0, 0, s, s));
        let g = transform(self.g.as_ref().submatrix(0, 0, s, s));
        self.v.as_mut().subcols_mut(0, keep).copy_from(&v);
        self.mv.as_mut().subcols_mut(0, keep).copy_from(&mv);
        self.h.as_mut().submatrix_mut(0, 0, keep, keep).copy_from(&h);
        self.g.as_mut().submatrix_mut(0, 0, keep, keep).copy_from(&g);
        self.size = keep;
        self.last = (0, keep);
    }
}

/// Columns i < j of a matrix, the first shared, the second mutable.
fn two_columns(a: &mut Mat<f64>, i: usize, j: usize) -> (&[f64], &mut [f64]) {
    let (left, right) = a.as_mut().split_at_col_mut(j);
    (
        left.col(i)
            .try_as_col_major()
            .expect("owned columns are contiguous")
            .as_slice(),
        right
            .col_mut(0)
            .try_as_col_major_mut()
            .expect("owned columns are contiguous")
            .as_slice_mut(),
    )
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::assembly::assemble;
    use crate::fem::mesh::{Solid, add_box};
    use crate::fem::model::Model;
    use crate::fem::sparse::assemble_sparse;
    use crate::fem::sparse::test_support::{max_abs, max_diff, mixed_model};

    /// Frequencies and shapes of `modes` against the dense Cholesky reduction: (worst relative
    /// frequency error, worst 1 − MAC).
    fn compare_modes(modes: &Modes, k: &Mat<f64>, m: &Mat<f64>) -> (f64, f64) {
        let q = modes.omega.len();
        let reference = dense_modes(k.as_ref(), m.as_ref(), q).unwrap();
        let mut worst_f = 0.0f64;
        let mut worst_mac = 0.0f64;
        for j in 0..q {
            worst_f = worst_f.max((modes.omega[j] - reference.omega[j]).abs() / reference.omega[j]);
            let a = modes.shapes.col(j).to_owned();
            let b = reference.shapes.col(j).to_owned();
            let ma = m * &a;
            let mb = m * &b;
            let ab = a.transpose() * &mb;
            let mac = ab * ab / ((a.transpose() * &ma) * (b.transpose() * &mb));
            worst_mac = worst_mac.max(1.0 - mac);
            // M-normalised.
            assert!((a.transpose() * &ma - 1.0).abs() < 1e-10);
        }
        (worst_f, worst_mac)
    }

    #[test]
    fn sparse_modes_match_dense() {
        let model = mixed_model();
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        let (modes, solves) = lowest_modes_sparse(&sparse.k, &sparse.m, 10, SubspaceSettings::default()).unwrap();
        let (f, mac) = compare_modes(&modes, &dense.k, &dense.m);
        assert!(f < 1e-9, "frequency error {f:e}");
        assert!(mac < 1e-6, "1 − MAC {mac:e}");
        assert!(solves > 1 && solves < 40, "{solves} block solves");
        // With a shift (below ω1²) the same modes.
        let w1 = modes.omega[0];
        let settings = SubspaceSettings {
            shift: 0.5 * w1 * w1,
            ..SubspaceSettings::default()
        };
        let (shifted, _) = lowest_modes_sparse(&sparse.k, &sparse.m, 10, settings).unwrap();
        let (f, mac) = compare_modes(&shifted, &dense.k, &dense.m);
        assert!(f < 1e-9 && mac < 1e-6, "{f:e} {mac:e}");
    }

    #[test]
    fn thick_restarts_reach_the_same_modes() {
        // A capacity of p + one block forces a restart after every step.
        let model = mixed_model();
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        let (q, p) = (6, 12);
        let (modes, solves) = block_lanczos(&sparse.k, &sparse.m, q, p, 3, p + 3, SubspaceSettings::default()).unwrap();
        let (f, mac) = compare_modes(&modes, &dense.k, &dense.m);
        assert!(f < 1e-9 && mac < 1e-6, "{f:e} {mac:e} after {solves} solves");
        assert!(solves > 5);
    }

    #[test]
    fn free_structure_modes_with_a_negative_shift() {
        // A free block (135 DOFs): K is singular (6 rigid-body modes), K − σM with σ < 0 is not.
        let mut model = Model::default();
        add_box(
            &mut model,
            [0.0; 3],
            [4.0, 2.0, 1.0],
            [4, 2, 2],
            Solid {
                young: 3.0e10,
                poisson: 0.2,
                density: 2500.0,
            },
        );
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        let settings = SubspaceSettings {
            shift: -1.0e4,
            ..SubspaceSettings::default()
        };
        let (modes, _) = lowest_modes_sparse(&sparse.k, &sparse.m, 10, settings).unwrap();
        // The dense reference reduces on M (K is not definite).
        let reference = dense_modes(dense.k.as_ref(), dense.m.as_ref(), 10).unwrap();
        let elastic = reference.omega[6];
        for j in 0..6 {
            // Rigid-body modes: ω² is round-off, far below the first elastic one.
            assert!(modes.omega[j] < 1e-4 * elastic && reference.omega[j] < 1e-4 * elastic);
        }
        for j in 6..10 {
            let e = (modes.omega[j] - reference.omega[j]).abs() / reference.omega[j];
            assert!(e < 1e-9, "mode {j}: {e:e}");
        }
        // Without a shift the factorisation of the singular K fails, as in the dense iteration.
        assert!(matches!(
            lowest_modes_sparse(&sparse.k, &sparse.m, 10, SubspaceSettings::default()),
            Err(FemError::NotPositiveDefinite { .. })
        ));
    }

    /// Regression: M V was updated as M W − (M V) c after the projection; along converged
    /// modes the projection cancels W almost entirely, so the error of M V doubled at every
    /// step, and after a few restarts H and G were no longer projections (Ritz values fell
    /// below the eigenvalues, then NaN). Many restarts on a free block (an exactly invariant
    /// rigid-body subspace) must stay accurate.
    #[test]
    fn many_restarts_keep_the_basis_consistent() {
        let mut model = Model::default();
        add_box(
            &mut model,
            [0.0; 3],
            [4.0, 2.0, 1.0],
            [4, 2, 2],
            Solid {
                young: 3.0e10,
                poisson: 0.2,
                density: 2500.0,
            },
        );
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        // The invariants H = Vᵀ M T V, G = Vᵀ M V and M V after 60 steps of 9 vectors with a
        // restart at each (p = 18, room for 27).
        let sigma = -1.0e4;
        let shifted = combine(&[(1.0, &sparse.k), (-sigma, &sparse.m)]);
        let factor = SparseFactor::new(&shifted).unwrap();
        let n = sparse.dofs.len();
        let mut basis = Basis::new(n, 27);
        let mut state = 1u64;
        let start = Mat::<f64>::from_fn(n, 9, |_, _| pseudorandom(&mut state));
        let (v0, mv0) = basis.orthonormalise(&sparse.m, start.as_ref(), &mut state, Par::Seq);
        basis.push(v0.as_ref(), mv0.as_ref(), Par::Seq);
        for _ in 0..60 {
            let (last, size) = basis.last;
            let mut w = basis.mv.as_ref().subcols(last, size).to_owned();
            factor.solve_in_place(w.as_mut());
            basis.add_h_columns(w.as_ref(), Par::Seq);
            let ritz = basis.ritz(18).unwrap();
            let (w, mw) = basis.orthonormalise(&sparse.m, w.as_ref(), &mut state, Par::Seq);
            if basis.size + w.ncols() > 27 {
                basis.restart(&ritz, 18, Par::Seq);
            }
            basis.push(w.as_ref(), mw.as_ref(), Par::Seq);
        }
        let s = basis.size;
        let v = basis.v.as_ref().subcols(0, s);
        let mut mv = Mat::<f64>::zeros(n, s);
        sparse_mul_mat(&sparse.m, v, mv.as_mut());
        let mut tv = mv.clone();
        factor.solve_in_place(tv.as_mut());
        // The last block's column of H is set by the next step: compare the rest.
        let (last, _) = basis.last;
        let h = mv.transpose() * &tv;
        let g = v.transpose() * &mv;
        let dh = max_diff(
            h.as_ref().submatrix(0, 0, last, last),
            basis.h.as_ref().submatrix(0, 0, last, last),
        );
        assert!(dh < 1e-12 * max_abs(h.as_ref()), "H drifted by {dh:e}");
        assert!(max_diff(g.as_ref(), basis.g.as_ref().submatrix(0, 0, s, s)) < 1e-12);
        assert!(max_diff(g.as_ref(), Mat::<f64>::identity(s, s).as_ref()) < 1e-12);
        assert!(max_diff(mv.as_ref(), basis.mv.as_ref().subcols(0, s)) < 1e-12 * max_abs(mv.as_ref()));
        // And the search with restarts after every step converges to the dense modes.
        let settings = SubspaceSettings {
            shift: sigma,
            ..SubspaceSettings::default()
        };
        let (modes, _) = block_lanczos(&sparse.k, &sparse.m, 10, 18, 9, 27, settings).unwrap();
        let reference = dense_modes(dense.k.as_ref(), dense.m.as_ref(), 10).unwrap();
        for j in 6..10 {
            let e = (modes.omega[j] - reference.omega[j]).abs() / reference.omega[j];
            assert!(e < 1e-9, "mode {j}: {e:e}");
        }
    }

    #[test]
    fn small_problems_fall_back_to_dense() {
        let mut model = Model::default();
        let grid = add_box(
            &mut model,
            [0.0; 3],
            [2.0, 1.0, 1.0],
            [2, 1, 1],
            Solid {
                young: 1e9,
                poisson: 0.3,
                density: 1000.0,
            },
        );
        for k in 0..=1 {
            for j in 0..=1 {
                model.fix_node(grid.node(0, j, k));
            }
        }
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        assert_eq!(sparse.dofs.len(), 24);
        let (modes, solves) = lowest_modes_sparse(&sparse.k, &sparse.m, 5, SubspaceSettings::default()).unwrap();
        assert_eq!(solves, 0);
        let (f, mac) = compare_modes(&modes, &dense.k, &dense.m);
        assert!(f < 1e-12 && mac < 1e-12);
        let (none, _) = lowest_modes_sparse(&sparse.k, &sparse.m, 0, SubspaceSettings::default()).unwrap();
        assert!(none.omega.is_empty());
    }
}
