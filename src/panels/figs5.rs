//! Figure S5: profiles of the full non-linear Kirchhoff theory over time, one panel per Γ.

use super::panel::{PanelOutput, PanelParams, fig, output, panel_reads, unknown};
use super::sim::nearest_entry;
use crate::error::{Error, Result};
use crate::figures::charts::{Axis, Curve, MultiLine, Series, multi_line};
use crate::figures::style::{self, Size};
use crate::steps::kirchhoff;
use crate::steps::theory::CriticalActivity;
use crate::theory::sweep::contour_xy;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct FigS5Panel;

/// Snapshots per panel, as fractions of the time to a head angle of 90°.
const FRACTIONS: [f64; 6] = [0.0, 0.4, 0.6, 0.75, 0.9, 1.0];

impl StepKind for FigS5Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "figs5_panel";
    const VERSION: u32 = 6;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(_: &PanelParams, _: Option<&str>) -> Vec<String> {
        panel_reads([])
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        // Γ/Γc of the panels: just above threshold, and L/Lc = 1.5, 3, 6
        let over = match p.panel.as_str() {
            "S5a" => 1.05,
            "S5b" => 1.5f64.powi(3),
            "S5c" => 27.0,
            "S5d" => 216.0,
            _ => return Err(unknown(p, Self::NAME)),
        };
        let lib = kirchhoff::library(ctx)?;
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        let i = nearest_entry(&lib, over * gc)?;
        let e = &lib.entries[i];
        let t_end = e.times.last().copied().unwrap_or(0.0);
        let mut curves = Vec::new();
        for (k, f) in FRACTIONS.iter().enumerate() {
            let t = f * t_end;
            let prof = lib
                .profile(i, t)
                .map_err(|e| Error::failed(format!("profile library: {e}")))?;
            curves.push(Curve {
                series: Series {
                    label: format!("t = {} t₀", crate::figures::style::significant(t, 3)),
                    colour: style::categorical(k),
                    points: contour_xy(&prof.phi)
                        .into_iter()
                        .map(|[x, y]| (x, -y))
                        .collect(),
                },
                dashed: false,
            });
        }
        let spec = MultiLine {
            size: Size::PANEL,
            x: Axis::new("x / L", "–"),
            y: Axis::new("y / L", "–"),
            curves,
            equal_aspect: true,
        };
        output(
            p,
            "figS5",
            format!(
                "Numerical solution of the full non-linear Kirchhoff equation for Γ = {:.1} \
                 (Γ/Γc = {:.2}, L/Lc = {:.2}): filament contours (head pinned at the origin; the mirror image is an equal solution) \
                 from the small-amplitude linear mode to a head angle of 90°; t₀ = L⁴η/B. \
                 Method of lines with n = {} segments and a Rosenbrock integrator.",
                e.gamma,
                e.gamma / gc,
                (e.gamma / gc).cbrt(),
                lib.n
            ),
            multi_line(&spec).map_err(fig)?,
        )
    }
}
