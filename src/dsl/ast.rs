//! The syntax tree of a case file, with byte spans into the source.
//!
//! The tree knows nothing of units or the schema: a quantity is its number and the unit text as
//! written. Comments and blank lines are kept on the items so that `hst fmt` preserves them.

/// Byte offsets `start..end` into the source text.
pub type Span = std::ops::Range<usize>;

/// A name with its place in the source.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: String,
    pub span: Span,
}

/// A whole file.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct File {
    pub items: Vec<Item>,
    /// Comments after the last item.
    pub end_comments: Vec<String>,
}

/// One entry of a file or a block body, with the comments that belong to it.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    pub kind: ItemKind,
    pub span: Span,
    /// Whole-line comments directly above the item (text after `#`, trimmed on the right).
    pub comments_before: Vec<String>,
    /// A blank line separates this item from the one before it.
    pub blank_before: bool,
    /// A comment at the end of the item's last line.
    pub trailing_comment: Option<String>,
}

/// What an item is.
#[derive(Clone, Debug, PartialEq)]
pub enum ItemKind {
    /// `case "title"`; only at the top of a file.
    Header(StringLit),
    /// `key = value`.
    Assign(Assignment),
    /// `kind name? { … }`.
    Block(Block),
}

/// `key = value`.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    pub key: Ident,
    pub value: Value,
}

/// `kind name? { items }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    pub kind: Ident,
    pub name: Option<Ident>,
    pub items: Vec<Item>,
    /// Comment on the line of the opening brace.
    pub open_comment: Option<String>,
    /// Comments after the last item of the body.
    pub end_comments: Vec<String>,
    /// Span of the opening brace.
    pub open_span: Span,
}

/// A value with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    pub kind: ValueKind,
    pub span: Span,
}

/// The forms a value takes.
#[derive(Clone, Debug, PartialEq)]
pub enum ValueKind {
    Quantity(Quantity),
    String(StringLit),
    /// A dotted name, `deck_concrete`, `library.paper_hst`, `on`.
    Reference(Vec<Ident>),
    List(Vec<Value>),
    Range(Box<Range>),
}

impl ValueKind {
    /// What a person calls this kind of value, for messages.
    pub fn describe(&self) -> &'static str {
        match self {
            ValueKind::Quantity(q) if q.unit.is_some() => "a quantity with a unit",
            ValueKind::Quantity(_) => "a number",
            ValueKind::String(_) => "a string",
            ValueKind::Reference(_) => "a name",
            ValueKind::List(_) => "a list",
            ValueKind::Range(_) => "a range",
        }
    }
}

/// A string literal (the text between the quotes, escapes resolved).
#[derive(Clone, Debug, PartialEq)]
pub struct StringLit {
    pub text: String,
    pub span: Span,
}

/// A number with an optional unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    pub number: Number,
    pub unit: Option<UnitText>,
    pub span: Span,
}

/// A number as written, and its value.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    /// The literal or the canonical text of a parenthesised expression.
    pub text: String,
    /// The value of the number (of the expression); may be non-finite if the expression is.
    pub value: f64,
    pub span: Span,
}

/// The text of a unit as written, e.g. `kN*s/m`.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitText {
    pub text: String,
    pub span: Span,
}

/// `start .. end step increment`.
#[derive(Clone, Debug, PartialEq)]
pub struct Range {
    pub start: Quantity,
    pub end: Quantity,
    pub step: Option<Quantity>,
}

impl Value {
    /// The dotted name if this value is a reference.
    pub fn as_path(&self) -> Option<String> {
        match &self.kind {
            ValueKind::Reference(parts) => Some(join_path(parts)),
            _ => None,
        }
    }
}

/// `a.b.c` from its parts.
pub fn join_path(parts: &[Ident]) -> String {
    parts.iter().map(|p| p.name.as_str()).collect::<Vec<_>>().join(".")
}
