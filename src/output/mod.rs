//! Result files: CSV tables, SVG plots and VTK (.vtu) meshes, and the folder they go into
//! (`dir`: written all or nothing, so no half file and no mixed set is left behind).
//!
//! The writers here only make the text (`String`); the caller writes it. They never panic:
//! non-finite values, empty series and zero ranges give a readable file, not an error.
//!
//! - `csv`: tables, one column per quantity with its unit in the header, exact round trip.
//! - `svg`: line plots (1-2-5 and decade ticks, legend, reference lines, per-pixel decimation)
//!   and wireframe pictures of meshes and mode shapes.
//! - `vtu`: VTK XML unstructured grids of hexahedra and beams with point and cell data, and
//!   ParaView collections (.pvd) of them.

pub mod csv;
pub mod dir;
mod mesh_picture;
mod plot;
pub mod report;
pub mod show;
pub mod svg;
pub mod vtu;
