//! Checks of the bridge and track model (paper §4.1, issue 5): its mass against the hand
//! calculation, the deck against beam theory (first frequency and static deflection), mesh
//! convergence, and the receptance's identified first mode against the modal solution.

use faer::Col;

use super::reference::{TimoshenkoBeam, eccentric_support_factor};
use super::{Check, Measure, NotRun, Settings, Step, check, group};
use crate::analysis::modal::{assemble_case, convergence, damping_fit, refined, solve_until_deck_mode};
use crate::analysis::receptance;
use crate::bridge::deck::{Deck, add_deck};
use crate::bridge::model::{Parts, build, hand_mass};
use crate::case::derived::deck_section;
use crate::case::{Case, Point, Surface};
use crate::fem::model::Model;
use crate::fem::modes::SubspaceSettings;
use crate::fem::sparse::{SparseFactor, assemble_sparse, lowest_modes_sparse};
use crate::output::svg::{Plot, Series};

/// The paper's case (bundled with the crate).
pub fn paper_case() -> Case {
    let text = include_str!("../../cases/paper-12m.hst");
    match crate::case::load(text) {
        Ok(r) => r.case,
        Err(_) => panic!("cases/paper-12m.hst must be valid"),
    }
}

pub fn checks(settings: Settings) -> Vec<Check> {
    let case = paper_case();
    let mut out = Vec::new();
    let mass_ids: Vec<String> = hand_mass(&case, Parts::default())
        .iter()
        .map(|(part, _)| mass_id(part.name()))
        .collect();
    group(&mut out, &mass_ids, |out| mass(&case, out));
    group(&mut out, DECK, |out| deck_against_beam(&case, settings, out));
    group(&mut out, &[CONVERGENCE], |out| mesh_convergence(&case, settings, out));
    group(&mut out, RECEPTANCE, |out| {
        receptance_identification(&case, settings, out)
    });
    out
}

/// The id of the mass check of a part of the model.
fn mass_id(part: &str) -> String {
    format!("bridge.mass_{}", part.replace(' ', "_"))
}

fn mass(case: &Case, out: &mut Vec<Check>) -> Result<(), NotRun> {
    let parts = Parts::default();
    let bm = build(case, parts).step("building the paper's model")?;
    let fe = bm.element_mass();
    for (part, hand) in hand_mass(case, parts) {
        let computed = fe.iter().find(|(p, _)| *p == part).map_or(0.0, |(_, m)| *m);
        out.push(check(
            &mass_id(part.name()),
            &format!("mass of the {} of the paper's model from its consistent element mass matrices", part.name()),
            "hand calculation from the case's dimensions and densities (ballast: ρ·width·height·length plus the sleepers' masses)",
            computed,
            hand,
            "kg",
            Measure::Relative,
            1e-9,
            "the elements tile the parts exactly, so only summation round-off (~1e-13) separates the two",
        ));
    }
    Ok(())
}

/// The deck alone on rigid supports under the beams' bottom lines at the bearing lines: vertical
/// and lateral restraint at both, longitudinal at the first (a pinned and a sliding end).
fn deck_on_rigid_supports(case: &Case) -> (Model, Deck) {
    let mut model = Model::default();
    let deck = add_deck(&mut model, &case.bridge);
    for (n, &line) in deck.bearing_lines.iter().enumerate() {
        for (_, cols) in &deck.beam_columns {
            for j in cols.clone() {
                if let Some(node) = deck.node(line, j, 0) {
                    model.fix(node, 2);
                    model.fix(node, 1);
                    if n == 0 {
                        model.fix(node, 0);
                    }
                }
            }
        }
    }
    (model, deck)
}

const DECK: &[&str] = &["bridge.deck_first_bending", "bridge.deck_static_deflection"];

fn deck_against_beam(case: &Case, settings: Settings, out: &mut Vec<Check>) -> Result<(), NotRun> {
    let mut case = case.clone();
    case.bridge.overhang = 0.0;
    if !settings.quick {
        case = refined(&case, 2.0);
    }
    let b = &case.bridge;
    let (model, deck) = deck_on_rigid_supports(&case);
    let sys = assemble_sparse(&model).step("the deck's assembly")?;
    let sec = deck_section(
        b.slab.width,
        b.slab.thickness,
        b.beams.count,
        b.beams.width,
        b.beams.depth,
    );
    let e = b.slab.material.e;
    let g = e / (2.0 * (1.0 + b.slab.material.nu));
    let rho = b.slab.material.rho;
    // Shear is carried by the webs over the whole depth (the usual T-beam approximation).
    let shear_area = b.beams.count as f64 * b.beams.width * (b.slab.thickness + b.beams.depth);
    let omega_t = TimoshenkoBeam {
        span: b.span,
        young: e,
        shear_modulus: g,
        density: rho,
        area: sec.area,
        second_moment: sec.second_moment,
        shear_area,
    }
    .omega(1);
    let eccentricity = b.slab.thickness + b.beams.depth - sec.centroid_from_top;
    let f_ref = omega_t * eccentric_support_factor(b.span, eccentricity) / (2.0 * std::f64::consts::PI);
    match lowest_modes_sparse(&sys.k, &sys.m, 4, SubspaceSettings::default()) {
        Err(e) => out.push(super::failed(
            "bridge.deck_first_bending",
            "deck modes",
            &format!("the deck's modes failed: {e}"),
        )),
        Ok((modes, _)) => out.push(check(
            "bridge.deck_first_bending",
            "first bending frequency of the 3D deck (slab and beams of hexahedra) on rigid supports under the beams",
            "Timoshenko simply supported beam of the composite section (shear area of the webs over the full depth), \
             with the Rayleigh-quotient correction 1/√(1 + 2π²e²/L²) for supports e below the neutral axis with one end \
             sliding (Timoshenko 1955 §5.12; references.md §3)",
            modes.frequencies()[0],
            f_ref,
            "Hz",
            Measure::Relative,
            0.015,
            "the beam model leaves out shear lag in the 6.95 m slab over a 12 m span, distortion of the cross-section \
             and the 3D stress state at the supports; the T-section's shear coefficient is an approximation (±20 % on κ \
             moves the reference by ±0.4 %); the mesh error is below 0.5 % (bridge.mesh_convergence_f1)",
        )),
    }

    // Static deflection under a uniform pressure on the slab's top.
    let pressure = 10e3;
    let top = deck.z.len() - 1;
    let mut f = Col::<f64>::zeros(sys.dofs.len());
    for i in 0..deck.x.len() - 1 {
        for j in 0..deck.y.len() - 1 {
            let area = (deck.x[i + 1] - deck.x[i]) * (deck.y[j + 1] - deck.y[j]);
            for (a, c) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                if let Some(node) = deck.node(i + a, j + c, top)
                    && let Ok(Some(d)) = sys.dofs.index((node, 2))
                {
                    f[d] -= pressure * area / 4.0;
                }
            }
        }
    }
    let factor = SparseFactor::new(&sys.k).step("the factor of the deck's K")?;
    factor.solve_col_in_place(&mut f);
    let mid = deck
        .x
        .iter()
        .position(|x| (x - b.span / 2.0).abs() < 1e-9)
        .step("finding a cross-section of the deck's mesh at midspan")?;
    let mut sum = 0.0;
    let mut count = 0.0;
    for (_, cols) in &deck.beam_columns {
        for j in cols.clone() {
            if let Some(node) = deck.node(mid, j, 0)
                && let Ok(Some(d)) = sys.dofs.index((node, 2))
            {
                sum += f[d];
                count += 1.0;
            }
        }
    }
    let w = -sum / count;
    let q = pressure * b.slab.width;
    let w_ref =
        5.0 * q * b.span.powi(4) / (384.0 * e * sec.second_moment) + q * b.span.powi(2) / (8.0 * g * shear_area);
    out.push(check(
        "bridge.deck_static_deflection",
        "midspan deflection of the beams' bottoms of the 3D deck under a uniform 10 kPa on the slab",
        "beam formula 5qL⁴/(384EI) + qL²/(8GA_w) for the composite section (bending plus shear of the webs)",
        w,
        w_ref,
        "m",
        Measure::Relative,
        0.03,
        "as for the first frequency, plus the local flexibility where the supports' reactions enter the beams' \
         bottoms, which a beam model does not have",
    ));
    Ok(())
}

const CONVERGENCE: &str = "bridge.mesh_convergence_f1";

fn mesh_convergence(case: &Case, settings: Settings, out: &mut Vec<Check>) -> Result<(), NotRun> {
    // The deck on its bearings on the abutments, without the track (quick), or the whole model.
    let parts = Parts {
        track: !settings.quick,
        abutments: true,
        soil: false,
    };
    let mut case = case.clone();
    case.track.approach = 3.0;
    let factors: &[f64] = if settings.quick {
        &[0.5, 1.0, 2.0]
    } else {
        &[0.5, 1.0, 1.5]
    };
    let levels = convergence(&case, parts, factors).step("the mesh convergence study")?;
    let [.., medium, fine] = levels.as_slice() else {
        return Err(NotRun(format!(
            "the mesh convergence study has {} levels, not 3",
            levels.len()
        )));
    };
    let mut plot = Plot::new(
        "Mesh convergence of the deck's modes: change from the finest mesh",
        "degrees of freedom",
        "|f − f_finest| / f_finest (%)",
    );
    plot.x_log = true;
    let dofs: Vec<f64> = levels.iter().map(|l| l.counts.dofs as f64).collect();
    let modes = levels
        .iter()
        .map(|l| l.deck_frequencies.len())
        .min()
        .unwrap_or(0)
        .min(4);
    for m in 0..modes {
        let finest = fine.deck_frequencies[m];
        plot.series.push(Series::line(
            format!("deck mode {} ({finest:.2} Hz on the finest)", m + 1),
            dofs.clone(),
            levels
                .iter()
                .map(|l| 100.0 * (l.deck_frequencies[m] - finest).abs() / finest)
                .collect(),
        ));
    }
    plot.hlines.push((1.0, "the criterion for f1: 1 %".into()));
    out.push(check(
        CONVERGENCE,
        &format!(
            "first deck mode at the two finest of three meshes (refinement ×{} and ×{}: {} and {} DOFs)",
            medium.refine, fine.refine, medium.counts.dofs, fine.counts.dofs
        ),
        &format!(
            "the finest mesh (a second discretisation); f1 at the three levels: {}",
            levels
                .iter()
                .map(|l| format!(
                    "×{}: {:.4} Hz ({} DOFs)",
                    l.refine, l.deck_frequencies[0], l.counts.dofs
                ))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        medium.deck_frequencies[0],
        fine.deck_frequencies[0],
        "Hz",
        Measure::Relative,
        0.01,
        "issue 5's convergence criterion: the default mesh is converged when halving the elements moves f1 by < 1 %",
    ).with_plot(plot));
    Ok(())
}

const RECEPTANCE: &[&str] = &["bridge.receptance_frequency", "bridge.receptance_damping"];

fn receptance_identification(case: &Case, settings: Settings, out: &mut Vec<Check>) -> Result<(), NotRun> {
    let mut case = case.clone();
    if settings.quick {
        case.track.approach = 3.0;
        case.bridge.mesh.across = 0.7;
        case.bridge.mesh.abutment_size = 1.0;
        case.bridge.mesh.ballast_layers = 1;
    }
    let a = assemble_case(&case, Parts::default()).step("the model's assembly")?;
    let modes = solve_until_deck_mode(&a, 12, case.bridge.damping.modes[1], 48).step("the modes")?;
    let fit = damping_fit(&case.bridge, &modes).step("the damping fit")?;
    let point = Point {
        name: "deck.midspan".into(),
        x: case.bridge.span / 2.0,
        y: 0.0,
        surface: Surface::Deck,
    };
    let r = receptance::modal_reference(&a, &modes, &fit)
        .and_then(|reference| receptance::run(&a, &reference, &fit, -1.0, 0.045, 1.5, 1e-3, &[point], None))
        .step("the receptance")?;
    out.push(check(
        "bridge.receptance_frequency",
        "first frequency identified from the free decay of the deck's midspan after the paper's impulse (Newmark, dt = 1 ms)",
        "the first deck mode of the eigen solution (a second method: time integration and signal fitting against the \
         eigenproblem)",
        r.identified.decay_frequency.unwrap_or(f64::NAN),
        r.reference.frequency,
        "Hz",
        Measure::Relative,
        0.01,
        "Newmark's period error (ωΔt)²/12 ≈ 3e-4 at 9 Hz; the fit of 10-15 filtered peaks; the low-pass filter's \
         phase is zero",
    ));
    out.push(check(
        "bridge.receptance_damping",
        "damping ratio of the first mode identified from the logarithmic decrement of the free decay",
        "φ₁ᵀCφ₁/(2ω₁) with C = α0 M + α1 K plus the bearings' and pads' dashpots (first-order modal damping)",
        r.identified.decay_zeta.unwrap_or(f64::NAN),
        r.reference.modal_zeta,
        "",
        Measure::Relative,
        0.1,
        "the dashpots make the damping non-proportional, so the first-order value is approximate; the filtered \
         record holds some of the other symmetric modes",
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A model that does not build fails every mass check, each with the build error, instead of
    /// dropping them.
    #[test]
    fn a_model_that_does_not_build_fails_its_checks_with_the_reason() {
        let mut case = paper_case();
        case.track.ballast.width = case.bridge.slab.width + 1.0;
        let ids: Vec<String> = hand_mass(&case, Parts::default())
            .iter()
            .map(|(part, _)| mass_id(part.name()))
            .collect();
        assert!(ids.len() >= 2, "{ids:?}");
        let mut out = Vec::new();
        group(&mut out, &ids, |out| mass(&case, out));
        assert_eq!(out.iter().map(|c| c.id.clone()).collect::<Vec<_>>(), ids);
        for c in &out {
            assert!(!c.passed && c.computed.is_nan(), "{c:?}");
            let why = c.not_run.as_deref().unwrap_or("");
            assert!(
                why.starts_with("building the paper's model failed: the ballast") && c.reference.contains(why),
                "{c:?}"
            );
        }
    }
}
