//! Fourier spectra of computed histories: the continuous Fourier transform
//! U(f) = ∫ u(t) e^{-2πift} dt approximated by the DFT of the samples,
//! U(f_k) ≈ Δt·Σ_n u_n e^{-2πikn/N}, f_k = k/(NΔt), for the one-sided range k = 0..=N/2.
//!
//! The transform keeps the units of the continuous one (the unit of `u` times s), so the
//! transform of a response to a force divided by that of the force is the frequency response
//! function: for a displacement response to a force, the receptance in m/N. The history is taken
//! to be zero outside the record (a passage starts and ends at rest); zero padding only refines
//! the frequency spacing, it adds no resolution beyond 1/(record length).

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

/// One-sided amplitude spectrum |U(f)| of a history.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Spectrum {
    /// Frequencies f_k = k/(NΔt), k = 0..=N/2, in Hz, evenly spaced from 0.
    pub frequency: Vec<f64>,
    /// |U(f_k)| in the unit of the history times s (m·s for a displacement; for a frequency
    /// response function such as the receptance, m/N). Not doubled: U(−f) = conj U(f).
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// Amplitude spectrum of complex values at `frequency` (Hz), for instance the frequency
    /// response function of [`transfer`]; the amplitude is |value| in the unit of the values.
    pub fn from_complex(frequency: Vec<f64>, values: &[Complex64]) -> Spectrum {
        debug_assert_eq!(frequency.len(), values.len());
        Spectrum {
            frequency,
            amplitude: values.iter().map(|v| v.norm()).collect(),
        }
    }

    /// Frequency spacing Δf = 1/(NΔt) in Hz (0 for fewer than two bins).
    pub fn frequency_step(&self) -> f64 {
        match self.frequency.as_slice() {
            [f0, f1, ..] => f1 - f0,
            _ => 0.0,
        }
    }
}

/// Transform length for zero padding: the next power of two ≥ max(`len`, `min_len`).
pub fn padded_len(len: usize, min_len: usize) -> usize {
    len.max(min_len).max(1).next_power_of_two()
}

/// One-sided complex transform U(f_k) = Δt·Σ_n x_n e^{-2πikn/N}, k = 0..=N/2, of the history `x`
/// sampled every `dt` s, zero padded to the transform length N = max(`len`, x.len()) (so `len`
/// = 0 means no padding). Returns the frequencies f_k = k/(NΔt) in Hz and U(f_k) in the unit
/// of `x` times s. Empty for an empty history.
pub fn complex_spectrum(x: &[f64], dt: f64, len: usize) -> (Vec<f64>, Vec<Complex64>) {
    debug_assert!(dt > 0.0, "time step must be positive, got {dt}");
    let n = len.max(x.len());
    if x.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let mut buffer: Vec<Complex64> = x.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    buffer.resize(n, Complex64::new(0.0, 0.0));
    FftPlanner::new().plan_fft_forward(n).process(&mut buffer);
    buffer.truncate(n / 2 + 1);
    for u in &mut buffer {
        *u *= dt;
    }
    let df = 1.0 / (n as f64 * dt);
    let frequency = (0..buffer.len()).map(|k| k as f64 * df).collect();
    (frequency, buffer)
}

/// Amplitude |U(f_k)| = Δt·|Σ_n x_n e^{-2πikn/N}| of the history `x` sampled every `dt` s, with
/// N = x.len(): the one-sided amplitude of the continuous Fourier transform, in the unit of
/// `x` times s, at f_k = k/(NΔt) Hz, k = 0..=N/2. For the response to a 1 N impulse this is
/// the receptance amplitude in m/N.
pub fn fourier_amplitude(x: &[f64], dt: f64) -> Spectrum {
    let (frequency, values) = complex_spectrum(x, dt, 0);
    Spectrum::from_complex(frequency, &values)
}

/// [`fourier_amplitude`] of `x` padded with zeros to [`padded_len`]`(x.len(), min_len)`
/// samples, the next power of two ≥ max(x.len(), `min_len`): a finer frequency spacing
/// Δf = 1/(NΔt) Hz on the same underlying transform.
pub fn fourier_amplitude_padded(x: &[f64], dt: f64, min_len: usize) -> Spectrum {
    let (frequency, values) = complex_spectrum(x, dt, padded_len(x.len(), min_len));
    Spectrum::from_complex(frequency, &values)
}

/// Frequency response function H(f_k) = U(f_k)/F(f_k) of a `response` to a `force`, both
/// sampled every `dt` s from the same instant, each zero padded to
/// [`padded_len`]`(max(lengths), min_len)` (always a power of two; `min_len` = 0 pads only to
/// the next one). The complex values are `rustfft::num_complex::Complex64`. Returns the frequencies in Hz and H in the unit of
/// the response per unit of the force (m/N for a displacement: the receptance).
///
/// Where the force has no content, |F| ≤ 1e-12·max|F| (for instance at f = k/T for a
/// rectangular pulse of duration T), H is undefined and returned as NaN.
pub fn transfer(response: &[f64], force: &[f64], dt: f64, min_len: usize) -> (Vec<f64>, Vec<Complex64>) {
    let n = padded_len(response.len().max(force.len()), min_len);
    let (frequency, u) = complex_spectrum(response, dt, n);
    let (_, f) = complex_spectrum(force, dt, n);
    if response.is_empty() || force.is_empty() {
        return (Vec::new(), Vec::new());
    }
    let f_max = f.iter().fold(0.0f64, |m, v| m.max(v.norm()));
    let h = u
        .iter()
        .zip(&f)
        .map(|(&u, &f)| {
            if f.norm() > 1e-12 * f_max {
                u / f
            } else {
                Complex64::new(f64::NAN, f64::NAN)
            }
        })
        .collect();
    (frequency, h)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sinc(u: f64) -> f64 {
        if u == 0.0 { 1.0 } else { (PI * u).sin() / (PI * u) }
    }

    #[test]
    fn rectangular_pulse_is_a_sinc() {
        // Reference: ∫₀ᵀ A e^{-2πift} dt has modulus A·T·|sinc(fT)| (any table of transforms).
        // The DFT of the samples A at n = 0..M−1 is exactly A·Δt·|sin(πfT)/sin(πfΔt)| (the
        // rectangle rule), so its relative error is πfΔt/sin(πfΔt) − 1 = (πfΔt)²/6 + …, from
        // 6e-7 at 1 Hz to 0.11 at 244 Hz here: the discretisation, nothing else, which is
        // checked to round-off.
        let (dt, height, m, n) = (1e-3, 2.5, 50, 4096);
        let duration = m as f64 * dt;
        let mut x = vec![0.0; n];
        x[..m].fill(height);
        let s = fourier_amplitude(&x, dt);
        assert_eq!(s.frequency.len(), n / 2 + 1);
        assert!((s.frequency_step() - 1.0 / (n as f64 * dt)).abs() < 1e-12);
        assert!((s.amplitude[0] - height * duration).abs() < 1e-12);
        for k in [1, 10, 50, 123, 300, 1000] {
            let f = s.frequency[k];
            let exact = height * duration * sinc(f * duration).abs();
            let x = PI * f * dt;
            let discretisation = x / x.sin() - 1.0;
            let error = s.amplitude[k] / exact - 1.0;
            assert!(
                (error - discretisation).abs() < 1e-9,
                "f = {f} Hz: relative error {error:e}, discretisation {discretisation:e}"
            );
        }
    }

    #[test]
    fn parseval_holds_to_round_off() {
        // Σ x_n² Δt = Σ_{all N bins} |U_k|² Δf; the one-sided sum counts the bins 1..N/2−1 twice.
        let dt = 2e-3;
        for n in [1000, 1001] {
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    let t = i as f64 * dt;
                    (2.0 * PI * 3.3 * t).sin() + 0.4 * (2.0 * PI * 41.0 * t).cos() * (-t).exp() + 0.1
                })
                .collect();
            let energy: f64 = x.iter().map(|v| v * v).sum::<f64>() * dt;
            let s = fourier_amplitude(&x, dt);
            let last = s.amplitude.len() - 1;
            let spectral: f64 = s
                .amplitude
                .iter()
                .enumerate()
                .map(|(k, a)| {
                    let twice = k > 0 && !(n % 2 == 0 && k == last);
                    a * a * if twice { 2.0 } else { 1.0 }
                })
                .sum::<f64>()
                * s.frequency_step();
            assert!(
                (energy - spectral).abs() < 1e-12 * energy,
                "N = {n}: {energy} vs {spectral}"
            );
        }
    }

    #[test]
    fn sine_peaks_at_its_frequency() {
        // A sine of amplitude A on a bin, f0 = k0/(NΔt), has |U(f0)| = A·NΔt/2 exactly and
        // nothing elsewhere.
        let (dt, n, k0, a) = (1e-3, 2000, 20, 3.0);
        let f0 = k0 as f64 / (n as f64 * dt);
        let x: Vec<f64> = (0..n).map(|i| a * (2.0 * PI * f0 * i as f64 * dt).sin()).collect();
        let s = fourier_amplitude(&x, dt);
        let argmax = (0..s.amplitude.len())
            .max_by(|&i, &j| s.amplitude[i].total_cmp(&s.amplitude[j]))
            .unwrap();
        assert_eq!(argmax, k0);
        assert!((s.frequency[argmax] - 10.0).abs() < 1e-12);
        assert!((s.amplitude[k0] - a * n as f64 * dt / 2.0).abs() < 1e-10);
        let leak = s
            .amplitude
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != k0)
            .fold(0.0f64, |m, (_, v)| m.max(*v));
        assert!(leak < 1e-10, "leakage {leak}");
    }

    #[test]
    fn padding_refines_the_spacing_on_the_same_transform() {
        let dt = 1e-3;
        let x: Vec<f64> = (0..1000).map(|i| (-(i as f64) * dt * 5.0).exp()).collect();
        let coarse = fourier_amplitude(&x, dt);
        let fine = fourier_amplitude_padded(&x, dt, 3000);
        assert_eq!(padded_len(1000, 3000), 4096);
        assert_eq!(fine.frequency.len(), 2049);
        // Padding to 4096 samples does not put the 1000-sample bins on the fine grid except at
        // f = 0 and where k·4096/1000 is whole (k = 125 → 512).
        assert!((fine.amplitude[0] - coarse.amplitude[0]).abs() < 1e-12);
        assert!((fine.frequency[512] - coarse.frequency[125]).abs() < 1e-9);
        assert!((fine.amplitude[512] - coarse.amplitude[125]).abs() < 1e-12);
    }

    #[test]
    fn transfer_of_a_spring_is_its_flexibility() {
        // u = F/k sample by sample: H = 1/k at every frequency where the force has content.
        let k = 4.0e6;
        let dt = 1e-3;
        let force: Vec<f64> = (0..500).map(|i| if i < 10 { 1.0 } else { 0.0 }).collect();
        let response: Vec<f64> = force.iter().map(|f| f / k).collect();
        let (frequency, h) = transfer(&response, &force, dt, 0);
        assert_eq!(frequency.len(), 257);
        let mut defined = 0;
        for v in &h {
            if v.re.is_finite() {
                defined += 1;
                assert!((v - Complex64::new(1.0 / k, 0.0)).norm() < 1e-18);
            }
        }
        // The DFT of a 10-sample pulse in N = 512 vanishes where 10k/512 is whole: on the
        // one-sided grid only at the Nyquist bin k = 256 (Σ (−1)ⁿ over 10 samples = 0).
        assert_eq!(defined, 256);
        assert!(h[256].re.is_nan());
    }
}
