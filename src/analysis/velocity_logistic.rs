//! Two-regressor logistic regression: length L and free gliding velocity v₀ (paper, Results
//! "Buckling measurements" and Methods). The critical length follows the theory,
//! L_c(v₀) = (η·v₀/(Γ_c·B))^{−1/3}, with B the species median modulus and Γ_c ≈ 30.5722 passed
//! in by the caller; the unknowns are the friction coefficient η and the width ΔL_c.
//!
//! Writing L_c(v₀) = c·v₀^{−1/3} with c = (Γ_c B/η)^{1/3}, the model
//! sig((L − c·v₀^{−1/3})/ΔL_c) is a linear logit without intercept in the regressors
//! (L, v₀^{−1/3}): β₁ = 1/ΔL_c, β₂ = −c/ΔL_c. The weighted MLE is therefore the same concave
//! problem as the one-regressor fit (argmin BFGS + Moré–Thuente), mapped back by
//! ΔL_c = 1/β₁, c = −β₂/β₁, η = Γ_c B/c³, with delta-method standard errors.
//!
//! The ensemble distribution of η (the paper's "0.6 ± 0.4 nN·s/µm²") is read off the logistic
//! critical-length distribution at the population's mean velocity v̄₀: η(L) = Γ_c B/(L³ v̄₀) is
//! decreasing in L, so its median is η̂ and its quartiles are η at the 75th and 25th
//! percentiles L_c(v̄₀) ± ΔL_c·ln 3.
//!
//! The filament bootstrap refits aggregated cells by Newton's method from the full-sample MLE
//! (see `buckling_logistic`); the full-sample fit is argmin BFGS on the events.
//!
//! Units: B nN·µm² (converted from J·m), v₀ µm/s, η nN·s/µm², lengths µm.

use super::buckling_logistic::REPLICATE_MAX_ITERS;
use super::{AnalysisError, AnalysisWarning, buckling_logistic, input_checks, units};
use crate::dataset::schema::BucklingRow;
use crate::stats::bootstrap;
use crate::stats::logistic_cells::fit_newton;
use crate::stats::{logistic, quantile};
use rand_chacha::ChaCha8Rng;

const STEP: &str = "velocity logistic regression";

/// `species.<id>.friction_nNs_per_um2` of the results contract (ensemble distribution).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrictionSummary {
    pub median: f64,
    pub q25: f64,
    pub q75: f64,
}

/// The two-regressor fit of one species.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrictionFit {
    pub friction_nNs_per_um2: FrictionSummary,
    /// Standard error of the estimate η̂ (observed information, delta method).
    pub friction_se_nNs_per_um2: Option<f64>,
    pub width_um: f64,
    pub width_se_um: Option<f64>,
    /// c in L_c(v₀) = c·v₀^{−1/3}, µm·(µm/s)^{1/3}.
    pub length_scale_um: f64,
    pub mean_velocity_um_s: f64,
    pub critical_length_at_mean_velocity_um: f64,
    pub bending_modulus_Jm: f64,
    pub critical_gamma: f64,
    pub log_likelihood: f64,
    pub n_events: usize,
    pub solver: String,
    pub iterations: u64,
    pub warnings: Vec<AnalysisWarning>,
}

impl FrictionFit {
    /// Median critical length L_c(v₀) = c·v₀^{−1/3}.
    pub fn critical_length_um(&self, velocity_um_s: f64) -> f64 {
        self.length_scale_um * velocity_um_s.powf(-1.0 / 3.0)
    }
}

fn check_inputs(
    rows: &[BucklingRow],
    critical_gamma: f64,
    bending_modulus_Jm: f64,
) -> Result<Vec<AnalysisWarning>, AnalysisError> {
    let warnings = input_checks::check_buckling_rows(STEP, rows)?;
    if let Some(r) = rows
        .iter()
        .find(|r| !(r.velocity_um_s.is_finite() && r.velocity_um_s > 0.0))
    {
        return Err(AnalysisError::BadEventValue {
            step: STEP,
            event: r.event.clone(),
            field: "velocity_um_s",
            value: r.velocity_um_s,
        });
    }
    for (name, v) in [
        ("critical_gamma", critical_gamma),
        ("bending_modulus_Jm", bending_modulus_Jm),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(AnalysisError::Unidentifiable {
                step: STEP,
                reason: format!("{name} = {v} must be positive"),
            });
        }
    }
    Ok(warnings)
}

/// The (L, v₀^{−1/3}) design of the two-regressor model.
pub(crate) fn design(rows: &[BucklingRow]) -> logistic::LogisticData {
    logistic::LogisticData {
        rows: rows
            .iter()
            .map(|r| vec![r.length_um, r.velocity_um_s.powf(-1.0 / 3.0)])
            .collect(),
        outcome: rows.iter().map(|r| r.buckled).collect(),
        weight: rows.iter().map(|r| r.weight).collect(),
    }
}

/// Weighted MLE of (η, ΔL_c) given Γ_c and the species median B (J·m).
pub fn fit_friction(
    rows: &[BucklingRow],
    critical_gamma: f64,
    bending_modulus_Jm: f64,
) -> Result<FrictionFit, AnalysisError> {
    let mut warnings = check_inputs(rows, critical_gamma, bending_modulus_Jm)?;
    let one = buckling_logistic::fit_critical_length(rows)?;
    let v_mean = one.mean_velocity_um_s;
    if one.critical_length_um.width <= 0.0 {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: "outcomes are separable in length; the width and friction are not identifiable"
                .into(),
        });
    }
    // Start from the one-regressor fit placed at v̄₀.
    let w0 = one.critical_length_um.width;
    let c0 = one.critical_length_um.median * v_mean.cbrt();
    let start = [1.0 / w0, -c0 / w0];
    let fit = logistic::fit_bfgs(
        &design(rows),
        Some(&start),
        logistic::LogisticOptions::default(),
    )
    .map_err(|source| AnalysisError::Stats { step: STEP, source })?;
    if fit.separated {
        warnings.push(AnalysisWarning::SeparatedTwoRegressor);
    }
    let (b1, b2) = (fit.beta[0], fit.beta[1]);
    if !(b1 > 0.0 && b2 < 0.0) {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: format!(
                "fitted coefficients (1/width = {b1:e}, -c/width = {b2:e}) do not describe a positive critical length"
            ),
        });
    }
    let b_nn_um2 = units::jm_to_nn_um2(bending_modulus_Jm);
    let width = 1.0 / b1;
    let c = -b2 / b1;
    let eta = critical_gamma * b_nn_um2 / c.powi(3);
    // Delta method: ∂ΔL/∂β = (−1/β₁², 0); ∂η/∂β = −3η/c · (β₂/β₁², −1/β₁).
    let (eta_se, width_se) = match &fit.covariance {
        Some(s) => {
            let g_eta = [
                -3.0 * eta / c * (b2 / (b1 * b1)),
                -3.0 * eta / c * (-1.0 / b1),
            ];
            let var_eta: f64 = (0..2)
                .map(|a| (0..2).map(|b| g_eta[a] * s[a][b] * g_eta[b]).sum::<f64>())
                .sum();
            (Some(var_eta.sqrt()), Some(s[0][0].sqrt() / (b1 * b1)))
        }
        None => (None, None),
    };
    let lc_mean = c * v_mean.powf(-1.0 / 3.0);
    let eta_at = |length: f64| -> Result<f64, AnalysisError> {
        if length > 0.0 {
            Ok(critical_gamma * b_nn_um2 / (length.powi(3) * v_mean))
        } else {
            Err(AnalysisError::Unidentifiable {
                step: STEP,
                reason: format!(
                    "the 25th percentile critical length {length} um is not positive, so the friction quartile is unbounded"
                ),
            })
        }
    };
    let friction = FrictionSummary {
        median: eta,
        q25: eta_at(quantile::logistic_quantile(lc_mean, width, 0.75))?,
        q75: eta_at(quantile::logistic_quantile(lc_mean, width, 0.25))?,
    };
    Ok(FrictionFit {
        friction_nNs_per_um2: friction,
        friction_se_nNs_per_um2: eta_se,
        width_um: width,
        width_se_um: width_se,
        length_scale_um: c,
        mean_velocity_um_s: v_mean,
        critical_length_at_mean_velocity_um: lc_mean,
        bending_modulus_Jm,
        critical_gamma,
        log_likelihood: fit.log_likelihood,
        n_events: rows.len(),
        solver: fit.solver,
        iterations: fit.iterations,
        warnings,
    })
}

/// Filament-bootstrap uncertainty of the two-regressor estimates.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrictionBootstrap {
    pub replicates: usize,
    pub failed: usize,
    /// Of the estimate η̂ (the ensemble median), not of the ensemble spread.
    pub friction_nNs_per_um2: bootstrap::PercentileInterval,
    pub width_um: bootstrap::PercentileInterval,
}

/// Resamples filaments (as `buckling_logistic::bootstrap_critical_length`) and refits (η, ΔL_c)
/// with the same Γ_c and B; replicates without an interior optimum count as failed. `fit` is
/// the full-sample [`fit_friction`] of `rows` (the replicates' warm start).
///
/// Each replicate passes the checks `fit_friction` makes — an interior one-regressor fit, a
/// two-regressor optimum that is not separated, 1/ΔL_c > 0 and c > 0, a positive 25th
/// percentile critical length at the replicate's mean velocity — on aggregated cells, by
/// Newton's method (see `buckling_logistic`'s module doc), without copying events.
pub fn bootstrap_friction(
    rows: &[BucklingRow],
    fit: &FrictionFit,
    replicates: usize,
    rng: &mut ChaCha8Rng,
) -> Result<FrictionBootstrap, AnalysisError> {
    check_inputs(rows, fit.critical_gamma, fit.bending_modulus_Jm)?;
    if replicates < 2 {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: format!("bootstrap needs at least 2 replicates, got {replicates}"),
        });
    }
    let cells = FrictionCells::new(rows, fit)?;
    let results = bootstrap::map_replicates(cells.cells.n_filaments(), replicates, rng, |m| {
        cells.replicate(m)
    });
    let failed = results.iter().filter(|r| r.is_none()).count();
    let ok: Vec<[f64; 2]> = results.into_iter().flatten().collect();
    let column = |k: usize| ok.iter().map(|v| v[k]).collect::<Vec<f64>>();
    let err = |source| AnalysisError::Stats { step: STEP, source };
    Ok(FrictionBootstrap {
        replicates,
        failed,
        friction_nNs_per_um2: bootstrap::percentile_interval(&column(0)).map_err(err)?,
        width_um: bootstrap::percentile_interval(&column(1)).map_err(err)?,
    })
}

/// The aggregated events and warm starts of the friction bootstrap.
struct FrictionCells {
    cells: buckling_logistic::FilamentCells,
    start_one: [f64; 2],
    start_two: [f64; 2],
    critical_gamma: f64,
    b_nn_um2: f64,
}

impl FrictionCells {
    fn new(rows: &[BucklingRow], fit: &FrictionFit) -> Result<Self, AnalysisError> {
        let cells = buckling_logistic::FilamentCells::new(rows, true)?;
        // Warm starts: the one-regressor fit as the two-regressor fit sees it at v̄₀, and the
        // two-regressor MLE itself.
        let start_one = cells.centred_beta(fit.critical_length_at_mean_velocity_um, fit.width_um);
        Ok(Self {
            cells,
            start_one,
            start_two: [1.0 / fit.width_um, -fit.length_scale_um / fit.width_um],
            critical_gamma: fit.critical_gamma,
            b_nn_um2: units::jm_to_nn_um2(fit.bending_modulus_Jm),
        })
    }

    /// (η̂, ΔL_c) of the replicate with filament multiplicities `m`, or `None` where
    /// `fit_friction` on the copied resample would fail or be separated.
    fn replicate(&self, m: &[u32]) -> Option<[f64; 2]> {
        self.cells.replicate_critical_length(m, self.start_one)?;
        let two = self.cells.length_velocity.as_ref()?;
        let w = two.weights(m);
        let f = fit_newton(two.x(), &w, self.start_two, REPLICATE_MAX_ITERS).ok()?;
        let [b1, b2] = f.beta;
        if f.separated || !(b1 > 0.0 && b2 < 0.0) {
            return None;
        }
        let (width, c) = (1.0 / b1, -b2 / b1);
        let lc_mean = c * self.cells.mean_velocity_um_s(m).powf(-1.0 / 3.0);
        let quartile_lengths = [0.25, 0.75].map(|q| quantile::logistic_quantile(lc_mean, width, q));
        quartile_lengths
            .iter()
            .all(|&l| l > 0.0)
            .then(|| [self.critical_gamma * self.b_nn_um2 / c.powi(3), width])
    }
}

/// One point of the L_c(v₀) line and its inter-quartile band (Figs. 3e–g).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CriticalLengthBandPoint {
    pub velocity_um_s: f64,
    pub median_um: f64,
    pub q25_um: f64,
    pub q75_um: f64,
}

/// `n` velocities evenly spaced over the observed range (n ≥ 2).
pub fn velocity_grid(rows: &[BucklingRow], n: usize) -> Result<Vec<f64>, AnalysisError> {
    let (lo, hi) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.velocity_um_s), b.max(r.velocity_um_s))
        });
    if !(lo > 0.0 && hi.is_finite()) {
        return Err(AnalysisError::Empty {
            step: "velocity grid",
        });
    }
    let n = n.max(2);
    Ok((0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect())
}

/// L_c(v₀) and its logistic quartiles L_c(v₀) ± ΔL_c·ln 3 on a velocity grid.
pub fn critical_length_band(
    fit: &FrictionFit,
    velocities_um_s: &[f64],
) -> Vec<CriticalLengthBandPoint> {
    velocities_um_s
        .iter()
        .filter(|v| **v > 0.0)
        .map(|&v| {
            let m = fit.critical_length_um(v);
            CriticalLengthBandPoint {
                velocity_um_s: v,
                median_um: m,
                q25_um: quantile::logistic_quantile(m, fit.width_um, 0.25),
                q75_um: quantile::logistic_quantile(m, fit.width_um, 0.75),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::logistic::{fit_irls, sigmoid};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const GAMMA_C: f64 = 30.5722;

    /// Population with L_c(v₀) = (η v₀/(Γc B))^{−1/3}, velocities uniform in [1, 3] µm/s.
    fn simulate(
        eta: f64,
        b_jm: f64,
        width: f64,
        n: usize,
        rng: &mut ChaCha8Rng,
    ) -> Vec<BucklingRow> {
        let b = units::jm_to_nn_um2(b_jm);
        let mut rows = Vec::new();
        for f in 0..n {
            let length = rng.random_range(40.0..400.0);
            let v = rng.random_range(1.0..3.0);
            let lc = (GAMMA_C * b / (eta * v)).cbrt();
            let n_obs = rng.random_range(1..=2usize);
            for k in 0..n_obs {
                rows.push(BucklingRow {
                    event: format!("e{f}_{k}"),
                    filament: format!("f{f}"),
                    length_um: length,
                    velocity_um_s: v,
                    buckled: rng.random::<f64>() < sigmoid((length - lc) / width),
                    obstacle: "v".into(),
                    weight: 1.0 / n_obs as f64,
                });
            }
        }
        rows
    }

    #[test]
    fn recovers_friction_within_reported_uncertainty_and_matches_irls() {
        let rows = simulate(0.6, 1.4e-16, 30.0, 400, &mut ChaCha8Rng::seed_from_u64(31));
        let f = fit_friction(&rows, GAMMA_C, 1.4e-16).unwrap();
        let se = f.friction_se_nNs_per_um2.unwrap();
        assert!(
            (f.friction_nNs_per_um2.median - 0.6).abs() < 3.0 * se,
            "eta {} ± {se}",
            f.friction_nNs_per_um2.median
        );
        assert!(
            (f.width_um - 30.0).abs() < 3.0 * f.width_se_um.unwrap(),
            "width {}",
            f.width_um
        );
        let irls = fit_irls(&design(&rows), 100).unwrap();
        let c = -irls.beta[1] / irls.beta[0];
        assert!((c - f.length_scale_um).abs() < 1e-8 * c);
        assert!((1.0 / irls.beta[0] - f.width_um).abs() < 1e-8 * f.width_um);
        let q = f.friction_nNs_per_um2;
        assert!(q.q25 < q.median && q.median < q.q75);
        // The filament bootstrap agrees with the information SE (within 1.5×) and covers 0.6.
        let b = bootstrap_friction(&rows, &f, 100, &mut ChaCha8Rng::seed_from_u64(8)).unwrap();
        assert!(
            (b.friction_nNs_per_um2.se / se).ln().abs() < 1.5f64.ln(),
            "{} vs {se}",
            b.friction_nNs_per_um2.se
        );
        assert!(b.friction_nNs_per_um2.ci95_low < 0.6 && 0.6 < b.friction_nNs_per_um2.ci95_high);
        // Band over the observed velocities: the median falls as v₀^{-1/3}.
        let grid = velocity_grid(&rows, 5).unwrap();
        let band = critical_length_band(&f, &grid);
        assert_eq!(band.len(), 5);
        assert!(band.windows(2).all(|w| w[1].median_um < w[0].median_um));
    }

    #[test]
    fn aggregated_replicates_equal_refitted_resamples() {
        use crate::analysis::buckling_logistic::tests::{
            assert_same_replicates, reference_bootstrap,
        };
        let old_fit = |sample: &[BucklingRow]| {
            let f = fit_friction(sample, GAMMA_C, 1.4e-16).ok()?;
            (!f.warnings.contains(&AnalysisWarning::SeparatedTwoRegressor))
                .then_some([f.friction_nNs_per_um2.median, f.width_um])
        };
        // Paper-sized, and small enough for failing replicates.
        for (n, width, seed, reps) in [(200, 30.0, 31, 48), (16, 40.0, 5, 200)] {
            let rows = simulate(0.6, 1.4e-16, width, n, &mut ChaCha8Rng::seed_from_u64(seed));
            let full = fit_friction(&rows, GAMMA_C, 1.4e-16).unwrap();
            let b =
                bootstrap_friction(&rows, &full, reps, &mut ChaCha8Rng::seed_from_u64(2)).unwrap();
            let old = reference_bootstrap(&rows, reps, &mut ChaCha8Rng::seed_from_u64(2), old_fit);
            let old_failed = old.iter().filter(|r| r.is_none()).count();
            assert_eq!(b.failed, old_failed);
            let ok: Vec<[f64; 2]> = old.iter().flatten().copied().collect();
            let col = |k: usize| ok.iter().map(|v| v[k]).collect::<Vec<f64>>();
            let want = bootstrap::percentile_interval(&col(0)).unwrap();
            let got = b.friction_nNs_per_um2;
            for (x, y) in [
                (got.ci95_low, want.ci95_low),
                (got.ci95_high, want.ci95_high),
                (got.se, want.se),
            ] {
                assert!((x - y).abs() <= 1e-7 * y.abs(), "{got:?} vs {want:?}");
            }
            if n < 20 {
                assert!(
                    old_failed > 5 && old_failed < reps,
                    "{old_failed} of {reps} failed"
                );
            }
            // Replicate by replicate, through the same aggregated path as the step.
            let cells = FrictionCells::new(&rows, &full).unwrap();
            let new = bootstrap::map_replicates(
                cells.cells.n_filaments(),
                reps,
                &mut ChaCha8Rng::seed_from_u64(2),
                |m| cells.replicate(m),
            );
            assert_same_replicates(&new, &old, 1e-7);
        }
    }

    #[test]
    fn constant_velocity_reduces_to_one_regressor_fit() {
        // With one velocity, v₀^{−1/3} is an intercept: L_c(v) must equal the 1-regressor L_c.
        let rows: Vec<BucklingRow> =
            simulate(0.6, 1.4e-16, 30.0, 300, &mut ChaCha8Rng::seed_from_u64(4))
                .into_iter()
                .map(|r| BucklingRow {
                    velocity_um_s: 2.0,
                    ..r
                })
                .collect();
        let two = fit_friction(&rows, GAMMA_C, 1.4e-16).unwrap();
        let one = buckling_logistic::fit_critical_length(&rows).unwrap();
        let lc = one.critical_length_um.median;
        assert!((two.critical_length_um(2.0) - lc).abs() < 1e-6 * lc);
        assert!((two.width_um - one.critical_length_um.width).abs() < 1e-6 * two.width_um);
        let eta = GAMMA_C * 1.4e5 / (lc.powi(3) * 2.0);
        assert!((two.friction_nNs_per_um2.median - eta).abs() < 1e-5 * eta);
        // Band: quartiles at ±ΔL·ln3.
        let band = critical_length_band(&two, &[2.0]);
        assert!((band[0].q75_um - band[0].median_um - two.width_um * 3f64.ln()).abs() < 1e-9);
    }

    #[test]
    fn non_positive_velocity_names_the_event() {
        let mut rows = simulate(0.6, 1.4e-16, 30.0, 100, &mut ChaCha8Rng::seed_from_u64(2));
        rows[7].velocity_um_s = 0.0;
        let e = fit_friction(&rows, GAMMA_C, 1.4e-16).unwrap_err();
        assert!(matches!(
            &e,
            AnalysisError::BadEventValue {
                field: "velocity_um_s",
                ..
            }
        ));
        assert!(e.to_string().contains(&rows[7].event), "{e}");
        rows[7].velocity_um_s = -1.0;
        assert!(fit_friction(&rows, GAMMA_C, 1.4e-16).is_err());
        rows[7].velocity_um_s = 2.0;
        assert!(fit_friction(&rows, GAMMA_C, -1.0).is_err());
    }
}
