//! Random draws and distribution functions the scenes share: per-scene sub-seeds, the normal
//! CDF, logit, and truncated lognormal draws.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The RNG of one scene for one species: ChaCha8 seeded by
/// blake3("buckle-synthesize" ‖ seed ‖ scene ‖ species). Each (scene, species) stream is
/// independent of all others, so adding a scene or species leaves the others' data unchanged.
pub fn scene_rng(seed: u64, scene: &str, species: &str) -> ChaCha8Rng {
    let mut hasher = blake3::Hasher::new();
    hasher.update(b"buckle-synthesize\0");
    hasher.update(&seed.to_le_bytes());
    hasher.update(scene.as_bytes());
    hasher.update(b"\0");
    hasher.update(species.as_bytes());
    ChaCha8Rng::from_seed(*hasher.finalize().as_bytes())
}

pub fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(StandardNormal)
}

/// Φ(z) and 1 − Φ(z), each computed from `erfc` so that neither loses precision in its tail.
pub fn normal_cdf_pair(z: f64) -> (f64, f64) {
    let lower = 0.5 * libm::erfc(-z / std::f64::consts::SQRT_2);
    let upper = 0.5 * libm::erfc(z / std::f64::consts::SQRT_2);
    (lower, upper)
}

/// logit(Φ(z)) = ln Φ(z) − ln(1 − Φ(z)): maps a standard normal draw to a standard logistic
/// one (probability integral transform).
pub fn logit_of_normal(z: f64) -> f64 {
    let (lower, upper) = normal_cdf_pair(z);
    lower.ln() - upper.ln()
}

/// Logistic quantile `Lc + ΔLc·ln(p/(1−p))`.
pub fn logistic_quantile(median: f64, scale: f64, p: f64) -> f64 {
    median + scale * (p / (1.0 - p)).ln()
}

/// Lognormal draw with the given median and σ of ln, restricted to [min, max] by rejection
/// (the truncation is part of the model: lengths outside are not observed).
pub fn truncated_lognormal(
    rng: &mut ChaCha8Rng,
    median: f64,
    log_sd: f64,
    min: f64,
    max: f64,
) -> Option<f64> {
    // 10⁴ rejections in a row means the window holds < 0.01 % of the mass: a spec error.
    for _ in 0..10_000 {
        let x = median * (log_sd * standard_normal(rng)).exp();
        if (min..=max).contains(&x) {
            return Some(x);
        }
    }
    None
}

/// Type-7 quantile of sorted data (the crate's one convention, `stats::quantile`); None for
/// no data.
pub fn quantile_sorted(sorted: &[f64], p: f64) -> Option<f64> {
    (!sorted.is_empty()).then(|| crate::stats::quantile::quantile_sorted(sorted, p))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Φ against tabulated values (Abramowitz & Stegun, Table 26.1).
    #[test]
    fn normal_cdf_matches_tables() {
        assert!((normal_cdf_pair(0.0).0 - 0.5).abs() < 1e-15);
        assert!((normal_cdf_pair(1.0).0 - 0.841_344_746_068_543).abs() < 1e-13);
        assert!((normal_cdf_pair(-2.0).0 - 0.022_750_131_948_179).abs() < 1e-13);
        assert!((normal_cdf_pair(6.0).1 - 9.865_876_450_377e-10).abs() < 1e-20);
    }

    /// The probability integral transform gives a standard logistic: its empirical CDF from
    /// 2·10⁵ normal draws matches sig(x) within the Kolmogorov bound (≈ 1.63/√n at 1 %).
    #[test]
    fn logit_of_normal_is_standard_logistic() {
        let mut rng = scene_rng(7, "test", "pit");
        let n = 200_000;
        let mut draws: Vec<f64> = (0..n)
            .map(|_| logit_of_normal(standard_normal(&mut rng)))
            .collect();
        draws.sort_by(f64::total_cmp);
        for x in [-3.0, -1.0, 0.0, 0.5, 2.0] {
            let empirical = draws.partition_point(|d| *d <= x) as f64 / n as f64;
            let exact = 1.0 / (1.0 + (-x).exp());
            assert!(
                (empirical - exact).abs() < 1.63 / (n as f64).sqrt(),
                "x={x}: {empirical} vs {exact}"
            );
        }
    }

    #[test]
    fn sub_seeds_differ_by_scene_and_species() {
        let a = standard_normal(&mut scene_rng(1, "bending", "x"));
        let b = standard_normal(&mut scene_rng(1, "bending", "y"));
        let c = standard_normal(&mut scene_rng(1, "collisions", "x"));
        let a2 = standard_normal(&mut scene_rng(1, "bending", "x"));
        assert_eq!(a.to_bits(), a2.to_bits());
        assert_ne!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn quantiles_interpolate() {
        let s = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile_sorted(&s, 0.0), Some(1.0));
        assert_eq!(quantile_sorted(&s, 0.5), Some(2.5));
        assert_eq!(quantile_sorted(&s, 1.0), Some(4.0));
        assert_eq!(quantile_sorted(&[], 0.5), None);
        assert_eq!(logistic_quantile(161.0, 35.0, 0.5), 161.0);
    }
}
