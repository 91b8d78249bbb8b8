//! The plan of a 3D deck case: its rules at check time, the deck's own band at run time, and
//! the model's size estimated before it is built.

use super::*;
use crate::case::TrainSpec;

/// Plans a 3D deck case at check time (the band's lower bound), replacing inadmissible defaults.
pub fn plan_deck(case: &mut Case, spans: &Spans, limits: &Limits) -> Plan {
    let mut plan = Plan::default();
    if let Some(r) = thin_abutment(case) {
        plan.refusals.push(r);
        return plan;
    }
    let (nodes, dofs) = model_size(case);
    if !(nodes <= MAX_NODES) {
        plan.refusals.push(match oversized_abutment(case) {
            Some((key, value)) => Refusal::budget(
                Place::Block("bridge.abutment"),
                Some(key),
                format!(
                    "the mesh would have about {nodes:.3e} nodes, more than the {MAX_NODES:.0e} this machine can \
                     factorise: the abutments' `{key}` is {}, more than {OVERSIZED:.0} times its default",
                    crate::dsl::units::format_si(value, crate::dsl::units::Dim::LENGTH)
                ),
                "abutment too large",
                format!("check the value and its unit (the abutments' default `{key}` is about {:.0} m)", default_of(key)),
            ),
            None => Refusal::budget(
                Place::Block("bridge.mesh"),
                Some(mesh_driver(case)),
                format!(
                    "the mesh would have about {nodes:.3e} nodes, more than the {MAX_NODES:.0e} this machine can factorise"
                ),
                "mesh too fine",
                "coarsen the mesh: larger `element_size` and `across`, fewer layers".into(),
            ),
        });
        return plan;
    }
    let model_memory = dofs * MEMORY_PER_ESTIMATED_DOF;
    soil_rules(case, spans, limits, &mut plan);
    ground_receivers(case, &mut plan);
    let deck = DeckSize {
        dofs,
        model_memory,
        element: case.bridge.mesh.element_size.min(case.track.sleeper.spacing),
        length: case.bridge.span + 2.0 * case.track.approach,
    };
    let train = case.train.clone();
    for (index, analysis) in case.analyses.iter_mut().enumerate() {
        match analysis {
            Analysis::Modes { label, count, .. } => plan_modes(&mut plan, index, label, *count, &deck, limits),
            Analysis::Receptance { .. } => plan_receptance(&mut plan, index, analysis, &deck, spans),
            _ => plan_passages(&mut plan, index, analysis, &deck, train.as_ref(), spans, limits),
        }
    }
    soil_storage(case, limits, &mut plan);
    plan
}

/// The model's size as estimated before it is built, and what the passages' step depends on.
struct DeckSize {
    /// Degrees of freedom, estimated.
    dofs: f64,
    /// Bytes the assembled and factorised model needs.
    model_memory: f64,
    /// The shortest element along the track (a rail element or a sleeper bay), m.
    element: f64,
    /// The length a train crosses, deck and approaches, m.
    length: f64,
}

/// A `modes` analysis: its memory and its count against the model's degrees of freedom.
fn plan_modes(plan: &mut Plan, index: usize, label: &str, count: usize, deck: &DeckSize, limits: &Limits) {
    let DeckSize { dofs, model_memory, .. } = *deck;
    // Subspace iteration on 2p vectors, a few blocks of them.
    let memory = model_memory + 6.0 * 8.0 * dofs * 2.0 * (count as f64);
    if memory > limits.max_memory {
        plan.refusals.push(Refusal::budget(
            Place::Analysis(index),
            Some("count"),
            format!(
                "{count} modes of a model of up to about {dofs:.0} DOFs need about {}, more than --max-memory ({})",
                bytes_text(memory),
                bytes_text(limits.max_memory)
            ),
            "too many modes",
            "ask for fewer modes (the lowest dozens are what the analyses use), or raise --max-memory".into(),
        ));
    } else if (count as f64) > dofs {
        plan.refusals.push(Refusal::budget(
            Place::Analysis(index),
            Some("count"),
            format!("{count} modes are more than the model's degrees of freedom (at most about {dofs:.0})"),
            "more modes than DOFs",
            "ask for fewer modes".into(),
        ));
    }
    plan.estimates.push(Estimate {
        label: label.to_string(),
        passages: 0,
        steps: 0.0,
        longest: 0.0,
        memory,
        passage_memory: 0.0,
        seconds: 0.0,
        soil: false,
        soil_counted: false,
    });
}

/// A `receptance` analysis: its step against the pulse and the band, its duration against the
/// pulse, and its number of steps. Called on a receptance analysis only.
fn plan_receptance(plan: &mut Plan, index: usize, analysis: &mut Analysis, deck: &DeckSize, spans: &Spans) {
    let Analysis::Receptance {
        label,
        pulse,
        duration,
        dt,
        soil,
        ..
    } = analysis
    else {
        return;
    };
    let DeckSize { dofs, model_memory, .. } = *deck;
    let block = spans.analysis(index);
    let dt_given = block.is_some_and(|b| b.given("dt"));
    let mut admissible = 1.0 / (STEPS_PER_PERIOD * LOWEST_BAND);
    let whole = (*pulse / *dt - (*pulse / *dt).round()).abs() < 1e-6;
    let pulse_steps = if whole { STEPS_PER_PULSE } else { STEPS_PER_UNEVEN_PULSE };
    let reason_pulse = *pulse / pulse_steps < admissible;
    admissible = admissible.min(*pulse / pulse_steps);
    if *dt > admissible * (1.0 + 1e-9) {
        let reason = if reason_pulse {
            format!(
                "the pulse of {} needs at least {pulse_steps:.0} steps{}",
                seconds_text(*pulse),
                if whole {
                    ""
                } else {
                    " when it is not a whole number of steps"
                }
            )
        } else {
            format!("the band up to at least {LOWEST_BAND} Hz needs {STEPS_PER_PERIOD:.0} steps a period")
        };
        if dt_given {
            plan.refusals
                .push(Refusal::coarse_step(index, *dt, admissible, &reason));
        } else {
            let new = round_down(admissible);
            // A whole number of steps in the pulse if it can be.
            let k = (*pulse / new).ceil();
            let new = *pulse / k;
            plan.defaults
                .push(format!("{label}: dt = {} ({reason})", seconds_text(new)));
            *dt = new;
        }
    }
    if *duration < *pulse + 10.0 * *dt {
        plan.refusals.push(Refusal::resolution(
            Place::Analysis(index),
            "duration",
            format!(
                "duration = {} leaves no free vibration after the pulse of {}: the frequency and damping \
                             are identified from it",
                seconds_text(*duration),
                seconds_text(*pulse)
            ),
            "too short",
            format!(
                "write `duration = {}` or more (1 s by default)",
                seconds_text(*pulse + 10.0 * *dt)
            ),
        ));
    }
    let steps = *duration / *dt;
    if steps > MAX_PASSAGE_STEPS {
        plan.refusals.push(Refusal::budget(
                        Place::Analysis(index),
                        Some("duration"),
                        format!(
                            "{steps:.3e} time steps (duration {} / dt {}) are more than the {MAX_PASSAGE_STEPS:.0e} a history may have",
                            seconds_text(*duration),
                            seconds_text(*dt)
                        ),
                        "too many steps",
                        "shorten `duration` or lengthen `dt`".into(),
                    ));
    }
    plan.estimates.push(Estimate {
        label: label.clone(),
        passages: 1,
        steps,
        longest: steps,
        memory: model_memory + steps * 8.0 * 8.0,
        passage_memory: steps * 8.0 * 8.0,
        seconds: steps * DECK_FULL_STEP * dofs / DECK_REFERENCE_DOFS,
        soil: *soil != crate::case::SoilSetting::Off,
        soil_counted: false,
    });
}

/// A `passage`, `sweep` or `eurocode` analysis: its step and modal cutoff against the rules of
/// a passage over the deck.
fn plan_passages(
    plan: &mut Plan,
    index: usize,
    analysis: &mut Analysis,
    deck: &DeckSize,
    train: Option<&TrainSpec>,
    spans: &Spans,
    limits: &Limits,
) {
    let DeckSize {
        dofs,
        model_memory,
        element,
        length,
    } = *deck;
    let Some(mut s) = stepping(index, analysis, train, plan, spans) else {
        return;
    };
    let model = Model {
        band: LOWEST_BAND,
        band_known: false,
        element: Some(element),
        length,
        memory: model_memory,
        element_word: "rail element or sleeper bay",
        step_seconds: match s.solver {
            SolverChoice::Modal => DECK_MODAL_STEP,
            SolverChoice::Full => DECK_FULL_STEP * dofs / DECK_REFERENCE_DOFS,
        },
    };
    if let Some(cutoff) = modal_cutoff_of(analysis)
        && cutoff < LOWEST_BAND
    {
        let what = format!("the band the acceleration is counted in (at least {LOWEST_BAND} Hz)");
        plan.refusals
            .push(Refusal::cutoff_below(index, cutoff, LOWEST_BAND, &what));
    }
    if let Some(dt) = resolve_stepping(&mut s, &model, plan, limits) {
        set_dt(analysis, dt);
    }
}

/// The rules the deck's own band sets once its modes are known (`run`): the step and the modal
/// cutoff against f_c (Hz). Defaults are refined as at check time; refusals are returned.
pub fn plan_deck_band(case: &mut Case, spans: &Spans, band: f64) -> Plan {
    let mut plan = Plan::default();
    let admissible = 1.0 / (STEPS_PER_PERIOD * band);
    for (index, analysis) in case.analyses.iter_mut().enumerate() {
        let given = spans.analysis(index).is_some_and(|b| b.given("dt"));
        let label = analysis.label().to_string();
        let (dt, cutoff) = match analysis {
            Analysis::Receptance { dt, .. } => (dt, None),
            Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => {
                let cutoff = (options.solver == SolverChoice::Modal).then_some(options.modal_cutoff);
                (&mut options.dt, cutoff)
            }
            Analysis::Eurocode(c) => {
                let cutoff = (c.solver == SolverChoice::Modal).then_some(c.modal_cutoff);
                (&mut c.dt, cutoff)
            }
            Analysis::Modes { .. } => continue,
        };
        if let Some(cutoff) = cutoff
            && cutoff < band
        {
            let what = format!("this bridge's band max(30 Hz, 1.5 f1, f3) = {band:.1} Hz");
            plan.refusals.push(Refusal::cutoff_below(index, cutoff, band, &what));
        }
        if *dt > admissible * (1.0 + 1e-9) {
            let reason = format!(
                "this bridge's band max(30 Hz, 1.5 f1, f3) = {band:.1} Hz needs {STEPS_PER_PERIOD:.0} steps a period"
            );
            if given {
                plan.refusals
                    .push(Refusal::coarse_step(index, *dt, admissible, &reason));
            } else {
                let new = round_down(admissible);
                plan.defaults
                    .push(format!("{label}: dt = {} ({reason})", seconds_text(new)));
                *dt = new;
            }
        }
    }
    plan
}

/// The modal cutoff of an analysis on the deck's reduced path (Hz), None on the full path.
pub(super) fn modal_cutoff_of(a: &Analysis) -> Option<f64> {
    let (solver, cutoff) = match a {
        Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => (options.solver, options.modal_cutoff),
        Analysis::Eurocode(c) => (c.solver, c.modal_cutoff),
        _ => return None,
    };
    (solver == SolverChoice::Modal).then_some(cutoff)
}

pub(super) fn set_dt(a: &mut Analysis, dt: f64) {
    match a {
        Analysis::Passage { options, .. } | Analysis::Sweep { options, .. } => options.dt = dt,
        Analysis::Eurocode(c) => c.dt = dt,
        Analysis::Receptance { dt: d, .. } => *d = dt,
        Analysis::Modes { .. } => {}
    }
}

/// Nodes and DOFs of the 3D model, estimated from its mesh before it is built (an upper bound
/// of the structured grid: lines along at the element size and at every sleeper, lines across
/// at the division and at every beam face, the layers of slab, beams and ballast).
pub fn model_size(case: &Case) -> (f64, f64) {
    let b = &case.bridge;
    let t = &case.track;
    let m = &b.mesh;
    let length = b.span + 2.0 * (b.overhang + t.approach);
    // Lines along: the element size and the sleepers' positions (which mostly coincide).
    let along = length / m.element_size.min(t.sleeper.spacing) + 4.0;
    let slab_across = b.slab.width / m.across + 2.0 * b.beams.count as f64 + 4.0;
    let beam_across = 4.0 * b.beams.count as f64;
    let ballast_across = t.ballast.width / m.across + 4.0;
    let deck = along
        * (slab_across * (m.slab_layers as f64 + 1.0)
            + beam_across * m.beam_layers as f64
            + ballast_across * m.ballast_layers as f64
            + 4.0);
    let nodes = deck + abutment_nodes(case);
    (nodes, 3.0 * nodes)
}

/// Nodes of the two abutments, at most (`bridge::model::add_abutment`): the footing's box and
/// the wall's. Along the footing its 5 breakpoints (ends, wall faces, bearing line), across the
/// width its edges and the bearings' lines, up the footing and the wall, each gap divided to
/// `abutment_size`: n gaps of total L hold at most L/h + n + 1 lines.
fn abutment_nodes(case: &Case) -> f64 {
    let b = &case.bridge;
    let (a, h) = (&b.abutment, b.mesh.abutment_size);
    let bearing_lines = b.beams.count as f64 * (b.beams.width / b.mesh.across + 2.0);
    let y = a.width / h + bearing_lines + 2.0;
    let footing = (a.footing_length / h + 5.0) * y * (a.footing_thickness / h + 2.0);
    let wall = (a.wall_thickness / h + 3.0) * y * (a.wall_height / h + 1.0);
    2.0 * (footing + wall)
}

/// The most an abutment's hexahedron may be longer than it is thick. The stiffness of an element
/// r times longer than thick spans about r² in its entries, and the factorisation of the model
/// loses about log10(r²) of its 16 digits: 4 at r = 100, which leaves the modes and the passages
/// their accuracy; a part thinner than that is a slip of value or unit (a 1e-9 m wall).
pub const MAX_ABUTMENT_ASPECT: f64 = 100.0;

/// An abutment part thinner than `abutment_size / MAX_ABUTMENT_ASPECT`, refused at its key: the
/// wall's height and thickness (the wall is meshed in two halves about the bearing line) and the
/// footing's thickness. Their elements are `abutment_size` long in plan.
fn thin_abutment(case: &Case) -> Option<Refusal> {
    let (a, h) = (&case.bridge.abutment, case.bridge.mesh.abutment_size);
    let parts = [
        ("wall_height", a.wall_height, a.wall_height, "high"),
        ("wall_thickness", a.wall_thickness / 2.0, a.wall_thickness, "thick"),
        ("footing_thickness", a.footing_thickness, a.footing_thickness, "thick"),
    ];
    let (key, thinnest, value, what) = parts.into_iter().find(|p| h / p.1 > MAX_ABUTMENT_ASPECT)?;
    let si = |x: f64| crate::dsl::units::format_si(x, crate::dsl::units::Dim::LENGTH);
    Some(Refusal::resolution(
        Place::Block("bridge.abutment"),
        key,
        format!(
            "the abutments' `{key}` is {}: their elements would be {} long and {} {what}, {:.0} times longer than \
             {what}, past the {MAX_ABUTMENT_ASPECT:.0} at which the hexahedra and the model's factorisation stay accurate",
            si(value),
            si(h),
            si(thinnest),
            h / thinnest
        ),
        "too thin for its elements",
        format!(
            "check the value and its unit (the default is {} m); or make `abutment_size` {} or less",
            default_of(key),
            si(MAX_ABUTMENT_ASPECT * thinnest)
        ),
    ))
}

/// An abutment dimension more than this many times its default makes a model too large: the
/// dimension, not the mesh, is then what the refusal points at.
const OVERSIZED: f64 = 10.0;

/// The abutment dimension furthest beyond its default, when it is more than `OVERSIZED` times it.
fn oversized_abutment(case: &Case) -> Option<(&'static str, f64)> {
    let a = &case.bridge.abutment;
    [
        ("footing_length", a.footing_length),
        ("footing_thickness", a.footing_thickness),
        ("wall_height", a.wall_height),
        ("wall_thickness", a.wall_thickness),
    ]
    .into_iter()
    .filter(|(k, v)| *v > OVERSIZED * default_of(k))
    .max_by(|x, y| (x.1 / default_of(x.0)).total_cmp(&(y.1 / default_of(y.0))))
}

/// The schema's default of an abutment length key, m.
fn default_of(key: &str) -> f64 {
    crate::case::schema::ABUTMENT
        .fields
        .iter()
        .find(|f| f.key == key)
        .and_then(|f| match f.default {
            crate::case::schema::Fallback::Si(v) => Some(v),
            _ => None,
        })
        .unwrap_or(f64::NAN)
}

/// The mesh key that makes the model largest.
fn mesh_driver(case: &Case) -> &'static str {
    let (nodes, _) = model_size(case);
    if abutment_nodes(case) > 0.5 * nodes {
        return "abutment_size";
    }
    let m = &case.bridge.mesh;
    let layers = [
        (m.slab_layers, "slab_layers"),
        (m.beam_layers, "beam_layers"),
        (m.ballast_layers, "ballast_layers"),
    ];
    let (n, key) = layers
        .iter()
        .max_by_key(|(n, _)| *n)
        .copied()
        .unwrap_or((0, "slab_layers"));
    if n > 64 {
        key
    } else if case.bridge.span / m.element_size > case.bridge.slab.width / m.across {
        "element_size"
    } else {
        "across"
    }
}
