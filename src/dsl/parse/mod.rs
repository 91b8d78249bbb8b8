//! Text to syntax tree: the pest grammar `grammar/hst.pest`, a tree builder, and the placing of
//! comments onto the items they belong to.

use pest::Parser as _;
use pest::iterators::Pair;
use pest_derive::Parser;

use super::ast::*;
use super::diagnostic::{Diagnostic, Kind};
use super::snippet::LineIndex;
use super::source::lone_cr_to_lf;

#[derive(Parser)]
#[grammar = "../grammar/hst.pest"]
struct HstParser;

/// The deepest nesting of blocks, lists and parenthesised expressions (and unary minus signs in
/// them) a file may have. The bundled cases nest at most four levels. The grammar is read by
/// recursive descent, one stack frame or more per level, as are the tree builder, the formatter
/// and the resolver: a limit checked before parsing keeps each of them far from overflowing a
/// 2 MiB stack (a test thread's) however the text is nested.
pub const MAX_DEPTH: usize = 64;

/// Parses a case file into its syntax tree, or the syntax error.
///
/// Lines may end with `\n`, `\r\n` or `\r`; spans are byte offsets into `source` either way.
pub fn parse(source: &str) -> Result<File, Diagnostic> {
    let text = lone_cr_to_lf(source);
    let source = text.as_ref();
    check_depth(source)?;
    let mut pairs = HstParser::parse(Rule::file, source).map_err(|e| syntax_error(source, e))?;
    let file_pair = pairs
        .next()
        .ok_or_else(|| Diagnostic::new(Kind::Syntax, "empty parse", 0..0, "here"))?;
    let mut items = Vec::new();
    for p in file_pair.into_inner() {
        match p.as_rule() {
            Rule::header => items.push(item_from(header(p))),
            Rule::assignment | Rule::block => items.push(item(p)?),
            _ => {}
        }
    }
    let mut file = File {
        items,
        end_comments: Vec::new(),
    };
    attach_comments(source, &mut file);
    Ok(file)
}

/// Fails at the first `{`, `[`, `(` or unary `-` that is more than [`MAX_DEPTH`] levels deep
/// (outside strings and comments). Runs before the grammar, whose recursion it bounds.
fn check_depth(source: &str) -> Result<(), Diagnostic> {
    // Open brackets; inside parentheses, a run of `-` signs nests `neg` factors too.
    let mut depth = 0usize;
    let mut parens = 0usize;
    let mut minus_run = 0usize;
    let mut too_deep = None;
    scan_code(source, source.len(), |i, b| {
        if too_deep.is_some() {
            return;
        }
        match b {
            b'{' | b'[' | b'(' => {
                depth += 1;
                if b == b'(' {
                    parens += 1;
                }
                minus_run = 0;
            }
            b'}' | b']' | b')' => {
                depth = depth.saturating_sub(1);
                if b == b')' {
                    parens = parens.saturating_sub(1);
                }
                minus_run = 0;
            }
            b'-' if parens > 0 => minus_run += 1,
            b' ' | b'\t' | b'\n' | b'\r' => {}
            _ => minus_run = 0,
        }
        if depth + minus_run > MAX_DEPTH {
            too_deep = Some(i);
        }
    });
    let Some(at) = too_deep else { return Ok(()) };
    let what = match source.as_bytes()[at] {
        b'{' => "block",
        b'[' => "list",
        b'(' => "parenthesis",
        _ => "minus sign",
    };
    Err(Diagnostic::new(
        Kind::TooDeep,
        format!("nested too deep: this {what} is more than {MAX_DEPTH} levels of blocks, lists and parentheses deep"),
        at..at + 1,
        format!("level {}", MAX_DEPTH + 1),
    )
    .with_help(format!(
        "a case needs a few levels; at most {MAX_DEPTH} are read. Check for brackets that are repeated or never closed"
    )))
}

fn item_from((kind, span): (ItemKind, Span)) -> Item {
    Item {
        kind,
        span,
        comments_before: Vec::new(),
        blank_before: false,
        trailing_comment: None,
    }
}

fn span_of(p: &Pair<Rule>) -> Span {
    let s = p.as_span();
    s.start()..s.end()
}

fn header(p: Pair<Rule>) -> (ItemKind, Span) {
    let span = span_of(&p);
    let s = p.into_inner().find(|q| q.as_rule() == Rule::string);
    let lit = s.map(string_lit).unwrap_or(StringLit {
        text: String::new(),
        span: span.clone(),
    });
    (ItemKind::Header(lit), span)
}

fn item(p: Pair<Rule>) -> Result<Item, Diagnostic> {
    let span = span_of(&p);
    let kind = match p.as_rule() {
        Rule::assignment => {
            let mut inner = p.into_inner();
            let key = ident(next(&mut inner, &span)?);
            let value = value(next(&mut inner, &span)?)?;
            ItemKind::Assign(Assignment { key, value })
        }
        _ => {
            let mut kind = None;
            let mut name = None;
            let mut items = Vec::new();
            let mut open_span = span.start..span.start;
            let text = p.as_str();
            let base = span.start;
            for q in p.into_inner() {
                match q.as_rule() {
                    Rule::block_head => {
                        for w in q.into_inner() {
                            if kind.is_none() {
                                kind = Some(ident(w));
                            } else {
                                name = Some(ident(w));
                            }
                        }
                    }
                    Rule::assignment | Rule::block => items.push(item(q)?),
                    _ => {}
                }
            }
            // The brace follows the kind and name; find it after the last of them.
            let after = name.as_ref().or(kind.as_ref()).map_or(base, |i| i.span.end);
            if let Some(off) = text[after - base..].find('{') {
                open_span = after + off..after + off + 1;
            }
            let kind = kind.unwrap_or(Ident {
                name: String::new(),
                span: span.clone(),
            });
            ItemKind::Block(Block {
                kind,
                name,
                items,
                open_comment: None,
                end_comments: Vec::new(),
                open_span,
            })
        }
    };
    Ok(item_from((kind, span)))
}

fn next<'a>(it: &mut pest::iterators::Pairs<'a, Rule>, span: &Span) -> Result<Pair<'a, Rule>, Diagnostic> {
    it.next()
        .ok_or_else(|| Diagnostic::new(Kind::Syntax, "incomplete item", span.clone(), "here"))
}

fn ident(p: Pair<Rule>) -> Ident {
    Ident {
        name: p.as_str().to_string(),
        span: span_of(&p),
    }
}

fn string_lit(p: Pair<Rule>) -> StringLit {
    let span = span_of(&p);
    let raw = p.into_inner().next().map_or("", |q| q.as_str());
    let mut text = String::with_capacity(raw.len());
    let mut chars = raw.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(n) = chars.next() {
                text.push(n);
            }
        } else {
            text.push(c);
        }
    }
    StringLit { text, span }
}

fn value(p: Pair<Rule>) -> Result<Value, Diagnostic> {
    let span = span_of(&p);
    let kind = match p.as_rule() {
        Rule::quantity => ValueKind::Quantity(quantity(p)?),
        Rule::string => ValueKind::String(string_lit(p)),
        Rule::reference => {
            let base = span.start;
            let mut parts = Vec::new();
            let mut off = 0;
            for part in p.as_str().split('.') {
                parts.push(Ident {
                    name: part.to_string(),
                    span: base + off..base + off + part.len(),
                });
                off += part.len() + 1;
            }
            ValueKind::Reference(parts)
        }
        Rule::list => {
            let mut values = Vec::new();
            for q in p.into_inner() {
                values.push(value(q)?);
            }
            ValueKind::List(values)
        }
        Rule::range => {
            let mut qs = Vec::new();
            for q in p.into_inner() {
                if q.as_rule() == Rule::quantity {
                    qs.push(quantity(q)?);
                }
            }
            let mut it = qs.into_iter();
            let (Some(start), Some(end)) = (it.next(), it.next()) else {
                return Err(Diagnostic::new(Kind::Syntax, "incomplete range", span, "here"));
            };
            ValueKind::Range(Box::new(Range {
                start,
                end,
                step: it.next(),
            }))
        }
        _ => return Err(Diagnostic::new(Kind::Syntax, "unexpected value", span, "here")),
    };
    Ok(Value { kind, span })
}

fn quantity(p: Pair<Rule>) -> Result<Quantity, Diagnostic> {
    let span = span_of(&p);
    let mut number = None;
    let mut unit = None;
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::number => number = Some(parse_number(q)?),
            Rule::unit => {
                unit = Some(UnitText {
                    text: q.as_str().to_string(),
                    span: span_of(&q),
                })
            }
            _ => {}
        }
    }
    let number = number.ok_or_else(|| Diagnostic::new(Kind::Syntax, "missing number", span.clone(), "here"))?;
    Ok(Quantity { number, unit, span })
}

fn parse_number(p: Pair<Rule>) -> Result<Number, Diagnostic> {
    let span = span_of(&p);
    let inner = p.into_inner().next();
    match inner {
        Some(q) if q.as_rule() == Rule::literal => {
            let text = q.as_str().to_string();
            let value = text.parse::<f64>().unwrap_or(f64::NAN);
            Ok(Number { text, value, span })
        }
        Some(q) if q.as_rule() == Rule::expression => {
            let sum = q.into_inner().next();
            let (text, value) = match sum {
                Some(s) => eval_sum(s),
                None => (String::new(), f64::NAN),
            };
            Ok(Number {
                text: format!("({text})"),
                value,
                span,
            })
        }
        _ => Err(Diagnostic::new(Kind::Syntax, "malformed number", span, "here")),
    }
}

/// Evaluates a sum and gives its canonical text (`2 * pi * 1e-8`).
fn eval_sum(p: Pair<Rule>) -> (String, f64) {
    let mut text = String::new();
    let mut acc = 0.0;
    let mut op = "+";
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::add_op => op = if q.as_str() == "-" { "-" } else { "+" },
            _ => {
                let (t, v) = eval_product(q);
                if text.is_empty() {
                    text = t;
                    acc = v;
                } else {
                    text = format!("{text} {op} {t}");
                    acc = if op == "-" { acc - v } else { acc + v };
                }
            }
        }
    }
    (text, acc)
}

fn eval_product(p: Pair<Rule>) -> (String, f64) {
    let mut text = String::new();
    let mut acc = 1.0;
    let mut op = "*";
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::mul_op => op = if q.as_str() == "/" { "/" } else { "*" },
            _ => {
                let (t, v) = eval_factor(q);
                if text.is_empty() {
                    text = t;
                    acc = v;
                } else {
                    text = format!("{text} {op} {t}");
                    acc = if op == "/" { acc / v } else { acc * v };
                }
            }
        }
    }
    (text, acc)
}

fn eval_factor(p: Pair<Rule>) -> (String, f64) {
    let Some(q) = p.into_inner().next() else {
        return (String::new(), f64::NAN);
    };
    match q.as_rule() {
        Rule::unsigned => (q.as_str().to_string(), q.as_str().parse().unwrap_or(f64::NAN)),
        Rule::pi => ("pi".to_string(), std::f64::consts::PI),
        Rule::neg => {
            let (t, v) = q.into_inner().next().map_or((String::new(), f64::NAN), eval_factor);
            (format!("-{t}"), -v)
        }
        Rule::sum => {
            let (t, v) = eval_sum(q);
            (format!("({t})"), v)
        }
        _ => (String::new(), f64::NAN),
    }
}

/// What a person calls a grammar rule in "expected …" messages.
fn describe_rule(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::EOI => "end of file",
        Rule::header => "`case \"title\"`",
        Rule::assignment | Rule::ident => "a name (a key or a block kind)",
        Rule::block | Rule::block_head => "a block",
        Rule::range => "a range",
        Rule::list => "a list `[…]`",
        Rule::quantity | Rule::number | Rule::literal | Rule::expression => "a number",
        Rule::string => "a string",
        Rule::reference => "a name",
        Rule::unit | Rule::unit_term => "a unit",
        Rule::step_kw => "`step`",
        Rule::sum | Rule::product | Rule::factor | Rule::unsigned | Rule::pi | Rule::neg => "a number or `pi`",
        Rule::add_op | Rule::mul_op => "an operator",
        _ => return None,
    })
}

/// The indentation of each line of a text, computed when first asked for.
struct Indents<'a> {
    source: &'a str,
    lines: LineIndex,
    known: Vec<Option<usize>>,
}

impl<'a> Indents<'a> {
    fn new(source: &'a str) -> Self {
        let lines = LineIndex::new(source);
        let known = vec![None; lines.len()];
        Indents { source, lines, known }
    }

    /// Spaces and tabs at the start of the line holding `pos`.
    fn of_line(&mut self, pos: usize) -> usize {
        let line = self.lines.line_of(pos);
        let range = self.lines.range(line);
        let source = self.source;
        *self.known[line].get_or_insert_with(|| source[range].bytes().take_while(|c| *c == b' ' || *c == b'\t').count())
    }
}

/// A `{` that was closed by a `}` indented less than its own line: the `}` was probably meant
/// for an outer block, and this `{` is the one left open.
fn suspicious_brace(source: &str, pos: usize) -> Option<usize> {
    let mut stack: Vec<usize> = Vec::new();
    let mut suspect = None;
    let mut indents = Indents::new(source);
    scan_code(source, pos, |i, b| match b {
        b'{' => stack.push(i),
        b'}' => {
            if let Some(open) = stack.pop()
                && suspect.is_none()
                && indents.of_line(i) < indents.of_line(open)
            {
                suspect = Some(open);
            }
        }
        _ => {}
    });
    suspect
}

/// Calls `f` with the offset and byte of every character of code before `pos` (not in a string
/// or a comment).
fn scan_code(source: &str, pos: usize, f: impl FnMut(usize, u8)) {
    scan(source, pos, f, |_, _| {});
}

/// Walks the source up to `pos`: `code` gets every character outside strings and comments,
/// `comment` the span of every comment (from `#` to the end of its line).
fn scan(source: &str, pos: usize, mut code: impl FnMut(usize, u8), mut comment: impl FnMut(usize, usize)) {
    let bytes = source.as_bytes();
    let mut i = 0;
    let mut in_string = false;
    while i < pos.min(bytes.len()) {
        let b = bytes[i];
        if in_string {
            match b {
                b'\\' => i += 1,
                b'"' | b'\n' => in_string = false,
                _ => {}
            }
        } else if b == b'"' {
            in_string = true;
        } else if b == b'#' {
            let end = source[i..].find('\n').map_or(bytes.len(), |n| i + n);
            comment(i, end);
            i = end;
            continue;
        } else {
            code(i, b);
        }
        i += 1;
    }
}

/// Open brackets (`{` or `[`) at `pos`, outermost first, skipping strings and comments.
fn open_brackets(source: &str, pos: usize) -> Vec<(usize, u8)> {
    let mut stack = Vec::new();
    scan_code(source, pos, |i, b| match b {
        b'{' | b'[' => stack.push((i, b)),
        b'}' | b']' => {
            stack.pop();
        }
        _ => {}
    });
    stack
}

/// The token at `rest`: up to white space or a delimiter, at least one character, at most 40 bytes.
fn token_len(rest: &str) -> usize {
    let first = rest.chars().next().map_or(0, char::len_utf8);
    let len = rest
        .char_indices()
        .find(|(i, c)| c.is_whitespace() || (*i > 0 && ",;[]{}()=:".contains(*c)))
        .map_or(rest.len(), |(i, _)| i)
        .max(first);
    let mut len = len.min(40);
    while !rest.is_char_boundary(len) {
        len -= 1;
    }
    len
}

fn syntax_error(source: &str, e: pest::error::Error<Rule>) -> Diagnostic {
    use pest::error::{ErrorVariant, InputLocation};
    let start = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let mut start = start.min(source.len());
    while !source.is_char_boundary(start) {
        start -= 1;
    }
    // An item that starts with a name fails after the name when `=` or `{` is missing: point there.
    let mut after_key = false;
    let word = source[start..]
        .bytes()
        .take_while(|b| b.is_ascii_alphanumeric() || *b == b'_')
        .count();
    if word > 0 && (source.as_bytes()[start].is_ascii_alphabetic() || source.as_bytes()[start] == b'_') {
        let gap = source[start + word..]
            .bytes()
            .take_while(|b| *b == b' ' || *b == b'\t')
            .count();
        let next = source.as_bytes().get(start + word + gap).copied();
        if next.is_some_and(|c| {
            !(c == b'=' || c == b'{' || c.is_ascii_alphabetic() || c == b'_' || c == b'\n' || c == b'\r')
        }) {
            start += word + gap;
            after_key = true;
        }
    }
    let rest = &source[start..];
    let at_end = rest.trim().is_empty();
    let brackets = open_brackets(source, start);
    if at_end && let Some(&(open, b)) = brackets.last() {
        let (close, what) = if b == b'{' { ('}', "block") } else { (']', "list") };
        let d = Diagnostic::new(
            Kind::Syntax,
            format!("syntax error: expected `{close}`, found end of file"),
            open..open + 1,
            format!("this `{}` is never closed", b as char),
        );
        // With the layout as a guide, point at the inner block that lost its `}`.
        return match suspicious_brace(source, start).filter(|s| b == b'{' && *s != open) {
            Some(inner) => Diagnostic::new(
                Kind::Syntax,
                format!("syntax error: expected `{close}`, found end of file"),
                inner..inner + 1,
                "this `{` is probably not closed",
            )
            .with_label(open..open + 1, "so this one is never closed")
            .with_help("the `}` that closes this block is indented like an outer block's: add the missing `}`"),
            None => d.with_help(format!("close the {what} with `{close}`")),
        };
    }
    let len = token_len(rest);
    let found = if at_end {
        "end of file".to_string()
    } else {
        format!("`{}`", &rest[..len])
    };
    let mut expected: Vec<&'static str> = match &e.variant {
        ErrorVariant::ParsingError { positives, .. } => positives.iter().filter_map(|r| describe_rule(*r)).collect(),
        ErrorVariant::CustomError { .. } => Vec::new(),
    };
    expected.sort_unstable();
    expected.dedup();
    let in_list = brackets.last().is_some_and(|&(_, b)| b == b'[');
    // pest leaves literal tokens out of its expectations: put them back where the context says.
    if rest.starts_with(':') {
        expected = vec!["`=`"];
    } else if after_key {
        expected = vec!["`=`", "`{`"];
    } else if in_list && (expected.is_empty() || expected == ["a unit"]) {
        expected = vec!["`,`", "`]`", "a unit"];
    } else if expected == ["a unit"] {
        expected = vec!["a unit", "the next item"];
    }
    let expected_text = match expected.len() {
        0 => "valid syntax".to_string(),
        1 => expected[0].to_string(),
        _ => {
            let (last, init) = expected.split_last().unwrap_or((&"", &[]));
            format!("{} or {}", init.join(", "), last)
        }
    };
    let help = syntax_hint(source, start, rest, in_list);
    // At the end of the file, underline the last thing written.
    let span = if at_end {
        let end = source.trim_end().len();
        let last = source[..end].chars().next_back().map_or(0, char::len_utf8);
        end - last..end
    } else {
        start..start + len
    };
    Diagnostic::new(
        Kind::Syntax,
        format!("syntax error: expected {expected_text}, found {found}"),
        span,
        format!("expected {expected_text}"),
    )
    .with_help_opt(help)
}

/// The word just before `pos` (skipping spaces and new lines) and where it starts.
fn word_before(source: &str, pos: usize) -> Option<(usize, &str)> {
    let before = source[..pos].trim_end();
    let start = before
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_ascii_alphanumeric() || *c == '_' || *c == '.')
        .last()
        .map(|(i, _)| i)?;
    Some((start, &before[start..]))
}

fn syntax_hint(source: &str, start: usize, rest: &str, in_list: bool) -> Option<String> {
    let prev = source[..start].trim_end();
    if rest.starts_with(':') {
        return Some("keys are set with `=`, e.g. `span = 12 m`".into());
    }
    if prev.ends_with('=') {
        return Some(
            "a value is a number with an optional unit (`12 m`), a string (`\"…\"`), a name, a list `[a, b]` or a range `a .. b step c`"
                .into(),
        );
    }
    // `key =` at the end of a line, then `block {` on the next: the block's kind became the value.
    if rest.starts_with('{')
        && let Some((w, word)) = word_before(source, start)
    {
        let before = &source[..w];
        let trimmed = before.trim_end();
        if let Some(key_end) = trimmed.strip_suffix('=')
            && before[trimmed.len()..].contains('\n')
        {
            let key = key_end
                .trim_end()
                .rsplit(|c: char| c.is_whitespace() || c == '{')
                .next()
                .unwrap_or("");
            return Some(format!(
                "`{key} =` has no value on its line, so `{word}` on the next line was read as its value: write the value after `=`"
            ));
        }
    }
    if (rest.starts_with('/') || rest.starts_with('*'))
        && source[..start].ends_with(|c: char| c.is_whitespace())
        && prev.ends_with(|c: char| c.is_ascii_alphanumeric())
    {
        return Some("a unit is written without spaces: `N/m`, `kN*s/m`".into());
    }
    if in_list && rest.starts_with(|c: char| c.is_ascii_alphanumeric() || c == '"' || c == '-') {
        return Some("list elements are separated by `,`: `[1, 4]`".into());
    }
    if rest.starts_with('}') || rest.trim().is_empty() {
        return Some("check that every `{` has its `}` and every key has `= value`".into());
    }
    if rest.starts_with(',') || rest.starts_with(';') {
        return Some(
            "items are separated by spaces or new lines, not by `,` or `;` (commas only separate list elements)".into(),
        );
    }
    if rest.starts_with('"') {
        return Some("a string is a value: write `key = \"…\"`".into());
    }
    None
}

/// A comment found in the source: its span (from `#`) and its text after the `#`.
struct Comment {
    start: usize,
    text: String,
}

/// Finds comments, skipping `#` inside strings.
fn scan_comments(source: &str) -> Vec<Comment> {
    let mut out = Vec::new();
    scan(
        source,
        source.len(),
        |_, _| {},
        |start, end| {
            out.push(Comment {
                start,
                text: source[start + 1..end].trim_end().to_string(),
            });
        },
    );
    out
}

fn same_line(lines: &LineIndex, a: usize, b: usize) -> bool {
    lines.line_of(a) == lines.line_of(b)
}

fn has_blank_line(text: &str) -> bool {
    let mut lines = text.split('\n');
    lines.next();
    let mut rest: Vec<&str> = lines.collect();
    rest.pop();
    rest.iter().any(|l| l.trim().is_empty())
}

/// Places each comment on the item it belongs to: a comment on the line where an item ends is
/// its trailing comment; a comment on the line of a block's `{` is the block's open comment; any
/// other comment goes above the next item of the same block, or to the block's end comments.
/// Comments inside a value (a list over several lines) go above its item.
fn attach_comments(source: &str, file: &mut File) {
    let comments = scan_comments(source);
    let mut it = comments.into_iter().peekable();
    let mut end = Vec::new();
    let lines = LineIndex::new(source);
    let ctx = Attach { source, lines: &lines };
    attach_in(&ctx, &mut file.items, &mut end, None, 0, source.len(), &mut it);
    file.end_comments = end;
}

/// The text comments are attached in, and its lines.
struct Attach<'a> {
    source: &'a str,
    lines: &'a LineIndex,
}

fn attach_in(
    ctx: &Attach,
    items: &mut [Item],
    end_comments: &mut Vec<String>,
    mut open_comment: Option<&mut Option<String>>,
    container_start: usize,
    container_end: usize,
    comments: &mut std::iter::Peekable<std::vec::IntoIter<Comment>>,
) {
    let source = ctx.source;
    let lines = ctx.lines;
    let mut prev_end = container_start;
    let mut pending: Vec<String> = Vec::new();
    let mut pending_start: Option<usize> = None;
    for item in items.iter_mut() {
        while let Some(c) = comments.peek() {
            if c.start >= item.span.start {
                break;
            }
            let Some(c) = comments.next() else { break };
            if let Some(slot) = open_comment.as_deref_mut()
                && slot.is_none()
                && pending.is_empty()
                && same_line(lines, container_start, c.start)
            {
                *slot = Some(c.text);
                prev_end = c.start;
                continue;
            }
            if pending.is_empty() {
                pending_start = Some(c.start);
            }
            pending.push(c.text);
        }
        let lead_start = pending_start.unwrap_or(item.span.start);
        item.blank_before = has_blank_line(&source[prev_end.min(lead_start)..lead_start]);
        item.comments_before = std::mem::take(&mut pending);
        pending_start = None;
        if let ItemKind::Block(b) = &mut item.kind {
            let inner_start = b.open_span.end;
            let inner_end = item.span.end.saturating_sub(1);
            attach_in(
                ctx,
                &mut b.items,
                &mut b.end_comments,
                Some(&mut b.open_comment),
                inner_start,
                inner_end,
                comments,
            );
        } else {
            // Comments inside a multi-line value stay with the item, above it.
            while let Some(c) = comments.peek() {
                if c.start >= item.span.end {
                    break;
                }
                if let Some(c) = comments.next() {
                    item.comments_before.push(c.text);
                }
            }
        }
        if let Some(c) = comments.peek()
            && c.start < container_end
            && same_line(lines, item.span.end, c.start)
            && let Some(c) = comments.next()
        {
            item.trailing_comment = Some(c.text);
        }
        prev_end = item.span.end;
    }
    // Comments after the last item, up to the end of this container.
    while let Some(c) = comments.peek() {
        if c.start >= container_end {
            break;
        }
        if let Some(c) = comments.next() {
            if let Some(slot) = open_comment.as_deref_mut()
                && items.is_empty()
                && slot.is_none()
                && same_line(lines, container_start, c.start)
            {
                *slot = Some(c.text);
                continue;
            }
            end_comments.push(c.text);
        }
    }
    end_comments.splice(0..0, pending);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assigns(f: &File) -> Vec<(String, String)> {
        f.items
            .iter()
            .filter_map(|i| match &i.kind {
                ItemKind::Assign(a) => Some((a.key.name.clone(), format!("{:?}", a.value.kind))),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn a_number_without_unit_does_not_swallow_the_next_key() {
        let f = parse("nu = 0.2  rho = 2500 kg/m3").unwrap();
        let a = assigns(&f);
        assert_eq!(a.len(), 2);
        assert!(a[0].1.contains("unit: None"), "{}", a[0].1);
        assert!(a[1].1.contains("kg/m3"));
    }

    #[test]
    fn a_number_without_unit_does_not_swallow_the_next_block() {
        let f = parse("count = 5 material concrete { E = 31 GPa }\nx = 2 bridge { }").unwrap();
        assert_eq!(f.items.len(), 4);
    }

    #[test]
    fn units_never_start_a_new_line() {
        let f = parse("count = 5\nm = 3").unwrap();
        assert_eq!(f.items.len(), 2);
    }

    #[test]
    fn ranges_with_and_without_units() {
        let f = parse("a = 20 m/s .. 120 m/s step 1 m/s\nb = 1 .. 10 step 2\nc = 0.5 m .. 50 m").unwrap();
        for i in &f.items {
            let ItemKind::Assign(a) = &i.kind else { panic!() };
            assert!(matches!(a.value.kind, ValueKind::Range(_)), "{:?}", a.value.kind);
        }
    }

    #[test]
    fn expressions_evaluate() {
        let f = parse("s = (2 * pi * 1e-8) m3\nt = (1 - (2 + 3) / 5)\nu = (-2*-3)").unwrap();
        let vals: Vec<f64> = f
            .items
            .iter()
            .map(|i| match &i.kind {
                ItemKind::Assign(Assignment {
                    value:
                        Value {
                            kind: ValueKind::Quantity(q),
                            ..
                        },
                    ..
                }) => q.number.value,
                _ => f64::NAN,
            })
            .collect();
        assert!((vals[0] - 2.0 * std::f64::consts::PI * 1e-8).abs() < 1e-20);
        assert_eq!(vals[1], 0.0);
        assert_eq!(vals[2], 6.0);
    }

    #[test]
    fn comments_are_attached() {
        let src = "# top\ncase \"x\"\n\nbridge {  # open\n  # above span\n  span = 12 m  # trailing\n  # end\n}  # after\n# last\n";
        let f = parse(src).unwrap();
        assert_eq!(f.items[0].comments_before, vec![" top"]);
        let b = &f.items[1];
        assert!(b.blank_before);
        assert_eq!(b.trailing_comment.as_deref(), Some(" after"));
        let ItemKind::Block(blk) = &b.kind else { panic!() };
        assert_eq!(blk.open_comment.as_deref(), Some(" open"));
        assert_eq!(blk.items[0].comments_before, vec![" above span"]);
        assert_eq!(blk.items[0].trailing_comment.as_deref(), Some(" trailing"));
        assert_eq!(blk.end_comments, vec![" end"]);
        assert_eq!(f.end_comments, vec![" last"]);
    }

    #[test]
    fn hash_in_string_is_not_a_comment() {
        let f = parse("case \"a # b\"\n").unwrap();
        assert!(f.end_comments.is_empty());
    }

    #[test]
    fn syntax_error_names_what_was_expected() {
        let e = parse("bridge {\n  span: 12 m\n}").unwrap_err();
        assert_eq!(e.kind, Kind::Syntax);
        assert!(e.help.unwrap().contains("`=`"));
    }
}
