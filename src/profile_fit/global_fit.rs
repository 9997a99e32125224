//! The global fit over all frames of an event (Methods: "the sum of the residuals of all time
//! steps was minimized simultaneously to derive a global parameter set, containing the time
//! scale t₀, a time offset, the critical length L_c, rotation, and translation").
//!
//! Parameters x = (ln Γ, ln τ₉₀, c): frame k at time t_k after first contact shows the model
//! at u_k = c + t_k/τ₉₀, where τ₉₀ = t₀·t₉₀(Γ) is the physical time from the solver start to a
//! head angle of 90° and c the time fraction at first contact. This parametrisation keeps Γ and
//! the clock nearly independent (changing Γ at fixed x₂, x₃ moves no frame in u), which suits
//! the simplex. One rotation, translation and handedness hold for all frames (the head is
//! pinned at the obstacle) and are eliminated in closed form on the pooled moments.
//! Frame weights (bootstrap multiplicities) scale each frame's residual.

use super::ProfileFitError;
use super::contour::PreparedFrame;
use super::frame_fit::add_frame_model_sums;
use super::minimise::nelder_mead;
use super::model::{ContourScratch, ProfileModel, penalty};
use super::procrustes::{Alignment, Moments};
use super::sums::{ModelSums, point_sums};
use crate::stats::quantile::quantile_sorted;
use std::cell::RefCell;

#[derive(Clone, Copy)]
pub(crate) struct GlobalProblem<'a> {
    pub model: &'a ProfileModel,
    pub frames: &'a [PreparedFrame],
    pub length_um: f64,
    pub mirrored: bool,
}

/// Time fraction of frame time `t` under x.
pub(crate) fn frame_fraction(x: &[f64], time_s: f64) -> f64 {
    x[2] + time_s / x[1].exp()
}

impl GlobalProblem<'_> {
    /// Pooled moments and the optimal placement at x (no penalty).
    pub fn alignment(&self, x: &[f64], weights: &[f64]) -> Result<Alignment, ProfileFitError> {
        let points = self.point_moments(weights);
        self.alignment_with(x, weights, &points, &mut ContourScratch::default())
    }

    /// The point sums of the frames with weights (`sums::point_sums`): the same at every x.
    fn point_moments(&self, weights: &[f64]) -> Moments {
        let mut m = Moments::default();
        for (f, &w) in self.frames.iter().zip(weights) {
            if w > 0.0 {
                point_sums(f, w, &mut m);
            }
        }
        m
    }

    /// [`alignment`](Self::alignment) with the point sums of `weights` made beforehand.
    fn alignment_with(
        &self,
        x: &[f64],
        weights: &[f64],
        points: &Moments,
        scratch: &mut ContourScratch,
    ) -> Result<Alignment, ProfileFitError> {
        let mut sums = ModelSums::default();
        for (f, &w) in self.frames.iter().zip(weights) {
            if w > 0.0 {
                let u = frame_fraction(x, f.time_s);
                add_frame_model_sums(
                    self.model,
                    f,
                    self.length_um,
                    (x[0], u),
                    w,
                    &mut sums,
                    scratch,
                )?;
            }
        }
        Ok(points.with(&sums).solve(self.mirrored))
    }

    /// Summed residual plus the box penalty on ln Γ and on c ∈ [−1, 1].
    fn cost(
        &self,
        x: &[f64],
        weights: &[f64],
        points: &Moments,
        scratch: &mut ContourScratch,
    ) -> f64 {
        let base = match self.alignment_with(x, weights, points, scratch) {
            Ok(a) if a.residual.is_finite() && x[1].is_finite() => a.residual,
            _ => return f64::INFINITY,
        };
        let (lo, hi) = self.model.ln_gamma_range();
        let excess = (lo - x[0]).max(0.0)
            + (x[0] - hi).max(0.0)
            + (-1.0 - x[2]).max(0.0)
            + (x[2] - 1.0).max(0.0);
        base + penalty(excess, base)
    }

    /// Nelder–Mead from `x0`; steps: a quarter of the library spacing in ln Γ, 10% in τ₉₀ and
    /// 0.05 in c.
    pub fn minimise(
        &self,
        x0: &[f64; 3],
        weights: &[f64],
        max_iters: u64,
        event: &str,
    ) -> Result<([f64; 3], f64), ProfileFitError> {
        let (dg, _) = self.model.local_steps(x0[0]);
        let points = self.point_moments(weights);
        let scratch = RefCell::new(ContourScratch::default());
        let (x, cost) = nelder_mead(
            |x| self.cost(x, weights, &points, &mut scratch.borrow_mut()),
            x0,
            &[0.25 * dg, 0.1, 0.05],
            max_iters,
        )
        .map_err(|why| ProfileFitError::FitFailed {
            event: event.to_string(),
            why,
        })?;
        if !(cost.is_finite() && x.iter().all(|v| v.is_finite())) {
            return Err(ProfileFitError::FitFailed {
                event: event.to_string(),
                why: format!("non-finite optimum {x:?} (cost {cost})"),
            });
        }
        Ok(([x[0], x[1], x[2]], cost))
    }
}

/// Starting point from the per-frame fits: ln Γ = median of the per-frame ln Γ (the median
/// rather than the paper's mean, because near-straight early frames constrain Γ poorly and
/// scatter widely), and the clock from a least-squares line u_k = c + t_k/τ₉₀ through the
/// per-frame time fractions. A line that does not rise (noise-dominated early frames) falls
/// back to c = 0 and τ₉₀ = the observed span divided by the observed span in u (at least 0.5).
pub(crate) fn start_from_frames(frames: &[(f64, f64, f64)]) -> [f64; 3] {
    let mut lg: Vec<f64> = frames.iter().map(|f| f.0).collect();
    lg.sort_by(f64::total_cmp);
    let ln_gamma = quantile_sorted(&lg, 0.5);
    let k = frames.len() as f64;
    let mt = frames.iter().map(|f| f.2).sum::<f64>() / k;
    let mu = frames.iter().map(|f| f.1).sum::<f64>() / k;
    let sxy: f64 = frames.iter().map(|f| (f.2 - mt) * (f.1 - mu)).sum();
    let sxx: f64 = frames.iter().map(|f| (f.2 - mt).powi(2)).sum();
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let span_t = frames.iter().map(|f| f.2).fold(f64::NEG_INFINITY, f64::max)
        - frames.iter().map(|f| f.2).fold(f64::INFINITY, f64::min);
    if slope > 0.0 && slope.is_finite() {
        [ln_gamma, (1.0 / slope).ln(), mu - slope * mt]
    } else {
        [ln_gamma, (span_t.max(f64::MIN_POSITIVE) / 0.5).ln(), 0.0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact line u = 0.2 + t/50 through three frames gives τ₉₀ = 50, c = 0.2; the median Γ
    /// ignores one wild frame.
    #[test]
    fn start_recovers_a_line() {
        let frames = [(4.0, 0.2, 0.0), (4.1, 0.4, 10.0), (9.0, 0.6, 20.0)];
        let x = start_from_frames(&frames);
        assert_eq!(x[0], 4.1);
        assert!((x[1].exp() - 50.0).abs() < 1e-9 && (x[2] - 0.2).abs() < 1e-12);
        let flat = [(4.0, 0.5, 0.0), (4.0, 0.5, 10.0)];
        let y = start_from_frames(&flat);
        assert!((y[1].exp() - 20.0).abs() < 1e-9 && y[2] == 0.0);
    }
}
