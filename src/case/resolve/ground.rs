//! The half-space case: the `soil`, its `load`s and `receiver`s and `analysis ground`; a bridge,
//! a track, a train and the other analyses have no place in it.

use std::collections::HashMap;

use super::analyses::unique_label;
use super::reader::{Ctx, Defined, Reader};
use super::soil::resolve_soil;
use crate::case::schema::RefKind;
use crate::case::*;
use crate::dsl::diagnostic::{Diagnostic, Kind};

/// Whether the file is a half-space case: `load` blocks or an `analysis ground`, and neither a
/// `bridge` nor a `beam`.
pub(super) fn is_ground_case(top: &Reader) -> bool {
    let has = |kind: &str| top.blocks.iter().any(|b| b.kind.name == kind);
    let ground_analysis = top
        .blocks
        .iter()
        .any(|b| b.kind.name == "analysis" && b.name.as_ref().is_some_and(|n| n.name == "ground"));
    (has("load") || ground_analysis) && !has("bridge") && !has("beam")
}

/// In a case with a bridge or a beam: refuses its `load`s and `analysis ground`, and on a beam
/// (which has no soil) its `receiver`s; a bridge's passages write its receivers' ground motion.
pub(super) fn refuse_ground_items(ctx: &mut Ctx, top: &Reader) {
    let beam = top.blocks.iter().any(|b| b.kind.name == "beam");
    for b in &top.blocks {
        let ground_analysis = b.kind.name == "analysis" && b.name.as_ref().is_some_and(|n| n.name == "ground");
        if b.kind.name == "receiver" && beam {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "a `receiver` is a point on the soil, and a `beam` stands on rigid supports",
                    b.kind.span.clone(),
                    "no ground under a beam",
                )
                .with_help(
                    "describe the bridge with `bridge { … }` and a `soil` block for ground receivers, or remove it",
                ),
            );
        } else if b.kind.name == "load" || ground_analysis {
            let what = if ground_analysis {
                "analysis ground".to_string()
            } else {
                format!("`{}`", b.kind.name)
            };
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    format!("{what} belongs to a case of the half-space alone, and this case has a bridge"),
                    b.kind.span.clone(),
                    "not beside a bridge",
                )
                .with_help("write the half-space problem in a file of its own: a `soil`, its `load`s, `receiver`s and `analysis ground`"),
            );
        }
    }
}

/// The `receiver` blocks of a case, in order and by name.
pub(super) fn receivers(ctx: &mut Ctx, top: &Reader) -> (Vec<Receiver>, Defined<Receiver>) {
    let mut defined = Defined::new();
    let mut receivers = Vec::new();
    for (name, r) in top.named_blocks(ctx, "receiver") {
        let receiver = Receiver {
            name: name.name.clone(),
            x: r.quantity(ctx, "x"),
            y: r.quantity(ctx, "y"),
        };
        receivers.push(receiver.clone());
        defined.insert(name.name.clone(), receiver, name.span.clone());
    }
    (receivers, defined)
}

pub(super) fn resolve_ground_case(ctx: &mut Ctx, top: &Reader, title: String) -> GroundCase {
    for b in &top.blocks {
        let kind = b.kind.name.as_str();
        let foreign = matches!(kind, "track" | "train" | "unevenness" | "point" | "material")
            || (kind == "analysis" && b.name.as_ref().is_some_and(|n| n.name != "ground"));
        if foreign {
            let what = match (&b.name, kind) {
                (Some(n), "analysis") => format!("analysis {}", n.name),
                _ => format!("`{kind}`"),
            };
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    format!("a case of the half-space alone has no {what}: it has no bridge"),
                    b.kind.span.clone(),
                    "no bridge here",
                )
                .with_help("a half-space case holds a `soil`, its `load`s, `receiver`s and `analysis ground`; describe a bridge with `bridge { … }` or `beam { … }` in another case"),
            );
        }
    }
    if top.value("train").is_some() {
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                "a case of the half-space alone has no train",
                top.key_span("train"),
                "no bridge here",
            )
            .with_help("remove `train`, or describe a bridge with `bridge { … }` or `beam { … }`"),
        );
    }
    let soil = match top.block(ctx, "soil") {
        Some(r) => resolve_soil(ctx, &r),
        None => {
            ctx.error(
                Diagnostic::unlocated(
                    Kind::MissingBlock,
                    "a case of the half-space alone needs a `soil` block",
                )
                .with_help("add `soil { cs = …  nu = …  rho = … }`"),
            );
            nan_soil()
        }
    };
    let loads: Vec<GroundLoad> = top
        .named_blocks(ctx, "load")
        .into_iter()
        .map(|(name, r)| resolve_load(ctx, &r, name.name.clone()))
        .collect();
    let (receivers, defined) = receivers(ctx, top);
    let mut analyses = Vec::new();
    let mut labels: HashMap<String, _> = HashMap::new();
    for (kind, r) in top.named_blocks(ctx, "analysis") {
        if kind.name != "ground" {
            continue;
        }
        let label = unique_label(ctx, &r, &kind, &mut labels);
        let mut chosen = match r.ref_list(ctx, "receivers") {
            Some(refs) => refs
                .iter()
                .filter_map(|(name, span)| {
                    defined.get(
                        ctx,
                        RefKind::Receiver,
                        name,
                        span,
                        "define one with `receiver NAME { x = …  y = … }`",
                    )
                })
                .collect(),
            None => receivers.clone(),
        };
        if let (Some(radii), Some(first)) = (r.quantity_list(ctx, "radii"), loads.first()) {
            chosen.extend(radii.iter().map(|&radius| Receiver {
                name: format!("r_{radius}m"),
                x: first.x + radius,
                y: first.y,
            }));
        }
        if chosen.is_empty() {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingKey,
                    "the analysis has no receiver",
                    kind.span.clone(),
                    "nothing to write",
                )
                .with_help("define `receiver NAME { x = …  y = … }` blocks, or give `radii = [1 m, 2 m]`"),
            );
        }
        analyses.push(GroundAnalysis {
            label,
            duration: r.opt_quantity(ctx, "duration"),
            receivers: chosen,
        });
    }
    if loads.is_empty() {
        ctx.error(
            Diagnostic::unlocated(
                Kind::MissingBlock,
                "a case of the half-space alone needs a `load` block",
            )
            .with_help("add `load NAME { x = 0 m  force = -1 kN }`"),
        );
    }
    GroundCase {
        title,
        soil,
        loads,
        receivers,
        analyses,
    }
}

fn nan_soil() -> Soil {
    Soil {
        cs: f64::NAN,
        cp: f64::NAN,
        nu: f64::NAN,
        rho: f64::NAN,
        damping: 0.0,
        beta: f64::NAN,
        element_size: f64::NAN,
        extent: f64::NAN,
        layout: SoilLayout::Fitted,
    }
}

/// A `load` block: its shape (both sizes zero or both positive) and its history with the keys
/// that history needs.
fn resolve_load(ctx: &mut Ctx, r: &Reader, name: String) -> GroundLoad {
    let size = [r.quantity(ctx, "size_x"), r.quantity(ctx, "size_y")];
    if (size[0] > 0.0) != (size[1] > 0.0) {
        let key = if size[0] > 0.0 { "size_y" } else { "size_x" };
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                "a patch needs both `size_x` and `size_y`; a point load neither",
                r.key_span(key),
                "zero width",
            )
            .with_help("give both sizes for a uniform load on a rectangle, or leave both out for a point load"),
        );
    }
    let direction = match r.choice(ctx, "direction") {
        "x" => 0,
        "y" => 1,
        _ => 2,
    };
    let needs = |ctx: &mut Ctx, key: &str, history: &str| {
        if !r.given(key) {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingKey,
                    format!("a `{history}` load needs `{key}`"),
                    r.key_span("history"),
                    format!("`{key}` missing"),
                )
                .with_help(format!("add `{key} = …` to the load")),
            );
        }
    };
    let history = match r.choice(ctx, "history") {
        "pulse" => {
            needs(ctx, "length", "pulse");
            LoadHistory::Pulse {
                length: r.opt_quantity(ctx, "length").unwrap_or(f64::NAN),
            }
        }
        "harmonic" => {
            needs(ctx, "frequency", "harmonic");
            LoadHistory::Harmonic {
                frequency: r.opt_quantity(ctx, "frequency").unwrap_or(f64::NAN),
            }
        }
        "table" => {
            needs(ctx, "times", "table");
            needs(ctx, "values", "table");
            let times = r.quantity_list(ctx, "times").unwrap_or_default();
            let values = r.quantity_list(ctx, "values").unwrap_or_default();
            check_table(ctx, r, &times, &values);
            LoadHistory::Table { times, values }
        }
        _ => LoadHistory::Step,
    };
    GroundLoad {
        name,
        x: r.quantity(ctx, "x"),
        y: r.quantity(ctx, "y"),
        size,
        direction,
        force: r.quantity(ctx, "force"),
        history,
    }
}

fn check_table(ctx: &mut Ctx, r: &Reader, times: &[f64], values: &[f64]) {
    if times.is_empty() || values.is_empty() {
        return;
    }
    if times.len() != values.len() {
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                format!("the table has {} times and {} values", times.len(), values.len()),
                r.key_span("values"),
                "not one value a time",
            )
            .with_label(r.key_span("times"), "the times")
            .with_help("give one value for each time"),
        );
    }
    if let Some(i) = times.windows(2).position(|w| !(w[1] > w[0])) {
        ctx.error(
            Diagnostic::new(
                Kind::OutOfRange,
                format!(
                    "the table's times must ascend: {} s follows {} s",
                    times[i + 1],
                    times[i]
                ),
                r.key_span("times"),
                "not ascending",
            )
            .with_help("list the times from the earliest"),
        );
    }
}
