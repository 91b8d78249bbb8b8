//! Every verification check runs under `cargo test`, at the quick setting, and must pass.
//! One test per family, so a failure names its family; the message lists every failed check.
//! Every check must also belong to a topic of the report (`verify::TOPICS`), and a check with a
//! figure must have a plot with data in it.
//!
//! The check ids are pinned: `tests/snapshots/verification__check_ids.snap` lists every id the
//! quick setting produces, in run order, and the library reads the same file
//! (`verify::pinned_ids`), so `hst verify` fails a run in which a pinned check is missing. Each
//! family's test fails on a check that is missing, duplicated or not pinned; once every family
//! has run, the last test to finish compares the whole list with the snapshot (`cargo insta
//! accept` after adding or removing a check on purpose). Each family's computed and expected
//! values are pinned as well (`verification__check_values_FAMILY.snap`), so a change that moves
//! a verification number shows here.

use std::sync::Mutex;

use hst::verify::{self, Settings};

/// The ids each family produced (pinning failures left out), for the snapshot of the whole list.
static PRODUCED: Mutex<Vec<(String, Vec<String>)>> = Mutex::new(Vec::new());

/// Records a family's ids and, once every family has recorded its own, snapshots the list.
fn record(name: &str, ids: Vec<String>) {
    let all = {
        let mut produced = PRODUCED.lock().unwrap_or_else(|e| e.into_inner());
        produced.push((name.to_string(), ids));
        let complete = verify::FAMILIES
            .iter()
            .all(|f| produced.iter().any(|(n, _)| n == f.name));
        complete.then(|| {
            verify::FAMILIES
                .iter()
                .flat_map(|f| {
                    produced
                        .iter()
                        .filter(|(n, _)| n == f.name)
                        .flat_map(|(_, ids)| ids.clone())
                })
                .collect::<Vec<String>>()
        })
    };
    if let Some(ids) = all {
        insta::assert_snapshot!("check_ids", ids.join("\n"));
    }
}

fn run_family(name: &str) {
    let checks = verify::run(Settings { quick: true }, Some(name));
    let ids: Vec<String> = checks
        .iter()
        .filter(|c| !verify::is_pinning_failure(c))
        .map(|c| c.id.clone())
        .collect();
    record(name, ids.clone());
    // The numbers are pinned too (issue 19: the restructuring keeps every verification number):
    // each check's computed and expected value, to the last bit (`{:?}` prints the shortest
    // text that reads back to the same f64).
    let values: Vec<String> = checks
        .iter()
        .filter(|c| !verify::is_pinning_failure(c))
        .map(|c| format!("{} {:?} {:?}", c.id, c.computed, c.expected))
        .collect();
    insta::assert_snapshot!(format!("check_values_{name}"), values.join("\n"));
    assert!(!checks.is_empty(), "family {name} has no checks");
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| match &c.not_run {
            Some(why) => format!("{}: not computed: {why}", c.id),
            None => format!(
                "{}: computed {} expected {} error {:e} > {:e} ({})",
                c.id, c.computed, c.expected, c.error, c.tolerance, c.reference
            ),
        })
        .collect();
    assert!(failed.is_empty(), "failed checks:\n{}", failed.join("\n"));
    for c in &checks {
        assert!(
            verify::TOPICS.iter().any(|t| t.name == c.topic),
            "{} has no topic: add its id prefix to verify::TOPIC_PREFIXES",
            c.id
        );
        assert!(c.seconds > 0.0, "{} is not timed", c.id);
        if let Some(plot) = &c.plot {
            assert!(c.figure.is_some(), "{}", c.id);
            assert!(
                plot.series.len() + plot.vlines.len() + plot.hlines.len() >= 2,
                "{}: a figure compares a computed curve with a reference",
                c.id
            );
            assert!(plot.series.iter().all(|s| !s.x.is_empty()), "{}: empty series", c.id);
        }
    }
    // A new check is pinned on purpose; the pinned list is in run order.
    let pinned = verify::pinned_ids(Settings { quick: true }, Some(name));
    let unpinned: Vec<&String> = ids.iter().filter(|id| !pinned.contains(&id.as_str())).collect();
    assert!(
        unpinned.is_empty(),
        "checks not pinned in tests/snapshots/verification__check_ids.snap: {unpinned:?} \
         (run every family's test and accept the snapshot, `cargo insta accept`)"
    );
    assert_eq!(
        ids, pinned,
        "the order of the pinned checks changed: accept the snapshot"
    );
}

#[test]
fn every_family_is_tested() {
    let names: Vec<&str> = verify::FAMILIES.iter().map(|f| f.name).collect();
    assert_eq!(
        names,
        [
            "train",
            "fem",
            "bridge",
            "bem",
            "lamb",
            "halfspace",
            "soil",
            "unevenness",
            "passage",
            "eurocode"
        ],
        "add a test below for each new family"
    );
}

#[test]
fn train() {
    run_family("train");
}

#[test]
fn fem() {
    run_family("fem");
}

#[test]
fn bridge() {
    run_family("bridge");
}

#[test]
fn bem() {
    run_family("bem");
}

#[test]
fn lamb() {
    run_family("lamb");
}

#[test]
fn halfspace() {
    run_family("halfspace");
}

#[test]
fn soil() {
    run_family("soil");
}

#[test]
fn unevenness() {
    run_family("unevenness");
}

#[test]
fn passage() {
    run_family("passage");
}

#[test]
fn eurocode() {
    run_family("eurocode");
}
