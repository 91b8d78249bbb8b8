//! `hst run` and `hst verify` write their results all or nothing (`output::dir::Staging`), and
//! `check`/`run` refuse an under-resolved or over-budget case before computing
//! (`analysis::plan`). Each test here failed on 4a9f8a6, where a second run kept the first's
//! files, a killed run left a partial set beside the old summary.json, an unwritable `--out` was
//! found after the computing, and a step of 1 s gave a verdict.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn hst(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_hst"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .expect("the hst binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh scratch folder for one test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hst-outputs-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

const BEAM: &str = "beam { span = 15 m  mass = 15 t/m  f1 = 5 Hz  damping = 1.5 % }\ntrain = library.hslm_a1\n";

#[test]
fn a_second_run_into_the_same_folder_keeps_none_of_the_first() {
    let dir = scratch("second");
    let first = write(
        &dir,
        "first.hst",
        &format!("{BEAM}analysis sweep {{ label = first_sweep  speeds = 60 m/s .. 70 m/s step 5 m/s }}\n"),
    );
    let second = write(
        &dir,
        "second.hst",
        &format!("{BEAM}analysis passage {{ label = second_passage  speeds = [60 m/s] }}\n"),
    );
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    let (code, o, e) = hst(&["run", &first, "--out", out_s]);
    assert_eq!(code, 0, "{o}{e}");
    let before = names(&out);
    assert!(before.iter().any(|n| n.starts_with("first_sweep")), "{before:?}");
    let (code, o, e) = hst(&["run", &second, "--out", out_s]);
    assert_eq!(code, 0, "{o}{e}");
    let after = names(&out);
    assert!(after.iter().any(|n| n.starts_with("second_passage")), "{after:?}");
    assert!(
        !after.iter().any(|n| n.starts_with("first_sweep")),
        "the first run's files are still there: {after:?}"
    );
    // Nothing left beside the folder: no staging or moved-aside folder.
    assert_eq!(names(&dir), ["first.hst", "out", "second.hst"]);
}

#[test]
fn an_unwritable_out_is_found_before_computing() {
    let dir = scratch("unwritable");
    let case = write(
        &dir,
        "case.hst",
        &format!("{BEAM}analysis passage {{ speeds = [60 m/s] }}\n"),
    );
    let blocker = write(&dir, "blocker", "a file, not a folder");
    let out = format!("{blocker}/out");
    let (code, o, e) = hst(&["run", &case, "--out", &out]);
    assert_eq!(code, 2, "{o}{e}");
    assert!(e.contains("cannot write the results"), "{e}");
    // Nothing was computed: the analysis's summary line is not printed.
    assert!(!o.contains("analysis passage"), "{o}");
}

#[test]
fn a_folder_hst_did_not_write_is_not_replaced() {
    let dir = scratch("foreign");
    let case = write(
        &dir,
        "case.hst",
        &format!("{BEAM}analysis passage {{ speeds = [60 m/s] }}\n"),
    );
    let mine = dir.join("mine");
    std::fs::create_dir_all(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "precious").unwrap();
    let (code, _, e) = hst(&["run", &case, "--out", mine.to_str().unwrap()]);
    assert_eq!(code, 2, "{e}");
    assert!(e.contains("was not written by hst"), "{e}");
    assert_eq!(std::fs::read_to_string(mine.join("notes.txt")).unwrap(), "precious");
    // Nor the folder that holds the case file.
    let (code, _, e) = hst(&["run", &case, "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 2, "{e}");
    assert!(case.ends_with("case.hst") && Path::new(&case).exists());
}

#[test]
fn a_failed_run_leaves_the_previous_results_untouched() {
    let dir = scratch("failed");
    let good = write(
        &dir,
        "good.hst",
        &format!("{BEAM}analysis passage {{ speeds = [60 m/s] }}\n"),
    );
    // A point off the beam fails in the run, after the first analysis has computed.
    let bad = write(
        &dir,
        "bad.hst",
        &format!(
            "{BEAM}point far {{ x = 40 m  y = 0 m }}\nanalysis passage {{ label = p1  speeds = [60 m/s] }}\nanalysis passage {{ label = p2  speeds = [60 m/s]  points = [far] }}\n"
        ),
    );
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    assert_eq!(hst(&["run", &good, "--out", out_s]).0, 0);
    let before = names(&out);
    let summary = std::fs::read(out.join("summary.json")).unwrap();
    let (code, o, e) = hst(&["run", &bad, "--out", out_s]);
    if code == 0 {
        // The point was accepted after all: then this test shows nothing; make it fail loudly.
        panic!("the bad case ran: {o}{e}");
    }
    assert_eq!(names(&out), before);
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), summary);
    assert_eq!(names(&dir), ["bad.hst", "good.hst", "out"]);
}

#[test]
fn a_killed_run_leaves_the_previous_results_and_no_partial_set() {
    let dir = scratch("killed");
    let quick = write(
        &dir,
        "quick.hst",
        &format!("{BEAM}analysis passage {{ label = quick  speeds = [60 m/s] }}\n"),
    );
    // Long enough to be killed while computing: every HSLM-A train on the FE path.
    let slow = write(
        &dir,
        "slow.hst",
        &format!(
            "{BEAM}analysis eurocode {{ label = slow  line_speed = 400 km/h  speed_step = 0.25 m/s  solver = full }}\n"
        ),
    );
    let out = dir.join("out");
    let out_s = out.to_str().unwrap();
    assert_eq!(hst(&["run", &quick, "--out", out_s]).0, 0);
    let before = names(&out);
    let summary = std::fs::read(out.join("summary.json")).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_hst"))
        .args(["run", &slow, "--out", out_s])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait for its staging folder (made before computing), then kill it.
    let staging = dir.join(format!(".out.hst-staging-{}", child.id()));
    let started = Instant::now();
    while !staging.exists() && started.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(staging.exists(), "the run made no staging folder");
    child.kill().unwrap();
    let _ = child.wait();
    assert_eq!(names(&out), before, "the previous results changed");
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), summary);
    // The next run into the folder clears the killed run's leftovers.
    assert_eq!(hst(&["run", &quick, "--out", out_s]).0, 0);
    assert_eq!(names(&dir), ["out", "quick.hst", "slow.hst"]);
}

/// The issue's three time steps: a step of 1 s on the beam's EN 1991-2 check printed "passes" at
/// 0.001 m/s² (1 ms gives 28.6 m/s²), a passage at 100 s gave zeros, and a receptance with dt >
/// duration wrote NaN. Each is now refused with its position and the admissible value.
#[test]
fn the_issues_three_time_steps_are_refused_with_their_position() {
    let dir = scratch("steps");
    let eurocode = write(
        &dir,
        "eurocode.hst",
        &format!("{BEAM}analysis eurocode {{ line_speed = 300 km/h  dt = 1 s  trains = [library.hslm_a1] }}\n"),
    );
    let passage = write(
        &dir,
        "passage.hst",
        &format!("{BEAM}analysis passage {{ speeds = [80 m/s]  dt = 100 s }}\n"),
    );
    for (file, at) in [(&eurocode, "eurocode.hst:3:"), (&passage, "passage.hst:3:")] {
        let out = dir.join("out");
        for args in [
            vec!["check", file.as_str()],
            vec!["run", file.as_str(), "--out", out.to_str().unwrap()],
        ] {
            let command = args[0];
            let (code, o, e) = hst(&args);
            assert_eq!(code, 1, "{command} {file}: {o}{e}");
            assert!(e.contains("hst::under_resolved"), "{e}");
            assert!(e.contains(at), "{e}");
            assert!(e.contains("write `dt = 1 ms` or less"), "{e}");
        }
    }
    assert!(!dir.join("out").exists());
    // The receptance: on the small test bridge, dt above the duration.
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/cases/small-bridge.hst")).unwrap();
    let start = text.find("analysis").expect("the small bridge has analyses");
    let receptance = write(
        &dir,
        "receptance.hst",
        &format!("{}analysis receptance {{ duration = 1 s  dt = 2 s }}\n", &text[..start]),
    );
    let (code, o, e) = hst(&["check", &receptance]);
    assert_eq!(code, 1, "{o}{e}");
    assert!(
        e.contains("hst::under_resolved") && e.contains("receptance.hst:"),
        "{e}"
    );
}

/// A run's own error estimate (issue 18, item 2): the EN 1991-2 check of the issue's beam at
/// dt = 1 ms carries ± e from a re-run of the governing case at dt/2 (Richardson), and e bounds
/// the distance to the value at a ten times finer step (measured: 28.647 ± 0.0098 against
/// 28.657). The bound holds with a factor 1.5 for what Richardson's leading term leaves out.
#[test]
fn the_check_carries_its_own_numerical_error() {
    let dir = scratch("error");
    let run = |dt: &str| -> (f64, f64, String) {
        let case = write(
            &dir,
            "case.hst",
            &format!("{BEAM}analysis eurocode {{ line_speed = 300 km/h  dt = {dt}  trains = [library.hslm_a1] }}\n"),
        );
        let out = dir.join("out");
        let (code, o, e) = hst(&["run", &case, "--out", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{o}{e}");
        let s: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
        let p = &s["eurocode"]["points"][0];
        (
            p["max_acceleration"].as_f64().unwrap(),
            p["max_acceleration_error"]["error"].as_f64().unwrap(),
            p["verdict"].as_str().unwrap().to_string(),
        )
    };
    let (coarse, error, verdict) = run("1 ms");
    let (fine, fine_error, _) = run("0.1 ms");
    assert!(error > 0.0 && fine_error < error, "{error} {fine_error}");
    assert!(
        (coarse - fine).abs() <= 1.5 * error,
        "1 ms: {coarse} ± {error}; 0.1 ms: {fine}"
    );
    assert!(
        (coarse - fine).abs() >= 0.5 * error,
        "the estimate is far too large: {coarse} ± {error}, {fine}"
    );
    assert_eq!(verdict, "fails");
}
