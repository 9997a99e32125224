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

// Index loops are kept where neighbouring entries (stencils, matrix rows) are read together.
#![allow(clippy::needless_range_loop)]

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

/// Growth rate and mode of the most unstable non-trivial mode at (Γ, n).
pub fn linear_mode(d: &Discretisation) -> Result<LinearMode, TheoryError> {
    let n = d.n;
    if n < 3 || !d.gamma.is_finite() {
        return Err(TheoryError::InvalidArgument {
            what: "linear_mode",
            why: format!("need n ≥ 3 and finite Γ, got n = {n}, Γ = {}", d.gamma),
        });
    }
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
    let w = &m * &v - &v * lambda;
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
}
