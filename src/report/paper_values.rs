//! The paper's reported numbers, as a data table (`paper_values.yaml`, compiled in): value,
//! the "±" as printed, what that "±" is, and where in the paper it is printed.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use serde::Deserialize;

use super::html::Value;
use crate::error::{Error, Result};

/// One printed number.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Printed {
    pub value: f64,
    #[serde(default)]
    pub plus_minus: Option<f64>,
    /// What statistic the "±" denotes, where the paper says or implies it.
    #[serde(default)]
    pub reads_as: Option<String>,
    /// The sample size behind a printed median, where the paper gives it.
    #[serde(default)]
    pub n: Option<f64>,
    /// Where in the paper the number is printed.
    #[serde(rename = "where")]
    pub location: String,
}

impl Printed {
    /// Standard error of the printed median when its "±" is a population spread and the
    /// sample size is known: 1.2533·σ/√n (the asymptotic SE of a median, σ from the spread:
    /// half-IQR/0.6745, or a logistic width·π/√3).
    pub fn median_se(&self) -> Option<f64> {
        let (pm, n) = (self.plus_minus?, self.n?);
        let sigma = match self.reads_as.as_deref() {
            Some(r) if r.contains("logistic width") => pm * std::f64::consts::PI / 3f64.sqrt(),
            Some(r) if r.contains("inter-quartile") => pm / 0.6745,
            _ => return None,
        };
        Some(1.2533 * sigma / n.sqrt())
    }

    pub fn as_value(&self) -> Value {
        match self.plus_minus {
            Some(e) => Value::with_error(self.value, e),
            None => Value::exact(self.value),
        }
    }
}

/// The paper's per-species numbers.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperSpecies {
    pub bending_modulus_1e16_Jm: Printed,
    pub critical_length_um: Printed,
    pub friction_nNs_per_um2: Printed,
    pub active_force_nN_per_um: Printed,
    pub collision_events: Printed,
}

/// Every number of `paper_values.yaml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperValues {
    pub critical_gamma: Printed,
    pub euler_column_prefactor: Printed,
    pub pipette_k_nN_per_um: Printed,
    pub bending_comparison_p_value: Printed,
    pub bead_chain_analytic_lc_sigma: Printed,
    pub bead_chain_threshold_over_analytic: Printed,
    pub bending_filaments: Printed,
    pub bending_tests_min: Printed,
    pub bending_tests_max: Printed,
    pub velocity_min_um_s: Printed,
    pub velocity_max_um_s: Printed,
    pub bead_chain_beads: Vec<usize>,
    pub bead_chain_beads_where: String,
    pub claim_friction_isotropic: Printed,
    pub claim_profile_centred: Printed,
    pub claim_lc_at_length_peak: Printed,
    /// By species id of the manifest; a species the paper does not have has no entry.
    pub species: BTreeMap<String, PaperSpecies>,
}

const TABLE: &str = include_str!("paper_values.yaml");

/// The table, parsed once.
pub fn paper_values() -> Result<&'static PaperValues> {
    static PARSED: OnceLock<std::result::Result<PaperValues, String>> = OnceLock::new();
    PARSED
        .get_or_init(|| serde_yaml::from_str(TABLE).map_err(|e| e.to_string()))
        .as_ref()
        .map_err(|e| Error::failed(format!("src/report/paper_values.yaml: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_parses_and_has_both_species() {
        let p = paper_values().unwrap();
        assert_eq!(p.critical_gamma.value, 30.5722);
        assert_eq!(
            p.species["oscillatoria_lutea"].collision_events.value,
            388.0
        );
        assert_eq!(
            p.species["kamptonema_animale"].collision_events.value,
            280.0
        );
    }
}
