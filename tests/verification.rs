//! Every verification check runs under `cargo test`, at the quick setting, and must pass.
//! One test per family, so a failure names its family; the message lists every failed check.
//! Every check must also belong to a topic of the report (`verify::TOPICS`), and a check with a
//! figure must have a plot with data in it.

use hst::verify::{self, Settings};

fn run_family(name: &str) {
    let checks = verify::run(Settings { quick: true }, Some(name));
    assert!(!checks.is_empty(), "family {name} has no checks");
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| {
            format!(
                "{}: computed {} expected {} error {:e} > {:e} ({})",
                c.id, c.computed, c.expected, c.error, c.tolerance, c.reference
            )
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
