//! What a run of a case found, as typed values (issue 19, the results layer): the analyses compute
//! these and write no bytes; `output::report` turns them into the printed text, the files and
//! `summary.json`. Every result is `serde::Serialize`, so a script (the Python package) reads the
//! same numbers the files hold.
//!
//! The entries are in the order the analyses ran, with the run's own lines (the resolution chosen
//! for the deck's band) where they were decided.

mod beam;
mod eurocode;
mod passage;

pub use beam::*;
pub use eurocode::*;
pub use passage::*;

use serde::Serialize;

use super::modal::{Counts, DampingFit, Level};
use super::receptance::Receptance;

/// Everything a run of a case computed, in the order it was computed.
#[derive(Clone, Debug, Default, Serialize)]
pub struct CaseResults {
    pub entries: Vec<Entry>,
}

impl CaseResults {
    /// How many entries are analyses (not notes).
    pub fn analyses(&self) -> usize {
        self.entries.iter().filter(|e| !matches!(e, Entry::Note(_))).count()
    }
}

/// One entry of a run: a note of the run itself, or an analysis's result.
#[derive(Clone, Debug, Serialize)]
#[serde(tag = "kind", content = "result", rename_all = "snake_case")]
pub enum Entry {
    /// A line the run prints before the analyses after it, e.g. "resolution: `dt` = 1 ms …".
    Note(String),
    Modes(Box<ModesResult>),
    Receptance(Box<ReceptanceResult>),
    Passage(Box<PassageResult>),
    /// `analysis sweep`, on the deck or on a beam.
    Sweep(Box<SweepResult>),
    /// `analysis eurocode`, on the deck or on a beam.
    Eurocode(Box<EurocodeResult>),
    /// `analysis modes` on a beam: the FE and the modal path's frequencies against the closed form.
    BeamModes(Box<BeamModesResult>),
    /// `analysis passage` on a beam: moving forces, histories and peaks per speed.
    BeamPassage(Box<BeamPassageResult>),
    /// `analysis ground`: the half-space under its loads.
    Ground(Box<GroundResult>),
}

/// A finite-element mesh for pictures and VTU files: node coordinates (m), the hexahedra's and the
/// beams' nodes.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Mesh {
    pub points: Vec<[f64; 3]>,
    pub hexes: Vec<[usize; 8]>,
    pub lines: Vec<[usize; 2]>,
}

/// One mode of a `modes` analysis, as its table row.
#[derive(Clone, Debug, Serialize)]
pub struct ModeRow {
    /// 1-based, in order of frequency.
    pub mode: usize,
    pub frequency_hz: f64,
    /// The vertical deck mode's number (1-based), for the modes classified as such.
    pub deck_mode: Option<usize>,
    /// The classification's words ("vertical bending 1", …).
    pub shape: String,
    /// How well the shape fits its class (0-1).
    pub fit: f64,
    /// Share of the kinetic energy in the deck, the ballast and sleepers, the rails and the
    /// abutments.
    pub shares: [f64; 4],
}

/// A picture of a deck mode: its nodal displacements (m, mass-normalised shape) and the largest
/// displacement of a deck node.
#[derive(Clone, Debug, Serialize)]
pub struct DeckPicture {
    /// The deck mode's number (1-based).
    pub deck_mode: usize,
    /// The mode's row in [`ModesResult::modes`]' numbering (1-based).
    pub mode: usize,
    pub frequency_hz: f64,
    pub shape: String,
    pub displacements: Vec<[f64; 3]>,
    pub deck_peak: f64,
}

/// `analysis modes`: the modes shown (the count asked for, or all up to the frequency), their
/// shapes on the mesh, the Rayleigh fit, and the convergence and soil results when asked for.
#[derive(Clone, Debug, Serialize)]
pub struct ModesResult {
    pub label: String,
    pub counts: Counts,
    pub modes: Vec<ModeRow>,
    pub rayleigh: DampingFit,
    #[serde(skip)]
    pub mesh: Mesh,
    /// The nodal displacements of each shown mode, in the order of `modes`.
    #[serde(skip)]
    pub shapes: Vec<Vec<[f64; 3]>>,
    /// The deck's hexahedra (for the pictures' outline).
    #[serde(skip)]
    pub deck_hexes: Vec<[usize; 8]>,
    /// The larger of the span and the deck's width, m (the pictures' scale).
    pub deck_size: f64,
    #[serde(skip)]
    pub pictures: Vec<DeckPicture>,
    /// The mesh convergence levels (`convergence = true`).
    pub convergence: Option<Vec<Level>>,
    /// The first mode on the soil (`soil = on`).
    pub soil: Option<ModesOnSoil>,
}

/// How a `modes` analysis with the soil found the first mode on the soil.
#[derive(Clone, Debug, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModesOnSoil {
    /// The case's own receptance on the soil gives it (reported there).
    ByReceptance,
    /// The paper's receptance, fixed and on the soil, compared.
    Compared(SsiComparison),
}

/// The fixed-base and the soil receptances side by side (free decay): the frequency shift and
/// the damping the soil adds, and the peaks of the first point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SsiComparison {
    pub fixed_f1_hz: Option<f64>,
    pub soil_f1_hz: Option<f64>,
    pub fixed_zeta: Option<f64>,
    pub soil_zeta: Option<f64>,
    pub fixed_peak_m: f64,
    pub soil_peak_m: f64,
}

/// The numerical error of a receptance's results, from the same record at dt/2: 4/3 of each
/// difference (Richardson for the average-acceleration scheme, of order 2).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReceptanceError {
    pub refined_dt_s: f64,
    pub peak_frequency_hz: f64,
    pub decay_frequency_hz: Option<f64>,
    pub decay_zeta: Option<f64>,
    pub peak_abs_uz_m: f64,
    pub seconds: f64,
}

/// The mesh part of the first deck mode's error, from the three meshes of `convergence`
/// (refinements ×0.5, ×1, ×2, sizes h, h/2 and h/4 of the coarse one): with the observed order
/// p = log₂((f_½ − f_1)/(f_1 − f_2)) the case mesh's error is |f_1 − f_2| · 2^p/(2^p − 1)
/// (Richardson: f ≈ f_∞ + C h^p). Where the differences do not shrink like a power of h (of
/// opposite signs, or p < 0.5) no order is trusted and the error is twice the larger difference.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MeshError {
    pub f1_hz: f64,
    pub observed_order: Option<f64>,
}

/// A receptance record on the fixed base with its numerical error and, when a `modes` analysis
/// ran the convergence meshes before it, the mesh part of f1's error.
#[derive(Clone, Debug, Serialize)]
pub struct FixedReceptance {
    pub record: Receptance,
    pub error: ReceptanceError,
    pub mesh_error: Option<MeshError>,
}

/// `analysis receptance`: on the fixed base, on the soil, or both and their comparison.
#[derive(Clone, Debug, Serialize)]
pub struct ReceptanceResult {
    pub label: String,
    pub fixed: Option<FixedReceptance>,
    pub soil: Option<Receptance>,
    pub ssi: Option<SsiComparison>,
}

/// `analysis ground`: the half-space's mesh and each receiver's histories.
#[derive(Clone, Debug, Serialize)]
pub struct GroundResult {
    pub label: String,
    /// `fitted` or `lattice`.
    pub layout: String,
    pub nodes: usize,
    pub elements: usize,
    /// The meshed surface's x and y ranges, m.
    pub mesh_x_m: [f64; 2],
    pub mesh_y_m: [f64; 2],
    pub dt_s: f64,
    /// Steps marched; the histories hold steps + 1 samples from t = 0.
    pub steps: usize,
    /// The loads' names.
    pub loads: Vec<String>,
    pub receivers: Vec<GroundReceiverResult>,
}

/// One receiver of `analysis ground`.
#[derive(Clone, Debug, Serialize)]
pub struct GroundReceiverResult {
    pub name: String,
    pub x_m: f64,
    pub y_m: f64,
    /// Until the mesh's edge is felt here, s.
    pub window_s: f64,
    /// Largest |u_x|, |u_y|, |u_z|, m.
    pub peak_displacement_m: [f64; 3],
    /// Largest |v_x|, |v_y|, |v_z|, m/s.
    pub peak_velocity_m_s: [f64; 3],
    /// [u_x, u_y, u_z] per sample (z up), m.
    pub displacement_m: Vec<[f64; 3]>,
    /// [v_x, v_y, v_z] per sample, m/s (central differences).
    pub velocity_m_s: Vec<[f64; 3]>,
}
