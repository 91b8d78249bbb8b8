//! Natural modes, K φ = ω² M φ, with M-normalised shapes (φᵀMφ = 1).
//!
//! - [`dense_modes`]: Cholesky reduction M = L Lᵀ, A = L⁻¹ K L⁻ᵀ, symmetric eigensolver: all
//!   modes, O(n³); for models up to a few thousand DOFs.
//! - [`lowest_modes`]: subspace iteration with shift-invert on the factorised K − σM (Bathe,
//!   *Finite Element Procedures*, §11.6): the lowest modes of large models; each iteration costs
//!   p triangular solve pairs and two products with M over a block of p = min(2q, q + 8) vectors.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};

use super::model::FemError;
use super::seq;

/// Modes, lowest first.
#[derive(Clone, Debug)]
pub struct Modes {
    /// Circular frequencies ω, rad/s.
    pub omega: Vec<f64>,
    /// Shapes, one column per mode, M-normalised.
    pub shapes: Mat<f64>,
}

impl Modes {
    /// Frequencies in Hz.
    pub fn frequencies(&self) -> Vec<f64> {
        self.omega.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect()
    }
}

fn symmetrise(a: &mut Mat<f64>) {
    let n = a.nrows();
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (a[(i, j)] + a[(j, i)]);
            a[(i, j)] = v;
            a[(j, i)] = v;
        }
    }
}

/// The `count` lowest modes (all if `count` ≥ n) by Cholesky reduction.
///
/// With K positive definite (a supported structure) the reduction is on K: K = L Lᵀ,
/// A = L⁻¹ M L⁻ᵀ, whose largest eigenvalues μ = 1/ω² are the wanted ones. A symmetric
/// eigensolver is accurate to ε‖A‖ in absolute terms, so this keeps the lowest modes accurate to
/// round-off relative to themselves; reducing on M instead would give them an error of
/// ε·ω²_max/ω²_min (2e-4 on a 200-element beam). Without a definite K (free structures), the
/// reduction is on M.
pub fn dense_modes(k: MatRef<f64>, m: MatRef<f64>, count: usize) -> Result<Modes, FemError> {
    match k.llt(Side::Lower) {
        Ok(llt) => reduce(llt.L(), m, count, true),
        Err(_) => {
            let llt = m
                .llt(Side::Lower)
                .map_err(|_| FemError::NotPositiveDefinite { what: "mass matrix" })?;
            reduce(llt.L(), k, count, false)
        }
    }
}

/// Eigenpairs of L⁻¹ B L⁻ᵀ; `inverted` when L is the factor of K (then ω² = 1/μ). The solves
/// and the eigen solver run on one thread ([`super::seq`]): the sparse modes call this for their
/// Rayleigh-Ritz step, and faer's parallel eigen solver changes the last bits with the number
/// of threads.
fn reduce(l: MatRef<f64>, b: MatRef<f64>, count: usize, inverted: bool) -> Result<Modes, FemError> {
    let n = b.nrows();
    let mut x = b.to_owned();
    seq::lower_solve_in_place(l, x.as_mut());
    let mut a = x.transpose().to_owned();
    seq::lower_solve_in_place(l, a.as_mut());
    symmetrise(&mut a);
    let (s, u) = seq::symmetric_eigen(a.as_ref()).ok_or(FemError::NoConvergence { iterations: 0 })?;
    let q = count.min(n);
    let mut omega = Vec::with_capacity(q);
    let mut y = Mat::<f64>::zeros(n, q);
    for j in 0..q {
        // Ascending eigenvalues: the wanted ones are the first (M-reduction) or last (K-reduction).
        let col = if inverted { n - 1 - j } else { j };
        let (w2, scale) = if inverted {
            let mu = s[col];
            if mu <= 0.0 {
                return Err(FemError::NotPositiveDefinite { what: "mass matrix" });
            }
            // φ = L⁻ᵀ y √(ω²) is M-normalised when y is unit.
            (1.0 / mu, (1.0 / mu).sqrt())
        } else {
            (s[col].max(0.0), 1.0)
        };
        omega.push(w2.sqrt());
        for i in 0..n {
            y[(i, j)] = u[(i, col)] * scale;
        }
    }
    seq::upper_solve_in_place(l.transpose(), y.as_mut());
    Ok(Modes { omega, shapes: y })
}

/// Settings of the subspace iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubspaceSettings {
    /// Shift σ (rad²/s²); K − σM must be positive definite (σ below the lowest ω²).
    pub shift: f64,
    /// Relative change of every wanted ω² between iterations below which it has converged.
    pub tolerance: f64,
    pub max_iterations: usize,
}

impl Default for SubspaceSettings {
    fn default() -> Self {
        SubspaceSettings {
            shift: 0.0,
            tolerance: 1e-10,
            max_iterations: 200,
        }
    }
}

/// The `count` lowest modes by shift-invert subspace iteration.
pub fn lowest_modes(
    k: MatRef<f64>,
    m: MatRef<f64>,
    count: usize,
    settings: SubspaceSettings,
) -> Result<(Modes, usize), FemError> {
    let n = k.nrows();
    let q = count.min(n);
    if q == 0 {
        return Ok((
            Modes {
                omega: Vec::new(),
                shapes: Mat::zeros(n, 0),
            },
            0,
        ));
    }
    let p = (2 * q).min(q + 8).min(n);
    if p == n || n <= 64 {
        return dense_modes(k, m, q).map(|modes| (modes, 0));
    }
    let mut shifted = k.to_owned();
    if settings.shift != 0.0 {
        shifted -= Mat::<f64>::from_fn(n, n, |i, j| settings.shift * m[(i, j)]);
    }
    let factor = shifted.llt(Side::Lower).map_err(|_| FemError::NotPositiveDefinite {
        what: "shifted stiffness K − σM",
    })?;
    drop(shifted);
    // Starting vectors (Bathe): the diagonal of M, then unit vectors at the largest m_ii/k_ii.
    let mut x = Mat::<f64>::zeros(n, p);
    let mut ratio: Vec<(f64, usize)> = (0..n)
        .map(|i| (m[(i, i)] / k[(i, i)].abs().max(f64::MIN_POSITIVE), i))
        .collect();
    ratio.sort_by(|a, b| b.0.total_cmp(&a.0));
    for i in 0..n {
        x[(i, 0)] = m[(i, i)];
    }
    for j in 1..p {
        x[(ratio[j - 1].1, j)] = 1.0;
    }
    // A deterministic perturbation avoids starting orthogonal to a wanted mode.
    x[(n / 2, p - 1)] += 1.0;
    let mut lambda_old = vec![f64::INFINITY; p];
    let mut mx = m * &x;
    for it in 1..=settings.max_iterations {
        // Y = (K − σM)⁻¹ M X.
        let mut y = mx.clone();
        factor.solve_in_place(y.as_mut());
        // Reduced matrices: Yᵀ(K − σM)Y = Yᵀ M X (no product with K), Yᵀ M Y.
        let mut kr = y.transpose() * &mx;
        let my = m * &y;
        let mut mr = y.transpose() * &my;
        symmetrise(&mut kr);
        symmetrise(&mut mr);
        let reduced = dense_modes(kr.as_ref(), mr.as_ref(), p)?;
        let lambda: Vec<f64> = reduced.omega.iter().map(|w| w * w).collect();
        x = &y * &reduced.shapes;
        // M X = (M Y) Z: a small product instead of another one with M.
        mx = &my * &reduced.shapes;
        let converged =
            (0..q).all(|j| ((lambda[j] - lambda_old[j]) / lambda[j].max(f64::MIN_POSITIVE)).abs() < settings.tolerance);
        lambda_old = lambda;
        if converged {
            let omega = lambda_old[..q]
                .iter()
                .map(|l| (l + settings.shift).max(0.0).sqrt())
                .collect();
            let mut shapes = Mat::<f64>::zeros(n, q);
            for j in 0..q {
                for i in 0..n {
                    shapes[(i, j)] = x[(i, j)];
                }
            }
            return Ok((Modes { omega, shapes }, it));
        }
    }
    Err(FemError::NoConvergence {
        iterations: settings.max_iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn asking_for_no_modes_gives_none() {
        let n = 100;
        let k = Mat::<f64>::from_fn(n, n, |i, j| if i == j { (i + 1) as f64 } else { 0.0 });
        let m = Mat::<f64>::identity(n, n);
        let (modes, iterations) = lowest_modes(k.as_ref(), m.as_ref(), 0, SubspaceSettings::default()).unwrap();
        assert!(modes.omega.is_empty());
        assert_eq!((modes.shapes.nrows(), modes.shapes.ncols(), iterations), (n, 0, 0));
        // And one mode of the same system is the lowest: ω² = 1.
        let (one, _) = lowest_modes(k.as_ref(), m.as_ref(), 1, SubspaceSettings::default()).unwrap();
        assert!((one.omega[0] - 1.0).abs() < 1e-8, "{:?}", one.omega);
    }
}
