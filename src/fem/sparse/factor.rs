//! The sparse Cholesky factorisation (AMD ordering, faer's LLᵀ) and its solves.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering, factorize_symbolic_cholesky,
};
use faer::{Col, Conj, MatMut, Par, Side};

use super::SparseMatrix;
use crate::fem::model::FemError;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::assembly::assemble;
    use crate::fem::modes::dense_modes;
    use crate::fem::sparse::test_support::{max_abs, max_diff, mixed_model};
    use crate::fem::sparse::{assemble_sparse, combine};
    use faer::Mat;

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
}
