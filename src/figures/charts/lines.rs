//! Line panels: median lines with inter-quartile bands plus points with error bars (Fig. 3g),
//! several curves in one frame (Fig. S5 profiles, S6b angles), trajectories past an obstacle
//! (Fig. S6a), and error versus wall time of a solver with its default marked (report).

use std::ops::Range;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::common::{
    Axis, DASH_PX, MARGIN, Series, X_LABEL_AREA, Y_LABEL_AREA, builder, dot, draw_legend,
    draw_mesh, finite_points, padded, padded_log, render, span,
};
use crate::figures::FigureError;
use crate::figures::error::{draw_err, finite};
use crate::figures::style::{self, Size};

/// Lc(v0) of one species: median and inter-quartile range sampled at `x`.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    pub label: String,
    pub colour: RGBColor,
    pub x: Vec<f64>,
    pub median: Vec<f64>,
    pub q25: Vec<f64>,
    pub q75: Vec<f64>,
}

/// A point with an asymmetric vertical error bar (the one-regressor Lc at the mean velocity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorPoint {
    pub colour: RGBColor,
    pub x: f64,
    pub y: f64,
    pub y_low: f64,
    pub y_high: f64,
}

/// Fig. 3g.
#[derive(Debug, Clone, PartialEq)]
pub struct BandLines {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub bands: Vec<Band>,
    pub points: Vec<ErrorPoint>,
}

/// Draws [`BandLines`]. Samples with any non-finite value are skipped; bands whose vectors
/// differ in length are refused; error points must be finite.
pub fn band_lines(spec: &BandLines) -> Result<String, FigureError> {
    const PANEL: &str = "band_lines";
    let mut rows: Vec<Vec<(f64, f64, f64, f64)>> = Vec::new();
    for b in &spec.bands {
        let n = b.x.len();
        if b.median.len() != n || b.q25.len() != n || b.q75.len() != n {
            return Err(FigureError::InvalidParameter {
                panel: PANEL,
                reason: format!("band '{}': x, median, q25, q75 lengths differ", b.label),
            });
        }
        rows.push(
            (0..n)
                .map(|i| (b.x[i], b.median[i], b.q25[i], b.q75[i]))
                .filter(|r| {
                    r.0.is_finite() && r.1.is_finite() && r.2.is_finite() && r.3.is_finite()
                })
                .collect(),
        );
    }
    for p in &spec.points {
        for (what, v) in [
            ("error point x", p.x),
            ("error point y", p.y),
            ("error bar low", p.y_low),
            ("error bar high", p.y_high),
        ] {
            finite(PANEL, what, v)?;
        }
    }
    let xs = span(
        rows.iter()
            .flatten()
            .map(|r| r.0)
            .chain(spec.points.iter().map(|p| p.x)),
    )
    .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ys = span(
        rows.iter()
            .flatten()
            .flat_map(|r| [r.2, r.3])
            .chain(spec.points.iter().flat_map(|p| [p.y_low, p.y_high])),
    )
    .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    render(spec.size, |root| {
        let mut chart = builder(root)
            .build_cartesian_2d(padded(xs, 0.04), padded(ys, 0.08))
            .map_err(draw_err)?;
        draw_mesh(&mut chart, &spec.x, &spec.y)?;
        for (b, r) in spec.bands.iter().zip(&rows) {
            if r.is_empty() {
                continue;
            }
            let outline: Vec<(f64, f64)> = r
                .iter()
                .map(|s| (s.0, s.3))
                .chain(r.iter().rev().map(|s| (s.0, s.2)))
                .collect();
            chart
                .draw_series(std::iter::once(Polygon::new(
                    outline,
                    b.colour.mix(0.22).filled(),
                )))
                .map_err(draw_err)?;
            let c = b.colour;
            let anno = chart
                .draw_series(LineSeries::new(
                    r.iter().map(|s| (s.0, s.1)),
                    c.stroke_width(2),
                ))
                .map_err(draw_err)?;
            if !b.label.is_empty() {
                anno.label(b.label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
                });
            }
        }
        for p in &spec.points {
            let ink = p.colour.stroke_width(2);
            let cap = 0.01 * (xs.1 - xs.0).max(f64::MIN_POSITIVE);
            chart
                .draw_series([
                    PathElement::new(vec![(p.x, p.y_low), (p.x, p.y_high)], ink),
                    PathElement::new(vec![(p.x - cap, p.y_low), (p.x + cap, p.y_low)], ink),
                    PathElement::new(vec![(p.x - cap, p.y_high), (p.x + cap, p.y_high)], ink),
                ])
                .map_err(draw_err)?;
            chart
                .draw_series(std::iter::once(Circle::new(
                    (p.x, p.y),
                    5,
                    p.colour.filled(),
                )))
                .map_err(draw_err)?;
        }
        if spec.bands.iter().any(|b| !b.label.is_empty()) {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    })
}

/// One curve of a multi-line panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub series: Series,
    pub dashed: bool,
}

/// Fig. S5 (filament profiles at several times), S6b (front–mid–end angle vs time).
#[derive(Debug, Clone, PartialEq)]
pub struct MultiLine {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub curves: Vec<Curve>,
    /// Same length per unit on both axes (for shapes in the plane).
    pub equal_aspect: bool,
}

/// Splits a polyline at non-finite points, so a gap is left instead of a jump.
pub(crate) fn segments(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            if let Some(last) = out.last_mut() {
                last.push((x, y));
            }
        } else if out.last().is_some_and(|s| !s.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// Widens one of the ranges so one data unit spans the same pixels on both axes.
pub(crate) fn equal_aspect(xr: Range<f64>, yr: Range<f64>, size: Size) -> (Range<f64>, Range<f64>) {
    let pw = (size.width_px.saturating_sub(Y_LABEL_AREA + 2 * MARGIN)).max(1) as f64;
    let ph = (size.height_px.saturating_sub(X_LABEL_AREA + 2 * MARGIN)).max(1) as f64;
    let (dx, dy) = (xr.end - xr.start, yr.end - yr.start);
    let per_px = (dx / pw).max(dy / ph);
    let (cx, cy) = ((xr.start + xr.end) / 2.0, (yr.start + yr.end) / 2.0);
    let (hx, hy) = (per_px * pw / 2.0, per_px * ph / 2.0);
    ((cx - hx)..(cx + hx), (cy - hy)..(cy + hy))
}

/// Draws [`MultiLine`].
pub fn multi_line(spec: &MultiLine) -> Result<String, FigureError> {
    draw_lines(spec, &[], "multi_line", true)
}

fn draw_lines(
    spec: &MultiLine,
    obstacles: &[Vec<(f64, f64)>],
    panel: &'static str,
    legend: bool,
) -> Result<String, FigureError> {
    let segs: Vec<Vec<Vec<(f64, f64)>>> = spec
        .curves
        .iter()
        .map(|c| segments(&c.series.points))
        .collect();
    let obstacle_pts: Vec<(f64, f64)> = obstacles.iter().flat_map(|o| finite_points(o)).collect();
    let all = || segs.iter().flatten().flatten().chain(&obstacle_pts);
    let xs = span(all().map(|p| p.0)).ok_or(FigureError::NoFiniteData { panel })?;
    let ys = span(all().map(|p| p.1)).ok_or(FigureError::NoFiniteData { panel })?;
    let (mut xr, mut yr) = (padded(xs, 0.04), padded(ys, 0.06));
    if spec.equal_aspect {
        (xr, yr) = equal_aspect(xr, yr, spec.size);
    }
    render(spec.size, |root| {
        let mut chart = builder(root).build_cartesian_2d(xr, yr).map_err(draw_err)?;
        draw_mesh(&mut chart, &spec.x, &spec.y)?;
        for o in obstacles {
            for seg in segments(o) {
                chart
                    .draw_series(LineSeries::new(
                        seg,
                        RGBColor(0x80, 0x80, 0x80).stroke_width(6),
                    ))
                    .map_err(draw_err)?;
            }
        }
        for (c, ss) in spec.curves.iter().zip(&segs) {
            let colour = c.series.colour;
            for (k, seg) in ss.iter().enumerate() {
                let style = colour.stroke_width(2);
                let anno = if c.dashed {
                    chart
                        .draw_series(DashedLineSeries::new(
                            seg.clone(),
                            DASH_PX.0,
                            DASH_PX.1,
                            style,
                        ))
                        .map_err(draw_err)?
                } else {
                    chart
                        .draw_series(LineSeries::new(seg.clone(), style))
                        .map_err(draw_err)?
                };
                if k == 0 && legend && !c.series.label.is_empty() {
                    // The swatch is drawn as the curve is: a dashed curve gets a dashed one.
                    let dashed = c.dashed;
                    anno.label(c.series.label.clone()).legend(move |(x, y)| {
                        let (on, off) = if dashed { DASH_PX } else { (24, 0) };
                        plotters::element::DashedPathElement::new(
                            vec![(x, y), (x + 24, y)],
                            on,
                            off,
                            colour.stroke_width(2),
                        )
                    });
                }
            }
        }
        if !legend {
            // trajectories: start hollow, end filled
            for (c, ss) in spec.curves.iter().zip(&segs) {
                let colour = c.series.colour;
                if let (Some(first), Some(last)) = (
                    ss.first().and_then(|s| s.first()),
                    ss.last().and_then(|s| s.last()),
                ) {
                    let anno = chart
                        .draw_series([
                            Circle::new(*first, 4, colour.stroke_width(2)),
                            Circle::new(*last, 4, colour.filled()),
                        ])
                        .map_err(draw_err)?;
                    if !c.series.label.is_empty() {
                        anno.label(c.series.label.clone()).legend(dot(colour));
                    }
                }
            }
        }
        if spec.curves.iter().any(|c| !c.series.label.is_empty()) {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    })
}

/// Fig. S6a: trajectories (e.g. of the chain head) and the obstacle walls, equal aspect.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectories {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub paths: Vec<Series>,
    pub obstacles: Vec<Vec<(f64, f64)>>,
}

/// Draws [`Trajectories`]: each path with a hollow start and a filled end marker.
pub fn trajectories(spec: &Trajectories) -> Result<String, FigureError> {
    let as_lines = MultiLine {
        size: spec.size,
        x: spec.x.clone(),
        y: spec.y.clone(),
        curves: spec
            .paths
            .iter()
            .map(|s| Curve {
                series: s.clone(),
                dashed: false,
            })
            .collect(),
        equal_aspect: true,
    };
    draw_lines(&as_lines, &spec.obstacles, "trajectories", false)
}

/// One solver's accuracy–cost curve: `(wall_time_s, error)` per setting, `default_index`
/// pointing at the setting the workflow uses.
#[derive(Debug, Clone, PartialEq)]
pub struct AccuracyCurve {
    pub label: String,
    pub colour: RGBColor,
    pub points: Vec<(f64, f64)>,
    pub default_index: usize,
}

/// "Accuracy costs time": error against a converged reference versus wall time, log–log.
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorVsTime {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub curves: Vec<AccuracyCurve>,
}

/// Draws [`ErrorVsTime`]. Points that are non-finite or non-positive are skipped, except the
/// default setting: a report that cannot show the default is refused.
pub fn error_vs_time(spec: &ErrorVsTime) -> Result<String, FigureError> {
    const PANEL: &str = "error_vs_time";
    let ok = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite() && p.0 > 0.0 && p.1 > 0.0;
    let mut defaults = Vec::new();
    for c in &spec.curves {
        match c.points.get(c.default_index) {
            Some(p) if ok(p) => defaults.push(*p),
            other => {
                return Err(FigureError::InvalidParameter {
                    panel: PANEL,
                    reason: format!(
                        "solver '{}': default setting #{} is {other:?}, not a positive finite point",
                        c.label, c.default_index
                    ),
                });
            }
        }
    }
    let data: Vec<Vec<(f64, f64)>> = spec
        .curves
        .iter()
        .map(|c| c.points.iter().copied().filter(ok).collect())
        .collect();
    let xs = span(data.iter().flatten().map(|p| p.0))
        .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ys = span(data.iter().flatten().map(|p| p.1))
        .ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    render(spec.size, |root| {
        let mut chart = builder(root)
            .build_cartesian_2d(padded_log(xs).log_scale(), padded_log(ys).log_scale())
            .map_err(draw_err)?;
        draw_mesh(&mut chart, &spec.x, &spec.y)?;
        for ((c, pts), d) in spec.curves.iter().zip(&data).zip(&defaults) {
            let colour = c.colour;
            let mut sorted = pts.clone();
            sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
            chart
                .draw_series(LineSeries::new(sorted, colour.stroke_width(2)))
                .map_err(draw_err)?;
            let anno = chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(draw_err)?;
            if !c.label.is_empty() {
                anno.label(c.label.clone()).legend(dot(colour));
            }
            // ring and label are offset in pixels from the point, so they never cover it
            let marker = EmptyElement::at(*d)
                + Circle::new((0, 0), 9, style::INK.stroke_width(2))
                + Text::new(
                    "default".to_string(),
                    (10, -10),
                    style::font(style::LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Bottom)),
                );
            chart
                .draw_series(std::iter::once(marker))
                .map_err(draw_err)?;
        }
        if spec.curves.iter().any(|c| !c.label.is_empty()) {
            draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::common::test_util::assert_panel;
    use super::*;

    #[test]
    fn segments_break_at_nan() {
        let s = segments(&[
            (0.0, 0.0),
            (1.0, 1.0),
            (f64::NAN, 0.0),
            (2.0, 2.0),
            (3.0, f64::INFINITY),
        ]);
        assert_eq!(s, vec![vec![(0.0, 0.0), (1.0, 1.0)], vec![(2.0, 2.0)]]);
    }

    #[test]
    fn equal_aspect_gives_equal_scale() {
        let size = Size::PANEL;
        let (xr, yr) = equal_aspect(0.0..10.0, 0.0..1.0, size);
        let pw = (size.width_px - Y_LABEL_AREA - 2 * MARGIN) as f64;
        let ph = (size.height_px - X_LABEL_AREA - 2 * MARGIN) as f64;
        let (sx, sy) = ((xr.end - xr.start) / pw, (yr.end - yr.start) / ph);
        assert!((sx - sy).abs() < 1e-12 * sx);
        assert!(xr.start <= 0.0 && xr.end >= 10.0 && yr.start <= 0.0 && yr.end >= 1.0);
    }

    #[test]
    fn band_lines_well_formed_and_refuse_mismatch() {
        let mut spec = BandLines {
            size: Size::PANEL,
            x: Axis::new("Velocity v₀", "µm/s"),
            y: Axis::new("Critical length Lc", "µm"),
            bands: vec![Band {
                label: "K. animale".into(),
                colour: style::KAMPTONEMA_ANIMALE,
                x: vec![0.5, 1.0, 1.5, 2.0],
                median: vec![200.0, 220.0, f64::NAN, 260.0],
                q25: vec![180.0, 200.0, 210.0, 230.0],
                q75: vec![220.0, 240.0, 250.0, 290.0],
            }],
            points: vec![ErrorPoint {
                colour: style::KAMPTONEMA_ANIMALE,
                x: 1.2,
                y: 230.0,
                y_low: 200.0,
                y_high: 260.0,
            }],
        };
        assert_panel(
            &band_lines(&spec).unwrap(),
            &[
                "Velocity v₀ (µm/s)",
                "Critical length Lc (µm)",
                "K. animale",
            ],
        );
        spec.points[0].y_high = f64::NAN;
        assert!(band_lines(&spec).is_err());
        spec.points.clear();
        spec.bands[0].q25.pop();
        assert!(matches!(
            band_lines(&spec),
            Err(FigureError::InvalidParameter { .. })
        ));
    }

    #[test]
    fn multi_line_and_trajectories() {
        let s = |label: &str, k: f64| Series {
            label: label.into(),
            colour: style::categorical(k as usize),
            points: (0..50)
                .map(|i| (i as f64, (i as f64 * 0.1 * k).sin()))
                .collect(),
        };
        let spec = MultiLine {
            size: Size::PANEL,
            x: Axis::new("Time t", "τ"),
            y: Axis::new("Front–mid–end angle", "rad"),
            curves: vec![
                Curve {
                    series: s("L = 10σ", 1.0),
                    dashed: false,
                },
                Curve {
                    series: s("L = 100σ", 2.0),
                    dashed: true,
                },
            ],
            equal_aspect: false,
        };
        assert_panel(
            &multi_line(&spec).unwrap(),
            &["Time t (τ)", "Front–mid–end angle (rad)", "L = 100σ"],
        );
        let t = Trajectories {
            size: Size::PANEL,
            x: Axis::new("x", "σ"),
            y: Axis::new("y", "σ"),
            paths: vec![s("21 beads", 1.0)],
            obstacles: vec![vec![(40.0, -5.0), (50.0, 0.0), (40.0, 5.0)]],
        };
        let svg = trajectories(&t).unwrap();
        assert_panel(&svg, &["x (σ)", "y (σ)", "21 beads"]);
        let empty = MultiLine {
            curves: vec![Curve {
                series: Series {
                    label: String::new(),
                    colour: style::INK,
                    points: vec![(f64::NAN, 0.0)],
                },
                dashed: false,
            }],
            ..spec
        };
        assert!(multi_line(&empty).is_err());
    }

    #[test]
    fn error_vs_time_marks_default_and_refuses_missing_default() {
        let mut spec = ErrorVsTime {
            size: Size::PANEL,
            x: Axis::new("Wall time", "s"),
            y: Axis::dimensionless("Relative error"),
            curves: vec![AccuracyCurve {
                label: "Kirchhoff MOL".into(),
                colour: style::categorical(0),
                points: vec![(1e-3, 1e-2), (1e-2, 1e-4), (1e-1, 1e-6), (1.0, 0.0)],
                default_index: 1,
            }],
        };
        let svg = error_vs_time(&spec).unwrap();
        assert_panel(
            &svg,
            &[
                "Wall time (s)",
                "Relative error",
                "default",
                "Kirchhoff MOL",
            ],
        );
        spec.curves[0].default_index = 3; // error 0 cannot sit on a log axis
        assert!(error_vs_time(&spec).is_err());
        spec.curves[0].default_index = 9;
        assert!(error_vs_time(&spec).is_err());
    }
}
