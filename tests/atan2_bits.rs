//! `atan2_4` (`libm4::atan2`) against libm's `f64::atan2`, bit for bit, lane by lane: a
//! tenth of the sweep in every test run, all of it (9.3·10⁷ pairs, seconds in a release build)
//! with `cargo test --release --test atan2_bits -- --ignored --nocapture`. The quick test that
//! runs in debug builds is in the module itself.

use buckle::libm4::atan2::atan2_4;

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
    fn check(&mut self, y: [f64; 4], x: [f64; 4]) {
        let z = atan2_4(y, x);
        for i in 0..4 {
            let want = y[i].atan2(x[i]);
            self.values += 1;
            let ok = if want.is_nan() {
                z[i].is_nan()
            } else {
                z[i].to_bits() == want.to_bits()
            };
            if !ok {
                self.mismatches += 1;
                if self.mismatches <= 20 {
                    eprintln!(
                        "MISMATCH atan2({:e}, {:e}) ({:#018x}, {:#018x}) lane {i}: {:e} vs libm {want:e}",
                        y[i],
                        x[i],
                        y[i].to_bits(),
                        x[i].to_bits(),
                        z[i]
                    );
                }
            }
        }
    }
    /// Four draws per call, so the lanes of one call usually take different branches.
    fn run(&mut self, calls: u64, mut draw: impl FnMut() -> (f64, f64)) {
        for _ in 0..calls {
            let p = [draw(), draw(), draw(), draw()];
            self.check(p.map(|p| p.0), p.map(|p| p.1));
        }
    }
}

/// Ratios min/max(|y|, |x|) where e_atan2.c changes branch or table row.
fn ratio_thresholds() -> Vec<f64> {
    let mut t = vec![1.0 / 16.0, 1.0];
    for k in 16..256 {
        t.push((k as f64 + 0.5) / 256.0);
    }
    t
}

fn special() -> Vec<f64> {
    let mut v = vec![
        0.0,
        f64::from_bits(1),
        f64::from_bits(0x000f_ffff_ffff_ffff),
        f64::from_bits(0x0000_0000_0123_4567),
        f64::MIN_POSITIVE,
        f64::from_bits(f64::MIN_POSITIVE.to_bits() + 1),
        f64::EPSILON,
        1e-300,
        2f64.powi(-500),
        2f64.powi(-501),
        0.5,
        1.0,
        1.0 / 16.0,
        std::f64::consts::PI,
        1e300,
        2f64.powi(500),
        2f64.powi(501),
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
        f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
    ];
    let mut near = vec![];
    for &a in &v[..v.len() - 3] {
        if a > f64::MIN_POSITIVE {
            near.extend([-1i64, 1].map(|d| f64::from_bits((a.to_bits() as i64 + d) as u64)));
        }
    }
    v.extend(near);
    let negated: Vec<f64> = v.iter().map(|x| -x).collect();
    v.extend(negated);
    v
}

/// A tenth of the sweep (release builds only: the vector code unoptimised is slow): under a second in a release build.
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
            buckle::libm4::atan2::vectorised(),
            "the vector code is not in use here"
        );
    }
}

#[test]
#[ignore = "large sweep; run with --release --test atan2_bits -- --ignored"]
fn random_sweep() {
    sweep(10);
}

/// Every count is `tenths` tenths of the full sweep's.
fn sweep(tenths: u64) {
    let n = |full: u64| full * tenths / 10;
    let mut total = Totals::new("pairs", 52);
    let mut report = |name: &str, t: Tally| total.report(name, t.values, t.mismatches);
    let mut r = Rng(0x5eed);

    // The simulation: x = b₁·b₂ ≈ |b|² in (0.01, 10), y = b₁×b₂ mostly well below x.
    let mut t = Tally::default();
    t.run(n(12_500_000), || {
        let x = r.log_uniform(-2.0, 1.0);
        let k = r.next() % 100;
        let y = if k < 50 {
            r.uniform(-0.5, 0.5)
        } else if k < 80 {
            r.uniform(-1e-2, 1e-2)
        } else if k < 95 {
            {
                let a = r.log_uniform(-12.0, -2.0);
                r.sign(a)
            }
        } else if k < 98 {
            r.sign(0.0)
        } else {
            {
                let a = r.log_uniform(-300.0, -12.0);
                r.sign(a)
            }
        };
        (x * y, x)
    });
    report("hot: x in (0.01, 10), |y/x| mostly < 0.5", t);

    let mut t = Tally::default();
    t.run(n(2_500_000), || {
        (r.uniform(-2.0, 2.0), r.uniform(-2.0, 2.0))
    });
    report("uniform in (-2, 2)², all quadrants", t);

    let th = ratio_thresholds();
    for ulps in [16u64, 1 << 12, 1 << 24, 1 << 36] {
        let mut t = Tally::default();
        t.run(n(500_000), || {
            let i = (r.next() % th.len() as u64) as usize;
            let e = (r.next() % 41) as i32 - 20;
            let x = r.scaled(e);
            let y = x * r.near(th[i], ulps);
            r.variant(y, x)
        });
        report(&format!("ratio within {ulps} ulps of a threshold"), t);
    }

    let mut t = Tally::default();
    t.run(n(1_000_000), || {
        // Equal or nearly equal magnitudes (ay < ax, ay = ax, ay > ax).
        let e = (r.next() % 201) as i32 - 100;
        let x = r.scaled(e);
        let d = (r.next() % 5) as i64 - 2;
        let y = f64::from_bits((x.to_bits() as i64 + d) as u64);
        r.variant(y, x)
    });
    report("|y| within 2 ulps of |x|", t);

    let mut t = Tally::default();
    t.run(n(1_000_000), || {
        // Exponent differences around the ±57 cut-offs, anywhere in the normal range.
        let de = (r.next() % 131) as i32 - 65;
        let e = (r.next() % 1900) as i32 - 950;
        let (y, x) = (r.scaled(e + de), r.scaled(e));
        {
            let y = r.sign(y);
            (y, r.sign(x))
        }
    });
    report("exponent difference -65..=65, e in -950..950", t);

    let mut t = Tally::default();
    t.run(n(1_000_000), || {
        // Around the 2^±500 scaling thresholds.
        let edge = if r.next() & 1 == 0 { 500 } else { -500 };
        let a = r.near(2f64.powi(edge), 1 << 20);
        let e = edge + (r.next() % 121) as i32 - 60;
        let b = r.scaled(e);
        r.variant(a, b)
    });
    report("one of |x|, |y| near 2^±500", t);

    let mut t = Tally::default();
    t.run(n(1_000_000), || {
        let (ey, ex) = (
            (r.next() % 2046) as i32 - 1022,
            (r.next() % 2046) as i32 - 1022,
        );
        (
            {
                let a = r.scaled(ey);
                r.sign(a)
            },
            {
                let a = r.scaled(ex);
                r.sign(a)
            },
        )
    });
    report("±m·2^e, both e in -1022..=1023", t);

    let mut t = Tally::default();
    t.run(n(1_000_000), || {
        let (ey, ex) = ((r.next() % 141) as i32 - 70, (r.next() % 141) as i32 - 70);
        (
            {
                let a = r.scaled(ey);
                r.sign(a)
            },
            {
                let a = r.scaled(ex);
                r.sign(a)
            },
        )
    });
    report("±m·2^e, both e in -70..=70", t);

    let mut t = Tally::default();
    t.run(n(1_000_000), || {
        (f64::from_bits(r.next()), f64::from_bits(r.next()))
    });
    report("random bit patterns", t);

    let mut t = Tally::default();
    t.run(n(250_000), || {
        let s = f64::from_bits(r.next() & 0x800f_ffff_ffff_ffff);
        let other = match r.next() % 3 {
            0 => f64::from_bits(r.next() & 0x800f_ffff_ffff_ffff),
            1 => {
                let e = (r.next() % 120) as i32 - 1022;
                let a = r.scaled(e);
                r.sign(a)
            }
            _ => {
                let a = r.uniform(0.0, 10.0);
                r.sign(a)
            }
        };
        r.variant(s, other)
    });
    report("subnormals", t);

    let mut t = Tally::default();
    let v = special();
    // Every pair of specials, each in every lane, next to neighbours from the list.
    for &y in &v {
        for &x in &v {
            for lane in 0..4 {
                let mut q = [(0.3, 1.0), (-2.0, 0.5), (1e-5, -3.0), (v[7], v[3])];
                q[lane] = (y, x);
                t.check(q.map(|p| p.0), q.map(|p| p.1));
            }
        }
    }
    report("special values × special values", t);

    total.finish(buckle::libm4::atan2::vectorised());
}
