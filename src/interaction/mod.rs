//! Wheel-rail contact and the coupled vehicle-structure time integrator (paper Sections 3-4):
//! the train at one of three levels (`vehicle`), the contact law (`contact`), the structure seen
//! from its rails on the full or the modal path (`structure`), and one passage (`passage`).

pub mod contact;
pub mod passage;
pub mod structure;
pub mod vehicle;
