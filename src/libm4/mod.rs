//! libm's functions four lanes at a time, bit for bit: `sin_cos` for the Kirchhoff right-hand
//! side and the profile fits' contours ([`sincos`]), `atan2` for the bead chain's turning angles
//! ([`atan2`]). Each is a transcription of glibc 2.36's FMA build into AVX2+FMA lanes, used
//! only where it gives the local libm's bits (each checks itself once per process), so results
//! do not change; what they buy is time (`cargo bench --bench theory`, `--bench simulate`).
//! Below every other module: theory and simulate both use it.

// Off x86_64 only the libm fallbacks are used.
#![cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]

pub mod atan2;
pub mod sincos;

/// `fn name(args) -> ret { body }`, with the body compiled twice: for AVX2, run when the CPU
/// has it (checked at run time; the check is one cached load), and for baseline x86-64. For
/// loops the compiler vectorises into four-lane AVX2 instructions when allowed to: without
/// FMA enabled (and Rust never contracts) each lane rounds as the scalar code does, so both
/// versions give the same bits. Arguments are plain `name: Type` pairs.
macro_rules! avx2_or_baseline {
    ($(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[inline(always)]
            fn body($($arg: $ty),*) $(-> $ret)? $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2($($arg: $ty),*) $(-> $ret)? {
                    body($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: the CPU has AVX2 (checked just above).
                    return unsafe { avx2($($arg),*) };
                }
            }
            body($($arg),*)
        }
    };
}
pub(crate) use avx2_or_baseline;

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::{__m256d, _mm256_set1_pd};

/// `v` in all four lanes.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
fn splat(v: f64) -> __m256d {
    _mm256_set1_pd(v)
}

/// Once per process (`verdict` keeps it): whether a four-lane function may run its vector
/// code. The CPU must have AVX2 and FMA, and `matches_libm`, run only then, must have found the
/// vector code equal to the local libm on its probe set.
#[cfg(target_arch = "x86_64")]
fn vector_allowed(
    verdict: &std::sync::OnceLock<bool>,
    matches_libm: impl FnOnce() -> bool,
) -> bool {
    *verdict.get_or_init(|| {
        is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") && matches_libm()
    })
}

/// A table of doubles from their bits (as read from libm), each row padded with zeros to `P`
/// columns; `const`, so both tables are built at compile time.
const fn table_from_bits<const R: usize, const C: usize, const P: usize>(
    bits: &[[u64; C]; R],
) -> [[f64; P]; R] {
    let mut t = [[0.0; P]; R];
    let mut i = 0;
    while i < R {
        let mut j = 0;
        while j < C {
            t[i][j] = f64::from_bits(bits[i][j]);
            j += 1;
        }
        i += 1;
    }
    t
}

/// Equal bits, or both NaN (libm's NaN payloads are not part of what is matched).
fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Every item of `v` in every lane of a four-lane call, beside items from elsewhere in `v`:
/// `check` gets each such quadruple (the tests of both functions).
#[cfg(test)]
fn each_in_every_lane<T: Copy>(v: &[T], mut check: impl FnMut([T; 4])) {
    for (i, &x) in v.iter().enumerate() {
        let others = [
            v[(i + 11) % v.len()],
            v[(i + 101) % v.len()],
            v[(i + 997) % v.len()],
        ];
        for lane in 0..4 {
            let mut q = [others[0], others[1], others[2], others[lane % 3]];
            q[lane] = x;
            check(q);
        }
    }
}
