use super::*;
use nalgebra::{DMatrix, DVector};

const E: f64 = 210e9;
const G: f64 = 81e9;

/// UIC60 rail: EI_y = 6.45e6 N·m², 60.3 kg/m (EN 13674-1); iz, J indicative.
fn rail() -> Section {
    Section {
        young: E,
        shear_modulus: G,
        density: 7850.0,
        area: 76.70e-4,
        iy: 6.45e6 / E,
        iz: 5.13e-6,
        torsion: 2.0e-6,
        shear_area: None,
        mass_per_length: Some(60.3),
    }
}

/// Deep rectangular steel section b × h = 0.5 m × 1.0 m, κ = 5/6.
fn deep(timoshenko: bool) -> Section {
    let (b, h) = (0.5, 1.0);
    let a = b * h;
    Section {
        young: E,
        shear_modulus: G,
        density: 7850.0,
        area: a,
        iy: b * h * h * h / 12.0,
        iz: h * b * b * b / 12.0,
        torsion: 0.0286,
        shear_area: if timoshenko {
            Some((5.0 / 6.0 * a, 5.0 / 6.0 * a))
        } else {
            None
        },
        mass_per_length: None,
    }
}

fn timo_rail() -> Section {
    Section {
        shear_area: Some((0.4 * 76.7e-4, 0.5 * 76.7e-4)),
        ..rail()
    }
}

const P1: [f64; 3] = [0.3, -1.2, 2.0];
const P2: [f64; 3] = [1.1, 0.4, 2.9];
const UP: [f64; 3] = [0.2, -0.5, 1.0];

fn dm(k: &[[f64; 12]; 12]) -> DMatrix<f64> {
    DMatrix::from_fn(12, 12, |i, j| k[i][j])
}

fn max_abs(k: &[[f64; 12]; 12]) -> f64 {
    k.iter().flatten().fold(0.0_f64, |a, &b| a.max(b.abs()))
}

/// Simple LCG in [-1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Eigenvalues of K x = λ M x, ascending (Cholesky reduction).
fn gen_eigenvalues(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().expect("mass positive definite").l();
    let linv = l.try_inverse().unwrap();
    let a = &linv * k * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut ev: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().copied().collect();
    ev.sort_by(|a, b| a.partial_cmp(b).unwrap());
    ev
}

/// Simply supported beam along global x of `n_el` elements; returns the circular
/// frequencies of the bending plane ('z': DOFs u_z, θ_y; 'y': u_y, θ_z).
fn ss_omegas(section: &Section, span: f64, n_el: usize, plane: char) -> Vec<f64> {
    let nn = n_el + 1;
    let mut kg = DMatrix::<f64>::zeros(6 * nn, 6 * nn);
    let mut mg = DMatrix::<f64>::zeros(6 * nn, 6 * nn);
    let h = span / n_el as f64;
    for e in 0..n_el {
        let p1 = [e as f64 * h, 0.0, 0.0];
        let p2 = [(e + 1) as f64 * h, 0.0, 0.0];
        let ke = stiffness(section, p1, p2, [0.0, 0.0, 1.0]).unwrap();
        let me = mass(section, p1, p2, [0.0, 0.0, 1.0]).unwrap();
        for i in 0..12 {
            for j in 0..12 {
                kg[(6 * e + i, 6 * e + j)] += ke[i][j];
                mg[(6 * e + i, 6 * e + j)] += me[i][j];
            }
        }
    }
    let (w, th) = if plane == 'z' { (2, 4) } else { (1, 5) };
    let mut keep = Vec::new();
    for node in 0..nn {
        if node != 0 && node != n_el {
            keep.push(6 * node + w);
        }
        keep.push(6 * node + th);
    }
    let n = keep.len();
    let k = DMatrix::from_fn(n, n, |i, j| kg[(keep[i], keep[j])]);
    let m = DMatrix::from_fn(n, n, |i, j| mg[(keep[i], keep[j])]);
    gen_eigenvalues(&k, &m).into_iter().map(f64::sqrt).collect()
}

/// Cantilever, node 1 clamped: global displacement of node 2 under the global load `f`.
fn cantilever_tip(k: &[[f64; 12]; 12], f: [f64; 6]) -> [f64; 6] {
    let k22 = DMatrix::from_fn(6, 6, |i, j| k[6 + i][6 + j]);
    let u = k22.lu().solve(&DVector::from_row_slice(&f)).unwrap();
    [u[0], u[1], u[2], u[3], u[4], u[5]]
}

fn rot(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// Definition of local_axes: along x with up = z is the identity; a skew frame is
/// orthonormal and right-handed with z in the plane of (x, up); error cases.
#[test]
fn local_axes_definition_and_errors() {
    let r = local_axes([0.0; 3], [5.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap();
    assert_eq!(r, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let r = local_axes(P1, P2, UP).unwrap();
    for i in 0..3 {
        for j in 0..3 {
            let d = dot(r[i], r[j]) - if i == j { 1.0 } else { 0.0 };
            assert!(d.abs() < 1e-15);
        }
    }
    let c = cross(r[0], r[1]);
    for i in 0..3 {
        assert!((c[i] - r[2][i]).abs() < 1e-15);
    }
    assert!(dot(r[2], UP) > 0.0);
    assert!(dot(r[1], UP).abs() < 1e-15); // up lies in the local x-z plane
    assert_eq!(local_axes(P1, P1, UP), Err(BeamError::ZeroLength));
    assert_eq!(local_axes(P1, P2, sub(P2, P1)), Err(BeamError::UpParallelToAxis));
    assert_eq!(local_axes(P1, P2, [0.0; 3]), Err(BeamError::UpParallelToAxis));
    for e in [BeamError::ZeroLength, BeamError::UpParallelToAxis] {
        crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
    }
    // Element along x, up = z: global matrices equal the local ones.
    let s = timo_rail();
    let kg = stiffness(&s, [1.0, 2.0, 3.0], [3.5, 2.0, 3.0], [0.0, 0.0, 2.0]).unwrap();
    assert_eq!(kg, local_stiffness(&s, 2.5));
}

/// Symmetry of k and m (local and global, skew element, EB and Timoshenko).
#[test]
fn matrices_symmetric() {
    for s in [rail(), timo_rail(), deep(true)] {
        let mats = [
            local_stiffness(&s, 0.6),
            local_mass(&s, 0.6),
            stiffness(&s, P1, P2, UP).unwrap(),
            mass(&s, P1, P2, UP).unwrap(),
        ];
        for k in &mats {
            let tol = 1e-14 * max_abs(k);
            for i in 0..12 {
                for j in 0..12 {
                    assert!((k[i][j] - k[j][i]).abs() <= tol, "asymmetric at {i},{j}");
                }
            }
        }
    }
}

/// Completeness (Cook et al. 2002): a free element has exactly 6 zero-energy modes, and
/// the rigid translations/rotations u = t + ω×p, θ = ω are in the null space. The mass matrix
/// is positive definite and the global spectrum equals the local one (rotation invariance).
#[test]
fn rigid_body_modes_skew_element() {
    for s in [rail(), timo_rail()] {
        let k = stiffness(&s, P1, P2, UP).unwrap();
        let kmax = max_abs(&k);
        let mut ev: Vec<f64> = dm(&k).symmetric_eigen().eigenvalues.iter().copied().collect();
        ev.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let top = ev[11];
        for &e in &ev[..6] {
            assert!(e.abs() < 1e-12 * top, "{e} vs {top}");
        }
        assert!(ev[6] > 1e-8 * top);
        let mut evl: Vec<f64> = dm(&local_stiffness(&s, norm(sub(P2, P1))))
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .collect();
        evl.sort_by(|a, b| a.partial_cmp(b).unwrap());
        for i in 6..12 {
            assert!(close(ev[i], evl[i], 1e-10));
        }
        let mut rng = Lcg(7);
        for _ in 0..5 {
            let t = [rng.next(), rng.next(), rng.next()];
            let w = [rng.next(), rng.next(), rng.next()];
            let mut r = [0.0; 12];
            for (n, p) in [P1, P2].iter().enumerate() {
                let u = cross(w, *p);
                for c in 0..3 {
                    r[6 * n + c] = t[c] + u[c];
                    r[6 * n + 3 + c] = w[c];
                }
            }
            let rn = r.iter().map(|x| x * x).sum::<f64>().sqrt();
            for i in 0..12 {
                let f: f64 = (0..12).map(|j| k[i][j] * r[j]).sum();
                assert!(f.abs() < 1e-12 * kmax * rn);
            }
        }
        let mg = mass(&s, P1, P2, UP).unwrap();
        assert!(dm(&mg).symmetric_eigen().eigenvalues.min() > 0.0);
    }
}

/// Cantilever with tip force P and tip moment M (Gere & Timoshenko, Mechanics of Materials):
/// δ = PL³/3EI, θ = PL²/2EI; δ = ML²/2EI, θ = ML/EI. Exact with one cubic element. Skew
/// element, both bending planes; checks θ_y = −dw/dx, θ_z = +dv/dx.
#[test]
fn cantilever_tip_euler_bernoulli() {
    let s = rail();
    let l = norm(sub(P2, P1));
    let r = local_axes(P1, P2, UP).unwrap();
    let k = stiffness(&s, P1, P2, UP).unwrap();
    let p = -1.0e5;
    for (axis, ei, rot_axis, rot_sign) in [(2usize, E * s.iy, 1usize, -1.0), (1, E * s.iz, 2, 1.0)] {
        let fg = scale(r[axis], p);
        let u = cantilever_tip(&k, [fg[0], fg[1], fg[2], 0.0, 0.0, 0.0]);
        let ul = rot(&r, [u[0], u[1], u[2]]);
        let tl = rot(&r, [u[3], u[4], u[5]]);
        assert!(close(ul[axis], p * l.powi(3) / (3.0 * ei), 1e-9), "{ul:?}");
        assert!(close(tl[rot_axis], rot_sign * p * l * l / (2.0 * ei), 1e-9), "{tl:?}");
        // tip moment about the rotation axis
        let mm = 2.0e4;
        let mg = scale(r[rot_axis], mm);
        let u = cantilever_tip(&k, [0.0, 0.0, 0.0, mg[0], mg[1], mg[2]]);
        let ul = rot(&r, [u[0], u[1], u[2]]);
        let tl = rot(&r, [u[3], u[4], u[5]]);
        assert!(close(tl[rot_axis], mm * l / ei, 1e-9));
        assert!(close(ul[axis], rot_sign * mm * l * l / (2.0 * ei), 1e-9));
    }
}

/// Timoshenko cantilever (Timoshenko & Gere): δ = PL³/3EI + PL/(G·A_s), section rotation
/// θ = PL²/2EI; exact with one element.
#[test]
fn cantilever_tip_timoshenko() {
    let s = Section {
        shear_area: Some((0.1, 0.4)),
        ..deep(true)
    };
    let (ay, az) = s.shear_area.unwrap();
    let l = norm(sub(P2, P1));
    let r = local_axes(P1, P2, UP).unwrap();
    let k = stiffness(&s, P1, P2, UP).unwrap();
    let p = 3.0e4;
    for (axis, ei, a_s, rot_axis, rot_sign) in [(2usize, E * s.iy, az, 1usize, -1.0), (1, E * s.iz, ay, 2, 1.0)] {
        let fg = scale(r[axis], p);
        let u = cantilever_tip(&k, [fg[0], fg[1], fg[2], 0.0, 0.0, 0.0]);
        let ul = rot(&r, [u[0], u[1], u[2]]);
        let tl = rot(&r, [u[3], u[4], u[5]]);
        let eb = p * l.powi(3) / (3.0 * ei);
        let shear = p * l / (G * a_s);
        assert!(shear > 0.05 * eb); // the test exercises a visible shear part
        assert!(close(ul[axis], eb + shear, 1e-9), "{} vs {}", ul[axis], eb + shear);
        assert!(close(tl[rot_axis], rot_sign * p * l * l / (2.0 * ei), 1e-9));
    }
}

/// Bar and shaft: δ = FL/EA, φ = TL/GJ.
#[test]
fn axial_and_torsion() {
    let s = rail();
    let l = norm(sub(P2, P1));
    let r = local_axes(P1, P2, UP).unwrap();
    let k = stiffness(&s, P1, P2, UP).unwrap();
    let f = scale(r[0], 2.0e5);
    let u = cantilever_tip(&k, [f[0], f[1], f[2], 0.0, 0.0, 0.0]);
    let ul = rot(&r, [u[0], u[1], u[2]]);
    assert!(close(ul[0], 2.0e5 * l / (E * s.area), 1e-10));
    assert!(ul[1].abs() < 1e-9 * ul[0] && ul[2].abs() < 1e-9 * ul[0]);
    let t = scale(r[0], 1.5e3);
    let u = cantilever_tip(&k, [0.0, 0.0, 0.0, t[0], t[1], t[2]]);
    let tl = rot(&r, [u[3], u[4], u[5]]);
    assert!(close(tl[0], 1.5e3 * l / (G * s.torsion), 1e-10));
}

/// Kinetic energy of rigid motions: translation in any direction gives rᵀMr = m·L (m =
/// mass_per_length when given); spin about the axis gives ρ(Iy+Iz)·L; rotation about a
/// transverse axis through node 1 gives m·L³/3 (EB) or m·L³/3 + ρI·L (Timoshenko, rotary
/// inertia) — exact because the interpolations contain rigid motions.
#[test]
fn rigid_motion_masses() {
    let l = norm(sub(P2, P1));
    let r = local_axes(P1, P2, UP).unwrap();
    let energy = |mg: &[[f64; 12]; 12], v: &[f64; 12]| -> f64 {
        (0..12)
            .map(|i| (0..12).map(|j| v[i] * mg[i][j] * v[j]).sum::<f64>())
            .sum()
    };
    for (s, m) in [(rail(), 60.3), (timo_rail(), 60.3), (deep(false), 7850.0 * 0.5)] {
        let mg = mass(&s, P1, P2, UP).unwrap();
        let mut rng = Lcg(11);
        for _ in 0..4 {
            let d = [rng.next(), rng.next(), rng.next()];
            let d = scale(d, 1.0 / norm(d));
            let mut v = [0.0; 12];
            v[..3].copy_from_slice(&d);
            v[6..9].copy_from_slice(&d);
            assert!(close(energy(&mg, &v), m * l, 1e-12));
        }
        let mut v = [0.0; 12];
        v[3..6].copy_from_slice(&r[0]);
        v[9..12].copy_from_slice(&r[0]);
        assert!(close(energy(&mg, &v), s.density * (s.iy + s.iz) * l, 1e-12));
        // rotation about local y through node 1: u = ω×(p − p1) = −s·e_z for ω = e_y
        for (axis, i_rot) in [(1usize, s.iy), (2, s.iz)] {
            let w = r[axis];
            let u2 = cross(w, sub(P2, P1));
            let mut v = [0.0; 12];
            v[3..6].copy_from_slice(&w);
            v[6..9].copy_from_slice(&u2);
            v[9..12].copy_from_slice(&w);
            let rotary = if s.shear_area.is_some() {
                s.density * i_rot * l
            } else {
                0.0
            };
            assert!(close(energy(&mg, &v), m * l.powi(3) / 3.0 + rotary, 1e-12));
        }
    }
    // The rail's translational mass is the given 60.3 kg/m, not ρA = 60.2 kg/m.
    assert!((rail().density * rail().area - 60.3).abs() > 0.05);
}

/// Timoshenko stiffness and mass = integrals of the interdependent interpolation functions
/// (Friedman & Kosmatka 1993; Przemieniecki 1968): K = ∫EIψ'ψ'ᵀ + GA_s γγᵀ ds,
/// M = ∫ mN_wN_wᵀ + ρI N_ψN_ψᵀ ds (5-point Gauss, exact for these polynomials).
#[test]
fn timoshenko_matrices_match_quadrature() {
    let s = deep(true);
    let l = 1.3;
    let (_, az) = s.shear_area.unwrap();
    let (_, phi) = s.shear_factors(l);
    assert!(phi > 0.5);
    let c = 1.0 / (1.0 + phi);
    let gp = [
        (0.0, 128.0 / 225.0),
        (
            -(5.0 - 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
            (322.0 + 13.0 * 70f64.sqrt()) / 900.0,
        ),
        (
            (5.0 - 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
            (322.0 + 13.0 * 70f64.sqrt()) / 900.0,
        ),
        (
            -(5.0 + 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
            (322.0 - 13.0 * 70f64.sqrt()) / 900.0,
        ),
        (
            (5.0 + 2.0 * (10.0f64 / 7.0).sqrt()).sqrt() / 3.0,
            (322.0 - 13.0 * 70f64.sqrt()) / 900.0,
        ),
    ];
    let mut kq = [[0.0; 4]; 4];
    let mut mq = [[0.0; 4]; 4];
    let (m, ei, rho_i, gas) = (s.linear_mass(), E * s.iy, s.density * s.iy, G * az);
    for (t, wgt) in gp {
        let x = 0.5 * (t + 1.0);
        let ds = 0.5 * wgt * l;
        let nw = [
            c * (1.0 - 3.0 * x * x + 2.0 * x.powi(3) + phi * (1.0 - x)),
            c * l * (x - 2.0 * x * x + x.powi(3) + 0.5 * phi * (x - x * x)),
            c * (3.0 * x * x - 2.0 * x.powi(3) + phi * x),
            c * l * (-x * x + x.powi(3) - 0.5 * phi * (x - x * x)),
        ];
        let npsi = [
            c * 6.0 * (x * x - x) / l,
            c * (1.0 - 4.0 * x + 3.0 * x * x + phi * (1.0 - x)),
            c * 6.0 * (x - x * x) / l,
            c * (-2.0 * x + 3.0 * x * x + phi * x),
        ];
        let dpsi = [
            c * 6.0 * (2.0 * x - 1.0) / (l * l),
            c * (-4.0 + 6.0 * x - phi) / l,
            c * 6.0 * (1.0 - 2.0 * x) / (l * l),
            c * (-2.0 + 6.0 * x + phi) / l,
        ];
        let dw = [
            c * (-6.0 * x + 6.0 * x * x - phi) / l,
            c * (1.0 - 4.0 * x + 3.0 * x * x + 0.5 * phi * (1.0 - 2.0 * x)),
            c * (6.0 * x - 6.0 * x * x + phi) / l,
            c * (-2.0 * x + 3.0 * x * x - 0.5 * phi * (1.0 - 2.0 * x)),
        ];
        for a in 0..4 {
            for b in 0..4 {
                let ga = dw[a] - npsi[a];
                let gb = dw[b] - npsi[b];
                kq[a][b] += ds * (ei * dpsi[a] * dpsi[b] + gas * ga * gb);
                mq[a][b] += ds * (m * nw[a] * nw[b] + rho_i * npsi[a] * npsi[b]);
            }
        }
    }
    let kl = local_stiffness(&s, l);
    let ml = local_mass(&s, l);
    let (dofs, signs) = PLANE_XZ;
    for a in 0..4 {
        for b in 0..4 {
            let (i, j) = (dofs[a], dofs[b]);
            let sg = signs[a] * signs[b];
            assert!((kl[i][j] - sg * kq[a][b]).abs() < 1e-12 * max_abs(&kl), "k {a}{b}");
            assert!((ml[i][j] - sg * mq[a][b]).abs() < 1e-12 * max_abs(&ml), "m {a}{b}");
        }
    }
}

/// Simply supported EB beam (rail, span 10 m): ω_n = (nπ/L)²√(EI/m), i.e.
/// f_n = n²π/(2L²)·√(EI/m) (Clough & Penzien). Consistent-mass Hermite elements converge
/// from above with order h⁴ in frequency; observed order log2(e_N/e_2N) for N = 4, 8, 16.
#[test]
fn simply_supported_euler_bernoulli_convergence() {
    let s = rail();
    let span = 10.0;
    for (plane, i) in [('z', s.iy), ('y', s.iz)] {
        let exact = |n: f64| (n * std::f64::consts::PI / span).powi(2) * (E * i / 60.3).sqrt();
        let mut errs = [[0.0; 3]; 3];
        for (k, n_el) in [4usize, 8, 16].into_iter().enumerate() {
            let om = ss_omegas(&s, span, n_el, plane);
            for mode in 0..3 {
                let ex = exact((mode + 1) as f64);
                errs[k][mode] = (om[mode] - ex) / ex;
                assert!(errs[k][mode] > 0.0, "consistent mass is an upper bound");
            }
        }
        for mode in 0..3 {
            let p1 = (errs[0][mode] / errs[1][mode]).log2();
            let p2 = (errs[1][mode] / errs[2][mode]).log2();
            println!(
                "plane {plane} mode {}: f_exact = {:.4} Hz, rel err N=4 {:.3e}, N=8 {:.3e}, \
                     N=16 {:.3e}; order {p1:.3}, {p2:.3}",
                mode + 1,
                exact((mode + 1) as f64) / (2.0 * std::f64::consts::PI),
                errs[0][mode],
                errs[1][mode],
                errs[2][mode]
            );
            assert!((3.8..4.2).contains(&p2), "order {p2}");
        }
        assert!(errs[2][0] < 2e-6);
    }
}

/// Consistent load at the end nodes is the nodal force only.
#[test]
fn point_force_at_nodes() {
    let f0 = point_force_z(2.0, 0.0, -7.0);
    let f1 = point_force_z(2.0, 2.0, -7.0);
    for i in 0..12 {
        assert_eq!(f0[i], if i == 2 { -7.0 } else { 0.0 });
        assert_eq!(f1[i], if i == 8 { -7.0 } else { 0.0 });
    }
    // Mid-element upward force: nodal forces F/2, moments M_y1 = −FL/8, M_y2 = +FL/8.
    let f = point_force_z(2.0, 1.0, 8.0);
    assert_eq!([f[2], f[4], f[8], f[10]], [4.0, -2.0, 4.0, 2.0]);
}

/// Work identity Σ point_force_z·u = F·displacement_z(u) for random u and s.
#[test]
fn work_identity() {
    let mut rng = Lcg(3);
    for _ in 0..100 {
        let l = 0.3 + 2.0 * rng.next().abs();
        let s = l * 0.5 * (rng.next() + 1.0);
        let fz = 1e5 * rng.next();
        let mut u = [0.0; 12];
        for x in &mut u {
            *x = rng.next();
        }
        let f = point_force_z(l, s, fz);
        let w: f64 = (0..12).map(|i| f[i] * u[i]).sum();
        let rhs = fz * displacement_z(l, s, &u);
        assert!((w - rhs).abs() <= 1e-12 * fz.abs() * (1.0 + l));
    }
    // Sign: rigid rotation θ_y = −0.01 (dw/dx = +0.01) about node 1 raises the point at s.
    let mut u = [0.0; 12];
    u[4] = -0.01;
    u[10] = -0.01;
    u[8] = 0.01 * 3.0;
    assert!((displacement_z(3.0, 1.2, &u) - 0.012).abs() < 1e-15);
}

/// One-element EB cantilever with an interior point load P at a (Roark; Gere): tip
/// deflection P·a²(3L − a)/(6EI), tip slope P·a²/(2EI). Hermite elements with consistent
/// loads are nodally exact (Tong 1969), so this checks the θ_y sign of point_force_z against
/// the stiffness.
#[test]
fn cantilever_interior_point_load_nodally_exact() {
    let s = rail();
    let (l, a, p) = (2.4, 0.9, -8.0e4);
    let ei = E * s.iy;
    let k = local_stiffness(&s, l);
    let f = point_force_z(l, a, p);
    let u = cantilever_tip(&k, [f[6], f[7], f[8], f[9], f[10], f[11]]);
    assert!(close(u[2], p * a * a * (3.0 * l - a) / (6.0 * ei), 1e-10));
    assert!(close(u[4], -p * a * a / (2.0 * ei), 1e-10));
}

/// Hermite functions: nodal values, N1 + N3 = 1 (and derivatives sum to 0), exact
/// reproduction of cubics, derivatives vs central differences.
#[test]
fn hermite_properties() {
    let l = 1.7;
    assert_eq!(hermite(0.0, l), [1.0, 0.0, 0.0, 0.0]);
    assert_eq!(hermite(1.0, l), [0.0, 0.0, 1.0, 0.0]);
    assert_eq!(hermite_d1(0.0, l), [0.0, 1.0, 0.0, 0.0]);
    assert_eq!(hermite_d1(1.0, l), [0.0, 0.0, 0.0, 1.0]);
    let (c0, c1, c2, c3) = (0.3, -1.1, 0.7, 2.3);
    let w = |s: f64| c0 + c1 * s + c2 * s * s + c3 * s * s * s;
    let dw = |s: f64| c1 + 2.0 * c2 * s + 3.0 * c3 * s * s;
    let d = [w(0.0), dw(0.0), w(l), dw(l)];
    for k in 0..=20 {
        let xi = k as f64 / 20.0;
        let n = hermite(xi, l);
        let n1 = hermite_d1(xi, l);
        let n2 = hermite_d2(xi, l);
        assert!((n[0] + n[2] - 1.0).abs() < 1e-15);
        assert!((n1[0] + n1[2]).abs() < 1e-14 && (n2[0] + n2[2]).abs() < 1e-14);
        let s = xi * l;
        let wi: f64 = (0..4).map(|i| n[i] * d[i]).sum();
        let dwi: f64 = (0..4).map(|i| n1[i] * d[i]).sum();
        let d2wi: f64 = (0..4).map(|i| n2[i] * d[i]).sum();
        assert!((wi - w(s)).abs() < 1e-12);
        assert!((dwi - dw(s)).abs() < 1e-12);
        assert!((d2wi - (2.0 * c2 + 6.0 * c3 * s)).abs() < 1e-11);
        let h = 1e-5;
        let (np, nm) = (hermite(xi + h / l, l), hermite(xi - h / l, l));
        let (n1p, n1m) = (hermite_d1(xi + h / l, l), hermite_d1(xi - h / l, l));
        for i in 0..4 {
            assert!(((np[i] - nm[i]) / (2.0 * h) - n1[i]).abs() < 1e-8);
            assert!(((n1p[i] - n1m[i]) / (2.0 * h) - n2[i]).abs() < 1e-7);
        }
    }
}

/// Deep simply supported beam (b×h = 0.5×1 m, L = 8 m, L/h = 8, κ = 5/6). Reference: the
/// exact Timoshenko SS frequency (Timoshenko 1921; Han, Benaroya & Wei 1999), lower root of
/// ρAρI ω⁴ − ω²[ρA·EIα² + ρA·κGA + ρI·κGA·α²] + κGA·EI·α⁴ = 0, α = nπ/L;
/// and to leading order f_T/f_EB ≈ 1/√(1 + (nπr/L)²(1 + E/(κG))), r² = I/A.
/// Tolerances: Timoshenko FE (40 elements) vs exact within 2e-5·n⁴ relative (observed
/// 9.7e-6, 1.3e-4, 5.5e-4 for n = 1, 2, 3) with observed order ≈ 2 between N = 20 and 40 —
/// the interdependent-interpolation element has constant shear strain per element, so with
/// distributed inertia its frequencies converge as h², not h⁴ (its Rayleigh limit, Φ → 0,
/// converges as h⁴); EB FE vs Euler-Bernoulli exact 1e-5; FE ratio vs leading-order formula
/// within 1.2·ε²(1 + E/κG)², ε = (nπr/L)² (the neglected second-order term).
#[test]
fn timoshenko_deep_beam_frequencies() {
    let span = 8.0;
    let st = deep(true);
    let se = deep(false);
    let (a, i) = (st.area, st.iy);
    let kga = G * st.shear_area.unwrap().1;
    let (ra, ri) = (st.density * a, st.density * i);
    let om_t = ss_omegas(&st, span, 40, 'z');
    let om_t20 = ss_omegas(&st, span, 20, 'z');
    let om_e = ss_omegas(&se, span, 40, 'z');
    for n in 1..=3 {
        let al = n as f64 * std::f64::consts::PI / span;
        let qa = ra * ri;
        let qb = ra * E * i * al * al + ra * kga + ri * kga * al * al;
        let qc = kga * E * i * al.powi(4);
        let exact_t = (2.0 * qc / (qb + (qb * qb - 4.0 * qa * qc).sqrt())).sqrt();
        let exact_e = al * al * (E * i / ra).sqrt();
        let eps = al * al * i / a;
        let coef = 1.0 + E / (5.0 / 6.0 * G);
        let approx = 1.0 / (1.0 + eps * coef).sqrt();
        let ratio = om_t[n - 1] / om_e[n - 1];
        println!(
            "n={n}: f_T FE {:.4} Hz, exact {:.4} Hz (rel {:.2e}); f_EB FE {:.4} Hz; \
                 ratio FE {ratio:.5}, exact {:.5}, leading-order {approx:.5}",
            om_t[n - 1] / (2.0 * std::f64::consts::PI),
            exact_t / (2.0 * std::f64::consts::PI),
            (om_t[n - 1] - exact_t) / exact_t,
            om_e[n - 1] / (2.0 * std::f64::consts::PI),
            exact_t / exact_e,
        );
        let (e20, e40) = ((om_t20[n - 1] - exact_t) / exact_t, (om_t[n - 1] - exact_t) / exact_t);
        let order = (e20 / e40).log2();
        println!("     Timoshenko rel err N=20 {e20:.3e}, N=40 {e40:.3e}, order {order:.3}");
        assert!(e40 > 0.0 && e40 < 2e-5 * (n as f64).powi(4));
        assert!((1.8..2.2).contains(&order));
        assert!(close(om_e[n - 1], exact_e, 1e-5));
        assert!(ratio < 1.0);
        assert!((ratio - approx).abs() < 1.2 * (eps * coef).powi(2), "{ratio} {approx}");
    }
}
