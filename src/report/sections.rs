//! The report's figure sections, from the panel steps' artifacts of the run.

use crate::panels::{KINDS, PanelOutput};
use crate::report::html::{Panel, Section};
use crate::workflow::RunView;

/// Paper figures in the order of the paper, with their titles.
pub const FIGURES: [(&str, &str); 10] = [
    (
        "fig1",
        "Figure 1 — Morphology of gliding filamentous cyanobacteria, bending and buckling tests",
    ),
    ("fig2", "Figure 2 — Single-filament bending measurements"),
    (
        "fig3",
        "Figure 3 — Self-buckling experiments and statistics",
    ),
    (
        "fig4",
        "Figure 4 — Kirchhoff theory compared to experimental contours",
    ),
    (
        "figS1",
        "Figure S1 — Details of the three-point bending tests",
    ),
    ("figS2", "Figure S2 — Collection of buckling events"),
    (
        "figS3",
        "Figure S3 — Active force and friction vs filament velocity",
    ),
    (
        "figS4",
        "Figure S4 — Length distributions and buckling probability",
    ),
    (
        "figS5",
        "Figure S5 — Numerical results of the non-linear Kirchhoff theory",
    ),
    (
        "figS6",
        "Figure S6 — Simulations of self-buckling active bead chains",
    ),
];

/// One section per paper figure that has at least one panel in this run; panels in workflow
/// order. Undecodable panel artifacts are reported as notes.
pub fn sections(view: &RunView, notes: &mut Vec<String>) -> Vec<Section> {
    let mut panels: Vec<(usize, PanelOutput, String)> = Vec::new();
    for (id, a) in &view.outcome.artifacts {
        if !KINDS.contains(&a.kind.as_str()) {
            continue;
        }
        match serde_json::from_value::<PanelOutput>(a.record.clone()) {
            // an empty SVG is a panel skipped for lack of data: its note says why
            Ok(p) if p.svg.is_empty() => {}
            Ok(p) => {
                let order = view
                    .engine
                    .graph
                    .index
                    .get(id)
                    .copied()
                    .unwrap_or(usize::MAX);
                panels.push((order, p, id.clone()));
            }
            Err(e) => notes.push(format!(
                "panel {id}: record does not decode ({e}); not shown"
            )),
        }
    }
    panels.sort_by_key(|(o, _, _)| *o);
    let mut out = Vec::new();
    for (fid, title) in FIGURES {
        let list: Vec<Panel> = panels
            .iter()
            .filter(|(_, p, _)| p.figure == fid)
            .map(|(_, p, id)| Panel {
                id: p.id.clone(),
                title: p.title.clone(),
                caption: p.caption.clone(),
                svg: p.svg.clone(),
                provenance: super::provenance::of(view.engine, view.outcome, id),
            })
            .collect();
        if !list.is_empty() {
            out.push(Section {
                id: fid.to_string(),
                title: title.to_string(),
                panels: list,
            });
        }
    }
    for (_, p, id) in &panels {
        if !FIGURES.iter().any(|(f, _)| *f == p.figure) {
            notes.push(format!(
                "panel {id}: unknown figure '{}'; not shown",
                p.figure
            ));
        }
    }
    out
}
