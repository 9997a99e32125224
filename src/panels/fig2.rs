//! Figure 2: a representative force–deflection measurement with its fit (2a) and the box plot
//! of bending moduli per species with the p-value (2b): the paper's Mann–Whitney p with two
//! species; with more, the Kruskal–Wallis p over all and a bracket per pair with its
//! Holm-adjusted Mann–Whitney p.

use super::panel::{PanelOutput, PanelParams, fig, line_of, output, panel_reads, species, unknown};
use crate::analysis::bending::ForceCurve;
use crate::error::Result;
use crate::figures::charts::{
    Axis, BoxGroup, BoxPlot, BoxStats, FitSeries, PairBracket, ScatterFit, Series, box_plot,
    box_plot_with_pairs, p_value_label, scatter_with_fit,
};
use crate::figures::style::Size;
use crate::steps::bending::{BendingModuli, Comparison};
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct Fig2Panel;

impl StepKind for Fig2Panel {
    type Params = PanelParams;
    type Output = PanelOutput;
    const NAME: &'static str = "fig2_panel";
    const VERSION: u32 = 7;

    fn check(p: &PanelParams) -> std::result::Result<(), String> {
        p.check()
    }

    fn reads(_: &PanelParams, _: Option<&str>) -> Vec<String> {
        panel_reads([])
    }

    fn run(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
        match p.panel.as_str() {
            "2a" => fig2a(p, ctx),
            "2b" => fig2b(p, ctx),
            _ => Err(unknown(p, Self::NAME)),
        }
    }
}

/// A force curve as a scatter series with its fitted line.
pub fn curve_series(c: &ForceCurve, label: String, colour: plotters::style::RGBColor) -> FitSeries {
    FitSeries {
        series: Series {
            label,
            colour,
            points: c
                .deflection_um
                .iter()
                .zip(&c.force_nN)
                .map(|(&d, &f)| (d, f))
                .collect(),
        },
        fit: Some(line_of(&c.fit_line)),
    }
}

fn fig2a(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let sp = species(ctx, p.one_species()?)?;
    let b = ctx.input::<BendingModuli>(&format!("bending/{}", sp.id))?;
    let c = &b.figures.fig2a;
    let fit = line_of(&c.fit_line);
    let spec = ScatterFit {
        size: Size::PANEL,
        x: Axis::new("Filament deflection d", "µm"),
        y: Axis::new("Force F", "nN"),
        series: vec![curve_series(
            c,
            format!("{} ({})", sp.short, c.filament),
            sp.colour,
        )],
        note: Some(format!(
            "slope {:.3} nN/µm, B = {:.2}×10⁻¹⁶ J m",
            fit.slope,
            c.bending_modulus_Jm / 1e-16
        )),
    };
    output(
        p,
        "fig2",
        format!(
            "Representative force–deflection measurement for {} (filament {}, {} µm/s), with \
             the linear fit whose slope gives B. The paper's inset micrographs are not \
             reproduced.",
            sp.short, c.filament, c.speed_um_s
        ),
        scatter_with_fit(&spec).map_err(fig)?,
    )
}

/// Whiskers: the last value within one inter-quartile distance of the box (Fig. 2b caption).
fn tukey(points: &[f64], q1: f64, median: f64, q3: f64) -> BoxStats {
    let iqr = q3 - q1;
    let lo = points
        .iter()
        .copied()
        .filter(|&v| v >= q1 - iqr && v <= q1)
        .fold(q1, f64::min);
    let hi = points
        .iter()
        .copied()
        .filter(|&v| v <= q3 + iqr && v >= q3)
        .fold(q3, f64::max);
    BoxStats {
        whisker_low: lo,
        q1,
        median,
        q3,
        whisker_high: hi,
    }
}

fn fig2b(p: &PanelParams, ctx: &StepContext) -> Result<StepOutput<PanelOutput>> {
    let all = ctx.inputs::<BendingModuli>("bending")?;
    let cmp = ctx.input::<Comparison>("bending_comparison")?;
    let mut groups = Vec::new();
    let mut n = 0;
    for (id, b) in &all {
        let sp = species(ctx, id)?;
        let s = b.bending.bending_modulus_Jm;
        let pts: Vec<f64> = b
            .bending
            .filament_moduli_Jm()
            .iter()
            .map(|v| v / 1e-16)
            .collect();
        n += pts.len();
        groups.push(BoxGroup {
            label: sp.short.clone(),
            colour: sp.colour,
            stats: tukey(&pts, s.q1 / 1e-16, s.median / 1e-16, s.q3 / 1e-16),
            points: pts,
        });
    }
    let all_species = &cmp.all_species;
    let (annotation, brackets, test) = match &all_species.kruskal_wallis {
        // Two species: the paper's single p-value, drawn as before.
        None => (
            p_value_label(cmp.p_value).map_err(fig)?,
            Vec::new(),
            cmp.test.clone(),
        ),
        Some(kw) => {
            let index = |id: &str| all.iter().position(|(s, _)| s == id);
            let mut brackets = Vec::new();
            for pair in &all_species.pairwise {
                if let (Some(left), Some(right)) = (index(&pair.a), index(&pair.b)) {
                    brackets.push(PairBracket {
                        left,
                        right,
                        label: p_value_label(pair.p_holm).map_err(fig)?,
                    });
                }
            }
            let test = format!(
                "{} over all {} species (brackets: two-sided Mann–Whitney U per pair, \
                 Holm-adjusted); the paper's pair {}–{}: {}, p = {:.3e}",
                all_species
                    .kruskal_wallis_test()
                    .unwrap_or("Kruskal-Wallis H"),
                all.len(),
                cmp.species_a,
                cmp.species_b,
                cmp.test,
                cmp.p_value
            );
            (
                format!("Kruskal–Wallis {}", p_value_label(kw.p_value).map_err(fig)?),
                brackets,
                test,
            )
        }
    };
    let spec = BoxPlot {
        size: Size::PANEL,
        y: Axis::new("Bending modulus B", "10⁻¹⁶ J m"),
        groups,
        annotation: Some(annotation),
    };
    let svg = if brackets.is_empty() {
        box_plot(&spec)
    } else {
        box_plot_with_pairs(&spec, &brackets)
    };
    output(
        p,
        "fig2",
        format!(
            "Box plot of the bending moduli of N = {n} individual filaments (points; each the \
             median of its 2–10 measurements). Box limits: first and third quartile; whiskers: \
             the last measurement within one inter-quartile distance of the box. p-value: {} \
             (paper: 6.87×10⁻³). B = Δx³/48 · ∂P/∂d with Δx = {} µm, {} (parameter \
             `bending.span_um`; the 45 µm clear gap between the pillars would give 0.178 × B).",
            test,
            all.first().map_or(f64::NAN, |(_, b)| b.span_um),
            if all.first().is_some_and(|(_, b)| b.span_from_parameter) {
                "set in workflow.yaml"
            } else {
                "the span in bending.csv: the 80 µm pillar pitch of the stand-in"
            }
        ),
        svg.map_err(fig)?,
    )
}
