//! Figure S4: length distributions per species with the logistic buckling probability p(L).

use super::panel::{PanelOutput, PanelParams, fig, output, panel_reads, skipped, species, unknown};
use crate::dataset::load::LENGTHS_FILE;
use crate::error::Result;
use crate::figures::charts::{Axis, Histogram, HistogramWithCurve, Series, histogram_with_curve};
use crate::figures::style::Size;
use crate::steps::buckling::BucklingLogistic;
use crate::steps::data;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct FigS4Panel;

const BIN_UM: f64 = 25.0;

impl StepKind for FigS4Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "figs4_panel";
    const VERSION: u32 = 6;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(p: &PanelParams, _: Option<&str>) -> Vec<String> {
        panel_reads(
            p.species
                .iter()
                .map(|s| data::species_file(s, LENGTHS_FILE)),
        )
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        if p.panel != "S4" {
            return Err(unknown(p, Self::NAME));
        }
        let logistic = ctx.inputs::<BucklingLogistic>("logistic")?;
        let (mut histograms, mut curves, mut notes) = (Vec::new(), Vec::new(), Vec::new());
        for id in &p.species {
            let sp = species(ctx, id)?;
            let rows = data::lengths(ctx, id)?;
            let Some(rows) = rows else {
                notes.push(format!("figure S4: {id} has no {LENGTHS_FILE}; skipped"));
                continue;
            };
            let max = rows.iter().map(|r| r.length_um).fold(0.0, f64::max);
            let nb = (max / BIN_UM).floor() as usize + 1;
            let mut counts = vec![0usize; nb];
            for r in rows {
                counts[((r.length_um / BIN_UM).floor() as usize).min(nb - 1)] += 1;
            }
            histograms.push(Histogram {
                label: format!("{} (n = {})", sp.short, rows.len()),
                colour: sp.colour,
                bins: counts
                    .iter()
                    .enumerate()
                    .map(|(i, &c)| (i as f64 * BIN_UM, (i + 1) as f64 * BIN_UM, c as f64))
                    .collect(),
            });
            if let Some((_, o)) = logistic.iter().find(|(s, _)| s == id) {
                curves.push(Series {
                    label: format!("p(L), {}", sp.short),
                    colour: sp.colour,
                    points: o.analysis.curve.clone(),
                });
            }
        }
        if histograms.is_empty() {
            return skipped(p, "figS4", format!("no species has {LENGTHS_FILE}"));
        }
        let spec = HistogramWithCurve {
            size: Size::WIDE,
            x: Axis::new("Filament length L", "µm"),
            y: Axis::dimensionless("Number of filaments"),
            y_secondary: Axis::dimensionless("Buckling probability p(L)"),
            histograms,
            curves,
        };
        let mut out = output(
            p,
            "figS4",
            format!(
                "Length distributions (bins of {BIN_UM} µm) of the filament populations, together \
                 with the buckling probability p(L) estimated by the logistic regression (right \
                 axis). In the paper the lengths come from U-Net segmentation of a sub-monolayer \
                 under agar; here from {}.",
                if super::panel::synthetic(ctx)? {
                    "the synthetic stand-in's lengths.csv"
                } else {
                    "lengths.csv"
                }
            ),
            histogram_with_curve(&spec).map_err(fig)?,
        )?;
        for n in notes {
            out = out.note(n);
        }
        Ok(out)
    }
}
