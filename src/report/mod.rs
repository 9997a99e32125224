//! The paper's HTML report, assembled from a finished run: panels with provenance, the numbers
//! table, accuracy-versus-time curves and the run summary.

mod accuracy;
mod code_version;
mod git_state;
pub mod html;
mod numbers;
pub mod paper_values;
mod provenance;
mod sections;

use crate::error::{Error, Result};
use crate::report::html::{
    DataSource, ReportHeader, ReportInput, RunRow, StepState, render_report,
};
use crate::synth::SyntheticTruth;
use crate::workflow::Outcome;
use crate::workflow::RunView;

/// Render reports/index.html.
/// What the report shows of the code beyond the steps' keys: the version, git commit and dirty
/// flag of the project at `root` (the app's stamp, part of the products key).
pub fn stamp(root: &std::path::Path) -> String {
    code_version::describe(Some(root))
}

/// Render reports/index.html, and each drawn panel as `panels/<id>.svg` for its download link.
pub fn render(view: &RunView) -> Result<crate::workflow::Report> {
    let dataset = crate::steps::data::dataset_of(view.engine)?;
    let source = match dataset.manifest.source.kind {
        crate::dataset::manifest::SourceKind::Synthetic => DataSource::Synthetic {
            stands_in_for: dataset
                .manifest
                .source
                .stands_in_for
                .clone()
                .unwrap_or_default(),
            generator: dataset
                .manifest
                .source
                .generator
                .clone()
                .unwrap_or_default(),
            seed: dataset.manifest.source.seed.unwrap_or(0),
        },
        _ => DataSource::Doi {
            doi: dataset
                .manifest
                .source
                .stands_in_for
                .clone()
                .unwrap_or_default(),
        },
    };
    let hashes =
        crate::dataset::data_file_hashes(view.data_dir).map_err(|e| Error::input(e.to_string()))?;
    let joined: String = hashes.iter().map(|(k, v)| format!("{k}={v}\n")).collect();
    let header = ReportHeader {
        title:
            "Quantifying gliding forces of filamentous cyanobacteria by self-buckling — reproduced"
                .into(),
        source,
        run_date: run_date(view.outcome.record.started_unix_s),
        code_version: code_version::describe(view.data_dir.parent()),
        source_fingerprint: format!("blake3:{}", view.outcome.record.source_fingerprint),
        dataset_hash: format!("blake3:{}", blake3::hash(joined.as_bytes()).to_hex()),
        overrides: view
            .outcome
            .record
            .overrides
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect(),
        elapsed_s: view.outcome.record.wall_s,
    };
    let run_summary = view
        .outcome
        .record
        .steps
        .iter()
        .filter(|s| matches!(s.outcome, Outcome::Ran | Outcome::Cached))
        .map(|s| RunRow {
            step: s.id.clone(),
            state: if s.outcome == Outcome::Ran {
                StepState::Ran
            } else {
                StepState::Fresh
            },
            wall_time_s: s.wall_s,
            peak_memory_bytes: (s.outcome == Outcome::Ran).then_some(s.peak_bytes),
        })
        .collect();
    let mut notes: Vec<String> = Vec::new();
    let sections = sections::sections(view, &mut notes);
    for (fid, title) in sections::FIGURES {
        if sections.iter().any(|s| s.id == fid) {
            continue;
        }
        let declared = view
            .engine
            .spec
            .steps
            .iter()
            .any(|s| sections::paper_panel_of(&s.id, fid));
        let name = title.split(" — ").next().unwrap_or(title);
        notes.push(if declared {
            format!("{name}: not part of this run (run without targets for every panel)")
        } else {
            format!("{name}: not drawn — workflow.yaml has no panel step for it")
        });
    }
    let truth: Option<SyntheticTruth> = view
        .outcome
        .artifacts
        .get("truth")
        .and_then(|a| serde_json::from_value::<Option<SyntheticTruth>>(a.record.clone()).ok())
        .flatten();
    let numbers = numbers::rows(view, truth.as_ref())?;
    if !numbers.is_empty() {
        notes.push(
            "Numbers table: ± of a reproduced value is its standard error (bootstrap for Lc, ΔLc \
             and η; from the quartiles and n for B; by the delta method from Lc's for f); the \
             paper's ± as printed, read as the row says (B, η, f: half the inter-quartile range \
             of the population, as data/synthetic.yaml reads it; Lc: the logistic width ΔLc). \
             The verdict compares the paper with the reproduction in units of their combined \
             standard error (the paper's from its ± and n), and the synthetic truth with the \
             reproduction's; for the logistic regressions the truth is what they converge to on \
             the generator, whose critical lengths are not logistic."
                .into(),
        );
    }
    let accuracy = accuracy::panels(view)?;
    for (id, a) in &view.outcome.artifacts {
        for n in &a.notes {
            notes.push(format!("{id}: {n}"));
        }
    }
    let input = ReportInput {
        header,
        sections,
        numbers,
        accuracy,
        run_summary,
        notes,
    };
    let html = render_report(&input).map_err(|e| Error::failed(format!("report: {e}")))?;
    // ids are checked by render_report to be [A-Za-z0-9_-], so each is a plain file name
    let files = input
        .sections
        .iter()
        .flat_map(|s| &s.panels)
        .chain(&input.accuracy)
        .filter(|p| !p.placeholder)
        .map(|p| (format!("panels/{}.svg", p.id), p.svg.clone().into_bytes()))
        .collect();
    Ok(crate::workflow::Report { html, files })
}

/// `YYYY-MM-DD` (UTC) of a Unix time.
fn run_date(unix_s: u64) -> String {
    let (y, m, d) = crate::workflow::record::civil_from_days((unix_s / 86_400) as i64);
    format!("{y:04}-{m:02}-{d:02}")
}

#[cfg(test)]
mod tests {
    use super::run_date;

    #[test]
    fn civil_dates() {
        assert_eq!(run_date(0), "1970-01-01");
        assert_eq!(run_date(951_782_400), "2000-02-29");
        assert_eq!(run_date(1_797_206_400), "2026-12-14");
    }
}
