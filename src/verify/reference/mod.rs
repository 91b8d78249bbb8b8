//! Independent closed-form and semi-analytic references for moving loads (shared/references.md §3).
//!
//! Everything here is implemented from the formulas, not from the finite-element code, so that the
//! solver can be verified against it:
//!
//! * [`SimplySupportedBeam`]: modal superposition of Frýba's (1972) closed-form response of a simply
//!   supported Euler-Bernoulli beam to a constant force moving at constant speed, and of a row of
//!   such forces;
//! * [`dynamic_amplification`]: the undamped (or damped) dynamic amplification of midspan
//!   deflection as a function of the speed parameter α = c/(2 f1 L);
//! * [`resonance_speed`], [`cancellation_speed`]: resonance and cancellation speeds of a row of
//!   loads (paper Eq. 19; ERRI D214);
//! * [`rayleigh_coefficients`], [`rayleigh_zeta`]: Rayleigh damping (paper Eqs. 3-5);
//! * [`WinklerBeam`]: the infinite beam on a Winkler foundation under a moving constant load,
//!   static (Hetényi 1946), undamped steady state below the critical speed (Kenney 1954; Frýba
//!   1972) and any damping by numerical inverse Fourier transform.
//!
//! Conventions: SI units; a force P > 0 acts downward and the deflection w is positive downward
//! (Frýba's convention). For the simply supported beam t = 0 when the (first) load enters the span at
//! x = 0; loads travel in +x at constant speed c > 0.

use super::nan_max;
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------------
// Simply supported beam under moving forces
// ---------------------------------------------------------------------------------------------

/// A simply supported Euler-Bernoulli beam: span L (m), bending stiffness EI (N·m²), mass per
/// length m (kg/m), modal damping ratio of each mode `zeta[j-1]` (missing entries = 0, each must
/// satisfy 0 ≤ ζ < 1), number of modes used.
///
/// Modes φ_j(x) = sin(jπx/L), modal mass mL/2 (references.md §3).
#[derive(Clone, Debug, PartialEq)]
pub struct SimplySupportedBeam {
    pub span: f64,
    pub ei: f64,
    pub mass_per_length: f64,
    pub zeta: Vec<f64>,
    pub modes: usize,
}

impl SimplySupportedBeam {
    /// Circular frequency of mode j ≥ 1: ω_j = (jπ/L)² √(EI/m), rad/s
    /// (references.md §3: f_n = n²π/(2L²)·√(EI/m)).
    pub fn omega(&self, j: usize) -> f64 {
        let k = j as f64 * PI / self.span;
        k * k * (self.ei / self.mass_per_length).sqrt()
    }

    /// Natural frequency of mode j in Hz: f_j = ω_j / 2π.
    pub fn frequency(&self, j: usize) -> f64 {
        self.omega(j) / (2.0 * PI)
    }

    /// Static midspan deflection under P at midspan: P L³ / (48 EI).
    pub fn static_midspan(&self, p: f64) -> f64 {
        p * self.span.powi(3) / (48.0 * self.ei)
    }

    /// Damping ratio of mode j (missing entries are 0).
    fn zeta_of(&self, j: usize) -> f64 {
        let z = self.zeta.get(j - 1).copied().unwrap_or(0.0);
        assert!(
            (0.0..1.0).contains(&z),
            "modal damping ratio of mode {j} must satisfy 0 <= zeta < 1, got {z}"
        );
        z
    }

    /// Response (w, ẇ, ẅ) at x (0 ≤ x ≤ L) and time t to one constant force P at speed c > 0
    /// entering at t = 0 (Frýba 1972; references.md §3).
    ///
    /// w(x, t) = Σ_{j=1}^{modes} q_j(t) sin(jπx/L). While the load is on the span (0 ≤ t ≤ L/c),
    /// q̈_j + 2ζ_jω_j q̇_j + ω_j² q_j = F sin Ω_j t, F = 2P/(mL), Ω_j = jπc/L, from rest, whose
    /// solution is, with D = (ω_j² − Ω_j²)² + (2ζ_jω_jΩ_j)² and ω_dj = ω_j√(1 − ζ_j²),
    ///
    /// q_j(t) = (F/D)·{(ω_j² − Ω_j²) sin Ω_j t − 2ζ_jω_jΩ_j cos Ω_j t
    ///          + e^{−ζ_jω_j t}[2ζ_jω_jΩ_j cos ω_dj t + (Ω_j/ω_dj)(2ζ_j²ω_j² − ω_j² + Ω_j²) sin ω_dj t]};
    ///
    /// q̇_j is its exact derivative. Where this closed form loses accuracy by cancellation (√D <
    /// 10⁻³ ω_j², i.e. near the resonance Ω_j ≈ ω_j with ζ_j ≲ 5·10⁻⁴, and exactly singular at
    /// Ω_j = ω_j, ζ_j = 0) the same q_j is evaluated from the Duhamel integral in closed form,
    /// q_j = F ∫₀ᵗ h(t−τ) sin Ω_jτ dτ with h(u) = e^{−ζωu} sin(ω_d u)/ω_d, written with
    /// E(z) = (eᶻ − 1)/z, which is regular at the resonance (it gives the undamped resonant
    /// F/(2ω²)(sin ωt − ωt cos ωt)). After the load has left (t > L/c), free vibration from
    /// q_j(L/c), q̇_j(L/c). Before t = 0 everything is zero. The acceleration is taken from the
    /// modal equation itself, q̈_j = F sin(Ω_j t)·[0 ≤ t ≤ L/c] − 2ζ_jω_j q̇_j − ω_j² q_j (it is
    /// continuous at t = 0 and t = L/c because sin(jπ) = 0).
    pub fn moving_force(&self, p: f64, c: f64, x: f64, t: f64) -> (f64, f64, f64) {
        self.moving_forces(&[(0.0, p)], c, x, t)
    }

    /// A row of forces at speed c: `loads[k] = (d_k, P_k)`, d_k ≥ 0 the distance behind the first
    /// load; load k enters the span at t_k = d_k / c. Linear superposition of
    /// [`moving_force`](Self::moving_force) delayed by t_k (references.md §3, "Row of forces").
    ///
    /// Allocation-free, O(loads × modes) per call: the per-mode constants (and the exit state, the
    /// same for every load since all travel at c) are computed once per mode.
    pub fn moving_forces(&self, loads: &[(f64, f64)], c: f64, x: f64, t: f64) -> (f64, f64, f64) {
        assert!(c > 0.0, "the load speed must be positive, got {c}");
        let f_unit = 2.0 / (self.mass_per_length * self.span);
        let (mut w, mut wd, mut wdd) = (0.0, 0.0, 0.0);
        for j in 1..=self.modes {
            let phi = (j as f64 * PI * x / self.span).sin();
            if phi == 0.0 {
                continue;
            }
            let mode = Mode::new(self, j, c);
            let (mut q, mut qd, mut qdd) = (0.0, 0.0, 0.0);
            for &(d, p) in loads {
                let tau = t - d / c;
                if tau < 0.0 {
                    continue;
                }
                let (a, b, e) = mode.state(tau);
                q += p * a;
                qd += p * b;
                qdd += p * e;
            }
            let s = f_unit * phi;
            w += s * q;
            wd += s * qd;
            wdd += s * qdd;
        }
        (w, wd, wdd)
    }
}

/// How the on-span modal response is evaluated.
#[derive(Clone, Copy, Debug)]
enum OnSpan {
    /// Frýba's closed form, coefficients already divided by D (per unit modal force).
    Closed {
        a: f64,
        b: f64,
        c: f64,
        e: f64,
        c1: f64,
        e1: f64,
    },
    /// The Duhamel integral in closed form with E(z) = (eᶻ − 1)/z (near resonance).
    Duhamel,
}

/// Constants of one mode for a load at speed c, per unit modal force F = 1.
#[derive(Clone, Copy, Debug)]
struct Mode {
    omega: f64,
    sigma: f64,
    omega_d: f64,
    big_omega: f64,
    t_exit: f64,
    on: OnSpan,
    q_exit: f64,
    v_exit: f64,
}

impl Mode {
    fn new(beam: &SimplySupportedBeam, j: usize, c: f64) -> Mode {
        let zeta = beam.zeta_of(j);
        let omega = beam.omega(j);
        let big_omega = j as f64 * PI * c / beam.span;
        Mode::from_parameters(omega, zeta, big_omega, beam.span / c)
    }

    fn from_parameters(omega: f64, zeta: f64, big_omega: f64, t_exit: f64) -> Mode {
        let sigma = zeta * omega;
        let omega_d = omega * (1.0 - zeta * zeta).sqrt();
        let dw = omega * omega - big_omega * big_omega;
        let dz = 2.0 * zeta * omega * big_omega;
        let d = dw * dw + dz * dz;
        let on = if d.sqrt() >= 1e-3 * omega * omega {
            let a = dw / d;
            let b = -dz / d;
            let cc = dz / d;
            let e =
                (big_omega / omega_d) * (2.0 * zeta * zeta * omega * omega - omega * omega + big_omega * big_omega) / d;
            OnSpan::Closed {
                a,
                b,
                c: cc,
                e,
                c1: -sigma * cc + omega_d * e,
                e1: -sigma * e - omega_d * cc,
            }
        } else {
            OnSpan::Duhamel
        };
        let mut m = Mode {
            omega,
            sigma,
            omega_d,
            big_omega,
            t_exit,
            on,
            q_exit: 0.0,
            v_exit: 0.0,
        };
        let (q, v) = m.on_span(t_exit);
        m.q_exit = q;
        m.v_exit = v;
        m
    }

    /// (q, q̇) per unit modal force while the load is on the span, 0 ≤ τ ≤ L/c.
    fn on_span(&self, tau: f64) -> (f64, f64) {
        match self.on {
            OnSpan::Closed { .. } => self.on_span_closed(tau),
            OnSpan::Duhamel => self.on_span_duhamel(tau),
        }
    }

    /// Frýba's closed form (references.md §3) and its derivative. Only valid when `on` is Closed.
    fn on_span_closed(&self, tau: f64) -> (f64, f64) {
        let OnSpan::Closed { a, b, c, e, c1, e1 } = self.on else {
            unreachable!("closed-form coefficients requested for a near-resonant mode")
        };
        let (so, co) = (self.big_omega * tau).sin_cos();
        let (sd, cd) = (self.omega_d * tau).sin_cos();
        let ex = (-self.sigma * tau).exp();
        let q = a * so + b * co + ex * (c * cd + e * sd);
        let qd = self.big_omega * (a * co - b * so) + ex * (c1 * cd + e1 * sd);
        (q, qd)
    }

    /// The Duhamel integral q = ∫₀ᵗ h(t−τ) sin Ωτ dτ evaluated in closed form:
    /// with z± = −σ + i(ω_d ± Ω), G₊ = e^{−iΩt} E(z₊t), G₋ = e^{iΩt} E(z₋t),
    /// J_s = (t/2) Re(G₊ − G₋), J_c = (t/2) Im(G₋ − G₊), q = J_s/ω_d, q̇ = J_c − (σ/ω_d) J_s.
    fn on_span_duhamel(&self, t: f64) -> (f64, f64) {
        let zp = C64::new(-self.sigma * t, (self.omega_d + self.big_omega) * t);
        let zm = C64::new(-self.sigma * t, (self.omega_d - self.big_omega) * t);
        let (s, c) = (self.big_omega * t).sin_cos();
        let gp = C64::new(c, -s) * exprel(zp);
        let gm = C64::new(c, s) * exprel(zm);
        let js = 0.5 * t * (gp.re - gm.re);
        let jc = 0.5 * t * (gm.im - gp.im);
        (js / self.omega_d, jc - self.sigma / self.omega_d * js)
    }

    /// (q, q̇, q̈) per unit modal force at local time τ since the load entered.
    fn state(&self, tau: f64) -> (f64, f64, f64) {
        if tau < 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let w2 = self.omega * self.omega;
        if tau <= self.t_exit {
            let (q, qd) = self.on_span(tau);
            let force = (self.big_omega * tau).sin();
            (q, qd, force - 2.0 * self.sigma * qd - w2 * q)
        } else {
            let s = tau - self.t_exit;
            let ex = (-self.sigma * s).exp();
            let (sd, cd) = (self.omega_d * s).sin_cos();
            let (q0, v0) = (self.q_exit, self.v_exit);
            let q = ex * (q0 * cd + (v0 + self.sigma * q0) / self.omega_d * sd);
            let qd = ex * (v0 * cd - (w2 * q0 + self.sigma * v0) / self.omega_d * sd);
            (q, qd, -2.0 * self.sigma * qd - w2 * q)
        }
    }
}

/// Undamped (ζ = 0) or damped dynamic amplification of midspan deflection for one load at speed
/// parameter α = c/(2 f1 L) > 0: max over the whole history (on and off the span) of w(L/2, t)
/// divided by the exact static P L³/(48 EI) (so with one mode it tends to 96/π⁴ = 0.9855 as
/// α → 0). The same ζ is used for every one of the `modes` modes.
///
/// The result is dimensionless, so it is computed on a unit beam (L = EI = m = P = 1).
///
/// Sampling: the history is sampled on [0, L/c] and on one damped period 2π/ω_d1 of the free
/// vibration that follows. Because ω_dj = j² ω_d1 (same ζ for all modes) the free vibration is
/// periodic with that period when undamped, so one period covers "the whole history"; with
/// damping every modal component decays, so later periods are lower (in practice, not a proof).
/// The step is at most 1/24 of the period of the highest odd mode (even modes vanish at midspan)
/// and at least 2000 samples per part; every sampled local maximum within 5 % of the largest
/// sample is then refined by golden-section search on its two neighbouring intervals down to a
/// time bracket of 10⁻¹⁴ of the history, so the maximum is accurate to ~1e-12 relative (the
/// error of a refined smooth maximum is quadratic in the bracket) provided the grid separates the
/// local maxima, which the 1/24-period step ensures.
pub fn dynamic_amplification(alpha: f64, zeta: f64, modes: usize) -> f64 {
    assert!(alpha > 0.0, "alpha must be positive, got {alpha}");
    assert!(modes >= 1, "at least one mode");
    let beam = SimplySupportedBeam {
        span: 1.0,
        ei: 1.0,
        mass_per_length: 1.0,
        zeta: vec![zeta; modes],
        modes,
    };
    let c = alpha * 2.0 * beam.frequency(1) * beam.span;
    let x = 0.5 * beam.span;
    let f_unit = 2.0 / (beam.mass_per_length * beam.span);
    // Per-mode constants once (midspan: φ_j = sin(jπ/2), zero for even j).
    let set: Vec<(Mode, f64)> = (1..=modes)
        .filter(|j| j % 2 == 1)
        .map(|j| (Mode::new(&beam, j, c), f_unit * (j as f64 * PI * x / beam.span).sin()))
        .collect();
    let w = |t: f64| -> f64 { set.iter().map(|(m, s)| s * m.state(t).0).sum() };

    let t_on = beam.span / c;
    let t_free = 2.0 * PI / (beam.omega(1) * (1.0 - zeta * zeta).sqrt());
    let top = if modes % 2 == 1 { modes } else { modes - 1 };
    let h = 2.0 * PI / beam.omega(top) / 24.0;
    let n_on = ((t_on / h).ceil() as usize).max(2000);
    let n_free = ((t_free / h).ceil() as usize).max(2000);
    let mut times = Vec::with_capacity(n_on + n_free + 1);
    for i in 0..=n_on {
        times.push(t_on * i as f64 / n_on as f64);
    }
    for i in 1..=n_free {
        times.push(t_on + t_free * i as f64 / n_free as f64);
    }
    let values: Vec<f64> = times.iter().map(|&t| w(t)).collect();
    let best = values.iter().copied().fold(f64::NEG_INFINITY, nan_max);
    let margin = 0.05 * best.abs().max(1e-300);
    let mut result = best;
    let t_end = *times.last().unwrap();
    for i in 1..values.len() - 1 {
        if values[i] >= values[i - 1] && values[i] >= values[i + 1] && values[i] >= best - margin {
            let (_, v) = golden_max(&w, times[i - 1], times[i + 1], 1e-14 * t_end);
            result = nan_max(result, v);
        }
    }
    result / beam.static_midspan(1.0)
}

/// Golden-section search for the maximum of a unimodal f on [a, b]; stops when b − a ≤ tol.
fn golden_max(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> (f64, f64) {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        if f1 < f2 {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(x2);
        } else {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(x1);
        }
    }
    if f1 >= f2 { (x1, f1) } else { (x2, f2) }
}

/// Resonance speed of mode n (frequency f_n, Hz) for a regular row of loads at spacing d (m):
/// V_{n,i} = f_n d / i, i = 1, 2, … (paper Eq. 19; references.md §3). The time between loads is
/// then i periods of the mode.
pub fn resonance_speed(f_n: f64, d: f64, i: usize) -> f64 {
    assert!(i >= 1, "i must be at least 1");
    f_n * d / i as f64
}

/// Cancellation speed v_k = 2 f1 L / (2k − 1), k = 1, 2, … (references.md §3; ERRI D214): the
/// undamped free vibration of mode 1 left by one load vanishes. The undamped single-mode residual
/// amplitude is 2F α |cos(π/2α)| / (ω1² |1 − α²|) with α = c/(2 f1 L), which vanishes at
/// α = 1/(2k − 1) for k ≥ 2. For k = 1 (α = 1, the load crosses in half a period) it is 0/0 and
/// the limit is F π/(2ω1²) ≠ 0: k = 1 is the resonance of a single passage, not a cancellation.
pub fn cancellation_speed(f1: f64, span: f64, k: usize) -> f64 {
    assert!(k >= 1, "k must be at least 1");
    2.0 * f1 * span / (2 * k - 1) as f64
}

/// Rayleigh damping C = α0 M + α1 K (paper Eqs. 3-5): the coefficients (α0, α1) that give damping
/// ratio ζ_i at ω_i and ζ_j at ω_j, from ζ(ω) = α0/(2ω) + α1ω/2 at both, i.e. the 2×2 system
/// α0 + α1ω_i² = 2ζ_iω_i, α0 + α1ω_j² = 2ζ_jω_j:
/// α1 = 2(ζ_jω_j − ζ_iω_i)/(ω_j² − ω_i²), α0 = 2ω_iω_j(ζ_iω_j − ζ_jω_i)/(ω_j² − ω_i²).
/// With ζ_i = ζ_j = ζ: α0 = 2ζω_iω_j/(ω_i + ω_j), α1 = 2ζ/(ω_i + ω_j). Requires ω_i ≠ ω_j.
pub fn rayleigh_coefficients(zeta_i: f64, omega_i: f64, zeta_j: f64, omega_j: f64) -> (f64, f64) {
    assert!(omega_i != omega_j, "Rayleigh damping needs two distinct frequencies");
    let den = omega_j * omega_j - omega_i * omega_i;
    let a1 = 2.0 * (zeta_j * omega_j - zeta_i * omega_i) / den;
    let a0 = 2.0 * omega_i * omega_j * (zeta_i * omega_j - zeta_j * omega_i) / den;
    (a0, a1)
}

/// Damping ratio of Rayleigh damping at ω (paper Eq. 5): ζ(ω) = α0/(2ω) + α1ω/2. Its minimum is
/// √(α0α1) at ω = √(α0/α1).
pub fn rayleigh_zeta(alpha0: f64, alpha1: f64, omega: f64) -> f64 {
    alpha0 / (2.0 * omega) + alpha1 * omega / 2.0
}

// ---------------------------------------------------------------------------------------------
// Infinite beam on a Winkler foundation
// ---------------------------------------------------------------------------------------------

/// Infinite Euler-Bernoulli beam on a Winkler foundation: bending stiffness EI (N·m²), mass per
/// length m (kg/m), foundation modulus k (N/m per m), viscous foundation damping c (N·s/m per m).
/// A constant load P moves at speed v in +x; the steady state is a function of ξ = x − vt (ξ > 0
/// ahead of the load) and satisfies EI w'''' + m v² w'' − c v w' + k w = P δ(ξ)
/// (from EI w_xxxx + m w_tt + c w_t + k w = P δ(x − vt)). β = (k/4EI)^{1/4}.
#[derive(Clone, Debug, PartialEq)]
pub struct WinklerBeam {
    pub ei: f64,
    pub mass_per_length: f64,
    pub foundation: f64,
    /// c, N·s/m per m.
    pub damping: f64,
}

impl WinklerBeam {
    /// β = (k/4EI)^{1/4}, 1/m.
    pub fn beta(&self) -> f64 {
        (self.foundation / (4.0 * self.ei)).powf(0.25)
    }

    /// Critical speed v_cr = (4kEI/m²)^{1/4} (references.md §3).
    pub fn critical_speed(&self) -> f64 {
        (4.0 * self.foundation * self.ei / (self.mass_per_length * self.mass_per_length)).powf(0.25)
    }

    /// Static deflection (Hetényi 1946; references.md §3):
    /// w(ξ) = (Pβ/2k) e^{−β|ξ|}(cos βξ + sin β|ξ|).
    pub fn static_deflection(&self, p: f64, xi: f64) -> f64 {
        let beta = self.beta();
        p * beta / (2.0 * self.foundation) * static_shape(beta * xi)
    }

    /// Undamped steady state below v_cr (Kenney 1954; Frýba 1972; references.md §3): with
    /// α = v/v_cr < 1, a = √(1+α²), b = √(1−α²),
    /// w(ξ) = (Pβ/2k) e^{−βb|ξ|} [cos(βaξ)/b + sin(βa|ξ|)/a]. `None` at or above v_cr.
    /// (The damping field is ignored.)
    pub fn moving_undamped(&self, p: f64, v: f64, xi: f64) -> Option<f64> {
        let alpha = v.abs() / self.critical_speed();
        if alpha >= 1.0 {
            return None;
        }
        let beta = self.beta();
        let a = (1.0 + alpha * alpha).sqrt();
        let b = (1.0 - alpha * alpha).sqrt();
        let u = beta * xi;
        let shape = (-b * u.abs()).exp() * ((a * u).cos() / b + (a * u.abs()).sin() / a);
        Some(p * beta / (2.0 * self.foundation) * shape)
    }

    /// Steady state for any damping c ≥ 0 (and any speed below v_cr; with c > 0 speeds at or above
    /// v_cr are also accepted since the transform is then regular), by numerical quadrature of the
    /// inverse Fourier transform (references.md §3).
    ///
    /// Transform convention: w̃(κ) = ∫ w(ξ) e^{−iκξ} dξ, w(ξ) = (1/2π) ∫ w̃(κ) e^{iκξ} dκ, so
    /// w' ↦ iκw̃ and the equation above gives w̃(κ) = P/(EIκ⁴ − mv²κ² + k − i c v κ). With this
    /// sign the damped deflection lags: its peak is at ξ < 0, behind the load.
    ///
    /// Evaluation: with s = κ/β, u = βξ, α = v/v_cr, γ = cvβ/k, the denominator is
    /// k·Q(s), Q = s⁴/4 − α²s² + 1 − iγs, and w = (Pβ/2k)·(1/π)∫ e^{isu}/Q(s) ds. The static
    /// transform 1/(s⁴/4 + 1), whose inverse is the static shape, is subtracted; the remainder
    /// R = (α²s² + iγs)/(Q·(s⁴/4 + 1)) = O(s⁻⁶) is integrated as (2/π) Re ∫₀^S e^{isu} R ds
    /// (R(−s) = conj R(s)) by adaptive 16-point Gauss-Legendre bisection (panels ≤ 0.25 and ≤ 1.5/|u|,
    /// a break point at the peak s = √2 α, absolute tolerance 10⁻¹¹ of Pβ/2k), with S chosen
    /// from the bound |R| ≤ 32(α²s² + γs)/s⁸ (s² ≥ 8α²) so that the truncated tail is below
    /// 10⁻¹⁰ of Pβ/2k. Accuracy ~1e-10 relative to the static peak Pβ/2k (tested against the
    /// residue sum of the quartic's roots and against the undamped closed form).
    pub fn moving(&self, p: f64, v: f64, xi: f64) -> f64 {
        let beta = self.beta();
        let k = self.foundation;
        let alpha = v / self.critical_speed();
        let gamma = self.damping * v * beta / k;
        assert!(
            gamma != 0.0 || alpha.abs() < 1.0,
            "undamped steady state exists only below the critical speed (v/v_cr = {alpha})"
        );
        let u = beta * xi;
        let w0 = p * beta / (2.0 * k);
        if alpha == 0.0 && gamma == 0.0 {
            return w0 * static_shape(u);
        }
        w0 * (static_shape(u) + winkler_remainder(alpha, gamma, u))
    }
}

/// e^{−|u|}(cos u + sin|u|): the static Winkler shape in u = βξ, normalised by Pβ/2k.
fn static_shape(u: f64) -> f64 {
    (-u.abs()).exp() * (u.cos() + u.abs().sin())
}

/// (2/π) Re ∫₀^∞ e^{isu} R(s) ds, R = 1/Q − 1/(s⁴/4 + 1), Q = s⁴/4 − α²s² + 1 − iγs.
fn winkler_remainder(alpha: f64, gamma: f64, u: f64) -> f64 {
    let a2 = alpha * alpha;
    let g = gamma.abs();
    // Tail: (2/π) ∫_S^∞ 32(α²s² + γs)/s⁸ ds = (64/π)(α²/(5S⁵) + γ/(6S⁶)) ≤ 1e-10.
    let tail_tol = 0.5e-10;
    let s_a = (64.0 / PI * a2 / (5.0 * tail_tol)).powf(0.2);
    let s_g = (64.0 / PI * g / (6.0 * tail_tol)).powf(1.0 / 6.0);
    let s_max = s_a.max(s_g).max(8.0).max(3.0 * alpha.abs());
    let f = |s: f64| -> f64 {
        let s2 = s * s;
        let ds = 0.25 * s2 * s2 + 1.0;
        let q = C64::new(ds - a2 * s2, -gamma * s);
        let r = C64::new(a2 * s2, gamma * s) / (q * ds);
        let (sn, cs) = (s * u).sin_cos();
        cs * r.re - sn * r.im
    };
    let width = 0.25f64.min(1.5 / u.abs().max(1e-300));
    let peak = 2f64.sqrt() * alpha.abs();
    let tol = 1e-11 * PI / 2.0;
    let mut total = 0.0;
    let mut push_range = |a: f64, b: f64| {
        if b <= a {
            return;
        }
        let n = ((b - a) / width).ceil().max(1.0) as usize;
        let h = (b - a) / n as f64;
        for i in 0..n {
            let lo = a + h * i as f64;
            let hi = if i + 1 == n { b } else { lo + h };
            total += adaptive_gl(&f, lo, hi, tol * (hi - lo) / s_max);
        }
    };
    if peak > 0.0 && peak < s_max {
        push_range(0.0, peak);
        push_range(peak, s_max);
    } else {
        push_range(0.0, s_max);
    }
    2.0 / PI * total
}

/// 16-point Gauss-Legendre rule on [-1, 1] (nodes, weights), by Newton's method on P_16.
fn gauss_legendre16() -> ([f64; 16], [f64; 16]) {
    gauss_legendre::<16>()
}

fn gauss_legendre<const N: usize>() -> ([f64; N], [f64; N]) {
    let mut x = [0.0; N];
    let mut w = [0.0; N];
    let n = N as f64;
    for i in 0..N {
        let mut z = (PI * (i as f64 + 0.75) / (n + 0.5)).cos();
        let mut dp = 1.0;
        for it in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for k in 2..=N {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * z * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-15 && it > 0 {
                break;
            }
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    (x, w)
}

/// Gauss-Legendre on [a, b]: (integral, integral of |f|).
fn gl_panel(f: &dyn Fn(f64) -> f64, a: f64, b: f64, x: &[f64; 16], w: &[f64; 16]) -> (f64, f64) {
    let m = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let (mut s, mut sa) = (0.0, 0.0);
    for i in 0..16 {
        let v = w[i] * f(m + h * x[i]);
        s += v;
        sa += v.abs();
    }
    (s * h, sa * h)
}

/// Adaptive bisection with the 16-point Gauss-Legendre rule: a panel is accepted when the sum of
/// its halves differs from the whole by at most its share of the tolerance (or by no more than
/// rounding, 100 ε ∫|f|, so that an unreachable tolerance cannot make it subdivide forever).
fn adaptive_gl(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    let (x, w) = gauss_legendre16();
    let mut stack: Vec<(f64, f64, f64, f64, u32)> = vec![(a, b, gl_panel(f, a, b, &x, &w).0, tol, 0)];
    let mut total = 0.0;
    while let Some((lo, hi, whole, t, depth)) = stack.pop() {
        let mid = 0.5 * (lo + hi);
        let (left, la) = gl_panel(f, lo, mid, &x, &w);
        let (right, ra) = gl_panel(f, mid, hi, &x, &w);
        let diff = (left + right - whole).abs();
        if diff <= t || diff <= 100.0 * f64::EPSILON * (la + ra) || depth >= 30 {
            total += left + right;
        } else {
            stack.push((lo, mid, left, 0.5 * t, depth + 1));
            stack.push((mid, hi, right, 0.5 * t, depth + 1));
        }
    }
    total
}

// ---------------------------------------------------------------------------------------------
// A minimal complex number
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Copy, Debug, PartialEq)]
struct C64 {
    re: f64,
    im: f64,
}

impl C64 {
    const fn new(re: f64, im: f64) -> C64 {
        C64 { re, im }
    }
    fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    #[cfg(test)]
    fn exp(self) -> C64 {
        let e = self.re.exp();
        let (s, c) = self.im.sin_cos();
        C64::new(e * c, e * s)
    }
    fn scale(self, a: f64) -> C64 {
        C64::new(self.re * a, self.im * a)
    }
}

impl std::ops::Add for C64 {
    type Output = C64;
    fn add(self, o: C64) -> C64 {
        C64::new(self.re + o.re, self.im + o.im)
    }
}
impl std::ops::Sub for C64 {
    type Output = C64;
    fn sub(self, o: C64) -> C64 {
        C64::new(self.re - o.re, self.im - o.im)
    }
}
impl std::ops::Mul for C64 {
    type Output = C64;
    fn mul(self, o: C64) -> C64 {
        C64::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
}
impl std::ops::Mul<f64> for C64 {
    type Output = C64;
    fn mul(self, a: f64) -> C64 {
        self.scale(a)
    }
}
impl std::ops::Div for C64 {
    type Output = C64;
    fn div(self, o: C64) -> C64 {
        // Smith's algorithm.
        if o.re.abs() >= o.im.abs() {
            let r = o.im / o.re;
            let d = o.re + o.im * r;
            C64::new((self.re + self.im * r) / d, (self.im - self.re * r) / d)
        } else {
            let r = o.re / o.im;
            let d = o.re * r + o.im;
            C64::new((self.re * r + self.im) / d, (self.im * r - self.re) / d)
        }
    }
}
impl std::ops::Div<f64> for C64 {
    type Output = C64;
    fn div(self, a: f64) -> C64 {
        C64::new(self.re / a, self.im / a)
    }
}

/// E(z) = (eᶻ − 1)/z, regular at z = 0 (Taylor series for |z| < 0.5).
fn exprel(z: C64) -> C64 {
    if z.abs() < 0.5 {
        let mut term = C64::new(1.0, 0.0);
        let mut sum = term;
        for n in 1..40 {
            term = term * z / (n as f64 + 1.0);
            sum = sum + term;
            if term.abs() < 1e-18 * sum.abs() {
                break;
            }
        }
        sum
    } else {
        let (s, c) = z.im.sin_cos();
        let h = (0.5 * z.im).sin();
        let em1 = C64::new(z.re.exp_m1() * c - 2.0 * h * h, z.re.exp() * s);
        em1 / z
    }
}

// ---------------------------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------------------------

/// A simply supported Timoshenko beam: E, G, ρ, A, I and the shear area κA (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimoshenkoBeam {
    pub span: f64,
    pub young: f64,
    pub shear_modulus: f64,
    pub density: f64,
    pub area: f64,
    pub second_moment: f64,
    pub shear_area: f64,
}

impl TimoshenkoBeam {
    /// Circular frequency of the n-th bending mode (the lower, flexural branch), rad/s: the lower
    /// root in ω² of EI k⁴ − ω² (ρA + ρI k² (1 + E/(κG))) + ω⁴ ρ² I/(κG) = 0, k = nπ/L
    /// (Timoshenko, *Vibration Problems in Engineering*, 1955, §5.12; Han, Benaroya & Wei, JSV 225
    /// (1999), Eq. 60).
    pub fn omega(&self, n: usize) -> f64 {
        let k = n as f64 * PI / self.span;
        let kappa_g = self.shear_modulus * self.shear_area / self.area;
        let a = self.density * self.density * self.second_moment / kappa_g;
        let b = self.density * self.area + self.density * self.second_moment * k * k * (1.0 + self.young / kappa_g);
        let c = self.young * self.second_moment * k.powi(4);
        // Lower root of a x² − b x + c = 0, in the cancellation-free form.
        let x = 2.0 * c / (b + (b * b - 4.0 * a * c).max(0.0).sqrt());
        x.sqrt()
    }
}

/// Rayleigh-quotient correction of a simply supported beam's first frequency for supports at a
/// distance `e` below the neutral axis, one of them fixed horizontally and the other sliding:
/// the fixed support makes the whole beam translate along its axis by e·w'(0) as it bends, which
/// adds the kinetic energy ½ (mL) (e π/L)² ω² to the bending mode's ½ (mL/2) ω², so
/// ω² → ω² / (1 + 2π²e²/L²). Returns the factor on ω.
pub fn eccentric_support_factor(span: f64, e: f64) -> f64 {
    1.0 / (1.0 + 2.0 * PI * PI * e * e / (span * span)).sqrt()
}

#[cfg(test)]
mod tests;
