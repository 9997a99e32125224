//! Ordinary least-squares straight line y = a + b·x with standard errors, and the pooled
//! within-group slope (one slope, one intercept per group).
//!
//! Closed-form normal equations on centred data (numerically stable for the few-hundred-point
//! ramps here); standard errors from the residual variance with n − 2 degrees of freedom
//! (e.g. Draper & Smith, *Applied Regression Analysis*, §1.4). The test checks against
//! nalgebra's QR least squares and a hand calculation.

use super::{StatsError, ensure_finite};

/// A fitted straight line.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LineFit {
    pub slope: f64,
    pub slope_se: f64,
    pub intercept: f64,
    pub intercept_se: f64,
    /// Residual standard deviation √(RSS/(n − 2)).
    pub residual_sd: f64,
    pub n: usize,
}

impl LineFit {
    /// The fitted value a + b·x.
    pub fn predict(&self, x: f64) -> f64 {
        self.intercept + self.slope * x
    }
}

/// OLS fit of y on x with intercept; needs n ≥ 3 so that the slope has a standard error.
pub fn fit_line(what: &'static str, x: &[f64], y: &[f64]) -> Result<LineFit, StatsError> {
    if x.len() != y.len() {
        return Err(StatsError::LengthMismatch {
            what,
            a: x.len(),
            b: y.len(),
        });
    }
    let n = x.len();
    if n < 3 {
        return Err(StatsError::TooFewValues {
            what,
            needed: 3,
            got: n,
        });
    }
    ensure_finite(what, x)?;
    ensure_finite(what, y)?;
    let nf = n as f64;
    let mx = x.iter().sum::<f64>() / nf;
    let my = y.iter().sum::<f64>() / nf;
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for (xi, yi) in x.iter().zip(y) {
        sxx += (xi - mx) * (xi - mx);
        sxy += (xi - mx) * (yi - my);
    }
    if sxx == 0.0 || x.iter().all(|v| *v == x[0]) {
        return Err(StatsError::DegenerateRegressor { what, value: mx });
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let rss: f64 = x
        .iter()
        .zip(y)
        .map(|(xi, yi)| (yi - intercept - slope * xi).powi(2))
        .sum();
    let s2 = rss / (nf - 2.0);
    Ok(LineFit {
        slope,
        slope_se: (s2 / sxx).sqrt(),
        intercept,
        intercept_se: (s2 * (1.0 / nf + mx * mx / sxx)).sqrt(),
        residual_sd: s2.sqrt(),
        n,
    })
}

/// A slope shared by several groups, each with its own intercept (fixed-effects / analysis of
/// covariance slope): b = Σ_g Σ (x − x̄_g)(y − ȳ_g) / Σ_g Σ (x − x̄_g)².
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PooledSlope {
    pub slope: f64,
    pub slope_se: f64,
    pub n: usize,
    pub groups: usize,
}

/// Pooled within-group slope; `groups` are (x, y) pairs of equal-length slices.
pub fn pooled_slope(
    what: &'static str,
    groups: &[(&[f64], &[f64])],
) -> Result<PooledSlope, StatsError> {
    let (mut sxx, mut sxy, mut n) = (0.0, 0.0, 0usize);
    let mut parts = Vec::with_capacity(groups.len());
    for (x, y) in groups {
        if x.len() != y.len() {
            return Err(StatsError::LengthMismatch {
                what,
                a: x.len(),
                b: y.len(),
            });
        }
        if x.is_empty() {
            continue;
        }
        ensure_finite(what, x)?;
        ensure_finite(what, y)?;
        let m = x.len() as f64;
        let mx = x.iter().sum::<f64>() / m;
        let my = y.iter().sum::<f64>() / m;
        for (xi, yi) in x.iter().zip(y.iter()) {
            sxx += (xi - mx) * (xi - mx);
            sxy += (xi - mx) * (yi - my);
        }
        n += x.len();
        parts.push((mx, my));
    }
    let dof = n as f64 - parts.len() as f64 - 1.0;
    if dof < 1.0 {
        return Err(StatsError::TooFewValues {
            what,
            needed: parts.len() + 2,
            got: n,
        });
    }
    if sxx == 0.0 {
        return Err(StatsError::DegenerateRegressor {
            what,
            value: parts[0].0,
        });
    }
    let slope = sxy / sxx;
    let mut rss = 0.0;
    for ((x, y), (mx, my)) in groups.iter().filter(|(x, _)| !x.is_empty()).zip(&parts) {
        for (xi, yi) in x.iter().zip(y.iter()) {
            rss += (yi - my - slope * (xi - mx)).powi(2);
        }
    }
    Ok(PooledSlope {
        slope,
        slope_se: (rss / dof / sxx).sqrt(),
        n,
        groups: parts.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn hand_example() {
        // x̄ = 1.5, ȳ = 2.75, Sxx = 5, Sxy = 5.5 → b = 1.1, a = 1.1, RSS = 2.7,
        // SE(b) = √(1.35/5).
        let f = fit_line("t", &[0.0, 1.0, 2.0, 3.0], &[1.0, 3.0, 2.0, 5.0]).unwrap();
        assert!((f.slope - 1.1).abs() < 1e-14);
        assert!((f.intercept - 1.1).abs() < 1e-14);
        assert!((f.slope_se - (1.35_f64 / 5.0).sqrt()).abs() < 1e-14);
    }

    #[test]
    fn matches_nalgebra_qr_least_squares() {
        let x: Vec<f64> = (0..25).map(|i| 0.37 * i as f64 + 1.0).collect();
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, x)| 3.0 - 2.5 * x + ((i * 7919) % 13) as f64 * 0.1)
            .collect();
        let f = fit_line("t", &x, &y).unwrap();
        let a = DMatrix::from_fn(x.len(), 2, |r, c| if c == 0 { 1.0 } else { x[r] });
        let b = DVector::from_vec(y.clone());
        let qr = a.clone().qr();
        let coef = qr
            .r()
            .solve_upper_triangular(&(qr.q().transpose() * &b))
            .unwrap();
        assert!((coef[0] - f.intercept).abs() < 1e-10 && (coef[1] - f.slope).abs() < 1e-12);
        // Cov = s² (AᵀA)⁻¹ → SE(slope) from the (1,1) element.
        let s2 = (&b - &a * &coef).norm_squared() / (x.len() as f64 - 2.0);
        let inv = (a.transpose() * &a).try_inverse().unwrap();
        assert!(((s2 * inv[(1, 1)]).sqrt() - f.slope_se).abs() < 1e-12);
        assert!(((s2 * inv[(0, 0)]).sqrt() - f.intercept_se).abs() < 1e-12);
    }

    #[test]
    fn pooled_slope_ignores_group_offsets() {
        let x1 = [0.0, 1.0, 2.0, 3.0];
        let y1: Vec<f64> = x1.iter().map(|x| 2.0 * x + 10.0).collect();
        let x2 = [5.0, 6.0, 7.0];
        let y2: Vec<f64> = x2.iter().map(|x| 2.0 * x - 40.0).collect();
        let p = pooled_slope("t", &[(&x1, &y1), (&x2, &y2)]).unwrap();
        assert!((p.slope - 2.0).abs() < 1e-14 && p.slope_se < 1e-12 && p.groups == 2);
    }

    #[test]
    fn degenerate_inputs_are_errors() {
        assert!(fit_line("t", &[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]).is_err());
        assert!(fit_line("t", &[1.0, 2.0], &[1.0, 2.0]).is_err());
        assert!(fit_line("t", &[1.0, 2.0, f64::NAN], &[1.0, 2.0, 3.0]).is_err());
    }
}
