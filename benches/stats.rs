//! Throughput of the statistics behind the paper's analysis: one weighted logistic MLE
//! (argmin BFGS vs. IRLS) on a paper-sized species (≈400 events), the 200-replicate filament
//! bootstrap, the two-regressor fit, and the exact Mann–Whitney p-value for 35 vs 35 filaments.
//! Run: `cargo bench --bench stats`.

use buckle::analysis::{buckling_logistic, velocity_logistic};
use buckle::dataset::schema::BucklingRow;
use buckle::stats::{logistic, mann_whitney};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn main() {
    divan::main();
}

/// ~400 events of ~250 filaments with L_c = 161 µm, ΔL_c = 35 µm (O. lutea-like).
fn population() -> Vec<BucklingRow> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut rows = Vec::new();
    for f in 0..250 {
        let length: f64 = rng.random_range(40.0..400.0);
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
