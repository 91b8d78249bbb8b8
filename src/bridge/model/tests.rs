use super::*;
use crate::case::SleeperModel;
use crate::fem::model::Dofs;

/// Every variant reads as a sentence; a too wide ballast keeps the widths as data and the
/// message of before.
#[test]
fn build_errors_read_as_sentences() {
    let errors = [
        BuildError::BallastWiderThanSlab {
            ballast_width: 4.5,
            slab_width: 4.0,
        },
        BuildError::SleepersLongerThanBallast {
            sleeper_length: 2.6,
            ballast_width: 2.4,
        },
        BuildError::RailsOffSleepers {
            rail_spacing: 1.5,
            sleeper_length: 1.4,
        },
        BuildError::FootingShorterThanWall {
            footing_length: 1.0,
            wall_thickness: 1.2,
        },
        BuildError::AbutmentsNarrowerThanBearings {
            abutment_width: 3.0,
            bearings_apart: 3.5,
        },
        BuildError::BallastMissesSlab,
        BuildError::SleeperOffGrid,
        BuildError::RailOffGrid,
    ];
    for e in &errors {
        crate::error_text::assert_sentence(&e.to_string(), &format!("{e:?}"));
    }
    assert_eq!(
        errors[0].to_string(),
        "the ballast (4.5 m wide) is wider than the slab (4 m): it must rest on the deck"
    );
    let mut case = paper();
    case.track.ballast.width = case.bridge.slab.width + 1.0;
    assert_eq!(
        build(&case, Parts::default()).err(),
        Some(BuildError::BallastWiderThanSlab {
            ballast_width: case.track.ballast.width,
            slab_width: case.bridge.slab.width,
        })
    );
}

fn paper() -> Case {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper-12m.hst")).unwrap();
    crate::case::load(&text).unwrap().case
}

/// The footprints the plan computes from the dimensions are those of the built footings,
/// on every bundled 3D case that has abutments.
#[test]
fn footprints_without_building_are_the_built_ones() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/cases");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        let Ok(crate::case::Loaded::Deck(r)) = crate::case::load_any(&text) else {
            continue;
        };
        let built = build(&r.case, Parts::default()).unwrap();
        let of_built: Vec<_> = built.foundations.iter().map(Foundation::footprint).collect();
        assert_eq!(footprints(&r.case.bridge), of_built, "{}", path.display());
        seen += 1;
    }
    assert!(seen >= 2, "{seen} bundled 3D cases");
}

#[test]
fn paper_model_mass_by_part_matches_the_hand_calculation() {
    let case = paper();
    let bm = build(&case, Parts::default()).unwrap();
    let dofs = Dofs::new(&bm.model).unwrap();
    eprintln!(
        "nodes {} solids {} beams {} springs {} dofs {}",
        bm.model.nodes.len(),
        bm.model.solids.len(),
        bm.model.beams.len(),
        bm.model.springs.len(),
        dofs.len()
    );
    let hand = hand_mass(&case, Parts::default());
    let fe = bm.element_mass();
    assert_eq!(hand.len(), fe.len());
    for ((p, h), (q, m)) in hand.iter().zip(&fe) {
        eprintln!("{p:?} hand {h} fe {m}");
        assert_eq!(p, q);
        assert!((h - m).abs() < 1e-9 * h, "{p:?}: hand {h} kg, elements {m} kg");
    }
    assert_eq!(bm.sleepers.len(), 69);
    assert!(bm.rail_midspan().is_some());
}

#[test]
fn beam_sleepers_weigh_the_same_and_are_softer() {
    use crate::fem::sparse::{SparseFactor, assemble_sparse};
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cases/small-bridge.hst")).unwrap();
    let mut case = crate::case::load(&text).unwrap().case;
    // The static rail deflection under a point load at midspan, rigid then beam sleepers.
    let mut deflection = Vec::new();
    for model in [SleeperModel::Rigid, SleeperModel::Beam] {
        case.track.sleeper.model = model;
        let bm = build(&case, Parts::default()).unwrap();
        let hand = hand_mass(&case, Parts::default());
        for ((_, h), (_, m)) in hand.iter().zip(bm.element_mass()) {
            assert!((h - m).abs() < 1e-9 * h);
        }
        let sys = assemble_sparse(&bm.model).unwrap();
        let [left, _] = bm.rail_midspan().unwrap();
        let d = sys.dofs.index((left, 2)).unwrap().unwrap();
        let mut f = faer::Col::<f64>::zeros(sys.dofs.len());
        f[d] = -1e5;
        SparseFactor::new(&sys.k).unwrap().solve_col_in_place(&mut f);
        deflection.push(-f[d]);
    }
    // A flexible sleeper under one loaded rail bends, so the rail goes down further.
    assert!(deflection[1] > deflection[0], "{deflection:?}");
    assert!(deflection[0] > 0.0);
}
