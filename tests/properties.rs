//! Laws of the language, checked with proptest:
//! - formatting then parsing gives the same `Case` (round trip), whatever the layout and the line
//!   endings (LF, CR LF, CR, mixed);
//! - `fmt` is idempotent, and keeps the syntax tree (up to spans and blank lines);
//! - the parser, the validator and the diagnostic renderer never panic, on arbitrary text and on
//!   random mutations of the bundled cases.

use std::path::PathBuf;

use hst::case;
use hst::dsl::ast::{File, Item, ItemKind, Value, ValueKind};
use hst::dsl::diagnostic::{Style, render_all};
use hst::dsl::format::format_file;
use hst::dsl::parse::parse;
use proptest::prelude::*;

fn bundled_cases() -> Vec<(PathBuf, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut out: Vec<(PathBuf, String)> = std::fs::read_dir(&dir)
        .expect("cases/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "hst"))
        .map(|p| {
            let s = std::fs::read_to_string(&p).expect("readable case");
            (p, s)
        })
        .collect();
    out.sort();
    assert!(!out.is_empty(), "no bundled cases found");
    out
}

fn fmt(text: &str) -> String {
    format_file(&parse(text).expect("parses"))
}

/// Everything the parser and validator do must return, never panic; so must rendering.
fn exercise(text: &str) {
    match parse(text) {
        Ok(file) => {
            let once = format_file(&file);
            // A formatted file parses again, to the same canonical text.
            let again = parse(&once).unwrap_or_else(|e| panic!("formatted text does not parse: {e:?}\n{once}"));
            assert_eq!(format_file(&again), once, "fmt is not idempotent on\n{text}");
            if let Err(diags) = case::resolve_any(&file) {
                let _ = render_all(&diags, "x.hst", text, Style::Plain, 100);
            }
        }
        Err(d) => {
            let _ = render_all(&[d], "x.hst", text, Style::Plain, 100);
        }
    }
}

/// A span-free, blank-line-free view of a syntax tree for comparing trees.
fn shape(file: &File) -> String {
    fn value(v: &Value) -> String {
        match &v.kind {
            ValueKind::Quantity(q) => hst::dsl::format::quantity_text(q),
            ValueKind::String(s) => format!("{:?}", s.text),
            ValueKind::Reference(_) => v.as_path().unwrap_or_default(),
            ValueKind::List(xs) => format!("[{}]", xs.iter().map(value).collect::<Vec<_>>().join(",")),
            ValueKind::Range(r) => format!(
                "{}..{}~{:?}",
                hst::dsl::format::quantity_text(&r.start),
                hst::dsl::format::quantity_text(&r.end),
                r.step.as_ref().map(hst::dsl::format::quantity_text)
            ),
        }
    }
    fn items(out: &mut String, xs: &[Item]) {
        for i in xs {
            out.push_str(&format!("{:?}|{:?}|", i.comments_before, i.trailing_comment));
            match &i.kind {
                ItemKind::Header(s) => out.push_str(&format!("case {:?};", s.text)),
                ItemKind::Assign(a) => out.push_str(&format!("{}={};", a.key.name, value(&a.value))),
                ItemKind::Block(b) => {
                    out.push_str(&format!(
                        "{} {:?} {:?}{{",
                        b.kind.name,
                        b.name.as_ref().map(|n| &n.name),
                        b.open_comment
                    ));
                    items(out, &b.items);
                    out.push_str(&format!("{:?}}}", b.end_comments));
                }
            }
        }
    }
    let mut out = String::new();
    items(&mut out, &file.items);
    out.push_str(&format!("{:?}", file.end_comments));
    out
}

// ---------------------------------------------------------------- generators of syntax

fn ident() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("span".to_string()),
        Just("k".to_string()),
        Just("material".to_string()),
        Just("on".to_string()),
        "[a-z_][a-z0-9_]{0,8}".prop_filter("not a keyword", |s| s != "step" && s != "case" && s != "pi"),
    ]
}

fn unit() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "m", "mm", "kg/m3", "kg/m^3", "N*s/m", "kN*s/m", "GPa", "%", "m/s", "km/h", "Hz", "rad/m", "m3", "kg*m2",
        "1/s", "N/m", "s", "ms", "m/s2",
    ])
    .prop_map(str::to_string)
}

fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1000i32..1000).prop_map(|n| n.to_string()),
        (0.0f64..1e6).prop_map(|x| format!("{x}")),
        (1u32..999, -12i32..12).prop_map(|(m, e)| format!("{m}e{e}")),
        Just("(2 * pi * 1e-8)".to_string()),
        Just("(1 - (2 + 3) / 5)".to_string()),
    ]
}

fn quantity() -> impl Strategy<Value = String> {
    (number(), prop::option::of(unit())).prop_map(|(n, u)| match u {
        Some(u) => format!("{n} {u}"),
        None => n,
    })
}

fn scalar() -> impl Strategy<Value = String> {
    prop_oneof![
        quantity(),
        "[ -~&&[^\"\\\\]]{0,12}".prop_map(|s| format!("\"{s}\"")),
        Just("\"with \\\"quotes\\\" and \\\\ # not a comment\"".to_string()),
        (ident(), prop::option::of(ident())).prop_map(|(a, b)| match b {
            Some(b) => format!("{a}.{b}"),
            None => a,
        }),
        (quantity(), quantity(), prop::option::of(quantity())).prop_map(|(a, b, s)| match s {
            Some(s) => format!("{a} .. {b} step {s}"),
            None => format!("{a} .. {b}"),
        }),
    ]
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => scalar(),
        1 => prop::collection::vec(scalar(), 0..5).prop_map(|xs| format!("[{}]", xs.join(", "))),
    ]
}

/// Layout between tokens: spaces, new lines, comments ending in a new line.
fn gap() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => Just(" ".to_string()),
        2 => Just("\n".to_string()),
        1 => Just("\n\n\n".to_string()),
        1 => Just("  \t ".to_string()),
        1 => "[ -~]{0,10}".prop_map(|c| format!("  # {c}\n")),
    ]
}

#[derive(Clone, Debug)]
enum Node {
    Assign(String, String),
    Block(String, Option<String>, Vec<Node>),
}

fn node() -> impl Strategy<Value = Node> {
    let leaf = (ident(), value()).prop_map(|(k, v)| Node::Assign(k, v));
    leaf.prop_recursive(3, 24, 6, |inner| {
        prop_oneof![
            3 => (ident(), value()).prop_map(|(k, v)| Node::Assign(k, v)),
            1 => (ident(), prop::option::of(ident()), prop::collection::vec(inner, 0..6))
                .prop_map(|(k, n, xs)| Node::Block(k, n, xs)),
        ]
    })
}

/// Writes nodes with random gaps. Every item ends with a new line or a space-separated gap; a
/// quantity's unit stays on its line because gaps come only between items.
fn render(nodes: &[Node], gaps: &mut impl Iterator<Item = String>, out: &mut String) {
    for n in nodes {
        match n {
            Node::Assign(k, v) => {
                out.push_str(&format!("{k} = {v}"));
                // A gap after an assignment must separate it from the next item; a bare
                // number followed on the same line by `word {` would read the word as a unit
                // only if it is not followed by `{`, which the grammar rules out.
                out.push_str(&gaps.next().unwrap_or_else(|| "\n".into()));
                out.push('\n');
            }
            Node::Block(k, name, xs) => {
                match name {
                    Some(nm) => out.push_str(&format!("{k} {nm} {{")),
                    None => out.push_str(&format!("{k} {{")),
                }
                out.push_str(&gaps.next().unwrap_or_else(|| " ".into()));
                render(xs, gaps, out);
                out.push('}');
                out.push_str(&gaps.next().unwrap_or_else(|| "\n".into()));
                out.push('\n');
            }
        }
    }
}

fn document() -> impl Strategy<Value = String> {
    (
        prop::option::of("[ -~&&[^\"\\\\]]{0,20}"),
        prop::collection::vec(node(), 0..8),
        prop::collection::vec(gap(), 64),
    )
        .prop_map(|(title, nodes, gaps)| {
            let mut out = String::new();
            if let Some(t) = title {
                out.push_str(&format!("case \"{t}\"\n"));
            }
            let mut it = gaps.into_iter().cycle();
            render(&nodes, &mut it, &mut out);
            out
        })
}

// ---------------------------------------------------------------- layout perturbations

/// Re-lays a canonical case file without changing its meaning: items of one-line blocks
/// split over lines, `=` without spaces, random indentation, comments at line ends, blank lines.
fn perturb(canonical: &str, choices: &[u8]) -> String {
    let mut out = String::new();
    for (i, line) in canonical.lines().enumerate() {
        let c = choices[i % choices.len()];
        let mut l = line.trim_start().to_string();
        if c & 1 == 1 {
            // Separator of one-line blocks: two spaces between items.
            l = l.replace("  ", "\n   ");
        }
        if c & 2 == 2 {
            l = l.replace(" = ", "=");
        }
        let pad = " ".repeat(usize::from(c >> 5));
        out.push_str(&pad);
        out.push_str(&l);
        if c & 4 == 4 && !l.contains('#') {
            out.push_str("   # a remark");
        }
        out.push('\n');
        if c & 8 == 8 {
            out.push_str("\n\n");
        }
        if c & 16 == 16 {
            out.push_str("# a line of comment\n");
        }
    }
    out
}

/// A random edit of a text: delete, insert or replace a piece, or duplicate a line.
#[derive(Clone, Debug)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, String),
    DuplicateLine(usize),
    SwapLines(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let token = prop::sample::select(vec![
        "{",
        "}",
        "=",
        "[",
        "]",
        ",",
        "..",
        "step",
        "\"",
        "#",
        "(",
        ")",
        "*",
        "/",
        "-",
        "1e999",
        "0",
        "-1",
        "m",
        "N/m",
        "library.",
        "analysis",
        "material x {",
        "bridge {",
        "\n",
        " ",
        "%",
        "^",
        "ä",
        "µ",
        "pi",
        ".",
    ])
    .prop_map(str::to_string);
    prop_oneof![
        (any::<usize>(), 1usize..20).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), token).prop_map(|(a, t)| Edit::Insert(a, t)),
        (any::<usize>(), "\\PC{1,6}").prop_map(|(a, t)| Edit::Insert(a, t)),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
    ]
}

fn floor_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(text: &str, e: &Edit) -> String {
    match e {
        Edit::Delete(a, n) => {
            let a = floor_boundary(text, a % (text.len() + 1));
            let b = floor_boundary(text, a + n);
            format!("{}{}", &text[..a], &text[b..])
        }
        Edit::Insert(a, t) => {
            let a = floor_boundary(text, a % (text.len() + 1));
            format!("{}{}{}", &text[..a], t, &text[a..])
        }
        Edit::DuplicateLine(i) => {
            let mut lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let i = i % lines.len();
                lines.insert(i, lines[i]);
            }
            lines.join("\n")
        }
        Edit::SwapLines(i, j) => {
            let mut lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let (i, j) = (i % lines.len(), j % lines.len());
                lines.swap(i, j);
            }
            lines.join("\n")
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Random syntax: it parses, formatting is idempotent and keeps the tree.
    #[test]
    fn fmt_keeps_the_tree_and_is_idempotent(doc in document()) {
        let file = parse(&doc).map_err(|e| TestCaseError::fail(format!("{e:?}\n{doc}")))?;
        let once = format_file(&file);
        let reparsed = parse(&once).map_err(|e| TestCaseError::fail(format!("{e:?}\n{once}")))?;
        prop_assert_eq!(shape(&reparsed), shape(&file), "formatting changed the tree:\n{}\n---\n{}", doc, once);
        prop_assert_eq!(format_file(&reparsed), once);
    }

    /// Bundled cases re-laid at random resolve to the same Case, and so does their formatted text.
    #[test]
    fn layout_does_not_change_the_case(choices in prop::collection::vec(any::<u8>(), 1..40)) {
        for (path, text) in bundled_cases() {
            // The whole resolved case, of any kind, provenance aside.
            let load = |t: &str| case::load_any(t).map(|l| match l {
                case::Loaded::Deck(r) => format!("{:?}", r.case),
                case::Loaded::Beam(r) => format!("{:?}", r.case),
                case::Loaded::Ground(r) => format!("{:?}", r.case),
            });
            let reference = load(&text).map_err(|_| TestCaseError::fail(format!("{} is invalid", path.display())))?;
            let relaid = perturb(&fmt(&text), &choices);
            let from_relaid = load(&relaid).map_err(|d| TestCaseError::fail(format!("{d:?}\n{relaid}")))?;
            prop_assert_eq!(&from_relaid, &reference, "{}", path.display());
            let from_fmt = load(&fmt(&relaid)).map_err(|d| TestCaseError::fail(format!("{d:?}")))?;
            prop_assert_eq!(&from_fmt, &reference);
            prop_assert_eq!(fmt(&fmt(&relaid)), fmt(&relaid));
        }
    }

    /// Lines may end with LF, CR LF or a lone CR, mixed at random: the case is the same, `fmt`
    /// gives the same canonical text, and that text in the file's own line ending reads back to
    /// the same case.
    #[test]
    fn line_endings_do_not_change_the_case(choices in prop::collection::vec(any::<u8>(), 1..40)) {
        use hst::dsl::source::LineEnding;
        for (path, text) in bundled_cases() {
            let load = |t: &str| case::load_any(t).map(|l| match l {
                case::Loaded::Deck(r) => format!("{:?}", r.case),
                case::Loaded::Beam(r) => format!("{:?}", r.case),
                case::Loaded::Ground(r) => format!("{:?}", r.case),
            });
            let reference = load(&text).map_err(|_| TestCaseError::fail(format!("{} is invalid", path.display())))?;
            let relaid = perturb(&fmt(&text), &choices);
            let endings = ["\n", "\r\n", "\r"];
            let mut mixed = String::new();
            for (i, line) in relaid.split_inclusive('\n').enumerate() {
                match line.strip_suffix('\n') {
                    Some(l) => {
                        let mut ending = endings[usize::from(choices[i % choices.len()]) % 3];
                        // A lone CR followed by an empty line's LF would be one CR LF: one line
                        // end where the text has two. Such an empty line ends with CR LF.
                        if l.is_empty() && ending == "\n" && mixed.ends_with('\r') {
                            ending = "\r\n";
                        }
                        mixed.push_str(l);
                        mixed.push_str(ending);
                    }
                    None => mixed.push_str(line),
                }
            }
            let from_mixed = load(&mixed).map_err(|d| TestCaseError::fail(format!("{d:?}\n{mixed:?}")))?;
            prop_assert_eq!(&from_mixed, &reference, "{}", path.display());
            prop_assert_eq!(fmt(&mixed), fmt(&relaid), "{}: {:?}", path.display(), mixed);
            let ending = LineEnding::of(&mixed);
            let written = ending.apply(&fmt(&mixed)).into_owned();
            prop_assert_eq!(LineEnding::of(&written), ending);
            prop_assert_eq!(written.matches(ending.as_str()).count(), fmt(&mixed).matches('\n').count());
            prop_assert_eq!(load(&written).map_err(|d| TestCaseError::fail(format!("{d:?}")))?, reference);
            prop_assert_eq!(fmt(&written), fmt(&relaid));
        }
    }

    /// Values written in other units give the same SI values.
    #[test]
    fn values_round_trip_through_fmt(span in 1.0f64..200.0, zeta in 0.0f64..99.0, v0 in 1u32..100, dv in 1u32..100) {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/paper-12m.hst")).unwrap();
        let text = text
            .replace("span = 12 m", &format!("span = {} mm", span * 1000.0))
            .replace("zeta = 2 %", &format!("zeta = {zeta} %"))
            .replace("speeds = 20 m/s .. 120 m/s step 1 m/s", &format!("speeds = {} km/h .. {} km/h step 3.6 km/h", f64::from(v0) * 3.6, f64::from(v0 + dv) * 3.6));
        let a = case::load(&text).map_err(|d| TestCaseError::fail(format!("{d:?}")))?.case;
        let b = case::load(&fmt(&text)).map_err(|d| TestCaseError::fail(format!("{d:?}")))?.case;
        prop_assert!((a.bridge.span - span).abs() <= 1e-12 * span);
        prop_assert!((a.bridge.damping.zeta - zeta / 100.0).abs() < 1e-15);
        prop_assert_eq!(a, b);
    }

    /// Arbitrary text never panics the parser, the validator, the formatter or the renderer.
    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        exercise(&text);
    }

    /// Text made of the language's own tokens never panics either (it reaches deeper).
    #[test]
    fn token_soup_never_panics(tokens in prop::collection::vec(prop::sample::select(vec![
        "bridge", "{", "}", "span", "=", "12", "m", "-", "1e400", "[", "]", ",", "..", "step", "\"s\"", "#c\n", "\n",
        "analysis", "sweep", "speeds", "library.paper_hst", "train", "material", "x", "(", ")", "*", "pi", "%", "/",
        "soil", "cs", "cp", "nu", "E", "0", "kg/m3", "N*s/m", "case",
    ]), 0..60)) {
        exercise(&tokens.join(" "));
    }

    /// Random mutations of the bundled cases never panic.
    #[test]
    fn mutated_cases_never_panic(edits in prop::collection::vec(edit(), 1..6), which in any::<usize>()) {
        let cases = bundled_cases();
        let (_, text) = &cases[which % cases.len()];
        let mut t = text.clone();
        for e in &edits {
            t = apply(&t, e);
        }
        exercise(&t);
    }
}

#[test]
fn bundled_cases_are_canonical_and_valid() {
    for (path, text) in bundled_cases() {
        assert!(case::load_any(&text).is_ok(), "{} does not resolve", path.display());
        assert_eq!(
            fmt(&text),
            text,
            "{} is not in canonical layout (run hst fmt)",
            path.display()
        );
    }
}
