//! The case language: grammar, syntax tree, units, diagnostics and formatter.

pub mod ast;
pub mod diagnostic;
pub mod format;
pub mod parse;
pub mod snippet;
pub mod source;
pub mod units;
