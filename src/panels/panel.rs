//! What every panel step shares: its parameters, its output (the SVG with caption), species
//! names and colours, and the conversion of figure errors into step errors.

use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};

use crate::dataset::manifest::MANIFEST_FILE;
use crate::error::{Error, Result};
use crate::figures::FigureError;
use crate::figures::style;
use crate::steps::data;
use crate::workflow::{StepContext, StepOutput};

/// A panel step's output: the standalone SVG and the caption the report shows under it. An
/// empty `svg` means the panel was skipped for lack of data (the caption says why): the report
/// leaves it out and lists it among the notes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PanelOutput {
    /// `fig3b`: the HTML element id and the step id.
    pub id: String,
    /// `fig3`: the paper figure the panel belongs to.
    pub figure: String,
    /// `3b`.
    pub title: String,
    pub caption: String,
    pub svg: String,
}

/// Parameters of every panel kind: which panel (`3b`, `S1a`) and, where the panel shows given
/// species, their ids (manifest ids) in display order.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelParams {
    pub panel: String,
    #[serde(default)]
    pub species: Vec<String>,
}

impl PanelParams {
    /// At most 64 species, none twice (each must also be in the manifest, checked when the
    /// panel runs).
    pub fn check(&self) -> std::result::Result<(), String> {
        crate::workflow::kind::bounded("species (its length)", self.species.len(), 0..=64)?;
        for (i, s) in self.species.iter().enumerate() {
            if self.species[..i].contains(s) {
                return Err(format!("species lists '{s}' twice"));
            }
        }
        Ok(())
    }

    /// The one species this panel shows.
    pub fn one_species(&self) -> Result<&str> {
        match self.species.as_slice() {
            [s] => Ok(s),
            _ => Err(Error::input(format!(
                "panel {}: params.species must name exactly one species",
                self.panel
            ))),
        }
    }
}

/// A figure-toolkit refusal (a NaN, an empty panel) as a failed step.
pub fn fig(e: FigureError) -> Error {
    Error::failed(format!("figure: {e}"))
}

/// A species as panels show it.
#[derive(Debug, Clone)]
pub struct Sp {
    pub id: String,
    /// "O. lutea"
    pub short: String,
    pub colour: RGBColor,
}

/// "Oscillatoria lutea" → "O. lutea".
pub fn short_name(name: &str) -> String {
    let mut w = name.split_whitespace();
    match (w.next(), w.next()) {
        (Some(g), Some(s)) => {
            let rest: Vec<&str> = w.collect();
            let mut out = format!("{}. {s}", g.chars().next().unwrap_or('?'));
            for r in rest {
                out.push(' ');
                out.push_str(r);
            }
            out
        }
        _ => name.to_string(),
    }
}

/// What every panel reads: the manifest (species names and the data's source), plus `files`.
pub fn panel_reads(files: impl IntoIterator<Item = String>) -> Vec<String> {
    std::iter::once(MANIFEST_FILE.to_string())
        .chain(files)
        .collect()
}

/// Name and fixed colour of species `id` from the manifest.
pub fn species(ctx: &StepContext, id: &str) -> Result<Sp> {
    let mut extra = 0;
    for s in &data::manifest(ctx)?.species {
        let paper = matches!(s.id.as_str(), "oscillatoria_lutea" | "kamptonema_animale");
        if s.id == id {
            return Ok(Sp {
                id: id.to_string(),
                short: short_name(&s.name),
                colour: style::species_colour(id, extra),
            });
        }
        if !paper {
            extra += 1;
        }
    }
    Err(Error::input(format!(
        "{}: species '{id}' is not in the manifest",
        ctx.instance
    )))
}

/// The panel's output with id `fig<panel>`.
pub fn output(
    p: &PanelParams,
    figure: &str,
    caption: impl Into<String>,
    svg: String,
) -> Result<StepOutput<PanelOutput>> {
    Ok(StepOutput::new(PanelOutput {
        id: format!("fig{}", p.panel),
        figure: figure.to_string(),
        title: p.panel.clone(),
        caption: caption.into(),
        svg,
    }))
}

/// `[(x0, y0), (x1, y1)]` as slope and intercept.
pub fn line_of(l: &[(f64, f64); 2]) -> crate::figures::charts::LinearFit {
    let slope = (l[1].1 - l[0].1) / (l[1].0 - l[0].0);
    crate::figures::charts::LinearFit {
        slope,
        intercept: l[0].1 - slope * l[0].0,
    }
}

/// Unknown panel letter for a figure kind.
pub fn unknown(p: &PanelParams, kind: &str) -> Error {
    Error::input(format!("{kind}: no panel '{}'", p.panel))
}

/// Whether the run's data are the synthetic stand-in.
pub fn synthetic(ctx: &StepContext) -> Result<bool> {
    Ok(data::manifest(ctx)?.source.kind == crate::dataset::manifest::SourceKind::Synthetic)
}

/// A panel left out for lack of data (a species without contours.csv, say): no SVG, the
/// reason in the caption and in the step's notes.
pub fn skipped(
    p: &PanelParams,
    figure: &str,
    reason: impl Into<String>,
) -> Result<StepOutput<PanelOutput>> {
    let reason = reason.into();
    Ok(output(p, figure, reason.clone(), String::new())?
        .note(format!("panel fig{} skipped: {reason}", p.panel)))
}
