//! The boundary elements' lags stored per offset on a uniform lattice (issue 20).
//!
//! On a mesh of equal elements hx × hy ([`lattice_mesh`](super::element::lattice_mesh)) the
//! nodes lie on a lattice of spacing (hx/2, hy/2) and the integral of a lag's kernel over an
//! element, against one of its nine shape functions, for a collocation node, depends only on where
//! the element lies relative to the node. With the node at lattice position (ix, iy), its class
//! c = (ix mod 2, iy mod 2) and its cell (ix div 2, iy div 2), an element (ex, ey) lies at the
//! offset m = (ex − ix div 2, ey − iy div 2); the nine blocks of G^q and of H^q of that element
//! are one entry of the table of lag q, class c, offset m. The table holds every pair's blocks
//! with 4 · (2Ex) · (2Ey) entries at most per lag (Ex × Ey elements), against N² for the pairs
//! of nodes (N ≈ 4 Ex Ey nodes), so it grows with the mesh, not with its square.
//!
//! Each entry is integrated once, from the pair the per-pair assembly
//! ([`assemble_lags`](super::marching::assemble_lags)) integrates for the same relative geometry
//! (its first pair of that geometry in node-then-element order), with the same rule: the blocks
//! are the same numbers. The sums differ only in their order (per element here, per node pair
//! there), so histories agree to round-off (`tests::lattice_history_is_the_pairs_history`).
//!
//! The history sum of a step visits, for every collocation node, the entries of its class at
//! every active lag whose element lies on the mesh: ∑_q d_q ∑_m ∑_k (G_k p − H_k u) over the
//! element's nine nodes k. The traction of an element not loaded (the free surface of the
//! coupled problem) is zero, so its G blocks are skipped, as the per-pair assembly leaves them
//! out.

#![allow(clippy::needless_range_loop)]

use super::element::{AdaptiveRule, SurfaceMesh, element_size};
use super::kernels::Medium;
use super::marching::{Block, pair_integrals};

/// A uniform mesh's layout: Ex × Ey elements of hx × hy, nodes (2Ex + 1) × (2Ey + 1), node
/// (ix, iy) at index iy·(2Ex + 1) + ix, element (ex, ey) at index ey·Ex + ex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lattice {
    pub ex: usize,
    pub ey: usize,
    pub hx: f64,
    pub hy: f64,
}

impl Lattice {
    /// The layout of `mesh` when its x and y lines are uniform (within 1e-9 of a spacing), else
    /// None.
    pub fn of(mesh: &SurfaceMesh) -> Option<Lattice> {
        let spacing = |lines: &[f64]| {
            let h = (lines[lines.len() - 1] - lines[0]) / (lines.len() - 1) as f64;
            lines
                .iter()
                .enumerate()
                .all(|(i, &x)| (x - (lines[0] + h * i as f64)).abs() <= 1e-9 * h)
                .then_some(2.0 * h)
        };
        let (hx, hy) = (spacing(&mesh.x_lines)?, spacing(&mesh.y_lines)?);
        Some(Lattice {
            ex: (mesh.x_lines.len() - 1) / 2,
            ey: (mesh.y_lines.len() - 1) / 2,
            hx,
            hy,
        })
    }

    fn node_columns(&self) -> usize {
        2 * self.ex + 1
    }

    /// Class (0-3) and cell of node `a`.
    fn class_and_cell(&self, a: usize) -> (usize, [isize; 2]) {
        let (ix, iy) = (a % self.node_columns(), a / self.node_columns());
        ((ix % 2) + 2 * (iy % 2), [(ix / 2) as isize, (iy / 2) as isize])
    }

    /// The element at `cell` + `offset`, if it is on the mesh.
    fn element(&self, cell: [isize; 2], offset: [i32; 2]) -> Option<usize> {
        let ex = cell[0] + offset[0] as isize;
        let ey = cell[1] + offset[1] as isize;
        (ex >= 0 && ey >= 0 && (ex as usize) < self.ex && (ey as usize) < self.ey)
            .then(|| ey as usize * self.ex + ex as usize)
    }
}

/// What a static row's visit is called with: the field node, its G block (None where no traction
/// acts), its H block and the lag's weight.
pub type WeightedVisit<'a> = &'a mut dyn FnMut(usize, Option<&Block>, &Block, f64);

/// One lag's table: per class, the offsets whose element's blocks are not all zero.
#[derive(Clone, Debug, Default)]
pub struct LatticeLag {
    /// Class c's entries are `class_start[c]..class_start[c + 1]`.
    pub class_start: [usize; 5],
    pub offsets: Vec<[i32; 2]>,
    /// G^q blocks of the element's nine nodes (m³/N), in node order.
    pub g: Vec<[Block; 9]>,
    /// H^q blocks (dimensionless).
    pub h: Vec<[Block; 9]>,
}

/// The lags of a uniform mesh, per offset (module docs).
#[derive(Clone, Debug)]
pub struct LatticeLags {
    pub lattice: Lattice,
    /// Per element, its nine nodes (the mesh's).
    elements: Vec<[usize; 9]>,
    /// Per element, whether it carries traction (its G blocks count).
    loaded: Vec<bool>,
    pub lags: Vec<LatticeLag>,
    /// Once [`LatticeLags::compact`]ed: the lags' count, and Σ_q d_q of their entries (the
    /// static limit's table); `lags` then holds lag 0 alone.
    compacted: Option<(usize, LatticeLag)>,
}

impl LatticeLags {
    /// Integrates the table of `mesh` (a uniform lattice, else None) for `medium` and step `dt`
    /// with `rule` (its order is taken as 2, as in the per-pair assembly), the elements for which
    /// `loaded(e)` holds carrying traction.
    pub fn assemble(
        mesh: &SurfaceMesh,
        medium: &Medium,
        dt: f64,
        rule: &AdaptiveRule,
        loaded: &(dyn Fn(usize) -> bool + Sync),
    ) -> Option<LatticeLags> {
        Self::assemble_upto(mesh, medium, dt, rule, loaded, usize::MAX)
    }

    /// [`LatticeLags::assemble`] for the lags up to `max_lag` only.
    pub fn assemble_upto(
        mesh: &SurfaceMesh,
        medium: &Medium,
        dt: f64,
        rule: &AdaptiveRule,
        loaded: &(dyn Fn(usize) -> bool + Sync),
        max_lag: usize,
    ) -> Option<LatticeLags> {
        use rayon::prelude::*;
        let lattice = Lattice::of(mesh)?;
        let rule = AdaptiveRule { order: 2, ..*rule };
        let log_length = (0..mesh.elements.len())
            .map(|e| element_size(&mesh.element_coords(e)))
            .fold(0.0, f64::max);
        let (ex, ey) = (lattice.ex as i32, lattice.ey as i32);
        // Per class, every offset with an element on the mesh for some node of the class, and the
        // pair the per-pair assembly integrates first for it: the node of the class with the
        // lowest index that has an element there.
        let mut keys: Vec<(usize, [i32; 2], usize, usize)> = Vec::new();
        for c in 0..4 {
            let (cx, cy) = ((c % 2) as i32, (c / 2) as i32);
            for my in -(ey - cy)..ey {
                for mx in -(ex - cx)..ex {
                    let cell = [(-mx).max(0), (-my).max(0)];
                    let a = (2 * cell[1] + cy) as usize * lattice.node_columns() + (2 * cell[0] + cx) as usize;
                    let e = (cell[1] + my) as usize * lattice.ex + (cell[0] + mx) as usize;
                    keys.push((c, [mx, my], a, e));
                }
            }
        }
        let integrals: Vec<_> = keys
            .par_iter()
            .map(|&(_, _, a, e)| {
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
        let lag_count = integrals
            .iter()
            .flatten()
            .filter(|(_, g, h)| nonzero(g, h))
            .map(|(lag, _, _)| lag + 1)
            .max()
            .unwrap_or(1);
        let mut lags = vec![LatticeLag::default(); lag_count];
        // Keys run class by class, so each lag's entries do too.
        for ((c, offset, _, _), pair) in keys.iter().zip(integrals) {
            for (lag, g, h) in pair {
                if nonzero(&g, &h) {
                    let m = &mut lags[lag];
                    m.offsets.push(*offset);
                    m.g.push(g);
                    m.h.push(h);
                    m.class_start[c + 1] = m.offsets.len();
                }
            }
        }
        for m in &mut lags {
            for c in 1..5 {
                m.class_start[c] = m.class_start[c].max(m.class_start[c - 1]);
            }
        }
        Some(LatticeLags {
            lattice,
            compacted: None,
            elements: mesh.elements.clone(),
            loaded: (0..mesh.elements.len()).map(loaded).collect(),
            lags,
        })
    }

    /// Stored lags: 0 ..= `lag_count() − 1`.
    pub fn lag_count(&self) -> usize {
        self.compacted.as_ref().map_or(self.lags.len(), |(count, _)| *count)
    }

    /// Keeps lag 0 and the damped sum Σ_q d_q of every lag's entries (per class and offset), all
    /// a marching needs once the history sums run by FFT ([`SpectralKernels`], made before) and
    /// the step's system is factorised: the static limit reads the sum. The table then holds two
    /// lags' worth of entries instead of all of them. The direct history sums
    /// ([`LatticeLags::history_into`]) need every lag, so they are no longer to be called.
    pub fn compact(&mut self, damping: &[f64]) {
        if self.compacted.is_some() {
            return;
        }
        let (ex, ey) = (self.lattice.ex as i32, self.lattice.ey as i32);
        let (wx, wy) = (2 * ex, 2 * ey);
        let index =
            |c: usize, [mx, my]: [i32; 2]| (c * wy as usize + (my + ey) as usize) * wx as usize + (mx + ex) as usize;
        let mut g = vec![[[0.0; 9]; 9]; 4 * (wx * wy) as usize];
        let mut h = g.clone();
        let mut seen = vec![false; g.len()];
        for (q, m) in self.lags.iter().enumerate() {
            let d = damping.get(q).copied().unwrap_or(0.0);
            for c in 0..4 {
                for j in m.class_start[c]..m.class_start[c + 1] {
                    let at = index(c, m.offsets[j]);
                    seen[at] = true;
                    for k in 0..9 {
                        for comp in 0..9 {
                            g[at][k][comp] += d * m.g[j][k][comp];
                            h[at][k][comp] += d * m.h[j][k][comp];
                        }
                    }
                }
            }
        }
        let mut summed = LatticeLag::default();
        for c in 0..4 {
            for my in -ey..ey {
                for mx in -ex..ex {
                    let at = index(c, [mx, my]);
                    if seen[at] {
                        summed.offsets.push([mx, my]);
                        summed.g.push(g[at]);
                        summed.h.push(h[at]);
                    }
                }
            }
            summed.class_start[c + 1] = summed.offsets.len();
        }
        let count = self.lags.len();
        self.lags.truncate(1);
        self.compacted = Some((count, summed));
    }

    /// Calls `visit(b, g, h, w)` for the blocks of collocation node `a` of every lag q with its
    /// weight w = d_q (the static limit's sum): from the damped sum once compacted (weight 1).
    pub fn visit_static_row(&self, a: usize, damping: &[f64], visit: WeightedVisit<'_>) {
        match &self.compacted {
            Some((_, summed)) => self.visit_entries(summed, a, &mut |b, g, h| visit(b, g, h, 1.0)),
            None => {
                for (m, &d) in self.lags.iter().zip(damping) {
                    self.visit_entries(m, a, &mut |b, g, h| visit(b, g, h, d));
                }
            }
        }
    }

    /// Stored numbers: 2 × 9 blocks of 9 per entry, all lags.
    pub fn stored_entries(&self) -> usize {
        let summed = self.compacted.as_ref().map_or(0, |(_, m)| m.offsets.len());
        162 * (summed + self.lags.iter().map(|m| m.offsets.len()).sum::<usize>())
    }

    /// Calls `visit(b, g, h)` for each element block of collocation node `a` at lag `q`: b the
    /// element's node, g its G block (None where the element carries no traction) and h its H
    /// block.
    pub fn visit_row(&self, q: usize, a: usize, visit: &mut dyn FnMut(usize, Option<&Block>, &Block)) {
        self.visit_entries(&self.lags[q], a, visit);
    }

    fn visit_entries(&self, m: &LatticeLag, a: usize, visit: &mut dyn FnMut(usize, Option<&Block>, &Block)) {
        let (c, cell) = self.lattice.class_and_cell(a);
        for j in m.class_start[c]..m.class_start[c + 1] {
            let Some(e) = self.lattice.element(cell, m.offsets[j]) else {
                continue;
            };
            let loaded = self.loaded[e];
            for (k, &b) in self.elements[e].iter().enumerate() {
                visit(b, loaded.then_some(&m.g[j][k]), &m.h[j][k]);
            }
        }
    }

    /// Σ_q d_q (G^q p^{n−q} − H^q u^{n−q}) of step n over the lags first_lag ≤ q ≤ n − 1 into
    /// `rhs`, as [`history_into`](super::marching::history_into) does for the per-pair storage
    /// (rows in parallel; the rings hold `lag_count()` slots of 3 per node, slot m % ring for step
    /// m).
    pub fn history_into(&self, damping: &[f64], history: [&[f64]; 2], n: usize, first_lag: usize, rhs: &mut [f64]) {
        self.history_columns_into(damping, history, n, first_lag, 1, rhs);
    }

    /// [`LatticeLags::history_into`] for `columns` histories at once, as
    /// [`history_columns_into`](super::marching::history_columns_into) lays them out
    /// (`[(slot · dofs + d) · columns + c]`).
    pub fn history_columns_into(
        &self,
        damping: &[f64],
        history: [&[f64]; 2],
        n: usize,
        first_lag: usize,
        columns: usize,
        rhs: &mut [f64],
    ) {
        use rayon::prelude::*;
        let ring = self.lags.len();
        let r = columns;
        let width = rhs.len();
        let active = first_lag..ring.min(n);
        rhs.par_chunks_mut(3 * r).enumerate().for_each(|(a, out)| {
            out.fill(0.0);
            let (c, cell) = self.lattice.class_and_cell(a);
            let mut acc = vec![0.0; 3 * r];
            for q in active.clone() {
                let m = &self.lags[q];
                let d = damping[q];
                let s = (n - q) % ring;
                let p = &history[1][s * width..(s + 1) * width];
                let u = &history[0][s * width..(s + 1) * width];
                acc.fill(0.0);
                for j in m.class_start[c]..m.class_start[c + 1] {
                    let Some(e) = self.lattice.element(cell, m.offsets[j]) else {
                        continue;
                    };
                    let loaded = self.loaded[e];
                    for (kn, &b) in self.elements[e].iter().enumerate() {
                        let (g, h) = (&m.g[j][kn], &m.h[j][kn]);
                        for k in 0..3 {
                            let acc = &mut acc[k * r..(k + 1) * r];
                            for i in 0..3 {
                                let at = (3 * b + i) * r;
                                if q > 0 {
                                    let hv = h[3 * k + i];
                                    for (o, x) in acc.iter_mut().zip(&u[at..at + r]) {
                                        *o -= hv * x;
                                    }
                                }
                                if loaded {
                                    let gv = g[3 * k + i];
                                    for (o, x) in acc.iter_mut().zip(&p[at..at + r]) {
                                        *o += gv * x;
                                    }
                                }
                            }
                        }
                    }
                }
                for (o, x) in out.iter_mut().zip(&acc) {
                    *o += d * x;
                }
            }
        });
    }
}

fn nonzero(g: &[Block; 9], h: &[Block; 9]) -> bool {
    g.iter().chain(h).flatten().any(|&v| v != 0.0)
}

mod spectral;

pub use spectral::{BLOCK, SpectralHistory, SpectralKernels};

#[cfg(test)]
mod tests;

/// An estimate of the numbers [`LatticeLags::assemble`] stores for `mesh` (a uniform lattice,
/// else None) at step `dt`, without integrating: per class and offset, the lags between the
/// nearest and the farthest point of the element from the node (as the assembly integrates
/// them), 162 numbers each. Counted in floating point (a fuzzed step can ask for more lags than
/// a `usize` holds). For `hst show` and the plan, before a run of minutes.
pub fn estimated_entries(mesh: &SurfaceMesh, medium: &Medium, dt: f64) -> Option<f64> {
    let lattice = Lattice::of(mesh)?;
    let (ex, ey) = (lattice.ex as i64, lattice.ey as i64);
    // Lags of one pair: ⌈τ_s⌉ + 1 − (⌈τ_p⌉ − 1) between the distances, at least the lag 0.
    let lags = |near: f64, far: f64| {
        if far / (medium.cs * dt) <= 1.0 {
            return 1.0;
        }
        let first = (near / (medium.cp * dt)).ceil() - 1.0;
        (far / (medium.cs * dt)).ceil() + 1.0 - first.max(0.0)
    };
    // Distances from the node to an element spanning [lo, lo + h] along one axis.
    let span = |lo: f64, h: f64| {
        let gap = lo.max(-(lo + h)).max(0.0);
        let reach = lo.abs().max((lo + h).abs());
        (gap, reach)
    };
    let mut total = 0.0;
    for c in 0..4 {
        let (cx, cy) = (c % 2, c / 2);
        for my in -(ey - cy)..ey {
            let (gy, ry) = span((2 * my - cy) as f64 * 0.5 * lattice.hy, lattice.hy);
            for mx in -(ex - cx)..ex {
                let (gx, rx) = span((2 * mx - cx) as f64 * 0.5 * lattice.hx, lattice.hx);
                total += lags((gx * gx + gy * gy).sqrt(), (rx * rx + ry * ry).sqrt());
            }
        }
    }
    Some(162.0 * total)
}

/// An estimate of the numbers the FFT's kernels ([`SpectralKernels`]) and the transforms of
/// `histories` marchings of one column each hold for `mesh` (a uniform lattice, else None) at
/// step `dt`: lags up to the mesh's diagonal at C_s (the last one [`nonzero_lags`] can leave),
/// 9 of the 18 kernel components (those that do not vanish on a flat surface), 4 classes × 9
/// nodes of each, and 54 fields a step per history, each a complex spectrum of the
/// (2,3,5-smooth) grid of at least 2Ex × 2Ey cells.
///
/// [`nonzero_lags`]: super::kernels::nonzero_lags
pub fn spectral_entries(mesh: &SurfaceMesh, medium: &Medium, dt: f64, histories: f64) -> Option<f64> {
    let lattice = Lattice::of(mesh)?;
    let (dx, dy) = (lattice.ex as f64 * lattice.hx, lattice.ey as f64 * lattice.hy);
    let lags = ((dx * dx + dy * dy).sqrt() / (medium.cs * dt)).ceil() + 2.0;
    let ly = spectral::smooth_length(2 * lattice.ey);
    let frequencies = (spectral::smooth_length(2 * lattice.ex) * (ly / 2 + 1)) as f64;
    Some(2.0 * lags * frequencies * (9.0 * 36.0 + 54.0 * histories))
}
