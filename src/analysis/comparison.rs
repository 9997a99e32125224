//! Two-sample comparison of bending moduli between species (Fig. 2b, "p = 6.87e-3").
//!
//! The paper does not name its test. We use the two-sided Mann–Whitney U test on the
//! per-filament moduli: tens of filaments per species, skewed positive values, and no reason to
//! assume normality; ranks are invariant to the J·m scale. The exact null distribution is used
//! without ties (always, for measured moduli), the tie-corrected normal approximation
//! otherwise. Welch's t test on the same values is reported as a second method.

use super::{AnalysisError, bending::SpeciesBending};
use crate::stats::{mann_whitney, welch};

/// `comparison.bending_modulus` of the results contract, plus the second method.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BendingComparison {
    pub p_value: f64,
    /// Name of the test behind `p_value`.
    pub test: String,
    pub species_a: String,
    pub species_b: String,
    pub n_a: usize,
    pub n_b: usize,
    pub u_statistic: f64,
    /// Welch's t-test p-value (second method); `None` when a species has a single filament.
    pub welch_p_value: Option<f64>,
}

/// Compares the per-filament moduli of two species.
pub fn compare_bending_moduli(
    species_a: &str,
    a: &SpeciesBending,
    species_b: &str,
    b: &SpeciesBending,
) -> Result<BendingComparison, AnalysisError> {
    let (xa, xb) = (a.filament_moduli_Jm(), b.filament_moduli_Jm());
    let mw = mann_whitney::mann_whitney_u(&xa, &xb).map_err(|source| AnalysisError::Stats {
        step: "bending comparison",
        source,
    })?;
    let test = match mw.method {
        mann_whitney::PValueMethod::Exact => "Mann-Whitney U (two-sided, exact)",
        mann_whitney::PValueMethod::NormalApproximation => {
            "Mann-Whitney U (two-sided, normal approximation with tie and continuity correction)"
        }
    };
    Ok(BendingComparison {
        p_value: mw.p_value,
        test: test.into(),
        species_a: species_a.into(),
        species_b: species_b.into(),
        n_a: mw.n_a,
        n_b: mw.n_b,
        u_statistic: mw.u,
        welch_p_value: welch::welch_t_test(&xa, &xb).ok().map(|w| w.p_value),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::bending::{analyze_bending, tests::synthetic_rows};

    #[test]
    fn stiffer_species_is_detected_by_both_tests() {
        // 18 filaments each, medians 1.4e5 vs 1.0e5 nN·µm² with ~25 % spread (paper-like).
        let spread = |i: usize| 1.0 + 0.25 * (((i * 7) % 18) as f64 / 17.0 - 0.5) * 2.0;
        let a: Vec<f64> = (0..18).map(|i| 1.4e5 * spread(i)).collect();
        let b: Vec<f64> = (0..18).map(|i| 1.0e5 * spread(i + 3)).collect();
        let sa = analyze_bending(&synthetic_rows(&a, 1), 9.5).unwrap();
        let sb = analyze_bending(&synthetic_rows(&b, 1), 9.5).unwrap();
        let c = compare_bending_moduli("a", &sa, "b", &sb).unwrap();
        assert!(c.test.contains("exact"));
        assert!(c.p_value < 0.01, "{c:?}");
        let w = c.welch_p_value.unwrap();
        assert!(
            w < 0.01 && (w.log10() - c.p_value.log10()).abs() < 2.0,
            "{c:?}"
        );
        // Identical distributions: no evidence of a difference.
        let same = compare_bending_moduli("a", &sa, "a", &sa).unwrap();
        assert!(same.p_value > 0.9);
        // A species with a single filament still gets the rank test; Welch needs two.
        let one = analyze_bending(&synthetic_rows(&[1.2e5], 2), 9.5).unwrap();
        let c1 = compare_bending_moduli("one", &one, "b", &sb).unwrap();
        assert!(c1.p_value.is_finite() && c1.p_value > 0.0 && c1.welch_p_value.is_none());
        assert_eq!((c1.n_a, c1.n_b), (1, 18));
    }
}
