//! Weighted logistic regression on aggregated events, for large data sets and the cluster
//! bootstrap: P(y = 1 | x) = sig(xᵀβ) with two regressors.
//!
//! **Sufficient statistics.** The weighted log-likelihood Σᵢ wᵢ[yᵢ log pᵢ + (1 − yᵢ) log(1 − pᵢ)]
//! depends on the events only through, for every distinct regressor row x, the weight of its
//! successes s_x and of its failures f_x. Events with identical x (bit for bit) therefore form
//! one *cell*; this is an exact regrouping of the sums, only the order of the floating-point
//! additions changes. Each cluster (filament) lists its (cell, s, f) *entries*, so a
//! cluster-bootstrap replicate is a vector of cluster multiplicities mₖ and its cell weights are
//! Σₖ mₖ·(s, f)ₖ — no copy of the events, one pass over the entries.
//!
//! **Solver.** Newton–Raphson on ℓ(β) (for the canonical logit link this is Fisher scoring /
//! IRLS, McCullagh & Nelder, *Generalized Linear Models*, 2nd ed., §2.5 and §4.4), with the
//! 2×2 system solved in closed form: full steps while they converge fast (each at least halves
//! the step length, measured in standard errors), step halving on ℓ otherwise. ℓ is concave,
//! so Newton converges quadratically near the optimum: from a warm start (the full-sample
//! MLE, for bootstrap replicates) three passes over the cells reach machine precision, and
//! the likelihood itself (a logarithm per cell) is only computed when a step must be tested.
//! Iteration stops when the Newton decrement λ = √(gᵀH⁻¹g) — the step length in units of the
//! standard errors, affine invariant (Boyd & Vandenberghe, *Convex Optimization*, §9.5.1) —
//! falls below [`NEWTON_DECREMENT_TOL`]; that last step is taken without a further pass
//! ([`covariance`] evaluates the information where it is wanted). IRLS and BFGS
//! (`logistic::fit_irls`, `fit_bfgs`) are the independent checks in the tests.
//!
//! Data whose outcomes are (quasi-)separated have no finite MLE: Newton then runs into
//! `max_iters` or a singular information matrix (an error), or stops where ℓ is flat to
//! rounding with a nearly singular scaled information, flagged `separated` by the same
//! criterion as `logistic::fit_bfgs`.

use super::StatsError;
use std::collections::HashMap;

/// Stop after a Newton step shorter than this many standard errors: the error left is of
/// order λ² ≈ 1e-14 standard errors, i.e. at rounding level relative to β.
pub const NEWTON_DECREMENT_TOL: f64 = 1e-7;

/// Same threshold as `logistic::fit_bfgs`: smallest eigenvalue of the information per unit
/// weight in columns scaled to max |x| = 1.
const SEPARATION_EIGEN_TOL: f64 = 1e-9;

/// Events aggregated into cells of identical regressors, listed per cluster.
#[derive(Debug, Clone, PartialEq)]
pub struct ClusteredCells {
    /// Regressor row of each cell (distinct bit patterns), in order of first appearance.
    x: Vec<[f64; 2]>,
    /// Entries of cluster k are `entry_*[cluster_start[k]..cluster_start[k + 1]]`.
    cluster_start: Vec<usize>,
    entry_cell: Vec<u32>,
    entry_success: Vec<f64>,
    entry_failure: Vec<f64>,
}

/// Success and failure weight of every cell for one (re)sample.
#[derive(Debug, Clone, PartialEq)]
pub struct CellWeights {
    pub success: Vec<f64>,
    pub failure: Vec<f64>,
}

impl ClusteredCells {
    /// Aggregates events given as (cluster, x, outcome, weight), clusters numbered 0..n; every
    /// cluster number below `n_clusters` may be drawn by the bootstrap even without events.
    pub fn new(
        n_clusters: usize,
        events: impl IntoIterator<Item = (usize, [f64; 2], bool, f64)>,
    ) -> Result<Self, StatsError> {
        const WHAT: &str = "aggregated logistic data";
        let mut ev: Vec<(usize, [f64; 2], bool, f64)> = events.into_iter().collect();
        for &(k, x, _, w) in &ev {
            if k >= n_clusters {
                return Err(StatsError::InvalidArgument {
                    what: WHAT,
                    reason: format!("cluster {k} out of range (n = {n_clusters})"),
                });
            }
            super::ensure_finite(WHAT, &x)?;
            if !(w.is_finite() && w > 0.0) {
                return Err(StatsError::InvalidArgument {
                    what: WHAT,
                    reason: format!("weight {w} is not a positive number"),
                });
            }
        }
        if u32::try_from(ev.len()).is_err() {
            return Err(StatsError::InvalidArgument {
                what: WHAT,
                reason: format!("{} events exceed the cell index range", ev.len()),
            });
        }
        // Stable: within a cluster, events keep their input order (the order of the sums).
        ev.sort_by_key(|e| e.0);
        // Cells numbered in order of first appearance, cluster after cluster: a resample's
        // weights are then written nearly sequentially, not scattered over the cell array.
        let mut cell_of: HashMap<(u64, u64), u32> = HashMap::with_capacity(ev.len() / 2);
        let mut x: Vec<[f64; 2]> = Vec::new();
        let mut cluster_start = Vec::with_capacity(n_clusters + 1);
        let (mut entry_cell, mut entry_success, mut entry_failure) = (vec![], vec![], vec![]);
        let mut i = 0;
        for k in 0..n_clusters {
            cluster_start.push(entry_cell.len());
            let first = entry_cell.len();
            while i < ev.len() && ev[i].0 == k {
                let (_, xi, y, w) = ev[i];
                let next = x.len() as u32;
                let cell = *cell_of
                    .entry((xi[0].to_bits(), xi[1].to_bits()))
                    .or_insert(next);
                if cell == next {
                    x.push(xi);
                }
                let at = match entry_cell[first..].iter().position(|&c| c == cell) {
                    Some(j) => first + j,
                    None => {
                        entry_cell.push(cell);
                        entry_success.push(0.0);
                        entry_failure.push(0.0);
                        entry_cell.len() - 1
                    }
                };
                if y {
                    entry_success[at] += w;
                } else {
                    entry_failure[at] += w;
                }
                i += 1;
            }
        }
        cluster_start.push(entry_cell.len());
        Ok(Self {
            x,
            cluster_start,
            entry_cell,
            entry_success,
            entry_failure,
        })
    }

    pub fn n_clusters(&self) -> usize {
        self.cluster_start.len() - 1
    }

    pub fn n_cells(&self) -> usize {
        self.x.len()
    }

    /// Regressor rows of the cells.
    pub fn x(&self) -> &[[f64; 2]] {
        &self.x
    }

    /// Cell weights of the resample with cluster multiplicities `multiplicity` (one per
    /// cluster; all ones for the original sample).
    pub fn weights(&self, multiplicity: &[u32]) -> CellWeights {
        let mut w = CellWeights {
            success: vec![0.0; self.x.len()],
            failure: vec![0.0; self.x.len()],
        };
        for (k, &m) in multiplicity.iter().enumerate().take(self.n_clusters()) {
            if m == 0 {
                continue;
            }
            let m = f64::from(m);
            for j in self.cluster_start[k]..self.cluster_start[k + 1] {
                let c = self.entry_cell[j] as usize;
                w.success[c] += m * self.entry_success[j];
                w.failure[c] += m * self.entry_failure[j];
            }
        }
        w
    }
}

/// A Newton fit on cells.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellFit {
    pub beta: [f64; 2],
    /// Newton iterations (each one pass over the cells, plus halvings).
    pub iterations: u64,
    /// The scaled information is nearly singular (see the module doc): `beta` is finite but the
    /// outcomes are (quasi-)separated along some direction.
    pub separated: bool,
}

/// Gradient of ℓ and the information Σ n·p(1 − p)·x xᵀ at β, and ℓ itself when asked for
/// (the logarithms are a third of the cost of a pass and only the step test needs them).
fn evaluate(
    x: &[[f64; 2]],
    w: &CellWeights,
    beta: [f64; 2],
    with_ll: bool,
) -> (Option<f64>, [f64; 2], [f64; 3]) {
    let mut ll = 0.0;
    let mut g = [0.0; 2];
    let mut h = [0.0; 3]; // (0,0), (0,1), (1,1)
    for ((xi, &s), &f) in x.iter().zip(&w.success).zip(&w.failure) {
        let n = s + f;
        if n == 0.0 {
            continue;
        }
        let eta = xi[0] * beta[0] + xi[1] * beta[1];
        // One exponential for p, log p and log(1 − p), stable for large |η|.
        let e = (-eta.abs()).exp();
        let p = if eta >= 0.0 {
            1.0 / (1.0 + e)
        } else {
            e / (1.0 + e)
        };
        if with_ll {
            let l1p = e.ln_1p();
            let (log_p, log_q) = if eta >= 0.0 {
                (-l1p, -eta - l1p)
            } else {
                (eta - l1p, -l1p)
            };
            ll += s * log_p + f * log_q;
        }
        let r = s - n * p;
        g[0] += r * xi[0];
        g[1] += r * xi[1];
        let v = n * p * (1.0 - p);
        h[0] += v * xi[0] * xi[0];
        h[1] += v * xi[0] * xi[1];
        h[2] += v * xi[1] * xi[1];
    }
    (with_ll.then_some(ll), g, h)
}

/// The weighted log-likelihood ℓ(β) of the cells.
pub fn log_likelihood(x: &[[f64; 2]], w: &CellWeights, beta: [f64; 2]) -> f64 {
    evaluate(x, w, beta, true).0.unwrap_or(f64::NAN)
}

/// Newton decrement (standard errors) below which a full step is tried without a likelihood
/// test; it is kept when it at least halves the decrement.
const PURE_NEWTON_DECREMENT: f64 = 4.0;

/// Inverse information at β: the covariance of the MLE (one pass).
pub fn covariance(x: &[[f64; 2]], w: &CellWeights, beta: [f64; 2]) -> Option<[[f64; 2]; 2]> {
    inverse(evaluate(x, w, beta, false).2)
}

/// √(gᵀH⁻¹g) and the Newton step H⁻¹g, or `None` for a singular H.
fn newton_step(g: [f64; 2], h: [f64; 3]) -> Option<(f64, [f64; 2])> {
    let c = inverse(h)?;
    let step = [
        c[0][0] * g[0] + c[0][1] * g[1],
        c[1][0] * g[0] + c[1][1] * g[1],
    ];
    Some(((g[0] * step[0] + g[1] * step[1]).max(0.0).sqrt(), step))
}

/// H⁻¹ for symmetric positive definite H = [[a, b], [b, c]], or `None` if not.
fn inverse(h: [f64; 3]) -> Option<[[f64; 2]; 2]> {
    let [a, b, c] = h;
    let det = a * c - b * b;
    // Relative test: a determinant lost to cancellation is singular, not small.
    if !(a > 0.0 && c > 0.0 && det > 1e-14 * a * c && det.is_finite()) {
        return None;
    }
    Some([[c / det, -b / det], [-b / det, a / det]])
}

/// Maximum-likelihood β for the cell weights `w` (see the module doc), started at `start`.
///
/// ```
/// use buckle::stats::logistic_cells::{ClusteredCells, fit_newton};
/// // Two lengths, each event its own cluster: 1 of 4 buckle at x = 0, 3 of 4 at x = 1.
/// let events = (0..8).map(|i| (i, [1.0, f64::from(u8::from(i >= 4))], i == 0 || i >= 5, 1.0));
/// let cells = ClusteredCells::new(8, events).unwrap();
/// assert_eq!(cells.n_cells(), 2);
/// let fit = fit_newton(cells.x(), &cells.weights(&[1; 8]), [0.0, 0.0], 50).unwrap();
/// // Saturated model: logit(1/4) and logit(3/4) − logit(1/4) = 2 ln 3.
/// assert!((fit.beta[0] + 3f64.ln()).abs() < 1e-13);
/// assert!((fit.beta[1] - 2.0 * 3f64.ln()).abs() < 1e-13);
/// assert!(!fit.separated);
/// ```
pub fn fit_newton(
    x: &[[f64; 2]],
    w: &CellWeights,
    start: [f64; 2],
    max_iters: u64,
) -> Result<CellFit, StatsError> {
    const WHAT: &str = "logistic regression (Newton)";
    if w.success.len() != x.len() || w.failure.len() != x.len() {
        return Err(StatsError::LengthMismatch {
            what: WHAT,
            a: x.len(),
            b: w.success.len().min(w.failure.len()),
        });
    }
    let (total_s, total_f): (f64, f64) = (w.success.iter().sum(), w.failure.iter().sum());
    if !(total_s > 0.0 && total_f > 0.0) {
        return Err(StatsError::InvalidArgument {
            what: WHAT,
            reason: "all outcomes are equal".into(),
        });
    }
    let point = |b: [f64; 2], with_ll: bool| {
        let (ll, g, h) = evaluate(x, w, b, with_ll);
        (b, ll, g, h)
    };
    let (mut beta, mut ll, mut g, mut h) = point(start, false);
    for iter in 1..=max_iters {
        let (decrement, step) = newton_step(g, h).ok_or(StatsError::SingularInformation)?;
        let along = |t: f64| [beta[0] + t * step[0], beta[1] + t * step[1]];
        if decrement < NEWTON_DECREMENT_TOL {
            // The last step, below 1e-7 standard errors: taken, not evaluated.
            return Ok(CellFit {
                beta: along(1.0),
                iterations: iter,
                separated: nearly_singular(x, w, h, total_s + total_f),
            });
        }
        // Near the optimum ℓ is quadratic to high accuracy and changes by λ²/2, below the
        // rounding of a sum over millions of cells: a full step is kept without a likelihood
        // test when it at least halves the decrement (the pure-Newton phase of a damped Newton
        // method, Boyd & Vandenberghe §9.5.3). Otherwise step halving keeps ℓ non-decreasing
        // (McCullagh & Nelder §2.5), with a relative slack for rounding.
        let mut next = None;
        if decrement < PURE_NEWTON_DECREMENT {
            let candidate = point(along(1.0), false);
            if newton_step(candidate.2, candidate.3).is_some_and(|(d, _)| d <= 0.5 * decrement) {
                next = Some(candidate);
            }
        }
        let next = match next {
            Some(n) => n,
            None => {
                let ll_here = match ll {
                    Some(v) => v,
                    None => log_likelihood(x, w, beta),
                };
                let mut t = 1.0;
                let mut candidate = point(along(t), true);
                for _ in 0..30 {
                    if candidate
                        .1
                        .is_some_and(|l| l >= ll_here - 1e-14 * ll_here.abs())
                    {
                        break;
                    }
                    t *= 0.5;
                    candidate = point(along(t), true);
                }
                candidate
            }
        };
        if next.0.iter().any(|v| !v.is_finite()) || next.1.is_some_and(|l| !l.is_finite()) {
            return Err(StatsError::Optimizer(
                "Newton produced a non-finite parameter".into(),
            ));
        }
        (beta, ll, g, h) = next;
    }
    let gradient_norm = (g[0] * g[0] + g[1] * g[1]).sqrt() / (total_s + total_f);
    Err(StatsError::NotConverged {
        solver: "Newton",
        iterations: max_iters,
        gradient_norm,
    })
}

/// The separation criterion of `logistic::fit_bfgs`: smallest eigenvalue of the information
/// per unit weight, in columns scaled to max |x| = 1 over the cells in use.
fn nearly_singular(x: &[[f64; 2]], w: &CellWeights, h: [f64; 3], total_weight: f64) -> bool {
    let mut scale = [0.0f64; 2];
    for ((xi, s), f) in x.iter().zip(&w.success).zip(&w.failure) {
        if s + f > 0.0 {
            scale[0] = scale[0].max(xi[0].abs());
            scale[1] = scale[1].max(xi[1].abs());
        }
    }
    let scale = scale.map(|s| if s > 0.0 { s } else { 1.0 });
    let a = h[0] / (scale[0] * scale[0] * total_weight);
    let b = h[1] / (scale[0] * scale[1] * total_weight);
    let c = h[2] / (scale[1] * scale[1] * total_weight);
    // Smaller eigenvalue of [[a, b], [b, c]].
    let min_eig = 0.5 * (a + c) - (0.25 * (a - c) * (a - c) + b * b).sqrt();
    min_eig.is_nan() || min_eig <= SEPARATION_EIGEN_TOL
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::logistic::{LogisticData, LogisticOptions, fit_bfgs, fit_irls};

    /// Overlapping data with repeated regressor rows and unequal weights, clusters of 1–3
    /// events (the shape of the buckling data: one length per filament, 1/N weights).
    fn events() -> Vec<(usize, [f64; 2], bool, f64)> {
        let mut ev = Vec::new();
        for k in 0..70 {
            let x = 50.0 + 4.0 * (k % 40) as f64;
            let n = 1 + k % 3;
            for j in 0..n {
                let y = ((k * 37 + j * 11) % 60) as f64 + 10.0 < (k % 40) as f64 * 1.2 + 15.0;
                ev.push((k, [1.0, x], y, 1.0 / n as f64));
            }
        }
        ev
    }

    fn as_logistic_data(ev: &[(usize, [f64; 2], bool, f64)]) -> LogisticData {
        LogisticData {
            rows: ev.iter().map(|e| e.1.to_vec()).collect(),
            outcome: ev.iter().map(|e| e.2).collect(),
            weight: ev.iter().map(|e| e.3).collect(),
        }
    }

    #[test]
    fn newton_on_cells_matches_irls_and_bfgs_on_events() {
        let ev = events();
        let cells = ClusteredCells::new(70, ev.iter().copied()).unwrap();
        assert_eq!(cells.n_cells(), 40); // 40 distinct lengths
        let fit = fit_newton(cells.x(), &cells.weights(&[1; 70]), [0.0, 0.0], 100).unwrap();
        let data = as_logistic_data(&ev);
        // IRLS iterates to 1e-14 steps on the events: the same optimum to rounding.
        let irls = fit_irls(&data, 100).unwrap();
        for k in 0..2 {
            assert!((fit.beta[k] - irls.beta[k]).abs() <= 1e-12 * irls.beta[k].abs());
        }
        let c = irls.covariance.unwrap();
        let cov = covariance(cells.x(), &cells.weights(&[1; 70]), fit.beta).unwrap();
        assert!((cov[1][1] - c[1][1]).abs() <= 1e-10 * c[1][1]);
        let ll = log_likelihood(cells.x(), &cells.weights(&[1; 70]), fit.beta);
        assert!((ll - data.log_likelihood(&irls.beta)).abs() < 1e-12 * 70.0);
        // BFGS stops at a gradient of 1e-11: agreement to its tolerance.
        let bfgs = fit_bfgs(&data, None, LogisticOptions::default()).unwrap();
        for k in 0..2 {
            assert!((fit.beta[k] - bfgs.beta[k]).abs() <= 1e-8 * bfgs.beta[k].abs());
        }
        assert!(!fit.separated && fit.iterations < 20);
        // Warm start at the optimum: converged after one confirming pass.
        let warm = fit_newton(cells.x(), &cells.weights(&[1; 70]), fit.beta, 100).unwrap();
        assert_eq!(warm.iterations, 1);
    }

    #[test]
    fn multiplicities_weight_clusters_like_copies() {
        let ev = events();
        let cells = ClusteredCells::new(70, ev.iter().copied()).unwrap();
        // Cluster k drawn k % 4 times, as if its events were copied that often.
        let m: Vec<u32> = (0..70).map(|k| (k % 4) as u32).collect();
        let copied: Vec<(usize, [f64; 2], bool, f64)> = ev
            .iter()
            .flat_map(|e| std::iter::repeat_n(*e, m[e.0] as usize))
            .collect();
        let a = fit_newton(cells.x(), &cells.weights(&m), [0.0, 0.0], 100).unwrap();
        let b = fit_irls(&as_logistic_data(&copied), 100).unwrap();
        for k in 0..2 {
            assert!((a.beta[k] - b.beta[k]).abs() <= 1e-12 * b.beta[k].abs());
        }
        let w = cells.weights(&m);
        let total: f64 = w.success.iter().chain(&w.failure).sum();
        let want: f64 = copied.iter().map(|e| e.3).sum();
        assert!((total - want).abs() < 1e-12);
    }

    #[test]
    fn separated_outcomes_are_an_error_not_a_loop() {
        let ev: Vec<_> = (0..10).map(|i| (i, [1.0, i as f64], i >= 5, 1.0)).collect();
        let cells = ClusteredCells::new(10, ev).unwrap();
        let r = fit_newton(cells.x(), &cells.weights(&[1; 10]), [0.0, 0.0], 100);
        // Either the iterates run off (no finite MLE) or they stop where ℓ is flat to rounding
        // with a saturated, nearly singular information: both say "separated".
        assert!(
            matches!(
                r,
                Err(StatsError::NotConverged { .. }) | Err(StatsError::SingularInformation)
            ) || r.as_ref().is_ok_and(|f| f.separated),
            "{r:?}"
        );
        let one_sided = cells.weights(&[1, 1, 1, 1, 1, 0, 0, 0, 0, 0]);
        assert!(matches!(
            fit_newton(cells.x(), &one_sided, [0.0, 0.0], 100),
            Err(StatsError::InvalidArgument { .. })
        ));
    }

    #[test]
    fn bad_events_are_refused() {
        assert!(ClusteredCells::new(1, [(1, [1.0, 2.0], true, 1.0)]).is_err());
        assert!(ClusteredCells::new(1, [(0, [1.0, f64::NAN], true, 1.0)]).is_err());
        assert!(ClusteredCells::new(1, [(0, [1.0, 2.0], true, 0.0)]).is_err());
    }
}
