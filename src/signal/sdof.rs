//! A damped single degree of freedom under a force linear between samples, integrated exactly
//! (Nigam & Jennings 1969; Chopra, *Dynamics of Structures*, §5.2): no time-stepping error, only
//! the force's interpolation. The modal moving-force solution of `eurocode::beam` marches its
//! modes with it, and the verification's mode-acceleration references use it.

/// q̈ + 2ζωq̇ + ω²q = f(t) with f linear between the samples `force[i]` at t = iΔt, from q(0) =
/// `q0`, q̇(0) = `v0`: the exact solution at the samples (the recurrence of Nigam & Jennings
/// 1969, Chopra §5.2, for unit mass), as (q, q̈), q̈ from the equation itself. 0 ≤ ζ < 1, ω > 0.
/// No time-stepping error: the only approximation is the force's linear interpolation.
pub fn sdof_piecewise_linear(omega: f64, zeta: f64, dt: f64, force: &[f64], q0: f64, v0: f64) -> (Vec<f64>, Vec<f64>) {
    let k = omega * omega;
    let root = (1.0 - zeta * zeta).sqrt();
    let wd = omega * root;
    let e = (-zeta * omega * dt).exp();
    let (s, c) = (wd * dt).sin_cos();
    let wt = omega * dt;
    let a = e * (zeta / root * s + c);
    let b = e * s / wd;
    let cc = (2.0 * zeta / wt
        + e * (((1.0 - 2.0 * zeta * zeta) / (wd * dt) - zeta / root) * s - (1.0 + 2.0 * zeta / wt) * c))
        / k;
    let d = (1.0 - 2.0 * zeta / wt + e * ((2.0 * zeta * zeta - 1.0) / (wd * dt) * s + 2.0 * zeta / wt * c)) / k;
    let a1 = -e * omega / root * s;
    let b1 = e * (c - zeta / root * s);
    let c1 = (-1.0 / dt + e * ((omega / root + zeta / (dt * root)) * s + c / dt)) / k;
    let d1 = (1.0 - e * (zeta / root * s + c)) / (k * dt);
    let n = force.len();
    let (mut q, mut acc) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let (mut u, mut v) = (q0, v0);
    for i in 0..n {
        q.push(u);
        acc.push(force[i] - 2.0 * zeta * omega * v - k * u);
        if i + 1 < n {
            let (p0, p1) = (force[i], force[i + 1]);
            let next_u = a * u + b * v + cc * p0 + d * p1;
            let next_v = a1 * u + b1 * v + c1 * p0 + d1 * p1;
            u = next_u;
            v = next_v;
        }
    }
    (q, acc)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The exact recurrence: a constant force from rest settles on f/ω² with the closed-form
    /// overshoot, and a force P sin(πct/L) (one mode of a beam under a moving force) gives
    /// Frýba's one-mode closed form.
    #[test]
    fn sdof_recurrence_is_exact() {
        let (omega, zeta, dt) = (2.0 * PI * 3.0, 0.05, 1e-3);
        let force = vec![1.0; 4001];
        let (q, _) = sdof_piecewise_linear(omega, zeta, dt, &force, 0.0, 0.0);
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        for (i, &qi) in q.iter().enumerate().step_by(97) {
            let t = i as f64 * dt;
            // Step response of a damped oscillator from rest (the force is constant from t = 0).
            let exact = (1.0 - (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin()))
                / (omega * omega);
            assert!(
                (qi - exact).abs() < 1e-12 / (omega * omega),
                "t = {t}: {qi} against {exact}"
            );
        }
        let beam = crate::verify::reference::SimplySupportedBeam {
            span: 20.0,
            ei: 1e10,
            mass_per_length: 1e4,
            zeta: vec![0.02],
            modes: 1,
        };
        let (c, p) = (40.0, 1e5);
        let w1 = beam.omega(1);
        let dt = 1e-4;
        let steps = (beam.span / c / dt).round() as usize;
        let big_omega = PI * c / beam.span;
        // Modal force of the mass-normalised mode √(2/mL) sin(jπx/L) under P at x = ct.
        let scale = (2.0 / (beam.mass_per_length * beam.span)).sqrt();
        let force: Vec<f64> = (0..=steps)
            .map(|i| p * scale * (big_omega * i as f64 * dt).sin())
            .collect();
        let (q, acc) = sdof_piecewise_linear(w1, 0.02, dt, &force, 0.0, 0.0);
        let mid = scale; // the mode at midspan
        for i in (0..=steps).step_by(50) {
            let (w, _, a) = beam.moving_force(p, c, beam.span / 2.0, i as f64 * dt);
            // The force is a sine sampled every 1e-4 s: its linear interpolation errs by about
            // (ΩΔt)²/8 ≈ 5e-8 of the force (observed: 3e-8 of the deflection, 1e-7 of the peak
            // acceleration, 0.24 m/s²).
            assert!(
                (mid * q[i] - w).abs() < 1e-6 * w.abs().max(1e-6),
                "{i}: {} against {w}",
                mid * q[i]
            );
            assert!(
                (mid * acc[i] - a).abs() < 1e-6 * 0.24,
                "{i}: {} against {a}",
                mid * acc[i]
            );
        }
    }
}
