//! Plumbing shared by the chart functions: axis labels with units, data filtering, ranges,
//! the SVG canvas and the house-style mesh and legend.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;

use crate::figures::FigureError;
use crate::figures::error::draw_err;
use crate::figures::style::{self, Size};

/// An axis label: the quantity and its unit, rendered as "quantity (unit)".
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub quantity: String,
    /// Empty only for dimensionless quantities, see [`Axis::dimensionless`].
    pub unit: String,
}

impl Axis {
    pub fn new(quantity: impl Into<String>, unit: impl Into<String>) -> Self {
        Axis {
            quantity: quantity.into(),
            unit: unit.into(),
        }
    }

    /// A quantity without unit (a frequency, an angle ratio); labelled as such so a missing unit
    /// is always a visible choice, never an omission.
    pub fn dimensionless(quantity: impl Into<String>) -> Self {
        Axis::new(quantity, "")
    }

    pub fn label(&self) -> String {
        if self.unit.is_empty() {
            self.quantity.clone()
        } else {
            format!("{} ({})", self.quantity, self.unit)
        }
    }
}

/// A labelled set of points in one colour.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub colour: RGBColor,
    pub points: Vec<(f64, f64)>,
}

/// The points of `points` whose both coordinates are finite (the skip rule of the toolkit).
pub(crate) fn finite_points(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points
        .iter()
        .copied()
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

/// The smallest and largest finite value, or `None` if there is none.
pub(crate) fn span(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A linear axis range around `(lo, hi)` padded by `frac` of its width on both sides; a
/// degenerate span is widened so the axis still has extent.
pub(crate) fn padded((lo, hi): (f64, f64), frac: f64) -> Range<f64> {
    let w = hi - lo;
    if w > 0.0 {
        (lo - frac * w)..(hi + frac * w)
    } else {
        let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - d)..(hi + d)
    }
}

/// A logarithmic axis range around positive `(lo, hi)`, padded by a factor.
pub(crate) fn padded_log((lo, hi): (f64, f64)) -> Range<f64> {
    let (a, b) = if hi > lo {
        (lo / 1.5, hi * 1.5)
    } else {
        (lo / 3.0, hi * 3.0)
    };
    // A log axis shows tick labels only at powers of ten: reach down to one when the range
    // holds none (a narrow range such as 1.7–2.0 × 10⁻⁴ s would otherwise be unlabelled).
    let below = 10f64.powf(a.log10().floor());
    if below * 10.0 > b {
        (below / 2.0)..(below * 20.0)
    } else {
        a..b
    }
}

/// Range starting at zero (bars, frequencies, positive-only quantities).
pub(crate) fn from_zero(hi: f64) -> Range<f64> {
    if hi > 0.0 { 0.0..hi * 1.08 } else { 0.0..1.0 }
}

/// The drawing area every chart draws into.
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Creates the SVG canvas, hands it to `draw`, and returns the finished document.
pub(crate) fn render(
    size: Size,
    draw: impl FnOnce(&Area<'_>) -> Result<(), FigureError>,
) -> Result<String, FigureError> {
    let (w, h) = size.checked()?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// Pixel sizes of the label areas that fit the house fonts.
pub(crate) const X_LABEL_AREA: u32 = 56;
pub(crate) const Y_LABEL_AREA: u32 = 72;
pub(crate) const MARGIN: u32 = 14;

/// A chart builder with the house margins on `area`.
pub(crate) fn builder<'a, 'b>(area: &'a Area<'b>) -> ChartBuilder<'a, 'b, SVGBackend<'b>> {
    let mut b = ChartBuilder::on(area);
    b.margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    b
}

/// Draws axes, ticks and axis labels in the house style (no grid: paper figures have none).
pub(crate) fn draw_mesh<X, Y>(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    x: &Axis,
    y: &Axis,
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    draw_mesh_parts(chart, Some(x), Some(y), 6, f64::NEG_INFINITY)
}

/// [`draw_mesh`] where an axis description may be left to the caller (`None`: no description
/// for x, no axis at all for y — the right half of a broken axis), with `x_ticks` tick labels
/// and none below `hide_x_below` (the tail's first tick would collide with the break).
pub(crate) fn draw_mesh_parts<X, Y>(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    x: Option<&Axis>,
    y: Option<&Axis>,
    x_ticks: usize,
    hide_x_below: f64,
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    // Tick values are computed in floating point, so a tick meant to be 0 can arrive as 1e-16;
    // anything that small relative to the axis span is printed as 0.
    // Only an axis that reaches zero can have a zero tick: a log axis (all positive) keeps its
    // tiny ticks (10⁻¹⁴ is not 0 on an error axis).
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let snap_w = |r: &Range<f64>| {
        if r.start.min(r.end) <= 0.0 {
            (r.end - r.start).abs()
        } else {
            0.0
        }
    };
    let (xw, yw) = (snap_w(&xr), snap_w(&yr));
    let xfmt = move |v: &f64| {
        if *v < hide_x_below {
            String::new()
        } else {
            style::tick_label(if v.abs() < 1e-9 * xw { 0.0 } else { *v })
        }
    };
    let yfmt = move |v: &f64| style::tick_label(if v.abs() < 1e-9 * yw { 0.0 } else { *v });
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .x_labels(x_ticks)
        .y_labels(6)
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(style::font(style::TICK_PX))
        .axis_desc_style(style::font(style::LABEL_PX))
        .axis_style(style::INK.stroke_width(1));
    if let Some(x) = x {
        mesh.x_desc(x.label());
    }
    match y {
        Some(y) => {
            mesh.y_desc(y.label());
        }
        None => {
            mesh.disable_y_axis();
        }
    }
    mesh.draw().map_err(draw_err)
}

/// Draws the legend of labelled series, if any series carried a label.
pub(crate) fn draw_legend<'a, 'b: 'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(position)
        .label_font(style::font(style::LEGEND_PX))
        .background_style(WHITE.mix(0.85))
        .border_style(style::INK.mix(0.4))
        .draw()
        .map_err(draw_err)
}

/// A filled circle marker for legends and data points.
pub(crate) fn dot(c: RGBColor) -> impl Fn((i32, i32)) -> Circle<(i32, i32), i32> {
    move |(x, y)| Circle::new((x + 10, y), 4, c.filled())
}

/// The dash pattern of model curves (logistic fit, Lc lines): dash and gap in pixels.
pub(crate) const DASH_PX: (u32, u32) = (8, 5);

#[cfg(test)]
pub(crate) mod test_util {
    use crate::figures::check::check_svg;

    /// The structural check every chart test applies: well-formed, labels present, no NaN.
    pub(crate) fn assert_panel(svg: &str, labels: &[&str]) {
        if let Err(e) = check_svg(svg) {
            panic!("malformed SVG: {e}\n{}", &svg[..svg.len().min(2000)]);
        }
        for l in labels {
            assert!(svg.contains(l), "label {l:?} missing from SVG");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_label_carries_unit() {
        assert_eq!(Axis::new("Force", "nN").label(), "Force (nN)");
        assert_eq!(
            Axis::dimensionless("Buckling frequency").label(),
            "Buckling frequency"
        );
    }

    #[test]
    fn non_finite_points_are_dropped_and_ranges_ignore_them() {
        let p = finite_points(&[
            (1.0, 2.0),
            (f64::NAN, 1.0),
            (3.0, f64::INFINITY),
            (4.0, 5.0),
        ]);
        assert_eq!(p, vec![(1.0, 2.0), (4.0, 5.0)]);
        assert_eq!(
            span([3.0, f64::NAN, -1.0, f64::NEG_INFINITY]),
            Some((-1.0, 3.0))
        );
        assert_eq!(span([f64::NAN]), None);
        let r = padded((2.0, 2.0), 0.05);
        assert!(r.start < 2.0 && r.end > 2.0);
    }
}
