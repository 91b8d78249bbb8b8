//! Zero-phase low-pass filtering of time histories: a Butterworth filter of even order as a
//! cascade of second-order sections (bilinear transform with prewarping, RBJ audio-EQ form), run
//! forwards and backwards so that peaks keep their time. Used to compare and report deck
//! accelerations up to a frequency, as EN 1991-2 §6.4.6.3 counts modes up to max(30 Hz, 1.5 f1, f3).

use std::f64::consts::PI;

/// One second-order section, normalised (a0 = 1).
#[derive(Clone, Copy, Debug)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    fn lowpass(cutoff: f64, sample_rate: f64, q: f64) -> Biquad {
        let w0 = 2.0 * PI * cutoff / sample_rate;
        let (sin, cos) = w0.sin_cos();
        let alpha = sin / (2.0 * q);
        let a0 = 1.0 + alpha;
        let b0 = (1.0 - cos) / 2.0 / a0;
        Biquad {
            b: [b0, 2.0 * b0, b0],
            a: [-2.0 * cos / a0, (1.0 - alpha) / a0],
        }
    }

    /// Filters in place (direct form II transposed), from rest.
    fn run(&self, x: &mut [f64]) {
        let (mut z1, mut z2) = (0.0, 0.0);
        for v in x.iter_mut() {
            let input = *v;
            let y = self.b[0] * input + z1;
            z1 = self.b[1] * input - self.a[0] * y + z2;
            z2 = self.b[2] * input - self.a[1] * y;
            *v = y;
        }
    }
}

/// Quality factors of the sections of a Butterworth low-pass of even order `order`.
fn butterworth_q(order: usize) -> Vec<f64> {
    (0..order / 2)
        .map(|k| 1.0 / (2.0 * (PI * (2 * k + 1) as f64 / (2 * order) as f64).cos()))
        .collect()
}

/// Zero-phase Butterworth low-pass of even `order` (2, 4, 6 …) at `cutoff` Hz of a history
/// sampled every `dt` s: forwards, then backwards. The magnitude response is that of the filter
/// squared, |H(f)|² = 1/(1 + (f/f_c)^(2·order)), so the signal at the cutoff is halved. The history is
/// taken to start and end at rest (a passage does).
pub fn lowpass_zero_phase(x: &[f64], dt: f64, cutoff: f64, order: usize) -> Vec<f64> {
    let mut y = x.to_vec();
    let fs = 1.0 / dt;
    if !(cutoff > 0.0) || cutoff >= 0.5 * fs || order < 2 {
        return y;
    }
    let sections: Vec<Biquad> = butterworth_q(order - order % 2)
        .into_iter()
        .map(|q| Biquad::lowpass(cutoff, fs, q))
        .collect();
    for s in &sections {
        s.run(&mut y);
    }
    y.reverse();
    for s in &sections {
        s.run(&mut y);
    }
    y.reverse();
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(f: f64, dt: f64, n: usize) -> Vec<f64> {
        (0..n).map(|i| (2.0 * PI * f * i as f64 * dt).sin()).collect()
    }

    /// Amplitude in the middle of the record, away from the ends.
    fn amplitude(x: &[f64]) -> f64 {
        x[x.len() / 4..3 * x.len() / 4]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
    }

    #[test]
    fn butterworth_response_squared() {
        // Reference: |H(f)|² = 1/(1 + (f/fc)^8) for order 4 run twice (Butterworth 1930).
        let (dt, fc) = (1e-4, 100.0);
        for f in [10.0, 50.0, 100.0, 150.0, 200.0] {
            let y = lowpass_zero_phase(&sine(f, dt, 40_000), dt, fc, 4);
            let expected = 1.0 / (1.0 + (f / fc).powi(8));
            // The bilinear transform warps frequencies by tan(πf dt)/(πf dt) ≈ 1 + 3e-4 here.
            assert!(
                (amplitude(&y) - expected).abs() < 3e-3,
                "f = {f}: {} vs {expected}",
                amplitude(&y)
            );
        }
    }

    #[test]
    fn zero_phase_keeps_the_peak_time() {
        let dt = 1e-3;
        let x: Vec<f64> = (0..2000)
            .map(|i| (-((i as f64 - 1000.0) * dt / 0.05).powi(2)).exp())
            .collect();
        let y = lowpass_zero_phase(&x, dt, 40.0, 4);
        let peak = y
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|p| p.0)
            .unwrap();
        assert_eq!(peak, 1000);
    }

    #[test]
    fn constant_passes_unchanged() {
        let y = lowpass_zero_phase(&vec![1.0; 5000], 1e-3, 30.0, 4);
        assert!((y[2500] - 1.0).abs() < 1e-12);
    }
}
