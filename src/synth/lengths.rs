//! Scene `lengths`: natural length distribution of a colony (Kurjahn et al., SI Fig. S4:
//! "very broad", its peak aligned with the critical length).
//!
//! Effect `growth_distribution`: lognormal with its mode (peak) at `mode_um`, i.e.
//! median = mode·exp(σ²), truncated to [min_um, max_um]. The lognormal is an assumption (the
//! paper shows the histogram only); it is broad and right-skewed like a population of
//! filaments that grow exponentially and break at random.

use std::fmt::Write as _;

use super::sampling::{scene_rng, truncated_lognormal};
use super::spec::{LengthScene, LengthTruth};

pub const SCENE: &str = "lengths";

/// lengths.csv text, or None if the window cannot be sampled.
pub fn lengths_csv(
    seed: u64,
    _scene: &LengthScene,
    species_id: &str,
    truth: &LengthTruth,
) -> Option<String> {
    let mut rng = scene_rng(seed, SCENE, species_id);
    let median = truth.mode_um * (truth.log_sd * truth.log_sd).exp();
    let mut csv = String::from("filament,length_um\n");
    for i in 1..=truth.count {
        let length_um =
            truncated_lognormal(&mut rng, median, truth.log_sd, truth.min_um, truth.max_um)?;
        let _ = writeln!(csv, "n{i:04},{length_um:.1}");
    }
    Some(csv)
}
