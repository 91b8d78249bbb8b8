//! The soil reduced to the footings' rigid motions: the precomputed foundation response of the
//! reduced path on the soil (docs/design/soil.md, "The soil reduced to the footings").
//!
//! **Reduction.** Each footing moves as a rigid body at its base: q (6 per footing: u_x, u_y,
//! u_z and the rotations θ_x, θ_y, θ_z about the centre of its base) with base displacements
//! u_b = R q. The structure's bases stay elastic; the soil sees their least-squares rigid fit
//! q = P u_b, P = (RᵀR)⁻¹Rᵀ per footing, and gives back the forces Pᵀ Q, so the two exchange the
//! same work and a rigid motion is passed on exactly (P R = I). The paper's footing is 1 m of
//! concrete 25 times stiffer than its soil (E 20 GPa against 2ρC_s²(1 + ν) = 0.81 GPa) over a
//! 3 m length, and a rigid footing is the usual engineering model of such; on the test case the
//! rigid fit changes the deck's peak by 0.2 % (docs/design/soil.md).
//!
//! **Response.** The soil is linear and time-invariant, so its generalised force Q^n (mid-step,
//! as the boundary elements' traction, module `soil`) is a convolution of the footings' past
//! motion. The step response E_k (r × r, [`Interface::step_response`]: the force that holds a
//! unit motion k steps after it was imposed) is marched once, all r motions together, until it
//! has settled on the marching's static limit E_∞ ([`StaticLimit`](crate::bem::coupling::StaticLimit));
//! beyond the last step L it is taken as E_∞. With Δq^m = q^m − q^{m−1}:
//!
//! ```text
//! Q^n = −Σ_{k<L} E_k Δq^{n−k} − E_∞ q^{n−L} = −Σ_{k=0}^{L} D_k q^{n−k},
//! D_0 = E_0,  D_k = E_k − E_{k−1} (0 < k < L),  D_L = E_∞ − E_{L−1}
//! ```
//!
//! so Σ D_k = E_∞ and a footing held still carries exactly the static force. The structure's
//! equilibrium at t_n takes Q(t_n) = 1.5 Q^n − 0.5 Q^{n−1}, as on the full path. E_∞ is
//! replaced by its symmetric part (the collocation's is not exactly symmetric; the dropped skew
//! part is reported), so the modes of K + Pᵀ E_∞ P exist for the modal path.
//!
//! A step then costs L products of r × r blocks (r = 12 for two footings), against a read of
//! every lag matrix of the boundary elements (1.5 GB for the paper case) on the full path.

use faer::Mat;

use crate::bridge::model::Foundation as Footing;
use crate::fem::sparse::{InterfaceStiffness, SparseMatrix};

use super::FoundationError;
use super::soil::SoilCoupling;

/// Rigid motions per footing.
pub const MOTIONS: usize = 6;

/// When the step response counts as settled.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    /// Largest |E_k − E_∞|_ij / √(E_∞,ii E_∞,jj) accepted.
    pub tolerance: f64,
    /// For this many steps in a row.
    pub hold: usize,
    /// At most this many steps.
    pub max_steps: usize,
}

impl Default for Settings {
    /// 1e-3 for 50 steps, at most 3000 steps.
    fn default() -> Self {
        Settings {
            tolerance: 1e-3,
            hold: 50,
            max_steps: 3000,
        }
    }
}

/// The soil under rigid footings, reduced (module docs). Small: it is cloned freely.
#[derive(Clone, Debug)]
pub struct FootingResponse {
    /// Model DOFs of the footing bases (3 per node), the columns of `map`.
    pub dofs: Vec<usize>,
    /// P (r × n_b): the footings' rigid motions fitted to their bases' displacements.
    pub map: Mat<f64>,
    /// D_0 … D_L (r × r), N/m (N, N m per unit motion): Q^n = −Σ D_k q^{n−k}.
    pub kernel: Vec<Mat<f64>>,
    /// E_∞ (symmetric part), the soil's static stiffness on the rigid motions.
    pub statics: Mat<f64>,
    /// The coupled time step, s.
    pub dt: f64,
    /// max |E_{L−1} − E_∞| relative (as in [`Settings::tolerance`]).
    pub settled: f64,
    /// max |E_∞ − E_∞ᵀ| / 2 relative: the skew part dropped.
    pub skew: f64,
}

/// R (n_b × 6 per footing) in the order of the bases' DOFs (footing, node, component), and those
/// DOFs' model indices.
fn rigid_motions(
    footings: &[Footing],
    dofs: &crate::fem::model::Dofs,
) -> Result<(Vec<usize>, Mat<f64>), FoundationError> {
    let model = super::soil::base_dofs(footings, dofs)?;
    let mut rows: Vec<(usize, usize, [f64; 2])> = Vec::with_capacity(model.len());
    for (f_index, f) in footings.iter().enumerate() {
        let xc = 0.5 * (f.x[0] + f.x[f.x.len() - 1]);
        let yc = 0.5 * (f.y[0] + f.y[f.y.len() - 1]);
        for n in 0..f.nodes.len() {
            let (i, j) = (n % f.x.len(), n / f.x.len());
            for comp in 0..3 {
                rows.push((f_index, comp, [f.x[i] - xc, f.y[j] - yc]));
            }
        }
    }
    let mut r = Mat::<f64>::zeros(rows.len(), MOTIONS * footings.len());
    for (row, &(f, comp, [dx, dy])) in rows.iter().enumerate() {
        let c = MOTIONS * f;
        // Translation, then θ × (x − x_c) with the base at the centre's height.
        r[(row, c + comp)] = 1.0;
        match comp {
            0 => r[(row, c + 5)] = -dy,
            1 => r[(row, c + 5)] = dx,
            _ => {
                r[(row, c + 3)] = dy;
                r[(row, c + 4)] = -dx;
            }
        }
    }
    Ok((model, r))
}

/// P = (RᵀR)⁻¹Rᵀ (R's footings do not share rows, so this is the per-footing fit).
fn fit(r: &Mat<f64>) -> Result<Mat<f64>, FoundationError> {
    let rtr = r.transpose() * r;
    let lu = rtr.partial_piv_lu();
    let mut p = r.transpose().to_owned();
    crate::fem::seq::lu_solve_in_place(&lu, p.as_mut());
    if p.col_iter().flat_map(|c| c.iter().copied()).any(|v| !v.is_finite()) {
        return Err(FoundationError::TooFewBaseNodes);
    }
    Ok(p)
}

/// The relative distance of E from E_∞ (module docs, [`Settings::tolerance`]).
fn distance(e: &Mat<f64>, limit: &Mat<f64>) -> f64 {
    let r = e.nrows();
    let mut worst = 0.0f64;
    for i in 0..r {
        for j in 0..r {
            let scale = (limit[(i, i)] * limit[(j, j)]).abs().sqrt();
            if scale > 0.0 {
                worst = worst.max((e[(i, j)] - limit[(i, j)]).abs() / scale);
            }
        }
    }
    worst
}

impl FootingResponse {
    /// Reduces the soil of `soil` under `footings` (the model's, whose bases it couples): the
    /// static limit, then the step response of every rigid motion marched until it has settled
    /// (`settings`). `progress` is called with each step.
    pub fn new(
        soil: &mut SoilCoupling,
        footings: &[Footing],
        dofs: &crate::fem::model::Dofs,
        settings: Settings,
        progress: &dyn Fn(usize),
    ) -> Result<FootingResponse, FoundationError> {
        let (model, r) = rigid_motions(footings, dofs)?;
        if model != soil.stiffness.dofs {
            return Err(FoundationError::OtherDofs);
        }
        let map = fit(&r)?;
        let shapes = &soil.stiffness.t * &r;
        let statics_full = soil.static_stiffness();
        let limit = shapes.transpose() * &statics_full.s * &shapes;
        let mut run = 0usize;
        let steps = soil
            .interface
            .step_response(shapes.as_ref(), settings.max_steps, &mut |e: &[Mat<f64>]| {
                progress(e.len());
                let last = e.last().expect("a step");
                if distance(last, &limit) < settings.tolerance {
                    run += 1;
                } else {
                    run = 0;
                }
                run >= settings.hold
            });
        let response = Self::from_steps(model, map, &steps, &limit, soil.dt);
        if response.settled > settings.tolerance {
            return Err(FoundationError::NotSettled {
                steps: response.length(),
                off: response.settled,
                tolerance: settings.tolerance,
            });
        }
        Ok(response)
    }

    /// The response from the step responses E_0 … E_{L−1} and the static limit E_∞ (module
    /// docs).
    pub fn from_steps(dofs: Vec<usize>, map: Mat<f64>, steps: &[Mat<f64>], limit: &Mat<f64>, dt: f64) -> Self {
        let n = limit.nrows();
        let statics = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (limit[(i, j)] + limit[(j, i)]));
        let skew = distance(&statics, limit);
        let settled = steps.last().map_or(f64::INFINITY, |e| distance(e, limit));
        let mut kernel = Vec::with_capacity(steps.len() + 1);
        kernel.push(steps[0].clone());
        for k in 1..steps.len() {
            kernel.push(&steps[k] - &steps[k - 1]);
        }
        kernel.push(&statics - steps.last().expect("a step"));
        FootingResponse {
            dofs,
            map,
            kernel,
            statics,
            dt,
            settled,
            skew,
        }
    }

    /// Number of rigid motions r.
    pub fn motions(&self) -> usize {
        self.statics.nrows()
    }

    /// Steps L the response is marched over.
    pub fn length(&self) -> usize {
        self.kernel.len() - 1
    }

    /// The soil's step stiffness and static stiffness on the bases (Pᵀ 1.5 D_0 P and Pᵀ E_∞ P)
    /// for [`FullStructure::with_soil`](crate::interaction::structure::FullStructure::with_soil).
    pub fn interface(&self) -> (InterfaceStiffness, InterfaceStiffness) {
        let with = |s: Mat<f64>| InterfaceStiffness {
            dofs: self.dofs.clone(),
            t: self.map.clone(),
            s,
        };
        (with(&self.kernel[0] * faer::Scale(1.5)), with(self.statics.clone()))
    }

    /// K + Pᵀ E_∞ P: the structure's stiffness on the soil's static stiffness (the modal path's
    /// modes are of it).
    pub fn stiffness_on_soil(&self, k: &SparseMatrix) -> SparseMatrix {
        let block = self.map.transpose() * &self.statics * &self.map;
        let added = crate::fem::sparse::dense_block(k.nrows(), &self.dofs, block.as_ref());
        crate::fem::sparse::combine(&[(1.0, k), (1.0, &added)])
    }
}

/// The marching state of a reduced soil: the footings' last L + 1 motions and the last force.
#[derive(Clone, Debug)]
pub struct FootingState {
    /// q^m at slot m % (L + 1).
    ring: Vec<f64>,
    /// The last completed step m (at least L + 1, so that every slot is a past step).
    step: usize,
    /// Σ_{k≥1} D_k q^{n−k} of the coming step n.
    history: Vec<f64>,
    /// The known force of the coming step, −1.5 · history − 0.5 Q^{n−1}.
    known: Vec<f64>,
    /// Q^{n−1}.
    previous: Vec<f64>,
    prepared: bool,
}

impl FootingState {
    /// At rest.
    pub fn new(response: &FootingResponse) -> Self {
        let (r, l) = (response.motions(), response.length());
        FootingState {
            ring: vec![0.0; (l + 1) * r],
            step: l + 1,
            history: vec![0.0; r],
            known: vec![0.0; r],
            previous: vec![0.0; r],
            prepared: false,
        }
    }

    /// The known part of Q(t_n) for the coming step (N, N m per motion): Q(t_n) = known −
    /// 1.5 D_0 q^n. Idempotent until [`FootingState::advance`].
    pub fn known(&mut self, response: &FootingResponse) -> &[f64] {
        if !self.prepared {
            let r = response.motions();
            let slots = response.length() + 1;
            let n = self.step + 1;
            self.history.fill(0.0);
            for (k, d) in response.kernel.iter().enumerate().skip(1) {
                let s = (n - k) % slots;
                let q = &self.ring[s * r..(s + 1) * r];
                for (j, &v) in q.iter().enumerate() {
                    let col = d.col(j);
                    if v != 0.0 {
                        for i in 0..r {
                            self.history[i] += col[i] * v;
                        }
                    }
                }
            }
            for i in 0..r {
                self.known[i] = -1.5 * self.history[i] - 0.5 * self.previous[i];
            }
            self.prepared = true;
        }
        &self.known
    }

    /// Completes the step with the footings' new motions q^n.
    pub fn advance(&mut self, response: &FootingResponse, q: &[f64]) {
        self.known(response);
        let r = response.motions();
        self.step += 1;
        let s = self.step % (response.length() + 1);
        self.ring[s * r..(s + 1) * r].copy_from_slice(q);
        let d0 = &response.kernel[0];
        for i in 0..r {
            let instantaneous: f64 = (0..r).map(|j| d0[(i, j)] * q[j]).sum();
            self.previous[i] = -instantaneous - self.history[i];
        }
        self.prepared = false;
    }

    /// At rest under the motions q, held since forever: the force is −E_∞ q.
    pub fn hold(&mut self, response: &FootingResponse, q: &[f64]) {
        let r = response.motions();
        for slot in self.ring.chunks_mut(r) {
            slot.copy_from_slice(q);
        }
        for i in 0..r {
            self.previous[i] = -(0..r).map(|j| response.statics[(i, j)] * q[j]).sum::<f64>();
        }
        self.prepared = false;
    }

    /// Q^{n−1}: the soil's generalised force of the last step (N, N m).
    pub fn force(&self) -> &[f64] {
        &self.previous
    }
}

/// The reduced soil as the full path's foundation (its step and static stiffness from
/// [`FootingResponse::interface`]).
pub struct ReducedFoundation {
    response: FootingResponse,
    state: FootingState,
    map: InterfaceStiffness,
    q: Vec<f64>,
}

impl ReducedFoundation {
    pub fn new(response: FootingResponse) -> Self {
        let map = response.interface().1;
        ReducedFoundation {
            state: FootingState::new(&response),
            q: vec![0.0; response.motions()],
            map,
            response,
        }
    }
}

impl super::Foundation for ReducedFoundation {
    fn add_known_force(&mut self, f: &mut faer::Col<f64>) {
        let known = self.state.known(&self.response);
        self.map.spread_add(known, f);
    }

    fn advance(&mut self, u: &faer::Col<f64>) {
        self.map.restrict_into(u, &mut self.q);
        self.state.advance(&self.response, &self.q);
    }

    fn hold(&mut self, u: &faer::Col<f64>) {
        self.map.restrict_into(u, &mut self.q);
        self.state.hold(&self.response, &self.q);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_motion(steps: &[f64], limit: f64) -> FootingResponse {
        let e: Vec<Mat<f64>> = steps.iter().map(|&v| Mat::from_fn(1, 1, |_, _| v)).collect();
        FootingResponse::from_steps(
            vec![0],
            Mat::from_fn(1, 1, |_, _| 1.0),
            &e,
            &Mat::from_fn(1, 1, |_, _| limit),
            1e-3,
        )
    }

    /// A spring k with a dashpot c, discretised as the soil's mid-step force is (the dashpot on
    /// the step's mean velocity): its step response is E_0 = k + c/Δt, then k. The convolution
    /// gives Q^n = −k q^n − c (q^n − q^{n−1})/Δt for any motion, and Q(t_n) = 1.5 Q^n − 0.5 Q^{n−1}
    /// once the known part is added to −1.5 D_0 q^n.
    #[test]
    fn a_spring_and_dashpot_is_convolved_exactly() {
        let (k, c, dt) = (3.0e8, 2.0e6, 1e-3);
        let r = one_motion(&[k + c / dt, k, k, k], k);
        assert_eq!(r.length(), 4);
        let sum: f64 = r.kernel.iter().map(|d| d[(0, 0)]).sum();
        assert!((sum - k).abs() < 1e-6 * k, "Σ D_k = E_∞");
        let mut state = FootingState::new(&r);
        let q = |n: usize| 1e-3 * (0.37 * n as f64).sin() + 2e-4 * n as f64;
        let mut previous = 0.0; // Q^{n−1}, at rest before
        for n in 1..40 {
            let known = state.known(&r)[0];
            let qn = q(n);
            let at_tn = known - 1.5 * r.kernel[0][(0, 0)] * qn;
            let qm = if n > 1 { q(n - 1) } else { 0.0 };
            let exact = -k * qn - c * (qn - qm) / dt;
            assert!(
                (at_tn - (1.5 * exact - 0.5 * previous)).abs() < 1e-9 * exact.abs().max(1.0),
                "step {n}: {at_tn} against {}",
                1.5 * exact - 0.5 * previous
            );
            state.advance(&r, &[qn]);
            assert!((state.force()[0] - exact).abs() < 1e-9 * exact.abs().max(1.0), "Q^{n}");
            previous = exact;
        }
    }

    /// A footing held still keeps the static force, however the step response got there.
    #[test]
    fn a_held_footing_stays_put() {
        let r = one_motion(&[5.0, -1.0, 2.5, 0.7, 1.3], 1.0);
        let mut state = FootingState::new(&r);
        state.hold(&r, &[0.2]);
        for _ in 0..20 {
            let known = state.known(&r)[0];
            let at_tn = known - 1.5 * r.kernel[0][(0, 0)] * 0.2;
            assert!((at_tn + 0.2).abs() < 1e-14, "{at_tn}");
            state.advance(&r, &[0.2]);
            assert!((state.force()[0] + 0.2).abs() < 1e-14);
        }
    }

    /// The rigid fit gives back a rigid motion exactly (P R = I) on a footing grid.
    #[test]
    fn the_rigid_fit_inverts_the_rigid_motions() {
        let f = Footing {
            x: vec![-1.5, -0.5, 0.5, 1.5],
            y: vec![0.0, 2.0, 4.0],
            z: -3.0,
            nodes: (0..12).collect(),
            fixed: false,
        };
        // R as `rigid_motions` lays it out (node by node, x y z), about the base's centre.
        let (xc, yc) = (0.0, 2.0);
        let mut r = Mat::<f64>::zeros(36, 6);
        for n in 0..12 {
            let (dx, dy) = (f.x[n % 4] - xc, f.y[n / 4] - yc);
            for c in 0..3 {
                r[(3 * n + c, c)] = 1.0;
            }
            r[(3 * n, 5)] = -dy;
            r[(3 * n + 1, 5)] = dx;
            r[(3 * n + 2, 3)] = dy;
            r[(3 * n + 2, 4)] = -dx;
        }
        let p = fit(&r).unwrap();
        let pr = &p * &r;
        for i in 0..6 {
            for j in 0..6 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((pr[(i, j)] - want).abs() < 1e-12, "({i}, {j}) {}", pr[(i, j)]);
            }
        }
    }
}
