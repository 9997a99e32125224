//! The report's figure sections, from the panel steps' artifacts of the run: the paper's
//! figures in the paper's order, then one section per species with its own panels.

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
    let mut placeholders = std::collections::BTreeSet::new();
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
    // A paper panel the workflow declares but no run has computed yet keeps its place, as a
    // placeholder that says how to make it.
    for (order, inst) in view.engine.graph.instances.iter().enumerate() {
        let step = &view.engine.spec.steps[inst.step];
        if inst.species.is_some()
            || !KINDS.contains(&step.kind.as_str())
            || view.outcome.artifacts.contains_key(&inst.id)
        {
            continue;
        }
        if let Some((fid, _)) = FIGURES.iter().find(|(f, _)| paper_panel_of(&inst.id, f)) {
            panels.push((order, placeholder(&inst.id, fid), inst.id.clone()));
            placeholders.insert(inst.id.clone());
        }
    }
    panels.sort_by_key(|(o, _, _)| *o);
    let mut out = Vec::new();
    // the panels of figure `fid`, in workflow order
    let of_figure = |fid: &str| -> Vec<Panel> {
        panels
            .iter()
            .filter(|(_, p, _)| p.figure == fid)
            .map(|(_, p, id)| panel(view, p, id, placeholders.contains(id)))
            .collect()
    };
    for (fid, title) in FIGURES {
        let list = of_figure(fid);
        if !list.is_empty() {
            out.push(Section {
                id: fid.to_string(),
                title: title.to_string(),
                panels: list,
            });
        }
    }
    // every species' own panels, in manifest order, after the paper's figures
    let manifest_species = crate::steps::data::dataset_of(view.engine)
        .map(|d| d.manifest.species.clone())
        .unwrap_or_default();
    for sp in &manifest_species {
        let fid = crate::panels::species::figure_of(&sp.id);
        let list = of_figure(&fid);
        if !list.is_empty() {
            let strain = sp
                .strain
                .as_deref()
                .map(|s| format!(" ({s})"))
                .unwrap_or_default();
            out.push(Section {
                id: fid,
                title: format!("{}{strain} — this species' own panels", sp.name),
                panels: list,
            });
        }
    }
    for (_, p, id) in &panels {
        let species_figure = manifest_species
            .iter()
            .any(|sp| crate::panels::species::figure_of(&sp.id) == p.figure);
        if !species_figure && !FIGURES.iter().any(|(f, _)| *f == p.figure) {
            notes.push(format!(
                "panel {id}: unknown figure '{}'; not shown",
                p.figure
            ));
        }
    }
    out
}

/// A panel artifact as the report shows it, with the provenance of instance `id`.
fn panel(view: &RunView, p: &PanelOutput, id: &str, placeholder: bool) -> Panel {
    Panel {
        id: p.id.clone(),
        title: p.title.clone(),
        caption: p.caption.clone(),
        svg: p.svg.clone(),
        provenance: super::provenance::of(view.engine, view.outcome, id),
        placeholder,
    }
}

/// Whether step id `id` is a panel of paper figure `fid` (`fig3b` of `fig3`, `figS6a` of `figS6`).
pub fn paper_panel_of(id: &str, fid: &str) -> bool {
    id.strip_prefix(fid)
        .is_some_and(|rest| rest.chars().all(|c| c.is_ascii_lowercase()))
}

/// The placeholder of a declared panel that has never been computed: a grey box with the
/// command that draws it, in place of the figure.
fn placeholder(id: &str, figure: &str) -> PanelOutput {
    let command = format!("buckle run {id}");
    PanelOutput {
        id: id.to_string(),
        figure: figure.to_string(),
        title: id.strip_prefix("fig").unwrap_or(id).to_string(),
        caption: format!(
            "Not computed yet: `{command}` draws this panel (and only what it needs)."
        ),
        svg: format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"520\" height=\"120\" \
             viewBox=\"0 0 520 120\"><rect x=\"1\" y=\"1\" width=\"518\" height=\"118\" \
             fill=\"#f2f2f2\" stroke=\"#999999\" stroke-dasharray=\"6 4\"/><text x=\"260\" \
             y=\"55\" text-anchor=\"middle\" font-family=\"sans-serif\" font-size=\"15\" \
             fill=\"#555555\">not computed yet</text><text x=\"260\" y=\"82\" \
             text-anchor=\"middle\" font-family=\"monospace\" font-size=\"14\" \
             fill=\"#333333\">{command}</text></svg>"
        ),
    }
}
