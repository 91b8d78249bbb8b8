//! Passages on the paper's track-bridge: the modal path against the full one at and away from
//! resonance and for an HSLM-A train, the moving-force and multibody loads at the passing
//! frequencies (paper Fig. 9), and the sweep's resonance peak (paper Eq. 19).

use super::{FULL_PATH, bridge_case, modal_acceleration, mode_at, reduced_against_full};
use crate::analysis::modal::{Assembled, DampingFit, ModalSolution, assemble_case, damping_fit, solve_until_deck_mode};
use crate::analysis::passage::{Prepared, Solver, acceleration_cutoff, transmitted_load};
use crate::bridge::model::Parts;
use crate::case::{Case, PassageOptions, TrainSpec, VehicleModel};
use crate::excitation::unevenness::Profile;
use crate::output::svg::{Plot, Series, Style};
use crate::signal::octave::{band_of, third_octave};
use crate::train::{self, Train};
use crate::verify::{Check, Measure, NotRun, Settings, Step, check, failed, nan_max, recorded};

pub(super) const BRIDGE: &[&str] = &[
    "passage.modal_vs_full_resonance",
    "passage.modal_vs_full_away",
    HSLM_MODAL,
    FIG9[0],
    FIG9[1],
    FIG9[2],
    SWEEP,
];
const HSLM_MODAL: &str = "passage.hslm_modal_vs_full";
const FIG9: [&str; 3] = [
    "passage.fig9_bogie_passing",
    "passage.fig9_axle_passing",
    "passage.fig9_differ_above",
];
const SWEEP: &str = "passage.sweep_peak_speed";

/// On the paper's track-bridge: the modal path against the full one at and away from resonance,
/// the moving-force and multibody loads at the passing frequencies, the sweep's peak.
pub(super) fn bridge(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let (case, mut options) = bridge_case(settings)?;
    options.free_vibration = 0.5;
    let a = assemble_case(&case, Parts::default()).step("the model's assembly")?;
    let modes = solve_until_deck_mode(&a, 12, case.bridge.damping.modes[1], 96).step("the modes")?;
    let fit = damping_fit(&case.bridge, &modes).step("the damping fit")?;
    let tr = train::build(case.train.as_ref().step("finding the case's train")?).step("building the train")?;
    let m1 = modes.deck_mode(1).step("finding the first deck mode")?;
    let f1 = modes.frequencies[m1];
    // The paper's d (§4.3): the Jacobs bogies 18.7 m apart, the coach length of Fig. 8.
    let d = 18.7;
    let v12 = f1 * d / 2.0;
    let full = Prepared::new(&a, &modes, &fit, &tr, &options, Solver::Full).step("the full path's set-up")?;
    let modal = Prepared::new(&a, &modes, &fit, &tr, &options, Solver::Modal { cutoff: 100.0 })
        .step("the reduced path's set-up")?;
    let cutoff = acceleration_cutoff(&modes);
    let on = OnBridge {
        case: &case,
        options: &options,
        a: &a,
        modes: &modes,
        fit: &fit,
        tr: &tr,
        f1,
        v12,
        full: &full,
        modal: &modal,
        cutoff,
    };
    modal_against_full(out, &on);
    hslm_modal_against_full(out, &on);
    fig9_passing_frequencies(out, &on);
    sweep_peak(out, &on);
    Ok(())
}

/// The paper's track-bridge with both paths prepared: what the checks of [`bridge`] share.
struct OnBridge<'a, 'p> {
    case: &'a Case,
    options: &'a PassageOptions,
    a: &'a Assembled,
    modes: &'a ModalSolution,
    fit: &'a DampingFit,
    tr: &'a Train,
    /// The first deck mode's frequency, Hz.
    f1: f64,
    /// The paper's V_1,2 = f1 d / 2 (Eq. 19), m/s.
    v12: f64,
    full: &'a Prepared<'p>,
    modal: &'a Prepared<'p>,
    /// The upper frequency of the acceleration band, Hz.
    cutoff: f64,
}

/// The reduced path against the full one, multibody train on a smooth track, at V_1,2 and at
/// 0.8 V_1,2.
fn modal_against_full(out: &mut Vec<Check>, on: &OnBridge) {
    let OnBridge {
        options,
        a,
        v12,
        full,
        modal,
        cutoff,
        ..
    } = *on;
    for (name, v) in [("resonance", v12), ("away", 0.8 * v12)] {
        let id = format!("passage.modal_vs_full_{name}");
        let (rf, rm) = match (full.run(v, None), modal.run(v, None)) {
            (Ok(f), Ok(m)) => (f, m),
            (Err(e), _) | (_, Err(e)) => {
                out.push(failed(
                    &id,
                    "the reduced path against the full one",
                    &format!("a passage failed: {e}"),
                ));
                continue;
            }
        };
        out.push(reduced_against_full(
            &id,
            &format!(
                "max |a| at {} in the band up to {cutoff:.0} Hz, multibody train at {v:.2} m/s ({}), smooth track: reduced path ({}) against the full path ({} DOFs)",
                options.points[0].name,
                if name == "resonance" { "V_1,2 = f1 d / 2" } else { "0.8 V_1,2" },
                modal.solver_name(),
                a.counts.dofs
            ),
            FULL_PATH,
            (&rm, &rf),
            "the issue's requirement for the reduced path (2 %); measured 0.0-0.1 % on the paper case at 60, 80 and 87.9 m/s",
        ));
    }
}

/// The EN 1991-2 check's passages, an HSLM-A train as moving forces at resonance: the reduced
/// path against the full one.
fn hslm_modal_against_full(out: &mut Vec<Check>, on: &OnBridge) {
    let OnBridge {
        options,
        a,
        f1,
        full,
        modal,
        cutoff,
        ..
    } = *on;
    // The EN 1991-2 check's passages: an HSLM-A train (400 m, 50 axles) as moving forces at
    // f1·D/2 on both paths, as `analysis eurocode` runs them (another vehicle on the prepared
    // model, its own number of steps).
    recorded(out, &[HSLM_MODAL], |out| {
        let hslm = train::build(&TrainSpec::Library("hslm_a7".into())).step("building HSLM-A7")?;
        let (fv, fs) = full
            .other_level(&hslm, VehicleModel::Force)
            .step("HSLM-A7's moving forces on the full path")?;
        let (mv, ms) = modal
            .other_level(&hslm, VehicleModel::Force)
            .step("HSLM-A7's moving forces on the reduced path")?;
        let v = f1 * crate::train::library::HSLM_A[6].1 / 2.0;
        let length = hslm.axles.iter().fold(0.0, |m, x| nan_max(m, x.position));
        let steps = full.steps_for(v, length);
        let rf = full
            .run_with(&fv, &fs, &[], v, steps, None)
            .step("the full path's passage")?;
        let rm = modal
            .run_with(&mv, &ms, &[], v, steps, None)
            .step("the reduced path's passage")?;
        out.push(reduced_against_full(
            HSLM_MODAL,
            &format!(
                "max |a| at {} in the band up to {cutoff:.0} Hz, HSLM-A7 ({} axles, {length:.1} m) as moving forces at \
                     f1·D/2 = {v:.2} m/s, {steps} steps: reduced path ({}) against the full path ({} DOFs)",
                options.points[0].name,
                hslm.axles.len(),
                modal.solver_name(),
                a.counts.dofs
            ),
            FULL_PATH,
            (&rm, &rf),
            "the issue's requirement for the reduced path (2 %), here on a train twice the paper's and at resonance, \
                 where the build-up over 13 coaches amplifies any error in the modal damping or frequency",
        ));
        Ok(())
    });
}

/// Paper Fig. 9: the transmitted load of the moving forces against the multibody train at the
/// bogie and axle passing frequencies, and their difference above 63 Hz.
fn fig9_passing_frequencies(out: &mut Vec<Check>, on: &OnBridge) {
    let OnBridge { case, a, tr, modal, .. } = *on;
    // Fig. 9: the load passing one sleeper bay at midspan, moving forces against the multibody
    // train, at 80 m/s with unevenness.
    let profile = case.unevenness.as_ref().map(Profile::new);
    let v = 80.0;
    recorded(out, &FIG9, |out| {
        let mb = modal.run(v, profile.as_ref()).step("the multibody passage")?;
        let (fv, fs) = modal
            .other_level(tr, VehicleModel::Force)
            .step("the train's moving forces")?;
        let mf = modal
            .run_vehicle(&fv, &fs, &[], v, None)
            .step("the moving-force passage")?;
        let (lb, la) = tr.layout_lengths().step("the train's bogie and axle distances")?;
        let offsets: Vec<f64> = modal.vehicle.axles.iter().map(|x| x.offset).collect();
        let s = case.track.sleeper.spacing;
        let dt = modal.dt;
        // Every axle sees the same unevenness at a given point, so the load at one point carries
        // that point's irregularity in every pulse (at the paper case's midspan all 26 axles are
        // unloaded, to 0.3-0.9 of their static loads): the band powers are averaged over the
        // sleeper bays of the deck.
        let sections: Vec<f64> = a
            .bridge
            .sleepers
            .iter()
            .copied()
            .filter(|x| *x > a.bridge.model_x(0.0) && *x < a.bridge.model_x(a.bridge.span))
            .collect();
        let bands = |p: &crate::analysis::passage::Passage| -> crate::signal::octave::ThirdOctave {
            let mut acc: Option<crate::signal::octave::ThirdOctave> = None;
            for &x in &sections {
                let series = transmitted_load(p, modal.start, &offsets, x, s);
                let b = third_octave(&series, dt, 1.0, 250.0);
                match &mut acc {
                    None => acc = Some(b),
                    Some(t) => t
                        .rms
                        .iter_mut()
                        .zip(&b.rms)
                        .for_each(|(x, y)| *x = (*x * *x + y * y).sqrt()),
                }
            }
            let mut t = acc.expect("the deck has sleepers");
            let n = sections.len() as f64;
            t.rms.iter_mut().for_each(|x| *x /= n.sqrt());
            t
        };
        let (bm, bf) = (bands(&mb), bands(&mf));
        let at = |b: &crate::signal::octave::ThirdOctave, f: f64| {
            let c = band_of(f).centre;
            b.bands
                .iter()
                .position(|x| (x.centre - c).abs() < 1e-9 * c)
                .map_or(0.0, |i| b.rms[i])
        };
        for (id, (name, f)) in FIG9.into_iter().zip([("bogie", v / lb), ("axle", v / la)]) {
            out.push(check(
                id,
                &format!(
                    "one-third octave band at f = v/{:.1} m = {f:.1} Hz of the load passing a sleeper bay (averaged over the {} bays of the deck), multibody train with unevenness, {v} m/s",
                    if name == "bogie" { lb } else { la },
                    sections.len()
                ),
                "the same band of the moving force model (paper Fig. 9: the two agree at the bogie and axle passing frequencies)",
                at(&bm, f),
                at(&bf, f),
                "N",
                Measure::Relative,
                0.25,
                "±2 dB: the quasi-static load dominates these bands; the dynamic load adds to them, by less than the static one",
            ));
        }
        let above: Vec<f64> = bm
            .bands
            .iter()
            .zip(bm.rms.iter().zip(&bf.rms))
            .filter(|(x, (m, f))| x.centre >= 63.0 && **m > 0.0 && **f > 0.0)
            .map(|(_, (m, f))| (20.0 * (m / f).log10()).abs())
            .collect();
        let mean_db = above.iter().sum::<f64>() / above.len().max(1) as f64;
        out.push(check(
            FIG9[2],
            &format!(
                "mean |level difference| between the multibody and the moving-force load over the {} bands from 63 Hz up (the same averaged load)",
                above.len()
            ),
            "paper Fig. 9 and conclusion 1: the moving force model misses the high-frequency content of the load (the vehicle's inertia, the unevenness)",
            mean_db,
            3.0,
            "dB",
            Measure::Absolute,
            0.0,
            "one-sided: the two must differ by at least 3 dB on average above 63 Hz, against the ±2 dB agreement at the passing frequencies; the error is the shortfall below 3 dB",
        ));
        if let Some(c) = out.last_mut() {
            c.error = nan_max(3.0 - mean_db, 0.0);
            c.passed = mean_db >= 3.0;
        }
        Ok(())
    });
}

/// The speed of the sweep's peak near V_1,2 against modal superposition.
fn sweep_peak(out: &mut Vec<Check>, on: &OnBridge) {
    let OnBridge {
        options,
        a,
        modes,
        fit,
        tr,
        f1,
        v12,
        modal,
        ..
    } = *on;
    // The sweep's peak near V_1,2.
    let step = 0.5;
    let speeds: Vec<f64> = (-8..=8)
        .map(|i| (v12 / step).round() * step + i as f64 * step)
        .collect();
    // Moving forces: the wheelsets' mass on the deck would lower the loaded bridge's frequency
    // (by about 1.6 % on the small test case's coarse deck), which Eq. 19 leaves out.
    recorded(out, &[SWEEP], |out| {
        let (fv, fs) = modal
            .other_level(tr, VehicleModel::Force)
            .step("the train's moving forces")?;
        let results: Vec<_> = {
            use rayon::prelude::*;
            speeds
                .par_iter()
                .map(|&v| modal.run_vehicle(&fv, &fs, &[], v, None))
                .collect::<Result<Vec<_>, _>>()
                .step("a passage of the sweep")?
        };
        // The reference: modal superposition of the modes up to the acceleration band's upper
        // frequency, each an exact single degree of freedom under its own generalised force, over
        // the same speeds. Eq. 19's V_1,2 is the first-order estimate of the peak: the spectrum of
        // one crossing slopes across the resonance, and the higher modes add to the acceleration.
        let cutoff = acceleration_cutoff(modes);
        let point = options.points.first().step("finding the case's output point")?;
        let (mode_peak, band_modes) = {
            let band: Vec<(Vec<f64>, f64, f64, f64)> = (0..modes.omega.len())
                .filter(|&j| modes.frequencies[j] <= cutoff)
                .filter_map(|j| mode_at(a, modes, fit, j, point).map(|(phi, w, z, dof)| (phi.clone(), w, z, phi[dof])))
                .collect();
            let curve: Vec<(f64, f64)> = {
                use rayon::prelude::*;
                speeds
                    .par_iter()
                    .map(|&v| {
                        let samples = modal.steps_for(v, modal.train_length) + 1;
                        let acc = modal_acceleration(modal, v, samples, &band);
                        (v, acc.iter().fold(0.0, |m, x| nan_max(m, x.abs())))
                    })
                    .collect()
            };
            (curve, band.len())
        };
        {
            let reference_best = mode_peak
                .iter()
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .map_or(f64::NAN, |x| x.0);
            let best = results
                .iter()
                .max_by(|x, y| {
                    x.peaks[0]
                        .acceleration_filtered
                        .total_cmp(&y.peaks[0].acceleration_filtered)
                })
                .map_or(0.0, |r| r.speed);
            let mut plot = Plot::new(
                format!(
                    "Sweep: peak deck acceleration at {} against speed",
                    options.points[0].name
                ),
                "train speed (m/s)",
                "max |a| (m/s², low-passed)",
            );
            plot.series.push(Series::line(
                "hst, moving forces, reduced path",
                results.iter().map(|r| r.speed).collect(),
                results.iter().map(|r| r.peaks[0].acceleration_filtered).collect(),
            ));
            plot.series.push(Series {
                label: format!("modal superposition of the {band_modes} modes up to {cutoff:.0} Hz, each exact"),
                x: mode_peak.iter().map(|x| x.0).collect(),
                y: mode_peak.iter().map(|x| x.1).collect(),
                style: Style::Dashed,
            });
            plot.vlines.push((v12, format!("V_1,2 = f1·d/2 = {v12:.2} m/s")));
            out.push(check(
            SWEEP,
            &format!(
                "speed of the largest max |a| at {} of a sweep every {step} m/s from {:.1} to {:.1} m/s (moving forces of the paper's train, reduced path); \
                 V_1,2 = f1 d / 2 (paper Eq. 19, f1 = {f1:.3} Hz, d = 18.7 m) is {v12:.2} m/s, {:+.2} % from the peak",
                options.points[0].name,
                speeds[0],
                speeds[speeds.len() - 1],
                100.0 * (v12 / best - 1.0)
            ),
            &format!(
                "the speed of the largest max |a| over the same speeds by modal superposition of the {band_modes} modes up \
                 to {cutoff:.0} Hz, each a single degree of freedom under Σ P φ_j(x_a(t)) integrated exactly (Nigam & \
                 Jennings 1969), unfiltered. Eq. 19's V_1,2 is the first-order estimate of the peak: the spectrum of one \
                 crossing slopes across the resonance, and the higher modes add to the acceleration"
            ),
            best,
            reference_best,
            "m/s",
            Measure::Absolute,
            step,
            "one speed step: both are read on the same grid, and near the peak neighbouring speeds differ by less than \
             the higher modes add to the band-limited acceleration",
        ).with_plot(plot));
        }
        Ok(())
    });
}
