//! Dense assembly of K, M and the discrete damping C into `faer::Mat<f64>` over the free DOFs.
//! The cost is one zeroing of the n×n matrices plus a constant work per element.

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

/// Adds `ke` (square, over the element DOFs `dofs`; fixed ones are None) into `k`.
fn scatter<const N: usize>(k: &mut Mat<f64>, dofs: &[Option<usize>; N], ke: &[[f64; N]; N]) {
    for (a, ia) in dofs.iter().enumerate() {
        let Some(i) = *ia else { continue };
        for (b, jb) in dofs.iter().enumerate() {
            let Some(j) = *jb else { continue };
            k[(i, j)] += ke[a][b];
        }
    }
}

/// Assembles the model.
pub fn assemble(model: &Model) -> Result<System, FemError> {
    let dofs = Dofs::new(model)?;
    let n = dofs.len();
    let mut k = Mat::<f64>::zeros(n, n);
    let mut m = Mat::<f64>::zeros(n, n);
    let mut c = Mat::<f64>::zeros(n, n);

    for (e, b) in model.beams.iter().enumerate() {
        let [n1, n2] = b.nodes;
        let node = |i: usize| model.nodes.get(i).ok_or(FemError::BadDof { node: i, component: 0 });
        let (p1, p2) = (node(n1)?.x, node(n2)?.x);
        let mut ed = [None; 12];
        let d1: [Option<usize>; 6] = dofs.node_dofs(n1, 0)?;
        let d2: [Option<usize>; 6] = dofs.node_dofs(n2, 0)?;
        ed[..6].copy_from_slice(&d1);
        ed[6..].copy_from_slice(&d2);
        let ke = beam::stiffness(&b.section, p1, p2, b.up).map_err(|_| FemError::BadBeam { element: e })?;
        let me = beam::mass(&b.section, p1, p2, b.up).map_err(|_| FemError::BadBeam { element: e })?;
        scatter(&mut k, &ed, &ke);
        scatter(&mut m, &ed, &me);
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
        let ke = hex8::stiffness(&coords, s.young, s.poisson).map_err(|_| FemError::BadSolid { element: e })?;
        let me = hex8::mass(&coords, s.density).map_err(|_| FemError::BadSolid { element: e })?;
        scatter(&mut k, &ed, &ke);
        scatter(&mut m, &ed, &me);
    }

    for s in &model.springs {
        let a = dofs.index(s.a)?;
        let b = match s.b {
            Some(b) => dofs.index(b)?,
            None => None,
        };
        let ed = [a, b];
        let kk = [[s.k, -s.k], [-s.k, s.k]];
        let cc = [[s.c, -s.c], [-s.c, s.c]];
        scatter(&mut k, &ed, &kk);
        scatter(&mut c, &ed, &cc);
    }

    for pm in &model.masses {
        if let Some(i) = dofs.index(pm.at)? {
            m[(i, i)] += pm.mass;
        }
    }
    Ok(System { dofs, k, m, c })
}
