//! Fig. 4a: a buckling event as a row of frames, each overlaying the contour extracted from
//! the images (green) and the best-fit Kirchhoff solution (red), all frames at one scale.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::common::{finite_points, padded, render, span};
use super::lines::segments;
use crate::figures::FigureError;
use crate::figures::error::{draw_err, finite};
use crate::figures::style::{self, Size};

/// One frame of the time series.
#[derive(Debug, Clone, PartialEq)]
pub struct ContourFrame {
    pub time_s: f64,
    pub observed: Vec<(f64, f64)>,
    pub fit: Vec<(f64, f64)>,
}

/// Fig. 4a. Coordinates in µm; `scale_bar_um` sets the bar drawn in the first frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ContourOverlay {
    pub size: Size,
    pub frames: Vec<ContourFrame>,
    pub obstacle: Vec<Vec<(f64, f64)>>,
    pub scale_bar_um: f64,
}

const LEGEND_STRIP_PX: u32 = 30;

/// Draws [`ContourOverlay`] as small multiples with a shared equal-aspect scale; the frames
/// have no axes (they stand for images) but a scale bar in µm.
pub fn contour_overlay(spec: &ContourOverlay) -> Result<String, FigureError> {
    const PANEL: &str = "contour_overlay";
    finite(PANEL, "scale bar", spec.scale_bar_um)?;
    if spec.scale_bar_um <= 0.0 || spec.frames.is_empty() {
        return Err(FigureError::InvalidParameter {
            panel: PANEL,
            reason: format!(
                "need ≥ 1 frame and a positive scale bar (got {} frames, {} µm)",
                spec.frames.len(),
                spec.scale_bar_um
            ),
        });
    }
    for f in &spec.frames {
        finite(PANEL, "frame time", f.time_s)?;
    }
    let obstacle: Vec<(f64, f64)> = spec
        .obstacle
        .iter()
        .flat_map(|o| finite_points(o))
        .collect();
    let all: Vec<(f64, f64)> = spec
        .frames
        .iter()
        .flat_map(|f| {
            finite_points(&f.observed)
                .into_iter()
                .chain(finite_points(&f.fit))
        })
        .chain(obstacle.iter().copied())
        .collect();
    let xs = span(all.iter().map(|p| p.0)).ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let ys = span(all.iter().map(|p| p.1)).ok_or(FigureError::NoFiniteData { panel: PANEL })?;
    let n = spec.frames.len();
    render(spec.size, |root| {
        let (frames_area, legend_area) =
            root.split_vertically(spec.size.height_px.saturating_sub(LEGEND_STRIP_PX));
        let cells = frames_area.split_evenly((1, n));
        let (cw, ch) = cells[0].dim_in_pixel();
        // one scale for all frames: the larger of the two data-per-pixel ratios
        let (xr, yr) = (padded(xs, 0.06), padded(ys, 0.2));
        let inner = (
            cw.saturating_sub(8).max(1) as f64,
            ch.saturating_sub(30).max(1) as f64,
        );
        let per_px = ((xr.end - xr.start) / inner.0).max((yr.end - yr.start) / inner.1);
        let (cx, cy) = ((xr.start + xr.end) / 2.0, (yr.start + yr.end) / 2.0);
        let xr = (cx - per_px * inner.0 / 2.0)..(cx + per_px * inner.0 / 2.0);
        let yr = (cy - per_px * inner.1 / 2.0)..(cy + per_px * inner.1 / 2.0);
        for (k, (cell, f)) in cells.iter().zip(&spec.frames).enumerate() {
            cell.fill(&RGBColor(0xF4, 0xF4, 0xF4)).map_err(draw_err)?;
            let mut chart = ChartBuilder::on(cell)
                .margin(4)
                .margin_top(26)
                .build_cartesian_2d(xr.clone(), yr.clone())
                .map_err(draw_err)?;
            for o in &spec.obstacle {
                for seg in segments(o) {
                    chart
                        .draw_series(LineSeries::new(
                            seg,
                            RGBColor(0x70, 0x70, 0x70).stroke_width(5),
                        ))
                        .map_err(draw_err)?;
                }
            }
            for seg in segments(&f.observed) {
                chart
                    .draw_series(LineSeries::new(seg, style::CONTOUR_GREEN.stroke_width(5)))
                    .map_err(draw_err)?;
            }
            for seg in segments(&f.fit) {
                chart
                    .draw_series(LineSeries::new(seg, style::FIT_RED.stroke_width(2)))
                    .map_err(draw_err)?;
            }
            let label = format!("t = {} s", style::tick_label(f.time_s));
            cell.draw(&Text::new(
                label,
                (6, 6),
                style::font(style::LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Top)),
            ))
            .map_err(draw_err)?;
            if k == 0 {
                let bar_px = (spec.scale_bar_um / per_px).round() as i32;
                let y = ch as i32 - 10;
                cell.draw(&PathElement::new(
                    vec![(8, y), (8 + bar_px, y)],
                    style::INK.stroke_width(4),
                ))
                .map_err(draw_err)?;
                cell.draw(&Text::new(
                    format!("{} µm", style::tick_label(spec.scale_bar_um)),
                    (8, y - 6),
                    style::font(style::LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Bottom)),
                ))
                .map_err(draw_err)?;
            }
        }
        let font = style::font(style::LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center));
        let y = (LEGEND_STRIP_PX / 2) as i32;
        for (x, colour, w, text) in [
            (10, style::CONTOUR_GREEN, 5, "contour extracted from images"),
            (290, style::FIT_RED, 2, "best fit of the Kirchhoff equation"),
        ] {
            legend_area
                .draw(&PathElement::new(
                    vec![(x, y), (x + 24, y)],
                    colour.stroke_width(w),
                ))
                .map_err(draw_err)?;
            legend_area
                .draw(&Text::new(text.to_string(), (x + 30, y), font.clone()))
                .map_err(draw_err)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::common::test_util::assert_panel;
    use super::*;

    #[test]
    fn frames_with_overlay_and_scale_bar() {
        let frame = |t: f64| ContourFrame {
            time_s: t,
            observed: (0..40)
                .map(|i| (i as f64 * 5.0, (t * i as f64 * 0.1).sin() * 10.0))
                .collect(),
            fit: (0..40)
                .map(|i| (i as f64 * 5.0, (t * i as f64 * 0.1).sin() * 9.0))
                .chain([(f64::NAN, 0.0)])
                .collect(),
        };
        let mut spec = ContourOverlay {
            size: Size::WIDE,
            frames: vec![frame(0.0), frame(1.0), frame(2.0)],
            obstacle: vec![vec![(200.0, -40.0), (220.0, 0.0), (200.0, 40.0)]],
            scale_bar_um: 50.0,
        };
        assert_panel(
            &contour_overlay(&spec).unwrap(),
            &["t = 0 s", "t = 2 s", "50 µm", "Kirchhoff"],
        );
        spec.scale_bar_um = f64::NAN;
        assert!(contour_overlay(&spec).is_err());
    }
}
