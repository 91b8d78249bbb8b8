//! The bridge on the soil: the boundary-element half-space under the abutments' footings,
//! coupled to the finite elements (paper §2; docs/design/soil.md, "The soil").
//!
//! The footings' bases are left free ([`Parts::soil`](crate::bridge::model::Parts)); the soil
//! surface is meshed over their footprints and `extent` of free surface around them with its own
//! element size. Compatibility: each BEM node of a footprint moves with the FE footing base at
//! its position, u_F = T u, T the bilinear interpolation of the base's FE grid (exact for rigid
//! motions, so the BEM mesh need not share the FE lines). Equilibrium: the soil's nodal forces f
//! at the BEM nodes enter the FE model as Tᵀ f, so the two meshes exchange the same work. With
//! f = −S u_F + f_h ([`Interface`]) the structure's effective matrix gains Tᵀ S T (once) and its
//! right-hand side Tᵀ f_h (each step).
//!
//! Time: the BEM's traction p^n is constant over (t_{n−1}, t_n], so its force belongs to the middle
//! of the step, t_n − Δt/2 (the rigid footing's impedance from the marching is independent of Δt
//! only when read so; read at t_n it lags by Δt/2, a negative dashpot of K·Δt/2 that would
//! take about a tenth of the radiation damping of the paper's footings at 1 ms). The structure's
//! equilibrium at t_n therefore gets the extrapolation f(t_n) = (3 f^n − f^{n−1})/2, whose
//! instantaneous part is 1.5 S.
//!
//! Time step: the coupled model marches at one Δt, the analysis's step divided into the fewest
//! equal parts not longer than the soil's β·l/C_p, so the BEM's β is at most the case's.

use crate::bem::coupling::{Interface, Storage};
use crate::bem::element::{SurfaceMesh, lattice_mesh, surface_mesh};
use crate::bem::kernels::Medium;
use crate::bridge::model::{BridgeModel, Foundation};
use crate::case::{Soil, SoilLayout};
use crate::fem::model::Dofs;
use crate::fem::sparse::InterfaceStiffness;

use faer::Mat;

use super::FoundationError;

/// The soil of a bridge model, ready to march.
pub struct SoilCoupling {
    pub mesh: SurfaceMesh,
    pub interface: Interface,
    /// Tᵀ S T on the footing bases' DOFs, for [`SparseNewmark::with_interface`](crate::fem::sparse::SparseNewmark::with_interface).
    pub stiffness: InterfaceStiffness,
    /// The coupled time step, s.
    pub dt: f64,
    /// β = C_p Δt / l actually used.
    pub beta: f64,
    /// The soil's force of the last step, f^{n−1} (3 per footprint node).
    previous: Vec<f64>,
    /// Per footprint unknown, the step's known force and displacement: made once.
    work: Vec<f64>,
    /// The marching's static limit, once asked for ([`SoilCoupling::static_stiffness`]).
    limit: Option<crate::bem::coupling::StaticLimit>,
    /// The ground receivers: the element holding each and its interpolation weights
    /// ([`SoilCoupling::set_receivers`]).
    receivers: Vec<crate::bem::ground::Located>,
}

/// The coupled time step for an analysis step `dt` (s): dt divided into the fewest equal parts not
/// longer than β·l/C_p.
pub fn coupled_step(soil: &Soil, dt: f64) -> f64 {
    let limit = soil.beta * soil.element_size / soil.cp;
    let parts = (dt / limit - 1e-9).ceil().max(1.0);
    dt / parts
}

/// The BEM surface mesh under a model's footings.
pub fn soil_mesh(foundations: &[Foundation], soil: &Soil) -> Result<SurfaceMesh, FoundationError> {
    if foundations.is_empty() {
        return Err(FoundationError::NoFootings);
    }
    let z = foundations[0].z;
    if foundations.iter().any(|f| (f.z - z).abs() > 1e-9) {
        return Err(FoundationError::NotLevel);
    }
    let footprints: Vec<_> = foundations.iter().map(Foundation::footprint).collect();
    mesh_of_footprints(z, &footprints, soil)
}

/// The BEM surface mesh at z (m) over `footprints` in the soil's layout.
pub fn mesh_of_footprints(
    z: f64,
    footprints: &[([f64; 2], [f64; 2])],
    soil: &Soil,
) -> Result<SurfaceMesh, FoundationError> {
    match soil.layout {
        SoilLayout::Fitted => Ok(surface_mesh(z, footprints, &[], soil.extent, soil.element_size)),
        SoilLayout::Lattice => lattice_mesh(z, footprints, soil.extent, soil.element_size)
            .map_err(|e| FoundationError::NoLattice(e.to_string())),
    }
}

/// An estimate of the numbers the soil's lags store on `mesh` at the coupled step `dt` (within
/// 10 % of the assembly's, without integrating), in the soil's storage; on a lattice with the
/// FFT's kernels and the transforms of the marchings beside them.
pub fn estimated_entries(mesh: &SurfaceMesh, soil: &Soil, dt: f64) -> f64 {
    let medium = Medium {
        cs: soil.cs,
        cp: soil.cp,
        rho: soil.rho,
    };
    match storage(soil) {
        Storage::Pairs => crate::bem::marching::estimated_entries(mesh, &medium, dt),
        // The table, its spectra and the transforms of the full path's marching and of the
        // footings' step response (12 rigid motions).
        Storage::Lattice => match (
            crate::bem::lattice::estimated_entries(mesh, &medium, dt),
            crate::bem::lattice::spectral_entries(mesh, &medium, dt, 13.0),
        ) {
            (Some(table), Some(spectra)) => table + spectra,
            _ => crate::bem::marching::estimated_entries(mesh, &medium, dt),
        },
    }
}

/// How a soil's lags are stored: per node pair on a fitted mesh, per offset on a lattice.
pub fn storage(soil: &Soil) -> Storage {
    match soil.layout {
        SoilLayout::Fitted => Storage::Pairs,
        SoilLayout::Lattice => Storage::Lattice,
    }
}

/// What `hst show` says of the soil of a case: the BEM mesh under the model's footings, the
/// coupled step of the first analysis on the soil, and the estimated memory of the lag matrices
/// ([`estimated_entries`](crate::bem::marching::estimated_entries)). None without a soil block.
pub fn describe(bridge: &BridgeModel, case: &crate::case::Case) -> Option<String> {
    let soil = case.soil.as_ref()?;
    let mesh = match soil_mesh(&bridge.foundations, soil) {
        Ok(m) => m,
        Err(e) => return Some(format!("\nboundary-element soil: cannot be meshed: {e}\n")),
    };
    let analysis_dt = case.analyses.iter().find_map(|a| match a {
        crate::case::Analysis::Receptance { dt, soil: s, .. } if *s != crate::case::SoilSetting::Off => Some(*dt),
        _ => None,
    });
    let dt = analysis_dt.map_or(soil.beta * soil.element_size / soil.cp, |dt| coupled_step(soil, dt));
    let entries = estimated_entries(&mesh, soil, dt);
    let on_footprints = mesh.footprint.iter().filter(|f| f.is_some()).count();
    let layout = match crate::bem::lattice::Lattice::of(&mesh) {
        Some(l) if soil.layout == SoilLayout::Lattice => {
            format!("a lattice of {} × {} elements of {} m × {} m; ", l.ex, l.ey, l.hx, l.hy)
        }
        _ => String::new(),
    };
    Some(format!(
        "\nboundary-element soil\n  {layout}{} elements ({} on the footprints), {} nodes; step {:.4e} s (β = {:.3}{}); \
         lag matrices about {:.2} GB\n",
        mesh.elements.len(),
        on_footprints,
        mesh.nodes.len(),
        dt,
        soil.cp * dt / soil.element_size,
        if analysis_dt.is_some() {
            ", the receptance's"
        } else {
            ", the longest"
        },
        8.0 * entries / 1e9
    ))
}

/// Builds the soil of a bridge model whose footing bases are free, for the analysis step `dt`.
pub fn couple(bridge: &BridgeModel, dofs: &Dofs, soil: &Soil, dt: f64) -> Result<SoilCoupling, FoundationError> {
    couple_foundations(&bridge.foundations, dofs, soil, dt)
}

/// The soil assembled by the first analysis of a case that needs it, for the others: the
/// boundary elements depend only on the mesh, the soil and the coupled step.
#[derive(Default)]
pub struct SoilCache {
    /// The key of the last soil, its interface at rest, and its footing response once made.
    entry: Option<(String, Interface, Option<super::footings::FootingResponse>)>,
}

impl SoilCache {
    /// The footing response of the soil last coupled through this cache
    /// ([`FootingResponse::new`](super::footings::FootingResponse::new) with the
    /// default settings), marched once and then shared by the analyses.
    pub fn footing_response(
        &mut self,
        coupling: &mut SoilCoupling,
        footings: &[Foundation],
        dofs: &Dofs,
        progress: &dyn Fn(usize),
    ) -> Result<super::footings::FootingResponse, FoundationError> {
        use super::footings::FootingResponse;
        if let Some((_, _, Some(r))) = &self.entry
            && r.dofs == coupling.stiffness.dofs
            && r.dt == coupling.dt
        {
            return Ok(r.clone());
        }
        let r = FootingResponse::new(coupling, footings, dofs, Default::default(), progress)?;
        if let Some((_, _, slot)) = &mut self.entry {
            *slot = Some(r.clone());
        }
        Ok(r)
    }
}

/// [`couple`] through `cache`: the lag matrices are assembled once per mesh, soil and step.
pub fn couple_cached(
    cache: &mut SoilCache,
    bridge: &BridgeModel,
    dofs: &Dofs,
    soil: &Soil,
    dt: f64,
) -> Result<SoilCoupling, FoundationError> {
    let mesh = soil_mesh(&bridge.foundations, soil)?;
    let key = format!(
        "{:?} {:?} {:?} {:e}",
        mesh.nodes,
        mesh.elements,
        soil,
        coupled_step(soil, dt)
    );
    let interface = match &cache.entry {
        Some((k, interface, _)) if *k == key => interface.at_rest(),
        _ => {
            let interface = new_interface(&mesh, soil, dt)?;
            cache.entry = Some((key, interface.at_rest(), None));
            interface
        }
    };
    coupling_of(&bridge.foundations, dofs, soil, dt, mesh, interface)
}

fn new_interface(mesh: &SurfaceMesh, soil: &Soil, dt: f64) -> Result<Interface, FoundationError> {
    let medium = Medium {
        cs: soil.cs,
        cp: soil.cp,
        rho: soil.rho,
    };
    let storage = storage(soil);
    Interface::with_storage(mesh, medium, coupled_step(soil, dt), soil.damping, storage)
        .ok_or_else(|| FoundationError::NoLattice("the soil's mesh is not uniform".into()))
}

/// Builds the soil under free `foundations` (any FE model: their nodes index its `dofs`).
pub fn couple_foundations(
    foundations: &[Foundation],
    dofs: &Dofs,
    soil: &Soil,
    dt: f64,
) -> Result<SoilCoupling, FoundationError> {
    if foundations.iter().any(|f| f.fixed) {
        return Err(FoundationError::FixedBases);
    }
    let mesh = soil_mesh(foundations, soil)?;
    let interface = new_interface(&mesh, soil, dt)?;
    coupling_of(foundations, dofs, soil, dt, mesh, interface)
}

fn coupling_of(
    foundations: &[Foundation],
    dofs: &Dofs,
    soil: &Soil,
    dt: f64,
    mesh: SurfaceMesh,
    interface: Interface,
) -> Result<SoilCoupling, FoundationError> {
    if foundations.iter().any(|f| f.fixed) {
        return Err(FoundationError::FixedBases);
    }
    let dt = coupled_step(soil, dt);
    let mut stiffness = interface_map(foundations, dofs, &mesh, &interface)?;
    // f(t_n) = 1.5 f^n − 0.5 f^{n−1} (module docs): the instantaneous part is 1.5 S.
    for v in stiffness.s.col_iter_mut().flat_map(|c| c.iter_mut()) {
        *v *= 1.5;
    }
    let previous = vec![0.0; 3 * interface.footprint_nodes().len()];
    Ok(SoilCoupling {
        work: previous.clone(),
        previous,
        limit: None,
        receivers: Vec::new(),
        beta: soil.cp * dt / soil.element_size,
        mesh,
        interface,
        stiffness,
        dt,
    })
}

/// The model DOFs of the footing bases: footing by footing, node by node, x y z.
pub(crate) fn base_dofs(foundations: &[Foundation], dofs: &Dofs) -> Result<Vec<usize>, FoundationError> {
    let mut out = Vec::new();
    for f in foundations {
        for &node in &f.nodes {
            for comp in 0..3 {
                let d = dofs
                    .index((node, comp))
                    .ok()
                    .flatten()
                    .ok_or(FoundationError::FixedBaseNode)?;
                out.push(d);
            }
        }
    }
    Ok(out)
}

/// T (3 per footprint BEM node × the footing bases' DOFs) and Tᵀ S T's S.
fn interface_map(
    foundations: &[Foundation],
    dofs: &Dofs,
    mesh: &SurfaceMesh,
    interface: &Interface,
) -> Result<InterfaceStiffness, FoundationError> {
    let model_dofs = base_dofs(foundations, dofs)?;
    let column: std::collections::HashMap<usize, usize> = model_dofs.iter().enumerate().map(|(c, &d)| (d, c)).collect();
    let nodes = interface.footprint_nodes();
    let mut t = Mat::<f64>::zeros(3 * nodes.len(), model_dofs.len());
    for (k, &a) in nodes.iter().enumerate() {
        let [x, y, _] = mesh.nodes[a];
        let (f, weights) = foundations
            .iter()
            .find_map(|f| bilinear(f, x, y).map(|w| (f, w)))
            .ok_or(FoundationError::NodeUnderNoFooting { x, y })?;
        for (node, w) in weights {
            let node = f.nodes[node];
            for comp in 0..3 {
                let d = dofs.index((node, comp)).ok().flatten().unwrap_or(usize::MAX);
                if let Some(&c) = column.get(&d) {
                    t[(3 * k + comp, c)] += w;
                }
            }
        }
    }
    Ok(InterfaceStiffness {
        dofs: model_dofs,
        t,
        s: interface.stiffness().to_owned(),
    })
}

/// The bilinear weights of the FE base grid at (x, y): (index into `nodes`, weight) of the four
/// corners of the face that holds the point, or None outside the footprint.
fn bilinear(f: &Foundation, x: f64, y: f64) -> Option<[(usize, f64); 4]> {
    let locate = |lines: &[f64], v: f64| -> Option<(usize, f64)> {
        let tol = 1e-9;
        if v < lines[0] - tol || v > lines[lines.len() - 1] + tol {
            return None;
        }
        let i = lines.partition_point(|&l| l <= v).clamp(1, lines.len() - 1) - 1;
        let s = ((v - lines[i]) / (lines[i + 1] - lines[i])).clamp(0.0, 1.0);
        Some((i, s))
    };
    let (i, s) = locate(&f.x, x)?;
    let (j, r) = locate(&f.y, y)?;
    let nx = f.x.len();
    Some([
        (j * nx + i, (1.0 - s) * (1.0 - r)),
        (j * nx + i + 1, s * (1.0 - r)),
        ((j + 1) * nx + i, (1.0 - s) * r),
        ((j + 1) * nx + i + 1, s * r),
    ])
}

impl SoilCoupling {
    /// Before the structure's step: adds the soil's known force Tᵀ(1.5 f_h − 0.5 f^{n−1}) to `f`.
    pub fn add_history_force(&mut self, f: &mut faer::Col<f64>) {
        for ((w, h), p) in self
            .work
            .iter_mut()
            .zip(self.interface.history_force())
            .zip(&self.previous)
        {
            *w = 1.5 * h - 0.5 * p;
        }
        self.stiffness.spread_add(&self.work, f);
    }

    /// After the structure's step: moves the footprints with the new displacements `u` and
    /// completes the soil's step.
    pub fn advance(&mut self, u: &faer::Col<f64>) {
        self.stiffness.restrict_into(u, &mut self.work);
        let force = self.interface.advance(&self.work);
        self.previous.copy_from_slice(force);
    }

    /// Tᵀ S_∞ T: the soil's static stiffness on the footing bases (the marching's late-time limit,
    /// `bem::coupling::StaticLimit`), for the static state a passage starts from. Computed once.
    pub fn static_stiffness(&mut self) -> InterfaceStiffness {
        let limit = self.limit.get_or_insert_with(|| self.interface.static_limit());
        InterfaceStiffness {
            dofs: self.stiffness.dofs.clone(),
            t: self.stiffness.t.clone(),
            s: limit.stiffness.clone(),
        }
    }

    /// Places ground receivers at the surface points `points` ((x, y), m, model axes), whose
    /// displacements [`Foundation::ground`](super::Foundation::ground) then interpolates from the
    /// BEM nodes of the element holding each. A point off the mesh is refused (its x and y).
    pub fn set_receivers(&mut self, points: &[[f64; 2]]) -> Result<(), FoundationError> {
        self.receivers = points
            .iter()
            .map(|&[x, y]| crate::bem::ground::locate(&self.mesh, [x, y]).ok_or(FoundationError::OffTheMesh { x, y }))
            .collect::<Result<_, _>>()?;
        Ok(())
    }

    /// Memory of the stored lags, bytes.
    pub fn lag_bytes(&self) -> usize {
        8 * self.interface.stored_entries()
    }
}

impl super::Foundation for SoilCoupling {
    fn add_known_force(&mut self, f: &mut faer::Col<f64>) {
        self.add_history_force(f);
    }

    fn advance(&mut self, u: &faer::Col<f64>) {
        SoilCoupling::advance(self, u);
    }

    /// The soil at rest under `u`: the marching's static state fills its history, and the last
    /// step's force is the static one (so the time alignment starts level).
    fn hold(&mut self, u: &faer::Col<f64>) {
        if self.limit.is_none() {
            self.limit = Some(self.interface.static_limit());
        }
        self.stiffness.restrict_into(u, &mut self.work);
        if let Some(limit) = &self.limit {
            let force = self.interface.hold(limit, &self.work);
            self.previous.copy_from_slice(force);
        }
    }

    fn ground_count(&self) -> usize {
        self.receivers.len()
    }

    fn ground(&self, out: &mut [[f64; 3]]) {
        let (u, _) = self.interface.state();
        for (o, at) in out.iter_mut().zip(&self.receivers) {
            *o = at.displacement(&self.mesh, u);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_reproduces_linear_fields() {
        let f = Foundation {
            x: vec![0.0, 0.5, 1.5, 3.0],
            y: vec![-1.0, 0.0, 2.0],
            z: -3.0,
            nodes: (0..12).collect(),
            fixed: false,
        };
        let field = |x: f64, y: f64| 1.0 + 2.0 * x - 3.0 * y;
        for &(x, y) in &[(0.0, -1.0), (0.7, 0.3), (3.0, 2.0), (1.5, 1.0), (2.99, -0.99)] {
            let w = bilinear(&f, x, y).unwrap();
            let value: f64 = w
                .iter()
                .map(|&(n, w)| {
                    let (i, j) = (n % 4, n / 4);
                    w * field(f.x[i], f.y[j])
                })
                .sum();
            assert!((value - field(x, y)).abs() < 1e-12, "{x} {y}");
            assert!((w.iter().map(|p| p.1).sum::<f64>() - 1.0).abs() < 1e-14);
        }
        assert!(bilinear(&f, 3.1, 0.0).is_none());
        assert!(bilinear(&f, 1.0, -1.2).is_none());
    }

    /// The test bridge's receptance on the soil with `layout = lattice` is the fitted layout's to
    /// round-off on a soil both lay out alike (3 m elements, no free surface beyond the
    /// footprints: 3 m × 2.65 m everywhere): the key reaches the storage (the history sums by
    /// FFT), and the storage changes nothing else.
    #[test]
    fn a_lattice_soil_gives_the_fitted_soils_receptance() {
        let text = include_str!("../../tests/golden/small-soil.hst")
            .replace("analysis modes { count = 6  soil = on }", "")
            .replace("duration = 0.05 s", "duration = 0.03 s");
        let run = |layout: &str| {
            let case = text.replace(
                "mesh { element_size = 3 m  extent = 1 m }",
                &format!("mesh {{ element_size = 3 m  extent = 0 m  layout = {layout} }}"),
            );
            let loaded = crate::case::load_any(&case).unwrap();
            let results = crate::analysis::run(&loaded, &mut |_| {}).unwrap();
            let receptance = results
                .entries
                .iter()
                .find_map(|e| match e {
                    crate::analysis::results::Entry::Receptance(r) => r.soil.clone(),
                    _ => None,
                })
                .unwrap();
            let size = receptance.soil.clone().unwrap();
            (receptance.histories[0].1.clone(), size)
        };
        let (fitted, fitted_size) = run("fitted");
        let (lattice, lattice_size) = run("lattice");
        assert_eq!(
            (fitted_size.nodes, fitted_size.lags),
            (lattice_size.nodes, lattice_size.lags)
        );
        // The lattice's storage (its table and the table's spectra) is another count.
        assert_ne!(lattice_size.lag_bytes, fitted_size.lag_bytes);
        let scale = fitted.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = fitted
            .iter()
            .zip(&lattice)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "{} nodes, {} against {} bytes: {:.2e}",
            fitted_size.nodes,
            lattice_size.lag_bytes,
            fitted_size.lag_bytes,
            diff / scale
        );
        assert!(scale > 0.0 && diff < 1e-10 * scale, "{diff:.3e} of {scale:.3e}");
    }

    #[test]
    fn the_coupled_step_divides_the_analysis_step() {
        let soil = Soil {
            cs: 400.0,
            cp: 799.4,
            nu: 0.333,
            rho: 1900.0,
            damping: 0.0,
            beta: 0.5,
            element_size: 1.0,
            extent: 6.0,
            layout: SoilLayout::Fitted,
        };
        // β l / C_p = 0.625 ms: 1 ms is cut in two.
        assert!((coupled_step(&soil, 1e-3) - 0.5e-3).abs() < 1e-15);
        // 2 m elements: 1.25 ms allows the whole 1 ms.
        let coarse = Soil {
            element_size: 2.0,
            ..soil
        };
        assert!((coupled_step(&coarse, 1e-3) - 1e-3).abs() < 1e-15);
    }
}
