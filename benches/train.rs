//! The multibody train: layout and assembly of M, C, K, static equilibrium and the modal
//! solution, for the paper's 26-axle articulated train (65 coordinates).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hst::case::TrainSpec;
use hst::train::{self, dynamics, layout, library, multibody};

fn bench_train(c: &mut Criterion) {
    let cars = library::paper_hst_cars();
    let lay = layout::lay_out(&cars).unwrap();
    let mb = multibody::assemble(&lay);
    let mut g = c.benchmark_group("train/paper_hst");
    g.bench_function("layout", |b| b.iter(|| layout::lay_out(black_box(&cars)).unwrap()));
    g.bench_function("assemble", |b| b.iter(|| multibody::assemble(black_box(&lay))));
    g.bench_function("statics", |b| b.iter(|| dynamics::statics(black_box(&mb)).unwrap()));
    g.bench_function("modes_fixed_wheels", |b| {
        b.iter(|| dynamics::modes(black_box(&mb), dynamics::Support::FixedWheels).unwrap())
    });
    g.bench_function("build_from_library", |b| {
        b.iter(|| train::build(black_box(&TrainSpec::Library("paper_hst".into()))).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench_train);
criterion_main!(benches);
