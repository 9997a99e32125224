//! A horizontal axis broken into two ranges drawn side by side (Fig. 3b,c,e,f: "axes are
//! broken around L = 2·Lc to emphasize the critical region").

use std::ops::Range;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::common::{Area, Axis, MARGIN, X_LABEL_AREA, Y_LABEL_AREA, draw_legend, draw_mesh_parts};
use crate::figures::FigureError;
use crate::figures::error::{draw_err, finite};
use crate::figures::style;

/// Two x ranges shown side by side: `left` (the critical region, wide) and `right` (the tail,
/// compressed), with `left_fraction` of the plotting width given to `left`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrokenAxis {
    pub left: (f64, f64),
    pub right: (f64, f64),
    pub left_fraction: f64,
}

impl BrokenAxis {
    /// Breaks `[lo, hi]` at `at` (e.g. 2·Lc), giving the left part 3/4 of the width.
    pub fn at(lo: f64, at: f64, hi: f64) -> Self {
        BrokenAxis {
            left: (lo, at),
            right: (at, hi),
            left_fraction: 0.75,
        }
    }

    fn validate(&self, panel: &'static str) -> Result<(), FigureError> {
        for (what, v) in [
            ("broken axis left start", self.left.0),
            ("broken axis left end", self.left.1),
            ("broken axis right start", self.right.0),
            ("broken axis right end", self.right.1),
            ("broken axis left fraction", self.left_fraction),
        ] {
            finite(panel, what, v)?;
        }
        let ordered = self.left.0 < self.left.1
            && self.left.1 <= self.right.0
            && self.right.0 < self.right.1
            && self.left_fraction > 0.05
            && self.left_fraction < 0.95;
        if ordered {
            Ok(())
        } else {
            Err(FigureError::InvalidParameter {
                panel,
                reason: format!(
                    "broken axis ranges {:?} | {:?} must be increasing and disjoint, fraction in (0.05, 0.95)",
                    self.left, self.right
                ),
            })
        }
    }
}

pub(crate) type LinChart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Gap between the two halves, in pixels; the break marks sit in it.
const GAP_PX: u32 = 12;

/// What [`draw_with_optional_break`] lays out: the axes and ranges of the panel.
pub(crate) struct BreakLayout<'a> {
    pub panel: &'static str,
    pub broken: Option<&'a BrokenAxis>,
    /// The x range when the axis is not broken.
    pub full: Range<f64>,
    pub yr: Range<f64>,
    pub x: &'a Axis,
    pub y: &'a Axis,
    pub legend: Option<SeriesLabelPosition>,
}

/// Lays out one chart (`broken == None`, x over `full`) or two side by side, and calls `part`
/// once per chart with the x range it shows (and whether it is the first, which carries the
/// legend at `legend`); data outside that range must be left out by
/// `part` (plotters does not clip).
pub(crate) fn draw_with_optional_break(
    root: &Area<'_>,
    layout: BreakLayout<'_>,
    mut part: impl FnMut(&mut LinChart<'_, '_>, Range<f64>, bool) -> Result<(), FigureError>,
) -> Result<(), FigureError> {
    let BreakLayout {
        panel,
        broken,
        full,
        yr,
        x,
        y,
        legend,
    } = layout;
    let Some(b) = broken else {
        let mut chart = super::common::builder(root)
            .build_cartesian_2d(full.clone(), yr)
            .map_err(draw_err)?;
        draw_mesh_parts(&mut chart, Some(x), Some(y), 6, f64::NEG_INFINITY)?;
        part(&mut chart, full, true)?;
        if let Some(pos) = legend {
            draw_legend(&mut chart, pos)?;
        }
        return Ok(());
    };
    b.validate(panel)?;
    let (w, h) = root.dim_in_pixel();
    let plot_w = w.saturating_sub(Y_LABEL_AREA + 2 * MARGIN + GAP_PX) as f64;
    let split = Y_LABEL_AREA + MARGIN + (plot_w * b.left_fraction).round() as u32;
    let (left_area, right_area) = root.split_horizontally(split);
    let mut left = ChartBuilder::on(&left_area)
        .margin_top(MARGIN)
        .margin_bottom(MARGIN)
        .margin_left(MARGIN)
        .margin_right(0)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(b.left.0..b.left.1, yr.clone())
        .map_err(draw_err)?;
    draw_mesh_parts(&mut left, None, Some(y), 6, f64::NEG_INFINITY)?;
    part(&mut left, b.left.0..b.left.1, true)?;
    if let Some(pos) = legend {
        draw_legend(&mut left, pos)?;
    }
    let mut right = ChartBuilder::on(&right_area)
        .margin_top(MARGIN)
        .margin_bottom(MARGIN)
        .margin_left(GAP_PX)
        .margin_right(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(0)
        .build_cartesian_2d(b.right.0..b.right.1, yr)
        .map_err(draw_err)?;
    // the compressed tail gets proportionally fewer ticks so its labels do not collide
    let right_ticks = ((6.0 * (1.0 - b.left_fraction) / b.left_fraction).round() as usize).max(2);
    let near_break = b.right.0 + 0.2 * (b.right.1 - b.right.0);
    draw_mesh_parts(&mut right, None, None, right_ticks, near_break)?;
    part(&mut right, b.right.0..b.right.1, false)?;

    // Break marks: a pair of slanted strokes at the end of the left axis and the start of the
    // right one, the convention for an interrupted axis.
    let (lx, ly) = left.plotting_area().get_pixel_range();
    let (rx, _) = right.plotting_area().get_pixel_range();
    let y_axis = ly.end;
    for xb in [lx.end, rx.start] {
        root.draw(&PathElement::new(
            vec![(xb - 4, y_axis + 6), (xb + 4, y_axis - 6)],
            style::INK.stroke_width(2),
        ))
        .map_err(draw_err)?;
    }
    let label_style = style::font(style::LABEL_PX).pos(Pos::new(HPos::Center, VPos::Bottom));
    let centre = (lx.start + rx.end) / 2;
    root.draw(&Text::new(
        x.label(),
        (centre, h as i32 - MARGIN as i32 - 2),
        label_style,
    ))
    .map_err(draw_err)?;
    Ok(())
}

/// Points of `pts` inside the x range `r` (inclusive).
pub(crate) fn within(pts: &[(f64, f64)], r: &Range<f64>) -> Vec<(f64, f64)> {
    pts.iter()
        .copied()
        .filter(|p| p.0 >= r.start && p.0 <= r.end)
        .collect()
}
