//! Thermal noise: the Brownian term of the overdamped Langevin equation. In an Euler–Maruyama
//! step of length dt each bead receives an independent Gaussian displacement with variance
//! `2 kT dt/γ` per direction (fluctuation–dissipation; Kloeden & Platen, Numerical Solution of
//! Stochastic Differential Equations, 1992, §10.2). The standard normals come from a
//! ChaCha8 stream seeded by the scene, so a run is reproducible bit for bit; the stream exists
//! only when the scene names `thermal_noise`.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

#[derive(Debug, Clone)]
pub struct ThermalNoise {
    kt: f64,
    rng: ChaCha8Rng,
    /// Two standard normals per bead for the current step.
    normals: Vec<f64>,
}

impl ThermalNoise {
    pub fn new(kt: f64, seed: u64, beads: usize) -> Self {
        Self {
            kt,
            rng: ChaCha8Rng::seed_from_u64(seed),
            normals: vec![0.0; 2 * beads],
        }
    }

    pub fn kt(&self) -> f64 {
        self.kt
    }

    /// Draws this step's standard normals (bead-major, x then y) and returns them.
    pub fn draw(&mut self) -> &[f64] {
        for z in self.normals.iter_mut() {
            *z = self.rng.sample(StandardNormal);
        }
        &self.normals
    }
}
