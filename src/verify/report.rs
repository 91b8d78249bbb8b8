//! The report of a run: `report.md` (a summary, the checks by topic, one table per family with
//! its figures), `report.json`, the figures' SVG documents, and the summary table `hst verify`
//! prints.

use serde::Serialize;

use super::{Check, FAMILIES, Measure, Run, Settings, TOPICS};
use crate::output::svg;

/// The figures of a run: (file relative to the report's folder, SVG document).
pub fn figures(checks: &[Check]) -> Vec<(String, String)> {
    checks
        .iter()
        .filter_map(|c| Some((c.figure.clone()?, svg::render(c.plot.as_deref()?))))
        .collect()
}

fn number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{:.6}", x)
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        format!("{x:.4e}")
    }
}

fn setting_name(settings: Settings) -> &'static str {
    if settings.quick { "quick" } else { "full" }
}

/// A duration for people: µs below 1 ms, ms below 10 ms, s below 100 s, else minutes.
pub fn seconds_text(s: f64) -> String {
    if s < 1e-3 {
        format!("{:.0} µs", s * 1e6)
    } else if s < 0.01 {
        format!("{:.1} ms", s * 1e3)
    } else if s < 100.0 {
        format!("{s:.2} s")
    } else {
        format!("{:.1} min", s / 60.0)
    }
}

/// The report as Markdown: a summary, the checks by topic, then one table per family with its
/// figures.
pub fn report_markdown(run: &Run) -> String {
    let checks = &run.checks;
    let total_seconds: f64 = run.family_seconds.iter().map(|(_, s)| s).sum();
    let mut out = format!(
        "# hst verification report\n\n**{} of {} checks passed** ({} setting, hst {}, {} in all).\n\n",
        run.passed(),
        checks.len(),
        setting_name(run.settings),
        env!("CARGO_PKG_VERSION"),
        seconds_text(total_seconds),
    );
    out.push_str(
        "Each check compares a value computed by hst with a reference that does not come from the code under \
         test: a closed form, a standard, a published value or a second method. Its error is measured as \
         stated (rel.: |computed − reference|/|reference|; abs.: |computed − reference|; exact: equal) against \
         a tolerance whose reason is given. The time is that of the computation that produced the check; \
         checks computed together share it.\n\n",
    );
    let failed: Vec<&Check> = checks.iter().filter(|c| !c.passed).collect();
    if !failed.is_empty() {
        out.push_str("## Failed\n\n");
        for c in &failed {
            if let Some(why) = &c.not_run {
                out.push_str(&format!("- `{}`: not computed: {why}\n", c.id));
                continue;
            }
            out.push_str(&format!(
                "- `{}`: computed {}, reference {}, error {} > tolerance {}\n",
                c.id,
                number(c.computed),
                number(c.expected),
                number(c.error),
                number(c.tolerance)
            ));
        }
        out.push('\n');
    }
    out.push_str("## By topic\n\n| topic | checks | passed | figures |\n|---|---|---|---|\n");
    for topic in TOPICS {
        let rows: Vec<&Check> = checks.iter().filter(|c| c.topic == topic.name).collect();
        if rows.is_empty() {
            continue;
        }
        let figures = rows.iter().filter(|c| c.figure.is_some()).count();
        out.push_str(&format!(
            "| {} ({}) | {} | {} | {} |\n",
            topic.doc,
            topic.name,
            rows.len(),
            rows.iter().filter(|c| c.passed).count(),
            figures
        ));
    }
    out.push_str("\n## By family\n\n| family | checks | passed | run time |\n|---|---|---|---|\n");
    for &(name, seconds) in &run.family_seconds {
        let rows: Vec<&Check> = checks.iter().filter(|c| c.family == name).collect();
        out.push_str(&format!(
            "| [{name}](#{name}) | {} | {} | {} |\n",
            rows.len(),
            rows.iter().filter(|c| c.passed).count(),
            seconds_text(seconds)
        ));
    }
    out.push('\n');
    for fam in FAMILIES {
        let rows: Vec<&Check> = checks.iter().filter(|c| c.family == fam.name).collect();
        if rows.is_empty() {
            continue;
        }
        out.push_str(&format!("## {}\n\n{}.\n\n", fam.name, capitalised(fam.doc)));
        out.push_str(
            "| check | what | reference | computed | expected | error | tolerance | time | result |\n\
             |---|---|---|---|---|---|---|---|---|\n",
        );
        for c in &rows {
            let unit = if c.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", c.unit)
            };
            let measure = match c.measure {
                Measure::Relative => "rel.",
                Measure::Absolute => "abs.",
                Measure::Exact => "exact",
            };
            let figure = c.figure.as_ref().map_or(String::new(), |f| format!(" [figure]({f})"));
            out.push_str(&format!(
                "| `{}` | {}{figure} | {} | {}{unit} | {}{unit} | {} {measure} | {} ({}) | {} | {} |\n",
                c.id,
                c.what,
                c.reference,
                number(c.computed),
                number(c.expected),
                number(c.error),
                number(c.tolerance),
                c.tolerance_reason,
                seconds_text(c.seconds),
                if c.passed { "pass" } else { "**FAIL**" }
            ));
        }
        out.push('\n');
        for c in rows.iter().filter(|c| c.figure.is_some()) {
            let (Some(file), Some(plot)) = (&c.figure, &c.plot) else {
                continue;
            };
            let title: String = plot.title.chars().filter(|ch| !matches!(ch, '[' | ']')).collect();
            out.push_str(&format!("![{}: {title}]({file})\n\n", c.id));
        }
    }
    out
}

fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    chars
        .next()
        .map_or(String::new(), |c| c.to_uppercase().chain(chars).collect())
}

/// The report as JSON: the setting, the counts, the families' run times and every check.
pub fn report_json(run: &Run) -> String {
    #[derive(Serialize)]
    struct FamilyTime {
        family: &'static str,
        seconds: f64,
    }
    #[derive(Serialize)]
    struct Report<'a> {
        setting: &'static str,
        version: &'static str,
        passed: usize,
        total: usize,
        families: Vec<FamilyTime>,
        checks: &'a [Check],
    }
    let r = Report {
        setting: setting_name(run.settings),
        version: env!("CARGO_PKG_VERSION"),
        passed: run.passed(),
        total: run.checks.len(),
        families: run
            .family_seconds
            .iter()
            .map(|&(family, seconds)| FamilyTime { family, seconds })
            .collect(),
        checks: &run.checks,
    };
    serde_json::to_string_pretty(&r).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// A terminal table: one line per check.
pub fn summary_table(checks: &[Check]) -> String {
    let w = checks.iter().map(|c| c.id.len()).max().unwrap_or(10);
    let mut out = String::new();
    for c in checks {
        let what = match &c.not_run {
            Some(why) => format!("not computed: {why}"),
            None => c.what.clone(),
        };
        out.push_str(&format!(
            "{} {:<w$}  error {:>11} ≤ {:<10} {:>9}  {what}\n",
            if c.passed { "pass" } else { "FAIL" },
            c.id,
            number(c.error),
            number(c.tolerance),
            seconds_text(c.seconds),
        ));
    }
    let passed = checks.iter().filter(|c| c.passed).count();
    out.push_str(&format!("{passed} passed, {} failed\n", checks.len() - passed));
    out
}
