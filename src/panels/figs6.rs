//! Figure S6: bead-chain simulations. S6a chain trajectories into the V-trap, S6b the
//! front–mid–end angle after contact, S6c the chain geometry.

use super::panel::{PanelOutput, PanelParams, fig, output, unknown};
use crate::error::Result;
use crate::figures::charts::{
    Axis, Curve, MultiLine, Series, Trajectories, multi_line, trajectories,
};
use crate::figures::schematics::{ChainGeometry, chain_schematic};
use crate::figures::style::{self, Size};
use crate::simulate::runs::PAPER_LC_SIGMA;
use crate::steps::bead_chain::BeadChainRuns;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct FigS6Panel;

impl StepKind for FigS6Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "figs6_panel";
    const VERSION: u32 = 6;

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        match p.panel.as_str() {
            "S6a" => s6a(p, ctx),
            "S6b" => s6b(p, ctx),
            "S6c" => output(
                p,
                "figS6",
                "Geometry of the particle chains: beads of diameter σ at separation σ/2, \
                 connected by torsional springs (bond angle drawn exaggerated); each bead \
                 self-propels along the local tangent, the mean orientation of its two bonds.",
                chain_schematic(
                    &ChainGeometry {
                        n_beads: 9,
                        bond_angle_deg: 12.0,
                    },
                    Size::PANEL,
                )
                .map_err(fig)?,
            ),
            _ => Err(unknown(p, Self::NAME)),
        }
    }
}

fn scaling_note(lc: f64) -> String {
    format!(
        "Scaled bead chain: the analytic Lc is {lc:.0}σ instead of the paper's {PAPER_LC_SIGMA}σ, \
         every chain keeping the paper's L/Lc (hence its Γ), because an explicit integrator's \
         cost grows like Lc⁴."
    )
}

fn s6a(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let runs = ctx.input::<BeadChainRuns>("bead_chain_runs")?;
    let mut paths = Vec::new();
    let mut reach: f64 = 0.0;
    let mut labels = Vec::new();
    for (k, r) in runs.runs.iter().enumerate() {
        let Some(t) = &r.trajectories else { continue };
        let Some(last) = t.frames.last() else {
            continue;
        };
        labels.push(format!("{} beads (L = {:.2}·Lc)", r.beads, r.length_ratio));
        // the path of the end bead over the run, and the chain at the end of the run
        let tail: Vec<(f64, f64)> = t
            .frames
            .iter()
            .filter_map(|f| f.last().map(|b| (b[0], b[1])))
            .collect();
        let shape: Vec<(f64, f64)> = last.iter().map(|b| (b[0], b[1])).collect();
        for q in tail.iter().chain(&shape) {
            reach = reach.max(q.0.abs()).max(q.1.abs());
        }
        paths.push(Series {
            label: labels.last().cloned().unwrap_or_default(),
            colour: style::categorical(k),
            points: tail,
        });
        paths.push(Series {
            label: String::new(),
            colour: style::lighten(style::categorical(k), 0.35),
            points: shape,
        });
    }
    let a = reach.max(2.0);
    let spec = Trajectories {
        size: Size::PANEL,
        x: Axis::new("x", "σ"),
        y: Axis::new("y", "σ"),
        paths,
        obstacles: vec![vec![(a, a), (0.0, 0.0), (a, -a)]],
    };
    output(
        p,
        "figS6",
        format!(
            "Trajectories of active particle chains of {} gliding into a 90° V-trap (apex at \
             the origin): path of the end bead over the run (dark) and the chain at the end \
             of the run (light). {}",
            labels.join(", "),
            scaling_note(runs.analytic_lc_sigma)
        ),
        trajectories(&spec).map_err(fig)?,
    )
}

fn s6b(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let runs = ctx.input::<BeadChainRuns>("bead_chain_runs")?;
    let curves = runs
        .runs
        .iter()
        .map(|r| Curve {
            series: Series {
                label: format!("{} beads, L = {:.2}·Lc", r.beads, r.length_ratio),
                colour: if r.length_ratio < 1.0 {
                    style::FIT_RED
                } else {
                    style::CONTOUR_GREEN
                },
                points: r
                    .front_mid_end_angle
                    .time
                    .iter()
                    .zip(&r.front_mid_end_angle.value)
                    .map(|(&t, &v)| (t, v))
                    .collect(),
            },
            dashed: r.length_ratio > 1.2,
        })
        .collect();
    let spec = MultiLine {
        size: Size::PANEL,
        x: Axis::new("Time t", "σ/v₀"),
        y: Axis::new("Front–mid–end angle", "°"),
        curves,
        equal_aspect: false,
    };
    output(
        p,
        "figS6",
        format!(
            "Front–mid–end angle of the particle chains vs time (contact with the obstacle after ≈ 2σ/v₀), hitting it \
             slightly off-centre. For L < Lc (red) the deviation stagnates and relaxes; for \
             L > Lc (green) it grows. {}",
            scaling_note(runs.analytic_lc_sigma)
        ),
        multi_line(&spec).map_err(fig)?,
    )
}
