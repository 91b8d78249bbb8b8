//! The soil coupled to the structure (`bem::coupling`): assembling the condensed interface of a
//! rigid-footing-sized mesh (lag matrices with G over the footprint only, the LU of the mixed
//! system, S and W), and one coupled step (history force, then the advance with the footprint's
//! displacements) once every lag's history is in use. The paper's soil; a 2 m × 2 m footprint with
//! 1 m of free surface around it, at 1 m and at 0.5 m elements, β = 0.5.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use hst::bem::coupling::{Interface, Storage};
use hst::bem::element::{lattice_mesh, surface_mesh};
use hst::bem::kernels::PAPER_SOIL;

fn bench_soil(c: &mut Criterion) {
    let mut g = c.benchmark_group("soil/interface_assembly");
    g.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .measurement_time(Duration::from_secs(20));
    for h in [1.0, 0.5] {
        let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], 1.0, h);
        let dt = 0.5 * h / PAPER_SOIL.cp;
        g.bench_with_input(BenchmarkId::from_parameter(format!("{h}m")), &mesh, |b, mesh| {
            b.iter(|| Interface::new(black_box(mesh), PAPER_SOIL, dt, 0.0))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("soil/coupled_step");
    for h in [1.0, 0.5] {
        let mesh = surface_mesh(0.0, &[([-1.0, 1.0], [-1.0, 1.0])], &[], 1.0, h);
        let dt = 0.5 * h / PAPER_SOIL.cp;
        let mut soil = Interface::new(&mesh, PAPER_SOIL, dt, 0.0);
        let nf = soil.footprint_nodes().len();
        let u = settled(&mut soil);
        eprintln!(
            "soil/coupled_step/{h}m: {} nodes, {} footprint nodes, {} lags, {:.1} MB of lag matrices",
            mesh.nodes.len(),
            nf,
            soil.lag_count(),
            8.0 * soil.stored_entries() as f64 / 1e6
        );
        g.bench_function(BenchmarkId::from_parameter(format!("{h}m")), |b| {
            b.iter(|| {
                soil.history_force();
                black_box(soil.advance(&u)[2])
            })
        });
    }
    g.finish();
}

/// The paper's soil (footprints 3 m × 7.95 m, 12 m apart, 6 m of free surface): one coupled
/// step once every lag is in use, on the fitted mesh at 2 m (lags per node pair) and on the
/// lattice at 2 m and 1 m (lags per offset), β = 0.5 of the element size asked for. The
/// assembly (minutes for the pairs) is timed once and printed, not sampled.
fn bench_paper_soil(c: &mut Criterion) {
    let footprints = [([-1.5, 1.5], [-3.975, 3.975]), ([10.5, 13.5], [-3.975, 3.975])];
    let mut g = c.benchmark_group("soil/paper_coupled_step");
    g.sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .measurement_time(Duration::from_secs(10));
    let only = std::env::var("HST_BENCH_PAPER").unwrap_or_default();
    for (name, h, storage) in [
        ("fitted_2m", 2.0, Storage::Pairs),
        ("lattice_2m", 2.0, Storage::Lattice),
        ("lattice_1m", 1.0, Storage::Lattice),
    ] {
        if !only.is_empty() && !only.split(',').any(|o| o == name) {
            continue;
        }
        let mesh = match storage {
            Storage::Pairs => surface_mesh(0.0, &footprints, &[], 6.0, h),
            Storage::Lattice => lattice_mesh(0.0, &footprints, 6.0, h).expect("the paper's footprints fit a lattice"),
        };
        let dt = 0.5 * h / PAPER_SOIL.cp;
        let start = std::time::Instant::now();
        let mut soil = Interface::with_storage(&mesh, PAPER_SOIL, dt, 0.0, storage).expect("a lattice");
        let assembly = start.elapsed().as_secs_f64();
        let nf = soil.footprint_nodes().len();
        let u = settled(&mut soil);
        eprintln!(
            "soil/paper_coupled_step/{name}: {} nodes, {nf} footprint nodes, {} lags, {:.1} MB of lag matrices, assembled in {assembly:.1} s",
            mesh.nodes.len(),
            soil.lag_count(),
            8.0 * soil.stored_entries() as f64 / 1e6
        );
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                soil.history_force();
                black_box(soil.advance(&u)[2])
            })
        });
    }
    g.finish();
}

/// The footprints' settlement of 1 mm held for as many steps as the soil has lags, so that every
/// lag's history is in use; returns the settlement (3 per footprint node).
fn settled(soil: &mut Interface) -> Vec<f64> {
    let nf = soil.footprint_nodes().len();
    let u: Vec<f64> = (0..3 * nf).map(|d| if d % 3 == 2 { -1e-3 } else { 0.0 }).collect();
    for _ in 0..soil.lag_count() {
        soil.history_force();
        soil.advance(&u);
    }
    u
}

criterion_group!(benches, bench_soil, bench_paper_soil);
criterion_main!(benches);
