//! Figure 4: Kirchhoff theory compared to the contours. 4a time series of a characteristic
//! event with the best fit, 4b f/v against η (log–log), 4c/4d f and η vs L with the zones of
//! the critical length distribution.

use super::panel::{
    PanelOutput, PanelParams, Sp, fig, output, panel_reads, skipped, species, unknown,
};
use crate::error::Result;
use crate::figures::charts::{
    Axis, ContourFrame, ContourOverlay, LogLogScatter, Series, Zone, ZoneShade, ZonesScatter,
    contour_overlay, log_log_scatter, zones_scatter,
};
use crate::figures::compose::stack_vertical;
use crate::figures::style::Size;
use crate::steps::buckling::{BucklingLogistic, VelocityLogistic};
use crate::steps::forces::ActiveForceStep;
use crate::steps::frames::{Midlines, contour_rows};
use crate::steps::profile_fits::{FittedEvent, ProfileFits};
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct Fig4Panel;

/// Frames shown in 4a.
const FRAMES: usize = 5;

impl StepKind for Fig4Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "fig4_panel";
    const VERSION: u32 = 7;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(_: &PanelParams, _: Option<&str>) -> Vec<String> {
        // 4a reads the extracted midlines as an input, not the data files
        panel_reads([])
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        match p.panel.as_str() {
            "4a" => fig4a(p, ctx),
            "4b" => fig4b(p, ctx),
            "4c" | "4d" => zones(p, ctx),
            _ => Err(unknown(p, Self::NAME)),
        }
    }
}

/// The characteristic event of a species (figure 4a, highlighted in 4b–d): among events with
/// at least 20 frames (all, if none has), the one whose f is closest (in log) to the species'
/// median f from the profile fits.
pub fn characteristic(fits: &[FittedEvent]) -> Option<&FittedEvent> {
    let fs: Vec<f64> = fits.iter().map(|f| f.fit.active_force_nN_per_um).collect();
    let median = crate::stats::quantile::median("f", &fs).ok()?;
    let long = fits.iter().filter(|f| f.fit.n_frames >= 20).count() > 0;
    fits.iter()
        .filter(|f| !long || f.fit.n_frames >= 20)
        .min_by(|a, b| {
            let d = |f: &FittedEvent| (f.fit.active_force_nN_per_um / median).ln().abs();
            d(a).total_cmp(&d(b))
        })
}

fn fits_of(ctx: &StepContext, id: &str) -> Result<Vec<FittedEvent>> {
    Ok(ctx
        .input::<ProfileFits>(&format!("profile_fits/{id}"))?
        .fits)
}

fn fig4a(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let sp = species(ctx, p.one_species()?)?;
    let fits = fits_of(ctx, &sp.id)?;
    let Some(ev) = characteristic(&fits) else {
        return skipped(p, "fig4", format!("{} has no profile fits", sp.short));
    };
    let measured = ctx.input::<Midlines>(&format!("midlines/{}", sp.id))?;
    let source = measured.source.clone();
    let rows = contour_rows(&measured.events);
    let ov = &ev.fit.overlays;
    let n = ov.len();
    let picks: Vec<usize> = if n <= FRAMES {
        (0..n).collect()
    } else {
        (0..FRAMES).map(|k| k * (n - 1) / (FRAMES - 1)).collect()
    };
    let frames: Vec<ContourFrame> = picks
        .iter()
        .map(|&k| {
            let o = &ov[k];
            let mut pts: Vec<(u32, (f64, f64))> = rows
                .iter()
                .filter(|r| r.event == ev.fit.event && r.frame == o.frame)
                .map(|r| (r.point, (r.x_um, r.y_um)))
                .collect();
            pts.sort_by_key(|q| q.0);
            ContourFrame {
                time_s: o.time_s,
                observed: pts.into_iter().map(|q| q.1).collect(),
                fit: o.points_um.iter().map(|q| (q[0], q[1])).collect(),
            }
        })
        .collect();
    let spec = ContourOverlay {
        size: Size {
            width_px: 1060,
            height_px: 280,
        },
        frames,
        obstacle: vec![],
        scale_bar_um: 50.0,
    };
    output(
        p,
        "fig4",
        format!(
            "Time series of a characteristic buckling event of {} (event {}, L = {:.0} µm), \
             overlaying the contour (green, from {source}) and the best fit of the Kirchhoff \
             equation from the profile library (red): Γ = {:.0}, f = {:.2} nN/µm, \
             η = {:.2} nN s/µm², rms distance {:.2} µm; frames before the head came to rest \
             ({}) and outlier frames ({}) were left out of the fit. The obstacle is not drawn.{}",
            sp.short,
            ev.fit.event,
            ev.fit.length_um,
            ev.fit.gamma,
            ev.fit.active_force_nN_per_um,
            ev.fit.friction_nNs_per_um2,
            ev.fit.rms_distance_um,
            ev.fit.trimming.before_rest.len(),
            ev.fit.trimming.jumps.len() + ev.fit.trimming.residual_outliers.len(),
            if super::panel::synthetic(ctx)? {
                " The contours are midlines extracted from the synthetic stand-in's micrographs, \
                 rendered from bead-chain simulations of the event, not from the microscope."
            } else {
                ""
            }
        ),
        contour_overlay(&spec).map_err(fig)?,
    )
}

fn fig4b(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let mut series = Vec::new();
    let mut highlight = None;
    for (id, o) in ctx.inputs::<ProfileFits>("profile_fits")? {
        if o.fits.is_empty() {
            continue;
        }
        let sp = species(ctx, &id)?;
        if p.species.first() == Some(&id) {
            highlight = characteristic(&o.fits)
                .map(|e| (e.fit.friction_nNs_per_um2, e.force_over_velocity));
        }
        series.push(Series {
            label: sp.short,
            colour: sp.colour,
            points: o
                .fits
                .iter()
                .map(|f| (f.fit.friction_nNs_per_um2, f.force_over_velocity))
                .collect(),
        });
    }
    if series.is_empty() {
        return skipped(p, "fig4", "no species has profile fits");
    }
    let spec = LogLogScatter {
        size: Size::PANEL,
        x: Axis::new("Friction coefficient η", "nN s/µm²"),
        y: Axis::new("Free-gliding friction f/v₀", "nN s/µm²"),
        series,
        highlight,
    };
    output(
        p,
        "fig4",
        "Free-gliding friction coefficient f/v₀ (f from the profile fit, v₀ the velocity before \
         contact) against η from the buckling profile fit, one point per event; the event of 4a \
         in red. Force and friction are strongly coupled.",
        log_log_scatter(&spec).map_err(fig)?,
    )
}

fn zones(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let sp = species(ctx, p.one_species()?)?;
    let highlight = if p.panel == "4c" {
        " The event of 4a in red."
    } else {
        " Red: this species' characteristic event (closest to its median f)."
    };
    match forces_vs_length(ctx, &sp, highlight)? {
        Some((caption, svg)) => output(p, "fig4", caption, svg),
        None => skipped(p, "fig4", format!("{} has no profile fits", sp.short)),
    }
}

/// f (top) and η (bottom) against L from one species' profile fits, with the zones of its
/// critical-length distribution (figure 4c/4d and every species' own section): caption and
/// SVG, or `None` when the species has no fits. `highlight` ends the caption when the
/// characteristic event is marked. Needs `profile_fits`, `logistic`, `active_force` and
/// `velocity_logistic` of the species.
pub fn forces_vs_length(
    ctx: &StepContext,
    sp: &Sp,
    highlight: &str,
) -> Result<Option<(String, String)>> {
    let fits = fits_of(ctx, &sp.id)?;
    if fits.is_empty() {
        return Ok(None);
    }
    let lc = ctx
        .input::<BucklingLogistic>(&format!("logistic/{}", sp.id))?
        .analysis
        .fit
        .critical_length_um;
    let f_ref = ctx
        .input::<ActiveForceStep>(&format!("active_force/{}", sp.id))?
        .active_force_nN_per_um
        .median;
    let eta_ref = ctx
        .input::<VelocityLogistic>(&format!("velocity_logistic/{}", sp.id))?
        .fit
        .friction_nNs_per_um2
        .median;
    let hl = characteristic(&fits);
    let zones = vec![
        Zone {
            from: 0.0,
            to: lc.median - lc.width,
            shade: ZoneShade::Dark,
        },
        Zone {
            from: lc.median - lc.width,
            to: lc.median + lc.width,
            shade: ZoneShade::Light,
        },
    ];
    let chart = |y: Axis, value: fn(&FittedEvent) -> f64, reference: f64| {
        zones_scatter(&ZonesScatter {
            size: Size {
                width_px: 520,
                height_px: 300,
            },
            x: Axis::new("Filament length L", "µm"),
            y,
            series: vec![Series {
                label: String::new(),
                colour: sp.colour,
                points: fits.iter().map(|f| (f.fit.length_um, value(f))).collect(),
            }],
            zones: zones.clone(),
            reference_y: Some(reference),
            highlight: hl.map(|e| (e.fit.length_um, value(e))),
        })
        .map_err(fig)
    };
    let top = chart(
        Axis::new("Active force f", "nN/µm"),
        |f| f.fit.active_force_nN_per_um,
        f_ref,
    )?;
    let bottom = chart(
        Axis::new("Friction η", "nN s/µm²"),
        |f| f.fit.friction_nNs_per_um2,
        eta_ref,
    )?;
    Ok(Some((
        format!(
            "f (top) and η (bottom) vs filament length L from the profile fits of {} ({} \
             events). Light grey: L ∈ Lc ± ΔLc = {:.0} ± {:.0} µm; dark grey: L < Lc − ΔLc, \
             where buckling is not observed. Dashed: the values from the logistic regressions \
             (f = {:.2} nN/µm from Lc, η = {:.2} nN s/µm² from Lc(v₀)).{}",
            sp.short,
            fits.len(),
            lc.median,
            lc.width,
            f_ref,
            eta_ref,
            if hl.is_some() { highlight } else { "" }
        ),
        stack_vertical(&[top, bottom]).map_err(fig)?,
    )))
}
