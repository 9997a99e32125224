//! Scene `calibration`: the pipette constant from an evaporating droplet (Kurjahn et al.,
//! Methods "Bending measurements"; procedure of Backholm & Bäumchen, Nat. Protoc. 2019).
//!
//! Effects: `droplet_evaporation` (the weight hanging at the nozzle falls as the droplet
//! evaporates; the pipette deflects by weight / k) and, if named, `pipette_noise` (imaging
//! noise on the deflection). Each droplet is one independent calibration whose constant
//! scatters by `calibration_sd_nN_per_um` around the truth: that scatter is the paper's
//! "± 0.3 nN/µm", the standard deviation over subsequent calibrations.

use std::fmt::Write as _;

use rand::RngExt;

use super::sampling::{scene_rng, standard_normal};
use super::spec::{CalibrationScene, PipetteTruth};

pub const SCENE: &str = "calibration";

/// calibration.csv text.
pub fn calibration_csv(seed: u64, pipette: &PipetteTruth, scene: &CalibrationScene) -> String {
    let mut rng = scene_rng(seed, SCENE, "");
    let evaporation = &scene.droplet_evaporation;
    let mut csv = String::from("droplet,time_s,weight_nN,deflection_um\n");
    for droplet in 1..=evaporation.droplets {
        let k_nN_per_um = pipette.spring_constant_nN_per_um
            + pipette.calibration_sd_nN_per_um * standard_normal(&mut rng);
        let [w_lo, w_hi] = evaporation.initial_weight_nN;
        let [t_lo, t_hi] = evaporation.lifetime_s;
        let initial_weight_nN = w_lo + (w_hi - w_lo) * rng.random::<f64>();
        let lifetime_s = t_lo + (t_hi - t_lo) * rng.random::<f64>();
        let recorded_s = evaporation.recorded_fraction * lifetime_s;
        for i in 0..evaporation.samples {
            let time_s = recorded_s * i as f64 / (evaporation.samples - 1) as f64;
            // Diffusion-limited evaporation: dm/dt ∝ r ∝ m^(1/3), so m^(2/3) falls linearly
            // and m(t) = m0 (1 − t/τ)^(3/2) (Maxwell's law, d² law for the radius).
            let weight_nN = initial_weight_nN * (1.0 - time_s / lifetime_s).powf(1.5);
            let mut deflection_um = weight_nN / k_nN_per_um;
            if let Some(noise) = &scene.pipette_noise {
                deflection_um += noise.deflection_sd_um * standard_normal(&mut rng);
            }
            // Writing to a String cannot fail.
            let _ = writeln!(
                csv,
                "d{droplet},{time_s:.2},{weight_nN:.3},{deflection_um:.4}"
            );
        }
    }
    csv
}

#[cfg(test)]
mod tests {
    use super::super::spec::DropletEvaporation;
    use super::*;

    /// Without noise and calibration scatter, every sample obeys Hooke's law exactly:
    /// weight / deflection = k (to the printed precision).
    #[test]
    fn noiseless_calibration_gives_hookes_law() {
        let pipette = PipetteTruth {
            spring_constant_nN_per_um: 9.5,
            calibration_sd_nN_per_um: 0.0,
        };
        let scene = CalibrationScene {
            droplet_evaporation: DropletEvaporation {
                droplets: 2,
                initial_weight_nN: [500.0, 900.0],
                lifetime_s: [100.0, 200.0],
                recorded_fraction: 0.8,
                samples: 10,
            },
            pipette_noise: None,
        };
        let csv = calibration_csv(1, &pipette, &scene);
        assert_eq!(csv.lines().count(), 21);
        for line in csv.lines().skip(1) {
            let f: Vec<f64> = line
                .split(',')
                .skip(1)
                .map(|x| x.parse().unwrap())
                .collect();
            assert!(
                (f[1] / f[2] - 9.5).abs() < 1e-3 * 9.5 / f[2].min(1.0),
                "{line}"
            );
        }
    }
}
