//! Scene `collisions`: filaments gliding into V-shaped traps buckle or not (Kurjahn et al.,
//! "Buckling measurements", Fig. 3, Methods "Logistic regression").
//!
//! Effect `threshold`: filament i has its own critical length
//! `Lc_i = Lc + ΔLc·logit(Φ(Z_i))`, Z_i ~ N(0,1), i.e. logistic across the population with
//! median Lc and scale ΔLc — exactly the distribution the paper's logistic regression
//! `p(L) = sig((L − Lc)/ΔLc)` estimates. It buckles when its length exceeds it; with its own
//! bending modulus B_i that is the theory's `L > (Γc B_i/f_i)^(1/3)` for
//! `f_i = Γc B_i / Lc_i³` (the truth module reports f and η = f/v0 from this).
//! Effect `observation_scatter`: "previous buckling behavior is not readily repeated", so the
//! threshold of observation j is `T_ij = Lc + ΔLc·logit(Φ(ρ Z_i + √(1−ρ²) Z_ij))`, a Gaussian
//! copula: marginally still exactly logistic (Lc, ΔLc), correlated ρ within a filament.
//! Without the effect ρ = 1 and every observation of a filament has the same outcome.
//! Effect `velocity`: each filament glides at its own v0 (uniform in the species range),
//! measured per event with relative Gaussian scatter.
//! Lengths of colliding filaments are broad (truncated lognormal) so both outcomes are sampled.

use std::fmt::Write as _;

use rand::RngExt;

use super::sampling::{logit_of_normal, scene_rng, standard_normal, truncated_lognormal};
use super::spec::{CollisionScene, SpeciesSpec};

pub const SCENE: &str = "collisions";

#[derive(Debug, Clone)]
pub struct CollisionDraw {
    pub n_events: usize,
    pub n_filaments: usize,
    pub n_buckled: usize,
    /// Every event as drawn, for scenes that build on a collision (contours).
    pub events: Vec<EventDraw>,
}

/// One drawn collision: what buckling.csv records plus the hidden threshold it was judged by.
#[derive(Debug, Clone, PartialEq)]
pub struct EventDraw {
    pub event: String,
    pub length_um: f64,
    /// The filament's true free gliding speed (the CSV holds a noisy measurement of it).
    pub v0_um_s: f64,
    pub buckled: bool,
    /// T_ij: this observation buckles iff L > T_ij; for it, Γ = Γc·(L/T_ij)³.
    pub threshold_um: f64,
}

/// buckling.csv text for one species, or None if the length window cannot be sampled.
pub fn buckling_csv(
    seed: u64,
    scene: &CollisionScene,
    species: &SpeciesSpec,
) -> Option<(String, CollisionDraw)> {
    let mut rng = scene_rng(seed, SCENE, &species.id);
    let truth = &species.collisions;
    let rho = scene
        .observation_scatter
        .as_ref()
        .map_or(1.0, |s| s.copula_rho);
    let independent = (1.0 - rho * rho).max(0.0).sqrt();
    let mut csv = String::from("event,filament,length_um,velocity_um_s,buckled,obstacle\n");
    let mut draw = CollisionDraw {
        n_events: 0,
        n_filaments: 0,
        n_buckled: 0,
        events: Vec::new(),
    };
    while draw.n_events < truth.events {
        draw.n_filaments += 1;
        let filament = draw.n_filaments;
        let mut observations = 1;
        while observations < truth.max_observations
            && rng.random::<f64>() < truth.repeat_probability
        {
            observations += 1;
        }
        let observations = observations.min(truth.events - draw.n_events);
        let l = &truth.length_um;
        let length_um = truncated_lognormal(&mut rng, l.median, l.log_sd, l.min_um, l.max_um)?;
        let [v_lo, v_hi] = truth.velocity_um_s;
        let v0_um_s = v_lo + (v_hi - v_lo) * rng.random::<f64>();
        let z_filament = standard_normal(&mut rng);
        for _ in 0..observations {
            draw.n_events += 1;
            let z = rho * z_filament + independent * standard_normal(&mut rng);
            let threshold_um =
                truth.critical_length_um + truth.critical_length_width_um * logit_of_normal(z);
            let buckled = length_um > threshold_um;
            draw.n_buckled += buckled as usize;
            // Resampled until positive: a measured speed of a gliding filament is > 0.
            let velocity_um_s = loop {
                let v =
                    v0_um_s * (1.0 + scene.velocity.measurement_sd_rel * standard_normal(&mut rng));
                if v > 0.0 {
                    break v;
                }
            };
            let obstacle = &scene.obstacles[rng.random_range(0..scene.obstacles.len())];
            let event = format!("c{:04}", draw.n_events);
            let _ = writeln!(
                csv,
                "{event},f{filament:03},{length_um:.1},{velocity_um_s:.3},{},{obstacle}",
                buckled as u8
            );
            draw.events.push(EventDraw {
                event,
                // as written (one decimal), so contours and buckling.csv agree on L
                length_um: (length_um * 10.0).round() / 10.0,
                v0_um_s,
                buckled,
                threshold_um,
            });
        }
    }
    Some((csv, draw))
}
