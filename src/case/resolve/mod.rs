//! Syntax tree to typed [`Case`]: units to SI, defaults filled in, references resolved, every
//! value checked against its physical range. All problems in a file are collected before any is
//! reported, so a user fixes a file in one pass.
//!
//! Values are read through [`Reader`], which knows the block's schema: it reports unknown and
//! duplicate keys when it is made, and each accessor converts, checks and records where the value
//! came from (given, default, library, derived) for `hst show`.

mod analyses;
mod beam;
mod bridge;
mod excitation;
mod ground;
mod reader;
mod soil;
mod track;
mod train;
mod value;

use super::schema::{self, RefKind};
use super::*;
use crate::dsl::ast::{File, ItemKind, Span};
use crate::dsl::diagnostic::{Diagnostic, Kind};
use analyses::{Geometry, Has, resolve_analyses};
use beam::resolve_beam_case;
use bridge::{nan_material, resolve_bridge};
use excitation::resolve_unevenness;
use reader::{Ctx, Defined, Reader};
use soil::resolve_soil;
use track::resolve_track;
use train::resolve_train;

/// Where a resolved value came from.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// Written in the file (the text as written is kept).
    Given(String),
    /// The schema's default.
    Default,
    /// A library item.
    Library(String),
    /// Computed from other values (how).
    Derived(String),
}

impl std::fmt::Display for Source {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Source::Given(text) => write!(f, "given ({text})"),
            Source::Default => write!(f, "default"),
            Source::Library(name) => write!(f, "library ({name})"),
            Source::Derived(how) => write!(f, "derived ({how})"),
        }
    }
}

/// One resolved value for `hst show`.
#[derive(Clone, Debug, PartialEq)]
pub struct Provenance {
    /// `bridge.slab.thickness`
    pub path: String,
    /// The value in SI with its unit.
    pub value: String,
    pub source: Source,
}

/// Where a block and the values written in it are in the source, for the rules checked after
/// resolution (`analysis::plan`), which point at the value they refuse.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct BlockSpans {
    /// The block's path (`bridge.mesh`, `analysis.eurocode`; analyses of one kind share it).
    pub path: String,
    /// The block's kind in the source.
    pub anchor: Span,
    /// Every key written in the block and its value's span.
    pub keys: Vec<(String, Span)>,
}

/// The spans of a case's blocks, in the order the resolver read them.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Spans {
    pub blocks: Vec<BlockSpans>,
}

impl Spans {
    /// The block of the `index`-th analysis (in the order of the case's analyses).
    pub fn analysis(&self, index: usize) -> Option<&BlockSpans> {
        self.blocks
            .iter()
            .filter(|b| b.path.starts_with("analysis."))
            .nth(index)
    }

    /// The `index`-th block read with `path` (0 for unique blocks).
    pub fn block(&self, path: &str, index: usize) -> Option<&BlockSpans> {
        self.blocks.iter().filter(|b| b.path == path).nth(index)
    }
}

impl BlockSpans {
    /// The span of `key`'s value if it was written, else the block's.
    pub fn key_or_block(&self, key: &str) -> Span {
        self.keys
            .iter()
            .find(|(k, _)| k == key)
            .map_or(self.anchor.clone(), |(_, s)| s.clone())
    }

    /// Whether `key` was written in the block.
    pub fn given(&self, key: &str) -> bool {
        self.keys.iter().any(|(k, _)| k == key)
    }
}

/// A resolved case and the record of where each value came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    pub case: Case,
    pub provenance: Vec<Provenance>,
    pub spans: Spans,
}

/// A resolved case whose bridge is a beam, and the record of where each value came from.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedBeam {
    pub case: BeamCase,
    pub provenance: Vec<Provenance>,
    pub spans: Spans,
}

/// A resolved case of the half-space alone, and the record of where each value came from.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedGround {
    pub case: GroundCase,
    pub provenance: Vec<Provenance>,
    pub spans: Spans,
}

/// A resolved case of any kind: a 3D deck (`bridge` and `track`), a `beam`, or the half-space
/// alone (`soil` and `load`s).
#[derive(Clone, Debug, PartialEq)]
pub enum Loaded {
    Deck(Box<Resolved>),
    Beam(Box<ResolvedBeam>),
    Ground(Box<ResolvedGround>),
}

impl Loaded {
    /// The number of analyses the case declares.
    pub fn analysis_count(&self) -> usize {
        match self {
            Loaded::Deck(r) => r.case.analyses.len(),
            Loaded::Beam(r) => r.case.analyses.len(),
            Loaded::Ground(r) => r.case.analyses.len(),
        }
    }

    /// The case's title (its `# …` header line, or "untitled case").
    pub fn title(&self) -> &str {
        match self {
            Loaded::Deck(r) => &r.case.title,
            Loaded::Beam(r) => &r.case.title,
            Loaded::Ground(r) => &r.case.title,
        }
    }

    /// Where each value was written in the file, to locate a diagnostic about it.
    pub fn spans(&self) -> &Spans {
        match self {
            Loaded::Deck(r) => &r.spans,
            Loaded::Beam(r) => &r.spans,
            Loaded::Ground(r) => &r.spans,
        }
    }
}

/// Parses and resolves a case file's text whose bridge is the 3D deck.
pub fn load(source: &str) -> Result<Resolved, Vec<Diagnostic>> {
    let file = crate::dsl::parse::parse(source).map_err(|d| vec![d])?;
    resolve(&file)
}

/// Parses and resolves a case file's text of either kind.
pub fn load_any(source: &str) -> Result<Loaded, Vec<Diagnostic>> {
    let file = crate::dsl::parse::parse(source).map_err(|d| vec![d])?;
    resolve_any(&file)
}

/// Resolves a parsed file into a [`Case`], or every diagnostic found.
/// Resolves a case whose bridge is the 3D deck; a `beam` case is an error here.
pub fn resolve(file: &File) -> Result<Resolved, Vec<Diagnostic>> {
    match resolve_any(file)? {
        Loaded::Deck(r) => Ok(*r),
        Loaded::Beam(_) | Loaded::Ground(_) => Err(vec![
            Diagnostic::unlocated(
                Kind::Conflict,
                "the case describes no 3D deck (its bridge is a `beam`, or it is the half-space alone), and this needs one",
            )
            .with_help("describe the bridge with `bridge { … }` and `track { … }`"),
        ]),
    }
}

/// Resolves a case of either kind: a `beam` block makes it a beam case.
pub fn resolve_any(file: &File) -> Result<Loaded, Vec<Diagnostic>> {
    let mut ctx = Ctx {
        diags: Vec::new(),
        prov: Vec::new(),
        spans: Spans::default(),
        seen_blocks: Default::default(),
    };
    let top = Reader::new(&mut ctx, &file.items, &schema::FILE, String::new(), 0..0);
    let title = file
        .items
        .iter()
        .find_map(|i| match &i.kind {
            ItemKind::Header(s) => Some(s.text.clone()),
            _ => None,
        })
        .unwrap_or_else(|| "untitled case".to_string());

    // Materials first: everything else refers to them.
    let mut materials = Defined::new();
    let mut material_list = Vec::new();
    for (name, r) in top.named_blocks(&mut ctx, "material") {
        let m = Material {
            name: name.name.clone(),
            e: r.quantity(&mut ctx, "E"),
            nu: r.quantity(&mut ctx, "nu"),
            rho: r.quantity(&mut ctx, "rho"),
        };
        material_list.push(m.clone());
        materials.insert(name.name.clone(), m, name.span.clone());
    }
    let material_ref = |ctx: &mut Ctx, r: &Reader, key: &str| -> Material {
        match r.reference(ctx, key) {
            Some((name, span)) => materials
                .get(
                    ctx,
                    RefKind::Material,
                    &name,
                    &span,
                    "define one with `material NAME { E = …  nu = …  rho = … }`",
                )
                .unwrap_or_else(nan_material),
            None => nan_material(),
        }
    };

    if ground::is_ground_case(&top) {
        let case = ground::resolve_ground_case(&mut ctx, &top, title);
        if !ctx.diags.is_empty() {
            ctx.diags.sort_by_key(|d| d.offset());
            return Err(ctx.diags);
        }
        return Ok(Loaded::Ground(Box::new(ResolvedGround {
            case,
            provenance: ctx.prov,
            spans: ctx.spans,
        })));
    }
    ground::refuse_ground_items(&mut ctx, &top);

    if let Some(r) = top.block(&mut ctx, "beam") {
        let case = resolve_beam_case(&mut ctx, &top, &r, file, title);
        if !ctx.diags.is_empty() {
            ctx.diags.sort_by_key(|d| d.offset());
            return Err(ctx.diags);
        }
        return Ok(Loaded::Beam(Box::new(ResolvedBeam {
            case,
            provenance: ctx.prov,
            spans: ctx.spans,
        })));
    }

    let errors_before = ctx.diags.len();
    let bridge = resolve_bridge(&mut ctx, &top, &material_ref);
    let bridge_valid = ctx.diags.len() == errors_before;
    // With errors in the bridge its slab width may be a placeholder: skip the checks against it.
    let slab_width = if bridge_valid { bridge.slab.width } else { f64::NAN };
    let track = resolve_track(&mut ctx, &top, &material_ref, slab_width);
    let soil = top.block(&mut ctx, "soil").map(|r| resolve_soil(&mut ctx, &r));
    let train = resolve_train(&mut ctx, &top, file);
    let unevenness = top
        .block(&mut ctx, "unevenness")
        .map(|r| resolve_unevenness(&mut ctx, &r));

    // User points, then the analyses that refer to them.
    let mut points = Defined::new();
    let mut point_list = Vec::new();
    for (name, r) in top.named_blocks(&mut ctx, "point") {
        let surface = match r.choice(&mut ctx, "on") {
            "left_rail" => Surface::LeftRail,
            "right_rail" => Surface::RightRail,
            _ => Surface::Deck,
        };
        let p = Point {
            name: name.name.clone(),
            x: r.quantity(&mut ctx, "x"),
            y: r.quantity(&mut ctx, "y"),
            surface,
        };
        point_list.push(p.clone());
        points.insert(name.name.clone(), p, name.span.clone());
    }
    let geometry = Geometry {
        span: bridge.span,
        rail_spacing: track.rail_spacing(),
    };
    // Ground receivers, for the passages on the soil.
    let (_, receivers) = ground::receivers(&mut ctx, &top);
    let analyses = resolve_analyses(
        &mut ctx,
        &top,
        &points,
        &receivers,
        geometry,
        train.as_ref(),
        Has {
            soil: soil.is_some(),
            unevenness: unevenness.is_some(),
            beam: false,
        },
    );

    if !ctx.diags.is_empty() {
        ctx.diags.sort_by_key(|d| d.offset());
        return Err(ctx.diags);
    }
    let case = Case {
        title,
        materials: material_list,
        bridge,
        track,
        soil,
        train,
        unevenness,
        points: point_list,
        analyses,
    };
    Ok(Loaded::Deck(Box::new(Resolved {
        case,
        provenance: ctx.prov,
        spans: ctx.spans,
    })))
}
