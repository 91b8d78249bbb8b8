//! The train module from outside: the train written out in a case equals the library train, and
//! laws that hold for any consist (proptest): symmetric matrices, loads summing to the weight,
//! rigid motions stretching no spring.

use hst::case::{BogieType, Car, CarEnd, TrainSpec};
use hst::train::{self, dynamics, multibody::GRAVITY};
use nalgebra::DVector;
use proptest::prelude::*;

fn load_case(name: &str) -> hst::case::Case {
    let path = format!("{}/cases/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    hst::case::load(&text).unwrap_or_else(|d| panic!("{d:?}")).case
}

/// `cases/thalys-in-full.hst` writes the paper's train car by car: it must give exactly the
/// library's `paper_hst` (same axles, loads and matrices).
#[test]
fn thalys_written_in_full_is_the_library_train() {
    let case = load_case("thalys-in-full.hst");
    let custom = train::build(case.train.as_ref().unwrap()).unwrap();
    let library = train::build(&TrainSpec::Library("paper_hst".into())).unwrap();
    assert_eq!(custom.axles.len(), 26);
    for (a, b) in custom.axles.iter().zip(&library.axles) {
        assert!((a.position - b.position).abs() < 1e-12, "{a:?} {b:?}");
        assert!((a.static_load - b.static_load).abs() < 1e-6, "{a:?} {b:?}");
    }
    let (mc, ml) = (custom.multibody.unwrap(), library.multibody.unwrap());
    assert_eq!(mc.stiffness, ml.stiffness);
    assert_eq!(mc.mass, ml.mass);
    assert_eq!(mc.damping, ml.damping);
}

#[test]
fn hslm_trains_are_point_forces_with_their_annex_e_load() {
    for (i, &(_, _, _, p)) in train::library::HSLM_A.iter().enumerate() {
        let t = train::build(&TrainSpec::Library(format!("hslm_a{}", i + 1))).unwrap();
        assert!(t.multibody.is_none());
        assert!(t.axles.iter().all(|a| a.static_load == p && a.wheelset_mass == 0.0));
        assert_eq!(t.axles[0].position, 0.0);
    }
}

fn bogie(mass: f64, k1: f64, k2: f64, wheelbase: f64) -> BogieType {
    BogieType {
        name: "b".into(),
        mass,
        pitch_inertia: mass * wheelbase * wheelbase / 12.0,
        wheelset_mass: 1500.0,
        wheelbase,
        k1,
        c1: 1e4,
        k2,
        c2: 3e4,
    }
}

/// A random consist: `n` cars, each junction articulated or not.
fn consist() -> impl Strategy<Value = Vec<Car>> {
    (
        1usize..6,
        prop::collection::vec(any::<bool>(), 6),
        prop::collection::vec((10_000.0f64..60_000.0, 12.0f64..26.0), 6),
        (1000.0f64..4000.0, 0.5e6f64..3e6, 0.3e6f64..3e6, 2.0f64..3.5),
    )
        .prop_map(|(n, articulated, bodies, (mb, k1, k2, wb))| {
            let b = bogie(mb, k1, k2, wb);
            (0..n)
                .map(|i| {
                    let (mass, bogie_distance) = bodies[i];
                    let front_art = i > 0 && articulated[i - 1];
                    let rear_art = i + 1 < n && articulated[i];
                    // Articulated ends have no overhang; otherwise 3 m.
                    let length = bogie_distance + if front_art { 0.0 } else { 3.0 } + if rear_art { 0.0 } else { 3.0 };
                    Car {
                        name: format!("c{i}"),
                        mass,
                        pitch_inertia: mass * length * length / 12.0,
                        length,
                        bogie_distance,
                        front: if front_art {
                            CarEnd::Shared
                        } else {
                            CarEnd::Bogie(b.clone())
                        },
                        rear: CarEnd::Bogie(b.clone()),
                        front_overhang: None,
                    }
                })
                .collect()
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn any_consist_obeys_the_laws(cars in consist()) {
        let t = train::from_cars("random", "proptest", Vec::new(), &cars).map_err(|e| TestCaseError::fail(format!("{e:?}")))?;
        let mb = t.multibody.as_ref().unwrap();
        // Symmetric matrices.
        for a in [&mb.mass, &mb.stiffness, &mb.damping] {
            prop_assert!((a - a.transpose()).abs().max() <= 1e-12 * a.abs().max());
        }
        // Static loads carry the whole weight.
        let total: f64 = t.axles.iter().map(|a| a.static_load).sum();
        prop_assert!((total - t.total_mass() * GRAVITY).abs() <= 1e-9 * total);
        prop_assert!(t.axles.iter().all(|a| a.static_load > 0.0));
        // Rigid bounce and pitch of the whole train stretch no spring.
        let n = mb.dof_count();
        let mut q = DVector::zeros(n);
        for (k, b) in mb.layout.bogies.iter().enumerate() {
            let u = |s: f64| 0.3 + 2e-3 * s;
            q[k] = u(b.centre);
            let xb = mb.bogie_index(k);
            q[xb] = u(b.centre);
            q[xb + 1] = 2e-3;
            q[xb + 2] = u(b.centre - b.kind.wheelbase / 2.0);
            q[xb + 3] = u(b.centre + b.kind.wheelbase / 2.0);
        }
        prop_assert!((&mb.stiffness * &q).abs().max() <= 1e-12 * mb.stiffness.abs().max() * q.abs().max());
        // On a rigid track every mode has a positive frequency.
        let modes = dynamics::modes(mb, dynamics::Support::FixedWheels).unwrap();
        prop_assert!(modes[0].frequency > 0.0);
        prop_assert_eq!(modes.len(), n - t.axles.len());
    }
}
