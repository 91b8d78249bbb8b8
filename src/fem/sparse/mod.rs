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

mod assemble;
mod eigen;
mod factor;
mod low_rank;
mod newmark;
#[cfg(test)]
mod test_support;

pub use assemble::{SparseSystem, assemble_sparse, combine, dense_block, diagonal, rayleigh_sparse};
pub use eigen::lowest_modes_sparse;
pub use factor::SparseFactor;
pub use low_rank::{InterfaceStiffness, LowRankSolve};
pub use newmark::SparseNewmark;

use faer::sparse::SparseColMat;
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::{Accum, Col, MatMut, MatRef, Par};

/// A sparse symmetric matrix over the free DOFs, both triangles stored.
pub type SparseMatrix = SparseColMat<usize, f64>;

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
