//! Cluster (case) bootstrap: resample whole clusters with replacement (Davison & Hinkley,
//! *Bootstrap Methods and their Application*, 1997, §3.8). For buckling events the cluster is
//! the filament, because repeated collisions of one filament are not independent.
//!
//! All resamples are drawn sequentially from the caller's ChaCha8 generator before any fitting,
//! so the replicates, and anything computed from them in parallel, are bit-identical for a
//! given seed regardless of the thread count.
//!
//! A resample can be held as its list of drawn indices ([`cluster_resamples`]) or, for
//! statistics that depend on the resample only through how often each cluster was drawn (any
//! weighted sum over events, such as a log-likelihood), as the multiplicities of the clusters
//! ([`cluster_multiplicities`]): the same draws from the same generator, n counters instead of
//! n indices and no copy of the data. [`map_replicates`] draws and evaluates replicates in
//! bounded chunks so that memory does not grow with the replicate count.

use super::{StatsError, quantile};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// `replicates` resamples, each a list of `n_clusters` cluster indices drawn with replacement.
pub fn cluster_resamples(
    n_clusters: usize,
    replicates: usize,
    rng: &mut ChaCha8Rng,
) -> Vec<Vec<usize>> {
    (0..replicates)
        .map(|_| {
            (0..n_clusters)
                .map(|_| rng.random_range(0..n_clusters))
                .collect()
        })
        .collect()
}

/// How often each of `n_clusters` clusters is drawn in one resample: the same `n_clusters`
/// draws from `rng` as one row of [`cluster_resamples`], counted instead of listed.
pub fn cluster_multiplicities(n_clusters: usize, rng: &mut ChaCha8Rng) -> Vec<u32> {
    let mut counts = vec![0u32; n_clusters];
    for _ in 0..n_clusters {
        counts[rng.random_range(0..n_clusters)] += 1;
    }
    counts
}

/// Replicates drawn and evaluated together: bounds the multiplicity vectors held at once
/// (16 × n counters) while leaving every core work.
const REPLICATE_CHUNK: usize = 16;

/// `f` of `replicates` cluster resamples (as multiplicities), in replicate order. Draws are
/// sequential from `rng` and results collected in order, so the output is the same at any
/// thread count; at most [`REPLICATE_CHUNK`] resamples are held at a time.
pub fn map_replicates<T, F>(
    n_clusters: usize,
    replicates: usize,
    rng: &mut ChaCha8Rng,
    f: F,
) -> Vec<T>
where
    T: Send,
    F: Fn(&[u32]) -> T + Sync,
{
    let mut out = Vec::with_capacity(replicates.min(1 << 20));
    let mut done = 0;
    while done < replicates {
        let chunk = REPLICATE_CHUNK.min(replicates - done);
        let draws: Vec<Vec<u32>> = (0..chunk)
            .map(|_| cluster_multiplicities(n_clusters, rng))
            .collect();
        out.extend(draws.par_iter().map(|m| f(m)).collect::<Vec<T>>());
        done += chunk;
    }
    out
}

/// Percentile interval and spread of bootstrap replicates of one parameter.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PercentileInterval {
    /// 2.5th and 97.5th percentiles (Efron's percentile interval, 95 %).
    pub ci95_low: f64,
    pub ci95_high: f64,
    /// Bootstrap standard error (sd of the replicates).
    pub se: f64,
}

/// Percentile interval of the replicate values (needs two finite values).
pub fn percentile_interval(values: &[f64]) -> Result<PercentileInterval, StatsError> {
    let s = quantile::sorted("bootstrap replicates", values)?;
    Ok(PercentileInterval {
        ci95_low: quantile::quantile_sorted(&s, 0.025),
        ci95_high: quantile::quantile_sorted(&s, 0.975),
        se: quantile::sample_sd("bootstrap replicates", values)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn resamples_are_seeded_and_in_range() {
        let a = cluster_resamples(7, 5, &mut ChaCha8Rng::seed_from_u64(3));
        let b = cluster_resamples(7, 5, &mut ChaCha8Rng::seed_from_u64(3));
        assert_eq!(a, b);
        assert!(a.iter().all(|r| r.len() == 7 && r.iter().all(|&i| i < 7)));
        assert_ne!(
            a,
            cluster_resamples(7, 5, &mut ChaCha8Rng::seed_from_u64(4))
        );
    }

    #[test]
    fn multiplicities_count_the_same_draws() {
        let lists = cluster_resamples(9, 40, &mut ChaCha8Rng::seed_from_u64(5));
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for list in &lists {
            let m = cluster_multiplicities(9, &mut rng);
            let mut counted = vec![0u32; 9];
            for &i in list {
                counted[i] += 1;
            }
            assert_eq!(m, counted);
        }
        // Chunked evaluation sees the same resamples in the same order, at any thread count.
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                map_replicates(9, 40, &mut ChaCha8Rng::seed_from_u64(5), |m| m.to_vec())
            })
        };
        let one = run(1);
        assert_eq!(one.len(), 40);
        assert_eq!(one, run(3));
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for m in &one {
            assert_eq!(*m, cluster_multiplicities(9, &mut rng));
        }
    }

    #[test]
    fn bootstrap_se_of_mean_matches_plug_in_formula() {
        // For the mean, the bootstrap SE tends to sd·√((n−1)/n)/√n (Efron & Tibshirani 1993, §5.2).
        let x: Vec<f64> = (0..40).map(|i| ((i * 7) % 11) as f64).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let means: Vec<f64> = cluster_resamples(x.len(), 4000, &mut rng)
            .iter()
            .map(|r| r.iter().map(|&i| x[i]).sum::<f64>() / r.len() as f64)
            .collect();
        let n = x.len() as f64;
        let expected = quantile::sample_sd("x", &x).unwrap() * ((n - 1.0) / n).sqrt() / n.sqrt();
        let got = percentile_interval(&means).unwrap().se;
        assert!(
            (got - expected).abs() < 0.05 * expected,
            "{got} vs {expected}"
        );
    }
}
