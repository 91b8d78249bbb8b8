use super::*;
use crate::bem::element::surface_mesh;
use crate::verify::bem::{lamb_mesh as mesh, lamb_reference as reference, lamb_rule as test_rule, patch_tractions};

const SOIL: Medium = crate::bem::kernels::PAPER_SOIL;

/// The estimate of the stored entries is within 10 % of what the assembly keeps.
#[test]
fn entry_estimate_is_close() {
    for (extent, size) in [(1.0, 1.0), (3.0, 2.0), (2.0, 1.0)] {
        let mesh = surface_mesh(0.0, &[([-0.5, 0.5], [-0.5, 0.5])], &[], extent, size);
        let dt = 0.5 * size / SOIL.cp;
        let lags = assemble_lags(&mesh, &SOIL, dt, &default_rule(), &|_| true);
        let stored: usize = lags.iter().map(|m| 18 * m.columns.len()).sum();
        let estimate = estimated_entries(&mesh, &SOIL, dt);
        let ratio = estimate / stored as f64;
        println!("{extent} {size}: {estimate} against {stored}: {ratio:.3}");
        assert!((0.9..1.1).contains(&ratio), "{estimate} against {stored}");
    }
}

/// Counted over 1500 of the 2255 nodes of the paper's soil at 1 m (every second node), the
/// estimate is within 2 % of the count over every pair (the sample is an even sub-lattice,
/// so the distances' distribution is nearly the same).
#[test]
fn sampled_entry_count_is_close_to_the_full_count() {
    let footprints = [([-1.5, 1.5], [-3.975, 3.975]), ([10.5, 13.5], [-3.975, 3.975])];
    let mesh = surface_mesh(0.0, &footprints, &[], 6.0, 1.0);
    let dt = 0.5 * 1.0 / SOIL.cp;
    let sampled = entries_over_sample(&mesh, &SOIL, dt, 1500);
    let full = entries_over_sample(&mesh, &SOIL, dt, usize::MAX);
    println!("{} nodes: {sampled:.4e} against {full:.4e}", mesh.nodes.len());
    assert!(mesh.nodes.len() > 1500);
    assert!((sampled / full - 1.0).abs() < 0.02, "{sampled} against {full}");
}

/// Report run, not a check (`cargo test --release --lib bem::marching -- --ignored --nocapture
/// explore`): the Lamb mesh's centre, (1, 0) and (2, 0) responses against the reference,
/// with ELEM (element size, m), DEPTH (quadrature halvings), SUB (reference sub-squares, 0 for
/// none), BETA and STEPS from the environment.
#[test]
#[ignore = "a report run on the Lamb mesh, for a person to read"]
fn explore() {
    let env = |k: &str, d: f64| std::env::var(k).map(|s| s.parse().unwrap()).unwrap_or(d);
    let (size, depth, sub, beta, steps) = (
        env("ELEM", 1.0),
        env("DEPTH", 2.0) as usize,
        env("SUB", 4.0) as usize,
        env("BETA", 0.5),
        env("STEPS", 40.0) as usize,
    );
    let mesh = surface_mesh(0.0, &[([-0.5, 0.5], [-0.5, 0.5])], &[], 2.0, size);
    let dt = beta * size / SOIL.cp;
    let start = std::time::Instant::now();
    let mut bem = Marching::with_rule(
        &mesh,
        SOIL,
        dt,
        0.0,
        &AdaptiveRule {
            max_depth: depth,
            ..default_rule()
        },
    );
    eprintln!(
        "nodes {} assembly {:?}, lags {}, entries {}",
        mesh.nodes.len(),
        start.elapsed(),
        bem.lag_count(),
        bem.stored_entries()
    );
    let p = patch_tractions(&mesh, 1.0);
    let obs = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
    let ids: Vec<usize> = obs.iter().map(|o| mesh.node_at(o[0], o[1]).unwrap()).collect();
    for n in 1..=steps {
        let u = bem.step(&p).to_vec();
        let t = n as f64 * dt;
        let mut line = format!("{n:3} t={:.3}ms", t * 1e3);
        for (o, &a) in obs.iter().zip(&ids) {
            let r = if sub > 0 { reference(&mesh, &p, sub, *o, t) } else { 0.0 };
            line += &format!("  {:+.4e} {:+.4e}", -u[3 * a + 2], r);
        }
        eprintln!("{line}");
    }
}

/// A centred patch load on a symmetric mesh gives u_z even in x, in y and under x ↔ y, u_x
/// odd in x (to round-off of the LU solve: 1e-9 of the peak).
#[test]
fn centred_load_is_symmetric() {
    let mesh = mesh(1.5);
    let dt = 0.5 / SOIL.cp;
    let mut bem = Marching::with_rule(&mesh, SOIL, dt, 0.0, &test_rule());
    let p = patch_tractions(&mesh, 1.0);
    for _ in 0..12 {
        let u = bem.step(&p).to_vec();
        let peak = (0..mesh.nodes.len()).map(|a| u[3 * a + 2].abs()).fold(0.0, f64::max);
        for (a, x) in mesh.nodes.iter().enumerate() {
            let mirror_x = mesh.node_at(-x[0], x[1]).unwrap();
            let mirror_y = mesh.node_at(x[0], -x[1]).unwrap();
            let swap = mesh.node_at(x[1], x[0]).unwrap();
            let tol = 1e-9 * peak;
            assert!((u[3 * a + 2] - u[3 * mirror_x + 2]).abs() < tol);
            assert!((u[3 * a + 2] - u[3 * mirror_y + 2]).abs() < tol);
            assert!((u[3 * a + 2] - u[3 * swap + 2]).abs() < tol);
            assert!((u[3 * a] + u[3 * mirror_x]).abs() < tol);
            assert!((u[3 * a] - u[3 * swap + 1]).abs() < tol);
        }
    }
}

/// Runs `steps` steps of the patch step load on `mesh` at β and returns (the largest |u_z| at
/// the centre over the first half, over the second half, the last value).
fn bounded_run(mesh: &SurfaceMesh, beta: f64, steps: usize) -> (f64, f64, f64) {
    let dt = beta / SOIL.cp;
    let mut bem = Marching::with_rule(mesh, SOIL, dt, 0.0, &test_rule());
    let p = patch_tractions(mesh, 1.0);
    let centre = mesh.node_at(0.0, 0.0).unwrap();
    let (mut first, mut second, mut last) = (0.0_f64, 0.0_f64, 0.0);
    for n in 1..=steps {
        let u = bem.step(&p);
        last = -u[3 * centre + 2];
        assert!(last.is_finite());
        if n <= steps / 2 {
            first = first.max(last.abs());
        } else {
            second = second.max(last.abs());
        }
    }
    (first, second, last)
}

/// β sweep (references.md §5: 0.3-0.7 usual, Marrero & Domínguez 2003): 200 steps of a
/// step load on a 3 m × 3 m mesh; no late-time growth: the largest |u_z| over steps 101-200
/// is not above that over steps 1-100 (a growing mode would dominate the second half), and
/// the last value is within 10 % of the first half's peak (it settles near static). By hand on
/// the 5 m × 5 m Lamb mesh (`explore`, release): β = 0.1, 1.0 and 1.5 over 1000 steps and 0.2-0.7
/// over 200 settle to the same 1.6462 nm/Pa at the centre, with no growth in any 200-step block.
#[test]
fn beta_sweep_stays_bounded() {
    let mesh = mesh(1.5);
    for beta in [0.3, 0.5, 0.7, 1.0] {
        let (first, second, last) = bounded_run(&mesh, beta, 200);
        eprintln!("β = {beta}: peak 1-100 {first:.4e}, peak 101-200 {second:.4e}, last {last:.4e}");
        assert!(second <= first * 1.0001, "β = {beta}: late growth {first} → {second}");
        assert!(
            (last - first).abs() < 0.1 * first,
            "β = {beta}: last {last}, peak {first}"
        );
    }
}

/// The damping factor of Eq. 1: 1 at lag 0, exp(−2πα qΔt) after.
#[test]
fn damping_factor_of_eq_1() {
    let mesh = mesh(1.5);
    let dt = 1.0 / SOIL.cp;
    let bem = Marching::with_rule(&mesh, SOIL, dt, 5.0, &test_rule());
    assert_eq!(bem.damping[0], 1.0);
    let q = bem.lag_count() - 1;
    assert!((bem.damping[q] - (-2.0 * std::f64::consts::PI * 5.0 * q as f64 * dt).exp()).abs() < 1e-15);
}

/// The principal value of the strongly singular Kelvin traction (module docs). With C_sΔt
/// above the mesh diameter every kernel is Kelvin's at lag 0, so Σ_b H⁰_ab = PV ∫_mesh P dΓ
/// (Σ_b N_b = 1). On the flat mesh [−L, L]² only the odd term survives:
/// ∫ P_xz dΓ = −(1 − 2ν)/(8π(1 − ν))·I_x, I_x = PV ∫∫ (x − x₀)/r³ dA
/// = S(L + x₀) − S(L − x₀), S(a) = asinh((L − y₀)/a) + asinh((L + y₀)/a) (x-integration
/// first; the strip and disc exclusions agree for an odd kernel), and P_zx = −P_xz. Checked at
/// interior nodes of every kind (corner, mid-side, centre of an element, between elements of
/// 0.75 m and 1 m), where the ln ε terms of the elements around must cancel. Tolerance 1e-6
/// of 4c (|I_x| ≲ 4 here): Gauss quadrature of smooth integrands only.
///
/// Regression: geometry keys quantised relative to each element's own size made a 1 m and a
/// 0.75 m element with the source at the same parent node share integrals; the nodes of the
/// 1 m element then had ∫P_xz off by a factor 4.7.
#[test]
fn kelvin_principal_value_matches_closed_form() {
    let half = 2.0;
    let mesh = mesh(half);
    let dt = 8.0 / SOIL.cs;
    let bem = Marching::with_rule(&mesh, SOIL, dt, 0.0, &test_rule());
    assert_eq!(bem.lag_count(), 1);
    let nu = SOIL.poisson();
    let c = (1.0 - 2.0 * nu) / (8.0 * std::f64::consts::PI * (1.0 - nu));
    let s = |a: f64, y0: f64| ((half - y0) / a).asinh() + ((half + y0) / a).asinh();
    let lag = bem.lag(0).expect("the pairs' lag 0");
    // Lines ±2, ±1.625, ±1.25, ±0.875, ±0.5, 0: the patch element is 1 m, the ring 0.75 m.
    let points = [
        [0.0, 0.0],
        [0.5, 0.0],
        [0.5, 0.5],
        [0.0, -0.5],
        [-1.25, 0.5],
        [-0.875, -1.25],
        [1.625, -0.875],
        [0.875, 0.0],
    ];
    for point in points {
        let a = mesh.node_at(point[0], point[1]).unwrap();
        let mut sum = [0.0; 9];
        for j in lag.row(a) {
            for (total, v) in sum.iter_mut().zip(&lag.h[j]) {
                *total += v;
            }
        }
        let (x0, y0) = (point[0], point[1]);
        let i_x = s(half + x0, y0) - s(half - x0, y0);
        let i_y = s(half + y0, x0) - s(half - y0, x0);
        let expected = [0.0, 0.0, c * i_x, 0.0, 0.0, c * i_y, -c * i_x, -c * i_y, 0.0];
        for k in 0..9 {
            assert!(
                (sum[k] - expected[k]).abs() < 1e-6 * 4.0 * c,
                "node {point:?}, entry {k}: {} vs {}",
                sum[k],
                expected[k]
            );
        }
    }
}
