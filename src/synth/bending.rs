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

/// One row of bending.csv as drawn, before it is written (deflections to 4 decimals).
#[derive(Debug, Clone, PartialEq)]
pub struct BendingSample {
    pub filament: usize,
    pub measurement: usize,
    pub push: bool,
    pub speed_um_s: f64,
    pub span_um: f64,
    pub deflection_um: f64,
    pub pipette_deflection_um: f64,
}

/// bending.csv text for one species.
pub fn bending_csv(
    seed: u64,
    pipette_k_nN_per_um: f64,
    scene: &BendingScene,
    species: &SpeciesSpec,
) -> (String, BendingDraw) {
    let (samples, draw) = bending_samples(seed, pipette_k_nN_per_um, scene, species);
    let mut csv = String::from(
        "filament,measurement,direction,speed_um_s,span_um,deflection_um,pipette_deflection_um\n",
    );
    for r in &samples {
        let _ = writeln!(
            csv,
            "b{:02},m{},{},{},{},{:.4},{:.4}",
            r.filament,
            r.measurement,
            if r.push { "push" } else { "retract" },
            r.speed_um_s,
            r.span_um,
            r.deflection_um,
            r.pipette_deflection_um
        );
    }
    (csv, draw)
}

/// The rows of [`bending_csv`] as drawn (the deflections not yet rounded to the file's 4
/// decimals; [`at_4_decimals`] gives what a reader of the file gets).
pub fn bending_samples(
    seed: u64,
    pipette_k_nN_per_um: f64,
    scene: &BendingScene,
    species: &SpeciesSpec,
) -> (Vec<BendingSample>, BendingDraw) {
    let mut rng = scene_rng(seed, SCENE, &species.id);
    let beam = &scene.beam_elasticity;
    let mut samples = Vec::new();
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
            for push in [true, false] {
                for i in 0..frames {
                    let fraction = i as f64 / (frames - 1) as f64;
                    let base_um = travel_um * if push { fraction } else { 1.0 - fraction };
                    let mut deflection_um = base_um * filament_share;
                    let mut pipette_um = base_um - deflection_um;
                    if let Some(noise) = &scene.image_noise {
                        deflection_um += noise.deflection_sd_um * standard_normal(&mut rng);
                    }
                    if let Some(noise) = &scene.pipette_noise {
                        pipette_um += noise.deflection_sd_um * standard_normal(&mut rng);
                    }
                    samples.push(BendingSample {
                        filament,
                        measurement,
                        push,
                        speed_um_s,
                        span_um: beam.span_um,
                        deflection_um,
                        pipette_deflection_um: pipette_um,
                    });
                }
            }
        }
    }
    (samples, draw)
}

/// `format!("{x:.4}").parse::<f64>()`, the value a reader of bending.csv gets, without the
/// text: the replicate study draws 200 datasets, and writing and parsing them was most of
/// its time (issue 16). x·10⁴ = p + e exactly (p rounded, e by FMA); the nearest integer n to
/// it is decided from (p − n) + e unless that is within 10⁻⁶ of a half (a tie, or too close
/// to tell: then the formatter decides), and n/10⁴ is the double nearest that decimal, as
/// the parser's is (IEEE division and `str::parse` both round correctly). A negative x that
/// rounds to zero is written "-0.0000" and read as −0.0. Checked against the text round trip
/// on a million values and on every tie (`tests`).
pub fn at_4_decimals(x: f64) -> f64 {
    let by_text = || format!("{x:.4}").parse::<f64>().unwrap_or(x);
    if !x.is_finite() || x.abs() >= 1e11 {
        return by_text();
    }
    let p = x * 1e4;
    let e = x.mul_add(1e4, -p);
    let n = p.round();
    let d = (p - n) + e;
    if (d.abs() - 0.5).abs() < 1e-6 {
        return by_text();
    }
    let n = if d > 0.5 {
        n + 1.0
    } else if d < -0.5 {
        n - 1.0
    } else {
        n
    };
    let v = n / 1e4;
    if v == 0.0 && x.is_sign_negative() {
        -0.0
    } else {
        v
    }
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

    /// `at_4_decimals` is the text round trip, bit for bit: on a million values over the
    /// deflections' range and far beyond, on every exact tie k/20000 (k odd, |k| < 4·10⁵: up to ±20 µm)
    /// with its neighbours one ulp away, and on the signed zeros and tiny values.
    #[test]
    fn four_decimals_without_text_equal_the_text_round_trip() {
        use rand::{RngExt, SeedableRng};
        let by_text = |x: f64| format!("{x:.4}").parse::<f64>().unwrap();
        let check = |x: f64| {
            assert_eq!(
                at_4_decimals(x).to_bits(),
                by_text(x).to_bits(),
                "{x:e}: {} against {}",
                at_4_decimals(x),
                by_text(x)
            );
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..1_000_000 {
            let x: f64 = match rng.random_range(0..4) {
                0 => rng.random_range(-200.0..200.0),
                1 => rng.random_range(-0.01..0.01),
                2 => {
                    (rng.random_range(-30.0..12.0f64)).exp2()
                        * if rng.random() { 1.0 } else { -1.0 }
                }
                _ => rng.random_range(-1e12..1e12),
            };
            check(x);
        }
        for k in (-400_001i64..400_000).step_by(2) {
            let tie = k as f64 / 20_000.0;
            for x in [tie, tie.next_up(), tie.next_down()] {
                check(x);
            }
        }
        for x in [
            0.0, -0.0, 1e-300, -1e-300, 4.9999e-5, -4.9999e-5, 5e-5, -5e-5,
        ] {
            check(x);
        }
    }
}
