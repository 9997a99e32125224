//! Active force density f = Γ_c·B/L_c³ (paper, "Buckling theory": L_c = (30.5722 B/f)^{1/3}),
//! its ensemble distribution from the distributions of bending modulus and critical length.
//!
//! Method: Monte Carlo with the caller's seeded ChaCha8 generator. Each draw takes B from the
//! species' per-filament moduli (empirical distribution, resampled) and L_c from the fitted
//! logistic critical-length distribution (inverse CDF L_c + ΔL_c·ln(u/(1 − u))), independently,
//! as the paper inserts the two population distributions; draws with L_c ≤ 0 (probability
//! sig(−L_c/ΔL_c), ≈1 % for O. lutea) have no physical meaning and are redrawn, the fraction is
//! reported. Monte Carlo rather than analytic propagation because the B distribution is
//! empirical and f is strongly non-linear in L_c. The plug-in value Γ_c·B_median/L_c³ is given
//! as a cross-check; for a single B value the quantiles are analytic (f is monotone in L_c),
//! which the tests use.

use super::{AnalysisError, AnalysisWarning, units};
use crate::stats::quantile;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

const STEP: &str = "active force density";

/// `species.<id>.active_force_nN_per_um` of the results contract.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ActiveForceSummary {
    pub median: f64,
    pub q25: f64,
    pub q75: f64,
}

/// Distribution of the active force density of one species.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ActiveForce {
    pub active_force_nN_per_um: ActiveForceSummary,
    /// Γ_c·median(B)/L_c³.
    pub plug_in_median_nN_per_um: f64,
    pub draws: usize,
    pub discarded_fraction: f64,
    pub method: String,
    pub warnings: Vec<AnalysisWarning>,
}

/// Monte-Carlo distribution of f from per-filament moduli (J·m) and the critical-length
/// distribution (median L_c and width ΔL_c in µm; ΔL_c = 0 is a point mass).
pub fn active_force_density(
    filament_moduli_Jm: &[f64],
    critical_length_um: f64,
    width_um: f64,
    critical_gamma: f64,
    draws: usize,
    rng: &mut ChaCha8Rng,
) -> Result<ActiveForce, AnalysisError> {
    if filament_moduli_Jm.is_empty() {
        return Err(AnalysisError::Empty { step: STEP });
    }
    if let Some(b) = filament_moduli_Jm
        .iter()
        .find(|b| !(b.is_finite() && **b > 0.0))
    {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: format!("bending modulus {b} J m must be positive"),
        });
    }
    for (name, v) in [
        ("critical length", critical_length_um),
        ("critical_gamma", critical_gamma),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(AnalysisError::Unidentifiable {
                step: STEP,
                reason: format!("{name} = {v} must be positive"),
            });
        }
    }
    if !(width_um.is_finite() && width_um >= 0.0) || draws < 2 {
        return Err(AnalysisError::Unidentifiable {
            step: STEP,
            reason: format!("need width >= 0 (got {width_um}) and at least 2 draws (got {draws})"),
        });
    }
    let moduli: Vec<f64> = filament_moduli_Jm
        .iter()
        .map(|&b| units::jm_to_nn_um2(b))
        .collect();
    let mut forces = Vec::with_capacity(draws);
    let mut discarded = 0usize;
    // The acceptance probability is sig(L_c/ΔL_c) ≥ ½, so 100·draws attempts never bind in
    // practice; the cap only guarantees termination.
    let max_attempts = draws.saturating_mul(100);
    let mut attempts = 0usize;
    while forces.len() < draws {
        attempts += 1;
        if attempts > max_attempts {
            return Err(AnalysisError::Unidentifiable {
                step: STEP,
                reason: "almost all critical-length draws are non-positive".into(),
            });
        }
        let b = moduli[rng.random_range(0..moduli.len())];
        let u: f64 = rng.random();
        if u <= 0.0 {
            continue;
        }
        let lc = quantile::logistic_quantile(critical_length_um, width_um, u);
        if lc <= 0.0 {
            discarded += 1;
            continue;
        }
        forces.push(critical_gamma * b / lc.powi(3));
    }
    let err = |source| AnalysisError::Stats { step: STEP, source };
    let q = quantile::quartiles("active force draws", &forces).map_err(err)?;
    let b_median = quantile::median("bending moduli", &moduli).map_err(err)?;
    let discarded_fraction = discarded as f64 / (discarded + draws) as f64;
    let mut warnings = Vec::new();
    if discarded > 0 {
        warnings.push(AnalysisWarning::NonPositiveDrawsDiscarded {
            fraction: discarded_fraction,
        });
    }
    Ok(ActiveForce {
        active_force_nN_per_um: ActiveForceSummary { median: q.median, q25: q.q1, q75: q.q3 },
        plug_in_median_nN_per_um: critical_gamma * b_median / critical_length_um.powi(3),
        draws,
        discarded_fraction,
        method: "Monte Carlo: B from per-filament moduli x L_c from the fitted logistic distribution (independent)".into(),
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn single_modulus_matches_analytic_quantiles() {
        // f(L) is decreasing, so f_q = Γc·B / L_{1−q}³ with L_p = Lc + ΔLc·ln(p/(1−p)).
        let (lc, w, g, b) = (161.0, 35.0, 30.5722, 1.4e-16);
        let f = active_force_density(&[b], lc, w, g, 200_000, &mut ChaCha8Rng::seed_from_u64(1))
            .unwrap();
        let bn = units::jm_to_nn_um2(b);
        let analytic = |p: f64| g * bn / quantile::logistic_quantile(lc, w, p).powi(3);
        // Conditioning on L > 0 shifts the quantile levels slightly: P(L ≤ 0) = sig(−Lc/ΔLc).
        let p0 = 1.0 / (1.0 + (lc / w).exp());
        let level = |q: f64| p0 + (1.0 - p0) * q;
        let s = f.active_force_nN_per_um;
        for (got, q) in [(s.median, 0.5), (s.q25, 0.75), (s.q75, 0.25)] {
            let want = analytic(level(q));
            assert!((got / want - 1.0).abs() < 0.01, "q={q}: {got} vs {want}");
        }
        // Paper: f ≈ 1.0 nN/µm for O. lutea.
        assert!((s.median - 1.0).abs() < 0.1, "{}", s.median);
        assert!((f.discarded_fraction - p0).abs() < 0.002);
    }

    #[test]
    fn point_mass_width_gives_plug_in_value_and_is_seeded() {
        let f = active_force_density(
            &[1e-16, 1e-16],
            148.0,
            0.0,
            30.5722,
            100,
            &mut ChaCha8Rng::seed_from_u64(2),
        )
        .unwrap();
        let want = 30.5722 * 1e5 / 148f64.powi(3);
        let s = f.active_force_nN_per_um;
        assert!(
            (s.median - want).abs() < 1e-12
                && (s.q25 - want).abs() < 1e-12
                && (f.plug_in_median_nN_per_um - want).abs() < 1e-12
        );
        let a = active_force_density(
            &[1e-16, 2e-16],
            148.0,
            18.0,
            30.5722,
            1000,
            &mut ChaCha8Rng::seed_from_u64(5),
        )
        .unwrap();
        let b = active_force_density(
            &[1e-16, 2e-16],
            148.0,
            18.0,
            30.5722,
            1000,
            &mut ChaCha8Rng::seed_from_u64(5),
        )
        .unwrap();
        assert_eq!(a, b);
        assert!(
            active_force_density(
                &[],
                148.0,
                18.0,
                30.5722,
                1000,
                &mut ChaCha8Rng::seed_from_u64(5)
            )
            .is_err()
        );
        assert!(
            active_force_density(
                &[1e-16],
                -1.0,
                18.0,
                30.5722,
                1000,
                &mut ChaCha8Rng::seed_from_u64(5)
            )
            .is_err()
        );
    }
}
