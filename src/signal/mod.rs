//! Signal processing of computed histories.

pub mod filter;
pub mod identify;
pub mod octave;
pub mod sdof;
pub mod spectrum;
