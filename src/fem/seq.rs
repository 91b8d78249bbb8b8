//! faer's dense solves and symmetric eigen decomposition on one thread, whatever faer's global
//! parallelism (ARCHITECTURE "Bit-identical on any thread count").
//!
//! faer's high-level `solve_in_place` and `self_adjoint_eigen` read its global parallelism,
//! which by default is rayon's current thread count. Their parallel forms split sums by that
//! count: a triangular solve of one column updates it with matrix-vector products that cut the
//! inner dimension into one part per thread, and the eigen solver's tridiagonal reduction does
//! the same. The result then changes in the last bits with the number of threads. These wrappers
//! call the same faer kernels with `Par::Seq`; the parallelism of an analysis is its driver's
//! (speeds on rayon, rows of the boundary elements), whose work items are each computed alone.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::PartialPivLu;
use faer::{Conj, Mat, MatMut, MatRef, Par};

/// Solves A X = B in place with A's LU (`rhs` holds B on entry, X on return).
pub fn lu_solve_in_place(lu: &PartialPivLu<f64>, rhs: MatMut<'_, f64>) {
    use faer::linalg::lu::partial_pivoting::solve;
    let mut mem = MemBuffer::new(solve::solve_in_place_scratch::<usize, f64>(
        lu.L().nrows(),
        rhs.ncols(),
        Par::Seq,
    ));
    solve::solve_in_place_with_conj(lu.L(), lu.U(), lu.P(), Conj::No, rhs, Par::Seq, MemStack::new(&mut mem));
}

/// Solves L X = B in place, L lower triangular.
pub fn lower_solve_in_place(l: MatRef<'_, f64>, rhs: MatMut<'_, f64>) {
    faer::linalg::triangular_solve::solve_lower_triangular_in_place(l, rhs, Par::Seq);
}

/// Solves U X = B in place, U upper triangular.
pub fn upper_solve_in_place(u: MatRef<'_, f64>, rhs: MatMut<'_, f64>) {
    faer::linalg::triangular_solve::solve_upper_triangular_in_place(u, rhs, Par::Seq);
}

/// The eigenvalues (ascending) and orthonormal eigenvectors (columns) of the symmetric `a`, of
/// which only the lower triangle is read; `None` if the solver does not converge.
pub fn symmetric_eigen(a: MatRef<'_, f64>) -> Option<(Vec<f64>, Mat<f64>)> {
    use faer::linalg::evd;
    let n = a.nrows();
    let mut u = Mat::<f64>::zeros(n, n);
    let mut s = Diag::<f64>::zeros(n);
    let scratch = evd::self_adjoint_evd_scratch::<f64>(n, evd::ComputeEigenvectors::Yes, Par::Seq, Default::default());
    evd::self_adjoint_evd(
        a,
        s.as_mut(),
        Some(u.as_mut()),
        Par::Seq,
        MemStack::new(&mut MemBuffer::new(scratch)),
        Default::default(),
    )
    .ok()?;
    Some((s.column_vector().iter().copied().collect(), u))
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Side;

    fn matrix(n: usize) -> Mat<f64> {
        let a = Mat::<f64>::from_fn(n, n, |i, j| {
            if i == j {
                3.0 * n as f64
            } else {
                ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.5
            }
        });
        &a + a.transpose()
    }

    /// The wrappers compute what faer's high-level calls do (to round-off: those may run in
    /// parallel), and the same bits on any number of threads.
    #[test]
    fn wrappers_solve_and_decompose_the_same_on_any_thread_count() {
        let a = matrix(600);
        let b = Mat::<f64>::from_fn(600, 1, |i, _| (i % 5) as f64 - 2.0);
        let run = || {
            let lu = a.partial_piv_lu();
            let mut x = b.clone();
            lu_solve_in_place(&lu, x.as_mut());
            let l = a.llt(Side::Lower).unwrap().L().to_owned();
            let mut y = b.clone();
            lower_solve_in_place(l.as_ref(), y.as_mut());
            upper_solve_in_place(l.transpose(), y.as_mut());
            let (s, u) = symmetric_eigen(a.as_ref()).unwrap();
            (x, y, s, u)
        };
        let (x, y, s, u) = run();
        // The normwise backward error |Az − b| / (|A| |z| + |b|) of a backward-stable solve is
        // of the order of n ε (Higham, Accuracy and Stability of Numerical Algorithms, §9.3).
        let norm_inf = (0..600)
            .map(|i| a.row(i).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let residual = |z: &Mat<f64>| (&a * z - &b).norm_max() / (norm_inf * z.norm_max() + b.norm_max());
        let bound = 600.0 * f64::EPSILON;
        assert!(
            residual(&x) < bound && residual(&y) < bound,
            "{} {}",
            residual(&x),
            residual(&y)
        );
        let reference = a.self_adjoint_eigen(Side::Lower).unwrap();
        for (k, v) in s.iter().enumerate() {
            assert!((v - reference.S()[k]).abs() < 1e-12 * v.abs(), "{k}");
        }
        assert!(s.windows(2).all(|w| w[0] <= w[1]));
        let orthogonality = (u.transpose() * &u - Mat::<f64>::identity(600, 600)).norm_max();
        assert!(orthogonality < 1e-13, "{orthogonality}");
        for threads in [2, 3] {
            let other = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(run);
            assert!(
                other.0 == x && other.1 == y && other.2 == s && other.3 == u,
                "{threads} threads"
            );
        }
    }
}
