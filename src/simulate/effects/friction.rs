//! Friction: the mobility that turns forces into velocities in the overdamped limit. Isotropic
//! friction is `dx = F dt/γ`; anisotropic friction splits force and noise along the local
//! tangent t (coefficient γ∥) and normal n (γ⊥), `dx = (t·F) t dt/γ∥ + (n·F) n dt/γ⊥`, the
//! resistive-force picture of a slender body (Gray & Hancock, J. Exp. Biol. 32, 802 (1955)).
//! Noise is scaled per direction by `√(2 kT dt/γ)` so detailed balance holds for either choice.

use super::{tangents, unit_bonds};
use crate::simulate::Vec2;
use crate::simulate::banded::Mat2;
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

    /// Prepares the per-bead mobility for `positions` (anisotropic friction: the local
    /// tangents); [`Mobility::block`], [`Mobility::apply`] and [`Mobility::noise`] then use it.
    pub fn update(&mut self, positions: &[Vec2]) {
        if let Mobility::Anisotropic {
            bonds, tangents: t, ..
        } = self
        {
            unit_bonds(positions, bonds);
            tangents(bonds, t);
        }
    }

    /// Bead `i`'s 2×2 mobility `M_i` (velocity per force) at the last [`Mobility::update`].
    pub fn block(&self, i: usize) -> Mat2 {
        match self {
            Mobility::Isotropic { gamma } => Mat2::identity() / *gamma,
            Mobility::Anisotropic {
                parallel,
                perpendicular,
                tangents: t,
                ..
            } => {
                let (t, n) = (t[i], Vec2::new(-t[i].y, t[i].x));
                t * t.transpose() / *parallel + n * n.transpose() / *perpendicular
            }
        }
    }

    /// `M_i f` at the last [`Mobility::update`].
    #[inline]
    pub fn apply(&self, i: usize, f: Vec2) -> Vec2 {
        match self {
            Mobility::Isotropic { gamma } => f / *gamma,
            Mobility::Anisotropic {
                parallel,
                perpendicular,
                tangents: t,
                ..
            } => {
                let (t, n) = (t[i], Vec2::new(-t[i].y, t[i].x));
                t * (t.dot(&f) / *parallel) + n * (n.dot(&f) / *perpendicular)
            }
        }
    }

    /// Brownian displacement of bead `i` over `dt`, `√(2 kT dt M_i) z` for standard normals
    /// `z` (tangent and normal components for anisotropic friction), at the last update.
    #[inline]
    pub fn noise(&self, i: usize, dt: f64, kt: f64, z: [f64; 2]) -> Vec2 {
        match self {
            Mobility::Isotropic { gamma } => {
                Vec2::new(z[0], z[1]) * (2.0 * kt * dt / *gamma).sqrt()
            }
            Mobility::Anisotropic {
                parallel,
                perpendicular,
                tangents: t,
                ..
            } => {
                let (t, n) = (t[i], Vec2::new(-t[i].y, t[i].x));
                t * (z[0] * (2.0 * kt * dt / *parallel).sqrt())
                    + n * (z[1] * (2.0 * kt * dt / *perpendicular).sqrt())
            }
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
