//! Recovery and hard cases on synthetic events (issue #6, "Hard cases", "Acceptance").

use super::*;
use crate::theory::critical_gamma;
use crate::theory::kirchhoff::RunOptions;
use crate::theory::sweep::profile_library;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The small test library: 20 Γ with Γ − Γc geometric over [0.02, 24]·Γc (`fit_gammas`),
/// n = 32 segments, 32 snapshots.
pub(crate) fn test_model() -> ProfileModel {
    let o = RunOptions {
        n: 32,
        snapshots: 32,
        ..RunOptions::default()
    };
    let gammas = fit_gammas(1.02, 25.0, 20).unwrap();
    ProfileModel::new(&profile_library(&gammas, &o).unwrap()).unwrap()
}

/// One synthetic event with ~`frames` frames between contact and 85°.
pub(crate) fn event(
    name: &str,
    length_um: f64,
    gamma: f64,
    frames: f64,
    noise_um: f64,
    options: &SynthOptions,
    rng: &mut ChaCha8Rng,
) -> (EventInput, ContourTruth) {
    let spec = EventTruthSpec {
        event: name.into(),
        length_um,
        gamma,
        t0_s: 50.0,
    };
    let mut imaging = ImagingSpec {
        frame_interval_s: 1e3,
        localisation_noise_um: noise_um,
        point_spacing_um: 2.0,
    };
    // A throw-away run gives the visible span (contact to 90°), then Δt for ~`frames` frames.
    let probe = synthetic_contours(&spec, &imaging, options, &mut ChaCha8Rng::seed_from_u64(0));
    imaging.frame_interval_s = 0.9 * probe.unwrap().1.time_to_90_s / frames;
    let (rows, truth) = synthetic_contours(&spec, &imaging, options, rng).unwrap();
    let contours = group_events(&rows).unwrap().remove(0);
    (
        EventInput {
            contours,
            length_um,
        },
        truth,
    )
}

const B_JM: f64 = 1.4e-16;

/// Acceptance: 20 synthetic events (Γ log-uniform over [1.5, 15]·Γc, L ∈ [100, 300] µm, 0.3 µm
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
    for k in 0..20 {
        let g = gc * (1.5f64.ln() + rng.random::<f64>() * 10f64.ln()).exp();
        let l = 100.0 + 200.0 * rng.random::<f64>();
        let (i, t) = event(&format!("e{k}"), l, g, 12.0, 0.3, &opts, &mut rng);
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
            fit.event,
            truth.gamma,
            fit.gamma,
            fit.gamma_interval.lo,
            fit.gamma_interval.hi,
            truth.t0_s,
            fit.t0_s,
            fit.t0_interval.lo,
            fit.t0_interval.hi,
            fit.n_frames,
            fit.rms_distance_um
        );
        covered += usize::from(fit.gamma_interval.contains(truth.gamma));
        covered_t0 += usize::from(fit.t0_interval.contains(truth.t0_s));
        let tt = fit.time_to_90_s / truth.time_to_90_s - 1.0;
        worst_tt = worst_tt.max(tt.abs());
        rel.push(r.abs());
        assert_eq!(fit.alignment.mirrored, truth.mirrored);
    }
    rel.sort_by(f64::total_cmp);
    let median = crate::stats::quantile::quantile_sorted(&rel, 0.5);
    eprintln!("t0 coverage {covered_t0}, worst time-to-90 rel err {worst_tt:.4}");
    eprintln!("coverage {covered}/20, median |f_fit/f_true − 1| = {median:.4}");
    assert!(covered * 10 >= 9 * 20, "coverage {covered}/20");
    assert!(median < 0.05, "{median}");
}

/// Hard case: two frames fix Γ, t₀ and the offset exactly and leave nothing for the bootstrap:
/// refused with `TooFewFrames`. Three frames spanning the series fit, with a non-degenerate
/// bootstrap spread, and cover the truth (the clock is set by the span, not the count, so the
/// interval need not be wider than the full series').
#[test]
fn two_frames_are_refused_three_are_uncertain() {
    let model = test_model();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (full, truth) = event(
        "e",
        200.0,
        150.0,
        15.0,
        0.3,
        &SynthOptions::default(),
        &mut rng,
    );
    let o = FitOptions::default();
    let fit_full = fit_event(&model, &full.contours, 200.0, B_JM, &o, &mut rng).unwrap();
    let mut two = full.contours.clone();
    two.frames = vec![two.frames[3].clone(), two.frames[9].clone()];
    let err = fit_event(&model, &two, 200.0, B_JM, &o, &mut rng).unwrap_err();
    assert!(
        matches!(err, ProfileFitError::TooFewFrames { n_frames: 2, .. }),
        "{err}"
    );
    let mut three = full.contours.clone();
    three.frames = vec![
        three.frames[3].clone(),
        three.frames[6].clone(),
        three.frames[9].clone(),
    ];
    let fit3 = fit_event(&model, &three, 200.0, B_JM, &o, &mut rng).unwrap();
    eprintln!(
        "3 frames: t0 {:.2} [{:.2}, {:.2}] vs full [{:.2}, {:.2}]; Γ [{:.1}, {:.1}]",
        fit3.t0_s,
        fit3.t0_interval.lo,
        fit3.t0_interval.hi,
        fit_full.t0_interval.lo,
        fit_full.t0_interval.hi,
        fit3.gamma_interval.lo,
        fit3.gamma_interval.hi
    );
    assert!(fit3.gamma_interval.contains(truth.gamma) && fit3.t0_interval.contains(truth.t0_s));
    assert!(fit3.ln_t0_bootstrap_sd > 0.0 && fit3.ln_gamma_bootstrap_sd > 0.0);
}

/// Hard case: five points of three frames displaced by 15 µm (50σ). The robust rejection
/// finds at least those five and the fit still covers the truth; with rejection switched off
/// the same data are refused (their polyline is far longer than L).
#[test]
fn outlier_points_are_rejected() {
    let model = test_model();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut input, truth) = event(
        "o",
        180.0,
        120.0,
        12.0,
        0.3,
        &SynthOptions::default(),
        &mut rng,
    );
    for (frame, point) in [(1usize, 20usize), (1, 60), (4, 45), (7, 10), (7, 80)] {
        let p = &mut input.contours.frames[frame].points_um[point];
        p[0] += 15.0;
        p[1] -= 4.0;
    }
    let o = FitOptions::default();
    let fit = fit_event(&model, &input.contours, 180.0, B_JM, &o, &mut rng).unwrap();
    eprintln!(
        "outliers {} Γ {:.1} [{:.1}, {:.1}] truth {:.1}",
        fit.n_outliers, fit.gamma, fit.gamma_interval.lo, fit.gamma_interval.hi, truth.gamma
    );
    assert!(
        fit.n_outliers >= 5 && fit.n_outliers <= 8,
        "{}",
        fit.n_outliers
    );
    assert!(fit.gamma_interval.contains(truth.gamma) && fit.t0_interval.contains(truth.t0_s));
    // Without rejection the spikes' chords lengthen the contour by a third: refused.
    let naive = FitOptions {
        outlier_sigmas: f64::INFINITY,
        ..o
    };
    let err = fit_event(&model, &input.contours, 180.0, B_JM, &naive, &mut rng).unwrap_err();
    assert!(
        matches!(err, ProfileFitError::LengthMismatch { frame: 1, .. }),
        "{err}"
    );
}

/// Hard case: Γ = 1.1 Γc (L just above L_c): slow growth, mostly linear-regime frames. With
/// the library dense near Γc (`fit_gammas`) Γ, t₀ and L_c are recovered inside their
/// intervals; with the library geometric in Γ (first step 1.02 → 1.37 Γc) the same data
/// gave Γ +4% and t₀ −30%, outside the intervals (found while developing; kept as the reason
/// for `fit_gammas`). The frame interval is fixed by the experiment, so "slow" means many
/// frames: at Δt of the Γ = 150 event this one would need > 10× the frames.
#[test]
fn just_above_critical_length() {
    let model = test_model();
    let gc = critical_gamma().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let o = FitOptions::default();
    let (slow, truth) = event(
        "s",
        200.0,
        1.1 * gc,
        12.0,
        0.3,
        &SynthOptions::default(),
        &mut rng,
    );
    let fit = fit_event(&model, &slow.contours, 200.0, B_JM, &o, &mut rng).unwrap();
    let (_, fast) = event(
        "f",
        200.0,
        150.0,
        12.0,
        0.3,
        &SynthOptions::default(),
        &mut rng,
    );
    eprintln!(
        "near-critical: t0 {:.2} [{:.2}, {:.2}] sd boot {:.4} lib {:.4} frames {} Γ {:.2} [{:.2}, {:.2}] truth {:.2}; L_c {:.1} [{:.1}, {:.1}] µm; edge {}",
        fit.t0_s,
        fit.t0_interval.lo,
        fit.t0_interval.hi,
        fit.ln_t0_bootstrap_sd,
        fit.ln_t0_library_error,
        fit.n_frames,
        fit.gamma,
        fit.gamma_interval.lo,
        fit.gamma_interval.hi,
        truth.gamma,
        fit.critical_length_um,
        fit.critical_length_interval.lo,
        fit.critical_length_interval.hi,
        fit.at_library_edge
    );
    assert!(fit.gamma_interval.contains(truth.gamma));
    assert!(fit.t0_interval.contains(truth.t0_s));
    let lc_true = 200.0 * (gc / truth.gamma).cbrt();
    assert!(fit.critical_length_interval.contains(lc_true));
    assert!(truth.time_to_90_s > 10.0 * fast.time_to_90_s);
}

/// Hard case: tracking starts when the head angle is already 70°: only a few late frames
/// (70°–85°) are seen. The fit either refuses for a reason that names this case — the frames
/// lie beyond the library (`BeyondLibrary`) or too few remain (`TooFewFrames`) — or covers the
/// truth (Γ, t₀ and the time from contact to 90°) within its intervals. (On this data a start at 50° was found no harder than
/// one at 3°: the nonlinear phase carries the information about Γ and t₀.)
#[test]
fn late_start_is_uncertain_or_refused() {
    let model = test_model();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let o = FitOptions::default();
    let late = SynthOptions {
        contact_head_angle_rad: 70f64.to_radians(),
        ..SynthOptions::default()
    };
    let (input, truth) = event("l", 200.0, 150.0, 5.0, 0.3, &late, &mut rng);
    match fit_event(&model, &input.contours, 200.0, B_JM, &o, &mut rng) {
        Err(e) => assert!(
            matches!(
                e,
                ProfileFitError::BeyondLibrary { .. } | ProfileFitError::TooFewFrames { .. }
            ),
            "late start refused for another reason: {e}"
        ),
        Ok(fit) => {
            eprintln!(
                "late start ({} frames): Γ {:.1} [{:.1}, {:.1}] truth {:.1}; t0 {:.2} [{:.2}, {:.2}]; time to 90° {:.2} s vs {:.2} s",
                fit.n_frames,
                fit.gamma,
                fit.gamma_interval.lo,
                fit.gamma_interval.hi,
                truth.gamma,
                fit.t0_s,
                fit.t0_interval.lo,
                fit.t0_interval.hi,
                fit.time_to_90_s,
                truth.time_to_90_s
            );
            assert!(
                fit.gamma_interval.contains(truth.gamma) && fit.t0_interval.contains(truth.t0_s)
            );
            assert!((fit.time_to_90_s / truth.time_to_90_s - 1.0).abs() < 0.1);
        }
    }
}

/// Bad input is refused: wrong filament length (contour 2× longer), non-positive B.
#[test]
fn inconsistent_input_is_refused() {
    let model = test_model();
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    let (input, _) = event(
        "b",
        200.0,
        150.0,
        8.0,
        0.3,
        &SynthOptions::default(),
        &mut rng,
    );
    let o = FitOptions::default();
    assert!(matches!(
        fit_event(&model, &input.contours, 100.0, B_JM, &o, &mut rng),
        Err(ProfileFitError::LengthMismatch { .. })
    ));
    assert!(fit_event(&model, &input.contours, 200.0, 0.0, &o, &mut rng).is_err());
}

/// Determinism: `fit_events` on one thread equals the default pool bit for bit, and the
/// result serialises.
#[test]
fn parallel_fits_are_deterministic() {
    let model = test_model();
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let inputs: Vec<EventInput> = (0..3)
        .map(|k| {
            event(
                &format!("d{k}"),
                150.0 + 30.0 * k as f64,
                80.0 + 60.0 * k as f64,
                8.0,
                0.3,
                &SynthOptions::default(),
                &mut rng,
            )
            .0
        })
        .collect();
    let o = FitOptions {
        bootstrap_replicates: 5,
        ..FitOptions::default()
    };
    let many = fit_events(&model, &inputs, B_JM, &o, 1);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let one = pool.install(|| fit_events(&model, &inputs, B_JM, &o, 1));
    assert_eq!(many, one);
    let json = serde_json::to_string(many[0].as_ref().unwrap()).unwrap();
    assert!(json.contains("active_force_nN_per_um"));
}

/// A filament more active than the library's largest Γ (40Γc against 25Γc) is not silently
/// fitted as an interior value: either refused as `BeyondLibrary` or flagged
/// `at_library_edge`.
#[test]
fn beyond_library_range_is_flagged() {
    let model = test_model();
    let gc = critical_gamma().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(37);
    let (input, _) = event(
        "x",
        250.0,
        40.0 * gc,
        10.0,
        0.3,
        &SynthOptions::default(),
        &mut rng,
    );
    match fit_event(
        &model,
        &input.contours,
        250.0,
        B_JM,
        &FitOptions::default(),
        &mut rng,
    ) {
        Ok(fit) => assert!(fit.at_library_edge, "Γ = {}", fit.gamma),
        Err(e) => assert!(
            matches!(e, ProfileFitError::BeyondLibrary { .. }),
            "refused for another reason: {e}"
        ),
    }
}

/// The refits' handedness (`anisotropy` passes the isotropic fit's): the one the grid search
/// chose, passed back in, changes nothing; the opposite one fits far worse.
#[test]
fn a_given_handedness_changes_nothing() {
    let model = test_model();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (input, _) = event(
        "h",
        180.0,
        120.0,
        10.0,
        0.3,
        &SynthOptions::default(),
        &mut rng,
    );
    let o = FitOptions {
        bootstrap_replicates: 0,
        ..FitOptions::default()
    };
    let seeded = || ChaCha8Rng::seed_from_u64(3);
    let free = fit_event(&model, &input.contours, 180.0, B_JM, &o, &mut seeded()).unwrap();
    let given = FitOptions {
        mirrored: Some(free.alignment.mirrored),
        ..o.clone()
    };
    let same = fit_event(&model, &input.contours, 180.0, B_JM, &given, &mut seeded()).unwrap();
    assert_eq!(same.gamma.to_bits(), free.gamma.to_bits());
    assert_eq!(same.residual_um2.to_bits(), free.residual_um2.to_bits());
    let flipped = FitOptions {
        mirrored: Some(!free.alignment.mirrored),
        ..o.clone()
    };
    let wrong = fit_event(
        &model,
        &input.contours,
        180.0,
        B_JM,
        &flipped,
        &mut seeded(),
    );
    assert!(wrong.map_or(true, |w| w.residual_um2 > 4.0 * free.residual_um2));
}
