//! Self-propulsion: an active force `F_a` on every bead along the local chain tangent, the
//! normalised mean of its two bond directions (end beads: their one bond), pointing towards the
//! head (figure S6 caption; Abbaspour et al., arXiv 2021). Continuum limit `f ≈ 2F_a/σ`.

use super::{Effect, tangents, unit_bonds};
use crate::simulate::Vec2;

#[derive(Debug, Clone)]
pub struct Propulsion {
    active_force: f64,
    bond_length: f64,
    bonds: Vec<Vec2>,
    tangents: Vec<Vec2>,
}

impl Propulsion {
    pub fn new(active_force: f64, bond_length: f64, beads: usize) -> Self {
        Self {
            active_force,
            bond_length,
            bonds: Vec::with_capacity(beads),
            tangents: vec![Vec2::zeros(); beads],
        }
    }
}

impl Effect for Propulsion {
    fn name(&self) -> &'static str {
        "propulsion"
    }

    fn add_forces(&mut self, positions: &[Vec2], forces: &mut [Vec2]) {
        unit_bonds(positions, &mut self.bonds);
        tangents(&self.bonds, &mut self.tangents);
        for (f, t) in forces.iter_mut().zip(&self.tangents) {
            *f += t * self.active_force;
        }
    }

    fn energy(&self, _positions: &[Vec2]) -> Option<f64> {
        None
    }

    /// A unit bond direction changes by `δx/a` when an end moves by δx, and each tangent depends
    /// on two bonds, so `‖∂F/∂x‖ ≲ 4F_a/a`.
    fn stiffness(&self) -> f64 {
        4.0 * self.active_force.abs() / self.bond_length
    }
}
