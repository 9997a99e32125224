//! Method-of-lines discretisation (Methods, "Numerics and fitting"): φ_i at the midpoints
//! s_i = (i−½)h, h = 1/n, second-order differences and quadratures:
//!
//! - φ_ss ≈ (φ_{i−1} − 2φ_i + φ_{i+1})/h² with mirror ghosts φ₀ = φ₁, φ_{n+1} = φ_n (φ_s = 0);
//! - ∫_{s_i}^1 g ≈ h Σ_{j>i} g_j + (h/8)(3g_i + g_{i+1}) (midpoint cells plus the half cell by
//!   linear interpolation), g_{n+1} = g_n;
//! - ∫_0^1 (1−max(s_i,s')) … ds' ≈ h Σ_j min(u_i,u_j) …, u_i = 1 − s_i (midpoint rule).
//!
//! # Why ∂tφ costs O(n)
//! The implicit relation is G x = r with r = D²φ − ΓT, x = φ_t, G = C(hW)C + S(hW)S,
//! W_ij = min(u_i,u_j), C = diag cos φ, S = diag sin φ. W is a Green's matrix: K = (hW)⁻¹ is
//! tridiagonal, (1/h²)·[1, 2, …, 2, 3] on the diagonal and −1/h² off it (discrete −∂² with
//! Neumann at the head, Dirichlet at the tail). With auxiliaries a = hWCx, b = hWSx the relation
//! becomes local: Ca + Sb = r, SKa = CKb, x = CKa + SKb. Rotating (a,b) into the local frame,
//! p = Ca + Sb (= r) and q = −Sa + Cb, leaves one *scalar* tridiagonal system
//!
//! (K∘Γc) q = (K∘Σ) r,    x = (K∘Γc) r + (K∘Σ) q,
//!
//! with (Γc)_ij = cos(φ_i−φ_j), Σ_ij = sin(φ_i−φ_j) (only nearest neighbours enter). K∘Γc is
//! symmetric, weakly diagonally dominant with a strictly dominant last row, so the Thomas
//! algorithm needs no pivoting. The tail integrals are cumulative sums of sin φ and cos φ via
//! sin(φ_j − φ_i) = sin φ_j cos φ_i − cos φ_j sin φ_i. Total: one pass of sin/cos and five
//! O(n) sweeps.

// Index loops are kept where neighbouring entries (stencils, matrix rows) are read together.
#![allow(clippy::needless_range_loop)]

use crate::libm4::sincos::{libm_sin_cos, sin_cos_4, sin_cos_all};

/// The discretised problem for one activity coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct Discretisation {
    pub n: usize,
    pub gamma: f64,
}

/// Scratch space for [`Discretisation::rhs`] (no allocation per evaluation).
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    pub(super) c: Vec<f64>,
    pub(super) s: Vec<f64>,
    pub(super) r: Vec<f64>,
    pub(super) q: Vec<f64>,
    diag: Vec<f64>,
    pub(super) upper: Vec<f64>,
}

impl Workspace {
    pub fn new(n: usize) -> Self {
        Workspace {
            c: vec![0.0; n],
            s: vec![0.0; n],
            r: vec![0.0; n],
            q: vec![0.0; n],
            diag: vec![0.0; n],
            upper: vec![0.0; n],
        }
    }
}

/// Scratch for [`rhs_lanes`]: the arrays of [`Workspace`], node-major with the lanes inside.
#[derive(Clone, Debug)]
pub struct LaneWorkspace<const L: usize> {
    phi: Vec<[f64; L]>,
    c: Vec<[f64; L]>,
    s: Vec<[f64; L]>,
    r: Vec<[f64; L]>,
    q: Vec<[f64; L]>,
    diag: Vec<[f64; L]>,
    upper: Vec<[f64; L]>,
    sigma: Vec<[f64; L]>,
}

impl<const L: usize> LaneWorkspace<L> {
    pub fn new(n: usize) -> Self {
        let z = vec![[0.0; L]; n];
        LaneWorkspace {
            phi: z.clone(),
            c: z.clone(),
            s: z.clone(),
            r: z.clone(),
            q: z.clone(),
            diag: z.clone(),
            upper: z.clone(),
            sigma: z,
        }
    }
}

/// [`Discretisation::rhs`] of L states at once (same n, each lane its own Γ), written so that
/// every lane goes through exactly the operations of `rhs` in the same order: each lane's
/// φ_t is bit-identical to `rhs`'s (`lanes_equal_scalar_rhs` checks it). The point is speed:
/// sweeps (2) and (3) are recurrences (a division and two products per node in the Thomas
/// pivots), latency-bound at one node per ~25 cycles, and L independent lanes fill those
/// cycles, where one state alone leaves the core idle.
pub fn rhs_lanes<const L: usize>(
    n: usize,
    gamma: [f64; L],
    phi: [&[f64]; L],
    phi_t: [&mut [f64]; L],
    active: [bool; L],
    ws: &mut LaneWorkspace<L>,
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        unsafe { rhs_lanes_avx2(n, gamma, phi, phi_t, active, ws) };
        return;
    }
    rhs_lanes_body(n, gamma, phi, phi_t, active, ws);
}

/// [`rhs_lanes`] compiled for AVX2: four lanes are one vector. Vector adds, multiplies and
/// divides round exactly as the scalar ones (no FMA is enabled, and Rust never contracts), so
/// the result is the same bit for bit; only the speed differs.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn rhs_lanes_avx2<const L: usize>(
    n: usize,
    gamma: [f64; L],
    phi: [&[f64]; L],
    phi_t: [&mut [f64]; L],
    active: [bool; L],
    ws: &mut LaneWorkspace<L>,
) {
    rhs_lanes_body(n, gamma, phi, phi_t, active, ws);
}

#[inline(always)]
fn rhs_lanes_body<const L: usize>(
    n: usize,
    gamma: [f64; L],
    phi: [&[f64]; L],
    phi_t: [&mut [f64]; L],
    active: [bool; L],
    ws: &mut LaneWorkspace<L>,
) {
    if n == 0 {
        return;
    }
    assert!(
        phi.iter().all(|p| p.len() == n) && phi_t.iter().all(|p| p.len() == n) && ws.c.len() == n,
        "rhs_lanes: every lane and the workspace need n = {n} entries"
    );
    let k = Discretisation::new(n, 0.0);
    let h = k.h();
    let inv_h2 = 1.0 / (h * h);
    for i in 0..n {
        for l in 0..L {
            ws.phi[i][l] = phi[l][i];
        }
    }
    // sin/cos four lanes at a time, bit for bit libm's (`sincos`); other lane counts lane by
    // lane, where an inactive lane (an empty lane of the library driver, whose result is
    // discarded) skips them and computes on whatever its last ones were.
    if L == 4 {
        for i in 0..n {
            let (s, c) = sin_cos_4(std::array::from_fn(|l| ws.phi[i][l]));
            ws.s[i].copy_from_slice(&s[..L]);
            ws.c[i].copy_from_slice(&c[..L]);
        }
    } else {
        for (l, p) in phi.iter().enumerate() {
            if active[l] {
                for i in 0..n {
                    let (s, c) = libm_sin_cos(p[i]);
                    ws.s[i][l] = s;
                    ws.c[i][l] = c;
                }
            }
        }
    }
    // (1), as in `rhs`, with the end cases as row choices (mirror ghosts; the ghost
    // g_{n+1} = g_n is node n − 1 itself). `upper` and `sigma` of node n − 1 (the node with
    // itself) are written but never read, as in `rhs`.
    let (mut tail_s, mut tail_c) = ([0.0; L], [0.0; L]);
    for i in (0..n).rev() {
        let next = (i + 1).min(n - 1);
        let (s_i, c_i, s_next, c_next) = (ws.s[i], ws.c[i], ws.s[next], ws.c[next]);
        let (left, p, right) = (ws.phi[i.saturating_sub(1)], ws.phi[i], ws.phi[next]);
        // Rows are computed into locals and stored whole: the workspace's arrays could alias
        // for all the compiler knows, and interleaved loads and stores would keep it from
        // vectorising over the lanes.
        let (mut r, mut upper, mut sigma) = ([0.0; L], [0.0; L], [0.0; L]);
        for l in 0..L {
            let int_s = h * tail_s[l] + 0.125 * h * (3.0 * s_i[l] + s_next[l]);
            let int_c = h * tail_c[l] + 0.125 * h * (3.0 * c_i[l] + c_next[l]);
            r[l] = (left[l] - 2.0 * p[l] + right[l]) * inv_h2
                - gamma[l] * (c_i[l] * int_s - s_i[l] * int_c);
            upper[l] = c_i[l] * c_next[l] + s_i[l] * s_next[l];
            sigma[l] = s_i[l] * c_next[l] - c_i[l] * s_next[l];
            tail_s[l] += s_i[l];
            tail_c[l] += c_i[l];
        }
        (ws.r[i], ws.upper[i], ws.sigma[i]) = (r, upper, sigma);
    }
    // (2) right side and Thomas forward sweep; the end nodes lack a neighbour's terms, so
    // each of the four cases is its own branch-free loop over the lanes.
    let mut pivot = [0.0; L];
    for i in 0..n {
        let kd = k.k_diag(i);
        match (i > 0, i + 1 < n) {
            (false, false) => thomas_node::<L, false, false>(ws, i, kd, &mut pivot),
            (false, true) => thomas_node::<L, false, true>(ws, i, kd, &mut pivot),
            (true, false) => thomas_node::<L, true, false>(ws, i, kd, &mut pivot),
            (true, true) => thomas_node::<L, true, true>(ws, i, kd, &mut pivot),
        }
    }
    // (3) back substitution.
    for l in 0..L {
        ws.q[n - 1][l] *= ws.diag[n - 1][l];
    }
    for i in (0..n - 1).rev() {
        let (upper, below, diag) = (ws.upper[i], ws.q[i + 1], ws.diag[i]);
        for l in 0..L {
            ws.q[i][l] = (ws.q[i][l] + upper[l] * below[l]) * diag[l];
        }
    }
    // (4) x = (K∘Γc) r + (K∘Σ) q, into `r` (each node reads only r of its neighbours, so
    // the result goes to `diag`, free after (3)).
    for i in 0..n {
        let kd = k.k_diag(i);
        match (i > 0, i + 1 < n) {
            (false, false) => combine_node::<L, false, false>(ws, i, kd, inv_h2),
            (false, true) => combine_node::<L, false, true>(ws, i, kd, inv_h2),
            (true, false) => combine_node::<L, true, false>(ws, i, kd, inv_h2),
            (true, true) => combine_node::<L, true, true>(ws, i, kd, inv_h2),
        }
    }
    for (l, out) in phi_t.into_iter().enumerate() {
        for i in 0..n {
            out[i] = ws.diag[i][l];
        }
    }
}

/// Node i of sweep (2) of [`rhs_lanes`]; `PREV`/`NEXT`: whether node i has a neighbour
/// before / after it.
#[inline(always)]
fn thomas_node<const L: usize, const PREV: bool, const NEXT: bool>(
    ws: &mut LaneWorkspace<L>,
    i: usize,
    kd: f64,
    pivot: &mut [f64; L],
) {
    let zero = [0.0; L];
    let (sigma_prev, r_prev, upper_prev, q_prev) = if PREV {
        (ws.sigma[i - 1], ws.r[i - 1], ws.upper[i - 1], ws.q[i - 1])
    } else {
        (zero, zero, zero, zero)
    };
    let (sigma, r_next) = if NEXT {
        (ws.sigma[i], ws.r[i + 1])
    } else {
        (zero, zero)
    };
    let mut q = [0.0; L];
    for l in 0..L {
        let mut b = 0.0;
        if PREV {
            b += sigma_prev[l] * r_prev[l];
        }
        if NEXT {
            b -= sigma[l] * r_next[l];
        }
        let mut d = kd;
        if PREV {
            let m = -upper_prev[l] * pivot[l];
            d += m * upper_prev[l];
            b -= m * q_prev[l];
        }
        pivot[l] = 1.0 / d;
        q[l] = b;
    }
    ws.diag[i] = *pivot;
    ws.q[i] = q;
}

/// Node i of sweep (4) of [`rhs_lanes`], into `diag[i]`.
#[inline(always)]
fn combine_node<const L: usize, const PREV: bool, const NEXT: bool>(
    ws: &mut LaneWorkspace<L>,
    i: usize,
    kd: f64,
    inv_h2: f64,
) {
    let zero = [0.0; L];
    let (upper_prev, r_prev, sigma_prev, q_prev) = if PREV {
        (ws.upper[i - 1], ws.r[i - 1], ws.sigma[i - 1], ws.q[i - 1])
    } else {
        (zero, zero, zero, zero)
    };
    let (upper, r_next, sigma, q_next) = if NEXT {
        (ws.upper[i], ws.r[i + 1], ws.sigma[i], ws.q[i + 1])
    } else {
        (zero, zero, zero, zero)
    };
    let r = ws.r[i];
    let mut x = [0.0; L];
    for l in 0..L {
        let mut v = kd * r[l];
        if PREV {
            v += -upper_prev[l] * r_prev[l] + sigma_prev[l] * q_prev[l];
        }
        if NEXT {
            v += -upper[l] * r_next[l] - sigma[l] * q_next[l];
        }
        x[l] = v * inv_h2;
    }
    ws.diag[i] = x;
}

impl Discretisation {
    pub fn new(n: usize, gamma: f64) -> Self {
        Discretisation { n, gamma }
    }

    pub fn h(&self) -> f64 {
        1.0 / self.n as f64
    }

    /// Midpoints s_i.
    pub fn midpoints(&self) -> Vec<f64> {
        let h = self.h();
        (0..self.n).map(|i| (i as f64 + 0.5) * h).collect()
    }

    /// Diagonal of h²K: 1 at the head (Neumann), 3 at the tail (Dirichlet half cell), 2 inside.
    pub(super) fn k_diag(&self, i: usize) -> f64 {
        if self.n == 1 {
            2.0
        } else if i == 0 {
            1.0
        } else if i + 1 == self.n {
            3.0
        } else {
            2.0
        }
    }

    /// r = D²φ − Γ T(φ), the left-hand side of the implicit relation G φ_t = r, computed
    /// separately (unfused) as the test reference for sweep (1) of [`Self::rhs`].
    /// Expects `ws.c`, `ws.s` filled with cos φ, sin φ.
    #[cfg(test)]
    fn residual_force(&self, phi: &[f64], ws: &mut Workspace) {
        let n = self.n;
        let h = self.h();
        let inv_h2 = 1.0 / (h * h);
        // Tail sums from the tail end: Σ_{j>i} g_j for g = sin φ, cos φ.
        let (mut tail_s, mut tail_c) = (0.0, 0.0);
        for i in (0..n).rev() {
            let (sn, cn) = if i + 1 < n {
                (ws.s[i + 1], ws.c[i + 1])
            } else {
                (ws.s[i], ws.c[i])
            };
            let int_s = h * tail_s + 0.125 * h * (3.0 * ws.s[i] + sn);
            let int_c = h * tail_c + 0.125 * h * (3.0 * ws.c[i] + cn);
            let t_i = ws.c[i] * int_s - ws.s[i] * int_c;
            let left = if i > 0 { phi[i - 1] } else { phi[0] };
            let right = if i + 1 < n { phi[i + 1] } else { phi[n - 1] };
            ws.r[i] = (left - 2.0 * phi[i] + right) * inv_h2 - self.gamma * t_i;
            tail_s += ws.s[i];
            tail_c += ws.c[i];
        }
    }

    /// ∂tφ from the implicit relation, in O(n) (see the module doc). `phi_t` has length n.
    ///
    /// Four sweeps: (1) tail end → head: sin/cos, tail integrals, r, and the neighbour
    /// cos/sin of differences; (2) head → tail: right side (K∘Σ)r fused with the Thomas
    /// forward elimination of (K∘Γc)q; (3) back substitution; (4) x = (K∘Γc)r + (K∘Σ)q.
    pub fn rhs(&self, phi: &[f64], phi_t: &mut [f64], ws: &mut Workspace) {
        let n = self.n;
        if n == 0 {
            return;
        }
        let h = self.h();
        let inv_h2 = 1.0 / (h * h);
        // (1) ws.upper[i] = γ_{i,i+1} = cos(φ_i − φ_{i+1}); ws.s_diff (in phi_t) = σ_{i,i+1}.
        let (mut tail_s, mut tail_c) = (0.0, 0.0);
        sin_cos_all(&phi[..n], &mut ws.s[..n], &mut ws.c[..n]);
        let (mut s_next, mut c_next) = (ws.s[n - 1], ws.c[n - 1]); // ghost g_{n+1} = g_n
        for i in (0..n).rev() {
            let (s_i, c_i) = (ws.s[i], ws.c[i]);
            let int_s = h * tail_s + 0.125 * h * (3.0 * s_i + s_next);
            let int_c = h * tail_c + 0.125 * h * (3.0 * c_i + c_next);
            let left = if i > 0 { phi[i - 1] } else { phi[0] };
            let right = if i + 1 < n { phi[i + 1] } else { phi[n - 1] };
            ws.r[i] =
                (left - 2.0 * phi[i] + right) * inv_h2 - self.gamma * (c_i * int_s - s_i * int_c);
            if i + 1 < n {
                ws.upper[i] = c_i * c_next + s_i * s_next;
                phi_t[i] = s_i * c_next - c_i * s_next;
            }
            tail_s += s_i;
            tail_c += c_i;
            s_next = s_i;
            c_next = c_i;
        }
        // (2) h²·(K∘Σ)r, row i: σ_{i−1,i} r_{i−1} − σ_{i,i+1} r_{i+1}; Thomas forward sweep on
        // h²(K∘Γc) = tridiag(−γ, d, −γ); ws.diag holds the reciprocal pivots.
        let mut pivot_prev = 0.0;
        for i in 0..n {
            let mut b = 0.0;
            if i > 0 {
                b += phi_t[i - 1] * ws.r[i - 1];
            }
            if i + 1 < n {
                b -= phi_t[i] * ws.r[i + 1];
            }
            let mut d = self.k_diag(i);
            if i > 0 {
                let m = -ws.upper[i - 1] * pivot_prev; // sub-diagonal / previous pivot
                d += m * ws.upper[i - 1];
                b -= m * ws.q[i - 1];
            }
            pivot_prev = 1.0 / d;
            ws.diag[i] = pivot_prev;
            ws.q[i] = b;
        }
        // (3) back substitution.
        ws.q[n - 1] *= ws.diag[n - 1];
        for i in (0..n - 1).rev() {
            ws.q[i] = (ws.q[i] + ws.upper[i] * ws.q[i + 1]) * ws.diag[i];
        }
        // (4) x = (K∘Γc) r + (K∘Σ) q.
        let mut sigma_prev = 0.0; // σ_{i−1,i}
        for i in 0..n {
            let sigma_next = if i + 1 < n { phi_t[i] } else { 0.0 };
            let mut v = self.k_diag(i) * ws.r[i];
            if i > 0 {
                v += -ws.upper[i - 1] * ws.r[i - 1] + sigma_prev * ws.q[i - 1];
            }
            if i + 1 < n {
                v += -ws.upper[i] * ws.r[i + 1] - sigma_next * ws.q[i + 1];
            }
            phi_t[i] = v * inv_h2;
            sigma_prev = sigma_next;
        }
    }

    /// The linearisation about the straight filament φ = 0, applied to v:
    /// K (D² v − Γ T_lin v), T_lin v = tail(v) − tail(1)·v.
    pub fn linear_rhs(&self, v: &[f64], out: &mut [f64]) {
        let n = self.n;
        let h = self.h();
        let inv_h2 = 1.0 / (h * h);
        let mut r = vec![0.0; n];
        let mut tail_v = 0.0;
        for i in (0..n).rev() {
            let vn = if i + 1 < n { v[i + 1] } else { v[i] };
            let int_v = h * tail_v + 0.125 * h * (3.0 * v[i] + vn);
            let int_1 = h * (n - 1 - i) as f64 + 0.5 * h;
            let left = if i > 0 { v[i - 1] } else { v[0] };
            let right = if i + 1 < n { v[i + 1] } else { v[n - 1] };
            r[i] = (left - 2.0 * v[i] + right) * inv_h2 - self.gamma * (int_v - int_1 * v[i]);
            tail_v += v[i];
        }
        for i in 0..n {
            let mut x = self.k_diag(i) * r[i];
            if i > 0 {
                x -= r[i - 1];
            }
            if i + 1 < n {
                x -= r[i + 1];
            }
            out[i] = x * inv_h2;
        }
    }

    /// Relative residual of the discrete force balance G φ_t = r at state φ, with φ_t from the
    /// O(n) solve and G assembled densely (O(n²)): max_i |(Gφ_t − r)_i| / max_i |r_i|.
    pub fn balance_residual(&self, phi: &[f64]) -> f64 {
        let n = self.n;
        let h = self.h();
        let mut ws = Workspace::new(n);
        let mut phi_t = vec![0.0; n];
        self.rhs(phi, &mut phi_t, &mut ws);
        let r = ws.r.clone();
        let s = self.midpoints();
        let mut worst = 0.0f64;
        let mut scale = 0.0f64;
        for i in 0..n {
            let g: f64 = (0..n)
                .map(|j| h * (1.0 - s[i].max(s[j])) * (phi[i] - phi[j]).cos() * phi_t[j])
                .sum();
            worst = worst.max((g - r[i]).abs());
            scale = scale.max(r[i].abs());
        }
        if scale > 0.0 { worst / scale } else { worst }
    }

    /// Head angle φ(s=0) from the two first midpoints, quadratic with φ_s(0) = 0:
    /// φ(0) ≈ (9φ₁ − φ₂)/8.
    pub fn head_angle(&self, phi: &[f64]) -> f64 {
        if phi.len() < 2 {
            phi.first().copied().unwrap_or(0.0)
        } else {
            (9.0 * phi[0] - phi[1]) / 8.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    /// Dense reference: assemble G_ij = h min(u_i,u_j) cos(φ_i − φ_j) and solve G x = r by LU.
    fn dense_rhs(d: &Discretisation, phi: &[f64]) -> Vec<f64> {
        let n = d.n;
        let h = d.h();
        let s = d.midpoints();
        let mut ws = Workspace::new(n);
        for i in 0..n {
            ws.s[i] = phi[i].sin();
            ws.c[i] = phi[i].cos();
        }
        d.residual_force(phi, &mut ws);
        let g = DMatrix::from_fn(n, n, |i, j| {
            h * (1.0 - s[i].max(s[j])) * (phi[i] - phi[j]).cos()
        });
        let x = g.lu().solve(&DVector::from_vec(ws.r.clone())).unwrap();
        x.iter().copied().collect()
    }

    /// The O(n) rotated-frame solve equals the dense O(n³) solve of the same discrete relation.
    #[test]
    fn fast_rhs_equals_dense_solve() {
        for &n in &[1usize, 2, 5, 16, 64] {
            let d = Discretisation::new(n, 250.0);
            let phi: Vec<f64> = d
                .midpoints()
                .iter()
                .map(|s| 1.3 * (3.0 * s).sin() + 0.4 * s)
                .collect();
            let mut fast = vec![0.0; n];
            d.rhs(&phi, &mut fast, &mut Workspace::new(n));
            let dense = dense_rhs(&d, &phi);
            let scale = dense.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for i in 0..n {
                assert!(
                    (fast[i] - dense[i]).abs() <= 1e-9 * scale,
                    "n={n} i={i}: {} vs {}",
                    fast[i],
                    dense[i]
                );
            }
        }
    }

    /// The linear operator is the derivative of the nonlinear one at φ = 0 (finite differences),
    /// and a rigid rotation is exactly neutral for the nonlinear operator at any angle.
    #[test]
    fn linearisation_and_neutral_rotation() {
        let n = 32;
        let d = Discretisation::new(n, 100.0);
        let v: Vec<f64> = d
            .midpoints()
            .iter()
            .map(|s| (2.0 * s).cos() + s * s)
            .collect();
        let eps = 1e-7;
        let small: Vec<f64> = v.iter().map(|x| eps * x).collect();
        let mut nl = vec![0.0; n];
        d.rhs(&small, &mut nl, &mut Workspace::new(n));
        let mut lin = vec![0.0; n];
        d.linear_rhs(&v, &mut lin);
        let scale = lin.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            assert!((nl[i] / eps - lin[i]).abs() < 1e-5 * scale, "{i}");
        }
        let rigid = vec![0.7; n];
        let mut out = vec![1.0; n];
        d.rhs(&rigid, &mut out, &mut Workspace::new(n));
        assert!(out.iter().all(|x| x.abs() < 1e-9), "{out:?}");
    }
    /// Every lane of `rhs_lanes` is bit-identical to the scalar `rhs` (the library's
    /// interleaved runs rely on it), for n = 1 … 64 and different Γ per lane.
    #[test]
    fn lanes_equal_scalar_rhs() {
        // the dispatched kernel (AVX2 where the CPU has it) and the portable body, so the
        // arithmetic another CPU runs is checked on this one too; both take sin/cos from
        // `libm4::sincos::sin_cos_4`, which is libm's own bits (its tests, `tests/sincos_bits.rs`)
        for (&n, portable) in [1usize, 2, 5, 64]
            .iter()
            .flat_map(|n| [(n, false), (n, true)])
        {
            let gammas = [35.0, 250.0, 4e3, 2.2e4];
            let phis: Vec<Vec<f64>> = (0..4)
                .map(|l| {
                    (0..n)
                        .map(|i| {
                            let s = (i as f64 + 0.5) / n as f64;
                            (1.0 + 0.3 * l as f64) * (3.0 * s).sin() + 0.4 * s
                        })
                        .collect()
                })
                .collect();
            let mut outs = vec![vec![0.0; n]; 4];
            let mut ws = LaneWorkspace::<4>::new(n);
            let [o0, o1, o2, o3] = &mut outs[..] else {
                unreachable!()
            };
            let kernel = if portable {
                rhs_lanes_body::<4>
            } else {
                rhs_lanes::<4>
            };
            kernel(
                n,
                gammas,
                std::array::from_fn(|l| &phis[l][..]),
                [&mut o0[..], &mut o1[..], &mut o2[..], &mut o3[..]],
                [true; 4],
                &mut ws,
            );
            for l in 0..4 {
                let mut scalar = vec![0.0; n];
                Discretisation::new(n, gammas[l]).rhs(
                    &phis[l],
                    &mut scalar,
                    &mut Workspace::new(n),
                );
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&outs[l]),
                    bits(&scalar),
                    "n={n} lane {l} portable {portable}"
                );
            }
        }
    }
}
