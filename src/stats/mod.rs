//! Generic statistics used by the paper's analysis steps: special functions, quantiles, linear
//! least squares, rank tests (Mann–Whitney, Kruskal–Wallis, Holm's adjustment), t tests,
//! weighted logistic regression (argmin BFGS with an IRLS cross-check) and the cluster
//! bootstrap. Nothing here knows about cyanobacteria; the `analysis` module maps the paper's
//! quantities onto these tools.

pub mod bootstrap;
pub mod kruskal_wallis;
pub mod linear_fit;
pub mod logistic;
pub mod logistic_cells;
pub mod mann_whitney;
pub mod multiple_testing;
pub mod quantile;
#[cfg(test)]
mod rank_tests_scipy;
pub mod ranks;
pub mod special;
pub mod welch;

/// What can go wrong in a statistical routine; each variant says which input is at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StatsError {
    #[error("{what}: need at least {needed} values, got {got}")]
    TooFewValues {
        what: &'static str,
        needed: usize,
        got: usize,
    },
    #[error("{what}: value {value} is not finite")]
    NonFinite { what: &'static str, value: f64 },
    #[error("{what}: all regressor values are equal ({value}), the slope is undefined")]
    DegenerateRegressor { what: &'static str, value: f64 },
    #[error("{what}: inputs have different lengths ({a} vs {b})")]
    LengthMismatch {
        what: &'static str,
        a: usize,
        b: usize,
    },
    #[error("{what}: invalid argument: {reason}")]
    InvalidArgument { what: &'static str, reason: String },
    #[error(
        "logistic regression: the information matrix is singular (collinear regressors or separated outcomes)"
    )]
    SingularInformation,
    #[error(
        "{solver} did not converge in {iterations} iterations (gradient norm {gradient_norm:e})"
    )]
    NotConverged {
        solver: &'static str,
        iterations: u64,
        gradient_norm: f64,
    },
    #[error("optimizer failed: {0}")]
    Optimizer(String),
}

/// Checks that every value is finite, naming the input otherwise.
pub(crate) fn ensure_finite(what: &'static str, values: &[f64]) -> Result<(), StatsError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(StatsError::NonFinite { what, value }),
        None => Ok(()),
    }
}
