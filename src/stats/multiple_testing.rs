//! Holm's step-down adjustment of p-values for a family of tests (Holm, "A simple sequentially
//! rejective multiple test procedure", *Scand. J. Statist.* 6 (1979) 65–70).
//!
//! With the m p-values sorted, p₍₁₎ ≤ … ≤ p₍ₘ₎, the adjusted values are
//! p̃₍ᵢ₎ = max_{j ≤ i} min(1, (m − j + 1)·p₍ⱼ₎): rejecting every hypothesis with p̃ ≤ α controls
//! the family-wise error rate at α under any dependence between the tests, and is uniformly
//! more powerful than Bonferroni. This is R's `p.adjust(method = "holm")` and statsmodels'
//! `multipletests(method="holm")`, against which the fixture tests check it.

use super::StatsError;

/// Holm-adjusted p-values, in the order of `p`. Ties keep their input order (the adjusted
/// values of tied p-values are equal anyway).
pub fn holm_adjust(p: &[f64]) -> Result<Vec<f64>, StatsError> {
    if let Some(&bad) = p.iter().find(|v| !(0.0..=1.0).contains(*v)) {
        return Err(StatsError::InvalidArgument {
            what: "Holm adjustment",
            reason: format!("p-value {bad} is not in [0, 1]"),
        });
    }
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut adjusted = vec![0.0; m];
    let mut running = 0.0f64;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    Ok(adjusted)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_down_is_monotone_and_capped() {
        // Sorted 0.005, 0.01, 0.03, 0.04 → 4·0.005, 3·0.01, max(0.03, 2·0.03), max(0.06, 0.04).
        let a = holm_adjust(&[0.01, 0.04, 0.03, 0.005]).unwrap();
        let want = [0.03, 0.06, 0.06, 0.02];
        for (x, y) in a.iter().zip(want) {
            assert!((x - y).abs() < 1e-15, "{a:?}");
        }
        assert_eq!(holm_adjust(&[0.6, 0.7]).unwrap(), vec![1.0, 1.0]);
        assert_eq!(holm_adjust(&[0.3]).unwrap(), vec![0.3]);
        assert!(holm_adjust(&[]).unwrap().is_empty());
        assert!(holm_adjust(&[0.1, f64::NAN]).is_err());
        assert!(holm_adjust(&[1.5]).is_err());
    }
}
