//! The results of `analysis passage` and `analysis sweep`: per speed the deck's histories at the
//! points, the axle forces, the vehicle, the one-third octave bands, the transmitted load and the
//! soil run (a passage); per ground the peaks against speed, the resonance speeds and the speeds
//! over the limit (a sweep). Units are SI unless a field's name says otherwise.

use serde::Serialize;

use crate::analysis::passage::Peaks;
use crate::analysis::receptance::SoilSize;

/// The contact law of a passage's wheels on the rails.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactLaw {
    /// A linear spring per wheel (paper Eq. 15): it can pull on the rail.
    Linear,
    /// The Hertz law: a wheel lifts when it would pull.
    Hertz,
}

/// One part of a numerical error estimate: what was refined and the difference it made times
/// its factor (4/3 for dt/2, Richardson for a scheme of order 2; 1 for the lowered modal
/// cutoff, a bound of the truncation), m/s².
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorPart {
    pub refinement: String,
    pub error_m_s2: f64,
}

/// The numerical error of the largest band-limited acceleration at the first point: its passage
/// run again with each refinement (`eurocode::Refinement`), the error the sum of the parts.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PeakError {
    /// The speed of the passage run again, m/s.
    pub speed_m_s: f64,
    /// The peak whose error this is: max |a| in the EN 1990 A2 band at the first point, m/s².
    pub max_az_band_m_s2: f64,
    /// The error, m/s²: the sum of `parts`.
    pub error_m_s2: f64,
    pub parts: Vec<ErrorPart>,
    /// Seconds the estimate took (its prepared paths and passages).
    pub seconds: f64,
}

/// One passage's record at the deck points (the points of [`PassageResult::points`], in order).
#[derive(Clone, Debug, Serialize)]
pub struct PassageRecord {
    /// The time step, s.
    pub dt_s: f64,
    /// s, from the start of the passage (the first axle at [`PassageResult::first_axle_start_m`]).
    pub time_s: Vec<f64>,
    /// Per point: the vertical displacement, m.
    pub uz_m: Vec<Vec<f64>>,
    /// Per point: the vertical acceleration, m/s².
    pub az_m_s2: Vec<Vec<f64>>,
    /// Per point: max |a| raw and in the EN 1990 A2 band (m/s²), max |u| (m).
    pub peaks: Vec<Peaks>,
}

impl PassageRecord {
    /// Time steps of the record.
    pub fn steps(&self) -> usize {
        self.time_s.len() - 1
    }
}

/// The one-third octave band spectra of one passage (`signal::octave`, the whole record, bands
/// from 1 to 250 Hz), each value the band's rms.
#[derive(Clone, Debug, Serialize)]
pub struct OctaveBands {
    /// The bands' centre frequencies, Hz.
    pub centre_hz: Vec<f64>,
    /// The deck acceleration at the first point, m/s².
    pub deck_az_m_s2: Vec<f64>,
    /// The quasi-static part of it (the smooth track's run), m/s², with unevenness.
    pub quasi_static_az_m_s2: Option<Vec<f64>>,
    /// The load transmitted at midspan by the train at its level, N (paper Fig. 9).
    pub load_midspan_n: Vec<f64>,
    /// The same with the train as moving forces, N, where the train is at another level.
    pub load_moving_force_n: Option<Vec<f64>>,
    /// Per recorded vehicle coordinate ([`PassageResult::recorded`]): its displacement, m (or
    /// rad) (paper Fig. 10).
    pub vehicle_m: Vec<Vec<f64>>,
    /// The unevenness under the first axle, m, with unevenness.
    pub unevenness_axle_1_m: Option<Vec<f64>>,
}

/// A passage at one speed.
#[derive(Clone, Debug, Serialize)]
pub struct PassageSpeed {
    pub speed_m_s: f64,
    /// The passage reported: with the unevenness where the options have it, else on the smooth
    /// track.
    pub run: PassageRecord,
    /// The smooth track's run beside a run with unevenness: its acceleration is the quasi-static
    /// part (paper Fig. 11).
    pub quasi_static: Option<PassageRecord>,
    /// Per axle: the sum of its two wheels' contact forces, N (compression positive), at
    /// `run.time_s`.
    pub axle_forces_n: Vec<Vec<f64>>,
    /// The smallest and largest of `axle_forces_n`, N.
    pub axle_force_min_n: f64,
    pub axle_force_max_n: f64,
    /// The recorded vehicle coordinates ([`PassageResult::recorded`]), m (or rad), at
    /// `run.time_s`.
    pub vehicle: Vec<Vec<f64>>,
    /// The unevenness under the first axle at `run.time_s`, m (zeros on the smooth track).
    pub unevenness_axle_1_m: Vec<f64>,
    /// The load passing midspan (`passage::transmitted_load`, over one sleeper spacing) at
    /// `run.time_s`, N: by the train at its level, and as moving forces where the train is at
    /// another level (the same steps).
    pub load_midspan_n: Vec<f64>,
    pub load_moving_force_n: Option<Vec<f64>>,
    pub octave: OctaveBands,
    /// Steps in which a wheel lost contact (Hertz) or pulled on the rail (linear contact).
    pub lost_contact_steps: usize,
    /// The first time that happened, s.
    pub first_loss_s: Option<f64>,
    /// The same passage on the soil (paper Fig. 13). The SSI plots' band-limited accelerations
    /// and Fourier spectra are computed from it (and `run`) by the renderer.
    pub soil: Option<PassageRecord>,
    /// Per point, the peaks of the check on the soil by the reduced path (the full path on the
    /// boundary elements runs it beside).
    pub soil_reduced_peaks: Option<Vec<Peaks>>,
    /// The ground receivers' motion in the passage on the soil (none without receivers).
    pub ground: Option<GroundMotion>,
}

/// The ground receivers of a passage on the soil's boundary elements, at the soil run's samples
/// (`PassageSpeed::soil`'s `time_s`).
#[derive(Clone, Debug, Serialize)]
pub struct GroundMotion {
    /// The one-third octave bands' centres, Hz: those at least as wide as the record's frequency
    /// resolution 1/T, whose upper edge the soil's elements resolve (`resolved_hz`).
    pub centre_hz: Vec<f64>,
    /// The highest frequency the soil's mesh resolves, Hz: its Rayleigh wave spans
    /// `plan::ELEMENTS_PER_WAVELENGTH` elements there.
    pub resolved_hz: f64,
    pub receivers: Vec<GroundTrace>,
}

/// One ground receiver's motion.
#[derive(Clone, Debug, Serialize)]
pub struct GroundTrace {
    pub name: String,
    /// Along the track from the first bearing line and across from the centreline, m.
    pub x_m: f64,
    pub y_m: f64,
    /// [u_x, u_y, u_z] per sample, m (z up), the static settlement under the bridge and the
    /// standing train included.
    pub displacement_m: Vec<[f64; 3]>,
    /// [v_x, v_y, v_z] per sample, m/s (central differences; zero at rest at t = 0).
    pub velocity_m_s: Vec<[f64; 3]>,
    /// Largest |v_x|, |v_y|, |v_z|, m/s.
    pub peak_velocity_m_s: [f64; 3],
    /// The distance from the receiver to the nearest edge of the soil's mesh, m: the truncation
    /// of the free surface there is felt at the receiver (README, "Ground vibration beside the
    /// bridge", measures how much).
    pub edge_margin_m: f64,
    /// One-third octave band RMS (over the record) of v_x, v_y, v_z, m/s, per band of
    /// `GroundMotion::centre_hz`.
    pub octave_velocity_m_s: [Vec<f64>; 3],
}

/// How the soil of a passage was reduced to the footings' rigid motions.
#[derive(Clone, Debug, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FootingReduction {
    /// The soil's step response: its steps and how far it settled (relative).
    Ready { steps: usize, settled: f64 },
    /// No reduced path on this soil (the full path then runs without its check), and why.
    Unavailable(String),
}

/// The soil under a passage: its boundary elements and their reduction to the footings.
#[derive(Clone, Debug, Serialize)]
pub struct PassageSoil {
    pub boundary_elements: SoilSize,
    /// The coupled time step, s.
    pub dt_s: f64,
    /// `soil = on`: the fixed base runs too, for the comparison.
    pub fixed_base_too: bool,
    pub reduction: FootingReduction,
    /// The reduced path's name when it runs as the full path's check on the soil.
    pub check_solver: Option<String>,
}

/// `analysis passage`: the train at each speed over the bridge model.
#[derive(Clone, Debug, Serialize)]
pub struct PassageResult {
    pub label: String,
    pub train: String,
    /// The train model ("Force", "Mass", "Multibody").
    pub model: String,
    pub contact: ContactLaw,
    /// The structure path's name (`Prepared::solver_name`).
    pub solver: String,
    /// The time step the case asks for, s.
    pub dt_s: f64,
    /// The output points' names.
    pub points: Vec<String>,
    /// The recorded vehicle coordinates' names (wheel, bogie, body).
    pub recorded: Vec<String>,
    /// Whether the passages run with the unevenness.
    pub unevenness: bool,
    /// The bogie and axle distances of the train's layout, m (the load plot's f = v/L lines).
    pub layout_lengths_m: Option<(f64, f64)>,
    /// The smallest and largest static axle load, N.
    pub static_axle_load_min_n: f64,
    pub static_axle_load_max_n: f64,
    /// The upper frequency of the EN 1990 A2.4.4.2.1 band, Hz.
    pub acceleration_band_hz: f64,
    /// Where the first axle starts, m along the track from the first bearing line (negative:
    /// before it).
    pub first_axle_start_m: f64,
    pub soil: Option<PassageSoil>,
    pub speeds: Vec<PassageSpeed>,
    /// The numerical error at the governing speed (the largest band-limited acceleration at the
    /// first point, fixed base).
    pub governing_error: Option<PeakError>,
}

/// The ground a sweep's curve stands on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SweepGround {
    FixedBase,
    /// The soil reduced to the footings' rigid motions.
    Soil,
}

impl SweepGround {
    /// "fixed base" or "on the soil".
    pub fn words(self) -> &'static str {
        match self {
            SweepGround::FixedBase => "fixed base",
            SweepGround::Soil => "on the soil",
        }
    }
}

/// A resonance speed V_{1,i} = f1 d / i of a curve and the peak of the curve near it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Resonance {
    pub i: usize,
    pub speed_m_s: f64,
    /// The largest band-limited acceleration at the first point within ±4 % of the speed, as
    /// (speed m/s, m/s²), if it is a peak of the curve there.
    pub nearest_peak: Option<(f64, f64)>,
}

/// A sweep's passages on one ground.
#[derive(Clone, Debug, Serialize)]
pub struct SweepCurve {
    pub ground: SweepGround,
    /// The structure path's name.
    pub solver: String,
    /// Per speed ([`SweepResult::speeds_m_s`]), per point: the peaks.
    pub peaks: Vec<Vec<Peaks>>,
    /// The first deck frequency the resonance speeds are drawn from, Hz, and where it comes
    /// from.
    pub f1_hz: f64,
    pub f1_source: String,
    /// The upper frequency of the EN 1990 A2 band, Hz.
    pub acceleration_band_hz: f64,
    pub prepare_seconds: f64,
    pub sweep_seconds: f64,
    /// The resonance speeds of the first deck mode in the range.
    pub resonances: Vec<Resonance>,
    /// The speeds of the local maxima of the band-limited acceleration at the first point (above
    /// 5 % of its largest), m/s.
    pub observed_peaks_m_s: Vec<f64>,
    /// The largest band-limited acceleration at the first point: (speed m/s, m/s²).
    pub largest: Option<(f64, f64)>,
    /// The error of the largest (not estimated on the soil).
    pub error: Option<PeakError>,
    /// The speeds where the band-limited acceleration at the first point exceeds the limit, m/s.
    pub exceeded_at_m_s: Vec<f64>,
}

impl SweepCurve {
    /// One peak value per speed at point `k`.
    pub fn column(&self, k: usize, f: fn(&Peaks) -> f64) -> Vec<f64> {
        self.peaks.iter().map(|p| f(&p[k])).collect()
    }
}

/// The soil of a sweep reduced to the footings' rigid motions: the sizes and the cost.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepFootings {
    /// The footings' rigid motions kept.
    pub motions: usize,
    /// The step response's steps and its step, s.
    pub steps: usize,
    pub dt_s: f64,
    /// How far the response settled, and its skew part dropped (both relative).
    pub settled: f64,
    pub skew: f64,
    /// The boundary elements' lag matrices, bytes.
    pub lag_bytes: usize,
    /// Seconds to assemble the boundary elements and to march their step response (or to find
    /// them shared with an earlier analysis).
    pub assemble_seconds: f64,
    pub response_seconds: f64,
}

/// `analysis sweep`: the peaks against speed on each ground, against the resonance speeds and
/// the limit (paper Fig. 12).
#[derive(Clone, Debug, Serialize)]
pub struct SweepResult {
    pub label: String,
    pub train: String,
    /// The train model ("Force", "Mass", "Multibody").
    pub model: String,
    pub unevenness: bool,
    /// From, to and step, m/s.
    pub range_m_s: [f64; 3],
    pub speeds_m_s: Vec<f64>,
    /// The output points' names.
    pub points: Vec<String>,
    /// The train's characteristic distance d, m.
    pub characteristic_distance_m: f64,
    /// The limit of the band-limited acceleration, m/s².
    pub limit_m_s2: f64,
    /// The threads the passages ran on.
    pub threads: usize,
    /// The fixed base's curve, then the soil's (as the options ask).
    pub curves: Vec<SweepCurve>,
    pub footings: Option<SweepFootings>,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn peaks(a: f64) -> Peaks {
        Peaks {
            acceleration: 2.0 * a,
            acceleration_filtered: a,
            displacement: 1e-3,
        }
    }

    fn record(a: f64) -> PassageRecord {
        PassageRecord {
            dt_s: 1e-3,
            time_s: vec![0.0, 1e-3, 2e-3],
            uz_m: vec![vec![0.0, -1e-3, -0.5e-3]],
            az_m_s2: vec![vec![0.0, a, -a]],
            peaks: vec![peaks(a)],
        }
    }

    fn keys(v: &serde_json::Value) -> Vec<&str> {
        v.as_object()
            .map(|m| m.keys().map(String::as_str).collect())
            .unwrap_or_default()
    }

    /// A script reads a passage's histories, bands, soil run and error estimate by these keys.
    #[test]
    fn a_passage_result_serializes_with_the_keys_a_script_needs() {
        let part = ErrorPart {
            refinement: "dt/2 = 0.5 ms (Richardson, order 2)".into(),
            error_m_s2: 0.01,
        };
        let r = PassageResult {
            label: "passage".into(),
            train: "one traction car".into(),
            model: "Multibody".into(),
            contact: ContactLaw::Hertz,
            solver: "full".into(),
            dt_s: 1e-3,
            points: vec!["deck.midspan".into()],
            recorded: vec!["wheel_1".into()],
            unevenness: true,
            layout_lengths_m: Some((14.0, 3.0)),
            static_axle_load_min_n: 1.6e5,
            static_axle_load_max_n: 1.7e5,
            acceleration_band_hz: 30.0,
            first_axle_start_m: -3.0,
            soil: Some(PassageSoil {
                boundary_elements: SoilSize {
                    elements: 12,
                    nodes: 30,
                    beta: 0.5,
                    lags: 40,
                    lag_bytes: 1 << 20,
                },
                dt_s: 1e-3,
                fixed_base_too: false,
                reduction: FootingReduction::Ready {
                    steps: 40,
                    settled: 1e-4,
                },
                check_solver: Some("modal".into()),
            }),
            speeds: vec![PassageSpeed {
                speed_m_s: 80.0,
                run: record(1.0),
                quasi_static: Some(record(0.5)),
                axle_forces_n: vec![vec![1.6e5; 3]],
                axle_force_min_n: 1.6e5,
                axle_force_max_n: 1.6e5,
                vehicle: vec![vec![0.0; 3]],
                unevenness_axle_1_m: vec![0.0; 3],
                load_midspan_n: vec![0.0; 3],
                load_moving_force_n: None,
                octave: OctaveBands {
                    centre_hz: vec![1.0, 1.26],
                    deck_az_m_s2: vec![0.1, 0.2],
                    quasi_static_az_m_s2: None,
                    load_midspan_n: vec![10.0, 20.0],
                    load_moving_force_n: None,
                    vehicle_m: vec![vec![1e-4, 2e-4]],
                    unevenness_axle_1_m: None,
                },
                lost_contact_steps: 0,
                first_loss_s: None,
                soil: Some(record(0.8)),
                soil_reduced_peaks: Some(vec![peaks(0.81)]),
                ground: Some(GroundMotion {
                    centre_hz: vec![10.0],
                    resolved_hz: 46.6,
                    receivers: vec![GroundTrace {
                        name: "g5".into(),
                        x_m: 0.0,
                        y_m: 5.0,
                        displacement_m: vec![[0.0; 3]; 3],
                        velocity_m_s: vec![[0.0; 3]; 3],
                        peak_velocity_m_s: [0.0; 3],
                        edge_margin_m: 1.0,
                        octave_velocity_m_s: [vec![0.0], vec![0.0], vec![1e-6]],
                    }],
                }),
            }],
            governing_error: Some(PeakError {
                speed_m_s: 80.0,
                max_az_band_m_s2: 1.0,
                error_m_s2: 0.01,
                parts: vec![part],
                seconds: 1.0,
            }),
        };
        let v = serde_json::to_value(&r).unwrap();
        for key in [
            "label",
            "train",
            "points",
            "recorded",
            "acceleration_band_hz",
            "soil",
            "speeds",
            "governing_error",
        ] {
            assert!(keys(&v).contains(&key), "{key} not in {:?}", keys(&v));
        }
        let speed = &v["speeds"][0];
        for key in [
            "speed_m_s",
            "run",
            "quasi_static",
            "axle_forces_n",
            "vehicle",
            "unevenness_axle_1_m",
            "load_midspan_n",
            "load_moving_force_n",
            "octave",
            "lost_contact_steps",
            "first_loss_s",
            "soil",
            "soil_reduced_peaks",
        ] {
            assert!(keys(speed).contains(&key), "{key} not in {:?}", keys(speed));
        }
        assert_eq!(speed["run"]["time_s"][1], 1e-3);
        assert_eq!(speed["run"]["az_m_s2"][0][1], 1.0);
        assert_eq!(speed["run"]["peaks"][0]["acceleration_filtered"], 1.0);
        assert_eq!(speed["quasi_static"]["peaks"][0]["acceleration_filtered"], 0.5);
        assert_eq!(speed["octave"]["centre_hz"][1], 1.26);
        assert_eq!(speed["soil_reduced_peaks"][0]["acceleration_filtered"], 0.81);
        assert_eq!(speed["ground"]["receivers"][0]["octave_velocity_m_s"][2][0], 1e-6);
        assert_eq!(speed["ground"]["receivers"][0]["edge_margin_m"], 1.0);
        assert_eq!(v["contact"], "hertz");
        assert_eq!(v["soil"]["reduction"]["ready"]["steps"], 40);
        assert_eq!(v["soil"]["boundary_elements"]["lags"], 40);
        assert_eq!(v["governing_error"]["parts"][0]["error_m_s2"], 0.01);
        assert_eq!(v["layout_lengths_m"], serde_json::json!([14.0, 3.0]));
    }

    /// A script reads a sweep's curves, resonance speeds, exceedances and the soil's reduction by
    /// these keys.
    #[test]
    fn a_sweep_result_serializes_with_the_keys_a_script_needs() {
        let curve = SweepCurve {
            ground: SweepGround::Soil,
            solver: "modal (40 modes up to 50.0 Hz), on the soil".into(),
            peaks: vec![vec![peaks(1.0)], vec![peaks(3.0)], vec![peaks(2.0)]],
            f1_hz: 9.4,
            f1_source: "the modes on the soil's static stiffness".into(),
            acceleration_band_hz: 30.0,
            prepare_seconds: 1.0,
            sweep_seconds: 2.0,
            resonances: vec![Resonance {
                i: 2,
                speed_m_s: 87.9,
                nearest_peak: Some((90.0, 3.0)),
            }],
            observed_peaks_m_s: vec![90.0],
            largest: Some((90.0, 3.0)),
            error: None,
            exceeded_at_m_s: vec![90.0, 100.0],
        };
        assert_eq!(curve.column(0, |p| p.acceleration_filtered), [1.0, 3.0, 2.0]);
        let r = SweepResult {
            label: "sweep".into(),
            train: "one traction car".into(),
            model: "Multibody".into(),
            unevenness: false,
            range_m_s: [80.0, 100.0, 10.0],
            speeds_m_s: vec![80.0, 90.0, 100.0],
            points: vec!["deck.midspan".into()],
            characteristic_distance_m: 18.7,
            limit_m_s2: 1.5,
            threads: 2,
            curves: vec![curve],
            footings: Some(SweepFootings {
                motions: 12,
                steps: 40,
                dt_s: 1e-3,
                settled: 1e-4,
                skew: 1e-9,
                lag_bytes: 1 << 20,
                assemble_seconds: 1.0,
                response_seconds: 2.0,
            }),
        };
        let v = serde_json::to_value(&r).unwrap();
        for key in [
            "speeds_m_s",
            "points",
            "characteristic_distance_m",
            "limit_m_s2",
            "curves",
            "footings",
        ] {
            assert!(keys(&v).contains(&key), "{key} not in {:?}", keys(&v));
        }
        let c = &v["curves"][0];
        for key in [
            "ground",
            "peaks",
            "f1_hz",
            "f1_source",
            "acceleration_band_hz",
            "prepare_seconds",
            "sweep_seconds",
            "resonances",
            "observed_peaks_m_s",
            "largest",
            "error",
            "exceeded_at_m_s",
        ] {
            assert!(keys(c).contains(&key), "{key} not in {:?}", keys(c));
        }
        assert_eq!(c["ground"], "soil");
        assert_eq!(c["peaks"][1][0]["acceleration_filtered"], 3.0);
        assert_eq!(c["resonances"][0]["speed_m_s"], 87.9);
        assert_eq!(c["resonances"][0]["nearest_peak"], serde_json::json!([90.0, 3.0]));
        assert_eq!(c["exceeded_at_m_s"], serde_json::json!([90.0, 100.0]));
        assert_eq!(v["footings"]["motions"], 12);
    }
}
