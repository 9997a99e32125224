//! Accuracy costs time: the error of the front–mid–end angle trajectory of one collision
//! against a converged reference, versus the wall time it costs, for both integrators — the
//! explicit one over its time step (`dt = margin × bound`), the implicit one over its
//! tolerance (design notes, "Numerics discipline").
//!
//! The scene is figure S6's long chain (L = 1.6 L_c) scaled to `L_c = 8σ`, where the explicit
//! runs are affordable (≈ 3.5·10⁵ steps per `L_c/v₀` at the stability bound), for three transits
//! `L_c/v₀` — the collision, the buckle and the return to ≈ 176° are over by then, so a fourth
//! transit only added explicit steps to a flat tail. Explicit margins 1, 0.7 and 0.5 (the
//! default) span the first-order error ∝ dt at a third of the cost of going down to 0.25, which
//! was the cold run's longest step (issue 16). The reference trajectory is the implicit
//! integrator at a tolerance 100× below the tightest studied one, and the explicit run at the
//! smallest dt is reported against it as the independent check (two methods, one answer).
//! The error of a row is `max_t |angle(t) − angle_ref(t)|` over all samples, in degrees.
//!
//! Wall times are measurements, not results: they are kept in each row's `timing` field, apart
//! from the numbers, so that a record without them is reproducible bit for bit.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::observables::TimeSeries;
use super::runs::{CollisionModel, Timing};
use super::scene::{DEFAULT_TOLERANCE, IntegratorKind, ObservableSpec};
use super::{SimulateError, run_scene};

/// One setting of one integrator.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AccuracyRow {
    pub integrator: IntegratorKind,
    /// Explicit: the stability margin (`dt = margin × bound`). Implicit: the tolerance (σ).
    pub setting: f64,
    pub is_default: bool,
    pub steps: u64,
    /// Mean time step.
    pub dt: f64,
    /// `max_t |angle − angle_ref|`, degrees.
    pub max_angle_error_deg: f64,
    /// A measurement, not a result: never serialised into the cached record (the step
    /// reports it through the run record's measurements).
    #[serde(skip)]
    pub timing: Timing,
}

/// The study for the report.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AccuracyTable {
    pub model: CollisionModel,
    pub beads: usize,
    /// The explicit integrator's stability bound for the scene.
    pub explicit_bound: f64,
    /// Tolerance of the reference run (σ).
    pub reference_tolerance: f64,
    pub reference: TimeSeries,
    pub rows: Vec<AccuracyRow>,
}

/// Settings of the study; each list should include its integrator's default.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AccuracyConfig {
    /// Analytic `L_c` of the scaled scene, σ.
    pub lc_sigma: f64,
    /// Chain length in units of `L_c` (rounded to whole bonds).
    pub length_lc: f64,
    /// Run length in `L_c/v₀`.
    pub duration_lc_transits: f64,
    pub stability_margins: Vec<f64>,
    pub tolerances: Vec<f64>,
}

impl Default for AccuracyConfig {
    fn default() -> Self {
        Self {
            lc_sigma: 8.0,
            length_lc: 1.6,
            duration_lc_transits: 3.0,
            stability_margins: vec![1.0, 0.7, 0.5],
            tolerances: vec![1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 1e-5],
        }
    }
}

/// `max_t |a(t) − b(t)|` over samples taken at the same times.
pub fn max_angle_difference(a: &TimeSeries, b: &TimeSeries) -> Result<f64, SimulateError> {
    if a.time.len() != b.time.len() {
        return Err(SimulateError::SceneValue(format!(
            "trajectories sampled differently: {} vs {} samples",
            a.time.len(),
            b.time.len()
        )));
    }
    Ok(a.value
        .iter()
        .zip(&b.value)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max))
}

/// One run of the study's scene with `model`'s integrator settings.
fn trajectory(
    model: &CollisionModel,
    beads: usize,
) -> Result<(TimeSeries, u64, f64, f64, f64), SimulateError> {
    let scene = model.scene(beads, vec![ObservableSpec::FrontMidEndAngle], 200);
    let start = Instant::now();
    let out = run_scene(&scene)?;
    let wall = start.elapsed().as_secs_f64();
    let fme = out
        .observations
        .front_mid_end_angle
        .ok_or_else(|| SimulateError::SceneValue("front_mid_end_angle was not recorded".into()))?;
    Ok((fme, out.steps, out.dt, out.dt_stability_bound, wall))
}

/// Runs the study around `base` (its physics; the integrator settings are the study's).
pub fn accuracy_table(
    base: &CollisionModel,
    config: &AccuracyConfig,
) -> Result<AccuracyTable, SimulateError> {
    let mut model = base.clone();
    model.lc_sigma = config.lc_sigma;
    model.duration_lc_transits = config.duration_lc_transits;
    let beads = (2.0 * config.length_lc * config.lc_sigma).round() as usize + 1;
    let tightest = config
        .tolerances
        .iter()
        .copied()
        .fold(DEFAULT_TOLERANCE, f64::min);
    let reference_tolerance = 0.01 * tightest;
    let reference_model = CollisionModel {
        integrator: IntegratorKind::Implicit,
        tolerance: reference_tolerance,
        ..model.clone()
    };
    let (reference, _, _, explicit_bound, _) = trajectory(&reference_model, beads)?;
    let default_margin = CollisionModel::sweep_default(base.critical_gamma).stability_margin;
    let mut rows = Vec::new();
    let settings = config
        .stability_margins
        .iter()
        .map(|&m| (IntegratorKind::Explicit, m, m == default_margin))
        .chain(
            config
                .tolerances
                .iter()
                .map(|&t| (IntegratorKind::Implicit, t, t == DEFAULT_TOLERANCE)),
        );
    for (integrator, setting, is_default) in settings {
        let m = match integrator {
            IntegratorKind::Explicit => CollisionModel {
                integrator,
                stability_margin: setting,
                ..model.clone()
            },
            IntegratorKind::Implicit => CollisionModel {
                integrator,
                tolerance: setting,
                ..model.clone()
            },
        };
        let (fme, steps, dt, _, wall) = trajectory(&m, beads)?;
        rows.push(AccuracyRow {
            integrator,
            setting,
            is_default,
            steps,
            dt,
            max_angle_error_deg: max_angle_difference(&fme, &reference)?,
            timing: Timing { wall_time_s: wall },
        });
    }
    Ok(AccuracyTable {
        model,
        beads,
        explicit_bound,
        reference_tolerance,
        reference,
        rows,
    })
}
