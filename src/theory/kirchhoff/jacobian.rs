//! The analytic Jacobian J = ∂φ_t/∂φ of the discrete Kirchhoff right-hand side, applied in O(n).
//!
//! # Derivation
//! Notation of `grid.rs`: c = cos φ, s = sin φ, C, S their diagonal matrices, K = (hW)⁻¹ the
//! tridiagonal Green's operator, r(φ) = D²φ − ΓT(φ) with T_i = Σ_j Q_ij sin(φ_j − φ_i) (Q the
//! tail quadrature: 3h/8 on the diagonal, 9h/8 on the first super-diagonal, h beyond; h/2 in
//! the last row, from the ghost g_{n+1} = g_n). The right-hand side x = φ_t solves
//!
//! K a = C x,  K b = S x,  C a + S b = r(φ)        (a, b auxiliary; K is constant).
//!
//! Linearise at (φ, x, a, b) in the direction v = δφ (δC = −S·v, δS = C·v). With the normal
//! component q = −S a + C b (the `q` of the right-hand side) the last relation gives
//! C δa + S δb = (∂r/∂φ) v − q∘v =: ρ, and the first two
//! K δa = C δx − S(x∘v),  K δb = S δx + C(x∘v). In the local frame δp = C δa + S δb (= ρ),
//! δq = −S δa + C δb, i.e. δa = Cρ − S δq, δb = Sρ + C δq; projecting the K-relations on the
//! tangent and the normal (C·first + S·second, −S·first + C·second) and writing
//! P = CKC + SKS = K∘cos(φ_i − φ_j), N = SKC − CKS = K∘sin(φ_i − φ_j) — both *tridiagonal*,
//! only nearest neighbours enter, as in the right-hand side — leaves
//!
//! J v = δx = P ρ + N δq,   P δq = N ρ + x∘v,   ρ = (∂r/∂φ) v − q∘v.
//!
//! (At v-independent level the same projection gives the right-hand side itself:
//! x = P r + N q, P q = N r, see `grid.rs`.) The derivative of the tail integral is
//! (∂T/∂φ v)_i = Σ_j Q_ij cos(φ_j − φ_i)(v_j − v_i)
//!             = h Z_i + (h/8)(3v_i + cos(φ_i − φ_{i+1}) v_{i+1}) − τ_i v_i,
//! with Z_i = c_i A_i + s_i B_i, A_i = Σ_{j>i} c_j v_j, B_i = Σ_{j>i} s_j v_j (tail sums, one
//! O(n) sweep) and τ_i = Σ_j Q_ij cos(φ_j − φ_i) = c_i(Qc)_i + s_i(Qs)_i; in the last row the
//! local term is (h/2)v_n. So J v costs one tridiagonal solve and three sweeps: O(n), and
//! every ingredient (c, s, neighbour cosines and sines, q, x, τ) is known from one evaluation of
//! the right-hand side. J itself is dense (K⁻¹ and the tail sums are); it is never formed, except
//! by [`FrozenJacobian::dense`] for tests.
//!
//! The Rosenbrock stage built on these relations is in `stage.rs`. The derivation is the chain
//! rule applied to the implicit relation G(φ) φ_t = r(φ) (G = CWC + SWS, Methods "Numerics and
//! fitting"); it is checked against central finite differences of `Discretisation::rhs` in the
//! tests below.

// Index loops are kept where neighbouring entries (stencils, matrix rows) are read together.
#![allow(clippy::needless_range_loop)]

use super::grid::{Discretisation, Workspace};

/// The state at which J is frozen: everything J v needs, from one right-hand-side evaluation.
#[derive(Clone, Debug)]
pub struct FrozenJacobian {
    pub(super) d: Discretisation,
    pub(super) c: Vec<f64>,
    pub(super) s: Vec<f64>,
    /// cos(φ_i − φ_{i+1}) and sin(φ_i − φ_{i+1}) for i < n − 1 (1 and 0 in the last slot).
    pub(super) cos_next: Vec<f64>,
    pub(super) sin_next: Vec<f64>,
    /// x = φ_t at the frozen state.
    pub(super) x: Vec<f64>,
    /// Normal component q of the auxiliary field (P q = N r).
    pub(super) q: Vec<f64>,
    /// τ_i = Σ_j Q_ij cos(φ_j − φ_i).
    pub(super) tau: Vec<f64>,
    ws: Workspace,
    rho: Vec<f64>,
    dq: Vec<f64>,
    pivots: Vec<f64>,
}

impl FrozenJacobian {
    pub fn new(d: &Discretisation) -> Self {
        let n = d.n;
        FrozenJacobian {
            d: d.clone(),
            c: vec![0.0; n],
            s: vec![0.0; n],
            cos_next: vec![1.0; n],
            sin_next: vec![0.0; n],
            x: vec![0.0; n],
            q: vec![0.0; n],
            tau: vec![0.0; n],
            ws: Workspace::new(n),
            rho: vec![0.0; n],
            dq: vec![0.0; n],
            pivots: vec![0.0; n],
        }
    }

    pub fn n(&self) -> usize {
        self.d.n
    }

    /// Freezes J at φ (one right-hand-side evaluation plus one O(n) sweep for τ).
    pub fn freeze(&mut self, phi: &[f64]) {
        let n = self.d.n;
        let h = self.d.h();
        self.d.rhs(phi, &mut self.x, &mut self.ws);
        self.c.copy_from_slice(&self.ws.c);
        self.s.copy_from_slice(&self.ws.s);
        self.q.copy_from_slice(&self.ws.q);
        for i in 0..n {
            if i + 1 < n {
                self.cos_next[i] = self.ws.upper[i];
                self.sin_next[i] = self.s[i] * self.c[i + 1] - self.c[i] * self.s[i + 1];
            } else {
                self.cos_next[i] = 1.0;
                self.sin_next[i] = 0.0;
            }
        }
        // τ_i = c_i (Qc)_i + s_i (Qs)_i, the tail quadrature of grid.rs.
        let (mut tail_s, mut tail_c) = (0.0, 0.0);
        for i in (0..n).rev() {
            let (sn, cn) = if i + 1 < n {
                (self.s[i + 1], self.c[i + 1])
            } else {
                (self.s[i], self.c[i])
            };
            let int_s = h * tail_s + 0.125 * h * (3.0 * self.s[i] + sn);
            let int_c = h * tail_c + 0.125 * h * (3.0 * self.c[i] + cn);
            self.tau[i] = self.c[i] * int_c + self.s[i] * int_s;
            tail_s += self.s[i];
            tail_c += self.c[i];
        }
    }

    /// φ_t at the frozen state.
    pub fn rhs_value(&self) -> &[f64] {
        &self.x
    }

    /// P_ii (P = K∘cos(φ_i − φ_j)).
    pub(super) fn p_diag(&self, i: usize) -> f64 {
        let h = self.d.h();
        self.d.k_diag(i) / (h * h)
    }

    /// P_{i,i+1} = P_{i+1,i}.
    pub(super) fn p_next(&self, i: usize) -> f64 {
        let h = self.d.h();
        -self.cos_next[i] / (h * h)
    }

    /// N_{i,i+1} = −N_{i+1,i} (N = K∘sin(φ_i − φ_j)).
    pub(super) fn n_next(&self, i: usize) -> f64 {
        let h = self.d.h();
        -self.sin_next[i] / (h * h)
    }

    /// ρ = (∂r/∂φ) v − q∘v (see the module doc).
    fn rho(&self, v: &[f64], rho: &mut [f64]) {
        let n = self.d.n;
        let h = self.d.h();
        let g = self.d.gamma;
        let inv_h2 = 1.0 / (h * h);
        let (mut tail_a, mut tail_b) = (0.0, 0.0);
        for i in (0..n).rev() {
            let z = self.c[i] * tail_a + self.s[i] * tail_b;
            let local = if i + 1 < n {
                0.125 * h * (3.0 * v[i] + self.cos_next[i] * v[i + 1])
            } else {
                0.5 * h * v[i]
            };
            let left = if i > 0 { v[i - 1] } else { v[0] };
            let right = if i + 1 < n { v[i + 1] } else { v[n - 1] };
            let d2 = (left - 2.0 * v[i] + right) * inv_h2;
            rho[i] = d2 - g * (h * z + local - self.tau[i] * v[i]) - self.q[i] * v[i];
            tail_a += self.c[i] * v[i];
            tail_b += self.s[i] * v[i];
        }
    }

    /// out = J v in O(n).
    pub fn apply(&mut self, v: &[f64], out: &mut [f64]) {
        let n = self.d.n;
        let mut rho = std::mem::take(&mut self.rho);
        let mut dq = std::mem::take(&mut self.dq);
        let mut piv = std::mem::take(&mut self.pivots);
        self.rho(v, &mut rho);
        // P δq = N ρ + x∘v by the Thomas algorithm (P is symmetric and diagonally dominant).
        for i in 0..n {
            let mut b = self.x[i] * v[i];
            if i > 0 {
                b -= self.n_next(i - 1) * rho[i - 1];
            }
            if i + 1 < n {
                b += self.n_next(i) * rho[i + 1];
            }
            let mut d = self.p_diag(i);
            if i > 0 {
                let m = self.p_next(i - 1) * piv[i - 1];
                d -= m * self.p_next(i - 1);
                b -= m * dq[i - 1];
            }
            piv[i] = 1.0 / d;
            dq[i] = b;
        }
        dq[n - 1] *= piv[n - 1];
        for i in (0..n.saturating_sub(1)).rev() {
            dq[i] = (dq[i] - self.p_next(i) * dq[i + 1]) * piv[i];
        }
        for i in 0..n {
            let mut y = self.p_diag(i) * rho[i];
            if i > 0 {
                y += self.p_next(i - 1) * rho[i - 1] - self.n_next(i - 1) * dq[i - 1];
            }
            if i + 1 < n {
                y += self.p_next(i) * rho[i + 1] + self.n_next(i) * dq[i + 1];
            }
            out[i] = y;
        }
        self.rho = rho;
        self.dq = dq;
        self.pivots = piv;
    }

    /// J as a dense matrix, column by column (O(n²); the test and dense-path reference).
    pub fn dense(&mut self) -> nalgebra::DMatrix<f64> {
        let n = self.d.n;
        let mut j = nalgebra::DMatrix::zeros(n, n);
        let mut e = vec![0.0; n];
        let mut col = vec![0.0; n];
        for k in 0..n {
            e[k] = 1.0;
            self.apply(&e, &mut col);
            e[k] = 0.0;
            for i in 0..n {
                j[(i, k)] = col[i];
            }
        }
        j
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bent(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let s = (i as f64 + 0.5) / n as f64;
                1.3 * (1.0 - s).powi(3) + 0.2 * (5.0 * s).sin() + 0.4
            })
            .collect()
    }

    /// The analytic Jacobian equals central finite differences of the O(n) right-hand side,
    /// δ = 1e-6: max |J − J_fd| ≤ 1e-6 · max |J| (the central-difference truncation error
    /// δ²·f''' and rounding ε·|f|/δ are both ~1e-10 relative here; 1e-6 leaves room for the
    /// bending scale |J| ~ 16/h⁴).
    #[test]
    fn analytic_jacobian_matches_finite_differences() {
        for &(n, gamma) in &[(5usize, 40.0), (16, 250.0), (64, 3000.0), (64, 22_000.0)] {
            let d = Discretisation::new(n, gamma);
            let phi = bent(n);
            let mut fj = FrozenJacobian::new(&d);
            fj.freeze(&phi);
            let j = fj.dense();
            let scale = j.amax();
            let mut ws = Workspace::new(n);
            let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
            let delta = 1e-6;
            let mut worst = 0.0f64;
            for k in 0..n {
                let mut p = phi.clone();
                p[k] += delta;
                d.rhs(&p, &mut fp, &mut ws);
                p[k] -= 2.0 * delta;
                d.rhs(&p, &mut fm, &mut ws);
                for i in 0..n {
                    let fd = (fp[i] - fm[i]) / (2.0 * delta);
                    worst = worst.max((fd - j[(i, k)]).abs());
                }
            }
            eprintln!(
                "n={n} Γ={gamma}: max|J − J_fd| / max|J| = {:e}",
                worst / scale
            );
            assert!(
                worst <= 1e-6 * scale,
                "n={n} Γ={gamma}: {worst:e} vs {scale:e}"
            );
        }
    }

    /// A rigid rotation is neutral for every state: J·1 = 0.
    #[test]
    fn rigid_rotation_is_in_the_kernel() {
        let n = 32;
        let d = Discretisation::new(n, 500.0);
        let mut fj = FrozenJacobian::new(&d);
        fj.freeze(&bent(n));
        let mut out = vec![1.0; n];
        fj.apply(&vec![1.0; n], &mut out);
        let scale = fj.dense().amax();
        assert!(out.iter().all(|x| x.abs() < 1e-12 * scale), "{out:?}");
    }
}
