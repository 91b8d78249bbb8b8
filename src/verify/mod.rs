//! The verification suite: each check compares a computed value with an independent reference
//! (a closed form, a standard, the paper's printed equation, a second method), with a tolerance
//! and the reason for it. `cargo test` runs every check (`tests/verification.rs`); `hst verify`
//! runs them and writes `report.md` and `report.json`.
//!
//! A check is a function returning [`Check`] records; a family is a module listing its checks in
//! [`FAMILIES`].

pub mod bridge;
pub mod fem;
pub mod lamb;
pub mod passage;
pub mod reference;
pub mod rigid_footing;
pub mod soil;
pub mod train;
pub mod unevenness;

use std::time::Instant;

use serde::Serialize;

/// How the error of a check is measured.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// |computed − reference| / |reference|
    Relative,
    /// |computed − reference|
    Absolute,
    /// computed and reference must be equal (counts)
    Exact,
}

/// One verification check and its outcome.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// Stable id, `family.name`.
    pub id: String,
    pub family: String,
    /// What is checked, in a sentence.
    pub what: String,
    /// The reference and its source.
    pub reference: String,
    pub computed: f64,
    pub expected: f64,
    /// Unit of computed and expected (SI), or "" for a number.
    pub unit: String,
    pub measure: Measure,
    pub error: f64,
    pub tolerance: f64,
    /// Why this tolerance.
    pub tolerance_reason: String,
    pub passed: bool,
    /// Seconds taken by the family that produced it (shared by its checks).
    pub seconds: f64,
}

/// Settings of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Test-sized settings (what `cargo test` uses); the full setting refines meshes and steps.
    pub quick: bool,
}

/// Builds a check from a computed and a reference value.
#[allow(clippy::too_many_arguments)]
pub fn check(
    id: &str,
    what: &str,
    reference: &str,
    computed: f64,
    expected: f64,
    unit: &str,
    measure: Measure,
    tolerance: f64,
    tolerance_reason: &str,
) -> Check {
    let error = match measure {
        Measure::Relative => (computed - expected).abs() / expected.abs(),
        Measure::Absolute => (computed - expected).abs(),
        Measure::Exact => (computed - expected).abs(),
    };
    let passed = match measure {
        Measure::Exact => computed == expected,
        _ => error <= tolerance,
    };
    let family = id.split('.').next().unwrap_or(id).to_string();
    Check {
        id: id.to_string(),
        family,
        what: what.to_string(),
        reference: reference.to_string(),
        computed,
        expected,
        unit: unit.to_string(),
        measure,
        error,
        tolerance,
        tolerance_reason: tolerance_reason.to_string(),
        // NaN never passes.
        passed: passed && !error.is_nan(),
        seconds: 0.0,
    }
}

/// A check that could not be computed: it fails, and says why.
pub fn failed(id: &str, what: &str, why: &str) -> Check {
    check(
        id,
        what,
        &format!("not computed: {why}"),
        f64::NAN,
        0.0,
        "",
        Measure::Absolute,
        0.0,
        "a check that cannot run fails",
    )
}

/// A family of checks: its name and the function that runs them.
pub struct Family {
    pub name: &'static str,
    pub doc: &'static str,
    pub run: fn(Settings) -> Vec<Check>,
}

/// Every family, in report order.
pub const FAMILIES: &[Family] = &[
    Family {
        name: "train",
        doc: "multibody train (paper Eqs. 6-14): matrices, statics, frequencies, articulation, HSLM-A layouts",
        run: train::checks,
    },
    Family {
        name: "fem",
        doc: "finite-element core (paper Eqs. 2-5): elements, convergence, moving loads, damping, Newmark, modes",
        run: fem::checks,
    },
    Family {
        name: "bridge",
        doc: "the bridge and track model (paper §4.1): mass, deck against beam theory, mesh convergence, receptance",
        run: bridge::checks,
    },
    Family {
        name: "lamb",
        doc: "the half-space references the soil will be checked against: Rayleigh speed, Lamb's problem (Pekeris, Kausel, Cagniard-de Hoop quadrature), Boussinesq and the uniform square",
        run: lamb::checks,
    },
    Family {
        name: "soil",
        doc: "the boundary-element soil under prescribed footprints and coupled to finite elements (paper Eq. 1, §2): rigid footing stiffness, stability over β, an FE block on the soil",
        run: soil::checks,
    },
    Family {
        name: "unevenness",
        doc: "track unevenness (paper Eqs. 17-18): variance and mean over a period, Welch PSD against χ² bands, Gaussianity of the ensemble as harmonics grow",
        run: unevenness::checks,
    },
    Family {
        name: "passage",
        doc: "train passages (paper §§3-4.3): the coupled step against Frýba, the train on a rigid track, the energy balance, the reduced path against the full path, moving forces against the multibody train (Fig. 9), the resonance peak (Eq. 19)",
        run: passage::checks,
    },
];

/// Runs the families (all, or those named in `only`).
pub fn run(settings: Settings, only: Option<&str>) -> Vec<Check> {
    let mut out = Vec::new();
    for fam in FAMILIES.iter().filter(|f| only.is_none_or(|o| o == f.name)) {
        let start = Instant::now();
        let mut checks = (fam.run)(settings);
        let seconds = start.elapsed().as_secs_f64();
        for c in &mut checks {
            c.seconds = seconds;
        }
        out.extend(checks);
    }
    out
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

/// The report as Markdown: a summary line, then one table per family.
pub fn report_markdown(checks: &[Check], settings: Settings) -> String {
    let passed = checks.iter().filter(|c| c.passed).count();
    let mut out = format!(
        "# hst verification report\n\n{passed} of {} checks passed ({} setting).\n\n",
        checks.len(),
        if settings.quick { "quick" } else { "full" }
    );
    for fam in FAMILIES {
        let rows: Vec<&Check> = checks.iter().filter(|c| c.family == fam.name).collect();
        if rows.is_empty() {
            continue;
        }
        out.push_str(&format!("## {} — {}\n\n", fam.name, fam.doc));
        out.push_str("| check | what | reference | computed | expected | error | tolerance | result |\n|---|---|---|---|---|---|---|---|\n");
        for c in rows {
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
            out.push_str(&format!(
                "| `{}` | {} | {} | {}{unit} | {}{unit} | {} {measure} | {} ({}) | {} |\n",
                c.id,
                c.what,
                c.reference,
                number(c.computed),
                number(c.expected),
                number(c.error),
                number(c.tolerance),
                c.tolerance_reason,
                if c.passed { "pass" } else { "**FAIL**" }
            ));
        }
        let seconds = checks.iter().find(|c| c.family == fam.name).map_or(0.0, |c| c.seconds);
        out.push_str(&format!("\nRun time of the family: {seconds:.3} s.\n\n"));
    }
    out
}

/// The report as JSON.
pub fn report_json(checks: &[Check], settings: Settings) -> String {
    #[derive(Serialize)]
    struct Report<'a> {
        setting: &'static str,
        passed: usize,
        total: usize,
        checks: &'a [Check],
    }
    let r = Report {
        setting: if settings.quick { "quick" } else { "full" },
        passed: checks.iter().filter(|c| c.passed).count(),
        total: checks.len(),
        checks,
    };
    serde_json::to_string_pretty(&r).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// A terminal table: one line per check.
pub fn summary_table(checks: &[Check]) -> String {
    let w = checks.iter().map(|c| c.id.len()).max().unwrap_or(10);
    let mut out = String::new();
    for c in checks {
        out.push_str(&format!(
            "{} {:<w$}  error {:>11} ≤ {:<10} {}\n",
            if c.passed { "pass" } else { "FAIL" },
            c.id,
            number(c.error),
            number(c.tolerance),
            c.what
        ));
    }
    let passed = checks.iter().filter(|c| c.passed).count();
    out.push_str(&format!("{passed} passed, {} failed\n", checks.len() - passed));
    out
}
