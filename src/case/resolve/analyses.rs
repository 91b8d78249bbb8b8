//! The `analysis` blocks, and the output points they refer to.

use std::collections::HashMap;

use super::Source;
use super::reader::{Ctx, Defined, Reader};
use super::soil::soil_setting;
use crate::case::library::{self, BuiltinPlace};
use crate::case::schema::RefKind;
use crate::case::*;
use crate::dsl::ast::{Ident, Span};
use crate::dsl::diagnostic::{Diagnostic, Kind, list_names, suggestion_help};

#[derive(Clone, Copy)]
pub(super) struct Geometry {
    pub(super) span: f64,
    pub(super) rail_spacing: f64,
}

fn builtin_point(name: &str, g: Geometry) -> Option<Point> {
    let (_, place, _) = library::POINTS.iter().find(|(n, _, _)| *n == name)?;
    let half = g.rail_spacing / 2.0;
    let (x, y, surface) = match *place {
        BuiltinPlace::DeckCentre(q) => (g.span * f64::from(q) / 4.0, 0.0, Surface::Deck),
        BuiltinPlace::DeckUnderRail(side) => (g.span / 2.0, half * f64::from(side), Surface::Deck),
        BuiltinPlace::RailMidspan(side) => (
            g.span / 2.0,
            half * f64::from(side),
            if side > 0 {
                Surface::LeftRail
            } else {
                Surface::RightRail
            },
        ),
        BuiltinPlace::BearingTop(line) => (g.span * f64::from(line), 0.0, Surface::BearingTop),
    };
    Some(Point {
        name: name.to_string(),
        x,
        y,
        surface,
    })
}

/// What a case has that its analyses may use.
#[derive(Clone, Copy)]
pub(super) struct Has {
    pub(super) soil: bool,
    pub(super) unevenness: bool,
    /// The bridge is a `beam`.
    pub(super) beam: bool,
}

/// One `analysis` block being read: its reader, its kind, and what the case has.
struct Block<'r, 'a> {
    r: &'r Reader<'a>,
    kind: &'r Ident,
    points: &'r Defined<Point>,
    receivers: &'r Defined<Receiver>,
    g: Geometry,
    has: Has,
    have_train: bool,
    /// The case's train is a moving-force train (axle loads only).
    point_force: bool,
}

pub(super) fn resolve_analyses(
    ctx: &mut Ctx,
    top: &Reader,
    points: &Defined<Point>,
    receivers: &Defined<Receiver>,
    g: Geometry,
    train: Option<&TrainSpec>,
    has: Has,
) -> Vec<Analysis> {
    let have_train = train.is_some();
    let point_force = train.is_some_and(TrainSpec::is_point_force);
    let mut out = Vec::new();
    let mut labels: HashMap<String, Span> = HashMap::new();
    for (kind, r) in top.named_blocks(ctx, "analysis") {
        let label = unique_label(ctx, &r, &kind, &mut labels);
        let b = Block {
            r: &r,
            kind: &kind,
            points,
            receivers,
            g,
            has,
            have_train,
            point_force,
        };
        let on_beam = has.beam;
        let analysis = match kind.name.as_str() {
            "modes" => Analysis::Modes {
                label,
                count: r.integer(ctx, "count").max(1) as usize,
                max_frequency: r.opt_quantity(ctx, "max_frequency"),
                convergence: r.boolean(ctx, "convergence"),
                soil: b.soil(ctx),
            },
            "receptance" if on_beam => {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        "`analysis receptance` loads the rails: it needs the 3D `bridge` and its `track`",
                        kind.span.clone(),
                        "not on a beam",
                    )
                    .with_help(
                        "remove it, or describe the bridge with `bridge { … }` and `track { … }` instead of `beam`",
                    ),
                );
                continue;
            }
            "receptance" => Analysis::Receptance {
                label,
                load: r.quantity(ctx, "load"),
                pulse: r.quantity(ctx, "pulse"),
                duration: r.quantity(ctx, "duration"),
                dt: r.quantity(ctx, "dt"),
                soil: b.soil(ctx),
                points: b.point_list(ctx),
            },
            "passage" => {
                // In the order of the keys in `hst show`: the speeds, the options, the receivers.
                let speeds = r.quantity_list(ctx, "speeds").unwrap_or_default();
                let mut options = b.passage_options(ctx);
                options.receivers = b.receiver_list(ctx, &options);
                Analysis::Passage { label, speeds, options }
            }
            "eurocode" => b.eurocode(ctx, label),
            // Refused beside a bridge (`ground::refuse_ground_items`).
            "ground" => continue,
            _ => {
                let s = r.range(ctx, "speeds").unwrap_or_else(|| vec![f64::NAN; 3]);
                Analysis::Sweep {
                    label,
                    speeds: [s[0], s[1], s.get(2).copied().unwrap_or(f64::NAN)],
                    options: b.passage_options(ctx),
                    limit: r.quantity(ctx, "limit"),
                }
            }
        };
        out.push(analysis);
    }
    out
}

/// The label of an analysis: the given one (an error if another analysis has it), or the kind's
/// name with a number added until it is unique. The label is entered in `labels`.
pub(super) fn unique_label(ctx: &mut Ctx, r: &Reader, kind: &Ident, labels: &mut HashMap<String, Span>) -> String {
    let given_label = r.text(ctx, "label");
    let mut label = given_label.clone().unwrap_or_else(|| kind.name.clone());
    if let Some(first) = labels.get(&label) {
        if given_label.is_some() {
            ctx.error(
                Diagnostic::new(
                    Kind::DuplicateName,
                    format!("two analyses are labelled `{label}`"),
                    r.key_span("label"),
                    "second label",
                )
                .with_label(first.clone(), "first label")
                .with_help("each analysis writes to a folder named by its label: make them different"),
            );
        } else {
            let mut n = 2;
            while labels.contains_key(&format!("{label}_{n}")) {
                n += 1;
            }
            label = format!("{label}_{n}");
        }
    }
    labels.insert(label.clone(), r.key_span("label"));
    label
}

impl Block<'_, '_> {
    /// The analysis's `soil` setting, an error if it asks for a soil the case does not have.
    fn soil(&self, ctx: &mut Ctx) -> SoilSetting {
        let r = self.r;
        let (on_beam, have_soil) = (self.has.beam, self.has.soil);
        let s = soil_setting(r.choice(ctx, "soil"));
        if s != SoilSetting::Off && on_beam {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "a `beam` stands on rigid supports: it has no soil",
                    r.value("soil").map_or(r.anchor.clone(), |v| v.span.clone()),
                    "soil on a beam",
                )
                .with_help(
                    "set `soil = off` (the default), or describe the bridge with `bridge { … }` to put it on the soil",
                ),
            );
        } else if s != SoilSetting::Off && !have_soil {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingBlock,
                    "this analysis uses the soil, but the case has no `soil` block",
                    r.value("soil").map_or(r.anchor.clone(), |v| v.span.clone()),
                    "needs `soil { … }`",
                )
                .with_help("add `soil { cs = …  cp = …  rho = … }`, or set `soil = off`"),
            );
        }
        s
    }

    /// The analysis's output points: built-in points and `point` blocks by name, the deck's
    /// midspan if none is given.
    fn point_list(&self, ctx: &mut Ctx) -> Vec<Point> {
        let (r, points, g) = (self.r, self.points, self.g);
        let on_beam = self.has.beam;
        let Some(refs) = r.ref_list(ctx, "points") else {
            ctx.record(r.child_path("points"), "[deck.midspan]".into(), Source::Default);
            return builtin_point("deck.midspan", g).into_iter().collect();
        };
        let mut out = Vec::new();
        for (name, span) in refs {
            if let Some(p) = builtin_point(&name, g) {
                if on_beam && (p.surface != Surface::Deck || p.y != 0.0) {
                    ctx.error(
                            Diagnostic::new(
                                Kind::Conflict,
                                format!("`{name}` is not on a beam: a beam has no rails, no width and no bearings"),
                                span,
                                "not on a beam",
                            )
                            .with_help(
                                "use deck.midspan, deck.quarter_span or deck.three_quarter_span (on the first span), or `point NAME { x = … }`",
                            ),
                        );
                    continue;
                }
                out.push(p);
                continue;
            }
            let builtins: Vec<&str> = library::POINTS.iter().map(|p| p.0).collect();
            if name.contains('.') {
                ctx.error(
                    Diagnostic::new(
                        Kind::UnknownLibraryItem,
                        format!("`{name}` is not a built-in output point"),
                        span,
                        "unknown point",
                    )
                    .with_help(suggestion_help(&name, &builtins)),
                );
                continue;
            }
            if let Some(p) = points.get(
                ctx,
                RefKind::Point,
                &name,
                &span,
                &format!(
                    "define it with `point {name} {{ x = …  y = … }}`, or use a built-in point: {}",
                    list_names(&builtins)
                ),
            ) {
                out.push(p);
            }
        }
        let names = format!(
            "[{}]",
            out.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join(", ")
        );
        ctx.record(r.child_path("points"), names.clone(), Source::Given(names));
        out
    }

    /// The options of a `passage` or `sweep` analysis, with the errors of a train, model,
    /// unevenness or soil the case cannot run.
    fn passage_options(&self, ctx: &mut Ctx) -> PassageOptions {
        let (r, kind) = (self.r, self.kind);
        let (on_beam, have_unevenness) = (self.has.beam, self.has.unevenness);
        if !self.have_train {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingBlock,
                    format!("`analysis {}` needs a train", kind.name),
                    kind.span.clone(),
                    "no train in the case",
                )
                .with_help("add `train = library.paper_hst` (or another library train) or a `train { … }` block"),
            );
        }
        let unevenness = r.boolean(ctx, "unevenness");
        if unevenness && on_beam {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "a `beam` carries moving forces: it has no rails to be uneven",
                    r.value("unevenness").map_or(r.anchor.clone(), |v| v.span.clone()),
                    "unevenness on a beam",
                )
                .with_help("set `unevenness = off`, or describe the bridge with `bridge { … }` and `track { … }`"),
            );
        } else if unevenness && !have_unevenness {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingBlock,
                    "`unevenness = on` but the case has no `unevenness` block",
                    r.value("unevenness").map_or(r.anchor.clone(), |v| v.span.clone()),
                    "needs `unevenness { … }`",
                )
                .with_help("add `unevenness { … }` (the defaults are the paper's PSD), or set `unevenness = off`"),
            );
        }
        let mut model = match r.choice(ctx, "model") {
            "force" => VehicleModel::Force,
            "mass" => VehicleModel::Mass,
            _ => VehicleModel::Multibody,
        };
        if on_beam {
            if r.given("model") && model != VehicleModel::Force {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        "a `beam` carries the train as moving forces",
                        r.value("model").map_or(kind.span.clone(), |v| v.span.clone()),
                        "vehicles on a beam",
                    )
                    .with_help(
                        "write `model = force` or leave `model` out; vehicles need the 3D `bridge` and its `track`",
                    ),
                );
            }
            model = VehicleModel::Force;
            ctx.replace(
                r.child_path("model"),
                "force".into(),
                Source::Derived("a beam carries the train as moving forces".into()),
            );
        }
        if self.point_force && model != VehicleModel::Force {
            let word = if model == VehicleModel::Mass {
                "mass"
            } else {
                "multibody"
            };
            let (span, label) = match r.value("model") {
                Some(v) => (v.span.clone(), format!("`{word}` needs vehicles")),
                None => (kind.span.clone(), format!("`model` defaults to `{word}`")),
            };
            ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        format!("the train is a moving-force train (axle loads only), so `model = {word}` cannot run"),
                        span,
                        label,
                    )
                    .with_help("write `model = force`, or use a train with cars (`library.paper_hst` or a `train { … }` block with `consist`)"),
                );
        }
        PassageOptions {
            model,
            soil: self.soil(ctx),
            unevenness,
            contact: if r.choice(ctx, "contact") == "hertz" {
                Contact::Hertz
            } else {
                Contact::Linear
            },
            contact_stiffness: r.quantity(ctx, "contact_stiffness"),
            dt: r.quantity(ctx, "dt"),
            free_vibration: r.quantity(ctx, "free_vibration"),
            solver: if r.choice(ctx, "solver") == "modal" {
                SolverChoice::Modal
            } else {
                SolverChoice::Full
            },
            modal_cutoff: r.quantity(ctx, "modal_cutoff"),
            points: self.point_list(ctx),
            receivers: Vec::new(),
        }
    }

    /// A passage's ground receivers (`receivers`, by name): none unless listed. They need the
    /// soil's boundary elements: `soil` on or both, and the full path (the modal path's soil is
    /// reduced to the footings' rigid motions and has no ground).
    fn receiver_list(&self, ctx: &mut Ctx, options: &PassageOptions) -> Vec<Receiver> {
        let Some(refs) = self.r.ref_list(ctx, "receivers") else {
            return Vec::new();
        };
        let span = self
            .r
            .value("receivers")
            .map_or(self.r.anchor.clone(), |v| v.span.clone());
        let conflict = |ctx: &mut Ctx, message: &str, label: &str, help: &str| {
            ctx.error(Diagnostic::new(Kind::Conflict, message, span.clone(), label).with_help(help));
        };
        if options.soil == SoilSetting::Off {
            conflict(
                ctx,
                "ground receivers need the soil, and this passage stands on the fixed base",
                "no ground on the fixed base",
                "write `soil = on` (or `both`), with a `soil` block",
            );
        } else if options.solver == SolverChoice::Modal {
            conflict(
                ctx,
                "ground receivers need the soil's boundary elements, and the modal path runs on the soil reduced to the footings' rigid motions",
                "no ground on the modal path",
                "write `solver = full` (the boundary elements march with the structure), or remove `receivers`",
            );
        }
        let out = refs
            .iter()
            .filter_map(|(name, span)| {
                self.receivers.get(
                    ctx,
                    RefKind::Receiver,
                    name,
                    span,
                    &format!("define it with `receiver {name} {{ x = …  y = … }}`: a point on the soil"),
                )
            })
            .collect::<Vec<Receiver>>();
        let names = format!(
            "[{}]",
            out.iter().map(|r| r.name.as_str()).collect::<Vec<_>>().join(", ")
        );
        ctx.record(self.r.child_path("receivers"), names.clone(), Source::Given(names));
        out
    }

    /// An `analysis eurocode` (EN 1990 A2 and EN 1991-2 dynamic check) named `label`.
    fn eurocode(&self, ctx: &mut Ctx, label: String) -> Analysis {
        use crate::case::{DeckType, TrackType};
        use crate::case::{EurocodeCheck, EurocodeDamping};
        let (r, kind) = (self.r, self.kind);
        let trains = r.train_set(ctx, "trains");
        if trains.case() && !self.have_train {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingBlock,
                    "`analysis eurocode` checks the case's train, but the case has none",
                    r.value("trains").map_or(kind.span.clone(), |v| v.span.clone()),
                    "no train in the case",
                )
                .with_help("add `train = library.paper_hst` (or another train), or set `trains = hslm_a`"),
            );
        }
        let deck = match r.choice(ctx, "deck") {
            "steel_composite" => DeckType::SteelComposite,
            "prestressed_concrete" => DeckType::PrestressedConcrete,
            _ => DeckType::ReinforcedConcrete,
        };
        Analysis::Eurocode(EurocodeCheck {
            label,
            line_speed: r.quantity(ctx, "line_speed"),
            from: r.quantity(ctx, "from"),
            step: r.quantity(ctx, "speed_step"),
            trains,
            track: if r.choice(ctx, "track") == "direct_fastening" {
                TrackType::DirectFastening
            } else {
                TrackType::Ballasted
            },
            damping: if r.choice(ctx, "damping") == "case" {
                EurocodeDamping::Case
            } else {
                EurocodeDamping::Table(deck)
            },
            dt: r.quantity(ctx, "dt"),
            free_vibration: r.quantity(ctx, "free_vibration"),
            solver: if r.choice(ctx, "solver") == "full" {
                SolverChoice::Full
            } else {
                SolverChoice::Modal
            },
            modal_cutoff: r.quantity(ctx, "modal_cutoff"),
            points: self.point_list(ctx),
        })
    }
}
