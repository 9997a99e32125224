//! Which frames of a tracked event the Kirchhoff fit may use. Real tracking (and the stand-in's
//! bead-chain events) gives more than the theory describes: frames before the head's first
//! contact, the head sliding down a wall before it lodges in the trap's apex, a tail partly
//! out of the region of interest, an occasional outlier frame. The theory holds a head fixed
//! at the obstacle from contact on (Kurjahn et al., "Buckling theory"), so the fit keeps the
//! frames from the moment the head has come to rest, and drops frames that contradict their
//! neighbours:
//!
//! - **isolated jumps**: a frame whose head lies far from both neighbours' heads while those
//!   agree with each other (a stage jolt, a tracking slip), by more than 3× the neighbours'
//!   own distance and the rest step;
//! - **before rest**: the head at rest still creeps and its position is measured with noise;
//!   the rest step is 4× the median frame-to-frame head displacement over the last half of the
//!   frames (at least 0.5 µm), and the first kept frame is the first from which the head moves
//!   by less than that in each of the next three frame-to-frame steps (approach and sliding
//!   frames go; a late tracking wobble of the head does not throw the series away).
//! - **residual outliers** (after the global fit, `event`): frames whose root-mean-square
//!   distance from the fitted model exceeds 3× the median over frames, the median plus six
//!   robust standard deviations (1.4826 × median absolute deviation), and the median plus
//!   1 µm (the model's own error grows with the amplitude, so the last frames of a well-fitted
//!   event fit a little worse; they carry the most information and must not go).

use super::contour::EventContours;

/// The smallest excess residual (µm) that makes a frame an outlier.
const RESIDUAL_FLOOR_UM: f64 = 1.0;

/// What was trimmed from an event, by frame number.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Trimming {
    /// Frames before the head came to rest (approach, sliding on a wall).
    pub before_rest: Vec<u32>,
    /// Frames whose head jumped away from both neighbours.
    pub jumps: Vec<u32>,
    /// Frames rejected after the global fit for their residual.
    pub residual_outliers: Vec<u32>,
    /// Frames shorter than the filament (tail out of frame), fitted on their visible part.
    pub partial: Vec<u32>,
}

impl Trimming {
    pub fn n_dropped(&self) -> usize {
        self.before_rest.len() + self.jumps.len() + self.residual_outliers.len()
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    crate::stats::quantile::quantile_sorted(&v, 0.5)
}

/// Frames to drop by the head's motion (isolated jumps, then frames before rest); returns the
/// kept contours and what went. Needs at least three frames to judge; fewer are kept as they are.
pub fn trim_by_head(contours: &EventContours) -> (EventContours, Trimming) {
    let frames = &contours.frames;
    let n = frames.len();
    let mut trimming = Trimming::default();
    if n < 3 {
        return (contours.clone(), trimming);
    }
    let heads: Vec<[f64; 2]> = frames.iter().map(|f| f.points_um[0]).collect();
    // The rest step from the last half of `idx` (frame-to-frame head displacements).
    let rest_step = |idx: &[usize]| -> f64 {
        let tail = &idx[idx.len() / 2..];
        let steps: Vec<f64> = tail
            .windows(2)
            .map(|w| dist(heads[w[0]], heads[w[1]]))
            .collect();
        if steps.is_empty() {
            return 0.5;
        }
        (4.0 * median(steps)).max(0.5)
    };
    let all: Vec<usize> = (0..n).collect();
    let step = rest_step(&all);
    let mut jump = vec![false; n];
    for k in 0..n {
        let (a, b) = match k {
            0 => (1, 2),
            k if k + 1 == n => (k - 1, k - 2),
            k => (k - 1, k + 1),
        };
        let own = dist(heads[a], heads[b]).max(step);
        if dist(heads[k], heads[a]) > 3.0 * own && dist(heads[k], heads[b]) > 3.0 * own {
            jump[k] = true;
        }
    }
    let kept: Vec<usize> = (0..n).filter(|&k| !jump[k]).collect();
    if kept.len() < 3 {
        return (contours.clone(), trimming);
    }
    let step = rest_step(&kept);
    let still: Vec<bool> = kept
        .windows(2)
        .map(|w| dist(heads[w[0]], heads[w[1]]) < step)
        .collect();
    let run = 3.min(still.len());
    let first = (0..=still.len() - run)
        .find(|&p| still[p..p + run].iter().all(|&s| s))
        .unwrap_or(0);
    trimming.jumps = (0..n)
        .filter(|&k| jump[k])
        .map(|k| frames[k].frame)
        .collect();
    trimming.before_rest = kept[..first].iter().map(|&k| frames[k].frame).collect();
    let out = EventContours {
        event: contours.event.clone(),
        frames: kept[first..].iter().map(|&k| frames[k].clone()).collect(),
    };
    (out, trimming)
}

/// Indices of frames whose RMS residual is an outlier (module doc).
pub fn residual_outliers(rms_um: &[f64]) -> Vec<usize> {
    if rms_um.len() < 4 {
        return vec![];
    }
    let m = median(rms_um.to_vec());
    let mad = median(rms_um.iter().map(|r| (r - m).abs()).collect());
    let limit = (3.0 * m)
        .max(m + 6.0 * 1.4826 * mad)
        .max(m + RESIDUAL_FLOOR_UM);
    rms_um
        .iter()
        .enumerate()
        .filter(|(_, r)| **r > limit)
        .map(|(k, _)| k)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile_fit::contour::MeasuredFrame;

    fn frame(k: u32, head: [f64; 2]) -> MeasuredFrame {
        MeasuredFrame {
            frame: k,
            time_s: f64::from(k),
            points_um: vec![head, [head[0] + 10.0, head[1]]],
        }
    }

    /// Two approach frames (head moving 5 µm per frame), one sliding frame, then a head at
    /// rest with 0.1 µm jitter and one frame jolted by 8 µm: the approach and sliding frames
    /// go as "before rest", the jolt as a jump, the rest stays.
    #[test]
    fn approach_sliding_and_a_jolt_are_trimmed() {
        let jitter = [0.1, -0.05, 0.0, 0.08, -0.1, 0.05, 0.0, -0.07];
        let mut frames = vec![
            frame(0, [20.0, 5.0]),
            frame(1, [15.0, 4.0]),
            frame(2, [6.0, 2.0]),
        ];
        for (j, d) in jitter.iter().enumerate() {
            frames.push(frame(3 + j as u32, [*d, -d]));
        }
        frames[7].points_um[0] = [8.0, 0.0];
        let ev = EventContours {
            event: "e".into(),
            frames,
        };
        let (kept, t) = trim_by_head(&ev);
        assert_eq!(t.before_rest, vec![0, 1, 2]);
        assert_eq!(t.jumps, vec![7]);
        assert_eq!(kept.frames.len(), 7);
        assert!(kept.frames.iter().all(|f| f.frame >= 3 && f.frame != 7));
    }

    #[test]
    fn residual_outliers_are_robust() {
        let mut r = vec![0.3, 0.35, 0.28, 0.32, 0.31, 0.29, 0.33];
        assert!(residual_outliers(&r).is_empty());
        r.push(4.0);
        assert_eq!(residual_outliers(&r), vec![7]);
    }
}
