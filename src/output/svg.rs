//! SVG pictures written by hand: line plots of results (time histories, spectra, speed sweeps)
//! and wireframe pictures of meshes and mode shapes.
//!
//! Every picture is a standalone SVG 1.1 document of [`WIDTH`] × [`HEIGHT`] px with plain
//! `sans-serif` text: no scripts, fonts or external references, and the same input gives the same
//! bytes. Nothing here panics: non-finite values break a line, empty or zero ranges are widened,
//! nonpositive values are left out of log axes, and text is XML-escaped.

pub use super::mesh_picture::{View, boundary_edges, hex_edges, mesh_picture};
pub use super::plot::{HEIGHT, Plot, Series, Style, WIDTH, escape, render};

/// A small XML reader for the tests: well-formedness (one root, balanced and properly nested
/// tags, quoted and unique attributes, valid entities, no stray `<` or `&`) and the tree.
#[cfg(test)]
pub(crate) mod xml;
