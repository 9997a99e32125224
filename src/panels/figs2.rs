//! Figure S2: a collection of buckling events, rendered from the Kirchhoff simulation: one row
//! per species, four filaments below Lc (straight) and six above (buckled).

use super::panel::{PanelOutput, PanelParams, fig, output, panel_reads, species, unknown};
use super::sim;
use crate::error::Result;
use crate::figures::micrograph::micrograph_grid;
use crate::figures::style::Size;
use crate::steps::buckling::BucklingLogistic;
use crate::steps::kirchhoff;
use crate::steps::theory::CriticalActivity;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct FigS2Panel;

/// L/Lc of the ten filaments of a row.
const RATIOS: [f64; 10] = [0.5, 0.65, 0.8, 0.92, 1.15, 1.3, 1.5, 1.8, 2.2, 2.8];

impl StepKind for FigS2Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "figs2_panel";
    const VERSION: u32 = 6;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(_: &PanelParams, _: Option<&str>) -> Vec<String> {
        panel_reads([])
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        if p.panel != "S2" {
            return Err(unknown(p, Self::NAME));
        }
        let lib = kirchhoff::library(ctx)?;
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        let size = Size {
            width_px: 110,
            height_px: 110,
        };
        let mut frames = Vec::new();
        let mut names = Vec::new();
        for (id, o) in ctx.inputs::<BucklingLogistic>("logistic")? {
            names.push(species(ctx, &id)?.short);
            let fit = o.analysis.fit;
            let lc = fit.critical_length_um.median;
            for r in RATIOS {
                // one snapshot per filament, when the head has turned by 40° (if it buckles)
                let f = sim::collision_frames(
                    &lib,
                    gc,
                    lc,
                    r * lc,
                    fit.mean_velocity_um_s,
                    size,
                    &[40.0],
                    10.0,
                )?;
                let mut last = f.into_iter().next_back().ok_or_else(|| {
                    crate::error::Error::failed("figS2: the collision rendered no frame")
                })?;
                last.time_label = Some(format!("{r}·Lc"));
                frames.push(last);
            }
        }
        output(
            p,
            "figS2",
            format!(
                "Collection of collision events, one row per species (top to bottom: {}): left, four filaments \
                 below the critical length (they stay straight); right, six above it (buckled), \
                 each labelled with its L/Lc. Synthetic micrographs rendered from the Kirchhoff \
                 simulation after contact with a 90° V-trap; the paper's different trap shapes \
                 are not reproduced.",
                names.join(", ")
            ),
            micrograph_grid(&frames, RATIOS.len()).map_err(fig)?,
        )
    }
}
