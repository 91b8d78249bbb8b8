//! Checks of the track-unevenness generator (paper Eqs. 17-18, [`crate::excitation::unevenness`])
//! against references that do not come from its code: the PSD formula of paper Eq. 18 summed here,
//! discrete orthogonality of harmonics over one period, the χ² law of averaged periodograms
//! (quantiles computed here from the regularized incomplete gamma function), the exact fourth
//! moment of a sum of random-phase cosines, and the Kolmogorov-Smirnov test against the normal
//! law (and against the arcsine law of a single cosine, to show the test can fail).
//!
//! The ensemble checks fix their seeds, so each run is reproducible; their tolerances are 3
//! standard deviations of the statistic (or the 1 % critical value of the KS test), so a correct
//! generator passes each one with probability ≈ 99.7 % (99 %) over the choice of seeds.

use std::f64::consts::{PI, SQRT_2, TAU};

use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

use super::{Check, Measure, Settings, check, nan_max, timed};
use crate::case::{Amplitudes, Psd, Unevenness};
use crate::excitation::unevenness::Profile;
use crate::output::svg::{Plot, Series, Style};

/// Paper Eq. 18: S(k) = S0 (k/k0)^−w, S0 = 2π×10⁻⁸ m³, k0 = 1 rad/m, w = 3.5.
const PAPER_S0: f64 = TAU * 1e-8;
const PAPER_K0: f64 = 1.0;
const PAPER_W: f64 = 3.5;
/// The band assumed by the case schema (the paper gives none): wavelengths 50 m … 0.5 m.
const LONGEST_WAVELENGTH: f64 = 50.0;
const SHORTEST_WAVELENGTH: f64 = 0.5;
/// Point at which the ensembles over seeds are taken, m (arbitrary).
const ENSEMBLE_POINT: f64 = 17.3;
/// Kolmogorov's asymptotic 1 % critical value of √n·D (Smirnov's table: 1.628).
const KS_CRITICAL_1PC: f64 = 1.628;

/// Paper Eq. 18 written out here (independent of `excitation::unevenness::psd`), m³.
fn paper_s(k: f64) -> f64 {
    PAPER_S0 * (k / PAPER_K0).powf(-PAPER_W)
}

fn paper_psd() -> Psd {
    Psd::PowerLaw {
        s0: PAPER_S0,
        k0: PAPER_K0,
        w: PAPER_W,
    }
}

/// A synthesis grid commensurate with its period: k_min = 2π/50 m exactly, Δk = k_min/(j − ½),
/// M = round(99(j − ½)) harmonics, so k_m = k_min + (m − ½)Δk = (j − 1 + m)Δk sits on DFT bin
/// j − 1 + m of one period L = 2π/Δk and the profile is exactly L-periodic.
///
/// The schema's band 50 … 0.5 m itself is never commensurate: k_min/Δk = M/99 there, and
/// M/99 + ½ is never an integer. This grid ends at λ_min = 50/(1 + M/(j − ½)) m, within 0.2 % of
/// 0.5 m.
#[derive(Clone, Copy, Debug)]
struct Grid {
    k_min: f64,
    dk: f64,
    harmonics: usize,
    /// DFT bin of the first harmonic, j.
    first_bin: usize,
}

impl Grid {
    fn near_paper_band(j: usize) -> Grid {
        let half = j as f64 - 0.5;
        let k_min = TAU / LONGEST_WAVELENGTH;
        Grid {
            k_min,
            dk: k_min / half,
            harmonics: (99.0 * half).round() as usize,
            first_bin: j,
        }
    }

    fn k_max(&self) -> f64 {
        self.k_min + self.harmonics as f64 * self.dk
    }

    fn spec(&self, seed: u64, amplitudes: Amplitudes) -> Unevenness {
        Unevenness {
            psd: paper_psd(),
            band: [self.k_min, self.k_max()],
            harmonics: self.harmonics,
            seed,
            amplitudes,
        }
    }

    /// k_m = k_min + (m − ½)Δk, m = 1 … M (Eq. 17 on midpoints), computed here.
    fn wavenumbers(&self) -> impl Iterator<Item = f64> + '_ {
        (1..=self.harmonics).map(|m| self.k_min + (m as f64 - 0.5) * self.dk)
    }

    /// Samples per period: a power of two above twice the highest bin, so no sum or difference
    /// of two harmonics' bins aliases onto 0 (or onto each other).
    fn samples_per_period(&self) -> usize {
        (2 * (self.first_bin + self.harmonics)).next_power_of_two()
    }
}

// ---------------------------------------------------------------------------------------------
// Special functions, written here and unit-tested against tables.

/// ln Γ(x) for x > 0: shifted up to x ≥ 15 by Γ(x + 1) = xΓ(x), then Stirling's series through
/// the B₁₄ term (truncation error < 10⁻¹⁸ there).
fn ln_gamma(x: f64) -> f64 {
    let mut shift = 0.0;
    let mut z = x;
    while z < 15.0 {
        shift += z.ln();
        z += 1.0;
    }
    let r = 1.0 / (z * z);
    // B_2n / (2n(2n − 1)), n = 1 … 7.
    let series = (1.0 / 12.0
        + r * (-1.0 / 360.0
            + r * (1.0 / 1260.0 + r * (-1.0 / 1680.0 + r * (1.0 / 1188.0 + r * (-691.0 / 360_360.0 + r / 156.0))))))
        / z;
    (z - 0.5) * z.ln() - z + 0.5 * TAU.ln() + series - shift
}

/// Regularized incomplete gamma functions (P(a, x), Q(a, x) = 1 − P), a > 0, x ≥ 0: the series
/// for x < a + 1, Lentz's continued fraction for Q otherwise (Numerical Recipes §6.2). Each is
/// computed directly where it is small, so neither loses digits to 1 − (≈1).
fn gamma_pq(a: f64, x: f64) -> (f64, f64) {
    const EPS: f64 = 1e-16;
    const TINY: f64 = 1e-300;
    if x <= 0.0 {
        return (0.0, 1.0);
    }
    let prefactor = (-x + a * x.ln() - ln_gamma(a)).exp();
    if x < a + 1.0 {
        let mut ap = a;
        let mut term = 1.0 / a;
        let mut sum = term;
        for _ in 0..10_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * EPS {
                break;
            }
        }
        let p = sum * prefactor;
        (p, 1.0 - p)
    } else {
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < EPS {
                break;
            }
        }
        let q = prefactor * h;
        (1.0 - q, q)
    }
}

/// χ²_ν CDF: P(ν/2, x/2).
fn chi2_cdf(nu: f64, x: f64) -> f64 {
    gamma_pq(0.5 * nu, 0.5 * x).0
}

/// χ²_ν quantile: the x with P(ν/2, x/2) = p, by bisection (the CDF is monotone) to round-off.
fn chi2_quantile(nu: f64, p: f64) -> f64 {
    let mut lo = 0.0;
    let mut hi = nu + 10.0 * (2.0 * nu).sqrt() + 10.0;
    while chi2_cdf(nu, hi) < p {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if chi2_cdf(nu, mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Standard normal CDF Φ(x) = ½(1 + erf(x/√2)), with erf(z) = P(½, z²) (A&S 6.5.16-17): accurate
/// to ~10⁻¹⁵ absolute, better than the 1.5×10⁻⁷ of A&S 7.1.26.
fn normal_cdf(x: f64) -> f64 {
    let (_, q) = gamma_pq(0.5, 0.5 * x * x);
    if x >= 0.0 { 1.0 - 0.5 * q } else { 0.5 * q }
}

/// Kolmogorov-Smirnov statistic D = sup |F_n − F| of a sample against a continuous CDF.
fn ks_statistic(sample: &[f64], cdf: impl Fn(f64) -> f64) -> f64 {
    let mut sorted = sample.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as f64;
    sorted
        .iter()
        .enumerate()
        .map(|(i, &z)| {
            let f = cdf(z);
            ((i + 1) as f64 / n - f).max(f - i as f64 / n)
        })
        .fold(0.0, nan_max)
}

/// CDF of √2 cos φ, φ uniform (a single random-phase cosine of unit variance): the arcsine law
/// F(x) = ½ + arcsin(x/√2)/π on |x| ≤ √2.
fn arcsine_cdf(x: f64) -> f64 {
    let r = x / SQRT_2;
    if r <= -1.0 {
        0.0
    } else if r >= 1.0 {
        1.0
    } else {
        0.5 + r.asin() / PI
    }
}

/// sup_x |F_arcsine(x) − Φ(x)|: a grid of step 10⁻³ over [−4, 4] brackets the maximum
/// (the difference is smooth inside ±√2), then a golden-section search refines it to round-off.
fn arcsine_normal_distance() -> f64 {
    let diff = |x: f64| (arcsine_cdf(x) - normal_cdf(x)).abs();
    let step = 1e-3;
    let (mut best_x, mut best) = (0.0, 0.0);
    for i in -4000..=4000 {
        let x = i as f64 * step;
        let d = diff(x);
        if d.is_nan() {
            return f64::NAN;
        }
        if d > best {
            (best_x, best) = (x, d);
        }
    }
    let (mut a, mut b) = (best_x - step, best_x + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if diff(c) > diff(d) {
            b = d;
        } else {
            a = c;
        }
    }
    nan_max(best, diff(0.5 * (a + b)))
}

// ---------------------------------------------------------------------------------------------
// Moments of a sum of independent random-phase cosines.

/// Exact central moments (μ2, μ4, μ6, μ8) of u = Σ A_m cos φ_m, φ_m independent uniform.
///
/// One cosine of amplitude A has E[(A cos φ)^{2j}] = A^{2j} C(2j, j)/4^j: A²/2, 3A⁴/8, 5A⁶/16,
/// 35A⁸/128. Its cumulants follow (symmetric law, odd ones 0), cumulants of independent terms
/// add, and the moments of the sum are recomposed: μ4 = κ4 + 3κ2², μ6 = κ6 + 15κ4κ2 + 15κ2³,
/// μ8 = κ8 + 28κ6κ2 + 35κ4² + 210κ4κ2² + 105κ2⁴. In particular μ4 = 3(ΣA²/2)² − (3/8)ΣA⁴, so the
/// kurtosis is μ4/μ2² = 3 − (3/2)ΣA⁴/(ΣA²)².
fn cosine_sum_moments(amplitudes: &[f64]) -> [f64; 4] {
    let moments = |k2: f64, k4: f64, k6: f64, k8: f64| {
        [
            k2,
            k4 + 3.0 * k2 * k2,
            k6 + 15.0 * k4 * k2 + 15.0 * k2.powi(3),
            k8 + 28.0 * k6 * k2 + 35.0 * k4 * k4 + 210.0 * k4 * k2 * k2 + 105.0 * k2.powi(4),
        ]
    };
    let (mut k2, mut k4, mut k6, mut k8) = (0.0, 0.0, 0.0, 0.0);
    for &a in amplitudes {
        let a2 = a * a;
        let m2 = a2 / 2.0;
        let m4 = 3.0 * a2 * a2 / 8.0;
        let m6 = 5.0 * a2.powi(3) / 16.0;
        let m8 = 35.0 * a2.powi(4) / 128.0;
        let c4 = m4 - 3.0 * m2 * m2;
        let c6 = m6 - 15.0 * m4 * m2 + 30.0 * m2.powi(3);
        let c8 = m8 - 28.0 * c6 * m2 - 35.0 * c4 * c4 - 210.0 * c4 * m2 * m2 - 105.0 * m2.powi(4);
        k2 += m2;
        k4 += c4;
        k6 += c6;
        k8 += c8;
    }
    moments(k2, k4, k6, k8)
}

/// Standard deviation of the sample kurtosis b2 = m4/m2² over n draws (delta method; for a
/// symmetric law the sample-mean correction enters only at higher order):
/// n Var(b2) ≈ μ8/μ2⁴ − μ4²/μ2⁴ − 4μ4μ6/μ2⁵ + 4μ4³/μ2⁶ (24 for a Gaussian).
fn kurtosis_sd([m2, m4, m6, m8]: [f64; 4], n: usize) -> f64 {
    let v = m8 / m2.powi(4) - m4 * m4 / m2.powi(4) - 4.0 * m4 * m6 / m2.powi(5) + 4.0 * m4.powi(3) / m2.powi(6);
    (v / n as f64).sqrt()
}

/// Sample mean and kurtosis m4/m2² (moments about the sample mean).
fn sample_kurtosis(xs: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let (m2, m4) = xs.iter().fold((0.0, 0.0), |(s2, s4), &x| {
        let d = (x - mean) * (x - mean);
        (s2 + d, s4 + d * d)
    });
    (m4 / n) / (m2 / n).powi(2)
}

/// Deterministic amplitudes A_m = √(2 S(k_m) Δk) on midpoints of `band`, from the formula here.
fn deterministic_amplitudes(s: impl Fn(f64) -> f64, band: [f64; 2], harmonics: usize) -> Vec<f64> {
    let dk = (band[1] - band[0]) / harmonics as f64;
    (0..harmonics)
        .map(|m| (2.0 * s(band[0] + (m as f64 + 0.5) * dk) * dk).sqrt())
        .collect()
}

/// u(x0) of `count` realisations with deterministic amplitudes, seeds seed0, seed0 + 1, …,
/// through the production evaluator [`Profile::at`] (table error < 10⁻⁵σ, immaterial here).
fn ensemble(psd: &Psd, band: [f64; 2], harmonics: usize, seed0: u64, count: usize) -> Vec<f64> {
    (0..count as u64)
        .map(|r| {
            Profile::new(&Unevenness {
                psd: psd.clone(),
                band,
                harmonics,
                seed: seed0 + r,
                amplitudes: Amplitudes::Deterministic,
            })
            .at(ENSEMBLE_POINT)
        })
        .collect()
}

/// One-sided periodogram of one period sampled at P points: Ŝ(bΔk) = 2|U_b|²/(P²Δk).
fn periodogram(u: &[f64], dk: f64) -> Vec<f64> {
    let p = u.len();
    let mut buf: Vec<Complex64> = u.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(p).process(&mut buf);
    let scale = 2.0 / (p as f64 * p as f64 * dk);
    buf.iter().map(|z| z.norm_sqr() * scale).collect()
}

pub fn checks(settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    let quick = settings.quick;
    timed(&mut out, |out| deterministic_period(out, quick));
    timed(&mut out, |out| random_periodograms(out, quick));
    timed(&mut out, |out| seed_ensembles(out, quick));
    out
}

/// One deterministic realisation over one period: its variance against the discrete sum of the
/// spectrum, and its mean.
fn deterministic_period(out: &mut Vec<Check>, quick: bool) {
    let grid = Grid::near_paper_band(if quick { 4 } else { 21 });
    let profile = Profile::new(&grid.spec(7, Amplitudes::Deterministic));
    let p = grid.samples_per_period();
    let x0 = -13.7;
    let u = profile.sample(x0, TAU / grid.dk / p as f64, p);
    let mean = u.iter().sum::<f64>() / p as f64;
    let variance = u.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / p as f64;
    let discrete: f64 = grid.wavenumbers().map(|k| paper_s(k) * grid.dk).sum();
    out.push(check(
        "unevenness.deterministic_variance",
        &format!(
            "variance of one deterministic-amplitude profile (paper Eq. 18 spectrum, {} harmonics, \
                 λ = 50 … {:.4} m, commensurate grid) over exactly one period L = 2π/Δk = {:.2} m, \
                 {p} samples from x = {x0} m",
            grid.harmonics,
            TAU / grid.k_max(),
            TAU / grid.dk
        ),
        "Σ S(k_m)Δk with S = S0(k/k0)^−w (paper Eq. 18) on k_m = k_min + (m − ½)Δk, summed here; \
             A_m = √(2S(k_m)Δk) and discrete orthogonality of the harmonics over one period",
        variance,
        discrete,
        "m²",
        Measure::Relative,
        1e-9,
        "an exact identity on a commensurate grid sampled above twice the highest bin (no sum or \
             difference of bins aliases); only round-off (~1e-15) remains",
    ));
    let sigma = discrete.sqrt();
    out.push(check(
        "unevenness.mean_zero",
        "mean of the same profile over the same period, relative to σ",
        "Eq. 17 has no k = 0 term: Σ_j cos(k_m x_j) = 0 over a period for every harmonic bin ≠ 0",
        mean / sigma,
        0.0,
        "",
        Measure::Absolute,
        1e-12,
        "exact zero up to round-off of the FFT synthesis and the sum (~1e-16 of σ)",
    ));
}

/// Random amplitudes: averaged periodograms against the χ² law, the fraction of bins in its 95
/// % band and the mean ratio.
fn random_periodograms(out: &mut Vec<Check>, quick: bool) {
    let realisations: u64 = if quick { 8 } else { 16 };
    let grid = Grid::near_paper_band(if quick { 11 } else { 41 });
    let p = grid.samples_per_period();
    let mut average = vec![0.0; p];
    for r in 0..realisations {
        let profile = Profile::new(&grid.spec(1000 + r, Amplitudes::Random));
        let u = profile.sample(0.0, TAU / grid.dk / p as f64, p);
        for (acc, e) in average.iter_mut().zip(periodogram(&u, grid.dk)) {
            *acc += e / realisations as f64;
        }
    }
    let nu = 2.0 * realisations as f64;
    let (lo, hi) = (chi2_quantile(nu, 0.025), chi2_quantile(nu, 0.975));
    let bins = grid.harmonics;
    let ratios: Vec<f64> = (grid.first_bin..grid.first_bin + bins)
        .map(|b| nu * average[b] / paper_s(b as f64 * grid.dk))
        .collect();
    let inside = ratios.iter().filter(|&&r| (lo..=hi).contains(&r)).count();
    let k: Vec<f64> = (grid.first_bin..grid.first_bin + bins)
        .map(|b| b as f64 * grid.dk)
        .collect();
    let target: Vec<f64> = k.iter().map(|&k| paper_s(k)).collect();
    let mut plot = Plot::new(
        format!("Unevenness PSD: average of {realisations} periodograms against the target, 95 % χ² band"),
        "wavenumber k (rad/m)",
        "one-sided PSD S(k) (m³/rad)",
    );
    plot.x_log = true;
    plot.y_log = true;
    plot.series.push(Series {
        label: format!("hst, random amplitudes ({bins} bins)"),
        x: k.clone(),
        y: (grid.first_bin..grid.first_bin + bins).map(|b| average[b]).collect(),
        style: Style::Points,
    });
    plot.series
        .push(Series::line("target, paper Eq. 18", k.clone(), target.clone()));
    for (q, name) in [(lo, "2.5 %"), (hi, "97.5 %")] {
        plot.series.push(Series {
            label: format!("χ²_{nu} {name} quantile × S/ν"),
            x: k.clone(),
            y: target.iter().map(|s| s * q / nu).collect(),
            style: Style::Dashed,
        });
    }
    let fraction = inside as f64 / bins as f64;
    let binomial_sd = (0.95 * 0.05 / bins as f64).sqrt();
    out.push(
        check(
            "unevenness.welch_chi2_rate",
            &format!(
                "random amplitudes, average of {realisations} one-period periodograms (rectangular \
                 window, one realisation per seed, {bins} harmonic bins): fraction of bins with νŜ/S \
                 inside the 95 % χ²_ν band [{lo:.3}, {hi:.3}], ν = {nu}"
            ),
            "νŜ/S ~ χ²_ν, ν = 2R, on the synthesis grid (a_m, b_m independent N(0, SΔk), no leakage); \
             quantiles from the regularized incomplete gamma function, here",
            fraction,
            0.95,
            "",
            Measure::Absolute,
            3.0 * binomial_sd,
            &format!("3 binomial sd √(0.95·0.05/{bins}) = {binomial_sd:.4}: the bins are independent"),
        )
        .with_plot(plot),
    );
    let mean_ratio = ratios.iter().sum::<f64>() / bins as f64;
    let mut ratio_plot = Plot::new(
        format!("Unevenness PSD: νŜ/S per bin against the χ²_{nu} law"),
        "wavenumber k (rad/m)",
        "νŜ/S",
    );
    ratio_plot.x_log = true;
    ratio_plot.series.push(Series {
        label: format!("hst, {bins} bins"),
        x: k.clone(),
        y: ratios.clone(),
        style: Style::Points,
    });
    ratio_plot.hlines.push((lo, format!("2.5 % quantile {lo:.2}")));
    ratio_plot.hlines.push((nu, format!("mean ν = {nu}")));
    ratio_plot.hlines.push((hi, format!("97.5 % quantile {hi:.2}")));
    let mean_sd = (2.0 * nu / bins as f64).sqrt();
    out.push(
        check(
            "unevenness.welch_mean_ratio",
            "same estimate: mean over the bins of νŜ/S (a level error the band fraction hardly sees)",
            "E[χ²_ν] = ν",
            mean_ratio,
            nu,
            "",
            Measure::Absolute,
            3.0 * mean_sd,
            &format!(
                "3 sd of a mean of {bins} independent χ²_ν: 3√(2ν/{bins}) = {:.3}",
                3.0 * mean_sd
            ),
        )
        .with_plot(ratio_plot),
    );
}

/// Ensembles over seeds at one point (deterministic amplitudes, random phases): the kurtosis
/// against its exact value, the approach to the Gaussian, and the Kolmogorov-Smirnov test that
/// accepts it and one that must reject a single harmonic.
fn seed_ensembles(out: &mut Vec<Check>, quick: bool) {
    let count = if quick { 2000 } else { 20_000 };
    let paper_band = [TAU / LONGEST_WAVELENGTH, TAU / SHORTEST_WAVELENGTH];
    for (harmonics, seed0) in [(4usize, 100_000u64), (64, 200_000)] {
        let u = ensemble(&paper_psd(), paper_band, harmonics, seed0, count);
        let moments = cosine_sum_moments(&deterministic_amplitudes(paper_s, paper_band, harmonics));
        let exact = moments[1] / (moments[0] * moments[0]);
        let sd = kurtosis_sd(moments, count);
        out.push(check(
            &format!("unevenness.gaussian_kurtosis_m{harmonics}"),
            &format!(
                "kurtosis of u({ENSEMBLE_POINT} m) over {count} seeds, {harmonics} deterministic-amplitude \
                 harmonics of the paper Eq. 18 spectrum on λ = 50 … 0.5 m"
            ),
            "u = Σ A_m cos(φ_m), φ_m independent uniform: E[u⁴]/E[u²]² = 3 − (3/2)ΣA⁴/(ΣA²)², \
             A_m² = 2S(k_m)Δk from Eq. 18 here",
            sample_kurtosis(&u),
            exact,
            "",
            Measure::Absolute,
            3.0 * sd,
            &format!(
                "3 sd of the sample kurtosis, sd = {sd:.4} from the delta method with the exact \
                 moments μ2 … μ8 of the cosine sum (√(24/n) = {:.4} for a Gaussian)",
                (24.0 / count as f64).sqrt()
            ),
        ));
    }

    // Equal amplitudes (w = 0, a flat spectrum): the paper spectrum concentrates its variance in
    // the first few harmonics, so its sum is far from Gaussian at any affordable M (kurtosis
    // 2.47 at M = 256, 2.85 at 1000); a flat one has kurtosis 3 − 3/(2M).
    const FLAT_S0: f64 = 1e-6;
    let flat = Psd::PowerLaw {
        s0: FLAT_S0,
        k0: 1.0,
        w: 0.0,
    };
    let large = 256;
    let sigma = (deterministic_amplitudes(|_| FLAT_S0, paper_band, large)
        .iter()
        .map(|a| a * a)
        .sum::<f64>()
        / 2.0)
        .sqrt();
    let z: Vec<f64> = ensemble(&flat, paper_band, large, 300_000, count)
        .iter()
        .map(|u| u / sigma)
        .collect();
    let critical = KS_CRITICAL_1PC / (count as f64).sqrt();
    {
        let exact = 3.0 - 1.5 / large as f64;
        let sd = (24.0 / count as f64).sqrt();
        let paper_kurtosis = |harmonics: usize| {
            let m = cosine_sum_moments(&deterministic_amplitudes(paper_s, paper_band, harmonics));
            m[1] / (m[0] * m[0])
        };
        out.push(check(
            "unevenness.kurtosis_approaches_gaussian",
            &format!(
                "kurtosis of u({ENSEMBLE_POINT} m) over {count} seeds, {large} equal-amplitude harmonics \
                 (exact 3 − 3/(2M) = {exact:.5}; the paper spectrum on 50 … 0.5 m approaches 3 far \
                 more slowly, exact {:.3} at M = 256, {:.3} at 1000, {:.3} at 4000)",
                paper_kurtosis(256),
                paper_kurtosis(1000),
                paper_kurtosis(4000)
            ),
            "the Gaussian value 3 (central limit theorem)",
            sample_kurtosis(&z),
            3.0,
            "",
            Measure::Absolute,
            3.0 * sd + (3.0 - exact),
            &format!(
                "3 sd of a Gaussian sample kurtosis, 3√(24/n) = {:.4}, plus the exact deficit 3/(2M)",
                3.0 * sd
            ),
        ));
    }
    out.push(check(
        "unevenness.gaussian_ks",
        &format!(
            "Kolmogorov-Smirnov D of u({ENSEMBLE_POINT} m)/σ over {count} seeds, {large} equal-amplitude \
             harmonics, against Φ (σ² = ΣA²/2 from the PSD here)"
        ),
        "the standard normal law; Φ from the incomplete gamma function here",
        ks_statistic(&z, normal_cdf),
        0.0,
        "",
        Measure::Absolute,
        critical,
        &format!("1 % critical value of D, 1.628/√n = {critical:.4} (Kolmogorov)"),
    ));
    {
        // M = 1: u/σ = √2 cos φ follows the arcsine law; D tends to its distance from Φ.
        // D∞ − 1.628/√n > 1.628/√n needs n > 1124: keep n ≥ 2000 in every setting.
        let ks_count = count.max(2000);
        let band = paper_band;
        let sigma = deterministic_amplitudes(paper_s, band, 1)[0] / SQRT_2;
        let z: Vec<f64> = ensemble(&paper_psd(), band, 1, 400_000, ks_count)
            .iter()
            .map(|u| u / sigma)
            .collect();
        let d = ks_statistic(&z, normal_cdf);
        let limit = arcsine_normal_distance();
        let critical = KS_CRITICAL_1PC / (ks_count as f64).sqrt();
        let mut c = check(
            "unevenness.ks_detects_non_gaussian",
            &format!(
                "the same KS test with a single harmonic ({ks_count} seeds) must reject normality: \
                 D = {d:.4} against the 1 % critical value {critical:.4}"
            ),
            "arcsine law of √2 cos φ: D → sup|F_arcsine − Φ| (computed here)",
            d,
            limit,
            "",
            Measure::Absolute,
            critical,
            "|D − D∞| ≤ sup|F_n − F_arcsine| ≤ 1.628/√n at 1 %; and D must exceed the 1 % critical value \
             for Φ",
        );
        c.passed &= d > critical;
        out.push(c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(quick: bool) {
        let start = std::time::Instant::now();
        let all = checks(Settings { quick });
        println!("quick = {quick}: {:.3} s", start.elapsed().as_secs_f64());
        for c in all {
            println!(
                "{} computed {:.6e} expected {:.6e} error {:.3e} tol {:.3e} {}",
                c.id, c.computed, c.expected, c.error, c.tolerance, c.passed
            );
            assert!(c.passed, "{c:?}");
        }
    }

    #[test]
    fn checks_pass() {
        run(true);
    }

    /// The full setting (`hst verify`), ~10× the ensembles: `cargo test -- --ignored`.
    #[test]
    #[ignore = "the full setting, about 10 times the ensembles; `hst verify` runs it"]
    fn full_checks_pass() {
        run(false);
    }

    #[test]
    fn ln_gamma_matches_factorials() {
        assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-14);
        assert!((ln_gamma(1.0)).abs() < 1e-14);
        assert!((ln_gamma(8.0) - 5040f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(0.25) - 3.625_609_908_221_908_f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(50.5) - (ln_gamma(49.5) + 49.5f64.ln())).abs() < 1e-12);
    }

    #[test]
    fn chi2_quantiles_match_tables() {
        // Standard tables (3 decimals).
        let cases = [
            (16.0, 0.025, 6.908),
            (16.0, 0.975, 28.845),
            (32.0, 0.025, 18.291),
            (32.0, 0.975, 49.480),
            (10.0, 0.95, 18.307),
            (10.0, 0.05, 3.940),
        ];
        for (nu, p, table) in cases {
            let q = chi2_quantile(nu, p);
            assert!((q - table).abs() < 6e-4, "χ²_{nu}({p}) = {q} vs {table}");
        }
        // ν = 2: exponential, x = −2 ln(1 − p) exactly.
        for p in [0.01, 0.5, 0.975] {
            let q = chi2_quantile(2.0, p);
            assert!((q / (-2.0 * (1.0 - p).ln()) - 1.0).abs() < 1e-12, "ν = 2, p = {p}");
        }
        // ν = 1: the square of a normal quantile, z(0.975) = 1.959963984540054.
        let z = 1.959_963_984_540_054;
        assert!((chi2_quantile(1.0, 0.95) / (z * z) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn normal_cdf_matches_erfc() {
        // Python math.erfc: ½ erfc(−x/√2).
        let cases = [
            (0.0, 0.5),
            (0.5, 0.691_462_461_274_013_1),
            (1.0, 0.841_344_746_068_542_9),
            (1.96, 0.975_002_104_851_779_5),
            (-2.5, 0.006_209_665_325_776_139),
            (3.0, 0.998_650_101_968_369_9),
            (-5.0, 2.866_515_718_791_946e-7),
        ];
        for (x, expected) in cases {
            let f = normal_cdf(x);
            assert!((f - expected).abs() < 1e-13, "Φ({x}) = {f} vs {expected}");
        }
        // Relative accuracy in the far tail.
        assert!((normal_cdf(-5.0) / 2.866_515_718_791_946e-7 - 1.0).abs() < 1e-10);
    }

    #[test]
    fn arcsine_distance_matches_hand_value() {
        // Python grid search (step 1e-5): sup |F_arcsine − Φ| = 0.0971061 at x = 0.8414.
        assert!((arcsine_normal_distance() - 0.097_106_083).abs() < 1e-8);
    }

    #[test]
    fn cosine_sum_moments_match_quadrature() {
        // One cosine: the moments themselves.
        let [m2, m4, m6, m8] = cosine_sum_moments(&[2.0]);
        assert!((m2 - 2.0).abs() < 1e-14 && (m4 - 6.0).abs() < 1e-13);
        assert!((m6 - 20.0).abs() < 1e-12 && (m8 - 70.0).abs() < 1e-11);
        // Two cosines of amplitudes 1 and 0.6: the trapezoidal rule on a periodic trigonometric
        // polynomial of degree 8 is exact with 32 points per angle.
        let (a, b) = (1.0, 0.6);
        let n = 32;
        let mut q = [0.0; 4];
        for i in 0..n {
            for j in 0..n {
                let u = a * (TAU * i as f64 / n as f64).cos() + b * (TAU * j as f64 / n as f64).cos();
                for (r, acc) in q.iter_mut().enumerate() {
                    *acc += u.powi(2 * (r as i32 + 1)) / (n * n) as f64;
                }
            }
        }
        let m = cosine_sum_moments(&[a, b]);
        for r in 0..4 {
            assert!(
                (m[r] / q[r] - 1.0).abs() < 1e-13,
                "moment {}: {} vs {}",
                2 * r + 2,
                m[r],
                q[r]
            );
        }
        // Kurtosis formula 3 − (3/2)ΣA⁴/(ΣA²)².
        let k = m[1] / (m[0] * m[0]);
        let s2 = a * a + b * b;
        assert!((k - (3.0 - 1.5 * (a.powi(4) + b.powi(4)) / (s2 * s2))).abs() < 1e-14);
        // Many equal amplitudes: the Gaussian sd √(24/n) of the sample kurtosis.
        let sd = kurtosis_sd(cosine_sum_moments(&[1.0; 100_000]), 1000);
        assert!((sd / (24.0f64 / 1000.0).sqrt() - 1.0).abs() < 1e-3);
    }

    #[test]
    fn ks_statistic_of_a_regular_grid() {
        // The quantile grid (i − ½)/n of the uniform law has D = 1/(2n).
        let n = 50;
        let xs: Vec<f64> = (0..n).map(|i| (i as f64 + 0.5) / n as f64).collect();
        let d = ks_statistic(&xs, |x| x.clamp(0.0, 1.0));
        assert!((d - 0.5 / n as f64).abs() < 1e-15);
    }
}
