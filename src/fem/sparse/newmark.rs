//! Newmark integration on the sparse factor of K̂, optionally with an interface stiffness.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::{Col, Mat, Par};

use super::{
    InterfaceStiffness, LowRankSolve, SparseFactor, SparseMatrix, col_slice, col_slice_mut, combine, sparse_mul_add,
};
use crate::fem::model::FemError;
use crate::fem::newmark::NewmarkParams;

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
        let a = crate::fem::newmark::coefficients(params, dt);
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
        crate::fem::newmark::predict(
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
        crate::fem::newmark::correct(&self.a, &self.rhs, [&mut self.u, &mut self.v, &mut self.acc]);
        self.time += self.dt;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::assembly::assemble;
    use crate::fem::damping::Rayleigh;
    use crate::fem::newmark::Newmark;
    use crate::fem::sparse::test_support::{at_rest, mixed_model};
    use crate::fem::sparse::{assemble_sparse, rayleigh_sparse, sparse_mul};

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
}
