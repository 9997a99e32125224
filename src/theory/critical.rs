//! The critical activity coefficient Γc = L³f/B of a gliding filament with a pinned, torque-free
//! head: the smallest root of the force boundary condition of the rotor equation (Methods,
//! "Critical length"; first found by Sekimoto et al., PRL 75, 172 (1995)),
//!
//! F(k) = 2k ₀F₁(;4/3;−k/9) ₁F₂(1/3;2/3,4/3;−k/9)
//!      + ₀F₁(;2/3;−k/9) {2 − k ₁F₂(2/3;4/3,5/3;−k/9)} − 2 = 0,   k ≈ 30.5722.
//!
//! Also Euler's heavy clamped column, ₀F₁(;2/3;−k/9) = 0 (i.e. J_{−1/3}(2√k/3) = 0), k = 7.837
//! (Elishakoff, "A closed-form solution to the problem of Euler's column under self weight",
//! 2000), as a check of the same machinery. Independent checks by shooting: `rotor.rs`.

use super::TheoryError;
use super::roots::{Root, scan_roots};
use super::special::{hyp0f1_with_bound, hyp1f2_with_bound};

/// Relative tolerance of the root refinement (Brent).
pub const ROOT_TOL_REL: f64 = 1.0e-15;

/// The force boundary condition F(k) of the module doc and its absolute error bound.
pub fn force_condition(k: f64) -> Result<(f64, f64), TheoryError> {
    let z = -k / 9.0;
    let a = hyp0f1_with_bound(4.0 / 3.0, z)?;
    let b = hyp1f2_with_bound(1.0 / 3.0, 2.0 / 3.0, 4.0 / 3.0, z)?;
    let c = hyp0f1_with_bound(2.0 / 3.0, z)?;
    let d = hyp1f2_with_bound(2.0 / 3.0, 4.0 / 3.0, 5.0 / 3.0, z)?;
    let value = 2.0 * k * a.value * b.value + c.value * (2.0 - k * d.value) - 2.0;
    let bound = 2.0 * k * (a.abs_error_bound * b.value.abs() + a.value.abs() * b.abs_error_bound)
        + c.abs_error_bound * (2.0 - k * d.value).abs()
        + c.value.abs() * k * d.abs_error_bound
        + 8.0
            * f64::EPSILON
            * (2.0 * k * (a.value * b.value).abs() + (c.value * k * d.value).abs() + 2.0);
    Ok((value, bound))
}

/// The first `n` roots of the force condition (k = 0 is the trivial root and excluded), with
/// the Brent iteration counts. Roots lie near (3πm/2 − …)², spaced ≥ 77 apart; the scan uses
/// steps of 2.
pub fn critical_gamma_roots_detailed(n: usize, tol_rel: f64) -> Result<Vec<Root>, TheoryError> {
    let f = |k: f64| force_condition(k).map(|(v, _)| v);
    scan_roots("force boundary condition", &f, 1.0, 2.0, 1.0e4, n, tol_rel)
}

/// The first `n` non-trivial roots Γc = Γ₁ < Γ₂ < … of the force condition.
pub fn critical_gamma_roots(n: usize) -> Result<Vec<f64>, TheoryError> {
    Ok(critical_gamma_roots_detailed(n, ROOT_TOL_REL)?
        .into_iter()
        .map(|r| r.x)
        .collect())
}

/// The critical activity coefficient Γc ≈ 30.5722 (smallest non-trivial root).
pub fn critical_gamma() -> Result<f64, TheoryError> {
    critical_gamma_roots(1).map(|r| r[0])
}

/// Euler's heavy column prefactor k (L_c = (k B / f_g)^{1/3}): smallest root of ₀F₁(;2/3;−k/9).
pub fn heavy_column_gamma() -> Result<f64, TheoryError> {
    let f = |k: f64| hyp0f1_with_bound(2.0 / 3.0, -k / 9.0).map(|v| v.value);
    Ok(scan_roots("heavy column", &f, 0.5, 0.5, 100.0, 1, ROOT_TOL_REL)?[0].x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper quotes Γc ≈ 30.5722 (Results and Methods) and 7.837 for Euler's column.
    #[test]
    fn roots_match_published_digits() {
        let gc = critical_gamma().unwrap();
        assert!((gc - 30.5722).abs() < 5e-5, "{gc}");
        let hc = heavy_column_gamma().unwrap();
        assert!((hc - 7.837).abs() < 5e-4, "{hc}");
    }

    /// The force condition at the root is zero within its own error bound, and the bound is tiny
    /// compared to the slope there, so the root is known to ≤ 1e-12 relative.
    #[test]
    fn root_is_resolved_to_1e_12() {
        let gc = critical_gamma().unwrap();
        let (v, bound) = force_condition(gc).unwrap();
        let dk = 1e-6 * gc;
        let slope = (force_condition(gc + dk).unwrap().0 - force_condition(gc - dk).unwrap().0)
            / (2.0 * dk);
        assert!(
            v.abs() <= bound + 4.0 * f64::EPSILON * gc * slope.abs(),
            "{v} {bound}"
        );
        assert!(
            (bound / slope.abs()) / gc < 1e-13,
            "bound {bound} slope {slope}"
        );
        // A change of 1e-12·Γc flips or moves F by far more than its error bound.
        let f_plus = force_condition(gc * (1.0 + 1e-12)).unwrap();
        let f_minus = force_condition(gc * (1.0 - 1e-12)).unwrap();
        assert!(f_plus.0 * f_minus.0 < 0.0);
    }

    /// ₀F₁(;2/3;−x²/4) ∝ x^{1/3} J_{−1/3}(x) (DLMF 10.16.9), so the heavy-column root in
    /// x = 2√k/3 is j_{−1/3,1} = 1.866350858873895 (computed independently with mpmath 1.3,
    /// `findroot(besselj(-1/3, x), 1.87)`, 30 digits).
    #[test]
    fn heavy_column_is_first_zero_of_j_minus_third() {
        let hc = heavy_column_gamma().unwrap();
        let j = 2.0 * hc.sqrt() / 3.0;
        assert!((j - 1.866_350_858_873_895).abs() < 1e-13, "{j}");
    }

    /// Against an independent 30-digit evaluation of the same condition (mpmath 1.3,
    /// `findroot` on `hyp0f1`/`hyp1f2` at mp.dps = 30): 30.57218527764167541632…,
    /// 108.0729283751847610794…, 229.4503272263132064813….
    #[test]
    fn roots_match_arbitrary_precision_reference() {
        let r = critical_gamma_roots(3).unwrap();
        let reference = [
            30.572_185_277_641_675,
            108.072_928_375_184_76,
            229.450_327_226_313_2,
        ];
        for (a, b) in r.iter().zip(reference) {
            assert!(((a - b) / b).abs() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn higher_roots_are_increasing_and_separated() {
        let r = critical_gamma_roots(5).unwrap();
        assert_eq!(r.len(), 5);
        for w in r.windows(2) {
            assert!(w[1] - w[0] > 70.0, "{r:?}");
        }
    }
}
