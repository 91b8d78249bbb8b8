//! The reader's typed values: each key of a block read as its schema's type (a quantity in SI,
//! a whole number, a choice, a reference, a list, a range), checked, with its provenance
//! recorded and a located error for a value of the wrong type or out of range.

use super::{Ctx, Reader};
use crate::case::library;
use crate::case::resolve::Source;
use crate::case::resolve::value::{
    ast_text, below_minimum, check_value, convert, dim_expectation, dim_unit_text, integer_of, on_off, single_word,
    too_large_integer,
};
use crate::case::schema::{Fallback, LibKind, Ty};
use crate::case::*;
use crate::dsl::ast::{self, Span, Value, ValueKind};
use crate::dsl::diagnostic::{Diagnostic, Kind, list_names, suggestion_help};
use crate::dsl::units::format_si;

/// The words a boolean key takes, and their values.
const BOOL_WORDS: &[(&str, bool)] = &[
    ("on", true),
    ("off", false),
    ("true", true),
    ("false", false),
    ("yes", true),
    ("no", false),
];

impl<'a> Reader<'a> {
    /// A quantity field in SI; NaN if it is absent without a default, or wrong.
    pub(in crate::case::resolve) fn quantity(&self, ctx: &mut Ctx, key: &str) -> f64 {
        self.opt_quantity(ctx, key).unwrap_or(f64::NAN)
    }

    /// A quantity field if given (or defaulted); reports a missing required one.
    pub(in crate::case::resolve) fn opt_quantity(&self, ctx: &mut Ctx, key: &str) -> Option<f64> {
        let field = self.field(key);
        let Ty::Quantity(dim) = field.ty else {
            debug_assert!(false, "`{key}` is not a quantity");
            return None;
        };
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => {
                let ValueKind::Quantity(q) = &v.kind else {
                    self.wrong_type(ctx, key, v, &format!("a {}", dim_expectation(dim)));
                    return Some(f64::NAN);
                };
                let x = convert(ctx, q, dim, key)?;
                if !check_value(ctx, field, x, dim, q) {
                    return Some(f64::NAN);
                }
                ctx.record(path, format_si(x, dim), Source::Given(ast_text(q)));
                Some(x)
            }
            None => match field.default {
                Fallback::Si(x) => {
                    ctx.record(path, format_si(x, dim), Source::Default);
                    Some(x)
                }
                Fallback::Required => {
                    self.missing(ctx, key);
                    Some(f64::NAN)
                }
                _ => None,
            },
        }
    }

    /// A whole number.
    pub(in crate::case::resolve) fn integer(&self, ctx: &mut Ctx, key: &str) -> i64 {
        let field = self.field(key);
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => match integer_of(v) {
                Some(n) => {
                    if let Some(min) = below_minimum(ctx, field, n, &v.span, "") {
                        return min;
                    }
                    ctx.record(path, n.to_string(), Source::Given(n.to_string()));
                    n
                }
                None if too_large_integer(ctx, field, v) => 0,
                None => {
                    self.wrong_type(ctx, key, v, "a whole number");
                    0
                }
            },
            None => match field.default {
                Fallback::Si(x) => {
                    ctx.record(path, format!("{x}"), Source::Default);
                    x as i64
                }
                Fallback::Required => {
                    self.missing(ctx, key);
                    0
                }
                _ => 0,
            },
        }
    }

    /// The word of a `Choice` field, one of the schema's words.
    pub(in crate::case::resolve) fn choice(&self, ctx: &mut Ctx, key: &str) -> &'static str {
        let field = self.field(key);
        let (Ty::Choice(words) | Ty::TrainSet(words)) = field.ty else {
            debug_assert!(false, "`{key}` is not a choice");
            return "";
        };
        let default = match field.default {
            Fallback::Word(w) => w,
            _ => words[0],
        };
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => {
                let word = single_word(v);
                match word.as_deref().and_then(|w| words.iter().find(|c| **c == w)) {
                    Some(c) => {
                        ctx.record(path, c.to_string(), Source::Given(c.to_string()));
                        c
                    }
                    None => {
                        match word {
                            Some(w) => ctx.error(
                                Diagnostic::new(
                                    Kind::UnknownWord,
                                    format!("`{w}` is not a value of `{key}`"),
                                    v.span.clone(),
                                    "unknown value",
                                )
                                .with_help(suggestion_help(&w, words)),
                            ),
                            None => self.wrong_type(ctx, key, v, &format!("one of {}", list_names(words))),
                        }
                        default
                    }
                }
            }
            None => {
                ctx.record(path, default.to_string(), Source::Default);
                default
            }
        }
    }

    pub(in crate::case::resolve) fn boolean(&self, ctx: &mut Ctx, key: &str) -> bool {
        let field = self.field(key);
        let default = matches!(field.default, Fallback::Word("on"));
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => match single_word(v).and_then(|w| BOOL_WORDS.iter().find(|(n, _)| *n == w)) {
                Some((_, b)) => {
                    ctx.record(path, on_off(*b).to_string(), Source::Given(on_off(*b).to_string()));
                    *b
                }
                None => {
                    self.wrong_type(ctx, key, v, "`on` or `off`");
                    default
                }
            },
            None => {
                ctx.record(path, on_off(default).to_string(), Source::Default);
                default
            }
        }
    }

    /// A plain name (reference) with its span.
    pub(in crate::case::resolve) fn reference(&self, ctx: &mut Ctx, key: &str) -> Option<(String, Span)> {
        match self.value(key) {
            Some(v) => match (&v.kind, v.as_path()) {
                (ValueKind::Reference(parts), Some(p)) if parts.len() == 1 => Some((p, v.span.clone())),
                _ => {
                    self.wrong_type(ctx, key, v, "a name");
                    None
                }
            },
            None => {
                if self.field(key).default == Fallback::Required {
                    self.missing(ctx, key);
                }
                None
            }
        }
    }

    /// A `library.NAME` value checked against the library; the name without `library.`.
    pub(in crate::case::resolve) fn library(&self, ctx: &mut Ctx, key: &str) -> Option<(String, Span)> {
        let field = self.field(key);
        let Ty::Library(lib) = field.ty else {
            debug_assert!(false, "`{key}` is not a library field");
            return None;
        };
        let names: Vec<&str> = match lib {
            LibKind::Train => library::TRAINS.iter().map(|t| t.0).collect(),
            LibKind::Rail => library::RAILS.iter().map(|r| r.name).collect(),
        };
        let what = match lib {
            LibKind::Train => "train",
            LibKind::Rail => "rail profile",
        };
        let path = self.child_path(key);
        let Some(v) = self.value(key) else {
            if let Fallback::Word(w) = field.default {
                let name = w.trim_start_matches("library.").to_string();
                ctx.record(path, w.to_string(), Source::Default);
                return Some((name, self.anchor.clone()));
            }
            return None;
        };
        let ValueKind::Reference(parts) = &v.kind else {
            self.wrong_type(ctx, key, v, &format!("a library {what}, `library.NAME`"));
            return None;
        };
        if parts.len() != 2 || parts[0].name != "library" {
            let last = parts.last().map_or("", |p| p.name.as_str());
            let help = if names.contains(&last) {
                format!("library items are written with `library.`: `{key} = library.{last}`")
            } else {
                format!("write `{key} = library.NAME` with NAME one of {}", list_names(&names))
            };
            ctx.error(
                Diagnostic::new(
                    Kind::UnknownLibraryItem,
                    format!("`{}` is not a library {what}", ast::join_path(parts)),
                    v.span.clone(),
                    "expected `library.NAME`",
                )
                .with_help(help),
            );
            return None;
        }
        let name = &parts[1];
        if !names.contains(&name.name.as_str()) {
            ctx.error(
                Diagnostic::new(
                    Kind::UnknownLibraryItem,
                    format!("the library has no {what} `{}`", name.name),
                    name.span.clone(),
                    format!("unknown {what}"),
                )
                .with_help(suggestion_help(&name.name, &names)),
            );
            return None;
        }
        ctx.record(
            path,
            format!("library.{}", name.name),
            Source::Given(format!("library.{}", name.name)),
        );
        Some((name.name.clone(), v.span.clone()))
    }

    /// A set of trains: one word of the field's set, or a list of `library.NAME` trains and the
    /// word `case`.
    pub(in crate::case::resolve) fn train_set(&self, ctx: &mut Ctx, key: &str) -> EurocodeTrains {
        let Some(ValueKind::List(items)) = self.value(key).map(|v| &v.kind) else {
            return match self.choice(ctx, key) {
                "case" => EurocodeTrains::Case,
                "both" => EurocodeTrains::Both,
                "real" => EurocodeTrains::Real,
                "all" => EurocodeTrains::All,
                _ => EurocodeTrains::HslmA,
            };
        };
        let names: Vec<&str> = library::TRAINS.iter().map(|t| t.0).collect();
        let (mut listed, mut case) = (Vec::new(), false);
        for item in items {
            let parts = match &item.kind {
                ValueKind::Reference(parts) => parts,
                _ => {
                    self.wrong_type(ctx, key, item, "a library train `library.NAME` or `case`");
                    continue;
                }
            };
            match parts.as_slice() {
                [word] if word.name == "case" => case = true,
                [lib, name] if lib.name == "library" && names.contains(&name.name.as_str()) => {
                    listed.push(name.name.clone())
                }
                [lib, name] if lib.name == "library" => ctx.error(
                    Diagnostic::new(
                        Kind::UnknownLibraryItem,
                        format!("the library has no train `{}`", name.name),
                        name.span.clone(),
                        "unknown train",
                    )
                    .with_help(suggestion_help(&name.name, &names)),
                ),
                _ => {
                    let last = parts.last().map_or("", |p| p.name.as_str());
                    let help = if names.contains(&last) {
                        format!("library items are written with `library.`: `library.{last}`")
                    } else {
                        format!("list trains as `library.NAME`, NAME one of {}", list_names(&names))
                    };
                    ctx.error(
                        Diagnostic::new(
                            Kind::UnknownLibraryItem,
                            format!("`{}` is not a library train", ast::join_path(parts)),
                            item.span.clone(),
                            "expected `library.NAME` or `case`",
                        )
                        .with_help(help),
                    )
                }
            }
        }
        let text = listed
            .iter()
            .map(|n| format!("library.{n}"))
            .chain(case.then(|| "case".to_string()))
            .collect::<Vec<_>>()
            .join(", ");
        ctx.record(
            self.child_path(key),
            format!("[{text}]"),
            Source::Given(format!("[{text}]")),
        );
        EurocodeTrains::Listed { library: listed, case }
    }

    pub(in crate::case::resolve) fn text(&self, ctx: &mut Ctx, key: &str) -> Option<String> {
        let path = self.child_path(key);
        match self.value(key) {
            Some(v) => match &v.kind {
                ValueKind::String(s) => {
                    ctx.record(path, format!("{:?}", s.text), Source::Given(format!("{:?}", s.text)));
                    Some(s.text.clone())
                }
                // A bare word or number is accepted where a short text is expected (`class = A`).
                ValueKind::Reference(_) | ValueKind::Quantity(_) => {
                    let t = match &v.kind {
                        ValueKind::Quantity(q) => crate::dsl::format::quantity_text(q),
                        _ => v.as_path().unwrap_or_default(),
                    };
                    ctx.record(path, t.clone(), Source::Given(t.clone()));
                    Some(t)
                }
                _ => {
                    self.wrong_type(ctx, key, v, "a string");
                    None
                }
            },
            None => None,
        }
    }

    fn list(&self, ctx: &mut Ctx, key: &str, expected: &str) -> Option<&'a [Value]> {
        let v = self.value(key)?;
        match &v.kind {
            ValueKind::List(items) => Some(items),
            _ => {
                self.wrong_type(ctx, key, v, expected);
                None
            }
        }
    }

    pub(in crate::case::resolve) fn quantity_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<f64>> {
        let field = self.field(key);
        let Ty::QuantityList(dim) = field.ty else {
            debug_assert!(false);
            return None;
        };
        let Some(items) = self.list(ctx, key, &format!("a list of values in {}", dim_unit_text(dim))) else {
            if self.value(key).is_none() && field.default == Fallback::Required {
                self.missing(ctx, key);
            }
            return None;
        };
        if items.is_empty() {
            ctx.error(
                Diagnostic::new(
                    Kind::OutOfRange,
                    format!("`{key}` is an empty list"),
                    self.value(key).map_or(self.anchor.clone(), |v| v.span.clone()),
                    "empty",
                )
                .with_help(format!("give at least one {}", dim_expectation(dim))),
            );
            return None;
        }
        let mut out = Vec::with_capacity(items.len());
        let mut ok = true;
        for item in items {
            let ValueKind::Quantity(q) = &item.kind else {
                self.wrong_type(ctx, key, item, &format!("a {}", dim_expectation(dim)));
                ok = false;
                continue;
            };
            match convert(ctx, q, dim, key) {
                Some(x) if check_value(ctx, field, x, dim, q) => out.push(x),
                _ => ok = false,
            }
        }
        if !ok {
            return None;
        }
        let text = out.iter().map(|x| format_si(*x, dim)).collect::<Vec<_>>().join(", ");
        let given = items
            .iter()
            .filter_map(|i| match &i.kind {
                ValueKind::Quantity(q) => Some(ast_text(q)),
                _ => None,
            })
            .collect::<Vec<_>>()
            .join(", ");
        ctx.record(
            self.child_path(key),
            format!("[{text}]"),
            Source::Given(format!("[{given}]")),
        );
        Some(out)
    }

    pub(in crate::case::resolve) fn integer_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<i64>> {
        let field = self.field(key);
        let path = self.child_path(key);
        let Some(items) = self.list(ctx, key, "a list of whole numbers") else {
            if self.value(key).is_none()
                && let Fallback::Integers(xs) = field.default
            {
                ctx.record(path, format!("{xs:?}"), Source::Default);
                return Some(xs.to_vec());
            }
            return None;
        };
        let mut out = Vec::new();
        for item in items {
            match integer_of(item) {
                Some(n) => {
                    if below_minimum(ctx, field, n, &item.span, " entries").is_some() {
                        return None;
                    }
                    out.push(n);
                }
                None if too_large_integer(ctx, field, item) => return None,
                None => {
                    self.wrong_type(ctx, key, item, "a whole number");
                    return None;
                }
            }
        }
        ctx.record(path, format!("{out:?}"), Source::Given(format!("{out:?}")));
        Some(out)
    }

    pub(in crate::case::resolve) fn ref_list(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<(String, Span)>> {
        let items = self.list(ctx, key, "a list of names")?;
        let mut out = Vec::new();
        for item in items {
            match item.as_path() {
                Some(p) => out.push((p, item.span.clone())),
                None => {
                    self.wrong_type(ctx, key, item, "a name");
                    return None;
                }
            }
        }
        Some(out)
    }

    /// `start .. end [step s]` in SI; `stepped` demands the step.
    pub(in crate::case::resolve) fn range(&self, ctx: &mut Ctx, key: &str) -> Option<Vec<f64>> {
        let field = self.field(key);
        let (dim, stepped) = match field.ty {
            Ty::SteppedRange(d) => (d, true),
            Ty::Interval(d) => (d, false),
            _ => {
                debug_assert!(false);
                return None;
            }
        };
        let path = self.child_path(key);
        let Some(v) = self.value(key) else {
            match field.default {
                Fallback::Between(a, b) => {
                    ctx.record(
                        path,
                        format!("{} .. {}", format_si(a, dim), format_si(b, dim)),
                        Source::Default,
                    );
                    return Some(vec![a, b]);
                }
                Fallback::Required => self.missing(ctx, key),
                _ => {}
            }
            return None;
        };
        let example = if stepped {
            "`start .. end step increment`"
        } else {
            "`start .. end`"
        };
        let ValueKind::Range(r) = &v.kind else {
            self.wrong_type(ctx, key, v, &format!("a range {example}"));
            return None;
        };
        let start = convert(ctx, &r.start, dim, key);
        let end = convert(ctx, &r.end, dim, key);
        let step = match (&r.step, stepped) {
            (Some(s), true) => convert(ctx, s, dim, key),
            (None, true) => {
                ctx.error(
                    Diagnostic::new(
                        Kind::WrongType,
                        format!("the range of `{key}` needs a step"),
                        v.span.clone(),
                        "no step",
                    )
                    .with_help(format!("write {example}, e.g. `20 m/s .. 120 m/s step 1 m/s`")),
                );
                None
            }
            (Some(s), false) => {
                ctx.error(
                    Diagnostic::new(
                        Kind::WrongType,
                        format!("`{key}` is an interval and takes no step"),
                        s.span.clone(),
                        "remove the step",
                    )
                    .with_help(format!("write {example}")),
                );
                None
            }
            (None, false) => Some(f64::NAN),
        };
        let (start, end, step) = (start?, end?, step?);
        if !check_value(ctx, field, start, dim, &r.start) || !check_value(ctx, field, end, dim, &r.end) {
            return None;
        }
        if !(end > start) {
            let what = if end == start { "empty" } else { "reversed" };
            ctx.error(
                Diagnostic::new(
                    Kind::OutOfRange,
                    format!(
                        "the range of `{key}` is {what}: it ends at {} but starts at {}",
                        format_si(end, dim),
                        format_si(start, dim)
                    ),
                    v.span.clone(),
                    format!("{what} range"),
                )
                .with_help("a range runs from the smaller value to the larger one"),
            );
            return None;
        }
        let mut out = vec![start, end];
        if stepped {
            let s = r.step.as_ref().map_or(v.span.clone(), |s| s.span.clone());
            if !(step > 0.0) {
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        format!("the step of `{key}` must be greater than zero"),
                        s,
                        "must be > 0",
                    )
                    .with_help("the step is the increment between consecutive values"),
                );
                return None;
            }
            if (end - start) / step > 100_000.0 {
                ctx.error(
                    Diagnostic::new(
                        Kind::OutOfRange,
                        format!("the range of `{key}` has more than 100 000 values"),
                        s,
                        "step too small",
                    )
                    .with_help("use a larger step"),
                );
                return None;
            }
            out.push(step);
        }
        let text = match &r.step {
            Some(s) => format!("{} .. {} step {}", ast_text(&r.start), ast_text(&r.end), ast_text(s)),
            None => format!("{} .. {}", ast_text(&r.start), ast_text(&r.end)),
        };
        let si = if stepped {
            format!(
                "{} .. {} step {}",
                format_si(start, dim),
                format_si(end, dim),
                format_si(step, dim)
            )
        } else {
            format!("{} .. {}", format_si(start, dim), format_si(end, dim))
        };
        ctx.record(path, si, Source::Given(text));
        Some(out)
    }
}
