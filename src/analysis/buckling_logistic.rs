//! One-regressor logistic regression of the buckling outcomes on filament length (paper,
//! Eq. 1 and Methods "Logistic regression"): p(L) = sig((L − L_c)/ΔL_c), events weighted 1/Nᵢ.
//!
//! The weighted MLE is computed in the equivalent linear-logit form sig(β₀ + β₁(L − L̄)) with
//! argmin BFGS + Moré–Thuente (see `stats::logistic`), then mapped to L_c = L̄ − β₀/β₁ and
//! ΔL_c = 1/β₁; standard errors by the delta method from the inverse observed information.
//! Because the weights make Σw the number of filaments, a cluster bootstrap over filaments
//! (resampling whole filaments) gives a second, dependence-robust uncertainty.
//!
//! The bootstrap scales to millions of events by working on sufficient statistics: a
//! replicate's log-likelihood depends on it only through how often each filament was drawn, so
//! events are aggregated once into cells of identical length (per filament, success and
//! failure weight), a replicate is a vector of filament multiplicities, and each replicate is
//! solved by Newton's method warm-started at the full-sample MLE (`stats::logistic_cells`; 3–5
//! passes over the cells instead of BFGS over a copied resample). The full-sample fit itself
//! stays argmin BFGS on the events.
//!
//! The critical-length distribution implied by the fit is logistic with location L_c and scale
//! ΔL_c, so its quantiles (Fig. 3d) are L_c + ΔL_c·ln(q/(1 − q)).
//!
//! Complete separation (every buckled filament longer than every non-buckled one) has no
//! finite MLE: ℓ increases as ΔL_c → 0. It is detected before optimising; the boundary estimate
//! ΔL_c = 0 with L_c at the middle of the gap is returned with a `SeparableOutcomes` warning.

use super::{AnalysisError, AnalysisWarning, input_checks};
use crate::dataset::schema::BucklingRow;
use crate::stats::logistic_cells::{CellWeights, ClusteredCells, fit_newton};
use crate::stats::{bootstrap, logistic, quantile};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;

const STEP: &str = "buckling logistic regression";

/// Filament resamples used by the workflow unless overridden.
pub const DEFAULT_BOOTSTRAP_REPLICATES: usize = 200;
/// Bar width of Figs. 3b/3c unless overridden.
pub const DEFAULT_BIN_WIDTH_UM: f64 = 20.0;

/// `species.<id>.critical_length_um` of the results contract.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CriticalLengthSummary {
    /// L_c, the median of the critical-length distribution.
    pub median: f64,
    /// ΔL_c, the logistic scale of the distribution.
    pub width: f64,
    pub q05: f64,
    pub q25: f64,
    pub q75: f64,
    pub q95: f64,
    pub n_events: usize,
}

impl CriticalLengthSummary {
    fn new(median: f64, width: f64, n_events: usize) -> Self {
        let q = |p| quantile::logistic_quantile(median, width, p);
        Self {
            median,
            width,
            q05: q(0.05),
            q25: q(0.25),
            q75: q(0.75),
            q95: q(0.95),
            n_events,
        }
    }
}

/// The one-regressor fit of one species.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CriticalLengthFit {
    pub critical_length_um: CriticalLengthSummary,
    /// Standard errors from the observed information (`None` when separated).
    pub median_se_um: Option<f64>,
    pub width_se_um: Option<f64>,
    pub median_width_correlation: Option<f64>,
    pub log_likelihood: f64,
    pub n_filaments: usize,
    pub total_weight: f64,
    /// Weighted (1/N) mean velocity, v̄₀ of Fig. 3g.
    pub mean_velocity_um_s: f64,
    pub solver: String,
    pub iterations: u64,
    pub warnings: Vec<AnalysisWarning>,
}

impl CriticalLengthFit {
    /// Fitted buckling probability p(L); a step (½ at L_c) for the separated boundary fit.
    pub fn buckling_probability(&self, length_um: f64) -> f64 {
        let s = &self.critical_length_um;
        if s.width > 0.0 {
            logistic::sigmoid((length_um - s.median) / s.width)
        } else if length_um > s.median {
            1.0
        } else if length_um < s.median {
            0.0
        } else {
            0.5
        }
    }
}

/// Weighted logistic data in the centred linear-logit form, with the centre L̄.
fn design(rows: &[BucklingRow]) -> (logistic::LogisticData, f64) {
    let total: f64 = rows.iter().map(|r| r.weight).sum();
    let centre = rows.iter().map(|r| r.weight * r.length_um).sum::<f64>() / total;
    let data = logistic::LogisticData {
        rows: rows
            .iter()
            .map(|r| vec![1.0, r.length_um - centre])
            .collect(),
        outcome: rows.iter().map(|r| r.buckled).collect(),
        weight: rows.iter().map(|r| r.weight).collect(),
    };
    (data, centre)
}

/// (L_c, ΔL_c) and their covariance from β = (β₀, β₁) of the centred form (delta method).
pub(crate) fn to_critical_length(
    beta: &[f64],
    cov: Option<&Vec<Vec<f64>>>,
    centre: f64,
) -> (f64, f64, Option<[[f64; 2]; 2]>) {
    let (b0, b1) = (beta[0], beta[1]);
    let lc = centre - b0 / b1;
    let width = 1.0 / b1;
    let cov_theta = cov.map(|s| {
        let j = [[-1.0 / b1, b0 / (b1 * b1)], [0.0, -1.0 / (b1 * b1)]];
        let mut c = [[0.0; 2]; 2];
        for a in 0..2 {
            for b in 0..2 {
                for k in 0..2 {
                    for l in 0..2 {
                        c[a][b] += j[a][k] * s[k][l] * j[b][l];
                    }
                }
            }
        }
        c
    });
    (lc, width, cov_theta)
}

/// The separation gap (max non-buckled length, min buckled length), if the outcomes separate.
fn separation_gap(rows: &[BucklingRow]) -> Result<Option<(f64, f64)>, AnalysisError> {
    let fold = |buckled: bool| {
        rows.iter()
            .filter(|r| r.buckled == buckled)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
                (lo.min(r.length_um), hi.max(r.length_um))
            })
    };
    let (min_no, max_no) = fold(false);
    let (min_yes, max_yes) = fold(true);
    if max_yes < min_no {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: format!(
                "every buckled filament ({max_yes} um or shorter) is shorter than every non-buckled one ({min_no} um or longer)"
            ),
        });
    }
    Ok((max_no <= min_yes).then_some((max_no, min_yes)))
}

/// Weighted mean velocity over events (weights 1/N).
fn mean_velocity(rows: &[BucklingRow]) -> f64 {
    let total: f64 = rows.iter().map(|r| r.weight).sum();
    rows.iter().map(|r| r.weight * r.velocity_um_s).sum::<f64>() / total
}

/// Weighted MLE of (L_c, ΔL_c) for one species.
pub fn fit_critical_length(rows: &[BucklingRow]) -> Result<CriticalLengthFit, AnalysisError> {
    let mut warnings = input_checks::check_buckling_rows(STEP, rows)?;
    let n_filaments = input_checks::count_filaments(rows);
    let total_weight: f64 = rows.iter().map(|r| r.weight).sum();
    if let Some((lo, hi)) = separation_gap(rows)? {
        warnings.push(AnalysisWarning::SeparableOutcomes {
            gap_low_um: lo,
            gap_high_um: hi,
        });
        let (data, _) = design(rows);
        let lc = 0.5 * (lo + hi);
        // Log-likelihood of the step at the boundary: 0, except events exactly at L_c (p = ½).
        let ll = data
            .weight
            .iter()
            .zip(rows)
            .filter(|(_, r)| r.length_um == lc)
            .map(|(w, _)| -w * 2f64.ln())
            .sum();
        return Ok(CriticalLengthFit {
            critical_length_um: CriticalLengthSummary::new(lc, 0.0, rows.len()),
            median_se_um: None,
            width_se_um: None,
            median_width_correlation: None,
            log_likelihood: ll,
            n_filaments,
            total_weight,
            mean_velocity_um_s: mean_velocity(rows),
            solver: "none (separable outcomes: boundary estimate)".into(),
            iterations: 0,
            warnings,
        });
    }
    let (data, centre) = design(rows);
    let ybar = rows
        .iter()
        .filter(|r| r.buckled)
        .map(|r| r.weight)
        .sum::<f64>()
        / total_weight;
    let start = [(ybar / (1.0 - ybar)).ln(), 0.0];
    let fit = logistic::fit_bfgs(&data, Some(&start), logistic::LogisticOptions::default())
        .map_err(|source| AnalysisError::Stats { step: STEP, source })?;
    if fit.separated || fit.beta[1] <= 0.0 {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: format!(
                "no interior maximum (slope 1/width = {:e}); buckling does not increase with length",
                fit.beta[1]
            ),
        });
    }
    let (lc, width, cov) = to_critical_length(&fit.beta, fit.covariance.as_ref(), centre);
    Ok(CriticalLengthFit {
        critical_length_um: CriticalLengthSummary::new(lc, width, rows.len()),
        median_se_um: cov.map(|c| c[0][0].sqrt()),
        width_se_um: cov.map(|c| c[1][1].sqrt()),
        median_width_correlation: cov.map(|c| c[0][1] / (c[0][0] * c[1][1]).sqrt()),
        log_likelihood: fit.log_likelihood,
        n_filaments,
        total_weight,
        mean_velocity_um_s: mean_velocity(rows),
        solver: fit.solver,
        iterations: fit.iterations,
        warnings,
    })
}

/// Filament-bootstrap uncertainty of (L_c, ΔL_c).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CriticalLengthBootstrap {
    pub replicates: usize,
    /// Replicates without an interior MLE (one outcome only, separated, too little weight).
    pub failed: usize,
    pub median_um: bootstrap::PercentileInterval,
    pub width_um: bootstrap::PercentileInterval,
}

/// Newton iterations allowed per bootstrap replicate; replicates without a finite MLE
/// (separated resamples) stop here or at a singular information and count as failed.
pub(crate) const REPLICATE_MAX_ITERS: u64 = 100;

/// The events of one species aggregated for the filament bootstrap (see the module doc).
/// Filaments are numbered in id order, the order in which resamples draw them.
pub(crate) struct FilamentCells {
    /// Full-sample weighted mean length, the centre of the one-regressor design.
    pub centre_um: f64,
    /// Cells of x = (1, L − centre).
    pub length: ClusteredCells,
    /// Cells of x = (L, v₀^{−1/3}) (the two-regressor design), when asked for.
    pub length_velocity: Option<ClusteredCells>,
    /// Per filament: Σw and Σw·v₀ (for a replicate's mean velocity).
    weight: Vec<f64>,
    weighted_velocity: Vec<f64>,
}

impl FilamentCells {
    pub(crate) fn new(rows: &[BucklingRow], with_velocity: bool) -> Result<Self, AnalysisError> {
        let mut index: BTreeMap<&str, usize> = BTreeMap::new();
        for r in rows {
            index.insert(r.filament.as_str(), 0);
        }
        for (i, v) in index.values_mut().enumerate() {
            *v = i;
        }
        let n = index.len();
        let filament = |r: &BucklingRow| index.get(r.filament.as_str()).copied().unwrap_or(0);
        let total: f64 = rows.iter().map(|r| r.weight).sum();
        let centre_um = rows.iter().map(|r| r.weight * r.length_um).sum::<f64>() / total;
        let err = |source| AnalysisError::Stats { step: STEP, source };
        let length = ClusteredCells::new(
            n,
            rows.iter().map(|r| {
                (
                    filament(r),
                    [1.0, r.length_um - centre_um],
                    r.buckled,
                    r.weight,
                )
            }),
        )
        .map_err(err)?;
        let length_velocity = if with_velocity {
            Some(
                ClusteredCells::new(
                    n,
                    rows.iter().map(|r| {
                        (
                            filament(r),
                            [r.length_um, r.velocity_um_s.powf(-1.0 / 3.0)],
                            r.buckled,
                            r.weight,
                        )
                    }),
                )
                .map_err(err)?,
            )
        } else {
            None
        };
        let mut weight = vec![0.0; n];
        let mut weighted_velocity = vec![0.0; n];
        for r in rows {
            let k = filament(r);
            weight[k] += r.weight;
            weighted_velocity[k] += r.weight * r.velocity_um_s;
        }
        Ok(Self {
            centre_um,
            length,
            length_velocity,
            weight,
            weighted_velocity,
        })
    }

    pub(crate) fn n_filaments(&self) -> usize {
        self.weight.len()
    }

    /// Weighted mean velocity of the replicate with multiplicities `m` (v̄₀ of its fit).
    pub(crate) fn mean_velocity_um_s(&self, m: &[u32]) -> f64 {
        let (mut total, mut wv) = (0.0, 0.0);
        for (k, &mk) in m.iter().enumerate() {
            if mk > 0 {
                let f = f64::from(mk);
                total += f * self.weight[k];
                wv += f * self.weighted_velocity[k];
            }
        }
        wv / total
    }

    /// The checks `fit_critical_length` makes before optimising, on the replicate's length
    /// cells: both outcomes present, Σw ≥ 2, and outcomes not separable in length (neither
    /// every buckled event shorter than every other nor the reverse, ties counting as
    /// separated). False where the replicate has no interior one-regressor MLE.
    pub(crate) fn has_interior_fit(&self, w: &CellWeights) -> bool {
        let (mut total, mut no, mut yes) = (0.0, empty_range(), empty_range());
        for ((x, &s), &f) in self.length.x().iter().zip(&w.success).zip(&w.failure) {
            total += s + f;
            if f > 0.0 {
                no = (no.0.min(x[1]), no.1.max(x[1]));
            }
            if s > 0.0 {
                yes = (yes.0.min(x[1]), yes.1.max(x[1]));
            }
        }
        let both_outcomes = no.0.is_finite() && yes.0.is_finite();
        // Reversed separation (an error) or separation (the boundary fit, ΔL_c = 0): no MLE.
        let separable = yes.1 < no.0 || no.1 <= yes.0;
        both_outcomes && total >= 2.0 && !separable
    }

    /// (L_c, ΔL_c) of the replicate with multiplicities `m`, by Newton from `start` (β in the
    /// centred design); `None` where `fit_critical_length` would give no interior estimate.
    pub(crate) fn replicate_critical_length(&self, m: &[u32], start: [f64; 2]) -> Option<[f64; 2]> {
        let w = self.length.weights(m);
        if !self.has_interior_fit(&w) {
            return None;
        }
        let fit = fit_newton(self.length.x(), &w, start, REPLICATE_MAX_ITERS).ok()?;
        let [b0, b1] = fit.beta;
        (!fit.separated && b1 > 0.0).then(|| [self.centre_um - b0 / b1, 1.0 / b1])
    }

    /// β of the centred design for a fitted (L_c, ΔL_c): the warm start of the replicates.
    pub(crate) fn centred_beta(&self, median_um: f64, width_um: f64) -> [f64; 2] {
        [(self.centre_um - median_um) / width_um, 1.0 / width_um]
    }
}

/// (min, max) of no values.
fn empty_range() -> (f64, f64) {
    (f64::INFINITY, f64::NEG_INFINITY)
}

/// Percentile intervals of (L_c, ΔL_c) over `replicates` filament resamples (default 200).
pub fn bootstrap_critical_length(
    rows: &[BucklingRow],
    replicates: usize,
    rng: &mut ChaCha8Rng,
) -> Result<CriticalLengthBootstrap, AnalysisError> {
    let fit = fit_critical_length(rows)?;
    bootstrap_critical_length_from(rows, &fit, replicates, rng)
}

/// [`bootstrap_critical_length`] given the full-sample fit (the replicates' warm start).
pub fn bootstrap_critical_length_from(
    rows: &[BucklingRow],
    fit: &CriticalLengthFit,
    replicates: usize,
    rng: &mut ChaCha8Rng,
) -> Result<CriticalLengthBootstrap, AnalysisError> {
    if replicates < 2 {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: format!("bootstrap needs at least 2 replicates, got {replicates}"),
        });
    }
    let s = fit.critical_length_um;
    if s.width.is_nan() || s.width <= 0.0 {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: "separable outcomes: there is no interior estimate to resample".into(),
        });
    }
    let cells = FilamentCells::new(rows, false)?;
    let start = cells.centred_beta(s.median, s.width);
    let results = bootstrap::map_replicates(cells.n_filaments(), replicates, rng, |m| {
        cells.replicate_critical_length(m, start)
    });
    let failed = results.iter().filter(|r| r.is_none()).count();
    let ok: Vec<[f64; 2]> = results.into_iter().flatten().collect();
    let column = |k: usize| ok.iter().map(|v| v[k]).collect::<Vec<f64>>();
    let err = |source| AnalysisError::Stats { step: STEP, source };
    Ok(CriticalLengthBootstrap {
        replicates,
        failed,
        median_um: bootstrap::percentile_interval(&column(0)).map_err(err)?,
        width_um: bootstrap::percentile_interval(&column(1)).map_err(err)?,
    })
}

/// One bar of Figs. 3b/3c: weighted buckling frequency in [low, high).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrequencyBin {
    pub low_um: f64,
    pub high_um: f64,
    pub n_events: usize,
    pub weight: f64,
    pub buckled_weight: f64,
    /// Σ w·y / Σ w; `None` for an empty bin.
    pub frequency: Option<f64>,
}

/// Fixed bin edges 0, w, 2w, … covering the longest filament.
pub fn fixed_bin_edges(rows: &[BucklingRow], width_um: f64) -> Result<Vec<f64>, AnalysisError> {
    if !(width_um.is_finite() && width_um > 0.0) {
        return Err(AnalysisError::Unidentifiable {
            step: "buckling frequencies",
            reason: format!("bin width {width_um} um must be positive"),
        });
    }
    let max = rows.iter().map(|r| r.length_um).fold(0.0, f64::max);
    let n = ((max / width_um).floor() as usize + 1).min(100_000);
    Ok((0..=n).map(|i| i as f64 * width_um).collect())
}

/// Weighted buckling frequencies in the bins given by increasing `edges_um` (last bin closed).
pub fn buckling_frequencies(
    rows: &[BucklingRow],
    edges_um: &[f64],
) -> Result<Vec<FrequencyBin>, AnalysisError> {
    if edges_um.len() < 2
        || edges_um
            .windows(2)
            .any(|w| w[1].is_nan() || w[0].is_nan() || w[1] <= w[0])
    {
        return Err(AnalysisError::Unidentifiable {
            step: "buckling frequencies",
            reason: "bin edges must be at least two increasing values".into(),
        });
    }
    let last = edges_um.len() - 2;
    let mut bins: Vec<FrequencyBin> = edges_um
        .windows(2)
        .map(|w| FrequencyBin {
            low_um: w[0],
            high_um: w[1],
            n_events: 0,
            weight: 0.0,
            buckled_weight: 0.0,
            frequency: None,
        })
        .collect();
    for r in rows {
        let k = edges_um.partition_point(|&e| e <= r.length_um);
        let idx = if k == 0 {
            None
        } else if k - 1 <= last {
            Some(k - 1)
        } else if r.length_um == edges_um[last + 1] {
            Some(last)
        } else {
            None
        };
        if let Some(i) = idx {
            let b = &mut bins[i];
            b.n_events += 1;
            b.weight += r.weight;
            if r.buckled {
                b.buckled_weight += r.weight;
            }
        }
    }
    for b in &mut bins {
        b.frequency = (b.weight > 0.0).then(|| b.buckled_weight / b.weight);
    }
    Ok(bins)
}

/// Everything of the one-regressor step for one species (Figs. 3b–d).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BucklingAnalysis {
    pub fit: CriticalLengthFit,
    /// `None` for separable data (no interior MLE to resample).
    pub bootstrap: Option<CriticalLengthBootstrap>,
    pub frequencies: Vec<FrequencyBin>,
    /// The dashed curve: (length_um, p) on the bin range.
    pub curve: Vec<(f64, f64)>,
}

/// Fit, bootstrap, binned frequencies and the fitted curve (`curve_points` samples).
pub fn analyze_buckling(
    rows: &[BucklingRow],
    bin_width_um: f64,
    bootstrap_replicates: usize,
    curve_points: usize,
    rng: &mut ChaCha8Rng,
) -> Result<BucklingAnalysis, AnalysisError> {
    let mut fit = fit_critical_length(rows)?;
    let bootstrap = if fit.critical_length_um.width > 0.0 {
        let b = bootstrap_critical_length_from(rows, &fit, bootstrap_replicates, rng)?;
        if b.failed > 0 {
            fit.warnings.push(AnalysisWarning::BootstrapFailures {
                failed: b.failed,
                replicates: b.replicates,
            });
        }
        Some(b)
    } else {
        None
    };
    let edges = fixed_bin_edges(rows, bin_width_um)?;
    let frequencies = buckling_frequencies(rows, &edges)?;
    let hi = edges[edges.len() - 1];
    let n = curve_points.max(2);
    let curve = (0..n)
        .map(|i| {
            let l = hi * i as f64 / (n - 1) as f64;
            (l, fit.buckling_probability(l))
        })
        .collect();
    Ok(BucklingAnalysis {
        fit,
        bootstrap,
        frequencies,
        curve,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::stats::logistic::fit_irls;
    use rand::{RngExt, SeedableRng};

    /// Simulated population: filaments with lengths uniform in [40, 400] µm, each observed 1–3
    /// times, each event buckling independently with p = sig((L − lc)/width).
    pub(crate) fn simulate(
        lc: f64,
        width: f64,
        n_filaments: usize,
        rng: &mut ChaCha8Rng,
    ) -> Vec<BucklingRow> {
        let mut rows = Vec::new();
        for f in 0..n_filaments {
            let length = rng.random_range(40.0..400.0);
            let velocity = rng.random_range(1.0..3.0);
            let n_obs = rng.random_range(1..=3usize);
            for k in 0..n_obs {
                let p = logistic::sigmoid((length - lc) / width);
                rows.push(BucklingRow {
                    event: format!("e{f}_{k}"),
                    filament: format!("f{f}"),
                    length_um: length,
                    velocity_um_s: velocity,
                    buckled: rng.random::<f64>() < p,
                    obstacle: "v_trap".into(),
                    weight: 1.0 / n_obs as f64,
                });
            }
        }
        rows
    }

    /// The bootstrap as it was before aggregation, kept as the reference: materialise each
    /// resample (filaments in id order, drawn by `cluster_resamples`) and refit it with
    /// `fit` (BFGS on the copied events). Returns every replicate's value, `None` for failures.
    pub(crate) fn reference_bootstrap<F>(
        rows: &[BucklingRow],
        replicates: usize,
        rng: &mut ChaCha8Rng,
        fit: F,
    ) -> Vec<Option<[f64; 2]>>
    where
        F: Fn(&[BucklingRow]) -> Option<[f64; 2]>,
    {
        let mut map: BTreeMap<&str, Vec<BucklingRow>> = BTreeMap::new();
        for r in rows {
            map.entry(r.filament.as_str()).or_default().push(r.clone());
        }
        let clusters: Vec<Vec<BucklingRow>> = map.into_values().collect();
        bootstrap::cluster_resamples(clusters.len(), replicates, rng)
            .iter()
            .map(|idx| {
                let sample: Vec<BucklingRow> = idx
                    .iter()
                    .flat_map(|&i| clusters[i].iter().cloned())
                    .collect();
                fit(&sample)
            })
            .collect()
    }

    /// Same failures, and values within `rel` (BFGS stops at ‖∇‖ ≈ 1e-11, Newton at rounding).
    pub(crate) fn assert_same_replicates(
        new: &[Option<[f64; 2]>],
        old: &[Option<[f64; 2]>],
        rel: f64,
    ) {
        assert_eq!(new.len(), old.len());
        for (i, (a, b)) in new.iter().zip(old).enumerate() {
            match (a, b) {
                (Some(a), Some(b)) => {
                    for k in 0..2 {
                        assert!(
                            (a[k] - b[k]).abs() <= rel * b[k].abs(),
                            "replicate {i}: {a:?} vs {b:?}"
                        );
                    }
                }
                (None, None) => {}
                _ => panic!("replicate {i}: aggregated {a:?} vs reference {b:?}"),
            }
        }
    }

    #[test]
    fn aggregated_newton_replicates_equal_refitted_resamples() {
        let old_fit = |sample: &[BucklingRow]| {
            let f = fit_critical_length(sample).ok()?;
            (f.critical_length_um.width > 0.0)
                .then_some([f.critical_length_um.median, f.critical_length_um.width])
        };
        // A paper-sized population, and a small one whose resamples are often separable or
        // one-sided (so the failure classification is exercised too).
        for (lc, width, n, seed, reps) in [(161.0, 35.0, 150, 12, 64), (150.0, 40.0, 15, 3, 200)] {
            let rows = simulate(lc, width, n, &mut ChaCha8Rng::seed_from_u64(seed));
            let Ok(full) = fit_critical_length(&rows) else {
                panic!("seed {seed}: the full sample must have an interior fit")
            };
            let cells = FilamentCells::new(&rows, false).unwrap();
            let s = full.critical_length_um;
            let start = cells.centred_beta(s.median, s.width);
            let new = bootstrap::map_replicates(
                cells.n_filaments(),
                reps,
                &mut ChaCha8Rng::seed_from_u64(seed + 1),
                |m| cells.replicate_critical_length(m, start),
            );
            let old = reference_bootstrap(
                &rows,
                reps,
                &mut ChaCha8Rng::seed_from_u64(seed + 1),
                old_fit,
            );
            assert_same_replicates(&new, &old, 1e-8);
            let failed = new.iter().filter(|r| r.is_none()).count();
            if n < 20 {
                assert!(failed > 5 && failed < reps, "{failed} of {reps} failed");
            } else {
                assert_eq!(failed, 0);
            }
        }
    }

    #[test]
    fn cells_aggregate_repeated_lengths_exactly() {
        // Filament a: two events at 100 µm (one buckled), b: one at 150 µm, c: one at 200 µm.
        let rows = vec![
            row("a", 100.0, true, 0.5),
            row("a", 100.0, false, 0.5),
            row("b", 150.0, false, 1.0),
            row("c", 200.0, true, 1.0),
        ];
        let cells = FilamentCells::new(&rows, false).unwrap();
        assert_eq!((cells.n_filaments(), cells.length.n_cells()), (3, 3));
        let w = cells.length.weights(&[2, 0, 1]);
        // a twice: success 1.0 and failure 1.0 at 100 µm; b not drawn; c once at 200 µm.
        assert_eq!(
            (w.success, w.failure),
            (vec![1.0, 0.0, 1.0], vec![1.0, 0.0, 0.0])
        );
        let interior = |m: &[u32]| cells.has_interior_fit(&cells.length.weights(m));
        assert!(interior(&[1, 1, 1]));
        assert_eq!(cells.mean_velocity_um_s(&[1, 1, 1]), 2.0);
        // Without b no failure lies above a success (quasi-separation), nor without a.
        assert!(!interior(&[2, 0, 1]));
        assert!(!interior(&[0, 1, 1]));
        // One outcome only.
        assert!(!interior(&[0, 2, 0]));
    }

    fn row(f: &str, l: f64, y: bool, w: f64) -> BucklingRow {
        BucklingRow {
            event: format!("{f}-{l}-{y}-{w}"),
            filament: f.into(),
            length_um: l,
            velocity_um_s: 2.0,
            buckled: y,
            obstacle: "v".into(),
            weight: w,
        }
    }

    #[test]
    fn two_length_groups_closed_form_mle() {
        // Saturated 2-point model: p̂ at each length = weighted group frequency, so
        // ΔL_c = (L₂ − L₁)/(logit p₂ − logit p₁), L_c = L₁ − ΔL_c·logit p₁.
        let mut rows = Vec::new();
        // 100 µm group: filaments a (2 events: 1 buckled, 1 not, w ½), b, c, d not buckled.
        rows.push(row("a", 100.0, true, 0.5));
        rows.push(row("a", 100.0, false, 0.5));
        for f in ["b", "c", "d"] {
            rows.push(row(f, 100.0, false, 1.0));
        }
        // 200 µm group: e, f, g buckled, h not.
        for f in ["e", "f", "g"] {
            rows.push(row(f, 200.0, true, 1.0));
        }
        rows.push(row("h", 200.0, false, 1.0));
        let (p1, p2) = (0.5 / 4.0, 0.75);
        let logit = |p: f64| (p / (1.0 - p)).ln();
        let width = 100.0 / (logit(p2) - logit(p1));
        let lc = 100.0 - width * logit(p1);
        let f = fit_critical_length(&rows).unwrap();
        assert!(
            (f.critical_length_um.median - lc).abs() < 1e-7 * lc,
            "{} vs {lc}",
            f.critical_length_um.median
        );
        assert!((f.critical_length_um.width - width).abs() < 1e-7 * width);
        assert_eq!(f.n_filaments, 8);
    }

    #[test]
    fn argmin_optimum_agrees_with_irls() {
        let rows = simulate(161.0, 35.0, 250, &mut ChaCha8Rng::seed_from_u64(5));
        let f = fit_critical_length(&rows).unwrap();
        let (data, centre) = design(&rows);
        let irls = fit_irls(&data, 100).unwrap();
        let (lc, width, cov) = to_critical_length(&irls.beta, irls.covariance.as_ref(), centre);
        let s = f.critical_length_um;
        assert!((s.median - lc).abs() <= 1e-8 * lc, "{} vs {lc}", s.median);
        assert!(
            (s.width - width).abs() <= 1e-8 * width,
            "{} vs {width}",
            s.width
        );
        let cov = cov.unwrap();
        assert!((f.median_se_um.unwrap() - cov[0][0].sqrt()).abs() < 1e-6 * cov[0][0].sqrt());
        // Quantiles of the logistic distribution.
        assert!((s.q25 - (lc - width * 3f64.ln())).abs() < 1e-6);
        assert!((s.q95 - (lc + width * 19f64.ln())).abs() < 1e-6);
    }

    #[test]
    fn recovers_known_population_within_reported_uncertainty() {
        // Paper values: O. lutea 161 ± 35 µm, K. animale 148 ± 18 µm.
        for (seed, lc, w) in [(2024, 161.0, 35.0), (2025, 148.0, 18.0)] {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let rows = simulate(lc, w, 300, &mut rng);
            let a = analyze_buckling(&rows, 20.0, 200, 50, &mut rng).unwrap();
            let s = a.fit.critical_length_um;
            let (se_lc, se_w) = (a.fit.median_se_um.unwrap(), a.fit.width_se_um.unwrap());
            assert!(
                (s.median - lc).abs() < 3.0 * se_lc,
                "Lc {} ± {se_lc} vs {lc}",
                s.median
            );
            assert!(
                (s.width - w).abs() < 3.0 * se_w,
                "width {} ± {se_w} vs {w}",
                s.width
            );
            let b = a.bootstrap.unwrap();
            assert!(
                (s.median - lc).abs() < 3.0 * b.median_um.se
                    && (s.width - w).abs() < 3.0 * b.width_um.se
            );
            assert!(b.median_um.ci95_low < s.median && s.median < b.median_um.ci95_high);
            // Bootstrap and information SEs describe the same sampling spread (within 1.5×).
            assert!(
                (b.median_um.se / se_lc).ln().abs() < 1.5f64.ln(),
                "{} vs {se_lc}",
                b.median_um.se
            );
            assert_eq!(
                a.frequencies.iter().map(|b| b.n_events).sum::<usize>(),
                rows.len()
            );
        }
    }

    #[test]
    fn bootstrap_is_identical_at_any_thread_count() {
        let rows = simulate(161.0, 35.0, 150, &mut ChaCha8Rng::seed_from_u64(12));
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                bootstrap_critical_length(&rows, 64, &mut ChaCha8Rng::seed_from_u64(6)).unwrap()
            })
        };
        assert_eq!(run(1), run(3));
    }

    /// P(X ≤ k) for X ~ Binomial(n, p), summing the pmf in log space (no underflow of
    /// (1 − p)ⁿ for large n).
    fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
        use crate::stats::special::ln_gamma;
        let nf = n as f64;
        (0..=k.min(n))
            .map(|j| {
                let j = j as f64;
                (ln_gamma(nf + 1.0) - ln_gamma(j + 1.0) - ln_gamma(nf - j + 1.0)
                    + j * p.ln()
                    + (nf - j) * (1.0 - p).ln())
                .exp()
            })
            .sum()
    }

    #[test]
    fn binomial_cdf_matches_closed_forms() {
        assert!((binomial_cdf(0, 10, 0.3) - 0.7f64.powi(10)).abs() < 1e-15);
        assert!((binomial_cdf(10, 10, 0.3) - 1.0).abs() < 1e-12);
        // n = 2: P(X ≤ 1) = 1 − p².
        assert!((binomial_cdf(1, 2, 0.95) - (1.0 - 0.95 * 0.95)).abs() < 1e-15);
    }

    #[test]
    fn reported_standard_errors_have_nominal_coverage() {
        // 1000 independent populations: |L̂c − 161| < 1.96·SE holds with probability 0.95 if
        // the information-matrix SEs are right. Require the count to clear the 0.1 % lower
        // quantile of Binomial(1000, 0.95), 927 (scipy.stats.binom: P(X ≤ 926) = 6.5e-4): a
        // correct SE fails this with probability < 1e-3, while a true coverage of 90 % (SEs
        // about 20 % too small) passes it with probability 1.8e-3.
        const N: usize = 1000;
        let threshold = (0..=N)
            .find(|&k| binomial_cdf(k, N, 0.95) > 1e-3)
            .unwrap_or(N);
        assert_eq!(threshold, 927);
        assert!(1.0 - binomial_cdf(threshold - 1, N, 0.90) < 2e-3);
        // And the 0.1 % upper quantile, 970, for the case where coverage should be nominal.
        let upper = (0..=N)
            .find(|&k| 1.0 - binomial_cdf(k, N, 0.95) < 1e-3)
            .unwrap_or(N);
        assert_eq!(upper, 970);
        // Two populations: repeated observations of a filament buckle together (so the 1/N
        // weights make each filament one Bernoulli trial and the SEs should be nominal:
        // two-sided; observed 941 and 945), or independently (the weights then discard
        // information and the SEs are conservative: one-sided; observed 990 and 977).
        for (correlated, seed) in [(true, 78), (false, 77)] {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut covered = [0usize; 2];
            for _ in 0..N {
                let mut rows = simulate(161.0, 35.0, 200, &mut rng);
                if correlated {
                    let mut first: BTreeMap<String, bool> = BTreeMap::new();
                    for r in &mut rows {
                        r.buckled = *first.entry(r.filament.clone()).or_insert(r.buckled);
                    }
                }
                let f = fit_critical_length(&rows).unwrap();
                covered[0] += usize::from(
                    (f.critical_length_um.median - 161.0).abs() < 1.96 * f.median_se_um.unwrap(),
                );
                covered[1] += usize::from(
                    (f.critical_length_um.width - 35.0).abs() < 1.96 * f.width_se_um.unwrap(),
                );
            }
            eprintln!(
                "coverage {covered:?} of {N} (bounds {threshold}..={upper}), correlated {correlated}"
            );
            assert!(
                covered.iter().all(|&c| c >= threshold),
                "coverage {covered:?} of {N}, need {threshold}"
            );
            if correlated {
                assert!(
                    covered.iter().all(|&c| c <= upper),
                    "coverage {covered:?} of {N}"
                );
            }
        }
    }

    #[test]
    fn bootstrap_is_deterministic_for_a_seed() {
        let rows = simulate(150.0, 20.0, 120, &mut ChaCha8Rng::seed_from_u64(1));
        let a = bootstrap_critical_length(&rows, 50, &mut ChaCha8Rng::seed_from_u64(9)).unwrap();
        let b = bootstrap_critical_length(&rows, 50, &mut ChaCha8Rng::seed_from_u64(9)).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn separable_outcomes_give_boundary_estimate_with_warning() {
        let mut rows: Vec<BucklingRow> = (0..10)
            .map(|i| row(&format!("s{i}"), 50.0 + 10.0 * i as f64, false, 1.0))
            .collect();
        rows.extend((0..10).map(|i| row(&format!("l{i}"), 200.0 + 10.0 * i as f64, true, 1.0)));
        let a = analyze_buckling(&rows, 20.0, 50, 20, &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
        let s = a.fit.critical_length_um;
        assert_eq!(
            (s.median, s.width, s.q05, s.q95),
            (170.0, 0.0, 170.0, 170.0)
        );
        assert!(matches!(
            a.fit.warnings[0],
            AnalysisWarning::SeparableOutcomes {
                gap_low_um: 140.0,
                gap_high_um: 200.0
            }
        ));
        assert!(a.bootstrap.is_none() && a.fit.median_se_um.is_none());
        assert!(a.curve.iter().all(|(_, p)| p.is_finite()));
        // Reversed separation cannot be a buckling threshold.
        let rev: Vec<BucklingRow> = rows
            .iter()
            .map(|r| BucklingRow {
                buckled: !r.buckled,
                ..r.clone()
            })
            .collect();
        assert!(matches!(
            fit_critical_length(&rev),
            Err(AnalysisError::Unidentifiable { .. })
        ));
    }

    #[test]
    fn hard_inputs_are_clear_errors() {
        let rows = simulate(161.0, 35.0, 50, &mut ChaCha8Rng::seed_from_u64(3));
        let all: Vec<BucklingRow> = rows
            .iter()
            .map(|r| BucklingRow {
                buckled: true,
                ..r.clone()
            })
            .collect();
        assert!(matches!(
            fit_critical_length(&all),
            Err(AnalysisError::OneOutcome { buckled: true, .. })
        ));
        let none: Vec<BucklingRow> = rows
            .iter()
            .map(|r| BucklingRow {
                buckled: false,
                ..r.clone()
            })
            .collect();
        assert!(matches!(
            fit_critical_length(&none),
            Err(AnalysisError::OneOutcome { buckled: false, .. })
        ));
        // A single filament observed 10 times: Σw = 1 < 2.
        let single: Vec<BucklingRow> = (0..10)
            .map(|i| row("only", 100.0 + 10.0 * i as f64, i % 2 == 0, 0.1))
            .collect();
        assert!(matches!(
            fit_critical_length(&single),
            Err(AnalysisError::TooLittleWeight { .. })
        ));
        let mut bad = rows.clone();
        bad[4].length_um = -1.0;
        let e = fit_critical_length(&bad).unwrap_err();
        assert!(e.to_string().contains(&bad[4].event));
    }

    #[test]
    fn lengths_in_metres_warn_but_stay_finite() {
        let rows: Vec<BucklingRow> = simulate(161.0, 35.0, 200, &mut ChaCha8Rng::seed_from_u64(8))
            .into_iter()
            .map(|r| BucklingRow {
                length_um: r.length_um * 1e-6,
                ..r
            })
            .collect();
        let f = fit_critical_length(&rows).unwrap();
        assert!(
            f.warnings
                .iter()
                .any(|w| matches!(w, AnalysisWarning::SuspiciousUnit { .. }))
        );
        let s = f.critical_length_um;
        assert!(
            s.median.is_finite() && (s.median / 161e-6 - 1.0).abs() < 0.2,
            "{}",
            s.median
        );
    }

    #[test]
    fn binned_frequencies_are_weighted() {
        let rows = vec![
            row("a", 5.0, true, 0.5),
            row("a", 5.0, false, 0.5),
            row("b", 15.0, true, 1.0),
            row("c", 20.0, false, 1.0),
        ];
        let bins = buckling_frequencies(&rows, &[0.0, 10.0, 20.0]).unwrap();
        assert_eq!(bins[0].frequency, Some(0.5));
        // 20.0 lands in the closed last bin with 15.0: (1·1 + 1·0)/2.
        assert_eq!((bins[1].n_events, bins[1].frequency), (2, Some(0.5)));
        assert_eq!(
            fixed_bin_edges(&rows, 10.0).unwrap(),
            vec![0.0, 10.0, 20.0, 30.0]
        );
    }
}
