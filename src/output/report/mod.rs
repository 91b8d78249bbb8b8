//! A run's results as the user reads them (issue 19, the results layer): the printed text, the
//! files (CSV, SVG, VTU, Markdown) and `summary.json`, made from `analysis::results` and nothing
//! else, so what the files say is exactly what the analyses computed.

mod beam;
mod eurocode;
mod ground;
mod modes;
mod passage;

use std::fmt::Write as _;

use crate::analysis::results::{CaseResults, Entry};

/// Everything a run writes: files (name in the output folder, contents), the printed text and
/// the entries of `summary.json` (one per analysis label).
#[derive(Clone, Debug, Default)]
pub struct RunOutput {
    pub files: Vec<(String, Vec<u8>)>,
    pub text: String,
    pub summary: serde_json::Map<String, serde_json::Value>,
}

impl RunOutput {
    fn file(&mut self, name: impl Into<String>, contents: impl Into<Vec<u8>>) {
        self.files.push((name.into(), contents.into()));
    }
}

/// The text, files and `summary.json` of a run's results.
pub fn render(results: &CaseResults) -> RunOutput {
    let mut out = RunOutput::default();
    if results.analyses() == 0 {
        let _ = writeln!(out.text, "nothing to run: the case declares no analysis");
    }
    for entry in &results.entries {
        match entry {
            Entry::Note(line) => {
                let _ = writeln!(out.text, "{line}");
            }
            Entry::Modes(r) => modes::modes(r, &mut out),
            Entry::Receptance(r) => modes::receptance(r, &mut out),
            Entry::Passage(r) => passage::passage(r, &mut out),
            Entry::Sweep(r) => passage::sweep(r, &mut out),
            Entry::Eurocode(r) => eurocode::eurocode(r, &mut out),
            Entry::BeamModes(r) => beam::modes(r, &mut out),
            Entry::BeamPassage(r) => beam::passage(r, &mut out),
            Entry::Ground(r) => ground::ground(r, &mut out),
        }
    }
    let summary = serde_json::Value::Object(out.summary.clone());
    out.file(
        "summary.json",
        serde_json::to_string_pretty(&summary).unwrap_or_default() + "\n",
    );
    out
}
