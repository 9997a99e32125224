//! The force side of a chain, shared by both integrators: the effects the scene names, the
//! mobility, the force buffer, and the exact Jacobian of the effects taken implicitly.

use super::Vec2;
use super::banded::{BlockBand, Mat2};
use super::effects::Effect;
use super::effects::friction::Mobility;

/// The force side of the chain: the effects present and the mobility.
pub struct ChainForces {
    pub(super) effects: Vec<Box<dyn Effect>>,
    pub(super) mobility: Mobility,
    pub(super) forces: Vec<Vec2>,
}

impl ChainForces {
    /// Total force of every effect present at `x`, into `self.forces`.
    pub(super) fn total_forces(&mut self, x: &[Vec2]) {
        self.forces.iter_mut().for_each(|f| *f = Vec2::zeros());
        for e in self.effects.iter_mut() {
            e.add_forces(x, &mut self.forces);
        }
    }

    /// Makes the mobility the one at `x` (anisotropic friction follows the tangents).
    pub fn prepare_mobility(&mut self, x: &[Vec2]) {
        self.mobility.update(x);
    }

    /// Bead velocities `M F(x)`; leaves the mobility at `x`.
    pub fn velocity(&mut self, x: &[Vec2], out: &mut [Vec2]) {
        self.total_forces(x);
        self.mobility.update(x);
        for (i, (v, f)) in out.iter_mut().zip(&self.forces).enumerate() {
            *v = self.mobility.apply(i, *f);
        }
    }

    /// `∂F/∂x` of the effects taken implicitly, added into `jac`.
    pub fn jacobian(&mut self, x: &[Vec2], jac: &mut BlockBand) {
        for e in self.effects.iter_mut().filter(|e| e.implicit()) {
            e.add_jacobian(x, jac);
        }
    }

    pub fn mobility_block(&self, i: usize) -> Mat2 {
        self.mobility.block(i)
    }

    pub fn mobility_noise(&self, i: usize, dt: f64, kt: f64, z: [f64; 2]) -> Vec2 {
        self.mobility.noise(i, dt, kt, z)
    }
}
