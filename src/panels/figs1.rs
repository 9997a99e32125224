//! Figure S1: details of the three-point bending tests. S1a pipette calibration by an
//! evaporating droplet; S1b three actuation speeds; S1c push vs retract; S1d four filaments.

use super::fig2::curve_series;
use super::panel::{PanelOutput, PanelParams, fig, line_of, output, panel_reads, species, unknown};
use crate::analysis::bending::ForceCurve;
use crate::dataset::schema::Direction;
use crate::error::Result;
use crate::figures::charts::{Axis, FitSeries, ScatterFit, Series, scatter_with_fit};
use crate::figures::style::{self, Size};
use crate::steps::bending::BendingModuli;
use crate::steps::calibration::Calibration;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct FigS1Panel;

impl StepKind for FigS1Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "figs1_panel";
    const VERSION: u32 = 6;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(_: &PanelParams, _: Option<&str>) -> Vec<String> {
        panel_reads([])
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        match p.panel.as_str() {
            "S1a" => s1a(p, ctx),
            "S1b" | "S1c" | "S1d" => curves(p, ctx),
            _ => Err(unknown(p, Self::NAME)),
        }
    }
}

fn s1a(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let cal = ctx.input::<Calibration>("calibration")?;
    let series: Vec<FitSeries> = cal
        .droplets
        .iter()
        .enumerate()
        .map(|(i, d)| FitSeries {
            series: Series {
                label: format!("droplet {}", d.droplet),
                colour: style::categorical(i),
                points: d
                    .points
                    .iter()
                    .map(|q| (q.deflection_um, q.weight_nN))
                    .collect(),
            },
            fit: Some(line_of(&d.fit_line)),
        })
        .collect();
    let k = cal.pipette_k_nN_per_um;
    let spec = ScatterFit {
        size: Size::PANEL,
        x: Axis::new("Pipette deflection", "µm"),
        y: Axis::new("Droplet weight", "nN"),
        series,
        note: Some(format!("k = {:.2} ± {:.2} nN/µm", k.value, k.se)),
    };
    output(
        p,
        "figS1",
        format!(
            "Calibration of the force-sensing micropipette by the weight of an evaporating \
             water droplet: weight vs pipette deflection, linear fit per droplet; spring \
             constant k = {:.2} ± {:.2} nN/µm ({}; paper: 9.5 ± 0.3 nN/µm).",
            k.value, k.se, cal.method
        ),
        scatter_with_fit(&spec).map_err(fig)?,
    )
}

fn curves(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let sp = species(ctx, p.one_species()?)?;
    let b = ctx.input::<BendingModuli>(&format!("bending/{}", sp.id))?;
    let (list, caption): (&[ForceCurve], String) = match p.panel.as_str() {
        "S1b" => (
            &b.figures.fig_s1b,
            format!(
                "Testing the same {} filament with three different actuation speeds: the \
                 force–deflection curves depend negligibly on speed compared with the spread \
                 between individual measurements.",
                sp.short
            ),
        ),
        "S1c" => (
            &b.figures.fig_s1c,
            format!(
                "Force–deflection curves of {} for increasing (push) and decreasing (retract) \
                 deflection: no hysteresis.",
                sp.short
            ),
        ),
        _ => (
            &b.figures.fig_s1d,
            format!(
                "Force–deflection measurements of four individual filaments of {}, each with \
                 its linear fit.",
                sp.short
            ),
        ),
    };
    // one colour and one legend entry per class (speed, direction, filament); speeds ascending
    let mut list: Vec<&ForceCurve> = list.iter().collect();
    if p.panel == "S1b" {
        list.sort_by(|a, b| a.speed_um_s.total_cmp(&b.speed_um_s));
    }
    let mut classes: Vec<String> = Vec::new();
    let series = list
        .iter()
        .map(|c| {
            let class = match p.panel.as_str() {
                "S1b" => format!("{} µm/s", c.speed_um_s),
                "S1c" => match c.direction {
                    Direction::Push => "push".to_string(),
                    Direction::Retract => "retract".to_string(),
                },
                _ => format!("filament {}", c.filament),
            };
            let (k, first) = match classes.iter().position(|x| *x == class) {
                Some(k) => (k, false),
                None => {
                    classes.push(class.clone());
                    (classes.len() - 1, true)
                }
            };
            curve_series(
                c,
                if first { class } else { String::new() },
                style::categorical(k),
            )
        })
        .collect();
    let spec = ScatterFit {
        size: Size::PANEL,
        x: Axis::new("Filament deflection d", "µm"),
        y: Axis::new("Force F", "nN"),
        series,
        note: None,
    };
    output(p, "figS1", caption, scatter_with_fit(&spec).map_err(fig)?)
}
