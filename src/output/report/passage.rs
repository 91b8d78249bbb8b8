//! The text, files and summary entries of `analysis passage` (per speed: the histories at the
//! points, the axle forces, the vehicle, the one-third octave bands and their plots, the
//! transmitted load against the moving forces, the soil run and its plots) and of
//! `analysis sweep` (the curves against speed, the resonance speeds against the peaks near them,
//! the limit).
//!
//! The SSI plots' band-limited accelerations (`signal::filter::lowpass_zero_phase`, order 8, at
//! the acceleration band) and their Fourier amplitude spectra (`signal::spectrum`, up to 100 Hz)
//! are computed here from the records: they are drawn and not written as numbers.

use std::fmt::Write as _;

use serde_json::json;

use super::RunOutput;
use crate::analysis::results::{
    ContactLaw, FootingReduction, PassageRecord, PassageResult, PassageSpeed, PeakError, SweepCurve, SweepGround,
    SweepResult,
};
use crate::output::{csv, svg};

/// A speed in a file name: `80ms`, `87p5ms`.
pub(crate) fn speed_tag(v: f64) -> String {
    let s = format!("{v:.1}");
    format!("{}ms", s.trim_end_matches(".0").replace('.', "p"))
}

/// `analysis passage`.
pub(super) fn passage(r: &PassageResult, out: &mut RunOutput) {
    passage_header(r, out);
    let mut speeds = Vec::new();
    for s in &r.speeds {
        let tag = format!("{}-{}", r.label, speed_tag(s.speed_m_s));
        histories(r, s, &tag, out);
        octave_table(r, s, &tag, out);
        plots(r, s, &tag, out);
        soil_files(r, s, &tag, out);
        speed_text(r, s, out);
        let mut summary = speed_summary(r, s);
        if let (Some(g), Some(soil)) = (&s.ground, &s.soil) {
            summary["ground"] = super::ground::passage_ground(g, &soil.time_s, s.speed_m_s, &tag, out);
        }
        speeds.push(summary);
    }
    if let Some(e) = &r.governing_error {
        let _ = writeln!(
            out.text,
            "  numerical error at the governing speed {} m/s, {}: max |a| {:.3} ± {:.3} m/s² in band, by \
             re-running it ({:.1} s): {}",
            e.speed_m_s,
            r.points[0],
            e.max_az_band_m_s2,
            e.error_m_s2,
            e.seconds,
            error_parts(e)
        );
    }
    let mut entry = json!({
        "kind": "passage",
        "train": r.train,
        "model": r.model,
        "solver": r.solver,
        "acceleration_band_hz": r.acceleration_band_hz,
        "speeds": speeds,
    });
    if let (Some(e), Some(m)) = (&r.governing_error, entry.as_object_mut()) {
        m.insert(
            "governing_error".into(),
            json!({"speed_m_s": e.speed_m_s, "point": r.points[0], "max_az_band_m_s2": e.max_az_band_m_s2,
            "error": e.error_m_s2, "parts": parts_json(e), "seconds": e.seconds}),
        );
    }
    out.summary.insert(r.label.clone(), entry);
}

/// An error's parts as "what: e m/s²", separated by "; ".
fn error_parts(e: &PeakError) -> String {
    e.parts
        .iter()
        .map(|p| format!("{}: {:.2e} m/s²", p.refinement, p.error_m_s2))
        .collect::<Vec<_>>()
        .join("; ")
}

/// An error's parts in the summary: `[what, e]` pairs.
fn parts_json(e: &PeakError) -> serde_json::Value {
    json!(
        e.parts
            .iter()
            .map(|p| (&p.refinement, p.error_m_s2))
            .collect::<Vec<_>>()
    )
}

/// The passage's first lines: the train and the path, the soil, the acceleration band.
fn passage_header(r: &PassageResult, out: &mut RunOutput) {
    let _ = writeln!(
        out.text,
        "\nanalysis {}: {} at {} speed(s), {} train model, {} contact, solver {}, dt = {} s",
        r.label,
        r.train,
        r.speeds.len(),
        r.model,
        if r.contact == ContactLaw::Hertz {
            "Hertz"
        } else {
            "linear"
        },
        r.solver,
        r.dt_s
    );
    if let Some(soil) = &r.soil {
        let b = &soil.boundary_elements;
        let _ = writeln!(
            out.text,
            "  on the soil: {} boundary elements, {} nodes, β = {:.3}, {} lags, {:.0} MB of lag matrices, step {} s",
            b.elements,
            b.nodes,
            b.beta,
            b.lags,
            b.lag_bytes as f64 / 1e6,
            soil.dt_s
        );
        if soil.fixed_base_too {
            let _ = writeln!(out.text, "  (the fixed base runs too, for the comparison)");
        }
        match &soil.reduction {
            FootingReduction::Ready { steps, settled } => {
                let _ = writeln!(
                    out.text,
                    "  the soil reduced to the footings' rigid motions: step response over {} steps (settled to {:.1e})",
                    steps, settled
                );
            }
            FootingReduction::Unavailable(e) => {
                let _ = writeln!(out.text, "  (no reduced path on this soil: {e})");
            }
        }
    }
    let _ = writeln!(
        out.text,
        "  acceleration band (EN 1990 A2.4.4.2.1): up to {:.1} Hz; the first axle starts at x = {:.1} m",
        r.acceleration_band_hz, r.first_axle_start_m
    );
}

/// The histories at the points, the axle forces, the vehicle and the unevenness under the first
/// axle (CSV).
fn histories(r: &PassageResult, s: &PassageSpeed, tag: &str, out: &mut RunOutput) {
    let h = &s.run;
    let mut headers = vec!["time_s".to_string()];
    let mut cols: Vec<&[f64]> = vec![&h.time_s];
    for (k, name) in r.points.iter().enumerate() {
        headers.push(format!("{name}_uz_m"));
        headers.push(format!("{name}_az_m_s2"));
        cols.push(&h.uz_m[k]);
        cols.push(&h.az_m_s2[k]);
        if let Some(q) = &s.quasi_static {
            headers.push(format!("{name}_az_quasi_static_m_s2"));
            cols.push(&q.az_m_s2[k]);
        }
    }
    let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
    out.file(format!("{tag}.csv"), csv::table(&header_refs, &cols));
    // Axle forces.
    let mut fh = vec!["time_s".to_string()];
    fh.extend((1..=s.axle_forces_n.len()).map(|i| format!("axle_{i}_n")));
    let fh_refs: Vec<&str> = fh.iter().map(String::as_str).collect();
    let mut fc: Vec<&[f64]> = vec![&h.time_s];
    fc.extend(s.axle_forces_n.iter().map(Vec::as_slice));
    out.file(format!("{tag}-forces.csv"), csv::table(&fh_refs, &fc));
    // Vehicle and the unevenness under the first axle.
    if !r.recorded.is_empty() {
        let mut vh = vec!["time_s".to_string()];
        vh.extend(r.recorded.iter().map(|n| format!("{n}_m")));
        vh.push("unevenness_axle_1_m".into());
        let vh_refs: Vec<&str> = vh.iter().map(String::as_str).collect();
        let mut vc: Vec<&[f64]> = vec![&h.time_s];
        vc.extend(s.vehicle.iter().map(Vec::as_slice));
        vc.push(&s.unevenness_axle_1_m);
        out.file(format!("{tag}-vehicle.csv"), csv::table(&vh_refs, &vc));
    }
}

/// The one-third octave bands (CSV).
fn octave_table(r: &PassageResult, s: &PassageSpeed, tag: &str, out: &mut RunOutput) {
    let o = &s.octave;
    let point = &r.points[0];
    let mut oh = vec!["centre_hz".to_string(), format!("{point}_az_rms_m_s2")];
    let mut oc: Vec<&[f64]> = vec![&o.centre_hz, &o.deck_az_m_s2];
    if let Some(q) = &o.quasi_static_az_m_s2 {
        oh.push(format!("{point}_az_quasi_static_rms_m_s2"));
        oc.push(q);
    }
    oh.push("load_midspan_rms_n".into());
    oc.push(&o.load_midspan_n);
    if let Some(f) = &o.load_moving_force_n {
        oh.push("load_midspan_moving_force_rms_n".into());
        oc.push(f);
    }
    for (n, b) in r.recorded.iter().zip(&o.vehicle_m) {
        oh.push(format!("{n}_rms_m"));
        oc.push(b);
    }
    if let Some(u) = &o.unevenness_axle_1_m {
        oh.push("unevenness_axle_1_rms_m".into());
        oc.push(u);
    }
    let oh_refs: Vec<&str> = oh.iter().map(String::as_str).collect();
    out.file(format!("{tag}-octave.csv"), csv::table(&oh_refs, &oc));
}

/// The plots of the run: the deck acceleration at the first point, its one-third octave bands,
/// the transmitted load against the moving forces (Fig. 9), the vehicle's bands (Fig. 10).
fn plots(r: &PassageResult, s: &PassageSpeed, tag: &str, out: &mut RunOutput) {
    let (h, o, v, point) = (&s.run, &s.octave, s.speed_m_s, &r.points[0]);
    let mut plot = svg::Plot::new(
        format!("Deck acceleration at {point}, {v} m/s"),
        "time (s)",
        "vertical acceleration (m/s²)",
    );
    plot.series.push(svg::Series::line(
        if s.quasi_static.is_some() {
            "total"
        } else {
            "smooth track"
        },
        h.time_s.clone(),
        h.az_m_s2[0].clone(),
    ));
    if let Some(q) = &s.quasi_static {
        plot.series.push(svg::Series::line(
            "quasi-static (smooth track)",
            q.time_s.clone(),
            q.az_m_s2[0].clone(),
        ));
    }
    out.file(format!("{tag}.svg"), svg::render(&plot));
    let centres = &o.centre_hz;
    let mut bands = svg::Plot::new(
        format!("One-third octave bands of the deck acceleration at {point}, {v} m/s (Fig. 11)"),
        "frequency (Hz)",
        "rms acceleration (m/s²)",
    );
    bands.x_log = true;
    bands.y_log = true;
    bands
        .series
        .push(svg::Series::line("total", centres.clone(), o.deck_az_m_s2.clone()));
    if let Some(q) = &o.quasi_static_az_m_s2 {
        bands
            .series
            .push(svg::Series::line("quasi-static", centres.clone(), q.clone()));
    }
    out.file(format!("{tag}-octave.svg"), svg::render(&bands));
    if let Some(f) = &o.load_moving_force_n {
        let mut lp = svg::Plot::new(
            format!("Load transmitted at midspan, {v} m/s (Fig. 9)"),
            "frequency (Hz)",
            "rms force (N)",
        );
        lp.x_log = true;
        lp.y_log = true;
        lp.series.push(svg::Series::line(
            r.model.clone(),
            centres.clone(),
            o.load_midspan_n.clone(),
        ));
        lp.series
            .push(svg::Series::line("moving forces", centres.clone(), f.clone()));
        if let Some((bogie, axle)) = r.layout_lengths_m {
            lp.vlines.push((v / bogie, format!("f_b = v/{bogie:.1} m")));
            lp.vlines.push((v / axle, format!("f_a = v/{axle:.1} m")));
        }
        out.file(format!("{tag}-load.svg"), svg::render(&lp));
    }
    if !o.vehicle_m.is_empty() {
        let mut vp = svg::Plot::new(
            format!("One-third octave bands of the vehicle's displacement, {v} m/s (Fig. 10)"),
            "frequency (Hz)",
            "rms displacement (m)",
        );
        vp.x_log = true;
        vp.y_log = true;
        for (n, b) in r.recorded.iter().zip(&o.vehicle_m) {
            vp.series.push(svg::Series::line(n.clone(), centres.clone(), b.clone()));
        }
        if let Some(u) = &o.unevenness_axle_1_m {
            vp.series
                .push(svg::Series::line("unevenness", centres.clone(), u.clone()));
        }
        out.file(format!("{tag}-vehicle.svg"), svg::render(&vp));
    }
}

/// On the soil (paper Fig. 13): the soil run's histories (CSV), its band-limited deck
/// acceleration against the fixed base's, and their spectra.
fn soil_files(r: &PassageResult, s: &PassageSpeed, tag: &str, out: &mut RunOutput) {
    let Some(hs) = &s.soil else { return };
    let (h, v, point) = (&s.run, s.speed_m_s, &r.points[0]);
    let mut headers = vec!["time_s".to_string()];
    let mut cols: Vec<&[f64]> = vec![&hs.time_s];
    for (k, name) in r.points.iter().enumerate() {
        headers.push(format!("{name}_uz_m"));
        headers.push(format!("{name}_az_m_s2"));
        cols.push(&hs.uz_m[k]);
        cols.push(&hs.az_m_s2[k]);
    }
    let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
    out.file(format!("{tag}-soil.csv"), csv::table(&header_refs, &cols));
    let mut ssi = svg::Plot::new(
        format!("Deck acceleration at {point}, {v} m/s: on the soil and fixed (Fig. 13)"),
        "time (s)",
        "vertical acceleration (m/s²)",
    );
    let cutoff = r.acceleration_band_hz;
    let band = |x: &[f64], dt: f64| crate::signal::filter::lowpass_zero_phase(x, dt, cutoff, 8);
    ssi.series.push(svg::Series::line(
        format!("on the soil (band up to {cutoff:.0} Hz)"),
        hs.time_s.clone(),
        band(&hs.az_m_s2[0], hs.dt_s),
    ));
    ssi.series.push(svg::Series::line(
        "fixed base",
        h.time_s.clone(),
        band(&h.az_m_s2[0], h.dt_s),
    ));
    out.file(format!("{tag}-ssi.svg"), svg::render(&ssi));
    let spectrum = |x: &PassageRecord| crate::signal::spectrum::fourier_amplitude(&x.az_m_s2[0], x.dt_s);
    let (sf, ss) = (spectrum(h), spectrum(hs));
    let keep = |sp: &crate::signal::spectrum::Spectrum| {
        let n = sp.frequency.iter().take_while(|f| **f <= 100.0).count();
        (sp.frequency[..n].to_vec(), sp.amplitude[..n].to_vec())
    };
    let mut sp = svg::Plot::new(
        format!("Frequency content of the deck acceleration at {point}, {v} m/s (Fig. 13)"),
        "frequency (Hz)",
        "|A(f)| (m/s)",
    );
    let (x, y) = keep(&ss);
    sp.series.push(svg::Series::line("on the soil", x, y));
    let (x, y) = keep(&sf);
    sp.series.push(svg::Series::line("fixed base", x, y));
    out.file(format!("{tag}-ssi-spectrum.svg"), svg::render(&sp));
}

/// The printed lines of one speed: the peaks at each point (fixed base, on the soil, the reduced
/// check), the contact forces, a contact warning.
fn speed_text(r: &PassageResult, s: &PassageSpeed, out: &mut RunOutput) {
    let v = s.speed_m_s;
    let _ = writeln!(out.text, "  {v} m/s ({} steps):", s.run.steps());
    for (k, name) in r.points.iter().enumerate() {
        let pk = s.run.peaks[k];
        let qs = match &s.quasi_static {
            Some(q) => format!(", quasi-static {:.3} m/s²", q.peaks[k].acceleration_filtered),
            None => String::new(),
        };
        let _ = writeln!(
            out.text,
            "    {:<24} max |a| {:.3} m/s² in band ({:.3} raw){qs}   max |u| {:.3} mm",
            name,
            pk.acceleration_filtered,
            pk.acceleration,
            1e3 * pk.displacement
        );
    }
    if let Some(sr) = &s.soil {
        for (k, name) in r.points.iter().enumerate() {
            let (fixed, soil) = (s.run.peaks[k].acceleration_filtered, sr.peaks[k].acceleration_filtered);
            let _ = writeln!(
                out.text,
                "    {:<24} on the soil: max |a| {:.3} m/s² in band ({:+.1} % from the fixed base)   max |u| {:.3} mm",
                name,
                soil,
                100.0 * (soil / fixed - 1.0),
                1e3 * sr.peaks[k].displacement
            );
        }
        let check = r.soil.as_ref().and_then(|x| x.check_solver.as_ref());
        if let (Some(rr), Some(solver)) = (&s.soil_reduced_peaks, check) {
            for (k, name) in r.points.iter().enumerate() {
                let (full, reduced) = (sr.peaks[k].acceleration_filtered, rr[k].acceleration_filtered);
                let _ = writeln!(
                    out.text,
                    "    {:<24} check, the reduced path on the soil ({}): max |a| {:.3} m/s² in band ({:+.2} % from the boundary elements)",
                    name,
                    solver,
                    reduced,
                    100.0 * (reduced / full - 1.0)
                );
            }
        }
    }
    let _ = writeln!(
        out.text,
        "    contact forces per axle: {:.1} … {:.1} kN (static {:.1} … {:.1} kN)",
        s.axle_force_min_n / 1e3,
        s.axle_force_max_n / 1e3,
        r.static_axle_load_min_n / 1e3,
        r.static_axle_load_max_n / 1e3,
    );
    if s.lost_contact_steps > 0 {
        let _ = writeln!(
            out.text,
            "    warning: a wheel {} in {} steps, first at t = {:.3} s{}",
            if r.contact == ContactLaw::Hertz {
                "lost contact"
            } else {
                "pulled on the rail (the linear contact went into tension)"
            },
            s.lost_contact_steps,
            s.first_loss_s.unwrap_or(0.0),
            if r.contact == ContactLaw::Linear {
                "; `contact = hertz` lets it lift"
            } else {
                ""
            }
        );
    }
}

/// One speed's entry in the summary.
fn speed_summary(r: &PassageResult, s: &PassageSpeed) -> serde_json::Value {
    json!({
        "speed_m_s": s.speed_m_s,
        "steps": s.run.steps(),
        "peaks": r.points.iter().zip(&s.run.peaks).map(|(p, k)| json!({"point": p, "peaks": k})).collect::<Vec<_>>(),
        "quasi_static_peaks": s.quasi_static.as_ref().map(|q| q.peaks.clone()),
        "soil_peaks": s.soil.as_ref().map(|r| r.peaks.clone()),
        "soil_reduced_peaks": s.soil_reduced_peaks,
        "axle_force_min_n": s.axle_force_min_n,
        "axle_force_max_n": s.axle_force_max_n,
        "lost_contact_steps": s.lost_contact_steps,
    })
}

/// `analysis sweep`.
pub(super) fn sweep(r: &SweepResult, out: &mut RunOutput) {
    sweep_header(r, out);
    for curve in &r.curves {
        curve_text(r, curve, out);
    }
    if let [f, s] = &r.curves[..]
        && let (Some((vf, af)), Some((vs, a_s))) = (f.largest, s.largest)
    {
        let _ = writeln!(
            out.text,
            "  soil against fixed base at {}: largest {:.3} m/s² at {:.1} m/s against {:.3} m/s² at {:.1} m/s ({:+.1} %)",
            r.points[0],
            a_s,
            vs,
            af,
            vf,
            100.0 * (a_s / af - 1.0)
        );
    }
    sweep_files(r, out);
    sweep_summary(r, out);
}

/// The sweep's first lines: the train, the speeds, the ground, the soil's reduction.
fn sweep_header(r: &SweepResult, out: &mut RunOutput) {
    let [lo, hi, step] = r.range_m_s;
    let _ = writeln!(
        out.text,
        "\nanalysis {}: {} from {lo} to {hi} m/s every {} m/s ({} passages{}), {} train model{}",
        r.label,
        r.train,
        step,
        r.speeds_m_s.len(),
        if r.curves.len() > 1 { " on each ground" } else { "" },
        r.model,
        if r.unevenness {
            ", with unevenness"
        } else {
            ", smooth track"
        },
    );
    let _ = writeln!(
        out.text,
        "  characteristic distance d = {:.2} m",
        r.characteristic_distance_m
    );
    if let Some(f) = &r.footings {
        let _ = writeln!(
            out.text,
            "  the soil reduced to the footings' rigid motions ({} motions): the boundary elements ({:.0} MB of lags, \
             ready in {:.1} s: assembled, or shared with an earlier analysis), their step response over {} steps of {} s (ready in {:.1} s: marched, or shared with an earlier analysis; settled to {:.1e}; \
             skew part {:.1e} of the static stiffness dropped)",
            f.motions,
            f.lag_bytes as f64 / 1e6,
            f.assemble_seconds,
            f.steps,
            f.dt_s,
            f.response_seconds,
            f.settled,
            f.skew
        );
    }
}

/// The table of one curve: V_1,i against the nearest peak, the largest value, the limit.
fn curve_text(r: &SweepResult, curve: &SweepCurve, out: &mut RunOutput) {
    let _ = writeln!(
        out.text,
        "  {}: solver {}; {:.1} s to prepare, {:.1} s for the passages ({:.2} s each on {} threads)",
        curve.ground.words(),
        curve.solver,
        curve.prepare_seconds,
        curve.sweep_seconds,
        curve.sweep_seconds * r.threads as f64 / r.speeds_m_s.len().max(1) as f64,
        r.threads
    );
    let _ = writeln!(
        out.text,
        "    f1 = {:.3} Hz (from {}); acceleration band up to {:.1} Hz",
        curve.f1_hz, curve.f1_source, curve.acceleration_band_hz
    );
    let _ = writeln!(
        out.text,
        "    {:<10} {:>10}  {:>16}",
        "resonance", "V (m/s)", "nearest peak"
    );
    for res in &curve.resonances {
        let (i, v) = (res.i, res.speed_m_s);
        let text = res.nearest_peak.map_or("no peak within 4 %".to_string(), |(speed, a)| {
            format!("{speed:.1} m/s: {a:.3} m/s²")
        });
        let _ = writeln!(out.text, "    V_1,{i:<5} {v:>10.2}  {text:>16}");
    }
    if let Some((speed, a)) = curve.largest {
        let _ = writeln!(
            out.text,
            "    largest: {:.3}{} m/s² at {:.1} m/s ({} in the band up to {:.1} Hz)",
            a,
            curve
                .error
                .as_ref()
                .map_or(String::new(), |e| format!(" ± {:.3}", e.error_m_s2)),
            speed,
            r.points[0],
            curve.acceleration_band_hz
        );
        match &curve.error {
            Some(e) => {
                let _ = writeln!(
                    out.text,
                    "    numerical error of the largest, by re-running its passage ({:.1} s): {}",
                    e.seconds,
                    error_parts(e)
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
    let (over, limit) = (&curve.exceeded_at_m_s, r.limit_m_s2);
    if over.is_empty() {
        let _ = writeln!(out.text, "    the limit {limit} m/s² is not exceeded at any speed");
    } else {
        let _ = writeln!(
            out.text,
            "    the limit {limit} m/s² is exceeded at {} speed(s): {}",
            over.len(),
            ranges(over, r.range_m_s[2])
        );
    }
}

/// The curves' table (CSV) and their plot against the limit and the resonance speeds.
fn sweep_files(r: &SweepResult, out: &mut RunOutput) {
    let label = &r.label;
    let speeds = &r.speeds_m_s;
    let mut headers = vec!["speed_m_s".to_string()];
    let mut cols: Vec<Vec<f64>> = vec![speeds.clone()];
    for curve in &r.curves {
        let tag = if curve.ground == SweepGround::Soil { "_soil" } else { "" };
        for (k, p) in r.points.iter().enumerate() {
            headers.push(format!("{p}{tag}_max_az_band_m_s2"));
            cols.push(curve.column(k, |x| x.acceleration_filtered));
            headers.push(format!("{p}{tag}_max_az_raw_m_s2"));
            cols.push(curve.column(k, |x| x.acceleration));
            headers.push(format!("{p}{tag}_max_uz_m"));
            cols.push(curve.column(k, |x| x.displacement));
        }
    }
    let h_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
    let c_refs: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
    out.file(format!("{label}.csv"), csv::table(&h_refs, &c_refs));
    let mut plot = svg::Plot::new(
        format!("Maximum deck acceleration against speed ({})", r.train),
        "train speed (m/s)",
        "max |a| (m/s²)",
    );
    for curve in &r.curves {
        for (k, p) in r.points.iter().enumerate() {
            let mut series = svg::Series::line(
                format!(
                    "{p}, {} (band up to {:.0} Hz)",
                    curve.ground.words(),
                    curve.acceleration_band_hz
                ),
                speeds.clone(),
                curve.column(k, |x| x.acceleration_filtered),
            );
            if curve.ground == SweepGround::Soil {
                series.style = svg::Style::Dashed;
            }
            plot.series.push(series);
        }
    }
    let limit = r.limit_m_s2;
    plot.hlines.push((limit, format!("limit {limit} m/s²")));
    for curve in &r.curves {
        let mark = if curve.ground == SweepGround::Soil {
            " (soil)"
        } else {
            ""
        };
        for res in &curve.resonances {
            plot.vlines.push((res.speed_m_s, format!("V1,{}{mark}", res.i)));
        }
    }
    out.file(format!("{label}.svg"), svg::render(&plot));
}

/// The sweep's summary entry: per ground its curve at the first point, the resonance speeds, the
/// observed peaks, the speeds over the limit; the soil's reduction.
fn sweep_summary(r: &SweepResult, out: &mut RunOutput) {
    let mut summary = json!({
        "kind": "sweep",
        "train": r.train,
        "model": r.model,
        "unevenness": r.unevenness,
        "speeds_m_s": r.speeds_m_s,
        "characteristic_distance_m": r.characteristic_distance_m,
        "limit_m_s2": r.limit_m_s2,
    });
    for curve in &r.curves {
        let key = if curve.ground == SweepGround::Soil {
            "soil"
        } else {
            "fixed_base"
        };
        summary[key] = json!({
            "solver": curve.solver,
            "first_deck_frequency_hz": curve.f1_hz,
            "first_deck_frequency_from": curve.f1_source,
            "resonance_speeds_mode_1": curve.resonances.iter().map(|x| json!({"i": x.i, "speed_m_s": x.speed_m_s})).collect::<Vec<_>>(),
            "observed_peaks_m_s": curve.observed_peaks_m_s,
            "exceeded_at_m_s": curve.exceeded_at_m_s,
            "acceleration_band_hz": curve.acceleration_band_hz,
            "max_az_band_m_s2": curve.column(0, |p| p.acceleration_filtered),
            "largest_error_m_s2": curve.error.as_ref().map(|e| json!({"error": e.error_m_s2, "parts": parts_json(e)})),
            "seconds": {"prepare": curve.prepare_seconds, "passages": curve.sweep_seconds, "error_estimate": curve.error.as_ref().map_or(0.0, |e| e.seconds)},
        });
    }
    if let Some(f) = &r.footings {
        summary["soil"]["footings"] = json!({
            "motions": f.motions,
            "steps": f.steps,
            "settled": f.settled,
            "skew": f.skew,
            "seconds": {"assemble": f.assemble_seconds, "response": f.response_seconds},
        });
    }
    out.summary.insert(r.label.clone(), summary);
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
    fn speeds_as_ranges() {
        assert_eq!(ranges(&[80.0, 80.5, 81.0, 90.0], 0.5), "80-81, 90 m/s");
    }
}
