//! The soil seen from the structure: the boundary-element half-space with the footprints'
//! displacements prescribed and the free surface traction-free, condensed onto the footprints'
//! nodes (paper §2, equilibrium and compatibility at the interface, ref. 21).
//!
//! # The mixed problem of one step
//!
//! The tractions are zero on the free surface and unknown on the footprints; they are
//! interpolated by the 9-node shape functions of the footprint elements only, so they are
//! discontinuous at a footprint's edge (there the node carries the footprint side's traction and
//! the free side's zero). G is therefore integrated over the footprint elements alone
//! ([`assemble_lags`] with the footprint elements loaded) and H over the whole mesh. With M = ½I + H⁰
//! the collocation equations of step n (see [`super::marching`]) read
//!
//! ```text
//! M_F u_F^n + M_S u_S^n − G⁰_F p_F^n = h^n,   h^n = Σ_{q≥1} d_q (G^q p^{n−q} − H^q u^{n−q})
//! ```
//!
//! with F the footprint nodes (displacement known from the structure, traction unknown) and S the
//! free-surface nodes (displacement unknown). The unknowns x = [p_F; u_S] satisfy A x = h^n − M_F u_F^n,
//! A = [−G⁰_F  M_S], factorised once (dense LU). Hence
//!
//! ```text
//! p_F^n = −R X u_F^n + R A⁻¹ h^n,   X = A⁻¹ M_F  (R: the p_F rows)
//! ```
//!
//! The traction p = σ·n (n = +z) is what the structure applies to the soil; the soil applies the
//! nodal forces f = −W p_F to the structure, W the consistent matrix ∫ N_a N_b dΓ over the
//! footprints (per component). So
//!
//! ```text
//! f^n = −S u_F^n + f_h^n,   S = −W R X,   f_h^n = −W R A⁻¹ h^n
//! ```
//!
//! S (3n_F × 3n_F, unsymmetric, dense) joins the structure's effective matrix once per analysis;
//! f_h, which depends on the past only, joins the right-hand side each step. A step is:
//! [`Interface::history_force`] (before the structure's solve), then [`Interface::advance`] with the
//! footprints' new displacements (after it), which completes the step and stores it.

#![allow(clippy::needless_range_loop)]

use faer::Mat;
use faer::linalg::solvers::PartialPivLu;

use super::element::{AdaptiveRule, SurfaceMesh, integrate_rect};
use super::kernels::Medium;
pub use super::lags::{HistoryState, Lags, Storage};
use super::marching::{Block, assemble_lags, damping_factors, default_rule};

/// How an interface's lags are assembled, given which elements carry traction.
type Assembler<'a> = &'a dyn Fn(&(dyn Fn(usize) -> bool + Sync)) -> Option<Lags>;

/// The condensed soil of one surface mesh (module docs).
pub struct Interface {
    nodes: usize,
    dt: f64,
    /// BEM nodes that carry traction (the footprint elements' nodes), ascending.
    footprint: Vec<usize>,
    /// Index in `footprint` of each BEM node.
    slot: Vec<Option<usize>>,
    /// The lag matrices, shared by the interfaces made by [`Interface::at_rest`].
    lags: std::sync::Arc<Lags>,
    damping: Vec<f64>,
    lu: PartialPivLu<f64>,
    /// X = A⁻¹ M_F, 3N × 3n_F.
    response: Mat<f64>,
    /// S = −W R X, 3n_F × 3n_F: force on the structure per footprint displacement (negated).
    stiffness: Mat<f64>,
    /// W, n_F × n_F (the same for each component), m².
    weights: Mat<f64>,
    /// Ring buffers of u^m and p^m (3 per BEM node) of the last `lags.len()` steps.
    history_u: Vec<f64>,
    history_p: Vec<f64>,
    /// What the history sums keep between steps (the lattice's transforms of the past fields).
    kept: HistoryState,
    /// A⁻¹ h^n of the coming step, once [`Interface::history_force`] has run.
    pending: Mat<f64>,
    prepared: bool,
    force: Vec<f64>,
    step: usize,
}

impl Interface {
    /// Assembles the soil of `mesh` (flat, normal +z; the elements tagged with a footprint carry
    /// traction) for `medium`, time step `dt` (s) and material damping α (1/s, Eq. 1), with the
    /// quadrature of [`default_rule`].
    ///
    /// # Panics
    /// If the mesh has no footprint element.
    pub fn new(mesh: &SurfaceMesh, medium: Medium, dt: f64, alpha: f64) -> Self {
        Self::with_rule(mesh, medium, dt, alpha, &default_rule())
    }

    /// As [`Interface::new`] with the quadrature settings `rule`.
    pub fn with_rule(mesh: &SurfaceMesh, medium: Medium, dt: f64, alpha: f64, rule: &AdaptiveRule) -> Self {
        let lags =
            |loaded: &(dyn Fn(usize) -> bool + Sync)| Some(Lags::Pairs(assemble_lags(mesh, &medium, dt, rule, loaded)));
        Self::assembled(mesh, dt, alpha, &lags).expect("the pairs fit every mesh")
    }

    /// As [`Interface::new`] with the lags in `storage`; None for [`Storage::Lattice`] on a mesh
    /// that is not uniform ([`lattice_mesh`](super::element::lattice_mesh) makes one).
    pub fn with_storage(mesh: &SurfaceMesh, medium: Medium, dt: f64, alpha: f64, storage: Storage) -> Option<Self> {
        let rule = default_rule();
        let lags = |loaded: &(dyn Fn(usize) -> bool + Sync)| Lags::assemble(storage, mesh, &medium, dt, &rule, loaded);
        Self::assembled(mesh, dt, alpha, &lags)
    }

    fn assembled(mesh: &SurfaceMesh, dt: f64, alpha: f64, assemble: Assembler<'_>) -> Option<Self> {
        let nodes = mesh.nodes.len();
        let loaded = |e: usize| mesh.footprint[e].is_some();
        let mut footprint: Vec<usize> = (0..mesh.elements.len())
            .filter(|&e| loaded(e))
            .flat_map(|e| mesh.elements[e])
            .collect();
        footprint.sort_unstable();
        footprint.dedup();
        assert!(!footprint.is_empty(), "the soil mesh has no footprint");
        let mut slot = vec![None; nodes];
        for (k, &a) in footprint.iter().enumerate() {
            slot[a] = Some(k);
        }
        let lags = assemble(&loaded)?;
        let dofs = 3 * nodes;
        let nf = footprint.len();
        let weights = footprint_weights(mesh, &footprint, &slot);
        let (lu, response, stiffness) = condense(&footprint, &slot, &weights, &lags, Sum::Step);
        let damping = damping_factors(lags.count(), alpha, dt);
        let mut lags = lags;
        lags.compact(&damping);
        let ring = lags.count();
        let kept = lags.state(1);
        Some(Interface {
            nodes,
            dt,
            footprint,
            slot,
            lags: std::sync::Arc::new(lags),
            damping,
            lu,
            response,
            stiffness,
            weights,
            history_u: vec![0.0; ring * dofs],
            history_p: vec![0.0; ring * dofs],
            kept,
            pending: Mat::zeros(dofs, 1),
            prepared: false,
            force: vec![0.0; 3 * nf],
            step: 0,
        })
    }

    /// A new interface on the same soil, at rest: it shares the lag matrices (the costly part,
    /// 1.5 GB for the paper's soil) and copies the step's factorisation, so the analyses of one
    /// case assemble their soil once.
    pub fn at_rest(&self) -> Interface {
        Interface {
            nodes: self.nodes,
            dt: self.dt,
            footprint: self.footprint.clone(),
            slot: self.slot.clone(),
            lags: self.lags.clone(),
            damping: self.damping.clone(),
            lu: self.lu.clone(),
            response: self.response.clone(),
            stiffness: self.stiffness.clone(),
            weights: self.weights.clone(),
            history_u: vec![0.0; self.history_u.len()],
            history_p: vec![0.0; self.history_p.len()],
            kept: self.lags.state(1),
            pending: Mat::zeros(self.pending.nrows(), 1),
            prepared: false,
            force: vec![0.0; self.force.len()],
            step: 0,
        }
    }

    /// The BEM nodes that carry traction, ascending: the order of the footprint DOFs (3 per node,
    /// x, y, z) of [`Interface::stiffness`], [`Interface::history_force`] and
    /// [`Interface::advance`].
    pub fn footprint_nodes(&self) -> &[usize] {
        &self.footprint
    }

    /// S (N/m): the soil's force on the structure at the footprint nodes is −S u_F + f_h.
    pub fn stiffness(&self) -> faer::MatRef<'_, f64> {
        self.stiffness.as_ref()
    }

    /// The consistent matrix W = ∫ N_a N_b dΓ over the footprints (m²), footprint node order.
    pub fn weights(&self) -> faer::MatRef<'_, f64> {
        self.weights.as_ref()
    }

    /// The history part f_h (N, 3 per footprint node) of the soil's force on the structure at
    /// the coming step, from the stored past. Idempotent until [`Interface::advance`].
    pub fn history_force(&mut self) -> &[f64] {
        if !self.prepared {
            let n = self.step + 1;
            let rhs = self.pending.col_as_slice_mut(0);
            let history = [self.history_u.as_slice(), self.history_p.as_slice()];
            self.lags
                .history_into(&mut self.kept, &self.damping, history, n, 1, rhs);
            crate::fem::seq::lu_solve_in_place(&self.lu, self.pending.as_mut());
            let nf = self.footprint.len();
            self.force.fill(0.0);
            for r in 0..nf {
                for (s, &b) in self.footprint.iter().enumerate() {
                    let w = self.weights[(r, s)];
                    for i in 0..3 {
                        self.force[3 * r + i] -= w * self.pending[(3 * b + i, 0)];
                    }
                }
            }
            self.prepared = true;
        }
        &self.force
    }

    /// Completes the step with the footprints' displacements `u_f` (m, 3 per footprint node):
    /// solves for the footprint tractions and the free surface's displacements and stores them.
    /// Returns the soil's force on the structure at the footprint nodes, −S u_F + f_h (N).
    ///
    /// # Panics
    /// If `u_f` does not have 3 entries per footprint node.
    pub fn advance(&mut self, u_f: &[f64]) -> &[f64] {
        let nf = self.footprint.len();
        assert_eq!(u_f.len(), 3 * nf, "3 displacement components per footprint node");
        self.history_force();
        let dofs = 3 * self.nodes;
        // x = A⁻¹ h − X u_F.
        for c in 0..3 * nf {
            let v = u_f[c];
            if v != 0.0 {
                for d in 0..dofs {
                    self.pending[(d, 0)] -= self.response[(d, c)] * v;
                }
            }
        }
        self.step += 1;
        let ring = self.lags.count();
        let s = self.step % ring;
        let u = &mut self.history_u[s * dofs..(s + 1) * dofs];
        let p = &mut self.history_p[s * dofs..(s + 1) * dofs];
        for a in 0..self.nodes {
            for i in 0..3 {
                let x = self.pending[(3 * a + i, 0)];
                match self.slot[a] {
                    Some(k) => {
                        u[3 * a + i] = u_f[3 * k + i];
                        p[3 * a + i] = x;
                    }
                    None => {
                        u[3 * a + i] = x;
                        p[3 * a + i] = 0.0;
                    }
                }
            }
        }
        for r in 0..3 * nf {
            let mut acc = 0.0;
            for c in 0..3 * nf {
                acc += self.stiffness[(r, c)] * u_f[c];
            }
            self.force[r] -= acc;
        }
        self.prepared = false;
        &self.force
    }

    /// Displacements (3 per BEM node, m) and tractions (3 per BEM node, Pa) of the last step.
    pub fn state(&self) -> (&[f64], &[f64]) {
        let dofs = 3 * self.nodes;
        let s = self.step % self.lags.count();
        (
            &self.history_u[s * dofs..(s + 1) * dofs],
            &self.history_p[s * dofs..(s + 1) * dofs],
        )
    }

    /// Number of stored matrix entries of all lags (per node pair: 2 blocks of 9 per kept
    /// triple; on a lattice: 2 × 9 blocks of 9 per kept offset).
    pub fn stored_entries(&self) -> usize {
        self.lags.stored_entries()
    }

    /// Number of stored lags.
    pub fn lag_count(&self) -> usize {
        self.lags.count()
    }

    /// How the lags are stored.
    pub fn storage(&self) -> Storage {
        match *self.lags {
            Lags::Pairs(_) => Storage::Pairs,
            Lags::Lattice(..) => Storage::Lattice,
        }
    }

    /// Steps taken.
    pub fn steps(&self) -> usize {
        self.step
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
}

/// Which lags a mixed system sums: lag 0 (the step's), or every lag with its damping factor
/// (the marching's static limit).
#[derive(Clone, Copy)]
enum Sum<'a> {
    Step,
    Static(&'a [f64]),
}

/// The mixed system of the condensation from a weighted sum of lags, Σ w_q (G^q, H^q), with ½I
/// added to H: A = [−G_F  M_S], X = A⁻¹ M_F and S = −W R X (module docs).
fn condense(
    footprint: &[usize],
    slot: &[Option<usize>],
    weights: &Mat<f64>,
    lags: &Lags,
    sum: Sum<'_>,
) -> (PartialPivLu<f64>, Mat<f64>, Mat<f64>) {
    let nodes = slot.len();
    let dofs = 3 * nodes;
    let nf = footprint.len();
    // A = [−G_F  M_S] in the unknowns' order (the DOFs of the nodes), and M_F.
    let mut a = Mat::<f64>::zeros(dofs, dofs);
    let mut m_f = Mat::<f64>::zeros(dofs, 3 * nf);
    for b in 0..nodes {
        if slot[b].is_none() {
            for i in 0..3 {
                a[(3 * b + i, 3 * b + i)] = 0.5;
            }
        }
    }
    for (k, &b) in footprint.iter().enumerate() {
        for i in 0..3 {
            m_f[(3 * b + i, 3 * k + i)] = 0.5;
        }
    }
    for row in 0..nodes {
        let mut add = |b: usize, g: Option<&Block>, h: &Block, weight: f64| {
            for k in 0..3 {
                for i in 0..3 {
                    let h = weight * h[3 * k + i];
                    match slot[b] {
                        Some(s) => {
                            if let Some(g) = g {
                                a[(3 * row + k, 3 * b + i)] -= weight * g[3 * k + i];
                            }
                            m_f[(3 * row + k, 3 * s + i)] += h;
                        }
                        None => a[(3 * row + k, 3 * b + i)] += h,
                    }
                }
            }
        };
        match sum {
            Sum::Step => lags.visit_row(0, row, &mut |b, g, h| add(b, g, h, 1.0)),
            Sum::Static(damping) => lags.visit_static_row(row, damping, &mut add),
        }
    }
    let lu = a.partial_piv_lu();
    let mut response = m_f;
    crate::fem::seq::lu_solve_in_place(&lu, response.as_mut());
    // S = −W R X.
    let mut stiffness = Mat::<f64>::zeros(3 * nf, 3 * nf);
    for r in 0..nf {
        for (s, &b) in footprint.iter().enumerate() {
            let w = weights[(r, s)];
            if w == 0.0 {
                continue;
            }
            for i in 0..3 {
                for c in 0..3 * nf {
                    stiffness[(3 * r + i, c)] -= w * response[(3 * b + i, c)];
                }
            }
        }
    }
    (lu, response, stiffness)
}

/// The static limit of the marching: the state it keeps when the footprints are held still
/// forever, from M u + Σ_{q≥1} d_q H^q u = Σ_{q≥0} d_q G^q p (every lag summed with its damping
/// factor d_q), and its condensed stiffness S_∞. A state found from it is a fixed point of the
/// marching, so a passage can start from rest on the soil ([`Interface::hold`]).
pub struct StaticLimit {
    /// X_∞ = A_∞⁻¹ M_F,∞.
    response: Mat<f64>,
    /// S_∞ (N/m): the soil's static force on the structure is −S_∞ u_F.
    pub stiffness: Mat<f64>,
}

impl Interface {
    /// The marching's static limit (see [`StaticLimit`]): one dense LU of the summed system.
    pub fn static_limit(&self) -> StaticLimit {
        let sum = Sum::Static(&self.damping);
        let (_, response, stiffness) = condense(&self.footprint, &self.slot, &self.weights, &self.lags, sum);
        StaticLimit { response, stiffness }
    }

    /// Puts the soil at rest under the footprint displacements `u_f` (3 per footprint node),
    /// held since forever: the static state of `limit` fills every stored step, so the marching
    /// carries on from it without a transient. Returns the soil's force on the structure,
    /// −S_∞ u_F (N).
    pub fn hold(&mut self, limit: &StaticLimit, u_f: &[f64]) -> &[f64] {
        let nf = self.footprint.len();
        assert_eq!(u_f.len(), 3 * nf, "3 displacement components per footprint node");
        let dofs = 3 * self.nodes;
        let mut x = vec![0.0; dofs];
        for (c, &v) in u_f.iter().enumerate() {
            if v != 0.0 {
                for (d, xd) in x.iter_mut().enumerate() {
                    *xd -= limit.response[(d, c)] * v;
                }
            }
        }
        let ring = self.lags.count();
        for s in 0..ring {
            let u = &mut self.history_u[s * dofs..(s + 1) * dofs];
            let p = &mut self.history_p[s * dofs..(s + 1) * dofs];
            for a in 0..self.nodes {
                for i in 0..3 {
                    match self.slot[a] {
                        Some(k) => {
                            u[3 * a + i] = u_f[3 * k + i];
                            p[3 * a + i] = x[3 * a + i];
                        }
                        None => {
                            u[3 * a + i] = x[3 * a + i];
                            p[3 * a + i] = 0.0;
                        }
                    }
                }
            }
        }
        self.step = self.step.max(ring);
        self.kept.clear();
        self.prepared = false;
        for r in 0..3 * nf {
            self.force[r] = -(0..3 * nf).map(|c| limit.stiffness[(r, c)] * u_f[c]).sum::<f64>();
        }
        &self.force
    }
}

impl Interface {
    /// The soil's response to held unit motions of the footprints: column j of `shapes`
    /// (3 per footprint node, in [`Interface::footprint_nodes`] order) is imposed at step 1 and
    /// held, from rest. Returns E_k (r × r, r = `shapes.ncols()`) for k = 0 … `steps` − 1, the
    /// generalised force shapesᵀ(−f) that holds the footprints k steps after the step, N/m
    /// (f the soil's force on the structure); E_0 = shapesᵀ S shapes. All r motions march
    /// together, so the lags are read once a step for all of them. This interface's own state
    /// is untouched. After each step `done` sees the responses so far and may stop the march
    /// early by returning true.
    pub fn step_response(
        &self,
        shapes: faer::MatRef<'_, f64>,
        steps: usize,
        done: &mut dyn FnMut(&[Mat<f64>]) -> bool,
    ) -> Vec<Mat<f64>> {
        let nf = self.footprint.len();
        assert_eq!(shapes.nrows(), 3 * nf, "3 displacement components per footprint node");
        let r = shapes.ncols();
        let dofs = 3 * self.nodes;
        let ring = self.lags.count();
        // X u_F for the held motions.
        let held = &self.response * shapes;
        let carries: Vec<bool> = self.slot.iter().map(Option::is_some).collect();
        let width = dofs * r;
        let mut history_u = vec![0.0; ring * width];
        let mut history_p = vec![0.0; ring * width];
        let mut rhs = vec![0.0; width];
        let mut x = Mat::<f64>::zeros(dofs, r);
        let mut minus_f = Mat::<f64>::zeros(3 * nf, r);
        let mut out = Vec::with_capacity(steps);
        let mut kept = self.lags.state(r);
        for n in 1..=steps {
            let history = [history_u.as_slice(), history_p.as_slice()];
            self.lags
                .history_columns_into(&mut kept, &self.damping, history, n, 1, r, &carries, &mut rhs);
            for d in 0..dofs {
                for c in 0..r {
                    x[(d, c)] = rhs[d * r + c];
                }
            }
            crate::fem::seq::lu_solve_in_place(&self.lu, x.as_mut());
            for c in 0..r {
                for d in 0..dofs {
                    x[(d, c)] -= held[(d, c)];
                }
            }
            let s = n % ring;
            let u = &mut history_u[s * width..(s + 1) * width];
            let p = &mut history_p[s * width..(s + 1) * width];
            for a in 0..self.nodes {
                for i in 0..3 {
                    let d = 3 * a + i;
                    for c in 0..r {
                        match self.slot[a] {
                            Some(k) => {
                                u[d * r + c] = shapes[(3 * k + i, c)];
                                p[d * r + c] = x[(d, c)];
                            }
                            None => {
                                u[d * r + c] = x[(d, c)];
                                p[d * r + c] = 0.0;
                            }
                        }
                    }
                }
            }
            // −f = W R x at the footprint nodes, then E = shapesᵀ (−f).
            minus_f.fill(0.0);
            for row in 0..nf {
                for (col, &b) in self.footprint.iter().enumerate() {
                    let w = self.weights[(row, col)];
                    if w == 0.0 {
                        continue;
                    }
                    for i in 0..3 {
                        for c in 0..r {
                            minus_f[(3 * row + i, c)] += w * x[(3 * b + i, c)];
                        }
                    }
                }
            }
            out.push(shapes.transpose() * &minus_f);
            if done(&out) {
                break;
            }
        }
        out
    }
}

/// W_ab = ∫ N_a N_b dΓ over the footprint elements, in footprint order (4×4 Gauss points:
/// exact for straight-sided elements).
fn footprint_weights(mesh: &SurfaceMesh, footprint: &[usize], slot: &[Option<usize>]) -> Mat<f64> {
    let nf = footprint.len();
    let mut w = Mat::<f64>::zeros(nf, nf);
    for e in 0..mesh.elements.len() {
        if mesh.footprint[e].is_none() {
            continue;
        }
        let coords = mesh.element_coords(e);
        let nodes = mesh.elements[e];
        integrate_rect(&coords, [-1.0, 1.0], [-1.0, 1.0], 4, |p, da| {
            for a in 0..9 {
                for b in 0..9 {
                    let (Some(ra), Some(rb)) = (slot[nodes[a]], slot[nodes[b]]) else {
                        continue;
                    };
                    w[(ra, rb)] += p.shape[a] * p.shape[b] * da;
                }
            }
        });
    }
    w
}

/// Static vertical stiffness (N/m) of a rigid footprint on the soil from the marching itself:
/// the footprint nodes are moved down by a ramp to w₀ over `ramp` steps and held; returns the
/// total vertical force of the soil on the footprint per unit settlement at every step, N/m
/// (its late-time value is the static stiffness when α = 0).
pub fn rigid_vertical_history(interface: &mut Interface, ramp: usize, steps: usize) -> Vec<f64> {
    let w0 = -1e-3;
    let w = |n: usize| w0 * (n as f64 / ramp.max(1) as f64).min(1.0);
    rigid_vertical_forces(interface, &w, steps)
        .into_iter()
        .enumerate()
        .map(|(i, fz)| fz / (-w(i + 1)))
        .collect()
}

/// The total vertical force of the soil on the footprint (N) at steps 1 … `steps`, its nodes all
/// moved vertically by `w(n)` (m, upward positive) at step n.
pub fn rigid_vertical_forces(interface: &mut Interface, w: &dyn Fn(usize) -> f64, steps: usize) -> Vec<f64> {
    let nf = interface.footprint_nodes().len();
    let mut u = vec![0.0; 3 * nf];
    (1..=steps)
        .map(|n| {
            let wn = w(n);
            for k in 0..nf {
                u[3 * k + 2] = wn;
            }
            let f = interface.advance(&u);
            (0..nf).map(|k| f[3 * k + 2]).sum()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bem::element::surface_mesh;

    const SOIL: Medium = crate::bem::kernels::PAPER_SOIL;

    /// W sums to the footprint's area: Σ_ab W_ab = ∫ (Σ N_a)(Σ N_b) dΓ = A.
    #[test]
    fn weights_sum_to_the_area() {
        let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.5, 1.5])], &[], 1.0, 1.0);
        let nodes = {
            let mut v: Vec<usize> = (0..mesh.elements.len())
                .filter(|&e| mesh.footprint[e].is_some())
                .flat_map(|e| mesh.elements[e])
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let mut slot = vec![None; mesh.nodes.len()];
        for (k, &a) in nodes.iter().enumerate() {
            slot[a] = Some(k);
        }
        let w = footprint_weights(&mesh, &nodes, &slot);
        let total: f64 = (0..nodes.len())
            .flat_map(|r| (0..nodes.len()).map(move |c| (r, c)))
            .map(|(r, c)| w[(r, c)])
            .sum();
        assert!((total - 6.0).abs() < 1e-12, "{total}");
    }

    /// With the footprint held still the soil stays at rest: the history force is zero and the
    /// free surface does not move.
    #[test]
    fn at_rest_stays_at_rest() {
        let mesh = surface_mesh(0.0, &[([-0.5, 0.5], [-0.5, 0.5])], &[], 1.0, 1.0);
        let mut soil = Interface::new(&mesh, SOIL, 0.5 / SOIL.cp, 0.0);
        let nf = soil.footprint_nodes().len();
        for _ in 0..5 {
            assert!(soil.history_force().iter().all(|&f| f == 0.0));
            soil.advance(&vec![0.0; 3 * nf]);
        }
        assert!(soil.state().0.iter().all(|&u| u == 0.0));
    }
}

#[cfg(test)]
mod static_tests {
    use super::*;
    use crate::bem::element::surface_mesh;
    use crate::bem::kernels::PAPER_SOIL;

    /// The batched step response is the single-column marching's (a rigid settlement by
    /// `rigid_vertical_history`, whose code path is the per-step `advance`), column by column,
    /// and tends to the static limit.
    #[test]
    fn step_response_matches_the_marching_and_tends_to_the_static_limit() {
        let mesh = surface_mesh(0.0, &[([-0.5, 0.5], [-0.5, 0.5])], &[], 1.0, 1.0);
        let dt = 0.5 / PAPER_SOIL.cp;
        let soil = Interface::new(&mesh, PAPER_SOIL, dt, 0.0);
        let nf = soil.footprint_nodes().len();
        // Column 0: a rigid settlement; column 1: a rigid horizontal slide along x; column 2
        // their sum (linearity across the batch).
        let mut shapes = Mat::<f64>::zeros(3 * nf, 3);
        for k in 0..nf {
            shapes[(3 * k + 2, 0)] = 1.0;
            shapes[(3 * k, 1)] = 1.0;
            shapes[(3 * k + 2, 2)] = 1.0;
            shapes[(3 * k, 2)] = 1.0;
        }
        let steps = 400;
        let e = soil.step_response(shapes.as_ref(), steps, &mut |_| false);
        let mut marched = Interface::new(&mesh, PAPER_SOIL, dt, 0.0);
        let vertical = rigid_vertical_history(&mut marched, 1, steps);
        let scale = vertical.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (k, v) in vertical.iter().enumerate() {
            assert!(
                (e[k][(0, 0)] - v).abs() < 1e-10 * scale,
                "step {k}: {} against {v}",
                e[k][(0, 0)]
            );
            // Column 2 = column 0 + column 1, row by row.
            for row in 0..3 {
                let sum = e[k][(row, 0)] + e[k][(row, 1)];
                assert!((e[k][(row, 2)] - sum).abs() < 1e-10 * scale, "linearity at step {k}");
            }
        }
        let limit = soil.static_limit();
        let statics = shapes.transpose() * &limit.stiffness * &shapes;
        let late = &e[steps - 1];
        for (i, j) in [(0, 0), (1, 1)] {
            assert!(
                (late[(i, j)] - statics[(i, j)]).abs() < 2e-3 * statics[(i, j)].abs(),
                "({i}, {j}): late {} against static {}",
                late[(i, j)],
                statics[(i, j)]
            );
        }
    }

    /// The static limit is the late-time stiffness of the marching, and a held state stays put.
    #[test]
    fn held_state_is_a_fixed_point_and_its_stiffness_the_late_time_one() {
        let mesh = surface_mesh(0.0, &[([-0.5, 0.5], [-0.5, 0.5])], &[], 1.0, 1.0);
        let dt = 0.5 / PAPER_SOIL.cp;
        let mut marched = Interface::new(&mesh, PAPER_SOIL, dt, 0.0);
        let limit = marched.static_limit();
        let nf = marched.footprint_nodes().len();
        // Late-time vertical stiffness of a slowly imposed rigid settlement.
        let history = rigid_vertical_history(&mut marched, 20, 400);
        let late = *history.last().unwrap();
        let mut u = vec![0.0; 3 * nf];
        for k in 0..nf {
            u[3 * k + 2] = -1e-3;
        }
        let statics: f64 = (0..nf)
            .map(|r| -(0..3 * nf).map(|c| limit.stiffness[(3 * r + 2, c)] * u[c]).sum::<f64>())
            .sum::<f64>()
            / 1e-3;
        assert!(
            (statics - late).abs() < 2e-3 * late,
            "static {statics} against late-time {late}"
        );
        // Held, then marched with the same displacement: the force does not move.
        let mut held = Interface::new(&mesh, PAPER_SOIL, dt, 0.0);
        let f0: Vec<f64> = held.hold(&limit, &u).to_vec();
        let scale = f0.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for step in 0..300 {
            let f = held.advance(&u);
            let drift = f.iter().zip(&f0).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            if step % 20 == 0 {
                println!("step {step}: drift {:.3e}", drift / scale);
            }
            assert!(drift < 1e-9 * scale, "drift {drift} of {scale} at step {step}");
        }
    }
}
