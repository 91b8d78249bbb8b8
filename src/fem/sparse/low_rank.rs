//! A dense interface stiffness Tᵀ S T added to a sparse factor by the Woodbury identity.

use faer::{Col, Mat};

use super::SparseFactor;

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
        crate::fem::seq::lu_solve_in_place(&self.lu, work.as_mut());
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fem::sparse::test_support::{at_rest, mixed_model};
    use crate::fem::sparse::{assemble_sparse, combine};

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
