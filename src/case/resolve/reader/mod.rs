//! The reader: [`Ctx`] collects diagnostics, provenance and spans; [`Reader`] sees a block (or
//! the file) through its schema; [`Defined`] holds the names a case defines.

use std::collections::{BTreeMap, HashMap};

use super::value::{
    UNKNOWN_FIELD, Unknown, ast_text, below_minimum, check_value, convert, dim_expectation, dim_unit_text,
    field_doc_hint, integer_of, on_off, single_word, too_large_integer, unknown_item,
};
use super::{BlockSpans, Provenance, Source, Spans};
use crate::case::library;
use crate::case::schema::{BlockSchema, Fallback, Field, LibKind, NameRule, RefKind, Ty};
use crate::case::*;
use crate::dsl::ast::{self, Assignment, Block, Item, ItemKind, Span, Value, ValueKind};
use crate::dsl::diagnostic::{Diagnostic, Kind, did_you_mean, list_names, suggestion_help};
use crate::dsl::units::{Dim, format_si};

pub(super) struct Ctx {
    pub(super) diags: Vec<Diagnostic>,
    pub(super) prov: Vec<Provenance>,
    pub(super) spans: Spans,
    /// (path, anchor start) of the blocks in `spans`: a block read twice is listed once.
    pub(super) seen_blocks: std::collections::HashSet<(String, usize)>,
}

impl Ctx {
    pub(super) fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    pub(super) fn record(&mut self, path: String, value: String, source: Source) {
        self.prov.push(Provenance { path, value, source });
    }

    /// Replaces the recorded value of `path` (or records it).
    pub(super) fn replace(&mut self, path: String, value: String, source: Source) {
        match self.prov.iter_mut().find(|p| p.path == path) {
            Some(p) => {
                p.value = value;
                p.source = source;
            }
            None => self.record(path, value, source),
        }
    }

    pub(super) fn derived(&mut self, path: String, value: f64, dim: Dim, how: &str) {
        self.record(path, format_si(value, dim), Source::Derived(how.to_string()));
    }
}

/// A block (or the file) seen through its schema.
pub(super) struct Reader<'a> {
    schema: &'static BlockSchema,
    path: String,
    assigns: BTreeMap<&'a str, &'a Assignment>,
    pub(super) blocks: Vec<&'a Block>,
    /// Where "missing key" errors point: the block's kind (or the file's start).
    pub(super) anchor: Span,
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

impl<'a> Reader<'a> {
    pub(super) fn new(
        ctx: &mut Ctx,
        items: &'a [Item],
        schema: &'static BlockSchema,
        path: String,
        anchor: Span,
    ) -> Self {
        let mut sorting = Sorting::new(schema, path);
        for item in items {
            match &item.kind {
                ItemKind::Header(s) => {
                    if !sorting.path.is_empty() {
                        ctx.error(Diagnostic::new(
                            Kind::Syntax,
                            "`case` belongs at the top of the file",
                            s.span.clone(),
                            "here",
                        ));
                    }
                }
                ItemKind::Assign(a) => sorting.assignment(ctx, a),
                ItemKind::Block(b) => sorting.block(ctx, b),
            }
        }
        let Sorting {
            path,
            assigns,
            blocks,
            suggested,
            ..
        } = sorting;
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
    pub(super) fn empty(schema: &'static BlockSchema, path: String) -> Reader<'static> {
        Reader {
            schema,
            path,
            assigns: BTreeMap::new(),
            blocks: Vec::new(),
            anchor: 0..0,
            suggested: Vec::new(),
        }
    }

    pub(super) fn child_path(&self, name: &str) -> String {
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

    pub(super) fn value(&self, key: &str) -> Option<&'a Value> {
        self.assigns.get(key).map(|a| &a.value)
    }

    pub(super) fn given(&self, key: &str) -> bool {
        self.assigns.contains_key(key)
    }

    pub(super) fn key_span(&self, key: &str) -> Span {
        self.assigns
            .get(key)
            .map_or(self.anchor.clone(), |a| a.key.span.clone())
    }

    pub(super) fn missing(&self, ctx: &mut Ctx, key: &str) {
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
    pub(super) fn quantity(&self, ctx: &mut Ctx, key: &str) -> f64 {
        self.opt_quantity(ctx, key).unwrap_or(f64::NAN)
    }

    /// A quantity field if given (or defaulted); reports a missing required one.
    pub(super) fn opt_quantity(&self, ctx: &mut Ctx, key: &str) -> Option<f64> {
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
    pub(super) fn integer(&self, ctx: &mut Ctx, key: &str) -> i64 {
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
    pub(super) fn choice(&self, ctx: &mut Ctx, key: &str) -> &'static str {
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

    pub(super) fn boolean(&self, ctx: &mut Ctx, key: &str) -> bool {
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
    pub(super) fn reference(&self, ctx: &mut Ctx, key: &str) -> Option<(String, Span)> {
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
    pub(super) fn library(&self, ctx: &mut Ctx, key: &str) -> Option<(String, Span)> {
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
    pub(super) fn train_set(&self, ctx: &mut Ctx, key: &str) -> EurocodeTrains {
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

    pub(super) fn text(&self, ctx: &mut Ctx, key: &str) -> Option<String> {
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

    pub(super) fn quantity_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<f64>> {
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

    pub(super) fn integer_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<i64>> {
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

    pub(super) fn ref_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<(String, Span)>> {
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
    pub(super) fn range(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<f64>> {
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
    pub(super) fn block(&self, ctx: &mut Ctx, kind: &str) -> Option<Reader<'a>> {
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
    pub(super) fn named_blocks(&self, ctx: &mut Ctx, kind: &str) -> Vec<(ast::Ident, Reader<'a>)> {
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

/// The items of a block (or the file) being sorted into its keys and its child blocks, with an
/// error for each item its schema does not allow there.
struct Sorting<'a> {
    schema: &'static BlockSchema,
    path: String,
    /// Where the items are, for the errors: "at the top level" or "in `path`".
    place: String,
    field_keys: Vec<&'static str>,
    block_kinds: Vec<&'static str>,
    assigns: BTreeMap<&'a str, &'a Assignment>,
    suggested: Vec<&'static str>,
    blocks: Vec<&'a Block>,
    /// The first block of each kind, for "appears twice" (a map: files may hold many blocks).
    first_of_kind: BTreeMap<&'a str, &'a Block>,
}

impl<'a> Sorting<'a> {
    fn new(schema: &'static BlockSchema, path: String) -> Self {
        let field_keys: Vec<&str> = schema.fields.iter().map(|f| f.key).collect();
        let mut block_kinds: Vec<&str> = schema.blocks.iter().map(|b| b.kind).collect();
        block_kinds.dedup();
        let place = if path.is_empty() {
            "at the top level".to_string()
        } else {
            format!("in `{path}`")
        };
        Sorting {
            schema,
            path,
            place,
            field_keys,
            block_kinds,
            assigns: BTreeMap::new(),
            suggested: Vec::new(),
            blocks: Vec::new(),
            first_of_kind: BTreeMap::new(),
        }
    }

    /// Keeps an assignment of a key the schema has and that is not given twice.
    fn assignment(&mut self, ctx: &mut Ctx, a: &'a Assignment) {
        let (schema, place, path) = (self.schema, &self.place, &self.path);
        let key = a.key.name.as_str();
        if schema.field(key).is_none() {
            let d = unknown_item(
                Unknown::Key,
                key,
                &a.key.span,
                place,
                path,
                &self.field_keys,
                &self.block_kinds,
                &mut self.suggested,
            );
            ctx.error(d);
            return;
        }
        if let Some(first) = self.assigns.get(key) {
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
            return;
        }
        self.assigns.insert(key, a);
    }

    /// Keeps a child block of a kind the schema has, named as its schema says, and not given
    /// twice unless it repeats.
    fn block(&mut self, ctx: &mut Ctx, b: &'a Block) {
        let (schema, place, path) = (self.schema, &self.place, &self.path);
        let kind = b.kind.name.as_str();
        let mut candidates = schema.children(kind).peekable();
        if candidates.peek().is_none() {
            let d = unknown_item(
                Unknown::Block,
                kind,
                &b.kind.span,
                place,
                path,
                &self.block_kinds,
                &self.field_keys,
                &mut self.suggested,
            );
            ctx.error(d);
            return;
        }
        let variants: Vec<&'static BlockSchema> = candidates.collect();
        let child = variants[0];
        if !named_as_its_schema_says(ctx, b, kind, &variants) {
            return;
        }
        if child.variant.is_none()
            && !child.repeat
            && let Some(first) = self.first_of_kind.get(kind)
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
            return;
        }
        self.first_of_kind.entry(kind).or_insert(b);
        self.blocks.push(b);
    }
}

/// Whether block `b` of `kind` is named as its schema (`variants`, the schemas of its kind) says:
/// a kind among the variants when the schema has variants, a name when one is required. A name
/// where none is taken is an error too, but the block is still read.
fn named_as_its_schema_says(ctx: &mut Ctx, b: &Block, kind: &str, variants: &[&'static BlockSchema]) -> bool {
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
                return false;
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
                return false;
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
                return false;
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
    }
    true
}

/// A defined name and where it was defined.
pub(super) struct Defined<T> {
    items: HashMap<String, (T, Span)>,
    order: Vec<String>,
}

impl<T: Clone> Defined<T> {
    pub(super) fn new() -> Self {
        Defined {
            items: HashMap::new(),
            order: Vec::new(),
        }
    }

    pub(super) fn insert(&mut self, name: String, value: T, span: Span) {
        self.order.push(name.clone());
        self.items.insert(name, (value, span));
    }

    /// Looks a reference up; reports an unresolved one with the closest name.
    pub(super) fn get(&self, ctx: &mut Ctx, kind: RefKind, name: &str, span: &Span, hint: &str) -> Option<T> {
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
