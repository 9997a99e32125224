//! Stiff harmonic bonds `U = k_bond/2 Σ (|x_{k+1} − x_k| − σ/2)²` keep consecutive beads σ/2
//! apart (Methods). Their stiffness sets the explicit time step in most scenes.

use super::Effect;
use crate::simulate::Vec2;
use crate::simulate::banded::{BlockBand, Mat2};

#[derive(Debug, Clone)]
pub struct Bonds {
    k_bond: f64,
    rest_length: f64,
    /// Per bond, the force on its first bead and the bond's length (0: coincident beads, no
    /// force).
    pull: Vec<Vec2>,
    length: Vec<f64>,
}

impl Bonds {
    pub fn new(k_bond: f64, rest_length: f64) -> Self {
        Self {
            k_bond,
            rest_length,
            pull: Vec::new(),
            length: Vec::new(),
        }
    }
}

crate::libm4::avx2_or_baseline! {
    /// Per bond b = x_{k+1} − x_k with r = |b| (as nalgebra's `norm` makes it), the pull
    /// b·(k_bond (r − rest)/r) on bead k: tension > 0 pulls the pair together. Without a
    /// branch, so that it vectorises; where r = 0 (coincident beads, no direction) the caller
    /// adds nothing.
    fn bond_pulls(positions: &[Vec2], k: f64, rest: f64, pull: &mut [Vec2], length: &mut [f64]) {
        for ((f, r), w) in pull.iter_mut().zip(length.iter_mut()).zip(positions.windows(2)) {
            let (bx, by) = (w[1].x - w[0].x, w[1].y - w[0].y);
            *r = (bx * bx + by * by).sqrt();
            let c = k * (*r - rest) / *r;
            f.x = bx * c;
            f.y = by * c;
        }
    }
}

impl Effect for Bonds {
    fn name(&self) -> &'static str {
        "bonds"
    }

    /// The bonds' forces first (square roots and divisions in AVX2 lanes where the CPU has
    /// them, the same bits as one at a time), then added along the chain in bond order.
    fn add_forces(&mut self, positions: &[Vec2], forces: &mut [Vec2]) {
        let bonds = positions.len().saturating_sub(1);
        self.pull.resize(bonds, Vec2::zeros());
        self.length.resize(bonds, 0.0);
        let (k, rest) = (self.k_bond, self.rest_length);
        bond_pulls(positions, k, rest, &mut self.pull, &mut self.length);
        for (i, (f, &r)) in self.pull.iter().zip(&self.length).enumerate() {
            if r != 0.0 {
                forces[i] += f;
                forces[i + 1] -= f;
            }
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

    /// The forces equal the one-bond-at-a-time definition (`b·(k(r − L)/r)` with nalgebra's
    /// `norm`, added to bead k and taken from bead k + 1, coincident beads skipped) bit for
    /// bit, on a random chain with a coincident pair and a signed zero.
    #[test]
    fn forces_are_the_bond_by_bond_sums() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let mut x: Vec<Vec2> = (0..29)
            .map(|_| Vec2::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)))
            .collect();
        x[5] = x[4];
        x[9] = Vec2::new(-0.0, 0.0);
        let mut bonds = Bonds::new(2.0e4, 0.5);
        let start: Vec<Vec2> = (0..29).map(|i| Vec2::new(-0.0, i as f64 * 0.1)).collect();
        let mut got = start.clone();
        bonds.add_forces(&x, &mut got);
        let mut want = start;
        for k in 0..28 {
            let b = x[k + 1] - x[k];
            let r = b.norm();
            if r == 0.0 {
                continue;
            }
            let f = b * (2.0e4 * (r - 0.5) / r);
            want[k] += f;
            want[k + 1] -= f;
        }
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(
                [g.x.to_bits(), g.y.to_bits()],
                [w.x.to_bits(), w.y.to_bits()]
            );
        }
    }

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
