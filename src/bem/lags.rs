//! The lags of the boundary elements in either storage: per node pair
//! ([`LagMatrix`], any mesh) or per offset on a uniform lattice ([`LatticeLags`]), behind one
//! interface the coupling marches with.

use super::element::{AdaptiveRule, SurfaceMesh};
use super::kernels::Medium;
use super::lattice::{LatticeLags, SpectralHistory, SpectralKernels, WeightedVisit};
use super::marching::{Block, LagMatrix, assemble_lags_upto, history_columns_into, history_into};

/// How an [`Interface`](super::coupling::Interface) stores its lags: per node pair (any mesh) or per offset on a uniform
/// lattice ([`super::lattice`]). Both give the same blocks; the lattice's storage grows with the
/// mesh, the pairs' with its square.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    Pairs,
    Lattice,
}

/// The lag matrices in one of the two [`Storage`]s; on the lattice with the spectra of its
/// entries, through which the history sum of a step runs by FFT.
pub enum Lags {
    Pairs(Vec<LagMatrix>),
    Lattice(Box<LatticeLags>, Box<SpectralKernels>),
}

/// What one marching keeps beside the shared lags for its history sums: on the lattice, the
/// transforms of its past fields.
#[derive(Clone)]
pub struct HistoryState(Option<SpectralHistory>);

impl HistoryState {
    /// Forgets what was kept: the history rings were rewritten.
    pub fn clear(&mut self) {
        if let Some(s) = &mut self.0 {
            s.clear();
        }
    }

    /// The transforms a lattice's FFT history reads, made for `columns` if this state has none
    /// (one made by [`Lags::state`] always has them; the direct table is compacted away, so the
    /// FFT is the lattice's only history sum).
    fn kept(&mut self, kernels: &SpectralKernels, columns: usize) -> &mut SpectralHistory {
        self.0.get_or_insert_with(|| kernels.history(columns))
    }
}

impl Lags {
    /// Assembles the lags of `mesh` in `storage`, the elements for which `loaded(e)` holds
    /// carrying traction; None for the lattice when the mesh is not uniform.
    pub fn assemble(
        storage: Storage,
        mesh: &SurfaceMesh,
        medium: &Medium,
        dt: f64,
        rule: &AdaptiveRule,
        loaded: &(dyn Fn(usize) -> bool + Sync),
    ) -> Option<Lags> {
        Self::assemble_upto(storage, mesh, medium, dt, rule, loaded, usize::MAX)
    }

    /// [`Lags::assemble`] for the lags up to `max_lag` only.
    pub fn assemble_upto(
        storage: Storage,
        mesh: &SurfaceMesh,
        medium: &Medium,
        dt: f64,
        rule: &AdaptiveRule,
        loaded: &(dyn Fn(usize) -> bool + Sync),
        max_lag: usize,
    ) -> Option<Lags> {
        Some(match storage {
            Storage::Pairs => Lags::Pairs(assemble_lags_upto(mesh, medium, dt, rule, loaded, max_lag)),
            Storage::Lattice => {
                let lattice = LatticeLags::assemble_upto(mesh, medium, dt, rule, loaded, max_lag)?;
                let spectral = SpectralKernels::new(&lattice);
                Lags::Lattice(Box::new(lattice), Box::new(spectral))
            }
        })
    }

    /// A fresh state for one marching of `columns` histories on these lags.
    pub fn state(&self, columns: usize) -> HistoryState {
        match self {
            Lags::Pairs(_) => HistoryState(None),
            Lags::Lattice(_, s) => HistoryState(Some(s.history(columns))),
        }
    }

    /// Stored lags.
    pub fn count(&self) -> usize {
        match self {
            Lags::Pairs(l) => l.len(),
            Lags::Lattice(l, _) => l.lag_count(),
        }
    }

    /// Stored numbers, all lags.
    pub fn stored_entries(&self) -> usize {
        match self {
            Lags::Pairs(l) => l.iter().map(|m| 18 * m.columns.len()).sum(),
            Lags::Lattice(l, s) => l.stored_entries() + s.stored_entries(),
        }
    }

    /// The history sum of step n (see [`history_into`]); on the lattice by FFT, through the
    /// transforms `state` keeps.
    #[allow(clippy::too_many_arguments)]
    pub fn history_into(
        &self,
        state: &mut HistoryState,
        damping: &[f64],
        history: [&[f64]; 2],
        n: usize,
        first_lag: usize,
        rhs: &mut [f64],
    ) {
        match self {
            Lags::Lattice(_, s) => s.history_into(state.kept(s, 1), damping, history, n, first_lag, rhs),
            Lags::Pairs(l) => history_into(l, damping, history, n, first_lag, rhs),
        }
    }

    /// The history sums of `columns` histories at once (see [`history_columns_into`]); on the
    /// lattice by FFT through `state` (made for as many columns).
    #[allow(clippy::too_many_arguments)]
    pub fn history_columns_into(
        &self,
        state: &mut HistoryState,
        damping: &[f64],
        history: [&[f64]; 2],
        n: usize,
        first_lag: usize,
        columns: usize,
        carries: &[bool],
        rhs: &mut [f64],
    ) {
        match self {
            Lags::Lattice(_, s) => s.history_into(state.kept(s, columns), damping, history, n, first_lag, rhs),
            Lags::Pairs(l) => history_columns_into(l, damping, history, n, first_lag, columns, carries, rhs),
        }
    }

    /// Calls `visit(b, g, h, w)` for the blocks of collocation node `a` of every lag q with its
    /// damping factor w = d_q, lag by lag (the static limit's sum; on a compacted lattice its
    /// damped sum, weight 1).
    pub fn visit_static_row(&self, a: usize, damping: &[f64], visit: WeightedVisit<'_>) {
        match self {
            Lags::Pairs(l) => {
                for (m, &d) in l.iter().zip(damping) {
                    for j in m.row(a) {
                        visit(m.columns[j], Some(&m.g[j]), &m.h[j], d);
                    }
                }
            }
            Lags::Lattice(l, _) => l.visit_static_row(a, damping, visit),
        }
    }

    /// On the lattice, keeps lag 0 and the damped sum of the lags (the FFT's spectra hold the
    /// rest, [`LatticeLags::compact`]); the pairs keep every lag.
    pub fn compact(&mut self, damping: &[f64]) {
        if let Lags::Lattice(l, _) = self {
            l.compact(damping);
        }
    }

    /// Calls `visit(b, g, h)` for the blocks of collocation node `a` at lag `q` (g None where no
    /// traction acts; the pairs' G of the free surface is zero already).
    pub fn visit_row(&self, q: usize, a: usize, visit: &mut dyn FnMut(usize, Option<&Block>, &Block)) {
        match self {
            Lags::Pairs(l) => {
                let m = &l[q];
                for j in m.row(a) {
                    visit(m.columns[j], Some(&m.g[j]), &m.h[j]);
                }
            }
            Lags::Lattice(l, _) => l.visit_row(q, a, visit),
        }
    }
}
