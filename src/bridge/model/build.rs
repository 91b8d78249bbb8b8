//! The building of a [`BridgeModel`]: the dimensions checked, the mesh lines laid out, then the
//! deck, the ballast, the sleepers, the rails and pads, and the bearings on their abutments
//! added to one [`Model`] in that order.

use std::collections::HashMap;

use super::{
    BridgeModel, BuildError, Foundation, Part, Parts, RAIL_DENSITY, RAIL_LATERAL_RATIO, RAIL_TORSION, RAIL_YOUNG,
    RIGID_SLEEPER_FACTOR, SLEEPER_YOUNG, sleeper_positions,
};
use crate::bridge::deck::{Deck, add_deck_on, beam_centres, deck_lines};
use crate::case::{Bridge, Case, SleeperModel, Track};
use crate::fem::beam::Section;
use crate::fem::grid::{add_soft, divide, grid, nearest, position};
use crate::fem::mesh::hex_corners;
use crate::fem::model::{BeamElement, Model, SolidElement, Spring};

/// Builds the model of a case's bridge and track.
pub fn build(case: &Case, parts: Parts) -> Result<BridgeModel, BuildError> {
    let bridge = &case.bridge;
    let track = &case.track;
    check_dimensions(bridge, track, parts)?;
    let layout = Layout::new(bridge, track, parts);

    let mut model = Model::default();
    let deck = add_deck_on(&mut model, bridge, layout.deck_x(), layout.deck_y.clone());
    let mut built = Built {
        part: vec![Part::Deck; model.nodes.len()],
        solids_of: HashMap::new(),
        model,
    };
    built
        .solids_of
        .insert(Part::Deck, (0..built.model.solids.len()).collect());

    let mut rails = [Vec::new(), Vec::new()];
    if parts.track {
        let ballast = built.add_ballast(&layout, &deck)?;
        let sleeper_nodes = built.add_sleepers(&layout, &ballast)?;
        rails = built.add_rails(&layout, &ballast, &sleeper_nodes)?;
    }
    let (bearing_nodes, foundations) = built.add_bearings(bridge, &deck, parts);

    let Built { model, part, solids_of } = built;
    Ok(BridgeModel {
        model,
        deck,
        part,
        rails,
        rail_y: layout.rail_y,
        sleepers: layout.sleepers,
        bearing_nodes,
        track_extent: layout.extent,
        overhang: bridge.overhang,
        span: bridge.span,
        solids_of,
        foundations,
    })
}

/// The errors of dimensions the model cannot mesh: a track wider than what carries it, or
/// abutments too small for the bearings they carry.
fn check_dimensions(bridge: &Bridge, track: &Track, parts: Parts) -> Result<(), BuildError> {
    let spacing = track.rail_spacing();
    if parts.track {
        if track.ballast.width > bridge.slab.width + 1e-9 {
            return Err(BuildError::BallastWiderThanSlab {
                ballast_width: track.ballast.width,
                slab_width: bridge.slab.width,
            });
        }
        if track.sleeper.length > track.ballast.width + 1e-9 {
            return Err(BuildError::SleepersLongerThanBallast {
                sleeper_length: track.sleeper.length,
                ballast_width: track.ballast.width,
            });
        }
        if spacing >= track.sleeper.length {
            return Err(BuildError::RailsOffSleepers {
                rail_spacing: spacing,
                sleeper_length: track.sleeper.length,
            });
        }
    }
    if parts.abutments {
        let a = &bridge.abutment;
        if a.footing_length + 1e-9 < a.wall_thickness {
            return Err(BuildError::FootingShorterThanWall {
                footing_length: a.footing_length,
                wall_thickness: a.wall_thickness,
            });
        }
        let outer = beam_centres(bridge).iter().fold(0.0f64, |m, c| m.max(c.abs())) + bridge.beams.width / 2.0;
        if a.width / 2.0 + 1e-9 < outer {
            return Err(BuildError::AbutmentsNarrowerThanBearings {
                abutment_width: a.width,
                bearings_apart: 2.0 * outer,
            });
        }
    }
    Ok(())
}

/// The mesh lines every part is built on, and the track's dimensions as meshed.
struct Layout<'a> {
    bridge: &'a Bridge,
    track: &'a Track,
    /// The deck's length, overhangs included, m.
    length: f64,
    /// x of the track's ends (the deck's without track), m.
    extent: (f64, f64),
    /// x of the sleepers, m (empty without track).
    sleepers: Vec<f64>,
    /// Lines along x over the whole model, m.
    x: Vec<f64>,
    /// The first line of `x` on the deck.
    first_deck_line: usize,
    /// The deck's lines across, m.
    deck_y: Vec<f64>,
    /// y of the left and right rails, snapped to the deck's edges, m.
    rail_y: [f64; 2],
    /// The ballast's half-width on the mesh, m.
    ballast_half_width: f64,
    /// The ballast's density on the meshed width, which keeps its mass the case's, kg/m³.
    ballast_density: f64,
}

impl<'a> Layout<'a> {
    fn new(bridge: &'a Bridge, track: &'a Track, parts: Parts) -> Self {
        let length = bridge.span + 2.0 * bridge.overhang;
        let half_slab = bridge.slab.width / 2.0;
        let spacing = track.rail_spacing();
        // Lines across closer than this to a slab or beam edge are snapped onto it: a sliver of
        // hexahedra a few micrometres wide (a ballast edge 11 µm from a beam's, found by the
        // property test) makes K indefinite in floating point.
        let tight = 0.01 * bridge.mesh.across;
        let mut deck_edges = vec![-bridge.slab.width / 2.0, bridge.slab.width / 2.0];
        for c in beam_centres(bridge) {
            deck_edges.extend([c - bridge.beams.width / 2.0, c + bridge.beams.width / 2.0]);
        }
        let snapped = |v: f64| deck_edges.iter().copied().find(|e| (e - v).abs() <= tight).unwrap_or(v);
        let rail_y = [snapped(spacing / 2.0), snapped(-spacing / 2.0)];
        // The ballast's half-width on the mesh, and the density that keeps its mass the case's.
        let hb_mesh = snapped(track.ballast.width / 2.0)
            .abs()
            .max(snapped(-track.ballast.width / 2.0).abs());
        let ballast_density = track.ballast.material.rho * (track.ballast.width / 2.0) / hb_mesh;

        // Lines along x: the deck's breaks, the sleepers and the track's ends.
        let (x0, x1) = if parts.track {
            (-track.approach, length + track.approach)
        } else {
            (0.0, length)
        };
        let sleepers = if parts.track {
            sleeper_positions(bridge, track)
        } else {
            Vec::new()
        };
        let mut xb = vec![x0, x1, 0.0, bridge.overhang, bridge.overhang + bridge.span, length];
        xb.extend(sleepers.iter().copied());
        let x = grid(xb, bridge.mesh.element_size);
        let first_deck_line = x.iter().position(|v| *v >= -1e-9).unwrap_or(0);

        // Lines across: the deck's, the centreline, the ballast's edges and the rails; the
        // sleepers' ends only where no other line is near.
        let mut extra_y = vec![0.0];
        if parts.track {
            let hb = hb_mesh;
            extra_y.extend([-hb, hb, rail_y[0], rail_y[1]]);
            let mut hard = vec![-half_slab, half_slab];
            for c in beam_centres(bridge) {
                hard.extend([c - bridge.beams.width / 2.0, c + bridge.beams.width / 2.0]);
            }
            hard.extend(extra_y.iter().copied());
            let snap = 0.25 * bridge.mesh.across;
            for end in [-track.sleeper.length / 2.0, track.sleeper.length / 2.0] {
                let before = hard.len();
                add_soft(&mut hard, end, snap);
                if hard.len() > before {
                    extra_y.push(end);
                }
            }
        }
        let (_, deck_y) = deck_lines(bridge, &[], &extra_y);
        Layout {
            bridge,
            track,
            length,
            extent: (x0, x1),
            sleepers,
            x,
            first_deck_line,
            deck_y,
            rail_y,
            ballast_half_width: hb_mesh,
            ballast_density,
        }
    }

    /// The lines of `x` on the deck, m.
    fn deck_x(&self) -> Vec<f64> {
        self.x
            .iter()
            .copied()
            .filter(|v| *v >= -1e-9 && *v <= self.length + 1e-9)
            .collect()
    }
}

/// The model as it is built, with the part of each node and the hexahedra of each part.
struct Built {
    model: Model,
    part: Vec<Part>,
    solids_of: HashMap<Part, Vec<usize>>,
}

/// The ballast's nodes: (x line, ballast y line, layer) → node.
struct Ballast {
    /// The deck's y lines under the ballast (indices into the deck's lines).
    by: Vec<usize>,
    nodes: HashMap<(usize, usize, usize), usize>,
    /// The top layer.
    top: usize,
}

impl Built {
    /// The ballast: hexahedra over the deck (sharing the slab's top nodes) and over the
    /// approaches (their base fixed).
    fn add_ballast(&mut self, l: &Layout, deck: &Deck) -> Result<Ballast, BuildError> {
        let (bridge, track, x, deck_y) = (l.bridge, l.track, &l.x, &l.deck_y);
        let model = &mut self.model;
        let top = deck.z.len() - 1;
        let hb = l.ballast_half_width;
        let by: Vec<usize> = (0..deck_y.len())
            .filter(|&j| deck_y[j] >= -hb - 1e-9 && deck_y[j] <= hb + 1e-9)
            .collect();
        let height = track.ballast.height;
        let bz = divide(0.0, height, height / bridge.mesh.ballast_layers as f64);
        let mut ballast: HashMap<(usize, usize, usize), usize> = HashMap::new();
        for (i, &xi) in x.iter().enumerate() {
            let on_deck = xi >= -1e-9 && xi <= l.length + 1e-9;
            for (jb, &j) in by.iter().enumerate() {
                for (k, &zk) in bz.iter().enumerate() {
                    let node = if k == 0 && on_deck {
                        deck.node(i - l.first_deck_line, j, top)
                            .ok_or(BuildError::BallastMissesSlab)?
                    } else {
                        let n = model.add_node([xi, deck_y[j], zk]);
                        self.part.push(Part::Ballast);
                        if k == 0 {
                            model.fix_node(n);
                        }
                        n
                    };
                    ballast.insert((i, jb, k), node);
                }
            }
        }
        let first = model.solids.len();
        let m = &track.ballast.material;
        for i in 0..x.len() - 1 {
            for jb in 0..by.len() - 1 {
                for k in 0..bz.len() - 1 {
                    let corners = hex_corners(|a, b, c| ballast[&(i + a, jb + b, k + c)]);
                    model.solids.push(SolidElement {
                        nodes: corners,
                        young: m.e,
                        poisson: m.nu,
                        density: l.ballast_density,
                    });
                }
            }
        }
        self.solids_of
            .insert(Part::Ballast, (first..model.solids.len()).collect());
        Ok(Ballast {
            by,
            nodes: ballast,
            top: bz.len() - 1,
        })
    }

    /// The sleepers: beams across the ballast's top nodes. Returns each sleeper's x line and
    /// nodes.
    fn add_sleepers(&mut self, l: &Layout, ballast: &Ballast) -> Result<Vec<(usize, Vec<usize>)>, BuildError> {
        let model = &mut self.model;
        let s = &l.track.sleeper;
        let yb: Vec<f64> = ballast.by.iter().map(|&j| l.deck_y[j]).collect();
        let (j_left, j_right) = (nearest(&yb, -s.length / 2.0), nearest(&yb, s.length / 2.0));
        let modelled_length = yb[j_right] - yb[j_left];
        let factor = match s.model {
            SleeperModel::Rigid => RIGID_SLEEPER_FACTOR,
            SleeperModel::Beam => 1.0,
        };
        let section = Section {
            young: SLEEPER_YOUNG * factor,
            shear_modulus: SLEEPER_YOUNG * factor / (2.0 * 1.2),
            density: s.mass / (s.width * s.height * s.length),
            area: s.width * s.height,
            iy: s.width * s.height.powi(3) / 12.0,
            iz: s.height * s.width.powi(3) / 12.0,
            torsion: s.width * s.height.powi(3) / 3.0,
            shear_area: None,
            // The whole sleeper's mass on the length that is modelled.
            mass_per_length: Some(s.mass / modelled_length),
        };
        let mut sleeper_nodes = Vec::new();
        for &xs in &l.sleepers {
            let i = position(&l.x, xs).ok_or(BuildError::SleeperOffGrid)?;
            let nodes: Vec<usize> = (j_left..=j_right)
                .map(|jb| ballast.nodes[&(i, jb, ballast.top)])
                .collect();
            for &n in &nodes {
                model.nodes[n].frame = true;
            }
            for w in nodes.windows(2) {
                model.beams.push(BeamElement {
                    nodes: [w[0], w[1]],
                    section,
                    up: [0.0, 0.0, 1.0],
                });
            }
            sleeper_nodes.push((i, nodes));
        }
        // Fixing θ_y (torsion about the sleeper's own axis) must wait until the nodes are frame
        // nodes, which they now are.
        for (_, nodes) in &sleeper_nodes {
            for &n in nodes {
                model.fix(n, 4);
            }
        }
        Ok(sleeper_nodes)
    }

    /// The rails, and the pads between each rail and the sleepers below. Returns the rail nodes
    /// in x order, left rail first.
    fn add_rails(
        &mut self,
        l: &Layout,
        ballast: &Ballast,
        sleeper_nodes: &[(usize, Vec<usize>)],
    ) -> Result<[Vec<usize>; 2], BuildError> {
        let model = &mut self.model;
        let track = l.track;
        let yb: Vec<f64> = ballast.by.iter().map(|&j| l.deck_y[j]).collect();
        let z_rail = track.ballast.height + track.sleeper.height + track.pad.thickness;
        let rail_section = Section {
            young: RAIL_YOUNG,
            shear_modulus: RAIL_YOUNG / (2.0 * 1.3),
            density: RAIL_DENSITY,
            area: track.rail.mass / RAIL_DENSITY,
            iy: track.rail.ei / RAIL_YOUNG,
            iz: RAIL_LATERAL_RATIO * track.rail.ei / RAIL_YOUNG,
            torsion: RAIL_TORSION,
            shear_area: None,
            mass_per_length: Some(track.rail.mass),
        };
        let mut rails = [Vec::new(), Vec::new()];
        for (r, &yr) in l.rail_y.iter().enumerate() {
            let jr = position(&yb, yr).ok_or(BuildError::RailOffGrid)?;
            for &xi in &l.x {
                let n = model.add_frame_node([xi, yr, z_rail]);
                self.part.push(Part::Rail);
                model.fix(n, 3);
                rails[r].push(n);
            }
            for w in rails[r].windows(2) {
                model.beams.push(BeamElement {
                    nodes: [w[0], w[1]],
                    section: rail_section,
                    up: [0.0, 0.0, 1.0],
                });
            }
            for (i, _) in sleeper_nodes {
                let below = ballast.nodes[&(*i, jr, ballast.top)];
                for comp in 0..3 {
                    model.springs.push(Spring {
                        a: (rails[r][*i], comp),
                        b: Some((below, comp)),
                        k: track.pad.k,
                        c: track.pad.c,
                    });
                }
            }
        }
        Ok(rails)
    }

    /// The bearings under the beams' ends, on the abutments (built here) or on the ground.
    /// Returns the bearings' top nodes on each bearing line and the abutments' footing bases.
    fn add_bearings(&mut self, bridge: &Bridge, deck: &Deck, parts: Parts) -> ([Vec<usize>; 2], Vec<Foundation>) {
        let model = &mut self.model;
        let bearing = &bridge.bearing;
        let mut bearing_nodes = [Vec::new(), Vec::new()];
        let z_bottom = deck.z[0];
        let first_abutment = model.solids.len();
        let mut foundations = Vec::new();
        for (b, &line) in deck.bearing_lines.iter().enumerate() {
            let xb = deck.x[line];
            let mut tops = Vec::new();
            for (_, cols) in &deck.beam_columns {
                let nodes: Vec<usize> = cols.clone().filter_map(|j| deck.node(line, j, 0)).collect();
                tops.push(nodes);
            }
            let supports: Vec<Vec<Option<usize>>> = if parts.abutments {
                let ys: Vec<f64> = tops.iter().flatten().map(|&n| model.nodes[n].x[1]).collect();
                let wall_top = z_bottom - bearing.thickness;
                let (grid_of, foundation) = add_abutment(model, &mut self.part, bridge, xb, wall_top, &ys, !parts.soil);
                foundations.push(foundation);
                tops.iter()
                    .map(|nodes| nodes.iter().map(|&n| Some(grid_of(model.nodes[n].x[1]))).collect())
                    .collect()
            } else {
                tops.iter().map(|nodes| vec![None; nodes.len()]).collect()
            };
            for (nodes, under) in tops.iter().zip(&supports) {
                let share = 1.0 / nodes.len() as f64;
                for (&n, &u) in nodes.iter().zip(under) {
                    let c_h = bearing.c * bearing.k_horizontal / bearing.k;
                    for (comp, k, c) in [
                        (0, bearing.k_horizontal, c_h),
                        (1, bearing.k_horizontal, c_h),
                        (2, bearing.k, bearing.c),
                    ] {
                        model.springs.push(Spring {
                            a: (n, comp),
                            b: u.map(|u| (u, comp)),
                            k: k * share,
                            c: c * share,
                        });
                    }
                    bearing_nodes[b].push(n);
                }
            }
        }
        self.solids_of
            .insert(Part::Abutment, (first_abutment..model.solids.len()).collect());
        (bearing_nodes, foundations)
    }
}

/// Adds one abutment under the bearing line at `xb`: a wall of the given top, centred on the
/// line, on a footing centred under the wall, the footing's base fixed if `fix_base`. Returns a
/// function from a bearing's y to the wall-top node under it, and the footing's base.
fn add_abutment(
    model: &mut Model,
    part: &mut Vec<Part>,
    bridge: &Bridge,
    xb: f64,
    wall_top: f64,
    bearing_y: &[f64],
    fix_base: bool,
) -> (impl Fn(f64) -> usize + use<>, Foundation) {
    let a = &bridge.abutment;
    let h = bridge.mesh.abutment_size;
    let (tw, lf) = (a.wall_thickness / 2.0, a.footing_length / 2.0);
    let x = grid(vec![xb - lf, xb - tw, xb, xb + tw, xb + lf], h);
    let mut yb = vec![-a.width / 2.0, a.width / 2.0];
    yb.extend(bearing_y.iter().copied());
    let y = grid(yb, h);
    let wall_base = wall_top - a.wall_height;
    let mut z = divide(wall_base - a.footing_thickness, wall_base, h);
    z.extend(divide(wall_base, wall_top, h).into_iter().skip(1));
    let k_base = z.iter().position(|v| (v - wall_base).abs() < 1e-9).unwrap_or(0);
    let in_wall = |xi: f64| (xi - xb).abs() <= tw + 1e-9;
    let mut nodes = HashMap::new();
    let mut base = vec![0; x.len() * y.len()];
    for (i, &xi) in x.iter().enumerate() {
        for (j, &yj) in y.iter().enumerate() {
            for (k, &zk) in z.iter().enumerate() {
                if k <= k_base || in_wall(xi) {
                    let n = model.add_node([xi, yj, zk]);
                    part.push(Part::Abutment);
                    if k == 0 {
                        base[j * x.len() + i] = n;
                        if fix_base {
                            model.fix_node(n);
                        }
                    }
                    nodes.insert((i, j, k), n);
                }
            }
        }
    }
    for i in 0..x.len() - 1 {
        for j in 0..y.len() - 1 {
            for k in 0..z.len() - 1 {
                let centre = 0.5 * (x[i] + x[i + 1]);
                if k >= k_base && !in_wall(centre) {
                    continue;
                }
                let corners = hex_corners(|p, q, r| nodes[&(i + p, j + q, k + r)]);
                model.solids.push(SolidElement {
                    nodes: corners,
                    young: a.material.e,
                    poisson: a.material.nu,
                    density: a.material.rho,
                });
            }
        }
    }
    let (i_top, k_top) = (position(&x, xb).unwrap_or(0), z.len() - 1);
    let foundation = Foundation {
        z: z[0],
        nodes: base,
        fixed: fix_base,
        x: x.clone(),
        y: y.clone(),
    };
    (move |yq: f64| nodes[&(i_top, nearest(&y, yq), k_top)], foundation)
}
