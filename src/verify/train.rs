//! Checks of the multibody train against references that do not come from its code: the paper's
//! printed Eq. 8, hand statics from Table 1, closed-form two-level (quarter/half car) frequencies,
//! the single-degree-of-freedom transmissibility, and the EN 1991-2 Annex E layout rule.

use nalgebra::{DMatrix, DVector};

use super::{Check, Measure, NotRun, Settings, Step, check, failed, max_abs_nan, nan_max, timed};
use crate::case::{BogieType, Car, CarEnd, TrainSpec};
use crate::train::dynamics::{self, PAPER_HERTZ_STIFFNESS, Support};
use crate::train::library::{self, HSLM_A};
use crate::train::multibody::{self, GRAVITY, Multibody};
use crate::train::{self as tr};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

fn paper_train() -> Multibody {
    let t = tr::build(&TrainSpec::Library("paper_hst".into())).expect("the library train builds");
    t.multibody.expect("paper_hst is a multibody train")
}

fn test_bogie() -> BogieType {
    BogieType {
        name: "trailer".into(),
        mass: 3040.0,
        pitch_inertia: 2.68e3,
        wheelset_mass: 2003.0,
        wheelbase: 3.0,
        k1: 1.4e6,
        c1: 10e3,
        k2: 0.82e6,
        c2: 48e3,
    }
}

/// One passenger car of Table 1 on two own bogies (a conventional car).
fn single_car(bogie: &BogieType) -> Multibody {
    let car = Car {
        name: "car".into(),
        mass: 24000.0,
        pitch_inertia: 1.48e6,
        length: 24.0,
        bogie_distance: 18.7,
        front: CarEnd::Bogie(bogie.clone()),
        rear: CarEnd::Bogie(bogie.clone()),
        front_overhang: None,
    };
    let t = tr::from_cars("car", "test", Vec::new(), &[car]).expect("a single car builds");
    t.multibody.expect("multibody")
}

fn asymmetry(a: &DMatrix<f64>) -> f64 {
    max_abs_nan((a - a.transpose()).iter()) / nan_max(max_abs_nan(a.iter()), f64::MIN_POSITIVE)
}

fn eigenvalues(a: &DMatrix<f64>) -> Vec<f64> {
    let mut e: Vec<f64> = a.clone().symmetric_eigen().eigenvalues.iter().copied().collect();
    e.sort_by(f64::total_cmp);
    e
}

/// Roots λ = ω² of det(K − λM) = 0 for 2×2 K, diagonal M, closed form.
fn two_dof_roots(k: [[f64; 2]; 2], m: [f64; 2]) -> (f64, f64) {
    let a = m[0] * m[1];
    let b = -(k[0][0] * m[1] + k[1][1] * m[0]);
    let c = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    let disc = (b * b - 4.0 * a * c).sqrt();
    ((-b - disc) / (2.0 * a), (-b + disc) / (2.0 * a))
}

/// The value of `xs` closest to `x` (the two bogie-bounce modes are 0.3 % apart).
fn closest(xs: &[f64], x: f64) -> Option<f64> {
    xs.iter()
        .copied()
        .min_by(|a, b| (a - x).abs().total_cmp(&(b - x).abs()))
}

/// Frequencies (Hz) of the modes of one kind, sorted; a [`NotRun`] if the modes failed.
fn frequencies_of(mb: &Multibody, support: Support, kind: dynamics::ModeKind) -> Result<Vec<f64>, NotRun> {
    Ok(dynamics::modes(mb, support)
        .step("the train's modes")?
        .into_iter()
        .filter(|m| m.kind == kind)
        .map(|m| m.frequency)
        .collect())
}

/// The check `make` builds from a computed value, or the [`failed`] check `id` with the reason
/// the value could not be computed.
fn or_failed(id: &str, what: &str, computed: Result<f64, NotRun>, make: impl FnOnce(f64) -> Check) -> Check {
    match computed {
        Ok(x) => make(x),
        Err(why) => failed(id, what, &why.0),
    }
}

pub fn checks(_settings: Settings) -> Vec<Check> {
    let mut out = Vec::new();
    timed(&mut out, all);
    out
}

/// Every check of the family: they take milliseconds, so they are timed together. The groups
/// run in the order of the report.
fn all(out: &mut Vec<Check>) {
    let paper = paper_train();
    let bogie = test_bogie();
    let car = single_car(&bogie);
    matrices(out, &paper, &car, &bogie);
    statics(out, &paper);
    single_car_frequencies(out, &car, &bogie);
    transmissibility(out, &bogie);
    articulation(out, &paper);
    hslm_a_layouts(out);
    paper_layout(out);
}

/// The matrices of the paper's train and of a single car: symmetric, a positive definite mass,
/// the rigid modes of the free train and of the train on a rigid track, and the bogie block
/// against the paper's Eq. 8.
fn matrices(out: &mut Vec<Check>, paper: &Multibody, car: &Multibody, bogie: &BogieType) {
    let worst = [
        &paper.mass,
        &paper.stiffness,
        &paper.damping,
        &car.mass,
        &car.stiffness,
        &car.damping,
    ]
    .iter()
    .map(|a| asymmetry(a))
    .fold(0.0, nan_max);
    out.push(check(
        "train.matrices_symmetric",
        "M, K, C of the paper's train and of a single car are symmetric",
        "energy forms ½q·Mq, ½q·Kq: symmetric by construction (Eq. 13)",
        worst,
        0.0,
        "",
        Measure::Absolute,
        1e-15,
        "max |A − Aᵀ| / max |A|; the assembly adds symmetric rank-one terms, so only round-off",
    ));
    let min_mass = eigenvalues(&paper.mass)[0] / max_abs_nan(paper.mass.iter());
    out.push(check(
        "train.mass_positive_definite",
        "smallest eigenvalue of M of the paper's train (relative to max |M|) is positive",
        "every coordinate carries mass (Eq. 7, 14): M > 0",
        if min_mass > 0.0 { 1.0 } else { 0.0 },
        1.0,
        "",
        Measure::Exact,
        0.0,
        "a sign, not a size",
    ));

    // Free train: K's null space.
    for (name, mb) in [("paper_hst", paper), ("single_car", car)] {
        let e = eigenvalues(&mb.stiffness);
        let scale = e.last().copied().unwrap_or(1.0);
        let zero = e.iter().filter(|x| x.abs() <= 1e-10 * scale).count();
        let negative = e.iter().filter(|x| **x < -1e-10 * scale).count();
        out.push(check(
            &format!("train.free_rigid_modes_{name}"),
            &format!("zero eigenvalues of K of the free {name} (no track); none negative ({negative} found)"),
            "2 per bogie: each attachment point with its bogie and wheels moving rigidly, and each bogie pitching with its wheels (cars hinge at articulations, nothing but the track resists these)",
            (zero + 1000 * negative) as f64,
            2.0 * mb.bogie_count() as f64,
            "",
            Measure::Exact,
            0.0,
            "a count; |λ| ≤ 1e-10 λ_max is zero",
        ));
        for (support, label) in [
            (Support::FixedWheels, "fixed_wheels"),
            (Support::ContactSpring(2.0 * PAPER_HERTZ_STIFFNESS), "contact_springs"),
        ] {
            let id = format!("train.supported_positive_definite_{name}_{label}");
            let lowest = dynamics::modes(mb, support)
                .step("the train's modes")
                .and_then(|modes| modes.first().map(|m| m.frequency).step("finding the lowest mode"));
            let what = format!("{name} on a rigid track ({label}): lowest natural frequency is positive");
            out.push(or_failed(&id, &what, lowest, |lowest| {
                check(
                    &id,
                    &format!(
                        "{name} on a rigid track ({label}): lowest natural frequency is positive ({lowest:.3} Hz)"
                    ),
                    "wheels on the rail remove every zero mode",
                    if lowest > 0.1 { 1.0 } else { 0.0 },
                    1.0,
                    "",
                    Measure::Exact,
                    0.0,
                    "a sign: no mode below 0.1 Hz",
                )
            }));
        }
    }

    // Paper Eq. 8 as printed: this code's bogie block, wheelsets reordered (Eq. 8's x_w4 is the
    // wheelset at +l_w, the rear one here).
    {
        let nb = car.bogie_count();
        let idx = [0, nb, nb + 1, nb + 3, nb + 2];
        let block = DMatrix::from_fn(5, 5, |i, j| car.stiffness[(idx[i], idx[j])]);
        // Remove the body's share: in this single car, the attachment point 0 carries only its
        // own secondary spring, as in Eq. 8.
        let eq8 = multibody::paper_bogie_stiffness(bogie.k1, bogie.k2, bogie.wheelbase / 2.0);
        let err = max_abs_nan((&block - &eq8).iter()) / max_abs_nan(eq8.iter());
        out.push(check(
            "train.bogie_stiffness_eq8",
            "stiffness of one bogie (x_bc, x_b, φ_b, two wheelsets) equals paper Eq. 8",
            "paper Eq. 8, as printed",
            err,
            0.0,
            "",
            Measure::Absolute,
            1e-15,
            "same arithmetic, round-off only",
        ));
    }
}

/// The static axle loads of the paper's train: their sum against its weight, and three axles
/// against the lever rule.
fn statics(out: &mut Vec<Check>, paper: &Multibody) {
    let statics = dynamics::statics(paper).expect("paper statics");
    let total_load: f64 = statics.axle_loads.iter().sum();
    let t = tr::build(&TrainSpec::Library("paper_hst".into())).expect("builds");
    let weight = t.total_mass() * GRAVITY;
    out.push(check(
        "train.axle_loads_sum_to_weight",
        "sum of the 26 static axle loads of the paper's train equals its weight",
        "vertical equilibrium: Σ P = g (Σ M_c + Σ M_b + Σ 2 M_w), Table 1",
        total_load,
        weight,
        "N",
        Measure::Relative,
        1e-12,
        "round-off of a 52-unknown Cholesky solve",
    ));
    // Hand calculation (lever rule, body centre midway between its bogies): traction axle
    // (M_c/2 + M_b)/2 + M_w; Jacobs axle (2·M_c/2 + M_b)/2 + M_w; end-car own axle (M_c/2 + M_b)/2 + M_w.
    let hand = [
        ("traction", 0, (55790.0 / 2.0 + 2380.0) / 2.0 + 2048.0),
        ("end_passenger_own_bogie", 4, (24000.0 / 2.0 + 3040.0) / 2.0 + 2003.0),
        ("articulated", 6, (24000.0 + 3040.0) / 2.0 + 2003.0),
    ];
    for (name, axle, kg) in hand {
        out.push(check(
            &format!("train.axle_load_{name}"),
            &format!("static load of axle {} ({name}) of the paper's train", axle + 1),
            "hand calculation from Table 1 by the lever rule, body weight halved between its two bogies",
            statics.axle_loads[axle],
            kg * GRAVITY,
            "N",
            Measure::Relative,
            1e-12,
            "statically determinate: the solve must reproduce the hand value to round-off",
        ));
    }
}

/// Frequencies of one car on two bogies, wheels held, against closed-form two-level systems, and
/// its wheelset hop on the contact springs.
fn single_car_frequencies(out: &mut Vec<Check>, car: &Multibody, bogie: &BogieType) {
    let (mc, jc, l) = (24000.0, 1.48e6, 18.7 / 2.0);
    let (mb_, jb, k1, k2, lw) = (
        bogie.mass,
        bogie.pitch_inertia,
        bogie.k1,
        bogie.k2,
        bogie.wheelbase / 2.0,
    );
    // Bounce: body on 2k2 over both bogies (2M_b) on 4k1.
    let (b1, b2) = two_dof_roots(
        [[2.0 * k2, -2.0 * k2], [-2.0 * k2, 2.0 * k2 + 4.0 * k1]],
        [mc, 2.0 * mb_],
    );
    // Pitch: body θ with bogies in antiphase y: K = [[2k2 l², −2k2 l], [−2k2 l, 2k2 + 4k1]], M = (J_c, 2M_b).
    let (p1, p2) = two_dof_roots(
        [[2.0 * k2 * l * l, -2.0 * k2 * l], [-2.0 * k2 * l, 2.0 * k2 + 4.0 * k1]],
        [jc, 2.0 * mb_],
    );
    let bogie_pitch = (2.0 * k1 * lw * lw / jb).sqrt() / TWO_PI;
    let f = |x: f64| x.sqrt() / TWO_PI;
    let body_bounce = frequencies_of(car, Support::FixedWheels, dynamics::ModeKind::BodyBounce);
    let body_pitch = frequencies_of(car, Support::FixedWheels, dynamics::ModeKind::BodyPitch);
    let bogie_bounce = frequencies_of(car, Support::FixedWheels, dynamics::ModeKind::BogieBounce);
    let bogie_pitches = frequencies_of(car, Support::FixedWheels, dynamics::ModeKind::BogiePitch);
    let mode = |f: &Result<Vec<f64>, NotRun>, pick: &dyn Fn(&[f64]) -> Option<f64>, name: &str| {
        f.clone()
            .and_then(|f| pick(&f).step(&format!("finding the {name} mode")))
    };
    let first = |f: &[f64]| f.first().copied();
    let near = |x: f64| move |f: &[f64]| closest(f, x);
    let cases = [
        (
            "body_bounce",
            mode(&body_bounce, &first, "body bounce"),
            f(b1),
            "M_c on 2k2 over 2M_b on 4k1: lower root",
        ),
        (
            "body_pitch",
            mode(&body_pitch, &first, "body pitch"),
            f(p1),
            "J_c on 2k2 l_c² over bogies in antiphase: lower root",
        ),
        (
            "bogie_bounce_in_phase",
            mode(&bogie_bounce, &near(f(b2)), "bogie bounce"),
            f(b2),
            "the same system: upper root",
        ),
        (
            "bogie_bounce_antiphase",
            mode(&bogie_bounce, &near(f(p2)), "bogie bounce"),
            f(p2),
            "the pitch system: upper root",
        ),
        (
            "bogie_pitch",
            mode(&bogie_pitches, &first, "bogie pitch"),
            bogie_pitch,
            "√(2 k1 l_w² / J_b): decoupled, the secondary acts at the bogie centre",
        ),
    ];
    for (name, computed, expected, how) in cases {
        let id = format!("train.single_car_{name}");
        let what = format!("{name} frequency of one Table 1 passenger car on two bogies, wheels held");
        out.push(or_failed(&id, &what, computed, |computed| {
            check(
                &id,
                &what,
                &format!("closed form, two-level car: {how}"),
                computed,
                expected,
                "Hz",
                Measure::Relative,
                1e-9,
                "symmetric car: bounce and pitch decouple exactly into 2-DOF systems; eigen solver round-off",
            )
        }));
    }
    // Wheelset hop on the Hertz springs: √((2k_H + k1)/M_w), the bogie nearly still.
    let hop = frequencies_of(
        car,
        Support::ContactSpring(2.0 * PAPER_HERTZ_STIFFNESS),
        dynamics::ModeKind::Wheelset,
    );
    let estimate = ((2.0 * PAPER_HERTZ_STIFFNESS + k1) / bogie.wheelset_mass).sqrt() / TWO_PI;
    let id = "train.single_car_wheelset_hop";
    let what = "lowest wheelset-hop frequency of one car on contact springs 2k_H = 2.8e9 N/m per axle";
    out.push(or_failed(id, what, mode(&hop, &first, "wheelset hop"), |hop| {
        check(
            id,
            what,
            "√((2k_H + k1)/M_w), a wheelset between the rail and a still bogie",
            hop,
            estimate,
            "Hz",
            Measure::Relative,
            5e-3,
            "the bogie moves by about k1/2k_H = 5e-4 of the wheel: the estimate is good to that order",
        )
    }));
}

/// The body transmissibility and isolation frequency of a car on a rigid primary against the
/// single-degree-of-freedom closed form.
fn transmissibility(out: &mut Vec<Check>, bogie: &BogieType) {
    // A car whose primary is rigid (k1 huge) and bogies light: body bounce on 2k2, 2c2 over the wheels.
    let stiff = BogieType {
        k1: 1e13,
        c1: 0.0,
        mass: 1.0,
        pitch_inertia: 1.0,
        ..bogie.clone()
    };
    let mb = single_car(&stiff);
    // The bogies ride with the wheels on the rigid primary: the sprung mass is the body's.
    let (m, k, c) = (24000.0, 2.0 * stiff.k2, 2.0 * stiff.c2);
    let sdof = |f: f64| {
        let w = TWO_PI * f;
        ((k * k + (c * w).powi(2)) / ((k - m * w * w).powi(2) + (c * w).powi(2))).sqrt()
    };
    let freqs = [0.3, 0.8, 0.9, 1.2, 2.0, 5.0, 20.0];
    // A failed or short transmissibility fails with its reason (an empty one would give 0); a
    // NaN value gives NaN ([`nan_max`]), which fails.
    let id = "train.transmissibility_sdof";
    let what = "body transmissibility of a car on a rigid primary at 0.3-20 Hz";
    let err = dynamics::transmissibility(&mb, 0, 0, &freqs)
        .step("the transmissibility")
        .and_then(|t| {
            if t.len() != freqs.len() {
                return Err(NotRun(format!(
                    "the transmissibility has {} of {} frequencies",
                    t.len(),
                    freqs.len()
                )));
            }
            Ok(t.iter()
                .map(|x| (x.body - sdof(x.frequency)).abs() / sdof(x.frequency))
                .fold(0.0, nan_max))
        });
    out.push(or_failed(id, what, err, |err| check(
        id,
        what,
        "single-DOF base excitation, √((k² + (cω)²)/((k − mω²)² + (cω)²)), k = 2k2, c = 2c2, m = M_c",
        err,
        0.0,
        "",
        Measure::Absolute,
        1e-6,
        "max relative difference; the primary's flexibility (k2/k1 ≈ 1e-7) and the bogie pitch coupling are negligible",
    )));
    let fn_ = (k / m).sqrt() / TWO_PI;
    let iso = dynamics::isolation_frequency(
        |f| dynamics::transmissibility(&mb, 0, 0, &[f]).and_then(|v| v.first().map(|x| x.body)),
        0.05,
        50.0,
    );
    out.push(check(
        "train.isolation_frequency_sdof",
        "frequency above which the body is isolated (|T| < 1), rigid primary",
        "√2 · f_n for a single DOF, at any damping",
        iso.unwrap_or(f64::NAN),
        2f64.sqrt() * fn_,
        "Hz",
        Measure::Relative,
        1e-6,
        "bisection to 1e-12 and the negligible primary flexibility",
    ));
}

/// The articulation: rigid motions of the whole train stretch no spring, L B = I, and both cars
/// at an articulation see the same point.
fn articulation(out: &mut Vec<Check>, paper: &Multibody) {
    let n = paper.dof_count();
    let nb = paper.bogie_count();
    let mut worst: f64 = 0.0;
    for (a, b) in [(1.0, 0.0), (0.0, 1e-3)] {
        // u(s) = a + b (s − 100 m): bounce and pitch of the whole train.
        let mut q = DVector::zeros(n);
        for (k, bog) in paper.layout.bogies.iter().enumerate() {
            let u = |s: f64| a + b * (s - 100.0);
            q[k] = u(bog.centre);
            let xb = paper.bogie_index(k);
            q[xb] = u(bog.centre);
            q[xb + 1] = b;
            let half = bog.kind.wheelbase / 2.0;
            q[xb + 2] = u(bog.centre - half);
            q[xb + 3] = u(bog.centre + half);
        }
        let force = &paper.stiffness * &q;
        let scale = max_abs_nan(paper.stiffness.iter()) * max_abs_nan(q.iter());
        worst = nan_max(worst, max_abs_nan(force.iter()) / scale);
    }
    out.push(check(
        "train.articulation_rigid_motion",
        "a rigid bounce and pitch of the whole articulated train produce no spring force",
        "kinematics: a rigid motion stretches no suspension (Eqs. 10-12)",
        worst,
        0.0,
        "",
        Measure::Absolute,
        1e-14,
        "max |K q| / (max |K| max |q|), round-off",
    ));
    let lb = paper.l_matrix() * paper.body_map();
    let err = max_abs_nan((lb - DMatrix::identity(nb, nb)).iter());
    out.push(check(
        "train.articulation_l_matrix",
        "the paper's L (attachment points from car coordinates, Eq. 12) inverts the body map B",
        "each shared attachment point is the same seen from both cars (Eq. 10)",
        err,
        0.0,
        "",
        Measure::Absolute,
        1e-14,
        "round-off",
    ));
    // Both cars at each articulation see the same point: the rear of car i and the front
    // of car i + 1, from c = B z with z random.
    let z = DVector::from_fn(nb, |i, _| ((i * 7919) % 13) as f64 * 1e-3);
    let c = paper.body_map() * &z;
    let mut mismatch: f64 = 0.0;
    for (i, car) in paper.layout.cars.iter().enumerate() {
        let (x, phi, l) = (c[2 * i], c[2 * i + 1], car.half_bogie_distance);
        mismatch = nan_max(
            nan_max(mismatch, (x - l * phi - z[car.front_bogie]).abs()),
            (x + l * phi - z[car.rear_bogie]).abs(),
        );
    }
    out.push(check(
        "train.articulation_shared_points",
        "each car's two support points (Eq. 10 from its bounce and pitch) are the shared attachment points",
        "Eq. 10: x_bc = x_c ∓ l_c φ_c",
        mismatch,
        0.0,
        "m",
        Measure::Absolute,
        1e-15,
        "round-off on millimetre displacements",
    ));
}

/// The HSLM-A axle layouts against the EN 1991-2 Annex E rule and the published length of A1.
fn hslm_a_layouts(out: &mut Vec<Check>) {
    for (i, &(n, d_coach, d_axle, _)) in HSLM_A.iter().enumerate() {
        let name = format!("hslm_a{}", i + 1);
        let x = library::hslm_a_positions(i + 1);
        let expected_count = 2 * (n + 1) + 12;
        let expected_length = (n as f64 + 2.0) * d_coach + 37.525;
        let mirror = x
            .iter()
            .zip(x.iter().rev())
            .map(|(a, b)| (a + b - expected_length).abs())
            .fold(0.0, nan_max);
        // Spacings the rule allows: power car 3, 11, 3 m; power car to end coach 3.525 m; a bogie's
        // d; end-coach axle to the first articulated bogie D − 1.7625 − 1.5d; between
        // articulated bogies D − d.
        let allowed = [
            3.0,
            11.0,
            3.525,
            d_axle,
            d_coach - 1.7625 - 1.5 * d_axle,
            d_coach - d_axle,
        ];
        let spacings_ok = x
            .windows(2)
            .all(|w| allowed.iter().any(|s| (w[1] - w[0] - s).abs() < 1e-9));
        out.push(check(
            &format!("train.{name}_axle_count"),
            &format!("{name}: number of axles"),
            "EN 1991-2 Annex E: 2(N + 1) + 12",
            x.len() as f64,
            expected_count as f64,
            "",
            Measure::Exact,
            0.0,
            "a count",
        ));
        out.push(check(
            &format!("train.{name}_length"),
            &format!(
                "{name}: first to last axle; mirror symmetry error {mirror:.1e} m; spacings positive: {spacings_ok}"
            ),
            "Annex E rule: (N + 2) D + 37.525 m (A1: 397.525 m, shared/references.md §2)",
            x.last().copied().unwrap_or(f64::NAN) + if spacings_ok && mirror < 1e-9 { 0.0 } else { f64::NAN },
            expected_length,
            "m",
            Measure::Absolute,
            1e-9,
            "sums of decimal lengths, round-off",
        ));
    }
    out.push(check(
        "train.hslm_a1_published_length",
        "HSLM-A1: last axle position",
        "397.525 m, two public transcriptions of prEN 1991-2 (shared/references.md §2)",
        library::hslm_a_positions(1).last().copied().unwrap_or(f64::NAN),
        397.525,
        "m",
        Measure::Absolute,
        1e-9,
        "round-off",
    ));
}

/// The paper's axle layout of shared/references.md §1.
fn paper_layout(out: &mut Vec<Check>) {
    let t = tr::build(&TrainSpec::Library("paper_hst".into())).expect("builds");
    let s: Vec<f64> = t.axles.iter().map(|a| a.position).collect();
    let expected = [0.0, 3.0, 14.0, 17.0, 21.215, 24.215];
    let err = s.iter().zip(expected).map(|(a, b)| (a - b).abs()).fold(0.0, nan_max)
        + (s.last().copied().unwrap_or(f64::NAN) - 195.03).abs();
    out.push(check(
        "train.paper_hst_layout",
        "first six axles and the last one of paper_hst",
        "shared/references.md §1: 0, 3, 14, 17, 21.215, 24.215 … 195.03 m",
        err,
        0.0,
        "m",
        Measure::Absolute,
        1e-9,
        "round-off of summed lengths",
    ));
    out.push(check(
        "train.paper_hst_axle_count",
        "axles of paper_hst",
        "Thalys: 13 bogies, 26 axles (shared/references.md §1)",
        s.len() as f64,
        26.0,
        "",
        Measure::Exact,
        0.0,
        "a count",
    ));
}
