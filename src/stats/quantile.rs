//! Sample quantiles, mean and standard deviation, and the logistic distribution's quantile
//! function.
//!
//! Sample quantiles use Hyndman & Fan (1996) definition 7 (linear interpolation between order
//! statistics, the default of R and NumPy), so box-plot numbers match what those tools give.

use super::{StatsError, ensure_finite};

/// Sorted copy of finite values (error on NaN/∞ or empty input).
pub fn sorted(what: &'static str, values: &[f64]) -> Result<Vec<f64>, StatsError> {
    if values.is_empty() {
        return Err(StatsError::TooFewValues {
            what,
            needed: 1,
            got: 0,
        });
    }
    ensure_finite(what, values)?;
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    Ok(v)
}

/// Quantile `q ∈ [0, 1]` of already sorted values (Hyndman–Fan type 7).
pub fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 1 {
        return sorted[0];
    }
    let h = (n - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Quantile `q ∈ [0, 1]` of unsorted values.
pub fn quantile(what: &'static str, values: &[f64], q: f64) -> Result<f64, StatsError> {
    Ok(quantile_sorted(&sorted(what, values)?, q))
}

/// Median, first and third quartile (type 7).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Quartiles {
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
}

/// Quartiles of unsorted values.
pub fn quartiles(what: &'static str, values: &[f64]) -> Result<Quartiles, StatsError> {
    let s = sorted(what, values)?;
    Ok(Quartiles {
        q1: quantile_sorted(&s, 0.25),
        median: quantile_sorted(&s, 0.5),
        q3: quantile_sorted(&s, 0.75),
    })
}

/// Median of unsorted values.
pub fn median(what: &'static str, values: &[f64]) -> Result<f64, StatsError> {
    quantile(what, values, 0.5)
}

/// Arithmetic mean.
pub fn mean(what: &'static str, values: &[f64]) -> Result<f64, StatsError> {
    if values.is_empty() {
        return Err(StatsError::TooFewValues {
            what,
            needed: 1,
            got: 0,
        });
    }
    ensure_finite(what, values)?;
    Ok(values.iter().sum::<f64>() / values.len() as f64)
}

/// Sample standard deviation (n − 1 denominator); needs two values.
pub fn sample_sd(what: &'static str, values: &[f64]) -> Result<f64, StatsError> {
    if values.len() < 2 {
        return Err(StatsError::TooFewValues {
            what,
            needed: 2,
            got: values.len(),
        });
    }
    let m = mean(what, values)?;
    let ss: f64 = values.iter().map(|v| (v - m).powi(2)).sum();
    Ok((ss / (values.len() - 1) as f64).sqrt())
}

/// Quantile of the logistic distribution with location `loc` and scale `scale`:
/// `loc + scale·ln(q/(1−q))` (the inverse of `sig((x − loc)/scale)`).
pub fn logistic_quantile(loc: f64, scale: f64, q: f64) -> f64 {
    loc + scale * (q / (1.0 - q)).ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type7_quantiles_match_numpy_defaults() {
        // numpy.percentile([1,2,3,4], [25,50,75]) = [1.75, 2.5, 3.25] (linear method).
        let q = quartiles("t", &[4.0, 1.0, 3.0, 2.0]).unwrap();
        assert_eq!((q.q1, q.median, q.q3), (1.75, 2.5, 3.25));
        assert_eq!(median("t", &[5.0, 1.0, 3.0]).unwrap(), 3.0);
        assert_eq!(quantile("t", &[7.0], 0.9).unwrap(), 7.0);
        assert!(median("t", &[]).is_err());
        assert!(median("t", &[1.0, f64::NAN]).is_err());
    }

    #[test]
    fn sd_and_logistic_quantile_closed_forms() {
        // sd of 2,4,4,4,5,5,7,9 with n−1 denominator = sqrt(32/7).
        let sd = sample_sd("t", &[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert!((sd - (32.0_f64 / 7.0).sqrt()).abs() < 1e-14);
        // Logistic quartiles are loc ± scale·ln 3; inverting the sigmoid gives q back.
        let x = logistic_quantile(161.0, 35.0, 0.75);
        assert!((x - (161.0 + 35.0 * 3.0_f64.ln())).abs() < 1e-12);
        let p = 1.0 / (1.0 + (-(x - 161.0) / 35.0).exp());
        assert!((p - 0.75).abs() < 1e-14);
    }
}
