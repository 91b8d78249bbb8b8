//! Golden outputs: the restructuring keeps behaviour (issue 19). Each case below is run in
//! process and every file it writes is hashed (SHA-256; in summary.json the timings are dropped
//! first, as in `tests/threads.rs`); the hashes must equal those pinned in
//! `tests/golden/manifest.txt`, which were written by the code before the restructuring. A change
//! of any output byte fails here with the file's name; a deliberate one (a bug found and named)
//! is recorded by running with `HST_GOLDEN_UPDATE=1` and saying why in the commit.
//!
//! The cases cover every analysis path in CI's time: the 3D model on the fixed base (modes,
//! receptance, a passage on the full path, a sweep on the modal path, the EN 1991-2 check with
//! the real trains), on the soil (modes and receptance on the boundary elements), the simply
//! supported beam's check and the continuous beam. The bundled cases' whole runs (the paper case
//! takes about 40 minutes) and `hst verify` at the full setting are compared by the ignored test
//! `bundled_cases_and_the_full_verification` (`cargo test --release --test golden -- --ignored`)
//! against `tests/golden/full-manifest.txt`. It takes over an hour on two cores, so it can run
//! in parts: `HST_GOLDEN_PARTS=paper-12m,verify` runs only those cases (by file stem) and the
//! verification, compares only their entries, and with `HST_GOLDEN_UPDATE=1` rewrites only their
//! lines of the manifest.
//!
//! The hashes are of floating-point output: they hold on one machine type (faer picks its SIMD
//! kernels at run time, so another CPU may round differently). On another machine, regenerate the
//! manifest from the commit before a change and compare the change against it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hst::cli::{Exit, run_args};
use sha2::{Digest, Sha256};

mod common;

/// Name, case file (relative to the crate).
const CASES: &[(&str, &str)] = &[
    ("small-fixed", "tests/golden/small-fixed.hst"),
    ("small-soil", "tests/golden/small-soil.hst"),
    ("beam-15m", "cases/en1991-beam-15m.hst"),
    ("continuous-beam", "tests/cases/continuous-beam.hst"),
    ("small-ground", "tests/golden/small-ground.hst"),
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// "case/file" → "sha256 bytes" of one run.
fn hashes(name: &str, file: &str, scratch: &Path) -> BTreeMap<String, String> {
    let out = scratch.join(name);
    let (case, dir) = (root().join(file), out.to_str().unwrap().to_owned());
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let code = run_args(
        &["run", case.to_str().unwrap(), "--out", &dir],
        &mut stdout,
        &mut stderr,
    );
    assert_eq!(code, Exit::Ok, "{name}: {}", String::from_utf8_lossy(&stderr));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&out)
        .expect("the run wrote its folder")
        .map(|e| e.expect("an entry").path())
        .collect();
    files.sort();
    files
        .iter()
        .map(|path| {
            let file = path.file_name().unwrap().to_string_lossy().into_owned();
            let mut bytes = std::fs::read(path).expect("a written file");
            if file == "summary.json" {
                bytes = common::without_timings(&bytes);
            }
            let hash: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
            (format!("{name}/{file}"), format!("{hash} {}", bytes.len()))
        })
        .collect()
}

fn manifest_path() -> PathBuf {
    root().join("tests/golden/manifest.txt")
}

fn read_manifest(path: &Path) -> BTreeMap<String, String> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .filter_map(|l| {
            let mut parts = l.splitn(2, ' ');
            Some((parts.next()?.to_owned(), parts.next()?.to_owned()))
        })
        .collect()
}

/// "verify/file" → "sha256 bytes" of `hst verify` at the full setting (report.json without its
/// timings; the figures' files as written).
fn verify_hashes(scratch: &Path) -> BTreeMap<String, String> {
    let out = scratch.join("verify");
    let dir = out.to_str().unwrap().to_owned();
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    let code = run_args(&["verify", "--out", &dir], &mut stdout, &mut stderr);
    assert_eq!(code, Exit::Ok, "verify: {}", String::from_utf8_lossy(&stderr));
    let mut files = Vec::new();
    let mut stack = vec![out.clone()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let path = e.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                files.push(path);
            }
        }
    }
    files.sort();
    files
        .iter()
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "svg" || x == "csv"))
        .map(|path| {
            let rel = path.strip_prefix(&out).unwrap().to_string_lossy().into_owned();
            let mut bytes = std::fs::read(path).unwrap();
            if rel.ends_with(".json") {
                bytes = common::without_timings(&bytes);
            }
            let hash: String = Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect();
            (format!("verify/{rel}"), format!("{hash} {}", bytes.len()))
        })
        .collect()
}

#[test]
fn every_golden_case_writes_the_pinned_bytes() {
    let scratch = std::env::temp_dir().join(format!("hst-golden-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    let mut now = BTreeMap::new();
    for (name, file) in CASES {
        now.extend(hashes(name, file, &scratch));
    }
    let _ = std::fs::remove_dir_all(&scratch);
    compare_or_update(now, &manifest_path());
}

/// Every bundled case's whole run and the full verification: about an hour in release on two
/// cores, so not in CI; run before and after a restructuring step.
#[test]
#[ignore = "an hour in release: the bundled cases' whole runs and the full verification"]
fn bundled_cases_and_the_full_verification() {
    let scratch = std::env::temp_dir().join(format!("hst-golden-full-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    let mut now = BTreeMap::new();
    let mut cases: Vec<PathBuf> = std::fs::read_dir(root().join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "hst"))
        .collect();
    cases.sort();
    let parts = parts();
    let wanted = |name: &str| parts.as_ref().is_none_or(|p| p.iter().any(|x| x == name));
    for case in &cases {
        let name = case.file_stem().unwrap().to_string_lossy().into_owned();
        let file = case.strip_prefix(root()).unwrap().to_string_lossy().into_owned();
        if wanted(&name) {
            now.extend(hashes(&name, &file, &scratch));
        }
    }
    if wanted("verify") {
        now.extend(verify_hashes(&scratch));
    }
    let _ = std::fs::remove_dir_all(&scratch);
    let manifest = root().join("tests/golden/full-manifest.txt");
    match &parts {
        None => compare_or_update(now, &manifest),
        Some(parts) => {
            // The other parts' lines as pinned count as written: only the chosen parts are
            // compared, or rewritten.
            let in_parts = |k: &String| parts.iter().any(|p| k.split('/').next() == Some(p.as_str()));
            assert!(
                !now.is_empty(),
                "HST_GOLDEN_PARTS={parts:?} names no bundled case nor `verify`"
            );
            let mut merged: BTreeMap<String, String> = read_manifest(&manifest)
                .into_iter()
                .filter(|(k, _)| !in_parts(k))
                .collect();
            merged.extend(now);
            compare_or_update(merged, &manifest);
        }
    }
}

/// `HST_GOLDEN_PARTS`: the parts of the full comparison to run (case file stems and `verify`),
/// all when unset.
fn parts() -> Option<Vec<String>> {
    let v = std::env::var("HST_GOLDEN_PARTS").ok()?;
    Some(
        v.split(',')
            .map(|p| p.trim().to_string())
            .filter(|p| !p.is_empty())
            .collect(),
    )
}

fn compare_or_update(now: BTreeMap<String, String>, manifest: &Path) {
    if std::env::var_os("HST_GOLDEN_UPDATE").is_some() {
        let mut text = String::from(
            "# tests/golden.rs: \"case/file sha256 bytes\" of every file the golden runs write\n\
             # (summary.json and report.json without their timings). Written with HST_GOLDEN_UPDATE=1.\n",
        );
        for (k, v) in &now {
            text.push_str(&format!("{k} {v}\n"));
        }
        std::fs::write(manifest, text).unwrap();
        return;
    }
    let pinned = read_manifest(manifest);
    // A long run against a missing manifest still gives its hashes (to save, or to diff against
    // another commit's run), not only the complaint.
    assert!(
        !pinned.is_empty(),
        "{} is missing or empty; this run wrote:\n{}",
        manifest.display(),
        now.iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>()
            .join("\n")
    );
    let mut wrong = Vec::new();
    for (k, v) in &pinned {
        match now.get(k) {
            None => wrong.push(format!("{k}: not written any more")),
            Some(w) if w != v => wrong.push(format!("{k}: {w} against the pinned {v}")),
            _ => {}
        }
    }
    for k in now.keys().filter(|k| !pinned.contains_key(*k)) {
        wrong.push(format!("{k}: written but not pinned"));
    }
    assert!(
        wrong.is_empty(),
        "{} of {} outputs differ from {}:\n{}",
        wrong.len(),
        pinned.len(),
        manifest.display(),
        wrong.join("\n")
    );
}
