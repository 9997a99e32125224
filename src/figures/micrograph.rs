//! "Synthetic micrographs": grey-scale, microscope-like images rendered from simulated
//! filament centre lines and obstacle walls, for the panels that are photographs in the paper
//! (Fig. 1a,b, 3a, S2). Every image carries the words "synthetic micrograph rendered from
//! simulation" so it can never be mistaken for data.
//!
//! Written as SVG by hand rather than with plotters because the look depends on SVG filters
//! (Gaussian blur for the optics, fractal noise for camera grain), which plotters cannot emit.

use std::fmt::Write as _;

use super::FigureError;
use super::error::finite;
use super::style::Size;

/// The words every synthetic micrograph shows.
pub const SYNTHETIC_LABEL: &str = "synthetic micrograph rendered from simulation";

/// A filament: its centre line in µm and its width in µm (dark in bright field).
#[derive(Debug, Clone, PartialEq)]
pub struct Filament {
    pub centreline_um: Vec<(f64, f64)>,
    pub width_um: f64,
}

/// An obstacle wall (PDMS), a polyline of the given width in µm.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    pub polyline_um: Vec<(f64, f64)>,
    pub width_um: f64,
}

/// One image: what is in the field of view `x_um × y_um` (y pointing up).
#[derive(Debug, Clone, PartialEq)]
pub struct Micrograph {
    pub size: Size,
    pub x_um: (f64, f64),
    pub y_um: (f64, f64),
    pub filaments: Vec<Filament>,
    pub obstacles: Vec<Obstacle>,
    pub scale_bar_um: f64,
    /// E.g. "t = −2 s", top left.
    pub time_label: Option<String>,
}

/// Escapes text for SVG content and attribute values.
pub(crate) fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

const PANEL: &str = "micrograph";

/// Validated mapping from µm to the pixels of one frame (equal scale, y flipped).
struct Frame {
    scale: f64,
    x0: f64,
    y1: f64,
    off: (f64, f64),
}

impl Frame {
    fn new(m: &Micrograph) -> Result<Frame, FigureError> {
        for (what, v) in [
            ("view x0", m.x_um.0),
            ("view x1", m.x_um.1),
            ("view y0", m.y_um.0),
            ("view y1", m.y_um.1),
        ] {
            finite(PANEL, what, v)?;
        }
        finite(PANEL, "scale bar", m.scale_bar_um)?;
        let (w, h) = m.size.checked()?;
        let (dx, dy) = (m.x_um.1 - m.x_um.0, m.y_um.1 - m.y_um.0);
        if dx <= 0.0 || dy <= 0.0 || m.scale_bar_um <= 0.0 || m.scale_bar_um > dx {
            return Err(FigureError::InvalidParameter {
                panel: PANEL,
                reason: format!(
                    "field of view {dx}×{dy} µm and scale bar {} µm must be positive, bar shorter than the field",
                    m.scale_bar_um
                ),
            });
        }
        for f in &m.filaments {
            finite(PANEL, "filament width", f.width_um)?;
        }
        for o in &m.obstacles {
            finite(PANEL, "obstacle width", o.width_um)?;
        }
        if m.filaments
            .iter()
            .map(|f| f.width_um)
            .chain(m.obstacles.iter().map(|o| o.width_um))
            .any(|w| w <= 0.0)
        {
            return Err(FigureError::InvalidParameter {
                panel: PANEL,
                reason: "filament and obstacle widths must be positive".into(),
            });
        }
        let scale = (f64::from(w) / dx).min(f64::from(h) / dy);
        let off = (
            (f64::from(w) - scale * dx) / 2.0,
            (f64::from(h) - scale * dy) / 2.0,
        );
        Ok(Frame {
            scale,
            x0: m.x_um.0,
            y1: m.y_um.1,
            off,
        })
    }

    fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        (
            self.off.0 + (x - self.x0) * self.scale,
            self.off.1 + (self.y1 - y) * self.scale,
        )
    }

    /// `points="…"` strings, one per finite run of the polyline.
    fn polylines(&self, pts: &[(f64, f64)]) -> Vec<String> {
        let mut out = Vec::new();
        let mut cur = String::new();
        for &p in pts {
            if p.0.is_finite() && p.1.is_finite() {
                let (x, y) = self.px(p);
                let _ = write!(cur, "{x:.2},{y:.2} ");
            } else if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
        }
        if !cur.is_empty() {
            out.push(cur);
        }
        out
    }
}

/// The body of one frame (no `<svg>` wrapper), using the filters defined by [`defs`].
fn frame_body(m: &Micrograph, ids: &Ids) -> Result<String, FigureError> {
    let f = Frame::new(m)?;
    let (w, h) = (m.size.width_px, m.size.height_px);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<rect width="{w}" height="{h}" fill="url(#{})"/>"#,
        ids.background
    );
    let _ = write!(s, r#"<g filter="url(#{})">"#, ids.blur);
    for o in &m.obstacles {
        let wpx = o.width_um * f.scale;
        for pl in f.polylines(&o.polyline_um) {
            // dark rim then lighter body: the phase edge of a PDMS wall
            let _ = write!(
                s,
                r##"<polyline points="{pl}" fill="none" stroke="#6e6e6e" stroke-width="{:.2}" stroke-linecap="round" stroke-linejoin="round"/>"##,
                wpx + 2.0
            );
            let _ = write!(
                s,
                r##"<polyline points="{pl}" fill="none" stroke="#a4a4a4" stroke-width="{:.2}" stroke-linecap="round" stroke-linejoin="round"/>"##,
                (wpx - 2.0).max(0.5)
            );
        }
    }
    for fl in &m.filaments {
        let wpx = (fl.width_um * f.scale).max(1.0);
        for pl in f.polylines(&fl.centreline_um) {
            // bright halo, dark cell body, a faint lighter core: bright-field look of a trichome
            let _ = write!(
                s,
                r##"<polyline points="{pl}" fill="none" stroke="#f4f4f4" stroke-opacity="0.7" stroke-width="{:.2}" stroke-linecap="round" stroke-linejoin="round"/>"##,
                2.4 * wpx
            );
            let _ = write!(
                s,
                r##"<polyline points="{pl}" fill="none" stroke="#3a3a3a" stroke-width="{wpx:.2}" stroke-linecap="round" stroke-linejoin="round"/>"##
            );
            let _ = write!(
                s,
                r##"<polyline points="{pl}" fill="none" stroke="#5a5a5a" stroke-width="{:.2}" stroke-linecap="round" stroke-linejoin="round"/>"##,
                0.35 * wpx
            );
        }
    }
    s.push_str("</g>");
    let _ = write!(
        s,
        r#"<rect width="{w}" height="{h}" filter="url(#{})" opacity="0.10"/>"#,
        ids.grain
    );
    let bar = m.scale_bar_um * f.scale;
    let (bx, by) = (f64::from(w) - 12.0 - bar, f64::from(h) - 14.0);
    let _ = write!(
        s,
        r##"<rect x="{bx:.1}" y="{by:.1}" width="{bar:.1}" height="4" fill="#111"/>"##
    );
    let _ = write!(
        s,
        r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-family="sans-serif" font-size="13" fill="#111">{} µm</text>"##,
        bx + bar / 2.0,
        by - 4.0,
        super::style::tick_label(m.scale_bar_um)
    );
    if let Some(t) = &m.time_label {
        let _ = write!(
            s,
            r##"<text x="8" y="18" font-family="sans-serif" font-size="14" fill="#111">{}</text>"##,
            xml_escape(t)
        );
    }
    Ok(s)
}

struct Ids {
    background: String,
    blur: String,
    grain: String,
}

/// Filter and gradient definitions. Ids are derived from a hash of the frames so several
/// micrographs inlined in one HTML page never clash, and the same input gives the same id.
fn defs(frames: &[Micrograph]) -> (Ids, String) {
    let mut h = blake3::Hasher::new();
    for m in frames {
        h.update(format!("{m:?}").as_bytes());
    }
    let tag: String = h.finalize().to_hex().chars().take(10).collect();
    let ids = Ids {
        background: format!("mg-bg-{tag}"),
        blur: format!("mg-blur-{tag}"),
        grain: format!("mg-grain-{tag}"),
    };
    let d = format!(
        r##"<defs><radialGradient id="{bg}" cx="50%" cy="50%" r="75%"><stop offset="0" stop-color="#e2e2e2"/><stop offset="1" stop-color="#bdbdbd"/></radialGradient><filter id="{blur}" x="-5%" y="-5%" width="110%" height="110%"><feGaussianBlur stdDeviation="0.9"/></filter><filter id="{grain}" x="0" y="0" width="100%" height="100%"><feTurbulence type="fractalNoise" baseFrequency="0.8" numOctaves="2" seed="7"/><feColorMatrix type="saturate" values="0"/></filter></defs>"##,
        bg = ids.background,
        blur = ids.blur,
        grain = ids.grain
    );
    (ids, d)
}

fn label_strip(width: u32, y: u32) -> String {
    format!(
        r##"<rect x="0" y="{y}" width="{width}" height="22" fill="#ffffff"/><text x="4" y="{}" font-family="sans-serif" font-size="13" font-style="italic" fill="#444">{SYNTHETIC_LABEL}</text>"##,
        y + 15
    )
}

/// One synthetic micrograph with the synthetic label below the image.
pub fn micrograph(m: &Micrograph) -> Result<String, FigureError> {
    micrograph_grid(std::slice::from_ref(m), 1)
}

/// Frames in a grid of `columns` (e.g. before/after snapshots, Fig. 3a; two rows of ten, S2),
/// all frames the size of the first, with one synthetic label under the grid.
pub fn micrograph_grid(frames: &[Micrograph], columns: usize) -> Result<String, FigureError> {
    if frames.is_empty() || columns == 0 {
        return Err(FigureError::InvalidParameter {
            panel: PANEL,
            reason: "need at least one frame and one column".into(),
        });
    }
    let (fw, fh) = frames[0].size.checked()?;
    if frames.iter().any(|m| m.size != frames[0].size) {
        return Err(FigureError::InvalidParameter {
            panel: PANEL,
            reason: "all frames of a grid must have the same size".into(),
        });
    }
    let rows = frames.len().div_ceil(columns);
    let cols = columns.min(frames.len());
    const GAP: u32 = 4;
    let w = cols as u32 * fw + (cols as u32 - 1) * GAP;
    let h = rows as u32 * fh + (rows as u32 - 1) * GAP + 22;
    Size {
        width_px: w,
        height_px: h,
    }
    .checked()?;
    let (ids, defs) = defs(frames);
    let mut s = format!(
        r#"<svg width="{w}" height="{h}" viewBox="0 0 {w} {h}" xmlns="http://www.w3.org/2000/svg">"#
    );
    s.push_str(&defs);
    let _ = write!(s, r##"<rect width="{w}" height="{h}" fill="#ffffff"/>"##);
    for (k, m) in frames.iter().enumerate() {
        let (c, r) = ((k % columns) as u32, (k / columns) as u32);
        let _ = write!(
            s,
            r#"<svg x="{}" y="{}" width="{fw}" height="{fh}">"#,
            c * (fw + GAP),
            r * (fh + GAP)
        );
        s.push_str(&frame_body(m, &ids)?);
        s.push_str("</svg>");
    }
    s.push_str(&label_strip(w, h - 22));
    s.push_str("</svg>");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::check::check_svg;

    fn frame(t: &str) -> Micrograph {
        Micrograph {
            size: Size {
                width_px: 240,
                height_px: 180,
            },
            x_um: (0.0, 200.0),
            y_um: (-75.0, 75.0),
            filaments: vec![Filament {
                centreline_um: (0..50)
                    .map(|i| (i as f64 * 3.0, (i as f64 * 0.2).sin() * 10.0))
                    .chain([(f64::NAN, 0.0), (160.0, 0.0), (170.0, 1.0)])
                    .collect(),
                width_um: 5.0,
            }],
            obstacles: vec![Obstacle {
                polyline_um: vec![(150.0, 60.0), (190.0, 0.0), (150.0, -60.0)],
                width_um: 12.0,
            }],
            scale_bar_um: 50.0,
            time_label: Some(t.into()),
        }
    }

    #[test]
    fn micrograph_is_labelled_synthetic_and_well_formed() {
        let svg = micrograph(&frame("t = −2 s")).unwrap();
        check_svg(&svg).unwrap();
        assert!(svg.contains(SYNTHETIC_LABEL));
        assert!(svg.contains("50 µm") && svg.contains("t = −2 s"));
        // the NaN splits the filament into two runs, three strokes each
        assert_eq!(svg.matches("<polyline").count(), 2 * 3 + 2);
    }

    #[test]
    fn grid_has_one_frame_per_snapshot_and_escapes_labels() {
        let frames = vec![frame("<b>"), frame("t = 0 s"), frame("t = 2 s")];
        let svg = micrograph_grid(&frames, 2).unwrap();
        check_svg(&svg).unwrap();
        assert_eq!(svg.matches("<svg").count(), 4);
        assert!(svg.contains("&lt;b&gt;") && !svg.contains("<b>"));
        // deterministic: same input, same bytes (ids derived from content)
        assert_eq!(svg, micrograph_grid(&frames, 2).unwrap());
    }

    #[test]
    fn bad_frames_are_refused() {
        let mut m = frame("x");
        m.filaments[0].width_um = f64::NAN;
        assert!(micrograph(&m).is_err());
        let mut m = frame("x");
        m.x_um = (10.0, 0.0);
        assert!(micrograph(&m).is_err());
        let mut m = frame("x");
        m.scale_bar_um = 500.0;
        assert!(micrograph(&m).is_err());
        assert!(micrograph_grid(&[], 2).is_err());
    }
}
