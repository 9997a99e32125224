//! Step `profile_fits` (per species): buckling contours fitted against the Kirchhoff profile
//! library (Methods, "Numerics and fitting"), giving f and η per event with the species median
//! B (figures 4, S3). A species without contours.csv is skipped with a note, not an error.
//! On synthetic data the step also scores recovery against `contours_truth.json`.

use serde::{Deserialize, Serialize};

use super::bending::BendingModuli;
use super::data;
use super::keys::{self, ProfileFit};
use super::kirchhoff;
use super::measure;
use crate::dataset::load::{BUCKLING_FILE, CONTOURS_FILE};
use crate::error::{Error, Result};
use crate::profile_fit::accuracy::{AccuracyCase, AccuracyRow, AccuracySetup, accuracy_table};
use crate::profile_fit::{
    EventFit, EventInput, FitOptions, ProfileModel, fit_events, group_events,
};
use crate::stats::quantile;
use crate::synth::CONTOURS_TRUTH_FILE;
use crate::synth::contours::ContourEventTruth;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct ProfileFits;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileFitParams {
    /// Refits on random subsets of frames (the paper's "very coarse bootstrapping": 20).
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
}

fn default_bootstrap() -> usize {
    20
}

/// One fitted event with what the figures need beside the fit.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FittedEvent {
    pub fit: EventFit,
    pub velocity_um_s: f64,
    /// f/v₀, the free-gliding friction estimate of figure 4b.
    pub force_over_velocity: f64,
}

/// Recovery of the synthetic truth (issue "profile fits", acceptance).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Recovery {
    pub n: usize,
    /// Fraction of events whose bootstrap Γ interval holds the true Γ.
    pub gamma_within_interval: f64,
    pub median_abs_gamma_rel_error: f64,
    /// median |f_fit/f_true − B_median/B_i|: f_fit uses the species median B, so a perfect Γ
    /// gives exactly B_median/B_i.
    pub median_abs_force_ratio_error: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ProfileFitsOutput {
    pub species: String,
    pub bending_modulus_Jm: f64,
    pub fits: Vec<FittedEvent>,
    /// Events the fit refused, with the reason.
    pub refused: Vec<(String, String)>,
    pub recovery: Option<Recovery>,
    pub skipped: bool,
}

impl StepKind for ProfileFits {
    type Params = ProfileFitParams;
    type Output = ProfileFitsOutput;
    const NAME: &'static str = "profile_fits";
    const VERSION: u32 = 1;

    fn reads(_: &ProfileFitParams, species: Option<&str>) -> Vec<String> {
        species
            .map(|s| {
                vec![
                    data::species_file(s, CONTOURS_FILE),
                    data::species_file(s, CONTOURS_TRUTH_FILE),
                    data::species_file(s, BUCKLING_FILE),
                ]
            })
            .unwrap_or_default()
    }

    fn run(p: &ProfileFitParams, ctx: &StepContext) -> Result<StepOutput<ProfileFitsOutput>> {
        let sp = ctx.species()?.to_string();
        let b = ctx
            .input::<BendingModuli>("bending")?
            .bending
            .bending_modulus_Jm
            .median;
        let Some(rows) = data::contours(ctx, &sp)? else {
            let out = ProfileFitsOutput {
                species: sp.clone(),
                bending_modulus_Jm: b,
                fits: vec![],
                refused: vec![],
                recovery: None,
                skipped: true,
            };
            return Ok(StepOutput::new(out)
                .result(keys::profile_fits(&sp, ProfileFit::N), 0)
                .note(format!(
                    "{sp} has no contours.csv: profile fits (figure 4) skipped"
                )));
        };
        let buckling = data::buckling(ctx, &sp)?;
        let library = kirchhoff::library(ctx)?;
        let model = ProfileModel::new(&library).map_err(|e| Error::failed(e.to_string()))?;
        let grouped =
            group_events(rows).map_err(|e| Error::input(format!("{sp}/{CONTOURS_FILE}: {e}")))?;
        let event_of = |id: &str| buckling.iter().find(|r| r.event == id);
        let mut inputs = Vec::new();
        let mut refused = Vec::new();
        for c in grouped {
            match event_of(&c.event) {
                Some(r) => inputs.push((
                    EventInput {
                        contours: c,
                        length_um: r.length_um,
                    },
                    r.velocity_um_s,
                )),
                None => refused.push((c.event.clone(), "not in buckling.csv".to_string())),
            }
        }
        let options = FitOptions {
            bootstrap_replicates: p.bootstrap,
            ..FitOptions::default()
        };
        let seed = u64::from_le_bytes(ctx.seed[..8].try_into().unwrap_or([0; 8]));
        let events: Vec<EventInput> = inputs.iter().map(|(e, _)| e.clone()).collect();
        let results = fit_events(&model, &events, b, &options, seed);
        let mut fits = Vec::new();
        for ((input, v0), r) in inputs.iter().zip(results) {
            match r {
                Ok(fit) => fits.push(FittedEvent {
                    force_over_velocity: fit.active_force_nN_per_um / v0,
                    velocity_um_s: *v0,
                    fit,
                }),
                Err(e) => refused.push((input.contours.event.clone(), e.to_string())),
            }
        }
        let recovery = recovery(ctx, &sp, &fits, b)?;
        let fs: Vec<f64> = fits.iter().map(|f| f.fit.active_force_nN_per_um).collect();
        let etas: Vec<f64> = fits.iter().map(|f| f.fit.friction_nNs_per_um2).collect();
        let key = |k| keys::profile_fits(&sp, k);
        let mut out = StepOutput::new(ProfileFitsOutput {
            species: sp.clone(),
            bending_modulus_Jm: b,
            fits: fits.clone(),
            refused: refused.clone(),
            recovery: recovery.clone(),
            skipped: false,
        })
        .result(key(ProfileFit::N), fits.len());
        if let (Ok(f), Ok(eta)) = (quantile::median("f", &fs), quantile::median("eta", &etas)) {
            out = out
                .result(key(ProfileFit::ActiveForceMedian), f)
                .result(key(ProfileFit::FrictionMedian), eta);
        }
        if let Some(r) = &recovery {
            out = out
                .result(
                    key(ProfileFit::GammaWithinInterval),
                    r.gamma_within_interval,
                )
                .result(
                    key(ProfileFit::MedianAbsGammaRelError),
                    r.median_abs_gamma_rel_error,
                )
                .result(
                    key(ProfileFit::MedianAbsForceRatioError),
                    r.median_abs_force_ratio_error,
                );
        }
        for (ev, why) in &refused {
            out = out.note(format!("profile fit {sp}/{ev} refused: {why}"));
        }
        Ok(out)
    }
}

fn stats(e: crate::stats::StatsError) -> Error {
    Error::failed(e.to_string())
}

/// Scores the fits against the generator's per-event truth, when there is one.
fn recovery(
    ctx: &StepContext,
    sp: &str,
    fits: &[FittedEvent],
    b_median: f64,
) -> Result<Option<Recovery>> {
    let rel = data::species_file(sp, CONTOURS_TRUTH_FILE);
    let Some(text) = data::file_text(ctx, &rel)? else {
        return Ok(None);
    };
    let truths: Vec<ContourEventTruth> =
        serde_json::from_str(&text).map_err(|e| Error::input(format!("data/{rel}: {e}")))?;
    let mut within = 0usize;
    let mut gamma_err = Vec::new();
    let mut force_err = Vec::new();
    for f in fits {
        let Some(t) = truths.iter().find(|t| t.contour.event == f.fit.event) else {
            continue;
        };
        within += f.fit.gamma_interval.contains(t.contour.gamma) as usize;
        gamma_err.push((f.fit.gamma / t.contour.gamma - 1.0).abs());
        force_err.push(
            (f.fit.active_force_nN_per_um / t.active_force_nN_per_um
                - b_median / t.bending_modulus_Jm)
                .abs(),
        );
    }
    if gamma_err.is_empty() {
        return Ok(None);
    }
    let n = gamma_err.len();
    Ok(Some(Recovery {
        n,
        gamma_within_interval: within as f64 / n as f64,
        median_abs_gamma_rel_error: quantile::median("gamma error", &gamma_err).map_err(stats)?,
        median_abs_force_ratio_error: quantile::median("force error", &force_err).map_err(stats)?,
    }))
}

pub struct ProfileFitAccuracy;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccuracyParams {
    #[serde(default)]
    pub setup: Option<AccuracySetup>,
    /// (Γ values, snapshots, bootstrap replicates) per row; the default is the workflow's.
    #[serde(default = "default_cases")]
    pub cases: Vec<AccuracyCase>,
}

fn default_cases() -> Vec<AccuracyCase> {
    [
        (8, 32, 20),
        (15, 32, 20),
        (30, 32, 20),
        (30, 64, 20),
        (30, 64, 5),
        (60, 64, 20),
    ]
    .into_iter()
    .map(
        |(gamma_count, snapshots, bootstrap_replicates)| AccuracyCase {
            gamma_count,
            snapshots,
            bootstrap_replicates,
        },
    )
    .collect()
}

/// Fit error against synthetic truth versus wall time over library density and bootstrap
/// count (wall times are measurements: this artifact differs between runs).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ProfileAccuracy {
    pub setup: AccuracySetup,
    pub rows: Vec<AccuracyRow>,
    /// The row matching the workflow's default (30 Γ × 64 snapshots, 20 refits).
    pub default_case: AccuracyCase,
}

impl StepKind for ProfileFitAccuracy {
    type Params = AccuracyParams;
    type Output = ProfileAccuracy;
    const NAME: &'static str = "profile_fit_accuracy";
    const VERSION: u32 = 1;

    fn run(p: &AccuracyParams, _ctx: &StepContext) -> Result<StepOutput<ProfileAccuracy>> {
        let setup = p.setup.clone().unwrap_or_default();
        let rows = accuracy_table(&setup, &p.cases).map_err(|e| Error::failed(e.to_string()))?;
        let default_case = AccuracyCase {
            gamma_count: 30,
            snapshots: 64,
            bootstrap_replicates: 20,
        };
        let build: Vec<f64> = rows.iter().map(|r| r.library_build_s).collect();
        let fit: Vec<f64> = rows.iter().map(|r| r.fit_s).collect();
        Ok(StepOutput::new(ProfileAccuracy {
            setup,
            rows,
            default_case,
        })
        .measure(measure::LIBRARY_BUILD_TIMES, build)
        .measure(measure::FIT_TIMES, fit))
    }
}
