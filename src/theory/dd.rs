//! Double-double arithmetic (an unevaluated sum hi + lo of two f64, ~106 bits), used to sum
//! alternating hypergeometric series whose terms are far larger than their sum.
//!
//! Algorithms from Hida, Li & Bailey, "Library for double-double and quad-double arithmetic"
//! (2001), and Knuth's TwoSum / FMA-based TwoProd. Hand-written because the few operations needed
//! (+, ×, ÷) are ~40 lines, smaller than any crate dependency; results are bit-deterministic
//! because only IEEE round-to-nearest operations and `mul_add` are used.

/// A double-double number `hi + lo` with |lo| ≤ ulp(hi)/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dd {
    pub hi: f64,
    pub lo: f64,
}

/// Unit roundoff of double-double arithmetic, 2^-104 (Hida et al. give ≤ 2^-104 per operation
/// for the "sloppy" variants used here within a small constant).
pub(crate) const DD_EPS: f64 = 4.930380657631324e-32;

#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    pub const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };

    pub fn from_f64(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }

    pub fn add_f64(self, b: f64) -> Dd {
        self.add(Dd::from_f64(b))
    }

    pub fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }

    pub fn sub(self, b: Dd) -> Dd {
        self.add(Dd {
            hi: -b.hi,
            lo: -b.lo,
        })
    }

    pub fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self.sub(b.mul(Dd::from_f64(q1)));
        let q2 = r.hi / b.hi;
        let r = r.sub(b.mul(Dd::from_f64(q2)));
        let q3 = r.hi / b.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo }.add_f64(q3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 1/3 · 3 = 1 and (1 + 2^-80) − 1 = 2^-80: beyond f64, exact in double-double.
    #[test]
    fn double_double_resolves_below_f64_precision() {
        let third = Dd::ONE.div(Dd::from_f64(3.0));
        let back = third.mul(Dd::from_f64(3.0)).sub(Dd::ONE);
        assert!(back.to_f64().abs() < 1e-31, "{back:?}");
        let tiny = 2f64.powi(-80);
        let x = Dd::ONE.add_f64(tiny).sub(Dd::ONE);
        assert_eq!(x.to_f64(), tiny);
    }
}
