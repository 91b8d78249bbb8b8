use super::*;
use crate::bem::element::{lattice_mesh, surface_mesh};
use crate::bem::marching::{LagMatrix, assemble_lags, default_rule, history_columns_into, history_into};

const SOIL: Medium = crate::bem::kernels::PAPER_SOIL;

/// The paper's footprints (3 m × 7.95 m, centres 12 m apart) on a lattice of at most 2 m: 1.5 m
/// along x (it divides 3 m and the 9 m between them), 7.95/4 m across, 6 m of free surface rounded
/// up to whole elements; every footprint edge is a node line and every element is hx × hy.
#[test]
fn the_paper_footprints_make_a_lattice() {
    let footprints = [([-1.5, 1.5], [-3.975, 3.975]), ([10.5, 13.5], [-3.975, 3.975])];
    let mesh = lattice_mesh(0.0, &footprints, 6.0, 2.0).unwrap();
    let lattice = Lattice::of(&mesh).unwrap();
    assert!((lattice.hx - 1.5).abs() < 1e-12, "{lattice:?}");
    assert!((lattice.hy - 7.95 / 4.0).abs() < 1e-12, "{lattice:?}");
    // x: 4 + 2 + 6 + 2 + 4 elements; y: 3 + 4 + 3 (6 m is 3.02 elements of 1.9875 m).
    assert_eq!((lattice.ex, lattice.ey), (18, 10));
    for (xr, yr) in footprints {
        for x in xr {
            for y in yr {
                assert!(mesh.node_at(x, y).is_some(), "({x}, {y})");
            }
        }
    }
    let on_footprints = mesh.footprint.iter().filter(|f| f.is_some()).count();
    assert_eq!(on_footprints, 2 * 2 * 4);
}

/// Footprint edges no lattice of at least a quarter of the element size fits are refused, with
/// the axis and the edges.
#[test]
fn incommensurate_footprints_have_no_lattice() {
    let footprints = [
        ([0.0, 1.0], [0.0, 1.0]),
        ([1.0 + std::f64::consts::PI, 2.0 + std::f64::consts::PI], [0.0, 1.0]),
    ];
    let refusal = lattice_mesh(0.0, &footprints, 1.0, 1.0).unwrap_err();
    assert_eq!(refusal.axis, 0);
    assert_eq!(refusal.edges.len(), 4);
    assert!(refusal.to_string().contains("along x"), "{refusal}");
    // The general mesh takes them.
    let mesh = surface_mesh(0.0, &footprints, &[], 1.0, 1.0);
    assert!(Lattice::of(&mesh).is_none());
}

/// A general mesh that happens to be uniform is a lattice too.
#[test]
fn a_uniform_surface_mesh_is_a_lattice() {
    let mesh = surface_mesh(0.0, &[([-0.5, 0.5], [-0.5, 0.5])], &[], 1.0, 1.0);
    let lattice = Lattice::of(&mesh).unwrap();
    assert_eq!((lattice.ex, lattice.ey), (3, 3));
    let graded = surface_mesh(0.0, &[([-0.5, 0.5], [-0.75, 0.75])], &[], 1.0, 1.0);
    assert!(Lattice::of(&graded).is_none());
}

/// A small lattice with two footprints of different sizes (so no symmetry hides a wrong
/// offset): 6 × 4 elements of 1 m × 0.75 m.
fn small_mesh() -> SurfaceMesh {
    lattice_mesh(0.0, &[([0.0, 1.0], [0.0, 0.75]), ([2.0, 4.0], [0.75, 1.5])], 0.5, 1.0).unwrap()
}

/// The nodal blocks of every lag, summed from the lattice's element entries, per (row, column).
fn nodal(lags: &LatticeLags, nodes: usize, q: usize) -> Vec<std::collections::BTreeMap<usize, (Block, Block)>> {
    (0..nodes)
        .map(|a| {
            let mut row = std::collections::BTreeMap::new();
            lags.visit_row(q, a, &mut |b, g, h| {
                let entry = row.entry(b).or_insert(([0.0; 9], [0.0; 9]));
                for j in 0..9 {
                    if let Some(g) = g {
                        entry.0[j] += g[j];
                    }
                    entry.1[j] += h[j];
                }
            });
            row
        })
        .collect()
}

fn largest(lags: &[LagMatrix]) -> (f64, f64) {
    let g = lags
        .iter()
        .flat_map(|m| m.g.iter().flatten())
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let h = lags
        .iter()
        .flat_map(|m| m.h.iter().flatten())
        .fold(0.0f64, |a, v| a.max(v.abs()));
    (g, h)
}

/// Every nodal block from the lattice is the per-pair assembly's to round-off (both integrate
/// the same pairs with the same rule; only the order of the sums over elements differs), with the
/// free surface's G left out alike, and the lattice keeps the same lags.
#[test]
fn lattice_blocks_are_the_pairs_blocks() {
    let mesh = small_mesh();
    let dt = 0.5 * 0.75 / SOIL.cp;
    let loaded = |e: usize| mesh.footprint[e].is_some();
    let pairs = assemble_lags(&mesh, &SOIL, dt, &default_rule(), &loaded);
    let lattice = LatticeLags::assemble(&mesh, &SOIL, dt, &default_rule(), &loaded).unwrap();
    assert_eq!(lattice.lag_count(), pairs.len());
    let (gmax, hmax) = largest(&pairs);
    let nodes = mesh.nodes.len();
    let mut worst: f64 = 0.0;
    for (q, m) in pairs.iter().enumerate() {
        let from_lattice = nodal(&lattice, nodes, q);
        for a in 0..nodes {
            let mut seen = 0;
            for j in m.row(a) {
                let b = m.columns[j];
                let (g, h) = from_lattice[a].get(&b).copied().unwrap_or(([0.0; 9], [0.0; 9]));
                for i in 0..9 {
                    worst = worst.max((g[i] - m.g[j][i]).abs() / gmax);
                    worst = worst.max((h[i] - m.h[j][i]).abs() / hmax);
                }
                seen += 1;
            }
            // Blocks the pairs leave out are zero on the lattice too.
            for (b, (g, h)) in &from_lattice[a] {
                if !m.columns[m.row(a)].contains(b) {
                    assert!(g.iter().chain(h).all(|&v| v == 0.0), "lag {q}, ({a}, {b})");
                }
            }
            assert!(seen <= from_lattice[a].len());
        }
    }
    println!("largest difference {worst:.2e} of the largest block");
    assert!(worst < 1e-13, "{worst:.3e}");
}

/// Random histories through both storages: the history sums of several steps, one column and
/// three at once, agree to round-off.
#[test]
fn lattice_history_is_the_pairs_history() {
    let mesh = small_mesh();
    let dt = 0.5 * 0.75 / SOIL.cp;
    let loaded = |e: usize| mesh.footprint[e].is_some();
    let pairs = assemble_lags(&mesh, &SOIL, dt, &default_rule(), &loaded);
    let lattice = LatticeLags::assemble(&mesh, &SOIL, dt, &default_rule(), &loaded).unwrap();
    let ring = pairs.len();
    let dofs = 3 * mesh.nodes.len();
    let damping = crate::bem::marching::damping_factors(ring, 3.0, dt);
    let mut seed = 12345u64;
    let mut random = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for columns in [1usize, 3] {
        let width = dofs * columns;
        let u: Vec<f64> = (0..ring * width).map(|_| 1e-3 * random()).collect();
        let p: Vec<f64> = (0..ring * width).map(|_| 1e4 * random()).collect();
        let carries = vec![true; mesh.nodes.len()];
        for (n, first) in [(1, 0), (3, 1), (ring, 0), (ring + 5, 1)] {
            let mut a = vec![0.0; width];
            let mut b = vec![0.0; width];
            if columns == 1 {
                history_into(&pairs, &damping, [&u, &p], n, first, &mut a);
                lattice.history_into(&damping, [&u, &p], n, first, &mut b);
            } else {
                history_columns_into(&pairs, &damping, [&u, &p], n, first, columns, &carries, &mut a);
                lattice.history_columns_into(&damping, [&u, &p], n, first, columns, &mut b);
            }
            let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let diff = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            println!("{columns} columns, step {n} from lag {first}: {:.2e}", diff / scale);
            assert!(scale > 0.0 && diff < 1e-12 * scale, "{diff:.3e} of {scale:.3e}");
        }
    }
}

/// The table grows with the mesh: on 12 × 12 elements it holds a fraction of the per-pair
/// storage, and the fraction falls as the mesh grows.
#[test]
#[ignore = "a report run (assembles a 12 × 12 lattice twice), for a person to read"]
fn lattice_storage_against_pairs() {
    for extent in [1.0, 3.0] {
        let mesh = lattice_mesh(0.0, &[([0.0, 1.0], [0.0, 1.0])], extent, 1.0).unwrap();
        let dt = 0.5 / SOIL.cp;
        let pairs = assemble_lags(&mesh, &SOIL, dt, &default_rule(), &|_| true);
        let lattice = LatticeLags::assemble(&mesh, &SOIL, dt, &default_rule(), &|_| true).unwrap();
        let stored: usize = pairs.iter().map(|m| 18 * m.columns.len()).sum();
        println!(
            "{} nodes: pairs {stored}, lattice {} ({:.3})",
            mesh.nodes.len(),
            lattice.stored_entries(),
            lattice.stored_entries() as f64 / stored as f64
        );
    }
}

/// The condensed soil on either storage: the step's S, a rigid settlement marched 60 steps
/// (every history sum, the solve, the exchange), the static limit S_∞ and the batched step
/// response agree to round-off.
#[test]
fn an_interface_on_the_lattice_is_the_pairs_interface() {
    use crate::bem::coupling::{Interface, Storage, rigid_vertical_history};
    let mesh = small_mesh();
    let dt = 0.5 * 0.75 / SOIL.cp;
    let mut pairs = Interface::with_storage(&mesh, SOIL, dt, 2.0, Storage::Pairs).unwrap();
    let mut lattice = Interface::with_storage(&mesh, SOIL, dt, 2.0, Storage::Lattice).unwrap();
    assert_eq!(lattice.storage(), Storage::Lattice);
    let close = |a: faer::MatRef<f64>, b: faer::MatRef<f64>, what: &str| {
        let scale = (0..a.nrows())
            .flat_map(|r| (0..a.ncols()).map(move |c| (r, c)))
            .fold(0.0f64, |m, (r, c)| m.max(a[(r, c)].abs()));
        let diff = (0..a.nrows())
            .flat_map(|r| (0..a.ncols()).map(move |c| (r, c)))
            .fold(0.0f64, |m, (r, c)| m.max((a[(r, c)] - b[(r, c)]).abs()));
        println!("{what}: {:.2e}", diff / scale);
        assert!(diff < 1e-11 * scale, "{what}: {diff:.3e} of {scale:.3e}");
    };
    close(pairs.stiffness(), lattice.stiffness(), "S");
    close(
        pairs.static_limit().stiffness.as_ref(),
        lattice.static_limit().stiffness.as_ref(),
        "S_inf",
    );
    let a = rigid_vertical_history(&mut pairs, 10, 60);
    let b = rigid_vertical_history(&mut lattice, 10, 60);
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    println!("settlement: {:.2e}", diff / scale);
    assert!(diff < 1e-11 * scale, "{diff:.3e} of {scale:.3e}");
    let nf = pairs.footprint_nodes().len();
    let mut shapes = faer::Mat::<f64>::zeros(3 * nf, 2);
    for k in 0..nf {
        shapes[(3 * k, 0)] = 1.0;
        shapes[(3 * k + 1, 1)] = 1.0;
    }
    let fresh = |s: &Interface| s.at_rest().step_response(shapes.as_ref(), 30, &mut |_| false);
    let (ea, eb) = (fresh(&pairs), fresh(&lattice));
    for (x, y) in ea.iter().zip(&eb) {
        close(x.as_ref(), y.as_ref(), "step response");
    }
}

/// The estimate of the stored numbers is within 10 % of what the assembly keeps.
#[test]
fn lattice_entry_estimate_is_close() {
    let mesh = small_mesh();
    for beta in [0.5, 0.25] {
        let dt = beta * 0.75 / SOIL.cp;
        let lattice = LatticeLags::assemble(&mesh, &SOIL, dt, &default_rule(), &|_| true).unwrap();
        let estimate = estimated_entries(&mesh, &SOIL, dt).unwrap();
        let ratio = estimate / lattice.stored_entries() as f64;
        println!("β {beta}: {estimate} against {}: {ratio:.3}", lattice.stored_entries());
        assert!((0.9..1.1).contains(&ratio), "{ratio}");
    }
}

/// Report run: the lattice's estimated storage and mixed system for the paper's footprints at
/// 2, 1 and 0.5 m (`cargo test --release --lib lattice_sizes -- --ignored --nocapture`).
#[test]
#[ignore = "a report run, for a person to read"]
fn lattice_sizes() {
    let footprints = [([-1.5, 1.5], [-3.975, 3.975]), ([10.5, 13.5], [-3.975, 3.975])];
    for size in [2.0, 1.0, 0.5] {
        let mesh = lattice_mesh(0.0, &footprints, 6.0, size).unwrap();
        let lattice = Lattice::of(&mesh).unwrap();
        let dt = 0.5 * lattice.hx.min(lattice.hy) / SOIL.cp;
        let entries = estimated_entries(&mesh, &SOIL, dt).unwrap();
        let pairs = crate::bem::marching::estimated_entries(&mesh, &SOIL, dt);
        let dofs = 3.0 * mesh.nodes.len() as f64;
        println!(
            "{size} m: {:?}, {} nodes, lattice {:.3} GB, pairs {:.3} GB, dense system {:.3} GB",
            lattice,
            mesh.nodes.len(),
            8.0 * entries / 1e9,
            8.0 * pairs / 1e9,
            8.0 * dofs * dofs / 1e9
        );
    }
}

/// The FFT's history sum is the direct lattice sum to round-off on random histories, from lag
/// 0 (the marching's) and from lag 1 (the coupling's), with the transforms kept between steps.
#[test]
fn spectral_history_is_the_direct_history() {
    let mesh = small_mesh();
    let dt = 0.5 * 0.75 / SOIL.cp;
    let loaded = |e: usize| mesh.footprint[e].is_some();
    let lattice = LatticeLags::assemble(&mesh, &SOIL, dt, &default_rule(), &loaded).unwrap();
    let spectral = SpectralKernels::new(&lattice);
    let ring = lattice.lag_count();
    let dofs = 3 * mesh.nodes.len();
    let damping = crate::bem::marching::damping_factors(ring, 3.0, dt);
    let mut seed = 99u64;
    let mut random = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let u: Vec<f64> = (0..ring * dofs).map(|_| 1e-3 * random()).collect();
    let p: Vec<f64> = (0..ring * dofs).map(|_| 1e4 * random()).collect();
    let mut state = spectral.history(1);
    for (n, first) in [(1, 0), (3, 1), (ring, 0), (ring, 1), (ring + 5, 1)] {
        let mut a = vec![0.0; dofs];
        let mut b = vec![0.0; dofs];
        lattice.history_into(&damping, [&u, &p], n, first, &mut a);
        spectral.history_into(&mut state, &damping, [&u, &p], n, first, &mut b);
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        println!("step {n} from lag {first}: {:.2e}", diff / scale);
        assert!(scale > 0.0 && diff < 1e-12 * scale, "{diff:.3e} of {scale:.3e}");
    }
}

/// Report run: where a coupled step's time goes on the paper's soil at 2 m on the lattice
/// (`cargo test --release --lib step_parts -- --ignored --nocapture`).
#[test]
#[ignore = "a report run (assembles the paper's soil), for a person to read"]
fn step_parts() {
    use crate::bem::coupling::{Interface, Storage};
    let footprints = [([-1.5, 1.5], [-3.975, 3.975]), ([10.5, 13.5], [-3.975, 3.975])];
    let mesh = lattice_mesh(0.0, &footprints, 6.0, 2.0).unwrap();
    let dt = 0.5 * 2.0 / SOIL.cp;
    let mut soil = Interface::with_storage(&mesh, SOIL, dt, 0.0, Storage::Lattice).unwrap();
    let nf = soil.footprint_nodes().len();
    let mut u = vec![0.0; 3 * nf];
    for k in 0..nf {
        u[3 * k + 2] = -1e-3;
    }
    for _ in 0..soil.lag_count() {
        soil.history_force();
        soil.advance(&u);
    }
    let (mut history, mut advance) = (0.0, 0.0);
    for _ in 0..200 {
        let t = std::time::Instant::now();
        soil.history_force();
        history += t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        soil.advance(&u);
        advance += t.elapsed().as_secs_f64();
    }
    println!(
        "history force {:.2} ms, advance {:.2} ms a step",
        5.0 * history,
        5.0 * advance
    );
}

/// The estimate of the FFT's kernels and one marching's transforms is within 10 % of what
/// they hold.
#[test]
fn spectral_entry_estimate_is_close() {
    let mesh = small_mesh();
    let dt = 0.5 * 0.75 / SOIL.cp;
    let lattice = LatticeLags::assemble(&mesh, &SOIL, dt, &default_rule(), &|e| mesh.footprint[e].is_some()).unwrap();
    let spectral = SpectralKernels::new(&lattice);
    let held = (spectral.stored_entries() + spectral.history_entries(1)) as f64;
    let estimate = spectral_entries(&mesh, &SOIL, dt, 1.0).unwrap();
    println!("{estimate} against {held}: {:.3}", estimate / held);
    assert!((0.9..1.1).contains(&(estimate / held)), "{estimate} against {held}");
}

/// Report run: the paper's soil at 1 m on the lattice, the interface, its static limit and a
/// few steps of a 12-column step response, for the peak memory
/// (`/usr/bin/time -v cargo test --release --lib paper_lattice_1m -- --ignored --nocapture`).
#[test]
#[ignore = "a report run (minutes, gigabytes), for a person to read"]
fn paper_lattice_1m() {
    use crate::bem::coupling::{Interface, Storage};
    let footprints = [([-1.5, 1.5], [-3.975, 3.975]), ([10.5, 13.5], [-3.975, 3.975])];
    let mesh = lattice_mesh(0.0, &footprints, 6.0, 1.0).unwrap();
    let dt = 0.5 / SOIL.cp;
    let peak = || {
        let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
        status
            .lines()
            .find(|l| l.starts_with("VmHWM"))
            .unwrap_or("VmHWM: ?")
            .to_string()
    };
    let soil = Interface::with_storage(&mesh, SOIL, dt, 0.0, Storage::Lattice).unwrap();
    println!(
        "{} lags, {:.2} GB stored; peak so far {}",
        soil.lag_count(),
        8.0 * soil.stored_entries() as f64 / 1e9,
        peak()
    );
    let limit = soil.static_limit();
    println!(
        "static limit: {} × {}; peak so far {}",
        limit.stiffness.nrows(),
        limit.stiffness.ncols(),
        peak()
    );
    let nf = soil.footprint_nodes().len();
    let shapes = faer::Mat::<f64>::from_fn(3 * nf, 12, |d, c| if d % 3 == c % 3 { 1.0 } else { 0.0 });
    let e = soil.step_response(shapes.as_ref(), 5, &mut |_| false);
    println!("step response: {} steps; peak so far {}", e.len(), peak());
}
