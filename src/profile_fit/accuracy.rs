//! "Accuracy costs time" for the profile fit: error of the fitted Γ and t₀ against synthetic
//! truth, interval coverage and wall time, versus the library density (number of Γ values ×
//! snapshots) and the bootstrap count. The truth events are simulated once, finer than any
//! library (n = 64, 512 snapshots); timings are wall-clock `Instant` measurements of the
//! library build and of `fit_events` (parallel), for the report's table — not for judging
//! speed (that is the divan bench `benches/profile_fit.rs`).

use super::ProfileFitError;
use super::contour::group_events;
use super::event::{EventInput, FitOptions, fit_events};
use super::model::{ProfileModel, fit_gammas};
use super::synth::{ContourTruth, EventTruthSpec, ImagingSpec, SynthOptions, synthetic_contours};
use crate::theory::critical_gamma;
use crate::theory::kirchhoff::RunOptions;
use crate::theory::sweep::profile_library;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// The synthetic event set of the study.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AccuracySetup {
    pub n_events: usize,
    pub seed: u64,
    /// Truth Γ log-uniform in [lo, hi]·Γc.
    pub gamma_ratio_range: [f64; 2],
    /// L uniform in this range (µm).
    pub length_um_range: [f64; 2],
    pub t0_s: f64,
    /// Frames between first contact and 90° head angle (the interval follows).
    pub frames: f64,
    pub localisation_noise_um: f64,
    /// Library Γ range as ratios to Γc (see `fit_gammas`) and segments n.
    pub library_ratio_range: [f64; 2],
    pub library_segments: usize,
    pub bending_modulus_Jm: f64,
}

impl Default for AccuracySetup {
    /// Eight events: each of the six library/bootstrap cases refits every event 23 times
    /// (fit, 20 bootstrap replicates, two coarse libraries), so the study's cost is linear in
    /// them; twelve made it the cold run's third-longest step for medians that moved little.
    fn default() -> Self {
        AccuracySetup {
            n_events: 8,
            seed: 1,
            gamma_ratio_range: [1.5, 15.0],
            length_um_range: [100.0, 300.0],
            t0_s: 50.0,
            frames: 12.0,
            localisation_noise_um: 0.3,
            library_ratio_range: [1.02, 25.0],
            library_segments: 32,
            bending_modulus_Jm: 1.4e-16,
        }
    }
}

/// One library/bootstrap setting.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AccuracyCase {
    pub gamma_count: usize,
    pub snapshots: usize,
    pub bootstrap_replicates: usize,
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AccuracyRow {
    pub case: AccuracyCase,
    /// A measurement, not a result: never serialised into the cached record (the step
    /// reports it through the run record's measurements).
    #[serde(skip)]
    pub library_build_s: f64,
    #[serde(skip)]
    pub fit_s: f64,
    pub n_fitted: usize,
    /// `None` when every fit of the case was refused (likewise below).
    pub median_abs_rel_error_gamma: Option<f64>,
    pub median_abs_rel_error_t0: Option<f64>,
    /// Fraction of events whose truth Γ lies in the fitted interval.
    pub coverage_gamma: Option<f64>,
    /// Median relative width (hi − lo)/Γ of the Γ interval.
    pub median_rel_width_gamma: Option<f64>,
}

/// Simulates the study's events (deterministic in `setup.seed`); each frame interval is set so
/// that ≈ `frames` frames fall between contact and 90°.
pub fn synthetic_events(
    setup: &AccuracySetup,
) -> Result<Vec<(EventInput, ContourTruth)>, ProfileFitError> {
    let gc = critical_gamma()?;
    let mut rng = ChaCha8Rng::seed_from_u64(setup.seed);
    let options = SynthOptions::default();
    let [glo, ghi] = setup.gamma_ratio_range;
    let [llo, lhi] = setup.length_um_range;
    (0..setup.n_events)
        .map(|k| {
            let gamma = gc * (glo.ln() + rng.random::<f64>() * (ghi / glo).ln()).exp();
            let length_um = llo + (lhi - llo) * rng.random::<f64>();
            let spec = EventTruthSpec {
                event: format!("synthetic-{k}"),
                length_um,
                gamma,
                t0_s: setup.t0_s,
            };
            let mut imaging = ImagingSpec {
                frame_interval_s: 1e3 * setup.t0_s,
                localisation_noise_um: setup.localisation_noise_um,
                point_spacing_um: 2.0,
            };
            // A throw-away single-frame run gives the contact-to-90° time.
            let probe =
                synthetic_contours(&spec, &imaging, &options, &mut ChaCha8Rng::seed_from_u64(0))?;
            imaging.frame_interval_s = 0.9 * probe.1.time_to_90_s / setup.frames.max(1.0);
            let (rows, truth) = synthetic_contours(&spec, &imaging, &options, &mut rng)?;
            let contours = group_events(&rows)?.into_iter().next().ok_or_else(|| {
                ProfileFitError::InvalidInput {
                    what: "synthetic_events",
                    why: "no rows".into(),
                }
            })?;
            Ok((
                EventInput {
                    contours,
                    length_um,
                },
                truth,
            ))
        })
        .collect()
}

/// The crate's one median convention (type 7, `stats::quantile`); None for no values.
fn median(xs: Vec<f64>) -> Option<f64> {
    crate::stats::quantile::median("profile-fit accuracy", &xs).ok()
}

/// Runs every case on the same events. Events whose fit is refused are left out of the
/// statistics (`n_fitted` says how many remained); a case where all are refused has `None`
/// statistics.
pub fn accuracy_table(
    setup: &AccuracySetup,
    cases: &[AccuracyCase],
) -> Result<Vec<AccuracyRow>, ProfileFitError> {
    let events = synthetic_events(setup)?;
    let inputs: Vec<EventInput> = events.iter().map(|e| e.0.clone()).collect();
    let mut rows = Vec::with_capacity(cases.len());
    for case in cases {
        let run = RunOptions {
            n: setup.library_segments,
            snapshots: case.snapshots,
            ..RunOptions::default()
        };
        let [lo, hi] = setup.library_ratio_range;
        let clock = Instant::now();
        let library = profile_library(&fit_gammas(lo, hi, case.gamma_count)?, &run)?;
        let model = ProfileModel::new(&library)?;
        let library_build_s = clock.elapsed().as_secs_f64();
        let options = FitOptions {
            bootstrap_replicates: case.bootstrap_replicates,
            ..FitOptions::default()
        };
        let clock = Instant::now();
        let fits = fit_events(
            &model,
            &inputs,
            setup.bending_modulus_Jm,
            &options,
            setup.seed,
        );
        let fit_s = clock.elapsed().as_secs_f64();
        let ok: Vec<_> = fits
            .iter()
            .zip(&events)
            .filter_map(|(f, e)| f.as_ref().ok().map(|f| (f, &e.1)))
            .collect();
        let n = ok.len();
        rows.push(AccuracyRow {
            case: *case,
            library_build_s,
            fit_s,
            n_fitted: n,
            median_abs_rel_error_gamma: median(
                ok.iter()
                    .map(|(f, t)| (f.gamma / t.gamma - 1.0).abs())
                    .collect(),
            ),
            median_abs_rel_error_t0: median(
                ok.iter()
                    .map(|(f, t)| (f.t0_s / t.t0_s - 1.0).abs())
                    .collect(),
            ),
            coverage_gamma: (n > 0).then(|| {
                ok.iter()
                    .filter(|(f, t)| f.gamma_interval.contains(t.gamma))
                    .count() as f64
                    / n as f64
            }),
            median_rel_width_gamma: median(
                ok.iter()
                    .map(|(f, _)| (f.gamma_interval.hi - f.gamma_interval.lo) / f.gamma)
                    .collect(),
            ),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three events, a coarse (6 Γ × 16) and a denser (20 Γ × 32) library: the denser
    /// library's median Γ error is smaller (the point of the table), every number is finite
    /// and the table serialises.
    #[test]
    fn denser_library_is_more_accurate() {
        let setup = AccuracySetup {
            n_events: 3,
            ..AccuracySetup::default()
        };
        let cases = [
            AccuracyCase {
                gamma_count: 6,
                snapshots: 16,
                bootstrap_replicates: 4,
            },
            AccuracyCase {
                gamma_count: 20,
                snapshots: 32,
                bootstrap_replicates: 4,
            },
        ];
        let rows = accuracy_table(&setup, &cases).unwrap();
        for r in &rows {
            eprintln!("{r:?}");
            assert_eq!(r.n_fitted, 3);
            assert!(r.median_abs_rel_error_gamma.is_some_and(f64::is_finite) && r.fit_s > 0.0);
        }
        let err = |k: usize| rows[k].median_abs_rel_error_gamma.unwrap_or(f64::INFINITY);
        assert!(err(1) < err(0));
        assert!(
            serde_json::to_string(&rows)
                .unwrap()
                .contains("coverage_gamma")
        );
    }
}
