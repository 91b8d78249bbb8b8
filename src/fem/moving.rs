//! Moving loads on a beam line: a vertical force (or a mass) at an arbitrary position along a
//! line of beam elements, distributed to the element's DOFs with its Hermite shape functions,
//! its position advancing with time. This is the paper's moving node, without remeshing.
//!
//! A beam line is a chain of frame nodes along global x (a rail): the position `x` falls in one
//! element `[x_i, x_{i+1}]`; the load goes to the vertical displacement and rotation about y of its
//! two nodes.

use faer::Col;

use super::beam;
use super::model::{Dofs, FemError, Model};

/// A chain of frame nodes along global x, with the free indices of their u_z and θ_y.
#[derive(Clone, Debug, PartialEq)]
pub struct BeamLine {
    /// Node x coordinates, increasing, m.
    x: Vec<f64>,
    /// Free indices of (u_z, θ_y) per node (None where fixed).
    dofs: Vec<[Option<usize>; 2]>,
}

impl BeamLine {
    /// The line through `nodes` (frame nodes in increasing x).
    pub fn new(model: &Model, dofs: &Dofs, nodes: &[usize]) -> Result<BeamLine, FemError> {
        let mut x = Vec::with_capacity(nodes.len());
        let mut d = Vec::with_capacity(nodes.len());
        for &n in nodes {
            let node = model.nodes.get(n).ok_or(FemError::BadDof { node: n, component: 0 })?;
            x.push(node.x[0]);
            d.push([dofs.index((n, 2))?, dofs.index((n, 4))?]);
        }
        Ok(BeamLine { x, dofs: d })
    }

    /// Start and end of the line, m.
    pub fn extent(&self) -> (f64, f64) {
        (
            self.x.first().copied().unwrap_or(0.0),
            self.x.last().copied().unwrap_or(0.0),
        )
    }

    /// The element containing `x` and the distance from its first node; None off the line.
    fn locate(&self, x: f64) -> Option<(usize, f64, f64)> {
        let (a, b) = self.extent();
        if !(x >= a && x <= b) || self.x.len() < 2 {
            return None;
        }
        let i = match self.x.binary_search_by(|p| p.total_cmp(&x)) {
            Ok(i) => i.min(self.x.len() - 2),
            Err(i) => i - 1,
        };
        Some((i, x - self.x[i], self.x[i + 1] - self.x[i]))
    }

    /// The shape-function weights of the vertical displacement at `x`: (free index, weight)
    /// pairs, at most four; `Nᵀu` is the displacement there.
    pub fn weights(&self, x: f64, out: &mut Vec<(usize, f64)>) {
        out.clear();
        let Some((i, s, l)) = self.locate(x) else { return };
        // Global DOF vector of the element: u_z at 2 and 8, θ_y at 4 and 10.
        let mut unit = [0.0; 12];
        let slots = [(i, 0, 2), (i, 1, 4), (i + 1, 0, 8), (i + 1, 1, 10)];
        for (node, which, entry) in slots {
            if let Some(dof) = self.dofs[node][which] {
                unit[entry] = 1.0;
                let w = beam::displacement_z(l, s, &unit);
                unit[entry] = 0.0;
                if w != 0.0 {
                    out.push((dof, w));
                }
            }
        }
    }

    /// The free DOF indices of the line (u_z and θ_y of its nodes, where free), in node order.
    pub fn free_dofs(&self) -> Vec<usize> {
        self.dofs.iter().flatten().flatten().copied().collect()
    }

    /// The weights of the slope dw/dx at `x`: (free index, weight) pairs, at most four.
    pub fn slope_weights(&self, x: f64, out: &mut Vec<(usize, f64)>) {
        out.clear();
        let Some((i, s, l)) = self.locate(x) else { return };
        let d = beam::hermite_d1(s / l, l);
        // w = N1 u_z1 − N2 θ_y1 + N3 u_z2 − N4 θ_y2 (θ_y = −dw/dx).
        let slots = [(i, 0, d[0]), (i, 1, -d[1]), (i + 1, 0, d[2]), (i + 1, 1, -d[3])];
        for (node, which, w) in slots {
            if let Some(dof) = self.dofs[node][which] {
                out.push((dof, w));
            }
        }
    }

    /// Adds a vertical force `force_z` (N, positive upwards) at `x` into `f` (consistent load).
    pub fn add_force(&self, x: f64, force_z: f64, f: &mut Col<f64>) {
        let Some((i, s, l)) = self.locate(x) else { return };
        let fe = beam::point_force_z(l, s, force_z);
        let slots = [(i, 0, 2), (i, 1, 4), (i + 1, 0, 8), (i + 1, 1, 10)];
        for (node, which, entry) in slots {
            if let Some(dof) = self.dofs[node][which] {
                f[dof] += fe[entry];
            }
        }
    }

    /// The vertical displacement at `x` from the free-DOF vector `u`.
    pub fn displacement(&self, x: f64, u: &Col<f64>) -> f64 {
        let Some((i, s, l)) = self.locate(x) else { return 0.0 };
        let mut e = [0.0; 12];
        let slots = [(i, 0, 2), (i, 1, 4), (i + 1, 0, 8), (i + 1, 1, 10)];
        for (node, which, entry) in slots {
            if let Some(dof) = self.dofs[node][which] {
                e[entry] = u[dof];
            }
        }
        beam::displacement_z(l, s, &e)
    }
}
