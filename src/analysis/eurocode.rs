//! `analysis eurocode`: the EN 1991-2 dynamic check on the case's track-bridge. Every train (the
//! ten HSLM-A, the case's, or both) crosses as moving forces on the reduced path, over the
//! speeds from `from` to 1.2 × the line speed, refined round each resonance speed f1·D/i; per
//! output point the envelope of the peak deck acceleration (in the band up to max(30 Hz, 1.5 f1,
//! f3)) and displacement, with the governing train and speed, against the limit for the track.
//! DER and LIR (ERRI D214) on the beam with the deck's first mode (its frequency, its modal mass
//! at midspan and its damping) are shown beside as the simplified first look.

use super::AnalysisError;
use super::modal::{Assembled, DampingFit, ModalSolution};
use super::passage::{Prepared, Solver};
pub(crate) use super::results::{ErrorEstimate, TrainPeaks};
use super::results::{EurocodeResult, Governing, PointCheck, SimplifiedBeam, TrainRow};
use super::structure::CheckedStructure;
use crate::case::TrainSpec;
use crate::case::{
    Case, Contact, EurocodeCheck, EurocodeDamping, EurocodeTrains, PassageOptions, SoilSetting, SolverChoice,
    VehicleModel,
};
use crate::eurocode::simplified::{Method, der, lir};
use crate::eurocode::{acceleration_limit, additional_damping, check_speeds, counted_frequency, table_6_6};
use crate::fem::damping::Rayleigh;
use crate::train::Train;

/// One refinement of the resolution for a result's error estimate (issue 18): the governing
/// train and speed run again with it, and the difference, times `factor`, is its part of the
/// error. For a step halved in a scheme of order 2 the factor is 4/3 (Richardson: the error of
/// the coarse value is (a_h − a_{h/2}) · 2²/(2² − 1)); for the modal cutoff it is 1: the
/// governing case runs with the cutoff lowered by a third (not below the band), and the
/// difference bounds the truncation's part from above, since the truncation error shrinks as the
/// cutoff rises (the rails' residual flexibility carries the truncated modes' static part). A
/// raised cutoff would need the modes solved again: on the paper's bridge that took longer than
/// the whole sweep.
pub(crate) struct Refinement<'a> {
    /// "dt/2 = 0.5 ms (Richardson, order 2)".
    pub name: String,
    pub factor: f64,
    /// The peaks (band-limited acceleration, displacement) at each point of train `t` at `speed`.
    #[allow(clippy::type_complexity)]
    pub run: Box<dyn Fn(usize, f64) -> Result<Vec<(f64, f64)>, AnalysisError> + Sync + 'a>,
}

/// The modal cutoff a truncation estimate runs with: two thirds of `cutoff`, not below the band
/// `band` (Hz); `None` when that leaves no room below the cutoff.
pub(crate) fn lowered_cutoff(cutoff: f64, band: f64) -> Option<f64> {
    let lowered = (2.0 * cutoff / 3.0).max(band);
    (lowered < 0.95 * cutoff).then_some(lowered)
}

/// The verdict on `value ± error` against `limit`: `None` when the margin is within the error.
pub(crate) fn verdict(value: f64, error: f64, limit: f64) -> Option<bool> {
    if value + error <= limit {
        Some(true)
    } else if value - error > limit {
        Some(false)
    } else {
        None
    }
}

/// What a check's report says about how it was computed, beside the peaks.
struct Report<'a> {
    pub check: &'a EurocodeCheck,
    pub f1: f64,
    /// max(30 Hz, 1.5 f1, f3), Hz.
    pub counted: f64,
    pub damping_text: String,
    /// How the structure was solved: "the reduced path (…)".
    pub path_text: String,
    /// The beam of DER and LIR, when they apply.
    pub simplified: Option<SimplifiedBeam>,
    /// The closing paragraph.
    pub assumptions: String,
    pub seconds: f64,
    /// The refinements the governing values are re-run with, for their error estimates.
    pub refinements: Vec<Refinement<'a>>,
    /// Seconds spent preparing the refinements (their runs are timed in `check_result`).
    pub error_seconds: f64,
}

/// The mass per length of the simply supported beam whose first mode has the deck's first mode's
/// modal mass at `point`: m L / 2 = 1/φ² for the M-normalised shape.
fn first_mode_mass_per_length(
    a: &Assembled,
    modes: &ModalSolution,
    point: &crate::case::Point,
    span: f64,
) -> Option<f64> {
    let m1 = modes.deck_mode(1)?;
    let node = a.bridge.locate(point)?;
    let dof = a.system.dofs.index((node, 2)).ok().flatten()?;
    let phi = modes.shapes[(dof, m1)];
    Some(2.0 / (span * phi * phi))
}

pub(crate) fn deck_name(deck: crate::eurocode::DeckType) -> &'static str {
    match deck {
        crate::eurocode::DeckType::SteelComposite => "steel or composite",
        crate::eurocode::DeckType::PrestressedConcrete => "prestressed concrete",
        crate::eurocode::DeckType::ReinforcedConcrete => "reinforced concrete or filler beams",
    }
}

/// The trains of the check, each with the regular distance D its resonance speeds f1·D/i are
/// built on ([`Train::resonance_distance`]).
pub(crate) fn trains(
    case_train: Option<&TrainSpec>,
    which: &EurocodeTrains,
) -> Result<Vec<(Train, f64)>, AnalysisError> {
    let build = |spec: &TrainSpec| {
        let t = super::passage_output::build_train(spec)?;
        let d = t.resonance_distance(Some(spec));
        Ok((t, d))
    };
    let mut out = which
        .library_trains()
        .into_iter()
        .map(|n| build(&TrainSpec::Library(n)))
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    if which.case() {
        let spec =
            case_train.ok_or_else(|| AnalysisError::Other("`trains = case` needs a train in the case".into()))?;
        out.push(build(spec)?);
    }
    Ok(out)
}

/// The one driver of the check, on any structure: every train at every speed, and the governing
/// cases again for their errors.
pub(crate) fn check<S: CheckedStructure>(
    structure: &S,
    case_train: Option<&TrainSpec>,
    check: &EurocodeCheck,
    log: &mut dyn FnMut(&str),
) -> Result<EurocodeResult, AnalysisError> {
    let (f1, counted) = structure.band()?;
    let (damping, damping_text) = structure.damping(check, f1, counted);
    let (trains, coaches): (Vec<Train>, Vec<f64>) = trains(case_train, &check.trains)?.into_iter().unzip();
    let speeds = check_speeds(check.from, check.line_speed, check.step, 4, &[f1], &coaches);
    if speeds.is_empty() {
        return Err(AnalysisError::Other(format!(
            "`analysis eurocode`: no speeds from {} m/s to 1.2 × {} m/s",
            check.from, check.line_speed
        )));
    }
    let path = structure.prepare(check, &damping, &trains, log)?;
    let started = std::time::Instant::now();
    let mut results = Vec::new();
    for (train, &coach) in trains.iter().zip(&coaches) {
        results.push(structure.train_peaks(&path, check, train, coach, &speeds, log)?);
    }
    let seconds = started.elapsed().as_secs_f64();
    let simplified = structure.simplified(check, &damping, f1)?;
    let error_started = std::time::Instant::now();
    let refinements = structure.refinements(&path, check, counted, &trains, log)?;
    let report = Report {
        check,
        f1,
        counted,
        damping_text,
        path_text: structure.path_text(&path, check),
        simplified,
        assumptions: structure.assumptions(check, simplified.as_ref()),
        seconds,
        refinements,
        error_seconds: error_started.elapsed().as_secs_f64(),
    };
    check_result(report, &speeds, results)
}

/// The 3D deck of a case as the check sees it: its model, the modes that set its damping and
/// their Rayleigh fit.
pub(super) struct Deck<'m> {
    pub case: &'m Case,
    pub a: &'m Assembled,
    pub modes: &'m ModalSolution,
    pub fit: &'m DampingFit,
}

/// The deck's path for the check: the moving-force passages (reduced or full), the outputs'
/// static influence lines, the check's damping and its passage options.
pub(super) struct DeckPath<'p> {
    prepared: Prepared<'p>,
    influences: Vec<Vec<f64>>,
    fit: DampingFit,
    options: PassageOptions,
}

impl Deck<'_> {
    /// One moving-force passage of `train` at `speed` on `p`: the peaks at every point.
    fn peaks(p: &Prepared, train: &Train, speed: f64) -> Result<Vec<(f64, f64)>, AnalysisError> {
        let (vehicle, stepper) = p
            .other_level(train, VehicleModel::Force)
            .ok_or_else(|| AnalysisError::Other(format!("{}: no moving-force model", train.name)))?;
        let length = train.axles.iter().fold(0.0f64, |m, x| m.max(x.position));
        let r = p.run_with(&vehicle, &stepper, &[], speed, p.steps_for(speed, length), None)?;
        Ok(r.peaks
            .iter()
            .map(|p| (p.acceleration_filtered, p.displacement))
            .collect())
    }
}

impl CheckedStructure for Deck<'_> {
    type Damping = DampingFit;
    type Path<'p>
        = DeckPath<'p>
    where
        Self: 'p;

    fn band(&self) -> Result<(f64, f64), AnalysisError> {
        let modes = self.modes;
        let f = |n: usize| modes.deck_mode(n).map(|i| modes.frequencies[i]);
        let f1 = f(1).ok_or_else(|| AnalysisError::Other("the eurocode check needs the first deck mode".into()))?;
        Ok((f1, counted_frequency(f1, f(3).unwrap_or(0.0))))
    }

    fn damping(&self, check: &EurocodeCheck, f1: f64, counted: f64) -> (DampingFit, String) {
        deck_damping(check.damping, self.fit, f1, counted, self.case.bridge.span)
    }

    fn prepare<'p>(
        &'p self,
        check: &EurocodeCheck,
        fit: &DampingFit,
        trains: &[Train],
        log: &mut dyn FnMut(&str),
    ) -> Result<DeckPath<'p>, AnalysisError> {
        let options = PassageOptions {
            model: VehicleModel::Force,
            soil: SoilSetting::Off,
            unevenness: false,
            contact: Contact::Linear,
            contact_stiffness: crate::interaction::contact::PAPER_HERTZ_STIFFNESS,
            dt: check.dt,
            free_vibration: check.free_vibration,
            solver: check.solver,
            modal_cutoff: check.modal_cutoff,
            points: check.points.clone(),
            receivers: Vec::new(),
        };
        log("eurocode: preparing the structure path");
        let prepared = Prepared::new(
            self.a,
            self.modes,
            fit,
            &trains[0],
            &options,
            match check.solver {
                SolverChoice::Modal => Solver::Modal {
                    cutoff: check.modal_cutoff,
                },
                SolverChoice::Full => Solver::Full,
            },
        )?;
        // Each output's static influence vector K⁻¹e_out, for the static displacement under each
        // train (the dynamic amplification).
        log("eurocode: the outputs' static influence lines");
        let influences = static_influences(self.a, &check.points)?;
        Ok(DeckPath {
            prepared,
            influences,
            fit: fit.clone(),
            options,
        })
    }

    fn train_peaks(
        &self,
        path: &DeckPath<'_>,
        _check: &EurocodeCheck,
        train: &Train,
        coach: f64,
        speeds: &[f64],
        log: &mut dyn FnMut(&str),
    ) -> Result<TrainPeaks, AnalysisError> {
        let prepared = &path.prepared;
        log(&format!("eurocode: {} at {} speeds", train.name, speeds.len()));
        let (vehicle, stepper) = prepared
            .other_level(train, VehicleModel::Force)
            .ok_or_else(|| AnalysisError::Other(format!("{}: no moving-force model", train.name)))?;
        let length = train.axles.iter().fold(0.0f64, |m, x| m.max(x.position));
        let peaks: Result<Vec<Vec<(f64, f64)>>, AnalysisError> = {
            use rayon::prelude::*;
            speeds
                .par_iter()
                .map(|&v| {
                    let steps = prepared.steps_for(v, length);
                    let r = prepared.run_with(&vehicle, &stepper, &[], v, steps, None)?;
                    Ok(r.peaks
                        .iter()
                        .map(|p| (p.acceleration_filtered, p.displacement))
                        .collect())
                })
                .collect()
        };
        Ok(TrainPeaks {
            name: train.name.clone(),
            coach,
            peaks: peaks?,
            static_max: path
                .influences
                .iter()
                .map(|line| Some(prepared.static_maximum(&vehicle, line)))
                .collect(),
            axles: train.axles.iter().map(|x| (x.position, x.static_load)).collect(),
        })
    }

    fn path_text(&self, path: &DeckPath<'_>, check: &EurocodeCheck) -> String {
        match check.solver {
            SolverChoice::Modal => format!("the reduced path ({})", path.prepared.solver_name()),
            SolverChoice::Full => format!("the full path ({})", path.prepared.solver_name()),
        }
    }

    /// The beam with the first deck mode: its modal mass at midspan m L / 2 = 1/φ², ζ1 of the
    /// check's damping.
    fn simplified(
        &self,
        check: &EurocodeCheck,
        fit: &DampingFit,
        f1: f64,
    ) -> Result<Option<SimplifiedBeam>, AnalysisError> {
        let span = self.case.bridge.span;
        let beam_mass = first_mode_mass_per_length(self.a, self.modes, &check.points[0], span).ok_or_else(|| {
            AnalysisError::Other(format!("the output point {} is not on the model", check.points[0].name))
        })?;
        Ok(Some(SimplifiedBeam {
            span,
            mass_per_length: beam_mass,
            zeta1: fit.rayleigh().zeta(std::f64::consts::TAU * f1),
        }))
    }

    fn assumptions(&self, check: &EurocodeCheck, simplified: Option<&SimplifiedBeam>) -> String {
        let (beam_mass, zeta1) = simplified.map_or((f64::NAN, f64::NAN), |b| (b.mass_per_length, b.zeta1));
        format!(
            "Assumptions: moving forces (no vehicle-bridge interaction, hence Δζ with `damping = table`); fixed base; \
             smooth track; on the reduced path the modes up to {} Hz with the rails' residual flexibility; DER and LIR on a \
             simply supported beam with the first deck mode (modal mass at midspan, {beam_mass:.0} kg/m; ζ1 = {:.2} %), \
             over the same speeds; the static displacement under each train by the output's static influence line \
             along the rails.",
            check.modal_cutoff,
            100.0 * zeta1
        )
    }

    /// The governing cases again at dt/2 and, on the reduced path, with the modal cutoff lowered
    /// by a third (`Refinement`).
    fn refinements<'a, 'p: 'a>(
        &'a self,
        path: &'a DeckPath<'p>,
        _check: &'a EurocodeCheck,
        counted: f64,
        trains: &'a [Train],
        log: &mut dyn FnMut(&str),
    ) -> Result<Vec<Refinement<'a>>, AnalysisError> {
        log("eurocode: the error estimates' structure paths (dt/2, and a lower modal cutoff)");
        let mut refinements = Vec::new();
        for (name, factor, refined) in super::passage_output::refinements(&path.options, counted) {
            let p = path.prepared.refined(
                self.a,
                self.modes,
                &path.fit,
                &trains[0],
                &refined,
                Solver::of(&refined),
            )?;
            refinements.push(Refinement {
                name,
                factor,
                run: Box::new(move |t, v| Self::peaks(&p, &trains[t], v)),
            });
        }
        Ok(refinements)
    }
}

/// The check's damping on the deck and its sentence: the bridge's own (`fit`), or Table 6.6 + Δζ
/// for `span` as Rayleigh damping at f1 and the counted frequency (Hz; at or above ζ outside
/// them, below it between: the usual compromise).
fn deck_damping(damping: EurocodeDamping, fit: &DampingFit, f1: f64, counted: f64, span: f64) -> (DampingFit, String) {
    match damping {
        EurocodeDamping::Case => (
            fit.clone(),
            format!(
                "the bridge's own: ζ = {:.2} % at deck modes {} and {} (Rayleigh)",
                100.0 * fit.zeta,
                fit.modes[0],
                fit.modes[1]
            ),
        ),
        EurocodeDamping::Table(deck) => {
            let base = table_6_6(deck, span);
            let extra = additional_damping(span);
            let zeta = base + extra;
            let tau = std::f64::consts::TAU;
            let r = Rayleigh::from_two_modes(zeta, tau * f1, zeta, tau * counted);
            (
                DampingFit {
                    zeta,
                    modes: fit.modes,
                    frequencies: [f1, counted],
                    alpha0: r.alpha0,
                    alpha1: r.alpha1,
                },
                format!(
                    "EN 1991-2 Table 6.6 ({}, L = {span} m): {:.2} %, plus Δζ = {:.2} % for moving forces (6.13): ζ = {:.2} % \
                     at f1 = {f1:.2} Hz and at {counted:.1} Hz (Rayleigh)",
                    deck_name(deck),
                    100.0 * base,
                    100.0 * extra,
                    100.0 * zeta
                ),
            )
        }
    }
}

/// Each output point's static influence vector K⁻¹e_out (its vertical DOF's column of the
/// static flexibility), for the static displacement under each train.
fn static_influences(a: &Assembled, points: &[crate::case::Point]) -> Result<Vec<Vec<f64>>, AnalysisError> {
    let factor = crate::fem::sparse::SparseFactor::with_settings(&a.system.k, "static stiffness", faer::Par::Seq)
        .map_err(|source| AnalysisError::Fem {
            what: "factoring the static stiffness",
            source,
        })?;
    let n = a.system.dofs.len();
    points
        .iter()
        .map(|point| {
            let dof = a
                .bridge
                .locate(point)
                .and_then(|node| a.system.dofs.index((node, 2)).ok().flatten())
                .ok_or_else(|| AnalysisError::Other(format!("the output point {} is not on the model", point.name)))?;
            let mut e = faer::Col::<f64>::zeros(n);
            e[dof] = 1.0;
            factor.solve_col_in_place(&mut e);
            Ok((0..n).map(|i| e[i]).collect::<Vec<f64>>())
        })
        .collect()
}

/// A refined run already made: (refinement, train, speed index, the peaks at every point).
type Refined = (String, usize, usize, Vec<(f64, f64)>);

/// The check's result from every train's peaks: per point the envelope, the governing values
/// with their errors (the governing cases re-run by `report.refinements`), the verdicts and each
/// train's row with DER and LIR.
fn check_result(report: Report, speeds: &[f64], results: Vec<TrainPeaks>) -> Result<EurocodeResult, AnalysisError> {
    let check = report.check;
    let limit = acceleration_limit(check.track);
    let mut cache: Vec<Refined> = Vec::new();
    let mut error_seconds = report.error_seconds;
    let points = (0..check.points.len())
        .map(|pi| point_check(&report, speeds, &results, pi, limit, &mut cache, &mut error_seconds))
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    Ok(EurocodeResult {
        label: check.label.clone(),
        line_speed: check.line_speed,
        f1: report.f1,
        counted_frequency: report.counted,
        limit,
        damping: report.damping_text,
        path: report.path_text,
        assumptions: report.assumptions,
        speeds: speeds.to_vec(),
        trains: results,
        simplified: report.simplified,
        points,
        error_estimated: !report.refinements.is_empty(),
        seconds: report.seconds,
        error_estimate_seconds: error_seconds,
    })
}

/// The check at point `pi`: the envelope, the governing values and their errors, the verdict
/// and the trains' rows. The refined runs are kept in `cache` (a governing case shared by two
/// values or points runs once) and timed into `error_seconds`.
#[allow(clippy::too_many_arguments)]
fn point_check(
    report: &Report,
    speeds: &[f64],
    results: &[TrainPeaks],
    pi: usize,
    limit: f64,
    cache: &mut Vec<Refined>,
    error_seconds: &mut f64,
) -> Result<PointCheck, AnalysisError> {
    let env = envelope_of(results, speeds.len(), |r, k| r.peaks[k][pi].0);
    let env_u = envelope_of(results, speeds.len(), |r, k| r.peaks[k][pi].1);
    let (kg, &(a_max, tg)) = env
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.0.total_cmp(&y.1.0))
        .ok_or_else(|| AnalysisError::Other("no speeds".into()))?;
    let (ku, &(u_max, tu)) = env_u
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.0.total_cmp(&y.1.0))
        .ok_or_else(|| AnalysisError::Other("no speeds".into()))?;
    // The governing values' numerical error: each refinement re-runs the governing train at
    // the governing speed (for the acceleration and, if another, for the displacement).
    let mut estimate = |t: usize, k: usize, of: fn((f64, f64)) -> f64| -> Result<ErrorEstimate, AnalysisError> {
        let base = of(results[t].peaks[k][pi]);
        let mut parts = Vec::new();
        for r in &report.refinements {
            let refined = match cache.iter().find(|c| c.0 == r.name && c.1 == t && c.2 == k) {
                Some(c) => c.3.clone(),
                None => {
                    let started = std::time::Instant::now();
                    let p = (r.run)(t, speeds[k])?;
                    *error_seconds += started.elapsed().as_secs_f64();
                    cache.push((r.name.clone(), t, k, p.clone()));
                    p
                }
            };
            parts.push((r.name.clone(), r.factor * (base - of(refined[pi])).abs()));
        }
        Ok(ErrorEstimate {
            error: parts.iter().map(|p| p.1).sum(),
            parts,
        })
    };
    let a_err = estimate(tg, kg, |p| p.0)?;
    let u_err = estimate(tu, ku, |p| p.1)?;
    Ok(PointCheck {
        point: report.check.points[pi].name.clone(),
        verdict: verdict(a_max, a_err.error, limit),
        passes: a_max <= limit,
        acceleration: Governing {
            value: a_max,
            train: tg,
            speed_index: kg,
            speed: speeds[kg],
            error: a_err,
        },
        displacement: Governing {
            value: u_max,
            train: tu,
            speed_index: ku,
            speed: speeds[ku],
            error: u_err,
        },
        trains: train_rows(report, speeds, results, pi, limit),
        envelope_acceleration: env,
        envelope_displacement: env_u,
    })
}

/// Each train's row at point `pi`: its largest acceleration and the speed of it, the nearest
/// resonance speed, its largest and static displacement, DER and LIR over the same speeds.
fn train_rows(report: &Report, speeds: &[f64], results: &[TrainPeaks], pi: usize, limit: f64) -> Vec<TrainRow> {
    let f1 = report.f1;
    results
        .iter()
        .map(|r| {
            let (k, (am, _)) = r
                .peaks
                .iter()
                .map(|p| p[pi])
                .enumerate()
                .max_by(|x, y| x.1.0.total_cmp(&y.1.0))
                .unwrap_or((0, (f64::NAN, f64::NAN)));
            let um = r.peaks.iter().map(|p| p[pi].1).fold(0.0f64, f64::max);
            let stat = r.static_max[pi];
            let daf = stat.map(|s| um / s);
            let (d, l) = match report.simplified {
                Some(SimplifiedBeam {
                    span,
                    mass_per_length: mass,
                    zeta1,
                }) => {
                    let simplified = |m: Method| {
                        speeds
                            .iter()
                            .map(|&v| m(&r.axles, span, mass, f1, zeta1, v))
                            .fold(0.0f64, f64::max)
                    };
                    (Some(simplified(der)), Some(simplified(lir)))
                }
                None => (None, None),
            };
            let nearest = (1..=4)
                .map(|i| f1 * r.coach / i as f64)
                .min_by(|x, y| (x - speeds[k]).abs().total_cmp(&(y - speeds[k]).abs()))
                .unwrap_or(f64::NAN);
            TrainRow {
                train: r.name.clone(),
                coach_length: r.coach,
                max_acceleration: am,
                speed: speeds[k],
                nearest_resonance_speed: nearest,
                max_displacement: um,
                static_displacement: stat,
                dynamic_amplification: daf,
                der: d,
                lir: l,
                passes: am <= limit,
            }
        })
        .collect()
}

/// The largest value over the trains at each of `n` speeds, and its train.
pub(crate) fn envelope_of(
    results: &[TrainPeaks],
    n: usize,
    value: impl Fn(&TrainPeaks, usize) -> f64,
) -> Vec<(f64, usize)> {
    (0..n)
        .map(|k| {
            results
                .iter()
                .enumerate()
                .map(|(t, r)| (value(r, k), t))
                .fold((f64::NEG_INFINITY, 0), |b, x| if x.0 > b.0 { x } else { b })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::verdict;

    /// A verdict is given only when the margin to the limit exceeds the numerical error.
    #[test]
    fn a_margin_within_the_error_is_indeterminate() {
        assert_eq!(verdict(3.0, 0.1, 3.5), Some(true));
        assert_eq!(verdict(4.0, 0.1, 3.5), Some(false));
        assert_eq!(verdict(3.45, 0.1, 3.5), None);
        assert_eq!(verdict(3.55, 0.1, 3.5), None);
        assert_eq!(verdict(3.5, 0.0, 3.5), Some(true));
        assert_eq!(verdict(f64::NAN, 0.1, 3.5), None);
    }
}
