//! Wireframe pictures of meshes and mode shapes ([`mesh_picture`]) and the edges they draw.

use std::collections::HashMap;
use std::fmt::Write;

use super::plot::{Area, Extent, HEIGHT, PALETTE, TICK_FONT, TITLE_FONT, WIDTH, escape, fixed, general, open_document};

/// The projection of a mesh picture onto the page, right-handed axes: x along the track, y across
/// (positive to the left), z up.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum View {
    /// Isometric, seen from the start of the deck, on its right and above (from direction
    /// (−1, −1, 1)): x runs up to the right at 30°, y up to the left, z up.
    #[default]
    Isometric,
    /// Cabinet oblique: the side elevation with y receding up to the right at 30°, at half scale.
    Oblique,
    /// Side elevation seen from the right (y < 0): x to the right, z up.
    Side,
    /// Plan seen from above: x to the right, y up.
    Plan,
    /// Cross-section seen looking along +x: y to the left, z up.
    Section,
}

impl View {
    /// Page coordinates (to the right, up) of a point, m.
    pub fn project(self, [x, y, z]: [f64; 3]) -> (f64, f64) {
        match self {
            View::Isometric => ((x - y) / 2f64.sqrt(), (x + y + 2.0 * z) / 6f64.sqrt()),
            View::Oblique => {
                let (sin, cos) = 30f64.to_radians().sin_cos();
                (x + 0.5 * cos * y, z + 0.5 * sin * y)
            }
            View::Side => (x, z),
            View::Plan => (x, y),
            View::Section => (-y, z),
        }
    }

    fn name(self) -> &'static str {
        match self {
            View::Isometric => "isometric",
            View::Oblique => "oblique",
            View::Side => "side (x-z)",
            View::Plan => "plan (x-y)",
            View::Section => "section (y-z)",
        }
    }
}

/// The corner offsets (0 or 1 along x, y, z) of the eight corners of a hexahedron in the crate's
/// order (`fem::mesh::hex_corners`).
fn hex_corner_offsets() -> [[usize; 3]; 8] {
    crate::fem::mesh::hex_corners(|a, b, c| [a, b, c])
}

/// The 12 edges of a hexahedron as pairs of corner positions: corners whose offsets differ along
/// one axis only.
fn hex_edge_corners() -> CornerPairs {
    let offsets = hex_corner_offsets();
    let mut edges = Vec::with_capacity(12);
    for a in 0..8 {
        for b in a + 1..8 {
            if (0..3).filter(|&axis| offsets[a][axis] != offsets[b][axis]).count() == 1 {
                edges.push((a, b));
            }
        }
    }
    edges
}

/// The distinct edges of hexahedra (corners in `fem::mesh::hex_corners` order: the bottom face
/// counter-clockwise, then the top face), each as (smaller node, larger node), sorted.
/// Degenerate edges (one node twice) are left out.
pub fn hex_edges(hexes: &[[usize; 8]]) -> Vec<(usize, usize)> {
    let corners = hex_edge_corners();
    let mut edges: Vec<(usize, usize)> = hexes
        .iter()
        .flat_map(|hex| {
            corners
                .iter()
                .map(move |&(a, b)| (hex[a].min(hex[b]), hex[a].max(hex[b])))
        })
        .filter(|(a, b)| a != b)
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// Edges as pairs of corner positions (0-7) of a hexahedron.
type CornerPairs = Vec<(usize, usize)>;

/// The distinct edges that lie on the boundary of a solid of hexahedra: the edges of faces that
/// belong to one hexahedron only (a face shared by two is inside). Same order and form as
/// [`hex_edges`]; a picture of these shows the surface mesh at a fraction of the file size.
pub fn boundary_edges(hexes: &[[usize; 8]]) -> Vec<(usize, usize)> {
    let offsets = hex_corner_offsets();
    let corners = hex_edge_corners();
    // Each face: the four corners with one offset fixed, and the four edges among them.
    let faces: Vec<([usize; 4], CornerPairs)> = (0..3)
        .flat_map(|axis| (0..2).map(move |side| (axis, side)))
        .map(|(axis, side)| {
            let mut face = [0; 4];
            let members: Vec<usize> = (0..8).filter(|&c| offsets[c][axis] == side).collect();
            face.copy_from_slice(&members);
            let edges = corners
                .iter()
                .copied()
                .filter(|(a, b)| members.contains(a) && members.contains(b))
                .collect();
            (face, edges)
        })
        .collect();
    let key = |hex: &[usize; 8], face: &[usize; 4]| {
        let mut nodes = face.map(|c| hex[c]);
        nodes.sort_unstable();
        nodes
    };
    let mut count: HashMap<[usize; 4], u32> = HashMap::new();
    for hex in hexes {
        for (face, _) in &faces {
            *count.entry(key(hex, face)).or_insert(0) += 1;
        }
    }
    let mut edges = Vec::new();
    for hex in hexes {
        for (face, face_edges) in &faces {
            if count[&key(hex, face)] == 1 {
                edges.extend(
                    face_edges
                        .iter()
                        .map(|&(a, b)| (hex[a].min(hex[b]), hex[a].max(hex[b]))),
                );
            }
        }
    }
    edges.retain(|(a, b)| a != b);
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// A wireframe picture of a mesh and, if given, its deformed shape (a mode shape, say): the
/// edges between `nodes` (m) drawn light grey, and the same edges between the displaced nodes
/// `nodes + scale · displacement` drawn in colour. With equal scales on both page axes, fitted
/// to the picture with margins; an axis triad and the scale are drawn below.
///
/// Edges naming a node that does not exist, or has a non-finite (or beyond 10¹⁵⁰ m) position, are
/// left out; a node without a displacement is drawn undeformed only. Without edges the nodes are
/// drawn as dots.
pub fn mesh_picture(
    title: &str,
    nodes: &[[f64; 3]],
    edges: &[(usize, usize)],
    displacement: Option<&[[f64; 3]]>,
    scale: f64,
    view: View,
) -> String {
    let place = |p: [f64; 3]| {
        let usable = p.iter().all(|c| c.is_finite() && c.abs() <= 1e150);
        usable.then(|| view.project(p))
    };
    let scale = if scale.is_finite() { scale } else { 0.0 };
    let undeformed: Vec<Option<(f64, f64)>> = nodes.iter().map(|&p| place(p)).collect();
    let deformed: Option<Vec<Option<(f64, f64)>>> = displacement.map(|displacement| {
        nodes
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let u = displacement.get(i)?;
                place([0, 1, 2].map(|k| p[k] + scale * u[k]))
            })
            .collect()
    });
    let edges: Vec<(usize, usize)> = edges
        .iter()
        .copied()
        .filter(|&(a, b)| {
            a != b && undeformed.get(a).is_some_and(Option::is_some) && undeformed.get(b).is_some_and(Option::is_some)
        })
        .collect();
    let fit = PageFit::new(title, &undeformed, deformed.as_deref(), &edges);

    let mut svg = String::with_capacity(64 * 1024);
    open_document(&mut svg);
    if !title.is_empty() {
        let _ = writeln!(
            svg,
            r#"<text class="title" x="{}" y="28" font-size="{TITLE_FONT}" font-weight="bold" text-anchor="middle">{}</text>"#,
            fixed(WIDTH / 2.0, 2),
            escape(title)
        );
    }
    let undeformed_colour = if deformed.is_some() { "#c0c0c0" } else { "#404040" };
    let deformed_colour = PALETTE[0];
    let layer = |svg: &mut String, class: &str, points: &[Option<(f64, f64)>], colour: &str, width: f64| {
        draw_layer(svg, class, points, &edges, &fit, (colour, width));
    };
    layer(&mut svg, "undeformed", &undeformed, undeformed_colour, 0.8);
    if let Some(deformed) = &deformed {
        layer(&mut svg, "deformed", deformed, deformed_colour, 1.0);
    }
    draw_triad(&mut svg, view);
    let caption = match &deformed {
        Some(_) => format!(
            "{} view; grey: undeformed, blue: deformed × {}",
            view.name(),
            general(scale)
        ),
        None => format!("{} view", view.name()),
    };
    let _ = writeln!(
        svg,
        r##"<text class="caption" x="120" y="{}" font-size="{TICK_FONT}" fill="#404040">{}</text>"##,
        HEIGHT - 28.0,
        escape(&caption)
    );
    svg.push_str("</svg>\n");
    svg
}

/// How a mesh picture's projected points (m) go onto the page: equal scales on both axes, the
/// points' extent centred in the drawing area.
struct PageFit {
    /// The centre of the points' extent, m.
    centre_u: f64,
    centre_v: f64,
    /// The centre of the drawing area, px.
    centre_x: f64,
    centre_y: f64,
    pixels_per_metre: f64,
}

impl PageFit {
    /// The fit of the points that are drawn (the ends of `edges`, or every point without edges)
    /// of both layers into the area below the title (if any) and above the triad's strip.
    fn new(
        title: &str,
        undeformed: &[Option<(f64, f64)>],
        deformed: Option<&[Option<(f64, f64)>]>,
        edges: &[(usize, usize)],
    ) -> Self {
        let mut extent_u = Extent::default();
        let mut extent_v = Extent::default();
        let mut include = |point: Option<(f64, f64)>| {
            if let Some((u, v)) = point {
                extent_u.include(u);
                extent_v.include(v);
            }
        };
        let layers = std::iter::once(undeformed).chain(deformed);
        if edges.is_empty() {
            layers.flat_map(|layer| layer.iter().copied()).for_each(&mut include);
        } else {
            for layer in layers {
                for &(a, b) in edges {
                    include(layer[a]);
                    include(layer[b]);
                }
            }
        }

        // The drawing area: below the title, above a strip for the triad and the scale.
        let area = Area {
            left: 25.0,
            top: if title.is_empty() { 20.0 } else { 45.0 },
            right: WIDTH - 25.0,
            bottom: HEIGHT - 75.0,
        };
        let ((u_lo, u_hi), (v_lo, v_hi)) = (extent_u.0.unwrap_or((0.0, 0.0)), extent_v.0.unwrap_or((0.0, 0.0)));
        let (du, dv) = (u_hi - u_lo, v_hi - v_lo);
        let pixels_per_metre = [area.width() / du, area.height() / dv]
            .into_iter()
            .filter(|s| s.is_finite() && *s > 0.0)
            .fold(f64::INFINITY, f64::min);
        let pixels_per_metre = if pixels_per_metre.is_finite() {
            pixels_per_metre
        } else {
            1.0
        };
        let (centre_u, centre_v) = (u_lo / 2.0 + u_hi / 2.0, v_lo / 2.0 + v_hi / 2.0);
        let (centre_x, centre_y) = area.centre();
        PageFit {
            centre_u,
            centre_v,
            centre_x,
            centre_y,
            pixels_per_metre,
        }
    }

    /// The page position (px) of a projected point (m).
    fn to_page(&self, (u, v): (f64, f64)) -> (f64, f64) {
        (
            self.centre_x + (u - self.centre_u) * self.pixels_per_metre,
            self.centre_y - (v - self.centre_v) * self.pixels_per_metre,
        )
    }
}

/// One layer of a mesh picture: the `edges` between `points` as one path of class `class` in a
/// colour and stroke width (px), or the points as dots when there are no edges.
fn draw_layer(
    svg: &mut String,
    class: &str,
    points: &[Option<(f64, f64)>],
    edges: &[(usize, usize)],
    fit: &PageFit,
    (colour, width): (&str, f64),
) {
    let to_page = |p| fit.to_page(p);
    let mut d = String::new();
    for &(a, b) in edges {
        if let (Some(pa), Some(pb)) = (points[a], points[b]) {
            let (pa, pb) = (to_page(pa), to_page(pb));
            let _ = write!(
                d,
                "M{} {}L{} {}",
                fixed(pa.0, 1),
                fixed(pa.1, 1),
                fixed(pb.0, 1),
                fixed(pb.1, 1)
            );
        }
    }
    if !d.is_empty() {
        let _ = writeln!(
            svg,
            r#"<path class="{class}" d="{d}" stroke="{colour}" stroke-width="{width}" stroke-linecap="round" fill="none"/>"#
        );
    }
    if edges.is_empty() {
        let _ = writeln!(svg, r#"<g class="{class}" fill="{colour}">"#);
        for point in points.iter().flatten() {
            let (x, y) = to_page(*point);
            let _ = writeln!(svg, r#"<circle cx="{}" cy="{}" r="1.5"/>"#, fixed(x, 1), fixed(y, 1));
        }
        svg.push_str("</g>\n");
    }
}

/// The axis triad below a mesh picture: the projected unit vectors, the longest 30 px, each
/// labelled; an axis seen end-on is left out.
fn draw_triad(svg: &mut String, view: View) {
    let (origin_x, origin_y) = (60.0, HEIGHT - 32.0);
    let axes = [("x", [1.0, 0.0, 0.0]), ("y", [0.0, 1.0, 0.0]), ("z", [0.0, 0.0, 1.0])]
        .map(|(name, e)| (name, view.project(e)));
    let longest = axes.iter().map(|(_, (u, v))| u.hypot(*v)).fold(0.0, f64::max);
    let _ = writeln!(
        svg,
        r#"<g class="triad" font-size="{TICK_FONT}" stroke="black" stroke-width="1">"#
    );
    for (name, (u, v)) in axes {
        let length = u.hypot(v);
        if length < 0.05 * longest {
            continue;
        }
        let (tip_x, tip_y) = (origin_x + 30.0 * u / longest, origin_y - 30.0 * v / longest);
        let (label_x, label_y) = (tip_x + 9.0 * u / length, tip_y - 9.0 * v / length + 4.0);
        let _ = writeln!(
            svg,
            r#"<path d="M{origin_x} {origin_y}L{} {}"/><text x="{}" y="{}" stroke="none" text-anchor="middle">{name}</text>"#,
            fixed(tip_x, 1),
            fixed(tip_y, 1),
            fixed(label_x, 1),
            fixed(label_y, 1)
        );
    }
    svg.push_str("</g>\n");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::svg::xml::parse;

    /// A box of 2 × 2 × 2 hexahedra on the grid of `fem::mesh::add_box`.
    fn cube_of_eight() -> (Vec<[f64; 3]>, Vec<[usize; 8]>) {
        let node = |i: usize, j: usize, k: usize| (k * 3 + j) * 3 + i;
        let mut nodes = Vec::new();
        for k in 0..3 {
            for j in 0..3 {
                for i in 0..3 {
                    nodes.push([i as f64, j as f64, k as f64]);
                }
            }
        }
        let mut hexes = Vec::new();
        for k in 0..2 {
            for j in 0..2 {
                for i in 0..2 {
                    hexes.push(crate::fem::mesh::hex_corners(|a, b, c| node(i + a, j + b, k + c)));
                }
            }
        }
        (nodes, hexes)
    }

    #[test]
    fn hex_edges_are_distinct_and_boundary_edges_skip_the_inside() {
        let single = [crate::fem::mesh::hex_corners(|a, b, c| a + 2 * b + 4 * c)];
        assert_eq!(hex_edges(&single).len(), 12);
        assert_eq!(boundary_edges(&single), hex_edges(&single));
        // The edges of the 0-3 bottom face in hex_corners order are edges, its diagonals are not.
        let corners = crate::fem::mesh::hex_corners(|a, b, c| a + 2 * b + 4 * c);
        let edges = hex_edges(&single);
        for (a, b) in [(0, 1), (1, 2), (2, 3), (3, 0), (0, 4), (6, 7)] {
            let pair = (corners[a].min(corners[b]), corners[a].max(corners[b]));
            assert!(edges.contains(&pair), "{a}-{b}");
        }
        assert!(!edges.contains(&(corners[0].min(corners[2]), corners[0].max(corners[2]))));
        // 2 × 2 × 2 box: 3 directions × 9 grid lines × 2 edges = 54, of which the 6 around the
        // centre node are inside.
        let (_, hexes) = cube_of_eight();
        assert_eq!(hex_edges(&hexes).len(), 54);
        let boundary = boundary_edges(&hexes);
        assert_eq!(boundary.len(), 48);
        assert!(
            boundary.iter().all(|&(a, b)| a != 13 && b != 13),
            "the centre node is inside"
        );
    }

    #[test]
    fn mesh_picture_keeps_the_aspect_ratio_and_draws_both_shapes() {
        // A 4 m × 1 m × 1 m bar seen from the side: 4 to 1 on the page.
        let nodes: Vec<[f64; 3]> = (0..8)
            .map(|c| [4.0 * (c & 1) as f64, ((c >> 1) & 1) as f64, (c >> 2) as f64])
            .collect();
        let hexes = [crate::fem::mesh::hex_corners(|a, b, c| a + 2 * b + 4 * c)];
        let edges = hex_edges(&hexes);
        let displacement: Vec<[f64; 3]> = nodes.iter().map(|p| [0.0, 0.0, 0.01 * p[0]]).collect();
        let text = mesh_picture("mode 1: 4.2 Hz", &nodes, &edges, Some(&displacement), 10.0, View::Side);
        let svg = parse(&text).unwrap();
        let path = |class: &str| -> Vec<(f64, f64)> {
            let d = svg
                .descendants("path")
                .into_iter()
                .find(|p| p.attribute("class") == Some(class))
                .unwrap()
                .attribute("d")
                .unwrap()
                .to_string();
            d.split(['M', 'L'])
                .filter(|s| !s.is_empty())
                .map(|pair| {
                    let (x, y) = pair.split_once(' ').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        };
        let undeformed = path("undeformed");
        assert_eq!(undeformed.len(), 2 * 12);
        let (min_x, max_x) = undeformed
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
        let (min_y, max_y) = undeformed
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
        assert!(
            (((max_x - min_x) / (max_y - min_y)) - 4.0).abs() < 0.01,
            "{min_x} {max_x} {min_y} {max_y}"
        );
        assert!(min_x >= 0.0 && max_x <= WIDTH && min_y >= 0.0 && max_y <= HEIGHT);
        // The deformed end at x = 4 m is 0.4 m higher (page y smaller).
        let deformed = path("deformed");
        let scale = (max_x - min_x) / 4.0;
        let lift = deformed.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        assert!((min_y - lift - 0.4 * scale).abs() < 0.2, "{min_y} {lift} {scale}");
    }

    #[test]
    fn mesh_picture_views_and_degenerate_meshes() {
        let (nodes, hexes) = cube_of_eight();
        let edges = boundary_edges(&hexes);
        for view in [View::Isometric, View::Oblique, View::Side, View::Plan, View::Section] {
            parse(&mesh_picture("box", &nodes, &edges, None, 1.0, view)).unwrap();
        }
        let bad_nodes = [
            [f64::NAN, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [1e300, 0.0, 0.0],
            [0.0, 0.0, 0.0],
        ];
        let bad_edges = [(0, 1), (1, 2), (1, 3), (3, 99), (1, 1)];
        for (nodes, edges, displacement, scale) in [
            (
                &bad_nodes[..],
                &bad_edges[..],
                Some(&[[1.0, 1.0, f64::INFINITY]][..]),
                f64::NAN,
            ),
            (&[], &[], None, 1.0),
            (&bad_nodes[1..2], &[], Some(&[][..]), 1e300),
        ] {
            let text = mesh_picture("<bad>", nodes, edges, displacement, scale, View::Isometric);
            parse(&text).unwrap_or_else(|error| panic!("{error}\n{text}"));
            assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
        }
    }
}
