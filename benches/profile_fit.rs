//! Benchmarks of the profile fit: one event's full fit (per-frame fits, global Nelder–Mead,
//! 20 bootstrap refits, two coarse-library refits) and the parallel fit of 30 events, on the
//! production-size library (30 Γ from `fit_gammas(1.05, 729, 30)`, n = 64, 64 snapshots).
//!
//! Run: `cargo bench --bench profile_fit`.

use buckle::profile_fit::accuracy::{AccuracySetup, synthetic_events};
use buckle::profile_fit::{
    EventInput, FitOptions, ProfileModel, fit_event, fit_events, fit_gammas,
};
use buckle::theory::kirchhoff::RunOptions;
use buckle::theory::sweep::profile_library;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::OnceLock;

const B_JM: f64 = 1.4e-16;

fn model() -> &'static ProfileModel {
    static MODEL: OnceLock<ProfileModel> = OnceLock::new();
    MODEL.get_or_init(|| {
        let gammas = fit_gammas(1.05, 729.0, 30).expect("valid range");
        let library = profile_library(&gammas, &RunOptions::default()).expect("library builds");
        ProfileModel::new(&library).expect("usable library")
    })
}

fn events() -> &'static Vec<EventInput> {
    static EVENTS: OnceLock<Vec<EventInput>> = OnceLock::new();
    EVENTS.get_or_init(|| {
        let setup = AccuracySetup {
            n_events: 30,
            ..AccuracySetup::default()
        };
        synthetic_events(&setup)
            .expect("synthetic events")
            .into_iter()
            .map(|e| e.0)
            .collect()
    })
}

#[divan::bench(sample_count = 10)]
fn one_event_fit(bencher: divan::Bencher) {
    let (model, event) = (model(), &events()[0]);
    let options = FitOptions::default();
    bencher.bench(|| {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        fit_event(
            model,
            &event.contours,
            event.length_um,
            B_JM,
            &options,
            &mut rng,
        )
    });
}

#[divan::bench(sample_count = 5)]
fn thirty_events_parallel(bencher: divan::Bencher) {
    let (model, events) = (model(), events());
    let options = FitOptions::default();
    bencher.bench(|| fit_events(model, events, B_JM, &options, 1));
}

#[divan::bench(sample_count = 5)]
fn production_library_build() -> usize {
    let gammas = fit_gammas(1.05, 729.0, 30).expect("valid range");
    profile_library(&gammas, &RunOptions::default())
        .expect("library builds")
        .entries
        .len()
}

fn main() {
    divan::main();
}
