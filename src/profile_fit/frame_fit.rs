//! The per-frame fit (Methods: "First the theoretical profile with the smallest mean square
//! distance is determined individually for each frame … with simulation time, L_c, rotation,
//! and translation as free parameters"): a grid search over every library snapshot, refined by
//! Nelder–Mead in (ln Γ, u) on the interpolated model, rotation and translation in closed form.
//! Also the robust rejection of outlier points against the per-frame fit.

use super::ProfileFitError;
use super::contour::PreparedFrame;
use super::minimise::nelder_mead;
use super::model::{ContourScratch, ProfileModel, penalty};
use super::procrustes::{Alignment, Moments};
use super::sums::{ModelSums, add_model_sums, point_sums};
use crate::stats::quantile::quantile_sorted;
use std::cell::RefCell;

/// The best theoretical profile for one frame on its own.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameFit {
    pub frame: u32,
    pub time_s: f64,
    pub gamma: f64,
    pub critical_length_um: f64,
    /// Fraction of the time to 90° head angle, u = t/t₉₀(Γ).
    pub time_fraction: f64,
    /// Simulation time in units of t₀ at this Γ.
    pub sim_time: f64,
    pub head_angle_rad: f64,
    pub alignment: Alignment,
    /// Mean square distance ∫ d² ds / L (µm²).
    pub residual_um2: f64,
    pub n_points: usize,
}

/// Adds the contour sums of one frame against the model contour at `at` = (ln Γ, u), with
/// weight `weight` (`sums::add_model_sums`).
pub(crate) fn add_frame_model_sums(
    model: &ProfileModel,
    frame: &PreparedFrame,
    length_um: f64,
    (ln_gamma, u): (f64, f64),
    weight: f64,
    sums: &mut ModelSums,
    scratch: &mut ContourScratch,
) -> Result<(), ProfileFitError> {
    let vertices = model.contour_into(ln_gamma, u, scratch)?;
    add_model_sums(frame, vertices, length_um, weight, sums);
    Ok(())
}

/// The frame's moments against the model at (ln Γ, u); `points` holds its point sums.
fn frame_moments(
    model: &ProfileModel,
    frame: &PreparedFrame,
    length_um: f64,
    at: (f64, f64),
    points: &Moments,
    scratch: &mut ContourScratch,
) -> Result<Moments, ProfileFitError> {
    let mut sums = ModelSums::default();
    add_frame_model_sums(model, frame, length_um, at, 1.0, &mut sums, scratch)?;
    Ok(points.with(&sums))
}

/// Best (ln Γ, u, residual) over the library snapshots, for each handedness [plain, mirrored].
pub(crate) fn grid_search(
    model: &ProfileModel,
    frame: &PreparedFrame,
    length_um: f64,
) -> [(f64, f64, f64); 2] {
    let mut best = [(0.0, 0.0, f64::INFINITY); 2];
    let (nodes, contours) = model.nodes();
    contours.for_each_moments(frame, length_um, |k, m| {
        let (lg, u) = nodes[k];
        for (h, slot) in best.iter_mut().enumerate() {
            let r = m.solve(h == 1).residual;
            if r < slot.2 {
                *slot = (lg, u, r);
            }
        }
    });
    best
}

/// Frame cost at x = (ln Γ, u) with the box penalty of `model::penalty`.
fn frame_cost(
    model: &ProfileModel,
    frame: &PreparedFrame,
    length_um: f64,
    mirrored: bool,
    points: &Moments,
    scratch: &mut ContourScratch,
    x: &[f64],
) -> f64 {
    let (lo, hi) = model.ln_gamma_range();
    let Ok(m) = frame_moments(model, frame, length_um, (x[0], x[1]), points, scratch) else {
        return f64::INFINITY;
    };
    let base = m.solve(mirrored).residual;
    let excess =
        (lo - x[0]).max(0.0) + (x[0] - hi).max(0.0) + (-x[1]).max(0.0) + (x[1] - 1.0).max(0.0);
    base + penalty(excess, base)
}

/// Refines the grid optimum of one frame; Γ and u are clamped into the library box.
pub(crate) fn refine_frame(
    model: &ProfileModel,
    frame: &PreparedFrame,
    length_um: f64,
    mirrored: bool,
    start: (f64, f64),
    critical_gamma: f64,
    max_iters: u64,
) -> Result<FrameFit, ProfileFitError> {
    let (dg, du) = model.local_steps(start.0);
    let mut points = Moments::default();
    point_sums(frame, 1.0, &mut points);
    let scratch = RefCell::new(ContourScratch::default());
    let (x, _) = nelder_mead(
        |x| {
            let scratch = &mut scratch.borrow_mut();
            frame_cost(model, frame, length_um, mirrored, &points, scratch, x)
        },
        &[start.0, start.1],
        &[0.5 * dg, 0.5 * du],
        max_iters,
    )
    .map_err(|why| ProfileFitError::FitFailed {
        event: format!("frame {}", frame.frame),
        why,
    })?;
    let (lo, hi) = model.ln_gamma_range();
    let (lg, u) = (x[0].clamp(lo, hi), x[1].clamp(0.0, 1.0));
    let m = frame_moments(
        model,
        frame,
        length_um,
        (lg, u),
        &points,
        &mut scratch.borrow_mut(),
    )?;
    let alignment = m.solve(mirrored);
    let gamma = lg.exp();
    Ok(FrameFit {
        frame: frame.frame,
        time_s: frame.time_s,
        gamma,
        critical_length_um: length_um * (critical_gamma / gamma).cbrt(),
        time_fraction: u,
        sim_time: u * model.time_to_90(lg),
        head_angle_rad: model.head_angle(lg, u)?,
        residual_um2: alignment.residual,
        alignment,
        n_points: frame.points.len(),
    })
}

/// Distances of the frame's points to the placed model contour (µm).
pub(crate) fn point_distances(
    model: &ProfileModel,
    frame: &PreparedFrame,
    length_um: f64,
    ln_gamma: f64,
    u: f64,
    alignment: &Alignment,
) -> Result<Vec<f64>, ProfileFitError> {
    let vertices = model.contour(ln_gamma, u)?;
    let mut buf = Vec::new();
    frame.sample(&vertices, length_um, &mut buf);
    Ok(frame
        .points
        .iter()
        .zip(&buf)
        .map(|(p, q)| {
            let r = alignment.apply(*q);
            (p[0] - r[0]).hypot(p[1] - r[1])
        })
        .collect())
}

/// Points farther than `k` robust standard deviations from the fit, where σ̂ = median(d)/√(2 ln 2)
/// (the median of a Rayleigh distance for isotropic Gaussian noise of σ per coordinate), with a
/// floor of 1e-3·L so noise-free data keep points that merely carry model error. At most 10% of
/// a frame is rejected: beyond that the frame disagrees with the model as a whole, which is for
/// the residual, not the outlier filter, to show. Returns indices into `distances`.
pub(crate) fn outliers(distances: &[f64], k: f64, length_um: f64) -> Vec<usize> {
    if distances.len() < 5 {
        return Vec::new();
    }
    let mut sorted = distances.to_vec();
    sorted.sort_by(f64::total_cmp);
    let median = quantile_sorted(&sorted, 0.5);
    let sigma = median / (2.0 * std::f64::consts::LN_2).sqrt();
    let threshold = (k * sigma).max(1e-3 * length_um);
    let out: Vec<usize> = (0..distances.len())
        .filter(|&j| distances[j] > threshold)
        .collect();
    if out.len() * 10 > distances.len() {
        Vec::new()
    } else {
        out
    }
}

/// Spikes: points far from the midpoint of their neighbours, found before any fit because a
/// spike also corrupts the chord-length arclength of every later point. For noise σ per
/// coordinate, p_j − (p_{j−1}+p_{j+1})/2 has σ√1.5 per coordinate, so its length has median
/// 1.44σ; a point beyond `k`·σ̂·√1.5 (floor 1e-3·L) is removed, the largest first, and its
/// neighbours re-tested, at most 10% of the points. End points are left to the model-based
/// test. Returns a keep mask.
pub(crate) fn spike_mask(points: &[[f64; 2]], k: f64, length_um: f64) -> Vec<bool> {
    let m = points.len();
    let mut keep = vec![true; m];
    if m < 7 || !k.is_finite() {
        return keep;
    }
    let kept_neighbours = |keep: &[bool], j: usize| -> Option<(usize, usize)> {
        let a = (0..j).rev().find(|&i| keep[i])?;
        let b = (j + 1..m).find(|&i| keep[i])?;
        Some((a, b))
    };
    let spike = |keep: &[bool], j: usize| -> f64 {
        match kept_neighbours(keep, j) {
            Some((a, b)) => {
                let mid = [
                    0.5 * (points[a][0] + points[b][0]),
                    0.5 * (points[a][1] + points[b][1]),
                ];
                (points[j][0] - mid[0]).hypot(points[j][1] - mid[1])
            }
            None => 0.0,
        }
    };
    let mut d: Vec<f64> = (1..m - 1).map(|j| spike(&keep, j)).collect();
    d.sort_by(f64::total_cmp);
    let sigma = quantile_sorted(&d, 0.5) / (1.5f64.sqrt() * (2.0 * std::f64::consts::LN_2).sqrt());
    let threshold = (k * sigma * 1.5f64.sqrt()).max(1e-3 * length_um);
    for _ in 0..m / 10 {
        let (j, dj) = (1..m - 1)
            .filter(|&j| keep[j])
            .map(|j| (j, spike(&keep, j)))
            .fold((0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
        if dj <= threshold {
            break;
        }
        keep[j] = false;
    }
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rayleigh-distributed distances (deterministic quantiles) with two planted 20σ points:
    /// exactly those two are flagged; a frame with 20% far points flags none.
    #[test]
    fn outlier_rule() {
        let m = 100;
        let mut d: Vec<f64> = (0..m)
            .map(|j| {
                let p = (j as f64 + 0.5) / m as f64;
                0.2 * (-2.0 * (1.0 - p).ln()).sqrt()
            })
            .collect();
        d[10] = 4.0;
        d[50] = 5.0;
        assert_eq!(outliers(&d, 6.0, 100.0), vec![10, 50]);
        for x in d.iter_mut().take(20) {
            *x = 9.0;
        }
        assert!(outliers(&d, 6.0, 100.0).is_empty());
    }

    /// A gently curved line of 60 points with ±0.1 alternating jitter and two 10 µm spikes:
    /// exactly the spikes are masked; without spikes nothing is.
    #[test]
    fn spike_rule() {
        let mut pts: Vec<[f64; 2]> = (0..60)
            .map(|j| {
                let s = 2.0 * j as f64;
                let jitter = if j % 2 == 0 { 0.1 } else { -0.1 } * ((j % 3) as f64 + 0.5);
                [s, 0.002 * s * s + jitter]
            })
            .collect();
        assert!(spike_mask(&pts, 6.0, 120.0).iter().all(|k| *k));
        pts[17][1] += 10.0;
        pts[40][0] -= 10.0;
        let keep = spike_mask(&pts, 6.0, 120.0);
        let gone: Vec<usize> = (0..60).filter(|&j| !keep[j]).collect();
        assert_eq!(gone, vec![17, 40]);
    }
}
