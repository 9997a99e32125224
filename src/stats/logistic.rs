//! Weighted logistic regression with a linear predictor, P(y = 1 | x) = sig(xᵀβ).
//!
//! The weighted log-likelihood ℓ(β) = Σ wᵢ [yᵢ log sig(ηᵢ) + (1 − yᵢ) log(1 − sig(ηᵢ))],
//! ηᵢ = xᵢᵀβ, is concave in β, so the linear-logit form is the parametrisation to optimise in:
//! every local optimum is the global one, and the paper's (L_c, ΔL_c) or (η, ΔL_c) follow by an
//! invertible map (the MLE is invariant under reparametrisation).
//!
//! * [`fit_bfgs`] — primary solver: argmin's BFGS with the Moré–Thuente line search
//!   (Nocedal & Wright, *Numerical Optimization*, 2nd ed., Alg. 6.1 and §3.5). BFGS needs only the
//!   gradient, converges superlinearly on this smooth concave problem, and the strong-Wolfe line
//!   search keeps every step a sufficient ascent step even far from the optimum. Columns are
//!   scaled to max |x| = 1 internally so the identity is a sensible initial inverse Hessian.
//! * [`fit_irls`] — independent check: iteratively reweighted least squares (Fisher scoring,
//!   McCullagh & Nelder, *Generalized Linear Models*, 2nd ed., §2.5), solved with nalgebra's
//!   Cholesky factorisation in the original (unscaled) coordinates, with step halving.
//!
//! Standard errors come from the inverse of the observed information
//! I(β) = Σ wᵢ pᵢ(1 − pᵢ) xᵢxᵢᵀ (for the canonical logit link observed and expected information
//! coincide). With weights 1/Nᵢ this treats Σw (the number of individuals) as the sample size.

use super::StatsError;
use argmin::core::{CostFunction, Error as ArgminError, Executor, Gradient, State};
use argmin::solver::{linesearch::MoreThuenteLineSearch, quasinewton::BFGS};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Logistic function 1/(1 + e^{−x}), evaluated without overflow.
pub fn sigmoid(x: f64) -> f64 {
    if x >= 0.0 {
        1.0 / (1.0 + (-x).exp())
    } else {
        let e = x.exp();
        e / (1.0 + e)
    }
}

/// log sig(x) = −softplus(−x), stable for large |x|.
pub fn log_sigmoid(x: f64) -> f64 {
    if x >= 0.0 {
        -(-x).exp().ln_1p()
    } else {
        x - x.exp().ln_1p()
    }
}

/// (log sig(±η), sig(η)) for outcome y (+ for y = 1), bit-identical to
/// `(log_sigmoid(±eta), sigmoid(eta))`: every branch of both exponentiates −|η|, so one
/// exponential serves both.
fn log_likelihood_and_probability(eta: f64, y: bool) -> (f64, f64) {
    let e = (-eta.abs()).exp();
    let p = if eta >= 0.0 {
        1.0 / (1.0 + e)
    } else {
        e / (1.0 + e)
    };
    // log_sigmoid(x) = −ln(1 + e^{−x}) for x ≥ 0, x − ln(1 + e^{x}) otherwise, x = ±η.
    let x = if y { eta } else { -eta };
    let ll = if x >= 0.0 { -e.ln_1p() } else { x - e.ln_1p() };
    (ll, p)
}

/// Weighted binary outcomes with their regressor rows (each row has the same length p).
#[derive(Debug, Clone, PartialEq)]
pub struct LogisticData {
    pub rows: Vec<Vec<f64>>,
    pub outcome: Vec<bool>,
    pub weight: Vec<f64>,
}

impl LogisticData {
    /// Checks shapes, finiteness, positive weights, and that both outcomes occur.
    pub fn validate(&self) -> Result<usize, StatsError> {
        const WHAT: &str = "logistic regression";
        let n = self.rows.len();
        if self.outcome.len() != n {
            return Err(StatsError::LengthMismatch {
                what: WHAT,
                a: n,
                b: self.outcome.len(),
            });
        }
        if self.weight.len() != n {
            return Err(StatsError::LengthMismatch {
                what: WHAT,
                a: n,
                b: self.weight.len(),
            });
        }
        let p = self.rows.first().map_or(0, Vec::len);
        if p == 0 || n < p + 1 {
            return Err(StatsError::TooFewValues {
                what: WHAT,
                needed: p.max(1) + 1,
                got: n,
            });
        }
        for row in &self.rows {
            if row.len() != p {
                return Err(StatsError::LengthMismatch {
                    what: WHAT,
                    a: p,
                    b: row.len(),
                });
            }
            super::ensure_finite(WHAT, row)?;
        }
        if let Some(&w) = self.weight.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
            return Err(StatsError::InvalidArgument {
                what: WHAT,
                reason: format!("weight {w} is not a positive number"),
            });
        }
        if self.outcome.iter().all(|&y| y) || self.outcome.iter().all(|&y| !y) {
            return Err(StatsError::InvalidArgument {
                what: WHAT,
                reason: "all outcomes are equal".into(),
            });
        }
        Ok(p)
    }

    fn linear_predictor(&self, i: usize, beta: &[f64]) -> f64 {
        self.rows[i].iter().zip(beta).map(|(x, b)| x * b).sum()
    }

    /// Weighted log-likelihood ℓ(β).
    pub fn log_likelihood(&self, beta: &[f64]) -> f64 {
        (0..self.rows.len())
            .map(|i| {
                let eta = self.linear_predictor(i, beta);
                let ll = if self.outcome[i] {
                    log_sigmoid(eta)
                } else {
                    log_sigmoid(-eta)
                };
                self.weight[i] * ll
            })
            .sum()
    }

    /// Observed (= expected) information matrix I(β) = Σ wᵢ pᵢ(1 − pᵢ) xᵢxᵢᵀ.
    pub fn information(&self, beta: &[f64]) -> DMatrix<f64> {
        let p = beta.len();
        let mut info = DMatrix::zeros(p, p);
        for (i, row) in self.rows.iter().enumerate() {
            let pi = sigmoid(self.linear_predictor(i, beta));
            let v = self.weight[i] * pi * (1.0 - pi);
            for a in 0..p {
                for b in 0..p {
                    info[(a, b)] += v * row[a] * row[b];
                }
            }
        }
        info
    }

    fn total_weight(&self) -> f64 {
        self.weight.iter().sum()
    }
}

/// A fitted logistic regression.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LogisticFit {
    pub beta: Vec<f64>,
    /// Inverse observed information at `beta`; `None` when the fit is separated (singular).
    pub covariance: Option<Vec<Vec<f64>>>,
    pub log_likelihood: f64,
    pub iterations: u64,
    /// ‖∇ℓ‖ / Σw at `beta` (per unit weight, so comparable across data sets).
    pub gradient_norm: f64,
    /// True when the data are (quasi-)separated: ℓ keeps increasing as ‖β‖ → ∞, `beta` is only
    /// the point where the solver stopped and its covariance is not defined.
    pub separated: bool,
    pub solver: String,
}

/// Relative size of the smallest information eigenvalue (per unit weight, scaled coordinates)
/// below which the fit is declared separated: the fitted probabilities have saturated.
const SEPARATION_EIGEN_TOL: f64 = 1e-9;

/// (gradient norm, scaled parameter) of the best point seen so far.
type BestPoint = Arc<Mutex<Option<(f64, Vec<f64>)>>>;

/// The negative mean log-likelihood in scaled coordinates, as an argmin problem.
///
/// It also remembers the evaluated point with the smallest gradient norm: near the optimum the
/// cost is flat to rounding (~1e-16), so "best cost" (argmin's choice) is arbitrary within
/// √ε of the optimum, while the gradient still resolves it to ~1e-12.
///
/// The line search asks for the cost and the gradient at the same trial points, one call
/// each; both are computed in one pass over the events and the last point's pair is kept, so
/// each trial point costs one pass instead of two. The per-event terms are computed in
/// parallel (once per distinct event, see [`Distinct`]) and summed sequentially in event order,
/// with the same expressions as [`LogisticData::log_likelihood`] and the gradient formula: the
/// values, and hence the optimiser's path, are bit-identical to the serial per-event
/// evaluation at any thread count.
struct NegLogLik<'a> {
    data: &'a LogisticData,
    scale: Vec<f64>,
    total_weight: f64,
    best: BestPoint,
    last: Mutex<Option<Evaluation>>,
    /// Events with identical (row, outcome, weight) share their terms, see [`Distinct`].
    distinct: Option<Distinct>,
    /// Terms of ℓ and of the gradient per evaluated row, reused from pass to pass.
    scratch: Mutex<(Vec<f64>, Vec<f64>)>,
}

/// The distinct (row, outcome, weight) triples of the events, bit for bit: their terms of ℓ
/// and of the gradient are equal, so each is computed once and the sums still run over the
/// events in their order — the same values as the per-event loop, in a fraction of the
/// exponentials when rows repeat (one length per filament, 1/N weights, two outcomes).
struct Distinct {
    /// An event index for each distinct triple.
    representative: Vec<usize>,
    /// Distinct triple of each event.
    of_event: Vec<u32>,
}

/// Below this many events the terms are computed per event.
const DISTINCT_MIN_EVENTS: usize = 10_000;

impl Distinct {
    /// `None` unless the events have at most half as many distinct triples.
    fn find(data: &LogisticData) -> Option<Self> {
        let n = data.rows.len();
        if n < DISTINCT_MIN_EVENTS || u32::try_from(n).is_err() {
            return None;
        }
        // Keys (row bits, outcome, weight bits) are stored once per distinct triple; the scan
        // gives up as soon as more than half the events are distinct (then nothing is shared
        // and the per-event loop is as fast). Either way the sums are the same.
        let mut index: HashMap<Vec<u64>, u32> = HashMap::new();
        let mut representative = Vec::new();
        let mut of_event = Vec::with_capacity(n);
        let mut key: Vec<u64> = Vec::new();
        for i in 0..n {
            key.clear();
            key.extend(data.rows[i].iter().map(|x| x.to_bits()));
            key.push(u64::from(data.outcome[i]));
            key.push(data.weight[i].to_bits());
            let id = match index.get(key.as_slice()) {
                Some(&id) => id,
                None => {
                    if representative.len() >= n / 2 {
                        return None;
                    }
                    let id = representative.len() as u32;
                    index.insert(key.clone(), id);
                    representative.push(i);
                    id
                }
            };
            of_event.push(id);
        }
        (representative.len() <= n / 2).then_some(Self {
            representative,
            of_event,
        })
    }
}

/// Cost and gradient at one scaled parameter.
#[derive(Clone)]
struct Evaluation {
    gamma: Vec<f64>,
    cost: f64,
    gradient: Vec<f64>,
}

impl<'a> NegLogLik<'a> {
    /// `share_terms`: look for repeated events (worth it for the many passes of a fit, not
    /// for one evaluation).
    fn new(data: &'a LogisticData, scale: Vec<f64>, best: BestPoint, share_terms: bool) -> Self {
        Self {
            data,
            scale,
            total_weight: data.total_weight(),
            best,
            last: Mutex::new(None),
            distinct: if share_terms {
                Distinct::find(data)
            } else {
                None
            },
            scratch: Mutex::new((Vec::new(), Vec::new())),
        }
    }

    fn unscale(&self, gamma: &[f64]) -> Vec<f64> {
        gamma.iter().zip(&self.scale).map(|(g, s)| g / s).collect()
    }

    /// Cost and gradient at `gamma`, from the last evaluation when it was at the same point.
    fn evaluate(&self, gamma: &[f64]) -> Result<Evaluation, ArgminError> {
        if gamma.iter().any(|g| !g.is_finite()) {
            return Err(ArgminError::msg("non-finite parameter in line search"));
        }
        let same = |e: &Evaluation| {
            e.gamma.len() == gamma.len()
                && e.gamma
                    .iter()
                    .zip(gamma)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
        };
        if let Ok(last) = self.last.lock()
            && let Some(e) = last.as_ref().filter(|e| same(e))
        {
            return Ok(e.clone());
        }
        let beta = self.unscale(gamma);
        let data = self.data;
        let p = gamma.len();
        let distinct = self.distinct.as_ref();
        let n = distinct.map_or(data.rows.len(), |d| d.representative.len());
        let event = |k: usize| distinct.map_or(k, |d| d.representative[k]);
        // Element-wise terms in parallel (the exponentials are the cost), sums sequential in
        // event order: the same values at any thread count, and the same as the serial loops.
        let mut guard = self
            .scratch
            .lock()
            .map_err(|_| ArgminError::msg("logistic scratch buffer poisoned"))?;
        let (ll_terms, g_terms) = &mut *guard;
        ll_terms.resize(n, 0.0);
        g_terms.resize(n * p, 0.0);
        const CHUNK: usize = 4096;
        ll_terms
            .par_chunks_mut(CHUNK)
            .zip(g_terms.par_chunks_mut(CHUNK * p))
            .enumerate()
            .for_each(|(c, (lt, gt))| {
                for (k, (l, gk)) in lt.iter_mut().zip(gt.chunks_mut(p)).enumerate() {
                    let i = event(c * CHUNK + k);
                    let eta = data.linear_predictor(i, &beta);
                    let (ll, p_i) = log_likelihood_and_probability(eta, data.outcome[i]);
                    *l = data.weight[i] * ll;
                    let resid = p_i - f64::from(u8::from(data.outcome[i]));
                    for (j, (x, t)) in data.rows[i].iter().zip(gk.iter_mut()).enumerate() {
                        *t = data.weight[i] * resid * x / self.scale[j];
                    }
                }
            });
        // As LogisticData::log_likelihood: Σ wᵢ·ℓᵢ in event order.
        let mut g = vec![0.0; p];
        let ll: f64 = match &self.distinct {
            Some(d) => {
                for &u in &d.of_event {
                    let u = u as usize;
                    for (acc, v) in g.iter_mut().zip(&g_terms[u * p..(u + 1) * p]) {
                        *acc += v;
                    }
                }
                d.of_event.iter().map(|&u| ll_terms[u as usize]).sum()
            }
            None => {
                for gi in g_terms.chunks(p) {
                    for (acc, v) in g.iter_mut().zip(gi) {
                        *acc += v;
                    }
                }
                ll_terms.iter().copied().sum()
            }
        };
        drop(guard);
        let e = Evaluation {
            gamma: gamma.to_vec(),
            cost: -ll / self.total_weight,
            gradient: g.into_iter().map(|v| v / self.total_weight).collect(),
        };
        if let Ok(mut last) = self.last.lock() {
            *last = Some(e.clone());
        }
        Ok(e)
    }
}

impl CostFunction for NegLogLik<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, gamma: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.evaluate(gamma)?.cost)
    }
}

impl Gradient for NegLogLik<'_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, gamma: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        let g = self.evaluate(gamma)?.gradient;
        let norm = g.iter().map(|v| v * v).sum::<f64>().sqrt();
        if let Ok(mut best) = self.best.lock()
            && best.as_ref().is_none_or(|(n, _)| norm < *n)
        {
            *best = Some((norm, gamma.clone()));
        }
        Ok(g)
    }
}

/// Finishes a fit: covariance from the information, separation diagnosis.
fn finish(
    data: &LogisticData,
    beta: Vec<f64>,
    scale: &[f64],
    iterations: u64,
    converged: bool,
    solver: &str,
) -> LogisticFit {
    let w = data.total_weight();
    let info = data.information(&beta);
    let p = beta.len();
    let scaled = DMatrix::from_fn(p, p, |a, b| info[(a, b)] / (scale[a] * scale[b] * w));
    let min_eig = scaled
        .symmetric_eigenvalues()
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let separated = !converged || min_eig.is_nan() || min_eig <= SEPARATION_EIGEN_TOL;
    let covariance = if separated {
        None
    } else {
        info.try_inverse().map(|c| {
            (0..p)
                .map(|a| (0..p).map(|b| c[(a, b)]).collect())
                .collect()
        })
    };
    let problem = NegLogLik::new(data, scale.to_vec(), Arc::new(Mutex::new(None)), false);
    let gamma: Vec<f64> = beta.iter().zip(scale).map(|(b, s)| b * s).collect();
    let gradient_norm = problem
        .gradient(&gamma)
        .map(|g| g.iter().map(|v| v * v).sum::<f64>().sqrt())
        .unwrap_or(f64::INFINITY);
    LogisticFit {
        log_likelihood: data.log_likelihood(&beta),
        covariance: covariance.clone(),
        separated: separated || covariance.is_none(),
        beta,
        iterations,
        gradient_norm,
        solver: solver.to_string(),
    }
}

/// Column scales max |x_ij| (1 for an all-zero column) used to condition the optimisation.
fn column_scales(data: &LogisticData, p: usize) -> Vec<f64> {
    (0..p)
        .map(|j| {
            let m = data.rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
            if m > 0.0 { m } else { 1.0 }
        })
        .collect()
}

/// Largest final gradient norm (scaled, per unit weight) accepted as converged.
const ACCEPT_GRAD: f64 = 1e-7;

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogisticOptions {
    pub max_iters: u64,
    /// Stop when ‖∇(−ℓ/Σw)‖ in scaled coordinates falls below this.
    pub tol_grad: f64,
}

impl Default for LogisticOptions {
    fn default() -> Self {
        // 1e-11 puts the optimum within ~1e-10 (relative) of the exact MLE, comfortably inside
        // the 1e-8 agreement demanded against IRLS, and is reached in a few dozen iterations.
        Self {
            max_iters: 500,
            tol_grad: 1e-11,
        }
    }
}

/// Maximum-likelihood fit by BFGS + Moré–Thuente (argmin). `start` is β₀ (zeros if `None`).
pub fn fit_bfgs(
    data: &LogisticData,
    start: Option<&[f64]>,
    options: LogisticOptions,
) -> Result<LogisticFit, StatsError> {
    let p = data.validate()?;
    let scale = column_scales(data, p);
    let gamma0: Vec<f64> = match start {
        Some(b) if b.len() == p => b.iter().zip(&scale).map(|(b, s)| b * s).collect(),
        Some(b) => {
            return Err(StatsError::LengthMismatch {
                what: "logistic start",
                a: p,
                b: b.len(),
            });
        }
        None => vec![0.0; p],
    };
    let best = Arc::new(Mutex::new(None));
    let problem = NegLogLik::new(data, scale.clone(), Arc::clone(&best), true);
    let identity: Vec<Vec<f64>> = (0..p)
        .map(|a| (0..p).map(|b| f64::from(u8::from(a == b))).collect())
        .collect();
    // tol_cost = MIN_POSITIVE: stop only when an iteration leaves the cost bit-identical, i.e.
    // when no further progress is representable; the gradient test does the real work.
    let solver = BFGS::new(MoreThuenteLineSearch::new())
        .with_tolerance_grad(options.tol_grad)
        .and_then(|s| s.with_tolerance_cost(f64::MIN_POSITIVE))
        .map_err(|e| StatsError::Optimizer(e.to_string()))?;
    let run = Executor::new(problem, solver)
        .configure(|state| {
            state
                .param(gamma0)
                .inv_hessian(identity)
                .max_iters(options.max_iters)
        })
        .timer(false)
        .run();
    let iterations = run.as_ref().map_or(0, |r| r.state().get_iter());
    // A line search that fails after convergence (rounding-level cost differences) is not a
    // failure of the fit: the smallest-gradient point is kept either way.
    let recorded = best.lock().ok().and_then(|b| b.clone());
    let (grad_norm, gamma) = match (recorded, run) {
        (Some(b), _) => b,
        (None, Err(e)) => return Err(StatsError::Optimizer(e.to_string())),
        (None, Ok(_)) => return Err(StatsError::Optimizer("BFGS evaluated no gradient".into())),
    };
    let converged = grad_norm < ACCEPT_GRAD;
    let beta: Vec<f64> = gamma.iter().zip(&scale).map(|(g, s)| g / s).collect();
    if beta.iter().any(|b| !b.is_finite()) {
        return Err(StatsError::Optimizer(
            "BFGS produced a non-finite parameter".into(),
        ));
    }
    Ok(finish(
        data,
        beta,
        &scale,
        iterations,
        converged,
        "argmin BFGS + More-Thuente line search",
    ))
}

/// Maximum-likelihood fit by IRLS (Newton–Raphson = Fisher scoring for the logit link).
/// Errors with `NotConverged` on separated data, where the iterates diverge.
pub fn fit_irls(data: &LogisticData, max_iters: u64) -> Result<LogisticFit, StatsError> {
    let p = data.validate()?;
    let n = data.rows.len();
    let x = DMatrix::from_fn(n, p, |i, j| data.rows[i][j]);
    let mut beta = DVector::zeros(p);
    let mut ll = data.log_likelihood(beta.as_slice());
    for iter in 1..=max_iters {
        let eta = &x * &beta;
        let mut xtwx = DMatrix::zeros(p, p);
        let mut xtwz = DVector::zeros(p);
        for i in 0..n {
            let pi = sigmoid(eta[i]);
            let v = (data.weight[i] * pi * (1.0 - pi)).max(f64::MIN_POSITIVE);
            let z = eta[i]
                + (f64::from(u8::from(data.outcome[i])) - pi)
                    / (pi * (1.0 - pi)).max(f64::MIN_POSITIVE);
            let row = x.row(i);
            xtwx += v * row.transpose() * row;
            xtwz += v * z * row.transpose();
        }
        let chol = xtwx.cholesky().ok_or(StatsError::SingularInformation)?;
        let target = chol.solve(&xtwz);
        // Step halving keeps ℓ non-decreasing (McCullagh & Nelder §2.5 note on divergence).
        let mut step = &target - &beta;
        let mut candidate = &beta + &step;
        let mut ll_new = data.log_likelihood(candidate.as_slice());
        let mut halvings = 0;
        while ll_new < ll - 1e-14 * ll.abs() && halvings < 30 {
            step *= 0.5;
            candidate = &beta + &step;
            ll_new = data.log_likelihood(candidate.as_slice());
            halvings += 1;
        }
        let change = step
            .iter()
            .zip(candidate.iter())
            .map(|(d, b)| d.abs() / (1.0 + b.abs()))
            .fold(0.0, f64::max);
        beta = candidate;
        ll = ll_new;
        if change < 1e-14 {
            let b = beta.as_slice().to_vec();
            let scale = column_scales(data, p);
            return Ok(finish(
                data,
                b,
                &scale,
                iter,
                true,
                "IRLS (nalgebra Cholesky)",
            ));
        }
    }
    let scale = column_scales(data, p);
    let fit = finish(
        data,
        beta.as_slice().to_vec(),
        &scale,
        max_iters,
        true,
        "IRLS",
    );
    Err(StatsError::NotConverged {
        solver: "IRLS",
        iterations: max_iters,
        gradient_norm: fit.gradient_norm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> LogisticData {
        // Deterministic overlapping data: y = 1 more likely for larger x.
        let mut rows = Vec::new();
        let mut outcome = Vec::new();
        let mut weight = Vec::new();
        for i in 0..60 {
            let x = 50.0 + 4.0 * i as f64;
            rows.push(vec![1.0, x]);
            outcome.push(((i * 37) % 60) as f64 + 10.0 < i as f64 * 1.2 + 15.0);
            weight.push(1.0 / (1 + i % 3) as f64);
        }
        LogisticData {
            rows,
            outcome,
            weight,
        }
    }

    #[test]
    fn bfgs_agrees_with_irls_to_1e8() {
        let d = sample();
        let a = fit_bfgs(&d, None, LogisticOptions::default()).unwrap();
        let b = fit_irls(&d, 100).unwrap();
        assert!(!a.separated && !b.separated);
        for (x, y) in a.beta.iter().zip(&b.beta) {
            assert!((x - y).abs() <= 1e-8 * y.abs().max(1e-3), "{x} vs {y}");
        }
        let (ca, cb) = (a.covariance.unwrap(), b.covariance.unwrap());
        assert!((ca[1][1] - cb[1][1]).abs() < 1e-6 * cb[1][1]);
    }

    #[test]
    fn saturated_two_group_model_reproduces_group_frequencies() {
        // Two distinct x values: the MLE fits each group's weighted frequency exactly.
        let mut d = LogisticData {
            rows: vec![],
            outcome: vec![],
            weight: vec![],
        };
        let groups = [
            (0.0, [true, false, false, false]),
            (1.0, [true, true, true, false]),
        ];
        for (x, ys) in groups {
            for (k, y) in ys.iter().enumerate() {
                d.rows.push(vec![1.0, x]);
                d.outcome.push(*y);
                d.weight.push(if k == 0 { 0.5 } else { 1.0 });
            }
        }
        // Weighted frequencies: group 0: 0.5/3.5, group 1: 2.5/3.5.
        let logit = |p: f64| (p / (1.0 - p)).ln();
        let (p0, p1) = (0.5 / 3.5, 2.5 / 3.5);
        let f = fit_bfgs(&d, None, LogisticOptions::default()).unwrap();
        assert!((f.beta[0] - logit(p0)).abs() < 1e-8);
        assert!((f.beta[1] - (logit(p1) - logit(p0))).abs() < 1e-8);
    }

    #[test]
    fn separated_data_is_flagged_not_looped() {
        let d = LogisticData {
            rows: (0..10).map(|i| vec![1.0, i as f64]).collect(),
            outcome: (0..10).map(|i| i >= 5).collect(),
            weight: vec![1.0; 10],
        };
        let f = fit_bfgs(&d, None, LogisticOptions::default()).unwrap();
        assert!(f.separated && f.covariance.is_none());
        assert!(f.beta.iter().all(|b| b.is_finite()));
        assert!(matches!(
            fit_irls(&d, 50),
            Err(StatsError::NotConverged { .. }) | Err(StatsError::SingularInformation)
        ));
    }

    #[test]
    fn one_pass_evaluation_is_bit_identical_to_the_formulas() {
        // 12 000 events on 300 lengths with 1/N weights: shared terms (Distinct) are used.
        let mut d = LogisticData {
            rows: vec![],
            outcome: vec![],
            weight: vec![],
        };
        for i in 0..12_000usize {
            let l = 40.0 + (i % 300) as f64 * 1.7 - 290.0;
            d.rows.push(vec![1.0, l]);
            d.outcome
                .push((i * 7919) % 100 < 50 + (l / 6.0) as usize % 50);
            d.weight.push(1.0 / (1 + i % 3) as f64);
        }
        let scale = column_scales(&d, 2);
        let shared = NegLogLik::new(&d, scale.clone(), Arc::new(Mutex::new(None)), true);
        assert!(
            shared
                .distinct
                .as_ref()
                .is_some_and(|x| x.representative.len() <= 1800)
        );
        let per_event = NegLogLik::new(&d, scale.clone(), Arc::new(Mutex::new(None)), false);
        assert!(per_event.distinct.is_none());
        for gamma in [[0.0, 0.0], [0.3, 1.7], [-0.2, 3.9]] {
            let (a, b) = (
                shared.evaluate(&gamma).unwrap(),
                per_event.evaluate(&gamma).unwrap(),
            );
            let beta = shared.unscale(&gamma);
            let want = -d.log_likelihood(&beta) / d.total_weight();
            assert_eq!(a.cost.to_bits(), want.to_bits());
            assert_eq!(b.cost.to_bits(), want.to_bits());
            // The gradient formula, serially, event by event.
            let mut g = [0.0; 2];
            for (i, row) in d.rows.iter().enumerate() {
                let resid =
                    sigmoid(d.linear_predictor(i, &beta)) - f64::from(u8::from(d.outcome[i]));
                for (j, x) in row.iter().enumerate() {
                    g[j] += d.weight[i] * resid * x / scale[j];
                }
            }
            for (j, gj) in g.iter().enumerate() {
                let want = gj / d.total_weight();
                assert_eq!(a.gradient[j].to_bits(), want.to_bits());
                assert_eq!(b.gradient[j].to_bits(), want.to_bits());
            }
        }
    }

    #[test]
    fn fused_terms_are_bit_identical_to_separate_ones() {
        let etas = [
            0.0, -0.0, 1e-300, -1e-300, 0.3, -0.3, 5.0, -5.0, 37.5, -37.5, 800.0, -800.0,
        ];
        for eta in etas
            .into_iter()
            .chain((0..2000).map(|k| (k as f64 - 1000.0) * 0.0137))
        {
            for y in [true, false] {
                let (ll, p) = log_likelihood_and_probability(eta, y);
                let want = if y {
                    log_sigmoid(eta)
                } else {
                    log_sigmoid(-eta)
                };
                assert_eq!(ll.to_bits(), want.to_bits(), "eta {eta}, y {y}");
                assert_eq!(p.to_bits(), sigmoid(eta).to_bits(), "eta {eta}");
            }
        }
    }

    #[test]
    fn stable_log_sigmoid() {
        assert!((log_sigmoid(-800.0) + 800.0).abs() < 1e-12);
        assert!(log_sigmoid(800.0).abs() < 1e-300);
        assert!((sigmoid(0.3) + sigmoid(-0.3) - 1.0).abs() < 1e-15);
    }
}
