//! Figure S3: active force f and friction η from the profile fits vs the velocity before
//! contact.

use super::panel::{PanelOutput, PanelParams, fig, output, panel_reads, skipped, species, unknown};
use crate::error::Result;
use crate::figures::charts::{Axis, FitSeries, ScatterFit, Series, scatter_with_fit};
use crate::figures::style::Size;
use crate::steps::profile_fits::ProfileFits;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct FigS3Panel;

impl StepKind for FigS3Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "figs3_panel";
    const VERSION: u32 = 6;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(_: &PanelParams, _: Option<&str>) -> Vec<String> {
        panel_reads([])
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        let (y, what): (Axis, &str) = match p.panel.as_str() {
            "S3a" => (Axis::new("Active force f", "nN/µm"), "Active force f"),
            "S3b" => (
                Axis::new("Friction coefficient η", "nN s/µm²"),
                "Friction η",
            ),
            _ => return Err(unknown(p, Self::NAME)),
        };
        let mut series = Vec::new();
        for (id, o) in ctx.inputs::<ProfileFits>("profile_fits")? {
            if o.fits.is_empty() {
                continue;
            }
            let sp = species(ctx, &id)?;
            series.push(FitSeries {
                series: Series {
                    label: sp.short,
                    colour: sp.colour,
                    points: o
                        .fits
                        .iter()
                        .map(|f| {
                            (
                                f.velocity_um_s,
                                if p.panel == "S3a" {
                                    f.fit.active_force_nN_per_um
                                } else {
                                    f.fit.friction_nNs_per_um2
                                },
                            )
                        })
                        .collect(),
                },
                fit: None,
            });
        }
        if series.is_empty() {
            return skipped(p, "figS3", "no species has profile fits");
        }
        let spec = ScatterFit {
            size: Size::PANEL,
            x: Axis::new("Velocity v₀", "µm/s"),
            y,
            series,
            note: None,
        };
        output(
            p,
            "figS3",
            format!(
                "{what} from the profile fits vs the velocity v₀ measured immediately before \
                 hitting the obstacle, one point per event. The paper finds no correlation with \
                 the velocity."
            ),
            scatter_with_fit(&spec).map_err(fig)?,
        )
    }
}
