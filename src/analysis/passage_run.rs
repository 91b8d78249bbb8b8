//! `analysis passage`: per speed, the deck response at the points (displacement, acceleration;
//! with unevenness the total and the quasi-static part of a smooth-track run, Fig. 11), the
//! contact force of every axle, the vehicle's wheel, bogie and body (Fig. 10), their one-third
//! octave band spectra, and the load transmitted at midspan by the train at its level against
//! the moving force model (Fig. 9). The helpers it shares with the sweep (`sweep.rs`), the
//! eurocode check and the beam are here too: the train, the speed in a file name, the refinements
//! of an error estimate.

use std::fmt::Write as _;

use serde_json::json;

use crate::case::{Case, PassageOptions, SoilSetting, SolverChoice, VehicleModel};
use crate::excitation::unevenness::Profile;
use crate::output::{csv, svg};
use crate::signal::octave::third_octave;
use crate::train::Train;

use super::modal::{Assembled, DampingFit, ModalSolution};
use super::passage::{Prepared, SoilModel, Solver, transmitted_load};
use super::{AnalysisError, RunOutput};

/// The band of the one-third octave spectra, Hz.
const OCTAVE_RANGE: [f64; 2] = [1.0, 250.0];

pub(super) fn path_word(options: &PassageOptions) -> &'static str {
    if options.solver == SolverChoice::Full {
        "full"
    } else {
        "modal"
    }
}

pub(super) fn train_of(case: &Case) -> Result<Train, AnalysisError> {
    case_train(case.train.as_ref())
}

/// The case's train, built (a deck's or a beam's).
pub(super) fn case_train(spec: Option<&crate::case::TrainSpec>) -> Result<Train, AnalysisError> {
    let spec =
        spec.ok_or_else(|| AnalysisError::Other("a passage needs a train: add `train = library.paper_hst`".into()))?;
    build_train(spec)
}

/// A train from its spec, its failure as an analysis error.
pub(super) fn build_train(spec: &crate::case::TrainSpec) -> Result<Train, AnalysisError> {
    crate::train::build(spec).map_err(AnalysisError::Train)
}

/// A speed in a file name: `80ms`, `87p5ms`.
pub(super) fn speed_tag(v: f64) -> String {
    let s = format!("{v:.1}");
    format!("{}ms", s.trim_end_matches(".0").replace('.', "p"))
}

#[allow(clippy::too_many_arguments)]
pub(super) fn passage_analysis(
    case: &Case,
    label: &str,
    speeds: &[f64],
    options: &PassageOptions,
    a: &Assembled,
    modes: &ModalSolution,
    fit: &DampingFit,
    cache: &mut crate::foundation::soil::SoilCache,
    log: &mut dyn FnMut(&str),
    out: &mut RunOutput,
) -> Result<(), AnalysisError> {
    let train = train_of(case)?;
    log(&format!("passage: preparing the {} path", path_word(options)));
    let prepared = Prepared::new(a, modes, fit, &train, options, Solver::of(options))?;
    let profile = match (&case.unevenness, options.unevenness) {
        (Some(u), true) => Some(Profile::new(u)),
        _ => None,
    };
    let comparison = if options.model != VehicleModel::Force {
        prepared.other_level(&train, VehicleModel::Force)
    } else {
        None
    };
    let offsets: Vec<f64> = prepared.vehicle.axles.iter().map(|x| x.offset).collect();
    let midspan = a.bridge.model_x(a.bridge.span / 2.0);
    let sleeper = case.track.sleeper.spacing;
    let _ = writeln!(
        out.text,
        "\nanalysis {label}: {} at {} speed(s), {:?} train model, {} contact, solver {}, dt = {} s",
        train.name,
        speeds.len(),
        options.model,
        if options.contact == crate::case::Contact::Hertz {
            "Hertz"
        } else {
            "linear"
        },
        prepared.solver_name(),
        options.dt
    );
    // On the soil: the model with free footing bases and its boundary elements, the full path.
    let soil_model = match (&case.soil, options.soil) {
        (Some(_), SoilSetting::On | SoilSetting::Both) => {
            log("passage: building the model on the soil");
            Some(super::modal::assemble_case(
                case,
                crate::bridge::model::Parts {
                    soil: true,
                    ..Default::default()
                },
            )?)
        }
        (None, SoilSetting::On | SoilSetting::Both) => {
            return Err(AnalysisError::Other(
                "`soil = on` needs a `soil` block in the case".into(),
            ));
        }
        _ => None,
    };
    let mut reduced_on_soil = None;
    let on_soil = match (&soil_model, &case.soil) {
        (Some(a_soil), Some(block)) => {
            log("passage: the boundary elements of the soil (assembled once per case, shared by its analyses)");
            let mut coupling =
                crate::foundation::soil::couple_cached(cache, &a_soil.bridge, &a_soil.system.dofs, block, options.dt)?;
            let _ = writeln!(
                out.text,
                "  on the soil: {} boundary elements, {} nodes, β = {:.3}, {} lags, {:.0} MB of lag matrices, step {} s",
                coupling.mesh.elements.len(),
                coupling.mesh.nodes.len(),
                coupling.beta,
                coupling.interface.lag_count(),
                coupling.lag_bytes() as f64 / 1e6,
                coupling.dt
            );
            if options.soil == SoilSetting::On {
                let _ = writeln!(out.text, "  (the fixed base runs too, for the comparison)");
            }
            // The full path marches the boundary elements; the modal path runs on the soil reduced
            // to the footings. The full path also runs the reduced one beside it, as a check the
            // user sees on the case's own soil (the step response does not touch the soil's state).
            let solver = Solver::of(options);
            log("passage: the soil's response to the footings' rigid motions");
            let response =
                cache.footing_response(&mut coupling, &a_soil.bridge.foundations, &a_soil.system.dofs, &|_| {});
            let response = match (solver, response) {
                (_, Ok(r)) => {
                    let _ = writeln!(
                        out.text,
                        "  the soil reduced to the footings' rigid motions: step response over {} steps (settled to {:.1e})",
                        r.length(),
                        r.settled
                    );
                    Some(r)
                }
                (Solver::Full, Err(e)) => {
                    let _ = writeln!(out.text, "  (no reduced path on this soil: {e})");
                    None
                }
                (_, Err(e)) => return Err(e.into()),
            };
            let (soil, reduced) = match (solver, response) {
                (Solver::Full, r) => (SoilModel::BoundaryElements(coupling), r),
                (_, r) => (SoilModel::Footings(r.expect("refused above")), None),
            };
            reduced_on_soil = match reduced {
                Some(r) => Some(Prepared::new_on_soil(
                    a_soil,
                    modes,
                    fit,
                    &train,
                    options,
                    SoilModel::Footings(r),
                    Solver::Modal {
                        cutoff: options.modal_cutoff,
                    },
                )?),
                None => None,
            };
            Some(Prepared::new_on_soil(
                a_soil, modes, fit, &train, options, soil, solver,
            )?)
        }
        _ => None,
    };
    let _ = writeln!(
        out.text,
        "  acceleration band (EN 1990 A2.4.4.2.1): up to {:.1} Hz; the first axle starts at x = {:.1} m",
        prepared.cutoff,
        prepared.start - a.bridge.overhang
    );
    let mut summary = Vec::new();
    // The governing speed: the largest band-limited acceleration at the first point.
    let mut governing: Option<(f64, f64)> = None;
    for &v in speeds {
        log(&format!("passage: {v} m/s, {} steps", prepared.steps(v)));
        let smooth = prepared.run(v, None)?;
        let total = match &profile {
            Some(p) => Some(prepared.run(v, Some(p))?),
            None => None,
        };
        let main = total.as_ref().unwrap_or(&smooth);
        if let Some(first) = main.peaks.first()
            && governing.is_none_or(|g| first.acceleration_filtered > g.1)
        {
            governing = Some((v, first.acceleration_filtered));
        }
        let tag = format!("{label}-{}", speed_tag(v));
        let h = &main.history;
        let dt = prepared.dt;
        // Histories at the points.
        let mut headers = vec!["time_s".to_string()];
        let mut cols: Vec<&[f64]> = vec![&h.time];
        for (k, pnt) in prepared.points.iter().enumerate() {
            headers.push(format!("{}_uz_m", pnt.name));
            headers.push(format!("{}_az_m_s2", pnt.name));
            cols.push(&h.outputs[k][0]);
            cols.push(&h.outputs[k][2]);
            if total.is_some() {
                headers.push(format!("{}_az_quasi_static_m_s2", pnt.name));
                cols.push(&smooth.history.outputs[k][2]);
            }
        }
        let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
        out.file(format!("{tag}.csv"), csv::table(&header_refs, &cols));
        // Axle forces.
        let mut fh = vec!["time_s".to_string()];
        fh.extend((1..=h.axle_forces.len()).map(|i| format!("axle_{i}_n")));
        let fh_refs: Vec<&str> = fh.iter().map(String::as_str).collect();
        let mut fc: Vec<&[f64]> = vec![&h.time];
        fc.extend(h.axle_forces.iter().map(Vec::as_slice));
        out.file(format!("{tag}-forces.csv"), csv::table(&fh_refs, &fc));
        // Vehicle and the unevenness under the first axle.
        let under: Vec<f64> = h
            .time
            .iter()
            .map(|t| profile.as_ref().map_or(0.0, |p| p.at(prepared.start + v * t)))
            .collect();
        if !prepared.recorded.is_empty() {
            let mut vh = vec!["time_s".to_string()];
            vh.extend(prepared.recorded.iter().map(|(n, _)| format!("{n}_m")));
            vh.push("unevenness_axle_1_m".into());
            let vh_refs: Vec<&str> = vh.iter().map(String::as_str).collect();
            let mut vc: Vec<&[f64]> = vec![&h.time];
            vc.extend(h.vehicle.iter().map(Vec::as_slice));
            vc.push(&under);
            out.file(format!("{tag}-vehicle.csv"), csv::table(&vh_refs, &vc));
        }
        // One-third octave bands.
        let [lo, hi] = OCTAVE_RANGE;
        let octave = |x: &[f64]| third_octave(x, dt, lo, hi);
        let deck = octave(&h.outputs[0][2]);
        let centres: Vec<f64> = deck.bands.iter().map(|b| b.centre).collect();
        let mut oh = vec![
            "centre_hz".to_string(),
            format!("{}_az_rms_m_s2", prepared.points[0].name),
        ];
        let mut oc: Vec<Vec<f64>> = vec![centres.clone(), deck.rms.clone()];
        let quasi = total.as_ref().map(|_| octave(&smooth.history.outputs[0][2]));
        if let Some(q) = &quasi {
            oh.push(format!("{}_az_quasi_static_rms_m_s2", prepared.points[0].name));
            oc.push(q.rms.clone());
        }
        let load = octave(&transmitted_load(main, prepared.start, &offsets, midspan, sleeper));
        oh.push("load_midspan_rms_n".into());
        oc.push(load.rms.clone());
        let force_run = match &comparison {
            Some((veh, st)) => Some(prepared.run_vehicle(veh, st, &[], v, None)?),
            None => None,
        };
        let force_load = force_run
            .as_ref()
            .map(|r| octave(&transmitted_load(r, prepared.start, &offsets, midspan, sleeper)));
        if let Some(f) = &force_load {
            oh.push("load_midspan_moving_force_rms_n".into());
            oc.push(f.rms.clone());
        }
        let vehicle_bands: Vec<(String, Vec<f64>)> = prepared
            .recorded
            .iter()
            .zip(&h.vehicle)
            .map(|((n, _), x)| (n.clone(), octave(x).rms))
            .collect();
        for (n, b) in &vehicle_bands {
            oh.push(format!("{n}_rms_m"));
            oc.push(b.clone());
        }
        if profile.is_some() {
            oh.push("unevenness_axle_1_rms_m".into());
            oc.push(octave(&under).rms);
        }
        let oh_refs: Vec<&str> = oh.iter().map(String::as_str).collect();
        let oc_refs: Vec<&[f64]> = oc.iter().map(Vec::as_slice).collect();
        out.file(format!("{tag}-octave.csv"), csv::table(&oh_refs, &oc_refs));
        // Plots.
        let mut plot = svg::Plot::new(
            format!("Deck acceleration at {}, {v} m/s", prepared.points[0].name),
            "time (s)",
            "vertical acceleration (m/s²)",
        );
        plot.series.push(svg::Series::line(
            if total.is_some() { "total" } else { "smooth track" },
            h.time.clone(),
            h.outputs[0][2].clone(),
        ));
        if total.is_some() {
            plot.series.push(svg::Series::line(
                "quasi-static (smooth track)",
                smooth.history.time.clone(),
                smooth.history.outputs[0][2].clone(),
            ));
        }
        out.file(format!("{tag}.svg"), svg::render(&plot));
        let mut bands = svg::Plot::new(
            format!(
                "One-third octave bands of the deck acceleration at {}, {v} m/s (Fig. 11)",
                prepared.points[0].name
            ),
            "frequency (Hz)",
            "rms acceleration (m/s²)",
        );
        bands.x_log = true;
        bands.y_log = true;
        bands
            .series
            .push(svg::Series::line("total", centres.clone(), deck.rms.clone()));
        if let Some(q) = &quasi {
            bands
                .series
                .push(svg::Series::line("quasi-static", centres.clone(), q.rms.clone()));
        }
        out.file(format!("{tag}-octave.svg"), svg::render(&bands));
        if let Some(f) = &force_load {
            let mut lp = svg::Plot::new(
                format!("Load transmitted at midspan, {v} m/s (Fig. 9)"),
                "frequency (Hz)",
                "rms force (N)",
            );
            lp.x_log = true;
            lp.y_log = true;
            lp.series.push(svg::Series::line(
                format!("{:?}", options.model),
                centres.clone(),
                load.rms.clone(),
            ));
            lp.series
                .push(svg::Series::line("moving forces", centres.clone(), f.rms.clone()));
            let lb = train.layout_lengths();
            if let Some((bogie, axle)) = lb {
                lp.vlines.push((v / bogie, format!("f_b = v/{bogie:.1} m")));
                lp.vlines.push((v / axle, format!("f_a = v/{axle:.1} m")));
            }
            out.file(format!("{tag}-load.svg"), svg::render(&lp));
        }
        if !vehicle_bands.is_empty() {
            let mut vp = svg::Plot::new(
                format!("One-third octave bands of the vehicle's displacement, {v} m/s (Fig. 10)"),
                "frequency (Hz)",
                "rms displacement (m)",
            );
            vp.x_log = true;
            vp.y_log = true;
            for (n, b) in &vehicle_bands {
                vp.series.push(svg::Series::line(n.clone(), centres.clone(), b.clone()));
            }
            if profile.is_some() {
                vp.series
                    .push(svg::Series::line("unevenness", centres.clone(), octave(&under).rms));
            }
            out.file(format!("{tag}-vehicle.svg"), svg::render(&vp));
        }
        // On the soil (paper Fig. 13): the same passage, its history and the comparison.
        let soil_run = match &on_soil {
            Some(p) => {
                log(&format!("passage: {v} m/s on the soil, {} steps", p.steps(v)));
                Some(p.run(v, profile.as_ref())?)
            }
            None => None,
        };
        if let (Some(sr), Some(p)) = (&soil_run, &on_soil) {
            let hs = &sr.history;
            let mut headers = vec!["time_s".to_string()];
            let mut cols: Vec<&[f64]> = vec![&hs.time];
            for (k, pnt) in p.points.iter().enumerate() {
                headers.push(format!("{}_uz_m", pnt.name));
                headers.push(format!("{}_az_m_s2", pnt.name));
                cols.push(&hs.outputs[k][0]);
                cols.push(&hs.outputs[k][2]);
            }
            let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
            out.file(format!("{tag}-soil.csv"), csv::table(&header_refs, &cols));
            let mut ssi = svg::Plot::new(
                format!(
                    "Deck acceleration at {}, {v} m/s: on the soil and fixed (Fig. 13)",
                    p.points[0].name
                ),
                "time (s)",
                "vertical acceleration (m/s²)",
            );
            let band = |x: &[f64], dt: f64| crate::signal::filter::lowpass_zero_phase(x, dt, prepared.cutoff, 8);
            ssi.series.push(svg::Series::line(
                format!("on the soil (band up to {:.0} Hz)", prepared.cutoff),
                hs.time.clone(),
                band(&hs.outputs[0][2], p.dt),
            ));
            ssi.series.push(svg::Series::line(
                "fixed base",
                h.time.clone(),
                band(&h.outputs[0][2], dt),
            ));
            out.file(format!("{tag}-ssi.svg"), svg::render(&ssi));
            let spectrum = |x: &[f64], dt: f64| crate::signal::spectrum::fourier_amplitude(x, dt);
            let (sf, ss) = (spectrum(&h.outputs[0][2], dt), spectrum(&hs.outputs[0][2], p.dt));
            let keep = |sp: &crate::signal::spectrum::Spectrum| {
                let n = sp.frequency.iter().take_while(|f| **f <= 100.0).count();
                (sp.frequency[..n].to_vec(), sp.amplitude[..n].to_vec())
            };
            let mut sp = svg::Plot::new(
                format!(
                    "Frequency content of the deck acceleration at {}, {v} m/s (Fig. 13)",
                    p.points[0].name
                ),
                "frequency (Hz)",
                "|A(f)| (m/s)",
            );
            let (x, y) = keep(&ss);
            sp.series.push(svg::Series::line("on the soil", x, y));
            let (x, y) = keep(&sf);
            sp.series.push(svg::Series::line("fixed base", x, y));
            out.file(format!("{tag}-ssi-spectrum.svg"), svg::render(&sp));
        }
        // Text and summary.
        let _ = writeln!(out.text, "  {v} m/s ({} steps):", h.time.len() - 1);
        for (k, pnt) in prepared.points.iter().enumerate() {
            let pk = main.peaks[k];
            let qs = if total.is_some() {
                format!(", quasi-static {:.3} m/s²", smooth.peaks[k].acceleration_filtered)
            } else {
                String::new()
            };
            let _ = writeln!(
                out.text,
                "    {:<24} max |a| {:.3} m/s² in band ({:.3} raw){qs}   max |u| {:.3} mm",
                pnt.name,
                pk.acceleration_filtered,
                pk.acceleration,
                1e3 * pk.displacement
            );
        }
        let reduced_run = match (&reduced_on_soil, &soil_run) {
            (Some(p), Some(_)) => Some(p.run(v, profile.as_ref())?),
            _ => None,
        };
        if let Some(sr) = &soil_run {
            for (k, pnt) in prepared.points.iter().enumerate() {
                let (fixed, soil) = (main.peaks[k].acceleration_filtered, sr.peaks[k].acceleration_filtered);
                let _ = writeln!(
                    out.text,
                    "    {:<24} on the soil: max |a| {:.3} m/s² in band ({:+.1} % from the fixed base)   max |u| {:.3} mm",
                    pnt.name,
                    soil,
                    100.0 * (soil / fixed - 1.0),
                    1e3 * sr.peaks[k].displacement
                );
            }
            if let (Some(rr), Some(p)) = (&reduced_run, &reduced_on_soil) {
                for (k, pnt) in prepared.points.iter().enumerate() {
                    let (full, reduced) = (sr.peaks[k].acceleration_filtered, rr.peaks[k].acceleration_filtered);
                    let _ = writeln!(
                        out.text,
                        "    {:<24} check, the reduced path on the soil ({}): max |a| {:.3} m/s² in band ({:+.2} % from the boundary elements)",
                        pnt.name,
                        p.solver_name(),
                        reduced,
                        100.0 * (reduced / full - 1.0)
                    );
                }
            }
        }
        let (fmin, fmax) = h
            .axle_forces
            .iter()
            .flatten()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &f| (lo.min(f), hi.max(f)));
        let _ = writeln!(
            out.text,
            "    contact forces per axle: {:.1} … {:.1} kN (static {:.1} … {:.1} kN)",
            fmin / 1e3,
            fmax / 1e3,
            prepared
                .vehicle
                .axles
                .iter()
                .map(|x| x.static_load)
                .fold(f64::MAX, f64::min)
                / 1e3,
            prepared.vehicle.axles.iter().map(|x| x.static_load).fold(0.0, f64::max) / 1e3,
        );
        if h.lost_steps > 0 {
            let _ = writeln!(
                out.text,
                "    warning: a wheel {} in {} steps, first at t = {:.3} s{}",
                if options.contact == crate::case::Contact::Hertz {
                    "lost contact"
                } else {
                    "pulled on the rail (the linear contact went into tension)"
                },
                h.lost_steps,
                h.first_loss.unwrap_or(0.0),
                if options.contact == crate::case::Contact::Linear {
                    "; `contact = hertz` lets it lift"
                } else {
                    ""
                }
            );
        }
        summary.push(json!({
            "speed_m_s": v,
            "steps": h.time.len() - 1,
            "peaks": prepared.points.iter().zip(&main.peaks).map(|(p, k)| json!({"point": p.name, "peaks": k})).collect::<Vec<_>>(),
            "quasi_static_peaks": total.as_ref().map(|_| smooth.peaks.clone()),
            "soil_peaks": soil_run.as_ref().map(|r| r.peaks.clone()),
            "soil_reduced_peaks": reduced_run.as_ref().map(|r| r.peaks.clone()),
            "axle_force_min_n": fmin,
            "axle_force_max_n": fmax,
            "lost_contact_steps": h.lost_steps,
        }));
    }
    // The numerical error of the governing passage (fixed base): it runs again at dt/2 and, on
    // the modal path, with the modal cutoff lowered by a third (`eurocode::Refinement`).
    let mut governing_error = None;
    if let Some((v, value)) = governing {
        let make = |o: &PassageOptions| prepared.refined(a, modes, fit, &train, o, Solver::of(o));
        let (error, parts, seconds) =
            governing_error_of(v, value, prepared.cutoff, profile.as_ref(), options, &make, log)?;
        let _ = writeln!(
            out.text,
            "  numerical error at the governing speed {v} m/s, {}: max |a| {value:.3} ± {error:.3} m/s² in band, by \
             re-running it ({seconds:.1} s): {}",
            prepared.points[0].name,
            parts
                .iter()
                .map(|(name, e)| format!("{name}: {e:.2e} m/s²"))
                .collect::<Vec<_>>()
                .join("; ")
        );
        governing_error = Some(
            json!({"speed_m_s": v, "point": prepared.points[0].name, "max_az_band_m_s2": value,
            "error": error, "parts": parts, "seconds": seconds}),
        );
    }
    let mut entry = json!({
        "kind": "passage",
        "train": train.name,
        "model": format!("{:?}", options.model),
        "solver": prepared.solver_name(),
        "acceleration_band_hz": prepared.cutoff,
        "speeds": summary,
    });
    if let (Some(g), Some(m)) = (governing_error, entry.as_object_mut()) {
        m.insert("governing_error".into(), g);
    }
    out.summary.insert(label.to_string(), entry);
    Ok(())
}

/// The refinements of an error estimate (`eurocode::Refinement`): (what, the factor of the
/// difference, the options to prepare the structure path with): dt/2, with Richardson's 4/3 for
/// a scheme of order 2; on the reduced path the modal cutoff lowered by a third (not below the
/// band `band`, Hz), whose difference bounds the truncation.
pub(super) fn refinements(options: &PassageOptions, band: f64) -> Vec<(String, f64, PassageOptions)> {
    let mut out = vec![(
        format!(
            "dt/2 = {} (Richardson, order 2)",
            super::plan::seconds_text(options.dt / 2.0)
        ),
        4.0 / 3.0,
        PassageOptions {
            dt: options.dt / 2.0,
            ..options.clone()
        },
    )];
    if options.solver == SolverChoice::Modal
        && let Some(lowered) = super::eurocode::lowered_cutoff(options.modal_cutoff, band)
    {
        out.push((
            format!("modal cutoff {lowered:.1} Hz (lowered: bounds the truncation)"),
            1.0,
            PassageOptions {
                modal_cutoff: lowered,
                ..options.clone()
            },
        ));
    }
    out
}

/// The error of one passage's band-limited peak at the first point (`value`, at speed `v`): the
/// passage again at dt/2 (4/3 of the difference, Richardson for order 2) and, on the modal path,
/// with the modal cutoff lowered by a third (the difference, a bound: `eurocode::Refinement`). Returns the error, its parts and the
/// seconds it took.
#[allow(clippy::type_complexity)]
pub(super) fn governing_error_of<'a>(
    v: f64,
    value: f64,
    band: f64,
    profile: Option<&Profile>,
    options: &PassageOptions,
    make: &dyn Fn(&PassageOptions) -> Result<Prepared<'a>, AnalysisError>,
    log: &mut dyn FnMut(&str),
) -> Result<(f64, Vec<(String, f64)>, f64), AnalysisError> {
    log(&format!(
        "the error estimate at {v} m/s (dt/2 and a higher modal cutoff)"
    ));
    let started = std::time::Instant::now();
    let refinements = refinements(options, band);
    let mut parts = Vec::new();
    for (name, factor, refined) in refinements {
        let p = make(&refined)?;
        let r = p.run(v, profile)?;
        let refined_value = r.peaks.first().map_or(f64::NAN, |p| p.acceleration_filtered);
        parts.push((name, factor * (value - refined_value).abs()));
    }
    Ok((parts.iter().map(|p| p.1).sum(), parts, started.elapsed().as_secs_f64()))
}
