//! The synthetic truth: what the analysis should recover, written to `data/truth.json` so the
//! report can show it beside each estimate.
//!
//! Closed forms where they exist (lognormal quartiles of B and η: median·exp(±z₀.₇₅σ)). The
//! active force `f = η v0` and the critical length `Lc = (Γc B/f)^(1/3)` combine independent
//! variables, so their population quantiles are computed by Monte Carlo over the generator's
//! own model (10⁵ draws from a dedicated sub-seed; relative error of the median ≈ 0.5 %). The
//! distribution of Lc is not logistic; the width the logistic regression estimates is compared
//! with the truth's inter-quartile range divided by 2 ln 3 (a logistic's IQR is 2 ln 3 · ΔLc).

use serde::{Deserialize, Serialize};

use super::collisions::critical_length_um;
use super::sampling::{quantile_sorted, scene_rng, standard_normal};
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
    /// Median of the population's critical lengths (Γc B/f)^(1/3).
    pub median: f64,
    /// (q75 − q25)/(2 ln 3): the logistic scale with the same inter-quartile range.
    pub width: f64,
    pub q05: f64,
    pub q25: f64,
    pub q75: f64,
    pub q95: f64,
    /// What the paper's one-regressor logistic regression converges to on this generator (its
    /// fit to 10⁵ collisions from a dedicated sub-seed): the critical lengths are not logistic
    /// (they follow from B, η and v0), so the estimand differs from the population's median
    /// and width by the model's misspecification, which the report shows.
    pub logistic_median: f64,
    pub logistic_width: f64,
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
    /// Population quantiles of f = η v0 (Monte Carlo).
    pub active_force_nN_per_um: Quartiles,
    /// Γc·median(B)/median(Lc)³: the population's "insert the medians" value.
    pub active_force_from_medians_nN_per_um: f64,
    /// Γc·median(B)/Lc³ with the logistic regression's estimand Lc: what the paper's
    /// "insert the medians" estimate converges to on this generator.
    pub active_force_logistic_nN_per_um: f64,
    /// Population quartiles of the tangential friction η∥ (lognormal closed form).
    pub friction_nNs_per_um2: Quartiles,
    /// What the two-regressor logistic regression's η converges to on this generator (as
    /// `CriticalLengthTruth::logistic_median`, with the species' median B).
    pub friction_logistic_median_nNs_per_um2: f64,
    /// Transverse over tangential friction of the tracked events' bead chains (1 = isotropic).
    pub friction_anisotropy: Option<f64>,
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
    let lognormal = |median: f64, log_sd: f64| Quartiles {
        median,
        q1: median * (-NORMAL_Q75 * log_sd).exp(),
        q3: median * (NORMAL_Q75 * log_sd).exp(),
    };
    let bending_modulus_Jm = lognormal(b.median_Jm, b.log_sd);
    let eta = &species.friction;
    let mut rng = scene_rng(spec.seed, "truth", &species.id);
    let mut forces = Vec::with_capacity(MONTE_CARLO_DRAWS);
    let mut lengths = Vec::with_capacity(MONTE_CARLO_DRAWS);
    for _ in 0..MONTE_CARLO_DRAWS {
        let modulus_Jm = b.median_Jm * (b.log_sd * standard_normal(&mut rng)).exp();
        let friction = eta.median_nNs_per_um2 * (eta.log_sd * standard_normal(&mut rng)).exp();
        let [v_lo, v_hi] = c.velocity_um_s;
        let v0 = v_lo + (v_hi - v_lo) * rng.random::<f64>();
        let f = friction * v0;
        forces.push(f);
        lengths.push(critical_length_um(critical_gamma, modulus_Jm, f));
    }
    lengths.sort_by(f64::total_cmp);
    let lq = |p| quantile_sorted(&lengths, p).ok_or("no Monte Carlo draws");
    let (q25, q75) = (lq(0.25)?, lq(0.75)?);
    let estimand = logistic_estimands(spec, species, critical_gamma)?;
    let critical_length_um = CriticalLengthTruth {
        median: lq(0.5)?,
        width: (q75 - q25) / (2.0 * 3f64.ln()),
        q05: lq(0.05)?,
        q25,
        q75,
        q95: lq(0.95)?,
        logistic_median: estimand.0,
        logistic_width: estimand.1,
    };
    let sample_median = {
        let mut s = counts.bending_moduli_Jm.clone();
        s.sort_by(f64::total_cmp);
        quantile_sorted(&s, 0.5)
    };
    let lc_median = critical_length_um.median;
    let truth = SpeciesTruth {
        id: species.id.clone(),
        bending_modulus_Jm,
        critical_length_um,
        bending_modulus_sample_median_Jm: sample_median.ok_or("no bending filaments")?,
        n_bending_filaments: counts.bending_moduli_Jm.len(),
        n_bending_measurements: counts.n_bending_measurements,
        active_force_nN_per_um: quartiles(forces)?,
        active_force_from_medians_nN_per_um: active_force_nN_per_um(
            critical_gamma,
            b.median_Jm,
            lc_median,
        ),
        active_force_logistic_nN_per_um: active_force_nN_per_um(
            critical_gamma,
            b.median_Jm,
            estimand.0,
        ),
        friction_nNs_per_um2: lognormal(eta.median_nNs_per_um2, eta.log_sd),
        friction_logistic_median_nNs_per_um2: estimand.2,
        friction_anisotropy: spec
            .scenes
            .tracked_events
            .as_ref()
            .map(|t| t.bead_chain.friction_anisotropy),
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

/// Collisions drawn for the estimands: large enough that their fits' standard errors are
/// ≈ 0.3 % of the estimates.
const ESTIMAND_EVENTS: usize = 100_000;

/// The paper's two logistic regressions (`analysis::buckling_logistic`,
/// `analysis::velocity_logistic`) on `ESTIMAND_EVENTS` collisions of the species' model:
/// (Lc, ΔLc, η) they converge to.
fn logistic_estimands(
    spec: &SyntheticSpec,
    species: &SpeciesSpec,
    critical_gamma: f64,
) -> Result<(f64, f64, f64), String> {
    use crate::dataset::schema::BucklingRow;
    let mut big = species.clone();
    big.collisions.events = ESTIMAND_EVENTS;
    let seed = spec.seed ^ 0x5eed_e571_3a4d;
    let (csv, _) =
        super::collisions::buckling_csv(seed, &spec.scenes.collisions, &big, critical_gamma)
            .ok_or("the length window holds almost no mass")?;
    let mut rows: Vec<BucklingRow> = Vec::with_capacity(ESTIMAND_EVENTS);
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |k: usize| f[k].parse::<f64>().map_err(|e| e.to_string());
        rows.push(BucklingRow {
            event: f[0].to_string(),
            filament: f[1].to_string(),
            length_um: num(2)?,
            velocity_um_s: num(3)?,
            buckled: f[4] == "1",
            obstacle: f[5].to_string(),
            weight: 0.0,
        });
    }
    let mut per_filament = std::collections::HashMap::<String, usize>::new();
    for r in &rows {
        *per_filament.entry(r.filament.clone()).or_default() += 1;
    }
    for r in &mut rows {
        r.weight = 1.0 / per_filament[&r.filament] as f64;
    }
    let one = crate::analysis::buckling_logistic::fit_critical_length(&rows)
        .map_err(|e| e.to_string())?;
    let two = crate::analysis::velocity_logistic::fit_friction(
        &rows,
        critical_gamma,
        species.bending_modulus.median_Jm,
    )
    .map_err(|e| e.to_string())?;
    Ok((
        one.critical_length_um.median,
        one.critical_length_um.width,
        two.friction_nNs_per_um2.median,
    ))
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
