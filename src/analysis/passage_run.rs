//! `analysis passage`: per speed, the deck response at the points (displacement, acceleration;
//! with unevenness the total and the quasi-static part of a smooth-track run, Fig. 11), the
//! contact force of every axle, the vehicle's wheel, bogie and body (Fig. 10), their one-third
//! octave band spectra, and the load transmitted at midspan by the train at its level against
//! the moving force model (Fig. 9); on the soil the same passage (Fig. 13). It returns a
//! [`PassageResult`] and writes nothing (`output::report` renders it). The helpers it shares with
//! the sweep (`sweep.rs`), the eurocode check and the beam are here too: the train and the
//! refinements of an error estimate.

use crate::case::{Case, PassageOptions, SoilSetting, SolverChoice, VehicleModel};
use crate::excitation::unevenness::Profile;
use crate::signal::octave::third_octave;
use crate::train::Train;

use super::AnalysisError;
use super::modal::{Assembled, DampingFit, ModalSolution};
use super::passage::{Passage, Prepared, SoilModel, Solver, transmitted_load};
use super::receptance::SoilSize;
use super::results::{
    ContactLaw, ErrorPart, FootingReduction, GroundMotion, GroundTrace, OctaveBands, PassageRecord, PassageResult,
    PassageSoil, PassageSpeed, PeakError,
};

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

/// What the passages at every speed share: the prepared paths (fixed base, on the soil, the
/// reduced check on the soil), the unevenness, the moving-force comparison and the transmitted
/// load's section.
struct Passages<'p, 'a> {
    prepared: &'p Prepared<'a>,
    on_soil: Option<&'p Prepared<'a>>,
    reduced_on_soil: Option<&'p Prepared<'a>>,
    profile: Option<&'p Profile>,
    comparison: Option<&'p (
        crate::interaction::vehicle::Vehicle,
        crate::interaction::vehicle::VehicleStepper,
    )>,
    /// The axles' distances behind the first, m; the model x of midspan, m; the sleeper spacing,
    /// m (the transmitted load's hat function).
    offsets: Vec<f64>,
    midspan: f64,
    sleeper: f64,
    /// The ground receivers, the highest frequency the soil's mesh resolves (Hz), and the mesh's
    /// x and y ranges in the receivers' axes (m).
    receivers: &'p [crate::case::Receiver],
    ground_resolved_hz: f64,
    ground_mesh: [[f64; 2]; 2],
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
) -> Result<PassageResult, AnalysisError> {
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
    let on_soil = match (&soil_model, &case.soil) {
        (Some(a_soil), Some(block)) => Some(prepare_on_soil(a_soil, block, modes, fit, &train, options, cache, log)?),
        _ => None,
    };
    let passages = Passages {
        prepared: &prepared,
        on_soil: on_soil.as_ref().map(|s| &s.0),
        reduced_on_soil: on_soil.as_ref().and_then(|s| s.1.as_ref()),
        profile: profile.as_ref(),
        comparison: comparison.as_ref(),
        offsets: prepared.vehicle.axles.iter().map(|x| x.offset).collect(),
        midspan: a.bridge.model_x(a.bridge.span / 2.0),
        sleeper: case.track.sleeper.spacing,
        receivers: &options.receivers,
        ground_mesh: on_soil.as_ref().map_or([[0.0; 2]; 2], |s| s.3),
        ground_resolved_hz: case.soil.as_ref().map_or(f64::NAN, |soil| {
            crate::case::derived::rayleigh_speed(soil.cs, soil.cp)
                / (super::plan::ELEMENTS_PER_WAVELENGTH * soil.element_size)
        }),
    };
    let mut results = Vec::new();
    // The governing speed: the largest band-limited acceleration at the first point.
    let mut governing: Option<(f64, f64)> = None;
    for &v in speeds {
        let r = passage_at(&passages, v, log)?;
        if let Some(first) = r.run.peaks.first()
            && governing.is_none_or(|g| first.acceleration_filtered > g.1)
        {
            governing = Some((v, first.acceleration_filtered));
        }
        results.push(r);
    }
    // The numerical error of the governing passage (fixed base): it runs again at dt/2 and, on
    // the modal path, with the modal cutoff lowered by a third (`eurocode::Refinement`).
    let mut governing_error = None;
    if let Some((v, value)) = governing {
        let make = |o: &PassageOptions| prepared.refined(a, modes, fit, &train, o, Solver::of(o));
        governing_error = Some(governing_error_of(
            v,
            value,
            prepared.cutoff,
            profile.as_ref(),
            options,
            &make,
            log,
        )?);
    }
    let static_loads = prepared.vehicle.axles.iter().map(|x| x.static_load);
    Ok(PassageResult {
        label: label.to_string(),
        train: train.name.clone(),
        model: format!("{:?}", options.model),
        contact: match options.contact {
            crate::case::Contact::Hertz => ContactLaw::Hertz,
            crate::case::Contact::Linear => ContactLaw::Linear,
        },
        solver: prepared.solver_name(),
        dt_s: options.dt,
        points: prepared.points.iter().map(|p| p.name.clone()).collect(),
        recorded: prepared.recorded.iter().map(|(n, _)| n.clone()).collect(),
        unevenness: profile.is_some(),
        layout_lengths_m: train.layout_lengths(),
        static_axle_load_min_n: static_loads.clone().fold(f64::MAX, f64::min),
        static_axle_load_max_n: static_loads.fold(0.0, f64::max),
        acceleration_band_hz: prepared.cutoff,
        first_axle_start_m: prepared.start - a.bridge.overhang,
        soil: on_soil.as_ref().map(|s| s.2.clone()),
        speeds: results,
        governing_error,
    })
}

/// The paths on the soil (`prepare_on_soil`): the full or modal one, the reduced check, the
/// soil's sizes, and the mesh's x and y ranges in the receivers' axes (m).
type SoilPaths<'a> = (Prepared<'a>, Option<Prepared<'a>>, PassageSoil, [[f64; 2]; 2]);

/// The passage's paths on the soil: the full path marches the boundary elements; the modal path
/// runs on the soil reduced to the footings. The full path also runs the reduced one beside it,
/// as a check the user sees on the case's own soil (the step response does not touch the soil's
/// state). Returns the path the options ask for, the check, and the soil's sizes.
#[allow(clippy::too_many_arguments)]
fn prepare_on_soil<'a>(
    a_soil: &'a Assembled,
    block: &crate::case::Soil,
    modes: &ModalSolution,
    fit: &DampingFit,
    train: &Train,
    options: &PassageOptions,
    cache: &mut crate::foundation::soil::SoilCache,
    log: &mut dyn FnMut(&str),
) -> Result<SoilPaths<'a>, AnalysisError> {
    log("passage: the boundary elements of the soil (assembled once per case, shared by its analyses)");
    let mut coupling =
        crate::foundation::soil::couple_cached(cache, &a_soil.bridge, &a_soil.system.dofs, block, options.dt)?;
    let receivers: Vec<[f64; 2]> = options
        .receivers
        .iter()
        .map(|r| [a_soil.bridge.model_x(r.x), r.y])
        .collect();
    coupling.set_receivers(&receivers)?;
    let lines = |l: &[f64]| [l[0], l[l.len() - 1]];
    let overhang = a_soil.bridge.model_x(0.0);
    let [x0, x1] = lines(&coupling.mesh.x_lines);
    let mesh_box = [[x0 - overhang, x1 - overhang], lines(&coupling.mesh.y_lines)];
    let boundary_elements = SoilSize {
        elements: coupling.mesh.elements.len(),
        nodes: coupling.mesh.nodes.len(),
        beta: coupling.beta,
        lags: coupling.interface.lag_count(),
        lag_bytes: coupling.lag_bytes(),
    };
    let dt_s = coupling.dt;
    let solver = Solver::of(options);
    log("passage: the soil's response to the footings' rigid motions");
    let response = cache.footing_response(&mut coupling, &a_soil.bridge.foundations, &a_soil.system.dofs, &|_| {});
    let (response, reduction) = match (solver, response) {
        (_, Ok(r)) => {
            let ready = FootingReduction::Ready {
                steps: r.length(),
                settled: r.settled,
            };
            (Some(r), ready)
        }
        (Solver::Full, Err(e)) => (None, FootingReduction::Unavailable(e.to_string())),
        (_, Err(e)) => return Err(e.into()),
    };
    let (soil, reduced) = match (solver, response) {
        (Solver::Full, r) => (SoilModel::BoundaryElements(coupling), r),
        (_, r) => (SoilModel::Footings(r.expect("refused above")), None),
    };
    let reduced_on_soil = match reduced {
        Some(r) => Some(Prepared::new_on_soil(
            a_soil,
            modes,
            fit,
            train,
            options,
            SoilModel::Footings(r),
            Solver::Modal {
                cutoff: options.modal_cutoff,
            },
        )?),
        None => None,
    };
    let on_soil = Prepared::new_on_soil(a_soil, modes, fit, train, options, soil, solver)?;
    let info = PassageSoil {
        boundary_elements,
        dt_s,
        fixed_base_too: options.soil == SoilSetting::On,
        reduction,
        check_solver: reduced_on_soil.as_ref().map(|p| p.solver_name()),
    };
    Ok((on_soil, reduced_on_soil, info, mesh_box))
}

/// A passage's record at its points, `dt` its time step (s).
fn record(p: &Passage, dt: f64) -> PassageRecord {
    let h = &p.history;
    PassageRecord {
        dt_s: dt,
        time_s: h.time.clone(),
        uz_m: h.outputs.iter().map(|o| o[0].clone()).collect(),
        az_m_s2: h.outputs.iter().map(|o| o[2].clone()).collect(),
        peaks: p.peaks.clone(),
    }
}

/// The smallest and largest of the axle forces, N (f64::MAX and f64::MIN without any).
fn force_range(axle_forces: &[Vec<f64>]) -> (f64, f64) {
    axle_forces
        .iter()
        .flatten()
        .fold((f64::MAX, f64::MIN), |(lo, hi), &f| (lo.min(f), hi.max(f)))
}

/// The passages at speed `v`: smooth, with unevenness, as moving forces, on the soil and its
/// reduced check, and what is computed from them (the transmitted load, the one-third octave
/// bands).
fn passage_at(s: &Passages<'_, '_>, v: f64, log: &mut dyn FnMut(&str)) -> Result<PassageSpeed, AnalysisError> {
    let prepared = s.prepared;
    log(&format!("passage: {v} m/s, {} steps", prepared.steps(v)));
    let smooth = prepared.run(v, None)?;
    let total = match s.profile {
        Some(p) => Some(prepared.run(v, Some(p))?),
        None => None,
    };
    let main = total.as_ref().unwrap_or(&smooth);
    let h = &main.history;
    let dt = prepared.dt;
    // The unevenness under the first axle.
    let under: Vec<f64> = h
        .time
        .iter()
        .map(|t| s.profile.map_or(0.0, |p| p.at(prepared.start + v * t)))
        .collect();
    // One-third octave bands.
    let [lo, hi] = OCTAVE_RANGE;
    let octave = |x: &[f64]| third_octave(x, dt, lo, hi);
    let deck = octave(&h.outputs[0][2]);
    let quasi = total.as_ref().map(|_| octave(&smooth.history.outputs[0][2]));
    let load = transmitted_load(main, prepared.start, &s.offsets, s.midspan, s.sleeper);
    let load_bands = octave(&load);
    let force_run = match s.comparison {
        Some((veh, st)) => Some(prepared.run_vehicle(veh, st, &[], v, None)?),
        None => None,
    };
    let force_load = force_run
        .as_ref()
        .map(|r| transmitted_load(r, prepared.start, &s.offsets, s.midspan, s.sleeper));
    let octave_bands = OctaveBands {
        centre_hz: deck.bands.iter().map(|b| b.centre).collect(),
        deck_az_m_s2: deck.rms,
        quasi_static_az_m_s2: quasi.map(|q| q.rms),
        load_midspan_n: load_bands.rms,
        load_moving_force_n: force_load.as_ref().map(|f| octave(f).rms),
        vehicle_m: prepared
            .recorded
            .iter()
            .zip(&h.vehicle)
            .map(|(_, x)| octave(x).rms)
            .collect(),
        unevenness_axle_1_m: s.profile.map(|_| octave(&under).rms),
    };
    // On the soil (paper Fig. 13): the same passage, and the reduced path's check beside the
    // boundary elements.
    let soil_run = match s.on_soil {
        Some(p) => {
            log(&format!("passage: {v} m/s on the soil, {} steps", p.steps(v)));
            Some(p.run(v, s.profile)?)
        }
        None => None,
    };
    let reduced_run = match (s.reduced_on_soil, &soil_run) {
        (Some(p), Some(_)) => Some(p.run(v, s.profile)?),
        _ => None,
    };
    let (axle_force_min_n, axle_force_max_n) = force_range(&h.axle_forces);
    Ok(PassageSpeed {
        speed_m_s: v,
        run: record(main, dt),
        quasi_static: total.as_ref().map(|_| record(&smooth, dt)),
        axle_forces_n: h.axle_forces.clone(),
        axle_force_min_n,
        axle_force_max_n,
        vehicle: h.vehicle.clone(),
        unevenness_axle_1_m: under,
        load_midspan_n: load,
        load_moving_force_n: force_load,
        octave: octave_bands,
        lost_contact_steps: h.lost_steps,
        first_loss_s: h.first_loss,
        ground: soil_run
            .as_ref()
            .zip(s.on_soil)
            .filter(|_| !s.receivers.is_empty())
            .map(|(r, p)| ground_motion(r, s.receivers, p.dt, s.ground_resolved_hz, s.ground_mesh)),
        soil: soil_run.as_ref().zip(s.on_soil).map(|(r, p)| record(r, p.dt)),
        soil_reduced_peaks: reduced_run.map(|r| r.peaks),
    })
}

/// The ground receivers' motion in the passage on the soil `run` (time step `dt`, s): their
/// displacements, velocities by central differences, peaks, and the one-third octave bands of
/// the velocity that the record resolves (a band at least 1/T wide, T the record's length) and
/// whose upper edge the soil's mesh resolves (`resolved_hz`).
fn ground_motion(
    run: &Passage,
    receivers: &[crate::case::Receiver],
    dt: f64,
    resolved_hz: f64,
    mesh: [[f64; 2]; 2],
) -> GroundMotion {
    let [lo, hi] = OCTAVE_RANGE;
    let bands = crate::signal::octave::bands(lo, hi);
    let kept = bands.iter().take_while(|b| b.upper <= resolved_hz).count();
    // From the first band the record resolves on: every band from it holds a DFT bin (its width
    // 0.23·f_c is at least the record's resolution 1/T).
    let record = run.history.ground.first().map_or(0, |h| h[0].len()) as f64 * dt;
    let first = bands[..kept]
        .iter()
        .position(|b| (b.upper - b.lower) * record >= 1.0)
        .unwrap_or(kept);
    let traces = receivers
        .iter()
        .zip(&run.history.ground)
        .map(|(r, h)| {
            let displacement: Vec<[f64; 3]> = (0..h[0].len()).map(|n| [h[0][n], h[1][n], h[2][n]]).collect();
            let velocity = crate::bem::ground::velocities(&displacement, dt);
            let peak = |k: usize| velocity.iter().fold(0.0f64, |m, v| m.max(v[k].abs()));
            let octave = |k: usize| {
                let v: Vec<f64> = velocity.iter().map(|v| v[k]).collect();
                third_octave(&v, dt, lo, hi).rms[first..kept].to_vec()
            };
            GroundTrace {
                name: r.name.clone(),
                x_m: r.x,
                y_m: r.y,
                peak_velocity_m_s: [peak(0), peak(1), peak(2)],
                edge_margin_m: (r.x - mesh[0][0])
                    .min(mesh[0][1] - r.x)
                    .min(r.y - mesh[1][0])
                    .min(mesh[1][1] - r.y),
                octave_velocity_m_s: [octave(0), octave(1), octave(2)],
                displacement_m: displacement,
                velocity_m_s: velocity,
            }
        })
        .collect();
    GroundMotion {
        centre_hz: bands[first..kept].iter().map(|b| b.centre).collect(),
        resolved_hz,
        receivers: traces,
    }
}

/// The error of a value computed at dt from the value at dt/2, for a scheme of order 2: the
/// difference times 2²/(2² − 1) (Richardson).
pub(super) const RICHARDSON_2: f64 = 4.0 / 3.0;

/// The name of the refinement to dt/2 of the step `dt`, s: "dt/2 = 0.5 ms (Richardson, order 2)".
pub(super) fn halved_step(dt: f64) -> String {
    format!("dt/2 = {} (Richardson, order 2)", super::plan::seconds_text(dt / 2.0))
}

/// The refinements of an error estimate (`eurocode::Refinement`): (what, the factor of the
/// difference, the options to prepare the structure path with): dt/2, with Richardson's 4/3 for
/// a scheme of order 2; on the reduced path the modal cutoff lowered by a third (not below the
/// band `band`, Hz), whose difference bounds the truncation.
pub(super) fn refinements(options: &PassageOptions, band: f64) -> Vec<(String, f64, PassageOptions)> {
    let mut out = vec![(
        halved_step(options.dt),
        RICHARDSON_2,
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
/// with the modal cutoff lowered by a third (the difference, a bound: `eurocode::Refinement`),
/// with the seconds it took.
pub(super) fn governing_error_of<'a>(
    v: f64,
    value: f64,
    band: f64,
    profile: Option<&Profile>,
    options: &PassageOptions,
    make: &dyn Fn(&PassageOptions) -> Result<Prepared<'a>, AnalysisError>,
    log: &mut dyn FnMut(&str),
) -> Result<PeakError, AnalysisError> {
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
        parts.push(ErrorPart {
            refinement: name,
            error_m_s2: factor * (value - refined_value).abs(),
        });
    }
    Ok(PeakError {
        speed_m_s: v,
        max_az_band_m_s2: value,
        error_m_s2: parts.iter().map(|p| p.error_m_s2).sum(),
        parts,
        seconds: started.elapsed().as_secs_f64(),
    })
}
