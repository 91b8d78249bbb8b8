//! What an analysis asks of a structure, so that one driver serves every bridge kind (issue 19).
//!
//! [`CheckedStructure`] is what `analysis eurocode` asks: the structure's band, the check's
//! damping on it, its path prepared for that damping, each train's peaks over the check's speeds,
//! how it was solved, the beam of DER and LIR, and the refinements of the error estimate. The 3D
//! deck on its reduced or full path (`eurocode::Deck`) and the beam on its modal or FE path
//! (`beam::BeamModel`) implement it, and `eurocode::check` is the one driver: the trains, the
//! speeds, the loop over the trains, the timing and the report are written once.
//!
//! [`CaseStructure`] is what the run asks of a case's structure: its analyses, the lines the run
//! starts with, what must happen before the first analysis that steps in time (the deck's band),
//! and each analysis's result. `analysis::drive` is the one loop over a case's analyses; the deck
//! (`DeckRun` in `analysis/mod.rs`) and the beam (`beam::BeamRun`) implement it.
//!
//! `analysis sweep` asks a third thing, `sweep::SweptPath` (its passages' peaks at every speed
//! and the largest's error), and `sweep::Sweep::curve` is its one driver.
//!
//! A new bridge kind implements all three once. Its `modes` and `passage` are its own code
//! inside `CaseStructure::run` (`passage_run.rs` for the deck, `beam.rs` for the beam): the deck's
//! carry a vehicle, the soil and its grounds, which a beam has not, and their results and files
//! differ (see ARCHITECTURE.md, "Structures").

use super::eurocode::{Refinement, TrainPeaks};
use super::results::{CaseResults, Entry, SimplifiedBeam};
use super::{AnalysisError, RunError};
use crate::case::{Analysis, EurocodeCheck};
use crate::train::Train;

/// A case's structure as its analyses run on it.
pub(crate) trait CaseStructure {
    /// The case's analyses, in their order.
    fn analyses(&self) -> &[Analysis];

    /// The lines the run's results start with.
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }

    /// Runs before the first analysis that steps in time, with the results so far: a refusal
    /// stops the run.
    fn before_stepping(&mut self, _results: &mut CaseResults, _log: &mut dyn FnMut(&str)) -> Result<(), RunError> {
        Ok(())
    }

    /// The result of the case's analysis `index`.
    fn run(&mut self, index: usize, log: &mut dyn FnMut(&str)) -> Result<Entry, AnalysisError>;
}

/// A structure `analysis eurocode` runs on.
pub(crate) trait CheckedStructure: Sync {
    /// The check's damping as the structure's path takes it (ζ of every mode, Rayleigh α0, α1).
    type Damping;
    /// The structure's path prepared for one damping: what every passage of the check shares.
    type Path<'p>: Sync
    where
        Self: 'p;

    /// f1 and the counted frequency max(30 Hz, 1.5 f1, f3) of EN 1990 A2.4.4.2.1, Hz.
    fn band(&self) -> Result<(f64, f64), AnalysisError>;

    /// The check's damping (the structure's own, or Table 6.6 + Δζ) and the sentence that says it.
    fn damping(&self, check: &EurocodeCheck, f1: f64, counted: f64) -> (Self::Damping, String);

    /// The path every passage of the check runs on, for `damping`; `trains` are the check's.
    fn prepare<'p>(
        &'p self,
        check: &EurocodeCheck,
        damping: &Self::Damping,
        trains: &[Train],
        log: &mut dyn FnMut(&str),
    ) -> Result<Self::Path<'p>, AnalysisError>;

    /// One train at every speed (in parallel): the peaks at each of the check's points and the
    /// largest static displacement there.
    fn train_peaks(
        &self,
        path: &Self::Path<'_>,
        check: &EurocodeCheck,
        train: &Train,
        coach: f64,
        speeds: &[f64],
        log: &mut dyn FnMut(&str),
    ) -> Result<TrainPeaks, AnalysisError>;

    /// How the structure was solved: "the reduced path (…)".
    fn path_text(&self, path: &Self::Path<'_>, check: &EurocodeCheck) -> String;

    /// The simply supported beam DER and LIR are computed on, when they apply.
    fn simplified(
        &self,
        check: &EurocodeCheck,
        damping: &Self::Damping,
        f1: f64,
    ) -> Result<Option<SimplifiedBeam>, AnalysisError>;

    /// The report's closing paragraph.
    fn assumptions(&self, check: &EurocodeCheck, simplified: Option<&SimplifiedBeam>) -> String;

    /// The refinements the governing cases run again with, for their errors (`Refinement`).
    fn refinements<'a, 'p: 'a>(
        &'a self,
        path: &'a Self::Path<'p>,
        check: &'a EurocodeCheck,
        counted: f64,
        trains: &'a [Train],
        log: &mut dyn FnMut(&str),
    ) -> Result<Vec<Refinement<'a>>, AnalysisError>;
}
