//! Every species' own panels: the kinds of figures 3b/3c (buckling frequency with the logistic
//! curve), 3e/3f (v₀ against L with Lc(v₀)), 3d (the critical-length box) and 4c/4d (profile-fit
//! force and friction against L), drawn for one species each.
//!
//! A lab that adds a species by data only gets its figures here: the steps fan out
//! `per: species` and carry the label `species-{species}`, so `buckle run species-<id>` draws
//! that species' panels and computes only what they need. The report gives each species a
//! section `id="species-<id>"`; the paper's own panel ids stay as they are.

use serde::{Deserialize, Serialize};

use super::fig3::{buckling_frequency, critical_length_box, velocity_length};
use super::fig4::forces_vs_length;
use super::panel::{PanelOutput, Sp, fig, panel_reads, species};
use crate::dataset::load::BUCKLING_FILE;
use crate::error::Result;
use crate::figures::charts::{Axis, BoxPlot, box_plot};
use crate::figures::style::Size;
use crate::steps::buckling::BucklingLogistic;
use crate::steps::data;
use crate::workflow::{StepContext, StepKind, StepOutput};

/// Which of a species' panels a step draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeciesPanelKind {
    /// As figure 3b/3c; needs `logistic`.
    BucklingFrequency,
    /// As figure 3e/3f; needs `velocity_logistic`, reads buckling.csv.
    VelocityLength,
    /// As figure 3d, one box; needs `logistic`.
    CriticalLength,
    /// As figure 4c/4d; needs `profile_fits`, `logistic`, `active_force`, `velocity_logistic`.
    /// Skipped (no SVG, a note) for a species without contours.
    ProfileFits,
}

impl SpeciesPanelKind {
    /// The part of the panel's HTML id after `species-<id>-`, and its title.
    fn slug_and_title(self) -> (&'static str, &'static str) {
        match self {
            Self::BucklingFrequency => ("buckling-frequency", "Buckling frequency"),
            Self::VelocityLength => ("velocity-length", "Velocity vs length"),
            Self::CriticalLength => ("critical-length", "Critical length"),
            Self::ProfileFits => ("profile-fits", "Profile fits: f and η vs length"),
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeciesPanelParams {
    pub panel: SpeciesPanelKind,
}

/// The figure (report section) of species `id`: `species-<id>`.
pub fn figure_of(id: &str) -> String {
    format!("species-{id}")
}

pub struct SpeciesPanel;

impl StepKind for SpeciesPanel {
    type Params = SpeciesPanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "species_panel";
    const VERSION: u32 = 1;

    fn reads(p: &SpeciesPanelParams, species: Option<&str>) -> Vec<String> {
        match (p.panel, species) {
            (SpeciesPanelKind::VelocityLength, Some(s)) => {
                panel_reads([data::species_file(s, BUCKLING_FILE)])
            }
            _ => panel_reads([]),
        }
    }

    fn run(p: &SpeciesPanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        let sp = species(ctx, ctx.species()?)?;
        let drawn = match p.panel {
            SpeciesPanelKind::BucklingFrequency => Some(buckling_frequency(ctx, &sp)?),
            SpeciesPanelKind::VelocityLength => Some(velocity_length(ctx, &sp)?),
            SpeciesPanelKind::CriticalLength => Some(critical_length(ctx, &sp)?),
            SpeciesPanelKind::ProfileFits => forces_vs_length(
                ctx,
                &sp,
                " Red: this species' characteristic event (closest to its median f).",
            )?,
        };
        let (slug, title) = p.panel.slug_and_title();
        let out = |caption: String, svg: String| PanelOutput {
            id: format!("{}-{slug}", figure_of(&sp.id)),
            figure: figure_of(&sp.id),
            title: title.to_string(),
            caption,
            svg,
        };
        Ok(match drawn {
            Some((caption, svg)) => StepOutput::new(out(caption, svg)),
            None => {
                let reason = format!(
                    "{} has no profile fits (no contours.csv and no frames)",
                    sp.short
                );
                StepOutput::new(out(reason.clone(), String::new()))
                    .note(format!("panel {title} of {} skipped: {reason}", sp.short))
            }
        })
    }
}

/// The quantiles of one species' critical-length distribution, as one box of figure 3d.
fn critical_length(ctx: &StepContext, sp: &Sp) -> Result<(String, String)> {
    let o = ctx.input::<BucklingLogistic>(&format!("logistic/{}", sp.id))?;
    let s = o.analysis.fit.critical_length_um;
    let spec = BoxPlot {
        size: Size::PANEL,
        y: Axis::new("Critical length Lc", "µm"),
        groups: vec![critical_length_box(sp.clone(), &o)],
        annotation: None,
    };
    Ok((
        format!(
            "Quantiles of the critical length distribution of {} from the logistic regression \
             p(L): median Lc = {:.0} µm, quartiles {:.0}–{:.0} µm (box), 5th and 95th \
             percentile {:.0}–{:.0} µm (whiskers); N = {} events.",
            sp.short, s.median, s.q25, s.q75, s.q05, s.q95, s.n_events
        ),
        box_plot(&spec).map_err(fig)?,
    ))
}
