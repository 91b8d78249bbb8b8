use super::table::{ALIASES, COMMON, PREFIXES, levenshtein, lookup};
use super::*;

/// All public Dim constants.
const ALL: &[Dim] = &[
    Dim::NONE,
    Dim::LENGTH,
    Dim::AREA,
    Dim::VOLUME,
    Dim::SECOND_MOMENT,
    Dim::MASS,
    Dim::TIME,
    Dim::FORCE,
    Dim::PRESSURE,
    Dim::STIFFNESS,
    Dim::DAMPING,
    Dim::DENSITY,
    Dim::VELOCITY,
    Dim::ACCELERATION,
    Dim::FREQUENCY,
    Dim::MASS_PER_LENGTH,
    Dim::INERTIA,
    Dim::BENDING_STIFFNESS,
    Dim::WAVENUMBER,
    Dim::PSD_WAVENUMBER,
    Dim::ENERGY,
    Dim::POWER,
];

#[track_caller]
fn check(text: &str, factor: f64, dim: Dim) {
    let u = parse_unit(text).unwrap_or_else(|e| panic!("{text}: {e}"));
    assert_eq!(u.dim, dim, "{text}: dimension");
    let rel = ((u.factor - factor) / factor).abs();
    assert!(rel <= 1e-12, "{text}: factor {} expected {factor}", u.factor);
}

#[track_caller]
fn malformed_at(text: &str, offset: usize, len: usize) {
    match parse_unit(text) {
        Err(UnitError::Malformed { offset: o, len: l, .. }) => assert_eq!((o, l), (offset, len), "{text}"),
        other => panic!("{text}: expected Malformed, got {other:?}"),
    }
}

#[track_caller]
fn unknown(text: &str, symbol: &str, offset: usize, suggestion: Option<&str>) {
    match parse_unit(text) {
        Err(UnitError::UnknownSymbol {
            symbol: s,
            offset: o,
            len,
            suggestion: g,
        }) => {
            assert_eq!(s, symbol, "{text}");
            assert_eq!(o, offset, "{text}");
            assert_eq!(len, symbol.len(), "{text}");
            assert_eq!(g.as_deref(), suggestion, "{text}");
        }
        other => panic!("{text}: expected UnknownSymbol, got {other:?}"),
    }
}

#[test]
fn brief_examples() {
    check("GPa", 1e9, Dim::PRESSURE);
    check("N/m", 1.0, Dim::STIFFNESS);
    check("kN*s/m", 1e3, Dim::DAMPING);
    check("kg/m3", 1.0, Dim::DENSITY);
    check("kg/m^3", 1.0, Dim::DENSITY);
    check("kg*m2", 1.0, Dim::INERTIA);
    check("m/s", 1.0, Dim::VELOCITY);
    check("km/h", 1.0 / 3.6, Dim::VELOCITY);
    check("%", 0.01, Dim::NONE);
    check("s", 1.0, Dim::TIME);
    check("ms", 1e-3, Dim::TIME);
    check("mm", 1e-3, Dim::LENGTH);
    check("rad/m", 1.0, Dim::WAVENUMBER);
    check("m3", 1.0, Dim::PSD_WAVENUMBER);
    check("m/s2", 1.0, Dim::ACCELERATION);
    check("1/s", 1.0, Dim::FREQUENCY);
    check("Hz", 1.0, Dim::FREQUENCY);
    check("deg", std::f64::consts::PI / 180.0, Dim::NONE);
}

#[test]
fn quantities_in_si() {
    let si = |n: f64, t: &str| n * parse_unit(t).unwrap().factor;
    assert_eq!(si(31.0, "GPa"), 31e9);
    assert_eq!(si(560e6, "N/m"), 560e6);
    assert_eq!(si(50.4, "kN*s/m"), 50.4e3);
    assert_eq!(si(20.0, "mm"), 0.02);
    assert!((si(300.0, "km/h") - 83.333_333_333_333_33).abs() < 1e-12);
}

#[test]
fn prefixes_on_bases() {
    check("kg", 1.0, Dim::MASS);
    check("g", 1e-3, Dim::MASS);
    check("mg", 1e-6, Dim::MASS);
    check("Mg", 1e3, Dim::MASS);
    check("t", 1e3, Dim::MASS);
    check("kN", 1e3, Dim::FORCE);
    check("MN", 1e6, Dim::FORCE);
    check("MPa", 1e6, Dim::PRESSURE);
    check("kPa", 1e3, Dim::PRESSURE);
    check("hPa", 1e2, Dim::PRESSURE);
    check("TPa", 1e12, Dim::PRESSURE);
    check("cm", 1e-2, Dim::LENGTH);
    check("km", 1e3, Dim::LENGTH);
    check("um", 1e-6, Dim::LENGTH);
    check("µm", 1e-6, Dim::LENGTH);
    check("μm", 1e-6, Dim::LENGTH);
    check("nm", 1e-9, Dim::LENGTH);
    check("pm", 1e-12, Dim::LENGTH);
    check("ns", 1e-9, Dim::TIME);
    check("kHz", 1e3, Dim::FREQUENCY);
    check("mrad", 1e-3, Dim::NONE);
    check("kJ", 1e3, Dim::ENERGY);
    check("MW", 1e6, Dim::POWER);
}

#[test]
fn exact_match_wins_over_prefix() {
    check("min", 60.0, Dim::TIME);
    check("h", 3600.0, Dim::TIME);
    check("m", 1.0, Dim::LENGTH);
    // `mm` and `ms` are prefixed, but exact decimal factors.
    assert_eq!(parse_unit("mm").unwrap().factor, 1e-3);
    assert_eq!(parse_unit("kg").unwrap().factor, 1.0);
}

#[test]
fn prefixes_rejected_on_non_si_units() {
    for t in ["kmin", "kh", "kt", "kdeg", "k%", "mmin"] {
        assert!(
            matches!(parse_unit(t), Err(UnitError::UnknownSymbol { .. })),
            "{t}: {:?}",
            parse_unit(t)
        );
    }
}

#[test]
fn compound_units() {
    check("N*m2", 1.0, Dim::BENDING_STIFFNESS);
    check("kN*m2", 1e3, Dim::BENDING_STIFFNESS);
    check("kg/m", 1.0, Dim::MASS_PER_LENGTH);
    check("t/m", 1e3, Dim::MASS_PER_LENGTH);
    check("N/mm2", 1e6, Dim::PRESSURE);
    check("kN/mm", 1e6, Dim::STIFFNESS);
    check("MN/m", 1e6, Dim::STIFFNESS);
    check("N*s/m", 1.0, Dim::DAMPING);
    check("kg/s", 1.0, Dim::DAMPING);
    check("kg/m/s", 1.0, Dim::new(1, -1, -1));
    check("kg*m/s2", 1.0, Dim::FORCE);
    check("1/m", 1.0, Dim::WAVENUMBER);
    check("1/min", 1.0 / 60.0, Dim::FREQUENCY);
    check("deg/s", std::f64::consts::PI / 180.0, Dim::FREQUENCY);
    check("m/h", 1.0 / 3600.0, Dim::VELOCITY);
    check("J/s", 1.0, Dim::POWER);
    check("%/s", 0.01, Dim::FREQUENCY);
}

#[test]
fn left_to_right_algebra() {
    // a/b*c = a*c/b, not a/(b*c).
    check("kg/m*s", 1.0, Dim::new(1, -1, 1));
    check("N/m*s", 1.0, Dim::DAMPING);
    check("kN/mm*ms", 1e3, Dim::DAMPING);
}

#[test]
fn exponent_forms() {
    check("m3", 1.0, Dim::VOLUME);
    check("m^3", 1.0, Dim::VOLUME);
    check("m³", 1.0, Dim::VOLUME);
    check("s^-2", 1.0, Dim::new(0, 0, -2));
    check("s-2", 1.0, Dim::new(0, 0, -2));
    check("s⁻²", 1.0, Dim::new(0, 0, -2));
    check("m-1", 1.0, Dim::WAVENUMBER);
    check("m*s-2", 1.0, Dim::ACCELERATION);
    check("m/s^2", 1.0, Dim::ACCELERATION);
    check("kg*m^-3", 1.0, Dim::DENSITY);
    check("m/s-1", 1.0, Dim::new(0, 1, 1));
    check("m9", 1.0, Dim::new(0, 9, 0));
}

#[test]
fn exponent_powers_the_prefix() {
    check("km2", 1e6, Dim::AREA);
    check("mm3", 1e-9, Dim::VOLUME);
    check("mm^4", 1e-12, Dim::SECOND_MOMENT);
    check("cm^-1", 1e2, Dim::WAVENUMBER);
    check("kg*m2", 1.0, Dim::INERTIA);
    check("t*m2", 1e3, Dim::INERTIA);
    check("h^-1", 1.0 / 3600.0, Dim::FREQUENCY);
    assert_eq!(parse_unit("mm3").unwrap().factor, 1e-9);
    assert_eq!(parse_unit("km2").unwrap().factor, 1e6);
}

#[test]
fn stray_letters_after_exponent() {
    // kg/mm3x: `x` at byte 6.
    malformed_at("kg/mm3x", 6, 1);
    malformed_at("m2kg", 2, 2);
}

#[test]
fn unknown_symbols_with_suggestions() {
    unknown("GPA", "GPA", 0, Some("GPa"));
    unknown("gpa", "gpa", 0, Some("GPa"));
    unknown("KN", "KN", 0, Some("kN"));
    unknown("kg/M3", "M3", 3, Some("m3"));
    unknown("KN*s/m", "KN", 0, Some("kN"));
    unknown("MPA", "MPA", 0, Some("MPa"));
    unknown("Ns/m", "Ns", 0, Some("N*s"));
    unknown("kNm", "kNm", 0, Some("kN*m"));
    unknown("kgm2", "kgm2", 0, Some("kg*m2"));
    unknown("sec", "sec", 0, Some("s"));
    unknown("m/sec2", "sec2", 2, Some("s2"));
    unknown("kmh", "kmh", 0, Some("km/h"));
    unknown("Pas", "Pas", 0, Some("Pa*s"));
    unknown("Paa", "Paa", 0, Some("Pa"));
    unknown("kmin", "kmin", 0, Some("min"));
    unknown("GPascal", "GPascal", 0, Some("GPa"));
    unknown("pascal", "pascal", 0, Some("Pa"));
    unknown("kilonewtons", "kilonewtons", 0, Some("kN"));
    unknown("kN/meter", "meter", 3, Some("m"));
    unknown("Newton", "Newton", 0, Some("N"));
    unknown("megapascal", "megapascal", 0, Some("MPa"));
    unknown("seconds", "seconds", 0, Some("s"));
    unknown("x", "x", 0, None);
    unknown("m/x", "x", 2, None);
    unknown("foobar", "foobar", 0, None);
}

#[test]
fn unknown_symbol_offsets_in_bytes() {
    // `µ` is two bytes, so `q` after `µm*` starts at byte 4.
    unknown("µm*q", "q", 4, None);
}

#[test]
fn malformed_texts() {
    malformed_at("", 0, 0);
    malformed_at("m//s", 2, 1);
    malformed_at("m^", 1, 1);
    malformed_at("m^-", 1, 2);
    malformed_at("m-", 1, 1);
    malformed_at("*m", 0, 1);
    malformed_at("/m", 0, 1);
    malformed_at("m*", 1, 1);
    malformed_at("m/", 1, 1);
    malformed_at("1/", 1, 1);
    malformed_at("1", 0, 1);
    malformed_at("2m", 0, 1);
    malformed_at("m s", 1, 1);
    malformed_at("m.s", 1, 1);
    malformed_at("N*2", 2, 1);
    malformed_at("m0", 1, 1);
    malformed_at("m^0", 1, 2);
    malformed_at("m10", 1, 2);
    malformed_at("s^-12", 1, 4);
    malformed_at("%2", 1, 1);
    // 1e24 a pair: 13 pairs overflow, and their inverse underflows.
}

#[test]
fn a_factor_beyond_f64_is_an_error() {
    // 1e24 a pair: 13 pairs overflow, and 14 of the inverse underflow to zero.
    let big = ["Tm/pm"; 13].join("*");
    assert_eq!(parse_unit(&big), Err(UnitError::FactorOutOfRange));
    let small = ["pm/Tm"; 14].join("*");
    assert_eq!(parse_unit(&small), Err(UnitError::FactorOutOfRange));
    let u = parse_unit(&["Tm/pm"; 12].join("*")).unwrap();
    assert_eq!((u.factor, u.dim), (1e288, Dim::NONE));
}

#[test]
fn error_display() {
    assert_eq!(
        parse_unit("GPA").unwrap_err().to_string(),
        "unknown unit `GPA`; did you mean `GPa`?"
    );
    assert_eq!(parse_unit("x").unwrap_err().to_string(), "unknown unit `x`");
    assert_eq!(
        parse_unit("m^").unwrap_err().to_string(),
        "expected an exponent after `^`"
    );
    assert_eq!(parse_unit("m*").unwrap_err().to_string(), "expected a unit after `*`");
}

#[test]
fn si_unit_round_trips_for_every_constant() {
    for &d in ALL {
        if d == Dim::NONE {
            assert_eq!(d.si_unit(), "");
            continue;
        }
        let u = parse_unit(&d.si_unit()).unwrap_or_else(|e| panic!("{d:?}: {e}"));
        assert_eq!(u, Unit { factor: 1.0, dim: d }, "{}", d.si_unit());
    }
}

#[test]
fn si_unit_round_trips_for_unnamed_dimensions() {
    for m in -3..=3 {
        for l in -4..=4 {
            for t in -4..=4 {
                let d = Dim::new(m, l, t);
                if d == Dim::NONE {
                    continue;
                }
                let s = d.si_unit();
                let u = parse_unit(&s).unwrap_or_else(|e| panic!("{d:?} `{s}`: {e}"));
                assert_eq!(u, Unit { factor: 1.0, dim: d }, "`{s}`");
            }
        }
    }
}

#[test]
fn si_unit_strings() {
    assert_eq!(Dim::LENGTH.si_unit(), "m");
    assert_eq!(Dim::STIFFNESS.si_unit(), "N/m");
    assert_eq!(Dim::DAMPING.si_unit(), "N*s/m");
    assert_eq!(Dim::DENSITY.si_unit(), "kg/m3");
    assert_eq!(Dim::PRESSURE.si_unit(), "Pa");
    assert_eq!(Dim::FREQUENCY.si_unit(), "Hz");
    assert_eq!(Dim::ACCELERATION.si_unit(), "m/s2");
    assert_eq!(Dim::INERTIA.si_unit(), "kg*m2");
    assert_eq!(Dim::BENDING_STIFFNESS.si_unit(), "N*m2");
    assert_eq!(Dim::WAVENUMBER.si_unit(), "1/m");
    assert_eq!(Dim::PSD_WAVENUMBER.si_unit(), "m3");
    assert_eq!(Dim::new(1, -1, -3).si_unit(), "kg/m/s3");
    assert_eq!(Dim::new(0, 0, -2).si_unit(), "1/s2");
    assert_eq!(Dim::new(1, 1, -1).si_unit(), "kg*m/s");
}

#[test]
fn describe_texts() {
    assert_eq!(Dim::STIFFNESS.describe(), "stiffness (N/m)");
    assert_eq!(Dim::DENSITY.describe(), "density (kg/m³)");
    assert_eq!(Dim::LENGTH.describe(), "length (m)");
    assert_eq!(Dim::NONE.describe(), "dimensionless");
    assert_eq!(Dim::DAMPING.to_string(), "damping (N·s/m)");
    assert_eq!(Dim::new(1, -1, -3).describe(), "kg/(m·s³)");
    assert_eq!(Dim::new(0, 0, -2).describe(), "1/s²");
    assert_eq!(Dim::new(1, 1, -1).describe(), "kg·m/s");
    assert_eq!(Dim::new(0, -2, 0).describe(), "1/m²");
    for &d in ALL {
        assert!(!d.describe().is_empty());
    }
}

#[test]
fn dim_arithmetic() {
    assert_eq!(Dim::FORCE.div(Dim::LENGTH), Dim::STIFFNESS);
    assert_eq!(Dim::STIFFNESS.mul(Dim::TIME), Dim::DAMPING);
    assert_eq!(Dim::FORCE.div(Dim::AREA), Dim::PRESSURE);
    assert_eq!(Dim::PRESSURE.mul(Dim::SECOND_MOMENT), Dim::BENDING_STIFFNESS);
    assert_eq!(Dim::DENSITY.mul(Dim::AREA), Dim::MASS_PER_LENGTH);
    assert_eq!(Dim::LENGTH.powi(3), Dim::VOLUME);
    assert_eq!(Dim::TIME.powi(-1), Dim::FREQUENCY);
    assert_eq!(Dim::AREA.div(Dim::WAVENUMBER), Dim::PSD_WAVENUMBER);
    assert_eq!(Dim::FORCE * Dim::LENGTH, Dim::ENERGY);
    assert_eq!(Dim::ENERGY / Dim::TIME, Dim::POWER);
    assert_eq!(Dim::new(0, 100, 0).checked_mul(Dim::new(0, 100, 0)), None);
}

#[test]
fn format_si_examples() {
    assert_eq!(format_si(12.0, Dim::LENGTH), "12 m");
    assert_eq!(format_si(3.1e10, Dim::PRESSURE), "3.1e10 Pa");
    assert_eq!(format_si(0.02, Dim::NONE), "0.02");
    assert_eq!(format_si(5.6e8, Dim::STIFFNESS), "5.6e8 N/m");
    assert_eq!(format_si(9_999_990.0, Dim::STIFFNESS), "9999990 N/m");
    // Six significant digits.
    assert_eq!(format_si(9_999_999.0, Dim::STIFFNESS), "1e7 N/m");
    assert_eq!(format_si(1.5070000000000001, Dim::LENGTH), "1.507 m");
    assert_eq!(format_si(10.947273023368219, Dim::FREQUENCY), "10.9473 Hz");
    assert_eq!(format_si(1e7, Dim::STIFFNESS), "1e7 N/m");
    assert_eq!(format_si(0.001, Dim::TIME), "0.001 s");
    assert_eq!(format_si(0.000_999, Dim::TIME), "9.99e-4 s");
    assert_eq!(format_si(0.0, Dim::VELOCITY), "0 m/s");
    assert_eq!(format_si(-50.4e3, Dim::DAMPING), "-50400 N*s/m");
    assert_eq!(format_si(6.28e-8, Dim::PSD_WAVENUMBER), "6.28e-8 m3");
    assert_eq!(format_si(2500.0, Dim::DENSITY), "2500 kg/m3");
    assert_eq!(format_si(50.0, Dim::FREQUENCY), "50 Hz");
}

#[test]
fn format_si_round_trips_through_parse() {
    for &(v, d) in &[
        (3.1e10, Dim::PRESSURE),
        (1.15e6, Dim::INERTIA),
        (6.28e-8, Dim::PSD_WAVENUMBER),
        (80.0, Dim::VELOCITY),
        (9.81, Dim::ACCELERATION),
    ] {
        let s = format_si(v, d);
        let (num, unit) = s.split_once(' ').unwrap();
        let u = parse_unit(unit).unwrap();
        assert_eq!(num.parse::<f64>().unwrap() * u.factor, v);
        assert_eq!(u.dim, d);
    }
}

#[test]
fn levenshtein_distance() {
    assert_eq!(levenshtein("kitten", "sitting"), 3);
    assert_eq!(levenshtein("", "abc"), 3);
    assert_eq!(levenshtein("GPA", "GPa"), 1);
    assert_eq!(levenshtein("µm", "um"), 1);
}

#[test]
fn symbol_tables_are_consistent() {
    for &(s, _) in symbols() {
        assert!(parse_unit(s).is_ok(), "{s}");
    }
    for &(p, _) in prefixes() {
        assert!(parse_unit(&format!("{p}m")).is_ok(), "{p}m");
    }
    let a: Vec<&str> = prefixes().iter().map(|p| p.0).collect();
    let b: Vec<&str> = PREFIXES.iter().map(|p| p.0).collect();
    assert_eq!(a, b);
    for &c in COMMON {
        assert!(lookup(c).is_some(), "{c}");
    }
    for &(_, to) in ALIASES {
        assert!(parse_unit(to).is_ok(), "{to}");
    }
}
