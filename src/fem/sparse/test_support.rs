//! Test models and helpers shared by the sparse path's tests.

use faer::{Col, MatRef};

use super::{InterfaceStiffness, SparseNewmark, SparseSystem};
use crate::fem::beam::Section;
use crate::fem::mesh::{Solid, add_box};
use crate::fem::model::{BeamElement, Model, PointMass, Spring};
use crate::fem::newmark::NewmarkParams;

/// A concrete block of 4 × 2 × 2 hexahedra clamped at x = 0, a steel beam of 4 elements
/// above its top centre line tied to it by spring-dashpots, springs to the ground and a
/// point mass: every kind of contribution, 137 free DOFs.
pub(super) fn mixed_model() -> Model {
    let mut model = Model::default();
    let concrete = Solid {
        young: 3.0e10,
        poisson: 0.2,
        density: 2500.0,
    };
    let grid = add_box(&mut model, [0.0; 3], [4.0, 2.0, 1.0], [4, 2, 2], concrete);
    for k in 0..=2 {
        for j in 0..=2 {
            model.fix_node(grid.node(0, j, k));
        }
    }
    let section = Section {
        young: 2.1e11,
        shear_modulus: 8.1e10,
        density: 7850.0,
        area: 7.7e-3,
        iy: 3.0e-5,
        iz: 5.0e-6,
        torsion: 2.0e-6,
        shear_area: None,
        mass_per_length: Some(60.3),
    };
    let rail: Vec<usize> = (0..=4).map(|i| model.add_frame_node([i as f64, 1.0, 1.2])).collect();
    for w in rail.windows(2) {
        model.beams.push(BeamElement {
            nodes: [w[0], w[1]],
            section,
            up: [0.0, 0.0, 1.0],
        });
    }
    // Rotation about the rail's axis is held by nothing else.
    model.fix(rail[0], 3);
    for (i, &r) in rail.iter().enumerate() {
        for c in 0..3 {
            model.springs.push(Spring {
                a: (r, c),
                b: Some((grid.node(i, 1, 2), c)),
                k: if c == 2 { 1.0e8 } else { 3.0e7 },
                c: if c == 2 { 5.0e4 } else { 0.0 },
            });
        }
    }
    model.springs.push(Spring {
        a: (grid.node(4, 0, 0), 2),
        b: None,
        k: 2.0e8,
        c: 1.0e5,
    });
    model.springs.push(Spring {
        a: (grid.node(4, 2, 0), 1),
        b: None,
        k: 5.0e7,
        c: 0.0,
    });
    model.masses.push(PointMass {
        at: (rail[4], 2),
        mass: 350.0,
    });
    model
}

pub(super) fn max_abs(a: MatRef<'_, f64>) -> f64 {
    let mut m = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].abs());
        }
    }
    m
}

/// max |a − b|.
pub(super) fn max_diff(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    max_abs((a - b).as_ref())
}

/// A Newmark at rest with Δt = 1 ms on `sparse`, with an interface stiffness or without.
pub(super) fn at_rest(sparse: &SparseSystem, interface: Option<InterfaceStiffness>) -> SparseNewmark<'_> {
    let zero = Col::<f64>::zeros(sparse.dofs.len());
    SparseNewmark::with_interface(
        &sparse.k,
        &sparse.m,
        &sparse.c,
        1e-3,
        NewmarkParams::default(),
        zero.clone(),
        zero.clone(),
        &zero,
        interface,
    )
    .unwrap()
}
