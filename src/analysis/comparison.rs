//! Comparison of bending moduli between species (Fig. 2b, "p = 6.87e-3"), extended to any
//! number of species.
//!
//! The paper does not name its test. We use the two-sided Mann–Whitney U test on the
//! per-filament moduli: tens of filaments per species, skewed positive values, and no reason to
//! assume normality; ranks are invariant to the J·m scale. The exact null distribution is used
//! without ties (always, for measured moduli), the tie-corrected normal approximation
//! otherwise. Welch's t test on the same values is reported as a second method.
//!
//! With more species, [`compare_all_species`] adds the Kruskal–Wallis test over all of them
//! (Kruskal & Wallis 1952; the omnibus rank test of which Mann–Whitney is the two-group case)
//! and every pairwise Mann–Whitney test with Holm's (1979) step-down adjustment, which keeps
//! the family-wise error rate of the pairwise statements at the nominal level. The paper's pair
//! keeps its unadjusted headline p-value, so adding a species does not change it.

use super::{AnalysisError, bending::SpeciesBending};
use crate::stats::kruskal_wallis::{KruskalWallis, kruskal_wallis};
use crate::stats::multiple_testing::holm_adjust;
use crate::stats::{mann_whitney, welch};

const STEP: &str = "species comparison";

/// `comparison.bending_modulus` of the results contract, plus the second method and the
/// all-species tests.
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
    /// Every species at once (Kruskal–Wallis from three species on, pairwise tests always).
    pub all_species: SpeciesComparison,
}

/// One pair of species.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PairwiseComparison {
    pub a: String,
    pub b: String,
    pub n_a: usize,
    pub n_b: usize,
    /// Mann–Whitney U of `a`.
    pub u_statistic: f64,
    /// Two-sided Mann–Whitney p-value, unadjusted.
    pub p_value: f64,
    /// Holm-adjusted over all pairs (= `p_value` with two species).
    pub p_holm: f64,
    pub method: mann_whitney::PValueMethod,
}

/// Rank tests over all species of one quantity.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpeciesComparison {
    /// Over all species; `None` with two (the pairwise test is then the whole story).
    pub kruskal_wallis: Option<KruskalWallis>,
    /// Pairs (i, j), i < j, in the order of the input species.
    pub pairwise: Vec<PairwiseComparison>,
}

impl SpeciesComparison {
    /// The Kruskal–Wallis test named as in the results' `test` strings.
    pub fn kruskal_wallis_test(&self) -> Option<&'static str> {
        self.kruskal_wallis.as_ref().map(|k| match k.method {
            crate::stats::kruskal_wallis::KruskalWallisMethod::Exact => {
                "Kruskal-Wallis H (tie-corrected, exact permutation p)"
            }
            crate::stats::kruskal_wallis::KruskalWallisMethod::ChiSquare => {
                "Kruskal-Wallis H (tie-corrected, chi-square approximation)"
            }
        })
    }
}

/// Compares one quantity over every species: Kruskal–Wallis (three or more species) and
/// pairwise two-sided Mann–Whitney tests with Holm-adjusted p-values.
///
/// ```
/// use buckle::analysis::comparison::compare_all_species;
/// let a = [1.0, 1.2, 0.9, 1.1, 1.3];
/// let b = [2.0, 2.2, 1.9, 2.4, 2.1];
/// let c = [1.05, 1.15, 0.95, 1.25, 1.35];
/// let cmp = compare_all_species(&[("a", &a[..]), ("b", &b[..]), ("c", &c[..])]).unwrap();
/// assert_eq!(cmp.pairwise.len(), 3);
/// // b is separated from both others (exact p = 2/252); a and c interleave.
/// assert!((cmp.pairwise[0].p_value - 2.0 / 252.0).abs() < 1e-15);
/// assert!(cmp.pairwise[1].p_value > 0.5);
/// assert!(cmp.pairwise.iter().all(|p| p.p_holm >= p.p_value));
/// assert!(cmp.kruskal_wallis.unwrap().p_value < 0.01);
/// ```
pub fn compare_all_species(samples: &[(&str, &[f64])]) -> Result<SpeciesComparison, AnalysisError> {
    let err = |source| AnalysisError::Stats { step: STEP, source };
    if samples.len() < 2 {
        return Err(err(crate::stats::StatsError::TooFewValues {
            what: "species comparison (species)",
            needed: 2,
            got: samples.len(),
        }));
    }
    let kruskal_wallis = if samples.len() >= 3 {
        let groups: Vec<&[f64]> = samples.iter().map(|(_, x)| *x).collect();
        Some(kruskal_wallis(&groups).map_err(err)?)
    } else {
        None
    };
    let mut pairwise = Vec::new();
    for (i, (a, xa)) in samples.iter().enumerate() {
        for (b, xb) in &samples[i + 1..] {
            let mw = mann_whitney::mann_whitney_u(xa, xb).map_err(err)?;
            pairwise.push(PairwiseComparison {
                a: (*a).into(),
                b: (*b).into(),
                n_a: mw.n_a,
                n_b: mw.n_b,
                u_statistic: mw.u,
                p_value: mw.p_value,
                p_holm: mw.p_value,
                method: mw.method,
            });
        }
    }
    let raw: Vec<f64> = pairwise.iter().map(|p| p.p_value).collect();
    for (p, h) in pairwise.iter_mut().zip(holm_adjust(&raw).map_err(err)?) {
        p.p_holm = h;
    }
    Ok(SpeciesComparison {
        kruskal_wallis,
        pairwise,
    })
}

/// Compares the per-filament moduli of two species (the paper's headline test), and all of
/// `all` (species id and moduli, in manifest order) by [`compare_all_species`].
pub fn compare_bending_moduli(
    species_a: &str,
    a: &SpeciesBending,
    species_b: &str,
    b: &SpeciesBending,
    all: &[(&str, &SpeciesBending)],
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
    let moduli: Vec<(&str, Vec<f64>)> = all
        .iter()
        .map(|(id, s)| (*id, s.filament_moduli_Jm()))
        .collect();
    let samples: Vec<(&str, &[f64])> = moduli.iter().map(|(id, x)| (*id, &x[..])).collect();
    Ok(BendingComparison {
        p_value: mw.p_value,
        test: test.into(),
        species_a: species_a.into(),
        species_b: species_b.into(),
        n_a: mw.n_a,
        n_b: mw.n_b,
        u_statistic: mw.u,
        welch_p_value: welch::welch_t_test(&xa, &xb).ok().map(|w| w.p_value),
        all_species: compare_all_species(&samples)?,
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
        let two = [("a", &sa), ("b", &sb)];
        let c = compare_bending_moduli("a", &sa, "b", &sb, &two).unwrap();
        assert!(c.test.contains("exact"));
        assert!(c.p_value < 0.01, "{c:?}");
        let w = c.welch_p_value.unwrap();
        assert!(
            w < 0.01 && (w.log10() - c.p_value.log10()).abs() < 2.0,
            "{c:?}"
        );
        // Two species: no omnibus test, one pair equal to the headline.
        assert!(c.all_species.kruskal_wallis.is_none());
        let pair = &c.all_species.pairwise[0];
        assert_eq!((pair.p_value, pair.p_holm), (c.p_value, c.p_value));
        assert_eq!((pair.a.as_str(), pair.b.as_str()), ("a", "b"));
        // Identical distributions: no evidence of a difference.
        let same = compare_bending_moduli("a", &sa, "a", &sa, &[("a", &sa), ("a2", &sa)]).unwrap();
        assert!(same.p_value > 0.9);
        // A species with a single filament still gets the rank test; Welch needs two.
        let one = analyze_bending(&synthetic_rows(&[1.2e5], 2), 9.5).unwrap();
        let c1 =
            compare_bending_moduli("one", &one, "b", &sb, &[("one", &one), ("b", &sb)]).unwrap();
        assert!(c1.p_value.is_finite() && c1.p_value > 0.0 && c1.welch_p_value.is_none());
        assert_eq!((c1.n_a, c1.n_b), (1, 18));
    }

    #[test]
    fn three_species_get_an_omnibus_test_and_holm_adjusted_pairs() {
        let spread = |i: usize| 1.0 + 0.25 * (((i * 7) % 18) as f64 / 17.0 - 0.5) * 2.0;
        let mk = |m: f64, n: usize, k: usize| -> SpeciesBending {
            let x: Vec<f64> = (0..n).map(|i| m * spread(i + k)).collect();
            analyze_bending(&synthetic_rows(&x, 1), 9.5).unwrap()
        };
        let (sa, sb, sc) = (mk(1.4e5, 18, 0), mk(1.0e5, 17, 3), mk(2.0e5, 8, 5));
        let all = [("a", &sa), ("b", &sb), ("c", &sc)];
        let c = compare_bending_moduli("a", &sa, "b", &sb, &all).unwrap();
        let two = compare_bending_moduli("a", &sa, "b", &sb, &all[..2]).unwrap();
        // The headline (the paper's pair) does not move when a species is added.
        assert_eq!(
            (c.p_value, &c.test, c.welch_p_value),
            (two.p_value, &two.test, two.welch_p_value)
        );
        let kw = c.all_species.kruskal_wallis.as_ref().unwrap();
        assert_eq!((kw.df, kw.group_sizes.clone()), (2, vec![18, 17, 8]));
        assert!(kw.p_value < 1e-4, "{kw:?}");
        let names: Vec<(&str, &str)> = c
            .all_species
            .pairwise
            .iter()
            .map(|p| (p.a.as_str(), p.b.as_str()))
            .collect();
        assert_eq!(names, [("a", "b"), ("a", "c"), ("b", "c")]);
        // Holm: the smallest p times 3, the others never below it and never below their own p.
        let raw: Vec<f64> = c.all_species.pairwise.iter().map(|p| p.p_value).collect();
        let min = raw.iter().copied().fold(1.0, f64::min);
        let holm: Vec<f64> = c.all_species.pairwise.iter().map(|p| p.p_holm).collect();
        assert!(
            holm.iter()
                .any(|h| (h - (3.0 * min).min(1.0)).abs() < 1e-15)
        );
        assert!(
            holm.iter()
                .zip(&raw)
                .all(|(h, p)| h >= p && *h >= 3.0 * min - 1e-15)
        );
        assert_eq!(c.all_species.pairwise[0].p_value, c.p_value);
        assert!(compare_all_species(&[("a", &[1.0][..])]).is_err());
    }
}
