//! The result of `analysis eurocode` (the EN 1991-2 dynamic check), on the deck and on a beam
//! alike: every train's peaks at every speed and point, the envelope per point with its
//! governing train and speed, the governing values' numerical errors, the verdicts against the
//! limit, and DER and LIR beside.

use serde::Serialize;

/// One train's peaks at every speed and output point: (acceleration in the band, displacement),
/// and the largest static displacement at each point as it crosses.
#[derive(Clone, Debug, Serialize)]
pub struct TrainPeaks {
    pub name: String,
    /// The distance D the resonance speeds f1·D/i are built on, m.
    pub coach: f64,
    /// [speed][point]: (the peak deck acceleration in the band, m/s²; the peak displacement, m).
    pub peaks: Vec<Vec<(f64, f64)>>,
    /// [point], m; None where not computed.
    pub static_max: Vec<Option<f64>>,
    /// The axles as (distance behind the first, m; load, N), for DER and LIR.
    pub axles: Vec<(f64, f64)>,
}

/// The error estimate of one governing value: its parts by refinement (the refinement's name,
/// its part in the value's unit), and their sum.
#[derive(Clone, Debug, Serialize)]
pub struct ErrorEstimate {
    pub error: f64,
    pub parts: Vec<(String, f64)>,
}

/// The envelope's largest value at a point, where it lies and its numerical error.
#[derive(Clone, Debug, Serialize)]
pub struct Governing {
    /// The largest value over the trains and speeds: m/s² for the acceleration, m for the
    /// displacement.
    pub value: f64,
    /// The governing train's index in [`EurocodeResult::trains`].
    pub train: usize,
    /// The governing speed's index in [`EurocodeResult::speeds`].
    pub speed_index: usize,
    /// The governing speed, m/s.
    pub speed: f64,
    /// The numerical error of `value` (its unit), from the governing case re-run with each
    /// refinement.
    pub error: ErrorEstimate,
}

/// One train's row of a point's table.
#[derive(Clone, Debug, Serialize)]
pub struct TrainRow {
    pub train: String,
    /// The distance D of its resonance speeds, m.
    pub coach_length: f64,
    /// Its largest peak acceleration over the speeds, m/s².
    pub max_acceleration: f64,
    /// The speed of `max_acceleration`, m/s.
    pub speed: f64,
    /// The resonance speed f1·D/i (i = 1…4) nearest `speed`, m/s.
    pub nearest_resonance_speed: f64,
    /// Its largest peak displacement over the speeds, m.
    pub max_displacement: f64,
    /// Its largest static displacement, m.
    pub static_displacement: Option<f64>,
    /// `max_displacement` / `static_displacement`.
    pub dynamic_amplification: Option<f64>,
    /// The largest DER acceleration over the speeds (ERRI D214), m/s²; for a simply supported
    /// span only.
    pub der: Option<f64>,
    /// The largest LIR acceleration over the speeds (ERRI D214), m/s².
    pub lir: Option<f64>,
    /// `max_acceleration` ≤ the limit.
    pub passes: bool,
}

/// The check at one output point.
#[derive(Clone, Debug, Serialize)]
pub struct PointCheck {
    pub point: String,
    /// At each speed: the largest peak acceleration over the trains (m/s²) and that train's
    /// index.
    pub envelope_acceleration: Vec<(f64, usize)>,
    /// At each speed: the largest peak displacement over the trains (m) and that train's index.
    pub envelope_displacement: Vec<(f64, usize)>,
    /// The envelope's largest acceleration, m/s².
    pub acceleration: Governing,
    /// The envelope's largest displacement, m.
    pub displacement: Governing,
    /// The verdict on the acceleration ± its error against the limit: `None` when the margin
    /// is within the error.
    pub verdict: Option<bool>,
    /// The acceleration alone (without its error) ≤ the limit.
    pub passes: bool,
    /// One row per train, in the order of [`EurocodeResult::trains`].
    pub trains: Vec<TrainRow>,
}

/// The beam DER and LIR run on: a simply supported span with the first mode's frequency and
/// damping.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct SimplifiedBeam {
    /// m
    pub span: f64,
    /// kg/m (on the deck: the first deck mode's modal mass at midspan, m L / 2 = 1/φ²).
    pub mass_per_length: f64,
    /// The damping ratio of the first mode.
    pub zeta1: f64,
}

/// `analysis eurocode`: the EN 1991-2 dynamic check of the deck or of a beam.
#[derive(Clone, Debug, Serialize)]
pub struct EurocodeResult {
    pub label: String,
    /// The line's maximum speed, m/s (the check runs up to 1.2 × it).
    pub line_speed: f64,
    /// The first (deck) mode's frequency, Hz.
    pub f1: f64,
    /// The top of the acceleration band max(30 Hz, 1.5 f1, f3), Hz.
    pub counted_frequency: f64,
    /// The acceleration limit for the track, m/s² (EN 1990 A2.4.4.2.1).
    pub limit: f64,
    /// How the damping was set, as a sentence ("EN 1991-2 Table 6.6 (…): ζ = 2.00 % …").
    pub damping: String,
    /// How the structure was solved: "the reduced path (…)".
    pub path: String,
    /// The closing paragraph of the report: the assumptions.
    pub assumptions: String,
    /// The speeds checked, m/s, ascending.
    pub speeds: Vec<f64>,
    /// Every train's peaks, in the order of the trains.
    pub trains: Vec<TrainPeaks>,
    /// The beam of DER and LIR, where they apply (a simply supported span).
    pub simplified: Option<SimplifiedBeam>,
    /// The check at each output point.
    pub points: Vec<PointCheck>,
    /// Whether the governing values' errors were estimated (false: no refinement on this path).
    pub error_estimated: bool,
    /// The trains' passages, s.
    pub seconds: f64,
    /// Preparing and running the refinements of the error estimates, s.
    pub error_estimate_seconds: f64,
}

#[cfg(test)]
mod tests {
    use crate::analysis::beam::run_beam_case;
    use crate::analysis::results::Entry;

    /// A beam's check serializes with the names a script reads: the envelope's governing values
    /// with their errors and verdicts per point, every train's peaks per speed and point, the
    /// limit, the damping and the path; and an entry of a run carries its kind.
    #[test]
    fn a_eurocode_result_serializes_with_the_keys_a_script_needs() {
        let text = "case \"serialized\"\n\
                    beam { span = 15 m  mass = 15 t/m  f1 = 5 Hz  damping = 1.5 % }\n\
                    analysis eurocode { line_speed = 150 km/h  speed_step = 10 m/s  trains = [library.hslm_a1] }\n";
        let Ok(crate::case::Loaded::Beam(b)) = crate::case::load_any(text) else {
            panic!("the beam case does not load");
        };
        let results = run_beam_case(&b.case, &mut |_| {}).unwrap();
        let Some(Entry::Eurocode(check)) = results.entries.iter().find(|e| matches!(e, Entry::Eurocode(_))) else {
            panic!("no eurocode entry in {:?}", results.entries);
        };
        let json = serde_json::to_value(check.as_ref()).unwrap();
        for key in [
            "label",
            "line_speed",
            "f1",
            "counted_frequency",
            "limit",
            "damping",
            "path",
            "assumptions",
            "speeds",
            "trains",
            "simplified",
            "points",
            "error_estimated",
            "seconds",
            "error_estimate_seconds",
        ] {
            assert!(json.get(key).is_some(), "no `{key}` in {json}");
        }
        assert_eq!(json["label"], "eurocode");
        assert_eq!(json["limit"], 3.5);
        let speeds = json["speeds"].as_array().unwrap().len();
        let train = &json["trains"][0];
        assert_eq!(train["name"], "hslm_a1");
        assert_eq!(train["peaks"].as_array().unwrap().len(), speeds);
        assert_eq!(
            train["peaks"][0][0].as_array().unwrap().len(),
            2,
            "(acceleration, displacement)"
        );
        assert!(train["static_max"][0].as_f64().unwrap() > 0.0);
        let point = &json["points"][0];
        assert_eq!(point["point"], "deck.midspan");
        for key in ["acceleration", "displacement"] {
            let governing = &point[key];
            for field in ["value", "train", "speed", "speed_index"] {
                assert!(governing.get(field).is_some(), "no `{key}.{field}` in {governing}");
            }
            assert!(governing["error"]["error"].as_f64().unwrap() >= 0.0);
            assert_eq!(governing["error"]["parts"][0][0], "dt/2 = 0.5 ms (Richardson, order 2)");
        }
        assert!(point["verdict"].is_boolean() || point["verdict"].is_null());
        assert_eq!(point["envelope_acceleration"].as_array().unwrap().len(), speeds);
        let row = &point["trains"][0];
        for field in [
            "train",
            "max_acceleration",
            "speed",
            "nearest_resonance_speed",
            "max_displacement",
            "static_displacement",
            "dynamic_amplification",
            "der",
            "lir",
            "passes",
        ] {
            assert!(row.get(field).is_some(), "no `{field}` in {row}");
        }
        // The governing acceleration is the envelope's largest.
        let envelope = point["envelope_acceleration"].as_array().unwrap();
        let largest = envelope.iter().map(|x| x[0].as_f64().unwrap()).fold(0.0, f64::max);
        assert_eq!(point["acceleration"]["value"].as_f64().unwrap(), largest);
        let entry = serde_json::to_value(results.entries.last().unwrap()).unwrap();
        assert_eq!(entry["kind"], "eurocode");
        assert_eq!(entry["result"]["label"], "eurocode");
    }
}
