//! Two classes of events in one scatter, dark and light, with a median line
//! (Fig. 3e,f: velocity v0 vs length L, buckled dark, not buckled light, Lc(v0) in black).

use plotters::prelude::*;

use super::broken::{BreakLayout, BrokenAxis, LinChart, draw_with_optional_break, within};
use super::common::{Axis, finite_points, padded, render, span};
use crate::figures::FigureError;
use crate::figures::error::draw_err;
use crate::figures::style::{self, Size};

/// Fig. 3e,f. `dark` and `light` are the two event classes; `median_line` is drawn as a black
/// polyline in data order (for Lc(v0): points `(Lc(v0), v0)`).
#[derive(Debug, Clone, PartialEq)]
pub struct TwoClassScatter {
    pub size: Size,
    pub x: Axis,
    pub y: Axis,
    pub colour: RGBColor,
    pub dark: Vec<(f64, f64)>,
    pub dark_label: String,
    pub light: Vec<(f64, f64)>,
    pub light_label: String,
    pub median_line: Vec<(f64, f64)>,
    pub broken: Option<BrokenAxis>,
}

/// Draws [`TwoClassScatter`]; the legend sits in the first (left) part.
pub fn two_class_scatter(spec: &TwoClassScatter) -> Result<String, FigureError> {
    const PANEL: &str = "two_class_scatter";
    let dark = finite_points(&spec.dark);
    let light = finite_points(&spec.light);
    let line = finite_points(&spec.median_line);
    let pts = || dark.iter().chain(&light);
    let xs = span(pts().map(|p| p.0)).ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ys = span(pts().map(|p| p.1)).ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let dark_c = spec.colour;
    let light_c = style::lighten(spec.colour, 0.6);
    render(spec.size, |root| {
        draw_with_optional_break(
            root,
            BreakLayout {
                panel: PANEL,
                broken: spec.broken.as_ref(),
                full: padded(xs, 0.03),
                yr: padded(ys, 0.08),
                x: &spec.x,
                y: &spec.y,
                legend: Some(SeriesLabelPosition::UpperRight),
            },
            |chart, r, first| {
                // light first so the buckled (dark) events stay visible where they overlap
                let a = chart
                    .draw_series(
                        one_per_pixel(chart, within(&light, &r))
                            .into_iter()
                            .map(|p| Circle::new(p, 3, light_c.filled())),
                    )
                    .map_err(draw_err)?;
                if first {
                    a.label(spec.light_label.clone())
                        .legend(move |(x, y)| Circle::new((x + 8, y), 4, light_c.filled()));
                }
                let a = chart
                    .draw_series(
                        one_per_pixel(chart, within(&dark, &r))
                            .into_iter()
                            .map(|p| Circle::new(p, 3, dark_c.filled())),
                    )
                    .map_err(draw_err)?;
                if first {
                    a.label(spec.dark_label.clone())
                        .legend(move |(x, y)| Circle::new((x + 8, y), 4, dark_c.filled()));
                }
                let seg: Vec<(f64, f64)> = within(&line, &r);
                chart
                    .draw_series(LineSeries::new(seg, style::INK.stroke_width(2)))
                    .map_err(draw_err)?;
                Ok(())
            },
        )
    })
}

/// The points of one class, the first of each that lands on the same output pixel. The SVG
/// backend writes integer pixel coordinates, so later points there would draw the very same
/// circle again in the same colour: leaving them out changes no pixel of the figure, and keeps a
/// species with a million events at one circle per occupied pixel instead of a 90 MB panel.
fn one_per_pixel(chart: &LinChart<'_, '_>, points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let mut seen = std::collections::HashSet::with_capacity(points.len().min(1 << 16));
    points
        .into_iter()
        .filter(|p| seen.insert(chart.backend_coord(p)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::super::common::test_util::assert_panel;
    use super::*;

    #[test]
    fn two_classes_with_median_line() {
        let spec = TwoClassScatter {
            size: Size::WIDE,
            x: Axis::new("Filament length L", "µm"),
            y: Axis::new("Velocity v₀", "µm/s"),
            colour: style::KAMPTONEMA_ANIMALE,
            dark: vec![(300.0, 1.0), (350.0, 2.0), (f64::NAN, 1.0), (700.0, 1.5)],
            dark_label: "buckled".into(),
            light: vec![(100.0, 1.0), (150.0, f64::INFINITY)],
            light_label: "not buckled".into(),
            median_line: vec![(200.0, 0.5), (260.0, 2.5)],
            broken: Some(BrokenAxis::at(0.0, 500.0, 800.0)),
        };
        let svg = two_class_scatter(&spec).unwrap();
        assert_panel(
            &svg,
            &[
                "Filament length L (µm)",
                "Velocity v₀ (µm/s)",
                "buckled",
                "not buckled",
            ],
        );
        // 4 finite events + 2 legend markers
        assert_eq!(svg.matches("<circle").count(), 6);
    }

    /// Events on the same pixel draw one circle, and the SVG is otherwise the same text: the
    /// figure a million events give is the figure their distinct pixels give.
    #[test]
    fn coincident_pixels_draw_once_and_change_nothing() {
        let base = TwoClassScatter {
            size: Size::WIDE,
            x: Axis::new("Filament length L", "µm"),
            y: Axis::new("Velocity v₀", "µm/s"),
            colour: style::KAMPTONEMA_ANIMALE,
            dark: vec![(300.0, 1.0), (350.0, 2.0)],
            dark_label: "buckled".into(),
            light: vec![(100.0, 1.0), (150.0, 1.5)],
            light_label: "not buckled".into(),
            median_line: vec![(200.0, 0.5), (260.0, 2.5)],
            broken: None,
        };
        let mut crowded = base.clone();
        // 1e-6 of the span apart: far below a pixel
        for k in 1..1000 {
            crowded.dark.push((300.0 + 1e-9 * f64::from(k), 1.0));
            crowded.light.push((150.0, 1.5 - 1e-9 * f64::from(k)));
        }
        let (a, b) = (
            two_class_scatter(&base).unwrap(),
            two_class_scatter(&crowded).unwrap(),
        );
        assert_eq!(a, b);
        assert_eq!(b.matches("<circle").count(), 6);
    }
}
