//! Harmonic bending `U_b = κ_b/2 Σ_{j=2}^{N−1} (θ_j − π)²` (Methods), θ_j the angle at bead j
//! between its neighbours. Continuum limit: `B ≈ σκ_b/2` for bonds σ/2.
//!
//! `θ_j − π` is computed as the signed turning angle `ψ_j = atan2(b₁ × b₂, b₁ · b₂)` between
//! consecutive bond vectors instead of via `acos`: the gradient of `acos` is singular exactly at
//! the straight configuration (θ = π), which is where every run starts, whereas `atan2` is smooth
//! there and gives a zero force without a 0/0.

use super::Effect;
use crate::libm4::atan2::atan2_4;
use crate::simulate::Vec2;
use crate::simulate::banded::{BlockBand, Mat2};

#[derive(Debug, Clone)]
pub struct Bending {
    kappa_b: f64,
    bond_length: f64,
    /// Per bond k: `∂ angle(b_k)/∂b_k`.
    grad: Vec<Vec2>,
    /// Per bead: turning angle ψ (0 at the two ends).
    psi: Vec<f64>,
}

impl Bending {
    pub fn new(kappa_b: f64, bond_length: f64) -> Self {
        Self {
            kappa_b,
            bond_length,
            grad: Vec::new(),
            psi: Vec::new(),
        }
    }
}

/// Signed turning angle between bonds `b1 = x_j − x_{j−1}` and `b2 = x_{j+1} − x_j`.
#[inline]
fn turning_angle(b1: Vec2, b2: Vec2) -> f64 {
    let (cross, dot) = cross_and_dot(b1, b2);
    cross.atan2(dot)
}

/// `(b1 × b2, b1 · b2)`, whose `atan2` is the turning angle.
#[inline]
fn cross_and_dot(b1: Vec2, b2: Vec2) -> (f64, f64) {
    (b1.x * b2.y - b1.y * b2.x, b1.dot(&b2))
}

/// `∂ angle(b)/∂b = (−b_y, b_x)/|b|²`: the definition `bond_angle_gradients` is tested
/// against.
#[cfg(test)]
fn angle_gradient(b: Vec2) -> Vec2 {
    let n2 = b.norm_squared();
    if n2 == 0.0 {
        Vec2::zeros()
    } else {
        Vec2::new(-b.y, b.x) / n2
    }
}

crate::libm4::avx2_or_baseline! {
    /// `angle_gradient` of every bond b_k = x_{k+1} − x_k, without a branch so that it
    /// vectorises: two divisions per bond, every step, four lanes at a time where the CPU has
    /// AVX2, the same bits (`vector_gradients_are_angle_gradient`).
    fn bond_angle_gradients(positions: &[Vec2], out: &mut [Vec2]) {
        for (g, w) in out.iter_mut().zip(positions.windows(2)) {
            let (bx, by) = (w[1].x - w[0].x, w[1].y - w[0].y);
            let n2 = bx * bx + by * by;
            let (gx, gy) = (-by / n2, bx / n2);
            let keep = n2 != 0.0;
            g.x = if keep { gx } else { 0.0 };
            g.y = if keep { gy } else { 0.0 };
        }
    }
}

/// Hessian of `angle(b)` with respect to `b`: `∂g/∂b` for `g = (−b_y, b_x)/q`, `q = |b|²`,
/// `= [[2b_x b_y, b_y² − b_x²], [b_y² − b_x², −2b_x b_y]]/q²` (symmetric, traceless).
#[inline]
fn angle_hessian(b: Vec2) -> Mat2 {
    let q = b.norm_squared();
    if q == 0.0 {
        return Mat2::zeros();
    }
    let (xy, d) = (2.0 * b.x * b.y, b.y * b.y - b.x * b.x);
    Mat2::new(xy, d, d, -xy) / (q * q)
}

impl Bending {
    /// Fills `grad` (per bond) and `psi` (per bead, 0 at the ends) for `positions`.
    fn angles(&mut self, positions: &[Vec2]) {
        self.grad.clear();
        self.grad
            .resize(positions.len().saturating_sub(1), Vec2::zeros());
        bond_angle_gradients(positions, &mut self.grad);
        self.psi.clear();
        self.psi.push(0.0);
        // Four joints at a time (`atan2_4`: libm's bits in ≈ 60 % of the time of four calls,
        // `cargo bench --bench simulate`; libm's atan2 was 7 % of a cold workflow run).
        let mut joints = positions
            .windows(3)
            .map(|w| cross_and_dot(w[1] - w[0], w[2] - w[1]));
        loop {
            let mut four = [(0.0, 1.0); 4];
            let mut filled = 0;
            for (slot, joint) in four.iter_mut().zip(&mut joints) {
                *slot = joint;
                filled += 1;
            }
            if filled == 0 {
                break;
            }
            let psi = atan2_4(four.map(|j| j.0), four.map(|j| j.1));
            self.psi.extend_from_slice(&psi[..filled]);
        }
        self.psi.push(0.0);
    }
}

impl Effect for Bending {
    fn name(&self) -> &'static str {
        "bending"
    }

    /// Gather form, one bead at a time without scattered writes: with `g_k = ∂angle(b_k)/∂b_k`
    /// (bond k from bead k to k+1), `∂ψ_j/∂x_{j+1} = g_j`, `∂ψ_j/∂x_{j−1} = g_{j−1}` and
    /// `∂ψ_j/∂x_j = −g_{j−1} − g_j`, so `F_i = κ_b [g_{i−1}(ψ_i − ψ_{i−1}) + g_i(ψ_i − ψ_{i+1})]`
    /// with ψ = 0 at the ends. Each bond's gradient and each angle is computed once.
    fn add_forces(&mut self, positions: &[Vec2], forces: &mut [Vec2]) {
        let n = positions.len();
        if n < 3 {
            return;
        }
        self.angles(positions);
        let (g, psi, k) = (&self.grad, &self.psi, self.kappa_b);
        forces[0] += g[0] * (k * (psi[0] - psi[1]));
        for i in 1..n - 1 {
            forces[i] += (g[i - 1] * (psi[i] - psi[i - 1]) + g[i] * (psi[i] - psi[i + 1])) * k;
        }
        forces[n - 1] += g[n - 2] * (k * (psi[n - 1] - psi[n - 2]));
    }

    fn energy(&self, positions: &[Vec2]) -> Option<f64> {
        Some(
            positions
                .windows(3)
                .map(|w| 0.5 * self.kappa_b * turning_angle(w[1] - w[0], w[2] - w[1]).powi(2))
                .sum(),
        )
    }

    /// Linearised about a straight chain, `ψ_j ≈ (y_{j+1} − 2y_j + y_{j−1})/a`, so the Hessian
    /// is `κ_b/a² DᵀD` with D the second-difference operator, `‖D‖² ≤ 16`.
    fn stiffness(&self) -> f64 {
        16.0 * self.kappa_b / (self.bond_length * self.bond_length)
    }

    fn implicit(&self) -> bool {
        true
    }

    /// `J = −κ_b Σ_j [∇ψ_j ∇ψ_jᵀ + ψ_j ∇²ψ_j]`. The first (Gauss–Newton) part couples the three
    /// beads of joint j through `v = (g_{j−1}, −g_{j−1} − g_j, g_j)`; in the second, bond k
    /// enters ψ_k as `+angle(b_k)` and ψ_{k+1} as `−angle(b_k)`, so it sums to
    /// `Σ_k (ψ_k − ψ_{k+1}) ∇²angle(b_k)`, each term `±H(b_k)` on the blocks of beads k, k+1.
    fn add_jacobian(&mut self, positions: &[Vec2], jac: &mut BlockBand) {
        let n = positions.len();
        if n < 3 {
            return;
        }
        self.angles(positions);
        let (g, psi, k) = (&self.grad, &self.psi, self.kappa_b);
        for j in 1..n - 1 {
            let v = [g[j - 1], -g[j - 1] - g[j], g[j]];
            for (a, va) in v.iter().enumerate() {
                for (b, vb) in v.iter().enumerate() {
                    jac.add(j - 1 + a, j - 1 + b, &(va * vb.transpose() * -k));
                }
            }
        }
        for (bond, w) in positions.windows(2).enumerate() {
            let c = psi[bond] - psi[bond + 1];
            if c == 0.0 {
                continue;
            }
            let h = angle_hessian(w[1] - w[0]) * (-k * c);
            jac.add(bond, bond, &h);
            jac.add(bond + 1, bond + 1, &h);
            jac.add(bond, bond + 1, &-h);
            jac.add(bond + 1, bond, &-h);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bonds' angle gradients from the vector path equal `angle_gradient` bit for bit,
    /// with a zero-length bond and signed zeros among random ones.
    #[test]
    fn vector_gradients_are_angle_gradient() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        let mut x: Vec<Vec2> = (0..31)
            .map(|_| Vec2::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)))
            .collect();
        x[7] = x[6];
        x[12] = Vec2::new(0.0, -0.0);
        x[13] = Vec2::new(-0.0, 0.0);
        let mut got = vec![Vec2::zeros(); 30];
        bond_angle_gradients(&x, &mut got);
        for (k, g) in got.iter().enumerate() {
            let w = angle_gradient(x[k + 1] - x[k]);
            assert_eq!(
                [g.x.to_bits(), g.y.to_bits()],
                [w.x.to_bits(), w.y.to_bits()],
                "{k}"
            );
        }
    }

    /// The forces equal the joint-by-joint definition (libm's `atan2` for each turning
    /// angle, `angle_gradient` for each bond, the gather sum of `add_forces`' doc) bit for
    /// bit, on chains of 3 to 31 beads (vector tails of every length) with coincident beads,
    /// straight runs and signed zeros in the forces they add to.
    #[test]
    fn forces_are_the_joint_by_joint_sums() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        for n in [3, 4, 5, 6, 7, 8, 9, 31] {
            let mut x: Vec<Vec2> = (0..n)
                .map(|i| Vec2::new(0.5 * i as f64, rng.random_range(-0.2..0.2)))
                .collect();
            if n > 6 {
                x[4] = x[3];
                x[6].y = x[5].y;
            }
            let start: Vec<Vec2> = (0..n).map(|i| Vec2::new(-0.0, 0.1 * i as f64)).collect();
            let mut got = start.clone();
            Bending::new(7.0, 0.5).add_forces(&x, &mut got);
            let g: Vec<Vec2> = x.windows(2).map(|w| angle_gradient(w[1] - w[0])).collect();
            let mut psi = vec![0.0; n];
            for j in 1..n - 1 {
                psi[j] = turning_angle(x[j] - x[j - 1], x[j + 1] - x[j]);
            }
            let k = 7.0;
            let mut want = start;
            want[0] += g[0] * (k * (psi[0] - psi[1]));
            for i in 1..n - 1 {
                want[i] += (g[i - 1] * (psi[i] - psi[i - 1]) + g[i] * (psi[i] - psi[i + 1])) * k;
            }
            want[n - 1] += g[n - 2] * (k * (psi[n - 1] - psi[n - 2]));
            for (i, (a, b)) in got.iter().zip(&want).enumerate() {
                assert_eq!(
                    [a.x.to_bits(), a.y.to_bits()],
                    [b.x.to_bits(), b.y.to_bits()],
                    "n={n} bead {i}"
                );
            }
        }
    }

    #[test]
    fn force_is_minus_gradient_and_zero_when_straight() {
        let mut bending = Bending::new(7.0, 0.5);
        let x = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(0.5, 0.05),
            Vec2::new(0.95, 0.3),
            Vec2::new(1.3, 0.7),
        ];
        let mut f = vec![Vec2::zeros(); 4];
        bending.add_forces(&x, &mut f);
        let h = 1e-6;
        for i in 0..4 {
            for d in 0..2 {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[i][d] += h;
                xm[i][d] -= h;
                let fd = -(bending.energy(&xp).unwrap() - bending.energy(&xm).unwrap()) / (2.0 * h);
                assert!(
                    (fd - f[i][d]).abs() < 1e-4,
                    "bead {i} dim {d}: {fd} vs {}",
                    f[i][d]
                );
            }
        }
        let straight: Vec<Vec2> = (0..5).map(|i| Vec2::new(0.5 * i as f64, 0.0)).collect();
        let mut f = vec![Vec2::zeros(); 5];
        bending.add_forces(&straight, &mut f);
        assert!(f.iter().all(|v| v.norm() == 0.0));
    }

    #[test]
    fn energy_matches_the_continuum_bending_modulus() {
        // A circular arc of radius R has continuum energy B L /(2R²) with B = σκ_b/2 (Methods
        // mapping); the discrete energy with turning angle a/R per joint must agree.
        let (kappa_b, a, radius, n) = (3.0, 0.5, 20.0, 101);
        let x: Vec<Vec2> = (0..n)
            .map(|i| {
                let phi = i as f64 * a / radius;
                Vec2::new(radius * phi.sin(), radius * (1.0 - phi.cos()))
            })
            .collect();
        let discrete = Bending::new(kappa_b, a).energy(&x).unwrap();
        let sigma = 2.0 * a;
        let continuum = 0.5 * (sigma * kappa_b / 2.0) * ((n - 1) as f64 * a) / radius.powi(2);
        assert!(
            (discrete - continuum).abs() / continuum < 0.02,
            "{discrete} vs {continuum}"
        );
    }
}
