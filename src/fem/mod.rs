//! The finite-element core (paper Section 2, Eqs. 2-5): elements, dense assembly into
//! `faer::Mat`, modes, Rayleigh damping, Newmark integration and moving loads.

pub mod assembly;
pub mod beam;
pub mod damping;
pub mod grid;
pub mod hex8;
pub mod mesh;
pub mod model;
pub mod modes;
pub mod moving;
pub mod newmark;
pub mod seq;
pub mod sparse;
