//! Theory of self-buckling gliding filaments (Kurjahn et al., Results "Buckling theory" and
//! Methods "Critical length", "Numerics and fitting"): special functions, the critical activity
//! coefficient Γc, the critical length in physical units, linear stability of the straight
//! filament, the method-of-lines solution of the Kirchhoff equation and the profile library.
//!
//! Pure numerics: nothing here knows about the workflow engine; every routine is deterministic.

pub mod accuracy;
pub mod critical;
mod dd;
pub mod kirchhoff;
pub mod roots;
pub mod rotor;
pub mod special;
pub mod sweep;
pub mod units;

pub use critical::{critical_gamma, critical_gamma_roots};
pub use units::{active_force_nN_per_um, critical_length_um};

/// Everything that can go wrong in the theory module, with what was wrong.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum TheoryError {
    /// A hypergeometric series could not be summed to the requested accuracy.
    #[error(
        "{function}: series at z = {z} keeps only a relative accuracy of {achieved:.1e} \
         (needed {required:.1e}); cancellation or argument outside the supported range"
    )]
    SeriesPrecision {
        function: &'static str,
        z: f64,
        achieved: f64,
        required: f64,
    },
    /// A parameter is outside the domain of a function.
    #[error("{what}: invalid argument: {why}")]
    InvalidArgument { what: &'static str, why: String },
    /// A root finder failed (no sign change, or no convergence).
    #[error("root finding for {what} failed: {why}")]
    RootNotFound { what: &'static str, why: String },
    /// A time integration failed (step size underflow, non-finite state, too many steps).
    #[error("time integration failed at t = {t:.6e}: {why}")]
    Integration { t: f64, why: String },
    /// A linear (eigen-)solve failed.
    #[error("linear algebra failed: {0}")]
    LinearAlgebra(String),
}
