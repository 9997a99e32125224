//! The synthetic truth: what the analysis should recover, written to `data/truth.json` so the
//! report can show it beside each estimate.
//!
//! Closed forms where they exist (lognormal quartiles of B: median·exp(±z₀.₇₅σ); logistic
//! quantiles of Lc: Lc + ΔLc·ln(p/(1−p))). The active force `f = Γc B/Lc³` and friction
//! `η = f/v0` combine independent variables, so their population quantiles are computed by
//! Monte Carlo over the generator's own model (10⁵ draws from a dedicated sub-seed; relative
//! error of the median ≈ 0.5 %).

use serde::{Deserialize, Serialize};

use super::sampling::{
    logistic_quantile, logit_of_normal, quantile_sorted, scene_rng, standard_normal,
};
use super::spec::{SpeciesSpec, SyntheticSpec};
use rand::RngExt;

/// z with Φ(z) = 0.75 (upper quartile of the standard normal).
pub const NORMAL_Q75: f64 = 0.674_489_750_196_081_7;
const MONTE_CARLO_DRAWS: usize = 100_000;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quartiles {
    pub median: f64,
    pub q1: f64,
    pub q3: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriticalLengthTruth {
    /// Median Lc of the logistic distribution.
    pub median: f64,
    /// Scale ΔLc.
    pub width: f64,
    pub q05: f64,
    pub q25: f64,
    pub q75: f64,
    pub q95: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeciesTruth {
    pub id: String,
    /// Population quartiles of B (lognormal closed form).
    pub bending_modulus_Jm: Quartiles,
    /// Median of the B values actually drawn for the tested filaments.
    pub bending_modulus_sample_median_Jm: f64,
    pub n_bending_filaments: usize,
    pub n_bending_measurements: usize,
    pub critical_length_um: CriticalLengthTruth,
    /// Population quantiles of f = Γc B/Lc_i³ (Monte Carlo).
    pub active_force_nN_per_um: Quartiles,
    /// Γc·median(B)/Lc³: what the paper's "insert the medians" estimate targets.
    pub active_force_from_medians_nN_per_um: f64,
    /// Population quantiles of η = f/v0 (Monte Carlo).
    pub friction_nNs_per_um2: Quartiles,
    /// Within-filament correlation of the buckling threshold (1 = no observation scatter).
    pub copula_rho: f64,
    pub n_collision_events: usize,
    pub n_collision_filaments: usize,
    pub n_buckled: usize,
    /// Peak of the natural length distribution, when lengths.csv was generated.
    pub length_mode_um: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SyntheticTruth {
    pub seed: u64,
    pub critical_gamma: f64,
    pub pipette_k_nN_per_um: f64,
    pub pipette_k_sd_nN_per_um: f64,
    pub species: Vec<SpeciesTruth>,
}

/// Counts from the scenes, filled in by `synthesize`.
pub struct DrawCounts {
    pub bending_moduli_Jm: Vec<f64>,
    pub n_bending_measurements: usize,
    pub n_collision_events: usize,
    pub n_collision_filaments: usize,
    pub n_buckled: usize,
    pub lengths_written: bool,
}

/// Truth of one species, or an error message if a quantile is not finite (a critical length
/// distribution with much mass below zero makes f unbounded).
pub fn species_truth(
    spec: &SyntheticSpec,
    species: &SpeciesSpec,
    critical_gamma: f64,
    rho: f64,
    counts: DrawCounts,
) -> Result<SpeciesTruth, String> {
    let b = &species.bending_modulus;
    let c = &species.collisions;
    let bending_modulus_Jm = Quartiles {
        median: b.median_Jm,
        q1: b.median_Jm * (-NORMAL_Q75 * b.log_sd).exp(),
        q3: b.median_Jm * (NORMAL_Q75 * b.log_sd).exp(),
    };
    let lq = |p| logistic_quantile(c.critical_length_um, c.critical_length_width_um, p);
    let critical_length_um = CriticalLengthTruth {
        median: c.critical_length_um,
        width: c.critical_length_width_um,
        q05: lq(0.05),
        q25: lq(0.25),
        q75: lq(0.75),
        q95: lq(0.95),
    };
    let mut rng = scene_rng(spec.seed, "truth", &species.id);
    let mut forces = Vec::with_capacity(MONTE_CARLO_DRAWS);
    let mut frictions = Vec::with_capacity(MONTE_CARLO_DRAWS);
    for _ in 0..MONTE_CARLO_DRAWS {
        let modulus_Jm = b.median_Jm * (b.log_sd * standard_normal(&mut rng)).exp();
        let lc_um = c.critical_length_um
            + c.critical_length_width_um * logit_of_normal(standard_normal(&mut rng));
        let [v_lo, v_hi] = c.velocity_um_s;
        let v0 = v_lo + (v_hi - v_lo) * rng.random::<f64>();
        // A threshold ≤ 0 means the filament buckles at any length: unbounded force. It keeps
        // its rank as +∞, so the quantiles stay defined.
        let f = if lc_um > 0.0 {
            active_force_nN_per_um(critical_gamma, modulus_Jm, lc_um)
        } else {
            f64::INFINITY
        };
        forces.push(f);
        frictions.push(f / v0);
    }
    let sample_median = {
        let mut s = counts.bending_moduli_Jm.clone();
        s.sort_by(f64::total_cmp);
        quantile_sorted(&s, 0.5)
    };
    let truth = SpeciesTruth {
        id: species.id.clone(),
        bending_modulus_Jm,
        bending_modulus_sample_median_Jm: sample_median.ok_or("no bending filaments")?,
        n_bending_filaments: counts.bending_moduli_Jm.len(),
        n_bending_measurements: counts.n_bending_measurements,
        critical_length_um,
        active_force_nN_per_um: quartiles(forces)?,
        active_force_from_medians_nN_per_um: active_force_nN_per_um(
            critical_gamma,
            b.median_Jm,
            c.critical_length_um,
        ),
        friction_nNs_per_um2: quartiles(frictions)?,
        copula_rho: rho,
        n_collision_events: counts.n_collision_events,
        n_collision_filaments: counts.n_collision_filaments,
        n_buckled: counts.n_buckled,
        length_mode_um: counts
            .lengths_written
            .then(|| species.lengths.as_ref().map(|l| l.mode_um))
            .flatten(),
    };
    Ok(truth)
}

/// f = Γc B/Lc³ in nN/µm, B in J·m, Lc in µm (1 N/m = 10³ nN/µm): Kurjahn et al. Eq. (Lc).
pub fn active_force_nN_per_um(
    critical_gamma: f64,
    bending_modulus_Jm: f64,
    critical_length_um: f64,
) -> f64 {
    critical_gamma * bending_modulus_Jm / (critical_length_um * 1e-6).powi(3) * 1e3
}

fn quartiles(mut values: Vec<f64>) -> Result<Quartiles, String> {
    values.sort_by(f64::total_cmp);
    let q = |p| quantile_sorted(&values, p).filter(|v| v.is_finite());
    match (q(0.5), q(0.25), q(0.75)) {
        (Some(median), Some(q1), Some(q3)) => Ok(Quartiles { median, q1, q3 }),
        _ => Err(
            "a quartile of the active force is unbounded: Lc is too small for its width ΔLc".into(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Paper check: f = 30.5722 · 1.4e-16 J·m / (161 µm)³ ≈ 1.03 nN/µm, the paper's
    /// "f ∼ 1.0 ± 0.6 nN/µm" (Kurjahn et al., "Buckling theory").
    #[test]
    fn active_force_matches_the_paper() {
        let f = active_force_nN_per_um(30.5722, 1.4e-16, 161.0);
        assert!((f - 1.0265).abs() < 1e-3, "{f}");
    }
}
