//! Mann–Whitney U (Wilcoxon rank-sum) two-sample test, two-sided.
//!
//! Chosen for the species comparison of bending moduli: samples are small (tens of filaments)
//! and moduli are positive and skewed, so a rank test avoids the normality assumption of a t
//! test. Without ties and for n_a·n_b ≤ 2500 the p-value is exact, from the null distribution of U
//! computed by the recurrence of Mann & Whitney (1947), P_{m,n}(u) = m/(m+n)·P_{m−1,n}(u−n) +
//! n/(m+n)·P_{m,n−1}(u); otherwise the normal approximation with tie-corrected variance and a
//! continuity correction (e.g. Hollander & Wolfe, *Nonparametric Statistical Methods*, §4.1).

use super::{StatsError, ensure_finite, ranks::midranks, special::normal_sf};

/// How the p-value was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PValueMethod {
    Exact,
    NormalApproximation,
}

/// Result of a two-sided Mann–Whitney U test.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MannWhitney {
    /// U of the first sample: number of pairs (a, b) with a > b, ties counting 1/2.
    pub u: f64,
    pub n_a: usize,
    pub n_b: usize,
    pub p_value: f64,
    pub method: PValueMethod,
    pub has_ties: bool,
}

/// Largest n_a·n_b for which the exact null distribution is computed (O(n_a·n_b·n_a·n_b/…)
/// work, well under a millisecond at the limit).
pub const EXACT_MAX_PAIRS: usize = 2500;

/// Null distribution P(U = u), u = 0..=m·n, for sample sizes m, n without ties.
pub fn u_null_distribution(m: usize, n: usize) -> Vec<f64> {
    // table[i] holds P_{i,j}(·) for the current j.
    let mut table: Vec<Vec<f64>> = (0..=m).map(|_| vec![1.0]).collect();
    for j in 1..=n {
        for i in 1..=m {
            let (lo, hi) = table.split_at_mut(i);
            let prev_i = &lo[i - 1]; // P_{i−1, j} (already updated)
            let old = &hi[0]; // P_{i, j−1}
            let mut new = vec![0.0; i * j + 1];
            let wa = i as f64 / (i + j) as f64;
            let wb = j as f64 / (i + j) as f64;
            for (u, p) in prev_i.iter().enumerate() {
                new[u + j] += wa * p;
            }
            for (u, p) in old.iter().enumerate() {
                new[u] += wb * p;
            }
            hi[0] = new;
        }
    }
    table.swap_remove(m)
}

/// Two-sided Mann–Whitney U test of samples `a` and `b`.
pub fn mann_whitney_u(a: &[f64], b: &[f64]) -> Result<MannWhitney, StatsError> {
    const WHAT: &str = "Mann-Whitney U test";
    if a.is_empty() || b.is_empty() {
        return Err(StatsError::TooFewValues {
            what: WHAT,
            needed: 1,
            got: a.len().min(b.len()),
        });
    }
    ensure_finite(WHAT, a)?;
    ensure_finite(WHAT, b)?;
    let (m, n) = (a.len(), b.len());
    let pooled: Vec<f64> = a.iter().chain(b).copied().collect();
    let (ranks, tie_sum) = midranks(&pooled);
    let rank_sum_a: f64 = ranks[..m].iter().sum();
    let u = rank_sum_a - (m * (m + 1)) as f64 / 2.0;
    let mn = (m * n) as f64;
    let has_ties = tie_sum > 0.0;
    if !has_ties && m * n <= EXACT_MAX_PAIRS {
        let dist = u_null_distribution(m, n);
        let k = u.round() as usize;
        let lower: f64 = dist[..=k].iter().sum();
        let upper: f64 = dist[k..].iter().sum();
        return Ok(MannWhitney {
            u,
            n_a: m,
            n_b: n,
            p_value: (2.0 * lower.min(upper)).min(1.0),
            method: PValueMethod::Exact,
            has_ties,
        });
    }
    let big_n = (m + n) as f64;
    let var = mn / 12.0 * ((big_n + 1.0) - tie_sum / (big_n * (big_n - 1.0)));
    let p_value = if var <= 0.0 {
        1.0 // every value tied: no evidence of a difference
    } else {
        let z = ((u - mn / 2.0).abs() - 0.5).max(0.0) / var.sqrt();
        (2.0 * normal_sf(z)).min(1.0)
    };
    Ok(MannWhitney {
        u,
        n_a: m,
        n_b: n,
        p_value,
        method: PValueMethod::NormalApproximation,
        has_ties,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force permutation p-value: enumerate every way to pick which m of the pooled values
    /// form sample a (independent of the recurrence).
    fn brute_force_p(a: &[f64], b: &[f64]) -> f64 {
        let pooled: Vec<f64> = a.iter().chain(b).copied().collect();
        let (m, n) = (a.len(), b.len());
        let u_of = |mask: u32| -> f64 {
            let mut u = 0.0;
            for i in 0..m + n {
                if mask & (1 << i) == 0 {
                    continue;
                }
                for j in 0..m + n {
                    if mask & (1 << j) != 0 {
                        continue;
                    }
                    u += if pooled[i] > pooled[j] {
                        1.0
                    } else if pooled[i] == pooled[j] {
                        0.5
                    } else {
                        0.0
                    };
                }
            }
            u
        };
        let observed = u_of((1u32 << m) - 1);
        let centre = (m * n) as f64 / 2.0;
        let (mut hits, mut total) = (0u64, 0u64);
        for mask in 0u32..(1 << (m + n)) {
            if mask.count_ones() as usize != m {
                continue;
            }
            total += 1;
            if (u_of(mask) - centre).abs() >= (observed - centre).abs() - 1e-12 {
                hits += 1;
            }
        }
        hits as f64 / total as f64
    }

    #[test]
    fn exact_p_matches_enumeration() {
        let a = [1.2, 3.4, 0.5, 2.2];
        let b = [4.1, 2.9, 5.5, 3.8, 6.0];
        let t = mann_whitney_u(&a, &b).unwrap();
        assert_eq!(t.method, PValueMethod::Exact);
        assert!(
            (t.p_value - brute_force_p(&a, &b)).abs() < 1e-12,
            "{}",
            t.p_value
        );
        // Complete separation with 3 vs 4: p = 2 / C(7,3) = 2/35.
        let t = mann_whitney_u(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0, 7.0]).unwrap();
        assert_eq!(t.u, 0.0);
        assert!((t.p_value - 2.0 / 35.0).abs() < 1e-14);
    }

    #[test]
    fn null_distribution_sums_to_one_and_is_symmetric() {
        let d = u_null_distribution(12, 9);
        assert!((d.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        for u in 0..d.len() {
            assert!((d[u] - d[d.len() - 1 - u]).abs() < 1e-15);
        }
    }

    #[test]
    fn normal_approximation_close_to_exact_for_moderate_samples() {
        let a: Vec<f64> = (0..30).map(|i| (i as f64 * 1.618).sin() + 0.3).collect();
        let b: Vec<f64> = (0..28).map(|i| (i as f64 * 2.5).cos()).collect();
        let exact = mann_whitney_u(&a, &b).unwrap();
        assert_eq!(exact.method, PValueMethod::Exact);
        let mut a_tied = a.clone();
        a_tied.push(b[0]); // one tie forces the normal approximation
        let approx = mann_whitney_u(&a_tied, &b).unwrap();
        assert_eq!(approx.method, PValueMethod::NormalApproximation);
        assert!(
            (exact.p_value - approx.p_value).abs() < 0.03,
            "{} vs {}",
            exact.p_value,
            approx.p_value
        );
    }

    #[test]
    fn tied_small_sample_normal_approx_near_permutation_p() {
        let a = [1.0, 2.0, 2.0, 3.0, 5.0];
        let b = [2.0, 4.0, 5.0, 6.0, 6.0, 7.0];
        let t = mann_whitney_u(&a, &b).unwrap();
        assert!(t.has_ties);
        assert!((t.p_value - brute_force_p(&a, &b)).abs() < 0.03);
    }
}
