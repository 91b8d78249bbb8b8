//! The `beam` case: the beam, its points and its analyses.

use super::analyses::{Geometry, Has, resolve_analyses};
use super::reader::{Ctx, Defined, Reader};
use super::train::resolve_train;
use crate::case::*;
use crate::dsl::ast::File;
use crate::dsl::diagnostic::{Diagnostic, Kind};
use crate::dsl::units::Dim;

/// A case with a `beam` block: the beam, the train, the points along it and the analyses that
/// run on a beam; `bridge`, `track`, `soil` and `unevenness` have no place in it.
pub(super) fn resolve_beam_case(ctx: &mut Ctx, top: &Reader, r: &Reader, file: &File, title: String) -> BeamCase {
    for kind in ["bridge", "track", "soil", "unevenness"] {
        if let Some(b) = top.blocks.iter().find(|b| b.kind.name == kind) {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    format!("a case with a `beam` has no `{kind}`: the train's axle loads act on the beam itself"),
                    b.kind.span.clone(),
                    format!("`{kind}` beside `beam`"),
                )
                .with_label(r.anchor.clone(), "the bridge is this beam")
                .with_help(format!(
                    "remove the `{kind}` block, or describe the bridge with `bridge {{ … }}` and `track {{ … }}` instead of `beam`"
                )),
            );
        }
    }
    let beam = resolve_beam(ctx, r);
    let train = resolve_train(ctx, top, file);
    let length: f64 = beam.spans.iter().sum();
    let mut points = Defined::new();
    let mut point_list = Vec::new();
    for (name, p) in top.named_blocks(ctx, "point") {
        if p.given("on") && p.choice(ctx, "on") != "deck" {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "a beam has no rails: its points lie on the beam's axis",
                    p.value("on").map_or(p.anchor.clone(), |v| v.span.clone()),
                    "not on a beam",
                )
                .with_help("remove `on` (a point on a beam is given by `x` alone)"),
            );
        }
        let y = p.quantity(ctx, "y");
        if y != 0.0 && y.is_finite() {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "a beam has no width: its points lie on its axis, at y = 0",
                    p.value("y").map_or(p.anchor.clone(), |v| v.span.clone()),
                    "off the axis",
                )
                .with_help("remove `y` (a point on a beam is given by `x` alone)"),
            );
        }
        let x = p.quantity(ctx, "x");
        if x.is_finite() && length.is_finite() && !(0.0..=length).contains(&x) {
            ctx.error(
                Diagnostic::new(
                    Kind::OutOfRange,
                    format!("the point lies off the beam: x = {x} m, the beam runs from 0 to {length} m"),
                    p.value("x").map_or(p.anchor.clone(), |v| v.span.clone()),
                    "off the beam",
                )
                .with_help("x is measured along the beam from its first support"),
            );
        }
        let point = Point {
            name: name.name.clone(),
            x,
            y: 0.0,
            surface: Surface::Deck,
        };
        point_list.push(point.clone());
        points.insert(name.name.clone(), point, name.span.clone());
    }
    let geometry = Geometry {
        span: beam.spans.first().copied().unwrap_or(f64::NAN),
        rail_spacing: 0.0,
    };
    let has = Has {
        soil: false,
        unevenness: false,
        beam: true,
    };
    let analyses = resolve_analyses(ctx, top, &points, &Defined::new(), geometry, train.as_ref(), has);
    BeamCase {
        title,
        beam,
        train,
        points: point_list,
        analyses,
    }
}

fn resolve_beam(ctx: &mut Ctx, r: &Reader) -> BeamSpec {
    let spans = match (r.given("span"), r.given("spans")) {
        (true, true) => {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "give `span` or `spans`, not both",
                    r.key_span("span"),
                    "one span",
                )
                .with_label(r.key_span("spans"), "several spans")
                .with_help("`span = L` is a simply supported beam; `spans = [L1, L2, …]` a continuous one"),
            );
            vec![f64::NAN]
        }
        (true, false) => vec![r.opt_quantity(ctx, "span").unwrap_or(f64::NAN)],
        (false, true) => r.quantity_list(ctx, "spans").unwrap_or_else(|| vec![f64::NAN]),
        (false, false) => {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingKey,
                    "`beam` needs its `span` (or `spans`)",
                    r.anchor.clone(),
                    "no span",
                )
                .with_help(
                    "add `span = 15 m` for a simply supported beam, or `spans = [15 m, 15 m]` for a continuous one",
                ),
            );
            vec![f64::NAN]
        }
    };
    let mass = r.quantity(ctx, "mass");
    let zeta = r.quantity(ctx, "damping");
    let mut elements = r.integer(ctx, "elements").max(2) as usize;
    let total = elements.saturating_mul(spans.len());
    if total > MAX_BEAM_ELEMENTS {
        ctx.error(
            Diagnostic::new(
                Kind::OutOfRange,
                format!(
                    "{total} beam elements in all: at most {MAX_BEAM_ELEMENTS} (the beam's modes are solved densely)"
                ),
                r.value("elements").map_or(r.anchor.clone(), |v| v.span.clone()),
                "too many",
            )
            .with_help("20 elements a span give the first five frequencies to 1e-4; 100 are plenty"),
        );
        elements = 2;
    }
    let mut first_frequency = None;
    let ei = match (r.given("EI"), r.given("f1")) {
        (true, true) => {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "give `EI` or `f1`, not both",
                    r.key_span("EI"),
                    "stiffness",
                )
                .with_label(r.key_span("f1"), "frequency")
                .with_help("f1 sets EI: keep the one you know"),
            );
            f64::NAN
        }
        (true, false) => r.opt_quantity(ctx, "EI").unwrap_or(f64::NAN),
        (false, true) => {
            let f1 = r.opt_quantity(ctx, "f1").unwrap_or(f64::NAN);
            first_frequency = Some(f1);
            // One span: the closed form. Several: the FE beam's, which its builder finds on the
            // mesh it runs (`hst show` lists it among the derived values).
            let ei = match spans.as_slice() {
                [span] if span.is_finite() && *span > 0.0 && mass.is_finite() && f1.is_finite() => {
                    crate::case::derived::simply_supported_ei(*span, mass, f1)
                }
                _ => f64::NAN,
            };
            if ei.is_finite() {
                ctx.derived(r.child_path("EI"), ei, Dim::BENDING_STIFFNESS, "f1 = π/(2L²)·√(EI/m)");
            }
            ei
        }
        (false, false) => {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingKey,
                    "`beam` needs its bending stiffness `EI` (or its first frequency `f1`)",
                    r.anchor.clone(),
                    "no stiffness",
                )
                .with_help("add `EI = 7.7e9 N*m2`, or `f1 = 5 Hz`"),
            );
            f64::NAN
        }
    };
    BeamSpec {
        spans,
        mass_per_length: mass,
        ei,
        first_frequency,
        zeta,
        elements_per_span: elements,
    }
}

/// The most Euler-Bernoulli elements a beam may have over all its spans.
const MAX_BEAM_ELEMENTS: usize = 1000;
