//! hst: vibration of railway bridges under high-speed trains (multibody train, finite-element
//! track and bridge, boundary-element soil). See ARCHITECTURE.md for the pipeline.

// Negated comparisons are deliberate: `!(x > 0.0)` is true for NaN, which must be rejected too.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod bem;
pub mod bridge;
pub mod case;
pub mod cli;
pub mod dsl;
pub mod eurocode;
pub mod excitation;
pub mod fem;
pub mod foundation;
pub mod interaction;
pub mod output;
pub mod signal;
pub mod train;
pub mod vec3;
pub mod verify;
