//! `analysis sweep`: max |a| (raw and in the EN 1990 A2 band) and max |u| at each point against
//! speed; the resonance speeds V_{n,i} = f_n d / i of the model's deck modes and the train's
//! characteristic distance, against the observed peaks; the speeds above the limit (Fig. 12).

use std::fmt::Write as _;

use serde_json::json;

use crate::case::{Case, PassageOptions, SoilSetting};
use crate::excitation::unevenness::Profile;
use crate::output::{csv, svg};

use super::modal::{Assembled, DampingFit, ModalSolution};
use super::passage::{Prepared, SoilModel, Solver};
use super::passage_run::{governing_error_of, path_word, train_of};
use super::{AnalysisError, RunOutput};

/// Local maxima of `y` above `floor`, as indices.
fn local_peaks(y: &[f64], floor: f64) -> Vec<usize> {
    (0..y.len())
        .filter(|&i| {
            y[i] >= floor
                && (i == 0 || y[i] >= y[i - 1])
                && (i + 1 == y.len() || y[i] > y[i + 1])
                && i > 0
                && i + 1 < y.len()
        })
        .collect()
}

/// The resonance speeds V_{n,i} = f d / i within [lo, hi].
pub fn resonance_speeds(f: f64, d: f64, lo: f64, hi: f64) -> Vec<(usize, f64)> {
    (1..200)
        .map(|i| (i, f * d / i as f64))
        .filter(|&(_, v)| v >= lo && v <= hi)
        .collect()
}

/// One sweep's curve: the passages at every speed on one ground.
struct Curve {
    /// "fixed base" or "on the soil".
    ground: &'static str,
    solver: String,
    results: Vec<super::passage::Passage>,
    /// The first deck frequency the resonance speeds are drawn from, Hz, and where it comes from.
    f1: f64,
    f1_source: &'static str,
    cutoff: f64,
    prepare_seconds: f64,
    sweep_seconds: f64,
    /// The largest band-limited acceleration's numerical error at the first point, m/s², and its
    /// parts (what was refined, the difference times its factor); `None` where not estimated.
    error: Option<(f64, Vec<(String, f64)>)>,
    /// Seconds the error estimate took (its prepared paths and passages).
    error_seconds: f64,
}

impl Curve {
    fn column(&self, k: usize, f: fn(&super::passage::Peaks) -> f64) -> Vec<f64> {
        self.results.iter().map(|r| f(&r.peaks[k])).collect()
    }
}

/// The sweep's passages on one prepared path, with the progress line.
fn sweep_curve(
    prepared: &Prepared<'_>,
    speeds: &[f64],
    profile: Option<&Profile>,
    ground: &'static str,
    prepare_seconds: f64,
    fallback_f1: f64,
    log: &mut dyn FnMut(&str),
) -> Result<Curve, AnalysisError> {
    log(&format!(
        "sweep: {} passages {ground} on {} threads",
        speeds.len(),
        rayon::current_num_threads()
    ));
    let total = speeds.len();
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let progress = move |done: usize| {
        if terminal {
            eprint!("\r  sweep {ground}: {done}/{total} passages");
            if done == total {
                eprintln!();
            }
        }
    };
    let started = std::time::Instant::now();
    let results = prepared.sweep(speeds, profile, &progress)?;
    let (f1, f1_source) = match (prepared.first_deck_frequency, prepared.is_on_soil()) {
        (Some(f), false) => (f, "the fixed-base modes"),
        (Some(f), true) => (f, "the modes on the soil's static stiffness"),
        (None, _) => (fallback_f1, "the fixed-base modes (the full path has none on the soil)"),
    };
    Ok(Curve {
        ground,
        solver: prepared.solver_name(),
        results,
        f1,
        f1_source,
        cutoff: prepared.cutoff,
        prepare_seconds,
        sweep_seconds: started.elapsed().as_secs_f64(),
        error: None,
        error_seconds: 0.0,
    })
}

/// The numerical error of a curve's largest band-limited acceleration at the first point
/// ([`governing_error_of`] of its passage). Only the governing passage runs again, on two more
/// prepared paths.
fn curve_error<'a>(
    curve: &mut Curve,
    speeds: &[f64],
    profile: Option<&Profile>,
    options: &PassageOptions,
    make: &dyn Fn(&PassageOptions) -> Result<Prepared<'a>, AnalysisError>,
    log: &mut dyn FnMut(&str),
) -> Result<(), AnalysisError> {
    let a0 = curve.column(0, |p| p.acceleration_filtered);
    let Some(k) = (0..a0.len()).max_by(|&x, &y| a0[x].total_cmp(&a0[y])) else {
        return Ok(());
    };
    let e = governing_error_of(speeds[k], a0[k], curve.cutoff, profile, options, make, log)?;
    let parts = e.parts.into_iter().map(|p| (p.refinement, p.error_m_s2)).collect();
    curve.error = Some((e.error_m_s2, parts));
    curve.error_seconds = e.seconds;
    Ok(())
}

/// The soil's side of a sweep: the model with free footing bases, its boundary elements reduced
/// to the footings (`foundation::footings`), and the path the options ask for on it.
struct SoilSweep {
    model: Assembled,
    response: crate::foundation::footings::FootingResponse,
    assemble_seconds: f64,
    response_seconds: f64,
    lag_bytes: usize,
}

fn soil_for_sweep(
    case: &Case,
    options: &PassageOptions,
    cache: &mut crate::foundation::soil::SoilCache,
    log: &mut dyn FnMut(&str),
) -> Result<SoilSweep, AnalysisError> {
    let block = case
        .soil
        .as_ref()
        .ok_or_else(|| AnalysisError::Other("`soil = on` needs a `soil` block in the case".into()))?;
    let started = std::time::Instant::now();
    log("sweep: building the model on the soil");
    let model = super::modal::assemble_case(
        case,
        crate::bridge::model::Parts {
            soil: true,
            ..Default::default()
        },
    )?;
    log("sweep: the boundary elements of the soil (assembled once per case, shared by its analyses)");
    let mut coupling =
        crate::foundation::soil::couple_cached(cache, &model.bridge, &model.system.dofs, block, options.dt)?;
    let assemble_seconds = started.elapsed().as_secs_f64();
    let lag_bytes = coupling.lag_bytes();
    log(&format!(
        "sweep: the soil's response to the footings' rigid motions ({} lags of {:.0} MB)",
        coupling.interface.lag_count(),
        lag_bytes as f64 / 1e6
    ));
    let started = std::time::Instant::now();
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let response = cache.footing_response(&mut coupling, &model.bridge.foundations, &model.system.dofs, &|n| {
        if terminal && n % 10 == 0 {
            eprint!("\r  the soil's step response: step {n}");
        }
    });
    if terminal {
        eprintln!();
    }
    let response = response?;
    Ok(SoilSweep {
        model,
        response,
        assemble_seconds,
        response_seconds: started.elapsed().as_secs_f64(),
        lag_bytes,
    })
}

/// The table of one curve: V_1,i against the nearest peak, the largest value, the limit.
fn report_curve(
    out: &mut RunOutput,
    curve: &Curve,
    point: &str,
    speeds: &[f64],
    d: f64,
    range: [f64; 3],
    limit: f64,
) -> Vec<f64> {
    let (lo, hi) = (range[0], range[1]);
    let a0 = curve.column(0, |p| p.acceleration_filtered);
    let v1 = resonance_speeds(curve.f1, d, lo, hi);
    let _ = writeln!(
        out.text,
        "  {}: solver {}; {:.1} s to prepare, {:.1} s for the passages ({:.2} s each on {} threads)",
        curve.ground,
        curve.solver,
        curve.prepare_seconds,
        curve.sweep_seconds,
        curve.sweep_seconds * rayon::current_num_threads() as f64 / speeds.len().max(1) as f64,
        rayon::current_num_threads()
    );
    let _ = writeln!(
        out.text,
        "    f1 = {:.3} Hz (from {}); acceleration band up to {:.1} Hz",
        curve.f1, curve.f1_source, curve.cutoff
    );
    let _ = writeln!(
        out.text,
        "    {:<10} {:>10}  {:>16}",
        "resonance", "V (m/s)", "nearest peak"
    );
    for &(i, v) in &v1 {
        // The largest response within ±4 % of V, if it is a peak of the curve there.
        let window: Vec<usize> = (0..speeds.len())
            .filter(|&k| (speeds[k] - v).abs() <= 0.04 * v)
            .collect();
        let near = window
            .iter()
            .copied()
            .max_by(|&x, &y| a0[x].total_cmp(&a0[y]))
            .filter(|&k| k > 0 && k + 1 < a0.len() && a0[k] >= a0[k - 1] && a0[k] >= a0[k + 1]);
        let text = near.map_or("no peak within 4 %".to_string(), |k| {
            format!("{:.1} m/s: {:.3} m/s²", speeds[k], a0[k])
        });
        let _ = writeln!(out.text, "    V_1,{i:<5} {v:>10.2}  {text:>16}");
    }
    let peak_index = (0..a0.len()).max_by(|&x, &y| a0[x].total_cmp(&a0[y]));
    if let Some(k) = peak_index {
        let _ = writeln!(
            out.text,
            "    largest: {:.3}{} m/s² at {:.1} m/s ({} in the band up to {:.1} Hz)",
            a0[k],
            curve.error.as_ref().map_or(String::new(), |e| format!(" ± {:.3}", e.0)),
            speeds[k],
            point,
            curve.cutoff
        );
        match &curve.error {
            Some((_, parts)) => {
                let _ = writeln!(
                    out.text,
                    "    numerical error of the largest, by re-running its passage ({:.1} s): {}",
                    curve.error_seconds,
                    parts
                        .iter()
                        .map(|(name, e)| format!("{name}: {e:.2e} m/s²"))
                        .collect::<Vec<_>>()
                        .join("; ")
                );
            }
            None => {
                let _ = writeln!(
                    out.text,
                    "    numerical error: not estimated on the soil (a re-run at dt/2 would march the soil's response again)"
                );
            }
        }
    }
    let over: Vec<f64> = speeds
        .iter()
        .zip(&a0)
        .filter(|(_, a)| **a > limit)
        .map(|(v, _)| *v)
        .collect();
    if over.is_empty() {
        let _ = writeln!(out.text, "    the limit {limit} m/s² is not exceeded at any speed");
    } else {
        let _ = writeln!(
            out.text,
            "    the limit {limit} m/s² is exceeded at {} speed(s): {}",
            over.len(),
            ranges(&over, range[2])
        );
    }
    over
}

#[allow(clippy::too_many_arguments)]
pub(super) fn sweep_analysis(
    case: &Case,
    label: &str,
    range: [f64; 3],
    options: &PassageOptions,
    limit: f64,
    a: &Assembled,
    modes: &ModalSolution,
    fit: &DampingFit,
    cache: &mut crate::foundation::soil::SoilCache,
    log: &mut dyn FnMut(&str),
    out: &mut RunOutput,
) -> Result<(), AnalysisError> {
    let train = train_of(case)?;
    let speeds = crate::case::sweep_speeds(range);
    let profile = match (&case.unevenness, options.unevenness) {
        (Some(u), true) => Some(Profile::new(u)),
        _ => None,
    };
    let fixed_f1 = modes.deck_mode(1).map_or(0.0, |i| modes.frequencies[i]);
    let mut curves = Vec::new();
    if options.soil != SoilSetting::On {
        log(&format!("sweep: preparing the {} path", path_word(options)));
        let started = std::time::Instant::now();
        let prepared = Prepared::new(a, modes, fit, &train, options, Solver::of(options))?;
        let prepare = started.elapsed().as_secs_f64();
        let mut curve = sweep_curve(
            &prepared,
            &speeds,
            profile.as_ref(),
            "fixed base",
            prepare,
            fixed_f1,
            log,
        )?;
        let make = |o: &PassageOptions| prepared.refined(a, modes, fit, &train, o, Solver::of(o));
        curve_error(&mut curve, &speeds, profile.as_ref(), options, &make, log)?;
        curves.push(curve);
    }
    let soil = match options.soil {
        SoilSetting::Off => None,
        SoilSetting::On | SoilSetting::Both => Some(soil_for_sweep(case, options, cache, log)?),
    };
    if let Some(s) = &soil {
        log(&format!("sweep: preparing the {} path on the soil", path_word(options)));
        let started = std::time::Instant::now();
        let prepared = Prepared::new_on_soil(
            &s.model,
            modes,
            fit,
            &train,
            options,
            SoilModel::Footings(s.response.clone()),
            Solver::of(options),
        )?;
        let prepare = started.elapsed().as_secs_f64() + s.assemble_seconds + s.response_seconds;
        curves.push(sweep_curve(
            &prepared,
            &speeds,
            profile.as_ref(),
            "on the soil",
            prepare,
            fixed_f1,
            log,
        )?);
    }
    let points = &options.points;
    let d = train.characteristic_distance();
    let (lo, hi) = (range[0], range[1]);
    let _ = writeln!(
        out.text,
        "\nanalysis {label}: {} from {lo} to {hi} m/s every {} m/s ({} passages{}), {:?} train model{}",
        train.name,
        range[2],
        speeds.len(),
        if curves.len() > 1 { " on each ground" } else { "" },
        options.model,
        if profile.is_some() {
            ", with unevenness"
        } else {
            ", smooth track"
        },
    );
    let _ = writeln!(out.text, "  characteristic distance d = {d:.2} m");
    if let Some(s) = &soil {
        let r = &s.response;
        let _ = writeln!(
            out.text,
            "  the soil reduced to the footings' rigid motions ({} motions): the boundary elements ({:.0} MB of lags, \
             ready in {:.1} s: assembled, or shared with an earlier analysis), their step response over {} steps of {} s (ready in {:.1} s: marched, or shared with an earlier analysis; settled to {:.1e}; \
             skew part {:.1e} of the static stiffness dropped)",
            r.motions(),
            s.lag_bytes as f64 / 1e6,
            s.assemble_seconds,
            r.length(),
            r.dt,
            s.response_seconds,
            r.settled,
            r.skew
        );
    }
    let mut summaries = Vec::new();
    for curve in &curves {
        let over = report_curve(out, curve, &points[0].name, &speeds, d, range, limit);
        let a0 = curve.column(0, |p| p.acceleration_filtered);
        let observed: Vec<f64> = local_peaks(&a0, 0.05 * a0.iter().cloned().fold(0.0, f64::max))
            .iter()
            .map(|&k| speeds[k])
            .collect();
        let v1 = resonance_speeds(curve.f1, d, lo, hi);
        summaries.push((
            curve.ground,
            json!({
                "solver": curve.solver,
                "first_deck_frequency_hz": curve.f1,
                "first_deck_frequency_from": curve.f1_source,
                "resonance_speeds_mode_1": v1.iter().map(|(i, v)| json!({"i": i, "speed_m_s": v})).collect::<Vec<_>>(),
                "observed_peaks_m_s": observed,
                "exceeded_at_m_s": over,
                "acceleration_band_hz": curve.cutoff,
                "max_az_band_m_s2": a0,
                "largest_error_m_s2": curve.error.as_ref().map(|e| json!({"error": e.0, "parts": e.1})),
                "seconds": {"prepare": curve.prepare_seconds, "passages": curve.sweep_seconds, "error_estimate": curve.error_seconds},
            }),
        ));
    }
    if curves.len() == 2 {
        let (f, s) = (
            curves[0].column(0, |p| p.acceleration_filtered),
            curves[1].column(0, |p| p.acceleration_filtered),
        );
        let (kf, ks) = (argmax(&f), argmax(&s));
        let _ = writeln!(
            out.text,
            "  soil against fixed base at {}: largest {:.3} m/s² at {:.1} m/s against {:.3} m/s² at {:.1} m/s ({:+.1} %)",
            points[0].name,
            s[ks],
            speeds[ks],
            f[kf],
            speeds[kf],
            100.0 * (s[ks] / f[kf] - 1.0)
        );
    }
    // Files.
    let mut headers = vec!["speed_m_s".to_string()];
    let mut cols: Vec<Vec<f64>> = vec![speeds.clone()];
    for curve in &curves {
        let tag = if curve.ground == "on the soil" { "_soil" } else { "" };
        for (k, p) in points.iter().enumerate() {
            headers.push(format!("{}{tag}_max_az_band_m_s2", p.name));
            cols.push(curve.column(k, |x| x.acceleration_filtered));
            headers.push(format!("{}{tag}_max_az_raw_m_s2", p.name));
            cols.push(curve.column(k, |x| x.acceleration));
            headers.push(format!("{}{tag}_max_uz_m", p.name));
            cols.push(curve.column(k, |x| x.displacement));
        }
    }
    let h_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
    let c_refs: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
    out.file(format!("{label}.csv"), csv::table(&h_refs, &c_refs));
    let mut plot = svg::Plot::new(
        format!("Maximum deck acceleration against speed ({})", train.name),
        "train speed (m/s)",
        "max |a| (m/s²)",
    );
    for curve in &curves {
        for (k, p) in points.iter().enumerate() {
            let mut series = svg::Series::line(
                format!("{}, {} (band up to {:.0} Hz)", p.name, curve.ground, curve.cutoff),
                speeds.clone(),
                curve.column(k, |x| x.acceleration_filtered),
            );
            if curve.ground == "on the soil" {
                series.style = svg::Style::Dashed;
            }
            plot.series.push(series);
        }
    }
    plot.hlines.push((limit, format!("limit {limit} m/s²")));
    for curve in &curves {
        let mark = if curve.ground == "on the soil" { " (soil)" } else { "" };
        for &(i, v) in &resonance_speeds(curve.f1, d, lo, hi) {
            plot.vlines.push((v, format!("V1,{i}{mark}")));
        }
    }
    out.file(format!("{label}.svg"), svg::render(&plot));
    let mut summary = json!({
        "kind": "sweep",
        "train": train.name,
        "model": format!("{:?}", options.model),
        "unevenness": profile.is_some(),
        "speeds_m_s": speeds,
        "characteristic_distance_m": d,
        "limit_m_s2": limit,
    });
    for (ground, s) in summaries {
        let key = if ground == "on the soil" { "soil" } else { "fixed_base" };
        summary[key] = s;
    }
    if let Some(s) = &soil {
        summary["soil"]["footings"] = json!({
            "motions": s.response.motions(),
            "steps": s.response.length(),
            "settled": s.response.settled,
            "skew": s.response.skew,
            "seconds": {"assemble": s.assemble_seconds, "response": s.response_seconds},
        });
    }
    out.summary.insert(label.to_string(), summary);
    Ok(())
}

fn argmax(x: &[f64]) -> usize {
    (0..x.len()).max_by(|&a, &b| x[a].total_cmp(&x[b])).unwrap_or(0)
}

/// Speeds as ranges: "80-85, 90 m/s".
fn ranges(v: &[f64], step: f64) -> String {
    let mut parts = Vec::new();
    let mut start = v[0];
    let mut last = v[0];
    for &x in &v[1..] {
        if x - last > 1.5 * step {
            parts.push((start, last));
            start = x;
        }
        last = x;
    }
    parts.push((start, last));
    parts
        .iter()
        .map(|(a, b)| if a == b { format!("{a}") } else { format!("{a}-{b}") })
        .collect::<Vec<_>>()
        .join(", ")
        + " m/s"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resonance_speeds_of_the_paper_train() {
        // V_{1,i} = f1 d / i with f1 = 9.4 Hz, d = 18.7 m: 175.8, 87.9, 58.6, 43.9, 35.2, 29.3 …
        let v = resonance_speeds(9.4, 18.7, 20.0, 120.0);
        assert_eq!(v.first().map(|x| x.0), Some(2));
        assert!((v[0].1 - 87.89).abs() < 0.01);
        assert!(v.iter().all(|x| x.1 >= 20.0));
        // i = 2 … 8 (V_1,9 = 19.5 m/s is below the range).
        assert_eq!(v.len(), 7);
    }

    #[test]
    fn peaks_and_ranges() {
        let y = [0.0, 1.0, 3.0, 2.0, 2.5, 2.4, 0.1];
        assert_eq!(local_peaks(&y, 0.5), vec![2, 4]);
        assert_eq!(ranges(&[80.0, 80.5, 81.0, 90.0], 0.5), "80-81, 90 m/s");
    }
}
