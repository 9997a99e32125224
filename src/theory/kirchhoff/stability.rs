//! Linear stability of the straight filament: the growth rate λ(Γ) (units 1/t₀) of the most
//! unstable non-trivial mode of the linearised *discrete* equation, φ_t = M φ with
//! M = K(D² − Γ T_lin) (see `grid.rs`), and that mode as the initial condition of nonlinear runs.
//!
//! G φ_t = A φ is a generalized eigenproblem λ G v = A v; since G⁻¹ = K is known in closed form
//! it is the standard problem for M = K A. The rigid rotation v = 1 is an exact null vector of M
//! for every Γ; it is removed by passing to discrete curvatures ψ = Dv (D the forward difference,
//! D·1 = 0): with the cumulative sum E (DE = I), the map R = D M E on ℝ^{n−1} has exactly the
//! other n−1 eigenvalues of M. λ is the eigenvalue of R of largest real part (nalgebra's real
//! Schur decomposition), its curvature vector ψ comes from inverse iteration, and the full mode
//! is v = Eψ + c·1 with c fixed by M v = λ v (Mv − λEψ ∈ span 1 since D(MEψ − λEψ) = 0).
//! At Γ = Γc the eigenvalue passes through 0, where the mode tends to the rigid rotation
//! (the stationary rotor of eq. rotor is its Jordan partner).
//!
//! # O(n) search (the default, [`linear_mode`])
//! R is *pentadiagonal*: with X = DDᵀ = tridiag(−1, 2, −1) and h²K = DᵀD + 2e_ne_nᵀ,
//! R = D K A E = (1/h²)(X T_b − (2/h²) e e ᵀ), T_b = D A E tridiagonal,
//! (T_b ψ)_i = (ψ_{i−1} − 2ψ_i + ψ_{i+1})/h² + Γ[h(n−1−i)ψ_i − (h/8)(ψ_{i+1} − ψ_i)]
//! (ψ_{−1} = ψ_{n−1} = 0), because the second difference of a tail sum is local. Its rightmost
//! eigenvalue is found by inverse iteration with a shift σ that is a *rigorous upper bound* on
//! the real part of every eigenvalue: for M v = λ v, i.e. A v = λ G v with G = K⁻¹ symmetric
//! positive definite, Re λ = v*Sym(A)v / v*Gv ≤ μ_max, the largest eigenvalue of the
//! symmetric-definite pencil (Sym A, G) (the numerical range, Horn & Johnson, *Topics in
//! Matrix Analysis*, §1.2). Congruence by K turns that pencil into (K Sym(A) K, K), both
//! banded (bandwidth 3, the tail sums again become local), so the number of its eigenvalues
//! above μ is the number of positive pivots of K Sym(A) K − μK (Sylvester's law of inertia),
//! and bisection brackets μ_max in O(n) per count. From σ ≥ μ_max the eigenvalue of R nearest
//! σ is the rightmost one when that one is real (|σ − λ₁| = σ − λ₁ ≤ σ − Re λ ≤ |σ − λ|); the
//! iteration converges like (σ − λ₁)/(σ − λ₂), 0.01–0.15 over the library's Γ range, because
//! A is nearly symmetric (its skew part is the h/8 quadrature term and the tail boundary). A
//! result that fails the checks (no convergence, a residual above 1e-10‖R‖, λ above σ) falls
//! back to the dense Schur path, [`linear_mode_dense`], which the tests compare with.

// Index loops are kept where neighbouring entries (stencils, matrix rows) are read together.
#![allow(clippy::needless_range_loop)]

use super::band::BandMatrix;
use super::grid::Discretisation;
use crate::theory::TheoryError;
use nalgebra::{DMatrix, DVector};

/// The most unstable non-trivial linear mode.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinearMode {
    pub gamma: f64,
    pub n: usize,
    /// Growth rate in units of 1/t₀.
    pub growth_rate: f64,
    /// The mode φ_i, normalised to head angle 1.
    pub mode: Vec<f64>,
}

fn operator_matrix(d: &Discretisation) -> DMatrix<f64> {
    let n = d.n;
    let mut m = DMatrix::zeros(n, n);
    let mut e = vec![0.0; n];
    let mut col = vec![0.0; n];
    for j in 0..n {
        e.iter_mut().for_each(|x| *x = 0.0);
        e[j] = 1.0;
        d.linear_rhs(&e, &mut col);
        for i in 0..n {
            m[(i, j)] = col[i];
        }
    }
    m
}

/// The reduced operator R = D M E (rigid rotation removed).
fn reduced_matrix(m: &DMatrix<f64>) -> DMatrix<f64> {
    let n = m.nrows();
    // M E: column k of E is the indicator of rows k+1..n, so (ME)_{:,k} = Σ_{j>k} M_{:,j}.
    let mut me = DMatrix::zeros(n, n - 1);
    let mut acc = DVector::zeros(n);
    for k in (0..n - 1).rev() {
        acc += m.column(k + 1);
        me.set_column(k, &acc);
    }
    DMatrix::from_fn(n - 1, n - 1, |i, k| me[(i + 1, k)] - me[(i, k)])
}

fn check_arguments(d: &Discretisation) -> Result<(), TheoryError> {
    if d.n < 3 || !d.gamma.is_finite() {
        return Err(TheoryError::InvalidArgument {
            what: "linear_mode",
            why: format!("need n ≥ 3 and finite Γ, got n = {}, Γ = {}", d.n, d.gamma),
        });
    }
    Ok(())
}

/// Growth rate and mode of the most unstable non-trivial mode at (Γ, n), in O(n) (see the
/// module doc); falls back to [`linear_mode_dense`] if the banded search cannot certify it.
pub fn linear_mode(d: &Discretisation) -> Result<LinearMode, TheoryError> {
    check_arguments(d)?;
    match banded_linear_mode(d) {
        Ok(mode) => Ok(mode),
        Err(_) => linear_mode_dense(d),
    }
}

/// The dense reference: all eigenvalues of R by nalgebra's real Schur decomposition (O(n³)).
pub fn linear_mode_dense(d: &Discretisation) -> Result<LinearMode, TheoryError> {
    check_arguments(d)?;
    let n = d.n;
    let m = operator_matrix(d);
    let r = reduced_matrix(&m);
    let eig = r.clone().complex_eigenvalues();
    let best = eig
        .iter()
        .copied()
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .ok_or_else(|| TheoryError::LinearAlgebra("no eigenvalues".into()))?;
    let lambda = best.re;
    if !lambda.is_finite() {
        return Err(TheoryError::LinearAlgebra(format!(
            "non-finite eigenvalue {best}"
        )));
    }
    if best.im.abs() > 1e-8 * best.norm().max(1.0) {
        return Err(TheoryError::LinearAlgebra(format!(
            "most unstable mode at Γ = {} is oscillatory (λ = {best}); no real initial mode",
            d.gamma
        )));
    }
    // Inverse iteration with a shift just off λ (relative 1e-10) converges in a few sweeps.
    let shift = lambda + 1e-10 * lambda.abs().max(1.0);
    let lu = (r.clone() - DMatrix::identity(n - 1, n - 1) * shift).lu();
    let mut psi = DVector::from_element(n - 1, 1.0);
    for _ in 0..4 {
        psi = lu
            .solve(&psi)
            .ok_or_else(|| TheoryError::LinearAlgebra("singular inverse iteration".into()))?;
        let norm = psi.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(TheoryError::LinearAlgebra(
                "inverse iteration broke down".into(),
            ));
        }
        psi /= norm;
    }
    let mut v = DVector::zeros(n);
    for i in 1..n {
        v[i] = v[i - 1] + psi[i - 1];
    }
    let mv = &m * &v;
    finish_mode(d, lambda, v, mv)
}

/// v = Eψ + c·1 with c from M v = λ v (`mv` = M v), normalised to unit head angle.
fn finish_mode(
    d: &Discretisation,
    lambda: f64,
    mut v: DVector<f64>,
    mv: DVector<f64>,
) -> Result<LinearMode, TheoryError> {
    let n = d.n;
    let w = mv - &v * lambda;
    let mu = w.mean();
    let c = if lambda.abs() > 1e-300 {
        mu / lambda
    } else {
        0.0
    };
    v.add_scalar_mut(c);
    let mut mode: Vec<f64> = v.iter().copied().collect();
    let head = d.head_angle(&mode);
    if !(head.is_finite() && head.abs() > 0.0) {
        return Err(TheoryError::LinearAlgebra(
            "mode has zero head angle".into(),
        ));
    }
    mode.iter_mut().for_each(|x| *x /= head);
    Ok(LinearMode {
        gamma: d.gamma,
        n,
        growth_rate: lambda,
        mode,
    })
}

/// The pentadiagonal R = D M E on ℝ^{n−1} (module doc).
fn reduced_band(d: &Discretisation) -> BandMatrix {
    let n = d.n;
    let m = n - 1;
    let h = d.h();
    let inv_h2 = 1.0 / (h * h);
    // T_b = D A E, tridiagonal.
    let tb_diag = |i: usize| -2.0 * inv_h2 + d.gamma * h * ((n - 1 - i) as f64 + 0.125);
    let tb_upper = inv_h2 - d.gamma * h * 0.125;
    let tb_lower = inv_h2;
    let tb = |i: usize, j: usize| -> f64 {
        if i == j {
            tb_diag(i)
        } else if j == i + 1 {
            tb_upper
        } else if i == j + 1 {
            tb_lower
        } else {
            0.0
        }
    };
    let x = |i: usize, j: usize| -> f64 {
        if i == j {
            2.0
        } else if i.abs_diff(j) == 1 {
            -1.0
        } else {
            0.0
        }
    };
    let mut r = BandMatrix::zeros(m, 2, 2);
    for i in 0..m {
        for j in i.saturating_sub(2)..=(i + 2).min(m - 1) {
            let lo = i.max(j).saturating_sub(1);
            let hi = (i.min(j) + 1).min(m - 1);
            let mut v: f64 = (lo..=hi).map(|k| x(i, k) * tb(k, j)).sum();
            if i == m - 1 && j == m - 1 {
                v -= 2.0 * inv_h2;
            }
            r.set(i, j, v * inv_h2);
        }
    }
    r
}

/// (A v)_i = (D²v)_i − Γ (T_lin v)_i, the linearised force balance before K (`grid.rs`).
fn apply_a(d: &Discretisation, v: &[f64], out: &mut [f64]) {
    let n = d.n;
    let h = d.h();
    let inv_h2 = 1.0 / (h * h);
    let mut tail = 0.0; // Σ_{j>i} v_j
    for i in (0..n).rev() {
        let left = if i > 0 { v[i - 1] } else { v[0] };
        let right = if i + 1 < n { v[i + 1] } else { v[n - 1] };
        let t_lin = if i + 1 < n {
            h * (tail - (n - 1 - i) as f64 * v[i]) + 0.125 * h * (v[i + 1] - v[i])
        } else {
            0.0
        };
        out[i] = (left - 2.0 * v[i] + right) * inv_h2 - d.gamma * t_lin;
        tail += v[i];
    }
}

/// Aᵀ v (D² is symmetric; T_linᵀ by head sums).
fn apply_a_transpose(d: &Discretisation, w: &[f64], out: &mut [f64]) {
    let n = d.n;
    let h = d.h();
    let inv_h2 = 1.0 / (h * h);
    let mut head = 0.0; // Σ_{i<j−1} w_i
    for j in 0..n {
        let mut t = head * h;
        if j >= 1 {
            t += 1.125 * h * w[j - 1];
        }
        if j + 1 < n {
            t -= (h * (n - 1 - j) as f64 + 0.125 * h) * w[j];
        }
        let left = if j > 0 { w[j - 1] } else { w[0] };
        let right = if j + 1 < n { w[j + 1] } else { w[n - 1] };
        out[j] = (left - 2.0 * w[j] + right) * inv_h2 - d.gamma * t;
        if j >= 1 {
            head += w[j - 1];
        }
    }
}

fn apply_k(d: &Discretisation, v: &[f64], out: &mut [f64]) {
    let n = d.n;
    let h = d.h();
    for i in 0..n {
        let mut x = d.k_diag(i) * v[i];
        if i > 0 {
            x -= v[i - 1];
        }
        if i + 1 < n {
            x -= v[i + 1];
        }
        out[i] = x / (h * h);
    }
}

/// K Sym(A) K (bandwidth 3) by probing with 7 interleaved combs of unit vectors (exact for a
/// band matrix: each comb meets every row's band once).
fn congruent_symmetric_part(d: &Discretisation) -> BandMatrix {
    let n = d.n;
    const B: usize = 3;
    let mut y = BandMatrix::zeros(n, B, B);
    let (mut p, mut kp, mut a1, mut a2, mut out) = (
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
    );
    for colour in 0..(2 * B + 1) {
        for (j, x) in p.iter_mut().enumerate() {
            *x = if j % (2 * B + 1) == colour { 1.0 } else { 0.0 };
        }
        apply_k(d, &p, &mut kp);
        apply_a(d, &kp, &mut a1);
        apply_a_transpose(d, &kp, &mut a2);
        for i in 0..n {
            a1[i] = 0.5 * (a1[i] + a2[i]);
        }
        apply_k(d, &a1, &mut out);
        for i in 0..n {
            for j in i.saturating_sub(B)..=(i + B).min(n - 1) {
                if j % (2 * B + 1) == colour {
                    y.set(i, j, out[i]);
                }
            }
        }
    }
    // Symmetrise the rounding.
    for i in 0..n {
        for j in i + 1..=(i + B).min(n - 1) {
            let v = 0.5 * (y.get(i, j) + y.get(j, i));
            y.set(i, j, v);
            y.set(j, i, v);
        }
    }
    y
}

/// Number of eigenvalues of the pencil (K Sym(A) K, K) above μ; `None` on a zero pivot.
fn count_above(y: &BandMatrix, d: &Discretisation, mu: f64) -> Option<usize> {
    let n = d.n;
    let h = d.h();
    let mut s = y.clone();
    for i in 0..n {
        s.set(i, i, y.get(i, i) - mu * d.k_diag(i) / (h * h));
        if i + 1 < n {
            s.set(i, i + 1, y.get(i, i + 1) + mu / (h * h));
            s.set(i + 1, i, y.get(i + 1, i) + mu / (h * h));
        }
    }
    s.symmetric_inertia().map(|(pos, _)| pos)
}

/// A rigorous upper bound σ ≥ μ_max ≥ Re λ for every eigenvalue of M (module doc).
fn real_part_bound(d: &Discretisation) -> Result<f64, TheoryError> {
    let y = congruent_symmetric_part(d);
    let count = |mu: f64| {
        // A zero pivot means μ is (numerically) an eigenvalue: nudge it.
        (0..4)
            .find_map(|k| count_above(&y, d, mu * (1.0 + 1e-12 * k as f64) + 1e-300 * k as f64))
            .ok_or_else(|| TheoryError::LinearAlgebra("inertia count broke down".into()))
    };
    // μ_max ≥ 0: the rigid rotation has Rayleigh quotient 0.
    let mut lo = 0.0;
    if count(lo)? == 0 {
        return Ok(0.0);
    }
    let mut hi = 1.0;
    let mut steps = 0;
    while count(hi)? > 0 {
        lo = hi;
        hi *= 4.0;
        steps += 1;
        if steps > 100 {
            return Err(TheoryError::LinearAlgebra(
                "no upper bound on the spectrum".into(),
            ));
        }
    }
    // σ only has to lie above λ₁; 1e-3 of it costs a few inverse iterations at most.
    while hi - lo > 1e-3 * hi {
        let mid = 0.5 * (lo + hi);
        if count(mid)? > 0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(hi)
}

/// The O(n) search of the module doc; an error where it cannot certify its answer.
fn banded_linear_mode(d: &Discretisation) -> Result<LinearMode, TheoryError> {
    let n = d.n;
    let m = n - 1;
    let r = reduced_band(d);
    let r_norm = (0..m)
        .map(|i| {
            (i.saturating_sub(2)..=(i + 2).min(m - 1))
                .map(|j| r.get(i, j).abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    let bound = real_part_bound(d)?;
    let shifted = |shift: f64| -> Result<super::band::BandLu, TheoryError> {
        let mut a = BandMatrix::zeros(m, 2, 2);
        for i in 0..m {
            for j in i.saturating_sub(2)..=(i + 2).min(m - 1) {
                a.set(i, j, r.get(i, j) - if i == j { shift } else { 0.0 });
            }
        }
        a.lu()
    };
    // σ strictly above the bound, so σI − R is regular even if the bound is attained.
    let sigma = bound + 1e-9 * bound.abs().max(1.0);
    let lu = shifted(sigma)?;
    let mut z = vec![1.0; m];
    let mut rz = vec![0.0; m];
    let mut lambda = f64::NAN;
    let mut converged = false;
    for _ in 0..300 {
        lu.solve_mut(&mut z);
        let norm = z.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(TheoryError::LinearAlgebra(
                "inverse iteration broke down".into(),
            ));
        }
        z.iter_mut().for_each(|x| *x /= norm);
        r.mul_vec(&z, &mut rz);
        let next: f64 = z.iter().zip(&rz).map(|(a, b)| a * b).sum();
        if (next - lambda).abs() <= 1e-15 * r_norm + 1e-14 * next.abs() {
            lambda = next;
            converged = true;
            break;
        }
        lambda = next;
    }
    let residual = z
        .iter()
        .zip(&rz)
        .map(|(a, b)| (b - lambda * a).abs())
        .fold(0.0, f64::max);
    if !converged || residual > 1e-10 * r_norm || lambda > sigma {
        return Err(TheoryError::LinearAlgebra(format!(
            "banded search not certified (λ = {lambda}, σ = {sigma}, residual {residual:e})"
        )));
    }
    // The mode as in the dense path: inverse iteration just off λ, from ψ = 1.
    let shift = lambda + 1e-10 * lambda.abs().max(1.0);
    let lu = shifted(shift)?;
    let mut psi = vec![1.0; m];
    for _ in 0..4 {
        lu.solve_mut(&mut psi);
        let norm = psi.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(TheoryError::LinearAlgebra(
                "inverse iteration broke down".into(),
            ));
        }
        psi.iter_mut().for_each(|x| *x /= norm);
    }
    let mut v = DVector::zeros(n);
    for i in 1..n {
        v[i] = v[i - 1] + psi[i - 1];
    }
    let mut mv = vec![0.0; n];
    d.linear_rhs(v.as_slice(), &mut mv);
    finish_mode(d, lambda, v, DVector::from_vec(mv))
}

/// Growth rate λ(Γ) at resolution n.
pub fn growth_rate(n: usize, gamma: f64) -> Result<f64, TheoryError> {
    linear_mode(&Discretisation::new(n, gamma)).map(|m| m.growth_rate)
}

/// The discrete critical activity: where λ(Γ) = 0 (Brent in [20, 40]).
pub fn discrete_critical_gamma(n: usize) -> Result<f64, TheoryError> {
    let f = |g: f64| growth_rate(n, g);
    Ok(crate::theory::roots::brent("discrete λ(Γ) = 0", &f, 20.0, 40.0, 1e-12, 200)?.x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::critical::critical_gamma;

    /// λ crosses zero at the hypergeometric Γc, with second-order convergence in n.
    #[test]
    fn growth_rate_crosses_zero_at_critical_gamma() {
        let gc = critical_gamma().unwrap();
        let errs: Vec<f64> = [16usize, 32, 64]
            .iter()
            .map(|&n| (discrete_critical_gamma(n).unwrap() - gc).abs())
            .collect();
        eprintln!("discrete Γc error n=16,32,64: {errs:?}");
        assert!(errs[2] < 2e-2, "{errs:?}");
        assert!(
            errs[0] / errs[1] > 3.0 && errs[1] / errs[2] > 3.0,
            "not O(h²): {errs:?}"
        );
        assert!(growth_rate(64, 0.9 * gc).unwrap() < 0.0);
        assert!(growth_rate(64, 1.1 * gc).unwrap() > 0.0);
    }

    /// The mode satisfies M v = λ v (residual) and is normalised to unit head angle.
    #[test]
    fn mode_is_an_eigenvector_of_the_full_operator() {
        for &g in &[40.0, 100.0, 1000.0] {
            let d = Discretisation::new(64, g);
            let lm = linear_mode(&d).unwrap();
            let mut mv = vec![0.0; 64];
            d.linear_rhs(&lm.mode, &mut mv);
            let scale = lm.growth_rate.abs() * lm.mode.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for i in 0..64 {
                assert!(
                    (mv[i] - lm.growth_rate * lm.mode[i]).abs() < 1e-6 * scale,
                    "Γ={g} i={i}"
                );
            }
            assert!((d.head_angle(&lm.mode) - 1.0).abs() < 1e-12);
            eprintln!("Γ = {g}: λ = {}", lm.growth_rate);
        }
    }

    /// The closed-form pentadiagonal R equals D M E assembled densely from the operator.
    #[test]
    fn banded_reduced_operator_equals_dense() {
        for &(n, g) in &[(3usize, 10.0), (16, 45.0), (64, 22_000.0)] {
            let d = Discretisation::new(n, g);
            let dense = reduced_matrix(&operator_matrix(&d));
            let band = reduced_band(&d);
            let scale = dense.amax();
            for i in 0..n - 1 {
                for j in 0..n - 1 {
                    let err = (dense[(i, j)] - band.get(i, j)).abs();
                    assert!(err <= 1e-12 * scale, "n={n} ({i},{j}): {err:e}");
                }
            }
        }
    }

    /// The O(n) search reproduces the dense Schur path — growth rate to 1e-9 relative or 1e-7
    /// absolute (both methods carry an absolute rounding error ~ε_mach‖R‖ ≈ 3e-8 at n = 64,
    /// which near Γc, λ ≈ 13, is 2e-9 relative; measured 1.7e-8), mode to 1e-7 — over the workflow's 30-Γ library (Γ − Γc geometric
    /// from 0.05Γc to 728Γc), below Γc, at 0.9Γc and at n = 16, 128, 256; and its shift is an
    /// upper bound on λ.
    #[test]
    fn banded_search_matches_dense_schur() {
        let gc = critical_gamma().unwrap();
        let excess = crate::theory::sweep::geometric_gammas(0.05 * gc, 728.0 * gc, 30);
        let mut cases: Vec<(usize, f64)> = excess.iter().map(|x| (64, gc + x)).collect();
        cases.extend([
            (64, 20.0),
            (64, 0.9 * gc),
            (16, 100.0),
            (128, 1000.0),
            (256, 5000.0),
        ]);
        for (n, g) in cases {
            let d = Discretisation::new(n, g);
            let fast = banded_linear_mode(&d).unwrap_or_else(|e| panic!("n={n} Γ={g}: {e}"));
            let dense = linear_mode_dense(&d).unwrap();
            let diff = (fast.growth_rate - dense.growth_rate).abs();
            assert!(
                diff < 1e-9 * dense.growth_rate.abs() || diff < 1e-7,
                "n={n} Γ={g}: λ {} vs {}",
                fast.growth_rate,
                dense.growth_rate
            );
            let mode_err = fast
                .mode
                .iter()
                .zip(&dense.mode)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(mode_err < 1e-7, "n={n} Γ={g}: mode differs by {mode_err:e}");
            assert!(real_part_bound(&d).unwrap() >= dense.growth_rate);
        }
    }
}
