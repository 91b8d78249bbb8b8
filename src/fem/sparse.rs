//! The sparse path for large models (the paper's 3D bridge and track, 15-30 k DOFs): assembly into
//! compressed columns, sparse Cholesky, the lowest modes and Newmark integration. The dense path
//! (`assembly`, `modes`, `newmark` on `faer::Mat`) stays the reference: every function here is
//! checked against its dense counterpart (the tests below, `verify::fem`).
//!
//! **Storage.** Matrices are `faer::sparse::SparseColMat<usize, f64>` holding *both* triangles
//! of the symmetric K, M and C, with the row indices of each column sorted. Full storage doubles
//! the memory of the matrices (not of the factors, which dominate), but makes a product A x one
//! pass over the columns, lets [`combine`] add matrices of different patterns by merging
//! columns, and is what faer's Cholesky reads (it uses the lower triangle only).
//!
//! **Patterns.** K and M share one pattern, the union of the element couplings (an entry may
//! hold an exact zero, e.g. the stiffness-only coupling of a spring in M); C has its own (the
//! dashpots only). The effective matrices (K̂ = K + a0 M + a1 C, K − σM, α0 M + α1 K + C) are
//! built by [`combine`] on the union of the patterns.
//!
//! **Factorisation.** [`SparseFactor`]: faer's sparse LLᵀ (simplicial or supernodal, chosen by
//! faer from the flop count) after an approximate-minimum-degree ordering (AMD).
//!
//! **Modes.** [`lowest_modes_sparse`] is the dense `lowest_modes` algorithm accelerated: the
//! same shift σ, the same factor of K − σM and the same block p = min(2q, q + 8), but the
//! search space is a block Krylov space of T = (K − σM)⁻¹M (block Lanczos with full
//! M-reorthogonalisation and thick restart) instead of one block refined in place.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::linalg::matmul::matmul;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{Accum, Col, Conj, Mat, MatMut, MatRef, Par, Side};

use super::assembly::{Target, for_each_contribution};
use super::damping::Rayleigh;
use super::model::{Dofs, FemError, Model};
use super::modes::{Modes, SubspaceSettings, dense_modes};
use super::newmark::NewmarkParams;

/// A sparse symmetric matrix over the free DOFs, both triangles stored.
pub type SparseMatrix = SparseColMat<usize, f64>;

/// The assembled system in compressed columns (both triangles stored; K and M share a pattern).
#[derive(Clone, Debug)]
pub struct SparseSystem {
    pub dofs: Dofs,
    /// Stiffness, N/m.
    pub k: SparseMatrix,
    /// Consistent mass, kg.
    pub m: SparseMatrix,
    /// Damping of the discrete dashpots only (Rayleigh damping is added separately), N·s/m.
    pub c: SparseMatrix,
}

/// Element matrices kept over their free DOFs until the pattern is known.
#[derive(Default)]
struct Contributions {
    /// Free indices of each contribution's DOFs, concatenated.
    dofs: Vec<usize>,
    /// Start of each contribution in `dofs`, and the total at the end.
    dof_start: Vec<usize>,
    /// The values over the free DOFs, row-major, concatenated.
    values: Vec<f64>,
    /// Start of each contribution in `values`.
    value_start: Vec<usize>,
    /// Which of the matrices assembled together each one goes to.
    matrix: Vec<usize>,
}

impl Contributions {
    fn push(&mut self, matrix: usize, dofs: &[Option<usize>], values: &[f64]) {
        let n = dofs.len();
        if self.dof_start.is_empty() {
            self.dof_start.push(0);
        }
        self.value_start.push(self.values.len());
        self.matrix.push(matrix);
        for (a, ia) in dofs.iter().enumerate() {
            let Some(i) = *ia else { continue };
            self.dofs.push(i);
            for (b, jb) in dofs.iter().enumerate() {
                if jb.is_some() {
                    self.values.push(values[a * n + b]);
                }
            }
        }
        self.dof_start.push(self.dofs.len());
    }

    /// The `N` matrices of order `n` on the union pattern of all contributions. Column by
    /// column, each entry sums its terms in the order of the contributions: the order of the
    /// dense scatter, so the values are the dense ones bit for bit.
    fn assemble<const N: usize>(&self, n: usize) -> [SparseMatrix; N] {
        let count = self.matrix.len();
        let dofs_of = |c: usize| &self.dofs[self.dof_start[c]..self.dof_start[c + 1]];
        // Incidence: for each DOF j, the (contribution, local index) pairs holding it.
        let mut start = vec![0usize; n + 1];
        for &d in &self.dofs {
            start[d + 1] += 1;
        }
        for j in 0..n {
            start[j + 1] += start[j];
        }
        let mut cursor = start.clone();
        let mut incidence = vec![(0usize, 0usize); self.dofs.len()];
        for c in 0..count {
            for (b, &d) in dofs_of(c).iter().enumerate() {
                incidence[cursor[d]] = (c, b);
                cursor[d] += 1;
            }
        }
        drop(cursor);
        // Pattern: the rows of column j are the DOFs of the contributions holding j.
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0usize);
        let mut row_idx = Vec::new();
        let mut mark = vec![usize::MAX; n];
        for j in 0..n {
            let begin = row_idx.len();
            for &(c, _) in &incidence[start[j]..start[j + 1]] {
                for &i in dofs_of(c) {
                    if mark[i] != j {
                        mark[i] = j;
                        row_idx.push(i);
                    }
                }
            }
            row_idx[begin..].sort_unstable();
            col_ptr.push(row_idx.len());
        }
        drop(mark);
        let nnz = row_idx.len();
        let mut values: [Vec<f64>; N] = std::array::from_fn(|_| vec![0.0; nnz]);
        let mut position = vec![0usize; n];
        for j in 0..n {
            for (p, &i) in row_idx[col_ptr[j]..col_ptr[j + 1]].iter().enumerate() {
                position[i] = col_ptr[j] + p;
            }
            for &(c, b) in &incidence[start[j]..start[j + 1]] {
                let ds = dofs_of(c);
                let len = ds.len();
                let v = &self.values[self.value_start[c]..];
                let out = &mut values[self.matrix[c]];
                for (a, &i) in ds.iter().enumerate() {
                    out[position[i]] += v[a * len + b];
                }
            }
        }
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        values.map(|v| SparseColMat::new(symbolic.clone(), v))
    }
}

/// Assembles the model into sparse matrices (both triangles; duplicates summed). Same element
/// matrices, same order of summation as the dense `assemble`, so the same values.
pub fn assemble_sparse(model: &Model) -> Result<SparseSystem, FemError> {
    let dofs = Dofs::new(model)?;
    let n = dofs.len();
    let mut structure = Contributions::default();
    let mut dashpots = Contributions::default();
    for_each_contribution(model, &dofs, &mut |target, ed, values| match target {
        Target::Stiffness => structure.push(0, ed, values),
        Target::Mass => structure.push(1, ed, values),
        Target::Damping => dashpots.push(0, ed, values),
    })?;
    let [k, m] = structure.assemble::<2>(n);
    drop(structure);
    let [c] = dashpots.assemble::<1>(n);
    Ok(SparseSystem { dofs, k, m, c })
}

/// Σ cᵢ Aᵢ over the union of the patterns (sorted rows). Each entry sums its terms in the order
/// given, so `combine(&[(1.0, k), (a0, m), (a1, c)])` equals the dense `k + a0 m + a1 c` entry by
/// entry.
///
/// # Panics
/// If the matrices are not all of the same shape.
pub fn combine(terms: &[(f64, &SparseMatrix)]) -> SparseMatrix {
    let (nrows, ncols) = terms.first().map_or((0, 0), |t| (t.1.nrows(), t.1.ncols()));
    assert!(
        terms.iter().all(|t| t.1.nrows() == nrows && t.1.ncols() == ncols),
        "combine: matrices of different shapes"
    );
    let mut col_ptr = Vec::with_capacity(ncols + 1);
    col_ptr.push(0usize);
    let mut row_idx = Vec::with_capacity(terms.iter().map(|t| t.1.compute_nnz()).max().unwrap_or(0));
    let mut values = Vec::with_capacity(row_idx.capacity());
    let mut mark = vec![usize::MAX; nrows];
    let mut position = vec![0usize; nrows];
    for j in 0..ncols {
        let begin = row_idx.len();
        for (_, a) in terms {
            for &i in a.symbolic().row_idx_of_col_raw(j) {
                if mark[i] != j {
                    mark[i] = j;
                    row_idx.push(i);
                }
            }
        }
        row_idx[begin..].sort_unstable();
        for (p, &i) in row_idx[begin..].iter().enumerate() {
            position[i] = begin + p;
        }
        values.resize(row_idx.len(), 0.0);
        for &(coefficient, a) in terms {
            for (&i, &v) in a.symbolic().row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
                values[position[i]] += coefficient * v;
            }
        }
        col_ptr.push(row_idx.len());
    }
    SparseColMat::new(
        SymbolicSparseColMat::new_checked(nrows, ncols, col_ptr, None, row_idx),
        values,
    )
}

/// The n × n diagonal matrix with `value` at the DOFs `dofs` (sorted or not, no repeats).
pub fn diagonal(n: usize, dofs: &[usize], value: f64) -> SparseMatrix {
    let mut sorted = dofs.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(sorted.len());
    col_ptr.push(0usize);
    let mut next = sorted.iter().peekable();
    for j in 0..n {
        if next.peek() == Some(&&j) {
            row_idx.push(j);
            next.next();
        }
        col_ptr.push(row_idx.len());
    }
    let values = vec![value; row_idx.len()];
    SparseColMat::new(SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx), values)
}

/// The n × n matrix with the dense `block` (|dofs| × |dofs|) at rows and columns `dofs` (no
/// repeats), the rest zero.
pub fn dense_block(n: usize, dofs: &[usize], block: MatRef<'_, f64>) -> SparseMatrix {
    let mut order: Vec<usize> = (0..dofs.len()).collect();
    order.sort_unstable_by_key(|&k| dofs[k]);
    let mut position = vec![usize::MAX; n];
    for &k in &order {
        position[dofs[k]] = k;
    }
    let mut col_ptr = Vec::with_capacity(n + 1);
    let mut row_idx = Vec::with_capacity(dofs.len() * dofs.len());
    let mut values = Vec::with_capacity(dofs.len() * dofs.len());
    col_ptr.push(0usize);
    for &c in &position {
        if c != usize::MAX {
            for &k in &order {
                row_idx.push(dofs[k]);
                values.push(block[(k, c)]);
            }
        }
        col_ptr.push(row_idx.len());
    }
    SparseColMat::new(SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx), values)
}

/// Rayleigh damping in sparse form: α0 M + α1 K + C_discrete (paper Eqs. 3-5), the sparse
/// counterpart of `Rayleigh::matrix` (same terms in the same order).
pub fn rayleigh_sparse(r: &Rayleigh, m: &SparseMatrix, k: &SparseMatrix, extra_c: &SparseMatrix) -> SparseMatrix {
    combine(&[(r.alpha0, m), (r.alpha1, k), (1.0, extra_c)])
}

/// out = A x (any A in compressed columns).
///
/// # Panics
/// If the lengths do not match the shape of A.
pub fn sparse_mul(a: &SparseMatrix, x: &[f64], out: &mut [f64]) {
    out.fill(0.0);
    sparse_mul_add(a, 1.0, x, out);
}

/// out += α A x (any A in compressed columns). Allocates nothing.
///
/// # Panics
/// If the lengths do not match the shape of A.
pub fn sparse_mul_add(a: &SparseMatrix, alpha: f64, x: &[f64], out: &mut [f64]) {
    assert!(x.len() == a.ncols() && out.len() == a.nrows(), "mul_add: shapes differ");
    let symbolic = a.symbolic();
    for (j, &xj) in x.iter().enumerate() {
        let s = alpha * xj;
        for (&i, &v) in symbolic.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            out[i] += v * s;
        }
    }
}

/// out = A X for a block of columns X (any A in compressed columns; sequential). The block is
/// copied row-major so that A is read once for all its columns.
///
/// # Panics
/// If the shapes do not match.
pub fn sparse_mul_mat(a: &SparseMatrix, x: MatRef<'_, f64>, out: MatMut<'_, f64>) {
    assert!(
        x.nrows() == a.ncols() && out.nrows() == a.nrows() && out.ncols() == x.ncols(),
        "sparse_mul_mat: shapes differ"
    );
    let b = x.ncols();
    let mut out = out;
    if b <= 1 {
        sparse_dense_matmul(out, Accum::Replace, a.as_ref(), x, 1.0, Par::Seq);
        return;
    }
    let mut xt = vec![0.0; a.ncols() * b];
    for c in 0..b {
        for (j, chunk) in xt.chunks_exact_mut(b).enumerate() {
            chunk[c] = x[(j, c)];
        }
    }
    let mut yt = vec![0.0; a.nrows() * b];
    let symbolic = a.symbolic();
    for (j, xj) in xt.chunks_exact(b).enumerate() {
        for (&i, &v) in symbolic.row_idx_of_col_raw(j).iter().zip(a.val_of_col(j)) {
            for (y, x) in yt[i * b..(i + 1) * b].iter_mut().zip(xj) {
                *y += v * x;
            }
        }
    }
    for c in 0..b {
        for (i, chunk) in yt.chunks_exact(b).enumerate() {
            out[(i, c)] = chunk[c];
        }
    }
}

/// The contiguous storage of an owned column.
pub(crate) fn col_slice(c: &Col<f64>) -> &[f64] {
    c.as_ref()
        .try_as_col_major()
        .expect("an owned column is contiguous")
        .as_slice()
}

pub(crate) fn col_slice_mut(c: &mut Col<f64>) -> &mut [f64] {
    c.as_mut()
        .try_as_col_major_mut()
        .expect("an owned column is contiguous")
        .as_slice_mut()
}

/// The sparse Cholesky factor P A Pᵀ = L Lᵀ of a symmetric positive definite matrix: faer's
/// symbolic analysis with the AMD fill-reducing permutation P, then the numeric LLᵀ
/// (simplicial or supernodal as faer chooses). Only the lower triangle of A is read.
#[derive(Debug)]
pub struct SparseFactor {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    par: Par,
}

impl SparseFactor {
    /// Factorises `a` on one thread (`Par::Seq`, whose solves give the same bits on any
    /// number of threads: [`crate::fem::seq`]); FemError::NotPositiveDefinite { what:
    /// "matrix" } if a pivot is not positive.
    pub fn new(a: &SparseMatrix) -> Result<Self, FemError> {
        Self::with_settings(a, "matrix", Par::Seq)
    }

    /// Factorises `a` with the parallelism `par` (also used by [`SparseFactor::solve_in_place`]);
    /// `what` names the matrix in the error.
    ///
    /// # Panics
    /// If the symbolic analysis runs out of memory or indices (faer's `FaerError`), which
    /// FemError has no variant for.
    pub fn with_settings(a: &SparseMatrix, what: &'static str, par: Par) -> Result<Self, FemError> {
        assert!(a.nrows() == a.ncols(), "SparseFactor: the matrix is not square");
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            CholeskySymbolicParams::default(),
        )
        .expect("sparse Cholesky symbolic analysis: out of memory or index overflow");
        let mut values = vec![0.0; symbolic.len_val()];
        let mut mem = MemBuffer::new(symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()));
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                LltRegularization::default(),
                par,
                MemStack::new(&mut mem),
                Default::default(),
            )
            .map_err(|_| FemError::NotPositiveDefinite { what })?;
        Ok(SparseFactor { symbolic, values, par })
    }

    /// Order of the matrix.
    pub fn dim(&self) -> usize {
        self.symbolic.nrows()
    }

    /// Number of stored values of the factor (its fill).
    pub fn factor_len(&self) -> usize {
        self.values.len()
    }

    /// Scratch of [`SparseFactor::solve_in_place_with_stack`] for `rhs_ncols` right-hand sides.
    pub fn solve_in_place_scratch(&self, rhs_ncols: usize, par: Par) -> StackReq {
        self.symbolic.solve_in_place_scratch::<f64>(rhs_ncols, par)
    }

    /// Solves A X = B in place (`x` holds B on entry, X on return), with the caller's scratch:
    /// allocates nothing.
    pub fn solve_in_place_with_stack(&self, x: MatMut<'_, f64>, par: Par, stack: &mut MemStack) {
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(Conj::No, x, par, stack);
    }

    /// Solves A X = B in place with the factor's parallelism (allocates its scratch).
    pub fn solve_in_place(&self, x: MatMut<'_, f64>) {
        let mut mem = MemBuffer::new(self.solve_in_place_scratch(x.ncols(), self.par));
        self.solve_in_place_with_stack(x, self.par, MemStack::new(&mut mem));
    }

    /// Solves A x = b in place for one column (allocates its scratch).
    pub fn solve_col_in_place(&self, x: &mut Col<f64>) {
        self.solve_in_place(x.as_mat_mut());
    }
}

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
        SparseFactor::with_settings(
            &shifted,
            "K − σM (shift above the lowest eigenvalue, or a mechanism)",
            par,
        )?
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

/// Newmark integration of M ü + C u̇ + K u = f(t) (paper Eq. 2) on sparse matrices: the dense
/// `Newmark`'s scheme (Bathe's displacement form, Table 9.3) with the sparse factor of
/// K̂ = K + a0 M + a1 C, computed once. A step forms
/// R̂ = f_{n+1} + M(a0 u + a2 v + a3 a) + C(a1 u + a4 v + a5 a) with two sparse products,
/// solves K̂ u_{n+1} = R̂ with the stored factor and updates a and v; it allocates nothing and
/// is sequential (one passage is sequential; a speed sweep is parallel over speeds).
///
/// Moving masses (the dense `step_with_masses`) are not ported yet.
pub struct SparseNewmark<'a> {
    m: &'a SparseMatrix,
    c: &'a SparseMatrix,
    a: [f64; 8],
    dt: f64,
    factor: SparseFactor,
    /// The interface stiffness added to K̂ (Woodbury), if any.
    update: Option<Woodbury>,
    /// Scratch of the one-column solve, made once.
    stack: MemBuffer,
    /// State at the current time.
    pub u: Col<f64>,
    pub v: Col<f64>,
    pub acc: Col<f64>,
    pub time: f64,
    work_m: Col<f64>,
    work_c: Col<f64>,
    rhs: Col<f64>,
}

/// A dense addition Tᵀ S T to the stiffness on a few DOFs: the condensed soil of the boundary
/// elements, S unsymmetric (m × m) and T (m × `dofs.len()`) the map from those DOFs to the
/// interface's unknowns.
#[derive(Clone, Debug)]
pub struct InterfaceStiffness {
    /// The model DOFs T acts on.
    pub dofs: Vec<usize>,
    pub t: Mat<f64>,
    pub s: Mat<f64>,
}

impl InterfaceStiffness {
    /// T x restricted to `dofs`: the interface unknowns of a model vector x.
    pub fn restrict(&self, x: &Col<f64>) -> Vec<f64> {
        let mut out = vec![0.0; self.t.nrows()];
        self.restrict_into(x, &mut out);
        out
    }

    /// As [`InterfaceStiffness::restrict`] into `out` (one entry per interface unknown), without
    /// allocating: for the time step.
    pub fn restrict_into(&self, x: &Col<f64>, out: &mut [f64]) {
        for (r, value) in out.iter_mut().enumerate() {
            *value = self.dofs.iter().enumerate().map(|(c, &d)| self.t[(r, c)] * x[d]).sum();
        }
    }

    /// out −= Tᵀ S T x, with `tu` and `su` (one entry per interface unknown) as scratch.
    pub fn subtract_product(&self, x: &Col<f64>, out: &mut Col<f64>, tu: &mut [f64], su: &mut [f64]) {
        self.restrict_into(x, tu);
        for (row, value) in su.iter_mut().enumerate() {
            *value = -(0..tu.len()).map(|c| self.s[(row, c)] * tu[c]).sum::<f64>();
        }
        self.spread_add(su, out);
    }

    /// Adds Tᵀ f (f per interface unknown) to the model vector `out`.
    pub fn spread_add(&self, f: &[f64], out: &mut Col<f64>) {
        for (c, &d) in self.dofs.iter().enumerate() {
            out[d] += (0..self.t.nrows()).map(|r| self.t[(r, c)] * f[r]).sum::<f64>();
        }
    }
}

/// (A + Tᵀ S T)⁻¹ by the Woodbury identity on A's sparse factor:
/// x = y − Z (I + S T Z)⁻¹ S T y with y = A⁻¹ b and Z = A⁻¹ Tᵀ (made once, m solves). Read-only
/// after set-up, so passages on several threads share it; the step's buffers are the caller's.
pub struct LowRankSolve {
    interface: InterfaceStiffness,
    z: Mat<f64>,
    lu: faer::linalg::solvers::PartialPivLu<f64>,
}

impl LowRankSolve {
    /// Z = A⁻¹ Tᵀ and the capacitance I + S T Z's LU, for the factor of A (order n).
    pub fn new(factor: &SparseFactor, interface: InterfaceStiffness, n: usize) -> Self {
        let m = interface.t.nrows();
        let mut z = Mat::<f64>::zeros(n, m);
        for (c, &d) in interface.dofs.iter().enumerate() {
            for r in 0..m {
                z[(d, r)] = interface.t[(r, c)];
            }
        }
        factor.solve_in_place(z.as_mut());
        // I + S (T Z).
        let mut tz = Mat::<f64>::zeros(m, m);
        for r in 0..m {
            for (c, &d) in interface.dofs.iter().enumerate() {
                let t = interface.t[(r, c)];
                if t != 0.0 {
                    for k in 0..m {
                        tz[(r, k)] += t * z[(d, k)];
                    }
                }
            }
        }
        let mut capacitance = &interface.s * &tz;
        for r in 0..m {
            capacitance[(r, r)] += 1.0;
        }
        let lu = capacitance.partial_piv_lu();
        LowRankSolve { interface, z, lu }
    }

    /// The number of interface unknowns m (the length of the buffers of [`LowRankSolve::correct`]).
    pub fn rank(&self) -> usize {
        self.interface.t.nrows()
    }

    /// Turns y = A⁻¹ b into (A + Tᵀ S T)⁻¹ b in place; `ty` (m) and `work` (m × 1) are scratch.
    pub fn correct(&self, y: &mut Col<f64>, ty: &mut [f64], work: &mut Mat<f64>) {
        self.interface.restrict_into(y, ty);
        let m = ty.len();
        for r in 0..m {
            work[(r, 0)] = (0..m).map(|k| self.interface.s[(r, k)] * ty[k]).sum();
        }
        super::seq::lu_solve_in_place(&self.lu, work.as_mut());
        for k in 0..m {
            let w = work[(k, 0)];
            if w != 0.0 {
                for d in 0..y.nrows() {
                    y[d] -= self.z[(d, k)] * w;
                }
            }
        }
    }
}

/// A [`LowRankSolve`] with its own buffers, for the one-threaded [`SparseNewmark`].
struct Woodbury {
    solve: LowRankSolve,
    work: Mat<f64>,
    /// T y of the step, made once.
    ty: Vec<f64>,
}

impl Woodbury {
    fn new(factor: &SparseFactor, interface: InterfaceStiffness, n: usize) -> Self {
        let solve = LowRankSolve::new(factor, interface, n);
        let m = solve.rank();
        Woodbury {
            solve,
            work: Mat::zeros(m, 1),
            ty: vec![0.0; m],
        }
    }

    /// Turns y = K̂⁻¹ b into (K̂ + Tᵀ S T)⁻¹ b in place.
    fn correct(&mut self, y: &mut Col<f64>) {
        self.solve.correct(y, &mut self.ty, &mut self.work);
    }
}

impl<'a> SparseNewmark<'a> {
    /// Sets up the integrator: factorises K̂ (on one thread: [`SparseFactor::new`]), and finds
    /// the initial acceleration from M a0 = f0 − C v0 − K u0. When that right-hand side is
    /// exactly zero (the common start from rest, or from a static state under f0) a0 = 0 and M is
    /// not factorised; otherwise M must be positive definite (every DOF carries mass), else
    /// FemError::NotPositiveDefinite { what: "mass matrix" }.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        k: &'a SparseMatrix,
        m: &'a SparseMatrix,
        c: &'a SparseMatrix,
        dt: f64,
        params: NewmarkParams,
        u0: Col<f64>,
        v0: Col<f64>,
        f0: &Col<f64>,
    ) -> Result<Self, FemError> {
        Self::with_interface(k, m, c, dt, params, u0, v0, f0, None)
    }

    /// As [`SparseNewmark::new`] with the stiffness Tᵀ S T of an interface added (the condensed
    /// soil): it enters K̂ through the Woodbury identity, so K̂ keeps its sparse Cholesky factor.
    #[allow(clippy::too_many_arguments)]
    pub fn with_interface(
        k: &'a SparseMatrix,
        m: &'a SparseMatrix,
        c: &'a SparseMatrix,
        dt: f64,
        params: NewmarkParams,
        u0: Col<f64>,
        v0: Col<f64>,
        f0: &Col<f64>,
        interface: Option<InterfaceStiffness>,
    ) -> Result<Self, FemError> {
        let a = super::newmark::coefficients(params, dt);
        let n = k.nrows();
        let par = Par::Seq;
        let factor = {
            let khat = combine(&[(1.0, k), (a[0], m), (a[1], c)]);
            SparseFactor::with_settings(&khat, "Newmark effective matrix", par)?
        };
        let mut r = f0.clone();
        sparse_mul_add(c, -1.0, col_slice(&v0), col_slice_mut(&mut r));
        sparse_mul_add(k, -1.0, col_slice(&u0), col_slice_mut(&mut r));
        if let Some(i) = &interface {
            let m = i.t.nrows();
            i.subtract_product(&u0, &mut r, &mut vec![0.0; m], &mut vec![0.0; m]);
        }
        if col_slice(&r).iter().any(|&x| x != 0.0) {
            let mass = SparseFactor::with_settings(m, "mass matrix", par)?;
            mass.solve_col_in_place(&mut r);
        }
        let stack = MemBuffer::new(factor.solve_in_place_scratch(1, Par::Seq));
        let update = interface.map(|i| Woodbury::new(&factor, i, n));
        Ok(SparseNewmark {
            m,
            c,
            a,
            dt,
            factor,
            update,
            stack,
            u: u0,
            v: v0,
            acc: r,
            time: 0.0,
            work_m: Col::zeros(n),
            work_c: Col::zeros(n),
            rhs: Col::zeros(n),
        })
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Solves K̂ x = b in place with the stored factor (allocates its scratch; the step does
    /// not), the interface stiffness included.
    pub fn solve_in_place(&mut self, b: &mut Col<f64>) {
        self.factor.solve_in_place_with_stack(
            b.as_mat_mut(),
            Par::Seq,
            MemStack::new(&mut MemBuffer::new(self.factor.solve_in_place_scratch(1, Par::Seq))),
        );
        if let Some(w) = &mut self.update {
            w.correct(b);
        }
    }

    /// One step to t + Δt under the external force `f_next` at t + Δt.
    pub fn step(&mut self, f_next: &Col<f64>) {
        super::newmark::predict(
            &self.a,
            [&self.u, &self.v, &self.acc],
            f_next,
            [&mut self.work_m, &mut self.work_c, &mut self.rhs],
        );
        sparse_mul_add(self.m, 1.0, col_slice(&self.work_m), col_slice_mut(&mut self.rhs));
        sparse_mul_add(self.c, 1.0, col_slice(&self.work_c), col_slice_mut(&mut self.rhs));
        self.factor
            .solve_in_place_with_stack(self.rhs.as_mat_mut(), Par::Seq, MemStack::new(&mut self.stack));
        if let Some(w) = &mut self.update {
            w.correct(&mut self.rhs);
        }
        super::newmark::correct(&self.a, &self.rhs, [&mut self.u, &mut self.v, &mut self.acc]);
        self.time += self.dt;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::assembly::assemble;
    use crate::fem::beam::Section;
    use crate::fem::mesh::{Solid, add_box};
    use crate::fem::model::{BeamElement, PointMass, Spring};
    use crate::fem::newmark::Newmark;

    /// A concrete block of 4 × 2 × 2 hexahedra clamped at x = 0, a steel beam of 4 elements
    /// above its top centre line tied to it by spring-dashpots, springs to the ground and a
    /// point mass: every kind of contribution, 137 free DOFs.
    fn mixed_model() -> Model {
        let mut model = Model::default();
        let concrete = Solid {
            young: 3.0e10,
            poisson: 0.2,
            density: 2500.0,
        };
        let grid = add_box(&mut model, [0.0; 3], [4.0, 2.0, 1.0], [4, 2, 2], concrete);
        for k in 0..=2 {
            for j in 0..=2 {
                model.fix_node(grid.node(0, j, k));
            }
        }
        let section = Section {
            young: 2.1e11,
            shear_modulus: 8.1e10,
            density: 7850.0,
            area: 7.7e-3,
            iy: 3.0e-5,
            iz: 5.0e-6,
            torsion: 2.0e-6,
            shear_area: None,
            mass_per_length: Some(60.3),
        };
        let rail: Vec<usize> = (0..=4).map(|i| model.add_frame_node([i as f64, 1.0, 1.2])).collect();
        for w in rail.windows(2) {
            model.beams.push(BeamElement {
                nodes: [w[0], w[1]],
                section,
                up: [0.0, 0.0, 1.0],
            });
        }
        // Rotation about the rail's axis is held by nothing else.
        model.fix(rail[0], 3);
        for (i, &r) in rail.iter().enumerate() {
            for c in 0..3 {
                model.springs.push(Spring {
                    a: (r, c),
                    b: Some((grid.node(i, 1, 2), c)),
                    k: if c == 2 { 1.0e8 } else { 3.0e7 },
                    c: if c == 2 { 5.0e4 } else { 0.0 },
                });
            }
        }
        model.springs.push(Spring {
            a: (grid.node(4, 0, 0), 2),
            b: None,
            k: 2.0e8,
            c: 1.0e5,
        });
        model.springs.push(Spring {
            a: (grid.node(4, 2, 0), 1),
            b: None,
            k: 5.0e7,
            c: 0.0,
        });
        model.masses.push(PointMass {
            at: (rail[4], 2),
            mass: 350.0,
        });
        model
    }

    fn max_abs(a: MatRef<'_, f64>) -> f64 {
        let mut m = 0.0f64;
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                m = m.max(a[(i, j)].abs());
            }
        }
        m
    }

    /// max |a − b|.
    fn max_diff(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
        max_abs((a - b).as_ref())
    }

    #[test]
    fn sparse_assembly_is_the_dense_one_bit_for_bit() {
        let model = mixed_model();
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        assert_eq!(sparse.dofs, dense.dofs);
        assert_eq!(sparse.dofs.len(), 137);
        // Same element matrices summed in the same order: equal, not only close (1e-12 relative
        // would be the bound for a different order of summation).
        for (s, d) in [(&sparse.k, &dense.k), (&sparse.m, &dense.m), (&sparse.c, &dense.c)] {
            assert!(max_abs(d.as_ref()) > 0.0);
            assert_eq!(max_diff(s.to_dense().as_ref(), d.as_ref()), 0.0);
        }
        // K and M share a pattern; C holds the dashpots only (5 springs with c > 0, one to the
        // ground: 4·4 + 1 = 17 entries, the zero-damping springs' couplings included as zeros).
        assert_eq!(sparse.k.symbolic().col_ptr(), sparse.m.symbolic().col_ptr());
        assert_eq!(sparse.k.symbolic().row_idx(), sparse.m.symbolic().row_idx());
        assert!(sparse.c.compute_nnz() < 60);
    }

    #[test]
    fn assembly_errors_are_the_dense_ones() {
        let mut model = mixed_model();
        model.springs.push(Spring {
            a: (9999, 0),
            b: None,
            k: 1.0,
            c: 0.0,
        });
        assert_eq!(assemble_sparse(&model).unwrap_err(), assemble(&model).unwrap_err());
    }

    #[test]
    fn combine_and_products_match_dense() {
        let model = mixed_model();
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        let r = Rayleigh {
            alpha0: 0.8,
            alpha1: 2.0e-4,
        };
        let c_sparse = rayleigh_sparse(&r, &sparse.m, &sparse.k, &sparse.c);
        let c_dense = r.matrix(dense.m.as_ref(), dense.k.as_ref(), dense.c.as_ref());
        assert_eq!(max_diff(c_sparse.to_dense().as_ref(), c_dense.as_ref()), 0.0);
        // The union pattern of C (dashpots) with K: C alone has a smaller pattern.
        let khat = combine(&[(1.0, &sparse.k), (4.0e4, &sparse.m), (2.0e2, &sparse.c)]);
        let khat_dense = Mat::<f64>::from_fn(dense.k.nrows(), dense.k.ncols(), |i, j| {
            dense.k[(i, j)] + 4.0e4 * dense.m[(i, j)] + 2.0e2 * dense.c[(i, j)]
        });
        assert_eq!(max_diff(khat.to_dense().as_ref(), khat_dense.as_ref()), 0.0);
        let n = dense.k.nrows();
        let x: Vec<f64> = (0..n).map(|i| ((i * 7919) % 113) as f64 / 113.0 - 0.4).collect();
        let mut y = vec![0.0; n];
        sparse_mul(&khat, &x, &mut y);
        let y_dense = &khat_dense * Col::<f64>::from_fn(n, |i| x[i]);
        let scale = (0..n).map(|i| y_dense[i].abs()).fold(0.0, f64::max);
        let err = (0..n).map(|i| (y[i] - y_dense[i]).abs()).fold(0.0, f64::max);
        // Different orders of summation: a few ε of the largest term.
        assert!(err <= 1e-13 * scale, "{err} vs {scale}");
        let xb = Mat::<f64>::from_fn(n, 3, |i, j| x[(i + 31 * j) % n]);
        let mut yb = Mat::<f64>::zeros(n, 3);
        sparse_mul_mat(&khat, xb.as_ref(), yb.as_mut());
        assert!(max_diff(yb.as_ref(), (&khat_dense * &xb).as_ref()) <= 1e-13 * scale);
    }

    #[test]
    fn factor_solves_like_dense_and_rejects_indefinite() {
        let model = mixed_model();
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        let factor = SparseFactor::new(&sparse.k).unwrap();
        let n = dense.k.nrows();
        assert_eq!(factor.dim(), n);
        let b = Mat::<f64>::from_fn(n, 2, |i, j| ((i + j) % 5) as f64 - 2.0);
        let mut x = b.clone();
        factor.solve_in_place(x.as_mut());
        let residual = max_diff((&dense.k * &x).as_ref(), b.as_ref());
        assert!(residual <= 1e-9 * max_abs(b.as_ref()), "{residual}");
        // K − σM with σ above the lowest eigenvalue is indefinite.
        let w1 = dense_modes(dense.k.as_ref(), dense.m.as_ref(), 1).unwrap().omega[0];
        let shifted = combine(&[(1.0, &sparse.k), (-1.5 * w1 * w1, &sparse.m)]);
        assert_eq!(
            SparseFactor::new(&shifted).unwrap_err(),
            FemError::NotPositiveDefinite { what: "matrix" }
        );
    }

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

    /// Largest difference over the history relative to the largest dense value, for u, v, a.
    fn newmark_difference(f0_nonzero: bool) -> [f64; 3] {
        let model = mixed_model();
        let dense = assemble(&model).unwrap();
        let sparse = assemble_sparse(&model).unwrap();
        let n = sparse.dofs.len();
        let r = Rayleigh::from_two_modes(0.02, 100.0, 0.02, 600.0);
        let c_dense = r.matrix(dense.m.as_ref(), dense.k.as_ref(), dense.c.as_ref());
        let c_sparse = rayleigh_sparse(&r, &sparse.m, &sparse.k, &sparse.c);
        let tip = sparse.dofs.index((model.nodes.len() - 1, 2)).unwrap().unwrap();
        let force = |t: f64| {
            let mut f = Col::<f64>::zeros(n);
            let on = if f0_nonzero { 1.0 } else { (t / 2e-3).min(1.0) };
            f[tip] = -5.0e4 * on * (1.0 + 0.3 * (150.0 * t).sin());
            f
        };
        let dt = 2.5e-4;
        let f0 = force(0.0);
        let mut d = Newmark::new(
            dense.k.as_ref(),
            dense.m.as_ref(),
            c_dense.as_ref(),
            dt,
            NewmarkParams::default(),
            Col::zeros(n),
            Col::zeros(n),
            &f0,
            Par::Seq,
        )
        .unwrap();
        let mut s = SparseNewmark::new(
            &sparse.k,
            &sparse.m,
            &c_sparse,
            dt,
            NewmarkParams::default(),
            Col::zeros(n),
            Col::zeros(n),
            &f0,
        )
        .unwrap();
        assert_eq!(s.dt(), dt);
        let mut worst = [0.0f64; 3];
        let mut scale = [0.0f64; 3];
        for step in 0..=200 {
            if step > 0 {
                let f = force(step as f64 * dt);
                d.step(&f);
                s.step(&f);
            }
            assert_eq!(s.time, d.time);
            for (k, (a, b)) in [(&s.u, &d.u), (&s.v, &d.v), (&s.acc, &d.acc)].into_iter().enumerate() {
                for i in 0..n {
                    worst[k] = worst[k].max((a[i] - b[i]).abs());
                    scale[k] = scale[k].max(b[i].abs());
                }
            }
        }
        assert!(scale.iter().all(|&x| x > 0.0));
        [0, 1, 2].map(|k| worst[k] / scale[k])
    }

    #[test]
    fn sparse_newmark_matches_dense() {
        // Loaded at t = 0 (initial acceleration through the sparse factor of M), and from rest.
        for f0_nonzero in [true, false] {
            let e = newmark_difference(f0_nonzero);
            assert!(e.iter().all(|&x| x < 1e-10), "{e:?}");
        }
    }

    /// A Newmark at rest with Δt = 1 ms on `sparse`, with an interface stiffness or without.
    fn at_rest(sparse: &SparseSystem, interface: Option<InterfaceStiffness>) -> SparseNewmark<'_> {
        let zero = Col::<f64>::zeros(sparse.dofs.len());
        SparseNewmark::with_interface(
            &sparse.k,
            &sparse.m,
            &sparse.c,
            1e-3,
            NewmarkParams::default(),
            zero.clone(),
            zero.clone(),
            &zero,
            interface,
        )
        .unwrap()
    }

    #[test]
    fn newmark_solve_in_place_solves_the_effective_matrix() {
        let model = mixed_model();
        let sparse = assemble_sparse(&model).unwrap();
        let n = sparse.dofs.len();
        let mut nm = at_rest(&sparse, None);
        let b = Col::<f64>::from_fn(n, |i| (i % 3) as f64 - 1.0);
        let mut x = b.clone();
        nm.solve_in_place(&mut x);
        let (a0, a1) = (4.0 / 1e-6, 2.0 / 1e-3);
        let khat = combine(&[(1.0, &sparse.k), (a0, &sparse.m), (a1, &sparse.c)]);
        let mut y = vec![0.0; n];
        sparse_mul(&khat, col_slice(&x), &mut y);
        let err = (0..n).map(|i| (y[i] - b[i]).abs()).fold(0.0, f64::max);
        assert!(err < 1e-9, "{err}");
    }

    /// The Woodbury update solves (K̂ + Tᵀ S T) x = b for an unsymmetric S, as a dense LU of the
    /// same matrix does; the interface's stiffness also enters the initial acceleration.
    #[test]
    fn interface_stiffness_solves_the_updated_matrix() {
        use faer::linalg::solvers::Solve;
        let model = mixed_model();
        let sparse = assemble_sparse(&model).unwrap();
        let n = sparse.dofs.len();
        let dofs: Vec<usize> = vec![3, 10, 17, 40, 41, 77];
        let m = 4;
        let scale = 1e12;
        let t = Mat::<f64>::from_fn(m, dofs.len(), |r, c| ((r * 7 + c * 3) % 5) as f64 / 4.0 - 0.3);
        let s = Mat::<f64>::from_fn(m, m, |r, c| {
            scale * (if r == c { 2.0 } else { 0.3 * (r as f64 - c as f64) })
        });
        let interface = InterfaceStiffness {
            dofs: dofs.clone(),
            t: t.clone(),
            s: s.clone(),
        };
        let mut nm = at_rest(&sparse, Some(interface));
        let b = Col::<f64>::from_fn(n, |i| (i % 3) as f64 - 1.0);
        let mut x = b.clone();
        nm.solve_in_place(&mut x);
        let (a0, a1) = (4.0 / 1e-6, 2.0 / 1e-3);
        let khat = combine(&[(1.0, &sparse.k), (a0, &sparse.m), (a1, &sparse.c)]);
        let mut dense = khat.to_dense();
        let tst = t.transpose() * &s * &t;
        for (i, &di) in dofs.iter().enumerate() {
            for (j, &dj) in dofs.iter().enumerate() {
                dense[(di, dj)] += tst[(i, j)];
            }
        }
        let mut reference = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        dense.partial_piv_lu().solve_in_place(reference.as_mut());
        let norm = (0..n).map(|i| reference[(i, 0)].abs()).fold(0.0, f64::max);
        let err = (0..n).map(|i| (x[i] - reference[(i, 0)]).abs()).fold(0.0, f64::max);
        assert!(err < 1e-10 * norm, "{err} against {norm}");
        // Without the update the answer is measurably different (the test can fail).
        let mut plain = b.clone();
        at_rest(&sparse, None).solve_in_place(&mut plain);
        let at = |v: &dyn Fn(usize) -> f64| dofs.iter().map(|&d| v(d).abs()).fold(0.0, f64::max);
        let change = at(&|d| plain[d] - reference[(d, 0)]);
        let local = at(&|d| reference[(d, 0)]);
        assert!(change > 0.1 * local, "{change} against {local}");
    }
}
