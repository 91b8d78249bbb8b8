//! Conversion and checking of the values a [`Reader`](super::reader::Reader) reads: units to
//! SI, whole numbers, physical ranges, and the messages for unknown keys and blocks.

use super::reader::Ctx;
use crate::case::schema::{Check, Fallback, Field, Ty};
use crate::dsl::ast::{Quantity, Span, Value, ValueKind};
use crate::dsl::diagnostic::{Diagnostic, Kind, did_you_mean, list_names, suggestion_help};
use crate::dsl::units::{Dim, UnitError, format_si, parse_unit};

pub(super) fn field_doc_hint(field: &Field) -> String {
    let key = field.key;
    let doc = field.doc.trim_end_matches('.');
    // "Young's modulus" stays, "Number of beams" becomes "number of beams".
    let mut chars = doc.chars();
    let doc = match (chars.next(), chars.next()) {
        (Some(a), Some(b))
            if a.is_uppercase()
                && b.is_lowercase()
                && !["Young", "Poisson", "Rayleigh", "Euler"]
                    .iter()
                    .any(|n| doc.starts_with(n)) =>
        {
            format!("{}{}", a.to_lowercase(), &doc[a.len_utf8()..])
        }
        _ => doc.to_string(),
    };
    match field.ty {
        Ty::Quantity(d) if d != Dim::NONE => format!("`{key}`: {doc}, in {}", d.si_unit()),
        Ty::Quantity(_) => format!("`{key}`: {doc}, a plain number"),
        Ty::Integer => format!("`{key}`: {doc}, a whole number"),
        Ty::Ref(k) => format!(
            "`{key}`: {doc}; write `{key} = NAME` with NAME a {} defined in the file",
            k.describe()
        ),
        Ty::RefList(k) => format!("`{key}`: {doc}; write `{key} = [a, b]` with names of {}s", k.describe()),
        Ty::IntegerList => format!("`{key}`: {doc}; write `{key} = [1, 4]`"),
        Ty::QuantityList(d) => format!("`{key}`: {doc}; write `{key} = [… {u}, … {u}]`", u = d.si_unit()),
        _ => format!("`{key}`: {doc}"),
    }
}

/// Reports a whole number below the field's `AtLeast` bound; returns the bound if it was.
/// `what` follows the key in the message (`" entries"` for lists).
pub(super) fn below_minimum(ctx: &mut Ctx, field: &Field, n: i64, span: &Span, what: &str) -> Option<i64> {
    let Check::AtLeast(min) = field.check else { return None };
    if n >= min {
        return None;
    }
    ctx.error(
        Diagnostic::new(
            Kind::OutOfRange,
            format!("`{}`{what} must be at least {min}, got {n}", field.key),
            span.clone(),
            format!("must be ≥ {min}"),
        )
        .with_help(field_doc_hint(field)),
    );
    Some(min)
}

/// What an unknown word stood for.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Unknown {
    Key,
    Block,
}

/// "unknown key" or "unknown block", with the hint that fits: the word is the other kind of item
/// here, this place takes only the other kind, or the closest word of its own kind (which is then
/// remembered in `suggested`, so that its absence is not reported too).
#[allow(clippy::too_many_arguments)]
pub(super) fn unknown_item(
    what: Unknown,
    word: &str,
    span: &Span,
    place: &str,
    path: &str,
    own: &[&'static str],
    other: &[&'static str],
    suggested: &mut Vec<&'static str>,
) -> Diagnostic {
    let (noun, kind) = match what {
        Unknown::Key => ("key", Kind::UnknownKey),
        Unknown::Block => ("block", Kind::UnknownBlock),
    };
    let help = if other.contains(&word) {
        match what {
            Unknown::Key => format!("`{word}` is a block here: write `{word} {{ … }}`"),
            Unknown::Block => format!("`{word}` is a key here: write `{word} = …`"),
        }
    } else if own.is_empty() {
        match what {
            Unknown::Key => format!("`{path}` takes no keys, only blocks: {}", list_names(other)),
            Unknown::Block => format!("`{path}` holds no blocks, only keys: {}", list_names(other)),
        }
    } else {
        suggested.extend(did_you_mean(word, own.iter().copied()));
        suggestion_help(word, own)
    };
    Diagnostic::new(
        kind,
        format!("unknown {noun} `{word}` {place}"),
        span.clone(),
        format!("unknown {noun}"),
    )
    .with_help(help)
}

pub(super) static UNKNOWN_FIELD: Field = Field {
    key: "?",
    doc: "",
    ty: Ty::Text,
    default: Fallback::Optional,
    check: Check::Any,
};

pub(super) fn on_off(b: bool) -> &'static str {
    if b { "on" } else { "off" }
}

pub(super) fn single_word(v: &Value) -> Option<String> {
    match &v.kind {
        ValueKind::Reference(parts) if parts.len() == 1 => Some(parts[0].name.clone()),
        _ => None,
    }
}

/// The largest whole number a case file may write (its magnitude): 10¹⁵ − 1. Every whole number
/// up to it is exact in an `f64`, the type the parser reads numbers as.
const MAX_INTEGER: f64 = 1e15;

pub(super) fn integer_of(v: &Value) -> Option<i64> {
    match &v.kind {
        ValueKind::Quantity(q)
            if q.unit.is_none() && q.number.value.fract() == 0.0 && q.number.value.abs() < MAX_INTEGER =>
        {
            Some(q.number.value as i64)
        }
        _ => None,
    }
}

/// Reports a plain whole number too large to be read exactly (`count = 99999999999999999999`);
/// true if it was one.
pub(super) fn too_large_integer(ctx: &mut Ctx, field: &Field, v: &Value) -> bool {
    let ValueKind::Quantity(q) = &v.kind else { return false };
    let x = q.number.value;
    if q.unit.is_some() || x.is_nan() || (x.is_finite() && (x.fract() != 0.0 || x.abs() < MAX_INTEGER)) {
        return false;
    }
    ctx.error(
        Diagnostic::new(
            Kind::OutOfRange,
            format!(
                "`{}` is too large{}: a whole number in a case file is at most 999999999999999",
                field.key,
                if x < 0.0 { " in magnitude" } else { "" }
            ),
            v.span.clone(),
            "too large",
        )
        .with_help(field_doc_hint(field)),
    );
    true
}

pub(super) fn ast_text(q: &Quantity) -> String {
    crate::dsl::format::quantity_text(q)
}

/// `m/s` for messages; "plain numbers" when dimensionless.
pub(super) fn dim_unit_text(dim: Dim) -> String {
    if dim == Dim::NONE {
        "plain numbers".to_string()
    } else {
        format!("`{}`", dim.si_unit())
    }
}

/// "length (m)"-style words for messages.
pub(super) fn dim_expectation(dim: Dim) -> String {
    if dim == Dim::NONE {
        "number".to_string()
    } else {
        dim.describe()
    }
}

/// Converts a written quantity to SI, checking its unit and dimension.
pub(super) fn convert(ctx: &mut Ctx, q: &Quantity, dim: Dim, key: &str) -> Option<f64> {
    let n = q.number.value;
    if !n.is_finite() {
        ctx.error(
            Diagnostic::new(
                Kind::OutOfRange,
                format!("`{key}` is not a finite number"),
                q.number.span.clone(),
                "not finite",
            )
            .with_help("check the expression for a division by zero or an overflow"),
        );
        return None;
    }
    let Some(u) = &q.unit else {
        if dim == Dim::NONE {
            return Some(n);
        }
        ctx.error(
            Diagnostic::new(
                Kind::WrongDimension,
                format!("`{key}` needs a unit of {}", dim.describe()),
                q.span.clone(),
                "no unit",
            )
            .with_help(format!(
                "write the unit after the number, e.g. `{} {}`",
                q.number.text,
                dim.si_unit()
            )),
        );
        return None;
    };
    match parse_unit(&u.text) {
        Ok(unit) => {
            if unit.dim != dim {
                let help = if dim == Dim::NONE {
                    format!("`{key}` is a plain number (or a percentage with `%`)")
                } else {
                    format!(
                        "`{key}` takes a {}, e.g. `{} {}`",
                        dim.describe(),
                        q.number.text,
                        dim.si_unit()
                    )
                };
                let found = if unit.dim == Dim::NONE {
                    "dimensionless".to_string()
                } else {
                    unit.dim.describe()
                };
                ctx.error(
                    Diagnostic::new(
                        Kind::WrongDimension,
                        format!("`{key}` expects {}, but `{}` is {found}", dim_expectation(dim), u.text),
                        u.span.clone(),
                        found,
                    )
                    .with_help(help),
                );
                return None;
            }
            si_value(ctx, q, n * unit.factor, dim, key)
        }
        Err(UnitError::FactorOutOfRange) => {
            ctx.error(
                Diagnostic::new(
                    Kind::OutOfRange,
                    format!("`{key}`: the unit `{}` is too large or too small for numbers", u.text),
                    u.span.clone(),
                    "factor to SI out of range",
                )
                .with_help("its prefixes multiply to a factor to SI beyond about 1e-308 to 1e308: write the unit in plain symbols"),
            );
            None
        }
        Err(e) => {
            let (offset, len, help) = match &e {
                UnitError::UnknownSymbol {
                    offset,
                    len,
                    suggestion,
                    ..
                } => (
                    *offset,
                    *len,
                    suggestion.as_ref().map_or_else(
                        || format!("known symbols: {}", known_symbols()),
                        |s| format!("did you mean `{s}`?"),
                    ),
                ),
                UnitError::Malformed { offset, len, .. } => (
                    *offset,
                    *len,
                    "units are symbols joined by `*` and `/`, with exponents: `kN*s/m`, `kg/m3`".to_string(),
                ),
                UnitError::FactorOutOfRange => (0, u.text.len(), String::new()),
            };
            let start = u.span.start + offset.min(u.text.len());
            let end = (start + len.max(1)).min(u.span.end);
            ctx.error(
                Diagnostic::new(
                    Kind::UnknownUnit,
                    match &e {
                        UnitError::UnknownSymbol { .. } => format!("unknown unit `{}`", u.text),
                        UnitError::Malformed { message, .. } => format!("malformed unit `{}`: {message}", u.text),
                        UnitError::FactorOutOfRange => e.to_string(),
                    },
                    start..end.max(start),
                    "not a unit",
                )
                .with_help(help),
            );
            None
        }
    }
}

/// The SI value of a quantity, reported if the unit's factor made it overflow to infinity or
/// underflow to zero (`mass = 1e306 t/m` is 1e309 kg/m): the finiteness of the number as written
/// is checked before, but only the product is what the models compute with.
fn si_value(ctx: &mut Ctx, q: &Quantity, x: f64, dim: Dim, key: &str) -> Option<f64> {
    let n = q.number.value;
    let problem = if !x.is_finite() {
        "overflows"
    } else if x == 0.0 && n != 0.0 {
        "underflows to zero"
    } else {
        return Some(x);
    };
    ctx.error(
        Diagnostic::new(
            Kind::OutOfRange,
            format!("`{key}` {problem} after conversion to SI{}", si_note(dim)),
            q.span.clone(),
            format!("{problem} in SI"),
        )
        .with_help(format!(
            "`{}` in SI{} is beyond the range of numbers (about 1e-308 to 1e308 in magnitude): check the exponent and the unit",
            ast_text(q),
            si_note(dim)
        )),
    );
    None
}

/// ` (kg/m)`: the SI unit of a dimension in parentheses, nothing for a plain number.
fn si_note(dim: Dim) -> String {
    if dim == Dim::NONE {
        String::new()
    } else {
        format!(" ({})", dim.si_unit())
    }
}

fn known_symbols() -> String {
    crate::dsl::units::symbols()
        .iter()
        .map(|(s, _)| *s)
        .collect::<Vec<_>>()
        .join(" ")
}

/// Checks a value against the field's physical range; reports and returns false if outside.
pub(super) fn check_value(ctx: &mut Ctx, field: &Field, x: f64, dim: Dim, q: &Quantity) -> bool {
    let si = format_si(x, dim);
    let written = ast_text(q);
    let shown = if written == si {
        si
    } else {
        format!("{written} (= {si})")
    };
    let span = &q.span;
    let (ok, rule, help) = match field.check {
        Check::Any | Check::AtLeast(_) => (true, "", String::new()),
        Check::Positive => (x > 0.0, "must be greater than zero", field_doc_hint(field)),
        Check::NonNegative => (x >= 0.0, "must not be negative", field_doc_hint(field)),
        Check::Poisson => (
            x > -1.0 && x < 0.5,
            "must lie between −1 and 0.5",
            "Poisson's ratio of an isotropic solid lies in (−1, 0.5); concrete ≈ 0.2, soils 0.25-0.45".to_string(),
        ),
        Check::DampingRatio => (
            (0.0..1.0).contains(&x),
            "must lie in [0, 1)",
            "a damping ratio is a fraction of critical damping: write `2 %` or `0.02`".to_string(),
        ),
    };
    if !ok {
        ctx.error(
            Diagnostic::new(
                Kind::OutOfRange,
                format!("`{}` {rule}, got {shown}", field.key),
                span.clone(),
                rule.to_string(),
            )
            .with_help(help),
        );
    }
    ok
}
