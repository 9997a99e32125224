//! Special functions for p-values: log-gamma, regularized incomplete gamma and beta functions,
//! the normal and Student-t tail probabilities.
//!
//! log-gamma and erfc come from `libm`. The regularized incomplete gamma and beta functions are
//! written by hand because no crate already in the build provides them (statrs would be one
//! more dependency for two functions): the series / Lentz continued fraction of Press et al.,
//! *Numerical Recipes*, 3rd ed., §6.2 and §6.4. Accuracy is close to machine precision for the
//! arguments used here; the tests compare with tabulated values (Abramowitz & Stegun) and with
//! closed forms (Cauchy and ν = 2 Student-t laws).

const EPS: f64 = 1e-16;
const FPMIN: f64 = 1e-300;
const MAX_ITER: usize = 10_000;

/// ln Γ(x) for x > 0 (libm's `lgamma`, the FreeBSD msun algorithm).
pub fn ln_gamma(x: f64) -> f64 {
    libm::lgamma(x)
}

/// Regularized upper incomplete gamma function Q(a, x) = Γ(a, x)/Γ(a), a > 0, x ≥ 0.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let prefactor = (-x + a * x.ln() - ln_gamma(a)).exp();
    if x < a + 1.0 {
        // Series for P converges fast here; Q = 1 − P.
        let mut ap = a;
        let mut del = 1.0 / a;
        let mut sum = del;
        for _ in 0..MAX_ITER {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * EPS {
                break;
            }
        }
        1.0 - sum * prefactor
    } else {
        // Continued fraction for Q (modified Lentz), accurate deep in the tail.
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / FPMIN;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..MAX_ITER {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < FPMIN {
                d = FPMIN;
            }
            c = b + an / c;
            if c.abs() < FPMIN {
                c = FPMIN;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < EPS {
                break;
            }
        }
        prefactor * h
    }
}

/// Complementary error function (libm's `erfc`; the one implementation in the crate).
pub fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}

/// Standard normal upper tail P(Z > z).
pub fn normal_sf(z: f64) -> f64 {
    0.5 * erfc(z / std::f64::consts::SQRT_2)
}

/// Standard normal distribution function P(Z ≤ z).
pub fn normal_cdf(z: f64) -> f64 {
    normal_sf(-z)
}

/// One modified-Lentz update with partial numerator `aa`; returns the factor for `h`.
/// FPMIN keeps the recurrences off an exact zero (Numerical Recipes §5.2).
fn lentz_step(aa: f64, c: &mut f64, d: &mut f64) -> f64 {
    let guard = |x: f64| if x.abs() < FPMIN { FPMIN } else { x };
    *d = 1.0 / guard(1.0 + aa * *d);
    *c = guard(1.0 + aa / *c);
    *d * *c
}

/// Continued fraction of the incomplete beta function (Numerical Recipes `betacf`): even and
/// odd partial numerators alternate, each applied by a Lentz step.
fn beta_continued_fraction(a: f64, b: f64, x: f64) -> f64 {
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < FPMIN {
        d = FPMIN;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..MAX_ITER {
        let m = m as f64;
        let m2 = 2.0 * m;
        h *= lentz_step(m * (b - m) * x / ((qam + m2) * (a + m2)), &mut c, &mut d);
        let del = lentz_step(
            -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2)),
            &mut c,
            &mut d,
        );
        h *= del;
        if (del - 1.0).abs() < EPS {
            break;
        }
    }
    h
}

/// Regularized incomplete beta function I_x(a, b), a, b > 0, 0 ≤ x ≤ 1.
pub fn beta_inc(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_bt = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    let bt = ln_bt.exp();
    // Use the symmetry I_x(a,b) = 1 − I_{1−x}(b,a) where the fraction converges fastest.
    if x < (a + 1.0) / (a + b + 2.0) {
        bt * beta_continued_fraction(a, b, x) / a
    } else {
        1.0 - bt * beta_continued_fraction(b, a, 1.0 - x) / b
    }
}

/// Two-sided Student-t tail probability P(|T| ≥ |t|) with `df` degrees of freedom (df > 0, may
/// be fractional as in Welch's test): I_{ν/(ν+t²)}(ν/2, 1/2).
pub fn student_t_two_sided(t: f64, df: f64) -> f64 {
    beta_inc(0.5 * df, 0.5, df / (df + t * t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs().max(1e-300)
    }

    #[test]
    fn ln_gamma_matches_factorials_and_sqrt_pi() {
        // Γ(n) = (n−1)!, Γ(1/2) = √π (closed forms).
        let mut fact = 1.0_f64;
        for n in 1..20 {
            assert!(
                close(ln_gamma(n as f64), fact.ln(), 1e-13) || fact == 1.0,
                "n={n}"
            );
            fact *= n as f64;
        }
        assert!(ln_gamma(1.0).abs() < 1e-14 && ln_gamma(2.0).abs() < 1e-14);
        assert!(close(
            ln_gamma(0.5),
            std::f64::consts::PI.sqrt().ln(),
            1e-14
        ));
        assert!(close(ln_gamma(0.1), 2.252_712_651_734_206, 1e-13));
    }

    #[test]
    fn erfc_matches_abramowitz_stegun_table() {
        // A&S Table 7.1 and high-precision values of erfc.
        assert!(close(erfc(1.0), 0.157_299_207_050_285_13, 1e-13));
        assert!(close(erfc(0.5), 0.479_500_122_186_953_5, 1e-13));
        assert!(close(erfc(3.0), 2.209_049_699_858_544e-5, 1e-12));
        assert!(close(erfc(-1.0), 1.842_700_792_949_715, 1e-13));
        assert!(close(normal_cdf(1.959_963_984_540_054), 0.975, 1e-13));
        assert!(close(normal_sf(5.0), 2.866_515_718_791_939e-7, 1e-11));
    }

    #[test]
    fn student_t_matches_closed_forms_and_tables() {
        for &t in &[0.1_f64, 0.7, 1.0, 2.5, 10.0] {
            // ν = 1 is the Cauchy law: P(|T|>t) = 1 − 2 atan(t)/π.
            let cauchy = 1.0 - 2.0 * t.atan() / std::f64::consts::PI;
            assert!(close(student_t_two_sided(t, 1.0), cauchy, 1e-12), "t={t}");
            // ν = 2: P(|T|>t) = 1 − t/√(2+t²).
            let nu2 = 1.0 - t / (2.0 + t * t).sqrt();
            assert!(close(student_t_two_sided(t, 2.0), nu2, 1e-12), "t={t}");
        }
        // Tabulated 97.5% quantile for ν = 10.
        assert!(close(
            student_t_two_sided(2.228_138_851_986_273_5, 10.0),
            0.05,
            1e-10
        ));
        assert_eq!(student_t_two_sided(0.0, 7.0), 1.0);
    }
}
