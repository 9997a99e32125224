//! Recovery and hard cases on synthetic events (issue #6, "Hard cases", "Acceptance").

use super::*;
use crate::theory::critical_gamma;
use crate::theory::kirchhoff::RunOptions;
use crate::theory::sweep::{geometric_gammas, profile_library};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The small test library: 12 Γ geometric over [1.02, 25]·Γc, n = 32 segments, 32 snapshots.
pub(crate) fn test_model() -> ProfileModel {
    let v = |k: &str, d: usize| std::env::var(k).ok().and_then(|x| x.parse().ok()).unwrap_or(d);
    let gc = critical_gamma().unwrap();
    let o = RunOptions {
        n: v("PF_N", 32),
        snapshots: v("PF_S", 32),
        ..RunOptions::default()
    };
    ProfileModel::new(&profile_library(&geometric_gammas(1.02 * gc, 25.0 * gc, v("PF_G", 12)), &o).unwrap())
        .unwrap()
}

/// One synthetic event with ~`frames` frames between contact and 85°.
pub(crate) fn event(
    model: &ProfileModel,
    name: &str,
    length_um: f64,
    gamma: f64,
    frames: f64,
    noise_um: f64,
    options: &SynthOptions,
    rng: &mut ChaCha8Rng,
) -> (EventInput, ContourTruth) {
    let t0_s = 50.0;
    let dt = 0.8 * t0_s * model.time_to_90(gamma.ln()) / frames;
    let spec = EventTruthSpec {
        event: name.into(),
        length_um,
        gamma,
        t0_s,
    };
    let imaging = ImagingSpec {
        frame_interval_s: dt,
        localisation_noise_um: noise_um,
        point_spacing_um: 2.0,
    };
    let (rows, truth) = synthetic_contours(&spec, &imaging, options, rng).unwrap();
    let contours = group_events(&rows).unwrap().remove(0);
    (EventInput { contours, length_um }, truth)
}

const B_JM: f64 = 1.4e-16;

/// Acceptance: 12 synthetic events (Γ log-uniform over [1.5, 15]·Γc, L ∈ [100, 300] µm, 0.3 µm
/// noise, ~12 frames): ≥ 90% have the truth Γ inside the fitted bootstrap interval, and the
/// median |f_fit/f_true − 1| is small (printed; asserted < 5%). f_true = Γ_true·B/L³ is checked
/// against `theory::units::activity_gamma` (independent unit conversion).
#[test]
fn recovery_on_synthetic_events() {
    let model = test_model();
    let gc = critical_gamma().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let opts = SynthOptions::default();
    let mut inputs = Vec::new();
    let mut truths = Vec::new();
    for k in 0..std::env::var("PF_E").ok().and_then(|x| x.parse().ok()).unwrap_or(12) {
        let g = gc * (1.5f64.ln() + rng.random::<f64>() * 10f64.ln()).exp();
        let l = 100.0 + 200.0 * rng.random::<f64>();
        let (i, t) = event(&model, &format!("e{k}"), l, g, 12.0, 0.3, &opts, &mut rng);
        inputs.push(i);
        truths.push(t);
    }
    let fits = fit_events(&model, &inputs, B_JM, &FitOptions::default(), 99);
    let mut covered = 0;
    let mut covered_t0 = 0;
    let mut worst_tt: f64 = 0.0;
    let mut rel = Vec::new();
    for (fit, truth) in fits.iter().zip(&truths) {
        let fit = fit.as_ref().unwrap();
        let f_true = active_force_from_gamma(truth.gamma, truth.length_um, B_JM);
        let g_units = crate::theory::units::activity_gamma(truth.length_um, B_JM, f_true).unwrap();
        assert!((g_units / truth.gamma - 1.0).abs() < 1e-12);
        let r = fit.active_force_nN_per_um / f_true - 1.0;
        eprintln!(
            "{}: Γ {:.1} fit {:.1} [{:.1}, {:.1}] t0 {:.1} fit {:.1} [{:.1},{:.1}] frames {} rms {:.3} f rel {r:+.4}",
            fit.event, truth.gamma, fit.gamma, fit.gamma_interval.lo, fit.gamma_interval.hi,
            truth.t0_s, fit.t0_s, fit.t0_interval.lo, fit.t0_interval.hi, fit.n_frames, fit.rms_distance_um
        );
        covered += usize::from(fit.gamma_interval.contains(truth.gamma));
        covered_t0 += usize::from(fit.t0_interval.contains(truth.t0_s));
        let tt = fit.time_to_90_s / truth.time_to_90_s - 1.0;
        worst_tt = worst_tt.max(tt.abs());
        rel.push(r.abs());
        assert_eq!(fit.alignment.mirrored, truth.mirrored);
    }
    rel.sort_by(f64::total_cmp);
    let median = rel[rel.len() / 2];
    eprintln!("t0 coverage {covered_t0}, worst time-to-90 rel err {worst_tt:.4}");
    eprintln!("coverage {covered}/12, median |f_fit/f_true − 1| = {median:.4}");
    assert!(covered * 10 >= 9 * 12, "coverage {covered}/12");
    assert!(median < 0.05, "{median}");
}
