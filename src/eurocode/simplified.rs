//! The simplified methods of ERRI D214 for the peak deck acceleration of a simply supported span
//! (shared/references.md §2): the decomposition of the excitation at resonance (DER) and the
//! residual influence line (LIR). Both take the first bending mode only and a train of point
//! forces; they are a fast first look, shown beside the full result.
//!
//! Notation: λ = v/f1 the wavelength of the excitation, L the span, m the mass per length, ζ the
//! damping ratio, the axles at x_k (m from the first, increasing) with loads P_k (N).
//!
//! For one undamped load both give the exact free-vibration amplitude of the first mode's
//! acceleration after the load has left the span,
//! a = (4P/(mL)) · K/(1 − K²) · |cos(π/(2K))|, K = λ/(2L)
//! (checked in `verify::eurocode` against Frýba's closed form).

use std::f64::consts::PI;

/// The signature shared by [`der`] and [`lir`]: (axles, span, mass per length, f1, ζ, speed) →
/// peak acceleration.
pub type Method = fn(&[(f64, f64)], f64, f64, f64, f64, f64) -> f64;

/// (1 − e^{−y})/y, 1 at y = 0.
fn one_minus_exp_over(y: f64) -> f64 {
    if y.abs() < 1e-12 { 1.0 } else { -(-y).exp_m1() / y }
}

/// DER: a ≈ (4/(πm)) · |cos(πL/λ)/((2L/λ)² − 1)| · G(λ), with the train signature
/// G(λ) = max_i [(1 − e^{−2πζX_i/λ})/(ζX_i)] · |Σ_{k≤i} P_k e^{i2πx_k/λ}|, X_i = x_i − x_1
/// (the bracket is 2π/λ in the limit ζX_i → 0). At 2L/λ = 1 the first factor is its limit π/4.
/// m/s².
pub fn der(axles: &[(f64, f64)], span: f64, mass_per_length: f64, f1: f64, zeta: f64, speed: f64) -> f64 {
    let lambda = speed / f1;
    let s = 2.0 * span / lambda;
    let shape = if (s * s - 1.0).abs() < 1e-9 {
        PI / 4.0
    } else {
        ((PI * span / lambda).cos() / (s * s - 1.0)).abs()
    };
    4.0 / (PI * mass_per_length) * shape * signature_der(axles, lambda, zeta)
}

/// The DER train signature G(λ), N/m.
pub fn signature_der(axles: &[(f64, f64)], lambda: f64, zeta: f64) -> f64 {
    let Some(&(x1, _)) = axles.first() else { return 0.0 };
    let (mut re, mut im) = (0.0, 0.0);
    let mut best = 0.0f64;
    for &(x, p) in axles {
        let phase = 2.0 * PI * x / lambda;
        re += p * phase.cos();
        im += p * phase.sin();
        let big_x = x - x1;
        let decay = 2.0 * PI / lambda * one_minus_exp_over(2.0 * PI * zeta * big_x / lambda);
        best = best.max(decay * re.hypot(im));
    }
    best
}

/// LIR: a ≈ (2/(mL)) · K/(1 − K²) · √(1 + e^{−2ζπ/K} + 2cos(π/K) e^{−ζπ/K})
/// · max_i |Σ_{k≤i} P_k e^{i2πδ_ik} e^{−2πζδ_ik}|, K = λ/(2L), δ_ik = (x_i − x_k)/λ. At K = 1 it
/// is singular when damped (the root tends to 1 − e^{−ζπ}); undamped the product tends to π/2,
/// which is returned. m/s².
pub fn lir(axles: &[(f64, f64)], span: f64, mass_per_length: f64, f1: f64, zeta: f64, speed: f64) -> f64 {
    let lambda = speed / f1;
    let k = lambda / (2.0 * span);
    let shape = if (1.0 - k * k).abs() < 1e-9 {
        if zeta == 0.0 { PI / 2.0 } else { f64::INFINITY }
    } else {
        let root = (1.0 + (-2.0 * zeta * PI / k).exp() + 2.0 * (PI / k).cos() * (-zeta * PI / k).exp())
            .max(0.0)
            .sqrt();
        (k / (1.0 - k * k) * root).abs()
    };
    2.0 / (mass_per_length * span) * shape * signature_lir(axles, lambda, zeta)
}

/// The LIR train signature max_i |Σ_{k≤i} P_k e^{i2πδ_ik} e^{−2πζδ_ik}|, N.
pub fn signature_lir(axles: &[(f64, f64)], lambda: f64, zeta: f64) -> f64 {
    let mut best = 0.0f64;
    for (i, &(xi, _)) in axles.iter().enumerate() {
        let (mut re, mut im) = (0.0, 0.0);
        for &(xk, p) in &axles[..=i] {
            let delta = (xi - xk) / lambda;
            let weight = p * (-2.0 * PI * zeta * delta).exp();
            re += weight * (2.0 * PI * delta).cos();
            im += weight * (2.0 * PI * delta).sin();
        }
        best = best.max(re.hypot(im));
    }
    best
}

/// The exact residual acceleration amplitude of the first mode after one undamped load P has
/// crossed the span: (4P/(mL)) · K/(1 − K²) · |cos(π/(2K))|, K = λ/(2L); π/2 · 2P/(mL) at K = 1.
pub fn single_load_residual(p: f64, span: f64, mass_per_length: f64, f1: f64, speed: f64) -> f64 {
    let k = speed / f1 / (2.0 * span);
    let shape = if (1.0 - k * k).abs() < 1e-9 {
        PI / 4.0
    } else {
        (k / (1.0 - k * k) * (PI / (2.0 * k)).cos()).abs()
    };
    4.0 * p / (mass_per_length * span) * shape
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One undamped load: DER, LIR and the residual formula agree (they are the same closed form
    /// written three ways); the limits at the singular points are the neighbours' values.
    #[test]
    fn one_load_three_ways() {
        let (span, m, f1) = (15.0, 15e3, 6.0);
        for v in [30.0, 55.0, 80.0, 120.0, 179.0, 180.0, 181.0] {
            let exact = single_load_residual(1e5, span, m, f1, v);
            let d = der(&[(0.0, 1e5)], span, m, f1, 0.0, v);
            let l = lir(&[(0.0, 1e5)], span, m, f1, 0.0, v);
            assert!(
                (d - exact).abs() <= 1e-9 * exact.max(1e-9),
                "v = {v}: DER {d} against {exact}"
            );
            assert!(
                (l - exact).abs() <= 1e-9 * exact.max(1e-9),
                "v = {v}: LIR {l} against {exact}"
            );
        }
        // K = 1 exactly at v = 2 f1 L = 180 m/s: continuous with 179.99 and 180.01.
        let at = single_load_residual(1e5, span, m, f1, 180.0);
        let near = single_load_residual(1e5, span, m, f1, 180.0 * (1.0 + 1e-6));
        assert!((at - near).abs() < 1e-4 * at);
    }

    /// A train of equal loads at spacing D resonates at λ = D/i: the signatures grow with the
    /// number of loads there, and stay bounded between resonances.
    #[test]
    fn signatures_grow_at_resonance() {
        let axles: Vec<(f64, f64)> = (0..20).map(|k| (18.0 * k as f64, 1e5)).collect();
        let at = signature_lir(&axles, 18.0, 0.0);
        assert!((at - 20.0 * 1e5).abs() < 1e-6 * at);
        let between = signature_lir(&axles, 18.0 / 1.5, 0.0);
        assert!(between < 0.2 * at);
        let der_at = signature_der(&axles, 18.0, 0.01);
        let der_off = signature_der(&axles, 18.0 * 1.07, 0.01);
        assert!(der_at > 2.0 * der_off);
    }
}
