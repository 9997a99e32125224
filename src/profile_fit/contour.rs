//! Measured contours: grouping `contours.csv` rows into events and frames, and preparing a
//! frame for fitting — arclength positions of its points along the measured polyline and the
//! trapezoid weights that turn a sum over points into the integral along the contour.

use std::sync::OnceLock;

use super::ProfileFitError;
use super::model::{Stencil, sample_contour, sample_with, stencil};
use crate::dataset::schema::ContourRow;

/// One frame of one event: points from head (index 0) to tail, in µm.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MeasuredFrame {
    pub frame: u32,
    /// Time since the head's first contact.
    pub time_s: f64,
    pub points_um: Vec<[f64; 2]>,
}

/// The contour time series of one buckling event, frames in time order.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EventContours {
    pub event: String,
    pub frames: Vec<MeasuredFrame>,
}

/// Groups rows (any event order; within an event, frames and points ascending as the design
/// requires) into events in order of first appearance.
pub fn group_events(rows: &[ContourRow]) -> Result<Vec<EventContours>, ProfileFitError> {
    let mut events: Vec<EventContours> = Vec::new();
    let mut index: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for r in rows {
        let bad = |why: String| ProfileFitError::BadContours {
            event: r.event.clone(),
            why,
        };
        if !(r.time_s.is_finite() && r.x_um.is_finite() && r.y_um.is_finite()) {
            return Err(bad(format!(
                "frame {} point {}: non-finite value",
                r.frame, r.point
            )));
        }
        let k = *index.entry(r.event.as_str()).or_insert_with(|| {
            events.push(EventContours {
                event: r.event.clone(),
                frames: Vec::new(),
            });
            events.len() - 1
        });
        let ev = &mut events[k];
        match ev.frames.last_mut() {
            Some(f) if f.frame == r.frame => {
                if r.point as usize != f.points_um.len() {
                    return Err(bad(format!(
                        "frame {}: point {} follows point {}",
                        r.frame,
                        r.point,
                        f.points_um.len() - 1
                    )));
                }
                if r.time_s != f.time_s {
                    return Err(bad(format!("frame {}: two different times", r.frame)));
                }
                f.points_um.push([r.x_um, r.y_um]);
            }
            last => {
                if let Some(f) = last
                    && (r.frame <= f.frame || r.time_s <= f.time_s)
                {
                    return Err(bad(format!(
                        "frame {} (t = {} s) after frame {} (t = {} s): frames must increase in time",
                        r.frame, r.time_s, f.frame, f.time_s
                    )));
                }
                if r.point != 0 {
                    return Err(bad(format!(
                        "frame {} starts at point {}",
                        r.frame, r.point
                    )));
                }
                ev.frames.push(MeasuredFrame {
                    frame: r.frame,
                    time_s: r.time_s,
                    points_um: vec![[r.x_um, r.y_um]],
                });
            }
        }
    }
    Ok(events)
}

/// A frame ready for the residual: points (shifted by the event's centring offset), their
/// normalised arclength s ∈ [0,1] and trapezoid weights summing to 1, so Σ w d² is the
/// mean square distance ∫ d² ds / L.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PreparedFrame {
    pub frame: u32,
    pub time_s: f64,
    pub points: Vec<[f64; 2]>,
    /// Index of each kept point in the measured frame.
    pub index: Vec<usize>,
    pub s: Vec<f64>,
    pub w: Vec<f64>,
    /// Polyline length of the kept points (µm).
    pub contour_um: f64,
    /// The frame shows only part of the filament: `s` is absolute arclength over L.
    pub partial: bool,
    /// `model::stencil` of `s` for the vertex count of the first contour sampled.
    stencil: StencilCache,
}

/// A cache derived from `s`: not part of what a frame is, so two frames compare equal
/// whether or not either has sampled yet.
#[derive(Clone, Debug, Default)]
struct StencilCache(OnceLock<(usize, Stencil)>);

impl PartialEq for StencilCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl PreparedFrame {
    /// The model contour `vertices` (units of L) at this frame's points, scaled by `length`;
    /// identical to `model::sample_contour`, with the stencil computed once per frame.
    pub(crate) fn sample(&self, vertices: &[[f64; 2]], length: f64, out: &mut Vec<[f64; 2]>) {
        match self.stencil_for(vertices.len()) {
            Some(stencil) => sample_with(vertices, stencil, length, out),
            None => sample_contour(vertices, &self.s, length, out),
        }
    }

    /// The stencil for `vertices` points: the cached one, or one made now.
    pub(crate) fn stencil_of(&self, vertices: usize) -> std::borrow::Cow<'_, Stencil> {
        match self.stencil_for(vertices) {
            Some(s) => std::borrow::Cow::Borrowed(s),
            None => std::borrow::Cow::Owned(stencil(&self.s, vertices)),
        }
    }

    /// The cached stencil if it was made for `vertices` points.
    pub(crate) fn stencil_for(&self, vertices: usize) -> Option<&Stencil> {
        let (count, stencil) = self
            .stencil
            .0
            .get_or_init(|| (vertices, stencil(&self.s, vertices)));
        (*count == vertices).then_some(stencil)
    }
}

/// Arclength positions come from the cumulative chord length of the measured polyline,
/// normalised to its total, so head ↦ 0 and tail ↦ 1 whatever the small length bias of noisy
/// chords; `keep` drops rejected outliers before the chords are summed, so an outlier does not
/// shift the arclength of every point behind it. With `partial_of = Some(L)` the frame shows
/// only the head's part of a filament of length L (its tail out of frame): positions are the
/// absolute arclength over L, ending below 1.
pub(crate) fn prepare_frame(
    frame: &MeasuredFrame,
    offset: [f64; 2],
    keep: &[bool],
    partial_of: Option<f64>,
) -> Option<PreparedFrame> {
    let index: Vec<usize> = (0..frame.points_um.len())
        .filter(|&j| keep.get(j).copied().unwrap_or(false))
        .collect();
    let points: Vec<[f64; 2]> = index
        .iter()
        .map(|&j| {
            let p = frame.points_um[j];
            [p[0] - offset[0], p[1] - offset[1]]
        })
        .collect();
    if points.len() < 2 {
        return None;
    }
    let mut s = Vec::with_capacity(points.len());
    let mut acc = 0.0;
    s.push(0.0);
    for pair in points.windows(2) {
        acc += (pair[1][0] - pair[0][0]).hypot(pair[1][1] - pair[0][1]);
        s.push(acc);
    }
    if acc <= 0.0 || !acc.is_finite() {
        return None;
    }
    let norm = partial_of.map_or(acc, |l| l.max(acc));
    s.iter_mut().for_each(|x| *x /= norm);
    let m = s.len();
    let w = (0..m)
        .map(|j| {
            let lo = if j == 0 { s[0] } else { s[j - 1] };
            let hi = if j + 1 == m { s[m - 1] } else { s[j + 1] };
            0.5 * (hi - lo)
        })
        .collect();
    Some(PreparedFrame {
        frame: frame.frame,
        time_s: frame.time_s,
        points,
        index,
        s,
        w,
        contour_um: acc,
        partial: partial_of.is_some(),
        stencil: StencilCache::default(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(event: &str, frame: u32, time_s: f64, point: u32, x: f64) -> ContourRow {
        ContourRow {
            event: event.into(),
            frame,
            time_s,
            point,
            x_um: x,
            y_um: 0.0,
        }
    }

    /// Two interleaved events group correctly; unsorted points and frames are refused.
    #[test]
    fn grouping_and_order_checks() {
        let rows = vec![
            row("a", 0, 0.0, 0, 0.0),
            row("a", 0, 0.0, 1, 1.0),
            row("b", 0, 0.0, 0, 0.0),
            row("a", 1, 0.5, 0, 0.0),
            row("b", 0, 0.0, 1, 2.0),
        ];
        let ev = group_events(&rows).unwrap();
        assert_eq!(ev.len(), 2);
        assert_eq!(ev[0].frames.len(), 2);
        assert_eq!(ev[1].frames[0].points_um, vec![[0.0, 0.0], [2.0, 0.0]]);
        let bad = vec![row("a", 0, 0.0, 0, 0.0), row("a", 0, 0.0, 2, 1.0)];
        assert!(group_events(&bad).is_err());
        let bad = vec![row("a", 1, 1.0, 0, 0.0), row("a", 0, 0.5, 0, 1.0)];
        assert!(group_events(&bad).is_err());
        let bad = vec![row("a", 0, f64::NAN, 0, 0.0)];
        assert!(group_events(&bad).is_err());
    }

    /// Equally spaced points on a straight line: s = j/(m−1) and trapezoid weights
    /// (h/2, h, …, h, h/2), which integrate a linear function exactly (∫₀¹ s ds = 1/2).
    #[test]
    fn arclength_and_weights() {
        let f = MeasuredFrame {
            frame: 0,
            time_s: 0.0,
            points_um: (0..11).map(|i| [3.0 * i as f64, 0.0]).collect(),
        };
        let p = prepare_frame(&f, [0.0, 0.0], &[true; 11], None).unwrap();
        assert!((p.contour_um - 30.0).abs() < 1e-12);
        assert!((p.s[4] - 0.4).abs() < 1e-15);
        assert!((p.w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let integral: f64 = p.w.iter().zip(&p.s).map(|(w, s)| w * s).sum();
        assert!((integral - 0.5).abs() < 1e-15);
    }
}
