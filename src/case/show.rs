//! `hst show`: every resolved value in SI with its source, and the derived quantities an
//! engineer checks first (deck mass and stiffness, a beam estimate of the first frequency, soil
//! ν and Rayleigh speed, train size).

use super::derived::{
    deck_section, poisson_from_speeds, rayleigh_speed, rayleigh_speed_viktorov, simply_supported_frequency,
};
use super::{CarEnd, Case, Resolved, TrainSpec, library, sweep_speeds};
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
            "Δt = β·l/cp",
        ));
    }

    match &case.train {
        Some(TrainSpec::Library(name)) => {
            let text = library::TRAINS.iter().find(|t| t.0 == name).map_or("", |t| t.1);
            out.push(DerivedQuantity {
                name: "train".into(),
                value: format!("library.{name}"),
                how: text.into(),
            });
        }
        Some(TrainSpec::PointForces { name, positions, loads }) => {
            out.push(DerivedQuantity {
                name: "train".into(),
                value: format!("{name:?}"),
                how: "moving forces".into(),
            });
            out.push(DerivedQuantity {
                name: "train.axle_count".into(),
                value: positions.len().to_string(),
                how: "given".into(),
            });
            let total: f64 = loads.iter().sum();
            out.push(dq("train.total_load", total, Dim::FORCE, "Σ axle loads"));
            let length =
                positions.iter().copied().fold(0.0, f64::max) - positions.iter().copied().fold(f64::INFINITY, f64::min);
            out.push(dq("train.axle_span", length, Dim::LENGTH, "first to last axle"));
        }
        Some(TrainSpec::Vehicles(t)) => {
            out.push(DerivedQuantity {
                name: "train".into(),
                value: format!("{:?}", t.name),
                how: "multibody cars".into(),
            });
            out.push(DerivedQuantity {
                name: "train.car_count".into(),
                value: t.cars.len().to_string(),
                how: "consist".into(),
            });
            let bogies: usize = t
                .cars
                .iter()
                .map(|c| {
                    usize::from(matches!(c.front, CarEnd::Bogie(_))) + usize::from(matches!(c.rear, CarEnd::Bogie(_)))
                })
                .sum();
            out.push(DerivedQuantity {
                name: "train.bogie_count".into(),
                value: bogies.to_string(),
                how: "bogie ends named in the consist (a shared bogie counts once)".into(),
            });
            out.push(DerivedQuantity {
                name: "train.axle_count".into(),
                value: (2 * bogies).to_string(),
                how: "two per bogie".into(),
            });
            let body_mass: f64 = t.cars.iter().map(|c| c.mass).sum();
            out.push(dq("train.body_mass", body_mass, Dim::MASS, "Σ car-body masses"));
        }
        None => {}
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
        if let super::Analysis::Sweep { label, speeds, .. } = a {
            out.push(DerivedQuantity {
                name: format!("analysis.{label}.speed_count"),
                value: sweep_speeds(*speeds).len().to_string(),
                how: "start .. end step increment, both ends included".into(),
            });
        }
    }
    out
}

/// The text `hst show` prints.
pub fn show(resolved: &Resolved) -> String {
    let case = &resolved.case;
    let mut out = format!("case {:?}\n\nresolved values (SI)\n", case.title);
    let width = resolved
        .provenance
        .iter()
        .map(|p| p.path.chars().count())
        .max()
        .unwrap_or(0)
        .max(20);
    let vwidth = resolved
        .provenance
        .iter()
        .map(|p| p.value.chars().count())
        .max()
        .unwrap_or(0)
        .clamp(8, 28);
    for p in &resolved.provenance {
        out.push_str(&format!("  {:<width$}  {:<vwidth$}  {}\n", p.path, p.value, p.source));
    }
    out.push_str("\nderived quantities\n");
    let derived = derived_quantities(case);
    let width = derived.iter().map(|d| d.name.chars().count()).max().unwrap_or(0);
    let vwidth = derived
        .iter()
        .map(|d| d.value.chars().count())
        .max()
        .unwrap_or(0)
        .clamp(8, 28);
    for d in &derived {
        out.push_str(&format!("  {:<width$}  {:<vwidth$}  {}\n", d.name, d.value, d.how));
    }
    out.push_str(&format!("\nanalyses: {}\n", case.analyses.len()));
    for a in &case.analyses {
        out.push_str(&format!("  {}\n", a.label()));
    }
    out
}
