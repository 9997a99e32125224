//! Figure 1: morphology (1a, 1b: synthetic micrographs of single filaments rendered from the
//! Kirchhoff simulation), the three-point bending test (1c) and the V-trap (1d) schematics.

use super::panel::{PanelOutput, PanelParams, fig, output, panel_reads, species, unknown};
use super::sim;
use crate::error::Result;
use crate::figures::micrograph::micrograph;
use crate::figures::schematics::{
    BendingGeometry, VTrapGeometry, bending_schematic, v_trap_schematic,
};
use crate::figures::style::Size;
use crate::steps::buckling::BucklingLogistic;
use crate::steps::kirchhoff;
use crate::steps::theory::CriticalActivity;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct Fig1Panel;

impl StepKind for Fig1Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "fig1_panel";
    const VERSION: u32 = 6;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(_: &PanelParams, _: Option<&str>) -> Vec<String> {
        panel_reads([])
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        match p.panel.as_str() {
            "1a" | "1b" => single(p, ctx),
            "1c" => output(
                p,
                "fig1",
                "Schematic of the microscopic three-point bending test (bottom view, to scale): \
                 a filament is pushed into the gap between two SU-8 pillars (35 µm diameter, \
                 80 µm pitch) with a glass micropipette force sensor.",
                bending_schematic(&BendingGeometry::PAPER, Size::PANEL).map_err(fig)?,
            ),
            "1d" => output(
                p,
                "fig1",
                "Schematic of the self-buckling test (to scale): a filament glides into a \
                 V-shaped obstacle (opening angle 90°) and buckles if its contour length L \
                 exceeds the self-buckling threshold Lc.",
                v_trap_schematic(&VTrapGeometry::PAPER, Size::PANEL).map_err(fig)?,
            ),
            _ => Err(unknown(p, Self::NAME)),
        }
    }
}

/// A single filament of length 2·Lc of its species, shape from the Kirchhoff run at Γ = 8·Γc.
fn single(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let sp = species(ctx, p.one_species()?)?;
    let lib = kirchhoff::library(ctx)?;
    let gc = ctx
        .input::<CriticalActivity>("critical_gamma")?
        .critical_gamma;
    let lc = ctx
        .input::<BucklingLogistic>(&format!("logistic/{}", sp.id))?
        .analysis
        .fit
        .critical_length_um
        .median;
    // different lengths for the two species, so the panels do not look alike
    let (ratio, deg) = if p.panel == "1a" {
        (2.0, 55.0)
    } else {
        (1.5, 35.0)
    };
    let l = ratio * lc;
    let i = sim::nearest_entry(&lib, ratio.powi(3) * gc)?;
    let (phi, _) = sim::profile_at_angle(&lib, i, deg)?;
    let size = Size {
        width_px: 520,
        height_px: 340,
    };
    let m = sim::frame(size, l, vec![sim::shape_um(&phi, l, 0.0)], vec![], None);
    output(
        p,
        "fig1",
        format!(
            "{} filament, L = {ratio}·Lc = {:.0} µm, bent as after a collision (synthetic \
             micrograph rendered from the Kirchhoff simulation at Γ = {:.0}, head turned by \
             {deg}°; not a photograph, and the paper's colony images on agar are not \
             reproduced).",
            sp.short, l, lib.entries[i].gamma
        ),
        micrograph(&m).map_err(fig)?,
    )
}
