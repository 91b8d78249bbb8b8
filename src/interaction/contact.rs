//! The wheel-rail contact (paper Eqs. 15-16) and the small system it leaves at each step.
//!
//! Each axle touches each rail at one point. The compression of contact j is
//! δ_j = u_c,j − z_w(j) with u_c = u_r + r (Eq. 16: rail displacement at the contact point plus the
//! unevenness there) and z_w the wheelset's displacement, all positive upwards; the force F_j ≥ 0
//! pushes the rail down and the wheel up.
//!
//! - **Linear** (the paper's Eq. 15, the default): F = k_H δ per wheel, k_H = 1.4e9 N/m, so
//!   2 k_H per axle. Tension (F < 0) is allowed and counted: it means the wheel would have lifted.
//! - **Hertz**: F = C_H max(δ, 0)^{3/2}, with loss of contact when δ < 0. ASSUMED: C_H is set so
//!   that the law's tangent at the static wheel load P₀ is k_H (C_H = (k_H / (1.5 P₀^{1/3}))^{3/2}),
//!   so both laws agree for small motions about the static state.
//!
//! Within a step, the structure and the vehicle are linear: after their predictions without the
//! contact forces, δ = δ₀ − G F with G (contacts × contacts) the step flexibility of rail and
//! wheels at the contact points (unsymmetric where a wheel beyond the model preloads the rail,
//! module `passage`). The linear law gives (G + I/k_H) F = δ₀ (LU); the Hertz law is solved by Newton's method on F − φ(δ₀ − G F) = 0 with
//! step halving. The buffers are made once.

/// The paper's contact stiffness per wheel, N/m (§4.2).
pub use crate::train::dynamics::PAPER_HERTZ_STIFFNESS;

/// The contact law.
#[derive(Clone, Debug, PartialEq)]
pub enum Law {
    /// F = k δ per wheel (N/m).
    Linear { k: f64 },
    /// F = c_j max(δ, 0)^{3/2}, one coefficient per contact (N/m^{3/2}).
    Hertz { c: Vec<f64> },
}

impl Law {
    /// The Hertz law whose tangent at each wheel's static load `loads[j]` (N) is `k` (see the
    /// module docs).
    pub fn hertz_tangent_at(k: f64, loads: &[f64]) -> Law {
        Law::Hertz {
            c: loads
                .iter()
                .map(|&p| (k / (1.5 * p.max(1.0).cbrt())).powf(1.5))
                .collect(),
        }
    }

    /// Force and tangent stiffness of contact j at compression δ.
    pub fn force(&self, j: usize, delta: f64) -> (f64, f64) {
        match self {
            Law::Linear { k } => (k * delta, *k),
            Law::Hertz { c } => {
                if delta > 0.0 {
                    let s = delta.sqrt();
                    (c[j] * delta * s, 1.5 * c[j] * s)
                } else {
                    (0.0, 0.0)
                }
            }
        }
    }
}

/// What a contact solve found.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Newton iterations (0 for the linear law).
    pub iterations: usize,
    /// Contacts with F < 0 (linear law) or δ < 0 (Hertz law: the wheel has lifted).
    pub lost: usize,
    /// Whether Newton's method met its tolerance.
    pub converged: bool,
}

/// Buffers of the contact solve, made once for p contacts.
#[derive(Clone, Debug)]
pub struct ContactSystem {
    p: usize,
    matrix: Vec<f64>,
    rhs: Vec<f64>,
    trial: Vec<f64>,
    residual: Vec<f64>,
    pivots: Vec<usize>,
}

/// Most Newton iterations of one step.
const MAX_ITERATIONS: usize = 60;

impl ContactSystem {
    pub fn new(p: usize) -> ContactSystem {
        ContactSystem {
            p,
            matrix: vec![0.0; p * p],
            rhs: vec![0.0; p],
            trial: vec![0.0; p],
            residual: vec![0.0; p],
            pivots: vec![0; p],
        }
    }

    /// Solves for the contact forces `f` (in: a first guess, the previous step's; out: the
    /// forces) given δ₀ and G (row-major p × p).
    /// `scale` is a force against which the Newton tolerance is set (the static wheel load).
    pub fn solve(&mut self, law: &Law, g: &[f64], delta0: &[f64], f: &mut [f64], scale: f64) -> Outcome {
        let p = self.p;
        assert!(
            g.len() == p * p && delta0.len() == p && f.len() == p,
            "contact system of {p} contacts: G must be {p}×{p}, δ₀ and F {p} long"
        );
        match law {
            Law::Linear { k } => {
                self.matrix.copy_from_slice(g);
                for j in 0..p {
                    self.matrix[j * p + j] += 1.0 / k;
                }
                f.copy_from_slice(delta0);
                lu_solve_in_place(&mut self.matrix, p, &mut self.pivots, f);
                Outcome {
                    iterations: 0,
                    lost: f.iter().filter(|&&x| x < 0.0).count(),
                    converged: true,
                }
            }
            Law::Hertz { .. } => self.newton(law, g, delta0, f, scale),
        }
    }

    /// R(F) = F − φ(δ₀ − G F); writes it into `residual`, returns its max norm.
    fn residual(&mut self, law: &Law, g: &[f64], delta0: &[f64], f: &[f64]) -> f64 {
        let p = self.p;
        let mut norm = 0.0f64;
        for j in 0..p {
            let delta = delta0[j] - (0..p).map(|k| g[j * p + k] * f[k]).sum::<f64>();
            let (phi, _) = law.force(j, delta);
            self.residual[j] = f[j] - phi;
            norm = norm.max(self.residual[j].abs());
        }
        norm
    }

    fn newton(&mut self, law: &Law, g: &[f64], delta0: &[f64], f: &mut [f64], scale: f64) -> Outcome {
        let p = self.p;
        let tolerance = 1e-10 * scale.abs().max(1.0);
        let mut norm = self.residual(law, g, delta0, f);
        let mut iterations = 0;
        while norm > tolerance && iterations < MAX_ITERATIONS {
            iterations += 1;
            // J = I + D G, D = diag(φ'(δ)).
            for j in 0..p {
                let delta = delta0[j] - (0..p).map(|k| g[j * p + k] * f[k]).sum::<f64>();
                let (_, d) = law.force(j, delta);
                for k in 0..p {
                    self.matrix[j * p + k] = d * g[j * p + k];
                }
                self.matrix[j * p + j] += 1.0;
                self.rhs[j] = -self.residual[j];
            }
            lu_solve_in_place(&mut self.matrix, p, &mut self.pivots, &mut self.rhs);
            // Step halving until the residual decreases.
            let mut step = 1.0;
            loop {
                for ((t, x), d) in self.trial.iter_mut().zip(f.iter()).zip(&self.rhs) {
                    *t = x + step * d;
                }
                let trial = std::mem::take(&mut self.trial);
                let new_norm = self.residual(law, g, delta0, &trial);
                self.trial = trial;
                if new_norm < norm || step < 1e-6 {
                    f.copy_from_slice(&self.trial);
                    norm = new_norm;
                    break;
                }
                step *= 0.5;
            }
        }
        let lost = (0..p)
            .filter(|&j| delta0[j] - (0..p).map(|k| g[j * p + k] * f[k]).sum::<f64>() < 0.0)
            .count();
        Outcome {
            iterations,
            lost,
            converged: norm <= tolerance,
        }
    }
}

/// Solves the p × p system `a x = b` (row-major) by LU with partial pivoting, in place.
fn lu_solve_in_place(a: &mut [f64], p: usize, pivots: &mut [usize], b: &mut [f64]) {
    for col in 0..p {
        let mut best = col;
        for r in col + 1..p {
            if a[r * p + col].abs() > a[best * p + col].abs() {
                best = r;
            }
        }
        pivots[col] = best;
        if best != col {
            for c in 0..p {
                a.swap(col * p + c, best * p + c);
            }
            b.swap(col, best);
        }
        let d = a[col * p + col];
        if d == 0.0 {
            continue;
        }
        for r in col + 1..p {
            let factor = a[r * p + col] / d;
            if factor != 0.0 {
                a[r * p + col] = factor;
                for c in col + 1..p {
                    a[r * p + c] -= factor * a[col * p + c];
                }
                b[r] -= factor * b[col];
            }
        }
    }
    for r in (0..p).rev() {
        let mut v = b[r];
        for c in r + 1..p {
            v -= a[r * p + c] * b[c];
        }
        let d = a[r * p + r];
        b[r] = if d != 0.0 { v / d } else { 0.0 };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3-contact flexibility (symmetric positive definite).
    fn flexibility() -> Vec<f64> {
        vec![
            2.0e-9, 0.5e-9, 0.1e-9, //
            0.5e-9, 1.5e-9, 0.3e-9, //
            0.1e-9, 0.3e-9, 1.0e-9,
        ]
    }

    #[test]
    fn linear_law_satisfies_both_equations() {
        let g = flexibility();
        let delta0 = [1e-4, 2e-4, -0.5e-4];
        let law = Law::Linear { k: 1.4e9 };
        let mut f = [0.0; 3];
        let out = ContactSystem::new(3).solve(&law, &g, &delta0, &mut f, 1e5);
        for j in 0..3 {
            let delta = delta0[j] - (0..3).map(|k| g[j * 3 + k] * f[k]).sum::<f64>();
            assert!((f[j] - 1.4e9 * delta).abs() < 1e-9 * 1e5, "{j}");
        }
        assert_eq!(out.lost, 1);
    }

    #[test]
    fn hertz_law_is_solved_and_lifted_wheels_carry_nothing() {
        let g = flexibility();
        let delta0 = [1e-4, 2e-4, -0.5e-4];
        let law = Law::hertz_tangent_at(1.4e9, &[7.0e4, 7.0e4, 7.0e4]);
        let mut f = [0.0; 3];
        let out = ContactSystem::new(3).solve(&law, &g, &delta0, &mut f, 7e4);
        assert!(out.converged, "{out:?}");
        assert_eq!(out.lost, 1);
        assert_eq!(f[2], 0.0);
        for j in 0..2 {
            let delta = delta0[j] - (0..3).map(|k| g[j * 3 + k] * f[k]).sum::<f64>();
            assert!((f[j] - law.force(j, delta).0).abs() < 1e-6, "{j}");
        }
    }

    #[test]
    fn hertz_tangent_at_the_static_load_is_k() {
        let p = 8.5e4;
        let law = Law::hertz_tangent_at(1.4e9, &[p]);
        let Law::Hertz { c } = &law else { unreachable!() };
        let delta = (p / c[0]).powf(2.0 / 3.0);
        let (force, tangent) = law.force(0, delta);
        assert!((force - p).abs() < 1e-8 * p);
        assert!((tangent - 1.4e9).abs() < 1e-8 * 1.4e9);
        // A Hertz contact compresses 1.5 times as far as the linear spring of its tangent.
        assert!((delta - 1.5 * p / 1.4e9).abs() < 1e-12);
    }

    #[test]
    fn lu_solves_an_unsymmetric_system_needing_a_pivot() {
        let mut a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let x = [1.0, -2.0, 0.5];
        let a0 = a.clone();
        let mut b: Vec<f64> = (0..3).map(|r| (0..3).map(|c| a0[r * 3 + c] * x[c]).sum()).collect();
        let mut piv = vec![0; 3];
        lu_solve_in_place(&mut a, 3, &mut piv, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
    }
}
