//! Scene `contours`: the buckling contours of figure 4 (Kurjahn et al., "Profile analysis",
//! Methods "Image analysis of buckling events" and "Numerics and fitting").
//!
//! Effect `kirchhoff_buckling`: a buckled collision whose filament stays clear of the walls is
//! simulated with the Kirchhoff method of lines at that observation's own activity
//! Γ = L³f/B = Γc·(L/T)³ (T: the threshold it was judged by, see `collisions`) and time scale
//! t₀ = L⁴η/B = Γ·L/v₀ (η = f/v₀, and B cancels). Effect `imaging`: frames from first contact
//! until the head angle nears 90°, random placement, points every ~2 µm, localisation noise
//! (`profile_fit::synth`). Only a documented fraction of buckled events is tracked: in the
//! paper most buckling events soon touch the channel walls and are not profiled. Events whose Γ
//! lies outside the profile library's range (just above Γc: too slow to reach 90° in the field
//! of view; beyond L/Lc = 9) are not tracked either.
//! Each event's filament also gets its own bending modulus B_i (the species' lognormal), so the
//! truth holds f_i = Γ·B_i/L³ and η_i = t₀·B_i/L⁴ beside what a fit with the species median B
//! can recover.

use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::collisions::EventDraw;
use super::sampling::{scene_rng, standard_normal};
use super::spec::{ContourScene, SpeciesSpec};
use crate::dataset::schema::ContourRow;
use crate::profile_fit::synth::{
    ContourTruth, EventTruthSpec, ImagingSpec, SynthOptions, synthetic_contours,
};
use crate::theory::kirchhoff::stability::growth_rate;

pub const SCENE: &str = "contours";

/// The truth of one tracked event, as written to `<species>/contours_truth.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContourEventTruth {
    pub contour: ContourTruth,
    pub velocity_um_s: f64,
    pub bending_modulus_Jm: f64,
    pub active_force_nN_per_um: f64,
    pub friction_nNs_per_um2: f64,
}

/// contours.csv text and the per-event truth (JSON) for one species; `None` when no event
/// qualifies.
pub fn contours_csv(
    seed: u64,
    scene: &ContourScene,
    species: &SpeciesSpec,
    events: &[EventDraw],
    critical_gamma: f64,
) -> Result<Option<(String, String)>, String> {
    let mut rng = scene_rng(seed, SCENE, &species.id);
    let gamma_max = critical_gamma * scene.kirchhoff_buckling.max_length_ratio.powi(3);
    let gamma_min = critical_gamma * scene.kirchhoff_buckling.min_gamma_over_critical;
    let mut csv = String::from("event,frame,time_s,point,x_um,y_um\n");
    let mut truths = Vec::new();
    let options = SynthOptions::default();
    for e in events.iter().filter(|e| e.buckled) {
        // One draw per buckled event whatever happens after, so the choice of one event does
        // not shift the random stream of the next.
        let tracked = rng.random::<f64>() < scene.tracked_fraction;
        let b_i = species.bending_modulus.median_Jm
            * (species.bending_modulus.log_sd * standard_normal(&mut rng)).exp();
        let gamma = critical_gamma * (e.length_um / e.threshold_um.max(1e-9)).powi(3);
        if !tracked || e.threshold_um <= 0.0 || !(gamma_min..=gamma_max).contains(&gamma) {
            continue;
        }
        let t0_s = gamma * e.length_um / e.v0_um_s;
        let frame_interval_s = frame_interval(gamma, t0_s, scene)?;
        let imaging = ImagingSpec {
            frame_interval_s,
            localisation_noise_um: scene.imaging.localisation_noise_um,
            point_spacing_um: scene.imaging.point_spacing_um,
        };
        let spec = EventTruthSpec {
            event: e.event.clone(),
            length_um: e.length_um,
            gamma,
            t0_s,
        };
        let (rows, truth) = synthetic_contours(&spec, &imaging, &options, &mut rng)
            .map_err(|err| err.to_string())?;
        write_rows(&mut csv, &rows);
        let l3 = e.length_um.powi(3);
        // B in J·m = 1e21 nN·µm²: f = Γ B/L³ in nN/µm, η = t₀ B/L⁴ in nN·s/µm².
        let b_nn_um2 = b_i * 1e21;
        truths.push(ContourEventTruth {
            contour: truth,
            velocity_um_s: e.v0_um_s,
            bending_modulus_Jm: b_i,
            active_force_nN_per_um: gamma * b_nn_um2 / l3,
            friction_nNs_per_um2: t0_s * b_nn_um2 / (l3 * e.length_um),
        });
    }
    if truths.is_empty() {
        return Ok(None);
    }
    let mut json = serde_json::to_string_pretty(&truths).map_err(|e| e.to_string())?;
    json.push('\n');
    Ok(Some((csv, json)))
}

/// The coarsest of the experiment's frame intervals that still gives at least
/// `min_frames` frames before 90°, estimated from the linear growth rate (ln(90°/3°) e-folds).
fn frame_interval(gamma: f64, t0_s: f64, scene: &ContourScene) -> Result<f64, String> {
    let lambda = growth_rate(32, gamma).map_err(|e| e.to_string())?;
    let t90_s = (30f64).ln() / lambda.max(1e-12) * t0_s;
    let mut choice = scene
        .imaging
        .frame_intervals_s
        .first()
        .copied()
        .unwrap_or(1.0);
    for &dt in &scene.imaging.frame_intervals_s {
        if t90_s / dt >= scene.imaging.min_frames as f64 {
            choice = dt;
        }
    }
    Ok(choice)
}

fn write_rows(csv: &mut String, rows: &[ContourRow]) {
    use std::fmt::Write as _;
    for r in rows {
        let _ = writeln!(
            csv,
            "{},{},{:.3},{},{:.3},{:.3}",
            r.event, r.frame, r.time_s, r.point, r.x_um, r.y_um
        );
    }
}
