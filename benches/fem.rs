//! The finite-element kernels at realistic sizes: assembly of a ~10 000-DOF solid model, dense
//! factorisation of the effective matrix (faer against nalgebra where nalgebra is practical), the
//! solves with the factors, one Newmark step, and the partial eigen solver for 20 modes.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::linalg::solvers::Solve;
use faer::{Col, Mat, Par, Side};
use hst::fem::assembly::assemble;
use hst::fem::damping::Rayleigh;
use hst::fem::mesh::{Solid, add_box};
use hst::fem::model::Model;
use hst::fem::modes::{SubspaceSettings, lowest_modes};
use hst::fem::newmark::{Newmark, NewmarkParams};
use hst::fem::sparse::{SparseFactor, SparseNewmark, assemble_sparse, lowest_modes_sparse, rayleigh_sparse};

/// A deck-like slab of concrete, 12 × 7 × 1 m, clamped at both ends.
fn solid_model(nx: usize, ny: usize, nz: usize) -> Model {
    let mut model = Model::default();
    let solid = Solid {
        young: 3.1e10,
        poisson: 0.2,
        density: 2500.0,
    };
    let grid = add_box(&mut model, [0.0; 3], [12.0, 7.0, 1.0], [nx, ny, nz], solid);
    for k in 0..=nz {
        for j in 0..=ny {
            model.fix_node(grid.node(0, j, k));
            model.fix_node(grid.node(nx, j, k));
        }
    }
    model
}

/// A symmetric positive definite matrix of size n (a well-conditioned test matrix).
fn spd(n: usize) -> Mat<f64> {
    let a = Mat::<f64>::from_fn(n, n, |i, j| ((i * 31 + j * 17) % 101) as f64 / 101.0 - 0.5);
    let mut s = a.transpose() * &a;
    for i in 0..n {
        s[(i, i)] += n as f64;
    }
    s
}

fn bench_fem(c: &mut Criterion) {
    // Assembly: 48 × 8 × 8 elements → 49·9·9 nodes, 11 907 DOFs less the clamped ends.
    let model = solid_model(48, 8, 8);
    let mut g = c.benchmark_group("fem/assembly");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function(BenchmarkId::new("solid_hex8", model.solids.len()), |b| {
        b.iter(|| assemble(black_box(&model)).unwrap())
    });
    g.finish();

    let mut g = c.benchmark_group("fem/dense_factor");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for n in [1000usize, 4000, 8000] {
        let a = spd(n);
        g.bench_with_input(BenchmarkId::new("faer_cholesky", n), &a, |b, a| {
            b.iter(|| a.llt(Side::Lower).unwrap())
        });
        g.bench_with_input(BenchmarkId::new("faer_lu", n), &a, |b, a| b.iter(|| a.partial_piv_lu()));
        if n <= 1000 {
            let na = nalgebra::DMatrix::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
            g.bench_with_input(BenchmarkId::new("nalgebra_cholesky", n), &na, |b, a| {
                b.iter(|| a.clone().cholesky().unwrap())
            });
            g.bench_with_input(BenchmarkId::new("nalgebra_lu", n), &na, |b, a| {
                b.iter(|| a.clone().lu())
            });
        }
    }
    g.finish();

    // Solves with the factors at 4000: two triangular solves, n² entries of the factor read
    // once each (128 MB), so bound by memory bandwidth.
    let mut g = c.benchmark_group("fem/dense_solve");
    let n = 4000;
    let a = spd(n);
    let rhs = Col::<f64>::from_fn(n, |i| (i as f64).cos());
    let llt = a.llt(Side::Lower).unwrap();
    let lu = a.partial_piv_lu();
    g.bench_function(BenchmarkId::new("faer_cholesky_solve", n), |b| {
        b.iter(|| llt.solve(black_box(&rhs)))
    });
    g.bench_function(BenchmarkId::new("faer_lu_solve", n), |b| {
        b.iter(|| lu.solve(black_box(&rhs)))
    });
    g.finish();

    // One Newmark step at 4000 DOFs: two products with n×n matrices and two triangular solves.
    let n = 4000;
    let k = spd(n);
    let m = Mat::<f64>::from_fn(n, n, |i, j| {
        if i == j {
            2.0
        } else if i.abs_diff(j) == 1 {
            0.5
        } else {
            0.0
        }
    });
    let cm = Mat::<f64>::from_fn(n, n, |i, j| 1e-3 * k[(i, j)]);
    let f = Col::<f64>::from_fn(n, |i| (i as f64).sin());
    let mut nm = Newmark::new(
        k.as_ref(),
        m.as_ref(),
        cm.as_ref(),
        1e-3,
        NewmarkParams::default(),
        Col::zeros(n),
        Col::zeros(n),
        &f,
        Par::rayon(0),
    )
    .unwrap();
    let mut g = c.benchmark_group("fem/newmark");
    g.bench_function(BenchmarkId::new("step", n), |b| b.iter(|| nm.step(black_box(&f))));
    g.finish();

    // 20 lowest modes of the solid model.
    let sys = assemble(&model).unwrap();
    let mut g = c.benchmark_group("fem/partial_eigen");
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    g.bench_function(BenchmarkId::new("subspace_20_modes", sys.dofs.len()), |b| {
        b.iter(|| lowest_modes(sys.k.as_ref(), sys.m.as_ref(), 20, SubspaceSettings::default()).unwrap())
    });
    g.finish();
}

/// The sparse path on solid slabs of 11 k and 21 k DOFs (the paper's bridge and track is
/// 15-30 k): assembly into compressed columns, sparse Cholesky of K (AMD ordering), the 20
/// lowest modes (factor of K − σM included) and one Newmark step (two sparse products, one
/// sparse solve).
fn bench_sparse(c: &mut Criterion) {
    let mut g = c.benchmark_group("fem/sparse");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    for (nx, ny, nz) in [(48, 8, 8), (60, 10, 10)] {
        let model = solid_model(nx, ny, nz);
        let sys = assemble_sparse(&model).unwrap();
        let n = sys.dofs.len();
        g.bench_function(BenchmarkId::new("assembly", n), |b| {
            b.iter(|| assemble_sparse(black_box(&model)).unwrap())
        });
        g.bench_function(BenchmarkId::new("cholesky_k", n), |b| {
            b.iter(|| SparseFactor::new(black_box(&sys.k)).unwrap())
        });
        g.bench_function(BenchmarkId::new("lanczos_20_modes", n), |b| {
            b.iter(|| lowest_modes_sparse(black_box(&sys.k), &sys.m, 20, SubspaceSettings::default()).unwrap())
        });
        let r = Rayleigh::from_two_modes(0.02, 150.0, 0.02, 900.0);
        let damping = rayleigh_sparse(&r, &sys.m, &sys.k, &sys.c);
        let f = Col::<f64>::from_fn(n, |i| (i as f64).sin());
        let mut nm = SparseNewmark::new(
            &sys.k,
            &sys.m,
            &damping,
            1e-3,
            NewmarkParams::default(),
            Col::zeros(n),
            Col::zeros(n),
            &Col::zeros(n),
        )
        .unwrap();
        g.bench_function(BenchmarkId::new("newmark_step", n), |b| {
            b.iter(|| nm.step(black_box(&f)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench_fem, bench_sparse);
criterion_main!(benches);
