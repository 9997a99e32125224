//! The numbers table: every number the paper reports (from `paper_values.yaml`), beside the
//! reproduced value (from results.json, by the keys of `crate::steps::keys`) and the synthetic
//! truth (from the `synthetic_truth` step).

use serde_json::Value as Json;

use super::html::{NumberRow, Value};
use super::paper_values::{PaperSpecies, PaperValues, Printed, paper_values};
use crate::error::Result;
use crate::steps::keys::{self, ProfileFit, Quantity, Stat};
use crate::synth::SyntheticTruth;
use crate::synth::truth::{Quartiles, SpeciesTruth};
use crate::workflow::RunView;

/// `a.b.c` in the merged results document.
pub fn get(results: &Json, key: &str) -> Option<f64> {
    key.split('.')
        .try_fold(results, |node, k| node.get(k))
        .and_then(Json::as_f64)
        .filter(|v| v.is_finite())
}

/// Median ± half the inter-quartile distance, scaled.
fn quart(q: &Quartiles, scale: f64) -> Option<Value> {
    Some(Value::with_error(
        q.median / scale,
        (q.q3 - q.q1) / 2.0 / scale,
    ))
}

/// Collects rows; a row whose reproduced value the run did not compute is left out.
struct Table<'a> {
    view: &'a RunView<'a>,
    rows: Vec<NumberRow>,
}

impl Table<'_> {
    fn value(&self, key: &str) -> Option<f64> {
        get(self.view.results, key)
    }

    /// The instance whose artifact writes result `key`.
    fn writer(&self, key: &str) -> String {
        self.view
            .outcome
            .artifacts
            .iter()
            .find(|(_, a)| a.results.contains_key(key))
            .map(|(id, _)| id.clone())
            .unwrap_or_else(|| key.to_string())
    }

    fn push(
        &mut self,
        quantity: String,
        unit: &str,
        paper: Option<Value>,
        reproduced: Option<Value>,
        truth: Option<Value>,
        key: &str,
    ) {
        if reproduced.is_some() {
            let provenance_step = self.writer(key);
            self.rows.push(NumberRow {
                quantity,
                unit: unit.into(),
                paper,
                reproduced,
                synthetic_truth: truth,
                provenance_step,
            });
        }
    }

    /// Theory, calibration and the species comparison.
    fn global_rows(&mut self, paper: &PaperValues, truth: Option<&SyntheticTruth>) {
        let k = keys::CRITICAL_GAMMA;
        self.push(
            "Critical activity Γc (smallest root)".into(),
            "–",
            Some(paper.critical_gamma.as_value()),
            self.value(k).map(Value::exact),
            truth.map(|t| Value::exact(t.critical_gamma)),
            k,
        );
        let k = keys::EULER_COLUMN_PREFACTOR;
        self.push(
            "Euler's heavy-column prefactor".into(),
            "–",
            Some(paper.euler_column_prefactor.as_value()),
            self.value(k).map(Value::exact),
            None,
            k,
        );
        let k = keys::PIPETTE_K;
        let se = self.value(keys::PIPETTE_K_SE).unwrap_or(f64::NAN);
        self.push(
            "Pipette spring constant k (± SE)".into(),
            "nN/µm",
            Some(paper.pipette_k_nN_per_um.as_value()),
            self.value(k)
                .map(|v| Value::with_error(v, se))
                .filter(|v| v.plus_minus.is_some_and(f64::is_finite)),
            truth.map(|t| Value::with_error(t.pipette_k_nN_per_um, t.pipette_k_sd_nN_per_um)),
            k,
        );
        let k = keys::BENDING_COMPARISON_P_VALUE;
        self.push(
            "p-value, bending moduli of the two species".into(),
            "–",
            Some(paper.bending_comparison_p_value.as_value()),
            self.value(k).map(Value::exact),
            None,
            k,
        );
    }

    /// `median ± (hi − lo)/2` of a species quantity, scaled.
    fn half_iqr(&self, id: &str, q: Quantity, lo: Stat, hi: Stat, scale: f64) -> Option<Value> {
        let m = self.value(&keys::species(id, q, Stat::Median))?;
        let a = self.value(&keys::species(id, q, lo))?;
        let b = self.value(&keys::species(id, q, hi))?;
        Some(Value::with_error(m / scale, (b - a) / 2.0 / scale))
    }

    /// The block of one species; paper columns only where the paper has the species.
    fn species_rows(
        &mut self,
        id: &str,
        name: &str,
        paper: Option<&PaperSpecies>,
        t: Option<&SpeciesTruth>,
    ) {
        let printed = |f: fn(&PaperSpecies) -> &Printed| paper.map(|p| f(p).as_value());
        let median = |q| keys::species(id, q, Stat::Median);
        self.push(
            format!("Bending modulus B, {name} (median ± half IQR)"),
            "10⁻¹⁶ J m",
            printed(|p| &p.bending_modulus_1e16_Jm),
            self.half_iqr(id, Quantity::BendingModulus, Stat::Q1, Stat::Q3, 1e-16),
            t.and_then(|t| quart(&t.bending_modulus_Jm, 1e-16)),
            &median(Quantity::BendingModulus),
        );
        let lc = self.value(&median(Quantity::CriticalLength)).and_then(|m| {
            self.value(&keys::species(id, Quantity::CriticalLength, Stat::Width))
                .map(|w| Value::with_error(m, w))
        });
        self.push(
            format!("Critical length Lc ± ΔLc, {name}"),
            "µm",
            printed(|p| &p.critical_length_um),
            lc,
            t.map(|t| Value::with_error(t.critical_length_um.median, t.critical_length_um.width)),
            &median(Quantity::CriticalLength),
        );
        let k = keys::species(id, Quantity::CriticalLength, Stat::NEvents);
        self.push(
            format!("Collision events, {name}"),
            "–",
            printed(|p| &p.collision_events),
            self.value(&k).map(Value::exact),
            t.map(|t| Value::exact(t.n_collision_events as f64)),
            &k,
        );
        self.push(
            format!("Friction η, {name} (median ± half IQR)"),
            "nN s/µm²",
            printed(|p| &p.friction_nNs_per_um2),
            self.half_iqr(id, Quantity::Friction, Stat::Q25, Stat::Q75, 1.0),
            t.and_then(|t| quart(&t.friction_nNs_per_um2, 1.0)),
            &median(Quantity::Friction),
        );
        self.push(
            format!("Active force density f, {name} (median ± half IQR)"),
            "nN/µm",
            printed(|p| &p.active_force_nN_per_um),
            self.half_iqr(id, Quantity::ActiveForce, Stat::Q25, Stat::Q75, 1.0),
            t.and_then(|t| quart(&t.active_force_nN_per_um, 1.0)),
            &median(Quantity::ActiveForce),
        );
        for (q, label, unit) in [
            (ProfileFit::N, "Profile fits, number of events", "–"),
            (
                ProfileFit::ActiveForceMedian,
                "Profile fits, median f",
                "nN/µm",
            ),
            (
                ProfileFit::FrictionMedian,
                "Profile fits, median η",
                "nN s/µm²",
            ),
        ] {
            let k = keys::profile_fits(id, q);
            self.push(
                format!("{label}, {name}"),
                unit,
                None,
                self.value(&k).map(Value::exact),
                None,
                &k,
            );
        }
    }

    /// Figure S6's threshold against the analytic Lc.
    fn bead_chain_rows(&mut self, paper: &PaperValues) {
        let k = keys::BEAD_CHAIN_ANALYTIC_LC;
        self.push(
            "Bead chain: analytic Lc".into(),
            "σ",
            Some(paper.bead_chain_analytic_lc_sigma.as_value()),
            self.value(k).map(Value::exact),
            None,
            k,
        );
        let k = keys::BEAD_CHAIN_THRESHOLD_LC;
        self.push(
            "Bead chain: numerical buckling threshold".into(),
            "σ",
            None,
            self.value(k).map(Value::exact),
            None,
            k,
        );
        let ratio = self.value(k).and_then(|t| {
            self.value(keys::BEAD_CHAIN_ANALYTIC_LC)
                .map(|a| Value::exact(t / a))
        });
        self.push(
            "Bead chain: threshold / analytic Lc (paper: reproduced, ≈ 1)".into(),
            "–",
            Some(paper.bead_chain_threshold_over_analytic.as_value()),
            ratio,
            None,
            k,
        );
        let k = keys::BEAD_CHAIN_GROWTH_ZERO_LC;
        self.push(
            "Bead chain: zero of the measured growth rate".into(),
            "σ",
            None,
            self.value(k).map(Value::exact),
            None,
            k,
        );
    }
}

/// All rows for this run, in the order: theory and calibration, each species of the manifest,
/// the bead chain.
pub fn rows(view: &RunView, truth: Option<&SyntheticTruth>) -> Result<Vec<NumberRow>> {
    let paper = paper_values()?;
    let mut table = Table {
        view,
        rows: Vec::new(),
    };
    table.global_rows(paper, truth);
    let names = crate::steps::data::dataset_of(view.engine)
        .map(|d| {
            d.manifest
                .species
                .iter()
                .map(|s| (s.id.clone(), crate::panels::panel::short_name(&s.name)))
                .collect::<Vec<_>>()
        })
        .unwrap_or_default();
    for (id, name) in &names {
        let t = truth.and_then(|t| t.species.iter().find(|s| &s.id == id));
        table.species_rows(id, name, paper.species.get(id), t);
    }
    table.bead_chain_rows(paper);
    Ok(table.rows)
}
