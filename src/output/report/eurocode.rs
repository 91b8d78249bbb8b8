//! The files, text and summary entry of `analysis eurocode`, on the deck or on a beam:
//! `LABEL.md` (the one-page summary), `LABEL.svg` (one per point), `LABEL.csv`, the check's
//! lines of the printed text and its entry in `summary.json`.

use std::fmt::Write as _;

use serde_json::json;

use super::RunOutput;
use crate::analysis::results::{EurocodeResult, PointCheck};
use crate::output::csv;
use crate::output::svg::{self, Plot, Series, Style};

/// `analysis eurocode`.
pub(super) fn eurocode(r: &EurocodeResult, out: &mut RunOutput) {
    let label = &r.label;
    let mut text = header(r);
    let mut summary_points = Vec::new();
    let mut files_svg = Vec::new();
    for (pi, point) in r.points.iter().enumerate() {
        summary_points.push(point_section(r, pi, point, &mut text, &mut files_svg));
    }
    let _ = writeln!(text, "{}", r.assumptions);
    out.file(format!("{label}.csv"), table(r));
    for (name, svg) in files_svg {
        out.file(name, svg);
    }
    out.file(format!("{label}.md"), text.clone());
    let _ = writeln!(
        out.text,
        "{label}: EN 1991-2 check, {} trains × {} speeds in {:.1} s, the error estimate in {:.1} s; see {label}.md",
        r.trains.len(),
        r.speeds.len(),
        r.seconds,
        r.error_estimate_seconds
    );
    for line in text
        .lines()
        .filter(|l| l.starts_with("**") || l.starts_with("Numerical error"))
    {
        let _ = writeln!(out.text, "  {line}");
    }
    out.summary.insert(
        label.clone(),
        json!({
            "kind": "eurocode", "f1": r.f1, "counted_frequency": r.counted_frequency, "damping": r.damping,
            "speeds": r.speeds.len(), "seconds": r.seconds, "error_estimate_seconds": r.error_estimate_seconds,
            "points": summary_points,
        }),
    );
}

/// The report's title and its paragraphs on the trains and speeds, the damping and the limit.
fn header(r: &EurocodeResult) -> String {
    let (label, speeds, limit) = (&r.label, &r.speeds, r.limit);
    let (f1, counted) = (r.f1, r.counted_frequency);
    let mut text = String::new();
    let _ = writeln!(text, "# EN 1991-2 dynamic check: {label}\n");
    let _ = writeln!(
        text,
        "{} trains as moving forces, {} speeds from {:.1} to {:.1} m/s (1.2 × the line speed {:.1} m/s = {:.0} km/h), \
         refined round each f1·D/i; {}, f1 = {f1:.3} Hz, accelerations in the band up to {counted:.1} Hz \
         (max(30 Hz, 1.5 f1, f3)).\n",
        r.trains.len(),
        speeds.len(),
        speeds[0],
        speeds[speeds.len() - 1],
        r.line_speed,
        r.line_speed * 3.6,
        r.path,
    );
    let _ = writeln!(text, "Damping: {}.\n", r.damping);
    let _ = writeln!(
        text,
        "Limit: {limit} m/s² ({} track, EN 1990 A2.4.4.2.1).\n",
        if limit == 3.5 { "ballasted" } else { "direct fastening" }
    );
    text
}

/// A point's section of the report (its verdict, the error, the trains' table, the figure), its
/// figure in `files_svg`; returns its summary entry.
fn point_section(
    r: &EurocodeResult,
    pi: usize,
    point: &PointCheck,
    text: &mut String,
    files_svg: &mut Vec<(String, String)>,
) -> serde_json::Value {
    let (speeds, limit, results) = (&r.speeds, r.limit, &r.trains);
    let (a, u) = (&point.acceleration, &point.displacement);
    let (a_max, a_err, tg, kg) = (a.value, &a.error, a.train, a.speed_index);
    let (u_max, u_err, tu, ku) = (u.value, &u.error, u.train, u.speed_index);
    let judged = point.verdict;
    let at_top = if kg + 1 == speeds.len() {
        " (the top of the range: the peak may lie beyond it)"
    } else {
        ""
    };
    let _ = writeln!(text, "## {}\n", point.point);
    let _ = writeln!(
        text,
        "**{}**: max |a| = {a_max:.3} ± {:.3} m/s² ({} {limit} m/s²) under {} at {:.2} m/s ({:.0} km/h){at_top}; max |u| = {:.3} ± {:.3} mm under {} at {:.2} m/s.\n",
        match judged {
            Some(true) => "passes",
            Some(false) => "FAILS",
            None => "INDETERMINATE",
        },
        a_err.error,
        match judged {
            Some(true) => "≤",
            Some(false) => ">",
            None => "within its error of",
        },
        results[tg].name,
        speeds[kg],
        speeds[kg] * 3.6,
        1e3 * u_max,
        1e3 * u_err.error,
        results[tu].name,
        speeds[ku]
    );
    if !r.error_estimated {
        let _ = writeln!(text, "Numerical error: not estimated on this path.\n");
    } else {
        let _ = writeln!(
            text,
            "Numerical error of the governing acceleration, by re-running {} at {:.2} m/s: {}.{}\n",
            results[tg].name,
            speeds[kg],
            a_err
                .parts
                .iter()
                .map(|(name, e)| format!("{name}: {e:.2e} m/s²"))
                .collect::<Vec<_>>()
                .join("; "),
            if judged.is_none() {
                format!(
                    " The margin to the limit, {:.3} m/s², is smaller than the error: refine (a smaller `dt`, a \
                     higher `modal_cutoff`) until the verdict is decided.",
                    (limit - a_max).abs()
                )
            } else {
                String::new()
            }
        );
    }
    let train_rows = trains_table(point, text);
    let name = figure(r, pi, point, files_svg);
    let _ = writeln!(text, "![envelope]({name})\n");
    json!({
        "point": point.point, "max_acceleration": a_max, "max_acceleration_error": a_err,
        "governing_train": results[tg].name,
        "governing_speed": speeds[kg], "max_displacement": u_max, "max_displacement_error": u_err,
        "limit": limit, "passes": point.passes,
        "verdict": match judged { Some(true) => "passes", Some(false) => "fails", None => "indeterminate" },
        "trains": train_rows,
    })
}

/// A point's table of the trains (one row each, and a blank line); returns the rows' summary
/// entries.
fn trains_table(point: &PointCheck, text: &mut String) -> Vec<serde_json::Value> {
    let _ = writeln!(
        text,
        "| train | D (m) | max \\|a\\| (m/s²) | at (m/s) | nearest f1·D/i (m/s) | max \\|u\\| (mm) | static (mm) | DAF | DER (m/s², against the full) | LIR (m/s², against the full) | result |\n|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let mut train_rows = Vec::new();
    for row in &point.trains {
        let am = row.max_acceleration;
        let or_dash = |x: Option<f64>, scale: f64| x.map_or("-".to_string(), |x| format!("{:.3}", scale * x));
        let against = |x: Option<f64>| {
            x.map_or("-".to_string(), |x| {
                format!("{x:.3} ({:+.1} %)", 100.0 * (x / am - 1.0))
            })
        };
        let _ = writeln!(
            text,
            "| {} | {:.2} | {am:.3} | {:.2} | {:.2} | {:.3} | {} | {} | {} | {} | {} |",
            row.train,
            row.coach_length,
            row.speed,
            row.nearest_resonance_speed,
            1e3 * row.max_displacement,
            or_dash(row.static_displacement, 1e3),
            or_dash(row.dynamic_amplification, 1.0),
            against(row.der),
            against(row.lir),
            if row.passes { "pass" } else { "**fail**" }
        );
        train_rows.push(json!({
            "train": row.train, "coach_length": row.coach_length, "max_acceleration": am, "speed": row.speed,
            "max_displacement": row.max_displacement, "static_displacement": row.static_displacement,
            "dynamic_amplification": row.dynamic_amplification, "der": row.der, "lir": row.lir, "passes": row.passes,
        }));
    }
    let _ = writeln!(text);
    train_rows
}

/// A point's figure: the envelope bold, the governing train dashed, the limit, its f1·D/i; added
/// to `files_svg`, its name returned.
fn figure(r: &EurocodeResult, pi: usize, point: &PointCheck, files_svg: &mut Vec<(String, String)>) -> String {
    let (speeds, limit, results, f1) = (&r.speeds, r.limit, &r.trains, r.f1);
    let tg = point.acceleration.train;
    let mut plot = Plot::new(
        format!("EN 1991-2 dynamic check at {}: peak deck acceleration", point.point),
        "speed (m/s)",
        format!("max |a| up to {:.0} Hz (m/s²)", r.counted_frequency),
    );
    plot.series.push(Series::line(
        format!("envelope of the {} trains", results.len()),
        speeds.to_vec(),
        point.envelope_acceleration.iter().map(|x| x.0).collect(),
    ));
    plot.series.push(Series {
        label: format!("{}, the governing train", results[tg].name),
        x: speeds.to_vec(),
        y: results[tg].peaks.iter().map(|p| p[pi].0).collect(),
        style: Style::Dashed,
    });
    plot.hlines.push((limit, format!("limit {limit} m/s²")));
    for i in 1..=3 {
        let v = f1 * results[tg].coach / i as f64;
        if v >= speeds[0] && v <= speeds[speeds.len() - 1] {
            plot.vlines.push((v, format!("f1·D/{i}, {}", results[tg].name)));
        }
    }
    let name = if r.points.len() == 1 {
        format!("{}.svg", r.label)
    } else {
        format!("{}-{}.svg", r.label, point.point.replace('.', "_"))
    };
    files_svg.push((name.clone(), svg::render(&plot)));
    name
}

/// The CSV: speed, then per point and train the acceleration, the displacement and the dynamic
/// amplification at that speed.
fn table(r: &EurocodeResult) -> String {
    let mut headers = vec!["speed_m_s".to_string()];
    let mut cols = vec![r.speeds.to_vec()];
    for (pi, point) in r.points.iter().enumerate() {
        for t in &r.trains {
            headers.push(format!("{}_{}_a_m_s2", point.point, t.name));
            cols.push(t.peaks.iter().map(|p| p[pi].0).collect());
            headers.push(format!("{}_{}_u_m", point.point, t.name));
            cols.push(t.peaks.iter().map(|p| p[pi].1).collect());
            if let Some(stat) = t.static_max[pi] {
                headers.push(format!("{}_{}_amplification", point.point, t.name));
                cols.push(t.peaks.iter().map(|p| p[pi].1 / stat).collect());
            }
        }
    }
    let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
    let col_refs: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
    csv::table(&header_refs, &col_refs)
}
