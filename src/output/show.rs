//! `hst show`: every resolved value in SI with its source, and the derived quantities an
//! engineer checks first (deck mass and stiffness, a beam estimate of the first frequency, soil
//! ν and Rayleigh speed, train size).

use crate::case::derived::{
    deck_section, poisson_from_speeds, rayleigh_speed, rayleigh_speed_viktorov, simply_supported_frequency,
};
use crate::case::{Case, Resolved, sweep_speeds};
use crate::dsl::units::{Dim, format_si};

/// A derived quantity: name, SI value text, how it was computed.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedQuantity {
    pub name: String,
    pub value: String,
    pub how: String,
}

fn dq(name: &str, value: f64, dim: Dim, how: &str) -> DerivedQuantity {
    DerivedQuantity {
        name: name.to_string(),
        value: format_si(value, dim),
        how: how.to_string(),
    }
}

/// Deck properties from the cross-section (slab on beams, transformed to the slab's modulus).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeckProperties {
    /// kg/m
    pub mass_per_length: f64,
    /// N·m², about the composite section's centroid
    pub bending_stiffness: f64,
    /// kg/m of rails, sleepers and ballast on the deck
    pub track_mass_per_length: f64,
}

/// Mass and stiffness per length of the deck, and the mass of the track on it.
pub fn deck_properties(case: &Case) -> DeckProperties {
    let b = &case.bridge;
    let slab_area = b.slab.width * b.slab.thickness;
    let beam_area = b.beams.count as f64 * b.beams.width * b.beams.depth;
    let mass = b.slab.material.rho * slab_area + b.beams.material.rho * beam_area;
    // Transformed section: beams' width scaled by E_beam / E_slab.
    let n = b.beams.material.e / b.slab.material.e;
    let section = deck_section(
        b.slab.width,
        b.slab.thickness,
        b.beams.count,
        b.beams.width * n,
        b.beams.depth,
    );
    let t = &case.track;
    let track_mass = 2.0 * t.rail.mass
        + t.sleeper.mass / t.sleeper.spacing
        + t.ballast.material.rho * t.ballast.width * t.ballast.height;
    DeckProperties {
        mass_per_length: mass,
        bending_stiffness: b.slab.material.e * section.second_moment,
        track_mass_per_length: track_mass,
    }
}

/// The derived quantities of a case.
pub fn derived_quantities(case: &Case) -> Vec<DerivedQuantity> {
    let mut out = Vec::new();
    let b = &case.bridge;
    let deck = deck_properties(case);
    out.push(dq(
        "deck.mass_per_length",
        deck.mass_per_length,
        Dim::MASS_PER_LENGTH,
        "ρ·A of slab and beams",
    ));
    out.push(dq(
        "deck.bending_stiffness",
        deck.bending_stiffness,
        Dim::BENDING_STIFFNESS,
        "E·I of the slab-on-beams section about its centroid (Euler-Bernoulli, full slab width)",
    ));
    out.push(dq(
        "track.mass_per_length",
        deck.track_mass_per_length,
        Dim::MASS_PER_LENGTH,
        "2 rails + sleeper mass / spacing + ballast ρ·width·height",
    ));
    let f_deck = simply_supported_frequency(1, b.span, deck.bending_stiffness, deck.mass_per_length);
    let f_loaded = simply_supported_frequency(
        1,
        b.span,
        deck.bending_stiffness,
        deck.mass_per_length + deck.track_mass_per_length,
    );
    out.push(dq(
        "deck.f1_beam_estimate",
        f_deck,
        Dim::FREQUENCY,
        "π/(2L²)·√(EI/m), deck alone, simply supported on rigid supports",
    ));
    out.push(dq(
        "deck.f1_beam_estimate_with_track",
        f_loaded,
        Dim::FREQUENCY,
        "the same with the track's mass added (no track stiffness)",
    ));
    out.push(DerivedQuantity {
        name: "bridge.bearing_count".into(),
        value: (2 * b.beams.count).to_string(),
        how: "one under each beam end".into(),
    });
    out.push(dq(
        "track.rail_spacing",
        case.track.rail_spacing(),
        Dim::LENGTH,
        "gauge + rail head width",
    ));
    out.push(DerivedQuantity {
        name: "track.sleepers_on_deck".into(),
        value: ((b.span + 2.0 * b.overhang) / case.track.sleeper.spacing)
            .floor()
            .to_string(),
        how: "deck length / sleeper spacing".into(),
    });

    if let Some(s) = &case.soil {
        out.push(dq(
            "soil.nu",
            poisson_from_speeds(s.cs, s.cp),
            Dim::NONE,
            "(r² − 2)/(2(r² − 1)), r = cp/cs",
        ));
        out.push(dq("soil.shear_modulus", s.shear_modulus(), Dim::PRESSURE, "G = ρ·cs²"));
        let cr = rayleigh_speed(s.cs, s.cp);
        out.push(dq("soil.cr", cr, Dim::VELOCITY, "exact root of the Rayleigh equation"));
        out.push(dq("soil.cr_over_cs", cr / s.cs, Dim::NONE, "exact"));
        out.push(dq(
            "soil.cr_viktorov",
            rayleigh_speed_viktorov(s.cs, s.nu),
            Dim::VELOCITY,
            "Viktorov's approximation (0.862 + 1.14ν)/(1 + ν)·cs, for comparison",
        ));
        out.push(dq(
            "soil.time_step",
            s.beta * s.element_size / s.cp,
            Dim::TIME,
            "longest soil step β·l/cp; a coupled analysis cuts its dt into equal parts no longer",
        ));
    }

    if let Some(u) = &case.unevenness {
        let dk = (u.band[1] - u.band[0]) / u.harmonics as f64;
        out.push(dq("unevenness.dk", dk, Dim::WAVENUMBER, "(k_max − k_min) / harmonics"));
        out.push(dq(
            "unevenness.period",
            2.0 * std::f64::consts::PI / dk,
            Dim::LENGTH,
            "2π/Δk: the profile repeats after this length",
        ));
        out.push(dq(
            "unevenness.shortest_wavelength",
            2.0 * std::f64::consts::PI / u.band[1],
            Dim::LENGTH,
            "2π/k_max",
        ));
    }

    for a in &case.analyses {
        if let crate::case::Analysis::Sweep { label, speeds, .. } = a {
            out.push(DerivedQuantity {
                name: format!("analysis.{label}.speed_count"),
                value: sweep_speeds(*speeds).len().to_string(),
                how: "start .. end step increment, both ends included".into(),
            });
        }
    }
    out
}

/// The resolved values, one a line: path, SI value, source.
fn provenance_table(title: &str, provenance: &[crate::case::Provenance]) -> String {
    let mut out = format!("case {title:?}\n\nresolved values (SI)\n");
    let width = provenance
        .iter()
        .map(|p| p.path.chars().count())
        .max()
        .unwrap_or(0)
        .max(20);
    let vwidth = provenance
        .iter()
        .map(|p| p.value.chars().count())
        .max()
        .unwrap_or(0)
        .clamp(8, 28);
    for p in provenance {
        out.push_str(&format!("  {:<width$}  {:<vwidth$}  {}\n", p.path, p.value, p.source));
    }
    out
}

/// The derived quantities, one a line: name, value, how.
fn derived_table(derived: &[DerivedQuantity]) -> String {
    let mut out = String::from("\nderived quantities\n");
    let width = derived.iter().map(|d| d.name.chars().count()).max().unwrap_or(0);
    let vwidth = derived
        .iter()
        .map(|d| d.value.chars().count())
        .max()
        .unwrap_or(0)
        .clamp(8, 28);
    for d in derived {
        out.push_str(&format!("  {:<width$}  {:<vwidth$}  {}\n", d.name, d.value, d.how));
    }
    out
}

/// The text `hst show` prints for a beam case: the resolved values, the beam's frequencies (the
/// closed form for one span, the FE mesh's for several), the band and the train.
pub fn show_beam(resolved: &crate::case::ResolvedBeam) -> String {
    let case = &resolved.case;
    let b = &crate::eurocode::fe_beam::with_stiffness(&case.beam).unwrap_or_else(|_| case.beam.clone());
    let mut out = provenance_table(&case.title, &resolved.provenance);
    let length: f64 = b.spans.iter().sum();
    let mut derived = vec![
        dq("beam length", length, Dim::LENGTH, "Σ spans"),
        dq("beam mass", b.mass_per_length * length, Dim::MASS, "m × length"),
    ];
    if case.beam.ei.is_nan() && b.ei.is_finite() {
        // Several spans given by f1: EI is the FE beam's, on the mesh it runs on.
        derived.push(dq(
            "EI",
            b.ei,
            Dim::BENDING_STIFFNESS,
            "f1 of the FE beam scales with √EI",
        ));
    }
    let fe = crate::eurocode::fe_beam::FeBeam::new(&b.spans, b.mass_per_length, b.ei, b.elements_per_span)
        .and_then(|fe| fe.modes(3));
    let freqs: Vec<f64> = match (&b.spans[..], &fe) {
        ([span], _) => (1..=3)
            .map(|j| {
                crate::eurocode::beam::BeamBridge {
                    span: *span,
                    mass_per_length: b.mass_per_length,
                    ei: b.ei,
                    zeta: b.zeta,
                }
                .frequency(j)
            })
            .collect(),
        (_, Ok(m)) => m.frequencies(),
        _ => Vec::new(),
    };
    let how = if b.spans.len() == 1 {
        "j²π/(2L²)·√(EI/m)"
    } else {
        "the FE beam"
    };
    for (j, f) in freqs.iter().enumerate() {
        derived.push(dq(&format!("f{}", j + 1), *f, Dim::FREQUENCY, how));
    }
    if let [f1, _, f3] = freqs[..] {
        derived.push(dq(
            "acceleration band",
            crate::eurocode::counted_frequency(f1, f3),
            Dim::FREQUENCY,
            "max(30 Hz, 1.5 f1, f3), EN 1990 A2.4.4.2.1",
        ));
    }
    out.push_str(&derived_table(&derived));
    out.push_str(&train_and_analyses(case.train.as_ref(), &case.analyses));
    out
}

/// The train's section and the list of analyses.
fn train_and_analyses(train: Option<&crate::case::TrainSpec>, analyses: &[crate::case::Analysis]) -> String {
    let mut out = train.map(train_section).unwrap_or_default();
    out.push_str(&format!("\nanalyses: {}\n", analyses.len()));
    for a in analyses {
        out.push_str(&format!("  {}\n", a.label()));
    }
    out
}

/// The text `hst show` prints for a case of either kind: the resolved values and, for the 3D deck
/// with `model` (its plan refused nothing), the finite-element model's summary and the soil's, or
/// why the model cannot be built.
pub fn show_case(loaded: &crate::case::Loaded, model: bool) -> String {
    use std::fmt::Write as _;
    match loaded {
        crate::case::Loaded::Beam(r) => show_beam(r),
        crate::case::Loaded::Ground(r) => provenance_table(&r.case.title, &r.provenance),
        crate::case::Loaded::Deck(r) => {
            let mut text = show(r);
            if model {
                match crate::bridge::build(&r.case, crate::bridge::model::Parts::default()) {
                    Ok(m) => {
                        text.push_str(&m.summary());
                        if let Some(soil) = crate::foundation::soil::describe(&m, &r.case) {
                            text.push_str(&soil);
                        }
                    }
                    Err(e) => {
                        let _ = writeln!(text, "\nfinite-element model: cannot be built: {e}");
                    }
                }
            }
            text
        }
    }
}

/// The text `hst show` prints for a case on the 3D deck: its resolved values.
pub fn show(resolved: &Resolved) -> String {
    let case = &resolved.case;
    let mut out = provenance_table(&case.title, &resolved.provenance);
    let derived = derived_quantities(case);
    out.push_str(&derived_table(&derived));
    out.push_str(&train_and_analyses(case.train.as_ref(), &case.analyses));
    out
}

/// Consecutive equal names grouped: `traction + end_front + central ×6 + end_rear + traction`.
fn composition(names: &[&str]) -> String {
    let mut parts: Vec<(String, usize)> = Vec::new();
    for n in names {
        match parts.last_mut() {
            Some((last, count)) if last == n => *count += 1,
            _ => parts.push((n.to_string(), 1)),
        }
    }
    parts
        .iter()
        .map(|(n, c)| if *c > 1 { format!("{n} ×{c}") } else { n.clone() })
        .collect::<Vec<_>>()
        .join(" + ")
}

/// Frequencies of one kind, clustered within 0.5 %: `0.82, 1.21 ×2`.
fn clustered(freqs: &[f64]) -> String {
    let mut groups: Vec<(f64, usize)> = Vec::new();
    for &f in freqs {
        match groups.last_mut() {
            Some((g, n)) if (f - *g).abs() <= 0.005 * *g => *n += 1,
            _ => groups.push((f, 1)),
        }
    }
    groups
        .iter()
        .map(|(f, n)| {
            if *n > 1 {
                format!("{f:.3} ×{n}")
            } else {
                format!("{f:.3}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The train: composition, axles and static loads, mass and length, natural frequencies on a
/// rigid track, suspension isolation frequencies, and what was assumed.
pub fn train_section(spec: &crate::case::TrainSpec) -> String {
    use crate::train::dynamics::{self, ModeKind, PAPER_HERTZ_STIFFNESS, Support};
    let mut out = String::from("\ntrain\n");
    let train = match crate::train::build(spec) {
        Ok(t) => t,
        Err(e) => {
            out.push_str(&format!("  cannot be built: {e}\n"));
            return out;
        }
    };
    out.push_str(&format!(
        "  name           {}\n  source         {}\n",
        train.name, train.source
    ));
    if let Some(mb) = &train.multibody {
        let names: Vec<&str> = mb.layout.cars.iter().map(|c| c.name.as_str()).collect();
        out.push_str(&format!(
            "  composition    {} ({} cars, {} bogies, {} axles)\n",
            composition(&names),
            names.len(),
            mb.bogie_count(),
            train.axles.len()
        ));
    } else {
        out.push_str(&format!(
            "  composition    moving forces, {} axles\n",
            train.axles.len()
        ));
    }
    let mass_label = if train.multibody.is_some() {
        "total mass"
    } else {
        "total load / g"
    };
    out.push_str(&format!(
        "  {mass_label:<14} {}\n  first to last axle {}\n",
        format_si(train.total_mass(), Dim::MASS),
        format_si(train.axle_span(), Dim::LENGTH)
    ));
    out.push_str("  axles (position from the first axle, static load):\n");
    for (i, a) in train.axles.iter().enumerate() {
        out.push_str(&format!(
            "    {:>3}  {:>9.3} m  {:>8.2} kN\n",
            i + 1,
            a.position,
            a.static_load / 1e3
        ));
    }
    let total: f64 = train.axles.iter().map(|a| a.static_load).sum();
    out.push_str(&format!("    sum of static loads {:.2} kN\n", total / 1e3));
    if let Some(mb) = &train.multibody {
        if let Some(st) = dynamics::statics(mb) {
            let mut seen: Vec<(String, f64, f64)> = Vec::new();
            for (k, b) in mb.layout.bogies.iter().enumerate() {
                let (sec, pri) = (st.secondary_preload[k], st.primary_preload[2 * k]);
                if !seen
                    .iter()
                    .any(|(n, s, p)| *n == b.kind.name && (s - sec).abs() < 1.0 && (p - pri).abs() < 1.0)
                {
                    seen.push((b.kind.name.clone(), sec, pri));
                }
            }
            out.push_str("  spring preloads under gravity (compression):\n");
            for (name, sec, pri) in seen {
                out.push_str(&format!(
                    "    {name:<13} secondary {:.2} kN per bogie, primary {:.2} kN per wheelset\n",
                    sec / 1e3,
                    pri / 1e3
                ));
            }
        }
        if let Some(modes) = dynamics::modes(mb, Support::FixedWheels) {
            out.push_str("  natural frequencies on a rigid track, wheelsets held (Hz):\n");
            for kind in [
                ModeKind::BodyBounce,
                ModeKind::BodyPitch,
                ModeKind::BogieBounce,
                ModeKind::BogiePitch,
            ] {
                let f: Vec<f64> = modes.iter().filter(|m| m.kind == kind).map(|m| m.frequency).collect();
                if !f.is_empty() {
                    out.push_str(&format!("    {:<13} {}\n", kind.describe(), clustered(&f)));
                }
            }
        }
        if let Some(modes) = dynamics::modes(mb, Support::ContactSpring(2.0 * PAPER_HERTZ_STIFFNESS)) {
            let f: Vec<f64> = modes
                .iter()
                .filter(|m| m.kind == ModeKind::Wheelset)
                .map(|m| m.frequency)
                .collect();
            out.push_str(&format!(
                "    {:<13} {} (on contact springs 2 k_H = 2.8e9 N/m per axle, paper §4.2)\n",
                "wheelset hop",
                clustered(&f)
            ));
        }
        out.push_str("  suspension isolation (|x/u| < 1 above; all wheels moved in phase by u):\n");
        let mut seen_cars: Vec<&str> = Vec::new();
        for (i, car) in mb.layout.cars.iter().enumerate() {
            if seen_cars.contains(&car.name.as_str()) {
                continue;
            }
            seen_cars.push(&car.name);
            let k = car.front_bogie;
            let bogie = |f: f64| dynamics::transmissibility(mb, k, i, &[f]).and_then(|v| v.first().map(|t| t.bogie));
            let body = |f: f64| dynamics::transmissibility(mb, k, i, &[f]).and_then(|v| v.first().map(|t| t.body));
            let show = |x: Option<f64>| x.map_or("—".to_string(), |f| format!("{f:.2} Hz"));
            out.push_str(&format!(
                "    {:<13} body above {}, its front bogie ({}) above {}\n",
                car.name,
                show(dynamics::isolation_frequency(body, 0.05, 200.0)),
                mb.layout.bogies[k].kind.name,
                show(dynamics::isolation_frequency(bogie, 0.05, 200.0))
            ));
        }
    }
    if !train.assumptions.is_empty() {
        out.push_str("  assumptions:\n");
        for a in &train.assumptions {
            out.push_str(&format!("    - {a}\n"));
        }
    }
    out
}
