//! What the structure stands on, below the abutments' footings: the soil's boundary elements
//! coupled to the footings' bases ([`soil`]: the full path marches them with the structure) and
//! the soil reduced to the footings' rigid motions ([`footings`]: a precomputed step response,
//! the reduced path). Both implement [`Foundation`] for the full path's time stepping; the modal
//! path takes the reduced one's [`footings::FootingResponse`] (ARCHITECTURE "Layers").

use std::fmt;

use faer::Col;

pub mod footings;
pub mod soil;

/// What stands under the structure on the full path: the soil marched with it (its force has a
/// known part each step and an implicit part in K̂, see `foundation::soil`).
pub trait Foundation: Send {
    /// Adds the known part of the soil's force at t_{n+1} to `f` (before the step's solve).
    fn add_known_force(&mut self, f: &mut Col<f64>);
    /// Completes the soil's step with the structure's new displacements.
    fn advance(&mut self, u: &Col<f64>);
    /// Puts the soil at rest under the static displacements `u`, held since forever.
    fn hold(&mut self, u: &Col<f64>);
    /// Number of points on the ground whose motion [`Foundation::ground`] gives (0 where the
    /// foundation has no ground surface of its own, as the soil reduced to the footings).
    fn ground_count(&self) -> usize {
        0
    }
    /// The displacement (m, x y z in model axes, z up) of each ground point after the last step
    /// (or at rest after [`Foundation::hold`]), into `out` (`ground_count` entries).
    fn ground(&self, _out: &mut [[f64; 3]]) {}
}

/// Why a foundation could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum FoundationError {
    /// The model has no footings to couple the soil to.
    NoFootings,
    /// The footings' bases are not on one level (the surface mesh is one plane).
    NotLevel,
    /// The footings' bases are fixed: the model was built for the fixed base.
    FixedBases,
    /// A base node of a footing is fixed.
    FixedBaseNode,
    /// A soil node on a footprint has no footing node above it (m).
    NodeUnderNoFooting { x: f64, y: f64 },
    /// A footing base has too few nodes to fix its six rigid motions.
    TooFewBaseNodes,
    /// The footings' DOFs are not those the soil was coupled to.
    OtherDofs,
    /// The step response did not settle on its static value.
    NotSettled { steps: usize, off: f64, tolerance: f64 },
    /// `layout = lattice`, and no uniform lattice fits the footprints (why).
    NoLattice(String),
    /// A ground receiver (x, y, m) is not on the soil's mesh.
    OffTheMesh { x: f64, y: f64 },
}

impl fmt::Display for FoundationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoFootings => f.write_str("the soil needs the abutments' footings, and the model has none"),
            Self::NotLevel => f.write_str("the footings' bases are not on one level"),
            Self::FixedBases => f.write_str("the footings' bases are fixed: build the model with the soil"),
            Self::FixedBaseNode => f.write_str("a footing base node is fixed"),
            Self::NodeUnderNoFooting { x, y } => {
                write!(f, "the soil node at ({x:.3}, {y:.3}) m is under no footing")
            }
            Self::TooFewBaseNodes => f.write_str("a footing base cannot fix its rigid motions (too few nodes)"),
            Self::OtherDofs => f.write_str("the footings' DOFs are not those the soil is coupled to"),
            Self::NotSettled { steps, off, tolerance } => write!(
                f,
                "the soil's response to the footings' motions has not settled on its static value after {steps} steps \
                 ({off:.1e} off, {tolerance:.0e} asked): the soil mesh is too coarse or too small for the reduced path; \
                 refine `element_size`, enlarge `extent`, or keep `β` near 0.5"
            ),
            Self::NoLattice(why) => write!(
                f,
                "the soil cannot be meshed as a lattice: {why}; write `layout = fitted`"
            ),
            Self::OffTheMesh { x, y } => write!(
                f,
                "the ground receiver at ({x:.3}, {y:.3}) m is off the soil's mesh: enlarge the soil mesh's `extent`"
            ),
        }
    }
}

impl std::error::Error for FoundationError {}

#[cfg(test)]
mod tests {
    use super::FoundationError;

    #[test]
    fn foundation_errors_read_as_sentences() {
        for e in [
            FoundationError::NoFootings,
            FoundationError::NotLevel,
            FoundationError::FixedBases,
            FoundationError::FixedBaseNode,
            FoundationError::NodeUnderNoFooting { x: 1.0, y: -2.5 },
            FoundationError::OffTheMesh { x: 1.0, y: 20.0 },
            FoundationError::TooFewBaseNodes,
            FoundationError::OtherDofs,
            FoundationError::NotSettled {
                steps: 400,
                off: 0.02,
                tolerance: 1e-3,
            },
        ] {
            crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
        }
    }
}
