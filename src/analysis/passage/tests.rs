use super::*;

fn paper() -> crate::case::Case {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper-12m.hst")).unwrap();
    crate::case::load(&text).unwrap().case
}

fn small() -> crate::case::Case {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cases/small-bridge.hst")).unwrap();
    crate::case::load(&text).unwrap().case
}

/// A sweep gives the same numbers, bit for bit, on one thread and on two.
#[test]
fn sweep_is_the_same_on_one_and_two_threads() {
    let case = small();
    let (a, modes, fit) = modal_setup(&case).unwrap();
    let train = crate::train::build(case.train.as_ref().unwrap()).unwrap();
    let mut options = case_options(&case, true).unwrap();
    options.free_vibration = 0.1;
    let p = Prepared::new(&a, &modes, &fit, &train, &options, Solver::Modal { cutoff: 60.0 }).unwrap();
    let profile = Profile::new(case.unevenness.as_ref().unwrap());
    let speeds = [70.0, 85.0, 100.0, 115.0];
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| p.sweep(&speeds, Some(&profile), &|_| {}).unwrap())
    };
    let (one, two) = (on(1), on(2));
    for (x, y) in one.iter().zip(&two) {
        assert_eq!(x.speed, y.speed);
        assert_eq!(x.peaks, y.peaks);
        assert_eq!(x.history.axle_forces, y.history.axle_forces);
    }
    // And the speeds differ from each other (the comparison is not vacuous).
    assert!(one[0].peaks[0].acceleration_filtered != one[1].peaks[0].acceleration_filtered);
}

/// A report run on the paper case (not a check): the modal path against the full path.
/// HST_SPEEDS="80,87.9", HST_CUTOFFS="100,150", HST_MODEL=force|mass|multibody, HST_UNEVEN=1.
#[test]
#[ignore = "a report run on the paper case (full against modal), minutes long"]
fn explore() {
    let case = paper();
    let t0 = std::time::Instant::now();
    let (a, modes, fit) = modal_setup(&case).unwrap();
    let train = crate::train::build(case.train.as_ref().unwrap()).unwrap();
    let mut options = case_options(&case, false).unwrap();
    let env = |k: &str, d: &str| std::env::var(k).unwrap_or(d.into());
    options.model = match env("HST_MODEL", "multibody").as_str() {
        "force" => VehicleModel::Force,
        "mass" => VehicleModel::Mass,
        _ => VehicleModel::Multibody,
    };
    let list = |s: String| -> Vec<f64> { s.split(',').map(|x| x.trim().parse().unwrap()).collect() };
    let speeds = list(env("HST_SPEEDS", "80"));
    let cutoffs = list(env("HST_CUTOFFS", "100"));
    let profile = (env("HST_UNEVEN", "0") == "1").then(|| Profile::new(case.unevenness.as_ref().unwrap()));
    println!(
        "model {:.1} s, cutoff {:.1} Hz",
        t0.elapsed().as_secs_f64(),
        acceleration_cutoff(&modes)
    );
    let mut solvers: Vec<Solver> = cutoffs.iter().map(|&c| Solver::Modal { cutoff: c }).collect();
    solvers.push(Solver::Full);
    let mut table: Vec<(String, Vec<[f64; 4]>)> = Vec::new();
    for solver in solvers {
        let t = std::time::Instant::now();
        let p = Prepared::new(&a, &modes, &fit, &train, &options, solver).unwrap();
        let prep = t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        let rows: Vec<[f64; 4]> = speeds
            .iter()
            .map(|&v| {
                let r = p.run(v, profile.as_ref()).unwrap();
                let fmax = r.history.axle_forces.iter().flatten().fold(0.0f64, |m, x| m.max(*x));
                [
                    r.peaks[0].acceleration_filtered,
                    r.peaks[0].acceleration,
                    r.peaks[0].displacement,
                    fmax,
                ]
            })
            .collect();
        println!(
            "{}: prepare {prep:.1} s, {:.2} s per passage",
            p.solver_name(),
            t.elapsed().as_secs_f64() / speeds.len() as f64
        );
        table.push((p.solver_name(), rows));
    }
    let reference = table.last().unwrap().1.clone();
    for (name, rows) in &table {
        for (v, (r, f)) in speeds.iter().zip(rows.iter().zip(&reference)) {
            println!(
                "{name:<60} v {v:6.1}: a_f {:.4} ({:+.2} %)  a {:.3}  u {:.4e}  F {:.0}",
                r[0],
                100.0 * (r[0] / f[0] - 1.0),
                r[1],
                r[2],
                r[3]
            );
        }
    }
}
