//! Structured meshes: a box of hexahedra, the building block of decks, beams, ballast and
//! abutments.

use super::model::{Model, SolidElement};

/// The node grid of a box added to a model: node (i, j, k) for 0 ≤ i ≤ nx, 0 ≤ j ≤ ny, 0 ≤ k ≤ nz.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoxGrid {
    pub nx: usize,
    pub ny: usize,
    pub nz: usize,
    /// Index of node (0, 0, 0) in the model.
    pub first: usize,
}

impl BoxGrid {
    /// The model index of grid node (i, j, k).
    pub fn node(&self, i: usize, j: usize, k: usize) -> usize {
        self.first + (k * (self.ny + 1) + j) * (self.nx + 1) + i
    }
}

/// The eight corners of grid cell (i, j, k) in `hex8`'s node order, from a function of the
/// offsets (0 or 1 along each axis): the bottom face counter-clockwise, then the top face.
pub fn hex_corners<T>(corner: impl Fn(usize, usize, usize) -> T) -> [T; 8] {
    [
        corner(0, 0, 0),
        corner(1, 0, 0),
        corner(1, 1, 0),
        corner(0, 1, 0),
        corner(0, 0, 1),
        corner(1, 0, 1),
        corner(1, 1, 1),
        corner(0, 1, 1),
    ]
}

/// Material of the elements of a box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solid {
    /// Pa
    pub young: f64,
    pub poisson: f64,
    /// kg/m³
    pub density: f64,
}

/// Adds a box [origin, origin + size] meshed with nx × ny × nz hexahedra (node order of
/// `hex8`) to `model`.
pub fn add_box(model: &mut Model, origin: [f64; 3], size: [f64; 3], divisions: [usize; 3], solid: Solid) -> BoxGrid {
    let [nx, ny, nz] = divisions.map(|d| d.max(1));
    let grid = BoxGrid {
        nx,
        ny,
        nz,
        first: model.nodes.len(),
    };
    for k in 0..=nz {
        for j in 0..=ny {
            for i in 0..=nx {
                model.add_node([
                    origin[0] + size[0] * i as f64 / nx as f64,
                    origin[1] + size[1] * j as f64 / ny as f64,
                    origin[2] + size[2] * k as f64 / nz as f64,
                ]);
            }
        }
    }
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let nodes = hex_corners(|a, b, c| grid.node(i + a, j + b, k + c));
                model.solids.push(SolidElement {
                    nodes,
                    young: solid.young,
                    poisson: solid.poisson,
                    density: solid.density,
                });
            }
        }
    }
    grid
}
