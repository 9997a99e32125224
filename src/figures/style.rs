//! The house style of every panel: species colours, font sizes, canvas sizes, tick labels.
//!
//! Colours come from the Okabe–Ito palette (Okabe & Ito 2008, "Color Universal Design"), which
//! stays distinguishable for the common forms of colour blindness and in grey-scale print.
//! The two species of the paper have fixed colours so they match across all figures; further
//! species (a lab adding its own data) get the remaining palette entries by their index.

use plotters::style::{FontDesc, IntoFont, RGBColor, TextStyle};

use super::FigureError;

/// *Oscillatoria lutea* (SAG 1459-3): Okabe–Ito orange.
pub const OSCILLATORIA_LUTEA: RGBColor = RGBColor(0xE6, 0x9F, 0x00);
/// *Kamptonema animale* (SAG 1459-6): Okabe–Ito blue.
pub const KAMPTONEMA_ANIMALE: RGBColor = RGBColor(0x00, 0x72, 0xB2);
/// Further species, in order of their index among the species that are not the two above.
pub const EXTRA_SPECIES: [RGBColor; 5] = [
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0x7F, 0x7F, 0x7F), // grey
];
/// Best fit / model overlays that must stand out from data (Fig. 4a "red").
pub const FIT_RED: RGBColor = RGBColor(0xD6, 0x27, 0x28);
/// Extracted contours in Fig. 4a ("green").
pub const CONTOUR_GREEN: RGBColor = RGBColor(0x2C, 0xA0, 0x2C);
/// Zones where buckling is not observed (`L < Lc − ΔLc`, Fig. 4c,d).
pub const ZONE_DARK: RGBColor = RGBColor(0xBD, 0xBD, 0xBD);
/// Zones inside `Lc ± ΔLc` (Fig. 4c,d).
pub const ZONE_LIGHT: RGBColor = RGBColor(0xE6, 0xE6, 0xE6);
/// Axis lines, text and median lines.
pub const INK: RGBColor = RGBColor(0x1A, 0x1A, 0x1A);

/// Colour of a species, fixed for the paper's species by id and otherwise chosen by
/// `extra_index` (the species' position among the non-paper species), cycling the palette.
pub fn species_colour(species_id: &str, extra_index: usize) -> RGBColor {
    match species_id {
        "oscillatoria_lutea" => OSCILLATORIA_LUTEA,
        "kamptonema_animale" => KAMPTONEMA_ANIMALE,
        _ => EXTRA_SPECIES[extra_index % EXTRA_SPECIES.len()],
    }
}

/// Colour of the `i`-th member of a set of unordered categories (solvers, Γ values, chain
/// lengths): the full Okabe–Ito palette without yellow, which is unreadable as a line on white.
pub fn categorical(i: usize) -> RGBColor {
    const ALL: [RGBColor; 7] = [
        KAMPTONEMA_ANIMALE,
        OSCILLATORIA_LUTEA,
        EXTRA_SPECIES[0],
        EXTRA_SPECIES[1],
        EXTRA_SPECIES[2],
        EXTRA_SPECIES[3],
        INK,
    ];
    ALL[i % ALL.len()]
}

/// The light variant of a colour (non-buckling events in Fig. 3e,f): mixed with white.
pub fn lighten(c: RGBColor, white_fraction: f64) -> RGBColor {
    let w = white_fraction.clamp(0.0, 1.0);
    let mix = |v: u8| -> u8 { (f64::from(v) * (1.0 - w) + 255.0 * w).round() as u8 };
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

/// `#rrggbb` for hand-written SVG.
pub fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Font sizes in CSS pixels *as rendered*. A panel is drawn at about 520 px wide; printed at
/// half a page width (≈ 9 cm) the tick labels come out at ≈ 7 pt, the axis labels at ≈ 8 pt.
pub const TICK_PX: f64 = 15.0;
pub const LABEL_PX: f64 = 17.0;
pub const LEGEND_PX: f64 = 14.0;
pub const ANNOTATION_PX: f64 = 15.0;
/// Generic family: the viewer's sans-serif, so the SVG needs no embedded font.
pub const FONT_FAMILY: &str = "sans-serif";

/// A text style whose rendered size is `px`. plotters' SVG backend writes `font-size` as the
/// requested size divided by 1.24 (plotters-svg `draw_text`), so the request is scaled up here.
pub fn font(px: f64) -> TextStyle<'static> {
    let desc: FontDesc<'static> = (FONT_FAMILY, px * 1.24).into_font();
    TextStyle::from(desc).color(&INK)
}

/// Canvas size of one panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Size {
    pub width_px: u32,
    pub height_px: u32,
}

impl Size {
    /// The default single-panel size.
    pub const PANEL: Size = Size {
        width_px: 520,
        height_px: 380,
    };
    /// A wide panel (broken axes, time series of contours).
    pub const WIDE: Size = Size {
        width_px: 820,
        height_px: 380,
    };

    pub(crate) fn checked(self) -> Result<(u32, u32), FigureError> {
        let ok = |v: u32| (16..=8000).contains(&v);
        if ok(self.width_px) && ok(self.height_px) {
            Ok((self.width_px, self.height_px))
        } else {
            Err(FigureError::InvalidSize {
                width_px: self.width_px,
                height_px: self.height_px,
            })
        }
    }
}

/// Tick label: plain decimals for ordinary magnitudes, `a.b×10^n` style (`1.5e-3`) otherwise,
/// trailing zeros removed so "2.50" prints as "2.5".
pub fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        // scientific, in the notation of the paper: 1.5×10⁻²², and 10⁻⁴ for a power of ten
        let e = a.log10().floor() as i32;
        let m = v / 10f64.powi(e);
        let m_text = format!("{m:.1}");
        let m_text = m_text.trim_end_matches('0').trim_end_matches('.');
        return match m_text {
            "1" => format!("10{}", superscript(e)),
            "-1" => format!("-10{}", superscript(e)),
            _ => format!("{m_text}×10{}", superscript(e)),
        };
    }
    let decimals = if a >= 100.0 {
        0
    } else if a >= 1.0 {
        2
    } else {
        (-a.log10().floor()) as usize + 2
    };
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// An integer in Unicode superscript digits, for `×10⁻³` style exponents.
pub fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// `v` with `sig` significant digits; scientific notation outside [1e-3, 1e5).
pub fn significant(v: f64, sig: usize) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{:.*e}", sig.saturating_sub(1), v);
        // 6.870e-3 → 6.87×10⁻³ reads like the paper
        return match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                let e: i32 = e.parse().unwrap_or(0);
                format!("{m}×10{}", superscript(e))
            }
            None => s,
        };
    }
    let digits_before = a.log10().floor() as i64 + 1;
    let decimals = (sig as i64 - digits_before).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    #[test]
    fn significant_digits() {
        assert_eq!(super::significant(30.5722, 4), "30.57");
        assert_eq!(super::significant(7.837, 4), "7.837");
        assert_eq!(super::significant(6.87e-3, 3), "0.00687");
        assert_eq!(super::significant(1.5e-22, 3), "1.5×10⁻²²");
        assert_eq!(super::significant(2.0e6, 2), "2×10⁶");
        assert_eq!(super::significant(1234.6, 4), "1235");
        assert_eq!(super::significant(0.5, 4), "0.5000");
    }
    use super::*;

    #[test]
    fn paper_species_have_fixed_distinct_colours() {
        let lutea = species_colour("oscillatoria_lutea", 7);
        let animale = species_colour("kamptonema_animale", 7);
        assert_eq!(lutea, OSCILLATORIA_LUTEA);
        assert_eq!(animale, KAMPTONEMA_ANIMALE);
        assert_ne!(lutea, animale);
        // further species never reuse the two fixed colours
        for i in 0..EXTRA_SPECIES.len() {
            let c = species_colour("new_species", i);
            assert!(c != lutea && c != animale);
        }
    }

    #[test]
    fn lighten_mixes_towards_white() {
        assert_eq!(lighten(RGBColor(0, 100, 255), 0.5), RGBColor(128, 178, 255));
        assert_eq!(lighten(INK, 0.0), INK);
        assert_eq!(hex(RGBColor(0, 0x72, 0xB2)), "#0072b2");
    }

    #[test]
    fn tick_labels_are_compact() {
        assert_eq!(tick_label(2.5), "2.5");
        assert_eq!(tick_label(250.0), "250");
        assert_eq!(tick_label(0.05), "0.05");
        assert_eq!(tick_label(0.0), "0");
        assert_eq!(tick_label(1.5e-22), "1.5×10⁻²²");
        assert_eq!(tick_label(1e-4), "10⁻⁴");
        assert_eq!(tick_label(2e6), "2×10⁶");
        assert_eq!(tick_label(-3.0), "-3");
        assert_eq!(superscript(-22), "⁻²²");
        assert_eq!(superscript(10), "¹⁰");
    }

    #[test]
    fn sizes_are_checked() {
        assert!(Size::PANEL.checked().is_ok());
        assert!(
            Size {
                width_px: 0,
                height_px: 10
            }
            .checked()
            .is_err()
        );
    }
}
