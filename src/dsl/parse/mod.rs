//! Text to syntax tree: the pest grammar `grammar/hst.pest`, a tree builder, and the placing of
//! comments onto the items they belong to (`comments.rs`); a syntax error says what was expected
//! and where (`errors.rs`).

use pest::Parser as _;
use pest::iterators::Pair;
use pest_derive::Parser;

use super::ast::*;
use super::diagnostic::{Diagnostic, Kind};
use super::source::lone_cr_to_lf;

mod comments;
mod errors;

use comments::attach_comments;
use errors::syntax_error;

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
