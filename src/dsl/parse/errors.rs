//! Syntax errors a person can act on: what was expected, in words; the `{` left open when a `}`
//! closes the wrong block; the bracket a list or block is still open in; a hint for a common slip.

use super::{Rule, scan_code};
use crate::dsl::diagnostic::{Diagnostic, Kind};
use crate::dsl::snippet::LineIndex;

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

pub(super) fn syntax_error(source: &str, e: pest::error::Error<Rule>) -> Diagnostic {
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
