//! The scaled Kirchhoff equation of a gliding filament with pinned head (Results, eq. kirchhoff),
//! in units s/L, t/t₀ (t₀ = L⁴η/B), Γ = L³f/B:
//!
//! φ_ss(s) = Γ ∫_s^1 sin(φ(s')−φ(s)) ds' + ∫_0^1 (1−max(s,s')) cos(φ(s')−φ(s)) φ_t(s') ds',
//! φ_s(0) = φ_s(1) = 0.
//!
//! Derivation (checked against eqs. kappa, velocity): with t = (cos φ, sin φ), n = (−sin φ, cos φ),
//! n(s)·t(s') = sin(φ(s')−φ(s)), n(s)·n(s') = cos(φ(s')−φ(s)), and
//! ∫_s^1 v ds' = ∫_0^1 (1−max(s,s')) n(s') φ_t(s') ds' for the pinned head v(0) = 0.
//! The rigid rotation φ = const is exactly neutral for every Γ.
//!
//! - [`grid`]: the method-of-lines discretisation and its O(n) right-hand side;
//! - [`jacobian`]: the analytic Jacobian of that right-hand side, applied in O(n);
//! - [`stage`]: the O(n) banded solve of a Rosenbrock stage (I − γhJ)k = g;
//! - [`stability`]: growth rate λ(Γ) and mode of the linearised discrete equation;
//! - [`band`]: band LU and symmetric band inertia, for the linear-mode search;
//! - [`ros2`]: the stiff time integrator;
//! - [`anisotropic`]: the same filament with tangential friction ε·η⊥ (dense, for fits of ε);
//! - [`run`]: one buckling run from the linear mode to a head angle of 90°;
//! - [`lanes`]: many runs, several per thread in lockstep, each bit-identical to [`run`]'s.

pub mod anisotropic;
pub mod band;
pub mod grid;
pub mod jacobian;
pub mod lanes;
pub mod ros2;
pub mod run;
pub mod stability;
pub mod stage;
pub use run::{
    BucklingRun, RunOptions, RunStatus, StageMethod, anisotropic_buckling_run, buckling_run,
};
pub use stability::{LinearMode, linear_mode};

pub use grid::Discretisation;
