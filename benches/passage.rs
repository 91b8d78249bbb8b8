//! The coupled vehicle-structure passage (`interaction`, `analysis::passage`): the contact solve
//! of one step for the paper train's 52 contacts (linear and Hertz law), one Newmark step of the
//! paper train's multibody model, the generation of the paper case's unevenness profile (1000
//! harmonics) and one read of it, and whole passages at 80 m/s on the modal path (small test case and paper case,
//! smooth and uneven track) and on the full path (small test case). The passages' preparation
//! (modes, factors, rail columns) is outside the timed loop; every passage bench reports its time
//! steps as throughput, so criterion prints steps/s beside the time per passage.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use hst::analysis::modal::{Assembled, DampingFit, ModalSolution};
use hst::analysis::passage::{Prepared, Solver};
use hst::case::{Case, PassageOptions, TrainSpec, VehicleModel};
use hst::excitation::unevenness::Profile;
use hst::interaction::contact::{ContactSystem, Law, PAPER_HERTZ_STIFFNESS};
use hst::interaction::vehicle::{Vehicle, VehicleState, VehicleStepper};
use hst::train::{self, Train, dynamics};

/// The paper's train (26 axles, 65 coordinates).
fn paper_train() -> Train {
    train::build(&TrainSpec::Library("paper_hst".into())).unwrap()
}

/// A case file of the crate, by its path from the manifest directory.
fn load_case(path: &str) -> Case {
    let text = std::fs::read_to_string(path).unwrap();
    hst::case::load(&text).unwrap().case
}

/// The case's own train.
fn case_train(case: &Case) -> Train {
    train::build(case.train.as_ref().unwrap()).unwrap()
}

/// A case's bridge and track, assembled, with the modes and the damping a passage needs (as
/// `analysis::run_case` finds them).
fn modal_setup(case: &Case) -> (Assembled, ModalSolution, DampingFit) {
    hst::analysis::passage::modal_setup(case).unwrap()
}

/// The options of the case's `analysis passage`, with the multibody train.
fn passage_options(case: &Case) -> PassageOptions {
    let mut options = hst::analysis::passage::case_options(case, false).unwrap();
    options.model = VehicleModel::Multibody;
    options
}

/// Contacts on the model (the first axles of the train, about the model's 42 m on the paper
/// case); the others rest beyond it, coupled to nothing but themselves.
const AXLES_ON_MODEL: usize = 10;

/// A step flexibility G (row-major p × p, m/N) shaped like the integrator's: contact j = 2a + rail;
/// on the model, the rail and pad under the wheel (2e-9) plus the wheelset (K̂_v⁻¹ of a
/// 2 t wheelset at 1 ms, 1.2e-10) on the diagonal, the wheelset and the sleepers between the two
/// rails of an axle, and the rails between neighbouring axles; beyond the model, the end
/// flexibility of the track (4.9e-9) alone, rows and columns otherwise zero. Symmetric and
/// diagonally dominant, so positive definite.
fn flexibility(axles: usize) -> Vec<f64> {
    let p = 2 * axles;
    let wheel = 1.2e-10;
    let mut g = vec![0.0; p * p];
    let couple = |g: &mut [f64], i: usize, j: usize, v: f64| {
        g[i * p + j] += v;
        g[j * p + i] += v;
    };
    for a in 0..axles {
        let (l, r) = (2 * a, 2 * a + 1);
        if a >= AXLES_ON_MODEL {
            g[l * p + l] = 4.9e-9;
            g[r * p + r] = 4.9e-9;
            continue;
        }
        g[l * p + l] = 2.0e-9 + wheel;
        g[r * p + r] = 2.0e-9 + wheel;
        couple(&mut g, l, r, 0.3e-9 + wheel);
        if a + 1 < AXLES_ON_MODEL {
            let (l1, r1) = (2 * a + 2, 2 * a + 3);
            couple(&mut g, l, l1, 0.15e-9);
            couple(&mut g, r, r1, 0.15e-9);
            couple(&mut g, l, r1, 0.05e-9);
            couple(&mut g, r, l1, 0.05e-9);
        }
    }
    g
}

/// Steps of δ₀ the contact bench cycles through.
const CONTACT_STEPS: usize = 64;

/// δ₀ over `CONTACT_STEPS` steps whose solution is the static wheel loads `f0` plus a smooth
/// variation of about ±20 µm of compression (±30 kN), as the unevenness and the deck's motion
/// bring from one step to the next: δ₀ = φ⁻¹(F) + G F.
fn compressions(law: &Law, g: &[f64], f0: &[f64]) -> Vec<Vec<f64>> {
    let p = f0.len();
    let inverse = |j: usize, f: f64| match law {
        Law::Linear { k } => f / k,
        Law::Hertz { c } => (f / c[j]).powf(2.0 / 3.0),
    };
    (0..CONTACT_STEPS)
        .map(|n| {
            let phase = std::f64::consts::TAU * n as f64 / CONTACT_STEPS as f64;
            let f: Vec<f64> = (0..p)
                .map(|j| f0[j] * (1.0 + 0.2 * (phase + 0.3 * j as f64).sin()))
                .collect();
            (0..p)
                .map(|j| inverse(j, f[j]) + (0..p).map(|k| g[j * p + k] * f[k]).sum::<f64>())
                .collect()
        })
        .collect()
}

fn bench_contact(c: &mut Criterion) {
    let train = paper_train();
    let f0: Vec<f64> = train.axles.iter().flat_map(|a| [a.static_load / 2.0; 2]).collect();
    let p = f0.len();
    let scale = f0.iter().fold(0.0f64, |m, x| m.max(*x));
    let g = flexibility(train.axles.len());
    let laws = [
        (
            "linear",
            Law::Linear {
                k: PAPER_HERTZ_STIFFNESS,
            },
        ),
        ("hertz", Law::hertz_tangent_at(PAPER_HERTZ_STIFFNESS, &f0)),
    ];
    let mut group = c.benchmark_group("contact");
    for (name, law) in &laws {
        let deltas = compressions(law, &g, &f0);
        let mut system = ContactSystem::new(p);
        let mut f = f0.clone();
        // Two passes over the cycle: every step is solved, nothing lifts; the second, warm
        // started as in the bench, counts Newton's iterations.
        let mut iterations = 0;
        for pass in 0..2 {
            for d in &deltas {
                let out = system.solve(law, &g, d, &mut f, scale);
                assert!(out.converged && out.lost == 0, "{name}: {out:?}");
                iterations += pass * out.iterations;
            }
        }
        if matches!(law, Law::Hertz { .. }) {
            eprintln!(
                "contact/{name}_{p}: {:.2} Newton iterations per step (warm start)",
                iterations as f64 / CONTACT_STEPS as f64
            );
        }
        let mut n = 0;
        group.bench_function(format!("{name}_{p}"), |b| {
            b.iter(|| {
                n = (n + 1) % CONTACT_STEPS;
                // Warm start: `f` holds the previous step's forces.
                black_box(system.solve(law, &g, black_box(&deltas[n]), &mut f, scale))
            })
        });
    }
    group.finish();
}

fn bench_vehicle(c: &mut Criterion) {
    let train = paper_train();
    let vehicle = Vehicle::new(&train, VehicleModel::Multibody).unwrap();
    let stepper = VehicleStepper::new(&vehicle, 1e-3, Default::default()).unwrap();
    // At rest on the rails: the static state under gravity, the wheels carrying the axle loads.
    let statics = dynamics::statics(train.multibody.as_ref().unwrap()).unwrap();
    let mut state = VehicleState::at_rest(statics.displacement.clone());
    let forces = statics.axle_loads.clone();
    let mut group = c.benchmark_group("vehicle");
    group.bench_function("step_paper_train", |b| {
        b.iter(|| {
            stepper.predict(&vehicle, &mut state);
            black_box(stepper.predicted_wheel(&vehicle, &state, 0));
            stepper.finish(&mut state, black_box(&forces));
        })
    });
    group.finish();
    black_box(state.z[0]);
}

fn bench_unevenness(c: &mut Criterion) {
    let case = load_case(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper-12m.hst"));
    let profile = Profile::new(case.unevenness.as_ref().unwrap());
    let mut group = c.benchmark_group("unevenness");
    // Generation: 1000 harmonics' coefficients and the inverse FFT of the table a passage reads.
    let spec = case.unevenness.clone().unwrap();
    group.bench_function("generate_1000_harmonics", |b| b.iter(|| Profile::new(black_box(&spec))));
    // Along the track as an axle at 80 m/s and 1 ms steps, over the profile's whole period.
    let period = profile.period();
    let mut x = 0.0;
    group.bench_function("at", |b| {
        b.iter(|| {
            x += 0.08;
            if x >= period {
                x -= period;
            }
            profile.at(black_box(x))
        })
    });
    group.finish();
}

/// Two passages at 80 m/s on one prepared model, smooth and uneven, under `name`.
fn bench_passages(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    prepared: &Prepared<'_>,
    profile: &Profile,
) {
    let speed = 80.0;
    group.throughput(Throughput::Elements(prepared.steps(speed) as u64));
    for (track, unevenness) in [("smooth", None), ("uneven", Some(profile))] {
        group.bench_function(BenchmarkId::new(name, track), |b| {
            b.iter(|| prepared.run(black_box(speed), unevenness).unwrap())
        });
    }
}

fn bench_passage(c: &mut Criterion) {
    let small = load_case(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cases/small-bridge.hst"));
    let paper = load_case(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper-12m.hst"));
    let mut group = c.benchmark_group("passage");
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));

    // The small test case on the modal path.
    let (a, modes, fit) = modal_setup(&small);
    let train = case_train(&small);
    let options = passage_options(&small);
    let profile = Profile::new(small.unevenness.as_ref().unwrap());
    let prepared = Prepared::new(&a, &modes, &fit, &train, &options, Solver::Modal { cutoff: 100.0 }).unwrap();
    eprintln!(
        "passage/modal_small_bridge_80ms: {} DOFs, {}, {} rail DOFs, {} steps",
        a.counts.dofs,
        prepared.solver_name(),
        prepared.rail_dofs(),
        prepared.steps(80.0)
    );
    bench_passages(&mut group, "modal_small_bridge_80ms", &prepared, &profile);
    drop(prepared);

    // The small test case on the full path, a short free vibration: criterion reports steps/s.
    let mut options = options;
    options.free_vibration = 0.01;
    let prepared = Prepared::new(&a, &modes, &fit, &train, &options, Solver::Full).unwrap();
    let steps = prepared.steps(80.0);
    eprintln!(
        "passage/full_small_bridge_step: {}, {} rail DOFs, {steps} steps",
        prepared.solver_name(),
        prepared.rail_dofs()
    );
    // A passage here takes seconds (about 4 s on 2 cores): criterion warns that the 10 s target
    // is short and runs its least, one passage per sample, ten in all. A target at or above ten
    // passages would not silence it without doubling them (flat sampling rounds the passages
    // per sample up).
    group.throughput(Throughput::Elements(steps as u64));
    group.bench_function("full_small_bridge_step", |b| {
        b.iter(|| prepared.run(black_box(80.0), None).unwrap())
    });
    drop(prepared);
    drop((a, modes, fit));

    // The paper case on the modal path (its Lanczos preparation is here, untimed).
    let (a, modes, fit) = modal_setup(&paper);
    let train = case_train(&paper);
    let options = passage_options(&paper);
    let profile = Profile::new(paper.unevenness.as_ref().unwrap());
    let prepared = Prepared::new(&a, &modes, &fit, &train, &options, Solver::Modal { cutoff: 100.0 }).unwrap();
    eprintln!(
        "passage/modal_paper_80ms: {} DOFs, {}, {} rail DOFs, {} steps",
        a.counts.dofs,
        prepared.solver_name(),
        prepared.rail_dofs(),
        prepared.steps(80.0)
    );
    bench_passages(&mut group, "modal_paper_80ms", &prepared, &profile);
    group.finish();
}

criterion_group!(benches, bench_contact, bench_vehicle, bench_unevenness, bench_passage);
criterion_main!(benches);
