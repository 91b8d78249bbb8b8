//! The bridge of a case as a finite-element model (paper §4.1). Built so far: the deck (slab on
//! beams, solid elements). Bearings, abutments and the track follow with issue 5.

pub mod deck;
