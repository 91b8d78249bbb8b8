//! Passages on the soil: the soil starts at rest, and the reduced soil (the footings) against
//! the boundary elements.

use super::{bridge_case, reduced_against_full};
use crate::analysis::modal::{Assembled, DampingFit, ModalSolution, assemble_case};
use crate::analysis::passage::{Prepared, SoilModel, Solver};
use crate::bridge::model::Parts;
use crate::case::{PassageOptions, VehicleModel};
use crate::foundation::footings::FootingResponse;
use crate::train::{self, Train};
use crate::verify::{Check, Measure, NotRun, Settings, Step, check, failed, nan_max, recorded};

const SOIL_AT_REST: &str = "passage.soil_starts_at_rest";

/// The speeds of the reduced path against the full one on the soil.
const SOIL_SPEEDS: [&str; 2] = ["resonance", "away"];

fn soil_reduced_id(name: &str) -> String {
    format!("passage.soil_reduced_vs_full_{name}")
}

pub(super) fn soil_ids() -> Vec<String> {
    let mut ids = vec![SOIL_AT_REST.to_string()];
    ids.extend(SOIL_SPEEDS.map(soil_reduced_id));
    ids
}

/// On the soil: the static start is at rest (the soil's history filled with its static state),
/// and the deck's response to a passage against the fixed base.
pub(super) fn soil(out: &mut Vec<Check>, settings: Settings) -> Result<(), NotRun> {
    let id = SOIL_AT_REST;
    let (case, mut options) = bridge_case(settings)?;
    let block = case.soil.as_ref().step("finding the case's soil")?;
    let (_, modes, fit) = crate::analysis::passage::modal_setup(&case).step("the fixed-base modes")?;
    let parts = Parts {
        soil: true,
        ..Parts::default()
    };
    let a = assemble_case(&case, parts).step("the model's assembly on the soil")?;
    let tr = train::build(case.train.as_ref().step("finding the case's train")?).step("building the train")?;
    let mut coupling =
        crate::foundation::soil::couple(&a.bridge, &a.system.dofs, block, options.dt).step("coupling the soil")?;
    let response = FootingResponse::new(
        &mut coupling,
        &a.bridge.foundations,
        &a.system.dofs,
        Default::default(),
        &|_| {},
    );
    options.free_vibration = 0.0;
    let p = Prepared::new_on_soil(
        &a,
        &modes,
        &fit,
        &tr,
        &options,
        SoilModel::BoundaryElements(coupling),
        Solver::Full,
    )
    .step("the passage's set-up on the soil")?;
    // The train standing on the bridge's approach: nothing moves but what the start itself would
    // set going.
    let steps = 200;
    let speed = 0.0;
    // The reduced path runs whether the start at rest could be checked or not.
    recorded(out, &[id], |out| {
        let r = p
            .run_steps(speed, steps, None)
            .step("the passage standing at the start")?;
        starts_at_rest(out, id, &p, &r, steps);
        Ok(())
    });
    reduced_soil(out, &options, (&a, &modes, &fit, &tr), &p, response)
}

/// The check of the soil's static start from the passage `r` of `steps` steps at speed 0.
fn starts_at_rest(
    out: &mut Vec<Check>,
    id: &str,
    p: &Prepared<'_>,
    r: &crate::analysis::passage::Passage,
    steps: usize,
) {
    let h = &r.history;
    let n = steps.min(h.time.len());
    let mut drift = 0.0f64;
    let mut scale = 0.0f64;
    for o in &h.outputs {
        scale = nan_max(scale, o[0][0].abs());
        for k in 0..n {
            drift = nan_max(drift, (o[0][k] - o[0][0]).abs());
        }
    }
    out.push(check(
        id,
        &format!(
            "largest change of the deck's displacement at the output points over {n} steps of {} s with the paper's multibody train standing at its start on the model on the soil, from the static state",
            p.dt
        ),
        "a static state: the structure in equilibrium with K + Tᵀ S_∞ T and the soil's history filled with the marching's own static limit (bem::coupling::StaticLimit), so nothing moves",
        drift / scale,
        0.0,
        "",
        Measure::Absolute,
        1e-6,
        "relative to the static displacement: round-off of the coupled step and of the static solve; before the static solve was refined (Woodbury on the nearly singular K of free footings loses digits) this was 1.2e-4, the structure settling to the true equilibrium",
    ));
}

/// The reduced path on the soil (modes of the structure on the soil's static stiffness, the soil
/// reduced to the footings' rigid motions and convolved) against the full path on the boundary
/// elements, at and away from V_1,2, moving forces of the train's first ten axles (a short train
/// keeps the boundary elements' passages to a minute on the test case).
fn reduced_soil(
    out: &mut Vec<Check>,
    options: &PassageOptions,
    (a, modes, fit, tr): (&Assembled, &ModalSolution, &DampingFit, &Train),
    full: &Prepared<'_>,
    response: Result<FootingResponse, crate::foundation::FoundationError>,
) -> Result<(), NotRun> {
    let id = soil_reduced_id;
    let response = response.step("the soil reduced to the footings")?;
    let (length, settled, skew) = (response.length(), response.settled, response.skew);
    let modal = Prepared::new_on_soil(
        a,
        modes,
        fit,
        tr,
        options,
        SoilModel::Footings(response),
        Solver::Modal {
            cutoff: options.modal_cutoff,
        },
    )
    .step("the reduced path's set-up on the soil")?;
    let short = Train {
        name: format!("{} (first ten axles, moving forces)", tr.name),
        axles: tr.axles.iter().take(10).cloned().collect(),
        multibody: None,
        ..tr.clone()
    };
    let (vf, sf) = full
        .other_level(&short, VehicleModel::Force)
        .step("the short train's moving forces on the full path")?;
    let (vm, sm) = modal
        .other_level(&short, VehicleModel::Force)
        .step("the short train's moving forces on the reduced path")?;
    let m1 = modes.deck_mode(1).step("finding the first deck mode")?;
    let v12 = modes.frequencies[m1] * tr.characteristic_distance() / 2.0;
    for (name, v) in SOIL_SPEEDS.into_iter().zip([v12, 0.8 * v12]) {
        let steps = full.steps_for(v, short.axle_span());
        let (rf, rm) = match (
            full.run_with(&vf, &sf, &[], v, steps, None),
            modal.run_with(&vm, &sm, &[], v, steps, None),
        ) {
            (Ok(f), Ok(m)) => (f, m),
            (Err(e), _) | (_, Err(e)) => {
                out.push(failed(
                    &id(name),
                    "a passage on the soil",
                    &format!("a passage failed: {e}"),
                ));
                continue;
            }
        };
        out.push(reduced_against_full(
            &id(name),
            &format!(
                "max |a| at {} in the band up to {:.0} Hz, the first ten axles as moving forces at {v:.2} m/s ({}), on the soil: the reduced path ({}; the soil's step response over {length} steps, settled to {settled:.1e}, skew part {skew:.1e} dropped) against the full path on the boundary elements",
                options.points[0].name,
                full.cutoff,
                if name == "resonance" { "V_1,2 = f1 d / 2 of the fixed base" } else { "0.8 V_1,2" },
                modal.solver_name(),
            ),
            "the full path with the boundary elements marched in every step (the reference on the soil)",
            (&rm, &rf),
            "the issue's requirement for the reduced path (2 %); it holds three approximations, each measured on the test case with the multibody train at 80 m/s: the footings taken as rigid for the soil (0.2 %), the step response's tail (settled to 1e-3) and the modes up to the cut-off (0.2 %)",
        ));
    }
    Ok(())
}
