//! Generalized hypergeometric functions ₀F₁(;b;z) and ₁F₂(a;b₁,b₂;z) for real z, as needed by the
//! force boundary condition for the critical activity coefficient (Methods, "Critical length").
//!
//! # How the series is summed
//! Both are entire functions, summed directly from their Taylor series
//! t₀ = 1, t_m = t_{m−1} · z ∏(a+m−1) / (m ∏(b_i+m−1)) (DLMF 16.2.1) in double-double arithmetic
//! (≈106 bits, see `dd.rs`). Working beyond f64 matters for z < 0: the series alternates and its
//! largest term is ~e^{2√|z|} while the sum is O(1), so f64 summation would lose
//! log10(e^{2√|z|}) digits.
//!
//! # Stopping rule and error bound
//! Terms are added until m ≥ m₀ = 2(|a|+|b₁|+|b₂|)+2 (past m₀ the term ratio decreases
//! monotonically, being a ratio of polynomials whose roots all lie below m₀), the next term
//! ratio ρ is < 1/2, and |t_m| ≤ 2^-106 |S|. The tail is then bounded by |t_m|ρ/(1−ρ) ≤ |t_m|.
//! The absolute error bound returned is
//! `tail + 16·N·ε_dd·Σ|t_m| + ε_f64·|S|`, (N = number of terms, ε_dd = 2^-104): each term
//! carries ≤ 8 double-double roundings per recurrence step, accumulated over the terms.
//!
//! # Range of 1e-13 relative accuracy
//! The relative bound is ≈ ε_dd·N·Σ|t_m|/|S| + 1.1e-16. For z ≥ 0 all terms are positive,
//! Σ|t_m| = S and the bound is ~1e-16 for all 0 ≤ z ≤ `MAX_ABS_Z` (= 1e5, so that terms stay far
//! from f64 overflow). For z < 0, Σ|t_m| = ₀F₁(;b;|z|) ~ e^{2√|z|}, so the relative accuracy is
//! ≲1e-13 for |z| ≲ 300 away from zeros of the function; near a zero relative accuracy is
//! impossible for any method (infinite condition number), and the functions return
//! [`TheoryError::SeriesPrecision`] rather than a number with unknown digits. Root finders that
//! need the value near a zero use the `_with_bound` variants, which return the absolute bound.
//!
//! Reference values used in the tests: DLMF 10.16.9/10.39.9 (half-integer b give cos, sin, cosh,
//! sinh), A&S Table 9.1 (J₀, J₁), DLMF 9.2.3–9.2.4 and Table 9.9.1 (Ai(0), Ai'(0), Airy zeros),
//! DLMF 6.6.5 (Si(x) = x·₁F₂(1/2;3/2,3/2;−x²/4)) checked against Romberg quadrature.

use super::TheoryError;
use super::dd::{DD_EPS, Dd};

/// Largest |z| accepted.
pub const MAX_ABS_Z: f64 = 1.0e5;
/// Relative accuracy that [`hyp0f1`] and [`hyp1f2`] guarantee or refuse.
pub const REL_TOL: f64 = 1.0e-13;
const MAX_TERMS: usize = 100_000;

/// A summed series: its value, a rigorous-in-practice absolute error bound, and the terms used.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SeriesValue {
    pub value: f64,
    pub abs_error_bound: f64,
    pub terms: usize,
}

impl SeriesValue {
    /// Relative error bound (infinite at an exact zero).
    pub fn rel_error_bound(&self) -> f64 {
        self.abs_error_bound / self.value.abs()
    }
}

fn check_params(function: &'static str, lower: &[f64], z: f64) -> Result<(), TheoryError> {
    if !z.is_finite() || z.abs() > MAX_ABS_Z {
        return Err(TheoryError::InvalidArgument {
            what: function,
            why: format!("z = {z} outside [-{MAX_ABS_Z}, {MAX_ABS_Z}]"),
        });
    }
    for &b in lower {
        if !b.is_finite() || (b <= 0.0 && b == b.round()) {
            return Err(TheoryError::InvalidArgument {
                what: function,
                why: format!(
                    "lower parameter b = {b} must be finite and not a non-positive integer"
                ),
            });
        }
    }
    Ok(())
}

/// Sums Σ t_m with the recurrence of the module doc, optionally truncated after `max_terms`
/// (used by the accuracy tables to show error versus number of terms).
pub(crate) fn sum_series(
    upper: &[f64],
    lower: &[f64],
    z: f64,
    max_terms: usize,
) -> Result<SeriesValue, TheoryError> {
    let zd = Dd::from_f64(z);
    let mut term = Dd::ONE;
    let mut sum = Dd::ONE;
    let mut abs_sum = 1.0f64;
    let m0 = 2.0 * (upper.iter().chain(lower).map(|p| p.abs()).sum::<f64>()) + 2.0;
    let mut m = 1usize;
    let mut tail = 0.0;
    loop {
        let mf = m as f64;
        let mut num = zd;
        for &a in upper {
            num = num.mul(Dd::from_f64(a).add_f64(mf - 1.0));
        }
        let mut den = Dd::from_f64(mf);
        for &b in lower {
            den = den.mul(Dd::from_f64(b).add_f64(mf - 1.0));
        }
        let ratio = num.div(den);
        let ratio_abs = ratio.to_f64().abs();
        let t_abs = term.to_f64().abs();
        // Stop before adding t_m if the remaining tail Σ_{j≥m} is below the working precision.
        if mf >= m0 && ratio_abs < 0.5 && t_abs * ratio_abs <= 1.2e-32 * sum.to_f64().abs() {
            tail = t_abs * ratio_abs / (1.0 - ratio_abs);
            break;
        }
        if term.hi == 0.0 {
            break; // terminating series (an upper parameter is a non-positive integer)
        }
        if m >= max_terms {
            // Truncated on request: the error is the (unknown) tail; estimate it by the next term.
            tail = t_abs * ratio_abs;
            break;
        }
        term = term.mul(ratio);
        sum = sum.add(term);
        abs_sum += term.to_f64().abs();
        if !abs_sum.is_finite() {
            return Err(TheoryError::InvalidArgument {
                what: "hypergeometric series",
                why: format!("terms overflow at z = {z}"),
            });
        }
        m += 1;
    }
    let value = sum.to_f64();
    let bound = tail + 16.0 * (m as f64) * DD_EPS * abs_sum + f64::EPSILON * 0.5 * value.abs();
    Ok(SeriesValue {
        value,
        abs_error_bound: bound,
        terms: m,
    })
}

fn checked(function: &'static str, z: f64, s: SeriesValue) -> Result<f64, TheoryError> {
    let rel = s.rel_error_bound();
    if rel <= REL_TOL {
        Ok(s.value)
    } else {
        Err(TheoryError::SeriesPrecision {
            function,
            z,
            achieved: rel,
            required: REL_TOL,
        })
    }
}

/// ₀F₁(;b;z) with its absolute error bound.
pub fn hyp0f1_with_bound(b: f64, z: f64) -> Result<SeriesValue, TheoryError> {
    check_params("0F1", &[b], z)?;
    sum_series(&[], &[b], z, MAX_TERMS)
}

/// ₁F₂(a;b₁,b₂;z) with its absolute error bound.
pub fn hyp1f2_with_bound(a: f64, b1: f64, b2: f64, z: f64) -> Result<SeriesValue, TheoryError> {
    check_params("1F2", &[b1, b2], z)?;
    if !a.is_finite() {
        return Err(TheoryError::InvalidArgument {
            what: "1F2",
            why: format!("upper parameter a = {a} not finite"),
        });
    }
    sum_series(&[a], &[b1, b2], z, MAX_TERMS)
}

/// ₀F₁(;b;z) to relative accuracy [`REL_TOL`], or an error saying why it cannot be had.
pub fn hyp0f1(b: f64, z: f64) -> Result<f64, TheoryError> {
    checked("0F1", z, hyp0f1_with_bound(b, z)?)
}

/// ₁F₂(a;b₁,b₂;z) to relative accuracy [`REL_TOL`], or an error saying why it cannot be had.
pub fn hyp1f2(a: f64, b1: f64, b2: f64, z: f64) -> Result<f64, TheoryError> {
    checked("1F2", z, hyp1f2_with_bound(a, b1, b2, z)?)
}

/// Airy function Ai(x) = Ai(0)·₀F₁(;2/3;x³/9) + Ai'(0)·x·₀F₁(;4/3;x³/9) (DLMF 9.4.1 in
/// hypergeometric form), with an absolute error bound; valid where the series is (|x| ≲ 15).
pub fn airy_ai_with_bound(x: f64) -> Result<SeriesValue, TheoryError> {
    // DLMF 9.2.3, 9.2.4.
    const AI0: f64 = 0.355_028_053_887_817_2;
    const AIP0: f64 = -0.258_819_403_792_806_8;
    let z = x * x * x / 9.0;
    let f = hyp0f1_with_bound(2.0 / 3.0, z)?;
    let g = hyp0f1_with_bound(4.0 / 3.0, z)?;
    Ok(SeriesValue {
        value: AI0 * f.value + AIP0 * x * g.value,
        abs_error_bound: AI0 * f.abs_error_bound
            + (AIP0 * x).abs() * g.abs_error_bound
            + 2.0 * f64::EPSILON * (AI0 * f.value.abs() + (AIP0 * x * g.value).abs()),
        terms: f.terms.max(g.terms),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// DLMF 10.16.9 with ν = ∓1/2: ₀F₁(;1/2;−x²/4) = cos x, ₀F₁(;3/2;−x²/4) = sin x / x,
    /// and the modified forms cosh x, sinh x / x for +x²/4.
    #[test]
    fn half_integer_parameters_match_trigonometric_closed_forms() {
        for &x in &[0.1, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0] {
            let z = x * x / 4.0;
            assert!(rel(hyp0f1(0.5, -z).unwrap(), x.cos()) < 1e-14, "cos {x}");
            assert!(
                rel(hyp0f1(1.5, -z).unwrap(), x.sin() / x) < 1e-14,
                "sin {x}"
            );
            assert!(rel(hyp0f1(0.5, z).unwrap(), x.cosh()) < 1e-14, "cosh {x}");
            assert!(
                rel(hyp0f1(1.5, z).unwrap(), x.sinh() / x) < 1e-14,
                "sinh {x}"
            );
        }
        // The edge of the documented negative range: z = −289 (x = 34, largest term ~e^34)
        // still meets 1e-13; z = −400 (e^40 ≈ 2e17) is refused rather than returned inaccurate.
        assert!(rel(hyp0f1(0.5, -289.0).unwrap(), 34f64.cos()) < 1e-13);
        assert!(matches!(
            hyp0f1(0.5, -400.0),
            Err(TheoryError::SeriesPrecision { .. })
        ));
        // Large positive z: no cancellation, still exact to f64 rounding.
        let x: f64 = 400.0;
        assert!(rel(hyp0f1(0.5, x * x / 4.0).unwrap(), x.cosh()) < 1e-13);
    }

    /// ₀F₁(;ν+1;−x²/4) = Γ(ν+1)(2/x)^ν J_ν(x) (DLMF 10.16.9); J values from Abramowitz & Stegun
    /// Table 9.1 (15 digits).
    #[test]
    fn bessel_closed_form_matches_tabulated_values() {
        let j0 = [
            (1.0, 0.765_197_686_557_966_6),
            (2.0, 0.223_890_779_141_235_7),
            (5.0, -0.177_596_771_314_338_3),
            (10.0, -0.245_935_764_451_348_3),
        ];
        for (x, j) in j0 {
            assert!(
                rel(hyp0f1(1.0, -x * x / 4.0).unwrap(), j) < 1e-13,
                "J0({x})"
            );
        }
        let j1 = [
            (1.0, 0.440_050_585_744_933_5),
            (2.0, 0.576_724_807_756_873_4),
        ];
        for (x, j) in j1 {
            assert!(
                rel(hyp0f1(2.0, -x * x / 4.0).unwrap() * x / 2.0, j) < 1e-13,
                "J1({x})"
            );
        }
    }

    /// Airy zeros a₁…a₃ (DLMF Table 9.9.1) are zeros of the ₀F₁ combination for Ai.
    #[test]
    fn airy_zeros_from_hypergeometric_series() {
        let zeros = [
            -2.338_107_410_459_767,
            -4.087_949_444_130_971,
            -5.520_559_828_095_551,
        ];
        for a in zeros {
            let v = airy_ai_with_bound(a).unwrap();
            // |Ai'(a_k)| ≈ 0.7–0.9, so |Ai(a_k)| ≲ 1e-15 means the zero is reproduced to ~1e-15.
            assert!(v.value.abs() < 2e-15, "Ai({a}) = {v:?}");
            assert!(v.abs_error_bound < 1e-15);
        }
        assert!(
            rel(
                airy_ai_with_bound(0.0).unwrap().value,
                0.355_028_053_887_817_2
            ) < 1e-15
        );
    }

    /// Romberg integration of sin t / t (independent of the series).
    fn sine_integral_romberg(x: f64) -> f64 {
        let f = |t: f64| if t == 0.0 { 1.0 } else { t.sin() / t };
        let mut r = vec![vec![0.0f64; 20]; 20];
        let mut n = 1usize;
        r[0][0] = 0.5 * x * (f(0.0) + f(x));
        for k in 1..20 {
            n *= 2;
            let h = x / n as f64;
            let mid: f64 = (1..n).step_by(2).map(|i| f(i as f64 * h)).sum();
            r[k][0] = 0.5 * r[k - 1][0] + h * mid;
            for j in 1..=k {
                let p = 4f64.powi(j as i32);
                r[k][j] = r[k][j - 1] + (r[k][j - 1] - r[k - 1][j - 1]) / (p - 1.0);
            }
            if k > 5 && (r[k][k] - r[k - 1][k - 1]).abs() < 1e-16 * r[k][k].abs() {
                return r[k][k];
            }
        }
        r[19][19]
    }

    /// Si(x) = x·₁F₂(1/2;3/2,3/2;−x²/4) (DLMF 6.6.5) against Romberg quadrature and against
    /// the Wilbraham–Gibbs constant Si(π) = 1.851937051982466 (DLMF 6.2, 6.16).
    #[test]
    fn one_f_two_matches_sine_integral() {
        for &x in &[0.3, 1.0, 3.0, 7.0, 15.0, 25.0] {
            let v = x * hyp1f2(0.5, 1.5, 1.5, -x * x / 4.0).unwrap();
            let q = sine_integral_romberg(x);
            assert!(rel(v, q) < 1e-13, "Si({x}): {v} vs {q}");
        }
        let pi = std::f64::consts::PI;
        let si_pi = pi * hyp1f2(0.5, 1.5, 1.5, -pi * pi / 4.0).unwrap();
        assert!(rel(si_pi, 1.851_937_051_982_466) < 1e-15);
    }

    /// ₁F₂(a;a,b;z) = ₀F₁(;b;z) exactly (the upper parameter cancels).
    #[test]
    fn one_f_two_reduces_to_zero_f_one() {
        for &z in &[-30.0, -3.4, 0.7, 50.0] {
            let a = hyp1f2(1.0 / 3.0, 1.0 / 3.0, 2.0 / 3.0, z).unwrap();
            let b = hyp0f1(2.0 / 3.0, z).unwrap();
            assert!(rel(a, b) < 1e-14, "{z}");
        }
    }

    /// Near a zero, or for large negative z, an error is returned instead of garbage; the bound
    /// variant still returns a finite value with an honest absolute bound.
    #[test]
    fn refuses_when_accuracy_cannot_be_kept() {
        let x0 = std::f64::consts::FRAC_PI_2; // zero of cos: 0F1(;1/2;−x²/4)
        let z = -x0 * x0 / 4.0;
        assert!(matches!(
            hyp0f1(0.5, z),
            Err(TheoryError::SeriesPrecision { .. })
        ));
        let v = hyp0f1_with_bound(0.5, z).unwrap();
        // The reference cos x0 differs from the series at the rounded z = −x0²/4 by ≲ |z|ε.
        assert!((v.value - x0.cos()).abs() <= v.abs_error_bound + 2e-16);
        // z = −2500: largest term ~e^100 ≫ 1/ε_dd, impossible in double-double.
        assert!(hyp0f1(0.5, -2500.0).is_err());
        assert!(hyp0f1(0.5, 2.0e5).is_err());
        assert!(hyp0f1(-2.0, 1.0).is_err());
        assert!(hyp0f1(0.5, f64::NAN).is_err());
    }
}
