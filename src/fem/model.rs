//! A finite-element model: nodes, elements, springs, lumped masses, fixed degrees of freedom and
//! named points; and the numbering of its degrees of freedom.
//!
//! A solid node has 3 DOFs (u_x, u_y, u_z); a frame node (on beams) 6 (u_x, u_y, u_z, θ_x, θ_y,
//! θ_z), all in global axes, SI units. Fixed DOFs are homogeneous (zero displacement) and are
//! removed from the system: [`Dofs`] maps each (node, component) to its index among the free DOFs.

use std::collections::BTreeMap;
use std::fmt;

use super::beam::{BeamError, Section};
use super::hex8::Hex8Error;

/// A node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// Position, m.
    pub x: [f64; 3],
    /// A frame node carries rotations too (6 DOFs), a solid node only translations (3).
    pub frame: bool,
}

/// A degree of freedom: node index and component (0-2 translations, 3-5 rotations).
pub type DofRef = (usize, usize);

/// A two-node 3D beam.
#[derive(Clone, Debug, PartialEq)]
pub struct BeamElement {
    pub nodes: [usize; 2],
    pub section: Section,
    /// A vector giving the local x-z plane (see `beam::local_axes`).
    pub up: [f64; 3],
}

/// An 8-node hexahedron with incompatible modes.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidElement {
    pub nodes: [usize; 8],
    /// Pa
    pub young: f64,
    pub poisson: f64,
    /// kg/m³
    pub density: f64,
}

/// A spring-dashpot between two DOFs, or from one DOF to the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spring {
    pub a: DofRef,
    /// None: to the ground.
    pub b: Option<DofRef>,
    /// N/m (N·m/rad on rotations)
    pub k: f64,
    /// N·s/m
    pub c: f64,
}

/// A lumped mass on one DOF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointMass {
    pub at: DofRef,
    /// kg (kg·m² on rotations)
    pub mass: f64,
}

/// A finite-element model.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Model {
    pub nodes: Vec<Node>,
    pub beams: Vec<BeamElement>,
    pub solids: Vec<SolidElement>,
    pub springs: Vec<Spring>,
    pub masses: Vec<PointMass>,
    /// Fixed DOFs (zero displacement).
    pub fixed: Vec<DofRef>,
    /// Named nodes (output points).
    pub points: BTreeMap<String, usize>,
}

/// Why a model cannot be assembled or solved.
#[derive(Clone, Debug, PartialEq)]
pub enum FemError {
    /// An element or spring refers to a node that does not exist, or to a component the node
    /// does not have.
    BadDof { node: usize, component: usize },
    /// A beam of zero length or with `up` along its axis (`source` says which).
    BadBeam { element: usize, source: BeamError },
    /// A solid with a non-positive Jacobian or an invalid material (`source` says which).
    BadSolid { element: usize, source: Hex8Error },
    /// A matrix that must be positive definite is not (a mechanism, or a zero mass).
    NotPositiveDefinite { what: &'static str },
    /// An eigen solver did not converge.
    NoConvergence { iterations: usize },
}

impl fmt::Display for FemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadDof { node, component } => write!(
                f,
                "an element or spring refers to component {component} of node {node}, which the model does not have"
            ),
            Self::BadBeam { element, source } => write!(f, "beam element {element} cannot be used: {source}"),
            Self::BadSolid { element, source } => write!(f, "solid element {element} cannot be used: {source}"),
            Self::NotPositiveDefinite { what } => write!(
                f,
                "the {what} is not positive definite: the model has a mechanism (a part free to move) or a zero mass"
            ),
            Self::NoConvergence { iterations: 0 } => f.write_str("the eigenvalue iteration did not converge"),
            Self::NoConvergence { iterations } => {
                write!(
                    f,
                    "the eigenvalue iteration did not converge in {iterations} iterations"
                )
            }
        }
    }
}

impl std::error::Error for FemError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::BadBeam { source, .. } => Some(source),
            Self::BadSolid { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl Model {
    /// Adds a solid node, returns its index.
    pub fn add_node(&mut self, x: [f64; 3]) -> usize {
        self.nodes.push(Node { x, frame: false });
        self.nodes.len() - 1
    }

    /// Adds a frame node (with rotations), returns its index.
    pub fn add_frame_node(&mut self, x: [f64; 3]) -> usize {
        self.nodes.push(Node { x, frame: true });
        self.nodes.len() - 1
    }

    /// Length of a beam element, m.
    pub fn beam_length(&self, beam: &BeamElement) -> f64 {
        let [p, q] = beam.nodes.map(|n| self.nodes[n].x);
        crate::vec3::norm(crate::vec3::sub(q, p))
    }

    /// Fixes one DOF.
    pub fn fix(&mut self, node: usize, component: usize) {
        self.fixed.push((node, component));
    }

    /// Fixes every DOF of a node.
    pub fn fix_node(&mut self, node: usize) {
        let n = if self.nodes.get(node).is_some_and(|n| n.frame) {
            6
        } else {
            3
        };
        for c in 0..n {
            self.fix(node, c);
        }
    }
}

/// Numbering of the free DOFs.
#[derive(Clone, Debug, PartialEq)]
pub struct Dofs {
    /// First full index of each node.
    offset: Vec<usize>,
    /// DOFs of each node (3 or 6).
    count: Vec<usize>,
    /// Free index of each full DOF, None if fixed.
    free: Vec<Option<usize>>,
    /// (node, component) of each free DOF.
    owner: Vec<DofRef>,
}

impl Dofs {
    /// Numbers the DOFs of a model: nodes in order, components in order, fixed ones skipped.
    pub fn new(model: &Model) -> Result<Dofs, FemError> {
        let mut offset = Vec::with_capacity(model.nodes.len());
        let mut count = Vec::with_capacity(model.nodes.len());
        let mut total = 0;
        for n in &model.nodes {
            offset.push(total);
            let c = if n.frame { 6 } else { 3 };
            count.push(c);
            total += c;
        }
        let mut is_fixed = vec![false; total];
        for &(node, comp) in &model.fixed {
            if node >= count.len() || comp >= count[node] {
                return Err(FemError::BadDof { node, component: comp });
            }
            is_fixed[offset[node] + comp] = true;
        }
        let mut free = vec![None; total];
        let mut owner = Vec::with_capacity(total);
        for node in 0..count.len() {
            for comp in 0..count[node] {
                let full = offset[node] + comp;
                if !is_fixed[full] {
                    free[full] = Some(owner.len());
                    owner.push((node, comp));
                }
            }
        }
        Ok(Dofs {
            offset,
            count,
            free,
            owner,
        })
    }

    /// Number of free DOFs.
    pub fn len(&self) -> usize {
        self.owner.len()
    }

    /// True if there is no free DOF.
    pub fn is_empty(&self) -> bool {
        self.owner.is_empty()
    }

    /// Free index of a DOF; Ok(None) if it is fixed; Err if it does not exist.
    pub fn index(&self, (node, comp): DofRef) -> Result<Option<usize>, FemError> {
        if node >= self.count.len() || comp >= self.count[node] {
            return Err(FemError::BadDof { node, component: comp });
        }
        Ok(self.free[self.offset[node] + comp])
    }

    /// The node and component of a free DOF.
    pub fn owner(&self, i: usize) -> DofRef {
        self.owner[i]
    }

    /// Free indices of the first `n` components of a node.
    pub fn node_dofs<const N: usize>(&self, node: usize, first: usize) -> Result<[Option<usize>; N], FemError> {
        let mut out = [None; N];
        for (c, slot) in out.iter_mut().enumerate() {
            *slot = self.index((node, first + c))?;
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every variant reads as a sentence, and a bad element's cause is its source.
    #[test]
    fn fem_errors_read_as_sentences() {
        let errors = [
            FemError::BadDof { node: 4, component: 5 },
            FemError::BadBeam {
                element: 2,
                source: BeamError::ZeroLength,
            },
            FemError::BadSolid {
                element: 7,
                source: Hex8Error::InvalidDensity { density: -1.0 },
            },
            FemError::NotPositiveDefinite { what: "mass matrix" },
            FemError::NoConvergence { iterations: 0 },
            FemError::NoConvergence { iterations: 7 },
        ];
        for e in &errors {
            crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
        }
        assert_eq!(
            FemError::NotPositiveDefinite { what: "mass matrix" }.to_string(),
            "the mass matrix is not positive definite: the model has a mechanism (a part free to move) or a zero mass"
        );
        let bad = &errors[2];
        let source = std::error::Error::source(bad).map(ToString::to_string);
        assert_eq!(source, Some(Hex8Error::InvalidDensity { density: -1.0 }.to_string()));
        assert!(bad.to_string().ends_with(source.as_deref().unwrap_or("?")));
    }
}
