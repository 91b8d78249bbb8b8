//! Geometry and quadrature of the boundary elements on the soil surface (paper Eq. 1): 9-node
//! quadratic (Lagrangian) quadrilaterals, the structured surface mesh over the abutment footprints
//! and the free surface around them, and the integration rules the kernels need — tensor
//! Gauss-Legendre, quadtree subdivision where the integrand jumps (a wavefront sphere of radius
//! c·t about the source crosses the element), Lachat-Watson point counts near the source and a
//! Duffy transformation on the element that contains it.
//!
//! Conventions:
//! - Parent coordinates (ξ, η) ∈ [−1, 1]². Node order: corners counter-clockwise from (−1, −1),
//!   then the mid-sides starting with the one on η = −1, then the centre (see [`NODE_PARENT`]).
//! - The half-space is z < z_s; the surface mesh maps ξ along +x and η along +y, so the normal
//!   ∂x/∂ξ × ∂x/∂η is +z, the outward normal of the soil.
//! - Integrands are closures `f(point, da)` called once per quadrature point with the point's
//!   geometry and shape values ([`SurfacePoint`]) and its area weight `da` (m²: the rule's weight
//!   times every Jacobian, so that Σ da is the area). The closure accumulates whatever it needs, so
//!   no rule allocates.

use std::sync::OnceLock;

use crate::vec3::{cross, dot, norm, sub};

mod mesh;

pub use mesh::{
    Footprint, FootprintLines, LATTICE_REFINEMENT, NoLattice, SurfaceMesh, lattice_mesh, lattice_mesh_covering,
    surface_mesh,
};

/// Largest Gauss-Legendre rule provided (points per direction).
pub const MAX_GAUSS_POINTS: usize = 16;

/// Parent coordinates (ξ, η) of the nine nodes: corners counter-clockwise from (−1, −1), then
/// mid-sides of the edges η = −1, ξ = 1, η = 1, ξ = −1, then the centre.
pub const NODE_PARENT: [[f64; 2]; 9] = [
    [-1.0, -1.0],
    [1.0, -1.0],
    [1.0, 1.0],
    [-1.0, 1.0],
    [0.0, -1.0],
    [1.0, 0.0],
    [0.0, 1.0],
    [-1.0, 0.0],
    [0.0, 0.0],
];

/// The three 1D quadratic Lagrange polynomials on the nodes s = −1, 0, 1 and their derivatives.
fn lagrange3(s: f64) -> ([f64; 3], [f64; 3]) {
    (
        [0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0)],
        [s - 0.5, -2.0 * s, s + 0.5],
    )
}

/// Index (0, 1, 2 for −1, 0, 1) of a node's parent coordinate along one direction.
fn lagrange_index(s: f64) -> usize {
    (s + 1.0).round() as usize
}

/// Shape functions of the 9-node quadrilateral at (ξ, η): Nₐ = ℓᵢ(ξ)·ℓⱼ(η), products of the 1D
/// quadratic Lagrange polynomials, in the order of [`NODE_PARENT`].
pub fn shape9(xi: f64, eta: f64) -> [f64; 9] {
    let (lx, _) = lagrange3(xi);
    let (ly, _) = lagrange3(eta);
    NODE_PARENT.map(|[a, b]| lx[lagrange_index(a)] * ly[lagrange_index(b)])
}

/// Derivatives (∂N/∂ξ, ∂N/∂η) of [`shape9`] at (ξ, η).
pub fn shape9_derivatives(xi: f64, eta: f64) -> ([f64; 9], [f64; 9]) {
    let (lx, dx) = lagrange3(xi);
    let (ly, dy) = lagrange3(eta);
    let d_xi = NODE_PARENT.map(|[a, b]| dx[lagrange_index(a)] * ly[lagrange_index(b)]);
    let d_eta = NODE_PARENT.map(|[a, b]| lx[lagrange_index(a)] * dy[lagrange_index(b)]);
    (d_xi, d_eta)
}

/// Geometry of an element at one parent point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Parent coordinates (ξ, η).
    pub parent: [f64; 2],
    /// Position x(ξ, η) = Σ Nₐ xₐ, m.
    pub position: [f64; 3],
    /// Shape function values Nₐ(ξ, η) in node order.
    pub shape: [f64; 9],
    /// Surface Jacobian |∂x/∂ξ × ∂x/∂η|, m² per unit parent area.
    pub jacobian: f64,
    /// Unit normal (∂x/∂ξ × ∂x/∂η)/|…|: +z on the soil surface mesh.
    pub normal: [f64; 3],
}

fn combine(weights: &[f64; 9], coords: &[[f64; 3]; 9]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (w, x) in weights.iter().zip(coords) {
        for k in 0..3 {
            out[k] += w * x[k];
        }
    }
    out
}

/// Position, tangents ∂x/∂ξ and ∂x/∂η of an element at (ξ, η).
fn map_with_tangents(coords: &[[f64; 3]; 9], xi: f64, eta: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let (d_xi, d_eta) = shape9_derivatives(xi, eta);
    (
        combine(&shape9(xi, eta), coords),
        combine(&d_xi, coords),
        combine(&d_eta, coords),
    )
}

/// Geometry of the element with node coordinates `coords` (m, node order of [`NODE_PARENT`]) at
/// (ξ, η): position, shape values, Jacobian |∂x/∂ξ × ∂x/∂η| and unit normal. A degenerate point
/// (zero Jacobian) gets a zero normal.
pub fn surface_point(coords: &[[f64; 3]; 9], xi: f64, eta: f64) -> SurfacePoint {
    let (d_xi, d_eta) = shape9_derivatives(xi, eta);
    let shape = shape9(xi, eta);
    let n = cross(combine(&d_xi, coords), combine(&d_eta, coords));
    let jacobian = norm(n);
    let normal = if jacobian > 0.0 {
        n.map(|c| c / jacobian)
    } else {
        [0.0; 3]
    };
    SurfacePoint {
        parent: [xi, eta],
        position: combine(&shape, coords),
        shape,
        jacobian,
        normal,
    }
}

/// Parent coordinates of the point of the element nearest to `point`, by Gauss-Newton on
/// |x(ξ, η) − point|², with that distance (m). `None` when the iteration does not converge or the
/// nearest point of the extended surface lies outside the parent square (beyond 1e-9).
pub fn parent_coordinates(coords: &[[f64; 3]; 9], point: [f64; 3]) -> Option<([f64; 2], f64)> {
    let mut s = [0.0, 0.0];
    for _ in 0..60 {
        let (x, t1, t2) = map_with_tangents(coords, s[0], s[1]);
        let r = sub(point, x);
        let (a11, a12, a22) = (dot(t1, t1), dot(t1, t2), dot(t2, t2));
        let (b1, b2) = (dot(t1, r), dot(t2, r));
        let det = a11 * a22 - a12 * a12;
        if det <= 0.0 {
            return None;
        }
        let step = [(a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det];
        // Keep the iterate near the square: the quadratic map is meaningless far outside it.
        s = [(s[0] + step[0]).clamp(-1.5, 1.5), (s[1] + step[1]).clamp(-1.5, 1.5)];
        if step[0].abs().max(step[1].abs()) < 1e-13 {
            if s[0].abs() > 1.0 + 1e-9 || s[1].abs() > 1.0 + 1e-9 {
                return None;
            }
            let s = [s[0].clamp(-1.0, 1.0), s[1].clamp(-1.0, 1.0)];
            let x = map_with_tangents(coords, s[0], s[1]).0;
            return Some((s, norm(sub(point, x))));
        }
    }
    None
}

/// A Gauss-Legendre rule on [−1, 1], stored without allocation.
#[derive(Clone, Copy, Debug)]
pub struct GaussRule {
    len: usize,
    points: [f64; MAX_GAUSS_POINTS],
    weights: [f64; MAX_GAUSS_POINTS],
}

impl GaussRule {
    /// Abscissae in ascending order.
    pub fn points(&self) -> &[f64] {
        &self.points[..self.len]
    }

    /// Weights, in the order of [`GaussRule::points`]; they sum to 2.
    pub fn weights(&self) -> &[f64] {
        &self.weights[..self.len]
    }

    /// Number of points n; the rule integrates polynomials of degree 2n − 1 exactly.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the rule has no points (never, for rules from [`gauss_legendre`]).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// Legendre polynomial Pₙ(x) and its derivative, by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p_prev, mut p) = (1.0, x);
    for k in 2..=n {
        let k = k as f64;
        (p_prev, p) = (p, ((2.0 * k - 1.0) * x * p - (k - 1.0) * p_prev) / k);
    }
    (p, n as f64 * (x * p - p_prev) / (x * x - 1.0))
}

/// The n-point Gauss-Legendre rule: the roots of Pₙ by Newton from Tricomi's first guess
/// cos(π(i + 3/4)/(n + 1/2)), weights 2/((1 − x²)·Pₙ′(x)²).
fn compute_gauss_legendre(n: usize) -> GaussRule {
    let mut rule = GaussRule {
        len: n,
        points: [0.0; MAX_GAUSS_POINTS],
        weights: [0.0; MAX_GAUSS_POINTS],
    };
    if n == 1 {
        rule.weights[0] = 2.0;
        return rule;
    }
    for i in 0..n.div_ceil(2) {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        if 2 * i + 1 == n {
            x = 0.0;
        } else {
            for _ in 0..100 {
                let (p, dp) = legendre(n, x);
                let dx = p / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
        }
        let dp = legendre(n, x).1;
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        rule.points[n - 1 - i] = x;
        rule.points[i] = -x;
        rule.weights[n - 1 - i] = w;
        rule.weights[i] = w;
    }
    rule
}

/// The n-point Gauss-Legendre rule on [−1, 1], computed once per process.
///
/// # Panics
/// If n is not in 1..=[`MAX_GAUSS_POINTS`].
pub fn gauss_legendre(n: usize) -> &'static GaussRule {
    static RULES: OnceLock<Vec<GaussRule>> = OnceLock::new();
    assert!(
        (1..=MAX_GAUSS_POINTS).contains(&n),
        "Gauss-Legendre rules have 1 to 16 points, not {n}"
    );
    &RULES.get_or_init(|| (1..=MAX_GAUSS_POINTS).map(compute_gauss_legendre).collect())[n - 1]
}

/// A region of the parent square integrated by one tensor Gauss rule: a sub-rectangle of the
/// square, or a sub-rectangle of the Duffy square (u, v) ∈ [0, 1]² of a triangle with its apex at
/// the source point, mapped by (ξ, η) = P + u·(A + v·(B − A) − P).
#[derive(Clone, Copy, Debug)]
enum Patch {
    Rect {
        xi: [f64; 2],
        eta: [f64; 2],
    },
    Duffy {
        apex: [f64; 2],
        a: [f64; 2],
        b: [f64; 2],
        u: [f64; 2],
        v: [f64; 2],
    },
}

fn lerp(range: [f64; 2], s: f64) -> f64 {
    range[0] + (range[1] - range[0]) * 0.5 * (s + 1.0)
}

fn halves(range: [f64; 2]) -> [[f64; 2]; 2] {
    let mid = 0.5 * (range[0] + range[1]);
    [[range[0], mid], [mid, range[1]]]
}

impl Patch {
    /// Parent point at local coordinates (s, t) ∈ [−1, 1]² and the Jacobian ∂(ξ, η)/∂(s, t).
    fn map(&self, s: f64, t: f64) -> ([f64; 2], f64) {
        match *self {
            Patch::Rect { xi, eta } => ([lerp(xi, s), lerp(eta, t)], 0.25 * (xi[1] - xi[0]) * (eta[1] - eta[0])),
            Patch::Duffy { apex, a, b, u, v } => {
                let (uu, vv) = (lerp(u, s), lerp(v, t));
                let q = [a[0] + vv * (b[0] - a[0]), a[1] + vv * (b[1] - a[1])];
                let point = [apex[0] + uu * (q[0] - apex[0]), apex[1] + uu * (q[1] - apex[1])];
                let twice_area = ((a[0] - apex[0]) * (b[1] - apex[1]) - (a[1] - apex[1]) * (b[0] - apex[0])).abs();
                (point, uu * twice_area * 0.25 * (u[1] - u[0]) * (v[1] - v[0]))
            }
        }
    }

    fn split(&self) -> [Patch; 4] {
        match *self {
            Patch::Rect { xi, eta } => {
                let ([x0, x1], [e0, e1]) = (halves(xi), halves(eta));
                [(x0, e0), (x1, e0), (x0, e1), (x1, e1)].map(|(xi, eta)| Patch::Rect { xi, eta })
            }
            Patch::Duffy { apex, a, b, u, v } => {
                let ([u0, u1], [v0, v1]) = (halves(u), halves(v));
                [(u0, v0), (u1, v0), (u0, v1), (u1, v1)].map(|(u, v)| Patch::Duffy { apex, a, b, u, v })
            }
        }
    }
}

/// Integrates over one patch with the n×n tensor Gauss rule; returns the number of points.
fn integrate_patch<F: FnMut(&SurfacePoint, f64)>(coords: &[[f64; 3]; 9], patch: &Patch, n: usize, f: &mut F) -> usize {
    let rule = gauss_legendre(n);
    for (&s, &ws) in rule.points().iter().zip(rule.weights()) {
        for (&t, &wt) in rule.points().iter().zip(rule.weights()) {
            let ([xi, eta], patch_jacobian) = patch.map(s, t);
            let p = surface_point(coords, xi, eta);
            f(&p, ws * wt * patch_jacobian * p.jacobian);
        }
    }
    n * n
}

/// Integrates `f` over the sub-rectangle `xi` × `eta` of the parent square of an element with the
/// n×n tensor Gauss-Legendre rule (exact for integrands polynomial of degree 2n − 1 in ξ and η,
/// Jacobian included). `f(point, da)` receives the geometry and the area weight, m².
///
/// # Panics
/// If n is not in 1..=[`MAX_GAUSS_POINTS`].
pub fn integrate_rect<F: FnMut(&SurfacePoint, f64)>(
    coords: &[[f64; 3]; 9],
    xi: [f64; 2],
    eta: [f64; 2],
    n: usize,
    mut f: F,
) {
    integrate_patch(coords, &Patch::Rect { xi, eta }, n, &mut f);
}

/// Break points 0 = s₀ < s₁ < … = 1 of a graded division of [0, 1] towards 0, where a singularity
/// sits at distance `gap` (as a fraction of the interval) beyond the 0 end: s₁ = gap and
/// s_{k+1} = 2s_k + gap, so each piece is no longer than its distance from the singularity and a
/// fixed Gauss rule keeps its accuracy (Lachat-Watson ratio L/R ≤ 1). Calls `visit` per piece.
fn graded_pieces(gap: f64, mut visit: impl FnMut([f64; 2])) {
    if gap <= 0.0 || gap >= 0.5 {
        visit([0.0, 1.0]);
        return;
    }
    let mut s = 0.0;
    while s < 1.0 {
        let next = (2.0 * s + gap).min(1.0);
        // No sliver at the end.
        let next = if next > 1.0 - 0.5 * (next - s) { 1.0 } else { next };
        visit([s, next]);
        s = next;
    }
}

/// The Duffy patches of the parent square about the apex `source` (parent coordinates, clamped
/// to the square) at height `height` (m) above its image on the surface: one triangle per edge not
/// through the apex, each split at the foot of the perpendicular from the apex and its base graded
/// towards the foot when the apex is near the edge ([`graded_pieces`] with the physical distance
/// to the edge line), and each triangle graded in u towards the apex when the source is off the
/// surface (gap = height over the farthest physical distance of the triangle). Neither grading
/// happens for a node of the element on the surface: one to eight whole triangles.
fn for_each_duffy_patch(coords: &[[f64; 3]; 9], source: [f64; 2], height: f64, mut visit: impl FnMut(Patch)) {
    const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
    let apex = [source[0].clamp(-1.0, 1.0), source[1].clamp(-1.0, 1.0)];
    let image = |p: [f64; 2]| map_with_tangents(coords, p[0], p[1]).0;
    let apex_image = image(apex);
    let size = element_size(coords);
    let along_edge =
        |from: [f64; 2], to: [f64; 2], s: f64| [from[0] + s * (to[0] - from[0]), from[1] + s * (to[1] - from[1])];
    for k in 0..4 {
        let (a, b) = (CORNERS[k], CORNERS[(k + 1) % 4]);
        // Edges are axis-parallel: the foot shares the varying coordinate with the apex.
        let along = if a[0] == b[0] { 1 } else { 0 };
        let mut foot = a;
        foot[along] = apex[along];
        let distance = norm(sub(image(foot), apex_image));
        if distance <= 1e-9 * size {
            continue; // The apex is on this edge: its triangles have no area.
        }
        for end in [a, b] {
            let length = norm(sub(image(end), image(foot)));
            if length <= 1e-9 * size {
                continue;
            }
            graded_pieces(distance / length, |[s0, s1]| {
                let (p, q) = (along_edge(foot, end, s0), along_edge(foot, end, s1));
                let far = norm(sub(image(p), apex_image)).max(norm(sub(image(q), apex_image)));
                graded_pieces(height / far, |u| {
                    visit(Patch::Duffy {
                        apex,
                        a: p,
                        b: q,
                        u,
                        v: [0.0, 1.0],
                    })
                });
            });
        }
    }
}

/// Singular rule for the element that contains the source (collocation) point: the parent square
/// is split into triangles with their apex at `source` (parent coordinates) and each is mapped
/// from the unit square by the Duffy transformation (ξ, η) = P + u·(A + v·(B − A) − P), whose
/// Jacobian u·2|PAB| cancels the 1/r of the kernel, so 1/r integrands become smooth and are
/// integrated to Gauss accuracy with n×n points per triangle. Triangles are split at the foot of
/// the perpendicular from the source, and their bases graded towards it when the source is nearer
/// an edge than that edge is long (a source at a node needs neither: 2, 4 or 8 triangles).
/// `f(point, da)` as in [`integrate_rect`]; the integrand is never evaluated at the source itself.
///
/// # Panics
/// If n is not in 1..=[`MAX_GAUSS_POINTS`].
pub fn integrate_duffy<F: FnMut(&SurfacePoint, f64)>(coords: &[[f64; 3]; 9], source: [f64; 2], n: usize, mut f: F) {
    for_each_duffy_patch(coords, source, 0.0, |patch| {
        integrate_patch(coords, &patch, n, &mut f);
    });
}

/// Number of Gauss points per direction for an integrand behaving like 1/rᵐ (m = `order`, at
/// least 1) over a region of size L at distance R from the source: the smallest n in
/// `min_points`..=16 whose Lachat-Watson (1976) error estimate
///
/// e(n) = 2·(L/(4R))²ⁿ·(2n + m − 1)!/((2n)!·(m − 1)!)
///
/// is at most `tolerance` (relative). `None` when even 16 points do not reach it (or R ≤ 0): the
/// region must be subdivided.
pub fn lachat_watson_points(size: f64, distance: f64, order: u32, tolerance: f64, min_points: usize) -> Option<usize> {
    if distance <= 0.0 {
        return None;
    }
    let q = size / (4.0 * distance);
    let m = order.max(1) as usize;
    (min_points.clamp(1, MAX_GAUSS_POINTS)..=MAX_GAUSS_POINTS).find(|&n| {
        let binomial: f64 = (1..m).map(|k| (2 * n + k) as f64 / k as f64).product();
        2.0 * q.powi(2 * n as i32) * binomial <= tolerance
    })
}

/// Settings of [`integrate_adaptive`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveRule {
    /// Order m of the kernel's singularity 1/rᵐ for the Lachat-Watson point count (1 for the
    /// displacement kernel of Eq. 1).
    pub order: u32,
    /// Relative error the Lachat-Watson estimate must reach on each regular patch.
    pub tolerance: f64,
    /// Fewest Gauss points per direction on a regular patch.
    pub min_points: usize,
    /// Gauss points per direction on each Duffy patch of the source's element.
    pub singular_points: usize,
    /// Most quadtree halvings of the parent (or Duffy) square.
    pub max_depth: usize,
}

impl Default for AdaptiveRule {
    /// 1/r kernel, relative tolerance 1e-8, 4 to 16 points per direction on regular patches,
    /// 10 on Duffy patches, at most 6 halvings (patches down to 1/64 of the element side).
    fn default() -> Self {
        AdaptiveRule {
            order: 1,
            tolerance: 1e-8,
            min_points: 4,
            singular_points: 10,
            max_depth: 6,
        }
    }
}

/// What [`integrate_adaptive`] did, to pin in tests and to budget assembly.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct IntegrationCount {
    /// Patches integrated.
    pub patches: usize,
    /// Integrand evaluations.
    pub points: usize,
    /// Deepest subdivision level reached.
    pub depth: usize,
    /// Which rule the source's position called for.
    pub treatment: Treatment,
}

/// How [`integrate_adaptive`] treated the source.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Treatment {
    /// Far from the element: quadtree with Lachat-Watson counts.
    #[default]
    Regular,
    /// Above or below the element, nearer than [`NEAR_SINGULAR_HEIGHT`] of its size: Duffy
    /// triangles about its projection, graded towards it.
    NearSingular,
    /// On the element: Duffy triangles about it.
    Singular,
}

/// A source whose distance from the element (along the normal from a point inside it) is below
/// this fraction of the element's size is integrated about its projection
/// ([`Treatment::NearSingular`]); farther ones by the Lachat-Watson quadtree.
pub const NEAR_SINGULAR_HEIGHT: f64 = 0.5;

/// Distances from `source` to a patch's image, sampled at its 3×3 local points: (nearest − slack,
/// farthest + slack, size L). The slack is 0.3 of the sampled bounding-box diagonal, more than the
/// distance from any point of a (near-)affine image to its nearest sample.
fn patch_distances(coords: &[[f64; 3]; 9], patch: &Patch, source: [f64; 3]) -> (f64, f64, f64) {
    let (mut near, mut far) = (f64::INFINITY, 0.0_f64);
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for s in [-1.0, 0.0, 1.0] {
        for t in [-1.0, 0.0, 1.0] {
            let ([xi, eta], _) = patch.map(s, t);
            let x = map_with_tangents(coords, xi, eta).0;
            let d = norm(sub(x, source));
            near = near.min(d);
            far = far.max(d);
            for k in 0..3 {
                lo[k] = lo[k].min(x[k]);
                hi[k] = hi[k].max(x[k]);
            }
        }
    }
    let size = norm(sub(hi, lo));
    (near - 0.3 * size, far + 0.3 * size, size)
}

/// What stays fixed while [`integrate_adaptive`] descends the quadtree.
struct Descent<'a> {
    coords: &'a [[f64; 3]; 9],
    source: [f64; 3],
    radii: &'a [f64],
    rule: &'a AdaptiveRule,
}

impl Descent<'_> {
    fn integrate<F: FnMut(&SurfacePoint, f64)>(
        &self,
        patch: &Patch,
        depth: usize,
        count: &mut IntegrationCount,
        f: &mut F,
    ) {
        let (near, far, size) = patch_distances(self.coords, patch, self.source);
        let crossed = self.radii.iter().any(|&r| near < r && r < far);
        let n = match patch {
            Patch::Duffy { .. } => Some(self.rule.singular_points),
            Patch::Rect { .. } => {
                lachat_watson_points(size, near, self.rule.order, self.rule.tolerance, self.rule.min_points)
            }
        };
        if depth < self.rule.max_depth && (crossed || n.is_none()) {
            for child in patch.split() {
                self.integrate(&child, depth + 1, count, f);
            }
            return;
        }
        count.patches += 1;
        count.depth = count.depth.max(depth);
        count.points += integrate_patch(self.coords, patch, n.unwrap_or(MAX_GAUSS_POINTS), f);
    }
}

/// Integrates `f` over an element for a kernel centred on `source` (m) whose integrand jumps on the
/// spheres |x − source| = r for r in `radii` (the wavefronts c·tₙ of the time-step windows):
///
/// - if the source lies on the element (a node of it, or within 1e-10 of its size of the surface
///   inside the parent square), the square is split into Duffy triangles about it
///   ([`integrate_duffy`]); if it lies above or below a point inside the element at less than
///   [`NEAR_SINGULAR_HEIGHT`] of its size, into Duffy triangles about that point, graded radially
///   towards it; otherwise the whole square is one patch;
/// - a patch that a sphere crosses, or a regular patch too near the source for 16 points by the
///   Lachat-Watson estimate ([`lachat_watson_points`]), is split into four, up to `rule.max_depth`
///   halvings; a patch at the deepest level still crossed is integrated as it is (the jump costs an
///   error of the order of the patch's area);
/// - every other patch gets the Lachat-Watson count (regular) or `rule.singular_points` (Duffy).
///
/// `f(point, da)` as in [`integrate_rect`]. Returns what was done.
///
/// # Panics
/// If `rule.min_points` or `rule.singular_points` is not in 1..=[`MAX_GAUSS_POINTS`].
pub fn integrate_adaptive<F: FnMut(&SurfacePoint, f64)>(
    coords: &[[f64; 3]; 9],
    source: [f64; 3],
    radii: &[f64],
    rule: &AdaptiveRule,
    mut f: F,
) -> IntegrationCount {
    let mut count = IntegrationCount::default();
    let size = element_size(coords);
    let node = coords.iter().position(|x| norm(sub(*x, source)) <= 1e-10 * size);
    let projection = match node {
        Some(a) => Some((NODE_PARENT[a], 0.0)),
        None => parent_coordinates(coords, source).filter(|&(_, height)| height < NEAR_SINGULAR_HEIGHT * size),
    };
    let descent = Descent {
        coords,
        source,
        radii,
        rule,
    };
    match projection {
        Some((parent, height)) => {
            count.treatment = if height <= 1e-10 * size {
                Treatment::Singular
            } else {
                Treatment::NearSingular
            };
            let height = if count.treatment == Treatment::Singular {
                0.0
            } else {
                height
            };
            for_each_duffy_patch(coords, parent, height, |patch| {
                descent.integrate(&patch, 0, &mut count, &mut f)
            });
        }
        None => {
            let whole = Patch::Rect {
                xi: [-1.0, 1.0],
                eta: [-1.0, 1.0],
            };
            descent.integrate(&whole, 0, &mut count, &mut f);
        }
    }
    count
}

/// Diameter of the bounding box of an element's nodes, m.
pub fn element_size(coords: &[[f64; 3]; 9]) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for x in coords {
        for k in 0..3 {
            lo[k] = lo[k].min(x[k]);
            hi[k] = hi[k].max(x[k]);
        }
    }
    norm(sub(hi, lo))
}

/// Area of an element, m², by the 4×4 Gauss rule: exact for the flat elements of
/// [`surface_mesh`], whose Jacobian is a polynomial of degree 1 in each of ξ and η.
pub fn element_area(coords: &[[f64; 3]; 9]) -> f64 {
    let mut area = 0.0;
    integrate_rect(coords, [-1.0, 1.0], [-1.0, 1.0], 4, |_, da| area += da);
    area
}

#[cfg(test)]
mod tests;
