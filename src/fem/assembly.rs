//! Assembly of K, M and the discrete damping C over the free DOFs.
//!
//! The element loops are written once, in [`for_each_contribution`]: it hands every element
//! matrix to a callback, in a fixed order. [`assemble`] scatters them into dense `faer::Mat<f64>`
//! (the reference path: one zeroing of the n×n matrices plus a constant work per element);
//! `fem::sparse::assemble_sparse` into compressed columns.

use faer::Mat;

use super::model::{Dofs, FemError, Model};
use super::{beam, hex8};

/// The assembled system.
#[derive(Clone, Debug)]
pub struct System {
    pub dofs: Dofs,
    /// Stiffness, N/m.
    pub k: Mat<f64>,
    /// Consistent mass, kg.
    pub m: Mat<f64>,
    /// Damping of the discrete dashpots only (Rayleigh damping is added separately), N·s/m.
    pub c: Mat<f64>,
}

/// The matrix an element contribution belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// K, N/m.
    Stiffness,
    /// M, kg.
    Mass,
    /// The discrete dashpots' C, N·s/m.
    Damping,
}

/// Calls `add(target, dofs, values)` for every element matrix of the model: beams (K then M of
/// each), solids (K then M), springs (K then C), point masses (M). `values` is the square
/// matrix over `dofs` in row-major order, `values[a * dofs.len() + b]`; a fixed DOF is None in
/// `dofs` and its row and column are to be skipped. The order is fixed, so that every assembly
/// sums the same terms in the same order.
pub fn for_each_contribution(
    model: &Model,
    dofs: &Dofs,
    add: &mut impl FnMut(Target, &[Option<usize>], &[f64]),
) -> Result<(), FemError> {
    for (e, b) in model.beams.iter().enumerate() {
        let [n1, n2] = b.nodes;
        let node = |i: usize| model.nodes.get(i).ok_or(FemError::BadDof { node: i, component: 0 });
        let (p1, p2) = (node(n1)?.x, node(n2)?.x);
        let mut ed = [None; 12];
        let d1: [Option<usize>; 6] = dofs.node_dofs(n1, 0)?;
        let d2: [Option<usize>; 6] = dofs.node_dofs(n2, 0)?;
        ed[..6].copy_from_slice(&d1);
        ed[6..].copy_from_slice(&d2);
        let ke =
            beam::stiffness(&b.section, p1, p2, b.up).map_err(|source| FemError::BadBeam { element: e, source })?;
        let me = beam::mass(&b.section, p1, p2, b.up).map_err(|source| FemError::BadBeam { element: e, source })?;
        add(Target::Stiffness, &ed, ke.as_flattened());
        add(Target::Mass, &ed, me.as_flattened());
    }

    for (e, s) in model.solids.iter().enumerate() {
        let mut coords = [[0.0; 3]; 8];
        let mut ed = [None; 24];
        for (a, &nd) in s.nodes.iter().enumerate() {
            coords[a] = model
                .nodes
                .get(nd)
                .ok_or(FemError::BadDof { node: nd, component: 0 })?
                .x;
            let d: [Option<usize>; 3] = dofs.node_dofs(nd, 0)?;
            ed[3 * a..3 * a + 3].copy_from_slice(&d);
        }
        let ke =
            hex8::stiffness(&coords, s.young, s.poisson).map_err(|source| FemError::BadSolid { element: e, source })?;
        let me = hex8::mass(&coords, s.density).map_err(|source| FemError::BadSolid { element: e, source })?;
        add(Target::Stiffness, &ed, ke.as_flattened());
        add(Target::Mass, &ed, me.as_flattened());
    }

    for s in &model.springs {
        let a = dofs.index(s.a)?;
        let b = match s.b {
            Some(b) => dofs.index(b)?,
            None => None,
        };
        let ed = [a, b];
        add(Target::Stiffness, &ed, &[s.k, -s.k, -s.k, s.k]);
        add(Target::Damping, &ed, &[s.c, -s.c, -s.c, s.c]);
    }

    for pm in &model.masses {
        if let Some(i) = dofs.index(pm.at)? {
            add(Target::Mass, &[Some(i)], &[pm.mass]);
        }
    }
    Ok(())
}

/// Adds `values` (square, row-major, over the element DOFs `dofs`; fixed ones are None) into `k`.
fn scatter(k: &mut Mat<f64>, dofs: &[Option<usize>], values: &[f64]) {
    let n = dofs.len();
    for (a, ia) in dofs.iter().enumerate() {
        let Some(i) = *ia else { continue };
        for (b, jb) in dofs.iter().enumerate() {
            let Some(j) = *jb else { continue };
            k[(i, j)] += values[a * n + b];
        }
    }
}

/// Assembles the model into dense matrices.
pub fn assemble(model: &Model) -> Result<System, FemError> {
    let dofs = Dofs::new(model)?;
    let n = dofs.len();
    let mut k = Mat::<f64>::zeros(n, n);
    let mut m = Mat::<f64>::zeros(n, n);
    let mut c = Mat::<f64>::zeros(n, n);
    for_each_contribution(model, &dofs, &mut |target, ed, values| {
        let into = match target {
            Target::Stiffness => &mut k,
            Target::Mass => &mut m,
            Target::Damping => &mut c,
        };
        scatter(into, ed, values);
    })?;
    Ok(System { dofs, k, m, c })
}
