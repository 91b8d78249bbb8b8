//! The deck of a case as solid elements: the slab and the beams under it, meshed together so
//! that they share nodes where they meet.
//!
//! Axes: x along the track from the deck's start (the first bearing line is at x = overhang),
//! y across (0 on the centreline, positive to the left), z up (0 at the top of the slab).
//! The cross-section grid has lines at the slab's edges and at every beam's faces, and the gaps
//! between are divided into elements of at most `mesh.across`; along x elements of at most
//! `mesh.element_size`, with lines at both bearing lines.

use std::collections::HashMap;

use crate::case::Bridge;
use crate::fem::grid::{divide, grid, position};
use crate::fem::mesh::hex_corners;
use crate::fem::model::{Model, SolidElement};

/// The deck added to a model.
#[derive(Clone, Debug, PartialEq)]
pub struct Deck {
    /// Grid lines along x, y and z, m.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub z: Vec<f64>,
    /// Node of each grid point that is inside the deck.
    nodes: HashMap<(usize, usize, usize), usize>,
    /// Index in `x` of the two bearing lines.
    pub bearing_lines: [usize; 2],
    /// The beams' centre y and the grid columns (j range) of their bottoms.
    pub beam_columns: Vec<(f64, std::ops::RangeInclusive<usize>)>,
}

impl Deck {
    /// The node at grid point (i, j, k), if the deck has one there.
    pub fn node(&self, i: usize, j: usize, k: usize) -> Option<usize> {
        self.nodes.get(&(i, j, k)).copied()
    }

    /// Number of nodes of the deck.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }
}

/// The deck's own grid lines: along x the deck ends and bearing lines, across the slab edges and
/// beam faces, each gap divided to the mesh sizes of `bridge.mesh`, plus `extra_x` and `extra_y`
/// (lines of the parts that rest on the deck).
pub fn deck_lines(bridge: &Bridge, extra_x: &[f64], extra_y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (slab, beams, mesh) = (&bridge.slab, &bridge.beams, &bridge.mesh);
    let length = bridge.span + 2.0 * bridge.overhang;
    let mut xb = vec![0.0, bridge.overhang, bridge.overhang + bridge.span, length];
    xb.extend(extra_x.iter().copied().filter(|x| (0.0..=length).contains(x)));
    let half = slab.width / 2.0;
    let mut yb = vec![-half, half];
    for c in beam_centres(bridge) {
        yb.push(c - beams.width / 2.0);
        yb.push(c + beams.width / 2.0);
    }
    yb.extend(extra_y.iter().copied().filter(|y| (-half..=half).contains(y)));
    (grid(xb, mesh.element_size), grid(yb, mesh.across))
}

/// The beams' centre lines, y, m.
pub fn beam_centres(bridge: &Bridge) -> Vec<f64> {
    let beams = &bridge.beams;
    (0..beams.count)
        .map(|b| (b as f64 - (beams.count as f64 - 1.0) / 2.0) * beams.spacing)
        .collect()
}

/// Adds the deck of `bridge` to `model` with its own grid lines ([`deck_lines`] without extras).
pub fn add_deck(model: &mut Model, bridge: &Bridge) -> Deck {
    let (x, y) = deck_lines(bridge, &[], &[]);
    add_deck_on(model, bridge, x, y)
}

/// Adds the deck of `bridge` to `model` on the given lines, which must contain those of
/// [`deck_lines`].
pub fn add_deck_on(model: &mut Model, bridge: &Bridge, x: Vec<f64>, y: Vec<f64>) -> Deck {
    let (slab, beams, mesh) = (&bridge.slab, &bridge.beams, &bridge.mesh);
    let centres = beam_centres(bridge);
    let bottom = -slab.thickness - beams.depth;
    let mut z = divide(bottom, -slab.thickness, beams.depth / mesh.beam_layers as f64);
    z.extend(
        divide(-slab.thickness, 0.0, slab.thickness / mesh.slab_layers as f64)
            .into_iter()
            .skip(1),
    );
    let k_slab = mesh.beam_layers;
    let beam_columns: Vec<(f64, std::ops::RangeInclusive<usize>)> = centres
        .iter()
        .map(|c| {
            (
                *c,
                position(&y, c - beams.width / 2.0).unwrap_or(0)..=position(&y, c + beams.width / 2.0).unwrap_or(0),
            )
        })
        .collect();
    let in_beam = |j: usize| beam_columns.iter().any(|(_, r)| r.contains(&j));
    // A cell column j (between y[j] and y[j+1]) is a beam column if both its lines are in one beam.
    let beam_cell = |j: usize| beam_columns.iter().any(|(_, r)| r.contains(&j) && r.contains(&(j + 1)));

    let mut nodes = HashMap::new();
    for (i, &xi) in x.iter().enumerate() {
        for (j, &yj) in y.iter().enumerate() {
            for (k, &zk) in z.iter().enumerate() {
                let inside = k >= k_slab || in_beam(j);
                if inside {
                    nodes.insert((i, j, k), model.add_node([xi, yj, zk]));
                }
            }
        }
    }
    let mut add = |i: usize, j: usize, k: usize, young: f64, poisson: f64, density: f64| {
        let corners = hex_corners(|a, b, c| nodes.get(&(i + a, j + b, k + c)).copied());
        if corners.iter().all(Option::is_some) {
            let nodes = corners.map(|c| c.unwrap_or(0));
            model.solids.push(SolidElement {
                nodes,
                young,
                poisson,
                density,
            });
        }
    };
    for i in 0..x.len() - 1 {
        for j in 0..y.len() - 1 {
            for k in 0..z.len() - 1 {
                let m = if k >= k_slab {
                    &slab.material
                } else if beam_cell(j) {
                    &beams.material
                } else {
                    continue;
                };
                add(i, j, k, m.e, m.nu, m.rho);
            }
        }
    }
    let bearing_lines = [
        position(&x, bridge.overhang).unwrap_or(0),
        position(&x, bridge.overhang + bridge.span).unwrap_or(0),
    ];
    Deck {
        x,
        y,
        z,
        nodes,
        bearing_lines,
        beam_columns,
    }
}
