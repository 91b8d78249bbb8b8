//! Rayleigh damping C = α0 M + α1 K (paper Eqs. 3-5).

use faer::{Mat, MatRef};

/// Rayleigh coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rayleigh {
    /// Mass-proportional coefficient α0, 1/s.
    pub alpha0: f64,
    /// Stiffness-proportional coefficient α1, s.
    pub alpha1: f64,
}

impl Rayleigh {
    /// α0, α1 giving ζ_i at ω_i and ζ_j at ω_j: solve ζ = α0/(2ω) + α1ω/2 at both (Eq. 4);
    /// with ζ_i = ζ_j = ζ, α0 = 2ζω_iω_j/(ω_i + ω_j), α1 = 2ζ/(ω_i + ω_j) (Eq. 5).
    pub fn from_two_modes(zeta_i: f64, omega_i: f64, zeta_j: f64, omega_j: f64) -> Rayleigh {
        let det = omega_j / omega_i - omega_i / omega_j;
        let alpha0 = 2.0 * (zeta_i * omega_j - zeta_j * omega_i) / det;
        let alpha1 = 2.0 * (zeta_j / omega_i - zeta_i / omega_j) / det;
        Rayleigh { alpha0, alpha1 }
    }

    /// The damping ratio at ω (Eq. 4).
    pub fn zeta(&self, omega: f64) -> f64 {
        self.alpha0 / (2.0 * omega) + self.alpha1 * omega / 2.0
    }

    /// α0 M + α1 K + extra (the discrete dashpots).
    pub fn matrix(&self, m: MatRef<f64>, k: MatRef<f64>, extra: MatRef<f64>) -> Mat<f64> {
        Mat::from_fn(m.nrows(), m.ncols(), |i, j| {
            self.alpha0 * m[(i, j)] + self.alpha1 * k[(i, j)] + extra[(i, j)]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_ratios_give_eq5() {
        let (z, wi, wj) = (0.02, 60.0, 250.0);
        let r = Rayleigh::from_two_modes(z, wi, z, wj);
        assert!((r.alpha0 - 2.0 * z * wi * wj / (wi + wj)).abs() < 1e-12);
        assert!((r.alpha1 - 2.0 * z / (wi + wj)).abs() < 1e-16);
        assert!((r.zeta(wi) - z).abs() < 1e-15 && (r.zeta(wj) - z).abs() < 1e-15);
    }

    #[test]
    fn different_ratios_are_met() {
        let r = Rayleigh::from_two_modes(0.01, 10.0, 0.05, 100.0);
        assert!((r.zeta(10.0) - 0.01).abs() < 1e-15);
        assert!((r.zeta(100.0) - 0.05).abs() < 1e-15);
    }
}
