//! Box plots: per-species boxes with all points and a p-value (Fig. 2b) and boxes of the
//! quantiles of a distribution with whiskers at the 5th/95th percentile (Fig. 3d).
//!
//! The statistics are computed upstream (the stats module); this module only checks that
//! they are finite and ordered, and draws them.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::common::{Axis, padded, render, span};
use crate::figures::FigureError;
use crate::figures::error::{draw_err, finite};
use crate::figures::style::{self, Size};

/// The five numbers a box shows. For Fig. 2b the whiskers are the last measurement within one
/// inter-quartile distance of the box; for Fig. 3d they are the 5th and 95th percentiles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxStats {
    pub whisker_low: f64,
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub whisker_high: f64,
}

impl BoxStats {
    fn validate(&self, panel: &'static str) -> Result<(), FigureError> {
        let v = [
            self.whisker_low,
            self.q1,
            self.median,
            self.q3,
            self.whisker_high,
        ];
        for (name, x) in ["lower whisker", "Q1", "median", "Q3", "upper whisker"]
            .iter()
            .zip(v)
        {
            finite(panel, name, x)?;
        }
        if v.windows(2).all(|w| w[0] <= w[1]) {
            Ok(())
        } else {
            Err(FigureError::InvalidParameter {
                panel,
                reason: format!("box statistics not ordered: {v:?}"),
            })
        }
    }
}

/// One box: a category (species) with its statistics and, optionally, the raw values.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxGroup {
    pub label: String,
    pub colour: RGBColor,
    pub stats: BoxStats,
    pub points: Vec<f64>,
}

/// Fig. 2b and 3d: categorical x, one box per group. `annotation` is written above the boxes
/// (e.g. "p = 6.87×10⁻³"); use [`p_value_label`] to format a p-value.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxPlot {
    pub size: Size,
    pub y: Axis,
    pub groups: Vec<BoxGroup>,
    pub annotation: Option<String>,
}

/// "p = 6.87×10⁻³": the p-value in the notation of the paper; refuses NaN and values outside
/// [0, 1].
pub fn p_value_label(p: f64) -> Result<String, FigureError> {
    finite("box_plot", "p-value", p)?;
    if !(0.0..=1.0).contains(&p) {
        return Err(FigureError::InvalidParameter {
            panel: "box_plot",
            reason: format!("p-value {p} outside [0, 1]"),
        });
    }
    if p == 0.0 {
        return Ok("p = 0".into());
    }
    if p >= 0.01 {
        return Ok(format!("p = {p:.3}"));
    }
    let e = p.log10().floor() as i32;
    let m = p / 10f64.powi(e);
    Ok(format!("p = {m:.2}×10{}", style::superscript(e)))
}

/// Deterministic horizontal jitter in [-0.5, 0.5): the golden-ratio sequence spreads points
/// evenly without a random generator, so the figure is identical from run to run.
fn jitter(i: usize) -> f64 {
    const PHI_FRAC: f64 = 0.618_033_988_749_895;
    ((i as f64 + 1.0) * PHI_FRAC).fract() - 0.5
}

/// A bracket joining boxes `left` and `right` (group indices) with a label above it: one
/// pairwise test of Fig. 2b when there are more than two species.
#[derive(Debug, Clone, PartialEq)]
pub struct PairBracket {
    pub left: usize,
    pub right: usize,
    pub label: String,
}

/// Draws [`BoxPlot`]. Groups are refused if their statistics are non-finite or unordered;
/// non-finite raw points are skipped.
pub fn box_plot(spec: &BoxPlot) -> Result<String, FigureError> {
    box_plot_with_pairs(spec, &[])
}

/// [`box_plot`] with one labelled bracket per pair above the boxes, the narrowest pairs lowest,
/// each on its own level so that no two labels overlap.
pub fn box_plot_with_pairs(
    spec: &BoxPlot,
    brackets: &[PairBracket],
) -> Result<String, FigureError> {
    const PANEL: &str = "box_plot";
    if spec.groups.is_empty() {
        return Err(FigureError::NoFiniteData { panel: PANEL });
    }
    if let Some(b) = brackets
        .iter()
        .find(|b| b.left == b.right || b.left.max(b.right) >= spec.groups.len())
    {
        return Err(FigureError::InvalidParameter {
            panel: PANEL,
            reason: format!(
                "bracket {}–{} does not join two of the {} groups",
                b.left,
                b.right,
                spec.groups.len()
            ),
        });
    }
    for g in &spec.groups {
        g.stats.validate(PANEL)?;
    }
    let ys = span(spec.groups.iter().flat_map(|g| {
        [g.stats.whisker_low, g.stats.whisker_high]
            .into_iter()
            .chain(g.points.iter().copied())
    }))
    .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let n = spec.groups.len();
    let mut yr = padded(
        ys,
        if spec.annotation.is_some() {
            0.15
        } else {
            0.06
        },
    );
    // Bracket levels above the data, 10 % of the data span each, narrowest pair lowest; the
    // annotation keeps its own band above the highest label.
    let mut order: Vec<&PairBracket> = brackets.iter().collect();
    order.sort_by_key(|b| b.left.abs_diff(b.right));
    let data_span = (ys.1 - ys.0).max(f64::MIN_POSITIVE);
    let level_step = 0.10 * data_span;
    let data_top = ys.1 + 0.03 * data_span;
    if !order.is_empty() {
        let annotation_band = if spec.annotation.is_some() { 0.18 } else { 0.0 };
        yr.end = data_top + (order.len() as f64 + 0.4) * level_step + annotation_band * data_span;
    }
    render(spec.size, |root| {
        let mut chart = super::common::builder(root)
            .build_cartesian_2d(-0.5..(n as f64 - 0.5), yr.clone())
            .map_err(draw_err)?;
        let names: Vec<String> = spec.groups.iter().map(|g| g.label.clone()).collect();
        let xfmt = |v: &f64| {
            let k = v.round();
            if (v - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < names.len() {
                names[k as usize].clone()
            } else {
                String::new()
            }
        };
        let yfmt = |v: &f64| style::tick_label(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_mesh()
            .x_labels(n * 2 + 1)
            .x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .y_desc(spec.y.label())
            .label_style(style::font(style::TICK_PX))
            .axis_desc_style(style::font(style::LABEL_PX))
            .axis_style(style::INK.stroke_width(1))
            .draw()
            .map_err(draw_err)?;
        const HALF: f64 = 0.22;
        for (k, g) in spec.groups.iter().enumerate() {
            let x = k as f64;
            let s = g.stats;
            let ink = style::INK.stroke_width(2);
            chart
                .draw_series([
                    Rectangle::new(
                        [(x - HALF, s.q1), (x + HALF, s.q3)],
                        g.colour.mix(0.25).filled(),
                    ),
                    Rectangle::new(
                        [(x - HALF, s.q1), (x + HALF, s.q3)],
                        g.colour.stroke_width(2),
                    ),
                ])
                .map_err(draw_err)?;
            chart
                .draw_series([
                    PathElement::new(
                        vec![(x - HALF, s.median), (x + HALF, s.median)],
                        style::INK.stroke_width(3),
                    ),
                    PathElement::new(vec![(x, s.q3), (x, s.whisker_high)], ink),
                    PathElement::new(vec![(x, s.q1), (x, s.whisker_low)], ink),
                    PathElement::new(
                        vec![
                            (x - HALF / 2.0, s.whisker_high),
                            (x + HALF / 2.0, s.whisker_high),
                        ],
                        ink,
                    ),
                    PathElement::new(
                        vec![
                            (x - HALF / 2.0, s.whisker_low),
                            (x + HALF / 2.0, s.whisker_low),
                        ],
                        ink,
                    ),
                ])
                .map_err(draw_err)?;
            let pts = g
                .points
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .enumerate()
                .map(|(i, v)| {
                    Circle::new(
                        (x + 0.7 * HALF * jitter(i), v),
                        3,
                        g.colour.mix(0.7).filled(),
                    )
                });
            chart.draw_series(pts).map_err(draw_err)?;
        }
        for (level, b) in order.iter().enumerate() {
            let (l, r) = (b.left.min(b.right) as f64, b.left.max(b.right) as f64);
            let y = data_top + (level as f64 + 0.6) * level_step;
            let tick = 0.25 * level_step;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(l, y - tick), (l, y), (r, y), (r, y - tick)],
                    style::INK.stroke_width(1),
                )))
                .map_err(draw_err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    b.label.clone(),
                    ((l + r) / 2.0, y),
                    style::font(style::TICK_PX).pos(Pos::new(HPos::Center, VPos::Bottom)),
                )))
                .map_err(draw_err)?;
        }
        if let Some(a) = &spec.annotation {
            let pos = Pos::new(HPos::Center, VPos::Top);
            let top = yr.end - 0.02 * (yr.end - yr.start);
            chart
                .draw_series(std::iter::once(Text::new(
                    a.clone(),
                    ((n as f64 - 1.0) / 2.0, top),
                    style::font(style::ANNOTATION_PX).pos(pos),
                )))
                .map_err(draw_err)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::common::test_util::assert_panel;
    use super::*;

    fn group(label: &str, stats: BoxStats) -> BoxGroup {
        BoxGroup {
            label: label.into(),
            colour: style::KAMPTONEMA_ANIMALE,
            stats,
            points: vec![1.0, 2.0, f64::NAN, 3.0],
        }
    }

    const S: BoxStats = BoxStats {
        whisker_low: 0.5,
        q1: 1.0,
        median: 2.0,
        q3: 3.0,
        whisker_high: 4.0,
    };

    #[test]
    fn p_value_notation() {
        assert_eq!(p_value_label(6.87e-3).unwrap(), "p = 6.87×10⁻³");
        assert_eq!(p_value_label(0.25).unwrap(), "p = 0.250");
        assert!(p_value_label(f64::NAN).is_err());
        assert!(p_value_label(1.5).is_err());
    }

    #[test]
    fn jitter_stays_inside_box() {
        assert!((0..1000).map(jitter).all(|j| (-0.5..0.5).contains(&j)));
    }

    #[test]
    fn box_plot_is_well_formed() {
        let spec = BoxPlot {
            size: Size::PANEL,
            y: Axis::new("Bending modulus B", "10⁻²² J m"),
            groups: vec![group("K. animale", S), group("O. lutea", S)],
            annotation: Some(p_value_label(6.87e-3).unwrap()),
        };
        let svg = box_plot(&spec).unwrap();
        assert_panel(
            &svg,
            &[
                "Bending modulus B (10⁻²² J m)",
                "K. animale",
                "O. lutea",
                "p = 6.87×10⁻³",
            ],
        );
        // 3 finite points per group, NaN skipped
        assert_eq!(svg.matches("<circle").count(), 6);
    }

    #[test]
    fn pair_brackets_are_drawn_and_checked() {
        let spec = BoxPlot {
            size: Size::PANEL,
            y: Axis::new("B", "J m"),
            groups: vec![group("a", S), group("b", S), group("c", S)],
            annotation: Some("Kruskal–Wallis p = 0.010".into()),
        };
        let pairs: Vec<PairBracket> = [
            (0, 1, "p = 0.021"),
            (0, 2, "p = 0.300"),
            (1, 2, "p = 0.042"),
        ]
        .into_iter()
        .map(|(left, right, l)| PairBracket {
            left,
            right,
            label: l.into(),
        })
        .collect();
        let svg = box_plot_with_pairs(&spec, &pairs).unwrap();
        assert_panel(
            &svg,
            &["p = 0.021", "p = 0.300", "p = 0.042", "Kruskal–Wallis"],
        );
        assert_eq!(
            box_plot_with_pairs(&spec, &[]).unwrap(),
            box_plot(&spec).unwrap()
        );
        let bad = PairBracket {
            left: 1,
            right: 3,
            label: "x".into(),
        };
        assert!(box_plot_with_pairs(&spec, &[bad]).is_err());
    }

    #[test]
    fn box_plot_refuses_bad_stats() {
        let unordered = BoxStats { median: 5.0, ..S };
        let nan = BoxStats { q1: f64::NAN, ..S };
        for s in [unordered, nan] {
            let spec = BoxPlot {
                size: Size::PANEL,
                y: Axis::new("Lc", "µm"),
                groups: vec![group("a", s)],
                annotation: None,
            };
            assert!(box_plot(&spec).is_err());
        }
    }
}
