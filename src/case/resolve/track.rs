//! The `track` block.

use super::Source;
use super::bridge::{MaterialRef, nan_material};
use super::reader::{Ctx, Reader};
use crate::case::library;
use crate::case::schema;
use crate::case::*;
use crate::dsl::diagnostic::{Diagnostic, Kind};
use crate::dsl::units::{Dim, format_si};

pub(super) fn resolve_track(ctx: &mut Ctx, top: &Reader, material: &MaterialRef, slab_width: f64) -> Track {
    let r = top.block(ctx, "track");
    let r = r.as_ref();
    let approach = r.map_or(f64::NAN, |r| r.quantity(ctx, "approach"));
    let gauge = r.map_or(f64::NAN, |r| r.quantity(ctx, "gauge"));

    let rail_r = r.and_then(|r| r.block(ctx, "rail"));
    let rail_reader =
        rail_r.unwrap_or_else(|| Reader::empty(&schema::RAIL, r.map_or("track.rail".into(), |r| r.child_path("rail"))));
    let profile = rail_reader
        .library(ctx, "profile")
        .and_then(|(name, _)| library::rail(&name))
        .copied()
        .unwrap_or(library::RAILS[0]);
    let from_profile = |ctx: &mut Ctx, key: &str, value: f64, dim: Dim| {
        rail_reader.opt_quantity(ctx, key).unwrap_or_else(|| {
            ctx.record(
                rail_reader.child_path(key),
                format_si(value, dim),
                Source::Library(format!("{}: {}", profile.name, profile.source)),
            );
            value
        })
    };
    let ei = from_profile(ctx, "EI", profile.ei, Dim::BENDING_STIFFNESS);
    let mass = from_profile(ctx, "mass", profile.mass, Dim::MASS_PER_LENGTH);
    let rail = Rail {
        profile: profile.name.to_string(),
        ei,
        mass,
        head_width: profile.head_width,
    };

    let pad = match r.and_then(|r| r.block(ctx, "pad")) {
        Some(p) => Pad {
            k: p.quantity(ctx, "k"),
            c: p.quantity(ctx, "c"),
            thickness: p.quantity(ctx, "thickness"),
        },
        None => Pad {
            k: f64::NAN,
            c: f64::NAN,
            thickness: f64::NAN,
        },
    };
    let mut sleeper_span = r.map(|r| r.anchor.clone());
    let sleeper = match r.and_then(|r| r.block(ctx, "sleeper")) {
        Some(s) => Sleeper {
            length: s.quantity(ctx, "length"),
            width: s.quantity(ctx, "width"),
            height: s.quantity(ctx, "height"),
            mass: s.quantity(ctx, "mass"),
            spacing: s.quantity(ctx, "spacing"),
            model: {
                sleeper_span = Some(s.value("length").map_or(s.anchor.clone(), |v| v.span.clone()));
                if s.choice(ctx, "model") == "beam" {
                    SleeperModel::Beam
                } else {
                    SleeperModel::Rigid
                }
            },
        },
        None => Sleeper {
            length: f64::NAN,
            width: f64::NAN,
            height: f64::NAN,
            mass: f64::NAN,
            spacing: f64::NAN,
            model: SleeperModel::Rigid,
        },
    };
    let mut ballast_span = None;
    let ballast = match r.and_then(|r| r.block(ctx, "ballast")) {
        Some(b) => {
            ballast_span = Some(b.value("width").map_or(b.anchor.clone(), |v| v.span.clone()));
            Ballast {
                material: material(ctx, &b, "material"),
                width: b.quantity(ctx, "width"),
                height: b.quantity(ctx, "height"),
            }
        }
        None => Ballast {
            material: nan_material(),
            width: f64::NAN,
            height: f64::NAN,
        },
    };
    // The parts of the track must fit on each other and on the deck.
    let spacing = gauge + rail.head_width;
    if let Some(span) = ballast_span.clone()
        && slab_width > 0.0
        && ballast.width > slab_width + 1e-9
    {
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                format!(
                    "the ballast ({}) is wider than the slab ({})",
                    format_si(ballast.width, Dim::LENGTH),
                    format_si(slab_width, Dim::LENGTH)
                ),
                span,
                "ballast width",
            )
            .with_help("the ballast rests on the slab: make it at most as wide as `bridge.slab.width`"),
        );
    }
    if let (Some(span), Some(_)) = (sleeper_span.clone(), ballast_span.clone())
        && sleeper.length > ballast.width + 1e-9
    {
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                format!(
                    "the sleepers ({}) are longer than the ballast is wide ({})",
                    format_si(sleeper.length, Dim::LENGTH),
                    format_si(ballast.width, Dim::LENGTH)
                ),
                span,
                "sleeper length",
            )
            .with_help("the sleepers lie on the ballast: make `ballast.width` at least the sleeper length"),
        );
    }
    if let Some(span) = sleeper_span
        && spacing >= sleeper.length
    {
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                format!(
                    "the rails ({} apart: gauge + head width) do not both stand on the sleepers ({} long)",
                    format_si(spacing, Dim::LENGTH),
                    format_si(sleeper.length, Dim::LENGTH)
                ),
                span,
                "sleeper length",
            )
            .with_help("standard-gauge sleepers are 2.4-2.6 m long"),
        );
    }
    Track {
        approach,
        gauge,
        rail,
        pad,
        sleeper,
        ballast,
    }
}
