//! One-third octave band spectra of computed histories, as plotted in railway vibration for deck
//! accelerations, wheel–rail forces and vehicle displacements.
//!
//! # Bands
//!
//! The bands are the base-10 one-third octave bands of IEC 61260-1: exact mid-band (centre)
//! frequencies f_c = 1000·10^{k/10} Hz for integer k (k = −30 is 1 Hz, k = −10 is 100 Hz) and
//! edges f_c·10^{∓1/20}, so that consecutive bands touch and ten bands make a decade. The
//! nominal labels (1.25, 1.6, 2, 2.5, … Hz) are not provided: the centres are the exact values
//! (1.2589…, 1.5849…, 1.9953…, …). A band holds the frequencies lower ≤ f < upper.
//!
//! # Convention
//!
//! [`third_octave`] filters the record with ideal rectangular band filters in frequency, applied
//! to the DFT of the whole record of N samples, T = NΔt: with X_k = Σ_n x_n e^{−2πikn/N} at
//! f_k = k/T, the band power is
//!
//! rms² = (1/N²)·Σ_{k: lower ≤ f_k < upper} c_k |X_k|²,
//!
//! c_k = 2 for 0 < k < N/2 (the bins at −f_k are counted with those at +f_k) and c_k = 1 at the
//! Nyquist bin k = N/2 of an even N. This is the mean square over the record duration of the
//! band-filtered history, rms² = (1/T)∫₀ᵀ x_band(t)² dt, in the unit of x squared. The DC bin
//! (f = 0) is in no band, so by Parseval the band powers of the bands covering (0, Nyquist]
//! add up to the variance of the samples, (1/N)Σ x_n² − x̄². The frequency resolution is 1/T:
//! a band narrower than that (0.2308·f_c < 1/T) may hold no bin at all and then reads 0;
//! [`ThirdOctave::bins`] gives the count.
//!
//! # Transient records
//!
//! A train passage is a transient: the response starts and ends (nearly) at rest, and the
//! record is longer than the passage. The band values are then RMS values **over the record**,
//! not over the passage: the energy in the band, ∫ x_band² dt, is fixed by the passage, but it is
//! divided by the record length T, so padding the record with rest (zeros) lowers every band
//! power in proportion (by 10·log10(T₂/T₁) dB). Spectra of passages, such as the one-third octave
//! band spectra of deck acceleration, wheel–rail force and vehicle displacements in the paper,
//! are of this kind, and are only comparable for the same record length (or after rescaling to
//! a common one); the record length belongs with the spectrum. For a stationary (periodic or
//! random) signal the band values do not depend on T beyond the statistical scatter.

use crate::signal::spectrum::complex_spectrum;

/// Reference acceleration of ISO 1683 for levels in dB: 1 µm/s².
pub const ACCELERATION_REFERENCE: f64 = 1e-6;

/// Reference velocity of ISO 1683 for levels in dB: 1 nm/s.
pub const VELOCITY_REFERENCE: f64 = 1e-9;

/// A base-10 one-third octave band (IEC 61260-1), frequencies in Hz.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// Exact mid-band frequency f_c = 1000·10^{k/10} Hz.
    pub centre: f64,
    /// Lower edge f_c·10^{−1/20} Hz (included in the band).
    pub lower: f64,
    /// Upper edge f_c·10^{1/20} Hz (excluded; the lower edge of the next band).
    pub upper: f64,
}

impl Band {
    /// Band number `k`: centre 1000·10^{k/10} Hz (k = 0 is 1 kHz, k = −30 is 1 Hz). The edges are
    /// computed as 10^{(60 + 2k ∓ 1)/20}, so the upper edge of band k and the lower edge of band
    /// k + 1 are the same floating-point number.
    pub fn from_index(k: i32) -> Band {
        let power = |twentieths: i32| 10f64.powf(f64::from(twentieths) / 20.0);
        Band {
            centre: power(60 + 2 * k),
            lower: power(59 + 2 * k),
            upper: power(61 + 2 * k),
        }
    }

    /// Bandwidth upper − lower = (10^{1/20} − 10^{−1/20})·f_c ≈ 0.2308·f_c, in Hz.
    pub fn bandwidth(&self) -> f64 {
        self.upper - self.lower
    }

    /// Whether `f` (Hz) lies in the band, lower ≤ f < upper.
    pub fn contains(&self, f: f64) -> bool {
        self.lower <= f && f < self.upper
    }
}

/// Band number k of the band containing the frequency `f` > 0 (Hz): lower ≤ f < upper.
fn index_of(f: f64) -> i32 {
    assert!(
        f > 0.0 && f.is_finite(),
        "frequency must be positive and finite, got {f}"
    );
    let mut k = (10.0 * f.log10() - 30.0 + 0.5).floor() as i32;
    // Settle the rounding of the logarithm against the edges as computed by `Band::from_index`.
    while f < Band::from_index(k).lower {
        k -= 1;
    }
    while f >= Band::from_index(k).upper {
        k += 1;
    }
    k
}

/// The band containing the frequency `f` (Hz, positive and finite): lower ≤ f < upper.
pub fn band_of(f: f64) -> Band {
    Band::from_index(index_of(f))
}

/// The bands covering [`f_lo`, `f_hi`] (Hz, 0 < f_lo ≤ f_hi), ascending: from the band containing
/// `f_lo` to the band containing `f_hi`. `bands(1.0, 100.0)` gives the 21 bands centred at
/// 1, 1.26, 1.58, …, 79.4, 100 Hz.
pub fn bands(f_lo: f64, f_hi: f64) -> Vec<Band> {
    assert!(f_lo <= f_hi, "band range [{f_lo}, {f_hi}] is empty");
    (index_of(f_lo)..=index_of(f_hi)).map(Band::from_index).collect()
}

/// One-third octave band spectrum of a history: see the module documentation for the convention.
#[derive(Clone, Debug, PartialEq)]
pub struct ThirdOctave {
    /// The bands, ascending.
    pub bands: Vec<Band>,
    /// RMS value over the record of the history filtered to each band, in the unit of the history.
    pub rms: Vec<f64>,
    /// Number of DFT bins (f_k = k/T, k ≥ 1, up to Nyquist) in each band; 0 where the band lies
    /// below the resolution 1/T or above the Nyquist frequency, and the band then reads 0.
    pub bins: Vec<usize>,
    /// Record duration T = NΔt in s, over which the RMS values are taken.
    pub duration: f64,
}

impl ThirdOctave {
    /// Levels 20·log10(rms/`reference`) in dB, band by band ([`level_db`]).
    pub fn levels_db(&self, reference: f64) -> Vec<f64> {
        self.rms.iter().map(|&r| level_db(r, reference)).collect()
    }

    /// RMS of the sum of the bands, √(Σ rms²): the RMS of the history filtered to the whole
    /// range of the bands.
    pub fn total_rms(&self) -> f64 {
        self.rms.iter().map(|r| r * r).sum::<f64>().sqrt()
    }
}

/// One-third octave band spectrum of the history `x` sampled every `dt` s, for the bands
/// covering [`f_lo`, `f_hi`] Hz ([`bands`]). Each band value is the RMS over the whole record of
/// `x` filtered by an ideal rectangular band filter: the bins of the DFT of the whole record
/// (no padding, no window) with lower ≤ f_k < upper, one-sided bins doubled except DC (never in a
/// band) and the Nyquist bin of an even length. Each band gets all its bins, whatever `f_lo` and
/// `f_hi`; bands above the Nyquist frequency 1/(2Δt) get only the bins up to it. An empty
/// history gives zeros.
pub fn third_octave(x: &[f64], dt: f64, f_lo: f64, f_hi: f64) -> ThirdOctave {
    assert!(dt > 0.0, "time step must be positive, got {dt}");
    let bands = bands(f_lo, f_hi);
    let n = x.len();
    let duration = n as f64 * dt;
    let (frequency, values) = complex_spectrum(x, dt, 0);
    // |U_k|² = Δt²|X_k|², so |X_k|²/N² = |U_k|²/T².
    let power: Vec<f64> = values
        .iter()
        .enumerate()
        .map(|(k, u)| {
            let twice = k > 0 && 2 * k != n;
            u.norm_sqr() / (duration * duration) * if twice { 2.0 } else { 1.0 }
        })
        .collect();
    let mut rms = Vec::with_capacity(bands.len());
    let mut bins = Vec::with_capacity(bands.len());
    for band in &bands {
        // Frequencies are ascending from f_0 = 0; every band has lower > 0, so the DC bin is in
        // none (the max(1) only makes that explicit).
        let start = frequency.partition_point(|&f| f < band.lower).max(1).min(power.len());
        let end = frequency.partition_point(|&f| f < band.upper).max(start);
        rms.push(power[start..end].iter().sum::<f64>().sqrt());
        bins.push(end - start);
    }
    ThirdOctave {
        bands,
        rms,
        bins,
        duration,
    }
}

/// Level 20·log10(`rms`/`reference`) in dB re `reference` (same unit as `rms`, positive);
/// f64::NEG_INFINITY for `rms` = 0.
pub fn level_db(rms: f64, reference: f64) -> f64 {
    debug_assert!(reference > 0.0, "reference must be positive, got {reference}");
    debug_assert!(rms >= 0.0, "an RMS value is not negative, got {rms}");
    if rms == 0.0 {
        f64::NEG_INFINITY
    } else {
        20.0 * (rms / reference).log10()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// splitmix64 uniform in (0, 1).
    struct Uniform(u64);
    impl Uniform {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }

        /// Standard normal (Box–Muller).
        fn normal(&mut self) -> f64 {
            let (u1, u2) = (self.next(), self.next());
            (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
        }
    }

    fn variance(x: &[f64]) -> f64 {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        x.iter().map(|v| v * v).sum::<f64>() / n - mean * mean
    }

    #[test]
    fn bands_from_1_to_100_hz() {
        let b = bands(1.0, 100.0);
        assert_eq!(b.len(), 21);
        assert!((b[0].centre - 1.0).abs() < 1e-12);
        assert!((b[1].centre - 1.258_925_411_794_167).abs() < 1e-12);
        assert!((b[10].centre - 10.0).abs() < 1e-12);
        assert!((b[18].centre - 63.095_734_448_019_32).abs() < 1e-11);
        assert!((b[20].centre - 100.0).abs() < 1e-12);
        for (i, band) in b.iter().enumerate() {
            let k = i as f64 - 30.0;
            assert!((band.centre / 10f64.powf(3.0 + k / 10.0) - 1.0).abs() < 1e-14);
            assert!((band.lower - band.centre * 10f64.powf(-0.05)).abs() < 1e-12 * band.centre);
            assert!((band.upper - band.centre * 10f64.powf(0.05)).abs() < 1e-12 * band.centre);
            assert!((band.bandwidth() / band.centre - 0.230_767_516_168_217_8).abs() < 1e-12);
        }
        for pair in b.windows(2) {
            assert!((pair[0].upper - pair[1].lower).abs() < 1e-12, "{pair:?}");
            assert!((pair[1].centre / pair[0].centre - 10f64.powf(0.1)).abs() < 1e-12);
        }
        // Just off the ends the range still starts and ends in the same bands.
        assert_eq!(bands(0.95, 105.0), b);
        assert_eq!(bands(10.0, 10.0).len(), 1);
    }

    #[test]
    fn band_of_a_frequency() {
        assert!((band_of(1.0).centre - 1.0).abs() < 1e-12);
        assert!((band_of(63.0).centre - 63.095_734_448_019_32).abs() < 1e-11);
        assert!((band_of(1000.0).centre - 1000.0).abs() < 1e-9);
        assert!((band_of(0.1).centre - 0.1).abs() < 1e-14);
        // An edge belongs to the band above it; just below it, to the band below.
        let ten = Band::from_index(-20);
        assert_eq!(band_of(ten.lower), ten);
        assert_eq!(band_of(ten.upper), Band::from_index(-19));
        assert_eq!(band_of(ten.upper * (1.0 - 1e-15)), ten);
        assert_eq!(band_of(ten.lower * (1.0 - 1e-15)), Band::from_index(-21));
        for f in [0.37, 2.0, 7.9, 11.2, 250.0, 3150.0] {
            let band = band_of(f);
            assert!(band.contains(f), "{f} Hz not in {band:?}");
        }
    }

    #[test]
    fn sine_falls_in_its_band_only() {
        // N = 4000, Δt = 1 ms: T = 4 s, Δf = 0.25 Hz; each sine completes a whole number of
        // periods in the record, so it falls on one bin and does not leak.
        let (dt, n, a) = (1e-3, 4000, 2.5);
        for f0 in [10.0, 11.0, 3.25, 79.0] {
            let x: Vec<f64> = (0..n)
                .map(|i| a * (2.0 * PI * f0 * i as f64 * dt + 0.3).sin())
                .collect();
            let s = third_octave(&x, dt, 1.0, 100.0);
            let home = band_of(f0);
            let mut found = false;
            for (band, &rms) in s.bands.iter().zip(&s.rms) {
                if *band == home {
                    found = true;
                    assert!(
                        (rms - a / 2f64.sqrt()).abs() < 1e-12,
                        "f0 = {f0}: rms {rms} in {band:?}"
                    );
                } else {
                    assert!(rms < 1e-12, "f0 = {f0}: leak {rms} in {band:?}");
                }
            }
            assert!(found);
            assert!((s.duration - 4.0).abs() < 1e-12);
        }
    }

    #[test]
    fn parseval_for_a_random_signal() {
        // Bands covering (0, Nyquist]: from the first bin Δf = 1/T to 1/(2Δt).
        let dt = 2e-3;
        let mut rng = Uniform(42);
        for n in [3000, 3001] {
            let x: Vec<f64> = (0..n).map(|_| rng.normal() * 0.7 + 0.2).collect();
            let df = 1.0 / (n as f64 * dt);
            let s = third_octave(&x, dt, df, 0.5 / dt);
            let total: f64 = s.rms.iter().map(|r| r * r).sum();
            let var = variance(&x);
            assert!((total - var).abs() < 1e-12 * var, "N = {n}: {total} vs {var}");
            assert!((s.total_rms() - var.sqrt()).abs() < 1e-12);
            // Every bin 1..=N/2 is in exactly one band.
            assert_eq!(s.bins.iter().sum::<usize>(), n / 2);
        }
    }

    #[test]
    fn white_noise_band_power_is_proportional_to_bandwidth() {
        // White noise of variance σ² spreads it evenly over (0, f_N]: a band entirely below the
        // Nyquist frequency f_N holds σ²·B/f_N on average, with a relative scatter of about
        // 1/√(number of bins) (≤ 8 % here, from 150 bins at 10 Hz).
        let (dt, n, sigma) = (1e-3, 1 << 16, 1.5);
        let mut rng = Uniform(7);
        let x: Vec<f64> = (0..n).map(|_| sigma * rng.normal()).collect();
        let s = third_octave(&x, dt, 10.0, 400.0);
        let nyquist = 0.5 / dt;
        let var = variance(&x);
        let mut ratios = Vec::new();
        for ((band, &rms), &bins) in s.bands.iter().zip(&s.rms).zip(&s.bins) {
            assert!(band.upper < nyquist && bins >= 150);
            let expected = var * band.bandwidth() / nyquist;
            let ratio = rms * rms / expected;
            assert!((0.7..1.3).contains(&ratio), "{band:?}: ratio {ratio}");
            ratios.push(ratio);
        }
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        assert!((mean - 1.0).abs() < 0.05, "mean ratio {mean}");
    }

    #[test]
    fn dc_offset_is_excluded() {
        let (dt, n, a, offset) = (1e-3, 4000, 1.0, 3.0);
        let f0 = 5.0;
        let sine: Vec<f64> = (0..n).map(|i| a * (2.0 * PI * f0 * i as f64 * dt).sin()).collect();
        let shifted: Vec<f64> = sine.iter().map(|v| v + offset).collect();
        // From the first bin (0.25 Hz) to Nyquist.
        let plain = third_octave(&sine, dt, 0.25, 500.0);
        let s = third_octave(&shifted, dt, 0.25, 500.0);
        for (p, q) in plain.rms.iter().zip(&s.rms) {
            assert!((p - q).abs() < 1e-12, "{p} vs {q}");
        }
        // The total is the RMS about the mean, not about zero.
        assert!((s.total_rms() - a / 2f64.sqrt()).abs() < 1e-12);
        // A constant has no band content at all.
        let constant = third_octave(&vec![offset; n], dt, 0.25, 500.0);
        assert!(constant.rms.iter().all(|&r| r < 1e-12));
    }

    #[test]
    fn transient_band_power_scales_with_the_record_length() {
        // One cycle of a Hann-windowed 20 Hz burst (zero mean) in a record of T, then padded with
        // rest to 2T: the band energy stays, the band power over the record halves.
        let dt = 1e-3;
        let burst: Vec<f64> = (0..200)
            .map(|i| {
                let t = i as f64 * dt;
                (PI * t / 0.2).sin().powi(2) * (2.0 * PI * 20.0 * t).sin()
            })
            .collect();
        let mut short = burst.clone();
        short.resize(2000, 0.0);
        let mut long = burst;
        long.resize(4000, 0.0);
        // Both from the first bin of the longer record (0.25 Hz) to Nyquist: the whole spectrum.
        let a = third_octave(&short, dt, 0.25, 500.0);
        let b = third_octave(&long, dt, 0.25, 500.0);
        assert!((b.duration / a.duration - 2.0).abs() < 1e-12);
        let (ea, eb) = (a.total_rms().powi(2), b.total_rms().powi(2));
        assert!((eb / ea - 0.5).abs() < 1e-12, "{ea} vs {eb}");
        // Band by band, where the band holds many bins of a smooth spectrum.
        let k = a.bands.iter().position(|band| *band == band_of(20.0)).unwrap();
        let ratio = (b.rms[k] / a.rms[k]).powi(2);
        assert!((ratio - 0.5).abs() < 0.02, "ratio {ratio}");
        let drop = level_db(a.rms[k], 1.0) - level_db(b.rms[k], 1.0);
        assert!((drop - 10.0 * 2f64.log10()).abs() < 0.1, "drop {drop} dB");
    }

    #[test]
    fn levels_in_db() {
        assert_eq!(level_db(0.0, 1e-6), f64::NEG_INFINITY);
        assert!((level_db(1e-6, 1e-6)).abs() < 1e-12);
        assert!((level_db(1e-3, 1e-6) - 60.0).abs() < 1e-12);
        assert!((level_db(2.0, 1.0) - 6.020_599_913_279_624).abs() < 1e-12);
        let s = ThirdOctave {
            bands: bands(1.0, 1.3),
            rms: vec![0.0, 0.1],
            bins: vec![1, 1],
            duration: 1.0,
        };
        let l = s.levels_db(ACCELERATION_REFERENCE);
        assert_eq!(l[0], f64::NEG_INFINITY);
        assert!((l[1] - 100.0).abs() < 1e-12);
    }

    #[test]
    fn short_record_leaves_low_bands_empty() {
        // T = 1 s: Δf = 1 Hz, so the bands below 1 Hz hold no bin and read 0 (−∞ dB).
        let dt = 1e-2;
        let x: Vec<f64> = (0..100).map(|i| (2.0 * PI * 3.0 * i as f64 * dt).cos()).collect();
        let s = third_octave(&x, dt, 0.3, 50.0);
        for ((band, &rms), &bins) in s.bands.iter().zip(&s.rms).zip(&s.bins) {
            if band.upper <= 1.0 {
                assert_eq!(bins, 0, "{band:?}");
                assert_eq!(rms, 0.0);
            }
        }
        assert_eq!(s.bins.iter().sum::<usize>(), 50);
        assert!(third_octave(&[], dt, 1.0, 10.0).rms.iter().all(|&r| r == 0.0));
    }
}
