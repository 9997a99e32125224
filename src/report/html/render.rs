//! Validation of a [`ReportInput`] and its rendering to one HTML document.

use std::collections::BTreeSet;

use minijinja::value::Serde;
use minijinja::{Environment, UndefinedBehavior};
use serde::Serialize;
use thiserror::Error;

use super::format;
use super::model::{NumberRow, Panel, ReportHeader, ReportInput, RunRow, StepState, Value};
use crate::figures::check::check_svg;

/// Why a report could not be produced.
#[derive(Debug, Error)]
pub enum ReportError {
    #[error(
        "panel id {0:?} is not a valid HTML id (letters, digits, '-', '_', starting with a letter)"
    )]
    BadId(String),
    #[error("id {0:?} is used twice in the report")]
    DuplicateId(String),
    #[error("panel {id}: its SVG is malformed: {reason}")]
    BadSvg { id: String, reason: String },
    #[error("numbers table, row {quantity:?}: {column} is not finite")]
    NonFiniteNumber {
        quantity: String,
        column: &'static str,
    },
    #[error(
        "run summary, step {step:?}: wall time {wall_time_s} s is not a finite non-negative number"
    )]
    BadWallTime { step: String, wall_time_s: f64 },
    #[error("template error: {0}")]
    Template(#[from] minijinja::Error),
}

const TEMPLATE: &str = include_str!("templates/index.html");

#[derive(Serialize)]
struct NumberView<'a> {
    quantity: &'a str,
    unit: &'a str,
    paper: String,
    reproduced: String,
    truth: String,
    provenance_step: &'a str,
    verdict: &'a str,
}

#[derive(Serialize)]
struct RunView<'a> {
    step: &'a str,
    state: &'static str,
    wall_time: String,
    peak_memory: String,
}

/// A panel as the template sees it: `wide` panels (wider than a grid cell) span a full row so
/// their text is not scaled down.
#[derive(Serialize)]
struct PanelView<'a> {
    #[serde(flatten)]
    panel: &'a Panel,
    wide: bool,
}

#[derive(Serialize)]
struct SectionView<'a> {
    anchor: String,
    title: &'a str,
    panels: Vec<PanelView<'a>>,
}

/// Width of a grid cell in the template's CSS (`minmax(520px, 1fr)`), plus some slack.
const CELL_PX: u32 = 600;

fn svg_width_px(svg: &str) -> Option<u32> {
    let start = svg.find("<svg")?;
    let tag = &svg[start..start + svg[start..].find('>')?];
    let w = tag.split("width=\"").nth(1)?;
    w[..w.find('"')?].parse().ok()
}

fn panel_view(panel: &Panel) -> PanelView<'_> {
    PanelView {
        panel,
        wide: svg_width_px(&panel.svg).is_some_and(|w| w > CELL_PX),
    }
}

#[derive(Serialize)]
struct Totals {
    panels: usize,
    fresh: usize,
    ran: usize,
    wall_time: String,
}

#[derive(Serialize)]
struct View<'a> {
    header: &'a ReportHeader,
    sections: Vec<SectionView<'a>>,
    numbers: Vec<NumberView<'a>>,
    accuracy: Vec<PanelView<'a>>,
    run_summary: Vec<RunView<'a>>,
    notes: &'a [String],
    totals: Totals,
}

fn valid_id(id: &str) -> bool {
    let mut chars = id.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

fn check_ids_and_svgs(input: &ReportInput) -> Result<(), ReportError> {
    let mut seen = BTreeSet::new();
    let mut claim = |id: &str| -> Result<(), ReportError> {
        if !valid_id(id) {
            return Err(ReportError::BadId(id.to_string()));
        }
        if !seen.insert(id.to_string()) {
            return Err(ReportError::DuplicateId(id.to_string()));
        }
        Ok(())
    };
    // sections live in their own namespace ("sec-figS2"), so a one-panel figure can have the
    // panel id "figS2"
    for s in &input.sections {
        if !valid_id(&s.id) {
            return Err(ReportError::BadId(s.id.clone()));
        }
        claim(&anchor(&s.id))?;
    }
    let panels = input
        .sections
        .iter()
        .flat_map(|s| &s.panels)
        .chain(&input.accuracy);
    for p in panels {
        claim(&p.id)?;
        check_svg(&p.svg).map_err(|reason| ReportError::BadSvg {
            id: p.id.clone(),
            reason,
        })?;
    }
    Ok(())
}

fn number_view(row: &NumberRow) -> Result<NumberView<'_>, ReportError> {
    let cell = |v: &Option<Value>, column: &'static str| -> Result<String, ReportError> {
        match v {
            None => Ok("—".to_string()),
            Some(v) => format::value(v).ok_or_else(|| ReportError::NonFiniteNumber {
                quantity: row.quantity.clone(),
                column,
            }),
        }
    };
    Ok(NumberView {
        quantity: &row.quantity,
        unit: &row.unit,
        paper: cell(&row.paper, "paper value")?,
        reproduced: cell(&row.reproduced, "reproduced value")?,
        truth: cell(&row.synthetic_truth, "synthetic truth")?,
        provenance_step: &row.provenance_step,
        verdict: row.verdict.as_deref().unwrap_or("—"),
    })
}

fn run_view(row: &RunRow) -> Result<RunView<'_>, ReportError> {
    let wall_time = format::duration(row.wall_time_s).ok_or_else(|| ReportError::BadWallTime {
        step: row.step.clone(),
        wall_time_s: row.wall_time_s,
    })?;
    Ok(RunView {
        step: &row.step,
        state: match row.state {
            StepState::Fresh => "fresh",
            StepState::Ran => "ran",
        },
        wall_time,
        peak_memory: row
            .peak_memory_bytes
            .map_or_else(|| "—".to_string(), format::memory),
    })
}

/// The HTML id of section `id`: paper figures live in their own namespace (`sec-figS2`, since a
/// one-panel figure's panel is `figS2`); a species section is `species-<id>` itself, the link
/// a lab shares for its species (its panels are `species-<id>-<panel>`, never equal to it).
fn anchor(id: &str) -> String {
    if id.starts_with("species-") {
        id.to_string()
    } else {
        format!("sec-{id}")
    }
}

/// Renders the report. The output depends only on `input` (the run date is part of it), so
/// equal inputs give byte-identical HTML.
pub fn render_report(input: &ReportInput) -> Result<String, ReportError> {
    check_ids_and_svgs(input)?;
    let numbers = input
        .numbers
        .iter()
        .map(number_view)
        .collect::<Result<Vec<_>, _>>()?;
    let run_summary = input
        .run_summary
        .iter()
        .map(run_view)
        .collect::<Result<Vec<_>, _>>()?;
    let total = input.header.elapsed_s;
    let totals = Totals {
        // drawn panels: a placeholder is a promise, not a panel
        panels: input
            .sections
            .iter()
            .flat_map(|s| &s.panels)
            .filter(|p| !p.placeholder)
            .count(),
        fresh: input
            .run_summary
            .iter()
            .filter(|r| r.state == StepState::Fresh)
            .count(),
        ran: input
            .run_summary
            .iter()
            .filter(|r| r.state == StepState::Ran)
            .count(),
        wall_time: format::duration(total).unwrap_or_else(|| "—".to_string()),
    };
    let view = View {
        header: &input.header,
        sections: input
            .sections
            .iter()
            .map(|s| SectionView {
                anchor: anchor(&s.id),
                title: &s.title,
                panels: s.panels.iter().map(panel_view).collect(),
            })
            .collect(),
        numbers,
        accuracy: input.accuracy.iter().map(panel_view).collect(),
        run_summary,
        notes: &input.notes,
        totals,
    };
    let mut env = Environment::new();
    // a typo in the template must fail loudly, not render as an empty string
    env.set_undefined_behavior(UndefinedBehavior::Strict);
    // the ".html" name turns on minijinja's HTML auto-escaping
    env.add_template("index.html", TEMPLATE)?;
    let html = env.get_template("index.html")?.render(Serde(&view))?;
    Ok(html)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::html::model::{DataSource, Provenance, Section};

    const SVG: &str = r#"<svg width="10" height="10" xmlns="http://www.w3.org/2000/svg"><rect width="10" height="10"/></svg>"#;

    fn panel(id: &str, caption: &str) -> Panel {
        Panel {
            id: id.into(),
            title: format!("Panel {id}"),
            caption: caption.into(),
            svg: SVG.into(),
            provenance: Provenance {
                instance: id.to_string(),
                steps: vec!["bending_fit/oscillatoria_lutea".into()],
                parameter_hash: "blake3:abcd".into(),
                data_files: vec!["data/oscillatoria_lutea/bending.csv".into()],
            },
            placeholder: false,
        }
    }

    fn input() -> ReportInput {
        ReportInput {
            header: ReportHeader {
                title: "Self-buckling".into(),
                source: DataSource::Synthetic {
                    stands_in_for: "doi:10.17617/3.QYENUE".into(),
                    generator: "data/synthetic.yaml".into(),
                    seed: 1,
                },
                run_date: "2026-12-14".into(),
                code_version: "0.1.0 (abc123)".into(),
                source_fingerprint: "blake3:0123".into(),
                dataset_hash: "sha256:ffee".into(),
                overrides: vec!["logistic.bootstrap = 137".into()],
                elapsed_s: 1.5,
            },
            sections: vec![
                Section {
                    id: "fig2".into(),
                    title: "Figure 2".into(),
                    panels: vec![panel("fig2a", "force"), panel("fig2b", "box")],
                },
                Section {
                    id: "figS6".into(),
                    title: "Figure S6".into(),
                    panels: vec![panel("figS6a", "traj")],
                },
            ],
            numbers: vec![NumberRow {
                quantity: "Γc".into(),
                unit: "".into(),
                paper: Some(Value::exact(30.5722)),
                reproduced: Some(Value::exact(30.57218)),
                synthetic_truth: None,
                provenance_step: "theory".into(),
                verdict: None,
            }],
            accuracy: vec![panel("acc-kirchhoff", "error vs time")],
            run_summary: vec![RunRow {
                step: "theory".into(),
                state: StepState::Ran,
                wall_time_s: 0.25,
                peak_memory_bytes: Some(2 << 20),
            }],
            notes: vec!["species x has no contours.csv: profile fits skipped".into()],
        }
    }

    #[test]
    fn every_panel_id_is_an_element_with_caption_and_provenance() {
        let html = render_report(&input()).unwrap();
        // minijinja's HTML escaping writes '/' as an entity; the browser shows '/'
        let shown = html.replace("&#x2f;", "/");
        for id in ["fig2a", "fig2b", "figS6a", "acc-kirchhoff"] {
            assert!(
                html.contains(&format!("<figure id=\"{id}\"")),
                "missing {id}"
            );
        }
        assert!(shown.contains("bending_fit/oscillatoria_lutea"));
        assert!(shown.contains("data/oscillatoria_lutea/bending.csv"));
        assert!(html.contains("blake3:abcd"));
        assert!(html.contains("30.57"));
        assert!(html.contains("profile fits skipped"));
        assert!(html.contains("synthetic"));
        assert!(shown.contains("doi:10.17617/3.QYENUE"));
        assert!(html.contains("250.0 ms"));
        // SVG inserted as markup, not as text
        assert!(html.contains("<svg width=\"10\""));
        // self-contained: nothing is fetched
        for bad in ["http://", "https://", "<script", "<link", "@import"] {
            let n = html.matches(bad).count();
            let allowed = if bad == "http://" {
                html.matches("http://www.w3.org/2000/svg").count()
            } else {
                0
            };
            assert_eq!(n, allowed, "report references {bad}");
        }
        assert_eq!(
            html,
            render_report(&input()).unwrap(),
            "rendering is deterministic"
        );
    }

    #[test]
    fn wide_panels_span_the_row() {
        assert_eq!(svg_width_px(r#"<svg width="820" height="3">"#), Some(820));
        assert_eq!(svg_width_px("<svg>"), None);
        let mut inp = input();
        inp.sections[0].panels[0].svg = r#"<svg width="820" height="10"></svg>"#.into();
        let html = render_report(&inp).unwrap();
        assert_eq!(html.matches("class=\"wide\"").count(), 1);
    }

    #[test]
    fn data_text_is_escaped() {
        let mut inp = input();
        inp.sections[0].panels[0].caption = "species <script>alert(1)</script>".into();
        inp.numbers[0].quantity = "B of <script>".into();
        inp.notes.push("<script>".into());
        inp.run_summary[0].step = "logistic/<script>".into();
        let html = render_report(&inp).unwrap();
        assert!(!html.contains("<script"), "unescaped data");
        assert!(html.contains("&lt;script&gt;"));
    }

    #[test]
    fn bad_inputs_are_refused() {
        let mut inp = input();
        inp.sections[1].panels[0].id = "fig2a".into();
        assert!(matches!(
            render_report(&inp),
            Err(ReportError::DuplicateId(_))
        ));
        let mut inp = input();
        inp.sections[0].panels[0].id = "fig 2a\"".into();
        assert!(matches!(render_report(&inp), Err(ReportError::BadId(_))));
        let mut inp = input();
        inp.sections[0].panels[0].svg = "<svg><g></svg>".into();
        assert!(matches!(
            render_report(&inp),
            Err(ReportError::BadSvg { .. })
        ));
        let mut inp = input();
        inp.numbers[0].reproduced = Some(Value::exact(f64::NAN));
        assert!(matches!(
            render_report(&inp),
            Err(ReportError::NonFiniteNumber { .. })
        ));
        let mut inp = input();
        inp.run_summary[0].wall_time_s = f64::INFINITY;
        assert!(matches!(
            render_report(&inp),
            Err(ReportError::BadWallTime { .. })
        ));
    }
}
