//! Scatter panels: data with a fitted straight line (Fig. 2a, S1a–d), log–log scatter
//! (Fig. 4b) and scatter over shaded length zones with a reference line (Fig. 4c,d).

use plotters::prelude::*;

use super::common::{
    Area, Axis, DASH_PX, Series, builder, dot, draw_legend, draw_mesh, finite_points, padded,
    padded_log, render, span,
};
use crate::figures::FigureError;
use crate::figures::error::{draw_err, finite};
use crate::figures::style::{self, Size};

/// A straight line `y = slope·x + intercept` (a force–deflection fit, a calibration line).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearFit {
    pub slope: f64,
    pub intercept: f64,
}

/// One data set of a fit panel and, optionally, its fitted line.
#[derive(Debug, Clone, PartialEq)]
pub struct FitSeries {
    pub series: Series,
    pub fit: Option<LinearFit>,
}

/// Scatter with fit lines: Fig. 2a (one filament), S1a (calibration), S1b (three speeds),
/// S1c (push vs retract), S1d (four filaments).
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterFit {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<FitSeries>,
    /// A line of text in the upper left, e.g. the fitted slope with its unit.
    pub note: Option<String>,
}

/// Draws [`ScatterFit`]. Each fit line spans the finite x-range of its own series.
pub fn scatter_with_fit(spec: &ScatterFit) -> Result<String, FigureError> {
    const PANEL: &str = "scatter_with_fit";
    let data: Vec<Vec<(f64, f64)>> = spec
        .series
        .iter()
        .map(|s| finite_points(&s.series.points))
        .collect();
    for s in &spec.series {
        if let Some(f) = s.fit {
            finite(PANEL, "fit slope", f.slope)?;
            finite(PANEL, "fit intercept", f.intercept)?;
        }
    }
    let xs = span(data.iter().flatten().map(|p| p.0))
        .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ys = span(data.iter().flatten().map(|p| p.1))
        .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    render(spec.size, |root| {
        let mut chart = builder(root)
            .build_cartesian_2d(padded(xs, 0.05), padded(ys, 0.08))
            .map_err(draw_err)?;
        draw_mesh(&mut chart, &spec.x, &spec.y)?;
        let mut labelled = false;
        for (s, pts) in spec.series.iter().zip(&data) {
            let c = s.series.colour;
            let anno = chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.mix(0.8).filled())))
                .map_err(draw_err)?;
            if !s.series.label.is_empty() {
                anno.label(s.series.label.clone()).legend(dot(c));
                labelled = true;
            }
            if let (Some(f), Some((x0, x1))) = (s.fit, span(pts.iter().map(|p| p.0))) {
                let line = [
                    (x0, f.slope * x0 + f.intercept),
                    (x1, f.slope * x1 + f.intercept),
                ];
                chart
                    .draw_series(LineSeries::new(line, c.stroke_width(2)))
                    .map_err(draw_err)?;
            }
        }
        if labelled {
            draw_legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        }
        if let Some(note) = &spec.note {
            draw_note(root, note)?;
        }
        Ok(())
    })
}

/// Writes a short note in the upper left corner of the plotting region.
pub(crate) fn draw_note(root: &Area<'_>, note: &str) -> Result<(), FigureError> {
    let x = super::common::Y_LABEL_AREA as i32 + super::common::MARGIN as i32 + 10;
    let y = super::common::MARGIN as i32 + 8;
    root.draw(&Text::new(
        note.to_string(),
        (x, y),
        style::font(style::ANNOTATION_PX),
    ))
    .map_err(draw_err)
}

/// Log–log scatter (Fig. 4b: free-gliding friction f/v against η).
#[derive(Debug, Clone, PartialEq)]
pub struct LogLogScatter {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    /// One point drawn in red on top (the filament of Fig. 4a).
    pub highlight: Option<(f64, f64)>,
}

/// Draws [`LogLogScatter`]. Points with a non-positive coordinate have no place on a
/// logarithmic axis and are skipped like non-finite ones.
pub fn log_log_scatter(spec: &LogLogScatter) -> Result<String, FigureError> {
    const PANEL: &str = "log_log_scatter";
    let positive = |pts: &[(f64, f64)]| -> Vec<(f64, f64)> {
        finite_points(pts)
            .into_iter()
            .filter(|(x, y)| *x > 0.0 && *y > 0.0)
            .collect()
    };
    let data: Vec<Vec<(f64, f64)>> = spec.series.iter().map(|s| positive(&s.points)).collect();
    let highlight = spec.highlight.and_then(|h| positive(&[h]).first().copied());
    let all = || data.iter().flatten().chain(highlight.iter());
    let xs = span(all().map(|p| p.0)).ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ys = span(all().map(|p| p.1)).ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    render(spec.size, |root| {
        let mut chart = builder(root)
            .build_cartesian_2d(padded_log(xs).log_scale(), padded_log(ys).log_scale())
            .map_err(draw_err)?;
        draw_mesh(&mut chart, &spec.x, &spec.y)?;
        draw_dots(
            &mut chart,
            &spec.series,
            &data,
            highlight,
            SeriesLabelPosition::UpperLeft,
        )
    })
}

/// Shade of a length zone in Fig. 4c,d.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ZoneShade {
    /// `L < Lc − ΔLc`: buckling is not observed.
    Dark,
    /// `L ∈ Lc ± ΔLc`: only part of the population buckles.
    Light,
}

/// A vertical band `from ≤ x ≤ to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zone {
    pub from: f64,
    pub to: f64,
    pub shade: ZoneShade,
}

/// Scatter over shaded zones with a dashed horizontal reference (Fig. 4c,d: f or η vs L,
/// reference from the logistic regression).
#[derive(Debug, Clone, PartialEq)]
pub struct ZonesScatter {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    pub zones: Vec<Zone>,
    pub reference_y: Option<f64>,
    pub highlight: Option<(f64, f64)>,
}

/// Draws [`ZonesScatter`]. Zone limits and the reference value are refused if non-finite; an
/// infinite-looking zone is expressed by a limit beyond the data (it is clipped to the axis).
pub fn zones_scatter(spec: &ZonesScatter) -> Result<String, FigureError> {
    const PANEL: &str = "zones_scatter";
    for z in &spec.zones {
        finite(PANEL, "zone start", z.from)?;
        finite(PANEL, "zone end", z.to)?;
    }
    if let Some(r) = spec.reference_y {
        finite(PANEL, "reference line", r)?;
    }
    let data: Vec<Vec<(f64, f64)>> = spec
        .series
        .iter()
        .map(|s| finite_points(&s.points))
        .collect();
    let highlight = spec
        .highlight
        .filter(|h| h.0.is_finite() && h.1.is_finite());
    let all = || data.iter().flatten().chain(highlight.iter());
    let (x0, x1) = span(all().map(|p| p.0)).ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ys = span(all().map(|p| p.1).chain(spec.reference_y))
        .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    // Zones ending inside the padded range extend it so their edge is visible.
    let xs = span(
        [x0, x1].into_iter().chain(
            spec.zones
                .iter()
                .flat_map(|z| [z.from, z.to])
                .filter(|v| (x0 - (x1 - x0)..=x1 + (x1 - x0)).contains(v)),
        ),
    )
    .unwrap_or((x0, x1));
    let xr = padded(xs, 0.05);
    let yr = super::common::from_zero(ys.1);
    let yr = if ys.0 < 0.0 { padded(ys, 0.08) } else { yr };
    render(spec.size, |root| {
        let mut chart = builder(root)
            .build_cartesian_2d(xr.clone(), yr.clone())
            .map_err(draw_err)?;
        let bands = spec.zones.iter().filter_map(|z| {
            let (a, b) = (z.from.min(z.to).max(xr.start), z.from.max(z.to).min(xr.end));
            let colour = match z.shade {
                ZoneShade::Dark => style::ZONE_DARK,
                ZoneShade::Light => style::ZONE_LIGHT,
            };
            (b > a).then(|| Rectangle::new([(a, yr.start), (b, yr.end)], colour.filled()))
        });
        chart.draw_series(bands).map_err(draw_err)?;
        draw_mesh(&mut chart, &spec.x, &spec.y)?;
        if let Some(r) = spec.reference_y {
            chart
                .draw_series(DashedLineSeries::new(
                    [(xr.start, r), (xr.end, r)],
                    DASH_PX.0,
                    DASH_PX.1,
                    style::INK.stroke_width(2),
                ))
                .map_err(draw_err)?;
        }
        draw_dots(
            &mut chart,
            &spec.series,
            &data,
            highlight,
            SeriesLabelPosition::UpperRight,
        )
    })
}

/// The point series of a scatter (legend entries for labelled ones) and the highlighted point
/// (the event of figure 4a, in red); shared by the linear and the log–log panels.
fn draw_dots<'a, 'b: 'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>,
    series: &[Series],
    data: &[Vec<(f64, f64)>],
    highlight: Option<(f64, f64)>,
    legend: SeriesLabelPosition,
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (s, pts) in series.iter().zip(data) {
        let c = s.colour;
        let anno = chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.mix(0.85).filled())))
            .map_err(draw_err)?;
        if !s.label.is_empty() {
            anno.label(s.label.clone()).legend(dot(c));
        }
    }
    if let Some(h) = highlight {
        chart
            .draw_series(std::iter::once(Circle::new(h, 6, style::FIT_RED.filled())))
            .map_err(draw_err)?;
    }
    if series.iter().any(|s| !s.label.is_empty()) {
        draw_legend(chart, legend)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::common::test_util::assert_panel;
    use super::*;

    fn series(label: &str, pts: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            colour: style::KAMPTONEMA_ANIMALE,
            points: pts,
        }
    }

    #[test]
    fn fit_panel_is_well_formed_and_skips_nan() {
        let spec = ScatterFit {
            size: Size::PANEL,
            x: Axis::new("Deflection", "µm"),
            y: Axis::new("Force", "nN"),
            series: vec![FitSeries {
                series: series(
                    "K. animale",
                    vec![
                        (0.0, 0.1),
                        (1.0, f64::NAN),
                        (2.0, 1.0),
                        (f64::INFINITY, 3.0),
                    ],
                ),
                fit: Some(LinearFit {
                    slope: 0.45,
                    intercept: 0.1,
                }),
            }],
            note: Some("k = 0.45 nN/µm".into()),
        };
        let svg = scatter_with_fit(&spec).unwrap();
        assert_panel(
            &svg,
            &["Deflection (µm)", "Force (nN)", "K. animale", "k = 0.45"],
        );
        // two finite points → exactly two data circles (legend marker is a third circle)
        assert_eq!(svg.matches("<circle").count(), 3);
    }

    #[test]
    fn fit_panel_refuses_nan_fit_and_all_nan_data() {
        let mut spec = ScatterFit {
            size: Size::PANEL,
            x: Axis::new("Deflection", "µm"),
            y: Axis::new("Force", "nN"),
            series: vec![FitSeries {
                series: series("", vec![(1.0, 1.0)]),
                fit: Some(LinearFit {
                    slope: f64::NAN,
                    intercept: 0.0,
                }),
            }],
            note: None,
        };
        assert!(matches!(
            scatter_with_fit(&spec),
            Err(FigureError::NonFinite { .. })
        ));
        spec.series[0].fit = None;
        spec.series[0].series.points = vec![(f64::NAN, 1.0)];
        assert!(matches!(
            scatter_with_fit(&spec),
            Err(FigureError::NoFiniteData { .. })
        ));
    }

    #[test]
    fn same_input_gives_identical_svg() {
        let spec = ScatterFit {
            size: Size::PANEL,
            x: Axis::new("x", "µm"),
            y: Axis::new("y", "nN"),
            series: vec![FitSeries {
                series: series(
                    "a",
                    (0..50).map(|i| (i as f64, (i as f64).sqrt())).collect(),
                ),
                fit: Some(LinearFit {
                    slope: 0.1,
                    intercept: 1.0,
                }),
            }],
            note: None,
        };
        assert_eq!(
            scatter_with_fit(&spec).unwrap(),
            scatter_with_fit(&spec).unwrap()
        );
    }

    #[test]
    fn series_labels_are_escaped_in_svg() {
        let spec = ScatterFit {
            size: Size::PANEL,
            x: Axis::new("x", "µm"),
            y: Axis::new("y", "nN"),
            series: vec![FitSeries {
                series: series("<script>", vec![(1.0, 1.0), (2.0, 2.0)]),
                fit: None,
            }],
            note: None,
        };
        let svg = scatter_with_fit(&spec).unwrap();
        assert!(!svg.contains("<script>"));
        assert!(svg.contains("&lt;script&gt;"));
    }

    #[test]
    fn log_log_skips_non_positive() {
        let spec = LogLogScatter {
            size: Size::PANEL,
            x: Axis::new("η", "nN s/µm²"),
            y: Axis::new("f/v", "nN s/µm²"),
            series: vec![series(
                "a",
                vec![(1.0, 2.0), (-1.0, 2.0), (0.0, 1.0), (10.0, 20.0)],
            )],
            highlight: Some((3.0, 4.0)),
        };
        let svg = log_log_scatter(&spec).unwrap();
        assert_panel(&svg, &["η (nN s/µm²)", "f/v (nN s/µm²)"]);
        // 2 data + 1 highlight + 1 legend marker
        assert_eq!(svg.matches("<circle").count(), 4);
        let none = LogLogScatter {
            series: vec![series("a", vec![(-1.0, 1.0)])],
            highlight: None,
            ..spec
        };
        assert!(log_log_scatter(&none).is_err());
    }

    #[test]
    fn zones_panel_draws_bands_and_refuses_nan_reference() {
        let mut spec = ZonesScatter {
            size: Size::PANEL,
            x: Axis::new("Length L", "µm"),
            y: Axis::new("Active force f", "nN/µm"),
            series: vec![series("", vec![(300.0, 1.0), (500.0, 2.0)])],
            zones: vec![
                Zone {
                    from: 0.0,
                    to: 200.0,
                    shade: ZoneShade::Dark,
                },
                Zone {
                    from: 200.0,
                    to: 350.0,
                    shade: ZoneShade::Light,
                },
            ],
            reference_y: Some(1.5),
            highlight: Some((400.0, 1.2)),
        };
        let svg = zones_scatter(&spec).unwrap();
        assert_panel(&svg, &["Length L (µm)", "Active force f (nN/µm)"]);
        assert!(
            svg.contains(&style::hex(style::ZONE_DARK))
                || svg.contains("rgb(189,189,189)")
                || svg.contains("#BDBDBD")
        );
        spec.reference_y = Some(f64::NAN);
        assert!(zones_scatter(&spec).is_err());
    }
}
