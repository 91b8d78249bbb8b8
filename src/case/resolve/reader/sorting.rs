//! The sorting of a block's items by [`Reader::new`](super::Reader::new): the keys and the
//! child blocks its schema allows, each with its error otherwise.

use std::collections::BTreeMap;

use super::Ctx;
use crate::case::resolve::value::{Unknown, unknown_item};
use crate::case::schema::{BlockSchema, NameRule};
use crate::dsl::ast::{Assignment, Block};
use crate::dsl::diagnostic::{Diagnostic, Kind, list_names, suggestion_help};

/// The items of a block (or the file) being sorted into its keys and its child blocks, with an
/// error for each item its schema does not allow there.
pub(super) struct Sorting<'a> {
    schema: &'static BlockSchema,
    pub(super) path: String,
    /// Where the items are, for the errors: "at the top level" or "in `path`".
    place: String,
    field_keys: Vec<&'static str>,
    block_kinds: Vec<&'static str>,
    pub(super) assigns: BTreeMap<&'a str, &'a Assignment>,
    pub(super) suggested: Vec<&'static str>,
    pub(super) blocks: Vec<&'a Block>,
    /// The first block of each kind, for "appears twice" (a map: files may hold many blocks).
    first_of_kind: BTreeMap<&'a str, &'a Block>,
}

impl<'a> Sorting<'a> {
    pub(super) fn new(schema: &'static BlockSchema, path: String) -> Self {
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
    pub(super) fn assignment(&mut self, ctx: &mut Ctx, a: &'a Assignment) {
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
    pub(super) fn block(&mut self, ctx: &mut Ctx, b: &'a Block) {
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
