use super::*;
use nalgebra::{DMatrix, DVector};

fn unit_cube() -> [[f64; 3]; 8] {
    NODE_NATURAL.map(|p| [0.5 * (p[0] + 1.0), 0.5 * (p[1] + 1.0), 0.5 * (p[2] + 1.0)])
}

/// A general distorted (non-parallelepiped, warped faces) hexahedron.
fn distorted() -> [[f64; 3]; 8] {
    [
        [0.0, 0.0, 0.0],
        [2.1, 0.2, -0.1],
        [2.4, 1.7, 0.3],
        [-0.2, 1.3, 0.1],
        [0.3, -0.1, 1.2],
        [1.8, 0.1, 0.9],
        [2.2, 1.9, 1.6],
        [0.1, 1.5, 1.1],
    ]
}

fn to_dmatrix(a: &[[f64; 24]; 24]) -> DMatrix<f64> {
    DMatrix::from_fn(24, 24, |i, j| a[i][j])
}

fn max_abs(a: &[[f64; 24]; 24]) -> f64 {
    a.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()))
}

fn assert_symmetric(a: &[[f64; 24]; 24]) {
    let s = max_abs(a);
    for i in 0..24 {
        for j in 0..24 {
            assert!((a[i][j] - a[j][i]).abs() <= 1e-12 * s, "asymmetric at {i},{j}");
        }
    }
}

fn zero_eigenvalues(a: &[[f64; 24]; 24]) -> (usize, f64, f64) {
    let e = to_dmatrix(a).symmetric_eigen().eigenvalues;
    let emax = e.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let emin = e.iter().fold(f64::INFINITY, |m, &v| m.min(v));
    let nz = e.iter().filter(|v| v.abs() < 1e-10 * emax).count();
    // smallest non-zero eigenvalue, relative
    let smallest_pos = e
        .iter()
        .filter(|v| v.abs() >= 1e-10 * emax)
        .fold(f64::INFINITY, |m, &v| m.min(v));
    (nz, emin / emax, smallest_pos / emax)
}

/// Reference: the K of an element must be symmetric and PSD with a 6-dimensional null
/// space (rigid-body modes); M symmetric positive definite (Bathe, FE Procedures, §4.2).
#[test]
fn symmetry_and_rigid_body_eigenvalues() {
    for (name, c) in [("cube", unit_cube()), ("distorted", distorted())] {
        for (kind, k) in [
            ("incompatible", stiffness(&c, 210e9, 0.3).unwrap()),
            ("trilinear", stiffness_trilinear(&c, 210e9, 0.3).unwrap()),
        ] {
            assert_symmetric(&k);
            let (nz, rel_min, rel_pos) = zero_eigenvalues(&k);
            println!(
                "{name} {kind}: zero eigenvalues = {nz}, min/max = {rel_min:e}, smallest nonzero/max = {rel_pos:e}"
            );
            assert_eq!(nz, 6, "{name} {kind}");
            assert!(rel_min > -1e-12, "{name} {kind} not PSD");
            assert!(rel_pos > 1e-6, "{name} {kind}: spurious near-zero mode");
        }
        let m = mass(&c, 7850.0).unwrap();
        assert_symmetric(&m);
        let e = to_dmatrix(&m).symmetric_eigen().eigenvalues;
        assert!(e.iter().all(|&v| v > 0.0), "{name}: M not positive definite");
    }
}

/// Reference: Σᵢⱼ M_ij over one direction = ∫ρ (ΣNᵢ)(ΣNⱼ) dV = ρV (partition of unity).
/// Volumes: parallelepiped |a·(b×c)|; frustum of a square pyramid h/3 (A₁ + A₂ + √(A₁A₂)).
#[test]
fn mass_and_volume() {
    for c in [unit_cube(), distorted()] {
        let rho = 2500.0;
        let m = mass(&c, rho).unwrap();
        let v = volume(&c);
        for comp in 0..3 {
            let mut s = 0.0;
            for i in 0..8 {
                for j in 0..8 {
                    s += m[3 * i + comp][3 * j + comp];
                }
            }
            assert!((s - rho * v).abs() <= 1e-12 * rho * v, "total mass {s} vs {}", rho * v);
        }
        // no coupling between components
        assert_eq!(m[0][1], 0.0);
    }
    // parallelepiped o + s₁a + s₂b + s₃c
    let (o, a, b, cc) = ([0.3, -0.2, 1.0], [2.0, 0.3, 0.1], [0.5, 1.5, -0.2], [0.2, 0.4, 0.9]);
    let pp = NODE_NATURAL.map(|p| {
        let s = [0.5 * (p[0] + 1.0), 0.5 * (p[1] + 1.0), 0.5 * (p[2] + 1.0)];
        [0, 1, 2].map(|d| o[d] + s[0] * a[d] + s[1] * b[d] + s[2] * cc[d])
    });
    let cross = [
        b[1] * cc[2] - b[2] * cc[1],
        b[2] * cc[0] - b[0] * cc[2],
        b[0] * cc[1] - b[1] * cc[0],
    ];
    let exact = (a[0] * cross[0] + a[1] * cross[1] + a[2] * cross[2]).abs();
    let v = volume(&pp);
    println!("parallelepiped volume {v} exact {exact}");
    assert!((v - exact).abs() < 1e-13 * exact);
    // frustum: bottom square side 2 centred at origin, top side 1, height h
    let h = 1.7;
    let fr = NODE_NATURAL.map(|p| {
        let half = if p[2] < 0.0 { 1.0 } else { 0.5 };
        [p[0] * half, p[1] * half, if p[2] < 0.0 { 0.0 } else { h }]
    });
    let exact = h / 3.0 * (4.0 + 1.0 + 2.0);
    let v = volume(&fr);
    println!("frustum volume {v} exact {exact}");
    assert!((v - exact).abs() < 1e-13 * exact);
}

/// The block formula λghᵀ + μhgᵀ + μ(g·h)I must equal BᵀDB with `elasticity` (trilinear
/// part) — ties the cheap implementation to the textbook one.
#[test]
fn block_formula_matches_btdb() {
    let c = distorted();
    let (e, nu) = (30e9, 0.2);
    let d = elasticity(e, nu);
    let k = stiffness_trilinear(&c, e, nu).unwrap();
    let mut kr = [[0.0; 24]; 24];
    for g in 0..8 {
        let dn = shape_derivs(gauss_point(g));
        let j = jacobian(&c, &dn);
        let det = det3(&j);
        let ji = inv3(&j, det);
        let mut b = [[0.0; 24]; 6];
        for i in 0..8 {
            let gr = mat_vec(&ji, &dn[i]);
            for comp in 0..3 {
                let mut unit = [0.0; 3];
                unit[comp] = 1.0;
                let mut eps = [0.0; 6];
                add_strain(&mut eps, &gr, &unit);
                for r in 0..6 {
                    b[r][3 * i + comp] = eps[r];
                }
            }
        }
        for p in 0..24 {
            for q in 0..24 {
                let mut s = 0.0;
                for r in 0..6 {
                    for t in 0..6 {
                        s += b[r][p] * d[r][t] * b[t][q];
                    }
                }
                kr[p][q] += s * det;
            }
        }
    }
    let s = max_abs(&k);
    for p in 0..24 {
        for q in 0..24 {
            assert!((k[p][q] - kr[p][q]).abs() < 1e-13 * s);
        }
    }
}

/// MacNeal & Harder (1985), "A proposed standard set of problems to test finite element
/// accuracy", Fin. Elem. Anal. Des. 1, 3–20: unit cube patch of 7 distorted hexahedra;
/// the inner node coordinates are those of the paper.
fn macneal_harder_patch() -> (Vec<[f64; 3]>, Vec<[usize; 8]>) {
    let mut x: Vec<[f64; 3]> = unit_cube().to_vec(); // nodes 0–7: outer corners
    x.extend_from_slice(&[
        [0.249, 0.342, 0.192],
        [0.826, 0.288, 0.288],
        [0.850, 0.649, 0.263],
        [0.273, 0.750, 0.230],
        [0.320, 0.186, 0.643],
        [0.677, 0.305, 0.683],
        [0.788, 0.693, 0.644],
        [0.165, 0.745, 0.702],
    ]); // nodes 8–15: inner, same corner correspondence
    let (o, i) = (|k: usize| k, |k: usize| k + 8);
    let elems = vec![
        [i(0), i(1), i(2), i(3), i(4), i(5), i(6), i(7)], // centre
        [o(0), o(1), o(2), o(3), i(0), i(1), i(2), i(3)], // z = 0
        [i(4), i(5), i(6), i(7), o(4), o(5), o(6), o(7)], // z = 1
        [o(0), o(1), i(1), i(0), o(4), o(5), i(5), i(4)], // y = 0
        [i(3), i(2), o(2), o(3), i(7), i(6), o(6), o(7)], // y = 1
        [o(0), i(0), i(3), o(3), o(4), i(4), i(7), o(7)], // x = 0
        [i(1), o(1), o(2), i(2), i(5), o(5), o(6), i(6)], // x = 1
    ];
    (x, elems)
}

fn elem_coords(x: &[[f64; 3]], e: &[usize; 8]) -> [[f64; 3]; 8] {
    e.map(|n| x[n])
}

fn assemble(x: &[[f64; 3]], elems: &[[usize; 8]], f: impl Fn(&[[f64; 3]; 8]) -> Box<[[f64; 24]; 24]>) -> DMatrix<f64> {
    let n = 3 * x.len();
    let mut k = DMatrix::zeros(n, n);
    for e in elems {
        let ke = f(&elem_coords(x, e));
        for a in 0..24 {
            for b in 0..24 {
                k[(3 * e[a / 3] + a % 3, 3 * e[b / 3] + b % 3)] += ke[a][b];
            }
        }
    }
    k
}

/// Solves K u = f with the DOFs in `fixed` prescribed to `u_fixed`; returns the full u.
fn solve_prescribed(k: &DMatrix<f64>, f: &DVector<f64>, fixed: &[usize], u_fixed: &[f64]) -> DVector<f64> {
    let n = k.nrows();
    let mut is_fixed = vec![None; n];
    for (p, &d) in fixed.iter().enumerate() {
        is_fixed[d] = Some(u_fixed[p]);
    }
    let free: Vec<usize> = (0..n).filter(|&d| is_fixed[d].is_none()).collect();
    let kff = DMatrix::from_fn(free.len(), free.len(), |a, b| k[(free[a], free[b])]);
    let rhs = DVector::from_fn(free.len(), |a, _| {
        let mut s = f[free[a]];
        for (d, v) in is_fixed.iter().enumerate() {
            if let Some(v) = v {
                s -= k[(free[a], d)] * v;
            }
        }
        s
    });
    let uf = kff.lu().solve(&rhs).expect("singular");
    let mut u = DVector::zeros(n);
    for d in 0..n {
        u[d] = is_fixed[d].unwrap_or(0.0);
    }
    for (a, &d) in free.iter().enumerate() {
        u[d] = uf[a];
    }
    u
}

/// Patch test (Irons; MacNeal & Harder 1985 7-element patch): boundary nodes get
/// u = A x + b, the interior nodes must reproduce it and all strains equal sym(A).
#[test]
fn patch_test_macneal_harder() {
    let (x, elems) = macneal_harder_patch();
    let vol: f64 = elems.iter().map(|e| volume(&elem_coords(&x, e))).sum();
    assert!((vol - 1.0).abs() < 1e-13, "patch volume {vol}");
    // O(1) field (the problem is linear) so that the 1e-10 tolerance is a relative one.
    let a = [[1.0, 2.0, -0.5], [0.7, -1.1, 0.3], [-0.4, 0.9, 1.3]];
    let bvec = [0.2, -0.1, 0.05];
    let lin = |p: [f64; 3]| [0, 1, 2].map(|r| a[r][0] * p[0] + a[r][1] * p[1] + a[r][2] * p[2] + bvec[r]);
    let eps_exact = [
        a[0][0],
        a[1][1],
        a[2][2],
        a[0][1] + a[1][0],
        a[1][2] + a[2][1],
        a[2][0] + a[0][2],
    ];
    let (e, nu) = (1.0e6, 0.25);
    let fixed: Vec<usize> = (0..24).collect(); // outer corner nodes 0–7
    let u_fixed: Vec<f64> = (0..8).flat_map(|n| lin(x[n])).collect();
    for (kind, incompatible) in [("incompatible", true), ("trilinear", false)] {
        let k = assemble(&x, &elems, |c| {
            if incompatible {
                stiffness(c, e, nu).unwrap()
            } else {
                stiffness_trilinear(c, e, nu).unwrap()
            }
        });
        let u = solve_prescribed(&k, &DVector::zeros(48), &fixed, &u_fixed);
        let mut err_u: f64 = 0.0;
        for n in 8..16 {
            let ex = lin(x[n]);
            for c in 0..3 {
                err_u = err_u.max((u[3 * n + c] - ex[c]).abs());
            }
        }
        let mut err_eps: f64 = 0.0;
        for el in &elems {
            let c = elem_coords(&x, el);
            let mut ue = [0.0; 24];
            for a in 0..24 {
                ue[a] = u[3 * el[a / 3] + a % 3];
            }
            let mut strains = vec![centre_strain(&c, e, nu, &ue).unwrap()];
            if incompatible {
                for g in 0..8 {
                    strains.push(strain_at(&c, e, nu, &ue, gauss_point(g)).unwrap());
                }
            }
            for s in strains {
                for r in 0..6 {
                    err_eps = err_eps.max((s[r] - eps_exact[r]).abs());
                }
            }
        }
        println!("patch test {kind}: max |u - u_exact| = {err_u:e}, max |eps - eps_exact| = {err_eps:e} (|A| ~ 1)");
        assert!(err_u < 1e-10, "{kind}: displacement error {err_u}");
        assert!(err_eps < 1e-10, "{kind}: strain error {err_eps}");
    }
}

/// Shows the need for the Taylor correction: with the bubble gradients taken from the local
/// J(ξ) (original Wilson 1973 element), the same patch fails.
#[test]
fn patch_test_fails_without_taylor_correction() {
    fn wilson_uncorrected(c: &[[f64; 3]; 8], e: f64, nu: f64) -> Box<[[f64; 24]; 24]> {
        let (lam, mu) = lame(e, nu);
        let geo = Geometry::new(c).unwrap();
        let mut k = Box::new([[0.0; 24]; 24]);
        geo.kuu(lam, mu, &mut k);
        let mut kua = [[0.0; 9]; 24];
        let mut kaa = [[0.0; 9]; 9];
        for g in 0..8 {
            let xi = gauss_point(g);
            let j = jacobian(c, &shape_derivs(xi));
            let ji = inv3(&j, det3(&j));
            let bub = [0, 1, 2].map(|k| bubble_grad(&ji, xi, k, 1.0));
            let (lw, mw) = (lam * geo.det[g], mu * geo.det[g]);
            for i in 0..8 {
                for (kk, bk) in bub.iter().enumerate() {
                    let b = pair_block(&geo.dndx[g][i], bk, lw, mw);
                    for a in 0..3 {
                        for cc in 0..3 {
                            kua[3 * i + a][3 * kk + cc] += b[a][cc];
                        }
                    }
                }
            }
            for kk in 0..3 {
                for l in 0..3 {
                    let b = pair_block(&bub[kk], &bub[l], lw, mw);
                    for a in 0..3 {
                        for cc in 0..3 {
                            kaa[3 * kk + a][3 * l + cc] += b[a][cc];
                        }
                    }
                }
            }
        }
        cholesky9(&mut kaa).unwrap();
        let y: Vec<[f64; 9]> = (0..24).map(|p| forward9(&kaa, &kua[p])).collect();
        for p in 0..24 {
            for q in 0..24 {
                k[p][q] -= (0..9).map(|r| y[p][r] * y[q][r]).sum::<f64>();
            }
        }
        k
    }
    let (x, elems) = macneal_harder_patch();
    let a = [[1.0, 2.0, -0.5], [0.7, -1.1, 0.3], [-0.4, 0.9, 1.3]];
    let lin = |p: [f64; 3]| [0, 1, 2].map(|r| a[r][0] * p[0] + a[r][1] * p[1] + a[r][2] * p[2]);
    let k = assemble(&x, &elems, |c| wilson_uncorrected(c, 1.0e6, 0.25));
    let fixed: Vec<usize> = (0..24).collect();
    let u_fixed: Vec<f64> = (0..8).flat_map(|n| lin(x[n])).collect();
    let u = solve_prescribed(&k, &DVector::zeros(48), &fixed, &u_fixed);
    let err = (8..16)
        .flat_map(|n| (0..3).map(move |c| (n, c)))
        .map(|(n, c)| (u[3 * n + c] - lin(x[n])[c]).abs())
        .fold(0.0_f64, f64::max);
    println!("uncorrected Wilson element, patch displacement error = {err:e} (|u| ~ 1)");
    assert!(err > 1e-4);
}

/// Cantilever 10×1×1 elements (L = 10, 1×1 section, E = 1, ν = 0), clamped at x = 0,
/// end couple M at x = L. Euler–Bernoulli: w(L) = M L² / (2 E I), I = 1/12 — exact for
/// the incompatible element on a regular mesh (Wilson et al. 1973).
#[test]
fn cantilever_pure_bending() {
    let ne = 10;
    let mut x = Vec::new();
    for i in 0..=ne {
        for (y, z) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            x.push([i as f64, y, z]);
        }
    }
    // section node s (0..4) at station i: 4*i + s; s order (y,z) = (0,0),(1,0),(1,1),(0,1)
    let elems: Vec<[usize; 8]> = (0..ne)
        .map(|i| {
            let (a, b) = (4 * i, 4 * (i + 1));
            // ξ ∥ x, η ∥ y, ζ ∥ z
            [a, b, b + 1, a + 1, a + 3, b + 3, b + 2, a + 2]
        })
        .collect();
    let (e, nu) = (1.0, 0.0);
    let fcouple = 1.0; // nodal ±F in x at z = 1 / z = 0: M = Σ F_x (z − ½)·... about −y
    let moment = 4.0 * fcouple * 0.5;
    let n = 3 * x.len();
    let mut f = DVector::zeros(n);
    for s in 0..4 {
        let node = 4 * ne + s;
        // top fibres (z = 1) compressed, bottom stretched → tip deflects +z
        f[3 * node] = if x[node][2] > 0.5 { -fcouple } else { fcouple };
    }
    let fixed: Vec<usize> = (0..12).collect();
    let exact = moment * 10.0_f64.powi(2) / (2.0 * e * (1.0 / 12.0));
    let mut ratios = Vec::new();
    for incompatible in [true, false] {
        let k = assemble(&x, &elems, |c| {
            if incompatible {
                stiffness(c, e, nu).unwrap()
            } else {
                stiffness_trilinear(c, e, nu).unwrap()
            }
        });
        let u = solve_prescribed(&k, &f, &fixed, &[0.0; 12]);
        let tip: f64 = (0..4).map(|s| u[3 * (4 * ne + s) + 2]).sum::<f64>() / 4.0;
        ratios.push(tip / exact);
    }
    println!(
        "cantilever tip deflection / (M L²/2EI) = {exact}: incompatible {:.12}, trilinear {:.6}",
        ratios[0], ratios[1]
    );
    assert!((ratios[0] - 1.0).abs() < 1e-2);
    assert!(
        (ratios[0] - 1.0).abs() < 1e-9,
        "pure bending should be exact: {}",
        ratios[0]
    );
    assert!(ratios[1] < 0.9, "trilinear should lock: {}", ratios[1]);
}

/// Rigid translation and infinitesimal rigid rotation u = ω × x produce no nodal force.
#[test]
fn rigid_body_gives_zero_force() {
    for c in [unit_cube(), distorted()] {
        for k in [
            stiffness(&c, 210e9, 0.3).unwrap(),
            stiffness_trilinear(&c, 210e9, 0.3).unwrap(),
        ] {
            let kmax = max_abs(&k);
            let trans = [0.3, -1.2, 0.7];
            let omega = [0.4, 0.9, -0.6];
            let mut ut = [0.0; 24];
            let mut ur = [0.0; 24];
            for i in 0..8 {
                let p = c[i];
                let r = [
                    omega[1] * p[2] - omega[2] * p[1],
                    omega[2] * p[0] - omega[0] * p[2],
                    omega[0] * p[1] - omega[1] * p[0],
                ];
                for d in 0..3 {
                    ut[3 * i + d] = trans[d];
                    ur[3 * i + d] = r[d];
                }
            }
            for u in [ut, ur] {
                let umax = u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                let fmax = (0..24)
                    .map(|p| (0..24).map(|q| k[p][q] * u[q]).sum::<f64>().abs())
                    .fold(0.0_f64, f64::max);
                println!("rigid-body |K u|max / (|K|max |u|max) = {:e}", fmax / (kmax * umax));
                assert!(fmax <= 1e-12 * kmax * umax, "rigid force {fmax:e}");
            }
        }
    }
}

/// Frame invariance: rotating the element by R gives K' = T K Tᵀ (T = diag(R)).
#[test]
fn frame_invariance() {
    let c = distorted();
    let (s, co) = (0.6_f64.sin(), 0.6_f64.cos());
    let rz = [[co, -s, 0.0], [s, co, 0.0], [0.0, 0.0, 1.0]];
    let rx = [[1.0, 0.0, 0.0], [0.0, 0.8, -0.6], [0.0, 0.6, 0.8]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| rz[i][k] * rx[k][j]).sum();
        }
    }
    let cr = c.map(|p| mat_vec(&r, &p));
    let k = stiffness(&c, 1.0, 0.3).unwrap();
    let kr = stiffness(&cr, 1.0, 0.3).unwrap();
    let s = max_abs(&k);
    for p in 0..24 {
        for q in 0..24 {
            let (np, a) = (p / 3, p % 3);
            let (nq, b) = (q / 3, q % 3);
            let mut v = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    v += r[a][i] * k[3 * np + i][3 * nq + j] * r[b][j];
                }
            }
            assert!((v - kr[p][q]).abs() < 1e-12 * s);
        }
    }
}

/// The incompatible element is softer than the trilinear one: K_tri − K is PSD
/// (condensation subtracts K_ua K_aa⁻¹ K_au ≽ 0).
#[test]
fn incompatible_is_softer() {
    let c = distorted();
    let k = stiffness(&c, 1.0, 0.3).unwrap();
    let kt = stiffness_trilinear(&c, 1.0, 0.3).unwrap();
    let d = DMatrix::from_fn(24, 24, |i, j| kt[i][j] - k[i][j]);
    let e = d.symmetric_eigen().eigenvalues;
    assert!(e.iter().all(|&v| v > -1e-12 * max_abs(&kt)));
}

#[test]
fn centre_strain_equals_full_recovery() {
    let c = distorted();
    let u: [f64; 24] = std::array::from_fn(|i| ((i * 7 + 3) % 11) as f64 * 1e-3 - 5e-3);
    let a = centre_strain(&c, 1.0, 0.3, &u).unwrap();
    let b = strain_at(&c, 1.0, 0.3, &u, [0.0; 3]).unwrap();
    for r in 0..6 {
        assert!((a[r] - b[r]).abs() < 1e-15, "{a:?} {b:?}");
    }
}

/// Inverted/degenerate/NaN elements and invalid material must give errors, not panics.
#[test]
fn bad_input_errors() {
    let mut inv = unit_cube();
    inv.swap(0, 4);
    inv.swap(1, 5);
    inv.swap(2, 6);
    inv.swap(3, 7); // mirrored: det < 0 everywhere
    assert!(matches!(
        stiffness(&inv, 1.0, 0.3),
        Err(Hex8Error::NonPositiveJacobian { gauss_point: 0, .. })
    ));
    assert!(matches!(mass(&inv, 1.0), Err(Hex8Error::NonPositiveJacobian { .. })));
    let flat = unit_cube().map(|p| [p[0], p[1], 0.0]);
    assert!(matches!(
        stiffness(&flat, 1.0, 0.3),
        Err(Hex8Error::NonPositiveJacobian { .. })
    ));
    let mut nan = unit_cube();
    nan[3][1] = f64::NAN;
    assert!(stiffness(&nan, 1.0, 0.3).is_err());
    assert!(stiffness_trilinear(&nan, 1.0, 0.3).is_err());
    assert!(mass(&nan, 1.0).is_err());
    assert!(centre_strain(&nan, 1.0, 0.3, &[0.0; 24]).is_err());
    assert!(volume(&nan).is_nan());
    let mut inf = unit_cube();
    inf[6][2] = f64::INFINITY;
    assert!(stiffness(&inf, 1.0, 0.3).is_err());
    let c = unit_cube();
    for (e, nu) in [
        (f64::NAN, 0.3),
        (1.0, f64::NAN),
        (1.0, 0.5),
        (0.0, 0.3),
        (-1.0, 0.3),
        (1.0, -1.0),
    ] {
        assert!(matches!(stiffness(&c, e, nu), Err(Hex8Error::InvalidMaterial { .. })));
    }
    assert!(matches!(mass(&c, f64::NAN), Err(Hex8Error::InvalidDensity { .. })));
    assert!(matches!(mass(&c, -1.0), Err(Hex8Error::InvalidDensity { .. })));
    // NaN displacements give NaN strain, not a panic
    let s = centre_strain(&c, 1.0, 0.3, &[f64::NAN; 24]).unwrap();
    assert!(s.iter().all(|v| v.is_nan()));
    let _ = format!("{}", Hex8Error::SingularIncompatibleModes);
}

#[test]
fn errors_read_as_sentences() {
    for e in [
        Hex8Error::NonPositiveJacobian {
            gauss_point: 0,
            det: -1.0,
        },
        Hex8Error::NonPositiveJacobian {
            gauss_point: 8,
            det: f64::NAN,
        },
        Hex8Error::NonPositiveJacobian {
            gauss_point: 9,
            det: 0.0,
        },
        Hex8Error::InvalidMaterial {
            young: -1.0,
            poisson: 0.3,
        },
        Hex8Error::InvalidDensity { density: -1.0 },
        Hex8Error::SingularIncompatibleModes,
    ] {
        crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
    }
    assert!(
        Hex8Error::NonPositiveJacobian {
            gauss_point: 0,
            det: -1.0
        }
        .to_string()
        .contains("at Gauss point 1")
    );
}
