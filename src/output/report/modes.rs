//! The text, files and summary entries of `analysis modes` (the table, the shapes as VTU, the
//! pictures of the first deck modes, the mesh convergence, the first mode on the soil) and of
//! `analysis receptance` (the record, its spectrum, the identified f1 and ζ with their errors,
//! and the comparison of the fixed base with the soil).

use std::fmt::Write as _;

use serde_json::json;

use super::RunOutput;
use crate::analysis::plan::seconds_text;
use crate::analysis::receptance::Receptance;
use crate::analysis::results::{
    FixedReceptance, MeshError, ModesOnSoil, ModesResult, ReceptanceError, ReceptanceResult, SsiComparison,
};
use crate::output::{csv, svg, vtu};

/// `analysis modes`.
pub(super) fn modes(r: &ModesResult, out: &mut RunOutput) {
    table(r, out);
    files(r, out);
    if let Some(levels) = &r.convergence {
        convergence(&r.label, levels, out);
    }
    match &r.soil {
        Some(ModesOnSoil::ByReceptance) => {
            let _ = writeln!(
                out.text,
                "  on the soil: the first mode's frequency and damping are identified by the receptance on the soil (below)"
            );
        }
        Some(ModesOnSoil::Compared(c)) => ssi_comparison(&r.label, c, out),
        None => {}
    }
}

/// The printed table of the modes and the Rayleigh fit.
fn table(r: &ModesResult, out: &mut RunOutput) {
    let c = r.counts;
    let t = &mut out.text;
    let _ = writeln!(
        t,
        "\nanalysis {}: {} modes of the fixed-base model ({} DOFs: {} nodes, {} solids, {} beams, {} springs)",
        r.label,
        r.modes.len(),
        c.dofs,
        c.nodes,
        c.solids,
        c.beams,
        c.springs
    );
    let _ = writeln!(
        t,
        "  {:>4}  {:>9}  {:>4}  {:<46} {:>5}  {:>6} {:>6} {:>6} {:>6}",
        "mode", "f (Hz)", "deck", "shape", "fit", "deck", "track", "rails", "abut."
    );
    for m in &r.modes {
        let _ = writeln!(
            t,
            "  {:>4}  {:>9.3}  {:>4}  {:<46} {:>5.2}  {:>5.0}% {:>5.0}% {:>5.0}% {:>5.0}%",
            m.mode,
            m.frequency_hz,
            m.deck_mode.map_or(String::from("-"), |d| d.to_string()),
            m.shape,
            m.fit,
            100.0 * m.shares[0],
            100.0 * m.shares[1],
            100.0 * m.shares[2],
            100.0 * m.shares[3],
        );
    }
    let fit = &r.rayleigh;
    let _ = writeln!(
        t,
        "  Rayleigh damping, ζ = {} % at deck modes {} and {} ({:.3} Hz, {:.3} Hz): α0 = {:.6} 1/s, α1 = {:.6e} s",
        100.0 * fit.zeta,
        fit.modes[0],
        fit.modes[1],
        fit.frequencies[0],
        fit.frequencies[1],
        fit.alpha0,
        fit.alpha1
    );
}

/// The modes' CSV table, their shapes (VTU and a ParaView collection), the pictures of the first
/// deck modes, and the summary entry.
fn files(r: &ModesResult, out: &mut RunOutput) {
    let label = &r.label;
    let column =
        |f: &dyn Fn(&crate::analysis::results::ModeRow) -> f64| -> Vec<f64> { r.modes.iter().map(f).collect() };
    let modes_col = column(&|m| m.mode as f64);
    let freq = column(&|m| m.frequency_hz);
    let deck = column(&|m| m.deck_mode.map_or(f64::NAN, |d| d as f64));
    let share = |p: usize| column(&|m| m.shares[p]);
    let (s0, s1, s2, s3) = (share(0), share(1), share(2), share(3));
    out.file(
        format!("{label}.csv"),
        csv::table(
            &[
                "mode",
                "frequency_hz",
                "deck_mode",
                "share_deck",
                "share_ballast_sleepers",
                "share_rails",
                "share_abutments",
            ],
            &[&modes_col, &freq, &deck, &s0, &s1, &s2, &s3],
        ),
    );
    let mesh = vtu::VtuMesh {
        points: &r.mesh.points,
        hexes: &r.mesh.hexes,
        lines: &r.mesh.lines,
    };
    let mut names = Vec::new();
    for (m, d) in r.modes.iter().zip(&r.shapes) {
        let name = format!("{label}-{:02}.vtu", m.mode);
        out.file(
            name.clone(),
            vtu::unstructured_grid(&mesh, &[("mode_shape", d)], &[], &[]),
        );
        names.push(name);
    }
    let collection: Vec<(f64, &str)> = r
        .modes
        .iter()
        .zip(&names)
        .map(|(m, n)| (m.mode as f64, n.as_str()))
        .collect();
    out.file(format!("{label}.pvd"), vtu::pvd_collection(&collection));

    // Pictures of the first deck modes: the deck's outline and its deformed shape.
    let edges = svg::boundary_edges(&r.deck_hexes);
    for p in &r.pictures {
        let scale = if p.deck_peak > 0.0 {
            0.08 * r.deck_size / p.deck_peak
        } else {
            0.0
        };
        let title = format!(
            "deck mode {} (mode {}): {:.2} Hz, {}",
            p.deck_mode, p.mode, p.frequency_hz, p.shape
        );
        out.file(
            format!("{label}-deck-{}.svg", p.deck_mode),
            svg::mesh_picture(
                &title,
                &r.mesh.points,
                &edges,
                Some(&p.displacements),
                scale,
                svg::View::Isometric,
            ),
        );
    }

    out.summary.insert(
        label.to_string(),
        json!({
            "kind": "modes",
            "model": r.counts,
            "modes": r.modes.iter().map(|m| json!({
                "mode": m.mode,
                "frequency_hz": m.frequency_hz,
                "deck_mode": m.deck_mode,
                "shape": m.shape,
                "fit": m.fit,
                "energy_shares": {
                    "deck": m.shares[0],
                    "ballast_sleepers": m.shares[1],
                    "rails": m.shares[2],
                    "abutments": m.shares[3],
                },
            })).collect::<Vec<_>>(),
            "rayleigh": r.rayleigh,
        }),
    );
}

/// The mesh convergence table, its CSV file and its place in the summary.
fn convergence(label: &str, levels: &[crate::analysis::modal::Level], out: &mut RunOutput) {
    let t = &mut out.text;
    let _ = writeln!(
        t,
        "  mesh convergence (mesh sizes divided by the refinement, layers multiplied):"
    );
    let _ = writeln!(
        t,
        "  {:>10} {:>8}  {:>10} {:>10} {:>10} {:>10}",
        "refinement", "DOFs", "deck 1 Hz", "deck 2 Hz", "deck 3 Hz", "deck 4 Hz"
    );
    for l in levels {
        let f = l.deck_frequencies;
        let _ = writeln!(
            t,
            "  {:>10} {:>8}  {:>10.3} {:>10.3} {:>10.3} {:>10.3}",
            format!("×{}", l.refine),
            l.counts.dofs,
            f[0],
            f[1],
            f[2],
            f[3]
        );
    }
    if let [.., a, b] = levels {
        let change = (a.deck_frequencies[0] - b.deck_frequencies[0]).abs() / b.deck_frequencies[0];
        let _ = writeln!(
            t,
            "  f1 changes by {:.2} % between the two finest meshes ({})",
            100.0 * change,
            if change < 0.01 {
                "converged to 1 %"
            } else {
                "not converged to 1 %: refine the mesh"
            }
        );
    }
    let refine: Vec<f64> = levels.iter().map(|l| l.refine).collect();
    let dofs: Vec<f64> = levels.iter().map(|l| l.counts.dofs as f64).collect();
    let cols: Vec<Vec<f64>> = (0..4)
        .map(|n| levels.iter().map(|l| l.deck_frequencies[n]).collect())
        .collect();
    out.file(
        format!("{label}-convergence.csv"),
        csv::table(
            &[
                "refinement",
                "dofs",
                "deck_mode_1_hz",
                "deck_mode_2_hz",
                "deck_mode_3_hz",
                "deck_mode_4_hz",
            ],
            &[&refine, &dofs, &cols[0], &cols[1], &cols[2], &cols[3]],
        ),
    );
    if let Some(serde_json::Value::Object(m)) = out.summary.get_mut(label) {
        m.insert("convergence".into(), json!(levels));
    }
}

/// `analysis receptance`: the fixed base with its errors, the soil, and their comparison.
pub(super) fn receptance(r: &ReceptanceResult, out: &mut RunOutput) {
    if let Some(FixedReceptance {
        record,
        error,
        mesh_error,
    }) = &r.fixed
    {
        record_output(&r.label, "fixed base", record, out);
        error_output(&r.label, error, mesh_error.as_ref(), out);
    }
    if let Some(soil) = &r.soil {
        record_output(&format!("{}-soil", r.label), "on the soil", soil, out);
    }
    if let Some(c) = &r.ssi {
        ssi_comparison(&r.label, c, out);
    }
}

/// One receptance record: its text, its CSV files and plots, its summary entry.
fn record_output(label: &str, what: &str, r: &Receptance, out: &mut RunOutput) {
    let id = &r.identified;
    let rf = &r.reference;
    let t = &mut out.text;
    let _ = writeln!(
        t,
        "\nanalysis {label} ({what}): impulse on both rails at midspan, {} steps of {} s",
        r.steps,
        r.time.get(1).copied().unwrap_or(0.0)
    );
    if let Some(s) = &r.soil {
        let _ = writeln!(
            t,
            "  soil: {} boundary elements, {} nodes, β = {:.3}, {} lags, {:.0} MB of lag matrices",
            s.elements,
            s.nodes,
            s.beta,
            s.lags,
            s.lag_bytes as f64 / 1e6
        );
    }
    for (p, h) in &r.histories {
        let peak = h.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let _ = writeln!(t, "  {:<28} peak |u_z| = {:.4e} m", p.name, peak);
    }
    let opt = |v: Option<f64>, scale: f64| v.map_or("-".to_string(), |v| format!("{:.3}", v * scale));
    let _ = writeln!(
        t,
        "  first mode      modal (fixed base) {:.3} Hz   spectrum peak {} Hz   free decay {} Hz",
        rf.frequency,
        opt(Some(id.peak_frequency).filter(|f| f.is_finite()), 1.0),
        opt(id.decay_frequency, 1.0)
    );
    if !id.peak_frequency.is_finite() {
        let _ = writeln!(
            t,
            "  note: the record's spectrum has no peak near f1 (a record of {:.2} s resolves {:.1} Hz): lengthen `duration`",
            r.time.last().copied().unwrap_or(0.0),
            1.0 / r.time.last().copied().unwrap_or(0.0).max(f64::MIN_POSITIVE)
        );
    }
    let _ = writeln!(
        t,
        "  damping ratio   Rayleigh {:.3} %   with dashpots {:.3} %   free decay {} %   half-power {} %",
        100.0 * rf.rayleigh_zeta,
        100.0 * rf.modal_zeta,
        opt(id.decay_zeta, 100.0),
        opt(id.half_power_zeta, 100.0)
    );
    let decay_note = r.decay_note();
    if let Some(note) = &decay_note {
        let _ = writeln!(t, "  note: {note}");
    }
    if let Some((_, h)) = r.histories.first() {
        let peak = h.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let tail = h.len().saturating_sub(h.len() / 10);
        let end = h[tail..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if peak > 0.0 && end > 0.05 * peak {
            let _ = writeln!(
                t,
                "  note: the record ends at {:.0} % of its peak, so the half-power estimate is biased high; trust the free decay, or lengthen `duration`",
                100.0 * end / peak
            );
        }
    }
    let mut headers = vec!["time_s".to_string(), "force_per_rail_n".to_string()];
    headers.extend(r.histories.iter().map(|(p, _)| format!("{}_uz_m", p.name)));
    let header_refs: Vec<&str> = headers.iter().map(String::as_str).collect();
    let mut cols: Vec<&[f64]> = vec![&r.time, &r.force];
    cols.extend(r.histories.iter().map(|(_, h)| h.as_slice()));
    out.file(format!("{label}.csv"), csv::table(&header_refs, &cols));
    // The spectrum up to 100 Hz (the paper's band of interest), per unit load.
    let keep = r.spectrum.frequency.iter().take_while(|f| **f <= 100.0).count();
    let freq = &r.spectrum.frequency[..keep];
    let amp = &r.spectrum.amplitude[..keep];
    out.file(
        format!("{label}-spectrum.csv"),
        csv::table(&["frequency_hz", "amplitude_m_s"], &[freq, amp]),
    );
    let mut plot = svg::Plot::new(
        format!(
            "Receptance: {} under the impulse",
            r.histories.first().map_or("", |h| &h.0.name)
        ),
        "time (s)",
        "vertical displacement (m)",
    );
    for (p, h) in &r.histories {
        plot.series
            .push(svg::Series::line(p.name.clone(), r.time.clone(), h.clone()));
    }
    out.file(format!("{label}.svg"), svg::render(&plot));
    let mut spec = svg::Plot::new("Receptance: amplitude spectrum", "frequency (Hz)", "|U(f)| (m·s)");
    spec.series.push(svg::Series::line(
        r.histories.first().map_or(String::new(), |h| h.0.name.clone()),
        freq.to_vec(),
        amp.to_vec(),
    ));
    spec.vlines
        .push((rf.frequency, format!("modal f1 = {:.2} Hz", rf.frequency)));
    out.file(format!("{label}-spectrum.svg"), svg::render(&spec));
    let mut entry = json!({
            "kind": "receptance",
            "base": what,
            "soil": r.soil,
            "steps": r.steps,
            "identified": id,
            "modal": rf,
            "peaks": r.histories.iter().map(|(p, h)| json!({
                "point": p.name,
                "peak_abs_uz_m": h.iter().fold(0.0f64, |m, v| m.max(v.abs())),
            })).collect::<Vec<_>>(),
    });
    if let (Some(note), Some(m)) = (decay_note, entry.as_object_mut()) {
        m.insert("not_identified".into(), json!(note));
    }
    out.summary.insert(label.to_string(), entry);
}

/// The fixed-base record's numerical error and f1's mesh error, printed and in the summary.
fn error_output(label: &str, e: &ReceptanceError, mesh: Option<&MeshError>, out: &mut RunOutput) {
    let opt =
        |v: Option<f64>, scale: f64, unit: &str| v.map_or("-".to_string(), |v| format!("± {:.1e}{unit}", v * scale));
    let _ = writeln!(
        out.text,
        "  numerical error (the record again at dt/2 = {}, Richardson, {:.1} s): free decay f1 {}, ζ {}, \
         spectrum peak ± {:.1e} Hz, peak |u_z| ± {:.1e} m",
        seconds_text(e.refined_dt_s),
        e.seconds,
        opt(e.decay_frequency_hz, 1.0, " Hz"),
        opt(e.decay_zeta, 100.0, " points"),
        e.peak_frequency_hz,
        e.peak_abs_uz_m
    );
    match mesh {
        Some(m) => {
            let _ = writeln!(
                out.text,
                "  mesh error of f1 (the modes' convergence meshes{}): ± {:.2e} Hz",
                m.observed_order
                    .map_or(", no steady order: twice the larger change".to_string(), |p| format!(
                        ", observed order {p:.2}"
                    )),
                m.f1_hz
            );
        }
        None => {
            let _ = writeln!(
                out.text,
                "  mesh error of f1: not estimated (a `modes` analysis with `convergence = true` before this one gives it)"
            );
        }
    }
    if let Some(entry) = out.summary.get_mut(label).and_then(|v| v.as_object_mut()) {
        entry.insert("numerical_error".into(), json!(e));
        entry.insert("mesh_error".into(), json!(mesh));
    }
}

/// The fixed base against the soil (free decay): printed, and `LABEL-ssi` in the summary.
fn ssi_comparison(label: &str, c: &SsiComparison, out: &mut RunOutput) {
    let (f0, f1) = (c.fixed_f1_hz, c.soil_f1_hz);
    let (z0, z1) = (c.fixed_zeta, c.soil_zeta);
    let t = &mut out.text;
    let _ = writeln!(t, "\nanalysis {label}: soil-structure interaction (free decay)");
    let opt = |v: Option<f64>, scale: f64| v.map_or("-".to_string(), |v| format!("{:.3}", v * scale));
    let _ = writeln!(
        t,
        "  f1     fixed base {} Hz   on the soil {} Hz",
        opt(f0, 1.0),
        opt(f1, 1.0)
    );
    if let (Some(a), Some(b)) = (f0, f1) {
        let _ = writeln!(t, "  shift  {:+.3} Hz ({:+.2} %)", b - a, 100.0 * (b - a) / a);
    }
    let _ = writeln!(
        t,
        "  ζ      fixed base {} %   on the soil {} %",
        opt(z0, 100.0),
        opt(z1, 100.0)
    );
    let _ = writeln!(
        t,
        "  peak   fixed base {:.4e} m   on the soil {:.4e} m",
        c.fixed_peak_m, c.soil_peak_m
    );
    out.summary.insert(
        format!("{label}-ssi"),
        json!({
            "kind": "soil-structure interaction",
            "fixed_f1_hz": f0,
            "soil_f1_hz": f1,
            "fixed_zeta": z0,
            "soil_zeta": z1,
        }),
    );
}
