//! Welch's unequal-variance two-sample t test (Welch 1947), two-sided, with
//! Welch–Satterthwaite degrees of freedom. Used as the second method beside the
//! Mann–Whitney test for the species comparison.

use super::{StatsError, quantile, special::student_t_two_sided};

/// Result of Welch's t test.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WelchT {
    pub t: f64,
    pub df: f64,
    pub p_value: f64,
}

/// Two-sided Welch t test of mean(a) = mean(b); each sample needs two values and the two
/// variances must not both vanish.
pub fn welch_t_test(a: &[f64], b: &[f64]) -> Result<WelchT, StatsError> {
    const WHAT: &str = "Welch t test";
    let (ma, mb) = (quantile::mean(WHAT, a)?, quantile::mean(WHAT, b)?);
    let va = quantile::sample_sd(WHAT, a)?.powi(2) / a.len() as f64;
    let vb = quantile::sample_sd(WHAT, b)?.powi(2) / b.len() as f64;
    if va + vb == 0.0 {
        return Err(StatsError::InvalidArgument {
            what: WHAT,
            reason: "both samples have zero variance".into(),
        });
    }
    let t = (ma - mb) / (va + vb).sqrt();
    let df = (va + vb).powi(2) / (va * va / (a.len() - 1) as f64 + vb * vb / (b.len() - 1) as f64);
    Ok(WelchT {
        t,
        df,
        p_value: student_t_two_sided(t, df),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_sizes_and_variances_reduce_to_student_t() {
        // With n_a = n_b and s_a = s_b, Welch's df = 2n − 2 and t equals the pooled t.
        let a = [1.0, 2.0, 3.0, 4.0];
        let b = [3.0, 4.0, 5.0, 6.0];
        let w = welch_t_test(&a, &b).unwrap();
        assert!((w.df - 6.0).abs() < 1e-12);
        // pooled: s² = 5/3, t = −2/√(5/3·(1/4+1/4)).
        let t = -2.0 / (5.0_f64 / 3.0 * 0.5).sqrt();
        assert!((w.t - t).abs() < 1e-12);
        assert!((w.p_value - student_t_two_sided(t, 6.0)).abs() < 1e-15);
        assert!(w.p_value > 0.05 && w.p_value < 0.1);
    }

    #[test]
    fn zero_variance_is_an_error() {
        assert!(welch_t_test(&[1.0, 1.0], &[1.0, 1.0]).is_err());
        assert!(welch_t_test(&[1.0], &[1.0, 2.0]).is_err());
    }
}
