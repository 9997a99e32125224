//! Kruskal–Wallis H test of k ≥ 2 independent samples (null: one common distribution).
//!
//! With N values in all, group sizes nᵢ and midrank sums Rᵢ (ties share the mean rank),
//! H = [12/(N(N + 1))·Σ Rᵢ²/nᵢ − 3(N + 1)] / C, with the tie correction
//! C = 1 − Σ(t³ − t)/(N³ − N) over tie groups of size t (Kruskal & Wallis, "Use of ranks in
//! one-criterion variance analysis", *J. Amer. Statist. Assoc.* 47 (1952) 583–621, Eqs. 1.1
//! and 1.2). For two groups H is the square of the tie-corrected Mann–Whitney z without
//! continuity correction.
//!
//! p-values: the large-sample law of H is χ² with k − 1 degrees of freedom (Kruskal & Wallis
//! §2; what `scipy.stats.kruskal` and R's `kruskal.test` report), always given as
//! `p_chi_square`. Kruskal & Wallis (§6) warn that χ² is poor when every group has five or fewer
//! values, so for designs with at most [`EXACT_MAX_ASSIGNMENTS`] distinct assignments of the
//! pooled values to groups the headline `p_value` is the exact permutation probability
//! P(H ≥ H_obs), enumerated over every assignment (conditional on the observed ties, so it is
//! exact with ties too).

use super::{StatsError, ensure_finite, ranks::midranks, special::gamma_q};

/// How `p_value` was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum KruskalWallisMethod {
    /// Permutation distribution of H, enumerated.
    Exact,
    /// χ² law with k − 1 degrees of freedom.
    ChiSquare,
}

/// Result of a Kruskal–Wallis test.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KruskalWallis {
    /// H, tie-corrected (0 when every value is tied).
    pub statistic: f64,
    /// k − 1.
    pub df: usize,
    pub group_sizes: Vec<usize>,
    pub p_value: f64,
    /// P(χ²_{k−1} ≥ H), reported whatever `method` is.
    pub p_chi_square: f64,
    pub method: KruskalWallisMethod,
    pub has_ties: bool,
}

/// Largest number of distinct assignments N!/∏nᵢ! enumerated for the exact p-value: (4, 4, 4)
/// has 34 650, (3, 3, 3, 3) 369 600 (χ²), so the exact mode covers the designs for which
/// Kruskal & Wallis tabulated exact probabilities; each assignment costs O(N).
pub const EXACT_MAX_ASSIGNMENTS: u64 = 200_000;

/// N!/∏nᵢ!, or `None` above `limit` (computed as a product of binomials without overflow).
fn assignments(sizes: &[usize], limit: u64) -> Option<u64> {
    let mut total: u64 = 1;
    let mut placed = 0u64;
    for &n in sizes {
        // C(placed + n, n), built incrementally: exact at every step.
        let mut c: u64 = 1;
        for j in 1..=n as u64 {
            c = c.checked_mul(placed + j)? / j;
            if c > limit {
                return None;
            }
        }
        placed += n as u64;
        total = total.checked_mul(c)?;
        if total > limit {
            return None;
        }
    }
    Some(total)
}

/// Σ Rᵢ²/nᵢ for ranks listed group after group (sizes `sizes`).
fn rank_sum_statistic(ranks: &[f64], labels: &[usize], sizes: &[usize]) -> f64 {
    let mut sums = vec![0.0; sizes.len()];
    for (r, &g) in ranks.iter().zip(labels) {
        sums[g] += r;
    }
    sums.iter().zip(sizes).map(|(s, &n)| s * s / n as f64).sum()
}

/// Rearranges `labels` into the next lexicographic permutation; false after the last one.
/// Visits each distinct arrangement of a multiset once (Knuth, TAOCP 4A, Algorithm 7.2.1.2L).
fn next_permutation(labels: &mut [usize]) -> bool {
    let Some(i) = labels.windows(2).rposition(|w| w[0] < w[1]) else {
        return false;
    };
    let j = labels.iter().rposition(|&x| x > labels[i]).unwrap_or(i + 1);
    labels.swap(i, j);
    labels[i + 1..].reverse();
    true
}

/// Exact P(Σ Rᵢ²/nᵢ ≥ observed) over all distinct assignments of `ranks` to groups.
fn exact_p(ranks: &[f64], sizes: &[usize], observed: f64) -> f64 {
    let mut labels: Vec<usize> = sizes
        .iter()
        .enumerate()
        .flat_map(|(g, &n)| std::iter::repeat_n(g, n))
        .collect();
    // Rank sums are multiples of ½ and exact; only the division by nᵢ rounds.
    let threshold = observed - 1e-12 * observed.abs();
    let (mut hits, mut total) = (0u64, 0u64);
    loop {
        total += 1;
        if rank_sum_statistic(ranks, &labels, sizes) >= threshold {
            hits += 1;
        }
        if !next_permutation(&mut labels) {
            break;
        }
    }
    hits as f64 / total as f64
}

/// Kruskal–Wallis test of `groups` (at least two, none empty).
///
/// ```
/// use buckle::stats::kruskal_wallis::{kruskal_wallis, KruskalWallisMethod};
/// let a = [2.9, 3.0, 2.5, 2.6, 3.2];
/// let b = [3.8, 2.7, 4.0, 2.4];
/// let c = [2.8, 3.4, 3.7, 2.2, 2.0];
/// let t = kruskal_wallis(&[&a[..], &b[..], &c[..]]).unwrap();
/// // R's `kruskal.test` example (Hollander & Wolfe 1973, p. 116, mucociliary efficiency):
/// // "Kruskal-Wallis chi-squared = 0.77143, df = 2, p-value = 0.68".
/// assert!((t.statistic - 0.771_428_571).abs() < 1e-6);
/// assert!((t.p_chi_square - 0.680).abs() < 1e-3);
/// assert_eq!(t.method, KruskalWallisMethod::ChiSquare); // 14!/(5!4!5!) = 252 252 assignments
/// ```
pub fn kruskal_wallis(groups: &[&[f64]]) -> Result<KruskalWallis, StatsError> {
    const WHAT: &str = "Kruskal-Wallis test";
    if groups.len() < 2 {
        return Err(StatsError::TooFewValues {
            what: "Kruskal-Wallis test (groups)",
            needed: 2,
            got: groups.len(),
        });
    }
    if let Some(g) = groups.iter().find(|g| g.is_empty()) {
        return Err(StatsError::TooFewValues {
            what: WHAT,
            needed: 1,
            got: g.len(),
        });
    }
    for g in groups {
        ensure_finite(WHAT, g)?;
    }
    let sizes: Vec<usize> = groups.iter().map(|g| g.len()).collect();
    let labels: Vec<usize> = sizes
        .iter()
        .enumerate()
        .flat_map(|(g, &n)| std::iter::repeat_n(g, n))
        .collect();
    let pooled: Vec<f64> = groups.iter().flat_map(|g| g.iter().copied()).collect();
    let (ranks, tie_sum) = midranks(&pooled);
    let n = pooled.len() as f64;
    let df = groups.len() - 1;
    let correction = 1.0 - tie_sum / (n * n * n - n);
    let has_ties = tie_sum > 0.0;
    if correction <= 0.0 {
        // Every value tied: the ranks carry no information (scipy refuses; we report H = 0).
        return Ok(KruskalWallis {
            statistic: 0.0,
            df,
            group_sizes: sizes,
            p_value: 1.0,
            p_chi_square: 1.0,
            method: KruskalWallisMethod::ChiSquare,
            has_ties,
        });
    }
    let s = rank_sum_statistic(&ranks, &labels, &sizes);
    let statistic = ((12.0 / (n * (n + 1.0)) * s - 3.0 * (n + 1.0)) / correction).max(0.0);
    let p_chi_square = gamma_q(df as f64 / 2.0, statistic / 2.0);
    let (p_value, method) = match assignments(&sizes, EXACT_MAX_ASSIGNMENTS) {
        Some(_) => (exact_p(&ranks, &sizes, s), KruskalWallisMethod::Exact),
        None => (p_chi_square, KruskalWallisMethod::ChiSquare),
    };
    Ok(KruskalWallis {
        statistic,
        df,
        group_sizes: sizes,
        p_value,
        p_chi_square,
        method,
        has_ties,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::mann_whitney::mann_whitney_u;

    /// H computed from scratch (midranks of the pooled values, textbook formula).
    fn h_of(groups: &[Vec<f64>]) -> f64 {
        let refs: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
        kruskal_wallis(&refs).unwrap().statistic
    }

    /// Brute force: every one of the N! orderings of the pooled values, cut into groups of the
    /// observed sizes, H recomputed for each; independent of the multiset enumeration and of
    /// the Σ Rᵢ²/nᵢ shortcut.
    fn brute_force_p(groups: &[Vec<f64>]) -> f64 {
        let sizes: Vec<usize> = groups.iter().map(Vec::len).collect();
        let pooled: Vec<f64> = groups.iter().flatten().copied().collect();
        let observed = h_of(groups);
        let mut perm: Vec<usize> = (0..pooled.len()).collect();
        let (mut hits, mut total) = (0u64, 0u64);
        // Heap's algorithm, iterative.
        let n = perm.len();
        let mut c = vec![0usize; n];
        let mut visit = |perm: &[usize]| {
            let mut at = 0;
            let gs: Vec<Vec<f64>> = sizes
                .iter()
                .map(|&k| {
                    let g = perm[at..at + k].iter().map(|&i| pooled[i]).collect();
                    at += k;
                    g
                })
                .collect();
            total += 1;
            if h_of(&gs) >= observed - 1e-9 {
                hits += 1;
            }
        };
        visit(&perm);
        let mut i = 0;
        while i < n {
            if c[i] < i {
                if i % 2 == 0 {
                    perm.swap(0, i);
                } else {
                    perm.swap(c[i], i);
                }
                visit(&perm);
                c[i] += 1;
                i = 0;
            } else {
                c[i] = 0;
                i += 1;
            }
        }
        hits as f64 / total as f64
    }

    #[test]
    fn exact_p_matches_enumeration_of_all_orderings() {
        let cases = [
            vec![vec![4.5], vec![1.5, 2.5], vec![3.5, 5.5, 6.5]],
            vec![vec![1.0, 2.0, 9.0], vec![3.0, 4.0, 5.0], vec![6.0, 7.0]],
            // ties within and across groups
            vec![vec![1.0, 2.0, 2.0], vec![2.0, 3.0, 5.0], vec![5.0, 6.0]],
            vec![vec![1.0], vec![2.0], vec![3.0], vec![4.0, 5.0, 6.0, 7.0]],
        ];
        for groups in &cases {
            let refs: Vec<&[f64]> = groups.iter().map(Vec::as_slice).collect();
            let t = kruskal_wallis(&refs).unwrap();
            assert_eq!(t.method, KruskalWallisMethod::Exact);
            let brute = brute_force_p(groups);
            assert!(
                (t.p_value - brute).abs() < 1e-12,
                "{groups:?}: {} vs {brute}",
                t.p_value
            );
        }
    }

    #[test]
    fn complete_separation_has_the_smallest_exact_p() {
        // Groups {1,2}, {3,4}, {5,6}: only the 3! label orders of the blocks reach this H.
        let t = kruskal_wallis(&[&[1.0, 2.0], &[3.0, 4.0], &[5.0, 6.0]]).unwrap();
        assert!((t.p_value - 6.0 / 90.0).abs() < 1e-15, "{}", t.p_value);
        // H = 12/(6·7)·(9 + 49 + 121)/2 − 21 = 4.571428…
        assert!((t.statistic - 32.0 / 7.0).abs() < 1e-13);
    }

    #[test]
    fn two_groups_give_the_square_of_the_mann_whitney_z() {
        let a = [1.1, 2.4, 2.4, 3.0, 5.2, 6.1, 0.3];
        let b = [2.4, 4.4, 5.5, 6.0, 7.5, 8.0];
        let t = kruskal_wallis(&[&a, &b]).unwrap();
        let u = mann_whitney_u(&a, &b).unwrap().u;
        let (m, n) = (a.len() as f64, b.len() as f64);
        let (_, tie_sum) = midranks(&[&a[..], &b[..]].concat());
        let big = m + n;
        let var = m * n / 12.0 * ((big + 1.0) - tie_sum / (big * (big - 1.0)));
        let z2 = (u - m * n / 2.0).powi(2) / var;
        assert!(
            (t.statistic - z2).abs() < 1e-12 * z2,
            "{} vs {z2}",
            t.statistic
        );
        assert_eq!(t.df, 1);
    }

    #[test]
    fn exact_and_chi_square_agree_roughly_at_the_exact_limit() {
        // (4, 4, 4): 34 650 assignments, exact; χ² is a fair approximation there already.
        let g = [
            [1.0, 5.0, 3.5, 7.0],
            [2.0, 8.0, 9.0, 11.0],
            [4.0, 6.0, 10.0, 12.0],
        ];
        let refs: Vec<&[f64]> = g.iter().map(|x| &x[..]).collect();
        let t = kruskal_wallis(&refs).unwrap();
        assert_eq!(t.method, KruskalWallisMethod::Exact);
        assert!((t.p_value - t.p_chi_square).abs() < 0.03, "{t:?}");
        assert_eq!(assignments(&[4, 4, 4], u64::MAX), Some(34_650));
        assert_eq!(assignments(&[3, 3, 3, 3], u64::MAX), Some(369_600));
        assert_eq!(assignments(&[18, 17, 8], EXACT_MAX_ASSIGNMENTS), None);
    }

    #[test]
    fn bad_input_is_named() {
        assert!(matches!(
            kruskal_wallis(&[&[1.0, 2.0]]),
            Err(StatsError::TooFewValues {
                needed: 2,
                got: 1,
                ..
            })
        ));
        assert!(matches!(
            kruskal_wallis(&[&[1.0], &[]]),
            Err(StatsError::TooFewValues {
                needed: 1,
                got: 0,
                ..
            })
        ));
        assert!(matches!(
            kruskal_wallis(&[&[1.0], &[f64::NAN]]),
            Err(StatsError::NonFinite { .. })
        ));
        let t = kruskal_wallis(&[&[2.0, 2.0], &[2.0]]).unwrap();
        assert_eq!((t.statistic, t.p_value), (0.0, 1.0));
    }
}
