//! The train library: the paper's Thalys-type HST, the EN 1991-2 HSLM-A trains, and real trains
//! as axle loads (ICE2 and Talgo AV, from the Spanish IAPF-2007 Annex C).

use crate::case::{BogieType, Car, CarEnd};

/// A library train before it is built: cars for a multibody train, or axles for a point-force one.
#[derive(Clone, Debug, PartialEq)]
pub enum LibraryTrain {
    Vehicles {
        name: String,
        cars: Vec<Car>,
        assumptions: Vec<&'static str>,
        source: &'static str,
    },
    PointForces {
        name: String,
        positions: Vec<f64>,
        loads: Vec<f64>,
        source: &'static str,
    },
}

#[allow(clippy::too_many_arguments)] // Table 1 column order
fn bogie(
    name: &str,
    mass: f64,
    pitch_inertia: f64,
    wheelset_mass: f64,
    k1: f64,
    c1: f64,
    k2: f64,
    c2: f64,
) -> BogieType {
    BogieType {
        name: name.to_string(),
        mass,
        pitch_inertia,
        wheelset_mass,
        wheelbase: 3.0,
        k1,
        c1,
        k2,
        c2,
    }
}

fn car(
    name: &str,
    mass: f64,
    pitch_inertia: f64,
    length: f64,
    bogie_distance: f64,
    front: CarEnd,
    rear: CarEnd,
) -> Car {
    Car {
        name: name.to_string(),
        mass,
        pitch_inertia,
        length,
        bogie_distance,
        front,
        rear,
        front_overhang: None,
    }
}

/// The assumptions behind `paper_hst`, printed by `hst show`.
pub const PAPER_HST_ASSUMPTIONS: &[&str] = &[
    "Table 1 of the paper with the pitch inertias corrected (printed swapped): J_c = 1.15e6 (traction) and 1.48e6 kg m2 (passenger), J_b = 1.48e3 and 2.68e3 kg m2",
    "layout (Fig. 8 missing): Thalys-type, traction + 8 articulated passenger cars + traction; TGV-family car lengths 22.15 m (traction), 21.84 m (end passenger), 18.70 m (central)",
    "bogie wheelbase 3.0 m; traction-car bogies 14.0 m apart; articulated (Jacobs) bogies 18.7 m apart (the paper's d = 18.7 m)",
    "Table 1's bogie data apply to each bogie of a car type: traction cars on motor bogies, passenger cars and their articulations on trailer bogies",
    "each car body's centre of mass midway between its bogie centres; axle positions follow: first axles at 0, 3, 14, 17, 21.215, 24.215 m, last at 195.03 m",
];

/// The paper's train: 2 traction cars and 8 articulated passenger cars (13 bogies, 26 axles).
pub fn paper_hst_cars() -> Vec<Car> {
    let motor = bogie("motor", 2380.0, 1.48e3, 2048.0, 2.45e6, 20e3, 2.45e6, 40e3);
    let trailer = bogie("trailer", 3040.0, 2.68e3, 2003.0, 1.4e6, 10e3, 0.82e6, 48e3);
    let traction = || {
        car(
            "traction",
            55790.0,
            1.15e6,
            22.15,
            14.0,
            CarEnd::Bogie(motor.clone()),
            CarEnd::Bogie(motor.clone()),
        )
    };
    let passenger =
        |name: &str, length: f64, front: CarEnd, rear: CarEnd| car(name, 24000.0, 1.48e6, length, 18.7, front, rear);
    let mut cars = vec![
        traction(),
        passenger(
            "end_front",
            21.84,
            CarEnd::Bogie(trailer.clone()),
            CarEnd::Bogie(trailer.clone()),
        ),
    ];
    for _ in 0..6 {
        cars.push(passenger(
            "central",
            18.7,
            CarEnd::Shared,
            CarEnd::Bogie(trailer.clone()),
        ));
    }
    cars.push(passenger(
        "end_rear",
        21.84,
        CarEnd::Shared,
        CarEnd::Bogie(trailer.clone()),
    ));
    cars.push(traction());
    cars
}

/// EN 1991-2 Annex E HSLM-A: (N coaches, D coach length m, d bogie axle spacing m, P axle load N).
pub const HSLM_A: [(usize, f64, f64, f64); 10] = [
    (18, 18.0, 2.0, 170e3),
    (17, 19.0, 3.5, 200e3),
    (16, 20.0, 2.0, 180e3),
    (15, 21.0, 3.0, 190e3),
    (14, 22.0, 2.0, 170e3),
    (13, 23.0, 2.0, 180e3),
    (13, 24.0, 2.0, 190e3),
    (12, 25.0, 2.5, 190e3),
    (11, 26.0, 2.0, 210e3),
    (11, 27.0, 2.0, 210e3),
];

/// Axle positions of HSLM-A`number` (1 … 10) from the first axle, m (EN 1991-2 Annex E,
/// `shared/references.md` §2): power car 0, 3, 14, 17 m; the end coach's own bogie at 20.525 m
/// and 20.525 m + d; N + 1 articulated bogies centred at D + 18.7625 + (k − 1)D, axles at the
/// centre ± d/2; the rear half the mirror image of the front.
pub fn hslm_a_positions(number: usize) -> Vec<f64> {
    let (n, coach, d, _) = HSLM_A[number.clamp(1, 10) - 1];
    let mut front = vec![0.0, 3.0, 14.0, 17.0, 20.525, 20.525 + d];
    let centres: Vec<f64> = (1..=n + 1)
        .map(|k| coach + 18.7625 + (k as f64 - 1.0) * coach)
        .collect();
    let mut middle = Vec::new();
    for c in &centres {
        middle.push(c - d / 2.0);
        middle.push(c + d / 2.0);
    }
    // The mirror line: the first and last articulated bogie centres are symmetric.
    let total = centres[0] + centres[n];
    let mut rear: Vec<f64> = front.iter().rev().map(|x| total - x).collect();
    front.append(&mut middle);
    front.append(&mut rear);
    front
}

/// ICE2 (IAPF-2007 Annex C, C.2): two power cars of four 195 kN axles, 0 / 3.00 / 11.46 / 14.46 m,
/// and twelve coaches of 26.40 m on bogies 19.00 m apart with 2.50 m wheelbase, 112 kN axles, the
/// first coach axle 4.85 m behind the power car's last; the rear power car the mirror image of
/// the front; 56 axles over 350.52 m.
pub fn ice2_axles() -> Vec<(f64, f64)> {
    let power = [0.0, 3.0, 11.46, 14.46];
    let mut axles: Vec<(f64, f64)> = power.iter().map(|&x| (x, 195e3)).collect();
    let first_coach = 14.46 + 4.85;
    for k in 0..12 {
        let s = first_coach + 26.40 * k as f64;
        axles.extend([s, s + 2.5, s + 19.0, s + 21.5].map(|x| (x, 112e3)));
    }
    let total = axles[axles.len() - 1].0 + 4.85 + 14.46;
    axles.extend(power.iter().rev().map(|&x| (total - x, 195e3)));
    axles
}

/// Talgo AV (the Talgo 350 of IAPF-2007 Annex C, C.2), a double unit, every axle 170 kN. Each unit:
/// a power car 0 / 2.65 / 11.00 / 13.65 m; the articulated Talgo coaches on single axles at 19.13
/// and 28.10 m, then every 13.14 m to 146.36 m, and at 155.33 m; the rear power car from 160.80 m,
/// its axles 2.65, 11.00 and 13.65 m behind; the second unit 181.60 m behind the first. 40
/// axles over 356.05 m. (The table's positions are rounded to the centimetre, so a unit is
/// symmetric only to 1 cm; they are kept as tabulated.)
pub fn talgo_av_axles() -> Vec<(f64, f64)> {
    let power = [0.0, 2.65, 11.0, 13.65];
    let mut unit: Vec<f64> = power.to_vec();
    unit.push(19.13);
    unit.extend((0..10).map(|k| 28.10 + 13.14 * k as f64));
    unit.push(155.33);
    unit.extend(power.iter().map(|x| 160.80 + x));
    unit.iter()
        .chain(unit.iter().map(|x| x + 181.60).collect::<Vec<_>>().iter())
        .map(|&x| (x, 170e3))
        .collect()
}

/// The regular distance D of a library train for the resonance speeds f·D/i: the coach length of
/// an HSLM-A train and of ICE2, the axle spacing of the Talgo coaches, the articulated bogies'
/// spacing of the paper's HST.
pub fn regular_distance(name: &str) -> Option<f64> {
    match name {
        "paper_hst" => Some(18.70),
        "ice2" => Some(26.40),
        "talgo_av" => Some(13.14),
        _ => {
            let number: usize = name.strip_prefix("hslm_a")?.parse().ok()?;
            HSLM_A.get(number.checked_sub(1)?).map(|t| t.1)
        }
    }
}

// The real trains' names are the case's (`case::library::REAL_TRAINS`).
pub use crate::case::library::REAL_TRAINS;

/// The library train of this name (the names of `case::library::TRAINS`).
pub fn library_train(name: &str) -> Option<LibraryTrain> {
    let real = match name {
        "ice2" => Some(ice2_axles()),
        "talgo_av" => Some(talgo_av_axles()),
        _ => None,
    };
    if let Some(axles) = real {
        return Some(LibraryTrain::PointForces {
            name: name.into(),
            positions: axles.iter().map(|a| a.0).collect(),
            loads: axles.iter().map(|a| a.1).collect(),
            source: "IAPF-2007 (Spanish railway bridge actions) Annex C, C.2: axle loads of the real high-speed trains",
        });
    }
    if name == "paper_hst" {
        return Some(LibraryTrain::Vehicles {
            name: "paper_hst".into(),
            cars: paper_hst_cars(),
            assumptions: PAPER_HST_ASSUMPTIONS.to_vec(),
            source: "paper Table 1 and §4.2; layout from shared/references.md §1",
        });
    }
    let number: usize = name.strip_prefix("hslm_a")?.parse().ok()?;
    if !(1..=10).contains(&number) {
        return None;
    }
    let positions = hslm_a_positions(number);
    let load = HSLM_A[number - 1].3;
    Some(LibraryTrain::PointForces {
        name: name.into(),
        loads: vec![load; positions.len()],
        positions,
        source: "EN 1991-2 Annex E, Table E.1 and Fig. E.1",
    })
}
