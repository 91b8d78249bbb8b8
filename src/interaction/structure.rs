//! The structure side of the coupled step: the track-bridge model, integrated with Newmark, seen
//! from the rails.
//!
//! A step is split in two. [`Structure::predict`] forms the Newmark right-hand side without the
//! train and solves y = K̂⁻¹ R̂; the contact forces then follow from a small system (module
//! `contact`), and [`Structure::finish`] adds their response, u = y + Ĥ g, with g the forces on
//! the rail DOFs and Ĥ = K̂⁻¹ restricted to columns at the rail DOFs, computed once. Nothing is
//! refactorised; a step costs one solve (or, on the modal path, two small dense products).
//!
//! Two implementations, one trait:
//! - [`FullStructure`], the reference: physical coordinates, the sparse Cholesky factor of
//!   K̂ = K + a0 M + a1 C, and Ĥ as R solves (R = number of rail DOFs).
//! - [`ModalStructure`], the reduced path: the lowest modes Φ (M-normalised) up to a cut-off with
//!   the full modal damping matrix Φᵀ C Φ (not only its diagonal: the bearings' and pads'
//!   dashpots couple the modes), plus the static residual flexibility of the rail DOFs,
//!   F_res = (K⁻¹)_RR − Φ_R Ω⁻² Φ_Rᵀ, so that the rail's local deflection under a wheel is exact
//!   in the quasi-static limit however few modes are kept (the mode-acceleration idea).
//!
//! Both share the precomputed data between passages (`Sync`); the per-passage state is
//! [`Structure::State`].

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::{Col, Mat, Par, Side};

use crate::fem::model::FemError;
use crate::fem::newmark::{NewmarkParams, coefficients, correct, predict};
use crate::fem::sparse::{
    InterfaceStiffness, LowRankSolve, SparseFactor, SparseMatrix, combine, sparse_mul, sparse_mul_add,
};

/// The structure as the coupled step sees it. Rail DOFs are numbered locally 0..R in the order of
/// [`Structure::rail_dofs`]; forces `g` are (local rail index, force) pairs, upwards positive.
pub trait Structure: Sync {
    type State: Send;
    /// The model DOFs of the rails (u_z and θ_y of every rail node), in local order.
    fn rail_dofs(&self) -> &[usize];
    /// (K⁻¹)_rs: static flexibility between rail DOFs.
    fn static_flexibility(&self, r: usize, s: usize) -> f64;
    /// Ĥ_rs: the step's flexibility between rail DOFs.
    fn step_flexibility(&self, r: usize, s: usize) -> f64;
    /// The static state under rail forces g (velocity and acceleration zero).
    fn static_state(&self, g: &[(usize, f64)]) -> Self::State;
    /// Forms the step's right-hand side without the train and solves it.
    fn predict(&self, state: &mut Self::State);
    /// The predicted displacement of rail DOF r.
    fn predicted(&self, state: &Self::State, r: usize) -> f64;
    /// Ends the step with the rail forces g at t_{n+1}.
    fn finish(&self, state: &mut Self::State, g: &[(usize, f64)]);
    /// Number of outputs.
    fn output_count(&self) -> usize;
    /// Displacement, velocity and acceleration of output k (a vertical DOF chosen at set-up).
    fn output(&self, state: &Self::State, k: usize) -> [f64; 3];
    /// The current displacement of rail DOF r.
    fn rail_displacement(&self, state: &Self::State, r: usize) -> f64;
    /// Kinetic plus strain energy, J (None where not available).
    fn energy(&self, state: &Self::State) -> Option<f64>;
    /// Number of ground receivers (none without the soil's own surface).
    fn ground_count(&self) -> usize {
        0
    }
    /// The displacement (m, x y z, z up) of each ground receiver now, into `out`.
    fn ground(&self, _state: &Self::State, _out: &mut [[f64; 3]]) {}
}

use crate::foundation::Foundation;

/// The soil on the full path: its step stiffness in K̂ and its static stiffness in K (both by
/// Woodbury on the sparse factors), and the soil itself. One passage at a time uses it.
pub struct SoilSide {
    step: LowRankSolve,
    statics: LowRankSolve,
    foundation: std::sync::Mutex<Box<dyn Foundation>>,
}

/// The physical-coordinate reference path.
pub struct FullStructure<'a> {
    k: &'a SparseMatrix,
    m: &'a SparseMatrix,
    c: SparseMatrix,
    a: [f64; 8],
    factor: SparseFactor,
    rail: Vec<usize>,
    /// K̂⁻¹ e_r, one column per rail DOF.
    columns: Mat<f64>,
    /// K⁻¹ e_r.
    static_columns: Mat<f64>,
    outputs: Vec<usize>,
    scratch: faer::dyn_stack::StackReq,
    soil: Option<SoilSide>,
}

/// State of a passage on the full path.
pub struct FullState {
    u: Col<f64>,
    v: Col<f64>,
    acc: Col<f64>,
    y: Col<f64>,
    work_m: Col<f64>,
    work_c: Col<f64>,
    zero: Col<f64>,
    stack: MemBuffer,
    /// Woodbury scratch (the soil's rank).
    ty: Vec<f64>,
    work: Mat<f64>,
}

use crate::fem::sparse::{col_slice as slice, col_slice_mut as slice_mut};

/// The columns A⁻¹ e_r of a factor for the DOFs `dofs` (n × R).
fn unit_solves(factor: &SparseFactor, n: usize, dofs: &[usize]) -> Mat<f64> {
    let mut x = Mat::<f64>::zeros(n, dofs.len());
    for (r, &d) in dofs.iter().enumerate() {
        x[(d, r)] = 1.0;
    }
    // Blocks of columns keep the scratch small.
    for start in (0..dofs.len()).step_by(32) {
        let end = (start + 32).min(dofs.len());
        factor.solve_in_place(x.as_mut().subcols_mut(start, end - start));
    }
    x
}

impl<'a> FullStructure<'a> {
    /// Sets up the reference path: K̂'s factor for the step `dt`, K's factor for the static state,
    /// and their columns at the rail DOFs. `c` is the whole damping (Rayleigh plus dashpots).
    pub fn new(
        k: &'a SparseMatrix,
        m: &'a SparseMatrix,
        c: SparseMatrix,
        dt: f64,
        rail: Vec<usize>,
        outputs: Vec<usize>,
    ) -> Result<Self, FemError> {
        Self::with_soil(k, m, c, dt, rail, outputs, None)
    }

    /// As [`FullStructure::new`] on a foundation: `soil` is (the step's interface stiffness, the
    /// static one, the soil); both stiffnesses enter by Woodbury, so K̂ and K keep their sparse
    /// Cholesky factors, and the rails' columns include the soil.
    #[allow(clippy::too_many_arguments)]
    pub fn with_soil(
        k: &'a SparseMatrix,
        m: &'a SparseMatrix,
        c: SparseMatrix,
        dt: f64,
        rail: Vec<usize>,
        outputs: Vec<usize>,
        soil: Option<(InterfaceStiffness, InterfaceStiffness, Box<dyn Foundation>)>,
    ) -> Result<Self, FemError> {
        let a = coefficients(NewmarkParams::default(), dt);
        let n = k.nrows();
        // One thread: faer's parallel solves change the last bits with the number of threads
        // (ARCHITECTURE "Bit-identical on any thread count").
        let par = Par::Seq;
        let factor = {
            let khat = combine(&[(1.0, k), (a[0], m), (a[1], &c)]);
            SparseFactor::with_settings(&khat, "Newmark effective matrix", par)?
        };
        let mut columns = unit_solves(&factor, n, &rail);
        // On free footings K may be singular (the paper case's is): factor K + ε I on the
        // footings' DOFs and put Tᵀ S_∞ T − ε I back by Woodbury, with ε the mean diagonal of
        // Tᵀ S_∞ T so that both parts are of the soil's size.
        let (kf, statics_update) = match &soil {
            None => (SparseFactor::with_settings(k, "stiffness matrix", par)?, None),
            Some((_, statics, _)) => {
                let (m, nb) = (statics.t.nrows(), statics.dofs.len());
                let ts = statics.t.transpose() * &statics.s;
                let diag: f64 = (0..nb)
                    .map(|c| (0..m).map(|r| ts[(c, r)] * statics.t[(r, c)]).sum::<f64>())
                    .sum::<f64>()
                    / nb.max(1) as f64;
                let eps = diag.abs().max(1.0);
                let shifted = combine(&[(1.0, k), (1.0, &crate::fem::sparse::diagonal(n, &statics.dofs, eps))]);
                let kf = SparseFactor::with_settings(&shifted, "stiffness matrix with the soil's shift", par)?;
                let mut t = Mat::<f64>::zeros(m + nb, nb);
                let mut s = Mat::<f64>::zeros(m + nb, m + nb);
                for r in 0..m {
                    for c in 0..nb {
                        t[(r, c)] = statics.t[(r, c)];
                    }
                    for c in 0..m {
                        s[(r, c)] = statics.s[(r, c)];
                    }
                }
                for c in 0..nb {
                    t[(m + c, c)] = 1.0;
                    s[(m + c, m + c)] = -eps;
                }
                let update = InterfaceStiffness {
                    dofs: statics.dofs.clone(),
                    t,
                    s,
                };
                (kf, Some(update))
            }
        };
        let mut static_columns = unit_solves(&kf, n, &rail);
        let statics_copy = soil.as_ref().map(|(_, statics, _)| statics.clone());
        let soil = soil
            .zip(statics_update)
            .map(|((step, _, foundation), update)| SoilSide {
                step: LowRankSolve::new(&factor, step, n),
                statics: LowRankSolve::new(&kf, update, n),
                foundation: std::sync::Mutex::new(foundation),
            });
        if let (Some(side), Some(statics)) = (&soil, &statics_copy) {
            let m = side.step.rank();
            let (mut ty, mut work) = (vec![0.0; m], Mat::zeros(m, 1));
            let ms = side.statics.rank();
            let (mut tys, mut works) = (vec![0.0; ms], Mat::zeros(ms, 1));
            let mut col = Col::<f64>::zeros(n);
            for r in 0..rail.len() {
                for i in 0..n {
                    col[i] = columns[(i, r)];
                }
                side.step.correct(&mut col, &mut ty, &mut work);
                for i in 0..n {
                    columns[(i, r)] = col[i];
                }
            }
            // The static columns by Woodbury, then refined: with K alone as the base (before the
            // shift) the update lost digits by cancellation (the deck's static displacement came
            // out 6e-5 off, and a passage drifted to the true equilibrium). Two steps of
            // iterative refinement on (K + Tᵀ S_∞ T) x = e_r keep them.
            let mut residual = Col::<f64>::zeros(n);
            let mut tu = vec![0.0; statics.t.nrows()];
            let mut su = vec![0.0; statics.t.nrows()];
            for r in 0..rail.len() {
                for i in 0..n {
                    col[i] = static_columns[(i, r)];
                }
                side.statics.correct(&mut col, &mut tys, &mut works);
                for _ in 0..2 {
                    // residual = e_r − K x − Tᵀ S_∞ T x.
                    residual.fill(0.0);
                    residual[rail[r]] = 1.0;
                    sparse_mul_add(k, -1.0, slice(&col), slice_mut(&mut residual));
                    statics.subtract_product(&col, &mut residual, &mut tu, &mut su);
                    kf.solve_col_in_place(&mut residual);
                    side.statics.correct(&mut residual, &mut tys, &mut works);
                    for i in 0..n {
                        col[i] += residual[i];
                    }
                }
                for i in 0..n {
                    static_columns[(i, r)] = col[i];
                }
            }
        }
        drop(kf);
        let scratch = factor.solve_in_place_scratch(1, Par::Seq);
        Ok(FullStructure {
            k,
            m,
            c,
            a,
            factor,
            rail,
            columns,
            static_columns,
            outputs,
            scratch,
            soil,
        })
    }

    /// Whether the structure stands on a foundation (one passage at a time).
    pub fn on_soil(&self) -> bool {
        self.soil.is_some()
    }

    /// The number of model DOFs.
    pub fn dofs(&self) -> usize {
        self.k.nrows()
    }
}

impl Structure for FullStructure<'_> {
    type State = FullState;

    fn rail_dofs(&self) -> &[usize] {
        &self.rail
    }

    fn static_flexibility(&self, r: usize, s: usize) -> f64 {
        self.static_columns[(self.rail[r], s)]
    }

    fn step_flexibility(&self, r: usize, s: usize) -> f64 {
        self.columns[(self.rail[r], s)]
    }

    fn static_state(&self, g: &[(usize, f64)]) -> FullState {
        let n = self.dofs();
        let mut u = Col::zeros(n);
        for &(r, f) in g {
            for i in 0..n {
                u[i] += self.static_columns[(i, r)] * f;
            }
        }
        let rank = self.soil.as_ref().map_or(0, |s| s.step.rank());
        if let Some(side) = &self.soil {
            side.foundation.lock().expect("the soil").hold(&u);
        }
        FullState {
            u,
            v: Col::zeros(n),
            acc: Col::zeros(n),
            y: Col::zeros(n),
            work_m: Col::zeros(n),
            work_c: Col::zeros(n),
            zero: Col::zeros(n),
            stack: MemBuffer::new(self.scratch),
            ty: vec![0.0; rank],
            work: Mat::zeros(rank, 1),
        }
    }

    fn predict(&self, s: &mut FullState) {
        if let Some(side) = &self.soil {
            s.zero.fill(0.0);
            side.foundation.lock().expect("the soil").add_known_force(&mut s.zero);
        }
        predict(
            &self.a,
            [&s.u, &s.v, &s.acc],
            &s.zero,
            [&mut s.work_m, &mut s.work_c, &mut s.y],
        );
        sparse_mul_add(self.m, 1.0, slice(&s.work_m), slice_mut(&mut s.y));
        sparse_mul_add(&self.c, 1.0, slice(&s.work_c), slice_mut(&mut s.y));
        self.factor
            .solve_in_place_with_stack(s.y.as_mat_mut(), Par::Seq, MemStack::new(&mut s.stack));
        if let Some(side) = &self.soil {
            side.step.correct(&mut s.y, &mut s.ty, &mut s.work);
        }
    }

    fn predicted(&self, s: &FullState, r: usize) -> f64 {
        s.y[self.rail[r]]
    }

    fn finish(&self, s: &mut FullState, g: &[(usize, f64)]) {
        let n = self.dofs();
        for &(r, f) in g {
            if f != 0.0 {
                let col = self.columns.col(r);
                for i in 0..n {
                    s.y[i] += col[i] * f;
                }
            }
        }
        correct(&self.a, &s.y, [&mut s.u, &mut s.v, &mut s.acc]);
        if let Some(side) = &self.soil {
            side.foundation.lock().expect("the soil").advance(&s.u);
        }
    }

    fn output_count(&self) -> usize {
        self.outputs.len()
    }

    fn output(&self, s: &FullState, k: usize) -> [f64; 3] {
        let d = self.outputs[k];
        [s.u[d], s.v[d], s.acc[d]]
    }

    fn rail_displacement(&self, s: &FullState, r: usize) -> f64 {
        s.u[self.rail[r]]
    }

    fn energy(&self, s: &FullState) -> Option<f64> {
        let n = self.dofs();
        let mut w = vec![0.0; n];
        sparse_mul(self.m, slice(&s.v), &mut w);
        let kinetic: f64 = w.iter().zip(slice(&s.v)).map(|(a, b)| a * b).sum();
        sparse_mul(self.k, slice(&s.u), &mut w);
        let strain: f64 = w.iter().zip(slice(&s.u)).map(|(a, b)| a * b).sum();
        Some(0.5 * (kinetic + strain))
    }

    fn ground_count(&self) -> usize {
        self.soil
            .as_ref()
            .map_or(0, |side| side.foundation.lock().expect("the soil").ground_count())
    }

    fn ground(&self, _state: &FullState, out: &mut [[f64; 3]]) {
        if let Some(side) = &self.soil {
            side.foundation.lock().expect("the soil").ground(out);
        }
    }
}

/// The reduced (modal) path.
pub struct ModalStructure {
    a: [f64; 8],
    dt: f64,
    /// ω² of the modes kept.
    omega2: Vec<f64>,
    /// Φᵀ C Φ (N × N).
    cq: Mat<f64>,
    /// K̂_q = Ω² + a0 I + a1 Φᵀ C Φ (+ the soil's Bᵀ(1.5 D_0 − E_∞)B), factorised.
    khat: Effective,
    rail: Vec<usize>,
    /// Φ at the rail DOFs (R × N).
    phi_rail: Mat<f64>,
    /// Φ at the outputs (P × N).
    phi_out: Mat<f64>,
    /// K̂_q⁻¹ Φ_Rᵀ (N × R).
    zq: Mat<f64>,
    /// Φ_R K̂_q⁻¹ Φ_Rᵀ + F_res (R × R).
    step_flex: Mat<f64>,
    /// (K⁻¹)_RR.
    static_flex: Mat<f64>,
    /// (K⁻¹)_PR − Φ_P Ω⁻² Φ_Rᵀ: the outputs' residual displacement under rail forces.
    residual_out: Mat<f64>,
    /// F_res = (K⁻¹)_RR − Φ_R Ω⁻² Φ_Rᵀ.
    residual_rail: Mat<f64>,
    /// The reduced soil under the footings, and B = P Φ_b (r × N): the footings' rigid motions
    /// per mode.
    soil: Option<(crate::foundation::footings::FootingResponse, Mat<f64>)>,
    /// Number of modes kept and the highest frequency, Hz.
    pub modes: usize,
    pub highest: f64,
}

/// The modal effective matrix factorised: Cholesky when symmetric (fixed base), LU with partial
/// pivoting on the soil (its step stiffness is unsymmetric). Solves allocate nothing.
enum Effective {
    /// Lower factor L, K̂ = L Lᵀ.
    Cholesky(Mat<f64>),
    /// P K̂ = L U with unit lower L; `forward[i]` the row of K̂ in row i of P K̂.
    Lu {
        l: Mat<f64>,
        u: Mat<f64>,
        forward: Vec<usize>,
    },
}

impl Effective {
    fn new(khat: Mat<f64>, symmetric: bool) -> Result<Self, FemError> {
        if symmetric {
            let l = khat
                .llt(Side::Lower)
                .map_err(|_| FemError::NotPositiveDefinite {
                    what: "modal Newmark effective matrix",
                })?
                .L()
                .to_owned();
            return Ok(Effective::Cholesky(l));
        }
        let lu = khat.partial_piv_lu();
        let (l, u) = (lu.L().to_owned(), lu.U().to_owned());
        if (0..u.nrows()).any(|i| !(u[(i, i)].is_finite() && u[(i, i)] != 0.0)) {
            return Err(FemError::NotPositiveDefinite {
                what: "modal Newmark effective matrix on the soil",
            });
        }
        let forward = lu.P().arrays().0.to_vec();
        Ok(Effective::Lu { l, u, forward })
    }

    /// Solves K̂ X = B in place; `scratch` has one entry per row.
    fn solve(&self, mut b: faer::MatMut<'_, f64>, scratch: &mut [f64]) {
        use faer::linalg::triangular_solve::{
            solve_lower_triangular_in_place, solve_unit_lower_triangular_in_place, solve_upper_triangular_in_place,
        };
        match self {
            Effective::Cholesky(l) => {
                solve_lower_triangular_in_place(l.as_ref(), b.as_mut(), Par::Seq);
                solve_upper_triangular_in_place(l.transpose(), b.as_mut(), Par::Seq);
            }
            Effective::Lu { l, u, forward } => {
                for c in 0..b.ncols() {
                    for (i, &f) in forward.iter().enumerate() {
                        scratch[i] = b[(f, c)];
                    }
                    for (i, v) in scratch.iter().enumerate() {
                        b[(i, c)] = *v;
                    }
                }
                solve_unit_lower_triangular_in_place(l.as_ref(), b.as_mut(), Par::Seq);
                solve_upper_triangular_in_place(u.as_ref(), b.as_mut(), Par::Seq);
            }
        }
    }
}

/// State of a passage on the modal path.
pub struct ModalState {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    y: Vec<f64>,
    wm: Vec<f64>,
    wc: Vec<f64>,
    /// The rail forces of the last step (for the residual part of the outputs).
    g: Vec<(usize, f64)>,
    /// The outputs' residual (quasi-static, beyond the modes) displacement, velocity and
    /// acceleration, the last two by second-order backward differences (Newmark's relations ring
    /// at the Nyquist frequency on a piecewise-smooth history; a first-order difference lags a
    /// step, 0.4 % of the peak): a deck under a passing axle has a
    /// quasi-static residual whose second derivative at the axle passing rates is not negligible
    /// (4 % of the peak deck acceleration of the paper case at 80 m/s without it).
    residual: [Vec<f64>; 3],
    residual_new: Vec<f64>,
    /// u_{n−1} and u_{n−2} of the residual.
    residual_previous: Vec<[f64; 2]>,
    /// The reduced soil's state, and its motions q = B η (scratch).
    soil: Option<(crate::foundation::footings::FootingState, Vec<f64>)>,
    /// Scratch of the effective matrix's solve.
    scratch: Vec<f64>,
}

impl ModalStructure {
    /// Sets up the reduced path from M-normalised modes `shapes` (n × N, columns) with circular
    /// frequencies `omega`, the stiffness (for the residual flexibility) and the whole damping.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        k: &SparseMatrix,
        c: &SparseMatrix,
        shapes: faer::MatRef<'_, f64>,
        omega: &[f64],
        dt: f64,
        rail: Vec<usize>,
        outputs: Vec<usize>,
    ) -> Result<Self, FemError> {
        Self::with_soil(k, c, shapes, omega, dt, rail, outputs, None)
    }

    /// As [`ModalStructure::new`] on the reduced soil (`foundation::footings`): `k` is then the
    /// stiffness with the soil's static stiffness, K + Pᵀ E_∞ P, and the modes are of it. The
    /// soil's dynamic part enters in modal coordinates: with q = B η the footings' motions,
    /// Bᵀ(Q(t) + E_∞ q) is the modal force beyond the static stiffness; its instantaneous part
    /// −Bᵀ(1.5 D_0 − E_∞)B q goes to the left, K̂_q += Bᵀ(1.5 D_0 − E_∞)B, and the rest is known
    /// each step.
    #[allow(clippy::too_many_arguments)]
    pub fn with_soil(
        k: &SparseMatrix,
        c: &SparseMatrix,
        shapes: faer::MatRef<'_, f64>,
        omega: &[f64],
        dt: f64,
        rail: Vec<usize>,
        outputs: Vec<usize>,
        soil: Option<crate::foundation::footings::FootingResponse>,
    ) -> Result<Self, FemError> {
        let a = coefficients(NewmarkParams::default(), dt);
        let n = k.nrows();
        let nm = omega.len();
        let omega2: Vec<f64> = omega.iter().map(|w| w * w).collect();
        // Φᵀ C Φ.
        let mut cphi = Mat::<f64>::zeros(n, nm);
        for j in 0..nm {
            let col: Vec<f64> = (0..n).map(|i| shapes[(i, j)]).collect();
            let mut out = vec![0.0; n];
            sparse_mul(c, &col, &mut out);
            for i in 0..n {
                cphi[(i, j)] = out[i];
            }
        }
        let mut cq = shapes.transpose() * &cphi;
        // Symmetrise the round-off.
        for i in 0..nm {
            for j in 0..i {
                let s = 0.5 * (cq[(i, j)] + cq[(j, i)]);
                cq[(i, j)] = s;
                cq[(j, i)] = s;
            }
        }
        let mut khat = Mat::<f64>::from_fn(nm, nm, |i, j| a[1] * cq[(i, j)]);
        for i in 0..nm {
            khat[(i, i)] += omega2[i] + a[0];
        }
        let soil = soil.map(|response| {
            let phi_base = Mat::<f64>::from_fn(response.dofs.len(), nm, |r, j| shapes[(response.dofs[r], j)]);
            let b = &response.map * &phi_base;
            (response, b)
        });
        if let Some((response, b)) = &soil {
            let step = &response.kernel[0] * faer::Scale(1.5) - &response.statics;
            khat += b.transpose() * &step * b;
        }
        let khat = Effective::new(khat, soil.is_none())?;
        let mut scratch = vec![0.0; nm];
        let phi_rail = Mat::<f64>::from_fn(rail.len(), nm, |r, j| shapes[(rail[r], j)]);
        let phi_out = Mat::<f64>::from_fn(outputs.len(), nm, |r, j| shapes[(outputs[r], j)]);
        let mut zq = phi_rail.transpose().to_owned();
        khat.solve(zq.as_mut(), &mut scratch);
        let static_cols = {
            let kf = SparseFactor::with_settings(k, "stiffness matrix", Par::Seq)?;
            unit_solves(&kf, n, &rail)
        };
        let static_flex = Mat::<f64>::from_fn(rail.len(), rail.len(), |r, s| static_cols[(rail[r], s)]);
        let modal_static = |p: faer::MatRef<'_, f64>| {
            Mat::<f64>::from_fn(p.nrows(), rail.len(), |r, s| {
                (0..nm).map(|j| p[(r, j)] * phi_rail[(s, j)] / omega2[j]).sum::<f64>()
            })
        };
        let residual_rail = &static_flex - modal_static(phi_rail.as_ref());
        let out_static = Mat::<f64>::from_fn(outputs.len(), rail.len(), |r, s| static_cols[(outputs[r], s)]);
        let residual_out = &out_static - modal_static(phi_out.as_ref());
        let step_flex = &phi_rail * &zq + &residual_rail;
        Ok(ModalStructure {
            a,
            dt,
            highest: omega.last().map_or(0.0, |w| w / std::f64::consts::TAU),
            modes: nm,
            omega2,
            cq,
            khat,
            rail,
            phi_rail,
            phi_out,
            zq,
            step_flex,
            static_flex,
            residual_out,
            residual_rail,
            soil,
        })
    }

    /// The residual (quasi-static, beyond the modes kept) flexibility between rail DOFs r and s.
    pub fn residual_flexibility(&self, r: usize, s: usize) -> f64 {
        self.residual_rail[(r, s)]
    }
}

impl Structure for ModalStructure {
    type State = ModalState;

    fn rail_dofs(&self) -> &[usize] {
        &self.rail
    }

    fn static_flexibility(&self, r: usize, s: usize) -> f64 {
        self.static_flex[(r, s)]
    }

    fn step_flexibility(&self, r: usize, s: usize) -> f64 {
        self.step_flex[(r, s)]
    }

    fn static_state(&self, g: &[(usize, f64)]) -> ModalState {
        let nm = self.modes;
        let mut q = vec![0.0; nm];
        for &(r, f) in g {
            for (j, qj) in q.iter_mut().enumerate() {
                *qj += self.phi_rail[(r, j)] * f / self.omega2[j];
            }
        }
        let residual_u: Vec<f64> = (0..self.phi_out.nrows())
            .map(|k| g.iter().map(|&(r, f)| self.residual_out[(k, r)] * f).sum())
            .collect();
        ModalState {
            qd: vec![0.0; nm],
            qdd: vec![0.0; nm],
            y: vec![0.0; nm],
            wm: vec![0.0; nm],
            wc: vec![0.0; nm],
            g: g.to_vec(),
            residual: [
                residual_u.clone(),
                vec![0.0; self.phi_out.nrows()],
                vec![0.0; self.phi_out.nrows()],
            ],
            residual_new: vec![0.0; self.phi_out.nrows()],
            residual_previous: residual_u.iter().map(|&x| [x, x]).collect(),
            soil: self.soil.as_ref().map(|(response, b)| {
                let mut state = crate::foundation::footings::FootingState::new(response);
                let motions: Vec<f64> = (0..b.nrows())
                    .map(|i| (0..nm).map(|j| b[(i, j)] * q[j]).sum())
                    .collect();
                state.hold(response, &motions);
                (state, motions)
            }),
            scratch: vec![0.0; nm],
            q,
        }
    }

    fn predict(&self, s: &mut ModalState) {
        let a = &self.a;
        let nm = self.modes;
        for j in 0..nm {
            s.wm[j] = a[0] * s.q[j] + a[2] * s.qd[j] + a[3] * s.qdd[j];
            s.wc[j] = a[1] * s.q[j] + a[4] * s.qd[j] + a[5] * s.qdd[j];
        }
        // R̂ = M_q wm + C_q wc with M_q = I.
        for i in 0..nm {
            let col = self.cq.col(i);
            let mut v = s.wm[i];
            for j in 0..nm {
                v += col[j] * s.wc[j];
            }
            s.y[i] = v;
        }
        if let (Some((response, b)), Some((state, _))) = (&self.soil, &mut s.soil) {
            let known = state.known(response);
            for (i, &f) in known.iter().enumerate() {
                if f != 0.0 {
                    for j in 0..nm {
                        s.y[j] += b[(i, j)] * f;
                    }
                }
            }
        }
        self.khat.solve(
            faer::MatMut::from_column_major_slice_mut(&mut s.y, nm, 1),
            &mut s.scratch,
        );
    }

    fn predicted(&self, s: &ModalState, r: usize) -> f64 {
        (0..self.modes).map(|j| self.phi_rail[(r, j)] * s.y[j]).sum()
    }

    fn finish(&self, s: &mut ModalState, g: &[(usize, f64)]) {
        let a = &self.a;
        for &(r, f) in g {
            if f != 0.0 {
                let col = self.zq.col(r);
                for j in 0..self.modes {
                    s.y[j] += col[j] * f;
                }
            }
        }
        for j in 0..self.modes {
            let acc = a[0] * (s.y[j] - s.q[j]) - a[2] * s.qd[j] - a[3] * s.qdd[j];
            s.qd[j] += a[6] * s.qdd[j] + a[7] * acc;
            s.qdd[j] = acc;
            s.q[j] = s.y[j];
        }
        if let (Some((response, b)), Some((state, motions))) = (&self.soil, &mut s.soil) {
            for (i, m) in motions.iter_mut().enumerate() {
                *m = (0..self.modes).map(|j| b[(i, j)] * s.q[j]).sum();
            }
            state.advance(response, motions);
        }
        s.g.clear();
        s.g.extend_from_slice(g);
        for (k, value) in s.residual_new.iter_mut().enumerate() {
            *value = g.iter().map(|&(r, f)| self.residual_out[(k, r)] * f).sum();
        }
        // Second-order backward differences over u_{n−2} … u_{n+1} (at rest before t = 0):
        // u' ≈ (3u_{n+1} − 4u_n + u_{n−1})/(2Δt), u'' ≈ (2u_{n+1} − 5u_n + 4u_{n−1} − u_{n−2})/Δt².
        let dt = self.dt;
        let [u, v, acc] = &mut s.residual;
        for k in 0..u.len() {
            let (un, [unm1, unm2]) = (u[k], s.residual_previous[k]);
            let un1 = s.residual_new[k];
            v[k] = (3.0 * un1 - 4.0 * un + unm1) / (2.0 * dt);
            acc[k] = (2.0 * un1 - 5.0 * un + 4.0 * unm1 - unm2) / (dt * dt);
            s.residual_previous[k] = [un, unm1];
            u[k] = un1;
        }
    }

    fn output_count(&self) -> usize {
        self.phi_out.nrows()
    }

    fn output(&self, s: &ModalState, k: usize) -> [f64; 3] {
        let row = |x: &[f64]| (0..self.modes).map(|j| self.phi_out[(k, j)] * x[j]).sum::<f64>();
        let [u, v, acc] = &s.residual;
        [row(&s.q) + u[k], row(&s.qd) + v[k], row(&s.qdd) + acc[k]]
    }

    fn rail_displacement(&self, s: &ModalState, r: usize) -> f64 {
        let modal: f64 = (0..self.modes).map(|j| self.phi_rail[(r, j)] * s.q[j]).sum();
        modal + s.g.iter().map(|&(t, f)| self.residual_rail[(r, t)] * f).sum::<f64>()
    }

    fn energy(&self, s: &ModalState) -> Option<f64> {
        let e: f64 = (0..self.modes)
            .map(|j| s.qd[j] * s.qd[j] + self.omega2[j] * s.q[j] * s.q[j])
            .sum();
        Some(0.5 * e)
    }
}

#[cfg(test)]
mod effective_tests;
