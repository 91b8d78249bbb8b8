//! The files, text and summary entry of `analysis ground`: each receiver's displacement and
//! velocity histories (one CSV), their vertical components plotted, the peaks and windows.

use std::fmt::Write as _;

use serde_json::json;

use super::RunOutput;
use crate::analysis::results::GroundResult;
use crate::output::csv;
use crate::output::svg::{self, Plot, Series};

/// A receiver's columns: `NAME_ux_m`, `NAME_uy_m`, `NAME_uz_m`, then `NAME_vx_m_s` … .
fn motion_columns(
    name: &str,
    displacement: &[[f64; 3]],
    velocity: &[[f64; 3]],
    headers: &mut Vec<String>,
    columns: &mut Vec<Vec<f64>>,
) {
    for (quantity, unit, values) in [("u", "m", displacement), ("v", "m_s", velocity)] {
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            headers.push(format!("{name}_{quantity}{axis}_{unit}"));
            columns.push(values.iter().map(|u| u[k]).collect());
        }
    }
}

pub(super) fn ground(r: &GroundResult, out: &mut RunOutput) {
    let label = &r.label;
    let duration = r.steps as f64 * r.dt_s;
    let _ = writeln!(
        out.text,
        "\nanalysis {label}: the half-space under {} load(s), {} steps of {:.4} ms ({:.1} ms); {} mesh of {} elements, {} nodes, x {} .. {} m, y {} .. {} m",
        r.loads.len(),
        r.steps,
        r.dt_s * 1e3,
        duration * 1e3,
        r.layout,
        r.elements,
        r.nodes,
        r.mesh_x_m[0],
        r.mesh_x_m[1],
        r.mesh_y_m[0],
        r.mesh_y_m[1]
    );
    let _ = writeln!(
        out.text,
        "  {:<12} {:>8} {:>8} {:>11} {:>12} {:>12} {:>12} {:>12}",
        "receiver", "x (m)", "y (m)", "window (ms)", "max|ux| (m)", "max|uz| (m)", "max|vx| (m/s)", "max|vz| (m/s)"
    );
    let time: Vec<f64> = (0..=r.steps).map(|n| n as f64 * r.dt_s).collect();
    let mut headers = vec!["time_s".to_string()];
    let mut columns: Vec<Vec<f64>> = vec![time.clone()];
    let mut uz = Plot::new(
        format!("{label}: vertical displacement at the receivers"),
        "time (ms)",
        "u_z, up (m)",
    );
    let mut vz = Plot::new(
        format!("{label}: vertical velocity at the receivers"),
        "time (ms)",
        "v_z, up (m/s)",
    );
    let ms: Vec<f64> = time.iter().map(|t| t * 1e3).collect();
    let mut receivers = serde_json::Map::new();
    for rec in &r.receivers {
        let (pu, pv) = (rec.peak_displacement_m, rec.peak_velocity_m_s);
        let _ = writeln!(
            out.text,
            "  {:<12} {:>8} {:>8} {:>11.2} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}",
            rec.name,
            rec.x_m,
            rec.y_m,
            rec.window_s * 1e3,
            pu[0],
            pu[2],
            pv[0],
            pv[2]
        );
        motion_columns(
            &rec.name,
            &rec.displacement_m,
            &rec.velocity_m_s,
            &mut headers,
            &mut columns,
        );
        uz.series.push(Series::line(
            rec.name.clone(),
            ms.clone(),
            rec.displacement_m.iter().map(|u| u[2]).collect(),
        ));
        vz.series.push(Series::line(
            rec.name.clone(),
            ms.clone(),
            rec.velocity_m_s.iter().map(|v| v[2]).collect(),
        ));
        receivers.insert(
            rec.name.clone(),
            json!({
                "x_m": rec.x_m,
                "y_m": rec.y_m,
                "window_s": rec.window_s,
                "peak_displacement_m": rec.peak_displacement_m,
                "peak_velocity_m_s": rec.peak_velocity_m_s,
            }),
        );
    }
    let _ = writeln!(
        out.text,
        "  the histories hold while the mesh is the half-space: each receiver's window is when a P wave from a load has reached the mesh's edge and come back"
    );
    let h: Vec<&str> = headers.iter().map(String::as_str).collect();
    let c: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    out.file(format!("{label}.csv"), csv::table(&h, &c));
    out.file(format!("{label}_uz.svg"), svg::render(&uz));
    out.file(format!("{label}_vz.svg"), svg::render(&vz));
    out.summary.insert(
        label.to_string(),
        json!({
            "kind": "ground",
            "layout": r.layout,
            "nodes": r.nodes,
            "elements": r.elements,
            "dt_s": r.dt_s,
            "steps": r.steps,
            "duration_s": duration,
            "receivers": receivers,
        }),
    );
}

/// A passage's ground receivers on the soil (`PassageSpeed::ground`): their histories (CSV), the
/// one-third octave bands of their velocity (CSV, RMS in m/s and levels in dB re 1 nm/s, ISO
/// 1683), the vertical velocities and their bands plotted, and the printed peaks. Returns the
/// summary entry.
pub(super) fn passage_ground(
    g: &crate::analysis::results::GroundMotion,
    time: &[f64],
    speed: f64,
    tag: &str,
    out: &mut RunOutput,
) -> serde_json::Value {
    use crate::signal::octave::{VELOCITY_REFERENCE, level_db};
    let mut headers = vec!["time_s".to_string()];
    let mut columns: Vec<Vec<f64>> = vec![time.to_vec()];
    let mut band_headers = vec!["centre_hz".to_string()];
    let mut band_columns: Vec<Vec<f64>> = vec![g.centre_hz.clone()];
    let mut vz = Plot::new(
        format!("Vertical ground velocity at the receivers, {speed} m/s"),
        "time (s)",
        "v_z, up (m/s)",
    );
    let mut levels = Plot::new(
        format!("One-third octave bands of the vertical ground velocity, {speed} m/s"),
        "frequency (Hz)",
        "L_v (dB re 1 nm/s)",
    );
    levels.x_log = true;
    let mut entries = serde_json::Map::new();
    let bands = match (g.centre_hz.first(), g.centre_hz.last()) {
        (Some(lo), Some(hi)) => format!(
            "one-third octave bands of {lo:.1} to {hi:.0} Hz (from the first the {:.2} s record resolves, up to {:.0} Hz, where the soil's elements hold {} a Rayleigh wavelength)",
            time.last().copied().unwrap_or(0.0),
            g.resolved_hz,
            crate::analysis::plan::ELEMENTS_PER_WAVELENGTH
        ),
        _ => format!(
            "no one-third octave band: none both resolved by the {:.2} s record and below the soil's {:.0} Hz",
            time.last().copied().unwrap_or(0.0),
            g.resolved_hz
        ),
    };
    let _ = writeln!(out.text, "    ground (velocities by central differences; {bands}):");
    for rec in &g.receivers {
        motion_columns(
            &rec.name,
            &rec.displacement_m,
            &rec.velocity_m_s,
            &mut headers,
            &mut columns,
        );
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            band_headers.push(format!("{}_v{axis}_rms_m_s", rec.name));
            band_columns.push(rec.octave_velocity_m_s[k].clone());
        }
        let db: Vec<f64> = rec.octave_velocity_m_s[2]
            .iter()
            .map(|&v| level_db(v, VELOCITY_REFERENCE))
            .collect();
        band_headers.push(format!("{}_vz_db", rec.name));
        band_columns.push(db.clone());
        vz.series.push(Series::line(
            rec.name.clone(),
            time.to_vec(),
            rec.velocity_m_s.iter().map(|v| v[2]).collect(),
        ));
        levels
            .series
            .push(Series::line(rec.name.clone(), g.centre_hz.clone(), db.clone()));
        let loudest =
            (g.centre_hz.iter().zip(&db)).fold(
                (f64::NAN, f64::NEG_INFINITY),
                |m, (&f, &l)| if l > m.1 { (f, l) } else { m },
            );
        let [px, py, pz] = rec.peak_velocity_m_s;
        let band = if db.is_empty() {
            String::new()
        } else {
            format!(
                "; loudest band of v_z {:.1} Hz, {:.1} dB re 1 nm/s",
                loudest.0, loudest.1
            )
        };
        let _ = writeln!(
            out.text,
            "      {:<12} x {} m, y {} m ({:.1} m from the mesh's edge): max |v| x {px:.3e}, y {py:.3e}, z {pz:.3e} m/s{band}",
            rec.name, rec.x_m, rec.y_m, rec.edge_margin_m
        );
        entries.insert(
            rec.name.clone(),
            json!({
                "x_m": rec.x_m,
                "y_m": rec.y_m,
                "peak_velocity_m_s": rec.peak_velocity_m_s,
                "edge_margin_m": rec.edge_margin_m,
                "loudest_band_hz": loudest.0,
                "loudest_band_db": loudest.1,
            }),
        );
    }
    let _ = writeln!(
        out.text,
        "      not estimated by this run: the error of the truncated mesh, which the receivers feel from its edge (README, \
         \"Ground vibration beside the bridge\": a few per cent 5 m from a footing, tens of per cent 20 m from it above \
         10 Hz, with 1-10 m of mesh beyond the receiver)"
    );
    let h: Vec<&str> = headers.iter().map(String::as_str).collect();
    let c: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    out.file(format!("{tag}-ground.csv"), csv::table(&h, &c));
    let h: Vec<&str> = band_headers.iter().map(String::as_str).collect();
    let c: Vec<&[f64]> = band_columns.iter().map(Vec::as_slice).collect();
    out.file(format!("{tag}-ground-octave.csv"), csv::table(&h, &c));
    out.file(format!("{tag}-ground-vz.svg"), svg::render(&vz));
    out.file(format!("{tag}-ground-octave.svg"), svg::render(&levels));
    json!({ "resolved_hz": g.resolved_hz, "truncation_error": "not estimated", "receivers": entries })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::results::{GroundMotion, GroundTrace};

    /// A passage's ground receivers write their four files, the columns a script reads by name
    /// (u and v along x, y, z; the bands' RMS and the vertical level in dB re 1 nm/s), and a
    /// summary entry with the peaks, the distance from the mesh's edge and the unestimated
    /// truncation.
    #[test]
    fn a_passages_ground_receivers_write_their_histories_and_bands() {
        let g = GroundMotion {
            centre_hz: vec![10.0, 12.589],
            resolved_hz: 46.6,
            receivers: vec![GroundTrace {
                name: "g5".into(),
                x_m: 0.0,
                y_m: 5.0,
                displacement_m: vec![[0.0; 3], [1e-6, 0.0, -2e-6], [2e-6, 0.0, -1e-6]],
                velocity_m_s: vec![[0.0; 3], [1e-3, 0.0, 0.5e-3], [1e-3, 0.0, 1e-3]],
                peak_velocity_m_s: [1e-3, 0.0, 1e-3],
                edge_margin_m: 1.0,
                octave_velocity_m_s: [vec![1e-4, 2e-4], vec![0.0, 0.0], vec![1e-6, 3e-6]],
            }],
        };
        let mut out = RunOutput::default();
        let entry = passage_ground(&g, &[0.0, 1e-3, 2e-3], 80.0, "passage-80ms", &mut out);
        let names: Vec<&str> = out.files.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "passage-80ms-ground.csv",
                "passage-80ms-ground-octave.csv",
                "passage-80ms-ground-vz.svg",
                "passage-80ms-ground-octave.svg"
            ]
        );
        let text = |i: usize| String::from_utf8(out.files[i].1.clone()).unwrap();
        let header = |i: usize| text(i).lines().next().unwrap().to_string();
        assert_eq!(
            header(0),
            "time_s,g5_ux_m,g5_uy_m,g5_uz_m,g5_vx_m_s,g5_vy_m_s,g5_vz_m_s"
        );
        assert_eq!(
            header(1),
            "centre_hz,g5_vx_rms_m_s,g5_vy_rms_m_s,g5_vz_rms_m_s,g5_vz_db"
        );
        // 3e-6 m/s is 20·log10(3000) = 69.54 dB re 1 nm/s, the loudest band.
        assert!((entry["receivers"]["g5"]["loudest_band_db"].as_f64().unwrap() - 69.542).abs() < 1e-3);
        assert_eq!(entry["receivers"]["g5"]["loudest_band_hz"], 12.589);
        assert_eq!(entry["receivers"]["g5"]["edge_margin_m"], 1.0);
        assert_eq!(entry["truncation_error"], "not estimated");
        assert!(out.text.contains("1.0 m from the mesh's edge"), "{}", out.text);
    }
}
