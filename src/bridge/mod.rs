//! The bridge and track of a case as a finite-element model (paper §4.1): the deck of solids on
//! bearings on solid abutments, and the ballasted track (ballast solids, sleepers, pads, rails)
//! over the deck and the approaches.

pub mod classify;
pub mod deck;
pub mod model;

pub use model::{BridgeModel, Part, Parts, build};
