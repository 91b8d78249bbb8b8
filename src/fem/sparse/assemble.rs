//! Sparse assembly of K, M and C over the free DOFs, and sums and blocks of sparse matrices.

use faer::MatRef;
use faer::sparse::{SparseColMat, SymbolicSparseColMat};

use super::SparseMatrix;
use crate::fem::assembly::{Target, for_each_contribution};
use crate::fem::damping::Rayleigh;
use crate::fem::model::{Dofs, FemError, Model};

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::assembly::assemble;
    use crate::fem::model::Spring;
    use crate::fem::sparse::test_support::{max_abs, max_diff, mixed_model};
    use crate::fem::sparse::{sparse_mul, sparse_mul_mat};
    use faer::{Col, Mat};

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
}
