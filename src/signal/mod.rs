//! Signal processing of computed histories.

pub mod filter;
