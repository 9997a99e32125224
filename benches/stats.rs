//! Throughput of the statistics behind the paper's analysis: one weighted logistic MLE
//! (argmin BFGS vs. IRLS) on a paper-sized species (≈400 events), the 200-replicate filament
//! bootstraps (one and two regressors), the two-regressor fit, the rank tests (exact
//! Mann–Whitney for 35 vs 35 filaments, Kruskal–Wallis over three species), and the
//! bootstraps at scale (20 replicates of 10⁴ and 10⁵ events; 10⁶ events end to end is
//! `benches/scale_million_events.sh`). Run: `cargo bench --bench stats`.

use buckle::analysis::{buckling_logistic, velocity_logistic};
use buckle::dataset::schema::BucklingRow;
use buckle::stats::{kruskal_wallis, logistic, mann_whitney};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    divan::main();
}

/// ~400 events of ~250 filaments with L_c = 161 µm, ΔL_c = 35 µm (O. lutea-like).
fn population() -> Vec<BucklingRow> {
    population_of(250)
}

/// `filaments` filaments (1–2 events each), lengths at the data's 0.1 µm resolution.
fn population_of(filaments: usize) -> Vec<BucklingRow> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut rows = Vec::new();
    for f in 0..filaments {
        let length: f64 = (rng.random_range(40.0..400.0f64) * 10.0).round() / 10.0;
        let velocity: f64 = rng.random_range(1.0..3.0);
        let n: usize = rng.random_range(1..=2);
        for k in 0..n {
            rows.push(BucklingRow {
                event: format!("e{f}_{k}"),
                filament: format!("f{f}"),
                length_um: length,
                velocity_um_s: velocity,
                buckled: rng.random::<f64>() < logistic::sigmoid((length - 161.0) / 35.0),
                obstacle: "v".into(),
                weight: 1.0 / n as f64,
            });
        }
    }
    rows
}

fn design(rows: &[BucklingRow]) -> logistic::LogisticData {
    logistic::LogisticData {
        rows: rows
            .iter()
            .map(|r| vec![1.0, r.length_um - 160.0])
            .collect(),
        outcome: rows.iter().map(|r| r.buckled).collect(),
        weight: rows.iter().map(|r| r.weight).collect(),
    }
}

#[divan::bench]
fn logistic_bfgs(bencher: divan::Bencher) {
    let d = design(&population());
    bencher.bench(|| {
        logistic::fit_bfgs(
            divan::black_box(&d),
            None,
            logistic::LogisticOptions::default(),
        )
    });
}

#[divan::bench]
fn logistic_irls(bencher: divan::Bencher) {
    let d = design(&population());
    bencher.bench(|| logistic::fit_irls(divan::black_box(&d), 100));
}

#[divan::bench(sample_count = 10)]
fn bootstrap_200_replicates(bencher: divan::Bencher) {
    let rows = population();
    bencher.bench(|| {
        buckling_logistic::bootstrap_critical_length(&rows, 200, &mut ChaCha8Rng::seed_from_u64(2))
    });
}

#[divan::bench]
fn two_regressor_fit(bencher: divan::Bencher) {
    let rows = population();
    bencher.bench(|| velocity_logistic::fit_friction(divan::black_box(&rows), 30.5722, 1.4e-16));
}

#[divan::bench]
fn mann_whitney_exact_35_vs_35(bencher: divan::Bencher) {
    let a: Vec<f64> = (0..35).map(|i| 1.4 + (i as f64 * 0.618).fract()).collect();
    let b: Vec<f64> = (0..35).map(|i| 1.0 + (i as f64 * 0.414).fract()).collect();
    bencher.bench(|| mann_whitney::mann_whitney_u(divan::black_box(&a), divan::black_box(&b)));
}

#[divan::bench(sample_count = 10)]
fn friction_bootstrap_200_replicates(bencher: divan::Bencher) {
    let rows = population();
    let fit = velocity_logistic::fit_friction(&rows, 30.5722, 1.4e-16).expect("fit");
    bencher.bench(|| {
        velocity_logistic::bootstrap_friction(&rows, &fit, 200, &mut ChaCha8Rng::seed_from_u64(2))
    });
}

/// 20 filament-bootstrap replicates of both regressions at 10⁴ and 10⁵ events (the
/// full-sample fits, done once, are outside the timing).
#[divan::bench(args = [6_667, 66_667], sample_count = 3)]
fn bootstraps_20_replicates_at_scale(bencher: divan::Bencher, filaments: usize) {
    let rows = population_of(filaments);
    let one = buckling_logistic::fit_critical_length(&rows).expect("fit");
    let two = velocity_logistic::fit_friction(&rows, 30.5722, 1.4e-16).expect("fit");
    bencher.bench(|| {
        let a = buckling_logistic::bootstrap_critical_length_from(
            &rows,
            &one,
            20,
            &mut ChaCha8Rng::seed_from_u64(2),
        );
        let b = velocity_logistic::bootstrap_friction(
            &rows,
            &two,
            20,
            &mut ChaCha8Rng::seed_from_u64(2),
        );
        (a, b)
    });
}

#[divan::bench]
fn kruskal_wallis_18_17_8(bencher: divan::Bencher) {
    let a: Vec<f64> = (0..18).map(|i| 1.4 + (i as f64 * 0.618).fract()).collect();
    let b: Vec<f64> = (0..17).map(|i| 1.0 + (i as f64 * 0.414).fract()).collect();
    let c: Vec<f64> = (0..8).map(|i| 2.0 + (i as f64 * 0.732).fract()).collect();
    bencher.bench(|| kruskal_wallis::kruskal_wallis(divan::black_box(&[&a[..], &b[..], &c[..]])));
}
