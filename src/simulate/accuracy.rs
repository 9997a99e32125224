//! Accuracy costs time: how the numerical buckling threshold moves with the time step and the
//! bond stiffness, against the wall time each setting costs (design notes, "Numerics
//! discipline"). Each row reruns the length sweep of [`super::runs`] with one setting changed;
//! the error is measured against the analytic `L_c` and against the most expensive
//! (converged) setting of the same study. Timings are data for the report, not a test.

use serde::{Deserialize, Serialize};

use super::SimulateError;
use super::runs::{CollisionModel, sweep_beads, threshold_sweep};

/// What a study varies.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Knob {
    /// `dt = stability_margin × bound`.
    StabilityMargin,
    /// Bond stiffness in units of `F_a/σ`.
    KBond,
    /// The analytic `L_c` in σ, i.e. bonds per critical length (`2L_c/σ`): the
    /// discretisation of the continuum filament. Cost grows like `L_c⁴`.
    LcSigma,
}

/// One setting of one study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AccuracyRow {
    pub knob: Knob,
    pub value: f64,
    pub is_default: bool,
    pub dt: f64,
    /// Growth-rate zero crossing (σ) and the bracket midpoint (σ).
    pub threshold_lc_sigma: Option<f64>,
    pub bracket_midpoint_sigma: Option<f64>,
    /// `(threshold − analytic)/analytic`.
    pub error_vs_analytic: Option<f64>,
    /// `(threshold − reference)/reference`, reference = the study's most expensive row.
    pub error_vs_reference: Option<f64>,
    pub wall_time_s: f64,
}

/// The table for the report.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AccuracyTable {
    /// Analytic `L_c` of the base model (the resolution study has its own, `value`).
    pub analytic_lc_sigma: f64,
    pub lengths_lc: [f64; 2],
    pub rows: Vec<AccuracyRow>,
}

/// Settings of the two studies; each list should include the default value.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct AccuracyConfig {
    pub stability_margins: Vec<f64>,
    pub k_bonds: Vec<f64>,
    /// Resolutions (`L_c` in σ); the default table leaves this study out (`[]`) as it is the
    /// expensive one.
    pub lc_sigmas: Vec<f64>,
    /// Length window of each sweep in units of `L_c` (narrow: only the bracket matters).
    pub lengths_lc: [f64; 2],
}

impl Default for AccuracyConfig {
    fn default() -> Self {
        Self {
            stability_margins: vec![0.5, 0.25, 0.125],
            k_bonds: vec![500.0, 2000.0, 8000.0],
            lc_sigmas: Vec::new(),
            lengths_lc: [0.9, 1.05],
        }
    }
}

/// Runs both studies around `base` (whose values are the defaults).
pub fn accuracy_table(
    base: &CollisionModel,
    config: &AccuracyConfig,
) -> Result<AccuracyTable, SimulateError> {
    let mut rows = Vec::new();
    let studies: [(Knob, &Vec<f64>, f64); 3] = [
        (
            Knob::StabilityMargin,
            &config.stability_margins,
            base.stability_margin,
        ),
        (Knob::KBond, &config.k_bonds, base.k_bond),
        (Knob::LcSigma, &config.lc_sigmas, base.lc_sigma),
    ];
    let mut analytic = base.lc_sigma;
    for (knob, values, default) in studies {
        let first = rows.len();
        for &value in values {
            let mut model = base.clone();
            match knob {
                Knob::StabilityMargin => model.stability_margin = value,
                Knob::KBond => model.k_bond = value,
                Knob::LcSigma => model.lc_sigma = value,
            }
            let beads = sweep_beads(&model, config.lengths_lc[0], config.lengths_lc[1]);
            let sweep = threshold_sweep(&model, &beads)?;
            if knob != Knob::LcSigma {
                analytic = sweep.analytic_lc_sigma;
            }
            rows.push(AccuracyRow {
                knob,
                value,
                is_default: value == default,
                dt: sweep.dt,
                threshold_lc_sigma: sweep.growth_zero_lc_sigma,
                bracket_midpoint_sigma: sweep.threshold_lc_sigma,
                error_vs_analytic: sweep.growth_zero_relative_difference,
                error_vs_reference: None,
                wall_time_s: sweep.wall_time_s,
            });
        }
        // The most expensive setting: smallest margin, stiffest bonds (least compression), or
        // finest resolution. Relative errors compare thresholds in units of each row's own L_c.
        let study = &mut rows[first..];
        let scaled = |r: &AccuracyRow| match knob {
            Knob::LcSigma => r.threshold_lc_sigma.map(|t| t / r.value),
            _ => r.threshold_lc_sigma,
        };
        let reference = match knob {
            Knob::StabilityMargin => study
                .iter()
                .min_by(|a, b| a.value.total_cmp(&b.value))
                .and_then(scaled),
            Knob::KBond | Knob::LcSigma => study
                .iter()
                .max_by(|a, b| a.value.total_cmp(&b.value))
                .and_then(scaled),
        };
        for r in study.iter_mut() {
            r.error_vs_reference = match (scaled(r), reference) {
                (Some(t), Some(refv)) => Some((t - refv) / refv),
                _ => None,
            };
        }
    }
    Ok(AccuracyTable {
        analytic_lc_sigma: analytic,
        lengths_lc: config.lengths_lc,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_marks_defaults_and_measures_against_the_most_expensive_row() {
        // A small model (L_c = 4σ, short runs) keeps this a structural check; the report's
        // table uses the defaults.
        let mut base = CollisionModel::sweep_default(30.5722);
        base.lc_sigma = 4.0;
        base.duration_lc_transits = 3.0;
        let config = AccuracyConfig {
            stability_margins: vec![0.5, 0.25],
            k_bonds: vec![2000.0],
            lc_sigmas: vec![],
            lengths_lc: [0.75, 1.25],
        };
        let table = accuracy_table(&base, &config).unwrap();
        assert_eq!(table.rows.len(), 3);
        assert!(table.rows[0].is_default && !table.rows[1].is_default);
        // Halving dt halves dt (and the reference row has zero error against itself).
        assert!((table.rows[1].dt / table.rows[0].dt - 0.5).abs() < 1e-3);
        assert_eq!(table.rows[1].error_vs_reference, Some(0.0));
        assert!(table.rows.iter().all(|r| r.threshold_lc_sigma.is_some()));
    }
}
