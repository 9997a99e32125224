//! Figure 3: self-buckling statistics. 3a synthetic snapshots (Kirchhoff simulation), 3b/3c
//! buckling frequency with the logistic regression, 3d the quantiles of the critical length
//! distribution, 3e/3f v₀ vs L with Lc(v₀), 3g Lc(v₀) bands with the one-regressor result.

use super::panel::{PanelOutput, PanelParams, Sp, fig, output, panel_reads, species, unknown};
use super::sim;
use crate::dataset::load::BUCKLING_FILE;
use crate::error::Result;
use crate::figures::charts::{
    Axis, Band, BandLines, BoxGroup, BoxPlot, BoxStats, BrokenAxis, ErrorPoint, FrequencyBars,
    FrequencyBin, TwoClassScatter, band_lines, box_plot, frequency_bars, two_class_scatter,
};
use crate::figures::micrograph::micrograph_grid;
use crate::figures::style::Size;
use crate::steps::buckling::{BucklingLogistic, BucklingOutput, VelocityLogistic};
use crate::steps::data;
use crate::steps::kirchhoff;
use crate::steps::theory::CriticalActivity;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct Fig3Panel;

impl StepKind for Fig3Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "fig3_panel";
    const VERSION: u32 = 6;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(p: &PanelParams, _: Option<&str>) -> Vec<String> {
        match p.panel.as_str() {
            "3e" | "3f" => panel_reads(
                p.species
                    .iter()
                    .map(|s| data::species_file(s, BUCKLING_FILE)),
            ),
            _ => panel_reads([]),
        }
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        match p.panel.as_str() {
            "3a" => fig3a(p, ctx),
            "3b" | "3c" => bars(p, ctx),
            "3d" => fig3d(p, ctx),
            "3e" | "3f" => scatter(p, ctx),
            "3g" => fig3g(p, ctx),
            _ => Err(unknown(p, Self::NAME)),
        }
    }
}

fn fig3a(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let sp = species(ctx, p.one_species()?)?;
    let lib = kirchhoff::library(ctx)?;
    let gc = ctx
        .input::<CriticalActivity>("critical_gamma")?
        .critical_gamma;
    let fit = ctx
        .input::<BucklingLogistic>(&format!("logistic/{}", sp.id))?
        .analysis
        .fit;
    let lc = fit.critical_length_um.median;
    let v0 = fit.mean_velocity_um_s;
    let size = Size {
        width_px: 200,
        height_px: 160,
    };
    let fr = [0.0, 20.0, 40.0];
    let mut frames = sim::collision_frames(&lib, gc, lc, 0.75 * lc, v0, size, &fr, 10.0)?;
    frames.extend(sim::collision_frames(
        &lib,
        gc,
        lc,
        1.6 * lc,
        v0,
        size,
        &fr,
        10.0,
    )?);
    output(
        p,
        "fig3",
        format!(
            "Snapshots of {} before and after hitting the obstacle at t = 0. Top: short \
             filament, L = 0.75·Lc = {:.0} µm (stays straight); bottom: long filament, \
             L = 1.6·Lc = {:.0} µm (buckles; frames when the head has turned by 20° and 40°). Synthetic micrographs rendered from the Kirchhoff \
             simulation (Γ = (L/Lc)³·Γc, times at v₀ = {:.2} µm/s), not photographs.",
            sp.short,
            0.75 * lc,
            1.6 * lc,
            v0
        ),
        micrograph_grid(&frames, 4).map_err(fig)?,
    )
}

/// The axis break at 2·Lc when the data reach beyond it.
fn break_at(lc: f64, max_l: f64) -> Option<BrokenAxis> {
    (max_l > 2.0 * lc * 1.05).then(|| BrokenAxis::at(0.0, 2.0 * lc, max_l))
}

fn bars(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let sp = species(ctx, p.one_species()?)?;
    let (caption, svg) = buckling_frequency(ctx, &sp)?;
    output(p, "fig3", caption, svg)
}

/// Buckling frequency per length bin with the logistic curve of one species (figure 3b/3c
/// and every species' own section): its caption and SVG. Needs `logistic/<species>`.
pub fn buckling_frequency(ctx: &StepContext, sp: &Sp) -> Result<(String, String)> {
    let a = ctx
        .input::<BucklingLogistic>(&format!("logistic/{}", sp.id))?
        .analysis;
    let s = a.fit.critical_length_um;
    let bins: Vec<FrequencyBin> = a
        .frequencies
        .iter()
        .filter_map(|b| {
            b.frequency.map(|f| FrequencyBin {
                from: b.low_um,
                to: b.high_um,
                frequency: f,
                count: b.n_events,
            })
        })
        .collect();
    let max_l = a.frequencies.iter().map(|b| b.high_um).fold(0.0, f64::max);
    let spec = FrequencyBars {
        size: Size::WIDE,
        x: Axis::new("Filament length L", "µm"),
        y: Axis::dimensionless("Buckling frequency"),
        colour: sp.colour,
        bins,
        curve: a.curve.clone(),
        broken: break_at(s.median, max_l),
        note: Some(format!(
            "N = {} events; Lc = {:.0} µm, ΔLc = {:.0} µm",
            s.n_events, s.median, s.width
        )),
    };
    Ok((
        format!(
            "Buckling frequency vs filament length for {} (in total N = {} events), with the \
             logistic regression p(L) (dashed), weights 1/N per filament. The axis is broken at \
             L = 2·Lc to emphasise the critical region.",
            sp.short, s.n_events
        ),
        frequency_bars(&spec).map_err(fig)?,
    ))
}

fn fig3d(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let mut groups = Vec::new();
    for (id, o) in ctx.inputs::<BucklingLogistic>("logistic")? {
        groups.push(critical_length_box(species(ctx, &id)?, &o));
    }
    let spec = BoxPlot {
        size: Size::PANEL,
        y: Axis::new("Critical length Lc", "µm"),
        groups,
        annotation: None,
    };
    output(
        p,
        "fig3",
        "Quantiles of the critical length distribution from the logistic regression p(L). \
         Box limits: first and third quartile; whiskers: 5th and 95th percentile.",
        box_plot(&spec).map_err(fig)?,
    )
}

/// One species' box of the critical length distribution: quartiles, whiskers at the 5th and
/// 95th percentile of p(L).
pub fn critical_length_box(sp: Sp, o: &BucklingOutput) -> BoxGroup {
    let s = o.analysis.fit.critical_length_um;
    BoxGroup {
        label: sp.short,
        colour: sp.colour,
        stats: BoxStats {
            whisker_low: s.q05,
            q1: s.q25,
            median: s.median,
            q3: s.q75,
            whisker_high: s.q95,
        },
        points: vec![],
    }
}

fn scatter(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let sp = species(ctx, p.one_species()?)?;
    let (caption, svg) = velocity_length(ctx, &sp)?;
    output(p, "fig3", caption, svg)
}

/// v₀ against L, buckled or not, with the median Lc(v₀) of one species (figure 3e/3f and every
/// species' own section): caption and SVG. Needs `velocity_logistic/<species>` and reads
/// the species' buckling.csv.
pub fn velocity_length(ctx: &StepContext, sp: &Sp) -> Result<(String, String)> {
    let rows = data::buckling(ctx, &sp.id)?;
    let v = ctx.input::<VelocityLogistic>(&format!("velocity_logistic/{}", sp.id))?;
    let (mut dark, mut light) = (Vec::new(), Vec::new());
    for r in rows {
        let pt = (r.length_um, r.velocity_um_s);
        if r.buckled {
            dark.push(pt)
        } else {
            light.push(pt)
        }
    }
    let max_l = rows.iter().map(|r| r.length_um).fold(0.0, f64::max);
    let lc = v.fit.critical_length_at_mean_velocity_um;
    let spec = TwoClassScatter {
        size: Size::WIDE,
        x: Axis::new("Filament length L", "µm"),
        y: Axis::new("Velocity v₀", "µm/s"),
        colour: sp.colour,
        dark,
        dark_label: "buckled".into(),
        light,
        light_label: "not buckled".into(),
        median_line: v
            .band
            .iter()
            .map(|b| (b.median_um, b.velocity_um_s))
            .collect(),
        broken: break_at(lc, max_l),
    };
    Ok((
        format!(
            "Velocity v₀ immediately before hitting the obstacle vs filament length L for {}, \
             buckling (dark) and non-buckling (light). Black line: the velocity-dependent median \
             critical length Lc(v₀) = (η v₀/(Γc B))^(−1/3) from the logistic regression with L \
             and v₀ as regressors (η = {:.2} nN s/µm²). Axis broken at L = 2·Lc.",
            sp.short, v.fit.friction_nNs_per_um2.median
        ),
        two_class_scatter(&spec).map_err(fig)?,
    ))
}

fn fig3g(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let one = ctx.inputs::<BucklingLogistic>("logistic")?;
    let mut bands = Vec::new();
    let mut points = Vec::new();
    for (id, v) in ctx.inputs::<VelocityLogistic>("velocity_logistic")? {
        let sp = species(ctx, &id)?;
        bands.push(Band {
            label: sp.short.clone(),
            colour: sp.colour,
            x: v.band.iter().map(|b| b.velocity_um_s).collect(),
            median: v.band.iter().map(|b| b.median_um).collect(),
            q25: v.band.iter().map(|b| b.q25_um).collect(),
            q75: v.band.iter().map(|b| b.q75_um).collect(),
        });
        if let Some((_, o)) = one.iter().find(|(s, _)| *s == id) {
            let s = o.analysis.fit.critical_length_um;
            points.push(ErrorPoint {
                colour: sp.colour,
                x: v.fit.mean_velocity_um_s,
                y: s.median,
                y_low: s.q25,
                y_high: s.q75,
            });
        }
    }
    let spec = BandLines {
        size: Size::PANEL,
        x: Axis::new("Velocity v₀", "µm/s"),
        y: Axis::new("Critical length Lc", "µm"),
        bands,
        points,
    };
    output(
        p,
        "fig3",
        "Lc(v₀) (lines) and inter-quartile region (shaded) from the two-regressor logistic \
         regression, together with the simple logistic regression of 3d located at the mean \
         velocity of the population (symbols and error bars: median and quartiles).",
        band_lines(&spec).map_err(fig)?,
    )
}
