//! Friction: the mobility that turns forces into velocities in the overdamped limit. Isotropic
//! friction is `dx = F dt/γ`; anisotropic friction splits force and noise along the local
//! tangent t (coefficient γ∥) and normal n (γ⊥), `dx = (t·F) t dt/γ∥ + (n·F) n dt/γ⊥`, the
//! resistive-force picture of a slender body (Gray & Hancock, J. Exp. Biol. 32, 802 (1955)).
//! Noise is scaled per direction by `√(2 kT dt/γ)` so detailed balance holds for either choice.

use super::{tangents, unit_bonds};
use crate::simulate::Vec2;
use crate::simulate::scene::FrictionSpec;

#[derive(Debug, Clone)]
pub enum Mobility {
    Isotropic {
        gamma: f64,
    },
    Anisotropic {
        parallel: f64,
        perpendicular: f64,
        bonds: Vec<Vec2>,
        tangents: Vec<Vec2>,
    },
}

impl Mobility {
    pub fn new(spec: &FrictionSpec, beads: usize) -> Self {
        match *spec {
            FrictionSpec::Isotropic { gamma } => Mobility::Isotropic { gamma },
            FrictionSpec::Anisotropic {
                parallel,
                perpendicular,
            } => Mobility::Anisotropic {
                parallel,
                perpendicular,
                bonds: Vec::with_capacity(beads),
                tangents: vec![Vec2::zeros(); beads],
            },
        }
    }

    /// Deterministic Euler step `x += M F dt`.
    pub fn drift(&mut self, positions: &mut [Vec2], forces: &[Vec2], dt: f64) {
        match self {
            Mobility::Isotropic { gamma } => {
                let c = dt / *gamma;
                for (x, f) in positions.iter_mut().zip(forces) {
                    *x += f * c;
                }
            }
            Mobility::Anisotropic {
                parallel,
                perpendicular,
                bonds,
                tangents: t,
            } => {
                unit_bonds(positions, bonds);
                tangents(bonds, t);
                let (cp, cn) = (dt / *parallel, dt / *perpendicular);
                for ((x, f), t) in positions.iter_mut().zip(forces).zip(t.iter()) {
                    let n = Vec2::new(-t.y, t.x);
                    *x += t * (t.dot(f) * cp) + n * (n.dot(f) * cn);
                }
            }
        }
    }

    /// Euler–Maruyama step `x += M F dt + √(2 kT dt M) ξ`, ξ the given standard normals.
    /// Kept apart from [`Mobility::drift`] on purpose: a scene without `thermal_noise` must
    /// not pay for the square roots and normals per bead (see the crate's scene contract).
    pub fn drift_with_noise(
        &mut self,
        positions: &mut [Vec2],
        forces: &[Vec2],
        dt: f64,
        kt: f64,
        normals: &[f64],
    ) {
        match self {
            Mobility::Isotropic { gamma } => {
                let c = dt / *gamma;
                let s = (2.0 * kt * dt / *gamma).sqrt();
                for ((x, f), z) in positions
                    .iter_mut()
                    .zip(forces)
                    .zip(normals.chunks_exact(2))
                {
                    *x += f * c + Vec2::new(z[0], z[1]) * s;
                }
            }
            Mobility::Anisotropic {
                parallel,
                perpendicular,
                bonds,
                tangents: t,
            } => {
                unit_bonds(positions, bonds);
                tangents(bonds, t);
                let (cp, cn) = (dt / *parallel, dt / *perpendicular);
                let (sp, sn) = (
                    (2.0 * kt * dt / *parallel).sqrt(),
                    (2.0 * kt * dt / *perpendicular).sqrt(),
                );
                for (((x, f), t), z) in positions
                    .iter_mut()
                    .zip(forces)
                    .zip(t.iter())
                    .zip(normals.chunks_exact(2))
                {
                    let n = Vec2::new(-t.y, t.x);
                    *x += t * (t.dot(f) * cp + z[0] * sp) + n * (n.dot(f) * cn + z[1] * sn);
                }
            }
        }
    }
}
