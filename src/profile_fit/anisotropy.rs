//! The friction anisotropy of one event: its contours fitted again with profile libraries
//! whose tangential friction is ε·η⊥ (`theory::kirchhoff::anisotropic`), ε on a grid, to find
//! the ε that fits best and the transverse η⊥ and force f there.
//!
//! Why: the paper's model has one isotropic η; a filament whose tail slides along itself more
//! easily than it moves sideways (η∥ < η⊥) is fitted with an η between the two (issue 15). The
//! ratio the paper asks about (figure 4b) is η⊥ against the free-gliding f/v₀ = η∥; with the
//! ε of best fit, η⊥·v₀/f estimates it, and 1/ε estimates it from the shapes alone.
//!
//! How: every library is fitted, without bootstrap, on the same points — the frames the
//! isotropic fit kept, their spikes removed (a test that needs no model), no model-based point
//! outliers, and the isotropic fit's handedness — so the residuals compare like with like; the
//! residual against ln ε is interpolated by the parabola through the best grid point and its
//! neighbours (the vertex, kept inside them), and ln η⊥, ln f linearly in ln ε between the
//! grid fits around it. A library whose fit fails is left out (and named); at least two must
//! remain.
//!
//! ```
//! use buckle::profile_fit::anisotropy::best_ratio;
//! // residuals of a fit on the grid ε = 0.35, 0.5, 0.71, 1: a minimum between 0.5 and 0.71
//! let (ln_eps, edge) = best_ratio(&[(0.35f64.ln(), 9.0), (0.5f64.ln(), 4.0), (0.71f64.ln(), 4.5),
//!     (1.0f64.ln(), 8.0)]);
//! assert!(!edge && ln_eps.exp() > 0.5 && ln_eps.exp() < 0.71);
//! ```

use rand_chacha::ChaCha8Rng;

use super::ProfileFitError;
use super::contour::EventContours;
use super::event::{EventFit, FitOptions, fit_event};
use super::model::ProfileModel;

/// The anisotropic refit of one event.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[allow(non_snake_case)]
pub struct FrictionRatioFit {
    /// ε̂ = η∥/η⊥ of the best fit.
    pub tangential_over_transverse: f64,
    /// η⊥ at ε̂, and the Γ, t₀ = η⊥L⁴/B it comes from (interpolated alike).
    pub transverse_friction_nNs_per_um2: f64,
    pub active_force_nN_per_um: f64,
    pub gamma: f64,
    pub t0_s: f64,
    /// (ε, summed squared residual in µm²) of every library, in ε order.
    pub residuals_um2: Vec<(f64, f64)>,
    /// ε̂ is the smallest or largest ε of the grid (the best fit may lie beyond it).
    pub at_grid_edge: bool,
}

/// ln ε̂ from (ln ε, residual) sorted by ε: the vertex of the parabola through the best point
/// and its neighbours (the three end points when the best is an end point), kept within those
/// three; `true` when ε̂ is an end of the grid (the best fit may lie beyond it).
pub fn best_ratio(points: &[(f64, f64)]) -> (f64, bool) {
    let Some(k) = (0..points.len()).min_by(|&a, &b| points[a].1.total_cmp(&points[b].1)) else {
        return (0.0, true);
    };
    if points.len() < 3 {
        return (points[k].0, true);
    }
    let c = k.clamp(1, points.len() - 2);
    let ((x0, y0), (x1, y1), (x2, y2)) = (points[c - 1], points[c], points[c + 1]);
    // vertex of the interpolating parabola (divided differences)
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let curvature = (d12 - d01) / (x2 - x0);
    let v = if curvature > 0.0 {
        (0.5 * (x0 + x1) - d01 / (2.0 * curvature)).clamp(x0, x2)
    } else {
        points[k].0
    };
    let edge = v <= points[0].0 || v >= points[points.len() - 1].0;
    (v, edge)
}

/// Refits `fit`'s event (its kept frames of `contours`) with each `(ε, model)` of `models`
/// (sorted by ε, ε = 1 included for the comparison to be fair) and interpolates as the module
/// doc says. Also returns the ε whose fit failed, with the reason.
pub fn fit_friction_ratio(
    models: &[(f64, ProfileModel)],
    fit: &EventFit,
    contours: &EventContours,
    options: &FitOptions,
    rng: &mut ChaCha8Rng,
) -> Result<(FrictionRatioFit, Vec<(f64, String)>), ProfileFitError> {
    let kept: Vec<u32> = fit.frames.iter().map(|f| f.frame).collect();
    let frames = EventContours {
        event: contours.event.clone(),
        frames: contours
            .frames
            .iter()
            .filter(|f| kept.contains(&f.frame))
            .cloned()
            .collect(),
    };
    let same_points = FitOptions {
        bootstrap_replicates: 0,
        trim_frames: false,
        model_outliers: false,
        mirrored: Some(fit.alignment.mirrored),
        ..options.clone()
    };
    let mut fits: Vec<(f64, EventFit)> = Vec::with_capacity(models.len());
    let mut failed = Vec::new();
    for (eps, model) in models {
        match fit_event(
            model,
            &frames,
            fit.length_um,
            fit.bending_modulus_Jm,
            &same_points,
            rng,
        ) {
            Ok(f) => fits.push((*eps, f)),
            Err(e) => failed.push((*eps, e.to_string())),
        }
    }
    if fits.len() < 2 {
        return Err(ProfileFitError::FitFailed {
            event: contours.event.clone(),
            why: format!(
                "friction-ratio refits: {} of {} libraries fitted, at least 2 needed ({failed:?})",
                fits.len(),
                models.len()
            ),
        });
    }
    let points: Vec<(f64, f64)> = fits.iter().map(|(e, f)| (e.ln(), f.residual_um2)).collect();
    let (ln_eps, at_grid_edge) = best_ratio(&points);
    // the grid fits around ln ε̂ (points.len() ≥ 2), and the weight of the upper one
    let upper = points
        .iter()
        .position(|p| p.0 >= ln_eps)
        .unwrap_or(points.len() - 1)
        .clamp(1, points.len() - 1);
    let (a, b) = (&fits[upper - 1].1, &fits[upper].1);
    let w =
        ((ln_eps - points[upper - 1].0) / (points[upper].0 - points[upper - 1].0)).clamp(0.0, 1.0);
    let blend = |x: f64, y: f64| ((1.0 - w) * x.ln() + w * y.ln()).exp();
    Ok((
        FrictionRatioFit {
            tangential_over_transverse: ln_eps.exp(),
            transverse_friction_nNs_per_um2: blend(a.friction_nNs_per_um2, b.friction_nNs_per_um2),
            active_force_nN_per_um: blend(a.active_force_nN_per_um, b.active_force_nN_per_um),
            gamma: blend(a.gamma, b.gamma),
            t0_s: blend(a.t0_s, b.t0_s),
            residuals_um2: fits.iter().map(|(e, f)| (*e, f.residual_um2)).collect(),
            at_grid_edge,
        },
        failed,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vertex of an exact parabola is found wherever it lies between the neighbours.
    #[test]
    fn parabola_vertex() {
        let grid: Vec<f64> = [0.35f64, 0.5, 0.71, 1.0, 1.41]
            .iter()
            .map(|e| e.ln())
            .collect();
        for truth in [0.42f64, 0.6, 0.9, 1.2] {
            let pts: Vec<(f64, f64)> = grid
                .iter()
                .map(|&x| (x, 3.0 + 7.0 * (x - truth.ln()).powi(2)))
                .collect();
            let (v, edge) = best_ratio(&pts);
            assert!(!edge);
            assert!((v - truth.ln()).abs() < 1e-12, "{truth}: {}", v.exp());
        }
        let falling: Vec<(f64, f64)> = grid.iter().map(|&x| (x, -x)).collect();
        assert_eq!(best_ratio(&falling), (grid[4], true));
    }
}
