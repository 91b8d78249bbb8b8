//! `analysis modes`: the lowest modes of the bridge model, classified, and the Rayleigh damping
//! that the case's damping block sets from two deck modes (paper Eqs. 3-5).

use faer::Mat;

use crate::bridge::classify::{ModeInfo, classify};
use crate::bridge::model::{BridgeModel, Parts, build};
use crate::case::{Bridge, BridgeMesh, Case};
use crate::fem::damping::Rayleigh;
use crate::fem::modes::SubspaceSettings;
use crate::fem::sparse::{SparseSystem, assemble_sparse, lowest_modes_sparse};

use super::AnalysisError;

/// Sizes of a model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Counts {
    pub nodes: usize,
    pub solids: usize,
    pub beams: usize,
    pub springs: usize,
    pub dofs: usize,
}

/// A built and assembled model.
pub struct Assembled {
    pub bridge: BridgeModel,
    pub system: SparseSystem,
    pub counts: Counts,
}

/// Builds and assembles the model of a case.
pub fn assemble_case(case: &Case, parts: Parts) -> Result<Assembled, AnalysisError> {
    let bridge = build(case, parts)?;
    let system = assemble_sparse(&bridge.model).map_err(|source| AnalysisError::Fem {
        what: "assembling the model",
        source,
    })?;
    let counts = Counts {
        nodes: bridge.model.nodes.len(),
        solids: bridge.model.solids.len(),
        beams: bridge.model.beams.len(),
        springs: bridge.model.springs.len(),
        dofs: system.dofs.len(),
    };
    Ok(Assembled { bridge, system, counts })
}

/// The lowest modes of a model, classified.
pub struct ModalSolution {
    /// Hz, lowest first.
    pub frequencies: Vec<f64>,
    pub omega: Vec<f64>,
    pub info: Vec<ModeInfo>,
    /// M-normalised shapes over the free DOFs, one column per mode.
    pub shapes: Mat<f64>,
    pub iterations: usize,
}

impl ModalSolution {
    /// Index (0-based, among all modes) of deck mode `n` (1-based).
    pub fn deck_mode(&self, n: usize) -> Option<usize> {
        self.info.iter().position(|i| i.deck_number == Some(n))
    }
}

/// The `count` lowest modes of an assembled model.
pub fn solve(a: &Assembled, count: usize) -> Result<ModalSolution, AnalysisError> {
    let (modes, iterations) = lowest_modes_sparse(&a.system.k, &a.system.m, count, SubspaceSettings::default())
        .map_err(|source| AnalysisError::Fem {
            what: "the eigen solver",
            source,
        })?;
    let info = classify(&a.bridge, &a.system.dofs, modes.shapes.as_ref());
    Ok(ModalSolution {
        frequencies: modes.frequencies(),
        omega: modes.omega.clone(),
        info,
        shapes: modes.shapes,
        iterations,
    })
}

/// Modes until deck mode `needed` is among them (or `limit` modes are reached).
pub fn solve_until_deck_mode(
    a: &Assembled,
    count: usize,
    needed: usize,
    limit: usize,
) -> Result<ModalSolution, AnalysisError> {
    let mut n = count.max(needed + 2);
    loop {
        let s = solve(a, n)?;
        if s.deck_mode(needed).is_some() || n >= limit {
            return Ok(s);
        }
        n = (2 * n).min(limit);
    }
}

/// Rayleigh damping set from ζ at two deck modes.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DampingFit {
    pub zeta: f64,
    /// The deck modes (1-based) and their frequencies, Hz.
    pub modes: [usize; 2],
    pub frequencies: [f64; 2],
    /// 1/s and s.
    pub alpha0: f64,
    pub alpha1: f64,
}

impl DampingFit {
    pub fn rayleigh(&self) -> Rayleigh {
        Rayleigh {
            alpha0: self.alpha0,
            alpha1: self.alpha1,
        }
    }
}

/// α0 and α1 from the damping block and the modes (paper Eqs. 3-5).
pub fn damping_fit(bridge: &Bridge, modes: &ModalSolution) -> Result<DampingFit, AnalysisError> {
    let [i, j] = bridge.damping.modes;
    let find = |n: usize| {
        modes.deck_mode(n).ok_or_else(|| {
            AnalysisError::Other(format!(
                "the damping block asks for deck mode {n}, but only {} deck modes are among the {} modes computed",
                modes.info.iter().filter(|m| m.deck_number.is_some()).count(),
                modes.info.len()
            ))
        })
    };
    let (mi, mj) = (find(i)?, find(j)?);
    let zeta = bridge.damping.zeta;
    let r = Rayleigh::from_two_modes(zeta, modes.omega[mi], zeta, modes.omega[mj]);
    Ok(DampingFit {
        zeta,
        modes: [i, j],
        frequencies: [modes.frequencies[mi], modes.frequencies[mj]],
        alpha0: r.alpha0,
        alpha1: r.alpha1,
    })
}

/// The case with every mesh size divided by `refine` and every layer count multiplied by it
/// (rounded, at least 1).
pub fn refined(case: &Case, refine: f64) -> Case {
    let mut c = case.clone();
    let m: &mut BridgeMesh = &mut c.bridge.mesh;
    m.element_size /= refine;
    m.across /= refine;
    m.abutment_size /= refine;
    let layers = |n: usize| ((n as f64 * refine).round() as usize).max(1);
    m.slab_layers = layers(m.slab_layers);
    m.beam_layers = layers(m.beam_layers);
    m.ballast_layers = layers(m.ballast_layers);
    c
}

/// One level of a mesh convergence study.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Level {
    pub refine: f64,
    pub counts: Counts,
    /// Frequencies of deck modes 1-4, Hz (NaN when a deck mode is not found).
    pub deck_frequencies: [f64; 4],
}

/// Deck modes 1-4 at each refinement factor.
pub fn convergence(case: &Case, parts: Parts, factors: &[f64]) -> Result<Vec<Level>, AnalysisError> {
    let mut out = Vec::new();
    for &refine in factors {
        let a = assemble_case(&refined(case, refine), parts)?;
        let s = solve_until_deck_mode(&a, 12, 4, 48)?;
        let mut f = [f64::NAN; 4];
        for (n, slot) in f.iter_mut().enumerate() {
            if let Some(m) = s.deck_mode(n + 1) {
                *slot = s.frequencies[m];
            }
        }
        out.push(Level {
            refine,
            counts: a.counts,
            deck_frequencies: f,
        });
    }
    Ok(out)
}
