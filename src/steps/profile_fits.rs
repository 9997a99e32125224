//! Step `profile_fits` (per species): buckling contours fitted against the Kirchhoff profile
//! library (Methods, "Numerics and fitting"), giving f and η per event with the species median
//! B (figures 4, S3). The contours come from the `midlines` step (images, or contours.csv); a
//! species without either is skipped with a note, not an error. What the fits left out (frames
//! before the head's rest, jumps, residual outliers) and fitted partially is counted in the
//! results and said in the report's notes.
//!
//! On synthetic data the step scores recovery against `events_truth.json`, per species and
//! separately for the two things a profile fit measures: Γ (hence f) and t₀ (hence η). Both are
//! turned into f and η with each event's own B_i, which no fit can know (it uses the species
//! median): `|f_fit·B_i/B_med / f_i − 1| = |Γ_fit/Γ_i − 1|`, and likewise for η with the
//! transverse friction η⊥ the buckling dynamics sets (the profiles are "measured transversely",
//! Discussion). The anisotropy estimate `η_fit/(f_fit/v0) = t₀ v0/(Γ L)` needs no B at all.
//!
//! When the input `kirchhoff_anisotropic` holds libraries with tangential friction ε·η⊥ (its
//! `friction_ratios`; none by default), every fitted event is refitted with each of them and
//! the isotropic one (`profile_fit::anisotropy`), giving η⊥, f and the ratio at the best ε
//! (`profile_fits.anisotropic_fit.*`); what could not be refitted is said in notes, one per ε.

use serde::{Deserialize, Serialize};

use super::anisotropic_library;
use super::bending::BendingModuli;
use super::data;
use super::frames::Midlines;
use super::keys::{self, ProfileFit};
use super::kirchhoff;
use super::measure;
use crate::dataset::load::BUCKLING_FILE;
use crate::error::{Error, Result};
use crate::profile_fit::accuracy::{AccuracyCase, AccuracyRow, AccuracySetup, accuracy_table};
use crate::profile_fit::anisotropy::{FrictionRatioFit, fit_friction_ratio};
use crate::profile_fit::{EventFit, EventInput, FitOptions, ProfileModel, fit_events};
use crate::stats::quantile;
use crate::synth::EVENTS_TRUTH_FILE;
use crate::synth::events::TrackedEvents;
use crate::theory::sweep::ProfileLibrary;
use crate::workflow::kind::bounded;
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

/// Recovery of the synthetic truth, one species.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Recovery {
    pub n: usize,
    /// Fractions of events whose fitted Γ (t₀) interval holds the true value.
    pub gamma_within_interval: f64,
    pub t0_within_interval: f64,
    /// Median |Γ_fit/Γ_true − 1| = |f_fit/f_true − 1| at the event's own B.
    pub f_median_abs_rel_error: f64,
    /// Median |t₀_fit/t₀_true − 1| = |η_fit/η⊥ − 1| at the event's own B.
    pub eta_median_abs_rel_error: f64,
    /// The generator's transverse/tangential friction ratio (what the anisotropy estimate
    /// should find).
    pub true_friction_anisotropy: f64,
}

/// Frames left out or fitted partially, summed over a species' events.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct TrimSummary {
    pub before_rest: usize,
    pub jumps: usize,
    pub residual_outliers: usize,
    pub partial: usize,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ProfileFitsOutput {
    pub species: String,
    pub bending_modulus_Jm: f64,
    /// Where the contours came from (the midline step's source).
    pub source: String,
    pub fits: Vec<FittedEvent>,
    /// Events the fit refused, with the reason.
    pub refused: Vec<(String, String)>,
    pub trimmed: TrimSummary,
    /// Median over events of η_fit/(f_fit/v0).
    pub friction_anisotropy_median: Option<f64>,
    pub recovery: Option<Recovery>,
    /// The refits with tangential friction ε·η⊥ (only when `kirchhoff_anisotropic` has
    /// libraries), per event in the order of `fits` (None: that refit failed).
    #[serde(default)]
    pub anisotropic: Vec<Option<FrictionRatioFit>>,
    pub skipped: bool,
}

impl StepKind for ProfileFits {
    type Params = ProfileFitParams;
    type Output = ProfileFitsOutput;
    const NAME: &'static str = "profile_fits";
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 2.5;
    const VERSION: u32 = 2;

    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        // each refit is a full profile fit of every event: a thousand take hours already
        bounded("bootstrap", p.bootstrap, 1..=1_000)
    }

    fn reads(_: &ProfileFitParams, species: Option<&str>) -> Vec<String> {
        species
            .map(|s| {
                vec![
                    data::species_file(s, EVENTS_TRUTH_FILE),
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
        let buckling = data::buckling(ctx, &sp)?;
        let contours = ctx.input::<Midlines>("midlines")?;
        let mut out = ProfileFitsOutput {
            species: sp.clone(),
            bending_modulus_Jm: b,
            source: contours.source.clone(),
            fits: vec![],
            refused: vec![],
            trimmed: TrimSummary::default(),
            friction_anisotropy_median: None,
            recovery: None,
            anisotropic: vec![],
            skipped: contours.events.is_empty(),
        };
        let key = |k| keys::profile_fits(&sp, k);
        if out.skipped {
            return Ok(StepOutput::new(out)
                .result(key(ProfileFit::N), 0)
                .note(format!(
                    "{sp} has neither frames nor contours.csv: profile fits (figure 4) skipped"
                )));
        }
        let library = kirchhoff::library(ctx)?;
        // decoded before the fits, so that a bad input fails before the long part
        let (ratio_libraries, left_out) = anisotropic_library::libraries(ctx)?;
        let model = ProfileModel::new(&library).map_err(|e| Error::failed(e.to_string()))?;
        let event_of = |id: &str| buckling.iter().find(|r| r.event == id);
        let mut inputs = Vec::new();
        for c in contours.events {
            match event_of(&c.event) {
                Some(r) => inputs.push((
                    EventInput {
                        contours: c,
                        length_um: r.length_um,
                    },
                    r.velocity_um_s,
                )),
                None => out
                    .refused
                    .push((c.event.clone(), "not in buckling.csv".to_string())),
            }
        }
        let options = FitOptions {
            bootstrap_replicates: p.bootstrap,
            ..FitOptions::default()
        };
        let seed = u64::from_le_bytes(ctx.seed[..8].try_into().unwrap_or([0; 8]));
        let events: Vec<EventInput> = inputs.iter().map(|(e, _)| e.clone()).collect();
        let results = fit_events(&model, &events, b, &options, seed);
        for ((input, v0), r) in inputs.iter().zip(results) {
            match r {
                Ok(fit) => out.fits.push(FittedEvent {
                    force_over_velocity: fit.active_force_nN_per_um / v0,
                    velocity_um_s: *v0,
                    fit,
                }),
                Err(e) => out
                    .refused
                    .push((input.contours.event.clone(), e.to_string())),
            }
        }
        for f in &out.fits {
            let t = &f.fit.trimming;
            out.trimmed.before_rest += t.before_rest.len();
            out.trimmed.jumps += t.jumps.len();
            out.trimmed.residual_outliers += t.residual_outliers.len();
            out.trimmed.partial += t.partial.len();
        }
        let ratios: Vec<f64> = out
            .fits
            .iter()
            .map(|f| f.fit.friction_nNs_per_um2 / f.force_over_velocity)
            .collect();
        out.friction_anisotropy_median = quantile::median("anisotropy", &ratios).ok();
        out.recovery = recovery(ctx, &sp, &out.fits)?;
        let mut refit_notes: Vec<String> = left_out
            .iter()
            .map(|(e, why)| format!("no refits at ε = {e} (kirchhoff_anisotropic: {why})"))
            .collect();
        // the ratios refitted with (those whose library the model took), for the note
        let mut ratios: Vec<f64> = ratio_libraries.iter().map(|(e, _)| *e).collect();
        let asked = !ratio_libraries.is_empty() || !left_out.is_empty();
        let anisotropic = if ratio_libraries.is_empty() {
            None
        } else {
            let (refits, notes, used) =
                refit_anisotropic(ratio_libraries, &model, &inputs, &out, &options, seed);
            out.anisotropic = refits;
            ratios = used;
            refit_notes.extend(notes);
            anisotropic_summary(ctx, &sp, &out)?
        };
        let fs: Vec<f64> = out
            .fits
            .iter()
            .map(|f| f.fit.active_force_nN_per_um)
            .collect();
        let etas: Vec<f64> = out
            .fits
            .iter()
            .map(|f| f.fit.friction_nNs_per_um2)
            .collect();
        let tr = out.trimmed.clone();
        let mut step = StepOutput::new(out.clone())
            .result(key(ProfileFit::N), out.fits.len())
            .result(key(ProfileFit::NRefused), out.refused.len())
            .result(key(ProfileFit::TrimmedBeforeRest), tr.before_rest)
            .result(key(ProfileFit::TrimmedJumps), tr.jumps)
            .result(
                key(ProfileFit::TrimmedResidualOutliers),
                tr.residual_outliers,
            )
            .result(key(ProfileFit::PartialFrames), tr.partial);
        if let (Ok(f), Ok(eta)) = (quantile::median("f", &fs), quantile::median("eta", &etas)) {
            step = step
                .result(key(ProfileFit::ActiveForceMedian), f)
                .result(key(ProfileFit::FrictionMedian), eta);
        }
        if let Some(a) = out.friction_anisotropy_median {
            step = step.result(key(ProfileFit::FrictionAnisotropyMedian), a);
        }
        if let Some(a) = &anisotropic {
            step = step
                .result(key(ProfileFit::AnisotropicN), a.n)
                .result(
                    key(ProfileFit::AnisotropicFrictionAnisotropyMedian),
                    a.ratio_median,
                )
                .result(
                    key(ProfileFit::AnisotropicShapeAnisotropyMedian),
                    a.shape_median,
                );
            if let Some((f_err, eta_err)) = a.errors {
                step = step
                    .result(key(ProfileFit::AnisotropicFMedianAbsRelError), f_err)
                    .result(key(ProfileFit::AnisotropicEtaMedianAbsRelError), eta_err);
            }
            step = step
                .result(key(ProfileFit::AnisotropicAtGridEdge), a.at_edge)
                .note(format!(
                    "profile fits {sp}, refitted with tangential friction ε·η⊥ (ε = {:?} and 1): {} of {} events; transverse/tangential friction η⊥·v0/f median {:.3}, 1/ε̂ median {:.3}; {} at an end of the ε grid",
                    ratios,
                    a.n,
                    out.fits.len(),
                    a.ratio_median,
                    a.shape_median,
                    a.at_edge
                ));
        } else if asked {
            step = step.note(format!(
                "profile fits {sp}: no event could be refitted with tangential friction ε·η⊥"
            ));
        }
        for n in refit_notes {
            step = step.note(format!("profile fits {sp}: {n}"));
        }
        if let Some(r) = &out.recovery {
            step = step
                .result(
                    key(ProfileFit::GammaWithinInterval),
                    r.gamma_within_interval,
                )
                .result(key(ProfileFit::T0WithinInterval), r.t0_within_interval)
                .result(
                    key(ProfileFit::FMedianAbsRelError),
                    r.f_median_abs_rel_error,
                )
                .result(
                    key(ProfileFit::EtaMedianAbsRelError),
                    r.eta_median_abs_rel_error,
                );
        }
        step = step.note(format!(
            "profile fits {sp} ({}): {} events fitted, {} refused; left out {} frames before the head came to rest, {} jump frames, {} residual-outlier frames; {} frames fitted on their visible part (tail out of frame)",
            out.source,
            out.fits.len(),
            out.refused.len(),
            tr.before_rest,
            tr.jumps,
            tr.residual_outliers,
            tr.partial
        ));
        for (ev, why) in &out.refused {
            step = step.note(format!("profile fit {sp}/{ev} refused: {why}"));
        }
        Ok(step)
    }
}

/// The refits of every fitted event with the libraries at each ε (`kirchhoff_anisotropic`)
/// and at 1 (the given model), in parallel over events, and what went wrong: a library the
/// model refuses is left out, an event whose refit fails keeps only its isotropic fit (None);
/// each is said in a note. Also returns the ratios ≠ 1 refitted with.
fn refit_anisotropic(
    ratio_libraries: Vec<(f64, ProfileLibrary)>,
    model: &ProfileModel,
    inputs: &[(EventInput, f64)],
    out: &ProfileFitsOutput,
    options: &FitOptions,
    seed: u64,
) -> (Vec<Option<FrictionRatioFit>>, Vec<String>, Vec<f64>) {
    use rand::SeedableRng;
    use rayon::prelude::*;
    let mut notes = Vec::new();
    let mut models = vec![(1.0, model.clone())];
    for (e, lib) in ratio_libraries {
        match ProfileModel::new(&lib) {
            Ok(m) => models.push((e, m)),
            Err(why) => notes.push(format!("library at ε = {e} left out: {why}")),
        }
    }
    models.sort_by(|a, b| a.0.total_cmp(&b.0));
    // per event: the refit, or why there is none; and the ε whose fit failed
    type Refit = (
        std::result::Result<FrictionRatioFit, String>,
        Vec<(f64, String)>,
    );
    let refits: Vec<Refit> = out
        .fits
        .par_iter()
        .enumerate()
        .map(|(k, f)| {
            let ev = &f.fit.event;
            let Some((input, _)) = inputs.iter().find(|(i, _)| &i.contours.event == ev) else {
                return (Err("no contours to refit".to_string()), Vec::new());
            };
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(k as u64);
            match fit_friction_ratio(&models, &f.fit, &input.contours, options, &mut rng) {
                Ok((fit, failed)) => (Ok(fit), failed),
                Err(e) => (Err(e.to_string()), Vec::new()),
            }
        })
        .collect();
    let mut fits = Vec::with_capacity(refits.len());
    let mut failed_at: Vec<(f64, Vec<String>)> = Vec::new();
    for (ev, (fit, failed)) in out.fits.iter().zip(refits) {
        match fit {
            Ok(fit) => fits.push(Some(fit)),
            Err(why) => {
                notes.push(format!("{}: not refitted: {why}", ev.fit.event));
                fits.push(None);
            }
        }
        for (e, why) in failed {
            let at = match failed_at.iter().position(|(x, _)| *x == e) {
                Some(k) => k,
                None => {
                    failed_at.push((e, Vec::new()));
                    failed_at.len() - 1
                }
            };
            failed_at[at].1.push(format!("{} ({why})", ev.fit.event));
        }
    }
    failed_at.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (e, events) in failed_at {
        notes.push(format!(
            "refits at ε = {e} failed for {} events: {}",
            events.len(),
            events.join("; ")
        ));
    }
    let used = models
        .iter()
        .map(|(e, _)| *e)
        .filter(|&e| e != 1.0)
        .collect();
    (fits, notes, used)
}

/// What the refits say about a species: medians, and recovery where there is a truth.
struct AnisotropicSummary {
    n: usize,
    /// Median of η⊥·v0/f = t₀v0/(ΓL) at the best ε (B cancels).
    ratio_median: f64,
    /// Median of 1/ε̂.
    shape_median: f64,
    at_edge: usize,
    /// Synthetic data: median |Γ/Γ_true − 1|, |t₀/t₀_true − 1| (as `recovery`).
    errors: Option<(f64, f64)>,
}

/// None when no event was refitted.
fn anisotropic_summary(
    ctx: &StepContext,
    sp: &str,
    out: &ProfileFitsOutput,
) -> Result<Option<AnisotropicSummary>> {
    let pairs: Vec<(&FittedEvent, &FrictionRatioFit)> = out
        .fits
        .iter()
        .zip(&out.anisotropic)
        .filter_map(|(f, a)| a.as_ref().map(|a| (f, a)))
        .collect();
    if pairs.is_empty() {
        return Ok(None);
    }
    let ratios: Vec<f64> = pairs
        .iter()
        .map(|(f, a)| a.t0_s * f.velocity_um_s / (a.gamma * f.fit.length_um))
        .collect();
    let shapes: Vec<f64> = pairs
        .iter()
        .map(|(_, a)| 1.0 / a.tangential_over_transverse)
        .collect();
    let truth = data::read_json::<TrackedEvents>(ctx, &format!("{sp}/{EVENTS_TRUTH_FILE}"))?;
    let errors = match truth {
        None => None,
        Some(truth) => {
            let (mut f_err, mut eta_err) = (Vec::new(), Vec::new());
            for (f, a) in &pairs {
                if let Some(t) = truth.events.iter().find(|t| t.event == f.fit.event) {
                    f_err.push((a.gamma / t.gamma - 1.0).abs());
                    eta_err.push((a.t0_s / t.t0_s - 1.0).abs());
                }
            }
            match (
                quantile::median("f error", &f_err),
                quantile::median("eta error", &eta_err),
            ) {
                (Ok(f), Ok(e)) => Some((f, e)),
                _ => None,
            }
        }
    };
    Ok(Some(AnisotropicSummary {
        n: pairs.len(),
        ratio_median: quantile::median("anisotropy", &ratios).map_err(stats)?,
        shape_median: quantile::median("shape anisotropy", &shapes).map_err(stats)?,
        at_edge: pairs.iter().filter(|(_, a)| a.at_grid_edge).count(),
        errors,
    }))
}

fn stats(e: crate::stats::StatsError) -> Error {
    Error::failed(e.to_string())
}

/// Scores the fits against the generator's per-event truth, when there is one (module doc).
fn recovery(ctx: &StepContext, sp: &str, fits: &[FittedEvent]) -> Result<Option<Recovery>> {
    let Some(truth) = data::read_json::<TrackedEvents>(ctx, &format!("{sp}/{EVENTS_TRUTH_FILE}"))?
    else {
        return Ok(None);
    };
    let (mut within_g, mut within_t) = (0usize, 0usize);
    let mut f_err = Vec::new();
    let mut eta_err = Vec::new();
    for f in fits {
        let Some(t) = truth.events.iter().find(|t| t.event == f.fit.event) else {
            continue;
        };
        within_g += f.fit.gamma_interval.contains(t.gamma) as usize;
        within_t += f.fit.t0_interval.contains(t.t0_s) as usize;
        f_err.push((f.fit.gamma / t.gamma - 1.0).abs());
        eta_err.push((f.fit.t0_s / t.t0_s - 1.0).abs());
    }
    if f_err.is_empty() {
        return Ok(None);
    }
    let n = f_err.len();
    Ok(Some(Recovery {
        n,
        gamma_within_interval: within_g as f64 / n as f64,
        t0_within_interval: within_t as f64 / n as f64,
        f_median_abs_rel_error: quantile::median("f error", &f_err).map_err(stats)?,
        eta_median_abs_rel_error: quantile::median("eta error", &eta_err).map_err(stats)?,
        true_friction_anisotropy: truth.friction_anisotropy,
    }))
}

pub struct ProfileFitAccuracy;

/// The accuracy study's event set: 1..=1000 events, Γ/Γc in [1.01, 1000] with lo < hi, lengths
/// in [1, 10,000] µm with lo < hi, t₀ in (0, 10⁶] s, 2..=1000 frames, noise 0..=100 µm, the
/// library's Γ/Γc in [1.001, 10⁴] with lo < hi and 8..=512 segments, B in (0, 10⁻¹⁰] J·m.
/// Any u64 is a seed.
pub fn check_setup(s: &AccuracySetup) -> std::result::Result<(), String> {
    let ordered = |name: &str, r: [f64; 2], range: std::ops::RangeInclusive<f64>| {
        bounded(&format!("{name}[0]"), r[0], range.clone())?;
        bounded(&format!("{name}[1]"), r[1], range)?;
        if r[0] < r[1] {
            Ok(())
        } else {
            Err(format!("{name} = [{}, {}] must be increasing", r[0], r[1]))
        }
    };
    bounded("n_events", s.n_events, 1..=1000)?;
    ordered("gamma_ratio_range", s.gamma_ratio_range, 1.01..=1000.0)?;
    ordered("length_um_range", s.length_um_range, 1.0..=10_000.0)?;
    bounded("t0_s", s.t0_s, 1e-6..=1e6)?;
    bounded("frames", s.frames, 2.0..=1000.0)?;
    bounded(
        "localisation_noise_um",
        s.localisation_noise_um,
        0.0..=100.0,
    )?;
    ordered("library_ratio_range", s.library_ratio_range, 1.001..=1.0e4)?;
    bounded("library_segments", s.library_segments, 8..=512)?;
    bounded("bending_modulus_Jm", s.bending_modulus_Jm, 1e-30..=1e-10)
}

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
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 2.0;
    const VERSION: u32 = 1;

    /// Up to 32 `cases`, each with 2..=200 library Γ values, 2..=1000 snapshots and 0..=1000
    /// bootstrap replicates; a given `setup` within [`check_setup`]'s ranges.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("cases (its length)", p.cases.len(), 1..=32)?;
        for c in &p.cases {
            bounded("gamma_count", c.gamma_count, 2..=200)?;
            bounded("snapshots", c.snapshots, 2..=1000)?;
            bounded("bootstrap_replicates", c.bootstrap_replicates, 0..=1000)?;
        }
        match &p.setup {
            Some(s) => check_setup(s),
            None => Ok(()),
        }
    }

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
