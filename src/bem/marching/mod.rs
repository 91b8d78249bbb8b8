//! Time marching of the 3D time-domain BEM on a flat surface mesh (paper Eq. 1), tractions
//! prescribed everywhere: the building block the FE abutments will be coupled to.
//!
//! # Discretisation
//!
//! Displacements u and tractions p (p = σ·n, n = +z the outward normal of the half-space z < z_s,
//! so a downward pressure q is p = −q e_z) are interpolated continuously with the 9-node shape
//! functions N_b of [`SurfaceMesh`]; in time p is constant over each step and u linear (hats), as
//! in [`super::kernels`]. Collocation at every node ξ_a at t_n = nΔt with the free term c = ½ I
//! (flat surface, every node, including the mesh edge: the truncated surface is still a plane).
//! With the kernels' index order (result `[i][k]`, i the component at the field point x, k the
//! load direction at ξ) the equation for load direction k at node a is
//!
//! ```text
//! ½ u_k^n(ξ_a) + Σ_{q=0}^{n−1} d_q Σ_b H^q_{ab,ki} u_{b,i}^{n−q} = Σ_{q=0}^{n−1} d_q Σ_b G^q_{ab,ki} p_{b,i}^{n−q}
//! G^q_{ab,ki} = ∫_Γ G_q,ik(x − ξ_a) N_b(x) dΓ,   H^q_{ab,ki} = ∫_Γ H_q,ik(x − ξ_a, n(x)) N_b(x) dΓ
//! ```
//!
//! (system blocks are the transposes of the kernel arrays), with the damping factor of Eq. 1
//! d_q = exp(−2πα qΔt) (d_0 = 1) and u^0 = p^0 = 0 (at rest). Step n solves
//!
//! ```text
//! (½ I + H⁰) u^n = G⁰ p^n + Σ_{q≥1} d_q (G^q p^{n−q} − H^q u^{n−q})
//! ```
//!
//! with ½ I + H⁰ factorised once (dense partial-pivoting LU; the matrix is unsymmetric).
//!
//! # Integration
//!
//! Per (collocation node, element) pair the lags that can be non-zero are those of
//! [`nonzero_lags`] between the nearest and the farthest point of the element's bounding box. Each
//! lag is integrated with [`integrate_adaptive`] (Duffy triangles when ξ_a is a node of the
//! element), passing the wavefront radii where that lag's G or H kernel jumps or kinks:
//! c·(q − 1)Δt, c·qΔt, c·(q + 1)Δt for c ∈ {C_p, C_s}, and C_sΔt where the kernels switch to
//! Kelvin's. The Lachat-Watson order is 2 (the H kernel is 1/r²).
//!
//! **Singular element, lag 0.** G_0 ~ 1/r is weakly singular: the Duffy rule integrates it. H_0 is
//! split as Kelvin's traction P plus (H_0 − P); the difference vanishes identically for r ≤ C_sΔt
//! (the kernels *are* Kelvin's there) and goes through [`integrate_adaptive`] like the rest. On a
//! flat element ∂r/∂n = 0 and P = −(1 − 2ν)(γ_i n_k − γ_k n_i)/(8π(1 − ν)r²) is odd and strongly
//! singular; it is integrated as a Cauchy principal value (`kelvin_principal_value`): the
//! parent square is cut into triangles (ξ, A, B) with apex at the node (split at the foot of the
//! perpendicular), each mapped by Duffy's x = ξ + u(A + v(B − A) − ξ) (in parent coordinates).
//! Along the ray v the integrand is F(u, v)/u with F(0, v) = F₀(v) = P(t_v, n)·2|ξAB|·J(ξ),
//! t_v = ∂x/∂u at u = 0 (physical),
//! R(v) = |t_v|, so ρ = uR(v) + O(u²). Excluding the physical disc ρ < ε:
//!
//! ```text
//! ∫_{ε/R}^1 F/u du = ∫_0^1 (F − F₀)/u du + F₀(v)·ln(R(v)/l) − F₀(v)·ln(ε/l)
//! ```
//!
//! Summed over all triangles round an interior node, Σ∫F₀ dv = ∫₀^{2π} P̂(θ) dθ = 0 (P̂ odd), so the
//! ln(ε/l) terms cancel and are dropped; l is one length for the whole mesh (its largest element
//! diameter: a per-element l would not cancel round a node between elements of different sizes).
//! Only the column of the node itself (N_a(ξ_a) = 1) has F₀ ≠ 0. At a node on the mesh's edge the
//! neighbourhood is a half (or a quarter) disc and the ln ε term does *not* cancel: the truncated
//! BIE is singular there. Dropping it amounts to assuming the missing surface continues u(ξ_a)
//! for about a distance l beyond the edge — an ad hoc regularisation of the truncation, not part
//! of the half-space solution (and the edge nodes' response depends on l like ln l).
//!
//! # Storage
//!
//! For each lag q, a block-sparse row matrix over (collocation node, field node) pairs holding the
//! 3×3 blocks of G^q and H^q (both, for the coupling of issue 6); only pairs with a non-zero block
//! are kept. Pairs of identical relative geometry (a structured mesh has few) are integrated once
//! (keys quantised at 1e-9 of the mesh's largest element, an absolute length).
//!
//! Entries: 18 per (lag, collocation node, field node) triple kept. A pair at distance r is
//! non-zero for about r(1/C_s − 1/C_p)/Δt + 3 lags, so the total is about 18·N² times that at the
//! mean distance: for a mesh of diameter D at fixed β it grows like N²·D/l, i.e. N^2.5. The
//! 5 m × 5 m test mesh (121 nodes, β = 0.5, 30 lags) keeps 3.22 M entries (26 MB), 41 % of dense
//! storage of all lags; with 0.5 m elements (441 nodes, 58 lags) 62.7 M (500 MB, 31 %).
//!
//! # Per step
//!
//! Σ_q of two block-sparse products and one dense LU solve (faer's `solve_in_place`, which takes
//! its own scratch); the history buffers are rings of `lag_count()` steps made once.

// Index loops mirror the tensor notation (blocks [3k + i]).
#![allow(clippy::needless_range_loop)]

use std::collections::{BTreeMap, HashMap};

use faer::Mat;
use faer::linalg::solvers::PartialPivLu;

use super::element::{AdaptiveRule, NODE_PARENT, SurfaceMesh, gauss_legendre, integrate_adaptive, surface_point};
use super::kernels::{Medium, g_kernel, h_kernel, kelvin_traction, nonzero_lags};
use super::lags::{HistoryState, Lags, Storage};

/// A 3×3 system block, row-major: entry `[3k + i]`, k the equation (load direction at the
/// collocation node), i the field-node component.
pub type Block = [f64; 9];

/// Influence matrices of one lag: block-sparse rows over collocation nodes.
#[derive(Clone, Debug, Default)]
pub struct LagMatrix {
    /// Row a's blocks are `row_start[a]..row_start[a + 1]`.
    pub row_start: Vec<usize>,
    /// Field node of each block.
    pub columns: Vec<usize>,
    /// G^q blocks, m³/N (displacement per nodal traction).
    pub g: Vec<Block>,
    /// H^q blocks (dimensionless).
    pub h: Vec<Block>,
}

impl LagMatrix {
    /// Indices (into `columns`, `g`, `h`) of collocation node a's blocks.
    pub fn row(&self, a: usize) -> std::ops::Range<usize> {
        self.row_start[a]..self.row_start[a + 1]
    }
}

/// Time-marching TD-BEM of a flat surface mesh with prescribed tractions (module docs).
pub struct Marching {
    nodes: usize,
    dt: f64,
    /// G^q and H^q of every lag, per node pair or per lattice offset; the last lag is the largest
    /// non-zero one for the mesh.
    lags: Lags,
    /// What the history sums keep between steps (on a lattice, the transforms of the past fields).
    kept: HistoryState,
    /// exp(−2πα qΔt) per lag.
    damping: Vec<f64>,
    lu: PartialPivLu<f64>,
    /// Ring buffers of u^m and p^m (3 per node) for the last `lags.count()` steps.
    history_u: Vec<f64>,
    history_p: Vec<f64>,
    rhs: Mat<f64>,
    step: usize,
}

/// Relative element geometry quantised at 1e-9 of the mesh's largest element: pairs with equal
/// keys have equal integrals (same shape, same offset from the source, same normal).
type GeometryKey = [i64; 27];

/// Integrals of one (source, element) pair: per non-zero lag, the blocks of the 9 element nodes.
type PairIntegrals = Vec<(usize, [Block; 9], [Block; 9])>;

impl Marching {
    /// Assembles the influence matrices of `mesh` (flat, normal +z) for `medium` and time step
    /// `dt` [s], with the material damping α [1/s] of Eq. 1 on the history terms, using
    /// [`default_rule`], and factorises ½ I + H⁰.
    pub fn new(mesh: &SurfaceMesh, medium: Medium, dt: f64, alpha: f64) -> Self {
        Self::with_rule(mesh, medium, dt, alpha, &default_rule())
    }

    /// As [`Marching::new`] with the quadrature settings `rule` (its `order` is ignored: 2).
    pub fn with_rule(mesh: &SurfaceMesh, medium: Medium, dt: f64, alpha: f64, rule: &AdaptiveRule) -> Self {
        let lags = Lags::Pairs(assemble_lags(mesh, &medium, dt, rule, &|_| true));
        Self::on_lags(mesh.nodes.len(), lags, dt, alpha)
    }

    /// As [`Marching::new`] with the lags in `storage` and traction carried (G integrated) only
    /// over the elements for which `loaded(e)` holds: a traction given at a node then acts on
    /// those of its elements alone, so a load on a patch of elements is uniform up to the patch's
    /// edge instead of tapering over the ring around it. Only the lags `steps` steps read are
    /// assembled (more steps than that would miss the rest). None for [`Storage::Lattice`] on a
    /// mesh that is not uniform.
    pub fn with_storage(
        mesh: &SurfaceMesh,
        medium: Medium,
        dt: f64,
        alpha: f64,
        storage: Storage,
        loaded: &(dyn Fn(usize) -> bool + Sync),
        steps: usize,
    ) -> Option<Self> {
        let max_lag = steps.saturating_sub(1);
        let lags = Lags::assemble_upto(storage, mesh, &medium, dt, &default_rule(), loaded, max_lag)?;
        Some(Self::on_lags(mesh.nodes.len(), lags, dt, alpha))
    }

    /// Factorises ½ I + H⁰ of `lags` and makes the history rings.
    fn on_lags(nodes: usize, mut lags: Lags, dt: f64, alpha: f64) -> Self {
        let dofs = 3 * nodes;
        let mut system = Mat::<f64>::zeros(dofs, dofs);
        for d in 0..dofs {
            system[(d, d)] = 0.5;
        }
        for a in 0..nodes {
            lags.visit_row(0, a, &mut |b, _, h| {
                for k in 0..3 {
                    for i in 0..3 {
                        system[(3 * a + k, 3 * b + i)] += h[3 * k + i];
                    }
                }
            });
        }
        let lu = system.partial_piv_lu();
        let damping = damping_factors(lags.count(), alpha, dt);
        // A lattice's history runs by FFT from here on: its table keeps lag 0 alone.
        lags.compact(&damping);
        let ring = lags.count();
        Marching {
            nodes,
            dt,
            kept: lags.state(1),
            lags,
            damping,
            lu,
            history_u: vec![0.0; ring * dofs],
            history_p: vec![0.0; ring * dofs],
            rhs: Mat::zeros(dofs, 1),
            step: 0,
        }
    }

    /// Advances one step: given the nodal tractions p^n (3 per node, N/m², p = σ·n with n = +z)
    /// returns the nodal displacements u^n (3 per node, m).
    ///
    /// # Panics
    /// If `p_next` does not have 3 entries per node.
    pub fn step(&mut self, p_next: &[f64]) -> &[f64] {
        let dofs = 3 * self.nodes;
        assert_eq!(p_next.len(), dofs, "3 traction components per node");
        self.step += 1;
        let n = self.step;
        let ring = self.lags.count();
        let slot = n % ring;
        self.history_p[slot * dofs..(slot + 1) * dofs].copy_from_slice(p_next);
        let rhs = self.rhs.col_as_slice_mut(0);
        let history = [self.history_u.as_slice(), self.history_p.as_slice()];
        match &self.lags {
            Lags::Pairs(_) => self
                .lags
                .history_into(&mut self.kept, &self.damping, history, n, 0, rhs),
            Lags::Lattice(..) => {
                // The FFT transforms a step's fields once for all its lags, so only complete
                // steps (q ≥ 1) go through it; the current step's G⁰pⁿ comes from lag 0's table.
                self.lags
                    .history_into(&mut self.kept, &self.damping, history, n, 1, rhs);
                let p = &self.history_p[slot * dofs..(slot + 1) * dofs];
                for a in 0..self.nodes {
                    self.lags.visit_row(0, a, &mut |b, g, _| {
                        if let Some(g) = g {
                            for k in 0..3 {
                                for i in 0..3 {
                                    rhs[3 * a + k] += g[3 * k + i] * p[3 * b + i];
                                }
                            }
                        }
                    });
                }
            }
        }
        crate::fem::seq::lu_solve_in_place(&self.lu, self.rhs.as_mut());
        let u = &mut self.history_u[slot * dofs..(slot + 1) * dofs];
        for (d, value) in u.iter_mut().enumerate() {
            *value = self.rhs[(d, 0)];
        }
        u
    }

    /// Number of stored matrix entries: 2 blocks of 9 per kept (lag, collocation node, field
    /// node) triple, all lags.
    pub fn stored_entries(&self) -> usize {
        self.lags.stored_entries()
    }

    /// Stored lags: 0 ..= `lag_count() − 1`.
    pub fn lag_count(&self) -> usize {
        self.lags.count()
    }

    /// The influence matrices of lag q, per node pair (None on a lattice).
    pub fn lag(&self, q: usize) -> Option<&LagMatrix> {
        match &self.lags {
            Lags::Pairs(l) => l.get(q),
            Lags::Lattice(..) => None,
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

/// An estimate of the entries [`assemble_lags`] stores for `mesh` at step `dt`, without
/// integrating: per (collocation node, field node) pair the lags that [`nonzero_lags`] leaves
/// between the distances r − l/2 and r + l/2 (l the largest element diagonal, the reach of the
/// field node's shape function, halved as an average), 18 entries each. Counted in floating point
/// (a fuzzed step can ask for more lags than a `usize` holds); over at most 1500 nodes taken
/// evenly from the mesh, every pair of them, scaled to all pairs. For `hst show` and the plan,
/// before a run of minutes.
pub fn estimated_entries(mesh: &SurfaceMesh, medium: &Medium, dt: f64) -> f64 {
    entries_over_sample(mesh, medium, dt, 1500)
}

fn entries_over_sample(mesh: &SurfaceMesh, medium: &Medium, dt: f64, at_most: usize) -> f64 {
    let reach = (0..mesh.elements.len())
        .map(|e| super::element::element_size(&mesh.element_coords(e)))
        .fold(0.0, f64::max);
    let stride = mesh.nodes.len().div_ceil(at_most).max(1);
    let sample: Vec<&[f64; 3]> = mesh.nodes.iter().step_by(stride).collect();
    // Lags of one pair: ⌈τ_s⌉ + 1 − (⌈τ_p⌉ − 1) over the reach, at least the lag 0.
    let lags = |r: f64| {
        let first = ((r - 0.5 * reach).max(0.0) / (medium.cp * dt)).ceil() - 1.0;
        let last_r = r + 0.5 * reach;
        if last_r / (medium.cs * dt) <= 1.0 {
            return 1.0;
        }
        let last = (last_r / (medium.cs * dt)).ceil();
        last + 1.0 - first.max(0.0)
    };
    let mut total = 0.0;
    for a in &sample {
        for b in &sample {
            total += lags(super::kernels::distance([b[0] - a[0], b[1] - a[1], b[2] - a[2]]));
        }
    }
    let scale = (mesh.nodes.len() as f64 / sample.len().max(1) as f64).powi(2);
    18.0 * total * scale
}

/// The damping factors d_q = exp(−2πα qΔt) of Eq. 1 for lags 0..count.
pub fn damping_factors(count: usize, alpha: f64, dt: f64) -> Vec<f64> {
    (0..count)
        .map(|q| (-2.0 * std::f64::consts::PI * alpha * q as f64 * dt).exp())
        .collect()
}

/// The influence matrices G^q and H^q of every lag that is non-zero for `mesh` (module docs,
/// Storage), H over every element and G only over the elements for which `loaded(e)` holds (the
/// tractions are zero elsewhere: the free surface of the coupled problem). Blocks that are zero
/// for both are not stored.
pub fn assemble_lags(
    mesh: &SurfaceMesh,
    medium: &Medium,
    dt: f64,
    rule: &AdaptiveRule,
    loaded: &(dyn Fn(usize) -> bool + Sync),
) -> Vec<LagMatrix> {
    assemble_lags_upto(mesh, medium, dt, rule, loaded, usize::MAX)
}

/// [`assemble_lags`] for the lags up to `max_lag` only: what a marching of max_lag + 1 steps
/// reads (step n sums the lags below n).
pub fn assemble_lags_upto(
    mesh: &SurfaceMesh,
    medium: &Medium,
    dt: f64,
    rule: &AdaptiveRule,
    loaded: &(dyn Fn(usize) -> bool + Sync),
    max_lag: usize,
) -> Vec<LagMatrix> {
    use rayon::prelude::*;
    let rule = AdaptiveRule { order: 2, ..*rule };
    let nodes = mesh.nodes.len();
    let elements = mesh.elements.len();
    // One length for the ln R terms of the whole mesh, so that they cancel round interior nodes
    // whatever the sizes of the elements there (module docs).
    let log_length = (0..elements)
        .map(|e| super::element::element_size(&mesh.element_coords(e)))
        .fold(0.0, f64::max);
    // The distinct (source, element) geometries, integrated once each, in parallel.
    let mut index: HashMap<GeometryKey, usize> = HashMap::new();
    let mut unique: Vec<(usize, usize)> = Vec::new();
    let pair_kind: Vec<usize> = (0..nodes)
        .flat_map(|a| (0..elements).map(move |e| (a, e)))
        .map(|(a, e)| {
            let key = geometry_key(&mesh.element_coords(e), mesh.nodes[a], log_length);
            *index.entry(key).or_insert_with(|| {
                unique.push((a, e));
                unique.len() - 1
            })
        })
        .collect();
    let integrals: Vec<PairIntegrals> = unique
        .par_iter()
        .map(|&(a, e)| {
            pair_integrals(
                medium,
                &mesh.element_coords(e),
                mesh.nodes[a],
                dt,
                &rule,
                log_length,
                max_lag,
            )
        })
        .collect();
    // Rows in parallel: the blocks of collocation node a, by (lag, field node).
    let rows: Vec<Vec<(usize, usize, Block, Block)>> = (0..nodes)
        .into_par_iter()
        .map(|a| {
            let mut row: BTreeMap<(usize, usize), (Block, Block)> = BTreeMap::new();
            for e in 0..elements {
                let carries = loaded(e);
                for (lag, g, h) in &integrals[pair_kind[a * elements + e]] {
                    for (b, &node) in mesh.elements[e].iter().enumerate() {
                        let entry = row.entry((*lag, node)).or_insert(([0.0; 9], [0.0; 9]));
                        for j in 0..9 {
                            if carries {
                                entry.0[j] += g[b][j];
                            }
                            entry.1[j] += h[b][j];
                        }
                    }
                }
            }
            row.into_iter()
                .filter(|(_, (g, h))| g.iter().chain(h).any(|&v| v != 0.0))
                .map(|((lag, node), (g, h))| (lag, node, g, h))
                .collect()
        })
        .collect();
    let lag_count = rows.iter().flatten().map(|r| r.0 + 1).max().unwrap_or(1);
    let mut sizes = vec![0; lag_count];
    for r in rows.iter().flatten() {
        sizes[r.0] += 1;
    }
    // Exact capacities, and each row freed once copied: the peak stays near twice the result.
    let mut lags: Vec<LagMatrix> = sizes
        .iter()
        .map(|&size| {
            let mut row_start = Vec::with_capacity(nodes + 1);
            row_start.push(0);
            LagMatrix {
                row_start,
                columns: Vec::with_capacity(size),
                g: Vec::with_capacity(size),
                h: Vec::with_capacity(size),
            }
        })
        .collect();
    for row in rows {
        for (lag, node, g, h) in row {
            let m = &mut lags[lag];
            m.columns.push(node);
            m.g.push(g);
            m.h.push(h);
        }
        for m in &mut lags {
            m.row_start.push(m.columns.len());
        }
    }
    lags
}

/// Writes the right-hand side Σ_q d_q (G^q p^{n−q} − H^q u^{n−q}) of step n into `rhs` (rows in
/// parallel), over the lags first_lag ≤ q ≤ n − 1 (with `first_lag` 0 the current step's G⁰p^n is
/// included, so p^n must be in the ring; H⁰ never is).
/// `history` holds the rings of u and p, `lags.len()` slots of 3 per node, slot m % ring for
/// step m.
pub fn history_into(
    lags: &[LagMatrix],
    damping: &[f64],
    history: [&[f64]; 2],
    n: usize,
    first_lag: usize,
    rhs: &mut [f64],
) {
    use rayon::prelude::*;
    let ring = lags.len();
    let dofs = rhs.len();
    // Step 0 is the state at rest: lags reach back to step 1 at most.
    let active = first_lag..ring.min(n);
    rhs.par_chunks_mut(3).enumerate().for_each(|(a, out)| {
        let mut total = [0.0; 3];
        for q in active.clone() {
            let m = &lags[q];
            let s = (n - q) % ring;
            let p = &history[1][s * dofs..(s + 1) * dofs];
            let u = &history[0][s * dofs..(s + 1) * dofs];
            let mut acc = [0.0; 3];
            for j in m.row(a) {
                let b = m.columns[j];
                let (g, h) = (&m.g[j], &m.h[j]);
                for k in 0..3 {
                    for i in 0..3 {
                        acc[k] += g[3 * k + i] * p[3 * b + i];
                        if q > 0 {
                            acc[k] -= h[3 * k + i] * u[3 * b + i];
                        }
                    }
                }
            }
            for k in 0..3 {
                total[k] += damping[q] * acc[k];
            }
        }
        out.copy_from_slice(&total);
    });
}

/// [`history_into`] for `columns` histories at once (one per unit motion of
/// [`super::coupling::Interface::step_response`]): the rings and `rhs` hold `columns` values per
/// DOF, contiguous (`[(slot · dofs + d) · columns + c]`). `carries[b]` says whether node b can
/// carry traction: G blocks of the others multiply a zero and are skipped.
#[allow(clippy::too_many_arguments)]
pub fn history_columns_into(
    lags: &[LagMatrix],
    damping: &[f64],
    history: [&[f64]; 2],
    n: usize,
    first_lag: usize,
    columns: usize,
    carries: &[bool],
    rhs: &mut [f64],
) {
    use rayon::prelude::*;
    let ring = lags.len();
    let r = columns;
    let width = rhs.len();
    let active = first_lag..ring.min(n);
    rhs.par_chunks_mut(3 * r).enumerate().for_each(|(a, out)| {
        out.fill(0.0);
        for q in active.clone() {
            let m = &lags[q];
            let d = damping[q];
            let s = (n - q) % ring;
            let p = &history[1][s * width..(s + 1) * width];
            let u = &history[0][s * width..(s + 1) * width];
            for j in m.row(a) {
                let b = m.columns[j];
                let (g, h) = (&m.g[j], &m.h[j]);
                for k in 0..3 {
                    let acc = &mut out[k * r..(k + 1) * r];
                    for i in 0..3 {
                        let at = (3 * b + i) * r;
                        if q > 0 {
                            let hv = d * h[3 * k + i];
                            for (o, x) in acc.iter_mut().zip(&u[at..at + r]) {
                                *o -= hv * x;
                            }
                        }
                        if carries[b] {
                            let gv = d * g[3 * k + i];
                            for (o, x) in acc.iter_mut().zip(&p[at..at + r]) {
                                *o += gv * x;
                            }
                        }
                    }
                }
            }
        }
    });
}

/// Quadrature settings of [`Marching::new`]: 1/r² kernel, relative tolerance 1e-6, 4 to 16 points
/// per direction, 8 per Duffy patch, at most 3 halvings at the wavefronts (patches down to 1/8 of
/// the element side, where a jump costs an error of the order of that patch's area). On the Lamb
/// test mesh depths 2, 3, 4 and 6 give responses within 0.5 % of the peak of each other; the
/// assembly time roughly quadruples per level beyond 2.
pub fn default_rule() -> AdaptiveRule {
    AdaptiveRule {
        order: 2,
        tolerance: 1e-6,
        min_points: 4,
        singular_points: 8,
        max_depth: 3,
    }
}

fn geometry_key(coords: &[[f64; 3]; 9], source: [f64; 3], length: f64) -> GeometryKey {
    // An absolute quantum (`length` is one for the whole mesh): relative to the element's own
    // size, elements similar but of different sizes would share a key.
    let size = length;
    let mut key = [0i64; 27];
    for (a, x) in coords.iter().enumerate() {
        for c in 0..3 {
            key[3 * a + c] = ((x[c] - source[c]) / (1e-9 * size)).round() as i64;
        }
    }
    key
}

/// Distances from `source` to the nearest and farthest points of the element's bounding box, m.
fn distance_range(coords: &[[f64; 3]; 9], source: [f64; 3]) -> (f64, f64) {
    let (mut near, mut far) = (0.0, 0.0);
    for c in 0..3 {
        let lo = coords.iter().map(|x| x[c]).fold(f64::INFINITY, f64::min);
        let hi = coords.iter().map(|x| x[c]).fold(f64::NEG_INFINITY, f64::max);
        let gap = (lo - source[c]).max(source[c] - hi).max(0.0);
        let reach = (source[c] - lo).abs().max((hi - source[c]).abs());
        near += gap * gap;
        far += reach * reach;
    }
    (near.sqrt(), far.sqrt())
}

/// G^q and H^q blocks of the 9 nodes of one element for collocation point `source`, every lag
/// that can be non-zero (module docs).
pub(crate) fn pair_integrals(
    medium: &Medium,
    coords: &[[f64; 3]; 9],
    source: [f64; 3],
    dt: f64,
    rule: &AdaptiveRule,
    log_length: f64,
    max_lag: usize,
) -> PairIntegrals {
    let size = super::element::element_size(coords);
    let singular = coords.iter().position(|x| {
        let d = [x[0] - source[0], x[1] - source[1], x[2] - source[2]];
        super::kernels::distance(d) <= 1e-10 * size
    });
    let (near, far) = distance_range(coords, source);
    let first = *nonzero_lags(medium, near, dt).start();
    let last = (*nonzero_lags(medium, far, dt).end()).min(max_lag);
    let mut out = Vec::new();
    for lag in first..=last {
        let mut radii = Vec::with_capacity(7);
        radii.push(medium.cs * dt);
        for c in [medium.cp, medium.cs] {
            for step in [lag as f64 - 1.0, lag as f64, lag as f64 + 1.0] {
                if step > 0.0 {
                    radii.push(c * step * dt);
                }
            }
        }
        let mut g = [[0.0; 9]; 9];
        let mut h = [[0.0; 9]; 9];
        let subtract_kelvin = lag == 0 && singular.is_some();
        integrate_adaptive(coords, source, &radii, rule, |point, da| {
            let x = point.position;
            let r_vec = [x[0] - source[0], x[1] - source[1], x[2] - source[2]];
            let gk = g_kernel(medium, r_vec, dt, lag);
            let mut hk = h_kernel(medium, r_vec, point.normal, dt, lag);
            if subtract_kelvin {
                let kelvin = kelvin_traction(medium, r_vec, point.normal);
                for i in 0..3 {
                    for k in 0..3 {
                        hk[i][k] -= kelvin[i][k];
                    }
                }
            }
            for b in 0..9 {
                let w = point.shape[b] * da;
                if w == 0.0 {
                    continue;
                }
                for k in 0..3 {
                    for i in 0..3 {
                        g[b][3 * k + i] += gk[i][k] * w;
                        h[b][3 * k + i] += hk[i][k] * w;
                    }
                }
            }
        });
        if let (true, Some(local)) = (subtract_kelvin, singular) {
            let pv = kelvin_principal_value(medium, coords, local, rule.singular_points.max(8), log_length);
            for b in 0..9 {
                for j in 0..9 {
                    h[b][j] += pv[b][j];
                }
            }
        }
        out.push((lag, g, h));
    }
    out
}

/// Cauchy principal value of ∫ P(x − ξ, n) N_b(x) dΓ over one element, ξ its node `local`, P
/// Kelvin's traction kernel, as system blocks per element node b (module docs: Duffy triangles
/// about ξ, F₀ subtracted along each ray, F₀·ln(R/l) added, ln(ε/l) dropped; n×n Gauss points per
/// triangle).
fn kelvin_principal_value(
    medium: &Medium,
    coords: &[[f64; 3]; 9],
    local: usize,
    n: usize,
    log_length: f64,
) -> [Block; 9] {
    const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
    let apex = NODE_PARENT[local];
    let at_apex = surface_point(coords, apex[0], apex[1]);
    let source = at_apex.position;
    let (d_xi, d_eta) = super::element::shape9_derivatives(apex[0], apex[1]);
    let mut tangent_xi = [0.0; 3];
    let mut tangent_eta = [0.0; 3];
    for b in 0..9 {
        for c in 0..3 {
            tangent_xi[c] += d_xi[b] * coords[b][c];
            tangent_eta[c] += d_eta[b] * coords[b][c];
        }
    }
    let rule = gauss_legendre(n);
    let unit: Vec<(f64, f64)> = rule
        .points()
        .iter()
        .zip(rule.weights())
        .map(|(&s, &w)| (0.5 * (s + 1.0), 0.5 * w))
        .collect();
    let mut out = [[0.0; 9]; 9];
    for k in 0..4 {
        let (a, b) = (CORNERS[k], CORNERS[(k + 1) % 4]);
        let along = if a[0] == b[0] { 1 } else { 0 };
        let fixed = 1 - along;
        if apex[fixed] == a[fixed] {
            continue; // The apex is on this edge.
        }
        let mut foot = a;
        foot[along] = apex[along];
        for (p, q) in [(a, foot), (foot, b)] {
            if p == q {
                continue;
            }
            let twice_area = ((p[0] - apex[0]) * (q[1] - apex[1]) - (p[1] - apex[1]) * (q[0] - apex[0])).abs();
            for &(v, wv) in &unit {
                let base = [p[0] + v * (q[0] - p[0]), p[1] + v * (q[1] - p[1])];
                let dir = [base[0] - apex[0], base[1] - apex[1]];
                let t: [f64; 3] = std::array::from_fn(|c| tangent_xi[c] * dir[0] + tangent_eta[c] * dir[1]);
                let radius = super::kernels::distance(t);
                let leading = kelvin_traction(medium, t, at_apex.normal);
                let f0 = twice_area * at_apex.jacobian;
                for &(u, wu) in &unit {
                    let point = surface_point(coords, apex[0] + u * dir[0], apex[1] + u * dir[1]);
                    let x = point.position;
                    let r_vec = [x[0] - source[0], x[1] - source[1], x[2] - source[2]];
                    let kernel = kelvin_traction(medium, r_vec, point.normal);
                    let w = wu * wv * u * twice_area * point.jacobian;
                    for node in 0..9 {
                        let shape = point.shape[node] * w;
                        for kk in 0..3 {
                            for i in 0..3 {
                                out[node][3 * kk + i] += kernel[i][kk] * shape;
                            }
                        }
                    }
                    for kk in 0..3 {
                        for i in 0..3 {
                            out[local][3 * kk + i] -= leading[i][kk] * f0 * wu * wv / u;
                        }
                    }
                }
                let log = (radius / log_length).ln();
                for kk in 0..3 {
                    for i in 0..3 {
                        out[local][3 * kk + i] += leading[i][kk] * f0 * log * wv;
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests;
