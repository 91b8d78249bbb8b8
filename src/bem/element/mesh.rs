//! The structured surface mesh of the soil: 9-node quadrilaterals on one grid of x and y lines
//! over the footprints of the abutments' footings and the free surface around them, its lines
//! honouring the footings' own lines where they are given.

/// The boundary-element mesh of the soil surface z = z_s: 9-node quadrilaterals on one
/// structured grid of x and y lines.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceMesh {
    /// Node positions, m; node (i, j) on x line i and y line j is `j·x_lines.len() + i`.
    pub nodes: Vec<[f64; 3]>,
    /// Element nodes in the order of [`NODE_PARENT`](super::NODE_PARENT) (ξ along +x, η along
    /// +y: normal +z).
    pub elements: Vec<[usize; 9]>,
    /// Per element, the footprint (index into the `footprints` given to [`surface_mesh`]) it lies
    /// in; `None` on the free surface.
    pub footprint: Vec<Option<usize>>,
    /// The x lines of the grid, ascending, m; an odd number, element sides on the even ones.
    pub x_lines: Vec<f64>,
    /// The y lines of the grid, ascending, m; an odd number, element sides on the even ones.
    pub y_lines: Vec<f64>,
}

impl SurfaceMesh {
    /// Node coordinates of element `e`, in node order.
    pub fn element_coords(&self, e: usize) -> [[f64; 3]; 9] {
        self.elements[e].map(|a| self.nodes[a])
    }

    /// The node at (x, y) (within 1e-9 m on both grid lines), if there is one.
    pub fn node_at(&self, x: f64, y: f64) -> Option<usize> {
        let i = crate::fem::grid::position(&self.x_lines, x)?;
        let j = crate::fem::grid::position(&self.y_lines, y)?;
        Some(j * self.x_lines.len() + i)
    }

    /// Nodes of the elements of footprint `k`, ascending, each once.
    pub fn footprint_nodes(&self, k: usize) -> Vec<usize> {
        let mut out: Vec<usize> = (self.elements.iter().zip(&self.footprint))
            .filter(|(_, tag)| **tag == Some(k))
            .flat_map(|(nodes, _)| nodes.iter().copied())
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }
}

/// Worst ratio (longer/shorter) of the two intervals of each element along a line set.
fn worst_pair_ratio(lines: &[f64]) -> f64 {
    lines
        .windows(3)
        .step_by(2)
        .map(|w| {
            let (a, b) = (w[1] - w[0], w[2] - w[1]);
            a.max(b) / a.min(b)
        })
        .fold(1.0, f64::max)
}

/// Node lines of one axis from `lo` to `hi`: element sides at lo, hi and every footprint edge;
/// between them the footprint's given lines (each interval halved until at most h/2) or, on the
/// free surface, ⌈gap/h⌉ equal elements. A segment with an odd number of intervals gets the
/// midpoint of the interval that leaves the most even element (its two intervals closest in
/// length), so every given line stays a node line.
fn axis_lines(lo: f64, hi: f64, ranges: &[[f64; 2]], given: &[Vec<f64>], element_size: f64) -> Vec<f64> {
    let mut breaks = vec![lo, hi];
    for r in ranges {
        breaks.extend(r);
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut out = vec![breaks[0]];
    for w in breaks.windows(2) {
        let (p, q) = (w[0], w[1]);
        let mut inner: Vec<f64> = (ranges.iter().zip(given))
            .flat_map(|(r, lines)| {
                lines
                    .iter()
                    .copied()
                    .filter(move |&x| x >= r[0] - 1e-9 && x <= r[1] + 1e-9)
            })
            .filter(|&x| x > p + 1e-9 && x < q - 1e-9)
            .collect();
        inner.sort_by(f64::total_cmp);
        inner.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let segment = if inner.is_empty() {
            let elements = ((q - p) / element_size - 1e-9).ceil().max(1.0) as usize;
            crate::fem::grid::divide(p, q, (q - p) / (2 * elements) as f64 * (1.0 + 1e-9))
        } else {
            let mut lines = vec![p];
            lines.extend(inner);
            lines.push(q);
            let mut lines = crate::fem::grid::grid(lines, 0.5 * element_size);
            if (lines.len() - 1) % 2 == 1 {
                let candidate = |k: usize| {
                    let mut l = lines.clone();
                    l.insert(k + 1, 0.5 * (lines[k] + lines[k + 1]));
                    l
                };
                let best = (0..lines.len() - 1)
                    .min_by(|&a, &b| worst_pair_ratio(&candidate(a)).total_cmp(&worst_pair_ratio(&candidate(b))))
                    .unwrap_or(0);
                lines = candidate(best);
            }
            lines
        };
        out.extend(segment.into_iter().skip(1));
    }
    out
}

/// A footprint on the soil surface: its x range and y range, m.
pub type Footprint = ([f64; 2], [f64; 2]);

/// Grid lines of a footprint to keep as node lines: x lines and y lines, m.
pub type FootprintLines = (Vec<f64>, Vec<f64>);

/// Meshes the soil surface z = `z` (m) with 9-node quadrilaterals: one structured grid over the
/// bounding box of the `footprints` (each an x range and a y range, m) grown by `extent` (m) on
/// every side, with element sides on every footprint edge, so that the gaps between footprints are
/// free surface too. `footprint_lines[k]` (optional: the slice may be shorter) gives x and y lines
/// of footprint k to keep as node lines — the FE footing's base grid, so its base nodes are BEM
/// nodes; lines outside the footprint are ignored. Given lines take precedence over
/// `element_size` (the target element side, m; free surface elements are at most that, footprint
/// elements at most that or as the given lines force). An element's mid-side line need not be
/// midway between its sides (off-centre FE lines), which keeps the map monotone when the two
/// intervals differ by less than a factor 3. Elements are tagged with the first footprint that
/// contains them.
///
/// # Panics
/// If `footprints` is empty, `extent` < 0 or `element_size` ≤ 0.
pub fn surface_mesh(
    z: f64,
    footprints: &[Footprint],
    footprint_lines: &[FootprintLines],
    extent: f64,
    element_size: f64,
) -> SurfaceMesh {
    assert!(!footprints.is_empty(), "the soil surface needs at least one footprint");
    assert!(
        extent >= 0.0 && element_size > 0.0,
        "extent {extent} m, element size {element_size} m"
    );
    let lines = |axis: usize| {
        let ranges: Vec<[f64; 2]> = footprints.iter().map(|f| if axis == 0 { f.0 } else { f.1 }).collect();
        let given: Vec<Vec<f64>> = (0..footprints.len())
            .map(|k| {
                footprint_lines
                    .get(k)
                    .map(|l| if axis == 0 { l.0.clone() } else { l.1.clone() })
                    .unwrap_or_default()
            })
            .collect();
        let lo = ranges.iter().map(|r| r[0]).fold(f64::INFINITY, f64::min) - extent;
        let hi = ranges.iter().map(|r| r[1]).fold(f64::NEG_INFINITY, f64::max) + extent;
        axis_lines(lo, hi, &ranges, &given, element_size)
    };
    let (x_lines, y_lines) = (lines(0), lines(1));
    mesh_on_lines(z, footprints, x_lines, y_lines)
}

/// The mesh of 9-node quadrilaterals on the grid of `x_lines` × `y_lines` (each an odd number,
/// element sides on the even ones), every element tagged with the first footprint containing its
/// centre.
fn mesh_on_lines(z: f64, footprints: &[Footprint], x_lines: Vec<f64>, y_lines: Vec<f64>) -> SurfaceMesh {
    let nx = x_lines.len();
    let nodes = y_lines
        .iter()
        .flat_map(|&y| x_lines.iter().map(move |&x| [x, y, z]))
        .collect();
    let mut elements = Vec::new();
    let mut footprint = Vec::new();
    for j in (0..y_lines.len() - 1).step_by(2) {
        for i in (0..nx - 1).step_by(2) {
            let node = |p: usize, q: usize| (j + q) * nx + i + p;
            elements.push([
                node(0, 0),
                node(2, 0),
                node(2, 2),
                node(0, 2),
                node(1, 0),
                node(2, 1),
                node(1, 2),
                node(0, 1),
                node(1, 1),
            ]);
            let centre = [0.5 * (x_lines[i] + x_lines[i + 2]), 0.5 * (y_lines[j] + y_lines[j + 2])];
            footprint.push(
                footprints.iter().position(|(xr, yr)| {
                    centre[0] > xr[0] && centre[0] < xr[1] && centre[1] > yr[0] && centre[1] < yr[1]
                }),
            );
        }
    }
    SurfaceMesh {
        nodes,
        elements,
        footprint,
        x_lines,
        y_lines,
    }
}

/// Why a soil surface cannot be a uniform lattice ([`lattice_mesh`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NoLattice {
    /// 0 for x, 1 for y.
    pub axis: usize,
    /// The footprints' edges along that axis, ascending, m.
    pub edges: Vec<f64>,
    /// The finest spacing tried, m.
    pub finest: f64,
}

impl std::fmt::Display for NoLattice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let edges: Vec<String> = self.edges.iter().map(|e| format!("{e}")).collect();
        write!(
            f,
            "the footprints' edges along {} ({} m) are not all on one uniform lattice of spacing {} m or coarser",
            ["x", "y"][self.axis],
            edges.join(", "),
            self.finest
        )
    }
}

/// The spacing of a uniform lattice along one axis: the largest h ≤ `element_size` (and at least
/// `element_size`/[`LATTICE_REFINEMENT`]) of which every gap between the `edges` is a whole
/// multiple (within 1e-9 of the gap), found as a gap divided by a whole number.
fn lattice_spacing(edges: &[f64], element_size: f64) -> Option<f64> {
    let gaps: Vec<f64> = edges.windows(2).map(|w| w[1] - w[0]).collect();
    let fits = |h: f64| {
        gaps.iter().all(|&g| {
            let k = (g / h).round();
            k >= 1.0 && (g - k * h).abs() <= 1e-9 * g.max(h)
        })
    };
    let finest = element_size / LATTICE_REFINEMENT;
    let mut candidates: Vec<f64> = gaps
        .iter()
        .flat_map(|&g| {
            let first = (g / element_size - 1e-9).ceil().max(1.0) as usize;
            (first..)
                .map(move |k| g / k as f64)
                .take_while(move |&h| h >= finest * (1.0 - 1e-12))
        })
        .collect();
    if gaps.is_empty() {
        candidates.push(element_size);
    }
    candidates.sort_by(|a, b| b.total_cmp(a));
    candidates.into_iter().find(|&h| fits(h))
}

/// How much finer than the element size asked for a lattice may be to fit the footprints.
pub const LATTICE_REFINEMENT: f64 = 4.0;

/// Meshes the soil surface z = `z` (m) as a uniform lattice of 9-node quadrilaterals, all of one
/// size hx × hy, each footprint's edges on element sides: along each axis the largest spacing not
/// over `element_size` (m) that divides every gap between the footprints' edges, and `extent` (m)
/// of free surface rounded to the nearest whole number of elements (at least one when `extent` >
/// 0). On such a mesh the boundary elements' influence
/// depends only on the offset between a node and an element ([`crate::bem::lattice`]). Fails when
/// the edges need a spacing finer than `element_size`/[`LATTICE_REFINEMENT`].
///
/// # Panics
/// If `footprints` is empty, `extent` < 0 or `element_size` ≤ 0.
pub fn lattice_mesh(
    z: f64,
    footprints: &[Footprint],
    extent: f64,
    element_size: f64,
) -> Result<SurfaceMesh, NoLattice> {
    assert!(!footprints.is_empty(), "the soil surface needs at least one footprint");
    lattice_mesh_covering(z, footprints, &[], extent, element_size)
}

/// [`lattice_mesh`] grown to cover the `points` (m) too, each with at least `extent` of surface
/// beyond it: the spacing is still set by the footprints' edges alone, so a point need not lie on
/// an element side.
///
/// # Panics
/// If `footprints` is empty, `extent` < 0 or `element_size` ≤ 0.
pub fn lattice_mesh_covering(
    z: f64,
    footprints: &[Footprint],
    points: &[[f64; 2]],
    extent: f64,
    element_size: f64,
) -> Result<SurfaceMesh, NoLattice> {
    assert!(!footprints.is_empty(), "the soil surface needs at least one footprint");
    assert!(
        extent >= 0.0 && element_size > 0.0,
        "extent {extent} m, element size {element_size} m"
    );
    let mut axes = Vec::with_capacity(2);
    for axis in 0..2 {
        let mut edges: Vec<f64> = footprints
            .iter()
            .flat_map(|f| if axis == 0 { f.0 } else { f.1 })
            .collect();
        edges.sort_by(f64::total_cmp);
        edges.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let Some(h) = lattice_spacing(&edges, element_size) else {
            return Err(NoLattice {
                axis,
                edges,
                finest: element_size / LATTICE_REFINEMENT,
            });
        };
        let outside = (extent / h).round().max(if extent > 0.0 { 1.0 } else { 0.0 });
        let (first, last) = (edges[0], edges[edges.len() - 1]);
        // Whole elements out to each point and its extent beyond, where that reaches further.
        let beyond = |distance: f64| {
            if distance <= 1e-9 {
                outside
            } else {
                outside.max(((distance + extent) / h - 1e-9).ceil())
            }
        };
        let below = beyond(points.iter().map(|p| first - p[axis]).fold(0.0, f64::max));
        let above = beyond(points.iter().map(|p| p[axis] - last).fold(0.0, f64::max));
        let inside = ((last - first) / h).round();
        let lo = first - below * h;
        let intervals = 2 * (below + inside + above) as usize;
        axes.push((0..=intervals).map(|i| lo + 0.5 * h * i as f64).collect::<Vec<f64>>());
    }
    let y_lines = axes.pop().unwrap_or_default();
    let x_lines = axes.pop().unwrap_or_default();
    Ok(mesh_on_lines(z, footprints, x_lines, y_lines))
}
