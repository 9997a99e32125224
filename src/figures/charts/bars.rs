//! Bar panels: buckling frequency per length bin with the logistic curve (Fig. 3b,c) and
//! length histograms with the buckling probability on a secondary axis (Fig. S4).

use plotters::prelude::*;

use super::broken::{BreakLayout, BrokenAxis, draw_with_optional_break, within};
use super::common::{
    Axis, DASH_PX, Series, builder, draw_legend, draw_mesh, finite_points, padded, render, span,
};
use crate::figures::FigureError;
use crate::figures::error::draw_err;
use crate::figures::style::{self, Size};

/// One bar: the fraction of `count` events in `[from, to)` that buckled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyBin {
    pub from: f64,
    pub to: f64,
    pub frequency: f64,
    pub count: usize,
}

/// Fig. 3b,c: buckling frequency vs length, logistic regression dashed, axis optionally broken.
#[derive(Debug, Clone, PartialEq)]
pub struct FrequencyBars {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub colour: RGBColor,
    pub bins: Vec<FrequencyBin>,
    /// The model curve p(L), drawn dashed.
    pub curve: Vec<(f64, f64)>,
    pub broken: Option<BrokenAxis>,
    /// E.g. "N = 388 events", upper left.
    pub note: Option<String>,
}

/// Draws [`FrequencyBars`]. Bins with a non-finite edge or frequency are skipped.
pub fn frequency_bars(spec: &FrequencyBars) -> Result<String, FigureError> {
    const PANEL: &str = "frequency_bars";
    let bins: Vec<FrequencyBin> = spec
        .bins
        .iter()
        .copied()
        .filter(|b| {
            b.from.is_finite() && b.to.is_finite() && b.frequency.is_finite() && b.to > b.from
        })
        .collect();
    let curve = finite_points(&spec.curve);
    let xs = span(
        bins.iter()
            .flat_map(|b| [b.from, b.to])
            .chain(curve.iter().map(|p| p.0)),
    )
    .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ytop = span(
        bins.iter()
            .map(|b| b.frequency)
            .chain(curve.iter().map(|p| p.1)),
    )
    .map_or(1.0, |s| s.1.max(1.0));
    render(spec.size, |root| {
        draw_with_optional_break(
            root,
            BreakLayout {
                panel: PANEL,
                broken: spec.broken.as_ref(),
                full: padded(xs, 0.02),
                yr: 0.0..ytop * 1.05,
                x: &spec.x,
                y: &spec.y,
                legend: None,
            },
            |chart, r, _first| {
                let bars = bins.iter().filter_map(|b| {
                    let (a, c) = (b.from.max(r.start), b.to.min(r.end));
                    (c > a).then(|| {
                        Rectangle::new([(a, 0.0), (c, b.frequency)], spec.colour.mix(0.75).filled())
                    })
                });
                chart.draw_series(bars).map_err(draw_err)?;
                let outlines = bins.iter().filter_map(|b| {
                    let (a, c) = (b.from.max(r.start), b.to.min(r.end));
                    (c > a).then(|| {
                        Rectangle::new([(a, 0.0), (c, b.frequency)], style::INK.stroke_width(1))
                    })
                });
                chart.draw_series(outlines).map_err(draw_err)?;
                chart
                    .draw_series(DashedLineSeries::new(
                        within(&curve, &r),
                        DASH_PX.0,
                        DASH_PX.1,
                        style::INK.stroke_width(2),
                    ))
                    .map_err(draw_err)?;
                Ok(())
            },
        )?;
        if let Some(n) = &spec.note {
            super::scatter::draw_note(root, n)?;
        }
        Ok(())
    })
}

/// One histogram: counts per bin `(from, to, count)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    pub label: String,
    pub colour: RGBColor,
    pub bins: Vec<(f64, f64, f64)>,
}

/// Fig. S4: length histograms (left axis) with probability curves (right axis, 0–1).
#[derive(Debug, Clone, PartialEq)]
pub struct HistogramWithCurve {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub y_secondary: Axis,
    pub histograms: Vec<Histogram>,
    pub curves: Vec<Series>,
}

/// Draws [`HistogramWithCurve`]; overlapping histograms are semi-transparent.
pub fn histogram_with_curve(spec: &HistogramWithCurve) -> Result<String, FigureError> {
    const PANEL: &str = "histogram_with_curve";
    let hists: Vec<Vec<(f64, f64, f64)>> = spec
        .histograms
        .iter()
        .map(|h| {
            h.bins
                .iter()
                .copied()
                .filter(|(a, b, c)| a.is_finite() && b.is_finite() && c.is_finite() && b > a)
                .collect()
        })
        .collect();
    let curves: Vec<Vec<(f64, f64)>> = spec
        .curves
        .iter()
        .map(|c| finite_points(&c.points))
        .collect();
    let xs = span(
        hists
            .iter()
            .flatten()
            .flat_map(|b| [b.0, b.1])
            .chain(curves.iter().flatten().map(|p| p.0)),
    )
    .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ymax = span(hists.iter().flatten().map(|b| b.2)).map_or(1.0, |s| s.1);
    let cmax = span(curves.iter().flatten().map(|p| p.1)).map_or(1.0, |s| s.1.max(1.0));
    let xr = padded(xs, 0.02);
    render(spec.size, |root| {
        let mut chart = builder(root)
            .right_y_label_area_size(super::common::Y_LABEL_AREA)
            .build_cartesian_2d(xr.clone(), super::common::from_zero(ymax))
            .map_err(draw_err)?
            .set_secondary_coord(xr.clone(), 0.0..cmax * 1.05);
        draw_mesh(&mut chart, &spec.x, &spec.y)?;
        chart
            .configure_secondary_axes()
            .y_desc(spec.y_secondary.label())
            .label_style(style::font(style::TICK_PX))
            .axis_desc_style(style::font(style::LABEL_PX))
            .axis_style(style::INK.stroke_width(1))
            .draw()
            .map_err(draw_err)?;
        for (h, bins) in spec.histograms.iter().zip(&hists) {
            let c = h.colour;
            let anno = chart
                .draw_series(
                    bins.iter()
                        .map(|&(a, b, n)| Rectangle::new([(a, 0.0), (b, n)], c.mix(0.45).filled())),
                )
                .map_err(draw_err)?;
            if !h.label.is_empty() {
                anno.label(h.label.clone()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 18, y + 5)], c.mix(0.45).filled())
                });
            }
        }
        for (s, pts) in spec.curves.iter().zip(&curves) {
            let c = s.colour;
            let anno = chart
                .draw_secondary_series(DashedLineSeries::new(
                    pts.clone(),
                    DASH_PX.0,
                    DASH_PX.1,
                    c.stroke_width(3),
                ))
                .map_err(draw_err)?;
            if !s.label.is_empty() {
                anno.label(s.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(3))
                });
            }
        }
        if spec.histograms.iter().any(|h| !h.label.is_empty())
            || spec.curves.iter().any(|c| !c.label.is_empty())
        {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::common::test_util::assert_panel;
    use super::*;

    fn bins() -> Vec<FrequencyBin> {
        (0..12)
            .map(|i| FrequencyBin {
                from: 50.0 * i as f64,
                to: 50.0 * (i + 1) as f64,
                frequency: (i as f64 / 8.0).min(1.0),
                count: 10,
            })
            .collect()
    }

    #[test]
    fn broken_frequency_bars_have_both_halves_and_break_marks() {
        let mut b = bins();
        b.push(FrequencyBin {
            from: 600.0,
            to: 650.0,
            frequency: f64::NAN,
            count: 3,
        });
        let spec = FrequencyBars {
            size: Size::WIDE,
            x: Axis::new("Filament length L", "µm"),
            y: Axis::dimensionless("Buckling frequency"),
            colour: style::OSCILLATORIA_LUTEA,
            bins: b,
            curve: (0..=120)
                .map(|i| {
                    let l = 5.0 * i as f64;
                    (l, 1.0 / (1.0 + (-(l - 250.0) / 40.0).exp()))
                })
                .collect(),
            broken: Some(BrokenAxis::at(0.0, 400.0, 600.0)),
            note: Some("N = 388".into()),
        };
        let svg = frequency_bars(&spec).unwrap();
        assert_panel(
            &svg,
            &["Filament length L (µm)", "Buckling frequency", "N = 388"],
        );
        // the right half carries its own tick labels (600), but not the one at the break,
        // which would collide with the left half's last label (400)
        assert!(svg.contains("\n600\n"));
        assert_eq!(svg.matches("\n400\n").count(), 1);
        let unbroken = FrequencyBars {
            broken: None,
            ..spec.clone()
        };
        assert_panel(
            &frequency_bars(&unbroken).unwrap(),
            &["Filament length L (µm)"],
        );
        let bad = FrequencyBars {
            broken: Some(BrokenAxis::at(0.0, 700.0, 600.0)),
            ..spec
        };
        assert!(matches!(
            frequency_bars(&bad),
            Err(FigureError::InvalidParameter { .. })
        ));
    }

    #[test]
    fn histogram_with_secondary_axis() {
        let spec = HistogramWithCurve {
            size: Size::PANEL,
            x: Axis::new("Filament length L", "µm"),
            y: Axis::dimensionless("Number of filaments"),
            y_secondary: Axis::dimensionless("Buckling probability p(L)"),
            histograms: vec![Histogram {
                label: "O. lutea".into(),
                colour: style::OSCILLATORIA_LUTEA,
                bins: vec![
                    (0.0, 100.0, 5.0),
                    (100.0, 200.0, 12.0),
                    (200.0, 300.0, f64::NAN),
                ],
            }],
            curves: vec![Series {
                label: "p(L)".into(),
                colour: style::OSCILLATORIA_LUTEA,
                points: vec![(0.0, 0.0), (300.0, 1.0)],
            }],
        };
        let svg = histogram_with_curve(&spec).unwrap();
        assert_panel(
            &svg,
            &[
                "Number of filaments",
                "Buckling probability p(L)",
                "O. lutea",
            ],
        );
    }
}
