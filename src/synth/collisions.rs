//! Scene `collisions`: filaments gliding into V-shaped traps buckle or not (Kurjahn et al.,
//! "Buckling measurements", Fig. 3, Methods "Logistic regression").
//!
//! The generator does not assume the analysis' answer: it draws each filament's physics and
//! lets the theory decide. Filament i has its own bending modulus B_i (lognormal), tangential
//! friction η_i (lognormal) and free gliding speed v0_i (uniform in the species range); its
//! propulsion is f = η v0 (the paper's co-linear friction, "Buckling measurements"), and an
//! observation buckles when L exceeds the theory's critical length `(Γc B_i/f)^(1/3)`
//! (Kurjahn et al., Eq. Lc). The threshold thus depends on v0 exactly as the paper's
//! two-regressor model `Lc(v0) = (η v0/(Γc B))^(-1/3)` says, and its population distribution
//! is whatever B, η and v0 make of it — not the logistic the regression fits.
//! Effect `threshold`: the rule above. Effect `observation_scatter`: "previous buckling
//! behavior is not readily repeated", so the friction of observation j is
//! `η_ij = η_med·exp(σ_η (ρ Z_i + √(1−ρ²) Z_ij))`, a Gaussian copula: marginally the species'
//! lognormal, correlated ρ within a filament. Without the effect ρ = 1 and every observation of
//! a filament has the same outcome. Effect `velocity`: the speed is measured per event with
//! relative Gaussian scatter.
//! Lengths of colliding filaments are broad (truncated lognormal) so both outcomes are sampled.

use std::fmt::Write as _;

use rand::RngExt;

use super::sampling::{scene_rng, standard_normal, truncated_lognormal};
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
    /// The filament's bending modulus B_i.
    pub bending_modulus_Jm: f64,
    /// This observation's tangential friction η_ij and force f_ij = η_ij v0_i.
    pub friction_nNs_per_um2: f64,
    pub active_force_nN_per_um: f64,
}

/// The theory's critical length `(Γc B/f)^(1/3)` in µm, B in J·m, f in nN/µm
/// (1 J·m = 10²¹ nN·µm²).
pub fn critical_length_um(
    critical_gamma: f64,
    bending_modulus_Jm: f64,
    force_nN_per_um: f64,
) -> f64 {
    (critical_gamma * bending_modulus_Jm * 1e21 / force_nN_per_um).cbrt()
}

/// buckling.csv text for one species, or None if the length window cannot be sampled.
pub fn buckling_csv(
    seed: u64,
    scene: &CollisionScene,
    species: &SpeciesSpec,
    critical_gamma: f64,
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
        let b = &species.bending_modulus;
        let bending_modulus_Jm = b.median_Jm * (b.log_sd * standard_normal(&mut rng)).exp();
        let z_filament = standard_normal(&mut rng);
        for _ in 0..observations {
            draw.n_events += 1;
            let z = rho * z_filament + independent * standard_normal(&mut rng);
            let eta = &species.friction;
            let friction_nNs_per_um2 = eta.median_nNs_per_um2 * (eta.log_sd * z).exp();
            let active_force_nN_per_um = friction_nNs_per_um2 * v0_um_s;
            let threshold_um =
                critical_length_um(critical_gamma, bending_modulus_Jm, active_force_nN_per_um);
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
                bending_modulus_Jm,
                friction_nNs_per_um2,
                active_force_nN_per_um,
            });
        }
    }
    Some((csv, draw))
}
