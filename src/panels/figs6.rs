//! Figure S6: bead-chain simulations at the paper's scale (Lc = 62.37σ). S6a chain trajectories
//! into the V-trap, S6b the front–mid–end angle over time, S6c the chain geometry.
//!
//! Each chain has its own colour and line style, the same in the plot and in the legend: red
//! shades below Lc, green shades above (the paper's colours), solid and dashed alternating
//! within each group. A curve ends where the chain's head leaves the apex (a buckled chain
//! then slides out of the trap and straightens, which is no longer the collision).

use plotters::style::RGBColor;

use super::panel::{PanelOutput, PanelParams, fig, output, panel_reads, unknown};
use crate::error::Result;
use crate::figures::charts::{
    Axis, Curve, MultiLine, Series, Trajectories, multi_line, trajectories,
};
use crate::figures::schematics::{ChainGeometry, chain_schematic};
use crate::figures::style::{self, Size};
use crate::simulate::runs::{APEX_ESCAPE_SIGMA, CollisionRun, PaperRuns};
use crate::steps::bead_chain::BeadChainRuns;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct FigS6Panel;

impl StepKind for FigS6Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "figs6_panel";
    const VERSION: u32 = 7;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(_: &PanelParams, _: Option<&str>) -> Vec<String> {
        panel_reads([])
    }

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

/// Shades for chains below Lc (reds) and above (greens), darkest first.
const REDS: [RGBColor; 3] = [
    style::FIT_RED,
    RGBColor(0x7F, 0x10, 0x10),
    RGBColor(0xF0, 0x7A, 0x50),
];
const GREENS: [RGBColor; 3] = [
    style::CONTOUR_GREEN,
    RGBColor(0x0B, 0x52, 0x0B),
    RGBColor(0x7C, 0xC8, 0x5C),
];

/// Colour and dash of each run, in the order of `runs` (unique per chain; see module doc).
fn styles(runs: &[&CollisionRun]) -> Vec<(RGBColor, bool)> {
    let mut below = 0;
    let mut above = 0;
    runs.iter()
        .map(|r| {
            let (shades, k) = if r.length_ratio < 1.0 {
                below += 1;
                (&REDS, below - 1)
            } else {
                above += 1;
                (&GREENS, above - 1)
            };
            (shades[k % shades.len()], k % 2 == 1)
        })
        .collect()
}

/// Chains sorted by length, so the legend reads from short to long.
fn by_length(runs: &PaperRuns, all: bool) -> Vec<&CollisionRun> {
    let mut v: Vec<&CollisionRun> = if all {
        runs.runs.iter().collect()
    } else {
        runs.paper_chains().iter().collect()
    };
    v.sort_by_key(|r| r.beads);
    v
}

fn label(r: &CollisionRun) -> String {
    format!("{} beads, L = {:.2}·Lc", r.beads, r.length_ratio)
}

/// Until the head leaves the apex (the whole run if it never does).
fn until_escape(r: &CollisionRun, t: f64) -> bool {
    r.head_leaves_apex.is_none_or(|e| t <= e)
}

fn escape_note(runs: &[&CollisionRun]) -> String {
    let escaped: Vec<String> = runs
        .iter()
        .filter_map(|r| {
            r.head_leaves_apex
                .map(|t| format!("{} beads at t = {t:.0} σ/v₀", r.beads))
        })
        .collect();
    if escaped.is_empty() {
        "No chain's head left the apex during the run.".into()
    } else {
        format!(
            "Drawn until the head leaves the apex (more than {APEX_ESCAPE_SIGMA}σ from it; the \
             buckled chain then slides out of the trap and straightens): {}.",
            escaped.join(", ")
        )
    }
}

fn s6a(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let runs = ctx.input::<BeadChainRuns>("bead_chain_runs")?;
    let chains = by_length(&runs, false);
    let mut paths = Vec::new();
    let mut reach: f64 = 0.0;
    let mut labels = Vec::new();
    for (r, (colour, _)) in chains.iter().zip(styles(&chains)) {
        let Some(t) = &r.trajectories else { continue };
        let frames: Vec<&Vec<[f64; 2]>> = t
            .time
            .iter()
            .zip(&t.frames)
            .filter(|(time, _)| until_escape(r, **time))
            .map(|(_, f)| f)
            .collect();
        let Some(last) = frames.last() else { continue };
        labels.push(format!("{} beads (L = {:.2}·Lc)", r.beads, r.length_ratio));
        // the path of the end bead, and the chain at the last frame drawn
        let tail: Vec<(f64, f64)> = frames
            .iter()
            .filter_map(|f| f.last().map(|b| (b[0], b[1])))
            .collect();
        let shape: Vec<(f64, f64)> = last.iter().map(|b| (b[0], b[1])).collect();
        for q in tail.iter().chain(&shape) {
            reach = reach.max(q.0.abs()).max(q.1.abs());
        }
        paths.push(Series {
            label: labels.last().cloned().unwrap_or_default(),
            colour,
            points: tail,
        });
        paths.push(Series {
            label: String::new(),
            colour: style::lighten(colour, 0.35),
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
             the origin), analytic Lc = {:.2}σ: path of the end bead (dark) and the chain at \
             the last frame drawn (light), over {:.0} σ/v₀ or until the head leaves the \
             apex. {}",
            labels.join(", "),
            runs.analytic_lc_sigma,
            runs.model.duration_lc_transits * runs.model.lc_sigma,
            escape_note(&chains)
        ),
        trajectories(&spec).map_err(fig)?,
    )
}

fn s6b(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let runs = ctx.input::<BeadChainRuns>("bead_chain_runs")?;
    let chains = by_length(&runs, true);
    let curves = chains
        .iter()
        .zip(styles(&chains))
        .map(|(r, (colour, dashed))| Curve {
            series: Series {
                label: label(r),
                colour,
                points: r
                    .front_mid_end_angle
                    .time
                    .iter()
                    .zip(&r.front_mid_end_angle.value)
                    .filter(|(t, _)| until_escape(r, **t))
                    .map(|(&t, &v)| (t, v))
                    .collect(),
            },
            dashed,
        })
        .collect();
    let spec = MultiLine {
        size: Size::PANEL,
        x: Axis::new("Time t", "σ/v₀"),
        y: Axis::new("Front–mid–end angle", "°"),
        curves,
        equal_aspect: false,
    };
    let behaviour: Vec<String> = chains
        .iter()
        .map(|r| {
            let kick = peak_after_contact(r);
            match r.growth_rate {
                Some(g) => format!(
                    "{} beads: largest deviation {:.2}°, growth rate {:+.1e} v₀/σ",
                    r.beads, kick, g
                ),
                None => format!("{} beads: largest deviation {:.2}°", r.beads, kick),
            }
        })
        .collect();
    output(
        p,
        "figS6",
        format!(
            "Front–mid–end angle of the particle chains vs time (analytic Lc = {:.2}σ; the \
             head starts {}σ from the apex, {}σ off-centre, and reaches it at \
             t ≈ {:.1} σ/v₀). For L < Lc (red) the impact bends the chain, the deviation \
             stagnates and then relaxes, the more slowly the closer L is to Lc; for L > Lc \
             (green) it grows. Measured growth rate of the deviation between one and two \
             Lc/v₀: {}. {}",
            runs.analytic_lc_sigma,
            runs.geometry.initial_head_to_apex_sigma,
            runs.geometry.head_offset_sigma,
            contact_time(&runs).unwrap_or(f64::NAN),
            behaviour.join("; "),
            escape_note(&chains)
        ),
        multi_line(&spec).map_err(fig)?,
    )
}

/// Largest front–mid–end deviation of a run (degrees) while the head is in the apex.
fn peak_after_contact(r: &CollisionRun) -> f64 {
    r.front_mid_end_angle
        .time
        .iter()
        .zip(&r.front_mid_end_angle.value)
        .filter(|(t, _)| until_escape(r, **t))
        .map(|(_, a)| 180.0 - a)
        .fold(0.0, f64::max)
}

/// First sample at which the head is within 1σ of the apex (held there it sits ≈ 0.7σ away).
fn contact_time(runs: &PaperRuns) -> Option<f64> {
    let d = &runs.runs.first()?.head_apex_distance;
    d.time
        .iter()
        .zip(&d.value)
        .find(|(_, v)| **v < 1.0)
        .map(|(t, _)| *t)
}
