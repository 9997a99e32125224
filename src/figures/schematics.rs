//! To-scale schematics drawn from geometry parameters: the three-point bending test
//! (Fig. 1c), the V-shaped trap (Fig. 1d) and the bead-chain geometry of the simulations
//! (Fig. S6c). Lengths are in µm (σ for the chain); one data unit spans the same number of
//! pixels on both axes, so what is drawn is what was parameterised.

use std::f64::consts::PI;
use std::ops::Range;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::FigureError;
use super::error::{draw_err, finite};
use super::style::{self, Size};

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type Pt = (f64, f64);

const MARGIN_PX: u32 = 10;
const PILLAR_GREY: RGBColor = RGBColor(0xB0, 0xB0, 0xB0);
const FILAMENT_GREEN: RGBColor = RGBColor(0x3B, 0x7A, 0x2A);
const GLASS: RGBColor = RGBColor(0x9E, 0xC9, 0xE2);

/// Draws on an equal-aspect canvas showing at least `xr × yr` (data units).
fn schematic(
    size: Size,
    xr: Range<f64>,
    yr: Range<f64>,
    draw: impl FnOnce(&mut Chart<'_, '_>) -> Result<(), FigureError>,
) -> Result<String, FigureError> {
    let (w, h) = size.checked()?;
    let pw = f64::from(w - 2 * MARGIN_PX.min(w / 4));
    let ph = f64::from(h - 2 * MARGIN_PX.min(h / 4));
    let per_px = ((xr.end - xr.start) / pw).max((yr.end - yr.start) / ph);
    let (cx, cy) = ((xr.start + xr.end) / 2.0, (yr.start + yr.end) / 2.0);
    let xr = (cx - per_px * pw / 2.0)..(cx + per_px * pw / 2.0);
    let yr = (cy - per_px * ph / 2.0)..(cy + per_px * ph / 2.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        let mut chart = ChartBuilder::on(&root)
            .margin(MARGIN_PX)
            .build_cartesian_2d(xr, yr)
            .map_err(draw_err)?;
        draw(&mut chart)?;
        root.present().map_err(draw_err)?;
    }
    Ok(svg)
}

/// A circle as a polygon in data units (plotters' `Circle` has its radius in pixels).
fn disc(c: Pt, r: f64) -> Vec<Pt> {
    (0..72)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / 72.0;
            (c.0 + r * a.cos(), c.1 + r * a.sin())
        })
        .collect()
}

/// The outline of a band of width `w` around the polyline `line` (a filament, a wall).
fn band(line: &[Pt], w: f64) -> Vec<Pt> {
    let n = line.len();
    let normal = |i: usize| {
        let (a, b) = (line[i.saturating_sub(1)], line[(i + 1).min(n - 1)]);
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let l = dx.hypot(dy).max(f64::MIN_POSITIVE);
        (-dy / l, dx / l)
    };
    let side = |s: f64| -> Vec<Pt> {
        (0..n)
            .map(|i| {
                let nv = normal(i);
                (
                    line[i].0 + s * w / 2.0 * nv.0,
                    line[i].1 + s * w / 2.0 * nv.1,
                )
            })
            .collect()
    };
    let mut out = side(1.0);
    out.extend(side(-1.0).into_iter().rev());
    out
}

fn fill(
    chart: &mut Chart<'_, '_>,
    pts: Vec<Pt>,
    c: RGBColor,
    alpha: f64,
) -> Result<(), FigureError> {
    chart
        .draw_series(std::iter::once(Polygon::new(
            pts.clone(),
            c.mix(alpha).filled(),
        )))
        .map_err(draw_err)?;
    let mut closed = pts;
    if let Some(&p0) = closed.first() {
        closed.push(p0);
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            closed,
            style::INK.stroke_width(1),
        )))
        .map_err(draw_err)?;
    Ok(())
}

fn line(chart: &mut Chart<'_, '_>, pts: Vec<Pt>, width: u32) -> Result<(), FigureError> {
    chart
        .draw_series(std::iter::once(PathElement::new(
            pts,
            style::INK.stroke_width(width),
        )))
        .map_err(draw_err)?;
    Ok(())
}

/// A dimension line from `a` to `b` with arrow heads of length `head` at both ends.
fn dimension(
    chart: &mut Chart<'_, '_>,
    a: Pt,
    b: Pt,
    head: f64,
    both: bool,
) -> Result<(), FigureError> {
    line(chart, vec![a, b], 1)?;
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l = dx.hypot(dy).max(f64::MIN_POSITIVE);
    let (ux, uy) = (dx / l, dy / l);
    let tip = |p: Pt, s: f64| -> Vec<Pt> {
        let base = (p.0 - s * head * ux, p.1 - s * head * uy);
        vec![
            p,
            (base.0 - 0.4 * head * uy, base.1 + 0.4 * head * ux),
            (base.0 + 0.4 * head * uy, base.1 - 0.4 * head * ux),
        ]
    };
    let mut heads = vec![tip(b, 1.0)];
    if both {
        heads.push(tip(a, -1.0));
    }
    chart
        .draw_series(
            heads
                .into_iter()
                .map(|t| Polygon::new(t, style::INK.filled())),
        )
        .map_err(draw_err)?;
    Ok(())
}

fn label(
    chart: &mut Chart<'_, '_>,
    text: &str,
    at: Pt,
    h: HPos,
    v: VPos,
) -> Result<(), FigureError> {
    chart
        .draw_series(std::iter::once(Text::new(
            text.to_string(),
            at,
            style::font(style::ANNOTATION_PX).pos(Pos::new(h, v)),
        )))
        .map_err(draw_err)?;
    Ok(())
}

fn positive(panel: &'static str, what: &str, v: f64) -> Result<f64, FigureError> {
    finite(panel, what, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(FigureError::InvalidParameter {
            panel,
            reason: format!("{what} must be positive, got {v}"),
        })
    }
}

/// Geometry of the micropipette three-point bending test (bottom view), in µm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendingGeometry {
    pub pillar_diameter_um: f64,
    /// Centre-to-centre distance of the two pillars.
    pub pitch_um: f64,
    pub filament_width_um: f64,
    pub filament_length_um: f64,
    /// Deflection of the filament at the pipette, relative to the supports.
    pub deflection_um: f64,
    pub pipette_tip_um: f64,
}

impl BendingGeometry {
    /// The set-up of the paper (Methods): SU-8 pillars of 35 µm diameter at 80 µm pitch.
    pub const PAPER: BendingGeometry = BendingGeometry {
        pillar_diameter_um: 35.0,
        pitch_um: 80.0,
        filament_width_um: 5.0,
        filament_length_um: 260.0,
        deflection_um: 15.0,
        pipette_tip_um: 8.0,
    };

    /// Centre line of the bent filament. Between the supports it is the Euler–Bernoulli
    /// deflection of a simply supported beam under a central load, `δ(u) = d·u(3ℓ² − 4u²)/ℓ³`
    /// with `u` the distance from the nearer support and `ℓ` the span (Gere & Timoshenko,
    /// Mechanics of Materials, table of beam deflections); the free overhangs carry no moment
    /// and continue straight along the tangent at the support, slope `3d/ℓ`.
    pub fn filament_centreline(&self) -> Vec<Pt> {
        let (span, d) = (self.pitch_um, self.deflection_um);
        let y0 = self.pillar_diameter_um / 2.0 + self.filament_width_um / 2.0;
        let half = self.filament_length_um / 2.0;
        (0..=200)
            .map(|k| {
                let x = -half + self.filament_length_um * k as f64 / 200.0;
                let u = span / 2.0 - x.abs();
                let delta = if u >= 0.0 {
                    d * u * (3.0 * span * span - 4.0 * u * u) / span.powi(3)
                } else {
                    3.0 * d / span * u
                };
                (x, y0 - delta)
            })
            .collect()
    }

    fn validate(&self) -> Result<(), FigureError> {
        const P: &str = "bending_schematic";
        positive(P, "pillar diameter", self.pillar_diameter_um)?;
        positive(P, "pitch", self.pitch_um)?;
        positive(P, "filament width", self.filament_width_um)?;
        positive(P, "pipette tip", self.pipette_tip_um)?;
        finite(P, "deflection", self.deflection_um)?;
        if self.pitch_um <= self.pillar_diameter_um + self.filament_width_um {
            return Err(FigureError::InvalidParameter {
                panel: P,
                reason: format!(
                    "pitch {} µm leaves no gap between pillars of {} µm",
                    self.pitch_um, self.pillar_diameter_um
                ),
            });
        }
        if self.filament_length_um <= self.pitch_um {
            return Err(FigureError::InvalidParameter {
                panel: P,
                reason: "filament must be longer than the pitch to rest on both pillars".into(),
            });
        }
        if self.deflection_um < 0.0 || self.deflection_um > self.pitch_um - self.pillar_diameter_um
        {
            return Err(FigureError::InvalidParameter {
                panel: P,
                reason: format!("deflection {} µm outside [0, gap]", self.deflection_um),
            });
        }
        Ok(())
    }
}

/// Fig. 1c: pillars, the bent filament and the pipette pushing it into the gap, with the
/// pillar diameter and pitch dimensioned.
pub fn bending_schematic(g: &BendingGeometry, size: Size) -> Result<String, FigureError> {
    g.validate()?;
    let r = g.pillar_diameter_um / 2.0;
    let half = g.filament_length_um / 2.0;
    let top = r + g.filament_width_um + 70.0;
    let bottom = -r - 40.0;
    schematic(size, (-half - 10.0)..(half + 10.0), bottom..top, |c| {
        for s in [-1.0, 1.0] {
            fill(c, disc((s * g.pitch_um / 2.0, 0.0), r), PILLAR_GREY, 1.0)?;
        }
        let centre = g.filament_centreline();
        fill(c, band(&centre, g.filament_width_um), FILAMENT_GREEN, 0.9)?;
        // pipette: a glass capillary tapering to its tip on the filament's upper edge
        let tip_y = r + g.filament_width_um - g.deflection_um;
        let t = g.pipette_tip_um / 2.0;
        fill(
            c,
            vec![(-t, tip_y), (t, tip_y), (3.0 * t, top), (-3.0 * t, top)],
            GLASS,
            0.8,
        )?;
        label(
            c,
            "micropipette",
            (3.5 * t, top - 8.0),
            HPos::Left,
            VPos::Top,
        )?;
        label(
            c,
            "filament",
            (-half + 5.0, centre[0].1 + 6.0),
            HPos::Left,
            VPos::Bottom,
        )?;
        label(
            c,
            "SU-8 pillars",
            (g.pitch_um / 2.0 + r + 6.0, -r),
            HPos::Left,
            VPos::Center,
        )?;
        // pitch, centre to centre, below the pillars
        let yd = -r - 14.0;
        dimension(
            c,
            (-g.pitch_um / 2.0, yd),
            (g.pitch_um / 2.0, yd),
            5.0,
            true,
        )?;
        label(
            c,
            &format!("{} µm", style::tick_label(g.pitch_um)),
            (0.0, yd - 3.0),
            HPos::Center,
            VPos::Top,
        )?;
        // pillar diameter across the left pillar
        let xl = -g.pitch_um / 2.0;
        dimension(c, (xl - r, 0.0), (xl + r, 0.0), 4.0, true)?;
        label(
            c,
            &format!("⌀ {} µm", style::tick_label(g.pillar_diameter_um)),
            (xl - r - 4.0, 0.0),
            HPos::Right,
            VPos::Center,
        )?;
        // push direction
        dimension(
            c,
            (-6.0 * t, top - 10.0),
            (-6.0 * t, tip_y + 8.0),
            5.0,
            false,
        )?;
        label(
            c,
            "F",
            (-6.0 * t - 3.0, (top + tip_y) / 2.0),
            HPos::Right,
            VPos::Center,
        )?;
        Ok(())
    })
}

/// Geometry of the V-shaped obstacle of the self-buckling test, in µm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VTrapGeometry {
    pub opening_angle_deg: f64,
    pub arm_length_um: f64,
    pub wall_width_um: f64,
    pub filament_length_um: f64,
    pub filament_width_um: f64,
}

impl VTrapGeometry {
    /// The trap of the paper: opening angle 90°.
    pub const PAPER: VTrapGeometry = VTrapGeometry {
        opening_angle_deg: 90.0,
        arm_length_um: 120.0,
        wall_width_um: 14.0,
        filament_length_um: 260.0,
        filament_width_um: 5.0,
    };

    /// The two wall centre lines, from the apex (origin) outwards; the V opens towards −x,
    /// where the filament comes from.
    pub fn arms(&self) -> [[Pt; 2]; 2] {
        let h = self.opening_angle_deg.to_radians() / 2.0;
        let a = self.arm_length_um;
        [
            [(0.0, 0.0), (-a * h.cos(), a * h.sin())],
            [(0.0, 0.0), (-a * h.cos(), -a * h.sin())],
        ]
    }
}

/// Fig. 1d: the V-trap with its opening angle and a filament of length L gliding into it.
pub fn v_trap_schematic(g: &VTrapGeometry, size: Size) -> Result<String, FigureError> {
    const P: &str = "v_trap_schematic";
    positive(P, "arm length", g.arm_length_um)?;
    positive(P, "wall width", g.wall_width_um)?;
    positive(P, "filament length", g.filament_length_um)?;
    positive(P, "filament width", g.filament_width_um)?;
    finite(P, "opening angle", g.opening_angle_deg)?;
    if !(10.0..=170.0).contains(&g.opening_angle_deg) {
        return Err(FigureError::InvalidParameter {
            panel: P,
            reason: format!("opening angle {}° outside 10°..170°", g.opening_angle_deg),
        });
    }
    let arms = g.arms();
    let ext = g.arm_length_um * (g.opening_angle_deg.to_radians() / 2.0).sin() + g.wall_width_um;
    // the head of the filament touches the inner wall surfaces at the apex
    let h = g.opening_angle_deg.to_radians() / 2.0;
    let head_x = -(g.wall_width_um / 2.0) / h.sin() - g.filament_width_um;
    let tail_x = head_x - g.filament_length_um;
    let xr = (tail_x - 40.0)..(g.wall_width_um + 20.0);
    schematic(size, xr, (-ext - 10.0)..(ext + 10.0), |c| {
        for arm in arms {
            fill(c, band(&arm, g.wall_width_um), PILLAR_GREY, 1.0)?;
        }
        let filament: Vec<Pt> = (0..=50)
            .map(|k| (tail_x + (head_x - tail_x) * k as f64 / 50.0, 0.0))
            .collect();
        fill(c, band(&filament, g.filament_width_um), FILAMENT_GREEN, 0.9)?;
        // gliding direction, behind the tail
        dimension(c, (tail_x - 35.0, 0.0), (tail_x - 8.0, 0.0), 6.0, false)?;
        label(c, "v", (tail_x - 22.0, 4.0), HPos::Center, VPos::Bottom)?;
        // contour length under the filament
        let yl = -2.0 * g.filament_width_um - 8.0;
        dimension(c, (tail_x, yl), (head_x, yl), 6.0, true)?;
        label(
            c,
            "L",
            ((tail_x + head_x) / 2.0, yl - 3.0),
            HPos::Center,
            VPos::Top,
        )?;
        // opening angle: an arc between the arms, on the open side
        let ra = 0.45 * g.arm_length_um;
        let arc: Vec<Pt> = (0..=40)
            .map(|k| {
                let a = PI - h + 2.0 * h * k as f64 / 40.0;
                (ra * a.cos(), ra * a.sin())
            })
            .collect();
        line(c, arc, 1)?;
        label(
            c,
            &format!("{}°", style::tick_label(g.opening_angle_deg)),
            (-ra - 4.0, ra * 0.35),
            HPos::Right,
            VPos::Bottom,
        )?;
        label(
            c,
            "obstacle",
            (arms[0][1].0, arms[0][1].1 + g.wall_width_um),
            HPos::Center,
            VPos::Bottom,
        )?;
        Ok(())
    })
}

/// Geometry of the simulated chain (Fig. S6c), in units of the bead diameter σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainGeometry {
    pub n_beads: usize,
    /// Angle between consecutive bonds (0: straight chain).
    pub bond_angle_deg: f64,
}

impl ChainGeometry {
    /// Bead centres, spaced σ/2, turning by the bond angle at every bead.
    pub fn centres(&self) -> Vec<Pt> {
        let theta = self.bond_angle_deg.to_radians();
        let mut dir = -theta * (self.n_beads as f64 - 2.0) / 2.0;
        let mut p = (0.0, 0.0);
        let mut out = vec![p];
        for _ in 1..self.n_beads {
            p = (p.0 + 0.5 * dir.cos(), p.1 + 0.5 * dir.sin());
            out.push(p);
            dir += theta;
        }
        out
    }
}

/// Fig. S6c: beads of diameter σ at spacing σ/2, the bond angle θ and the propulsion along the
/// local tangent (mean orientation of a bead's two bonds).
pub fn chain_schematic(g: &ChainGeometry, size: Size) -> Result<String, FigureError> {
    const P: &str = "chain_schematic";
    finite(P, "bond angle", g.bond_angle_deg)?;
    if g.n_beads < 4 || g.n_beads > 60 || !(0.0..=60.0).contains(&g.bond_angle_deg) {
        return Err(FigureError::InvalidParameter {
            panel: P,
            reason: format!(
                "need 4..=60 beads and a bond angle in 0°..60° (got {}, {}°)",
                g.n_beads, g.bond_angle_deg
            ),
        });
    }
    let cs = g.centres();
    let (x0, x1) = (
        cs.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
        cs.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
    );
    let (y0, y1) = (
        cs.iter().map(|p| p.1).fold(f64::INFINITY, f64::min),
        cs.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
    );
    schematic(size, (x0 - 0.9)..(x1 + 0.9), (y0 - 1.2)..(y1 + 1.3), |c| {
        for &p in &cs {
            fill(c, disc(p, 0.5), style::KAMPTONEMA_ANIMALE, 0.25)?;
        }
        line(c, cs.clone(), 2)?;
        chart_dots(c, &cs)?;
        // σ across the first bead
        let b0 = cs[0];
        dimension(
            c,
            (b0.0 - 0.5, b0.1 - 0.75),
            (b0.0 + 0.5, b0.1 - 0.75),
            0.08,
            true,
        )?;
        label(c, "σ", (b0.0, b0.1 - 0.8), HPos::Center, VPos::Top)?;
        // σ/2 between the first two centres, above
        let b1 = cs[1];
        let up = 0.75;
        dimension(c, (b0.0, b0.1 + up), (b1.0, b1.1 + up), 0.06, true)?;
        label(
            c,
            "σ/2",
            ((b0.0 + b1.0) / 2.0, (b0.1 + b1.1) / 2.0 + up + 0.05),
            HPos::Center,
            VPos::Bottom,
        )?;
        // bond angle θ at a middle bead: between the prolonged incoming bond and the outgoing one
        let m = cs.len() / 2;
        let (a, b, n) = (cs[m - 1], cs[m], cs[m + 1]);
        let din = (b.1 - a.1).atan2(b.0 - a.0);
        let dout = (n.1 - b.1).atan2(n.0 - b.0);
        let ext = (b.0 + 0.45 * din.cos(), b.1 + 0.45 * din.sin());
        chart_dashed(c, vec![b, ext])?;
        let arc: Vec<Pt> = (0..=20)
            .map(|k| {
                let t = din + (dout - din) * k as f64 / 20.0;
                (b.0 + 0.35 * t.cos(), b.1 + 0.35 * t.sin())
            })
            .collect();
        line(c, arc, 1)?;
        let mid = (din + dout) / 2.0;
        label(
            c,
            "θ",
            (b.0 + 0.5 * mid.cos(), b.1 + 0.5 * mid.sin() - 0.1),
            HPos::Left,
            VPos::Top,
        )?;
        // propulsion along the tangent of the last-but-one bead
        let k = cs.len() - 2;
        let (p, q) = (cs[k - 1], cs[k + 1]);
        let t = (q.1 - p.1).atan2(q.0 - p.0);
        let from = cs[k];
        let to = (from.0 + 0.9 * t.cos(), from.1 + 0.9 * t.sin());
        dimension(c, from, to, 0.12, false)?;
        label(c, "f", (to.0, to.1 + 0.1), HPos::Left, VPos::Bottom)?;
        Ok(())
    })
}

fn chart_dots(c: &mut Chart<'_, '_>, pts: &[Pt]) -> Result<(), FigureError> {
    c.draw_series(pts.iter().map(|&p| Circle::new(p, 2, style::INK.filled())))
        .map_err(draw_err)?;
    Ok(())
}

fn chart_dashed(c: &mut Chart<'_, '_>, pts: Vec<Pt>) -> Result<(), FigureError> {
    c.draw_series(DashedLineSeries::new(pts, 4, 3, style::INK.stroke_width(1)))
        .map_err(draw_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::check::check_svg;

    #[test]
    fn bending_centreline_matches_beam_theory() {
        let g = BendingGeometry::PAPER;
        let c = g.filament_centreline();
        let y0 = g.pillar_diameter_um / 2.0 + g.filament_width_um / 2.0;
        // maximum deflection at the load point equals d (closed form δ(ℓ/2) = d)
        let mid = c
            .iter()
            .min_by(|a, b| a.0.abs().total_cmp(&b.0.abs()))
            .map(|p| p.1);
        assert!((mid.unwrap_or(f64::NAN) - (y0 - g.deflection_um)).abs() < 1e-9);
        // continuous and without kinks at the supports: second differences stay small
        let slopes: Vec<f64> = c
            .windows(2)
            .map(|w| (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
            .collect();
        let max_jump = slopes
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max);
        assert!(max_jump < 0.05, "slope jump {max_jump}");
        // overhang slope 3d/ℓ (tangent at the support)
        assert!((slopes[0] - (-3.0 * g.deflection_um / g.pitch_um)).abs() < 1e-9);
    }

    #[test]
    fn schematics_are_well_formed_and_dimensioned() {
        let b = bending_schematic(&BendingGeometry::PAPER, Size::PANEL).unwrap();
        check_svg(&b).unwrap();
        assert!(b.contains("80 µm") && b.contains("35 µm"));
        let v = v_trap_schematic(&VTrapGeometry::PAPER, Size::PANEL).unwrap();
        check_svg(&v).unwrap();
        assert!(v.contains("90°"));
        let ch = chain_schematic(
            &ChainGeometry {
                n_beads: 9,
                bond_angle_deg: 12.0,
            },
            Size::PANEL,
        )
        .unwrap();
        check_svg(&ch).unwrap();
        assert!(ch.contains("σ/2") && ch.contains("θ"));
    }

    #[test]
    fn v_trap_arms_enclose_the_opening_angle() {
        let g = VTrapGeometry::PAPER;
        let [a, b] = g.arms();
        let (u, v) = (
            (a[1].0 - a[0].0, a[1].1 - a[0].1),
            (b[1].0 - b[0].0, b[1].1 - b[0].1),
        );
        let angle = ((u.0 * v.0 + u.1 * v.1) / (u.0.hypot(u.1) * v.0.hypot(v.1)))
            .acos()
            .to_degrees();
        assert!((angle - 90.0).abs() < 1e-9);
    }

    #[test]
    fn chain_spacing_and_bond_angle() {
        let g = ChainGeometry {
            n_beads: 7,
            bond_angle_deg: 15.0,
        };
        let c = g.centres();
        for w in c.windows(2) {
            assert!(((w[1].0 - w[0].0).hypot(w[1].1 - w[0].1) - 0.5).abs() < 1e-12);
        }
        for w in c.windows(3) {
            let a1 = (w[1].1 - w[0].1).atan2(w[1].0 - w[0].0);
            let a2 = (w[2].1 - w[1].1).atan2(w[2].0 - w[1].0);
            assert!(((a2 - a1).to_degrees() - 15.0).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_geometry_is_refused() {
        let g = BendingGeometry {
            pitch_um: 30.0,
            ..BendingGeometry::PAPER
        };
        assert!(bending_schematic(&g, Size::PANEL).is_err());
        let g = BendingGeometry {
            deflection_um: f64::NAN,
            ..BendingGeometry::PAPER
        };
        assert!(bending_schematic(&g, Size::PANEL).is_err());
        let v = VTrapGeometry {
            opening_angle_deg: 200.0,
            ..VTrapGeometry::PAPER
        };
        assert!(v_trap_schematic(&v, Size::PANEL).is_err());
        assert!(
            chain_schematic(
                &ChainGeometry {
                    n_beads: 2,
                    bond_angle_deg: 10.0
                },
                Size::PANEL
            )
            .is_err()
        );
    }
}
