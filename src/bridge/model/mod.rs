//! The whole bridge and track model of a case (paper §4.1), on a fixed base:
//!
//! - the deck ([`super::deck`]): slab and beams of hexahedra sharing nodes;
//! - one bearing under each beam end: spring-dashpots from the beam's bottom nodes to the top of
//!   the abutment wall, vertical `k`, `c` and horizontal `k_horizontal` (split evenly over the
//!   beam's bottom nodes on the bearing line);
//! - two abutments of hexahedra: a wall centred on each bearing line on a footing centred under
//!   it, the footing's base fixed (the soil comes in with the boundary elements);
//! - the ballast, hexahedra over the deck and over the approaches, its base sharing the slab's
//!   top nodes on the deck and fixed on the approaches (a rigid embankment at deck level);
//! - sleepers every `spacing`, symmetric about midspan: beams across the ballast's top nodes,
//!   `rigid` ones 100 times stiffer than the concrete section;
//! - rail pads: spring-dashpots between each rail and the sleeper below, the same stiffness in
//!   all three directions;
//! - two rails: Euler-Bernoulli beams along the track, torsion restrained.
//!
//! All parts are meshed on one set of x lines (the sleepers and the deck's ends and bearing
//! lines, divided to `mesh.element_size`), and the ballast on the deck's y lines, so that parts
//! that touch share nodes. Axes as in [`super::deck`]: x along the track from the deck's start,
//! y across (left positive), z up from the top of the slab.

use std::collections::HashMap;
use std::fmt;

use super::deck::{Deck, beam_centres};
use crate::case::{Bridge, Case, Point, Surface, Track};
use crate::fem::grid::nearest;
use crate::fem::hex8;
use crate::fem::model::Model;

mod build;

pub use build::build;

/// Young's modulus of prestressed concrete sleepers, Pa. ASSUMED: the paper gives the sleepers'
/// size and mass only (EN 13230 sleepers are C50/60 or stronger, E ≈ 37 GPa; 30 GPa is the
/// usual design value for dynamic track models).
pub const SLEEPER_YOUNG: f64 = 30e9;
/// How much stiffer than the concrete section a `rigid` sleeper is.
pub const RIGID_SLEEPER_FACTOR: f64 = 100.0;
/// Young's modulus of rail steel, Pa (EN 13674-1).
pub const RAIL_YOUNG: f64 = 210e9;
/// Density of rail steel, kg/m³.
pub const RAIL_DENSITY: f64 = 7850.0;
/// Lateral over vertical second moment of a rail. ASSUMED for every profile: UIC60 has
/// I_z = 512.9 cm⁴ and I_y = 3038.3 cm⁴ (EN 13674-1 60E1), ratio 0.169.
pub const RAIL_LATERAL_RATIO: f64 = 0.169;
/// Torsion constant of a rail, m⁴ (UIC60 ≈ 2.2e-6; rail torsion is restrained anyway).
pub const RAIL_TORSION: f64 = 2.2e-6;

/// The part of the model a node belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Part {
    Deck,
    Ballast,
    Rail,
    Abutment,
}

impl Part {
    pub const ALL: [Part; 4] = [Part::Deck, Part::Ballast, Part::Rail, Part::Abutment];

    pub fn name(self) -> &'static str {
        match self {
            Part::Deck => "deck",
            Part::Ballast => "ballast and sleepers",
            Part::Rail => "rails",
            Part::Abutment => "abutments",
        }
    }
}

/// Which parts to build (the checks build the deck alone or without the track).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Parts {
    pub track: bool,
    /// Without abutments the bearings stand on the ground.
    pub abutments: bool,
    /// The abutments' footings stand on the soil: their bases are left free (for the boundary
    /// elements to hold them) instead of fixed.
    pub soil: bool,
}

impl Default for Parts {
    fn default() -> Self {
        Parts {
            track: true,
            abutments: true,
            soil: false,
        }
    }
}

/// A geometry the model cannot be built from. Widths and lengths are in m.
#[derive(Clone, Debug, PartialEq)]
pub enum BuildError {
    /// The ballast is wider than the slab it rests on.
    BallastWiderThanSlab { ballast_width: f64, slab_width: f64 },
    /// The sleepers are longer than the ballast is wide.
    SleepersLongerThanBallast { sleeper_length: f64, ballast_width: f64 },
    /// The rails are as far apart as the sleepers are long, or farther.
    RailsOffSleepers { rail_spacing: f64, sleeper_length: f64 },
    /// The abutment footing is shorter than the wall is thick.
    FootingShorterThanWall { footing_length: f64, wall_thickness: f64 },
    /// The abutments do not reach the outer bearings (`bearings_apart`: between their outer edges).
    AbutmentsNarrowerThanBearings { abutment_width: f64, bearings_apart: f64 },
    /// A node of the ballast's base is not on the slab's top.
    BallastMissesSlab,
    /// A sleeper is not on a grid line along the deck.
    SleeperOffGrid,
    /// A rail is not on a grid line across the ballast.
    RailOffGrid,
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BallastWiderThanSlab {
                ballast_width,
                slab_width,
            } => write!(
                f,
                "the ballast ({ballast_width} m wide) is wider than the slab ({slab_width} m): it must rest on the deck"
            ),
            Self::SleepersLongerThanBallast {
                sleeper_length,
                ballast_width,
            } => write!(
                f,
                "the sleepers ({sleeper_length} m long) are longer than the ballast is wide ({ballast_width} m)"
            ),
            Self::RailsOffSleepers {
                rail_spacing,
                sleeper_length,
            } => write!(
                f,
                "the rails ({rail_spacing} m apart) do not both stand on the sleepers ({sleeper_length} m long)"
            ),
            Self::FootingShorterThanWall {
                footing_length,
                wall_thickness,
            } => write!(
                f,
                "the abutment footing ({footing_length} m long) is shorter than the wall is thick ({wall_thickness} m)"
            ),
            Self::AbutmentsNarrowerThanBearings {
                abutment_width,
                bearings_apart,
            } => write!(
                f,
                "the abutments ({abutment_width} m wide) do not reach the outer bearings ({bearings_apart} m apart)"
            ),
            Self::BallastMissesSlab => f.write_str("the ballast's base misses the slab's top"),
            Self::SleeperOffGrid => f.write_str("a sleeper is off the grid"),
            Self::RailOffGrid => f.write_str("a rail is off the grid"),
        }
    }
}

impl std::error::Error for BuildError {}

/// The bridge model and what the analyses need to find in it.
#[derive(Clone, Debug)]
pub struct BridgeModel {
    pub model: Model,
    pub deck: Deck,
    /// Part of each node.
    pub part: Vec<Part>,
    /// Rail nodes in x order, left (y > 0) rail first; empty without track.
    pub rails: [Vec<usize>; 2],
    /// y of the left and right rails, m.
    pub rail_y: [f64; 2],
    /// x of the sleepers, m (model axes).
    pub sleepers: Vec<f64>,
    /// The beams' bottom nodes on each bearing line (the bearings' tops).
    pub bearing_nodes: [Vec<usize>; 2],
    /// x of the track's ends, m.
    pub track_extent: (f64, f64),
    /// Deck beyond the first bearing line: model x = point x + overhang.
    pub overhang: f64,
    pub span: f64,
    /// Hexahedra of each part (indices into `model.solids`).
    pub solids_of: HashMap<Part, Vec<usize>>,
    /// The abutments' footing bases, one per bearing line (empty without abutments).
    pub foundations: Vec<Foundation>,
}

/// The base of one abutment footing: a structured grid of nodes on the plane z.
#[derive(Clone, Debug, PartialEq)]
pub struct Foundation {
    /// Grid lines, ascending, m (model axes).
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Height of the base, m.
    pub z: f64,
    /// Node on x line i and y line j: `nodes[j * x.len() + i]`.
    pub nodes: Vec<usize>,
    /// Whether the base is fixed (no soil) or free (on the soil).
    pub fixed: bool,
}

impl Foundation {
    /// The footprint: x range and y range, m.
    pub fn footprint(&self) -> ([f64; 2], [f64; 2]) {
        (
            [self.x[0], self.x[self.x.len() - 1]],
            [self.y[0], self.y[self.y.len() - 1]],
        )
    }
}

/// Model x of the sleepers: every `spacing` from midspan, at least half a spacing inside the
/// track's ends.
pub fn sleeper_positions(bridge: &Bridge, track: &Track) -> Vec<f64> {
    let length = bridge.span + 2.0 * bridge.overhang;
    let mid = length / 2.0;
    let d = track.sleeper.spacing;
    let reach = length / 2.0 + track.approach - d / 2.0;
    let n = (reach / d + 1e-9).floor() as i64;
    (-n..=n).map(|i| mid + i as f64 * d).collect()
}

/// The footprints of the abutments' footings on the soil (x range, y range, m), from the bridge's
/// dimensions alone: what [`build`] gives its [`Foundation::footprint`]s, without building (the
/// plan sizes the soil's boundary elements with it before anything is built). The footing is
/// centred on the bearing line; across it covers its width and the bearings on it.
pub fn footprints(bridge: &Bridge) -> Vec<([f64; 2], [f64; 2])> {
    let a = &bridge.abutment;
    let lf = a.footing_length / 2.0;
    let half = bridge.slab.width / 2.0;
    let (mut lo, mut hi) = (-a.width / 2.0, a.width / 2.0);
    for c in beam_centres(bridge) {
        let faces = [c - bridge.beams.width / 2.0, c + bridge.beams.width / 2.0];
        for y in faces.into_iter().filter(|y| (-half..=half).contains(y)) {
            lo = lo.min(y);
            hi = hi.max(y);
        }
    }
    [bridge.overhang, bridge.overhang + bridge.span]
        .into_iter()
        .map(|xb| ([xb - lf, xb + lf], [lo, hi]))
        .collect()
}

/// Mass of each part by the hand calculation from the case's dimensions, kg.
pub fn hand_mass(case: &Case, parts: Parts) -> Vec<(Part, f64)> {
    let b = &case.bridge;
    let t = &case.track;
    let length = b.span + 2.0 * b.overhang;
    let deck = b.slab.material.rho * b.slab.width * b.slab.thickness * length
        + b.beams.material.rho * b.beams.count as f64 * b.beams.width * b.beams.depth * length;
    let mut out = vec![(Part::Deck, deck)];
    if parts.track {
        let track_length = length + 2.0 * t.approach;
        // Sleepers every spacing from midspan, each at least half a spacing inside the ends.
        let per_side = ((track_length / 2.0 - t.sleeper.spacing / 2.0) / t.sleeper.spacing + 1e-9).floor();
        let sleepers = 2.0 * per_side + 1.0;
        out.push((
            Part::Ballast,
            t.ballast.material.rho * t.ballast.width * t.ballast.height * track_length + sleepers * t.sleeper.mass,
        ));
        out.push((Part::Rail, 2.0 * t.rail.mass * track_length));
    }
    if parts.abutments {
        let a = &b.abutment;
        out.push((
            Part::Abutment,
            2.0 * a.material.rho
                * a.width
                * (a.wall_thickness * a.wall_height + a.footing_length * a.footing_thickness),
        ));
    }
    out
}

impl BridgeModel {
    /// The model's size by part, as `hst show` prints it.
    pub fn summary(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let dofs = crate::fem::model::Dofs::new(&self.model).map_or(0, |d| d.len());
        let _ = writeln!(out, "\nfinite-element model (fixed base)");
        let _ = writeln!(
            out,
            "  {:<22} {:>7} {:>10} {:>7} {:>8}",
            "part", "nodes", "hexahedra", "beams", "springs"
        );
        for p in Part::ALL {
            let nodes = self.part.iter().filter(|q| **q == p).count();
            let hexes = self.solids_of.get(&p).map_or(0, Vec::len);
            let beams = self.model.beams.iter().filter(|b| self.part[b.nodes[0]] == p).count();
            // A spring belongs to the part of its first node: bearings to the deck, pads to the rails.
            let springs = self.model.springs.iter().filter(|s| self.part[s.a.0] == p).count();
            if nodes > 0 {
                let _ = writeln!(
                    out,
                    "  {:<22} {:>7} {:>10} {:>7} {:>8}",
                    p.name(),
                    nodes,
                    hexes,
                    beams,
                    springs
                );
            }
        }
        let _ = writeln!(
            out,
            "  {:<22} {:>7} {:>10} {:>7} {:>8}",
            "total",
            self.model.nodes.len(),
            self.model.solids.len(),
            self.model.beams.len(),
            self.model.springs.len()
        );
        let _ = writeln!(out, "  free degrees of freedom: {dofs}");
        let _ = writeln!(
            out,
            "  deck grid: {} × {} × {} lines; track from x = {} m to {} m, {} sleepers",
            self.deck.x.len(),
            self.deck.y.len(),
            self.deck.z.len(),
            self.track_extent.0,
            self.track_extent.1,
            self.sleepers.len()
        );
        out
    }

    /// Mass of each part from the elements' consistent mass matrices (a rigid vertical
    /// translation's inertia, 1ᵀ M_e 1 over the z components, for solids; ρA·L for beams), kg.
    pub fn element_mass(&self) -> Vec<(Part, f64)> {
        let mut mass: HashMap<Part, f64> = HashMap::new();
        let mut solid_part = vec![Part::Deck; self.model.solids.len()];
        for (p, list) in &self.solids_of {
            for &e in list {
                solid_part[e] = *p;
            }
        }
        for (e, s) in self.model.solids.iter().enumerate() {
            let c = s.nodes.map(|n| self.model.nodes[n].x);
            let me = hex8::mass(&c, s.density).unwrap_or_else(|_| Box::new([[0.0; 24]; 24]));
            let mut total = 0.0;
            for a in 0..8 {
                for b in 0..8 {
                    total += me[3 * a + 2][3 * b + 2];
                }
            }
            *mass.entry(solid_part[e]).or_default() += total;
        }
        for beam in &self.model.beams {
            let l = self.model.beam_length(beam);
            *mass.entry(self.part[beam.nodes[0]]).or_default() += beam.section.linear_mass() * l;
        }
        for pm in &self.model.masses {
            *mass.entry(self.part[pm.at.0]).or_default() += pm.mass;
        }
        Part::ALL.iter().filter_map(|p| mass.get(p).map(|m| (*p, *m))).collect()
    }

    /// Model x of a point's x (which is measured from the first bearing line).
    pub fn model_x(&self, point_x: f64) -> f64 {
        point_x + self.overhang
    }

    /// The node nearest to an output point on its surface.
    pub fn locate(&self, point: &Point) -> Option<usize> {
        let x = self.model_x(point.x);
        let pick = |candidates: &mut dyn Iterator<Item = usize>| {
            candidates.min_by(|&a, &b| {
                let d = |n: usize| {
                    let p = self.model.nodes[n].x;
                    (p[0] - x).powi(2) + (p[1] - point.y).powi(2)
                };
                d(a).total_cmp(&d(b))
            })
        };
        match point.surface {
            Surface::Deck => {
                let top = self.deck.z.len() - 1;
                let i = nearest(&self.deck.x, x);
                let j = nearest(&self.deck.y, point.y);
                self.deck.node(i, j, top)
            }
            Surface::LeftRail => pick(&mut self.rails[0].iter().copied()),
            Surface::RightRail => pick(&mut self.rails[1].iter().copied()),
            Surface::BearingTop => pick(&mut self.bearing_nodes.iter().flatten().copied()),
        }
    }

    /// The rail node at midspan on each rail (for the receptance's impulse).
    pub fn rail_midspan(&self) -> Option<[usize; 2]> {
        let at = |surface: Surface, y: f64| {
            self.locate(&Point {
                name: String::new(),
                x: self.span / 2.0,
                y,
                surface,
            })
        };
        Some([
            at(Surface::LeftRail, self.rail_y[0])?,
            at(Surface::RightRail, self.rail_y[1])?,
        ])
    }
}

#[cfg(test)]
mod tests;
