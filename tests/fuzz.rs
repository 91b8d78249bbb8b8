//! A seeded mutation fuzzer of the front end: the bundled cases, broken in the ways people and
//! programs break files (tokens deleted, duplicated and swapped, numbers replaced by 0, −1, 1e308,
//! nan or huge integers, units swapped, random bytes, deep nesting, other line endings, cut
//! files), each run through `hst check` and `hst fmt --check` in-process.
//!
//! Each input must be handled without a panic, within [`TIME_LIMIT`] (a bound that detects hangs,
//! not a benchmark), with exit code 0 or 1, and every error printed must name its file and, unless
//! it is about the file as a whole (a missing top-level block), its `line:col`. Formatting must
//! not change whether a file is valid.
//!
//! A failing input is written to `tests/fuzz-regressions/`; every `.hst` file committed there is
//! run first. `HST_FUZZ_COUNT` and `HST_FUZZ_SEED` change the number of inputs and the seed for
//! a longer run by hand.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use hst::cli::{Exit, run_args};

/// How long one input may take (both commands). It detects a hang or a quadratic blow-up.
const TIME_LIMIT: Duration = Duration::from_secs(2);
/// Inputs a run makes (CI: about 30 s in the test profile).
const DEFAULT_COUNT: usize = 5000;
const DEFAULT_SEED: u64 = 0x4853_5418;
/// The largest input, in bytes (the bundled cases are 1-6 kB).
const MAX_INPUT: usize = 256 * 1024;

/// SplitMix64: small, seeded, and the same on every machine.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n` > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn hst_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.retain(|p| p.extension().is_some_and(|x| x == "hst"));
    files.sort();
    files
}

/// The bundled cases, the seeds of every mutation.
fn corpus() -> Vec<Vec<u8>> {
    let mut files = hst_files(&root().join("cases"));
    files.extend(hst_files(&root().join("tests").join("cases")));
    let texts: Vec<Vec<u8>> = files
        .iter()
        .map(|p| std::fs::read(p).expect("a bundled case"))
        .collect();
    assert!(texts.len() >= 4, "bundled cases: {files:?}");
    texts
}

/// Byte ranges of the tokens of a text: runs of bytes that are not white space.
fn tokens(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, b) in text.iter().enumerate() {
        match (b.is_ascii_whitespace(), start) {
            (false, None) => start = Some(i),
            (true, Some(s)) => {
                out.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, text.len()));
    }
    out
}

const NUMBERS: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e400",
    "1e-320",
    "nan",
    "inf",
    "99999999999999999999",
    "-99999999999999999999",
    "999999999999999",
    "1000000000000000",
    "(1/0)",
    "(0/0)",
    "(1e308*10)",
    "0.0000001",
    "-0",
];

const UNITS: &[&str] = &[
    "m",
    "mm",
    "kg",
    "t/m",
    "s",
    "Hz",
    "N/m",
    "kN*s/m",
    "GPa",
    "GPascal",
    "%",
    "km/h",
    "m/s",
    "kg/m3",
    "N*m2",
    "Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm*Tm/pm",
    "m^9",
    "1/s",
    "rad",
    "x",
];

const BYTES: &[&[u8]] = &[
    b"{",
    b"}",
    b"[",
    b"]",
    b"(",
    b")",
    b"=",
    b",",
    b"\"",
    b"#",
    b"..",
    b"step",
    b"\r",
    b"\n",
    b"\r\n",
    b"\t",
    b"\0",
    b"\xff",
    b"\xc3",
    b"\xe9",
    "é".as_bytes(),
    "µ".as_bytes(),
    b"-",
    b"*",
    b"/",
    b"\\",
    b"library.",
];

/// One random change of `text`.
fn mutate(rng: &mut Rng, text: &mut Vec<u8>) {
    let toks = tokens(text);
    let tok = |rng: &mut Rng| (!toks.is_empty()).then(|| toks[rng.below(toks.len())]);
    match rng.below(12) {
        // Delete a token.
        0 => {
            if let Some((a, b)) = tok(rng) {
                text.drain(a..b);
            }
        }
        // Duplicate a token.
        1 => {
            if let Some((a, b)) = tok(rng) {
                let t = text[a..b].to_vec();
                text.splice(b..b, std::iter::once(b' ').chain(t));
            }
        }
        // Swap a token with the next.
        2 => {
            if toks.len() >= 2 {
                let i = rng.below(toks.len() - 1);
                let ((a, b), (c, d)) = (toks[i], toks[i + 1]);
                let mut swapped = text[c..d].to_vec();
                swapped.extend_from_slice(&text[b..c]);
                swapped.extend_from_slice(&text[a..b]);
                text.splice(a..d, swapped);
            }
        }
        // A number replaced.
        3 | 4 => {
            let numbers: Vec<(usize, usize)> = toks
                .iter()
                .copied()
                .filter(|&(a, _)| text[a].is_ascii_digit())
                .collect();
            if !numbers.is_empty() {
                let (a, b) = numbers[rng.below(numbers.len())];
                let n = rng.pick(NUMBERS).as_bytes().to_vec();
                text.splice(a..b, n);
            }
        }
        // A unit swapped: the token after a number.
        5 => {
            let after_numbers: Vec<(usize, usize)> = toks
                .windows(2)
                .filter(|w| text[w[0].0].is_ascii_digit() && text[w[1].0].is_ascii_alphabetic())
                .map(|w| w[1])
                .collect();
            if !after_numbers.is_empty() {
                let (a, b) = after_numbers[rng.below(after_numbers.len())];
                let u = rng.pick(UNITS).as_bytes().to_vec();
                text.splice(a..b, u);
            }
        }
        // Bytes inserted: the language's punctuation, line endings, invalid UTF-8.
        6 | 7 => {
            let at = rng.below(text.len() + 1);
            let n = 1 + rng.below(3);
            let mut ins = Vec::new();
            for _ in 0..n {
                if rng.below(4) == 0 {
                    ins.push(rng.next() as u8);
                } else {
                    let bytes = *rng.pick(BYTES);
                    ins.extend_from_slice(bytes);
                }
            }
            text.splice(at..at, ins);
        }
        // Deep nesting.
        8 => {
            let at = rng.below(text.len() + 1);
            let depth = *rng.pick(&[10usize, 63, 64, 65, 1000, 20_000]);
            let open = *rng.pick(&[b"(".as_slice(), b"[", b"a { ", b"- "]);
            let close: &[u8] = match open {
                b"(" => b")",
                b"[" => b"]",
                b"a { " => b"}",
                _ => b"1",
            };
            let mut ins = open.repeat(depth);
            if rng.below(2) == 0 {
                ins.extend(close.repeat(depth));
            }
            text.splice(at..at, ins);
        }
        // Other line endings.
        9 => {
            let eol = *rng.pick(&[b"\r".as_slice(), b"\r\n"]);
            let mut out = Vec::with_capacity(text.len() + text.len() / 20);
            for &b in text.iter() {
                if b == b'\n' {
                    out.extend_from_slice(eol);
                } else {
                    out.push(b);
                }
            }
            *text = out;
        }
        // Cut short.
        10 => {
            let at = rng.below(text.len() + 1);
            text.truncate(at);
        }
        // A whole line repeated (duplicate keys and blocks), sometimes many times on one line.
        _ => {
            let lines: Vec<&[u8]> = text.split(|&b| b == b'\n').collect();
            let line = lines[rng.below(lines.len())].to_vec();
            let times = *rng.pick(&[1usize, 2, 50, 500]);
            let at = rng.below(text.len() + 1);
            let mut ins = Vec::new();
            for _ in 0..times {
                ins.push(b' ');
                ins.extend_from_slice(&line);
            }
            text.splice(at..at, ins);
        }
    }
}

/// What an input did: the codes of the diagnostics printed, and what went wrong, if anything.
#[derive(Default)]
struct Outcome {
    codes: Vec<String>,
    problems: Vec<String>,
}

/// Runs `hst check` and `hst fmt --check` on the file `path` holding `text`.
fn outcome(path: &str, text: &[u8]) -> Outcome {
    let mut out = Outcome::default();
    for args in [vec!["check", path], vec!["fmt", "--check", path]] {
        let mut stdout = Vec::new();
        let mut stderr = Vec::new();
        let code = run_args(&args, &mut stdout, &mut stderr);
        let stderr = String::from_utf8_lossy(&stderr);
        if !matches!(code, Exit::Ok | Exit::Invalid) {
            out.problems.push(format!("{args:?}: exit {code:?}\n{stderr}"));
        }
        for p in check_errors(path, &stderr, &mut out.codes) {
            out.problems.push(format!("{args:?}: {p}"));
        }
        if code == Exit::Invalid && args[0] == "check" && !stderr.contains(&format!("{path}: ")) {
            out.problems
                .push(format!("{args:?}: exit 1 with no error count\n{stderr}"));
        }
    }
    // Formatting does not change whether a (UTF-8) file is valid.
    if let Ok(source) = std::str::from_utf8(text)
        && let Ok(file) = hst::dsl::parse::parse(source)
    {
        let formatted = hst::dsl::format::format_file(&file);
        let before = hst::case::load_any(source).is_ok();
        let after = hst::case::load_any(&formatted).is_ok();
        if before != after {
            out.problems
                .push(format!("valid before fmt: {before}, after: {after}\n{formatted}"));
        }
    }
    out
}

/// The problems of the errors printed for `path`: each is `error: hst::CODE`, then
/// `× PATH:LINE:COL: message` (or `× PATH: message` for a missing top-level block). Their codes
/// go to `codes`.
fn check_errors(path: &str, stderr: &str, codes: &mut Vec<String>) -> Vec<String> {
    let mut out = Vec::new();
    let lines: Vec<&str> = stderr.lines().collect();
    for (i, line) in lines.iter().enumerate() {
        let Some(code) = line.strip_prefix("error: hst::") else {
            if line.starts_with("error:") {
                out.push(format!("an error without a code: {line}"));
            }
            continue;
        };
        codes.push(code.to_string());
        let Some(head) = lines[i + 1..].iter().find_map(|l| l.trim_start().strip_prefix("× ")) else {
            out.push(format!("`{line}` has no message"));
            continue;
        };
        let Some(rest) = head.strip_prefix(path).and_then(|r| r.strip_prefix(':')) else {
            out.push(format!("`{head}` does not name the file"));
            continue;
        };
        let mut parts = rest.splitn(3, ':');
        let located = parts.next().is_some_and(|l| l.parse::<usize>().is_ok())
            && parts.next().is_some_and(|c| c.parse::<usize>().is_ok());
        if !located && code != "missing_block" {
            out.push(format!("hst::{code} without a line:col: `{head}`"));
        }
    }
    out
}

/// The checker of printed errors flags what it should.
#[test]
fn the_error_checker_flags_errors_without_a_place() {
    let mut codes = Vec::new();
    let good = "error: hst::unknown_key\n\n  × f.hst:2:3: unknown key\nerror: hst::missing_block\n\n  × f.hst: the case needs a `track` block\n";
    assert!(check_errors("f.hst", good, &mut codes).is_empty());
    assert_eq!(codes, ["unknown_key", "missing_block"]);
    for bad in [
        "error: hst::out_of_range\n\n  × f.hst: `mass` overflows\n",
        "error: hst::syntax\n\n  × g.hst:1:1: syntax error\n",
        "error: cannot read f.hst: stream did not contain valid UTF-8\n",
        "error: hst::syntax\n",
    ] {
        assert_eq!(check_errors("f.hst", bad, &mut codes).len(), 1, "{bad}");
    }
}

/// Runs one input on its own thread (2 MiB of stack, a test thread's); a panic, a stack overflow
/// (which aborts the test binary) or a time over [`TIME_LIMIT`] is a failure.
fn run_one(dir: &Path, n: usize, text: Vec<u8>) -> Result<(Duration, Vec<String>), String> {
    let path = dir.join(format!("input-{n}.hst"));
    std::fs::write(&path, &text).expect("a scratch file");
    let shown = path.to_string_lossy().into_owned();
    let (tx, rx) = mpsc::channel();
    let started = Instant::now();
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let _ = tx.send(outcome(&shown, &text));
        })
        .expect("a thread starts");
    let result = match rx.recv_timeout(TIME_LIMIT) {
        Ok(o) if o.problems.is_empty() => Ok((started.elapsed(), o.codes)),
        Ok(o) => Err(o.problems.join("\n")),
        Err(mpsc::RecvTimeoutError::Timeout) => Err(format!("took more than {TIME_LIMIT:?}")),
        Err(mpsc::RecvTimeoutError::Disconnected) => Err("panicked".to_string()),
    };
    let _ = std::fs::remove_file(&path);
    result
}

/// Keeps a failing input for the next runs, under a name from its contents.
fn keep(text: &[u8]) -> PathBuf {
    let dir = root().join("tests").join("fuzz-regressions");
    let _ = std::fs::create_dir_all(&dir);
    let hash = text.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    });
    let path = dir.join(format!("{hash:016x}.hst"));
    let _ = std::fs::write(&path, text);
    path
}

#[test]
fn mutated_cases_are_handled() {
    let count = std::env::var("HST_FUZZ_COUNT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_COUNT);
    let seed = std::env::var("HST_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_SEED);
    let dir = std::env::temp_dir().join(format!("hst-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    let started = Instant::now();
    let mut slowest = Duration::ZERO;
    let mut failures = Vec::new();
    // How many inputs printed each diagnostic code, and how many printed none.
    let mut seen: std::collections::BTreeMap<String, usize> = std::collections::BTreeMap::new();
    let mut clean = 0;
    // The regressions first.
    let regressions = hst_files(&root().join("tests").join("fuzz-regressions"));
    for (i, p) in regressions.iter().enumerate() {
        let text = std::fs::read(p).expect("a regression file");
        match run_one(&dir, i, text) {
            Ok((t, _)) => slowest = slowest.max(t),
            Err(e) => failures.push(format!("{}: {e}", p.display())),
        }
    }
    let corpus = corpus();
    let mut rng = Rng(seed);
    for n in 0..count {
        let mut text = rng.pick(&corpus).clone();
        for _ in 0..1 + rng.below(3) {
            mutate(&mut rng, &mut text);
            // Repeated lines of repeated lines grow without bound; time is linear in the size
            // (a 200 MB input takes 3 s), so larger inputs would test the clock, not the code.
            text.truncate(MAX_INPUT);
        }
        match run_one(&dir, regressions.len() + n, text.clone()) {
            Ok((t, mut codes)) => {
                slowest = slowest.max(t);
                clean += usize::from(codes.is_empty());
                codes.sort();
                codes.dedup();
                for c in codes {
                    *seen.entry(c).or_default() += 1;
                }
            }
            Err(e) => {
                let kept = keep(&text);
                failures.push(format!("input {n} (kept as {}): {e}", kept.display()));
                if failures.len() >= 5 {
                    break;
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!(
        "fuzz: {} regressions and {count} inputs (seed {seed}) in {:.1} s, the slowest {:.0} ms; \
         {clean} without a diagnostic; inputs by code: {seen:?}",
        regressions.len(),
        started.elapsed().as_secs_f64(),
        slowest.as_secs_f64() * 1e3
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    // The mutations reach the front end's errors, not only one kind.
    for code in [
        "syntax",
        "too_deep",
        "encoding",
        "out_of_range",
        "unknown_unit",
        "duplicate_key",
    ] {
        assert!(
            seen.contains_key(code) || count < 1000,
            "no input gave hst::{code}: {seen:?}"
        );
    }
}
