//! The files, text and summary entry of `analysis ground`: each receiver's displacement and
//! velocity histories (one CSV), their vertical components plotted, the peaks and windows.

use std::fmt::Write as _;

use serde_json::json;

use super::RunOutput;
use crate::analysis::results::GroundResult;
use crate::output::csv;
use crate::output::svg::{self, Plot, Series};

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
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            headers.push(format!("{}_u{axis}_m", rec.name));
            columns.push(rec.displacement_m.iter().map(|u| u[k]).collect());
        }
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            headers.push(format!("{}_v{axis}_m_s", rec.name));
            columns.push(rec.velocity_m_s.iter().map(|v| v[k]).collect());
        }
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
