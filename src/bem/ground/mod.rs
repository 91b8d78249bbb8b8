//! The half-space as a problem of its own (issue 20, item 3): loads on the surface with given
//! histories, the boundary elements marching with every traction prescribed, and receivers on
//! the surface read from the nodal displacements.
//!
//! # Loads
//!
//! A load acts along x, y or z (p = σ·n with n = +z, so a force F along +z pulls the surface up
//! and a downward force is negative, as everywhere in hst) with a total force F (N) times a time
//! function f(t) (f = 0 before t = 0). Its traction is carried only by its own elements (G of
//! [`Marching::with_storage`] integrated over them alone), so the traction ends at the load's edge:
//!
//! * a **patch** x₀..x₁ × y₀..y₁ (its edges on element sides) carries the uniform traction F/A;
//! * a **point** load at a node a carries the traction F·N_a(x)/∫N_a over the elements around a:
//!   the most concentrated load whose resultant is F that the 9-node interpolation can carry. The
//!   displacement under a true point force is infinite at the point; at a few elements from it
//!   the two agree (Saint-Venant), and the verification compares with Lamb's problem convolved
//!   over this very traction.
//!
//! The traction is constant over each step (the marching's convention): step n carries the mean
//! of f over ((n − 1)Δt, nΔt], from f's integral F(t), so a step, a pulse or a table loses no
//! impulse to sampling.
//!
//! # Receivers and how long the answer is the half-space's
//!
//! A receiver is a point on the meshed surface (the mesh is made to cover every receiver): its
//! displacement is the 9-node interpolation of the nodal displacements of its element. Outside a
//! mesh a surface point cannot be had from the representation integral over the truncated mesh:
//! the free surface between the mesh and the point is missing from it (the static far field of a
//! vertical point load would be 2·Kelvin's (3 − 4ν)/(8π(1 − ν)) instead of Boussinesq's
//! (1 − ν)/(2π) per P/(G r): −11 % at ν = 1/4), so hst meshes out to the receivers instead.
//!
//! The truncated mesh is the half-space until a P wave from a load has reached the mesh's edge
//! and come back to a receiver: the equations at the receiver's nodes then miss the surface beyond
//! the edge. [`window`] is that time per receiver (the shortest path from the load's elements to
//! the reflection of the receiver's nodes in each edge line, over C_p); a run must end within it.

use super::element::{
    Footprint, SurfaceMesh, gauss_legendre, lattice_mesh_covering, parent_coordinates, shape9, surface_mesh,
};
use super::element::{NoLattice, surface_point};
use super::kernels::Medium;
use super::lags::Storage;
use super::marching::Marching;

/// A time function f(t) of a load, f = 0 before t = 0.
#[derive(Clone, Debug, PartialEq)]
pub enum TimeFunction {
    /// f = 1 for t > 0 (Heaviside).
    Step,
    /// A rectangular pulse: f = 1 for 0 < t ≤ `length` (s).
    Pulse { length: f64 },
    /// f = sin(2π·`frequency`·t) for t > 0 (Hz).
    Harmonic { frequency: f64 },
    /// Linear between the points (times in s, ascending; values as fractions of the force); zero
    /// before the first time, the last value held after the last.
    Table { times: Vec<f64>, values: Vec<f64> },
}

impl TimeFunction {
    /// ∫₀ᵗ f(s) ds.
    pub fn integral(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        match self {
            TimeFunction::Step => t,
            TimeFunction::Pulse { length } => t.min(*length),
            TimeFunction::Harmonic { frequency } => {
                let w = 2.0 * std::f64::consts::PI * frequency;
                (1.0 - (w * t).cos()) / w
            }
            TimeFunction::Table { times, values } => table_integral(times, values, t),
        }
    }

    /// The mean of f over step n, ((n − 1)Δt, nΔt].
    /// (For a step and a pulse in whole numbers of steps, exactly 1 or 0.)
    pub fn step_mean(&self, n: usize, dt: f64) -> f64 {
        if n == 0 {
            return 0.0;
        }
        match self {
            TimeFunction::Step => 1.0,
            TimeFunction::Pulse { length } => (length / dt - (n - 1) as f64).clamp(0.0, 1.0),
            _ => (self.integral(n as f64 * dt) - self.integral((n as f64 - 1.0) * dt)) / dt,
        }
    }
}

/// ∫₀ᵗ of the piecewise-linear table (zero before the first time, the last value after the last).
fn table_integral(times: &[f64], values: &[f64], t: f64) -> f64 {
    let mut total = 0.0;
    for (w, v) in times.windows(2).zip(values.windows(2)) {
        let (a, b) = (w[0].max(0.0), w[1].min(t));
        if b <= a {
            continue;
        }
        let at = |s: f64| v[0] + (v[1] - v[0]) * (s - w[0]) / (w[1] - w[0]);
        total += 0.5 * (at(a) + at(b)) * (b - a);
    }
    if let (Some(&last_t), Some(&last_v)) = (times.last(), values.last()) {
        total += last_v * (t - last_t.max(0.0)).max(0.0);
    }
    total
}

/// Where a load acts on the surface.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadShape {
    /// At a point (x, y), m.
    Point([f64; 2]),
    /// On the rectangle x range × y range, m.
    Patch { x: [f64; 2], y: [f64; 2] },
}

/// A load on the surface of the half-space.
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceLoad {
    pub shape: LoadShape,
    /// 0, 1, 2 for x, y, z.
    pub component: usize,
    /// N, along +component.
    pub force: f64,
    pub time: TimeFunction,
}

impl SurfaceLoad {
    /// The load's x and y ranges (a point's are single values), m.
    fn footprint(&self) -> Footprint {
        match self.shape {
            LoadShape::Point([x, y]) => ([x, x], [y, y]),
            LoadShape::Patch { x, y } => (x, y),
        }
    }
}

/// The surface mesh of a half-space problem: one grid over the loads and the receivers, grown by
/// `extent` (m) of free surface on every side, every load's edges (and a point load's lines) on
/// element sides; fitted (`Storage::Pairs`: the receivers' box's edges are element sides too)
/// or a uniform lattice (its spacing set by the loads alone).
pub fn ground_mesh(
    loads: &[SurfaceLoad],
    receivers: &[[f64; 2]],
    extent: f64,
    element_size: f64,
    storage: Storage,
) -> Result<SurfaceMesh, NoLattice> {
    let mut footprints: Vec<Footprint> = loads.iter().map(SurfaceLoad::footprint).collect();
    if storage == Storage::Lattice {
        return lattice_mesh_covering(0.0, &footprints, receivers, extent, element_size);
    }
    // The receivers' box, so the grid covers them; its edges are element sides like the rest.
    if !receivers.is_empty() {
        let bounds = |axis: usize| {
            let values = receivers.iter().map(|r| r[axis]);
            [
                values.clone().fold(f64::INFINITY, f64::min),
                values.fold(f64::NEG_INFINITY, f64::max),
            ]
        };
        footprints.push((bounds(0), bounds(1)));
    }
    Ok(surface_mesh(0.0, &footprints, &[], extent, element_size))
}

/// A load as nodal tractions per unit force and the elements that carry them.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadPattern {
    /// 3 per node, N/m² per N of force.
    pub tractions: Vec<f64>,
    /// Per element, whether the load's traction acts on it.
    pub elements: Vec<bool>,
}

/// Why loads cannot be put on a mesh.
#[derive(Clone, Debug, PartialEq)]
pub enum GroundError {
    /// Load `load`'s point is not a node, or its patch has no element (a mesh not made by
    /// [`ground_mesh`] for it).
    NotOnMesh { load: usize },
    /// Receiver `receiver` lies off the mesh (a mesh not made by [`ground_mesh`] for it).
    ReceiverOffMesh { receiver: usize },
    /// Loads `first` and `second` share a node that carries a traction of one of them: it would
    /// act on the other's elements too.
    Touching { first: usize, second: usize },
}

/// The tractions of `load` on `mesh` per newton of force (module docs).
pub fn load_pattern(mesh: &SurfaceMesh, load: &SurfaceLoad, index: usize) -> Result<LoadPattern, GroundError> {
    let nodes = mesh.nodes.len();
    let mut tractions = vec![0.0; 3 * nodes];
    let mut elements = vec![false; mesh.elements.len()];
    let c = load.component;
    match load.shape {
        LoadShape::Point([x, y]) => {
            let a = mesh.node_at(x, y).ok_or(GroundError::NotOnMesh { load: index })?;
            let mut weight = 0.0;
            for (e, nodes) in mesh.elements.iter().enumerate() {
                if let Some(local) = nodes.iter().position(|&b| b == a) {
                    elements[e] = true;
                    weight += shape_integral(&mesh.element_coords(e), local);
                }
            }
            tractions[3 * a + c] = 1.0 / weight;
        }
        LoadShape::Patch { x, y } => {
            let area = (x[1] - x[0]) * (y[1] - y[0]);
            for (e, nodes) in mesh.elements.iter().enumerate() {
                let centre = mesh.nodes[nodes[8]];
                if centre[0] > x[0] && centre[0] < x[1] && centre[1] > y[0] && centre[1] < y[1] {
                    elements[e] = true;
                    for &b in nodes {
                        tractions[3 * b + c] = 1.0 / area;
                    }
                }
            }
            if !elements.contains(&true) {
                return Err(GroundError::NotOnMesh { load: index });
            }
        }
    }
    Ok(LoadPattern { tractions, elements })
}

/// ∫ N_local dΓ over one element, by 4×4 Gauss (exact for an affine element, whose integrand is
/// biquadratic; within round-off of it for the fitted mesh's off-centre mid-lines).
pub(crate) fn shape_integral(coords: &[[f64; 3]; 9], local: usize) -> f64 {
    let rule = gauss_legendre(4);
    let mut total = 0.0;
    for (&s, &ws) in rule.points().iter().zip(rule.weights()) {
        for (&t, &wt) in rule.points().iter().zip(rule.weights()) {
            let p = surface_point(coords, s, t);
            total += ws * wt * p.jacobian * p.shape[local];
        }
    }
    total
}

/// The patterns of all loads, refused where two touch (module docs: a node's traction acts on
/// all the loaded elements around it).
pub fn load_patterns(mesh: &SurfaceMesh, loads: &[SurfaceLoad]) -> Result<Vec<LoadPattern>, GroundError> {
    let patterns = loads
        .iter()
        .enumerate()
        .map(|(i, l)| load_pattern(mesh, l, i))
        .collect::<Result<Vec<_>, _>>()?;
    for (i, a) in patterns.iter().enumerate() {
        for (j, b) in patterns.iter().enumerate() {
            if i == j {
                continue;
            }
            let spills = (0..mesh.elements.len()).any(|e| {
                b.elements[e]
                    && !a.elements[e]
                    && mesh.elements[e]
                        .iter()
                        .any(|&n| (0..3).any(|k| a.tractions[3 * n + k] != 0.0))
            });
            if spills {
                return Err(GroundError::Touching {
                    first: i.min(j),
                    second: i.max(j),
                });
            }
        }
    }
    Ok(patterns)
}

/// A receiver on the mesh: its element and the shape values of its 9 nodes there.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    pub element: usize,
    pub weights: [f64; 9],
}

impl Located {
    /// The displacement here (m, x y z) from the nodal displacements `u` of `mesh` (3 per node).
    pub fn displacement(&self, mesh: &SurfaceMesh, u: &[f64]) -> [f64; 3] {
        let mut value = [0.0; 3];
        for (&node, w) in mesh.elements[self.element].iter().zip(self.weights) {
            for (k, v) in value.iter_mut().enumerate() {
                *v += w * u[3 * node + k];
            }
        }
        value
    }
}

/// The element of `mesh` holding (x, y) and the interpolation weights there; None off the mesh.
pub fn locate(mesh: &SurfaceMesh, point: [f64; 2]) -> Option<Located> {
    let span = |lines: &[f64], v: f64| -> Option<usize> {
        let last = lines.len().checked_sub(3)?;
        if v < lines[0] - 1e-9 || v > lines[lines.len() - 1] + 1e-9 {
            return None;
        }
        Some(
            (0..=last)
                .step_by(2)
                .find(|&i| v <= lines[i + 2] + 1e-9)
                .unwrap_or(last)
                / 2,
        )
    };
    let i = span(&mesh.x_lines, point[0])?;
    let j = span(&mesh.y_lines, point[1])?;
    let per_row = (mesh.x_lines.len() - 1) / 2;
    let element = j * per_row + i;
    let coords = mesh.element_coords(element);
    let (s, _) = parent_coordinates(&coords, [point[0], point[1], coords[0][2]])?;
    Some(Located {
        element,
        weights: shape9(s[0], s[1]),
    })
}

/// The time (s) until the truncation of `mesh` is felt at the receiver `at` under the loads
/// whose patterns are `patterns` (module docs): the shortest path from a loaded element to the
/// mirror image of one of the receiver element's nodes in one of the mesh's four edge lines,
/// over C_p.
pub fn window(mesh: &SurfaceMesh, patterns: &[LoadPattern], at: &Located, cp: f64) -> f64 {
    let (x0, x1) = (mesh.x_lines[0], mesh.x_lines[mesh.x_lines.len() - 1]);
    let (y0, y1) = (mesh.y_lines[0], mesh.y_lines[mesh.y_lines.len() - 1]);
    let mut shortest = f64::INFINITY;
    for &node in &mesh.elements[at.element] {
        let [x, y, _] = mesh.nodes[node];
        let images = [
            [2.0 * x0 - x, y],
            [2.0 * x1 - x, y],
            [x, 2.0 * y0 - y],
            [x, 2.0 * y1 - y],
        ];
        for pattern in patterns {
            for (e, _) in pattern.elements.iter().enumerate().filter(|(_, l)| **l) {
                let c = mesh.element_coords(e);
                let (lo, hi) = ([c[0][0], c[0][1]], [c[2][0], c[2][1]]);
                for image in images {
                    let dx = image[0] - image[0].clamp(lo[0], hi[0]);
                    let dy = image[1] - image[1].clamp(lo[1], hi[1]);
                    shortest = shortest.min(dx.hypot(dy));
                }
            }
        }
    }
    shortest / cp
}

/// The steps of a window (s) at step `dt`: the last step it holds whole.
pub fn window_steps(window: f64, dt: f64) -> usize {
    (window / dt + 1e-9).floor() as usize
}

/// The steps a run of `duration` (s) takes at step `dt`, at least one (as f64, for budgets).
pub fn steps_for(duration: f64, dt: f64) -> f64 {
    (duration / dt - 1e-9).ceil().max(1.0)
}

/// A half-space problem ready to march: the mesh, the loads' patterns and histories, the
/// receivers located on it.
pub struct Ground {
    pub mesh: SurfaceMesh,
    pub loads: Vec<SurfaceLoad>,
    pub patterns: Vec<LoadPattern>,
    pub receivers: Vec<Located>,
}

/// The displacement histories of a run: per receiver, per step (0 the state at rest), [u_x, u_y,
/// u_z] in m.
pub struct GroundHistories {
    pub dt: f64,
    pub displacement: Vec<Vec<[f64; 3]>>,
}

impl Ground {
    /// Puts `loads` and `receivers` (each inside the mesh) on `mesh`.
    pub fn new(mesh: SurfaceMesh, loads: Vec<SurfaceLoad>, receivers: &[[f64; 2]]) -> Result<Self, GroundError> {
        let patterns = load_patterns(&mesh, &loads)?;
        let receivers = receivers
            .iter()
            .enumerate()
            .map(|(i, &r)| locate(&mesh, r).ok_or(GroundError::ReceiverOffMesh { receiver: i }))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Ground {
            mesh,
            loads,
            patterns,
            receivers,
        })
    }

    /// Whether element e carries any load's traction.
    pub fn loaded(&self, e: usize) -> bool {
        self.patterns.iter().any(|p| p.elements[e])
    }

    /// The nodal tractions of step n (3 per node, N/m²), the loads' patterns times their forces
    /// and their time functions' means over the step.
    pub fn tractions(&self, n: usize, dt: f64, out: &mut [f64]) {
        out.fill(0.0);
        for (load, pattern) in self.loads.iter().zip(&self.patterns) {
            let scale = load.force * load.time.step_mean(n, dt);
            if scale != 0.0 {
                for (o, p) in out.iter_mut().zip(&pattern.tractions) {
                    *o += scale * p;
                }
            }
        }
    }

    /// Marches `steps` steps on `marching` (made for this mesh with [`Ground::loaded`]) and reads
    /// the receivers after each; `progress(n)` after step n.
    pub fn march(&self, marching: &mut Marching, steps: usize, progress: &mut dyn FnMut(usize)) -> GroundHistories {
        let dt = marching.dt();
        let mut p = vec![0.0; 3 * self.mesh.nodes.len()];
        let mut displacement = vec![vec![[0.0; 3]]; self.receivers.len()];
        for n in 1..=steps {
            self.tractions(n, dt, &mut p);
            let u = marching.step(&p);
            for (history, at) in displacement.iter_mut().zip(&self.receivers) {
                history.push(at.displacement(&self.mesh, u));
            }
            progress(n);
        }
        GroundHistories { dt, displacement }
    }
}

/// Assembles the marching of `ground` for `medium` (time step `dt`, s; material damping α, 1/s)
/// in `storage`, with the lags `steps` steps read (a run is short beside the mesh's reach); None
/// for a lattice on a mesh that is not uniform.
pub fn marching(
    ground: &Ground,
    medium: Medium,
    dt: f64,
    alpha: f64,
    storage: Storage,
    steps: usize,
) -> Option<Marching> {
    Marching::with_storage(&ground.mesh, medium, dt, alpha, storage, &|e| ground.loaded(e), steps)
}

/// Velocities of a displacement history sampled every `dt` (s) from the state at rest (u[0]):
/// zero at t = 0 (at rest until then), central differences inside (second order), a backward
/// difference at the last sample.
pub fn velocities(u: &[[f64; 3]], dt: f64) -> Vec<[f64; 3]> {
    let n = u.len();
    (0..n)
        .map(|i| {
            let (a, b) = match i {
                0 => return [0.0; 3],
                i if i == n - 1 => (i - 1, i),
                i => (i - 1, i + 1),
            };
            let span = (b - a) as f64 * dt;
            [0, 1, 2].map(|k| (u[b][k] - u[a][k]) / span)
        })
        .collect()
}

#[cfg(test)]
mod tests;
