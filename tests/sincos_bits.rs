//! `sin_cos_4` (`theory::kirchhoff::sincos`) against libm's `f64::sin_cos`, bit for bit, lane by
//! lane: a tenth of the sweep in every test run, all of it (1.2·10⁸ arguments, a few seconds in
//! a release build) with `cargo test --release --test sincos_bits -- --ignored --nocapture`.
//! The quick test that runs in debug builds is in the module itself.

use buckle::theory::kirchhoff::sincos::sin_cos_4;

/// splitmix64: reproducible and dependency-free.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn sign(&mut self, x: f64) -> f64 {
        if self.next() & 1 == 0 { x } else { -x }
    }
    /// Within `ulps` ulps of `t` (> 0, same binade steps), either sign of the argument.
    fn near(&mut self, t: f64, ulps: u64) -> f64 {
        let off = self.next() % (2 * ulps + 1);
        let x = f64::from_bits((t.to_bits() + off).saturating_sub(ulps));
        self.sign(x)
    }
    /// ±m·2^e, m uniform in [1, 2).
    fn scaled(&mut self, e: i32) -> f64 {
        let m = 1.0 + self.unit();
        self.sign(m * 2f64.powi(e))
    }
}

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
            let (rs, rc) = x[i].sin_cos();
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
            buckle::theory::kirchhoff::sincos::vectorised(),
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
    let mut total = Tally::default();
    let mut report = |name: &str, t: Tally| {
        println!(
            "{name:<46} {:>11} arguments, {} mismatches",
            t.values, t.mismatches
        );
        total.values += t.values;
        total.mismatches += t.mismatches;
    };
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
            r.near(th[i], ulps)
        });
        report(&format!("within {ulps} ulps of a threshold"), t);
    }

    let mut t = Tally::default();
    for e in -30..=1 {
        t.run(n(100_000), || r.scaled(e));
    }
    report("±m·2^e, e = -30..=1", t);

    let mut t = Tally::default();
    for e in -60..=30 {
        t.run(n(20_000), || r.scaled(e));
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
        r.near(k * HP0, 1 << 20)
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

    println!(
        "TOTAL {} arguments (vector path: {}), {} mismatches",
        total.values,
        is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
        total.mismatches
    );
    assert_eq!(total.mismatches, 0);
}

// glibc's own entry points; elsewhere there is nothing to compare them with.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
unsafe extern "C" {
    fn sincos(x: f64, s: *mut f64, c: *mut f64);
    fn sin(x: f64) -> f64;
    fn cos(x: f64) -> f64;
}

/// libm's `sin` and `cos` give `sincos`'s bits: `f64::sin_cos` is `(x.sin(), x.cos())`, which
/// optimised builds fuse into one glibc `sincos` call and debug builds leave as two calls, and
/// `sweep::contour_xy` took `sin` and `cos` apart before it took `sin_cos_4`; 2·10⁶ arguments,
/// three quarters in (−3, 3), the rest in (−10³, 10³) and within 10⁻⁶ of k·π/2, k < 700 (all
/// 2·10⁷ with `--ignored`).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[test]
fn sin_and_cos_agree_with_sincos() {
    agree(2_000_000);
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
#[test]
#[ignore = "20 million libm calls; run with --release --test sincos_bits -- --ignored"]
fn sin_and_cos_agree_with_sincos_at_length() {
    agree(20_000_000);
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn agree(n: usize) {
    let mut st = 0x1234_5678_9abc_def0_u64;
    let mut unit = || {
        st = st.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = st;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut differ = 0;
    for k in 0..n {
        let x = match k % 8 {
            0 => 2e3 * unit() - 1e3,
            1 => (700.0 * unit()).floor() * std::f64::consts::FRAC_PI_2 + 2e-6 * unit() - 1e-6,
            _ => 6.0 * unit() - 3.0,
        };
        let (mut s, mut c) = (0.0, 0.0);
        // SAFETY: plain libm calls; the out-pointers are to live locals.
        let (s1, c1) = unsafe {
            sincos(x, &mut s, &mut c);
            (sin(x), cos(x))
        };
        let (s2, c2) = x.sin_cos();
        let bits = [s, c, s1, c1, s2, c2].map(f64::to_bits);
        if bits[2..].chunks(2).any(|p| p != &bits[..2]) {
            differ += 1;
            if differ <= 10 {
                eprintln!("x = {x:e}: sincos ({s:e}, {c:e}), sin/cos ({s1:e}, {c1:e})");
            }
        }
    }
    println!("{n} arguments: sin, cos, f64::sin_cos vs sincos: {differ} differ");
    assert_eq!(differ, 0);
}
