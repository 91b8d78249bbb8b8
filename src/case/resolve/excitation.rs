//! The `unevenness` block: the rails' random unevenness.

use super::Source;
use super::reader::{Ctx, Reader};
use crate::case::*;
use crate::dsl::diagnostic::{Diagnostic, Kind};
use crate::dsl::units::{Dim, format_si};

pub(super) fn resolve_unevenness(ctx: &mut Ctx, r: &Reader) -> Unevenness {
    let psd_word = r.choice(ctx, "psd");
    let power_law_keys = ["S0", "k0", "w"];
    if psd_word != "power_law" {
        for key in power_law_keys {
            if r.given(key) {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        format!("`{key}` does not apply to `psd = {psd_word}`"),
                        r.key_span(key),
                        "not used",
                    )
                    .with_help("`S0`, `k0` and `w` belong to `psd = power_law`"),
                );
            }
        }
    }
    let class = r.text(ctx, "class");
    let class_span = r.value("class").map_or(r.anchor.clone(), |v| v.span.clone());
    let needs_class = matches!(psd_word, "iso8608" | "fra");
    if !needs_class && class.is_some() {
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                format!("`class` does not apply to `psd = {psd_word}`"),
                r.key_span("class"),
                "not used",
            )
            .with_help("`class` belongs to `psd = iso8608` (A-H) and `psd = fra` (1-6)"),
        );
    }
    let psd = match psd_word {
        "iso8608" => {
            let c = class.as_deref().and_then(|c| {
                let ch = c.chars().next()?.to_ascii_uppercase();
                (c.len() == 1 && ('A'..='H').contains(&ch)).then_some(ch)
            });
            if c.is_none() {
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        "ISO 8608 needs a class `A` … `H`",
                        class_span,
                        "class A-H",
                    )
                    .with_help("add `class = A` (smoothest) … `class = H`"),
                );
            }
            Psd::Iso8608 {
                class: c.unwrap_or('A'),
            }
        }
        "fra" => {
            let c = class
                .as_deref()
                .and_then(|c| c.parse::<u8>().ok())
                .filter(|c| (1..=6).contains(c));
            if c.is_none() {
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        "the FRA spectrum needs a track class `1` … `6`",
                        class_span,
                        "class 1-6",
                    )
                    .with_help("add `class = 6` (best track) … `class = 1`"),
                );
            }
            Psd::Fra { class: c.unwrap_or(6) }
        }
        "german_low" => Psd::GermanLow,
        "german_high" => Psd::GermanHigh,
        _ => Psd::PowerLaw {
            s0: r.quantity(ctx, "S0"),
            k0: r.quantity(ctx, "k0"),
            w: r.quantity(ctx, "w"),
        },
    };
    let band = if r.given("band") {
        if r.given("wavelengths") {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "give `band` or `wavelengths`, not both",
                    r.key_span("band"),
                    "wavenumbers",
                )
                .with_label(r.key_span("wavelengths"), "wavelengths")
                .with_help("both set the same band: k = 2π/λ"),
            );
        }
        let b = r.range(ctx, "band").unwrap_or_else(|| vec![f64::NAN, f64::NAN]);
        [b[0], b[1]]
    } else {
        let w = r.range(ctx, "wavelengths").unwrap_or_else(|| vec![f64::NAN, f64::NAN]);
        let two_pi = 2.0 * std::f64::consts::PI;
        let band = [two_pi / w[1], two_pi / w[0]];
        ctx.record(
            r.child_path("band"),
            format!(
                "{} .. {}",
                format_si(band[0], Dim::WAVENUMBER),
                format_si(band[1], Dim::WAVENUMBER)
            ),
            Source::Derived("2π / wavelengths".into()),
        );
        band
    };
    let amplitudes = if r.choice(ctx, "amplitudes") == "random" {
        Amplitudes::Random
    } else {
        Amplitudes::Deterministic
    };
    Unevenness {
        psd,
        band,
        harmonics: r.integer(ctx, "harmonics").max(1) as usize,
        seed: r.integer(ctx, "seed").max(0) as u64,
        amplitudes,
    }
}
