//! Checks shared by the buckling regressions: outcomes of both kinds, enough total weight,
//! positive finite lengths and weights, and a sanity check on the length unit.

use super::{AnalysisError, AnalysisWarning};
use crate::dataset::schema::BucklingRow;
use crate::stats::quantile;

/// Filament contour lengths expected in µm: cyanobacterial filaments are tens to thousands of
/// µm long, so a median outside this range suggests metres, millimetres or nanometres.
pub const PLAUSIBLE_LENGTH_UM: (f64, f64) = (1.0, 1.0e4);

/// Validates buckling rows for a logistic fit; returns unit warnings.
pub fn check_buckling_rows(
    step: &'static str,
    rows: &[BucklingRow],
) -> Result<Vec<AnalysisWarning>, AnalysisError> {
    if rows.is_empty() {
        return Err(AnalysisError::Empty { step });
    }
    for r in rows {
        if !(r.length_um.is_finite() && r.length_um > 0.0) {
            return Err(AnalysisError::BadEventValue {
                step,
                event: r.event.clone(),
                field: "length_um",
                value: r.length_um,
            });
        }
        if !(r.weight.is_finite() && r.weight > 0.0) {
            return Err(AnalysisError::BadEventValue {
                step,
                event: r.event.clone(),
                field: "weight",
                value: r.weight,
            });
        }
    }
    if rows.iter().all(|r| r.buckled) || rows.iter().all(|r| !r.buckled) {
        return Err(AnalysisError::OneOutcome {
            step,
            buckled: rows[0].buckled,
        });
    }
    let sum: f64 = rows.iter().map(|r| r.weight).sum();
    if sum < 2.0 {
        return Err(AnalysisError::TooLittleWeight { step, sum });
    }
    let lengths: Vec<f64> = rows.iter().map(|r| r.length_um).collect();
    let median = quantile::median("lengths", &lengths)
        .map_err(|source| AnalysisError::Stats { step, source })?;
    let mut warnings = Vec::new();
    if !(PLAUSIBLE_LENGTH_UM.0..=PLAUSIBLE_LENGTH_UM.1).contains(&median) {
        warnings.push(AnalysisWarning::SuspiciousUnit {
            field: "length_um".into(),
            median,
            expected_range: PLAUSIBLE_LENGTH_UM,
        });
    }
    Ok(warnings)
}

/// Number of distinct filaments.
pub fn count_filaments(rows: &[BucklingRow]) -> usize {
    let mut ids: Vec<&str> = rows.iter().map(|r| r.filament.as_str()).collect();
    ids.sort_unstable();
    ids.dedup();
    ids.len()
}
