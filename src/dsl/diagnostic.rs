//! Diagnostics: what went wrong in a case file, where, and what would fix it.
//!
//! A [`Diagnostic`] is plain data (a kind, a message, labelled spans, a hint). Rendering with
//! miette happens only here and at the command line, so the library stays free of terminal
//! concerns. [`render`] produces the text a user sees: file, line and column, the source line
//! with the span underlined, and the help.

use std::fmt;

use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, SourceSpan};

use super::ast::Span;
use super::snippet::{Excerpt, LineIndex};

/// Diagnostics printed for one file; the rest are counted.
pub const MAX_SHOWN: usize = 50;
/// A message, label or help longer than this many characters is cut (they quote the user's
/// words, which may be of any length).
const MAX_TEXT_CHARS: usize = 400;

/// The kinds of error, each with a stable code printed as `hst::<code>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// The text does not follow the grammar.
    Syntax,
    /// A block kind that does not exist here.
    UnknownBlock,
    /// A key that does not exist in this block.
    UnknownKey,
    /// A required key is absent.
    MissingKey,
    /// A required block is absent.
    MissingBlock,
    /// The same key twice in one block.
    DuplicateKey,
    /// A block that may appear once appears twice.
    DuplicateBlock,
    /// Two items of one kind share a name.
    DuplicateName,
    /// A block that must be named has no name, or one that takes no name has one.
    BlockName,
    /// A unit symbol that is not known.
    UnknownUnit,
    /// A quantity whose dimension is not the field's.
    WrongDimension,
    /// A value of the wrong form (a list where a number is expected, …).
    WrongType,
    /// A value outside its physical range.
    OutOfRange,
    /// Keys that cannot be given together, or a key that does not apply.
    Conflict,
    /// A name that refers to nothing defined in the file.
    UnresolvedReference,
    /// A `library.` name that the library does not hold.
    UnknownLibraryItem,
    /// A word that is not one of the values a key accepts (`model = multibdy`).
    UnknownWord,
    /// A value too coarse for the analysis to be right (a time step, a mesh, a cutoff), with the
    /// admissible range (`analysis::plan`).
    UnderResolved,
    /// A value that makes an analysis cost more steps or memory than the run may use.
    OverBudget,
    /// Blocks, lists or parentheses nested deeper than [`crate::dsl::parse::MAX_DEPTH`].
    TooDeep,
    /// The file is not UTF-8 text.
    Encoding,
}

impl Kind {
    /// Stable short code, used in `hst::<code>` and in JSON output.
    pub fn code(self) -> &'static str {
        match self {
            Kind::Syntax => "syntax",
            Kind::UnknownBlock => "unknown_block",
            Kind::UnknownKey => "unknown_key",
            Kind::MissingKey => "missing_key",
            Kind::MissingBlock => "missing_block",
            Kind::DuplicateKey => "duplicate_key",
            Kind::DuplicateBlock => "duplicate_block",
            Kind::DuplicateName => "duplicate_name",
            Kind::BlockName => "block_name",
            Kind::UnknownUnit => "unknown_unit",
            Kind::WrongDimension => "wrong_dimension",
            Kind::WrongType => "wrong_type",
            Kind::OutOfRange => "out_of_range",
            Kind::Conflict => "conflict",
            Kind::UnresolvedReference => "unresolved_reference",
            Kind::UnknownLibraryItem => "unknown_library_item",
            Kind::UnknownWord => "unknown_word",
            Kind::UnderResolved => "under_resolved",
            Kind::OverBudget => "over_budget",
            Kind::TooDeep => "too_deep",
            Kind::Encoding => "encoding",
        }
    }
}

/// A span with the text printed under it.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    pub span: Span,
    pub text: String,
}

/// One problem in a case file.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    pub kind: Kind,
    pub message: String,
    /// The first label is the primary one; the others point at related places.
    pub labels: Vec<Label>,
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic with one label.
    pub fn new(kind: Kind, message: impl Into<String>, span: Span, label: impl Into<String>) -> Self {
        Diagnostic {
            kind,
            message: message.into(),
            labels: vec![Label {
                span,
                text: label.into(),
            }],
            help: None,
        }
    }

    /// A diagnostic about the file as a whole, with no place in it.
    pub fn unlocated(kind: Kind, message: impl Into<String>) -> Self {
        Diagnostic {
            kind,
            message: message.into(),
            labels: Vec::new(),
            help: None,
        }
    }

    /// Adds a hint.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Adds a hint if there is one.
    pub fn with_help_opt(mut self, help: Option<String>) -> Self {
        self.help = help;
        self
    }

    /// Adds a secondary label.
    pub fn with_label(mut self, span: Span, text: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            text: text.into(),
        });
        self
    }

    /// Where the primary label starts (byte offset), for sorting.
    pub fn offset(&self) -> usize {
        self.labels.first().map_or(0, |l| l.span.start)
    }
}

/// 1-based line and column (in characters) of a byte offset. A line ends at `\n`, `\r\n` or a
/// lone `\r`.
pub fn line_col(source: &str, offset: usize) -> (usize, usize) {
    LineIndex::new(source).line_col(source, offset)
}

/// How to draw a rendered diagnostic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Unicode box drawing with colours, for terminals.
    Color,
    /// Unicode box drawing without colours (snapshot tests, pipes).
    Plain,
}

struct Rendered<'a> {
    diagnostic: &'a Diagnostic,
    source: Excerpt<'a>,
    location: String,
}

/// `text`, cut to [`MAX_TEXT_CHARS`] characters.
fn clip_text(text: &str) -> String {
    match text.char_indices().nth(MAX_TEXT_CHARS) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_string(),
    }
}

impl fmt::Debug for Rendered<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&clip_text(&self.diagnostic.message))
    }
}

impl fmt::Display for Rendered<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.location, clip_text(&self.diagnostic.message))
    }
}

impl std::error::Error for Rendered<'_> {}

impl miette::Diagnostic for Rendered<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        Some(Box::new(format!("hst::{}", self.diagnostic.kind.code())))
    }

    fn help<'b>(&'b self) -> Option<Box<dyn fmt::Display + 'b>> {
        self.diagnostic
            .help
            .as_ref()
            .map(|h| Box::new(clip_text(h)) as Box<dyn fmt::Display>)
    }

    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        Some(Box::new(
            self.diagnostic
                .labels
                .iter()
                .zip(&self.source.labels)
                .enumerate()
                .map(|(i, (l, span))| {
                    let span = SourceSpan::from(span.clone());
                    let text = Some(clip_text(&l.text));
                    if i == 0 {
                        LabeledSpan::new_primary_with_span(text, span)
                    } else {
                        LabeledSpan::new_with_span(text, span)
                    }
                }),
        ))
    }
}

/// Renders one diagnostic for `file` (the name shown) with its `source` text.
///
/// The first line is `error: FILE:LINE:COLUMN: message`, so that editors and grep find it, then
/// the miette drawing of the source with the labels and the help.
pub fn render(diagnostic: &Diagnostic, file: &str, source: &str, style: Style, width: usize) -> String {
    render_indexed(diagnostic, file, source, &LineIndex::new(source), style, width)
}

/// [`render`] with the file's line index, built once for all its diagnostics. The time taken is
/// that of the lines shown, not of the file.
fn render_indexed(
    diagnostic: &Diagnostic,
    file: &str,
    source: &str,
    index: &LineIndex,
    style: Style,
    width: usize,
) -> String {
    let (line, col) = index.line_col(source, diagnostic.offset());
    let location = if diagnostic.labels.is_empty() {
        file.to_string()
    } else {
        format!("{file}:{line}:{col}")
    };
    let spans: Vec<Span> = diagnostic.labels.iter().map(|l| l.span.clone()).collect();
    let rendered = Rendered {
        diagnostic,
        source: Excerpt::new(file, source, index, &spans),
        location,
    };
    let theme = match style {
        Style::Color => GraphicalTheme::unicode(),
        Style::Plain => GraphicalTheme::unicode_nocolor(),
    };
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(width)
        .with_links(false);
    let mut out = String::new();
    if handler.render_report(&mut out, &rendered).is_err() {
        out = format!("{rendered}\n");
    }
    format!("error: {out}")
}

/// Renders the diagnostics of a file in source order: the first [`MAX_SHOWN`], a line counting
/// the others, and a closing count line.
pub fn render_all(diagnostics: &[Diagnostic], file: &str, source: &str, style: Style, width: usize) -> String {
    let mut sorted: Vec<&Diagnostic> = diagnostics.iter().collect();
    sorted.sort_by_key(|d| d.offset());
    let index = LineIndex::new(source);
    let mut out = String::new();
    for d in sorted.iter().take(MAX_SHOWN) {
        out.push_str(&render_indexed(d, file, source, &index, style, width));
        out.push('\n');
    }
    let n = sorted.len();
    if n > MAX_SHOWN {
        let more = n - MAX_SHOWN;
        out.push_str(&format!(
            "… and {more} more error{}\n\n",
            if more == 1 { "" } else { "s" }
        ));
    }
    out.push_str(&format!("{file}: {n} error{}\n", if n == 1 { "" } else { "s" }));
    out
}

/// The closest candidate to `word` if it is close enough to be a plausible typo.
pub fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    // No name of the language is this long: a long word is no typo, and comparing it would cost
    // its length times every candidate's.
    if word.len() > 64 {
        return None;
    }
    let lower = word.to_lowercase();
    candidates
        .into_iter()
        .map(|c| {
            let cl = c.to_lowercase();
            let mut score = strsim::jaro_winkler(&lower, &cl);
            // A part of a longer name (`concret` for `deck_concrete`) is a plausible slip too.
            let part = cl
                .split(['_', '.'])
                .any(|p| p.len() >= 3 && strsim::levenshtein(p, &lower) <= 1);
            if part {
                score = score.max(0.85);
            }
            (c, score)
        })
        .filter(|(_, s)| *s >= 0.8)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(c, _)| c)
}

/// "did you mean `x`?" or a list of what is allowed.
pub fn suggestion_help(word: &str, candidates: &[&str]) -> String {
    match did_you_mean(word, candidates.iter().copied()) {
        Some(c) => format!("did you mean `{c}`?"),
        None => format!("expected one of: {}", list_names(candidates)),
    }
}

/// `a`, `b` and `c` quoted for a message.
pub fn list_names(names: &[&str]) -> String {
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_and_column_are_one_based() {
        let s = "ab\ncd\nef";
        assert_eq!(line_col(s, 0), (1, 1));
        assert_eq!(line_col(s, 4), (2, 2));
        assert_eq!(line_col(s, 100), (3, 3));
    }

    #[test]
    fn did_you_mean_finds_typos() {
        assert_eq!(did_you_mean("spam", ["span", "slab"]), Some("span"));
        assert_eq!(did_you_mean("xyzzy", ["span", "slab"]), None);
    }
}
