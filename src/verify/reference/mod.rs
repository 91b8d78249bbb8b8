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
mod tests {

    use super::*;

    /// A 20 m span with f1 = 5 Hz, m = 15 t/m.
    fn beam(zeta: Vec<f64>, modes: usize) -> SimplySupportedBeam {
        let span: f64 = 20.0;
        let m = 1.5e4;
        let f1 = 5.0;
        let r = 2.0 * span * span * f1 / PI; // √(EI/m)
        SimplySupportedBeam {
            span,
            ei: m * r * r,
            mass_per_length: m,
            zeta,
            modes,
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// Reference: references.md §3, f_n = n²π/(2L²)·√(EI/m); and the mode shape sin(jπx/L)
    /// satisfying EI φ'''' = m ω² φ (finite differences).
    #[test]
    fn omega_formula() {
        let b = beam(vec![], 5);
        assert!(rel(b.frequency(1), 5.0) < 1e-14);
        for j in 1..=6usize {
            let f_ref = (j * j) as f64 * PI / (2.0 * b.span * b.span) * (b.ei / b.mass_per_length).sqrt();
            assert!(rel(b.frequency(j), f_ref) < 1e-14, "f_{j}");
            assert!(rel(b.omega(j), 2.0 * PI * f_ref) < 1e-14);
            assert!(rel(b.omega(j), (j * j) as f64 * b.omega(1)) < 1e-14);
            // EI φ'''' − m ω² φ = 0 by a 5-point fourth difference at x = 0.37 L.
            let phi = |x: f64| (j as f64 * PI * x / b.span).sin();
            let x = 0.37 * b.span;
            let h = 0.01;
            let d4 =
                (phi(x + 2.0 * h) - 4.0 * phi(x + h) + 6.0 * phi(x) - 4.0 * phi(x - h) + phi(x - 2.0 * h)) / h.powi(4);
            let lhs = b.ei * d4;
            let rhs = b.mass_per_length * b.omega(j).powi(2) * phi(x);
            assert!(rel(lhs, rhs) < 1e-4, "mode {j}: {lhs} vs {rhs}");
        }
        assert!(rel(b.static_midspan(1e5), 1e5 * 8000.0 / (48.0 * b.ei)) < 1e-15);
    }

    /// The numerical helpers: 16-point Gauss-Legendre is exact for degree 31; E(z) continuous
    /// across the |z| = 0.5 switch.
    #[test]
    fn helpers() {
        let (x, w) = gauss_legendre16();
        assert!((w.iter().sum::<f64>() - 2.0).abs() < 1e-14);
        for p in 0..32 {
            let num: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(p)).sum();
            let exact = if p % 2 == 1 { 0.0 } else { 2.0 / (p as f64 + 1.0) };
            assert!((num - exact).abs() < 1e-14, "degree {p}: {num} vs {exact}");
        }
        for &(re, im) in &[(0.3, 0.39), (-0.2, 0.45), (0.0, 0.4999), (0.1, -0.48)] {
            let z = C64::new(re, im);
            let direct = (z.exp() - C64::new(1.0, 0.0)) / z;
            assert!((exprel(z) - direct).abs() < 1e-14);
        }
        assert!((exprel(C64::new(0.0, 0.0)) - C64::new(1.0, 0.0)).abs() == 0.0);
    }

    /// Second formula for the modal response: Frýba's closed form against the Duhamel integral
    /// in E(z) form, and both against RK4 integration of the modal equation (ODE of references.md §3).
    #[test]
    fn modal_closed_form_vs_duhamel_vs_rk4() {
        // (ω, ζ, Ω): off resonance, damped, near resonance, exact undamped resonance.
        let cases = [
            (10.0, 0.0, 3.0),
            (10.0, 0.05, 6.0),
            (10.0, 0.02, 10.0),
            (10.0, 0.3, 25.0),
            (10.0, 0.0, 10.0),
            (10.0, 1e-5, 10.0 * (1.0 + 1e-6)),
        ];
        for &(om, z, big) in &cases {
            let t_exit = 2.0;
            let m = Mode::from_parameters(om, z, big, t_exit);
            let closed_ok = matches!(m.on, OnSpan::Closed { .. });
            // RK4 of q̈ + 2ζω q̇ + ω² q = sin Ωt from rest.
            let dt = 1e-4;
            let rhs = |t: f64, q: f64, v: f64| (v, (big * t).sin() - 2.0 * z * om * v - om * om * q);
            let (mut q, mut v, mut t) = (0.0, 0.0, 0.0);
            let scale = 1.0 / (om * om);
            let mut worst: f64 = 0.0;
            for step in 1..=20000 {
                let (k1q, k1v) = rhs(t, q, v);
                let (k2q, k2v) = rhs(t + dt / 2.0, q + dt / 2.0 * k1q, v + dt / 2.0 * k1v);
                let (k3q, k3v) = rhs(t + dt / 2.0, q + dt / 2.0 * k2q, v + dt / 2.0 * k2v);
                let (k4q, k4v) = rhs(t + dt, q + dt * k3q, v + dt * k3v);
                q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
                v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
                t = step as f64 * dt;
                if step % 500 == 0 {
                    let (qd, vd) = m.on_span_duhamel(t);
                    worst = nan_max(nan_max(worst, (qd - q).abs() / scale), (vd - v).abs() / (scale * om));
                    if closed_ok {
                        let (qc, vc) = m.on_span_closed(t);
                        worst = nan_max(nan_max(worst, (qc - q).abs() / scale), (vc - v).abs() / (scale * om));
                        assert!((qc - qd).abs() / scale < 1e-12, "closed vs Duhamel q at {t}");
                        assert!((vc - vd).abs() / (scale * om) < 1e-12, "closed vs Duhamel v");
                    }
                }
            }
            assert!(worst < 1e-9, "case {:?}: RK4 difference {worst}", (om, z, big));
        }
        // Exact undamped resonance: q = (sin ωt − ωt cos ωt)/(2ω²).
        let m = Mode::from_parameters(10.0, 0.0, 10.0, 2.0);
        assert!(matches!(m.on, OnSpan::Duhamel));
        for &t in &[0.01f64, 0.3, 1.7] {
            let exact = ((10.0 * t).sin() - 10.0 * t * (10.0 * t).cos()) / 200.0;
            assert!((m.on_span(t).0 - exact).abs() < 1e-15, "t = {t}");
        }
    }

    /// Frýba 1972 / references.md §3: the response is continuous (w, ẇ, and ẅ since sin jπ = 0)
    /// when the load leaves the span at t = L/c.
    #[test]
    fn continuity_at_exit() {
        let b = beam(vec![0.02, 0.01, 0.03, 0.0, 0.02, 0.01], 6);
        let p = 1.7e5;
        for &alpha in &[0.15, 0.6, 1.0, 1.7] {
            let c = alpha * 2.0 * b.frequency(1) * b.span;
            let t_exit = b.span / c;
            for &x in &[0.5 * b.span, 0.3 * b.span] {
                let eps = 1e-11 * t_exit;
                let lo = b.moving_force(p, c, x, t_exit - eps);
                let hi = b.moving_force(p, c, x, t_exit + eps);
                let at = b.moving_force(p, c, x, t_exit);
                let ws = b.static_midspan(p);
                let w1 = b.omega(1);
                assert!((hi.0 - lo.0).abs() < 1e-9 * ws, "w jump at alpha {alpha}");
                assert!((hi.1 - lo.1).abs() < 1e-8 * ws * w1, "w' jump at alpha {alpha}");
                assert!((hi.2 - lo.2).abs() < 1e-6 * ws * w1 * w1, "w'' jump at alpha {alpha}");
                assert!((at.0 - lo.0).abs() < 1e-9 * ws);
            }
        }
        // Before entry: zero.
        assert_eq!(b.moving_force(p, 50.0, 10.0, -1e-3), (0.0, 0.0, 0.0));
    }

    /// ẇ and ẅ against centred finite differences of w and ẇ, on and off the span.
    #[test]
    fn derivatives_by_finite_differences() {
        let b = beam(vec![0.02, 0.01, 0.03, 0.0, 0.02, 0.01, 0.0, 0.05], 8);
        let p = 1.0e5;
        let ws = b.static_midspan(p);
        let w1 = b.omega(1);
        let mut worst_v: f64 = 0.0;
        let mut worst_a: f64 = 0.0;
        for &alpha in &[0.2, 0.55, 1.0] {
            let c = alpha * 2.0 * b.frequency(1) * b.span;
            let t_exit = b.span / c;
            let h = 1e-6 / b.frequency(8);
            for &frac in &[0.13, 0.5, 0.87, 1.3, 2.9] {
                let t = frac * t_exit;
                for &x in &[0.5 * b.span, 0.21 * b.span] {
                    let (_, v, a) = b.moving_force(p, c, x, t);
                    let (wp, vp, _) = b.moving_force(p, c, x, t + h);
                    let (wm, vm, _) = b.moving_force(p, c, x, t - h);
                    worst_v = nan_max(worst_v, ((wp - wm) / (2.0 * h) - v).abs() / (ws * w1));
                    worst_a = nan_max(worst_a, ((vp - vm) / (2.0 * h) - a).abs() / (ws * w1 * w1));
                }
            }
        }
        eprintln!("FD: worst velocity error {worst_v:.2e}, acceleration {worst_a:.2e} (scaled)");
        assert!(worst_v < 1e-6 && worst_a < 1e-5);
    }

    /// Superposition: one load with zero offset is moving_force; an offset d delays by d/c.
    #[test]
    fn row_superposition() {
        let b = beam(vec![0.02; 5], 5);
        let c = 60.0;
        for &t in &[0.05, 0.2, 0.45, 0.9] {
            let one = b.moving_force(2e5, c, 7.0, t);
            let row = b.moving_forces(&[(0.0, 2e5)], c, 7.0, t);
            assert_eq!(one, row);
            let d = 5.0;
            let delayed = b.moving_forces(&[(d, 2e5)], c, 7.0, t + d / c);
            assert!((delayed.0 - one.0).abs() <= 1e-12 * one.0.abs().max(1e-6));
            let two = b.moving_forces(&[(0.0, 2e5), (d, 1e5)], c, 7.0, t);
            let sum = one.0 + b.moving_force(1e5, c, 7.0, t - d / c).0;
            assert!((two.0 - sum).abs() < 1e-15);
        }
    }

    /// Frýba 1972: a very slow load (α → 0) at midspan gives the static P L³/(48 EI). The modal
    /// static series 96/π⁴ Σ_{odd j ≤ n} j⁻⁴ converges like 1/j⁴: error 1.45 % (1 mode), 0.23 %
    /// (3 modes), 0.08 % (5 modes). The dynamic part is O(α).
    #[test]
    fn slow_load_static_limit() {
        let p = 1e5;
        let mut errors = Vec::new();
        for &(alpha, modes) in &[(1e-3, 5usize), (1e-6, 1), (1e-6, 3), (1e-6, 5), (1e-6, 9)] {
            let b = beam(vec![], modes);
            let c = alpha * 2.0 * b.frequency(1) * b.span;
            let t = 0.5 * b.span / c;
            let w = b.moving_force(p, c, 0.5 * b.span, t).0;
            let err = rel(w, b.static_midspan(p));
            // Static modal series truncation.
            let series: f64 = (1..=modes)
                .filter(|j| j % 2 == 1)
                .map(|j| 1.0 / (j as f64).powi(4))
                .sum();
            let trunc = 1.0 - 96.0 / PI.powi(4) * series;
            errors.push((alpha, modes, err, trunc));
            if alpha < 1e-5 {
                assert!((err - trunc).abs() < 1e-5, "{modes} modes: {err} vs series {trunc}");
            }
        }
        eprintln!("slow load (alpha, modes, error, series truncation): {errors:?}");
        assert!(errors[0].2 < 5e-3);
    }

    /// references.md §3: the undamped DAF of midspan deflection peaks near α ≈ 0.6 at about 1.73.
    #[test]
    fn daf_peak() {
        let mut out = Vec::new();
        for &modes in &[1usize, 5] {
            let f = |a: f64| dynamic_amplification(a, 0.0, modes);
            // Coarse scan, then golden section in α.
            let mut best = (0.0, f64::NEG_INFINITY);
            let mut a = 0.40;
            while a <= 0.90 + 1e-12 {
                let v = f(a);
                if v > best.1 {
                    best = (a, v);
                }
                a += 0.02;
            }
            let (am, vm) = golden_max(&f, best.0 - 0.02, best.0 + 0.02, 1e-5);
            out.push((modes, am, vm, f(0.6)));
            assert!(rel(vm, 1.73) < 0.01, "{modes} modes: max DAF {vm} at alpha {am}");
            assert!(rel(f(0.6), 1.73) < 0.01);
        }
        eprintln!("DAF (modes, alpha at max, max, DAF(0.6)): {out:?}");
        // Slow limit of the DAF: → 1 (+O(α)).
        let slow = dynamic_amplification(0.01, 0.0, 9);
        eprintln!("DAF(alpha = 0.01, 9 modes) = {slow}");
        assert!((slow - 1.0).abs() < 0.02);
        // The refined maximum against brute-force dense sampling.
        let alpha = 0.37;
        let b = SimplySupportedBeam {
            span: 1.0,
            ei: 1.0,
            mass_per_length: 1.0,
            zeta: vec![],
            modes: 3,
        };
        let c = alpha * 2.0 * b.frequency(1);
        let t_end = 1.0 / c + 1.0 / b.frequency(1);
        let n = 400_000;
        let dense = (0..=n)
            .map(|i| b.moving_force(1.0, c, 0.5, t_end * i as f64 / n as f64).0)
            .fold(f64::NEG_INFINITY, nan_max)
            / b.static_midspan(1.0);
        let daf = dynamic_amplification(alpha, 0.0, 3);
        assert!(daf >= dense - 1e-12 && daf - dense < 1e-7, "{daf} vs dense {dense}");
        // Damping lowers it.
        assert!(dynamic_amplification(0.6, 0.05, 3) < dynamic_amplification(0.6, 0.0, 3));
    }

    /// Amplitude of the single-mode free vibration, referred to the time t, from w and ẇ at midspan.
    fn amplitude(b: &SimplySupportedBeam, state: (f64, f64, f64)) -> f64 {
        let z = b.zeta.first().copied().unwrap_or(0.0);
        let om = b.omega(1);
        let sigma = z * om;
        let wd = om * (1.0 - z * z).sqrt();
        (state.0 * state.0 + ((state.1 + sigma * state.0) / wd).powi(2)).sqrt()
    }

    /// references.md §3 (row of forces): at V_{1,i} = f1 d / i the free-vibration amplitude after N
    /// loads is |1 − e^{−2πζiN}|/|1 − e^{−2πζi}| times that of one load.
    #[test]
    fn row_of_loads_at_resonance() {
        let d = 18.7;
        let n = 10;
        let mut out = Vec::new();
        for &(zeta, i) in &[(0.01, 1usize), (0.02, 1), (0.01, 2), (0.0, 1)] {
            let b = beam(vec![zeta], 1);
            let v = resonance_speed(b.frequency(1), d, i);
            let loads: Vec<(f64, f64)> = (0..n).map(|k| (k as f64 * d, 1.5e5)).collect();
            let t_exit = b.span / v;
            let single = amplitude(&b, b.moving_force(1.5e5, v, 0.5 * b.span, t_exit));
            let t_last = (n - 1) as f64 * d / v + t_exit;
            let row = amplitude(&b, b.moving_forces(&loads, v, 0.5 * b.span, t_last));
            let ratio = row / single;
            let x = 2.0 * PI * zeta * i as f64;
            let expected = if zeta == 0.0 {
                n as f64
            } else {
                (1.0 - (-x * n as f64).exp()).abs() / (1.0 - (-x).exp()).abs()
            };
            out.push((zeta, i, ratio, expected));
            assert!(rel(ratio, expected) < 0.02, "zeta {zeta}, i {i}: {ratio} vs {expected}");
        }
        eprintln!("row of 10 loads at resonance (zeta, i, ratio, formula): {out:?}");
    }

    /// ERRI D214 / references.md §3: the undamped single-mode free vibration left by one load is
    /// 2Fα|cos(π/2α)|/(ω²|1 − α²|) (a second formula); it vanishes at v_k = 2 f1 L/(2k − 1), k ≥ 2,
    /// and tends to Fπ/(2ω²) at k = 1 (α = 1).
    #[test]
    fn cancellation_speeds() {
        let b = beam(vec![], 1);
        let p = 1e5;
        let f = 2.0 * p / (b.mass_per_length * b.span);
        let om = b.omega(1);
        let scale = f / (om * om);
        let residual = |v: f64| amplitude(&b, b.moving_force(p, v, 0.5 * b.span, b.span / v));
        let mut out = Vec::new();
        for k in 2..=6 {
            let v = cancellation_speed(b.frequency(1), b.span, k);
            let r = residual(v) / scale;
            out.push((k, v, r));
            assert!(r < 1e-12, "k = {k}: residual {r}");
        }
        let r1 = residual(cancellation_speed(b.frequency(1), b.span, 1)) / scale;
        out.push((1, cancellation_speed(b.frequency(1), b.span, 1), r1));
        assert!((r1 - PI / 2.0).abs() < 1e-12, "k = 1: {r1}");
        for &alpha in &[0.2, 0.45, 0.7, 0.999, 1.3, 2.5] {
            let v = alpha * 2.0 * b.frequency(1) * b.span;
            let formula = 2.0 * alpha * (PI / (2.0 * alpha)).cos().abs() / (1.0 - alpha * alpha).abs();
            assert!((residual(v) / scale - formula).abs() < 1e-10, "alpha {alpha}");
        }
        eprintln!("cancellation (k, v, residual / (F/ω²)): {out:?}");
        // Resonance speeds: the time between loads is i periods.
        assert!(rel(18.7 / resonance_speed(4.0, 18.7, 3), 3.0 / 4.0) < 1e-15);
    }

    /// Paper Eqs. 3-5: ζ(ω_i) = ζ_i and ζ(ω_j) = ζ_j; the equal-ζ closed form; the minimum
    /// √(α0α1) at √(α0/α1).
    #[test]
    fn rayleigh() {
        let (wi, wj) = (2.0 * PI * 3.1, 2.0 * PI * 30.0);
        let (a0, a1) = rayleigh_coefficients(0.02, wi, 0.035, wj);
        assert!(rel(rayleigh_zeta(a0, a1, wi), 0.02) < 1e-14);
        assert!(rel(rayleigh_zeta(a0, a1, wj), 0.035) < 1e-14);
        let z = 0.025;
        let (b0, b1) = rayleigh_coefficients(z, wi, z, wj);
        assert!(rel(b0, 2.0 * z * wi * wj / (wi + wj)) < 1e-14);
        assert!(rel(b1, 2.0 * z / (wi + wj)) < 1e-14);
        assert!(rel(rayleigh_zeta(b0, b1, wi), z) < 1e-14 && rel(rayleigh_zeta(b0, b1, wj), z) < 1e-14);
        let w_min = (b0 / b1).sqrt();
        let z_min = rayleigh_zeta(b0, b1, w_min);
        assert!(rel(z_min, (b0 * b1).sqrt()) < 1e-14);
        for &f in &[0.9, 0.99, 1.01, 1.1] {
            assert!(rayleigh_zeta(b0, b1, w_min * f) > z_min);
        }
        assert!(rayleigh_zeta(b0, b1, 0.5 * (wi + wj)) < z && rayleigh_zeta(b0, b1, 2.0 * wj) > z);
    }

    fn track() -> WinklerBeam {
        WinklerBeam {
            ei: 6.42e6,
            mass_per_length: 120.0,
            foundation: 2.5e7,
            damping: 0.0,
        }
    }

    /// Hetényi 1946: ∫ k w dξ = P (numerically); EI w'''' + k w = 0 off the load and the shear jump
    /// EI[w''']₀₋^₀₊ = P.
    #[test]
    fn winkler_static() {
        let t = track();
        let p = 1e5;
        let beta = t.beta();
        let lim = 40.0 / beta;
        // Symmetric: integrate [0, lim] with panels of Gauss-Legendre.
        let f = |x: f64| t.foundation * t.static_deflection(p, x);
        let half = adaptive_gl(&f, 0.0, lim, 1e-9 * p);
        assert!(rel(2.0 * half, p) < 1e-10, "∫kw = {}", 2.0 * half);
        assert!(t.static_deflection(p, 1.3) == t.static_deflection(p, -1.3));
        let w0 = p * beta / (2.0 * t.foundation);
        assert!(rel(t.static_deflection(p, 0.0), w0) < 1e-15);
        let h = 1e-2;
        for &xi in &[0.4, 1.1, 2.5, -0.7] {
            let w = |x: f64| t.static_deflection(p, x);
            let d4 = (w(xi + 2.0 * h) - 4.0 * w(xi + h) + 6.0 * w(xi) - 4.0 * w(xi - h) + w(xi - 2.0 * h)) / h.powi(4);
            assert!((t.ei * d4 + t.foundation * w(xi)).abs() < 1e-4 * t.foundation * w0);
        }
    }

    /// Third derivative (dimensionless, W = w/(Pβ/2k), u = βξ) at u by a centred difference.
    fn d3(f: &dyn Fn(f64) -> f64, u: f64, h: f64) -> f64 {
        (f(u + 2.0 * h) - 2.0 * f(u + h) + 2.0 * f(u - h) - f(u - 2.0 * h)) / (2.0 * h.powi(3))
    }

    /// Kenney 1954 / references.md §3: the undamped closed form satisfies W''''/4 + α²W'' + W = 0
    /// off the load with the jump ΔW''' = 8 (i.e. EI Δw''' = P), is symmetric, → static as v → 0.
    #[test]
    fn winkler_undamped_closed_form() {
        let t = track();
        let p = 1e5;
        let beta = t.beta();
        let w0 = p * beta / (2.0 * t.foundation);
        let vcr = t.critical_speed();
        for &alpha in &[0.3, 0.7, 0.95] {
            let v = alpha * vcr;
            let big_w = |u: f64| t.moving_undamped(p, v, u / beta).unwrap() / w0;
            let h = 1e-2;
            for &u in &[0.5, 1.7, -0.9, -3.0] {
                let d4 = (big_w(u + 2.0 * h) - 4.0 * big_w(u + h) + 6.0 * big_w(u) - 4.0 * big_w(u - h)
                    + big_w(u - 2.0 * h))
                    / h.powi(4);
                let d2 = (big_w(u + h) - 2.0 * big_w(u) + big_w(u - h)) / (h * h);
                let res = d4 / 4.0 + alpha * alpha * d2 + big_w(u);
                assert!(res.abs() < 1e-3, "alpha {alpha} u {u}: residual {res}");
                assert!((big_w(u) - big_w(-u)).abs() < 1e-15);
            }
            // One-sided third derivatives at 0+ and 0-: centred differences at 4h and 8h from
            // the load, extrapolated linearly to 0.
            let hh = 1e-3;
            let side = |sg: f64| 2.0 * d3(&big_w, sg * 4.0 * hh, hh) - d3(&big_w, sg * 8.0 * hh, hh);
            let jump = side(1.0) - side(-1.0);
            assert!((jump - 8.0).abs() < 1e-3, "alpha {alpha}: jump {jump}");
        }
        assert!(t.moving_undamped(p, vcr, 0.0).is_none());
        assert!(t.moving_undamped(p, 1.2 * vcr, 0.0).is_none());
        // v → 0: static (difference O(α²)).
        for &xi in &[0.0, 0.8, -2.0, 5.0] {
            let v = 1e-4 * vcr;
            let d = t.moving_undamped(p, v, xi).unwrap() - t.static_deflection(p, xi);
            assert!(d.abs() < 1e-7 * w0, "xi {xi}: {d}");
        }
    }

    /// Residue sum: w/(Pβ/2k) = 2i Σ_{Im r > 0} e^{iru}/Q'(r) for u ≥ 0 and −2i Σ_{Im r < 0} for
    /// u < 0, with r the roots of Q(s) = s⁴/4 − α²s² + 1 − iγs (Durand-Kerner, Newton polish).
    fn winkler_residues(alpha: f64, gamma: f64, u: f64) -> f64 {
        // Monic 4Q: s⁴ − 4α² s² − 4iγ s + 4.
        let coef = [
            C64::new(4.0, 0.0),
            C64::new(0.0, -4.0 * gamma),
            C64::new(-4.0 * alpha * alpha, 0.0),
            C64::new(0.0, 0.0),
        ];
        let poly = |s: C64| -> C64 {
            let mut acc = C64::new(1.0, 0.0);
            for k in (0..4).rev() {
                acc = acc * s + coef[k];
            }
            acc
        };
        let dpoly = |s: C64| -> C64 {
            // 4s³ + 3a3 s² + 2a2 s + a1
            C64::new(4.0, 0.0) * s * s * s + coef[3] * s * s * 3.0 + coef[2] * s * 2.0 + coef[1]
        };
        let mut r = [
            C64::new(0.4, 0.9),
            C64::new(0.4, 0.9),
            C64::new(0.4, 0.9),
            C64::new(0.4, 0.9),
        ];
        let mut z = C64::new(1.0, 0.0);
        for ri in r.iter_mut() {
            *ri = z;
            z = z * C64::new(0.4, 0.9);
        }
        for _ in 0..500 {
            for i in 0..4 {
                let mut den = C64::new(1.0, 0.0);
                for j in 0..4 {
                    if i != j {
                        den = den * (r[i] - r[j]);
                    }
                }
                r[i] = r[i] - poly(r[i]) / den;
            }
        }
        for ri in r.iter_mut() {
            for _ in 0..5 {
                *ri = *ri - poly(*ri) / dpoly(*ri);
            }
        }
        let mut sum = C64::new(0.0, 0.0);
        for ri in r {
            // Q'(r) = dpoly(r)/4.
            let dq = dpoly(ri) / 4.0;
            let upper = ri.im > 0.0;
            if (u >= 0.0) == upper {
                sum = sum + (C64::new(0.0, 1.0) * ri * u).exp() / dq;
            }
        }
        let i2 = if u >= 0.0 {
            C64::new(0.0, 2.0)
        } else {
            C64::new(0.0, -2.0)
        };
        let w = i2 * sum;
        assert!(w.im.abs() < 1e-9, "residue sum not real: {w:?}");
        w.re
    }

    /// The quadrature of `moving` against (a) the undamped closed form with c = 0 and c = 0⁺,
    /// (b) the residue sum for damped cases, to 1e-8 of Pβ/2k.
    #[test]
    fn winkler_moving_quadrature() {
        let base = track();
        let p = 1e5;
        let beta = base.beta();
        let w0 = p * beta / (2.0 * base.foundation);
        let vcr = base.critical_speed();
        let mut worst_cf: f64 = 0.0;
        for &alpha in &[0.1, 0.5, 0.8, 0.95, 0.99] {
            let v = alpha * vcr;
            for &damping in &[0.0, 1e-9] {
                let t = WinklerBeam {
                    damping,
                    ..base.clone()
                };
                for &u in &[0.0, 0.3, -0.3, 1.0, -2.2, 4.0, 9.5, -15.0] {
                    let xi = u / beta;
                    let q = t.moving(p, v, xi);
                    let cf = t.moving_undamped(p, v, xi).unwrap();
                    worst_cf = nan_max(worst_cf, (q - cf).abs() / w0);
                }
            }
        }
        let mut worst_res: f64 = 0.0;
        for &alpha in &[0.2, 0.6, 0.9, 1.0, 1.4] {
            for &gamma in &[0.01, 0.1, 0.5, 2.0] {
                let v = alpha * vcr;
                let damping = gamma * base.foundation / (v * beta);
                let t = WinklerBeam {
                    damping,
                    ..base.clone()
                };
                for &u in &[0.0, 0.5, -0.5, 2.0, -3.0, 7.0, -12.0] {
                    let q = t.moving(p, v, u / beta) / w0;
                    let r = winkler_residues(alpha, gamma, u);
                    worst_res = nan_max(worst_res, (q - r).abs());
                }
            }
        }
        // And the residue sum against the undamped closed form (γ = 0, α < 1).
        let mut worst_rc: f64 = 0.0;
        for &alpha in &[0.3, 0.9] {
            for &u in &[0.0, 1.0, -2.0] {
                let cf = base.moving_undamped(p, alpha * vcr, u / beta).unwrap() / w0;
                worst_rc = nan_max(worst_rc, (winkler_residues(alpha, 0.0, u) - cf).abs());
            }
        }
        eprintln!(
            "Winkler quadrature: vs closed form {worst_cf:.2e}, vs residues {worst_res:.2e}; residues vs closed form {worst_rc:.2e} (of Pβ/2k)"
        );
        assert!(worst_cf < 1e-8 && worst_res < 1e-8 && worst_rc < 1e-10);
        // v = 0 is static.
        assert!((base.moving(p, 0.0, 0.7) - base.static_deflection(p, 0.7)).abs() < 1e-15 * w0);
    }

    /// The damped steady state satisfies W''''/4 + α²W'' − γW' + W = 0 off the load (the
    /// physical sign of c ∂w/∂t = −c v w') and lags: the peak is behind the load (ξ < 0).
    #[test]
    fn winkler_damped_lags() {
        let base = track();
        let p = 1e5;
        let beta = base.beta();
        let w0 = p * beta / (2.0 * base.foundation);
        let vcr = base.critical_speed();
        let mut peaks = Vec::new();
        for &(alpha, gamma) in &[(0.5, 0.2), (0.8, 0.5), (0.3, 0.05)] {
            let v = alpha * vcr;
            let damping = gamma * base.foundation / (v * beta);
            let t = WinklerBeam {
                damping,
                ..base.clone()
            };
            let big_w = |u: f64| t.moving(p, v, u / beta) / w0;
            let h = 0.05;
            for &u in &[1.0, -1.3, 2.4] {
                let d4 = (big_w(u + 2.0 * h) - 4.0 * big_w(u + h) + 6.0 * big_w(u) - 4.0 * big_w(u - h)
                    + big_w(u - 2.0 * h))
                    / h.powi(4);
                let d2 = (big_w(u + h) - 2.0 * big_w(u) + big_w(u - h)) / (h * h);
                let d1 = (big_w(u + h) - big_w(u - h)) / (2.0 * h);
                let res = d4 / 4.0 + alpha * alpha * d2 - gamma * d1 + big_w(u);
                let wrong = d4 / 4.0 + alpha * alpha * d2 + gamma * d1 + big_w(u);
                assert!(res.abs() < 3e-3, "residual {res} at u {u}");
                assert!(wrong.abs() > 10.0 * res.abs());
            }
            let (u_peak, w_peak) = golden_max(&big_w, -1.5, 0.5, 1e-7);
            peaks.push((alpha, gamma, u_peak / beta, w_peak));
            assert!(u_peak < -1e-3, "peak at u = {u_peak}");
            assert!(big_w(u_peak) > big_w(0.0));
        }
        eprintln!("damped Winkler peaks (alpha, gamma, xi_peak m, w_peak/(Pβ/2k)): {peaks:?}");
    }

    /// Performance: 50 loads × 20 modes for 2000 time steps.
    #[test]
    fn row_performance() {
        let b = beam(vec![0.01; 20], 20);
        let loads: Vec<(f64, f64)> = (0..50).map(|k| (k as f64 * 4.0, 1.7e5)).collect();
        let start = std::time::Instant::now();
        let mut acc = 0.0;
        for i in 0..2000 {
            acc += b.moving_forces(&loads, 80.0, 10.0, i as f64 * 1e-3).0;
        }
        let el = start.elapsed().as_secs_f64();
        eprintln!("2000 calls of moving_forces (50 loads, 20 modes): {el:.3} s ({acc:.3e})");
        assert!(acc.is_finite());
    }

    #[test]
    fn timoshenko_tends_to_euler_bernoulli_for_a_slender_beam() {
        // A slender steel beam (L/h = 1000): shear and rotary inertia vanish.
        let (h, b, l) = (0.01, 0.02, 10.0);
        let beam = TimoshenkoBeam {
            span: l,
            young: 210e9,
            shear_modulus: 81e9,
            density: 7850.0,
            area: b * h,
            second_moment: b * h.powi(3) / 12.0,
            shear_area: 5.0 / 6.0 * b * h,
        };
        let eb = SimplySupportedBeam {
            span: l,
            ei: beam.young * beam.second_moment,
            mass_per_length: beam.density * beam.area,
            zeta: vec![],
            modes: 1,
        };
        // First-order correction for rotary inertia and shear: ω/ω_EB ≈ 1 − ½k²(I/A)(1 + E/κG).
        let k = PI / l;
        let leading = 1.0
            - 0.5 * k * k * beam.second_moment / beam.area
                * (1.0 + beam.young * beam.area / (beam.shear_modulus * beam.shear_area));
        let ratio = beam.omega(1) / eb.omega(1);
        assert!((ratio - leading).abs() < 1e-10, "{ratio} {leading}");
        assert!(ratio < 1.0);
        // A deep beam is softer: h = L/5.
        let deep = TimoshenkoBeam {
            second_moment: b * 2.0f64.powi(3) / 12.0,
            area: b * 2.0,
            shear_area: 5.0 / 6.0 * b * 2.0,
            ..beam
        };
        let eb_deep = deep.young * deep.second_moment;
        let w_eb = (PI / l).powi(2) * (eb_deep / (deep.density * deep.area)).sqrt();
        assert!(deep.omega(1) < 0.95 * w_eb);
        assert_eq!(eccentric_support_factor(12.0, 0.0), 1.0);
        assert!((eccentric_support_factor(12.0, 0.6785) - 0.9699).abs() < 1e-4);
    }
}
