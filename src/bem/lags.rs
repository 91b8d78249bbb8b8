//! The lags of the boundary elements in either storage: per node pair
//! ([`LagMatrix`], any mesh) or per offset on a uniform lattice ([`LatticeLags`]), behind one
//! interface the coupling marches with.

use super::element::{AdaptiveRule, SurfaceMesh};
use super::kernels::Medium;
use super::lattice::LatticeLags;
use super::marching::{Block, LagMatrix, assemble_lags, history_columns_into, history_into};

/// How an [`Interface`](super::coupling::Interface) stores its lags: per node pair (any mesh) or per offset on a uniform
/// lattice ([`super::lattice`]). Both give the same blocks; the lattice's storage grows with the
/// mesh, the pairs' with its square.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Storage {
    Pairs,
    Lattice,
}

/// The lag matrices in one of the two [`Storage`]s.
pub enum Lags {
    Pairs(Vec<LagMatrix>),
    Lattice(LatticeLags),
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
        Some(match storage {
            Storage::Pairs => Lags::Pairs(assemble_lags(mesh, medium, dt, rule, loaded)),
            Storage::Lattice => Lags::Lattice(LatticeLags::assemble(mesh, medium, dt, rule, loaded)?),
        })
    }

    /// Stored lags.
    pub fn count(&self) -> usize {
        match self {
            Lags::Pairs(l) => l.len(),
            Lags::Lattice(l) => l.lag_count(),
        }
    }

    /// Stored numbers, all lags.
    pub fn stored_entries(&self) -> usize {
        match self {
            Lags::Pairs(l) => l.iter().map(|m| 18 * m.columns.len()).sum(),
            Lags::Lattice(l) => l.stored_entries(),
        }
    }

    /// The history sum of step n (see [`history_into`]).
    pub fn history_into(&self, damping: &[f64], history: [&[f64]; 2], n: usize, first_lag: usize, rhs: &mut [f64]) {
        match self {
            Lags::Pairs(l) => history_into(l, damping, history, n, first_lag, rhs),
            Lags::Lattice(l) => l.history_into(damping, history, n, first_lag, rhs),
        }
    }

    /// The history sums of `columns` histories at once (see [`history_columns_into`]).
    #[allow(clippy::too_many_arguments)]
    pub fn history_columns_into(
        &self,
        damping: &[f64],
        history: [&[f64]; 2],
        n: usize,
        first_lag: usize,
        columns: usize,
        carries: &[bool],
        rhs: &mut [f64],
    ) {
        match self {
            Lags::Pairs(l) => history_columns_into(l, damping, history, n, first_lag, columns, carries, rhs),
            Lags::Lattice(l) => l.history_columns_into(damping, history, n, first_lag, columns, rhs),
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
            Lags::Lattice(l) => l.visit_row(q, a, visit),
        }
    }
}
