//! `analysis passage` and `analysis sweep`: the train over the track and bridge at given speeds
//! (paper Sections 4.2-4.3), on the full (reference) path or the modal (reduced) path.
//!
//! [`Prepared`] holds everything the passages of one model share (the structure's factor or modes
//! and its rail columns, the train and its factor), so a sweep builds it once and runs the speeds
//! in parallel; a passage's result does not depend on the number of threads.
//!
//! **Peaks.** The deck acceleration is reported raw and low-pass filtered at the EN 1990 A2
//! (A2.4.4.2.1) band: frequencies up to max(30 Hz, 1.5 f1, f3), f1 and f3 the first and third deck
//! modes, by a zero-phase Butterworth of order 8 (module `signal::filter`). The limit is checked
//! on the filtered value.

use rayon::prelude::*;

use crate::case::{Contact, PassageOptions, Point, VehicleModel};
use crate::excitation::unevenness::Profile;
use crate::fem::modes::SubspaceSettings;
use crate::fem::sparse::{lowest_modes_sparse, rayleigh_sparse};
use crate::interaction::contact::Law;
use crate::interaction::passage::{self, History, Rails, Setup};
use crate::interaction::structure::{FullStructure, ModalStructure, Structure};
use crate::interaction::vehicle::{Coordinate, Vehicle, VehicleStepper};
use crate::signal::filter::lowpass_zero_phase;
use crate::train::Train;

use super::AnalysisError;
use super::modal::{Assembled, DampingFit, ModalSolution};
use super::soil::SoilCoupling;

/// Which structure path a passage runs on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solver {
    /// Physical coordinates (the reference).
    Full,
    /// Modes up to `cutoff` Hz plus the rails' residual flexibility.
    Modal { cutoff: f64 },
}

impl Solver {
    /// The path a case's options ask for (`solver`, `modal_cutoff`).
    pub fn of(options: &PassageOptions) -> Solver {
        match options.solver {
            crate::case::SolverChoice::Full => Solver::Full,
            crate::case::SolverChoice::Modal => Solver::Modal {
                cutoff: options.modal_cutoff,
            },
        }
    }
}

// One per analysis: the size difference of the variants does not matter.
#[allow(clippy::large_enum_variant)]
enum Path<'a> {
    Full(Box<FullStructure<'a>>),
    Modal(ModalStructure),
}

/// What the passages of one model share.
pub struct Prepared<'a> {
    path: Path<'a>,
    pub rails: Rails,
    pub vehicle: Vehicle,
    pub stepper: VehicleStepper,
    pub points: Vec<Point>,
    pub dt: f64,
    /// Model x where the first axle starts, and where the deck ends, m.
    pub start: f64,
    pub deck_end: f64,
    /// Axle span of the train, m.
    pub train_length: f64,
    pub free_vibration: f64,
    /// The contact law of the passages (the Hertz law's coefficients from the static loads).
    pub law: Law,
    /// Vehicle coordinates recorded, with names.
    pub recorded: Vec<(String, usize)>,
    /// The EN 1990 A2 band's upper frequency, Hz.
    pub cutoff: f64,
    /// Modes kept on the modal path and the highest of them, Hz.
    pub modal: Option<(usize, f64)>,
}

/// One passage's result.
#[derive(Clone, Debug)]
pub struct Passage {
    pub speed: f64,
    pub history: History,
    /// Per point: max |a| raw and filtered (m/s²), max |u| (m).
    pub peaks: Vec<Peaks>,
}

/// Peak values at one output point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Peaks {
    pub acceleration: f64,
    pub acceleration_filtered: f64,
    pub displacement: f64,
}

/// The EN 1990 A2.4.4.2.1 band: max(30 Hz, 1.5 f1, f3).
pub fn acceleration_cutoff(modes: &ModalSolution) -> f64 {
    let f = |n: usize| modes.deck_mode(n).map_or(0.0, |i| modes.frequencies[i]);
    30.0f64.max(1.5 * f(1)).max(f(3))
}

impl<'a> Prepared<'a> {
    /// Prepares passages of `train` at the level of `options` on the assembled fixed-base model.
    pub fn new(
        a: &'a Assembled,
        modes: &ModalSolution,
        fit: &DampingFit,
        train: &Train,
        options: &PassageOptions,
        solver: Solver,
    ) -> Result<Prepared<'a>, AnalysisError> {
        Self::build(a, modes, fit, train, options, solver, None)
    }

    /// Prepares passages on the soil: `a` is the model with free footing bases, `soil` its soil
    /// (for the analysis step; the passages run at its coupled step), `modes` and `fit` the
    /// fixed-base ones that set the structural damping. The full path only; passages run one
    /// at a time (the soil's history is one).
    pub fn new_on_soil(
        a: &'a Assembled,
        modes: &ModalSolution,
        fit: &DampingFit,
        train: &Train,
        options: &PassageOptions,
        soil: SoilCoupling,
    ) -> Result<Prepared<'a>, AnalysisError> {
        Self::build(a, modes, fit, train, options, Solver::Full, Some(soil))
    }

    fn build(
        a: &'a Assembled,
        modes: &ModalSolution,
        fit: &DampingFit,
        train: &Train,
        options: &PassageOptions,
        solver: Solver,
        soil: Option<SoilCoupling>,
    ) -> Result<Prepared<'a>, AnalysisError> {
        let mut options = options.clone();
        if let Some(s) = &soil {
            options.dt = s.dt;
        }
        let options = &options;
        let bm = &a.bridge;
        let sys = &a.system;
        if bm.rails[0].is_empty() {
            return Err(AnalysisError(
                "a passage needs the track: the model has no rails".into(),
            ));
        }
        let vehicle = Vehicle::new(train, options.model).ok_or_else(|| {
            AnalysisError(format!(
                "the train `{}` is a row of point forces: it has no masses or suspensions, so only `model = force` can run it",
                train.name
            ))
        })?;
        let stepper = VehicleStepper::new(&vehicle, options.dt, Default::default())
            .ok_or_else(|| AnalysisError("the train's effective matrix is not positive definite".into()))?;
        let mut rails = Rails::new(&bm.model, &sys.dofs, &bm.rails).map_err(|e| AnalysisError(format!("{e:?}")))?;
        let mut outputs = Vec::new();
        for p in &options.points {
            let node = bm
                .locate(p)
                .ok_or_else(|| AnalysisError(format!("the point `{}` is not on the model", p.name)))?;
            let dof = sys
                .dofs
                .index((node, 2))
                .ok()
                .flatten()
                .ok_or_else(|| AnalysisError(format!("the point `{}` does not move vertically", p.name)))?;
            outputs.push(dof);
        }
        let c = rayleigh_sparse(&fit.rayleigh(), &sys.m, &sys.k, &sys.c);
        let rail_dofs = rails.dofs().to_vec();
        let (path, modal) = match solver {
            Solver::Full => {
                let soil = soil.map(|mut s| {
                    let statics = s.static_stiffness();
                    let step = s.stiffness.clone();
                    (
                        step,
                        statics,
                        Box::new(s) as Box<dyn crate::interaction::structure::Foundation>,
                    )
                });
                (
                    Path::Full(Box::new(
                        FullStructure::with_soil(&sys.k, &sys.m, c, options.dt, rail_dofs, outputs, soil)
                            .map_err(|e| AnalysisError(format!("{e:?}")))?,
                    )),
                    None,
                )
            }
            Solver::Modal { cutoff } => {
                let (shapes, omega) = modes_below(a, modes, cutoff)?;
                let m = ModalStructure::new(&sys.k, &c, shapes.as_ref(), &omega, options.dt, rail_dofs, outputs)
                    .map_err(|e| AnalysisError(format!("{e:?}")))?;
                let info = (m.modes, m.highest);
                (Path::Modal(m), Some(info))
            }
        };
        match &path {
            Path::Full(s) => rails.set_end_flexibility(s.as_ref()),
            Path::Modal(s) => rails.set_end_flexibility(s),
        }
        let recorded = recorded_coordinates(&vehicle);
        let start = rails.joins.0;
        Ok(Prepared {
            path,
            rails,
            stepper,
            points: options.points.clone(),
            dt: options.dt,
            start,
            deck_end: bm.deck.x.last().copied().unwrap_or(bm.span),
            train_length: train.axle_span(),
            free_vibration: options.free_vibration,
            law: contact_law(options, &vehicle),
            recorded,
            cutoff: acceleration_cutoff(modes),
            modal,
            vehicle,
        })
    }

    /// Steps of a passage at `speed`: until the last axle has left the deck, then the free
    /// vibration.
    pub fn steps(&self, speed: f64) -> usize {
        let t = (self.deck_end - self.start + self.train_length) / speed + self.free_vibration;
        (t / self.dt).ceil() as usize
    }

    /// Runs one passage.
    pub fn run(&self, speed: f64, unevenness: Option<&Profile>) -> Result<Passage, AnalysisError> {
        let record: Vec<usize> = self.recorded.iter().map(|r| r.1).collect();
        self.run_vehicle(&self.vehicle, &self.stepper, &record, speed, unevenness)
    }

    /// The same train at another vehicle level, for a comparison (the structure is shared).
    pub fn other_level(&self, train: &Train, model: VehicleModel) -> Option<(Vehicle, VehicleStepper)> {
        let vehicle = Vehicle::new(train, model)?;
        let stepper = VehicleStepper::new(&vehicle, self.dt, Default::default())?;
        Some((vehicle, stepper))
    }

    /// Runs one passage of another vehicle (from [`Prepared::other_level`]) recording `record`.
    pub fn run_vehicle(
        &self,
        vehicle: &Vehicle,
        stepper: &VehicleStepper,
        record: &[usize],
        speed: f64,
        unevenness: Option<&Profile>,
    ) -> Result<Passage, AnalysisError> {
        self.run_with(vehicle, stepper, record, speed, self.steps(speed), unevenness)
    }

    /// The first `steps` steps of a passage of the case's train.
    pub fn run_steps(&self, speed: f64, steps: usize, unevenness: Option<&Profile>) -> Result<Passage, AnalysisError> {
        let record: Vec<usize> = self.recorded.iter().map(|r| r.1).collect();
        self.run_with(&self.vehicle, &self.stepper, &record, speed, steps, unevenness)
    }

    fn run_with(
        &self,
        vehicle: &Vehicle,
        stepper: &VehicleStepper,
        record: &[usize],
        speed: f64,
        steps: usize,
        unevenness: Option<&Profile>,
    ) -> Result<Passage, AnalysisError> {
        let setup = Setup {
            speed,
            start: self.start,
            dt: self.dt,
            steps,
            law: self.law.clone(),
            unevenness: if vehicle.is_coupled() { unevenness } else { None },
            record: record.to_vec(),
            energy: false,
        };
        let history = match &self.path {
            Path::Full(s) => passage::run(s.as_ref(), &self.rails, vehicle, stepper, &setup),
            Path::Modal(s) => passage::run(s, &self.rails, vehicle, stepper, &setup),
        }
        .map_err(|e| AnalysisError(format!("{e:?}")))?;
        let peaks = history
            .outputs
            .iter()
            .map(|[u, _, acc]| {
                let filtered = lowpass_zero_phase(acc, self.dt, self.cutoff, 8);
                Peaks {
                    acceleration: max_abs(acc),
                    acceleration_filtered: max_abs(&filtered),
                    displacement: max_abs(u),
                }
            })
            .collect();
        Ok(Passage { speed, history, peaks })
    }

    /// Runs passages at every speed, in parallel; the results are in the order of `speeds`.
    pub fn sweep(
        &self,
        speeds: &[f64],
        unevenness: Option<&Profile>,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<Vec<Passage>, AnalysisError> {
        let done = std::sync::atomic::AtomicUsize::new(0);
        if self.is_on_soil() {
            return speeds
                .iter()
                .map(|&v| {
                    let r = self.run(v, unevenness);
                    progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
                    r
                })
                .collect();
        }
        speeds
            .par_iter()
            .map(|&v| {
                let r = self.run(v, unevenness);
                progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
                r
            })
            .collect()
    }

    /// Whether the passages stand on the soil.
    pub fn is_on_soil(&self) -> bool {
        matches!(&self.path, Path::Full(s) if s.on_soil())
    }

    /// The structure path's name.
    pub fn solver_name(&self) -> String {
        match (&self.path, self.modal) {
            (Path::Full(s), _) if s.on_soil() => format!("full on the soil ({} DOFs)", s.dofs()),
            (Path::Full(s), _) => format!("full ({} DOFs)", s.dofs()),
            (Path::Modal(_), Some((n, f))) => format!("modal ({n} modes up to {f:.1} Hz + residual flexibility)"),
            _ => "modal".into(),
        }
    }

    /// Number of rail DOFs.
    pub fn rail_dofs(&self) -> usize {
        match &self.path {
            Path::Full(s) => s.rail_dofs().len(),
            Path::Modal(s) => s.rail_dofs().len(),
        }
    }
}

/// The options of a case's first `analysis sweep` (`sweep`) or `analysis passage`.
pub fn case_options(case: &crate::case::Case, sweep: bool) -> Option<PassageOptions> {
    case.analyses.iter().find_map(|x| match x {
        crate::case::Analysis::Sweep { options, .. } if sweep => Some(options.clone()),
        crate::case::Analysis::Passage { options, .. } if !sweep => Some(options.clone()),
        _ => None,
    })
}

/// The fixed-base model of a case with the modes and Rayleigh damping passages need (the
/// lowest 12 modes, more until the damping's second deck mode is among them).
pub fn modal_setup(case: &crate::case::Case) -> Result<(Assembled, ModalSolution, DampingFit), AnalysisError> {
    let a = super::modal::assemble_case(case, crate::bridge::model::Parts::default())?;
    let modes = super::modal::solve_until_deck_mode(&a, 12, case.bridge.damping.modes[1], 96)?;
    let fit = super::modal::damping_fit(&case.bridge, &modes)?;
    Ok((a, modes, fit))
}

/// The load passing a fixed section at model x `x`: Σ_a F_a(t) h(x_a(t) − x), h the hat function
/// of half-width `half_width` (one sleeper spacing: the axle loads passing one sleeper bay), with
/// the axles at `offsets` behind the first, which was at `start` at t = 0.
pub fn transmitted_load(p: &Passage, start: f64, offsets: &[f64], x: f64, half_width: f64) -> Vec<f64> {
    let h = &p.history;
    (0..h.time.len())
        .map(|n| {
            let front = start + p.speed * h.time[n];
            offsets
                .iter()
                .zip(&h.axle_forces)
                .map(|(o, f)| {
                    let xi = (front - o - x).abs();
                    if xi < half_width {
                        f[n] * (1.0 - xi / half_width)
                    } else {
                        0.0
                    }
                })
                .sum()
        })
        .collect()
}

/// The contact law the options ask for: linear, or Hertz with its tangent k_H at each wheel's
/// static load.
fn contact_law(options: &PassageOptions, vehicle: &Vehicle) -> Law {
    let k = options.contact_stiffness;
    match options.contact {
        Contact::Linear => Law::Linear { k },
        Contact::Hertz => {
            let loads: Vec<f64> = vehicle.axles.iter().flat_map(|a| [a.static_load / 2.0; 2]).collect();
            Law::hertz_tangent_at(k, &loads)
        }
    }
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The recorded vehicle coordinates: for the front bogie, its front wheelset, its bounce and the
/// body above it (the first car's front end); the wheel of the first axle for the mass model.
fn recorded_coordinates(vehicle: &Vehicle) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    let find = |c: Coordinate| vehicle.coordinates.iter().position(|&x| x == c);
    if let Some(i) = find(Coordinate::Wheelset(0)) {
        out.push(("wheel_1".to_string(), i));
    }
    if vehicle.model == VehicleModel::Multibody {
        if let Some(i) = find(Coordinate::BogieBounce(0)) {
            out.push(("bogie_1".to_string(), i));
        }
        if let Some(i) = find(Coordinate::Body(0)) {
            out.push(("body_1".to_string(), i));
        }
    }
    out
}

/// The modes of the fixed-base model up to `cutoff` Hz (solved anew if the case's solution stops
/// below it).
fn modes_below(a: &Assembled, modes: &ModalSolution, cutoff: f64) -> Result<(faer::Mat<f64>, Vec<f64>), AnalysisError> {
    let take = |shapes: faer::MatRef<'_, f64>, omega: &[f64]| {
        let n = omega
            .iter()
            .take_while(|w| **w / std::f64::consts::TAU <= cutoff)
            .count();
        (shapes.subcols(0, n).to_owned(), omega[..n].to_vec())
    };
    if modes.frequencies.last().is_some_and(|f| *f > cutoff) {
        return Ok(take(modes.shapes.as_ref(), &modes.omega));
    }
    let mut count = (2 * modes.frequencies.len()).max(32);
    loop {
        let (m, _) = lowest_modes_sparse(&a.system.k, &a.system.m, count, SubspaceSettings::default())
            .map_err(|e| AnalysisError(format!("the eigen solver failed: {e:?}")))?;
        let top = m.omega.last().copied().unwrap_or(0.0) / std::f64::consts::TAU;
        if top > cutoff || count >= a.system.dofs.len() {
            return Ok(take(m.shapes.as_ref(), &m.omega));
        }
        count *= 2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> crate::case::Case {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper-12m.hst")).unwrap();
        crate::case::load(&text).unwrap().case
    }

    fn small() -> crate::case::Case {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cases/small-bridge.hst")).unwrap();
        crate::case::load(&text).unwrap().case
    }

    /// A sweep gives the same numbers, bit for bit, on one thread and on two.
    #[test]
    fn sweep_is_the_same_on_one_and_two_threads() {
        let case = small();
        let (a, modes, fit) = modal_setup(&case).unwrap();
        let train = crate::train::build(case.train.as_ref().unwrap()).unwrap();
        let mut options = case_options(&case, true).unwrap();
        options.free_vibration = 0.1;
        let p = Prepared::new(&a, &modes, &fit, &train, &options, Solver::Modal { cutoff: 60.0 }).unwrap();
        let profile = Profile::new(case.unevenness.as_ref().unwrap());
        let speeds = [70.0, 85.0, 100.0, 115.0];
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| p.sweep(&speeds, Some(&profile), &|_| {}).unwrap())
        };
        let (one, two) = (on(1), on(2));
        for (x, y) in one.iter().zip(&two) {
            assert_eq!(x.speed, y.speed);
            assert_eq!(x.peaks, y.peaks);
            assert_eq!(x.history.axle_forces, y.history.axle_forces);
        }
        // And the speeds differ from each other (the comparison is not vacuous).
        assert!(one[0].peaks[0].acceleration_filtered != one[1].peaks[0].acceleration_filtered);
    }

    /// A report run on the paper case (not a check): the modal path against the full path.
    /// HST_SPEEDS="80,87.9", HST_CUTOFFS="100,150", HST_MODEL=force|mass|multibody, HST_UNEVEN=1.
    #[test]
    #[ignore]
    fn explore() {
        let case = paper();
        let t0 = std::time::Instant::now();
        let (a, modes, fit) = modal_setup(&case).unwrap();
        let train = crate::train::build(case.train.as_ref().unwrap()).unwrap();
        let mut options = case_options(&case, false).unwrap();
        let env = |k: &str, d: &str| std::env::var(k).unwrap_or(d.into());
        options.model = match env("HST_MODEL", "multibody").as_str() {
            "force" => VehicleModel::Force,
            "mass" => VehicleModel::Mass,
            _ => VehicleModel::Multibody,
        };
        let list = |s: String| -> Vec<f64> { s.split(',').map(|x| x.trim().parse().unwrap()).collect() };
        let speeds = list(env("HST_SPEEDS", "80"));
        let cutoffs = list(env("HST_CUTOFFS", "100"));
        let profile = (env("HST_UNEVEN", "0") == "1").then(|| Profile::new(case.unevenness.as_ref().unwrap()));
        println!(
            "model {:.1} s, cutoff {:.1} Hz",
            t0.elapsed().as_secs_f64(),
            acceleration_cutoff(&modes)
        );
        let mut solvers: Vec<Solver> = cutoffs.iter().map(|&c| Solver::Modal { cutoff: c }).collect();
        solvers.push(Solver::Full);
        let mut table: Vec<(String, Vec<[f64; 4]>)> = Vec::new();
        for solver in solvers {
            let t = std::time::Instant::now();
            let p = Prepared::new(&a, &modes, &fit, &train, &options, solver).unwrap();
            let prep = t.elapsed().as_secs_f64();
            let t = std::time::Instant::now();
            let rows: Vec<[f64; 4]> = speeds
                .iter()
                .map(|&v| {
                    let r = p.run(v, profile.as_ref()).unwrap();
                    let fmax = r.history.axle_forces.iter().flatten().fold(0.0f64, |m, x| m.max(*x));
                    [
                        r.peaks[0].acceleration_filtered,
                        r.peaks[0].acceleration,
                        r.peaks[0].displacement,
                        fmax,
                    ]
                })
                .collect();
            println!(
                "{}: prepare {prep:.1} s, {:.2} s per passage",
                p.solver_name(),
                t.elapsed().as_secs_f64() / speeds.len() as f64
            );
            table.push((p.solver_name(), rows));
        }
        let reference = table.last().unwrap().1.clone();
        for (name, rows) in &table {
            for (v, (r, f)) in speeds.iter().zip(rows.iter().zip(&reference)) {
                println!(
                    "{name:<60} v {v:6.1}: a_f {:.4} ({:+.2} %)  a {:.3}  u {:.4e}  F {:.0}",
                    r[0],
                    100.0 * (r[0] / f[0] - 1.0),
                    r[1],
                    r[2],
                    r[3]
                );
            }
        }
    }
}

#[cfg(test)]
mod soil_tests {
    use super::*;

    fn small() -> crate::case::Case {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cases/small-bridge.hst")).unwrap();
        crate::case::load(&text).unwrap().case
    }

    /// A report run, not a check (ignored: it prints timings and drifts for a person to read, and
    /// takes a minute): a standing train and a passage (HST_PASSAGE=1) on the soil against the
    /// fixed base.
    #[test]
    #[ignore]
    fn soil_probe() {
        let case = small();
        let (a, modes, fit) = modal_setup(&case).unwrap();
        let a_soil = super::super::modal::assemble_case(
            &case,
            crate::bridge::model::Parts {
                soil: true,
                ..Default::default()
            },
        )
        .unwrap();
        let train = crate::train::build(case.train.as_ref().unwrap()).unwrap();
        let mut options = case_options(&case, false).unwrap();
        options.free_vibration = 0.3;
        let speed: f64 = std::env::var("HST_SPEED").map_or(80.0, |s| s.parse().unwrap());
        let t = std::time::Instant::now();
        let coupling = super::super::soil::couple(
            &a_soil.bridge,
            &a_soil.system.dofs,
            case.soil.as_ref().unwrap(),
            options.dt,
        )
        .unwrap();
        println!("soil: {:.1} s, dt {}", t.elapsed().as_secs_f64(), coupling.dt);
        let t = std::time::Instant::now();
        let p = Prepared::new_on_soil(&a_soil, &modes, &fit, &train, &options, coupling).unwrap();
        println!(
            "prepare on soil: {:.1} s ({})",
            t.elapsed().as_secs_f64(),
            p.solver_name()
        );
        let drift = |p: &Prepared, label: &str| {
            let r = p.run_steps(0.0, 1500, None).unwrap();
            let u = &r.history.outputs[0][0];
            let d = u.iter().fold(0.0f64, |m, x| m.max((x - u[0]).abs()));
            let amax = r
                .history
                .outputs
                .iter()
                .flat_map(|o| o[2].iter())
                .fold(0.0f64, |m, x| m.max(x.abs()));
            println!("{label}: max |a| standing {amax:.3e} m/s²");
            println!(
                "{label}: u0 {:.4e}, drift {:.3e}, du {:?}",
                u[0],
                d,
                [1usize, 2, 3, 5, 10, 20, 50, 100, 199, 400, 800, 1200, 1499]
                    .iter()
                    .map(|&k| u[k] - u[0])
                    .collect::<Vec<_>>()
            );
        };
        drift(&p, "soil");
        let pf = Prepared::new(&a, &modes, &fit, &train, &options, Solver::Full).unwrap();
        drift(&pf, "fixed");
        if std::env::var("HST_PASSAGE").is_ok() {
            let t = std::time::Instant::now();
            let r = p.run(speed, None).unwrap();
            println!(
                "passage on soil at {speed}: {:.1} s, {} steps, peaks {:?}",
                t.elapsed().as_secs_f64(),
                r.history.time.len(),
                r.peaks
            );
            let rf = pf.run(speed, None).unwrap();
            println!("fixed base: peaks {:?}", rf.peaks);
        }
    }
}
