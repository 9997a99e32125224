//! Stiff harmonic bonds `U = k_bond/2 Σ (|x_{k+1} − x_k| − σ/2)²` keep consecutive beads σ/2
//! apart (Methods). Their stiffness sets the explicit time step in most scenes.

use super::Effect;
use crate::simulate::Vec2;
use crate::simulate::banded::{BlockBand, Mat2};

#[derive(Debug, Clone)]
pub struct Bonds {
    k_bond: f64,
    rest_length: f64,
}

impl Bonds {
    pub fn new(k_bond: f64, rest_length: f64) -> Self {
        Self {
            k_bond,
            rest_length,
        }
    }
}

impl Effect for Bonds {
    fn name(&self) -> &'static str {
        "bonds"
    }

    fn add_forces(&mut self, positions: &[Vec2], forces: &mut [Vec2]) {
        for k in 0..positions.len().saturating_sub(1) {
            let b = positions[k + 1] - positions[k];
            let r = b.norm();
            if r == 0.0 {
                continue; // coincident beads: direction undefined, force left at zero
            }
            // Tension > 0 pulls the pair together.
            let f = b * (self.k_bond * (r - self.rest_length) / r);
            forces[k] += f;
            forces[k + 1] -= f;
        }
    }

    fn energy(&self, positions: &[Vec2]) -> Option<f64> {
        Some(
            positions
                .windows(2)
                .map(|w| 0.5 * self.k_bond * ((w[1] - w[0]).norm() - self.rest_length).powi(2))
                .sum(),
        )
    }

    /// The bond Hessian along the chain is `k_bond` times the path-graph Laplacian, whose
    /// eigenvalues are below 4 (Chung, Spectral Graph Theory, 1997); tension adds a geometric
    /// term `T/r` that is far smaller for stiff bonds.
    fn stiffness(&self) -> f64 {
        4.0 * self.k_bond
    }

    fn implicit(&self) -> bool {
        true
    }

    /// With `b = x_{k+1} − x_k`, `F_k = k(1 − r₀/r) b`, so
    /// `∂F_k/∂x_{k+1} = K = k[(1 − r₀/r) I + (r₀/r) b̂b̂ᵀ]`, `∂F_k/∂x_k = −K` and `F_{k+1} = −F_k`.
    fn add_jacobian(&mut self, positions: &[Vec2], jac: &mut BlockBand) {
        for k in 0..positions.len().saturating_sub(1) {
            let b = positions[k + 1] - positions[k];
            let r = b.norm();
            if r == 0.0 {
                continue;
            }
            let u = b / r;
            let ratio = self.rest_length / r;
            let kk = (Mat2::identity() * (1.0 - ratio) + u * u.transpose() * ratio) * self.k_bond;
            jac.add(k, k, &-kk);
            jac.add(k, k + 1, &kk);
            jac.add(k + 1, k, &kk);
            jac.add(k + 1, k + 1, &-kk);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_is_minus_gradient_of_energy() {
        let mut bonds = Bonds::new(300.0, 0.5);
        let x = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.6, 0.1),
            Vec2::new(1.0, -0.2),
        ];
        let mut f = vec![Vec2::zeros(); 3];
        bonds.add_forces(&x, &mut f);
        let h = 1e-6;
        for i in 0..3 {
            for d in 0..2 {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[i][d] += h;
                xm[i][d] -= h;
                let fd = -(bonds.energy(&xp).unwrap() - bonds.energy(&xm).unwrap()) / (2.0 * h);
                assert!(
                    (fd - f[i][d]).abs() < 1e-4,
                    "bead {i} dim {d}: {fd} vs {}",
                    f[i][d]
                );
            }
        }
    }
}
