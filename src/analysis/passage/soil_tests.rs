use super::*;

fn load(path: &str) -> crate::case::Case {
    let text = std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    crate::case::load(&text).unwrap().case
}

/// A report run, not a check (ignored: it prints timings and peaks for a person to read, and
/// takes minutes): passages on the soil's boundary elements (full path) against the soil
/// reduced to the footings (full and modal paths) and the fixed base.
/// HST_CASE=paper for the paper case, HST_SPEEDS="80,88", HST_BEM=0 to skip the boundary
/// elements' passages, HST_UNEVEN=1.
#[test]
#[ignore = "a report run on the soil (boundary elements against the reduced soil), minutes long"]
fn soil_probe() {
    let env = |k: &str, d: &str| std::env::var(k).unwrap_or(d.into());
    let case = if env("HST_CASE", "small") == "paper" {
        load("cases/paper-12m.hst")
    } else {
        load("tests/cases/small-bridge.hst")
    };
    let mut case = case;
    if let Some(soil) = case.soil.as_mut() {
        soil.element_size = env("HST_SOIL_L", &soil.element_size.to_string()).parse().unwrap();
        soil.extent = env("HST_SOIL_EXTENT", &soil.extent.to_string()).parse().unwrap();
    }
    let speeds: Vec<f64> = env("HST_SPEEDS", "80")
        .split(',')
        .map(|x| x.trim().parse().unwrap())
        .collect();
    let (a, modes, fit) = modal_setup(&case).unwrap();
    let a_soil = super::super::modal::assemble_case(
        &case,
        crate::bridge::model::Parts {
            soil: true,
            ..Default::default()
        },
    )
    .unwrap();
    let train = crate::train::build(case.train.as_ref().unwrap()).unwrap();
    let mut options = case_options(&case, false).unwrap();
    options.free_vibration = 0.3;
    options.model = match env("HST_MODEL", "multibody").as_str() {
        "force" => VehicleModel::Force,
        "mass" => VehicleModel::Mass,
        _ => VehicleModel::Multibody,
    };
    let profile = (env("HST_UNEVEN", "0") == "1").then(|| Profile::new(case.unevenness.as_ref().unwrap()));
    let t = std::time::Instant::now();
    let couple = || {
        crate::foundation::soil::couple(
            &a_soil.bridge,
            &a_soil.system.dofs,
            case.soil.as_ref().unwrap(),
            options.dt,
        )
        .unwrap()
    };
    let mut coupling = couple();
    println!("soil: {:.1} s, dt {}", t.elapsed().as_secs_f64(), coupling.dt);
    let t = std::time::Instant::now();
    let max_steps: usize = env("HST_STEPS", "3000").parse().unwrap();
    let response = FootingResponse::new(
        &mut coupling,
        &a_soil.bridge.foundations,
        &a_soil.system.dofs,
        crate::foundation::footings::Settings {
            max_steps,
            ..Default::default()
        },
        &|n| {
            if n % 100 == 0 {
                println!("  response step {n}");
            }
        },
    )
    .unwrap();
    println!(
        "footing response: {:.1} s, {} steps, settled {:.2e}, skew {:.2e}",
        t.elapsed().as_secs_f64(),
        response.length(),
        response.settled,
        response.skew
    );
    if env("HST_KDUMP", "0") == "1" {
        let r = response.motions();
        let mut e = response.kernel[0].clone();
        let mut marks = vec![0usize];
        for k in 1..response.length() {
            e = &e + &response.kernel[k];
            if [
                1, 2, 3, 5, 10, 20, 30, 50, 75, 100, 150, 200, 300, 400, 600, 800, 1200, 1600, 2000, 2500, 2999,
            ]
            .contains(&k)
            {
                marks.push(k);
                let row: Vec<String> = (0..r)
                    .map(|i| format!("{:7.3}", e[(i, i)] / response.statics[(i, i)]))
                    .collect();
                println!("E_{k:4}/E_inf: {}", row.join(" "));
            }
        }
        let row: Vec<String> = (0..r).map(|i| format!("{:9.3e}", response.statics[(i, i)])).collect();
        println!("E_inf diag: {}", row.join(" "));
        let row: Vec<String> = (0..r)
            .map(|i| format!("{:7.3}", response.kernel[0][(i, i)] / response.statics[(i, i)]))
            .collect();
        println!("E_0/E_inf: {}", row.join(" "));
        // Transfer function S(ω) = (1.5 − 0.5 z⁻¹) Σ D_k z⁻ᵏ, diagonal, relative to E_∞.
        let dt = response.dt;
        for f in [
            0.5, 1.0, 2.0, 3.0, 4.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, 50.0, 75.0, 100.0, 150.0, 200.0, 300.0, 400.0,
            499.0,
        ] {
            let w = std::f64::consts::TAU * f * dt;
            let row: Vec<String> = (0..r)
                .map(|i| {
                    let (mut re, mut im) = (0.0, 0.0);
                    for (k, d) in response.kernel.iter().enumerate() {
                        re += d[(i, i)] * (w * k as f64).cos();
                        im -= d[(i, i)] * (w * k as f64).sin();
                    }
                    let (er, ei) = (1.5 - 0.5 * w.cos(), 0.5 * w.sin());
                    let (sr, si) = (re * er - im * ei, re * ei + im * er);
                    format!(
                        "{:6.2}{:+6.2}i",
                        sr / response.statics[(i, i)],
                        si / response.statics[(i, i)]
                    )
                })
                .take(6)
                .collect();
            println!("S({f:5.1} Hz)/E_inf: {}", row.join(" "));
        }
    }
    let mut runs: Vec<(String, Vec<Vec<Peaks>>)> = Vec::new();
    let mut run = |p: &Prepared| {
        let t = std::time::Instant::now();
        let peaks: Vec<Vec<Peaks>> = speeds
            .iter()
            .map(|&v| p.run(v, profile.as_ref()).unwrap().peaks)
            .collect();
        println!(
            "{}: {:.2} s per passage",
            p.solver_name(),
            t.elapsed().as_secs_f64() / speeds.len() as f64
        );
        runs.push((p.solver_name(), peaks));
    };
    let cutoffs: Vec<f64> = env("HST_CUTOFFS", "100")
        .split(",")
        .filter(|x| !x.is_empty())
        .map(|x| x.trim().parse().unwrap())
        .collect();
    let mut solvers: Vec<Solver> = cutoffs.iter().map(|&cutoff| Solver::Modal { cutoff }).collect();
    if env("HST_FULL", "1") == "1" {
        solvers.push(Solver::Full);
    }
    for solver in solvers {
        let t = std::time::Instant::now();
        let p = Prepared::new_on_soil(
            &a_soil,
            &modes,
            &fit,
            &train,
            &options,
            SoilModel::Footings(response.clone()),
            solver,
        )
        .unwrap();
        println!("prepare {}: {:.1} s", p.solver_name(), t.elapsed().as_secs_f64());
        if env("HST_STAND", "0") == "1" {
            let r = p.run_steps(0.0, 1500, None).unwrap();
            let u = &r.history.outputs[0][0];
            let d: Vec<f64> = [1usize, 10, 100, 500, 1000, 1499]
                .iter()
                .map(|&k| u[k] - u[0])
                .collect();
            println!("  standing: u0 {:.4e}, drift {d:?}", u[0]);
            let r = p.run_steps(speeds[0], 3000, None).unwrap();
            let a = &r.history.outputs[0][2];
            let first = a.iter().position(|x| x.abs() > 100.0);
            println!(
                "  first |a| > 100 at step {first:?}; a at 100-step marks {:?}",
                (0..a.len()).step_by(200).map(|k| a[k]).collect::<Vec<_>>()
            );
        }
        run(&p);
    }
    if env("HST_BEM", "1") == "1" {
        let p = Prepared::new_on_soil(
            &a_soil,
            &modes,
            &fit,
            &train,
            &options,
            SoilModel::BoundaryElements(coupling),
            Solver::Full,
        )
        .unwrap();
        run(&p);
    }
    run(&Prepared::new(&a, &modes, &fit, &train, &options, Solver::Full).unwrap());
    for (name, peaks) in &runs {
        for (v, p) in speeds.iter().zip(peaks) {
            let show: Vec<String> = p
                .iter()
                .map(|x| {
                    format!(
                        "{:.4} ({:.4}) {:.4e}",
                        x.acceleration_filtered, x.acceleration, x.displacement
                    )
                })
                .collect();
            println!("{v:6.1} m/s  {name}: {}", show.join(" | "));
        }
    }
}

/// Ground receivers in a passage on the soil's boundary elements (`SoilCoupling::set_receivers`,
/// `Structure::ground`): on the small bridge (3 m soil elements, 1 m of free surface) with its
/// one-car train as moving forces on the centreline, two receivers mirrored across the track
/// axis move alike (u_z equal, u_y opposite: the bridge, the track and the loads are symmetric
/// about it) to 1e-5 of the largest motion: the lag integrals are adaptive quadratures to a
/// relative 1e-6 (`bem::marching::default_rule`), which mirrored node pairs meet only to that
/// level (1e-7 is seen, not growing over the record); and a receiver off the mesh is refused.
#[test]
fn ground_receivers_mirrored_across_the_track_move_alike() {
    let text = std::fs::read_to_string(format!("{}/tests/golden/small-soil.hst", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let case = crate::case::load(&format!(
        "{text}\nanalysis passage {{ speeds = [80 m/s]  soil = on }}\n"
    ))
    .unwrap()
    .case;
    let (a, modes, fit) = modal_setup(&case).unwrap();
    let a_soil = super::super::modal::assemble_case(
        &case,
        crate::bridge::model::Parts {
            soil: true,
            ..Default::default()
        },
    )
    .unwrap();
    let train = crate::train::build(case.train.as_ref().unwrap()).unwrap();
    let mut options = case_options(&case, false).unwrap();
    options.free_vibration = 0.02;
    options.model = VehicleModel::Force;
    let soil = case.soil.as_ref().unwrap();
    let mut coupling = crate::foundation::soil::couple(&a_soil.bridge, &a_soil.system.dofs, soil, options.dt).unwrap();
    let x = a_soil.bridge.model_x(-1.0);
    assert_eq!(
        coupling.set_receivers(&[[x, 30.0]]),
        Err(crate::foundation::FoundationError::OffTheMesh { x, y: 30.0 })
    );
    coupling.set_receivers(&[[x, 4.5], [x, -4.5]]).unwrap();
    let p = Prepared::new_on_soil(
        &a_soil,
        &modes,
        &fit,
        &train,
        &options,
        SoilModel::BoundaryElements(coupling),
        Solver::Full,
    )
    .unwrap();
    let _ = a;
    let run = p.run(80.0, None).unwrap();
    let g = &run.history.ground;
    assert_eq!(g.len(), 2);
    assert_eq!(g[0][2].len(), run.history.time.len());
    let largest = g[0][2].iter().fold(0.0f64, |m, u| m.max(u.abs()));
    assert!(largest > 0.0, "the ground moves");
    let apart =
        |k: usize, sign: f64| (g[0][k].iter().zip(&g[1][k])).fold(0.0f64, |m, (a, b)| m.max((a - sign * b).abs()));
    let (uz, uy) = (apart(2, 1.0), apart(1, -1.0));
    assert!(uz <= 1e-5 * largest, "u_z mirrored: {uz:.3e} of {largest:.3e}");
    assert!(uy <= 1e-5 * largest, "u_y mirrored: {uy:.3e} of {largest:.3e}");
}
