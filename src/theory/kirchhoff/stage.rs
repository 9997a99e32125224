//! The O(n) solve of a Rosenbrock stage (I − εJ) k = g, ε = γh, for the Kirchhoff Jacobian
//! J of `jacobian.rs`.
//!
//! # Why the stage is banded
//! J is dense, but it is defined through relations that are all local (`jacobian.rs`):
//! J k = P ρ + N δq with P δq = N ρ + x∘k and ρ = (∂r/∂φ)k − q∘k, where P, N are tridiagonal
//! (the Green's operator K, rotated into the local frame) and the only non-local part of ρ is
//! the pair of tail sums A_i = Σ_{j>i} c_j k_j, B_i = Σ_{j>i} s_j k_j, which obey the
//! two-term recurrences A_i = A_{i+1} + c_{i+1}k_{i+1}, A_{n−1} = 0. The stage says
//! J k = (k − g)/ε; instead of applying the dense J = (P + N P⁻¹ N)(∂r/∂φ − q) + N P⁻¹ X,
//! multiply through by the rotated Green's operator 𝔅 = [[P, N], [−N, P]] (block tridiagonal,
//! 𝔅[ρ; δq] = [J k; X k]) — that is, keep ρ, δq and the tail sums as unknowns. Then
//! (I − εJ)k = g becomes a system for u_i = (k, ρ, δq, A, B)_i in which equation block i
//! touches only nodes i−1, i, i+1:
//!
//! ```text
//! E1  k_i − ε(Pρ)_i − ε(Nδq)_i                                   = g_i
//! E2  (Pδq)_i − (Nρ)_i − x_i k_i                                   = 0
//! E3  ρ_i − (D²k)_i + Γ[h(c_iA_i + s_iB_i) + (h/8)(3k_i + cos(φ_i−φ_{i+1})k_{i+1}) − τ_i k_i]
//!         + q_i k_i                                                = 0
//! E4  A_i − A_{i+1} − c_{i+1} k_{i+1}                              = 0   (A_{n−1} = 0)
//! E5  B_i − B_{i+1} − s_{i+1} k_{i+1}                              = 0   (B_{n−1} = 0)
//! ```
//! — block tridiagonal with 5×5 blocks, A_i u_{i−1} + D_i u_i + C_i u_{i+1} = (g_i, 0, 0, 0, 0).
//! Only the k, ρ, δq columns of A_i are non-zero. It is solved by block elimination from the
//! tail to the head (the direction of the tail sums): D'_{n−1} = D_{n−1},
//! D'_i = D_i − C_i X_{i+1}, X_i = D'_i⁻¹ A_i (5×3), then y_i = D'_i⁻¹(r_i − C_i y_{i+1}) and
//! u_0 = y_0, u_i = y_i − X_i u_{i−1} — the block Thomas algorithm (Golub & Van Loan,
//! *Matrix Computations*, 4th ed., §4.5.1), each D'_i factorised by LU with partial pivoting
//! (a 5×5 LU written out as nalgebra's, after row equilibration), and D'_i⁻¹C_i, D'_i⁻¹e₀ kept so that a
//! solve is two small matrix–vector products per node (~40 multiply-adds). Factorisation and
//! solve are O(n), against O(n³) and O(n²) for the dense LU of I − εJ they replace.
//!
//! Pivoting is only within blocks; the tests check the result against the dense LU of
//! I − εJ over twelve decades of ε (the stiff regime ε·16/h⁴ ≫ 1 and the non-stiff one),
//! and every factorisation is checked for finite, non-singular pivots.

// Index loops are kept where neighbouring entries (stencils, matrix rows) are read together.
#![allow(clippy::needless_range_loop)]

use super::grid::Discretisation;
use super::jacobian::FrozenJacobian;
use crate::theory::TheoryError;

/// LU factorisation with partial pivoting of one 5×5 block, written out: the operations of
/// nalgebra 0.35's `LU::new` and `LU::solve` one by one, in their order (pivot = first
/// largest |entry|, multipliers by the reciprocal pivot, column-oriented triangular solves),
/// so the factors are bit-identical to the generic nalgebra code it replaced, at a fraction
/// of its cost (the generic code's views, clones and per-column dispatch dominated a
/// factorisation, ~25 % of a library). `factorisation_matches_nalgebra_lu` checks it.
struct Lu5 {
    /// L (unit, below the diagonal) and U, rows permuted.
    m: [[f64; 5]; 5],
    /// Row exchanged with row i at step i.
    pivots: [usize; 5],
}

impl Lu5 {
    /// `None` if a pivot column is all zero (nalgebra would skip it, leaving U singular).
    // Inlined so that it is compiled with the caller's target features (AVX2).
    #[inline(always)]
    fn new(mut m: [[f64; 5]; 5]) -> Option<Lu5> {
        let mut pivots = [0; 5];
        for i in 0..5 {
            let mut piv = i;
            let mut best = m[i][i].abs();
            for r in i + 1..5 {
                if m[r][i].abs() > best {
                    best = m[r][i].abs();
                    piv = r;
                }
            }
            pivots[i] = piv;
            let diag = m[piv][i];
            if diag == 0.0 {
                return None;
            }
            if piv != i {
                m.swap(i, piv);
            }
            let inv = 1.0 / diag;
            for r in i + 1..5 {
                m[r][i] *= inv;
            }
            for k in i + 1..5 {
                let p = m[i][k];
                for r in i + 1..5 {
                    m[r][k] -= p * m[r][i];
                }
            }
        }
        Some(Lu5 { m, pivots })
    }

    /// b ← A⁻¹ b for each of the columns of b, each column by `LU::solve`'s operations.
    #[inline(always)]
    fn solve<const M: usize>(&self, b: &mut [[f64; M]; 5]) {
        for i in 0..5 {
            if self.pivots[i] != i {
                b.swap(i, self.pivots[i]);
            }
        }
        for i in 0..4 {
            let coeff = b[i];
            for j in i + 1..5 {
                let l = self.m[j][i];
                for col in 0..M {
                    b[j][col] -= coeff[col] * l;
                }
            }
        }
        for i in (0..5).rev() {
            let diag = self.m[i][i];
            let coeff: [f64; M] = std::array::from_fn(|col| b[i][col] / diag);
            b[i] = coeff;
            for j in 0..i {
                let u = self.m[j][i];
                for col in 0..M {
                    b[j][col] -= coeff[col] * u;
                }
            }
        }
    }
}

/// Right sides per block solve in [`BandedStage::factorise`]: C's 5 columns, e₀, A's 3.
const RHS: usize = 9;

/// The banded stage solver: the frozen Jacobian and the block factors of I − εJ.
#[derive(Clone, Debug)]
pub struct BandedStage {
    pub jacobian: FrozenJacobian,
    /// X_i = D'_i⁻¹ A_i (5×3, columns k, ρ, δq of node i − 1); kept between factorisations only
    /// as scratch.
    x_blocks: Vec<[[f64; 3]; 5]>,
    /// Solve-time factors, row-major: D'_i⁻¹ C_i (5×5), the first three rows of X_i (3×3), and
    /// D'_i⁻¹ e₀ times E1's equilibration factor (5).
    dinv_c: Vec<[f64; 25]>,
    x_top: Vec<[f64; 9]>,
    dinv_e: Vec<[f64; 5]>,
    y: Vec<[f64; 5]>,
    eps: Option<f64>,
}

impl BandedStage {
    pub fn new(d: &Discretisation) -> Self {
        let n = d.n;
        BandedStage {
            jacobian: FrozenJacobian::new(d),
            x_blocks: vec![[[0.0; 3]; 5]; n],
            dinv_c: vec![[0.0; 25]; n],
            x_top: vec![[0.0; 9]; n],
            dinv_e: vec![[0.0; 5]; n],
            y: vec![[0.0; 5]; n],
            eps: None,
        }
    }

    /// Freezes J at φ; the next solve needs a new [`Self::factorise`].
    pub fn freeze(&mut self, phi: &[f64]) {
        self.jacobian.freeze(phi);
        self.eps = None;
    }

    /// Diagonal block D_i of node i.
    #[inline(always)]
    fn diagonal_block(&self, i: usize, eps: f64) -> [[f64; 5]; 5] {
        let j = &self.jacobian;
        let n = j.n();
        let h = j.d.h();
        let g = j.d.gamma;
        let inv_h2 = 1.0 / (h * h);
        let mut b = [[0.0; 5]; 5];
        let p = j.p_diag(i);
        b[0][0] = 1.0;
        b[0][1] = -eps * p;
        b[1][0] = -j.x[i];
        b[1][2] = p;
        // −D² with mirror ghosts: 2/h² inside, 1/h² at either end (0 for a single segment).
        let neighbours = usize::from(i > 0) + usize::from(i + 1 < n);
        let local = if i + 1 < n { 0.375 * h } else { 0.5 * h };
        b[2][0] = neighbours as f64 * inv_h2 + g * (local - j.tau[i]) + j.q[i];
        b[2][1] = 1.0;
        b[2][3] = g * h * j.c[i];
        b[2][4] = g * h * j.s[i];
        b[3][3] = 1.0;
        b[4][4] = 1.0;
        b
    }

    /// Coupling C_i of node i to node i + 1 (i < n − 1).
    #[inline(always)]
    fn upper_block(&self, i: usize, eps: f64) -> [[f64; 5]; 5] {
        let j = &self.jacobian;
        let h = j.d.h();
        let g = j.d.gamma;
        let (p, nn) = (j.p_next(i), j.n_next(i));
        let mut b = [[0.0; 5]; 5];
        b[0][1] = -eps * p;
        b[0][2] = -eps * nn;
        b[1][1] = -nn;
        b[1][2] = p;
        b[2][0] = -1.0 / (h * h) + g * 0.125 * h * j.cos_next[i];
        b[3][0] = -j.c[i + 1];
        b[3][3] = -1.0;
        b[4][0] = -j.s[i + 1];
        b[4][4] = -1.0;
        b
    }

    /// Coupling A_i of node i to the k, ρ, δq of node i − 1 (i > 0).
    #[inline(always)]
    fn lower_block(&self, i: usize, eps: f64) -> [[f64; 3]; 5] {
        let j = &self.jacobian;
        let h = j.d.h();
        // P_{i,i−1} = P_{i−1,i}, N_{i,i−1} = −N_{i−1,i}.
        let (p, nn) = (j.p_next(i - 1), -j.n_next(i - 1));
        let mut b = [[0.0; 3]; 5];
        b[0][1] = -eps * p;
        b[0][2] = -eps * nn;
        b[1][1] = -nn;
        b[1][2] = p;
        b[2][0] = -1.0 / (h * h);
        b
    }

    /// Factorises I − εJ (block elimination from the tail, see the module doc).
    pub fn factorise(&mut self, eps: f64) -> Result<(), TheoryError> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above).
            return unsafe { self.factorise_avx2(eps) };
        }
        self.factorise_body(eps)
    }

    /// [`Self::factorise`] compiled for AVX2; bit-identical (vector arithmetic rounds as
    /// scalar arithmetic does; no FMA is enabled and Rust never contracts).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn factorise_avx2(&mut self, eps: f64) -> Result<(), TheoryError> {
        self.factorise_body(eps)
    }

    #[inline(always)]
    fn factorise_body(&mut self, eps: f64) -> Result<(), TheoryError> {
        let n = self.jacobian.n();
        self.eps = None;
        if !(eps.is_finite() && eps > 0.0) {
            return Err(TheoryError::LinearAlgebra(format!(
                "stage factorisation needs ε = γh > 0, got {eps}"
            )));
        }
        let singular = |i: usize| {
            TheoryError::LinearAlgebra(format!("stage block {i} of {n} singular (ε = {eps:e})"))
        };
        for i in (0..n).rev() {
            let mut d = self.diagonal_block(i, eps);
            let mut c = if i + 1 < n {
                self.upper_block(i, eps)
            } else {
                [[0.0; 5]; 5]
            };
            let mut a = if i > 0 {
                self.lower_block(i, eps)
            } else {
                [[0.0; 3]; 5]
            };
            // Row equilibration: the five equations have entries of very different sizes
            // (1 and ε/h² in E1, 1/h² in E3), and pivoting across unscaled rows would mix them.
            let mut g_scale = 1.0;
            for row in 0..5 {
                // The largest |entry| of the row, as several short max chains: the maximum of
                // non-negative numbers (`f64::max` skipping NaN) does not depend on the order.
                let mut part = [0.0f64; 5];
                for k in 0..5 {
                    part[k] = part[k].max(d[row][k].abs()).max(c[row][k].abs());
                }
                for k in 0..3 {
                    part[k] = part[k].max(a[row][k].abs());
                }
                let big = part.into_iter().fold(0.0f64, f64::max);
                let scale = 1.0 / big;
                d[row].iter_mut().for_each(|x| *x *= scale);
                c[row].iter_mut().for_each(|x| *x *= scale);
                a[row].iter_mut().for_each(|x| *x *= scale);
                if row == 0 {
                    g_scale = scale;
                }
            }
            if i + 1 < n {
                let x = &self.x_blocks[i + 1];
                for row in 0..5 {
                    for col in 0..3 {
                        let mut cx = c[row][0] * x[0][col];
                        for k in 1..5 {
                            cx += c[row][k] * x[k][col];
                        }
                        d[row][col] -= cx;
                    }
                }
            }
            let lu = Lu5::new(d).ok_or_else(|| singular(i))?;
            let smallest = (0..5)
                .map(|k| lu.m[k][k].abs())
                .fold(f64::INFINITY, f64::min);
            if !(smallest.is_finite() && smallest > 0.0) {
                return Err(singular(i));
            }
            // The right sides D'⁻¹ is needed for — C's five columns, g_scale·e₀, A's three
            // columns — solved together (each column's operations as alone, all columns at
            // once, which vectorises).
            let mut b = [[0.0; RHS]; 5];
            for row in 0..5 {
                b[row][..5].copy_from_slice(&c[row]);
                b[row][5] = if row == 0 { g_scale } else { 0.0 };
                b[row][6..].copy_from_slice(&a[row]);
            }
            lu.solve(&mut b);
            for row in 0..5 {
                self.dinv_c[i][5 * row..5 * row + 5].copy_from_slice(&b[row][..5]);
                self.dinv_e[i][row] = b[row][5];
            }
            if i > 0 {
                let mut x = [[0.0; 3]; 5];
                for row in 0..5 {
                    x[row].copy_from_slice(&b[row][6..]);
                }
                for row in 0..3 {
                    self.x_top[i][3 * row..3 * row + 3].copy_from_slice(&x[row]);
                }
                self.x_blocks[i] = x;
            }
        }
        self.eps = Some(eps);
        Ok(())
    }

    /// k = (I − εJ)⁻¹ g with the current factorisation: y_i = g_i D'_i⁻¹e₀ − D'_i⁻¹C_i y_{i+1}
    /// from the tail, then (k, ρ, δq)_i = y_i − X_i (k, ρ, δq)_{i−1} from the head.
    pub fn solve(&mut self, g: &[f64], k: &mut [f64]) -> Result<(), TheoryError> {
        let n = self.jacobian.n();
        if self.eps.is_none() || g.len() != n || k.len() != n {
            return Err(TheoryError::LinearAlgebra(
                "stage solve before factorisation (or wrong length)".into(),
            ));
        }
        let mut next = [0.0; 5];
        for i in (0..n).rev() {
            let (dc, de) = (&self.dinv_c[i], &self.dinv_e[i]);
            let mut y = [0.0; 5];
            for row in 0..5 {
                let mut v = de[row] * g[i];
                for col in 0..5 {
                    v -= dc[5 * row + col] * next[col];
                }
                y[row] = v;
            }
            self.y[i] = y;
            next = y;
        }
        let mut prev = [self.y[0][0], self.y[0][1], self.y[0][2]];
        k[0] = prev[0];
        for i in 1..n {
            let (x, y) = (&self.x_top[i], &self.y[i]);
            let mut u = [0.0; 3];
            for row in 0..3 {
                u[row] = y[row]
                    - x[3 * row] * prev[0]
                    - x[3 * row + 1] * prev[1]
                    - x[3 * row + 2] * prev[2];
            }
            k[i] = u[0];
            prev = u;
        }
        Ok(())
    }
}

/// The solve-time factors of L banded stages, interleaved lane by lane (node i, entry e:
/// `[lane]`), so that [`Self::solve`] does every operation for all lanes at once.
#[derive(Clone, Debug)]
pub struct LaneFactors<const L: usize> {
    n: usize,
    dinv_c: Vec<[[f64; L]; 25]>,
    x_top: Vec<[[f64; L]; 9]>,
    dinv_e: Vec<[[f64; L]; 5]>,
    g: Vec<[f64; L]>,
    y: Vec<[[f64; L]; 5]>,
}

impl<const L: usize> LaneFactors<L> {
    pub fn new(n: usize) -> Self {
        LaneFactors {
            n,
            dinv_c: vec![[[0.0; L]; 25]; n],
            x_top: vec![[[0.0; L]; 9]; n],
            dinv_e: vec![[[0.0; L]; 5]; n],
            g: vec![[0.0; L]; n],
            y: vec![[[0.0; L]; 5]; n],
        }
    }

    /// Takes `stage`'s current factorisation as lane `lane`.
    pub fn load(&mut self, lane: usize, stage: &BandedStage) -> Result<(), TheoryError> {
        if stage.eps.is_none() || stage.jacobian.n() != self.n || lane >= L {
            return Err(TheoryError::LinearAlgebra(
                "lane factors from an unfactorised stage (or wrong size)".into(),
            ));
        }
        for i in 0..self.n {
            for e in 0..25 {
                self.dinv_c[i][e][lane] = stage.dinv_c[i][e];
            }
            for e in 0..9 {
                self.x_top[i][e][lane] = stage.x_top[i][e];
            }
            for e in 0..5 {
                self.dinv_e[i][e][lane] = stage.dinv_e[i][e];
            }
        }
        Ok(())
    }

    /// [`BandedStage::solve`] in every lane with the loaded factorisations: each lane goes
    /// through exactly the operations of `solve`, in the same order, so its k is bit-identical
    /// to `solve`'s (`lanes_equal_scalar_solve`). Why lanes: a node's 5×5 and 3×3 products
    /// are short dependent sums, and one stage leaves most of the core unused; with the lanes
    /// innermost and contiguous, every multiply and subtract is a vector operation over L
    /// independent stages.
    pub fn solve(&mut self, g: [&[f64]; L], k: [&mut [f64]; L]) -> Result<(), TheoryError> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above).
            return unsafe { self.solve_avx2(g, k) };
        }
        self.solve_body(g, k)
    }

    /// [`Self::solve`] compiled for AVX2 (four lanes, one vector); bit-identical, as vector
    /// arithmetic rounds as scalar arithmetic does (no FMA enabled, no contraction in Rust).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn solve_avx2(&mut self, g: [&[f64]; L], k: [&mut [f64]; L]) -> Result<(), TheoryError> {
        self.solve_body(g, k)
    }

    #[inline(always)]
    fn solve_body(&mut self, g: [&[f64]; L], k: [&mut [f64]; L]) -> Result<(), TheoryError> {
        let n = self.n;
        if n == 0 || g.iter().any(|g| g.len() != n) || k.iter().any(|k| k.len() != n) {
            return Err(TheoryError::LinearAlgebra(
                "lane stage solve with a wrong length".into(),
            ));
        }
        for i in 0..n {
            for l in 0..L {
                self.g[i][l] = g[l][i];
            }
        }
        let mut next = [[0.0; L]; 5];
        for i in (0..n).rev() {
            let (dc, de, gi) = (&self.dinv_c[i], &self.dinv_e[i], &self.g[i]);
            let mut y = [[0.0; L]; 5];
            for row in 0..5 {
                let mut v: [f64; L] = std::array::from_fn(|l| de[row][l] * gi[l]);
                for col in 0..5 {
                    for l in 0..L {
                        v[l] -= dc[5 * row + col][l] * next[col][l];
                    }
                }
                y[row] = v;
            }
            self.y[i] = y;
            next = y;
        }
        let mut prev = [self.y[0][0], self.y[0][1], self.y[0][2]];
        self.g[0] = prev[0];
        for i in 1..n {
            let (x, y) = (&self.x_top[i], &self.y[i]);
            let mut u = [[0.0; L]; 3];
            for row in 0..3 {
                for l in 0..L {
                    u[row][l] = y[row][l]
                        - x[3 * row][l] * prev[0][l]
                        - x[3 * row + 1][l] * prev[1][l]
                        - x[3 * row + 2][l] * prev[2][l];
                }
            }
            // g[i] is no longer needed: it takes k's node i.
            self.g[i] = u[0];
            prev = u;
        }
        for (l, k) in k.into_iter().enumerate() {
            for i in 0..n {
                k[i] = self.g[i][l];
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn bent(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let s = (i as f64 + 0.5) / n as f64;
                1.5 * (1.0 - s).powi(4) + 0.1 * (7.0 * s).cos()
            })
            .collect()
    }

    /// The banded stage solve agrees with the dense LU solve of I − εJ (J assembled from the
    /// same analytic Jacobian) for ε from 1e-14 to 1e-2, n = 2 … 256, small to large Γ.
    /// Tolerances: normwise backward error ‖Wk − g‖∞ / (‖W‖∞‖k‖∞ + ‖g‖∞) ≤ 1e-13 for n ≤ 64
    /// and ≤ 1e-12 at n = 256 (measured: ≤ 2.5e-14 and 3e-13, growing like n² through the
    /// tail sums and 1/h² stencils — ten decades below the integrator's tolerance; the dense LU
    /// reaches ~1e-15); forward agreement
    /// ‖k − k_dense‖∞ ≤ 1e-9 ‖k_dense‖∞ up to ε·16/h⁴ = 1e7, and ≤ 1e-7 beyond (there the
    /// condition number of W = I − εJ itself reaches ~1e8, which bounds either solve).
    #[test]
    fn banded_stage_matches_dense_solve() {
        for &(n, gamma) in &[
            (2usize, 50.0),
            (7, 120.0),
            (64, 35.0),
            (64, 22_000.0),
            (256, 1e3),
        ] {
            let d = Discretisation::new(n, gamma);
            let phi = bent(n);
            let mut stage = BandedStage::new(&d);
            stage.freeze(&phi);
            let j = stage.jacobian.dense();
            let g: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).sin() + 0.2).collect();
            let gv = DVector::from_vec(g.clone());
            for &eps in &[1e-14, 1e-11, 1e-9, 1e-7, 1e-5, 1e-2] {
                stage.factorise(eps).unwrap();
                let mut k = vec![0.0; n];
                stage.solve(&g, &mut k).unwrap();
                let w = DMatrix::identity(n, n) - &j * eps;
                let dense = w.clone().lu().solve(&gv).unwrap();
                let w_norm = w.row_iter().map(|r| r.abs().sum()).fold(0.0, f64::max);
                let backward =
                    |x: &DVector<f64>| (&w * x - &gv).amax() / (w_norm * x.amax() + gv.amax());
                let kv = DVector::from_vec(k.clone());
                let (b_banded, b_dense) = (backward(&kv), backward(&dense));
                let forward = (&kv - &dense).amax() / dense.amax();
                let stiffness = eps * 16.0 * (n as f64).powi(4);
                let tol = if stiffness <= 1e7 { 1e-9 } else { 1e-7 };
                let backward_tol = if n <= 64 { 1e-13 } else { 1e-12 };
                assert!(
                    b_banded <= backward_tol && b_dense <= 1e-13 && forward <= tol,
                    "n={n} Γ={gamma} ε={eps:e}: backward {b_banded:e} (dense {b_dense:e}), \
                     forward {forward:e}"
                );
            }
        }
    }

    #[test]
    fn solve_before_factorise_is_an_error() {
        let d = Discretisation::new(8, 100.0);
        let mut stage = BandedStage::new(&d);
        stage.freeze(&bent(8));
        let mut k = vec![0.0; 8];
        assert!(stage.solve(&[1.0; 8], &mut k).is_err());
        assert!(stage.factorise(-1.0).is_err());
    }
    /// Every lane of `LaneFactors::solve` is bit-identical to `solve` with the same factorisation.
    #[test]
    fn lanes_equal_scalar_solve() {
        let n = 64;
        let mut stages: Vec<BandedStage> = [35.0, 300.0, 22_000.0]
            .iter()
            .map(|&g| BandedStage::new(&Discretisation::new(n, g)))
            .collect();
        for (m, (st, eps)) in stages.iter_mut().zip([1e-9, 1e-6, 1e-3]).enumerate() {
            let phi: Vec<f64> = bent(n).iter().map(|p| p * (1.0 + 0.2 * m as f64)).collect();
            st.freeze(&phi);
            st.factorise(eps).unwrap();
        }
        let gs: Vec<Vec<f64>> = (0..3)
            .map(|m| {
                (0..n)
                    .map(|i| (0.3 * i as f64 + m as f64).sin() + 0.2)
                    .collect()
            })
            .collect();
        let mut lanes = LaneFactors::<3>::new(n);
        for (m, st) in stages.iter().enumerate() {
            lanes.load(m, st).unwrap();
        }
        // the dispatched solve (AVX2 where the CPU has it) and the portable body
        for portable in [false, true] {
            let mut outs = vec![vec![0.0; n]; 3];
            let [o0, o1, o2] = &mut outs[..] else {
                unreachable!()
            };
            let g = [&gs[0][..], &gs[1][..], &gs[2][..]];
            let k = [&mut o0[..], &mut o1[..], &mut o2[..]];
            if portable {
                lanes.solve_body(g, k).unwrap();
            } else {
                lanes.solve(g, k).unwrap();
            }
            for m in 0..3 {
                let mut k = vec![0.0; n];
                stages[m].solve(&gs[m], &mut k).unwrap();
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&outs[m]), bits(&k), "lane {m} portable {portable}");
            }
        }
        let unfactorised = BandedStage::new(&Discretisation::new(n, 50.0));
        assert!(lanes.load(0, &unfactorised).is_err());
    }
    /// The written-out 5×5 LU solves bit-identically to nalgebra's `LU` (the code it replaced)
    /// on blocks that need pivoting, with entries over many decades as the stage blocks have.
    #[test]
    fn factorisation_matches_nalgebra_lu() {
        for seed in 0..200u32 {
            let entry = |r: usize, c: usize| {
                let x = ((seed as f64 + 1.0) * (r as f64 * 7.3 + c as f64 * 1.9 + 0.5)).sin();
                let decade = ((seed as usize + 3 * r + c) % 9) as f64 - 4.0;
                if (seed as usize + r * c).is_multiple_of(5) {
                    0.0
                } else {
                    x * 10f64.powf(decade)
                }
            };
            let m: [[f64; 5]; 5] = std::array::from_fn(|r| std::array::from_fn(|c| entry(r, c)));
            let reference = nalgebra::Matrix5::from_fn(|r, c| m[r][c]).lu();
            let Some(lu) = Lu5::new(m) else {
                assert!(!reference.is_invertible(), "seed {seed}");
                continue;
            };
            let rhs = nalgebra::Vector5::from_fn(|r, _| (r as f64 + seed as f64).cos());
            let expected = reference.solve(&rhs).unwrap();
            let mut b: [[f64; 1]; 5] = std::array::from_fn(|r| [rhs[r]]);
            lu.solve(&mut b);
            for r in 0..5 {
                assert_eq!(
                    b[r][0].to_bits(),
                    expected[r].to_bits(),
                    "seed {seed} row {r}"
                );
            }
        }
    }
}
