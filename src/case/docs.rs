//! The language reference, generated from the schema (`hst doc`, committed as
//! `docs/language.md`; a test keeps the two equal).

use super::library;
use super::schema::{self, BlockSchema, Check, Fallback, Ty};
use crate::dsl::units::{self, Dim, format_si};

fn ty_text(ty: Ty) -> String {
    match ty {
        Ty::Quantity(d) if d == Dim::NONE => "number".into(),
        Ty::Quantity(d) => format!("{} `{}`", d.describe(), d.si_unit()),
        Ty::Integer => "whole number".into(),
        Ty::Bool => "`on` / `off`".into(),
        Ty::Choice(words) => words.iter().map(|w| format!("`{w}`")).collect::<Vec<_>>().join(" / "),
        Ty::Ref(k) => format!("{} name", k.describe()),
        Ty::BogieOrShared => "bogie name or `shared`".into(),
        Ty::Library(schema::LibKind::Train) => "`library.` train".into(),
        Ty::Library(schema::LibKind::Rail) => "`library.` rail profile".into(),
        Ty::TrainSet(words) => format!(
            "{} or a list of `library.` trains (and `case`)",
            words.iter().map(|w| format!("`{w}`")).collect::<Vec<_>>().join(" / ")
        ),
        Ty::Text => "string".into(),
        Ty::QuantityList(d) => format!("list of {}", d.describe()),
        Ty::IntegerList => "list of whole numbers".into(),
        Ty::RefList(k) => format!("list of {} names", k.describe()),
        Ty::SteppedRange(d) => format!("range `a .. b step c` of {}", d.describe()),
        Ty::Interval(d) => format!("interval `a .. b` of {}", d.describe()),
    }
}

fn default_text(ty: Ty, d: Fallback) -> String {
    let dim = match ty {
        Ty::Quantity(d) | Ty::Interval(d) | Ty::SteppedRange(d) | Ty::QuantityList(d) => d,
        _ => Dim::NONE,
    };
    match d {
        Fallback::Required => "**required**".into(),
        Fallback::Optional => "none".into(),
        Fallback::Si(x) if ty == Ty::Integer => format!("{x}"),
        Fallback::Si(x) => format!("`{}`", format_si(x, dim)),
        Fallback::Word(w) => format!("`{w}`"),
        Fallback::Integers(xs) => format!("`{xs:?}`"),
        Fallback::Between(a, b) => format!("`{} .. {}`", format_si(a, dim), format_si(b, dim)),
        Fallback::Derived(how) => format!("derived: {how}"),
    }
}

fn check_text(c: Check) -> String {
    match c {
        Check::Any => String::new(),
        Check::Positive => "> 0".to_string(),
        Check::NonNegative => "≥ 0".to_string(),
        Check::Poisson => "(−1, 0.5)".to_string(),
        Check::DampingRatio => "[0, 1)".to_string(),
        Check::AtLeast(n) => format!("≥ {n}"),
    }
}

fn block_section(out: &mut String, b: &BlockSchema, path: &str) {
    let title = b.title();
    let place = if path.is_empty() {
        String::new()
    } else {
        format!(" (in `{path}`)")
    };
    out.push_str(&format!("### `{title}`{place}\n\n{}\n\n", b.doc));
    let mut facts = Vec::new();
    if b.required {
        facts.push("required");
    } else {
        facts.push("optional");
    }
    if b.repeat {
        facts.push("may appear several times");
    }
    out.push_str(&format!("*{}*\n\n", facts.join(", ")));
    if !b.fields.is_empty() {
        out.push_str("| key | type | default | range | meaning |\n|---|---|---|---|---|\n");
        for f in b.fields {
            out.push_str(&format!(
                "| `{}` | {} | {} | {} | {} |\n",
                f.key,
                ty_text(f.ty),
                default_text(f.ty, f.default),
                check_text(f.check),
                f.doc
            ));
        }
        out.push('\n');
    }
    if !b.blocks.is_empty() {
        let kids: Vec<String> = b.blocks.iter().map(|c| format!("`{}`", c.title())).collect();
        out.push_str(&format!("Blocks inside: {}.\n\n", kids.join(", ")));
    }
}

/// The whole reference as Markdown.
pub fn language_reference() -> String {
    let mut out = String::from(
        "# The `.hst` case language: reference\n\n\
         Generated from the schema in `src/case/schema.rs` by `hst doc`; do not edit by hand.\n\n\
         A file is an optional `case \"title\"` line followed by items. An item is `key = value` or a \
         block `kind name? { items }`. Items are separated by spaces or new lines; `#` starts a comment. \
         Values: a number with an optional unit on the same line (`12 m`, `560e6 N/m`, `2 %`, \
         `(2 * pi * 1e-8) m3`), a string `\"…\"`, a name (`deck_concrete`, `on`, `library.paper_hst`), \
         a list `[a, b]`, or a range `a .. b` / `a .. b step c`.\n\n\
         Everything is converted to SI on reading. `hst show FILE` prints each value in SI with its \
         source: given, default, library or derived.\n\n## Blocks and keys\n\n",
    );
    fn walk(out: &mut String, b: &'static BlockSchema, path: &str) {
        block_section(out, b, path);
        let here = if b.kind == "file" {
            String::new()
        } else if path.is_empty() {
            b.kind.to_string()
        } else {
            format!("{path}.{}", b.kind)
        };
        for c in b.blocks {
            walk(out, c, &here);
        }
    }
    walk(&mut out, &schema::FILE, "");

    out.push_str("## Library\n\n### Trains (`train = library.NAME`)\n\n| name | description |\n|---|---|\n");
    for (name, doc) in library::TRAINS {
        out.push_str(&format!("| `{name}` | {doc} |\n"));
    }
    out.push_str("\n### Rail profiles (`profile = library.NAME`)\n\n| name | EI | mass | head width | source |\n|---|---|---|---|---|\n");
    for r in library::RAILS {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            r.name,
            format_si(r.ei, Dim::BENDING_STIFFNESS),
            format_si(r.mass, Dim::MASS_PER_LENGTH),
            format_si(r.head_width, Dim::LENGTH),
            r.source
        ));
    }
    out.push_str("\n### Built-in output points (`points = [NAME, …]`)\n\n| name | where |\n|---|---|\n");
    for (name, _, doc) in library::POINTS {
        out.push_str(&format!("| `{name}` | {doc} |\n"));
    }
    out.push_str(
        "\n## Units\n\nSymbols (an SI prefix may precede those marked *prefix*):\n\n| symbol | meaning |\n|---|---|\n",
    );
    for (s, m) in units::symbols() {
        out.push_str(&format!("| `{s}` | {m} |\n"));
    }
    out.push_str("\nPrefixes:\n\n| prefix | factor |\n|---|---|\n");
    for (p, m) in units::prefixes() {
        out.push_str(&format!("| `{p}` | {m} |\n"));
    }
    out.push_str(
        "\nCompound units join symbols with `*` and `/`, left to right (`N*s/m`, `kg/m3`, `kg/m^3`, \
         `kg*m2`, `m/s2`, `1/s`); an exponent follows the symbol (`m3`, `m^3`, `s^-2`). A unit is written \
         on the same line as its number. Write `N*s`, not `Ns`.\n",
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The range column states the bound `check` applies (it said `≥ 0` for every bound but 1).
    #[test]
    fn whole_number_bounds_are_stated() {
        assert_eq!(check_text(Check::AtLeast(2)), "≥ 2");
        assert_eq!(check_text(Check::AtLeast(0)), "≥ 0");
        let doc = language_reference();
        let row = doc
            .lines()
            .find(|l| l.starts_with("| `elements` | whole number"))
            .unwrap();
        assert!(row.contains("| ≥ 2 |"), "{row}");
    }
}
