//! Midranks of a pooled sample and the tie term Σ(t³ − t) shared by the rank tests
//! (Mann–Whitney U, Kruskal–Wallis H).
//!
//! Tied values get the mean of the ranks they occupy ("midranks"); the tie term enters the
//! variance of the rank statistics: Var U = mn/12·[(N + 1) − Σ(t³ − t)/(N(N − 1))] and the
//! Kruskal–Wallis divisor C = 1 − Σ(t³ − t)/(N³ − N) (Kruskal & Wallis 1952, Eq. 1.2 and §3.2;
//! Hollander & Wolfe, *Nonparametric Statistical Methods*, §4.1 and §6.1).

/// Midranks (1-based) of `pooled`, in input order, and Σ(t³ − t) over the tie groups.
pub fn midranks(pooled: &[f64]) -> (Vec<f64>, f64) {
    let mut order: Vec<usize> = (0..pooled.len()).collect();
    order.sort_by(|&i, &j| pooled[i].total_cmp(&pooled[j]));
    let mut ranks = vec![0.0; pooled.len()];
    let mut tie_sum = 0.0;
    let mut k = 0;
    while k < order.len() {
        let mut l = k;
        while l + 1 < order.len() && pooled[order[l + 1]] == pooled[order[k]] {
            l += 1;
        }
        let r = (k + l) as f64 / 2.0 + 1.0;
        for &idx in &order[k..=l] {
            ranks[idx] = r;
        }
        let t = (l - k + 1) as f64;
        tie_sum += t * t * t - t;
        k = l + 1;
    }
    (ranks, tie_sum)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_share_the_mean_rank_and_count_in_the_tie_term() {
        let (r, t) = midranks(&[3.0, 1.0, 3.0, 2.0, 3.0]);
        assert_eq!(r, vec![4.0, 1.0, 4.0, 2.0, 4.0]);
        assert_eq!(t, 27.0 - 3.0);
        let (r, t) = midranks(&[0.5, -1.0]);
        assert_eq!((r, t), (vec![2.0, 1.0], 0.0));
    }
}
