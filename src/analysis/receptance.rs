//! `analysis receptance`: the paper's impulse P(t) = P₀ (H(t) − H(t − T)) on both rails at
//! midspan (Fig. 7), integrated with Newmark on the model with Rayleigh damping plus the
//! bearings' and pads' dashpots; the first mode's frequency and damping identified from the
//! response and set against the modal values.

use faer::Col;

use crate::case::Point;
use crate::fem::newmark::NewmarkParams;
use crate::fem::sparse::{SparseNewmark, rayleigh_sparse, sparse_mul};
use crate::signal::identify::{Decay, Peak, free_decay_filtered, half_power_damping, peak};
use crate::signal::spectrum::{Spectrum, fourier_amplitude_padded};

use super::AnalysisError;
use super::modal::{Assembled, DampingFit, ModalSolution};
use crate::foundation::soil::SoilCoupling;

/// The force history: P₀ for 0 ≤ t < T, P₀/2 at t = T (the mean of the jump, so that the
/// trapezoidal rule of the average-acceleration scheme delivers the impulse P₀T exactly when T
/// is a whole number of steps), 0 after.
pub fn pulse(load: f64, duration: f64, t: f64, dt: f64) -> f64 {
    let eps = 1e-6 * dt;
    if t < duration - eps {
        load
    } else if t <= duration + eps {
        0.5 * load
    } else {
        0.0
    }
}

/// Identified first mode.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Identified {
    /// Spectrum peak (parabolic refinement), Hz.
    pub peak_frequency: f64,
    /// Half-power bandwidth damping ratio of the spectrum peak.
    pub half_power_zeta: Option<f64>,
    /// Free decay after the pulse (low-pass filtered): undamped natural frequency, Hz.
    pub decay_frequency: Option<f64>,
    pub decay_zeta: Option<f64>,
    pub decay_peaks: usize,
    /// Cut-off of the low-pass filter applied before the free-decay fit, Hz.
    pub filter_cutoff: f64,
}

/// The modal values the identification is compared with.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ModalReference {
    /// First deck mode, Hz.
    pub frequency: f64,
    /// Rayleigh ζ at ω₁: (α0/ω₁ + α1 ω₁)/2.
    pub rayleigh_zeta: f64,
    /// The whole damping's ζ of mode 1 to first order, φ₁ᵀ C φ₁ / (2ω₁): Rayleigh plus the
    /// bearings' and pads' dashpots.
    pub modal_zeta: f64,
}

/// A receptance result.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Receptance {
    pub time: Vec<f64>,
    /// Force on each rail, N.
    pub force: Vec<f64>,
    /// Vertical displacement at each point, m.
    pub histories: Vec<(Point, Vec<f64>)>,
    /// Amplitude spectrum of the first point's displacement, m·s.
    pub spectrum: Spectrum,
    pub identified: Identified,
    pub reference: ModalReference,
    pub steps: usize,
    /// The pulse's duration, s.
    pub pulse: f64,
    /// The soil's mesh and cost, when it was on.
    pub soil: Option<SoilSize>,
}

/// Size and cost of the soil of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SoilSize {
    pub elements: usize,
    pub nodes: usize,
    pub beta: f64,
    pub lags: usize,
    pub lag_bytes: usize,
}

impl Receptance {
    /// The largest |u_z| of the first point's record, m.
    pub fn first_peak(&self) -> Option<f64> {
        self.histories
            .first()
            .map(|(_, h)| h.iter().fold(0.0f64, |m, v| m.max(v.abs())))
    }

    /// Why the free decay gave no f1 and ζ, when it did not: the record is too short for three
    /// peaks after the pulse and the low-pass filter's settling at both ends
    /// (`signal::identify::free_decay_filtered`, cutoff 1.5 f1), and how long it should be.
    pub fn decay_note(&self) -> Option<String> {
        let needed = self.pulse
            + (2.0 * crate::signal::identify::FREE_DECAY_FILTER_SETTLING / 1.5 + 2.0) / self.reference.frequency;
        self.identified.decay_frequency.is_none().then(|| {
            format!(
                "the record is too short for the free-decay fit of f1 and ζ: it needs about {:.2} s (three periods of f1 after \
                 the pulse and the filter's settling at both ends); make `duration` {:.2} s or longer",
                needed - self.pulse,
                needed.max(self.time.last().copied().unwrap_or(0.0))
            )
        })
    }
}

/// The modal values of deck mode 1 of an assembled (fixed-base) model: frequency, Rayleigh ζ and
/// the first-order ζ of the whole damping.
pub fn modal_reference(
    a: &Assembled,
    modes: &ModalSolution,
    fit: &DampingFit,
) -> Result<ModalReference, AnalysisError> {
    let sys = &a.system;
    let n = sys.dofs.len();
    let c = rayleigh_sparse(&fit.rayleigh(), &sys.m, &sys.k, &sys.c);
    let m1 = modes
        .deck_mode(1)
        .ok_or_else(|| AnalysisError::Other("no deck mode among the modes computed".into()))?;
    let w1 = modes.omega[m1];
    let phi: Vec<f64> = (0..n).map(|i| modes.shapes[(i, m1)]).collect();
    let mut cphi = vec![0.0; n];
    sparse_mul(&c, &phi, &mut cphi);
    let modal_zeta = phi.iter().zip(&cphi).map(|(a, b)| a * b).sum::<f64>() / (2.0 * w1);
    Ok(ModalReference {
        frequency: modes.frequencies[m1],
        rayleigh_zeta: fit.rayleigh().zeta(w1),
        modal_zeta,
    })
}

/// Runs the receptance on an assembled model with the damping fit, identifying the first mode
/// near the `reference` (the fixed-base modal values). With `soil` the footings stand on the
/// boundary-element half-space (the model must be built with free footing bases) and the step is
/// the coupled one (`soil.dt`, a divisor of `dt`).
#[allow(clippy::too_many_arguments)]
pub fn run(
    a: &Assembled,
    reference: &ModalReference,
    fit: &DampingFit,
    load: f64,
    pulse_duration: f64,
    duration: f64,
    dt: f64,
    points: &[Point],
    mut soil: Option<&mut SoilCoupling>,
) -> Result<Receptance, AnalysisError> {
    let dt = soil.as_ref().map_or(dt, |s| s.dt);
    let sys = &a.system;
    let n = sys.dofs.len();
    let rails = a
        .bridge
        .rail_midspan()
        .ok_or_else(|| AnalysisError::Other("the receptance loads the rails, and the model has no track".into()))?;
    let load_dofs: Vec<usize> = rails
        .iter()
        .filter_map(|&node| sys.dofs.index((node, 2)).ok().flatten())
        .collect();
    let mut watched = Vec::new();
    for p in points {
        let node = a
            .bridge
            .locate(p)
            .ok_or_else(|| AnalysisError::Other(format!("no node for the point `{}`", p.name)))?;
        let dof = sys
            .dofs
            .index((node, 2))
            .ok()
            .flatten()
            .ok_or_else(|| AnalysisError::Other(format!("the point `{}` is on a fixed node", p.name)))?;
        watched.push((p.clone(), dof));
    }
    let c = rayleigh_sparse(&fit.rayleigh(), &sys.m, &sys.k, &sys.c);
    let force_at = |t: f64| {
        let mut f = Col::<f64>::zeros(n);
        let v = pulse(load, pulse_duration, t, dt);
        for &d in &load_dofs {
            f[d] = v;
        }
        f
    };
    let steps = (duration / dt).round() as usize;
    let mut nm = SparseNewmark::with_interface(
        &sys.k,
        &sys.m,
        &c,
        dt,
        NewmarkParams::default(),
        Col::zeros(n),
        Col::zeros(n),
        &force_at(0.0),
        soil.as_ref().map(|s| s.stiffness.clone()),
    )
    .map_err(|source| AnalysisError::Fem {
        what: "setting up the time integration",
        source,
    })?;
    let with_first = |v: f64| {
        let mut h = Vec::with_capacity(steps + 1);
        h.push(v);
        h
    };
    let mut time = with_first(0.0);
    let mut force = with_first(pulse(load, pulse_duration, 0.0, dt));
    let mut histories: Vec<Vec<f64>> = watched.iter().map(|_| with_first(0.0)).collect();
    let mut f = Col::<f64>::zeros(n);
    for step in 1..=steps {
        let t = step as f64 * dt;
        let v = pulse(load, pulse_duration, t, dt);
        f.fill(0.0);
        for &d in &load_dofs {
            f[d] = v;
        }
        if let Some(s) = soil.as_deref_mut() {
            s.add_history_force(&mut f);
        }
        nm.step(&f);
        if let Some(s) = soil.as_deref_mut() {
            s.advance(&nm.u);
        }
        time.push(t);
        force.push(v);
        for (h, (_, dof)) in histories.iter_mut().zip(&watched) {
            h.push(nm.u[*dof]);
        }
    }

    let reference = reference.clone();

    // Identification from the first point's displacement.
    let x = histories.first().cloned().unwrap_or_default();
    let spectrum = fourier_amplitude_padded(&x, dt, 16 * x.len().next_power_of_two());
    let f1 = reference.frequency;
    let pk: Option<Peak> = peak(&spectrum, 0.5 * f1, 1.5 * f1);
    let half = pk.as_ref().and_then(|p| half_power_damping(&spectrum, p));
    let cutoff = 1.5 * f1;
    let start = ((pulse_duration / dt).ceil() as usize + 1).min(x.len());
    let decay: Option<Decay> = free_decay_filtered(&x, dt, start, cutoff);
    let identified = Identified {
        peak_frequency: pk.as_ref().map_or(f64::NAN, |p| p.frequency),
        half_power_zeta: half,
        decay_frequency: decay.as_ref().map(|d| d.frequency),
        decay_zeta: decay.as_ref().map(|d| d.zeta),
        decay_peaks: decay.as_ref().map_or(0, |d| d.peaks_used),
        filter_cutoff: cutoff,
    };
    Ok(Receptance {
        time,
        force,
        histories: watched.into_iter().map(|(p, _)| p).zip(histories).collect(),
        spectrum,
        identified,
        reference,
        steps,
        pulse: pulse_duration,
        soil: soil.map(|s| SoilSize {
            elements: s.mesh.elements.len(),
            nodes: s.mesh.nodes.len(),
            beta: s.beta,
            lags: s.interface.lag_count(),
            lag_bytes: s.lag_bytes(),
        }),
    })
}
