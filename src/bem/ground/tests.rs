use super::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn the_step_means_of_each_time_function_are_its_exact_averages() {
    let dt = 0.01;
    assert!((1..5).all(|n| TimeFunction::Step.step_mean(n, dt) == 1.0));
    let pulse = TimeFunction::Pulse { length: 0.025 };
    let means: Vec<f64> = (1..=4).map(|n| pulse.step_mean(n, dt)).collect();
    for (m, want) in means.iter().zip([1.0, 1.0, 0.5, 0.0]) {
        assert!(close(*m, want, 1e-12), "{means:?}");
    }
    // The mean of sin over a step, against the midpoint rule on a fine subdivision.
    let harmonic = TimeFunction::Harmonic { frequency: 7.0 };
    for n in 1..20 {
        let fine = 1000;
        let h = dt / fine as f64;
        let sum: f64 = (0..fine)
            .map(|i| (2.0 * std::f64::consts::PI * 7.0 * ((n - 1) as f64 * dt + (i as f64 + 0.5) * h)).sin())
            .sum::<f64>()
            / fine as f64;
        assert!(close(harmonic.step_mean(n, dt), sum, 1e-6), "step {n}");
    }
    // A triangle 0 → 1 → 0 over 0..0.02 s then held at 0.5 from 0.03 s.
    let table = TimeFunction::Table {
        times: vec![0.0, 0.01, 0.02, 0.03],
        values: vec![0.0, 1.0, 0.0, 0.5],
    };
    for (n, want) in [(1, 0.5), (2, 0.5), (3, 0.25), (4, 0.5), (9, 0.5)] {
        assert!(close(table.step_mean(n, dt), want, 1e-12), "step {n}");
    }
    assert_eq!(table.integral(-1.0), 0.0);
}

/// ∫ Σ_b N_b p_b dΓ over the loaded elements: the load's resultant.
fn resultant(mesh: &SurfaceMesh, pattern: &LoadPattern, component: usize) -> f64 {
    let rule = gauss_legendre(4);
    let mut total = 0.0;
    for (e, nodes) in mesh.elements.iter().enumerate().filter(|(e, _)| pattern.elements[*e]) {
        let coords = mesh.element_coords(e);
        for (&s, &ws) in rule.points().iter().zip(rule.weights()) {
            for (&t, &wt) in rule.points().iter().zip(rule.weights()) {
                let p = surface_point(&coords, s, t);
                let value: f64 = nodes
                    .iter()
                    .zip(p.shape)
                    .map(|(&b, n)| n * pattern.tractions[3 * b + component])
                    .sum();
                total += ws * wt * p.jacobian * value;
            }
        }
    }
    total
}

fn loads() -> Vec<SurfaceLoad> {
    vec![
        SurfaceLoad {
            shape: LoadShape::Patch {
                x: [-0.5, 0.5],
                y: [-0.5, 0.5],
            },
            component: 2,
            force: -1e3,
            time: TimeFunction::Step,
        },
        SurfaceLoad {
            shape: LoadShape::Point([3.0, 1.0]),
            component: 0,
            force: 500.0,
            time: TimeFunction::Harmonic { frequency: 20.0 },
        },
    ]
}

#[test]
fn every_load_carries_its_force_on_its_own_elements_on_either_mesh() {
    for storage in [Storage::Pairs, Storage::Lattice] {
        let mesh = ground_mesh(&loads(), &[[5.0, -2.0]], 1.0, 0.5, storage).unwrap();
        let patterns = load_patterns(&mesh, &loads()).unwrap();
        for (pattern, (load, elements)) in patterns.iter().zip(loads().iter().zip([4, 4])) {
            let r = resultant(&mesh, pattern, load.component);
            assert!(close(r, 1.0, 1e-12), "{storage:?}: resultant {r}");
            assert_eq!(pattern.elements.iter().filter(|l| **l).count(), elements, "{storage:?}");
        }
        // The mesh covers the receiver, with `extent` beyond it.
        assert!(mesh.x_lines.last().unwrap() - 5.0 >= 1.0 - 1e-9);
        assert!(-2.0 - mesh.y_lines[0] >= 1.0 - 1e-9);
        assert!(locate(&mesh, [5.0, -2.0]).is_some() && locate(&mesh, [7.0, 0.0]).is_none());
    }
}

#[test]
fn loads_whose_tractions_would_spill_into_each_other_are_refused() {
    let mut two = loads();
    two[1].shape = LoadShape::Point([1.0, 0.0]);
    let mesh = ground_mesh(&two, &[], 1.0, 0.5, Storage::Pairs).unwrap();
    assert_eq!(
        load_patterns(&mesh, &two),
        Err(GroundError::Touching { first: 0, second: 1 })
    );
    two[1].shape = LoadShape::Point([1.5, 0.0]);
    let mesh = ground_mesh(&two, &[], 1.0, 0.5, Storage::Pairs).unwrap();
    assert!(load_patterns(&mesh, &two).is_ok());
}

#[test]
fn a_receiver_interpolates_its_element_and_reads_a_node_exactly() {
    let mesh = ground_mesh(&loads(), &[], 1.0, 0.5, Storage::Lattice).unwrap();
    let node = mesh.node_at(0.5, 0.25).unwrap();
    let at = locate(&mesh, [0.5, 0.25]).unwrap();
    let index = mesh.elements[at.element].iter().position(|&b| b == node).unwrap();
    for (k, w) in at.weights.iter().enumerate() {
        assert!(
            (w - if k == index { 1.0 } else { 0.0 }).abs() < 1e-12,
            "{:?}",
            at.weights
        );
    }
    // Inside an element: the weights reproduce x and y (the map is affine on a lattice).
    let at = locate(&mesh, [0.31, -0.17]).unwrap();
    for axis in 0..2 {
        let v: f64 = mesh.elements[at.element]
            .iter()
            .zip(at.weights)
            .map(|(&b, w)| w * mesh.nodes[b][axis])
            .sum();
        assert!((v - [0.31, -0.17][axis]).abs() < 1e-12);
    }
}

#[test]
fn the_window_is_the_shortest_path_by_an_edge_at_the_p_wave_speed() {
    let patch = vec![loads().remove(0)];
    let mesh = ground_mesh(&patch, &[], 2.0, 0.5, Storage::Lattice).unwrap();
    let patterns = load_patterns(&mesh, &patch).unwrap();
    // The receiver (0.25, 0.25) sits in the patch's corner element, whose far nodes (0.5, ·) and
    // (·, 0.5) mirror in the edge x = 2.5 (or y = 2.5) to 4.5: 4 m beyond the patch's edge.
    let at = locate(&mesh, [0.25, 0.25]).unwrap();
    assert!(close(window(&mesh, &patterns, &at, 100.0), 4.0 / 100.0, 1e-12));
}

#[test]
fn velocities_of_a_quadratic_are_exact_inside() {
    let dt = 0.1;
    let u: Vec<[f64; 3]> = (0..6).map(|i| [(i as f64 * dt).powi(2), 1.0, -(i as f64)]).collect();
    let v = velocities(&u, dt);
    for (i, vi) in v.iter().enumerate().skip(1).take(4) {
        assert!(close(vi[0], 2.0 * i as f64 * dt, 1e-12) && vi[1] == 0.0 && close(vi[2], -10.0, 1e-12));
    }
    // At rest at t = 0.
    assert_eq!(v[0], [0.0; 3]);
}

/// The two storages march the same ground problem on the same (uniform) mesh to round-off: a
/// vertical patch pulse and a horizontal harmonic point load, three receivers, 30 steps.
#[test]
fn both_storages_march_a_ground_problem_alike() {
    let medium = crate::bem::kernels::PAPER_SOIL;
    let mut two = loads();
    two[0].time = TimeFunction::Pulse { length: 0.004 };
    let receivers = [[1.5, 0.0], [3.0, 1.0], [2.25, -0.75]];
    let mesh = ground_mesh(&two, &receivers, 1.0, 1.0, Storage::Lattice).unwrap();
    let ground = Ground::new(mesh, two, &receivers).unwrap();
    let dt = 0.5 / medium.cp;
    let run = |storage| {
        let mut m = marching(&ground, medium, dt, 2.0, storage, 30).unwrap();
        ground.march(&mut m, 30, &mut |_| {}).displacement
    };
    let (pairs, lattice) = (run(Storage::Pairs), run(Storage::Lattice));
    // Assembling only the lags 12 steps read changes nothing they read: the same numbers.
    let mut short = marching(&ground, medium, dt, 2.0, Storage::Pairs, 12).unwrap();
    let full = marching(&ground, medium, dt, 2.0, Storage::Pairs, usize::MAX).unwrap();
    assert!(short.lag_count() == 12 && full.lag_count() > 12, "{}", full.lag_count());
    let first: Vec<Vec<[f64; 3]>> = pairs.iter().map(|h| h[..13].to_vec()).collect();
    assert_eq!(ground.march(&mut short, 12, &mut |_| {}).displacement, first);
    let scale = pairs.iter().flatten().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!(scale > 0.0);
    let worst = pairs
        .iter()
        .flatten()
        .zip(lattice.iter().flatten())
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0_f64, f64::max);
    assert!(worst <= 1e-11 * scale, "worst {worst:e} of {scale:e}");
}

/// A study, not a check (ignored: it prints a table for a person to read): how much a ground
/// receiver's motion depends on how far the truncated mesh reaches beyond it, for a footing-sized
/// patch (3 m × 7.95 m, the paper's abutment footing) under a vertical harmonic force on the
/// paper's soil, 2 m elements on a lattice, receivers 5, 10 and 20 m from the patch's centre
/// across, marched `HST_SECONDS` (0.6 s) at β = 0.5. Per margin of free surface beyond the
/// farthest receiver (`HST_MARGINS`, m), the RMS of v_z over the last half of the record at each
/// receiver and its difference from the widest margin's.
#[test]
#[ignore = "a study: prints the ground receivers' dependence on the mesh's reach"]
fn ground_receivers_against_the_meshs_reach() {
    let env = |k: &str, d: &str| std::env::var(k).unwrap_or(d.into());
    let medium = crate::bem::kernels::PAPER_SOIL;
    let seconds: f64 = env("HST_SECONDS", "0.6").parse().unwrap();
    let margins: Vec<f64> = env("HST_MARGINS", "1,3,6,10")
        .split(',')
        .map(|x| x.trim().parse().unwrap())
        .collect();
    let size: f64 = env("HST_SIZE", "2").parse().unwrap();
    for frequency in env("HST_FREQUENCIES", "5,10,20")
        .split(',')
        .map(|f| f.trim().parse::<f64>().unwrap())
    {
        let load = SurfaceLoad {
            shape: LoadShape::Patch {
                x: [-1.5, 1.5],
                y: [-3.975, 3.975],
            },
            component: 2,
            force: -100e3,
            time: TimeFunction::Harmonic { frequency },
        };
        let receivers = [[0.0, 5.0], [0.0, 10.0], [0.0, 20.0]];
        let mut rows: Vec<(f64, Vec<f64>, Vec<Vec<f64>>)> = Vec::new();
        for &margin in &margins {
            let mesh = ground_mesh(std::slice::from_ref(&load), &receivers, margin, size, Storage::Lattice).unwrap();
            let nodes = mesh.nodes.len();
            let ground = Ground::new(mesh, vec![load.clone()], &receivers).unwrap();
            let dt = 0.5 * size / medium.cp;
            let steps = (seconds / dt).ceil() as usize;
            let t = std::time::Instant::now();
            let mut m = marching(&ground, medium, dt, 0.0, Storage::Lattice, steps).unwrap();
            let h = ground.march(&mut m, steps, &mut |_| {});
            let vz: Vec<Vec<f64>> = h
                .displacement
                .iter()
                .map(|u| velocities(u, dt).iter().map(|v| v[2]).collect())
                .collect();
            let rms: Vec<f64> = vz
                .iter()
                .map(|v| {
                    let tail = &v[v.len() / 2..];
                    (tail.iter().map(|x| x * x).sum::<f64>() / tail.len() as f64).sqrt()
                })
                .collect();
            println!(
                "{frequency} Hz, margin {margin} m: {nodes} nodes, {steps} steps, {:.1} s; RMS v_z at 5/10/20 m: {:.4e} {:.4e} {:.4e}",
                t.elapsed().as_secs_f64(),
                rms[0],
                rms[1],
                rms[2]
            );
            rows.push((margin, rms, vz));
        }
        let (_, widest, wide) = rows.last().unwrap().clone();
        for (margin, rms, vz) in &rows {
            let differences: Vec<String> = (0..3)
                .map(|k| {
                    let n = vz[k].len().min(wide[k].len());
                    let tail = n / 2..n;
                    let diff =
                        (tail.clone().map(|i| (vz[k][i] - wide[k][i]).powi(2)).sum::<f64>() / tail.len() as f64).sqrt();
                    format!(
                        "{:+.1} % (RMS difference {:.1} %)",
                        100.0 * (rms[k] / widest[k] - 1.0),
                        100.0 * diff / widest[k]
                    )
                })
                .collect();
            println!(
                "  {frequency} Hz, margin {margin} m against the widest: {}",
                differences.join("; ")
            );
        }
    }
}
