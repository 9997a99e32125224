//! Fitting one buckling event end to end, and many in parallel: the frames the theory
//! describes (`trim`: from the head's rest on, without isolated jumps), per-frame fits,
//! outlier rejection of points, the global fit started from the per-frame results, rejection
//! of frames the global fit cannot explain (one refit), the bootstrap error and the physical
//! parameters f = Γ·B/L³ and η = t₀·B/L⁴ with the species' median bending modulus. Frames
//! shorter than the filament (the tail out of the region of interest) are fitted on their
//! visible part: their points sit at their absolute arclength from the head.
//!
//! Bootstrap (Methods: "repeating the fit 20 times with randomly chosen subsets of the time
//! steps"): frames are resampled with replacement (Efron 1979) as integer weights on the frame
//! residuals, each replicate re-minimised from the full-data optimum. Intervals are
//! exp(ln x̂ ± z·sd(ln x*)) — with 20 replicates a percentile interval would just be the range.
//! Replicates with fewer than two distinct frames cannot fix a clock and are redrawn.
//!
//! The bootstrap sees only noise; the model's own error (profiles interpolated linearly between
//! library Γ) is systematic and on synthetic data was several times the bootstrap spread. It is
//! estimated per event by refitting on two half-resolution libraries (even and odd Γ entries,
//! every other snapshot; two, because a single one is blind when the truth sits near one of
//! its nodes): linear interpolation errs as h², so a coarse fit deviates by ≈ 3× the fine
//! fit's error (Richardson), and the larger |Δ|/3 enters the interval in quadrature with the
//! bootstrap standard deviation:
//! half-width z·√(sd_boot² + (Δ/3)²) in ln Γ and ln t₀.

use super::ProfileFitError;
use super::contour::{EventContours, PreparedFrame, prepare_frame};
use super::frame_fit::{
    FrameFit, grid_search, outliers, point_distances, refine_frame, spike_mask,
};
use super::global_fit::{GlobalProblem, frame_fraction, start_from_frames};
use super::model::ProfileModel;
use super::procrustes::Alignment;
use super::trim::{Trimming, residual_outliers, trim_by_head};
use crate::theory::critical_gamma;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Settings of the fit.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FitOptions {
    pub bootstrap_replicates: usize,
    /// Fewer frames are refused (two fix the clock exactly, leaving nothing to bootstrap).
    pub min_frames: usize,
    pub min_points: usize,
    /// Allowed relative difference between the measured polyline length and L.
    pub length_tolerance: f64,
    /// Outlier threshold in robust standard deviations (see `frame_fit::outliers`).
    pub outlier_sigmas: f64,
    pub frame_iters: u64,
    pub global_iters: u64,
    /// Normal quantile of the intervals (1.96: 95%).
    pub interval_z: f64,
    /// Trim frames before the head's rest, isolated jumps and residual outliers (`trim`).
    #[serde(default = "yes")]
    pub trim_frames: bool,
    /// Drop points far from the fitted model (`frame_fit::outliers`); the refits of
    /// `anisotropy` turn it off so that every library is scored on the same points.
    #[serde(default = "yes")]
    pub model_outliers: bool,
    /// The contours' handedness if known (`anisotropy` passes the isotropic fit's); None:
    /// chosen by the grid search.
    #[serde(default)]
    pub mirrored: Option<bool>,
}

fn yes() -> bool {
    true
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            bootstrap_replicates: 20,
            min_frames: 3,
            min_points: 5,
            length_tolerance: 0.25,
            outlier_sigmas: 6.0,
            frame_iters: 200,
            global_iters: 600,
            interval_z: 1.96,
            trim_frames: true,
            model_outliers: true,
            mirrored: None,
        }
    }
}

/// A bootstrap interval [lo, hi] around the estimate.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }
}

/// The best-fit theoretical contour of one frame in measured coordinates (figure 4a, red).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameOverlay {
    pub frame: u32,
    pub time_s: f64,
    /// Head first, at the n + 1 segment ends of the model.
    pub points_um: Vec<[f64; 2]>,
}

/// The result for one event.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EventFit {
    pub event: String,
    pub length_um: f64,
    pub bending_modulus_Jm: f64,
    pub n_frames: usize,
    pub n_points: usize,
    pub n_outliers: usize,
    pub gamma: f64,
    pub gamma_interval: Interval,
    pub critical_length_um: f64,
    pub critical_length_interval: Interval,
    pub t0_s: f64,
    pub t0_interval: Interval,
    pub active_force_nN_per_um: f64,
    pub active_force_interval: Interval,
    pub friction_nNs_per_um2: f64,
    pub friction_interval: Interval,
    /// Time from first contact to a head angle of 90° (may extrapolate past the last frame).
    pub time_to_90_s: f64,
    /// Simulation time at first contact, units of t₀, in the library's convention (solver
    /// start = 0 at its initial head angle).
    pub contact_sim_time: f64,
    /// Bootstrap standard deviations of ln Γ and ln t₀.
    pub ln_gamma_bootstrap_sd: f64,
    pub ln_t0_bootstrap_sd: f64,
    /// Estimated library-interpolation errors of ln Γ and ln t₀ (see the module doc).
    pub ln_gamma_library_error: f64,
    pub ln_t0_library_error: f64,
    pub alignment: Alignment,
    /// Summed mean-square distance over frames (µm²) and its per-frame root mean.
    pub residual_um2: f64,
    pub rms_distance_um: f64,
    pub bootstrap_replicates: usize,
    /// The optimum sits on the library's Γ range boundary: the interval is one-sided there.
    pub at_library_edge: bool,
    pub frames: Vec<FrameFit>,
    pub overlays: Vec<FrameOverlay>,
    /// Root-mean-square distance of each fitted frame from the global model (µm).
    pub frame_rms_um: Vec<f64>,
    /// What was left out or fitted partially, and why.
    pub trimming: Trimming,
}

/// One event to fit: its contours and its filament length (from buckling.csv).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EventInput {
    pub contours: EventContours,
    pub length_um: f64,
}

// Unit factors at the boundary: 1 N/m = 1e3 nN/µm, 1 N·s/m² = 1e-3 nN·s/µm².
const N_PER_M_IN_NN_PER_UM: f64 = 1.0e3;
const NS_PER_M2_IN_NNS_PER_UM2: f64 = 1.0e-3;
const UM_IN_M: f64 = 1.0e-6;

/// f = Γ B / L³ in nN/µm.
#[allow(non_snake_case)]
pub fn active_force_from_gamma(gamma: f64, length_um: f64, bending_modulus_Jm: f64) -> f64 {
    gamma * bending_modulus_Jm / (length_um * UM_IN_M).powi(3) * N_PER_M_IN_NN_PER_UM
}

/// η = t₀ B / L⁴ in nN·s/µm².
#[allow(non_snake_case)]
pub fn friction_from_time_scale(t0_s: f64, length_um: f64, bending_modulus_Jm: f64) -> f64 {
    t0_s * bending_modulus_Jm / (length_um * UM_IN_M).powi(4) * NS_PER_M2_IN_NNS_PER_UM2
}

fn sd(xs: &[f64]) -> f64 {
    let n = xs.len() as f64;
    if xs.len() < 2 {
        return f64::INFINITY;
    }
    let m = xs.iter().sum::<f64>() / n;
    (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

fn log_interval(x: f64, sd_ln: f64, z: f64) -> Interval {
    Interval {
        lo: x * (-z * sd_ln).exp(),
        hi: x * (z * sd_ln).exp(),
    }
}

fn validate(
    contours: &EventContours,
    length_um: f64,
    bending_modulus_jm: f64,
    o: &FitOptions,
) -> Result<(), ProfileFitError> {
    let ev = &contours.event;
    for (name, x) in [
        ("length_um", length_um),
        ("bending_modulus_Jm", bending_modulus_jm),
    ] {
        if !(x.is_finite() && x > 0.0) {
            return Err(ProfileFitError::InvalidInput {
                what: "fit_event",
                why: format!("event {ev}: {name} = {x} must be positive and finite"),
            });
        }
    }
    if contours.frames.len() < o.min_frames.max(2) {
        return Err(ProfileFitError::TooFewFrames {
            event: ev.clone(),
            n_frames: contours.frames.len(),
            min_frames: o.min_frames.max(2),
        });
    }
    for pair in contours.frames.windows(2) {
        if pair[1].time_s.partial_cmp(&pair[0].time_s) != Some(std::cmp::Ordering::Greater) {
            return Err(ProfileFitError::BadContours {
                event: ev.clone(),
                why: format!(
                    "frame {} is not later than frame {}",
                    pair[1].frame, pair[0].frame
                ),
            });
        }
    }
    for f in &contours.frames {
        if f.points_um.len() < o.min_points.max(3) {
            return Err(ProfileFitError::TooFewPoints {
                event: ev.clone(),
                frame: f.frame,
                n_points: f.points_um.len(),
                min_points: o.min_points.max(3),
            });
        }
        if !(f.time_s.is_finite() && f.points_um.iter().flatten().all(|x| x.is_finite())) {
            return Err(ProfileFitError::BadContours {
                event: ev.clone(),
                why: format!("frame {}: non-finite value", f.frame),
            });
        }
    }
    Ok(())
}

/// Points of an event, made ready for fitting: centred, spike-masked, length-checked.
struct Preparer<'a> {
    event: &'a str,
    length_um: f64,
    options: &'a FitOptions,
    /// Mean of all points: the closed-form alignment then works with moments of size ~L²
    /// instead of (field + L)², keeping cancellation harmless.
    offset: [f64; 2],
}

impl Preparer<'_> {
    /// The frame ready for fitting; a frame shorter than the filament by more than the
    /// tolerance is prepared on absolute arclength (`partial`), a longer one is refused.
    fn prepare(
        &self,
        f: &super::contour::MeasuredFrame,
        keep: &[bool],
    ) -> Result<PreparedFrame, ProfileFitError> {
        let too_few = || ProfileFitError::TooFewPoints {
            event: self.event.to_string(),
            frame: f.frame,
            n_points: keep.iter().filter(|k| **k).count(),
            min_points: self.options.min_points,
        };
        let p = prepare_frame(f, self.offset, keep, None).ok_or_else(too_few)?;
        let rel = p.contour_um / self.length_um - 1.0;
        if rel < -self.options.length_tolerance {
            return prepare_frame(f, self.offset, keep, Some(self.length_um)).ok_or_else(too_few);
        }
        if rel > self.options.length_tolerance {
            return Err(ProfileFitError::LengthMismatch {
                event: self.event.to_string(),
                frame: f.frame,
                contour_um: p.contour_um,
                length_um: self.length_um,
                tolerance_percent: 100.0 * self.options.length_tolerance,
            });
        }
        Ok(p)
    }
}

fn centroid(contours: &EventContours) -> [f64; 2] {
    let count = contours
        .frames
        .iter()
        .map(|f| f.points_um.len())
        .sum::<usize>() as f64;
    contours
        .frames
        .iter()
        .flat_map(|f| &f.points_um)
        .fold([0.0, 0.0], |a, p| {
            [a[0] + p[0] / count, a[1] + p[1] / count]
        })
}

/// The per-frame fits of an event, its handedness, and the outliers they rejected.
struct FrameStage {
    fits: Vec<FrameFit>,
    mirrored: bool,
    n_outliers: usize,
}

/// Per-frame grid search; the event's handedness is the one with the smaller summed grid
/// residual (one reflection for the whole event: the filament buckles to one side). Then each
/// frame is refined, outlier points are rejected against it, and it is refined again if any
/// went (`prepared` is updated to the kept points).
fn fit_frames(
    model: &ProfileModel,
    contours: &EventContours,
    prep: &Preparer,
    masks: &[Vec<bool>],
    prepared: &mut [PreparedFrame],
    gc: f64,
) -> Result<FrameStage, ProfileFitError> {
    let (length_um, options) = (prep.length_um, prep.options);
    let grids: Vec<[(f64, f64, f64); 2]> = prepared
        .iter()
        .map(|f| grid_search(model, f, length_um))
        .collect();
    let total = |h: usize| grids.iter().map(|g| g[h].2).sum::<f64>();
    let mirrored = options.mirrored.unwrap_or(total(1) < total(0));
    let h = usize::from(mirrored);
    let mut fits = Vec::with_capacity(prepared.len());
    let mut n_outliers = 0;
    for (k, (frame, grid)) in contours.frames.iter().zip(&grids).enumerate() {
        let start = (grid[h].0, grid[h].1);
        let mut fit = refine_frame(
            model,
            &prepared[k],
            length_um,
            mirrored,
            start,
            gc,
            options.frame_iters,
        )?;
        let lg = fit.gamma.ln();
        let bad = if options.model_outliers {
            let d = point_distances(
                model,
                &prepared[k],
                length_um,
                lg,
                fit.time_fraction,
                &fit.alignment,
            )?;
            outliers(&d, options.outlier_sigmas, length_um)
        } else {
            Vec::new()
        };
        if !bad.is_empty() {
            let mut keep = masks[k].clone();
            for j in &bad {
                keep[prepared[k].index[*j]] = false;
            }
            n_outliers += bad.len();
            prepared[k] = prep.prepare(frame, &keep)?;
            fit = refine_frame(
                model,
                &prepared[k],
                length_um,
                mirrored,
                (lg, fit.time_fraction),
                gc,
                options.frame_iters,
            )?;
        }
        fits.push(fit);
    }
    Ok(FrameStage {
        fits,
        mirrored,
        n_outliers,
    })
}

/// Bootstrap over frames: integer resampling weights, each replicate re-minimised from the
/// full-data optimum `x`.
fn bootstrap(
    problem: &GlobalProblem,
    x: &[f64; 3],
    options: &FitOptions,
    rng: &mut ChaCha8Rng,
    ev: &str,
) -> Result<Vec<[f64; 3]>, ProfileFitError> {
    bootstrap_weights(problem.frames.len(), options, rng, ev)?
        .iter()
        .map(|weights| Ok(problem.minimise(x, weights, options.global_iters, ev)?.0))
        .collect()
}

/// The replicates' frame weights: n frames drawn with replacement, redrawn while fewer than
/// two distinct frames are drawn. Only these use `rng`, so a fit that is refitted can make
/// the same draws without minimising them (`fit_event`).
fn bootstrap_weights(
    n: usize,
    options: &FitOptions,
    rng: &mut ChaCha8Rng,
    ev: &str,
) -> Result<Vec<Vec<f64>>, ProfileFitError> {
    let mut reps = Vec::with_capacity(options.bootstrap_replicates);
    for _ in 0..options.bootstrap_replicates {
        let mut weights = vec![0.0; n];
        let mut drawn = false;
        for _attempt in 0..1000 {
            weights.iter_mut().for_each(|w| *w = 0.0);
            for _ in 0..n {
                weights[rng.random_range(0..n)] += 1.0;
            }
            if weights.iter().filter(|w| **w > 0.0).count() >= 2 {
                drawn = true;
                break;
            }
        }
        if !drawn {
            return Err(ProfileFitError::FitFailed {
                event: ev.to_string(),
                why: "no bootstrap sample with two distinct frames".into(),
            });
        }
        reps.push(weights);
    }
    Ok(reps)
}

/// Interpolation error of the library (module doc): the larger |Δ|/3 of the two coarse
/// refits, in ln Γ and ln t₀.
fn library_errors(
    model: &ProfileModel,
    problem: &GlobalProblem,
    x: &[f64; 3],
    options: &FitOptions,
    ev: &str,
) -> Result<(f64, f64), ProfileFitError> {
    let ones = vec![1.0; problem.frames.len()];
    let ln_t0 = |m: &ProfileModel, r: &[f64; 3]| r[1] - m.time_to_90(r[0]).ln();
    let (mut lib_g, mut lib_t) = (0.0f64, 0.0f64);
    for coarse in model.coarse() {
        let p = GlobalProblem {
            model: coarse,
            ..*problem
        };
        let (xc, _) = p.minimise(x, &ones, options.global_iters, ev)?;
        lib_g = lib_g.max((xc[0] - x[0]).abs() / 3.0);
        lib_t = lib_t.max((ln_t0(coarse, &xc) - ln_t0(model, x)).abs() / 3.0);
    }
    Ok((lib_g, lib_t))
}

/// The global model drawn in measured coordinates frame by frame, and the summed weighted
/// square distance of the kept points to it.
fn overlays(
    model: &ProfileModel,
    contours: &EventContours,
    prepared: &[PreparedFrame],
    x: &[f64; 3],
    alignment: &Alignment,
    prep: &Preparer,
) -> Result<(Vec<FrameOverlay>, f64, Vec<f64>), ProfileFitError> {
    let (length_um, offset, ln_gamma) = (prep.length_um, prep.offset, x[0]);
    let mut out = Vec::with_capacity(prepared.len());
    let mut residual = 0.0;
    let mut rms = Vec::with_capacity(prepared.len());
    for (frame, p) in contours.frames.iter().zip(prepared) {
        let u = frame_fraction(x, frame.time_s);
        let verts = model.contour(ln_gamma, u)?;
        let points_um = verts
            .iter()
            .map(|q| {
                let r = alignment.apply([length_um * q[0], length_um * q[1]]);
                [r[0] + offset[0], r[1] + offset[1]]
            })
            .collect();
        out.push(FrameOverlay {
            frame: frame.frame,
            time_s: frame.time_s,
            points_um,
        });
        let d = point_distances(model, p, length_um, ln_gamma, u, alignment)?;
        let frame_residual = d.iter().zip(&p.w).map(|(d, w)| w * d * d).sum::<f64>();
        let w_sum: f64 = p.w.iter().sum();
        rms.push((frame_residual / w_sum.max(f64::MIN_POSITIVE)).sqrt());
        residual += frame_residual;
    }
    Ok((out, residual, rms))
}

/// Fits one event (see the module doc). `rng` drives only the bootstrap resampling.
#[allow(non_snake_case)]
pub fn fit_event(
    model: &ProfileModel,
    contours: &EventContours,
    length_um: f64,
    bending_modulus_Jm: f64,
    options: &FitOptions,
    rng: &mut ChaCha8Rng,
) -> Result<EventFit, ProfileFitError> {
    if !options.trim_frames {
        return fit_kept(model, contours, length_um, bending_modulus_Jm, options, rng);
    }
    let (kept, mut trimming) = trim_by_head(contours);
    let first = optimum(model, &kept, length_um, bending_modulus_Jm, options)?;
    let bad = residual_outliers(&first.frame_rms_um);
    let min_frames = options.min_frames.max(2);
    if bad.is_empty() || first.prepared.len() - bad.len() < min_frames {
        let first = finish(
            model,
            &kept,
            first,
            length_um,
            bending_modulus_Jm,
            options,
            rng,
        )?;
        trimming.partial = first.trimming.partial;
        return Ok(EventFit { trimming, ..first });
    }
    // The first fit is refitted without these frames, so its bootstrap and library refits
    // would be thrown away: only its random draws are made, so that the refit's bootstrap
    // draws what it always drew. (One difference from running them: a first fit whose
    // bootstrap or coarse refit would have failed no longer fails the event. Neither fails
    // from a finite optimum: the simplex starts at a finite cost and keeps only finite
    // improvements.)
    bootstrap_weights(first.prepared.len(), options, rng, &kept.event)?;
    let drop: Vec<u32> = bad.iter().map(|&k| first.frame_fits[k].frame).collect();
    let fewer = EventContours {
        event: kept.event.clone(),
        frames: kept
            .frames
            .iter()
            .filter(|f| !drop.contains(&f.frame))
            .cloned()
            .collect(),
    };
    let second = fit_kept(model, &fewer, length_um, bending_modulus_Jm, options, rng)?;
    trimming.residual_outliers = drop;
    trimming.partial = second.trimming.partial.clone();
    Ok(EventFit { trimming, ..second })
}

/// The fit of the given frames, all of them (module doc, after the trimming).
#[allow(non_snake_case)]
fn fit_kept(
    model: &ProfileModel,
    contours: &EventContours,
    length_um: f64,
    bending_modulus_Jm: f64,
    options: &FitOptions,
    rng: &mut ChaCha8Rng,
) -> Result<EventFit, ProfileFitError> {
    let at = optimum(model, contours, length_um, bending_modulus_Jm, options)?;
    finish(
        model,
        contours,
        at,
        length_um,
        bending_modulus_Jm,
        options,
        rng,
    )
}

/// A fit up to its full-data optimum: what decides whether frames are refitted.
struct Optimum {
    prepared: Vec<PreparedFrame>,
    frame_fits: Vec<FrameFit>,
    mirrored: bool,
    n_outliers: usize,
    partial: Vec<u32>,
    offset: [f64; 2],
    x: [f64; 3],
    alignment: Alignment,
    overlays: Vec<FrameOverlay>,
    residual: f64,
    frame_rms_um: Vec<f64>,
}

/// Per-frame fits, the global fit and its overlays (no random draws).
#[allow(non_snake_case)]
fn optimum(
    model: &ProfileModel,
    contours: &EventContours,
    length_um: f64,
    bending_modulus_Jm: f64,
    options: &FitOptions,
) -> Result<Optimum, ProfileFitError> {
    validate(contours, length_um, bending_modulus_Jm, options)?;
    let ev = contours.event.as_str();
    let gc = critical_gamma()?;
    let prep = Preparer {
        event: ev,
        length_um,
        options,
        offset: centroid(contours),
    };
    let offset = prep.offset;
    let masks: Vec<Vec<bool>> = contours
        .frames
        .iter()
        .map(|f| spike_mask(&f.points_um, options.outlier_sigmas, length_um))
        .collect();
    let spikes: usize = masks
        .iter()
        .map(|m| m.iter().filter(|k| !**k).count())
        .sum();
    let mut prepared: Vec<PreparedFrame> = contours
        .frames
        .iter()
        .zip(&masks)
        .map(|(f, m)| prep.prepare(f, m))
        .collect::<Result<_, _>>()?;
    let partial: Vec<u32> = prepared
        .iter()
        .filter(|p| p.partial)
        .map(|p| p.frame)
        .collect();
    // The tail may leave the frame now and then; most frames must show the whole filament, or
    // L is wrong for these contours.
    if 2 * partial.len() > prepared.len() {
        let p = prepared.iter().find(|p| p.partial).unwrap_or(&prepared[0]);
        return Err(ProfileFitError::LengthMismatch {
            event: ev.to_string(),
            frame: p.frame,
            contour_um: p.contour_um,
            length_um,
            tolerance_percent: 100.0 * options.length_tolerance,
        });
    }
    let stage = fit_frames(model, contours, &prep, &masks, &mut prepared, gc)?;
    let (mirrored, n_outliers) = (stage.mirrored, spikes + stage.n_outliers);
    // Report the per-frame placements in measured coordinates (they were fitted centred).
    let mut frame_fits = stage.fits;
    for f in &mut frame_fits {
        f.alignment.translation_um[0] += offset[0];
        f.alignment.translation_um[1] += offset[1];
    }

    // Global fit from the per-frame averages.
    let starts: Vec<(f64, f64, f64)> = frame_fits
        .iter()
        .map(|f| (f.gamma.ln(), f.time_fraction, f.time_s))
        .collect();
    let x0 = start_from_frames(&starts);
    let problem = GlobalProblem {
        model,
        frames: &prepared,
        length_um,
        mirrored,
    };
    let ones = vec![1.0; prepared.len()];
    let (x, _) = problem.minimise(&x0, &ones, options.global_iters, ev)?;
    if x[2] >= 1.0 {
        return Err(ProfileFitError::BeyondLibrary {
            event: ev.to_string(),
            contact_fraction: x[2],
        });
    }
    let alignment = problem.alignment(&x, &ones)?;
    let (overlays, residual, frame_rms_um) =
        overlays(model, contours, &prepared, &x, &alignment, &prep)?;
    Ok(Optimum {
        prepared,
        frame_fits,
        mirrored,
        n_outliers,
        partial,
        offset,
        x,
        alignment,
        overlays,
        residual,
        frame_rms_um,
    })
}

/// The bootstrap and library-error refits around the optimum, and the physical parameters.
#[allow(non_snake_case)]
fn finish(
    model: &ProfileModel,
    contours: &EventContours,
    at: Optimum,
    length_um: f64,
    bending_modulus_Jm: f64,
    options: &FitOptions,
    rng: &mut ChaCha8Rng,
) -> Result<EventFit, ProfileFitError> {
    let ev = contours.event.as_str();
    let gc = critical_gamma()?;
    let x = at.x;
    let problem = GlobalProblem {
        model,
        frames: &at.prepared,
        length_um,
        mirrored: at.mirrored,
    };
    let reps = bootstrap(&problem, &x, options, rng, ev)?;

    let n = at.prepared.len();
    let ln_gamma = x[0];
    let gamma = ln_gamma.exp();
    let tau90 = x[1].exp();
    let t0 = tau90 / model.time_to_90(ln_gamma);
    let ln_t0 = |r: &[f64; 3]| r[1] - model.time_to_90(r[0]).ln();
    let lg_reps: Vec<f64> = reps.iter().map(|r| r[0]).collect();
    let lt_reps: Vec<f64> = reps.iter().map(ln_t0).collect();
    let (boot_g, boot_t) = (sd(&lg_reps), sd(&lt_reps));
    let (lib_g, lib_t) = library_errors(model, &problem, &x, options, ev)?;
    let sd_g = boot_g.hypot(lib_g);
    let sd_t = boot_t.hypot(lib_t);
    let z = options.interval_z;
    let (lo, hi) = model.ln_gamma_range();
    let edge_tol = 1e-3 * (hi - lo);
    let lc = length_um * (gc / gamma).cbrt();
    let gamma_interval = log_interval(gamma, sd_g, z);
    let f = active_force_from_gamma(gamma, length_um, bending_modulus_Jm);
    let eta = friction_from_time_scale(t0, length_um, bending_modulus_Jm);
    let mut alignment_out = at.alignment;
    alignment_out.translation_um = [
        at.alignment.translation_um[0] + at.offset[0],
        at.alignment.translation_um[1] + at.offset[1],
    ];
    alignment_out.residual = at.residual;
    Ok(EventFit {
        event: ev.to_string(),
        length_um,
        bending_modulus_Jm,
        n_frames: n,
        n_points: at.prepared.iter().map(|p| p.points.len()).sum(),
        n_outliers: at.n_outliers,
        gamma,
        gamma_interval,
        critical_length_um: lc,
        critical_length_interval: Interval {
            lo: length_um * (gc / gamma_interval.hi).cbrt(),
            hi: length_um * (gc / gamma_interval.lo).cbrt(),
        },
        t0_s: t0,
        t0_interval: log_interval(t0, sd_t, z),
        active_force_nN_per_um: f,
        active_force_interval: log_interval(f, sd_g, z),
        friction_nNs_per_um2: eta,
        friction_interval: log_interval(eta, sd_t, z),
        time_to_90_s: (1.0 - x[2]) * tau90,
        contact_sim_time: x[2] * model.time_to_90(ln_gamma),
        ln_gamma_bootstrap_sd: boot_g,
        ln_t0_bootstrap_sd: boot_t,
        ln_gamma_library_error: lib_g,
        ln_t0_library_error: lib_t,
        alignment: alignment_out,
        residual_um2: at.residual,
        rms_distance_um: (at.residual / n as f64).sqrt(),
        bootstrap_replicates: reps.len(),
        at_library_edge: ln_gamma <= lo + edge_tol || ln_gamma >= hi - edge_tol,
        frames: at.frame_fits,
        overlays: at.overlays,
        frame_rms_um: at.frame_rms_um,
        trimming: Trimming {
            partial: at.partial,
            ..Trimming::default()
        },
    })
}

/// Fits many events in parallel. Event k's bootstrap uses `ChaCha8Rng::seed_from_u64(seed)`
/// on stream k, so results do not depend on the thread count; results are in input order.
#[allow(non_snake_case)]
pub fn fit_events(
    model: &ProfileModel,
    events: &[EventInput],
    bending_modulus_Jm: f64,
    options: &FitOptions,
    seed: u64,
) -> Vec<Result<EventFit, ProfileFitError>> {
    events
        .par_iter()
        .enumerate()
        .map(|(k, e)| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(k as u64);
            fit_event(
                model,
                &e.contours,
                e.length_um,
                bending_modulus_Jm,
                options,
                &mut rng,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::units::{activity_gamma, time_scale_s};

    /// f = ΓB/L³ and η = t₀B/L⁴ invert `theory::units::{activity_gamma, time_scale_s}` (an
    /// independent implementation of the same unit conversions); hand value: Γ = 100,
    /// L = 100 µm, B = 1e-16 J·m → f = 100·1e-16/1e-12 N/m = 1e-2 N/m = 10 nN/µm.
    #[test]
    fn force_and_friction_units() {
        assert!((active_force_from_gamma(100.0, 100.0, 1e-16) - 10.0).abs() < 1e-12);
        let (l, b) = (173.0, 1.3e-16);
        let f = active_force_from_gamma(250.0, l, b);
        assert!((activity_gamma(l, b, f).unwrap() - 250.0).abs() < 1e-9);
        let eta = friction_from_time_scale(42.0, l, b);
        assert!((time_scale_s(l, b, eta).unwrap() - 42.0).abs() < 1e-10);
    }
}
