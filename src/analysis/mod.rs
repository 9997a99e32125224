//! The paper's analysis steps as pure functions over the dataset rows: pipette calibration,
//! bending moduli and the species comparison, the one- and two-regressor logistic regressions
//! of the buckling outcomes, and the active force density. Each step returns a serde struct
//! whose field names follow the results contract of `../shared/DESIGN.md`; randomness comes from
//! the caller's seeded `ChaCha8Rng`.

// Units are part of the names at this boundary (`force_nN`, `bending_modulus_Jm`).
#![allow(non_snake_case)]

pub mod bending;
mod blur;
pub mod buckling_logistic;
pub mod calibration;
pub mod comparison;
pub mod forces;
pub mod input_checks;
pub mod midline;
pub mod units;
pub mod velocity_logistic;

use crate::stats::StatsError;

/// Why an analysis step refused its input or could not produce an estimate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    #[error("{step}: no rows to analyse")]
    Empty { step: &'static str },
    #[error("calibration droplet '{droplet}': {source}")]
    Droplet { droplet: String, source: StatsError },
    #[error("bending measurement {filament}/{measurement}/{direction}: {reason}")]
    Measurement {
        filament: String,
        measurement: String,
        direction: String,
        reason: String,
    },
    #[error("pipette spring constant must be positive and finite, got {0} nN/um")]
    BadSpringConstant(f64),
    #[error(
        "{step}: every event has buckled = {buckled}; the buckling threshold is not identifiable"
    )]
    OneOutcome { step: &'static str, buckled: bool },
    #[error("{step}: the event weights sum to {sum} (< 2): fewer than two independent filaments")]
    TooLittleWeight { step: &'static str, sum: f64 },
    #[error("{step}: event '{event}' has {field} = {value}, which must be positive and finite")]
    BadEventValue {
        step: &'static str,
        event: String,
        field: &'static str,
        value: f64,
    },
    #[error("{step}: {reason}")]
    Unidentifiable { step: &'static str, reason: String },
    #[error("{step}: {source}")]
    Stats {
        step: &'static str,
        source: StatsError,
    },
}

/// Something the caller should show beside the numbers; the numbers are still finite.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum AnalysisWarning {
    /// Buckled and non-buckled lengths do not overlap: the MLE of ΔL_c is 0 (a step); L_c is
    /// reported at the middle of the gap and standard errors are undefined.
    SeparableOutcomes { gap_low_um: f64, gap_high_um: f64 },
    /// The length (or velocity) magnitudes look like another unit (e.g. metres).
    SuspiciousUnit {
        field: String,
        median: f64,
        expected_range: (f64, f64),
    },
    /// Only one filament/droplet: spread across individuals is not estimable.
    SingleIndividual { what: String },
    /// Some bootstrap replicates could not be fitted (one outcome only, or separated).
    BootstrapFailures { failed: usize, replicates: usize },
    /// The two-regressor fit did not converge to an interior optimum.
    SeparatedTwoRegressor,
    /// Monte-Carlo draws of the critical length ≤ 0 were discarded.
    NonPositiveDrawsDiscarded { fraction: f64 },
}
