//! The canonical text of a syntax tree (`hst fmt`).
//!
//! Rules, chosen to read well and diff well:
//! - two spaces of indentation per block level, one item per line;
//! - a block whose body is at most five assignments, with no comments inside, that fits in
//!   [`WIDTH`] columns is written on one line: `material concrete { E = 31 GPa  nu = 0.2 }`;
//! - numbers and units are kept as written (`560e6 N/m` stays), spacing is normalised
//!   (`12 m`, `a .. b step c`, `[1, 4]`); a list too long for one line gets one element a line;
//! - comments are kept where they were (above an item, at the end of its line, on a block's
//!   opening line, at the end of a body); runs of blank lines shrink to one.
//!
//! Formatting is idempotent: `format(parse(format(f)))` equals `format(f)`.

use super::ast::*;

/// Longest line the formatter aims for.
pub const WIDTH: usize = 96;
const MAX_INLINE_ITEMS: usize = 5;

/// The canonical text of a file.
pub fn format_file(file: &File) -> String {
    let mut out = String::new();
    write_items(&mut out, &file.items, 0);
    for c in &file.end_comments {
        out.push_str(&comment_line(0, c));
    }
    out
}

fn indent(level: usize) -> String {
    "  ".repeat(level)
}

fn comment_line(level: usize, text: &str) -> String {
    format!("{}#{}\n", indent(level), text)
}

fn write_items(out: &mut String, items: &[Item], level: usize) {
    for (i, item) in items.iter().enumerate() {
        let top_level_block = level == 0 && i > 0 && matches!(item.kind, ItemKind::Block(_));
        if i > 0 && (item.blank_before || top_level_block) {
            out.push('\n');
        }
        for c in &item.comments_before {
            out.push_str(&comment_line(level, c));
        }
        write_item(out, item, level);
    }
}

fn write_item(out: &mut String, item: &Item, level: usize) {
    let pad = indent(level);
    let trailing = item
        .trailing_comment
        .as_ref()
        .map(|c| format!("  #{c}"))
        .unwrap_or_default();
    match &item.kind {
        ItemKind::Header(s) => out.push_str(&format!("{pad}case {}{trailing}\n", string_text(&s.text))),
        ItemKind::Assign(a) => {
            let head = format!("{pad}{} = ", a.key.name);
            out.push_str(&head);
            out.push_str(&value_text(&a.value, level, head.len()));
            out.push_str(&trailing);
            out.push('\n');
        }
        ItemKind::Block(b) => {
            let head = match &b.name {
                Some(n) => format!("{pad}{} {} {{", b.kind.name, n.name),
                None => format!("{pad}{} {{", b.kind.name),
            };
            if let Some(line) = inline_block(b, &head)
                && line.len() + trailing.len() <= WIDTH
            {
                out.push_str(&line);
                out.push_str(&trailing);
                out.push('\n');
                return;
            }
            out.push_str(&head);
            if let Some(c) = &b.open_comment {
                out.push_str(&format!("  #{c}"));
            }
            out.push('\n');
            write_items(out, &b.items, level + 1);
            for c in &b.end_comments {
                out.push_str(&comment_line(level + 1, c));
            }
            out.push_str(&format!("{pad}}}{trailing}\n"));
        }
    }
}

/// The one-line form of a block, if the rules allow it.
fn inline_block(b: &Block, head: &str) -> Option<String> {
    if b.open_comment.is_some() || !b.end_comments.is_empty() || b.items.len() > MAX_INLINE_ITEMS {
        return None;
    }
    let mut parts = Vec::new();
    for item in &b.items {
        let ItemKind::Assign(a) = &item.kind else { return None };
        if !item.comments_before.is_empty() || item.trailing_comment.is_some() {
            return None;
        }
        let v = value_text(&a.value, 0, 0);
        if v.contains('\n') {
            return None;
        }
        parts.push(format!("{} = {}", a.key.name, v));
    }
    let line = if parts.is_empty() {
        format!("{head} }}")
    } else {
        format!("{head} {} }}", parts.join("  "))
    };
    (line.len() <= WIDTH).then_some(line)
}

/// A string literal with `"` and `\` escaped.
pub fn string_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        if c == '"' || c == '\\' {
            out.push('\\');
        }
        out.push(c);
    }
    out.push('"');
    out
}

/// The text of a quantity: `12 m`, `0.2`.
pub fn quantity_text(q: &Quantity) -> String {
    match &q.unit {
        Some(u) => format!("{} {}", q.number.text, u.text),
        None => q.number.text.clone(),
    }
}

/// The text of a value; `column` is where it starts, to decide whether a list fits.
fn value_text(v: &Value, level: usize, column: usize) -> String {
    match &v.kind {
        ValueKind::Quantity(q) => quantity_text(q),
        ValueKind::String(s) => string_text(&s.text),
        ValueKind::Reference(parts) => join_path(parts),
        ValueKind::Range(r) => {
            let mut t = format!("{} .. {}", quantity_text(&r.start), quantity_text(&r.end));
            if let Some(s) = &r.step {
                t.push_str(&format!(" step {}", quantity_text(s)));
            }
            t
        }
        ValueKind::List(values) => {
            let parts: Vec<String> = values.iter().map(|x| value_text(x, level + 1, 0)).collect();
            let one = format!("[{}]", parts.join(", "));
            if column + one.len() <= WIDTH && !one.contains('\n') {
                one
            } else {
                let pad = indent(level + 1);
                let mut t = String::from("[\n");
                for p in parts {
                    t.push_str(&format!("{pad}{p},\n"));
                }
                t.push_str(&format!("{}]", indent(level)));
                t
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsl::parse::parse;

    fn fmt(s: &str) -> String {
        format_file(&parse(s).unwrap())
    }

    #[test]
    fn short_blocks_go_on_one_line() {
        assert_eq!(
            fmt("material c {\n E = 31   GPa\n nu=0.2 }"),
            "material c { E = 31 GPa  nu = 0.2 }\n"
        );
    }

    #[test]
    fn nested_blocks_are_indented_and_comments_kept() {
        let src = "bridge { # deck\nspan = 12 m # bearing to bearing\nslab { thickness = 0.25 m }\n\n\n# end\n}\n";
        let out = fmt(src);
        assert_eq!(
            out,
            "bridge {  # deck\n  span = 12 m  # bearing to bearing\n  slab { thickness = 0.25 m }\n  # end\n}\n"
        );
        assert_eq!(fmt(&out), out);
    }

    #[test]
    fn long_lists_break() {
        let items: Vec<String> = (0..40).map(|i| format!("{i}.5 m")).collect();
        let src = format!("x = [{}]", items.join(","));
        let out = fmt(&src);
        assert!(out.starts_with("x = [\n  0.5 m,\n"), "{out}");
        assert_eq!(fmt(&out), out);
    }

    #[test]
    fn strings_are_escaped() {
        assert_eq!(fmt(r#"case "a \"b\" \\ c""#), "case \"a \\\"b\\\" \\\\ c\"\n");
    }
}
