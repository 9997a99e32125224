//! `sin_cos_4` (`libm4::sincos`) against libm's `f64::sin_cos`, bit for bit, lane by
//! lane: a tenth of the sweep in every test run, all of it (1.2·10⁸ arguments, a few seconds in
//! a release build) with `cargo test --release --test sincos_bits -- --ignored --nocapture`.
//! The quick test that runs in debug builds is in the module itself.

use buckle::libm4::sincos::{libm_sin_cos, sin_cos_4};

#[path = "common/splitmix.rs"]
mod splitmix;
#[path = "common/sweep.rs"]
mod sweep_totals;
use splitmix::Rng;
use sweep_totals::Totals;

#[derive(Default)]
struct Tally {
    values: u64,
    mismatches: u64,
}

impl Tally {
    fn check(&mut self, x: [f64; 4]) {
        let outputs = [("sin_cos_4", sin_cos_4(x))];
        let same = |a: f64, b: f64| {
            if b.is_nan() {
                a.is_nan()
            } else {
                a.to_bits() == b.to_bits()
            }
        };
        for i in 0..4 {
            let (rs, rc) = libm_sin_cos(x[i]);
            self.values += 1;
            for (name, (s, c)) in &outputs {
                if !(same(s[i], rs) && same(c[i], rc)) {
                    self.mismatches += 1;
                    if self.mismatches <= 20 {
                        eprintln!(
                            "MISMATCH {name} x = {:e} ({:#018x}) lane {i}: sin {:e} vs libm {:e}, \
                             cos {:e} vs libm {:e}",
                            x[i],
                            x[i].to_bits(),
                            s[i],
                            rs,
                            c[i],
                            rc
                        );
                    }
                }
            }
        }
    }
    /// Four draws per call, so the lanes of one call usually fall in different regions.
    fn run(&mut self, calls: u64, mut draw: impl FnMut() -> f64) {
        for _ in 0..calls {
            self.check([draw(), draw(), draw(), draw()]);
        }
    }
}

fn hi(k: u64) -> f64 {
    f64::from_bits(k << 32)
}

const HP0: f64 = f64::from_bits(0x3ff9_21fb_5444_2d18);

/// Every place where the algorithm changes branch or table row, from the hex thresholds.
fn thresholds() -> Vec<f64> {
    let mut t = vec![
        hi(0x3e40_0000), // tiny
        hi(0x3e50_0000), // sin's underflow check
        0.126,           // TAYLOR_SIN in do_sin(x, 0)
        hi(0x3feb_6000), // table on x / table on π/2 − |x|
        HP0,             // π/2 − |x| changes sign
        HP0 - 0.126,     // TAYLOR_SIN in do_sin(π/2 − |x|)
        HP0 + 0.126,
        hi(0x4003_68fd), // reduce_sincos
        hi(0x4199_21fb), // __branred (scalar)
        hi(0x7ff0_0000), // inf
    ];
    // Table rows switch at (j + ½)/128, on x and on π/2 − |x|.
    for j in 0..110 {
        let m = (j as f64 + 0.5) / 128.0;
        t.push(m);
        t.push(HP0 - m);
        t.push(HP0 + m);
    }
    // Quadrant switches of the reduction, and near-multiples of π/2 where a is tiny.
    for k in 1..200 {
        t.push((k as f64 - 0.5) * HP0);
        t.push(k as f64 * HP0);
    }
    for k in [1e3, 1e4, 1e5, 1e6, 1e7, 6.7e7] {
        let n = (k / HP0).round();
        t.push(n * HP0);
    }
    t.retain(|&v| v > 0.0);
    t
}

fn special() -> Vec<f64> {
    let mut v = vec![
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE,
        f64::from_bits(1),
        -f64::from_bits(1),
        f64::from_bits(0x000f_ffff_ffff_ffff),
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -f64::NAN,
        f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        1.0,
        -1.0,
        HP0,
        -HP0,
        2.0 * HP0,
        std::f64::consts::PI,
        -std::f64::consts::PI,
        105_414_350.0,
        -105_414_350.0,
        1e300,
    ];
    for t in thresholds() {
        for d in -3i64..=3 {
            let b = t.to_bits() as i64 + d;
            v.push(f64::from_bits(b as u64));
            v.push(-f64::from_bits(b as u64));
        }
    }
    v
}

fn check_list(tally: &mut Tally, v: &[f64]) {
    // Every value in every lane, next to neighbours from elsewhere in the list.
    for (i, &x) in v.iter().enumerate() {
        for lane in 0..4 {
            let mut q = [
                v[(i + 7) % v.len()],
                v[(i + 13) % v.len()],
                v[(i + 29) % v.len()],
                0.5,
            ];
            q[lane] = x;
            tally.check(q);
        }
    }
}

/// A tenth of the sweep (release builds only: the vector code unoptimised is slow): a few tenths of a second in a release build.
#[test]
#[cfg_attr(debug_assertions, ignore = "run in release builds")]
fn a_tenth_of_the_sweep() {
    sweep(1);
}

/// CI sets `BUCKLE_REQUIRE_AVX2_FMA`: there the sweeps must compare the vector code, not libm
/// with itself (which they would, silently, on a CPU or libm where it is not used).
#[test]
fn the_vector_code_is_what_is_compared_where_ci_requires_it() {
    if std::env::var_os("BUCKLE_REQUIRE_AVX2_FMA").is_some() {
        assert!(
            buckle::libm4::sincos::vectorised(),
            "the vector code is not in use here"
        );
    }
}

#[test]
#[ignore = "large sweep; run with --release --test sincos_bits -- --ignored"]
fn random_sweep() {
    sweep(10);
}

/// Every count is `tenths` tenths of the full sweep's.
fn sweep(tenths: u64) {
    let n = |full: u64| full * tenths / 10;
    let mut total = Totals::new("arguments", 46);
    let mut report = |name: &str, t: Tally| total.report(name, t.values, t.mismatches);
    let mut r = Rng(0x5eed);

    let mut t = Tally::default();
    t.run(n(15_000_000), || r.uniform(-2.5, 2.5));
    report("uniform (-2.5, 2.5)", t);

    let mut t = Tally::default();
    t.run(n(2_500_000), || r.uniform(-1.6, 1.6));
    report("uniform (-1.6, 1.6)", t);

    let th = thresholds();
    for ulps in [16u64, 1 << 12, 1 << 24, 1 << 36] {
        let mut t = Tally::default();
        t.run(n(1_000_000), || {
            let i = (r.next() % th.len() as u64) as usize;
            r.signed_near(th[i], ulps)
        });
        report(&format!("within {ulps} ulps of a threshold"), t);
    }

    let mut t = Tally::default();
    for e in -30..=1 {
        t.run(n(100_000), || r.signed_scaled(e));
    }
    report("±m·2^e, e = -30..=1", t);

    let mut t = Tally::default();
    for e in -60..=30 {
        t.run(n(20_000), || r.signed_scaled(e));
    }
    report("±m·2^e, e = -60..=30 (reduction and scalar)", t);

    let mut t = Tally::default();
    for (lo, hi) in [(-10.0, 10.0), (-1e3, 1e3), (-1e6, 1e6), (-1.1e8, 1.1e8)] {
        t.run(n(500_000), || r.uniform(lo, hi));
    }
    report("uniform to ±10, ±1e3, ±1e6, ±1.1e8", t);

    let mut t = Tally::default();
    t.run(n(1_000_000), || {
        // Near k·π/2, where the reduced argument is smallest.
        let k = (r.next() % 67_000_000) as f64;
        r.signed_near(k * HP0, 1 << 20)
    });
    report("near k·π/2, k < 6.7e7", t);

    let mut t = Tally::default();
    t.run(n(1_000_000), || f64::from_bits(r.next()));
    report("random bit patterns", t);

    let mut t = Tally::default();
    t.run(n(250_000), || {
        f64::from_bits(r.next() & 0x800f_ffff_ffff_ffff)
    });
    report("subnormals", t);

    let mut t = Tally::default();
    check_list(&mut t, &special());
    report("special values and thresholds ±3 ulps", t);

    total.finish(buckle::libm4::sincos::vectorised());
}

// glibc's own entry points; elsewhere there is nothing to compare them with.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
unsafe extern "C" {
    fn sincos(x: f64, s: *mut f64, c: *mut f64);
    fn sin(x: f64) -> f64;
}

/// glibc's `sin` and `sincos` are not the same function: at 1.6762650767948966 (π/2 + 27/256,
/// a table boundary) their sines differ in the last bit on this machine. So nothing may rely on
/// LLVM fusing `x.sin()` and `x.cos()` into one `sincos` (it does not always): the four-lane
/// code reproduces `sincos`, and its fallbacks and checks call it by name (`libm_sin_cos`).
/// Here: `libm_sin_cos` and `sin_cos_4` are `sincos` at that point and beside it, whether or
/// not `sin` differs there (printed).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[test]
fn the_reference_is_sincos_by_name() {
    let x0 = 1.676_265_076_794_896_6_f64;
    let around: Vec<f64> = (-8i64..=8)
        .map(|d| f64::from_bits((x0.to_bits() as i64 + d) as u64))
        .collect();
    let mut sin_differs = 0;
    for q in around.chunks_exact(4) {
        let (s4, c4) = sin_cos_4([q[0], q[1], q[2], q[3]]);
        for (k, &x) in q.iter().enumerate() {
            let (mut s, mut c) = (0.0, 0.0);
            // SAFETY: plain libm calls; the out-pointers are to live locals.
            let s1 = unsafe {
                sincos(x, &mut s, &mut c);
                sin(x)
            };
            let by_name = libm_sin_cos(x);
            assert_eq!(
                [by_name.0, by_name.1].map(f64::to_bits),
                [s, c].map(f64::to_bits)
            );
            assert_eq!(
                [s4[k], c4[k]].map(f64::to_bits),
                [s, c].map(f64::to_bits),
                "x = {x:e}"
            );
            sin_differs += usize::from(s1.to_bits() != s.to_bits());
        }
    }
    println!("sin differs from sincos at {sin_differs} of 16 arguments around {x0}");
}
