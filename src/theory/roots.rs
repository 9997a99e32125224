//! Scalar root finding: bracket scanning plus Brent's method (Brent, "Algorithms for
//! Minimization without Derivatives", 1973, ch. 4), the latter from `argmin`'s `BrentRoot`.

use super::TheoryError;
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::brent::BrentRoot;

/// A found root and the Brent iterations it took.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Root {
    pub x: f64,
    pub iterations: u64,
}

struct Fun<'a>(&'a dyn Fn(f64) -> Result<f64, TheoryError>);

impl CostFunction for Fun<'_> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, x: &f64) -> Result<f64, argmin::core::Error> {
        Ok((self.0)(*x)?)
    }
}

/// Root of `f` in the sign-changing bracket [a, b] to absolute tolerance `tol` (Brent's effective
/// tolerance is 2ε|x| + tol/2).
pub fn brent(
    what: &'static str,
    f: &dyn Fn(f64) -> Result<f64, TheoryError>,
    a: f64,
    b: f64,
    tol: f64,
    max_iters: u64,
) -> Result<Root, TheoryError> {
    let fail = |why: String| TheoryError::RootNotFound { what, why };
    let res = Executor::new(Fun(f), BrentRoot::new(a, b, tol))
        .configure(|s| s.max_iters(max_iters))
        .run()
        .map_err(|e| fail(format!("in [{a}, {b}]: {e}")))?;
    let state = res.state();
    let x = *state
        .get_param()
        .ok_or_else(|| fail("solver returned no parameter".into()))?;
    if !x.is_finite() {
        return Err(fail(format!("non-finite root {x}")));
    }
    Ok(Root {
        x,
        iterations: state.get_iter(),
    })
}

/// The first `count` sign changes of `f` on a uniform scan from `start` with spacing `step`
/// (the caller picks `step` below half the smallest root spacing), each refined by [`brent`].
pub fn scan_roots(
    what: &'static str,
    f: &dyn Fn(f64) -> Result<f64, TheoryError>,
    start: f64,
    step: f64,
    stop: f64,
    count: usize,
    tol_rel: f64,
) -> Result<Vec<Root>, TheoryError> {
    let mut roots = Vec::with_capacity(count);
    let mut a = start;
    let mut fa = f(a)?;
    while roots.len() < count {
        let b = a + step;
        if b > stop {
            return Err(TheoryError::RootNotFound {
                what,
                why: format!("only {} of {count} roots below {stop}", roots.len()),
            });
        }
        let fb = f(b)?;
        if fa == 0.0 {
            roots.push(Root {
                x: a,
                iterations: 0,
            });
        } else if fa * fb < 0.0 {
            roots.push(brent(what, f, a, b, tol_rel * b, 200)?);
        }
        a = b;
        fa = fb;
    }
    Ok(roots)
}
