//! The trait every force effect implements.

use crate::simulate::Vec2;
use crate::simulate::banded::BlockBand;

/// A force contribution to the overdamped equation `γ dx/dt = F`.
pub trait Effect: Send {
    /// The scene key of this effect.
    fn name(&self) -> &'static str;
    /// Adds this effect's force on every bead to `forces` (same length as `positions`).
    fn add_forces(&mut self, positions: &[Vec2], forces: &mut [Vec2]);
    /// Potential energy, for conservative effects; `None` for active forces.
    fn energy(&self, positions: &[Vec2]) -> Option<f64>;
    /// Upper bound on the largest eigenvalue of `−∂F/∂x` (energy/length²). The explicit
    /// Euler step is stable for `dt < 2γ/λ_max`; summing the bounds of all effects bounds the
    /// total (Weyl's inequality), which is how the integrator picks `dt`.
    fn stiffness(&self) -> f64;
    /// Whether [`Effect::add_jacobian`] gives this effect's Jacobian, so that the implicit
    /// integrator treats it implicitly (and its stiffness does not limit that integrator).
    fn implicit(&self) -> bool {
        false
    }
    /// Adds the exact `∂F/∂x` of this effect (only beads at most two apart may be coupled).
    /// Effects that are always explicit add nothing.
    fn add_jacobian(&mut self, _positions: &[Vec2], _jac: &mut BlockBand) {}
}
