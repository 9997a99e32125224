//! The minimiser: argmin's Nelder–Mead simplex (Nelder & Mead 1965; argmin `solver::neldermead`).
//!
//! Why Nelder–Mead: the objective is built from profiles interpolated *linearly* in s, t and
//! ln Γ, so it is continuous but has kinks on every snapshot and library line — gradients jump
//! and quasi-Newton line searches stall there. After variable projection (rotation and
//! translation solved in closed form, `procrustes`) only 2 (per frame) or 3 (global) parameters
//! remain, where a simplex method is cheap and robust. One restart from the optimum with a
//! fresh simplex guards against the known premature collapse of the simplex.

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;

struct Objective<F>(F);

impl<F: Fn(&[f64]) -> f64> CostFunction for Objective<F> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, p: &Self::Param) -> Result<f64, Error> {
        Ok((self.0)(p))
    }
}

/// Minimises `f` from `x0` with initial simplex steps `steps`; returns (x*, f(x*)).
/// Deterministic: no randomness inside argmin's Nelder–Mead.
pub(crate) fn nelder_mead<F: Fn(&[f64]) -> f64>(
    f: F,
    x0: &[f64],
    steps: &[f64],
    max_iters: u64,
) -> Result<(Vec<f64>, f64), String> {
    let mut x = x0.to_vec();
    let mut best = f(&x);
    if !best.is_finite() {
        return Err(format!("objective not finite at the start {x0:?}"));
    }
    for _round in 0..2 {
        let mut simplex = vec![x.clone()];
        for (i, h) in steps.iter().enumerate() {
            let mut v = x.clone();
            v[i] += h;
            simplex.push(v);
        }
        // Stop when the simplex costs agree to 1e-9 of the cost level: near a quadratic minimum that
        // puts the parameters within ~3e-5 (relative) of it, far below the bootstrap spread.
        let tol = 1e-9 * best.abs().max(1e-300);
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(tol)
            .map_err(|e| e.to_string())?;
        let res = Executor::new(Objective(&f), solver)
            .configure(|s| s.max_iters(max_iters))
            .timer(false)
            .run()
            .map_err(|e| e.to_string())?;
        let state = res.state();
        let cost = state.get_best_cost();
        match state.get_best_param() {
            Some(p) if cost.is_finite() && cost <= best => {
                x = p.clone();
                best = cost;
            }
            _ => {}
        }
    }
    Ok((x, best))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock in 2D (minimum 0 at (1,1)) and a kinked |x|+|y−2| (minimum at (0,2)).
    #[test]
    fn finds_known_minima() {
        let (x, f) = nelder_mead(
            |p| (1.0 - p[0]).powi(2) + 100.0 * (p[1] - p[0] * p[0]).powi(2),
            &[-1.2, 1.0],
            &[0.5, 0.5],
            2000,
        )
        .unwrap();
        assert!(
            (x[0] - 1.0).abs() < 1e-4 && (x[1] - 1.0).abs() < 1e-4 && f < 1e-8,
            "{x:?}"
        );
        let (x, _) = nelder_mead(
            |p| p[0].abs() + (p[1] - 2.0).abs(),
            &[1.0, 1.0],
            &[0.3, 0.3],
            500,
        )
        .unwrap();
        assert!(x[0].abs() < 1e-5 && (x[1] - 2.0).abs() < 1e-5, "{x:?}");
        assert!(nelder_mead(|_| f64::NAN, &[0.0], &[1.0], 10).is_err());
    }
}
