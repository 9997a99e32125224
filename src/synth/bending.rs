//! Scene `bending`: three-point bending of filaments across a pillar gap with the pipette
//! force sensor (Kurjahn et al., Methods "Bending measurements", Fig. 2 and Fig. S1).
//!
//! Effect `beam_elasticity`: a beam of modulus B loaded at the centre of a span Δx has the
//! stiffness `K_f = 48 B / Δx³` (the paper's `B = Δx³/48 · dP/dd`). The pipette (spring k) and
//! the filament are springs in series driven by the pipette base at constant speed: with base
//! travel X, the filament deflects `d = X k/(k + K_f)` and the pipette `δ = X K_f/(k + K_f)`,
//! so that `k δ = K_f d` (force balance). Each test is a push ramp (X from 0 up) followed by a
//! retract ramp (back to 0) at one of the actuation speeds; the paper found no speed
//! dependence and no hysteresis, so both ramps share one slope.
//! Effects `pipette_noise` and `image_noise`: Gaussian noise on δ and on d.
//! Each filament has its own B, lognormal across the species.

use std::fmt::Write as _;

use rand::RngExt;

use super::sampling::{scene_rng, standard_normal};
use super::spec::{BendingScene, SpeciesSpec};

pub const SCENE: &str = "bending";

/// What was drawn, for the truth record.
#[derive(Debug, Clone)]
pub struct BendingDraw {
    pub bending_moduli_Jm: Vec<f64>,
    pub n_measurements: usize,
}

/// Filament stiffness in nN/µm of a centre-loaded beam: 48 B/Δx³, B in J·m, Δx in µm
/// (1 N/m = 10³ nN/µm).
pub fn beam_stiffness_nN_per_um(bending_modulus_Jm: f64, span_um: f64) -> f64 {
    48.0 * bending_modulus_Jm / (span_um * 1e-6).powi(3) * 1e3
}

/// bending.csv text for one species.
pub fn bending_csv(
    seed: u64,
    pipette_k_nN_per_um: f64,
    scene: &BendingScene,
    species: &SpeciesSpec,
) -> (String, BendingDraw) {
    let mut rng = scene_rng(seed, SCENE, &species.id);
    let beam = &scene.beam_elasticity;
    let mut csv = String::from(
        "filament,measurement,direction,speed_um_s,span_um,deflection_um,pipette_deflection_um\n",
    );
    let mut draw = BendingDraw {
        bending_moduli_Jm: Vec::new(),
        n_measurements: 0,
    };
    for filament in 1..=species.bending.filaments {
        let b = &species.bending_modulus;
        let modulus_Jm = b.median_Jm * (b.log_sd * standard_normal(&mut rng)).exp();
        draw.bending_moduli_Jm.push(modulus_Jm);
        let stiffness = beam_stiffness_nN_per_um(modulus_Jm, beam.span_um);
        let filament_share = pipette_k_nN_per_um / (pipette_k_nN_per_um + stiffness);
        let [lo, hi] = species.bending.tests;
        let tests = rng.random_range(lo..=hi);
        for measurement in 1..=tests {
            draw.n_measurements += 1;
            let speed_um_s = beam.speeds_um_s[rng.random_range(0..beam.speeds_um_s.len())];
            let [x_lo, x_hi] = beam.base_travel_um;
            let travel_um = x_lo + (x_hi - x_lo) * rng.random::<f64>();
            // At least three frames per ramp, so a slope always has a residual.
            let frames =
                ((travel_um / speed_um_s * beam.sample_rate_hz).floor() as usize + 1).max(3);
            for direction in ["push", "retract"] {
                for i in 0..frames {
                    let fraction = i as f64 / (frames - 1) as f64;
                    let base_um = travel_um
                        * if direction == "push" {
                            fraction
                        } else {
                            1.0 - fraction
                        };
                    let mut deflection_um = base_um * filament_share;
                    let mut pipette_um = base_um - deflection_um;
                    if let Some(noise) = &scene.image_noise {
                        deflection_um += noise.deflection_sd_um * standard_normal(&mut rng);
                    }
                    if let Some(noise) = &scene.pipette_noise {
                        pipette_um += noise.deflection_sd_um * standard_normal(&mut rng);
                    }
                    let _ = writeln!(
                        csv,
                        "b{filament:02},m{measurement},{direction},{speed_um_s},{},{deflection_um:.4},{pipette_um:.4}",
                        beam.span_um
                    );
                }
            }
        }
    }
    (csv, draw)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed form: B = 1.4e-16 J·m over Δx = 80 µm gives 48·1.4e-16/(8e-5)³ N/m
    /// = 0.013125 N/m = 13.125 nN/µm.
    #[test]
    fn beam_stiffness_closed_form() {
        let k = beam_stiffness_nN_per_um(1.4e-16, 80.0);
        assert!((k - 13.125).abs() < 1e-9, "{k}");
    }
}
