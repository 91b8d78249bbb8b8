//! The reader: [`Ctx`] collects diagnostics, provenance and spans; [`Reader`] sees a block (or
//! the file) through its schema; [`Defined`] holds the names a case defines. The reader's typed
//! values (`quantity`, `choice`, `range`, …) are in `values.rs`, the sorting of a block's items
//! into keys and child blocks in `sorting.rs`.

use std::collections::{BTreeMap, HashMap};

use super::value::{UNKNOWN_FIELD, field_doc_hint};
use super::{BlockSpans, Provenance, Source, Spans};
use crate::case::schema::{BlockSchema, Field, RefKind};
use crate::dsl::ast::{self, Assignment, Block, Item, ItemKind, Span, Value};
use crate::dsl::diagnostic::{Diagnostic, Kind, did_you_mean, list_names};
use crate::dsl::units::{Dim, format_si};

mod sorting;
mod values;

use sorting::Sorting;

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
