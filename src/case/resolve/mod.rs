//! Syntax tree to typed [`Case`]: units to SI, defaults filled in, references resolved, every
//! value checked against its physical range. All problems in a file are collected before any is
//! reported, so a user fixes a file in one pass.
//!
//! Values are read through [`Reader`], which knows the block's schema: it reports unknown and
//! duplicate keys when it is made, and each accessor converts, checks and records where the value
//! came from (given, default, library, derived) for `hst show`.

use std::collections::{BTreeMap, HashMap};

use super::library::{self, BuiltinPlace};
use super::schema::{self, BlockSchema, Check, Fallback, Field, LibKind, NameRule, RefKind, Ty};
use super::*;
use crate::dsl::ast::{self, Assignment, Block, File, Item, ItemKind, Quantity, Span, Value, ValueKind};
use crate::dsl::diagnostic::{Diagnostic, Kind, did_you_mean, list_names, suggestion_help};
use crate::dsl::units::{Dim, UnitError, format_si, parse_unit};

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

/// A resolved case of either kind: a 3D deck (`bridge` and `track`) or a `beam`.
#[derive(Clone, Debug, PartialEq)]
pub enum Loaded {
    Deck(Box<Resolved>),
    Beam(Box<ResolvedBeam>),
}

impl Loaded {
    /// The number of analyses the case declares.
    pub fn analysis_count(&self) -> usize {
        match self {
            Loaded::Deck(r) => r.case.analyses.len(),
            Loaded::Beam(r) => r.case.analyses.len(),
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

struct Ctx {
    diags: Vec<Diagnostic>,
    prov: Vec<Provenance>,
    spans: Spans,
    /// (path, anchor start) of the blocks in `spans`: a block read twice is listed once.
    seen_blocks: std::collections::HashSet<(String, usize)>,
}

impl Ctx {
    fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    fn record(&mut self, path: String, value: String, source: Source) {
        self.prov.push(Provenance { path, value, source });
    }

    /// Replaces the recorded value of `path` (or records it).
    fn replace(&mut self, path: String, value: String, source: Source) {
        match self.prov.iter_mut().find(|p| p.path == path) {
            Some(p) => {
                p.value = value;
                p.source = source;
            }
            None => self.record(path, value, source),
        }
    }

    fn derived(&mut self, path: String, value: f64, dim: Dim, how: &str) {
        self.record(path, format_si(value, dim), Source::Derived(how.to_string()));
    }
}

/// A block (or the file) seen through its schema.
struct Reader<'a> {
    schema: &'static BlockSchema,
    path: String,
    assigns: BTreeMap<&'a str, &'a Assignment>,
    blocks: Vec<&'a Block>,
    /// Where "missing key" errors point: the block's kind (or the file's start).
    anchor: Span,
    /// Keys and block kinds that a did-you-mean has already pointed to: their absence is not
    /// reported again.
    suggested: Vec<&'static str>,
}

const BOOL_WORDS: &[(&str, bool)] = &[
    ("on", true),
    ("off", false),
    ("true", true),
    ("false", false),
    ("yes", true),
    ("no", false),
];

fn field_doc_hint(field: &Field) -> String {
    let key = field.key;
    let doc = field.doc.trim_end_matches('.');
    // "Young's modulus" stays, "Number of beams" becomes "number of beams".
    let mut chars = doc.chars();
    let doc = match (chars.next(), chars.next()) {
        (Some(a), Some(b))
            if a.is_uppercase()
                && b.is_lowercase()
                && !["Young", "Poisson", "Rayleigh", "Euler"]
                    .iter()
                    .any(|n| doc.starts_with(n)) =>
        {
            format!("{}{}", a.to_lowercase(), &doc[a.len_utf8()..])
        }
        _ => doc.to_string(),
    };
    match field.ty {
        Ty::Quantity(d) if d != Dim::NONE => format!("`{key}`: {doc}, in {}", d.si_unit()),
        Ty::Quantity(_) => format!("`{key}`: {doc}, a plain number"),
        Ty::Integer => format!("`{key}`: {doc}, a whole number"),
        Ty::Ref(k) => format!(
            "`{key}`: {doc}; write `{key} = NAME` with NAME a {} defined in the file",
            k.describe()
        ),
        Ty::RefList(k) => format!("`{key}`: {doc}; write `{key} = [a, b]` with names of {}s", k.describe()),
        Ty::IntegerList => format!("`{key}`: {doc}; write `{key} = [1, 4]`"),
        Ty::QuantityList(d) => format!("`{key}`: {doc}; write `{key} = [… {u}, … {u}]`", u = d.si_unit()),
        _ => format!("`{key}`: {doc}"),
    }
}

impl<'a> Reader<'a> {
    fn new(ctx: &mut Ctx, items: &'a [Item], schema: &'static BlockSchema, path: String, anchor: Span) -> Self {
        let mut assigns: BTreeMap<&'a str, &'a Assignment> = BTreeMap::new();
        let mut suggested: Vec<&'static str> = Vec::new();
        let mut blocks: Vec<&'a Block> = Vec::new();
        // The first block of each kind, for "appears twice" (a map: files may hold many blocks).
        let mut first_of_kind: BTreeMap<&'a str, &'a Block> = BTreeMap::new();
        let field_keys: Vec<&str> = schema.fields.iter().map(|f| f.key).collect();
        let mut block_kinds: Vec<&str> = schema.blocks.iter().map(|b| b.kind).collect();
        block_kinds.dedup();
        let place = if path.is_empty() {
            "at the top level".to_string()
        } else {
            format!("in `{path}`")
        };
        for item in items {
            match &item.kind {
                ItemKind::Header(s) => {
                    if !path.is_empty() {
                        ctx.error(Diagnostic::new(
                            Kind::Syntax,
                            "`case` belongs at the top of the file",
                            s.span.clone(),
                            "here",
                        ));
                    }
                }
                ItemKind::Assign(a) => {
                    let key = a.key.name.as_str();
                    if schema.field(key).is_none() {
                        let d = unknown_item(
                            Unknown::Key,
                            key,
                            &a.key.span,
                            &place,
                            &path,
                            &field_keys,
                            &block_kinds,
                            &mut suggested,
                        );
                        ctx.error(d);
                        continue;
                    }
                    if let Some(first) = assigns.get(key) {
                        ctx.error(
                            Diagnostic::new(
                                Kind::DuplicateKey,
                                format!("`{key}` is given twice {place}"),
                                a.key.span.clone(),
                                "second value",
                            )
                            .with_label(first.key.span.clone(), "first value")
                            .with_help("remove one of them"),
                        );
                        continue;
                    }
                    assigns.insert(key, a);
                }
                ItemKind::Block(b) => {
                    let kind = b.kind.name.as_str();
                    let mut candidates = schema.children(kind).peekable();
                    if candidates.peek().is_none() {
                        let d = unknown_item(
                            Unknown::Block,
                            kind,
                            &b.kind.span,
                            &place,
                            &path,
                            &block_kinds,
                            &field_keys,
                            &mut suggested,
                        );
                        ctx.error(d);
                        continue;
                    }
                    let variants: Vec<&'static BlockSchema> = candidates.collect();
                    let child = variants[0];
                    if child.variant.is_some() {
                        let names: Vec<&str> = variants.iter().filter_map(|v| v.variant).collect();
                        match &b.name {
                            None => {
                                ctx.error(
                                    Diagnostic::new(
                                        Kind::BlockName,
                                        format!("`{kind}` needs its kind"),
                                        b.kind.span.clone(),
                                        "which analysis?",
                                    )
                                    .with_help(format!(
                                        "write `{kind} KIND {{ … }}` with KIND one of {}",
                                        list_names(&names)
                                    )),
                                );
                                continue;
                            }
                            Some(n) if !names.contains(&n.name.as_str()) => {
                                ctx.error(
                                    Diagnostic::new(
                                        Kind::UnknownBlock,
                                        format!("unknown {kind} kind `{}`", n.name),
                                        n.span.clone(),
                                        "unknown kind",
                                    )
                                    .with_help(suggestion_help(&n.name, &names)),
                                );
                                continue;
                            }
                            _ => {}
                        }
                    } else {
                        match (&b.name, child.name) {
                            (None, NameRule::Required) => {
                                ctx.error(
                                    Diagnostic::new(
                                        Kind::BlockName,
                                        format!("`{kind}` needs a name"),
                                        b.kind.span.clone(),
                                        "name missing",
                                    )
                                    .with_help(format!("write `{kind} NAME {{ … }}`; other items refer to it by NAME")),
                                );
                                continue;
                            }
                            (Some(n), NameRule::None) => {
                                ctx.error(
                                    Diagnostic::new(
                                        Kind::BlockName,
                                        format!("`{kind}` takes no name"),
                                        n.span.clone(),
                                        "unexpected name",
                                    )
                                    .with_help(format!("write `{kind} {{ … }}`")),
                                );
                                // The block is still read, so its contents are checked too.
                            }
                            _ => {}
                        }
                        if !child.repeat
                            && let Some(first) = first_of_kind.get(kind)
                        {
                            ctx.error(
                                Diagnostic::new(
                                    Kind::DuplicateBlock,
                                    format!("block `{kind}` appears twice {place}"),
                                    b.kind.span.clone(),
                                    "second block",
                                )
                                .with_label(first.kind.span.clone(), "first block")
                                .with_help("merge the two blocks into one"),
                            );
                            continue;
                        }
                    }
                    first_of_kind.entry(kind).or_insert(b);
                    blocks.push(b);
                }
            }
        }
        if ctx.seen_blocks.insert((path.clone(), anchor.start)) {
            ctx.spans.blocks.push(BlockSpans {
                path: path.clone(),
                anchor: anchor.clone(),
                keys: assigns
                    .iter()
                    .map(|(k, a)| (k.to_string(), a.value.span.clone()))
                    .collect(),
            });
        }
        Reader {
            schema,
            path,
            assigns,
            blocks,
            anchor,
            suggested,
        }
    }

    /// A reader of an absent block: every key takes its default.
    fn empty(schema: &'static BlockSchema, path: String) -> Reader<'static> {
        Reader {
            schema,
            path,
            assigns: BTreeMap::new(),
            blocks: Vec::new(),
            anchor: 0..0,
            suggested: Vec::new(),
        }
    }

    fn child_path(&self, name: &str) -> String {
        if self.path.is_empty() {
            name.to_string()
        } else {
            format!("{}.{name}", self.path)
        }
    }

    fn field(&self, key: &str) -> &'static Field {
        match self.schema.field(key) {
            Some(f) => f,
            None => {
                debug_assert!(false, "schema of `{}` has no key `{key}`", self.schema.kind);
                &UNKNOWN_FIELD
            }
        }
    }

    fn value(&self, key: &str) -> Option<&'a Value> {
        self.assigns.get(key).map(|a| &a.value)
    }

    fn given(&self, key: &str) -> bool {
        self.assigns.contains_key(key)
    }

    fn key_span(&self, key: &str) -> Span {
        self.assigns
            .get(key)
            .map_or(self.anchor.clone(), |a| a.key.span.clone())
    }

    fn missing(&self, ctx: &mut Ctx, key: &str) {
        if self.suggested.contains(&key) {
            return;
        }
        let field = self.field(key);
        let place = if self.path.is_empty() {
            "the case".to_string()
        } else {
            format!("`{}`", self.path)
        };
        ctx.error(
            Diagnostic::new(
                Kind::MissingKey,
                format!("{place} needs `{key}`"),
                self.anchor.clone(),
                format!("`{key}` missing here"),
            )
            .with_help(format!("add `{key} = …` ({})", field.doc.trim_end_matches('.'))),
        );
    }

    fn wrong_type(&self, ctx: &mut Ctx, key: &str, v: &Value, expected: &str) {
        ctx.error(
            Diagnostic::new(
                Kind::WrongType,
                format!("`{key}` expects {expected}, found {}", v.kind.describe()),
                v.span.clone(),
                format!("expected {expected}"),
            )
            .with_help(field_doc_hint(self.field(key))),
        );
    }

    /// A quantity field in SI; NaN if it is absent without a default, or wrong.
    fn quantity(&self, ctx: &mut Ctx, key: &str) -> f64 {
        self.opt_quantity(ctx, key).unwrap_or(f64::NAN)
    }

    /// A quantity field if given (or defaulted); reports a missing required one.
    fn opt_quantity(&self, ctx: &mut Ctx, key: &str) -> Option<f64> {
        let field = self.field(key);
        let Ty::Quantity(dim) = field.ty else {
            debug_assert!(false, "`{key}` is not a quantity");
            return None;
        };
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => {
                let ValueKind::Quantity(q) = &v.kind else {
                    self.wrong_type(ctx, key, v, &format!("a {}", dim_expectation(dim)));
                    return Some(f64::NAN);
                };
                let x = convert(ctx, q, dim, key)?;
                if !check_value(ctx, field, x, dim, q) {
                    return Some(f64::NAN);
                }
                ctx.record(path, format_si(x, dim), Source::Given(ast_text(q)));
                Some(x)
            }
            None => match field.default {
                Fallback::Si(x) => {
                    ctx.record(path, format_si(x, dim), Source::Default);
                    Some(x)
                }
                Fallback::Required => {
                    self.missing(ctx, key);
                    Some(f64::NAN)
                }
                _ => None,
            },
        }
    }

    /// A whole number.
    fn integer(&self, ctx: &mut Ctx, key: &str) -> i64 {
        let field = self.field(key);
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => match integer_of(v) {
                Some(n) => {
                    if let Some(min) = below_minimum(ctx, field, n, &v.span, "") {
                        return min;
                    }
                    ctx.record(path, n.to_string(), Source::Given(n.to_string()));
                    n
                }
                None if too_large_integer(ctx, field, v) => 0,
                None => {
                    self.wrong_type(ctx, key, v, "a whole number");
                    0
                }
            },
            None => match field.default {
                Fallback::Si(x) => {
                    ctx.record(path, format!("{x}"), Source::Default);
                    x as i64
                }
                Fallback::Required => {
                    self.missing(ctx, key);
                    0
                }
                _ => 0,
            },
        }
    }

    /// The word of a `Choice` field, one of the schema's words.
    fn choice(&self, ctx: &mut Ctx, key: &str) -> &'static str {
        let field = self.field(key);
        let (Ty::Choice(words) | Ty::TrainSet(words)) = field.ty else {
            debug_assert!(false, "`{key}` is not a choice");
            return "";
        };
        let default = match field.default {
            Fallback::Word(w) => w,
            _ => words[0],
        };
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => {
                let word = single_word(v);
                match word.as_deref().and_then(|w| words.iter().find(|c| **c == w)) {
                    Some(c) => {
                        ctx.record(path, c.to_string(), Source::Given(c.to_string()));
                        c
                    }
                    None => {
                        match word {
                            Some(w) => ctx.error(
                                Diagnostic::new(
                                    Kind::UnknownWord,
                                    format!("`{w}` is not a value of `{key}`"),
                                    v.span.clone(),
                                    "unknown value",
                                )
                                .with_help(suggestion_help(&w, words)),
                            ),
                            None => self.wrong_type(ctx, key, v, &format!("one of {}", list_names(words))),
                        }
                        default
                    }
                }
            }
            None => {
                ctx.record(path, default.to_string(), Source::Default);
                default
            }
        }
    }

    fn boolean(&self, ctx: &mut Ctx, key: &str) -> bool {
        let field = self.field(key);
        let default = matches!(field.default, Fallback::Word("on"));
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => match single_word(v).and_then(|w| BOOL_WORDS.iter().find(|(n, _)| *n == w)) {
                Some((_, b)) => {
                    ctx.record(path, on_off(*b).to_string(), Source::Given(on_off(*b).to_string()));
                    *b
                }
                None => {
                    self.wrong_type(ctx, key, v, "`on` or `off`");
                    default
                }
            },
            None => {
                ctx.record(path, on_off(default).to_string(), Source::Default);
                default
            }
        }
    }

    /// A plain name (reference) with its span.
    fn reference(&self, ctx: &mut Ctx, key: &str) -> Option<(String, Span)> {
        match self.value(key) {
            Some(v) => match (&v.kind, v.as_path()) {
                (ValueKind::Reference(parts), Some(p)) if parts.len() == 1 => Some((p, v.span.clone())),
                _ => {
                    self.wrong_type(ctx, key, v, "a name");
                    None
                }
            },
            None => {
                if self.field(key).default == Fallback::Required {
                    self.missing(ctx, key);
                }
                None
            }
        }
    }

    /// A `library.NAME` value checked against the library; the name without `library.`.
    fn library(&self, ctx: &mut Ctx, key: &str) -> Option<(String, Span)> {
        let field = self.field(key);
        let Ty::Library(lib) = field.ty else {
            debug_assert!(false, "`{key}` is not a library field");
            return None;
        };
        let names: Vec<&str> = match lib {
            LibKind::Train => library::TRAINS.iter().map(|t| t.0).collect(),
            LibKind::Rail => library::RAILS.iter().map(|r| r.name).collect(),
        };
        let what = match lib {
            LibKind::Train => "train",
            LibKind::Rail => "rail profile",
        };
        let path = self.child_path(key);
        let Some(v) = self.value(key) else {
            if let Fallback::Word(w) = field.default {
                let name = w.trim_start_matches("library.").to_string();
                ctx.record(path, w.to_string(), Source::Default);
                return Some((name, self.anchor.clone()));
            }
            return None;
        };
        let ValueKind::Reference(parts) = &v.kind else {
            self.wrong_type(ctx, key, v, &format!("a library {what}, `library.NAME`"));
            return None;
        };
        if parts.len() != 2 || parts[0].name != "library" {
            let last = parts.last().map_or("", |p| p.name.as_str());
            let help = if names.contains(&last) {
                format!("library items are written with `library.`: `{key} = library.{last}`")
            } else {
                format!("write `{key} = library.NAME` with NAME one of {}", list_names(&names))
            };
            ctx.error(
                Diagnostic::new(
                    Kind::UnknownLibraryItem,
                    format!("`{}` is not a library {what}", ast::join_path(parts)),
                    v.span.clone(),
                    "expected `library.NAME`",
                )
                .with_help(help),
            );
            return None;
        }
        let name = &parts[1];
        if !names.contains(&name.name.as_str()) {
            ctx.error(
                Diagnostic::new(
                    Kind::UnknownLibraryItem,
                    format!("the library has no {what} `{}`", name.name),
                    name.span.clone(),
                    format!("unknown {what}"),
                )
                .with_help(suggestion_help(&name.name, &names)),
            );
            return None;
        }
        ctx.record(
            path,
            format!("library.{}", name.name),
            Source::Given(format!("library.{}", name.name)),
        );
        Some((name.name.clone(), v.span.clone()))
    }

    /// A set of trains: one word of the field's set, or a list of `library.NAME` trains and the
    /// word `case`.
    fn train_set(&self, ctx: &mut Ctx, key: &str) -> EurocodeTrains {
        let Some(ValueKind::List(items)) = self.value(key).map(|v| &v.kind) else {
            return match self.choice(ctx, key) {
                "case" => EurocodeTrains::Case,
                "both" => EurocodeTrains::Both,
                "real" => EurocodeTrains::Real,
                "all" => EurocodeTrains::All,
                _ => EurocodeTrains::HslmA,
            };
        };
        let names: Vec<&str> = library::TRAINS.iter().map(|t| t.0).collect();
        let (mut listed, mut case) = (Vec::new(), false);
        for item in items {
            let parts = match &item.kind {
                ValueKind::Reference(parts) => parts,
                _ => {
                    self.wrong_type(ctx, key, item, "a library train `library.NAME` or `case`");
                    continue;
                }
            };
            match parts.as_slice() {
                [word] if word.name == "case" => case = true,
                [lib, name] if lib.name == "library" && names.contains(&name.name.as_str()) => {
                    listed.push(name.name.clone())
                }
                [lib, name] if lib.name == "library" => ctx.error(
                    Diagnostic::new(
                        Kind::UnknownLibraryItem,
                        format!("the library has no train `{}`", name.name),
                        name.span.clone(),
                        "unknown train",
                    )
                    .with_help(suggestion_help(&name.name, &names)),
                ),
                _ => {
                    let last = parts.last().map_or("", |p| p.name.as_str());
                    let help = if names.contains(&last) {
                        format!("library items are written with `library.`: `library.{last}`")
                    } else {
                        format!("list trains as `library.NAME`, NAME one of {}", list_names(&names))
                    };
                    ctx.error(
                        Diagnostic::new(
                            Kind::UnknownLibraryItem,
                            format!("`{}` is not a library train", ast::join_path(parts)),
                            item.span.clone(),
                            "expected `library.NAME` or `case`",
                        )
                        .with_help(help),
                    )
                }
            }
        }
        let text = listed
            .iter()
            .map(|n| format!("library.{n}"))
            .chain(case.then(|| "case".to_string()))
            .collect::<Vec<_>>()
            .join(", ");
        ctx.record(
            self.child_path(key),
            format!("[{text}]"),
            Source::Given(format!("[{text}]")),
        );
        EurocodeTrains::Listed { library: listed, case }
    }

    fn text(&self, ctx: &mut Ctx, key: &str) -> Option<String> {
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => match &v.kind {
                ValueKind::String(s) => {
                    ctx.record(path, format!("{:?}", s.text), Source::Given(format!("{:?}", s.text)));
                    Some(s.text.clone())
                }
                // A bare word or number is accepted where a short text is expected (`class = A`).
                ValueKind::Reference(_) | ValueKind::Quantity(_) => {
                    let t = match &v.kind {
                        ValueKind::Quantity(q) => crate::dsl::format::quantity_text(q),
                        _ => v.as_path().unwrap_or_default(),
                    };
                    ctx.record(path, t.clone(), Source::Given(t.clone()));
                    Some(t)
                }
                _ => {
                    self.wrong_type(ctx, key, v, "a string");
                    None
                }
            },
            None => None,
        }
    }

    fn list(&self, ctx: &mut Ctx, key: &str, expected: &str) -> Option<&'a [Value]> {
        let v = self.value(key)?;
        match &v.kind {
            ValueKind::List(items) => Some(items),
            _ => {
                self.wrong_type(ctx, key, v, expected);
                None
            }
        }
    }

    fn quantity_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<f64>> {
        let field = self.field(key);
        let Ty::QuantityList(dim) = field.ty else {
            debug_assert!(false);
            return None;
        };
        let Some(items) = self.list(ctx, key, &format!("a list of values in {}", dim_unit_text(dim))) else {
            if self.value(key).is_none() && field.default == Fallback::Required {
                self.missing(ctx, key);
            }
            return None;
        };
        if items.is_empty() {
            ctx.error(
                Diagnostic::new(
                    Kind::OutOfRange,
                    format!("`{key}` is an empty list"),
                    self.value(key).map_or(self.anchor.clone(), |v| v.span.clone()),
                    "empty",
                )
                .with_help(format!("give at least one {}", dim_expectation(dim))),
            );
            return None;
        }
        let mut out = Vec::with_capacity(items.len());
        let mut ok = true;
        for item in items {
            let ValueKind::Quantity(q) = &item.kind else {
                self.wrong_type(ctx, key, item, &format!("a {}", dim_expectation(dim)));
                ok = false;
                continue;
            };
            match convert(ctx, q, dim, key) {
                Some(x) if check_value(ctx, field, x, dim, q) => out.push(x),
                _ => ok = false,
            }
        }
        if !ok {
            return None;
        }
        let text = out.iter().map(|x| format_si(*x, dim)).collect::<Vec<_>>().join(", ");
        let given = items
            .iter()
            .filter_map(|i| match &i.kind {
                ValueKind::Quantity(q) => Some(ast_text(q)),
                _ => None,
            })
            .collect::<Vec<_>>()
            .join(", ");
        ctx.record(
            self.child_path(key),
            format!("[{text}]"),
            Source::Given(format!("[{given}]")),
        );
        Some(out)
    }

    fn integer_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<i64>> {
        let field = self.field(key);
        let path = self.child_path(key);
        let Some(items) = self.list(ctx, key, "a list of whole numbers") else {
            if self.value(key).is_none()
                && let Fallback::Integers(xs) = field.default
            {
                ctx.record(path, format!("{xs:?}"), Source::Default);
                return Some(xs.to_vec());
            }
            return None;
        };
        let mut out = Vec::new();
        for item in items {
            match integer_of(item) {
                Some(n) => {
                    if below_minimum(ctx, field, n, &item.span, " entries").is_some() {
                        return None;
                    }
                    out.push(n);
                }
                None if too_large_integer(ctx, field, item) => return None,
                None => {
                    self.wrong_type(ctx, key, item, "a whole number");
                    return None;
                }
            }
        }
        ctx.record(path, format!("{out:?}"), Source::Given(format!("{out:?}")));
        Some(out)
    }

    fn ref_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<(String, Span)>> {
        let items = self.list(ctx, key, "a list of names")?;
        let mut out = Vec::new();
        for item in items {
            match item.as_path() {
                Some(p) => out.push((p, item.span.clone())),
                None => {
                    self.wrong_type(ctx, key, item, "a name");
                    return None;
                }
            }
        }
        Some(out)
    }

    /// `start .. end [step s]` in SI; `stepped` demands the step.
    fn range(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<f64>> {
        let field = self.field(key);
        let (dim, stepped) = match field.ty {
            Ty::SteppedRange(d) => (d, true),
            Ty::Interval(d) => (d, false),
            _ => {
                debug_assert!(false);
                return None;
            }
        };
        let path = self.child_path(key);
        let Some(v) = self.value(key) else {
            match field.default {
                Fallback::Between(a, b) => {
                    ctx.record(
                        path,
                        format!("{} .. {}", format_si(a, dim), format_si(b, dim)),
                        Source::Default,
                    );
                    return Some(vec![a, b]);
                }
                Fallback::Required => self.missing(ctx, key),
                _ => {}
            }
            return None;
        };
        let example = if stepped {
            "`start .. end step increment`"
        } else {
            "`start .. end`"
        };
        let ValueKind::Range(r) = &v.kind else {
            self.wrong_type(ctx, key, v, &format!("a range {example}"));
            return None;
        };
        let start = convert(ctx, &r.start, dim, key);
        let end = convert(ctx, &r.end, dim, key);
        let step = match (&r.step, stepped) {
            (Some(s), true) => convert(ctx, s, dim, key),
            (None, true) => {
                ctx.error(
                    Diagnostic::new(
                        Kind::WrongType,
                        format!("the range of `{key}` needs a step"),
                        v.span.clone(),
                        "no step",
                    )
                    .with_help(format!("write {example}, e.g. `20 m/s .. 120 m/s step 1 m/s`")),
                );
                None
            }
            (Some(s), false) => {
                ctx.error(
                    Diagnostic::new(
                        Kind::WrongType,
                        format!("`{key}` is an interval and takes no step"),
                        s.span.clone(),
                        "remove the step",
                    )
                    .with_help(format!("write {example}")),
                );
                None
            }
            (None, false) => Some(f64::NAN),
        };
        let (start, end, step) = (start?, end?, step?);
        if !check_value(ctx, field, start, dim, &r.start) || !check_value(ctx, field, end, dim, &r.end) {
            return None;
        }
        if !(end > start) {
            let what = if end == start { "empty" } else { "reversed" };
            ctx.error(
                Diagnostic::new(
                    Kind::OutOfRange,
                    format!(
                        "the range of `{key}` is {what}: it ends at {} but starts at {}",
                        format_si(end, dim),
                        format_si(start, dim)
                    ),
                    v.span.clone(),
                    format!("{what} range"),
                )
                .with_help("a range runs from the smaller value to the larger one"),
            );
            return None;
        }
        let mut out = vec![start, end];
        if stepped {
            let s = r.step.as_ref().map_or(v.span.clone(), |s| s.span.clone());
            if !(step > 0.0) {
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        format!("the step of `{key}` must be greater than zero"),
                        s,
                        "must be > 0",
                    )
                    .with_help("the step is the increment between consecutive values"),
                );
                return None;
            }
            if (end - start) / step > 100_000.0 {
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        format!("the range of `{key}` has more than 100 000 values"),
                        s,
                        "step too small",
                    )
                    .with_help("use a larger step"),
                );
                return None;
            }
            out.push(step);
        }
        let text = match &r.step {
            Some(s) => format!("{} .. {} step {}", ast_text(&r.start), ast_text(&r.end), ast_text(s)),
            None => format!("{} .. {}", ast_text(&r.start), ast_text(&r.end)),
        };
        let si = if stepped {
            format!(
                "{} .. {} step {}",
                format_si(start, dim),
                format_si(end, dim),
                format_si(step, dim)
            )
        } else {
            format!("{} .. {}", format_si(start, dim), format_si(end, dim))
        };
        ctx.record(path, si, Source::Given(text));
        Some(out)
    }

    /// The child block of this kind, if present; reports a required one that is missing.
    fn block(&self, ctx: &mut Ctx, kind: &str) -> Option<Reader<'a>> {
        let found = self.blocks.iter().find(|b| b.kind.name == kind);
        let schema = self.schema.children(kind).next()?;
        match found {
            Some(b) => Some(Reader::new(
                ctx,
                &b.items,
                schema,
                self.child_path(kind),
                b.kind.span.clone(),
            )),
            None => {
                if schema.required && !self.suggested.contains(&kind) {
                    let help = format!("add `{kind} {{ … }}`: {}", schema.doc);
                    // At the top level there is no place to point at: the file lacks the block.
                    let d = if self.path.is_empty() {
                        Diagnostic::unlocated(Kind::MissingBlock, format!("the case needs a `{kind}` block"))
                    } else {
                        Diagnostic::new(
                            Kind::MissingBlock,
                            format!("`{}` needs a `{kind}` block", self.path),
                            self.anchor.clone(),
                            format!("`{kind}` missing"),
                        )
                    };
                    ctx.error(d.with_help(help));
                }
                None
            }
        }
    }

    /// The named child blocks of this kind, with their names.
    fn named_blocks(&self, ctx: &mut Ctx, kind: &str) -> Vec<(ast::Ident, Reader<'a>)> {
        let mut out: Vec<(ast::Ident, Reader<'a>)> = Vec::new();
        // Where each name is in `out`.
        let mut seen: HashMap<&'a str, usize> = HashMap::new();
        for b in self.blocks.iter().filter(|b| b.kind.name == kind) {
            let Some(name) = &b.name else { continue };
            let schema = match self
                .schema
                .children(kind)
                .find(|s| s.variant.is_none_or(|v| v == name.name))
            {
                Some(s) => s,
                None => continue,
            };
            if schema.variant.is_none()
                && let Some((first, _)) = seen.get(name.name.as_str()).map(|&i| &out[i])
            {
                ctx.error(
                    Diagnostic::new(
                        Kind::DuplicateName,
                        format!("two {kind}s are named `{}`", name.name),
                        name.span.clone(),
                        "second definition",
                    )
                    .with_label(first.span.clone(), "first definition")
                    .with_help("rename one of them"),
                );
                continue;
            }
            seen.entry(name.name.as_str()).or_insert(out.len());
            let path = format!("{}.{}", self.child_path(kind), name.name);
            out.push((
                name.clone(),
                Reader::new(ctx, &b.items, schema, path, b.kind.span.clone()),
            ));
        }
        out
    }
}

/// Reports a whole number below the field's `AtLeast` bound; returns the bound if it was.
/// `what` follows the key in the message (`" entries"` for lists).
fn below_minimum(ctx: &mut Ctx, field: &Field, n: i64, span: &Span, what: &str) -> Option<i64> {
    let Check::AtLeast(min) = field.check else { return None };
    if n >= min {
        return None;
    }
    ctx.error(
        Diagnostic::new(
            Kind::OutOfRange,
            format!("`{}`{what} must be at least {min}, got {n}", field.key),
            span.clone(),
            format!("must be ≥ {min}"),
        )
        .with_help(field_doc_hint(field)),
    );
    Some(min)
}

/// What an unknown word stood for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Unknown {
    Key,
    Block,
}

/// "unknown key" or "unknown block", with the hint that fits: the word is the other kind of item
/// here, this place takes only the other kind, or the closest word of its own kind (which is then
/// remembered in `suggested`, so that its absence is not reported too).
#[allow(clippy::too_many_arguments)]
fn unknown_item(
    what: Unknown,
    word: &str,
    span: &Span,
    place: &str,
    path: &str,
    own: &[&'static str],
    other: &[&'static str],
    suggested: &mut Vec<&'static str>,
) -> Diagnostic {
    let (noun, kind) = match what {
        Unknown::Key => ("key", Kind::UnknownKey),
        Unknown::Block => ("block", Kind::UnknownBlock),
    };
    let help = if other.contains(&word) {
        match what {
            Unknown::Key => format!("`{word}` is a block here: write `{word} {{ … }}`"),
            Unknown::Block => format!("`{word}` is a key here: write `{word} = …`"),
        }
    } else if own.is_empty() {
        match what {
            Unknown::Key => format!("`{path}` takes no keys, only blocks: {}", list_names(other)),
            Unknown::Block => format!("`{path}` holds no blocks, only keys: {}", list_names(other)),
        }
    } else {
        suggested.extend(did_you_mean(word, own.iter().copied()));
        suggestion_help(word, own)
    };
    Diagnostic::new(
        kind,
        format!("unknown {noun} `{word}` {place}"),
        span.clone(),
        format!("unknown {noun}"),
    )
    .with_help(help)
}

static UNKNOWN_FIELD: Field = Field {
    key: "?",
    doc: "",
    ty: Ty::Text,
    default: Fallback::Optional,
    check: Check::Any,
};

fn on_off(b: bool) -> &'static str {
    if b { "on" } else { "off" }
}

fn single_word(v: &Value) -> Option<String> {
    match &v.kind {
        ValueKind::Reference(parts) if parts.len() == 1 => Some(parts[0].name.clone()),
        _ => None,
    }
}

/// The largest whole number a case file may write (its magnitude): 10¹⁵ − 1. Every whole number
/// up to it is exact in an `f64`, the type the parser reads numbers as.
const MAX_INTEGER: f64 = 1e15;

fn integer_of(v: &Value) -> Option<i64> {
    match &v.kind {
        ValueKind::Quantity(q)
            if q.unit.is_none() && q.number.value.fract() == 0.0 && q.number.value.abs() < MAX_INTEGER =>
        {
            Some(q.number.value as i64)
        }
        _ => None,
    }
}

/// Reports a plain whole number too large to be read exactly (`count = 99999999999999999999`);
/// true if it was one.
fn too_large_integer(ctx: &mut Ctx, field: &Field, v: &Value) -> bool {
    let ValueKind::Quantity(q) = &v.kind else { return false };
    let x = q.number.value;
    if q.unit.is_some() || x.is_nan() || (x.is_finite() && (x.fract() != 0.0 || x.abs() < MAX_INTEGER)) {
        return false;
    }
    ctx.error(
        Diagnostic::new(
            Kind::OutOfRange,
            format!(
                "`{}` is too large{}: a whole number in a case file is at most 999999999999999",
                field.key,
                if x < 0.0 { " in magnitude" } else { "" }
            ),
            v.span.clone(),
            "too large",
        )
        .with_help(field_doc_hint(field)),
    );
    true
}

fn ast_text(q: &Quantity) -> String {
    crate::dsl::format::quantity_text(q)
}

/// `m/s` for messages; "plain numbers" when dimensionless.
fn dim_unit_text(dim: Dim) -> String {
    if dim == Dim::NONE {
        "plain numbers".to_string()
    } else {
        format!("`{}`", dim.si_unit())
    }
}

/// "length (m)"-style words for messages.
fn dim_expectation(dim: Dim) -> String {
    if dim == Dim::NONE {
        "number".to_string()
    } else {
        dim.describe()
    }
}

/// Converts a written quantity to SI, checking its unit and dimension.
fn convert(ctx: &mut Ctx, q: &Quantity, dim: Dim, key: &str) -> Option<f64> {
    let n = q.number.value;
    if !n.is_finite() {
        ctx.error(
            Diagnostic::new(
                Kind::OutOfRange,
                format!("`{key}` is not a finite number"),
                q.number.span.clone(),
                "not finite",
            )
            .with_help("check the expression for a division by zero or an overflow"),
        );
        return None;
    }
    let Some(u) = &q.unit else {
        if dim == Dim::NONE {
            return Some(n);
        }
        ctx.error(
            Diagnostic::new(
                Kind::WrongDimension,
                format!("`{key}` needs a unit of {}", dim.describe()),
                q.span.clone(),
                "no unit",
            )
            .with_help(format!(
                "write the unit after the number, e.g. `{} {}`",
                q.number.text,
                dim.si_unit()
            )),
        );
        return None;
    };
    match parse_unit(&u.text) {
        Ok(unit) => {
            if unit.dim != dim {
                let help = if dim == Dim::NONE {
                    format!("`{key}` is a plain number (or a percentage with `%`)")
                } else {
                    format!(
                        "`{key}` takes a {}, e.g. `{} {}`",
                        dim.describe(),
                        q.number.text,
                        dim.si_unit()
                    )
                };
                let found = if unit.dim == Dim::NONE {
                    "dimensionless".to_string()
                } else {
                    unit.dim.describe()
                };
                ctx.error(
                    Diagnostic::new(
                        Kind::WrongDimension,
                        format!("`{key}` expects {}, but `{}` is {found}", dim_expectation(dim), u.text),
                        u.span.clone(),
                        found,
                    )
                    .with_help(help),
                );
                return None;
            }
            si_value(ctx, q, n * unit.factor, dim, key)
        }
        Err(UnitError::FactorOutOfRange) => {
            ctx.error(
                Diagnostic::new(
                    Kind::OutOfRange,
                    format!("`{key}`: the unit `{}` is too large or too small for numbers", u.text),
                    u.span.clone(),
                    "factor to SI out of range",
                )
                .with_help("its prefixes multiply to a factor to SI beyond about 1e-308 to 1e308: write the unit in plain symbols"),
            );
            None
        }
        Err(e) => {
            let (offset, len, help) = match &e {
                UnitError::UnknownSymbol {
                    offset,
                    len,
                    suggestion,
                    ..
                } => (
                    *offset,
                    *len,
                    suggestion.as_ref().map_or_else(
                        || format!("known symbols: {}", known_symbols()),
                        |s| format!("did you mean `{s}`?"),
                    ),
                ),
                UnitError::Malformed { offset, len, .. } => (
                    *offset,
                    *len,
                    "units are symbols joined by `*` and `/`, with exponents: `kN*s/m`, `kg/m3`".to_string(),
                ),
                UnitError::FactorOutOfRange => (0, u.text.len(), String::new()),
            };
            let start = u.span.start + offset.min(u.text.len());
            let end = (start + len.max(1)).min(u.span.end);
            ctx.error(
                Diagnostic::new(
                    Kind::UnknownUnit,
                    match &e {
                        UnitError::UnknownSymbol { .. } => format!("unknown unit `{}`", u.text),
                        UnitError::Malformed { message, .. } => format!("malformed unit `{}`: {message}", u.text),
                        UnitError::FactorOutOfRange => e.to_string(),
                    },
                    start..end.max(start),
                    "not a unit",
                )
                .with_help(help),
            );
            None
        }
    }
}

/// The SI value of a quantity, reported if the unit's factor made it overflow to infinity or
/// underflow to zero (`mass = 1e306 t/m` is 1e309 kg/m): the finiteness of the number as written
/// is checked before, but only the product is what the models compute with.
fn si_value(ctx: &mut Ctx, q: &Quantity, x: f64, dim: Dim, key: &str) -> Option<f64> {
    let n = q.number.value;
    let problem = if !x.is_finite() {
        "overflows"
    } else if x == 0.0 && n != 0.0 {
        "underflows to zero"
    } else {
        return Some(x);
    };
    ctx.error(
        Diagnostic::new(
            Kind::OutOfRange,
            format!("`{key}` {problem} after conversion to SI{}", si_note(dim)),
            q.span.clone(),
            format!("{problem} in SI"),
        )
        .with_help(format!(
            "`{}` in SI{} is beyond the range of numbers (about 1e-308 to 1e308 in magnitude): check the exponent and the unit",
            ast_text(q),
            si_note(dim)
        )),
    );
    None
}

/// ` (kg/m)`: the SI unit of a dimension in parentheses, nothing for a plain number.
fn si_note(dim: Dim) -> String {
    if dim == Dim::NONE {
        String::new()
    } else {
        format!(" ({})", dim.si_unit())
    }
}

fn known_symbols() -> String {
    crate::dsl::units::symbols()
        .iter()
        .map(|(s, _)| *s)
        .collect::<Vec<_>>()
        .join(" ")
}

/// Checks a value against the field's physical range; reports and returns false if outside.
fn check_value(ctx: &mut Ctx, field: &Field, x: f64, dim: Dim, q: &Quantity) -> bool {
    let si = format_si(x, dim);
    let written = ast_text(q);
    let shown = if written == si {
        si
    } else {
        format!("{written} (= {si})")
    };
    let span = &q.span;
    let (ok, rule, help) = match field.check {
        Check::Any | Check::AtLeast(_) => (true, "", String::new()),
        Check::Positive => (x > 0.0, "must be greater than zero", field_doc_hint(field)),
        Check::NonNegative => (x >= 0.0, "must not be negative", field_doc_hint(field)),
        Check::Poisson => (
            x > -1.0 && x < 0.5,
            "must lie between −1 and 0.5",
            "Poisson's ratio of an isotropic solid lies in (−1, 0.5); concrete ≈ 0.2, soils 0.25-0.45".to_string(),
        ),
        Check::DampingRatio => (
            (0.0..1.0).contains(&x),
            "must lie in [0, 1)",
            "a damping ratio is a fraction of critical damping: write `2 %` or `0.02`".to_string(),
        ),
    };
    if !ok {
        ctx.error(
            Diagnostic::new(
                Kind::OutOfRange,
                format!("`{}` {rule}, got {shown}", field.key),
                span.clone(),
                rule.to_string(),
            )
            .with_help(help),
        );
    }
    ok
}

/// A defined name and where it was defined.
struct Defined<T> {
    items: HashMap<String, (T, Span)>,
    order: Vec<String>,
}

impl<T: Clone> Defined<T> {
    fn new() -> Self {
        Defined {
            items: HashMap::new(),
            order: Vec::new(),
        }
    }

    fn insert(&mut self, name: String, value: T, span: Span) {
        self.order.push(name.clone());
        self.items.insert(name, (value, span));
    }

    /// Looks a reference up; reports an unresolved one with the closest name.
    fn get(&self, ctx: &mut Ctx, kind: RefKind, name: &str, span: &Span, hint: &str) -> Option<T> {
        if let Some((v, _)) = self.items.get(name) {
            return Some(v.clone());
        }
        let names: Vec<&str> = self.order.iter().map(String::as_str).collect();
        let help = match did_you_mean(name, names.iter().copied()) {
            Some(c) => format!("did you mean `{c}`?"),
            None if names.is_empty() => hint.to_string(),
            None => format!("defined {}s: {}", kind.describe(), list_names(&names)),
        };
        ctx.error(
            Diagnostic::new(
                Kind::UnresolvedReference,
                format!("no {} named `{name}` is defined", kind.describe()),
                span.clone(),
                format!("unknown {}", kind.describe()),
            )
            .with_help(help),
        );
        None
    }
}

fn nan_material() -> Material {
    Material {
        name: String::new(),
        e: f64::NAN,
        nu: f64::NAN,
        rho: f64::NAN,
    }
}

/// Resolves a parsed file into a [`Case`], or every diagnostic found.
/// Resolves a case whose bridge is the 3D deck; a `beam` case is an error here.
pub fn resolve(file: &File) -> Result<Resolved, Vec<Diagnostic>> {
    match resolve_any(file)? {
        Loaded::Deck(r) => Ok(*r),
        Loaded::Beam(_) => Err(vec![
            Diagnostic::unlocated(
                Kind::Conflict,
                "the case describes its bridge as a `beam`, and this needs the 3D deck",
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
    let analyses = resolve_analyses(
        &mut ctx,
        &top,
        &points,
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

/// A case with a `beam` block: the beam, the train, the points along it and the analyses that
/// run on a beam; `bridge`, `track`, `soil` and `unevenness` have no place in it.
fn resolve_beam_case(ctx: &mut Ctx, top: &Reader, r: &Reader, file: &File, title: String) -> BeamCase {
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
    let analyses = resolve_analyses(ctx, top, &points, geometry, train.as_ref(), has);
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
            let ei = ei_from_frequency(&spans, mass, f1, elements);
            if ei.is_finite() {
                let how = if spans.len() == 1 {
                    "f1 = π/(2L²)·√(EI/m)"
                } else {
                    "f1 of the FE beam scales with √EI"
                };
                ctx.derived(r.child_path("EI"), ei, Dim::BENDING_STIFFNESS, how);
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
        zeta,
        elements_per_span: elements,
    }
}

/// The most Euler-Bernoulli elements a beam may have over all its spans.
const MAX_BEAM_ELEMENTS: usize = 1000;

/// EI of the beam whose first frequency is `f1`: closed form for one span; for several, the FE
/// beam's first frequency at EI = 1 scaled (f ∝ √EI).
fn ei_from_frequency(spans: &[f64], mass: f64, f1: f64, elements: usize) -> f64 {
    if !(spans.iter().all(|l| l.is_finite() && *l > 0.0) && mass.is_finite() && f1.is_finite()) {
        return f64::NAN;
    }
    if let [span] = spans {
        return crate::eurocode::beam::BeamBridge::from_frequency(*span, mass, f1, 0.0).ei;
    }
    crate::eurocode::fe_beam::FeBeam::new(spans, mass, 1.0, elements)
        .and_then(|b| b.modes(1))
        .ok()
        .and_then(|m| m.frequencies().first().copied())
        .map_or(f64::NAN, |f| (f1 / f).powi(2))
}

type MaterialRef<'m> = dyn Fn(&mut Ctx, &Reader, &str) -> Material + 'm;

fn resolve_bridge(ctx: &mut Ctx, top: &Reader, material: &MaterialRef) -> Bridge {
    let r = top.block(ctx, "bridge");
    let r = r.as_ref();
    let q = |ctx: &mut Ctx, r: Option<&Reader>, key: &str| r.map_or(f64::NAN, |r| r.quantity(ctx, key));
    let span = q(ctx, r, "span");
    let overhang = q(ctx, r, "overhang");

    let beams_r = r.and_then(|r| r.block(ctx, "beams"));
    let beams = match &beams_r {
        Some(b) => Beams {
            count: b.integer(ctx, "count").max(0) as usize,
            width: b.quantity(ctx, "width"),
            depth: b.quantity(ctx, "depth"),
            spacing: b.quantity(ctx, "spacing"),
            material: material(ctx, b, "material"),
        },
        None => Beams {
            count: 0,
            width: f64::NAN,
            depth: f64::NAN,
            spacing: f64::NAN,
            material: nan_material(),
        },
    };

    let slab_r = r.and_then(|r| r.block(ctx, "slab"));
    let slab = match &slab_r {
        Some(s) => {
            let width = s.opt_quantity(ctx, "width").unwrap_or_else(|| {
                let w = beams.count as f64 * beams.spacing;
                ctx.derived(s.child_path("width"), w, Dim::LENGTH, "beam count × beam spacing");
                w
            });
            Slab {
                thickness: s.quantity(ctx, "thickness"),
                width,
                material: material(ctx, s, "material"),
            }
        }
        None => Slab {
            thickness: f64::NAN,
            width: f64::NAN,
            material: nan_material(),
        },
    };

    let bearing = match r.and_then(|r| r.block(ctx, "bearing")) {
        Some(b) => {
            let k = b.quantity(ctx, "k");
            let k_horizontal = b.opt_quantity(ctx, "k_horizontal").unwrap_or_else(|| {
                let kh = k / 100.0;
                ctx.derived(
                    b.child_path("k_horizontal"),
                    kh,
                    Dim::STIFFNESS,
                    "k / 100 (elastomer in shear)",
                );
                kh
            });
            Bearing {
                k,
                c: b.quantity(ctx, "c"),
                thickness: b.quantity(ctx, "thickness"),
                k_horizontal,
            }
        }
        None => Bearing {
            k: f64::NAN,
            c: f64::NAN,
            thickness: f64::NAN,
            k_horizontal: f64::NAN,
        },
    };

    let abutment = match r.and_then(|r| r.block(ctx, "abutment")) {
        Some(a) => {
            let width = a.opt_quantity(ctx, "width").unwrap_or_else(|| {
                let w = slab.width + 1.0;
                ctx.derived(a.child_path("width"), w, Dim::LENGTH, "slab width + 1 m");
                w
            });
            let abutment = Abutment {
                material: material(ctx, &a, "material"),
                wall_height: a.quantity(ctx, "wall_height"),
                wall_thickness: a.quantity(ctx, "wall_thickness"),
                footing_length: a.quantity(ctx, "footing_length"),
                footing_thickness: a.quantity(ctx, "footing_thickness"),
                width,
            };
            if abutment.footing_length + 1e-9 < abutment.wall_thickness {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        format!(
                            "the footing ({}) is shorter than the wall is thick ({})",
                            format_si(abutment.footing_length, Dim::LENGTH),
                            format_si(abutment.wall_thickness, Dim::LENGTH)
                        ),
                        a.value("footing_length").map_or(a.anchor.clone(), |v| v.span.clone()),
                        "footing length",
                    )
                    .with_help("the wall stands on the footing: make `footing_length` at least `wall_thickness`"),
                );
            }
            let outer = (beams.count as f64 - 1.0) / 2.0 * beams.spacing + beams.width / 2.0;
            if beams.count > 0 && abutment.width / 2.0 + 1e-9 < outer {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        format!(
                            "the abutments ({} wide) do not reach the outer bearings ({} apart)",
                            format_si(abutment.width, Dim::LENGTH),
                            format_si(2.0 * outer, Dim::LENGTH)
                        ),
                        a.value("width").map_or(a.anchor.clone(), |v| v.span.clone()),
                        "abutment width",
                    )
                    .with_help("every beam rests on a bearing on the abutment: widen it"),
                );
            }
            abutment
        }
        None => Abutment {
            material: nan_material(),
            wall_height: f64::NAN,
            wall_thickness: f64::NAN,
            footing_length: f64::NAN,
            footing_thickness: f64::NAN,
            width: f64::NAN,
        },
    };

    let damping = match r.and_then(|r| r.block(ctx, "damping")) {
        Some(d) => {
            let zeta = d.quantity(ctx, "zeta");
            let modes = d.integer_list(ctx, "modes").unwrap_or_else(|| vec![1, 2]);
            let ok = modes.len() == 2 && modes[0] < modes[1];
            if !ok {
                let span = d.value("modes").map_or(d.anchor.clone(), |v| v.span.clone());
                ctx.error(
                    Diagnostic::new(Kind::OutOfRange, "`modes` must be two different deck modes in increasing order", span, "expected `[i, j]` with i < j")
                        .with_help("Rayleigh damping is fixed by ζ at two modes, e.g. `modes = [1, 4]` (paper: first bending and first antisymmetric bending)"),
                );
            }
            let m = |i: usize| modes.get(i).copied().unwrap_or(1).max(1) as usize;
            Damping {
                zeta,
                modes: [m(0), m(1)],
            }
        }
        None => Damping {
            zeta: f64::NAN,
            modes: [1, 4],
        },
    };

    let mesh = match r.and_then(|r| r.block(ctx, "mesh")) {
        Some(m) => resolve_bridge_mesh(ctx, &m),
        None => {
            let path = r.map_or("bridge".to_string(), |r| r.child_path("mesh"));
            let defaults = Reader::empty(&schema::BRIDGE_MESH, path);
            resolve_bridge_mesh(ctx, &defaults)
        }
    };

    Bridge {
        span,
        overhang,
        slab,
        beams,
        bearing,
        abutment,
        damping,
        mesh,
    }
}

fn resolve_bridge_mesh(ctx: &mut Ctx, m: &Reader) -> BridgeMesh {
    let element_size = m.quantity(ctx, "element_size");
    let across = m.quantity(ctx, "across");
    BridgeMesh {
        element_size,
        across,
        slab_layers: m.integer(ctx, "slab_layers").max(1) as usize,
        beam_layers: m.integer(ctx, "beam_layers").max(1) as usize,
        ballast_layers: m.integer(ctx, "ballast_layers").max(1) as usize,
        abutment_size: m.quantity(ctx, "abutment_size"),
    }
}

fn resolve_track(ctx: &mut Ctx, top: &Reader, material: &MaterialRef, slab_width: f64) -> Track {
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

fn resolve_soil(ctx: &mut Ctx, r: &Reader) -> Soil {
    let cs = r.quantity(ctx, "cs");
    let rho = r.quantity(ctx, "rho");
    let cp_given = r.opt_quantity(ctx, "cp");
    let nu_given = r.opt_quantity(ctx, "nu");
    let (cp, nu) = match (cp_given, nu_given) {
        (Some(cp), Some(nu)) => {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "give `cp` or `nu`, not both",
                    r.key_span("nu"),
                    "second way to set ν",
                )
                .with_label(r.key_span("cp"), "first way")
                .with_help("ν follows from C_s and C_p: ν = (r² − 2)/(2(r² − 1)), r = C_p/C_s"),
            );
            (cp, nu)
        }
        (Some(cp), None) => {
            let limit = cs * std::f64::consts::SQRT_2;
            if cp.is_finite() && cs.is_finite() && !(cp > limit) {
                let span = r.value("cp").map_or(r.anchor.clone(), |v| v.span.clone());
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        format!(
                            "`cp` = {} must exceed C_s·√2 = {}",
                            format_si(cp, Dim::VELOCITY),
                            format_si(limit, Dim::VELOCITY)
                        ),
                        span,
                        format!("gives ν = {:.3} ≤ 0", derived::poisson_from_speeds(cs, cp)),
                    )
                    .with_help("for a soil 0 < ν < 0.5, so C_p/C_s = √(2(1 − ν)/(1 − 2ν)) > √2; check that cs and cp are not swapped"),
                );
            }
            let nu = derived::poisson_from_speeds(cs, cp);
            ctx.derived(r.child_path("nu"), nu, Dim::NONE, "(r² − 2)/(2(r² − 1)), r = cp/cs");
            (cp, nu)
        }
        (None, Some(nu)) => {
            if nu.is_finite() && nu <= 0.0 {
                let span = r.value("nu").map_or(r.anchor.clone(), |v| v.span.clone());
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        format!("the soil's `nu` must be greater than zero, got {nu}"),
                        span,
                        "must be > 0",
                    )
                    .with_help("for a soil 0 < ν < 0.5"),
                );
            }
            let cp = derived::p_speed_from_poisson(cs, nu);
            ctx.derived(r.child_path("cp"), cp, Dim::VELOCITY, "cs·√(2(1 − ν)/(1 − 2ν))");
            (cp, nu)
        }
        (None, None) => {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingKey,
                    "`soil` needs `cp` or `nu`",
                    r.anchor.clone(),
                    "compression-wave speed missing",
                )
                .with_help("add `cp = … m/s` (or `nu = …`)"),
            );
            (f64::NAN, f64::NAN)
        }
    };
    let damping = r.quantity(ctx, "damping");
    let beta = r.quantity(ctx, "beta");
    let mesh = r
        .block(ctx, "mesh")
        .unwrap_or_else(|| Reader::empty(&schema::SOIL_MESH, r.child_path("mesh")));
    Soil {
        cs,
        cp,
        nu,
        rho,
        damping,
        beta,
        element_size: mesh.quantity(ctx, "element_size"),
        extent: mesh.quantity(ctx, "extent"),
    }
}

fn resolve_train(ctx: &mut Ctx, top: &Reader, file: &File) -> Option<TrainSpec> {
    let lib = top.library(ctx, "train");
    let block = top.block(ctx, "train");
    if let (Some((_, lib_span)), Some(b)) = (&lib, &block) {
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                "the train is given twice",
                b.anchor.clone(),
                "train block",
            )
            .with_label(lib_span.clone(), "library train")
            .with_help("keep either `train = library.NAME` or the `train { … }` block"),
        );
        return None;
    }
    let _ = file;
    if let Some((name, _)) = lib {
        return Some(TrainSpec::Library(name));
    }
    let r = block?;
    let name = r.text(ctx, "name").unwrap_or_else(|| "custom train".to_string());
    let consist = r.ref_list(ctx, "consist");
    let positions = r.quantity_list(ctx, "axle_positions");
    let loads = r.quantity_list(ctx, "axle_loads");
    let has_axles = r.given("axle_positions") || r.given("axle_loads");
    match (consist, has_axles) {
        (Some(_), true) => {
            ctx.error(
                Diagnostic::new(
                    Kind::Conflict,
                    "a train is either cars (`consist`) or axles (`axle_positions`, `axle_loads`), not both",
                    r.key_span("consist"),
                    "cars",
                )
                .with_label(
                    r.key_span(if r.given("axle_positions") {
                        "axle_positions"
                    } else {
                        "axle_loads"
                    }),
                    "axles",
                )
                .with_help("remove one of the two descriptions"),
            );
            None
        }
        (None, true) => {
            if !r.given("axle_positions") || !r.given("axle_loads") {
                let missing = if r.given("axle_positions") {
                    "axle_loads"
                } else {
                    "axle_positions"
                };
                r.missing(ctx, missing);
                return None;
            }
            let (positions, loads) = (positions?, loads?);
            if positions.len() != loads.len() {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        format!("{} axle positions but {} axle loads", positions.len(), loads.len()),
                        r.key_span("axle_loads"),
                        "one load per axle",
                    )
                    .with_label(r.key_span("axle_positions"), "positions")
                    .with_help("give one load for every axle position"),
                );
                return None;
            }
            check_axle_positions(ctx, &r, &positions);
            check_axle_count(ctx, &r, positions.len(), None);
            Some(TrainSpec::PointForces { name, positions, loads })
        }
        (Some(consist), false) => {
            let mut bogies = Defined::new();
            for (bname, b) in r.named_blocks(ctx, "bogie") {
                let bt = BogieType {
                    name: bname.name.clone(),
                    mass: b.quantity(ctx, "mass"),
                    pitch_inertia: b.quantity(ctx, "pitch_inertia"),
                    wheelset_mass: b.quantity(ctx, "wheelset_mass"),
                    wheelbase: b.quantity(ctx, "wheelbase"),
                    k1: b.quantity(ctx, "k1"),
                    c1: b.quantity(ctx, "c1"),
                    k2: b.quantity(ctx, "k2"),
                    c2: b.quantity(ctx, "c2"),
                };
                bogies.insert(bname.name.clone(), bt, bname.span.clone());
            }
            let mut car_types = Defined::new();
            for (cname, c) in r.named_blocks(ctx, "car") {
                let end = |ctx: &mut Ctx, key: &str| -> CarEnd {
                    match c.reference(ctx, key) {
                        Some((w, _)) if w == "shared" => CarEnd::Shared,
                        Some((w, span)) => bogies
                            .get(
                                ctx,
                                RefKind::Bogie,
                                &w,
                                &span,
                                "define one with `bogie NAME { … }` inside `train`, or write `shared`",
                            )
                            .map_or(CarEnd::Shared, CarEnd::Bogie),
                        None => CarEnd::Shared,
                    }
                };
                let car = Car {
                    name: cname.name.clone(),
                    mass: c.quantity(ctx, "mass"),
                    pitch_inertia: c.quantity(ctx, "pitch_inertia"),
                    length: c.quantity(ctx, "length"),
                    bogie_distance: c.quantity(ctx, "bogie_distance"),
                    front: end(ctx, "front"),
                    rear: end(ctx, "rear"),
                    front_overhang: c.opt_quantity(ctx, "front_overhang"),
                };
                car_types.insert(cname.name.clone(), car, cname.span.clone());
            }
            let mut cars = Vec::new();
            for (cname, span) in &consist {
                if let Some(car) = car_types.get(
                    ctx,
                    RefKind::Car,
                    cname,
                    span,
                    "define one with `car NAME { … }` inside `train`",
                ) {
                    cars.push(car);
                }
            }
            if consist.is_empty() {
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        "`consist` is an empty list",
                        r.key_span("consist"),
                        "no cars",
                    )
                    .with_help("list the cars from front to rear"),
                );
            } else if cars.len() == consist.len() && ctx.diags.is_empty() {
                check_layout(ctx, &r, &cars, &consist);
            }
            Some(TrainSpec::Vehicles(CustomTrain { name, cars }))
        }
        (None, false) => {
            ctx.error(
                Diagnostic::new(
                    Kind::MissingKey,
                    "`train` needs `consist` (cars) or `axle_positions` and `axle_loads`",
                    r.anchor.clone(),
                    "no cars or axles",
                )
                .with_help(
                    "list the cars with `consist = [car_a, car_b, …]`, or give the axles of a moving-force train",
                ),
            );
            None
        }
    }
}

/// Lays the consist out and reports what does not fit, at the consist entry of the car.
fn check_layout(ctx: &mut Ctx, r: &Reader, cars: &[Car], consist: &[(String, Span)]) {
    use crate::train::layout::{End, LayoutError, MIN_AXLE_GAP, lay_out};
    let end_name = |e: End| if e == End::Front { "front" } else { "rear" };
    match lay_out(cars) {
        Ok(layout) => {
            let axles = layout.axle_positions().len();
            check_axle_count(ctx, r, axles, Some(layout.bogies.len()));
        }
        Err(errors) => {
            for e in errors {
                let d = match e {
                    LayoutError::SharedWithoutNeighbour { car, end } => Diagnostic::new(
                        Kind::Conflict,
                        format!("car {} (`{}`) has a shared {} bogie but no car {}", car + 1, consist[car].0, end_name(end), if end == End::Front { "in front" } else { "behind" }),
                        consist[car].1.clone(),
                        format!("`{} = shared` with no neighbour", end_name(end)),
                    )
                    .with_help(format!("the {} end of the train rests on its own bogie: give that car type `{} = BOGIE`", end_name(end), end_name(end))),
                    LayoutError::NoBogieAtJunction { car } => Diagnostic::new(
                        Kind::Conflict,
                        format!("cars {} and {} both say `shared`: no bogie is named at their junction", car, car + 1),
                        consist[car].1.clone(),
                        "`front = shared`",
                    )
                    .with_label(consist[car - 1].1.clone(), "`rear = shared`")
                    .with_help("at an articulation one car names the bogie (`rear = trailer`) and the other says `shared`"),
                    LayoutError::ArticulatedOverhang { car, end, overhang } => Diagnostic::new(
                        Kind::Conflict,
                        format!(
                            "car {} (`{}`) is articulated at its {} end but its bogie is {} from that end",
                            car + 1,
                            consist[car].0,
                            end_name(end),
                            format_si(overhang, Dim::LENGTH)
                        ),
                        consist[car].1.clone(),
                        "articulated end with an overhang",
                    )
                    .with_help("an articulated end sits on the bogie centre: check `length`, `bogie_distance` and `front_overhang` (length = bogie_distance + overhang at the other end)"),
                    LayoutError::NegativeOverhang { car, end, overhang } => Diagnostic::new(
                        Kind::OutOfRange,
                        format!(
                            "car {} (`{}`): its {} bogie lies {} beyond the car's end",
                            car + 1,
                            consist[car].0,
                            end_name(end),
                            format_si(-overhang, Dim::LENGTH)
                        ),
                        consist[car].1.clone(),
                        "bogie outside the car",
                    )
                    .with_help("`bogie_distance` plus the overhangs must equal `length`"),
                    LayoutError::AxlesOverlap { car, first_axle, gap } => Diagnostic::new(
                        Kind::OutOfRange,
                        format!(
                            "axles {} and {} are {} apart, closer than {}: they overlap",
                            first_axle + 1,
                            first_axle + 2,
                            format_si(gap, Dim::LENGTH),
                            format_si(MIN_AXLE_GAP, Dim::LENGTH)
                        ),
                        consist[car].1.clone(),
                        format!("at car {}", car + 1),
                    )
                    .with_help("check the wheelbase of the bogies and the overhangs of the cars around this one"),
                };
                ctx.error(d);
            }
        }
    }
}

/// Point-force axles must follow each other at least `MIN_AXLE_GAP` apart.
fn check_axle_positions(ctx: &mut Ctx, r: &Reader, positions: &[f64]) {
    use crate::train::layout::MIN_AXLE_GAP;
    let spans: Vec<Span> = match r.value("axle_positions").map(|v| &v.kind) {
        Some(ValueKind::List(items)) => items.iter().map(|i| i.span.clone()).collect(),
        _ => return,
    };
    for (i, w) in positions.windows(2).enumerate() {
        if w[1] - w[0] < MIN_AXLE_GAP {
            let what = if w[1] <= w[0] { "does not follow" } else { "overlaps" };
            ctx.error(
                Diagnostic::new(
                    Kind::OutOfRange,
                    format!(
                        "axle {} at {} {what} axle {} at {}",
                        i + 2,
                        format_si(w[1], Dim::LENGTH),
                        i + 1,
                        format_si(w[0], Dim::LENGTH)
                    ),
                    spans[i + 1].clone(),
                    format!(
                        "less than {} behind the previous axle",
                        format_si(MIN_AXLE_GAP, Dim::LENGTH)
                    ),
                )
                .with_label(spans[i].clone(), "previous axle")
                .with_help("list the axles from front to rear, at least 1 m apart"),
            );
        }
    }
}

/// The optional `axles = N` of a train block must match the axles its description gives.
fn check_axle_count(ctx: &mut Ctx, r: &Reader, axles: usize, bogies: Option<usize>) {
    if !r.given("axles") {
        return;
    }
    let expected = r.integer(ctx, "axles");
    if expected >= 0 && expected as usize != axles {
        let how = match bogies {
            Some(b) => format!("the consist has {b} bogies, so {axles} axles"),
            None => format!("{axles} axle positions are listed"),
        };
        ctx.error(
            Diagnostic::new(
                Kind::Conflict,
                format!("`axles = {expected}` but {how}"),
                r.value("axles").map_or(r.anchor.clone(), |v| v.span.clone()),
                "does not match the cars",
            )
            .with_label(
                r.key_span(if bogies.is_some() { "consist" } else { "axle_positions" }),
                "from these",
            )
            .with_help("an articulated junction adds one bogie, not two: check which ends say `shared`"),
        );
    }
}

fn resolve_unevenness(ctx: &mut Ctx, r: &Reader) -> Unevenness {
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

#[derive(Clone, Copy)]
struct Geometry {
    span: f64,
    rail_spacing: f64,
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

fn soil_setting(word: &str) -> SoilSetting {
    match word {
        "on" => SoilSetting::On,
        "both" => SoilSetting::Both,
        _ => SoilSetting::Off,
    }
}

/// What a case has that its analyses may use.
#[derive(Clone, Copy)]
struct Has {
    soil: bool,
    unevenness: bool,
    /// The bridge is a `beam`.
    beam: bool,
}

fn resolve_analyses(
    ctx: &mut Ctx,
    top: &Reader,
    points: &Defined<Point>,
    g: Geometry,
    train: Option<&TrainSpec>,
    has: Has,
) -> Vec<Analysis> {
    let Has {
        soil: have_soil,
        unevenness: have_unevenness,
        beam: on_beam,
    } = has;
    let have_train = train.is_some();
    let point_force = train.is_some_and(crate::train::is_point_force);
    let mut out = Vec::new();
    let mut labels: HashMap<String, Span> = HashMap::new();
    for (kind, r) in top.named_blocks(ctx, "analysis") {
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

        let soil = |ctx: &mut Ctx| {
            let s = soil_setting(r.choice(ctx, "soil"));
            if s != SoilSetting::Off && on_beam {
                ctx.error(
                    Diagnostic::new(
                        Kind::Conflict,
                        "a `beam` stands on rigid supports: it has no soil",
                        r.value("soil").map_or(r.anchor.clone(), |v| v.span.clone()),
                        "soil on a beam",
                    )
                    .with_help("set `soil = off` (the default), or describe the bridge with `bridge { … }` to put it on the soil"),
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
        };
        let point_list = |ctx: &mut Ctx| -> Vec<Point> {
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
        };
        let passage_options = |ctx: &mut Ctx| {
            if !have_train {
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
            if point_force && model != VehicleModel::Force {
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
                soil: soil(ctx),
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
                points: point_list(ctx),
            }
        };
        let analysis = match kind.name.as_str() {
            "modes" => Analysis::Modes {
                label,
                count: r.integer(ctx, "count").max(1) as usize,
                max_frequency: r.opt_quantity(ctx, "max_frequency"),
                convergence: r.boolean(ctx, "convergence"),
                soil: soil(ctx),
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
                soil: soil(ctx),
                points: point_list(ctx),
            },
            "passage" => Analysis::Passage {
                label,
                speeds: r.quantity_list(ctx, "speeds").unwrap_or_default(),
                options: passage_options(ctx),
            },
            "eurocode" => {
                use crate::case::{EurocodeCheck, EurocodeDamping};
                use crate::eurocode::{DeckType, TrackType};
                let trains = r.train_set(ctx, "trains");
                if trains.case() && !have_train {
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
                    points: point_list(ctx),
                })
            }
            _ => {
                let s = r.range(ctx, "speeds").unwrap_or_else(|| vec![f64::NAN; 3]);
                Analysis::Sweep {
                    label,
                    speeds: [s[0], s[1], s.get(2).copied().unwrap_or(f64::NAN)],
                    options: passage_options(ctx),
                    limit: r.quantity(ctx, "limit"),
                }
            }
        };
        out.push(analysis);
    }
    out
}
