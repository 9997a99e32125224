//! The numbers table: every number the paper reports (from `paper_values.yaml`), beside the
//! reproduced value (from results.json, by the keys of `crate::steps::keys`) with its
//! *estimation* uncertainty (a standard error, not the population spread), the synthetic truth
//! (from the `synthetic_truth` step: for the logistic regressions, what they converge to on the
//! generator) and a verdict: the paper's value against the reproduction in units of their
//! combined standard error (`Printed::median_se` for a printed median of known n), the truth
//! against the reproduction's own. The paper's qualitative claims are rows too, each with the
//! statistic that checks it and a stated tolerance.

use serde_json::Value as Json;

use super::html::{NumberRow, Value};
use super::paper_values::{PaperSpecies, PaperValues, Printed, paper_values};
use crate::error::Result;
use crate::steps::keys::{self, ProfileFit, Quantity, Stat};
use crate::synth::SyntheticTruth;
use crate::synth::truth::SpeciesTruth;
use crate::workflow::RunView;

/// `a.b.c` in the merged results document.
pub fn get(results: &Json, key: &str) -> Option<f64> {
    key.split('.')
        .try_fold(results, |node, k| node.get(k))
        .and_then(Json::as_f64)
        .filter(|v| v.is_finite())
}

/// The verdict of a row: `z ≤ 2` is consistent (paper) or recovered (truth).
fn verdict(
    paper: Option<(f64, Option<f64>)>,
    reproduced: Option<Value>,
    truth: Option<f64>,
) -> Option<String> {
    let r = reproduced?;
    let se_r = r.plus_minus.filter(|s| s.is_finite() && *s > 0.0);
    let mut parts = Vec::new();
    if let Some((p, se_p)) = paper {
        let combined = match (se_r, se_p) {
            (Some(a), Some(b)) => Some(a.hypot(b)),
            (Some(a), None) | (None, Some(a)) => Some(a),
            (None, None) => None,
        };
        match combined {
            Some(u) => {
                let z = (r.value - p).abs() / u;
                parts.push(format!(
                    "paper: {} (z = {z:.1})",
                    if z <= 2.0 { "consistent" } else { "differs" }
                ));
            }
            // no uncertainty on either side: the paper's value is as exact as its digits
            None if (r.value - p).abs() <= printed_half_unit(p) => {
                parts.push("paper: equal to its printed digits".into())
            }
            None => parts.push(format!("paper: differs by {:+.3e}", r.value - p)),
        }
    }
    if let (Some(t), Some(u)) = (truth, se_r) {
        let z = (r.value - t).abs() / u;
        parts.push(format!(
            "truth: {} (z = {z:.1})",
            if z <= 2.0 { "recovered" } else { "missed" }
        ));
    }
    (!parts.is_empty()).then(|| parts.join("; "))
}

/// Half a unit in the last digit of `p` as printed (30.5722 → 5e-5, 6.87e-3 → 5e-6): how far
/// a value may lie from a printed number and still round to it.
fn printed_half_unit(p: f64) -> f64 {
    let text = format!("{p:e}"); // shortest round-trip digits, as `d.ddde±x`
    let (mantissa, exp) = text.split_once('e').unwrap_or((&text, "0"));
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let exp: i32 = exp.parse().unwrap_or(0);
    0.5 * 10f64.powi(exp - decimals)
}

/// A claim's check: the measured statistic within `[lo, hi]`.
fn check(statistic: f64, lo: f64, hi: f64) -> String {
    format!(
        "check {}: {statistic:.2} in [{lo:.2}, {hi:.2}]",
        if (lo..=hi).contains(&statistic) {
            "passes"
        } else {
            "fails"
        }
    )
}

/// SE of a median from the quartiles of n values: 1.2533·(IQR/1.349)/√n.
fn median_se_from_iqr(q1: f64, q3: f64, n: f64) -> f64 {
    1.2533 * (q3 - q1) / 1.349 / n.sqrt()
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
        let v = verdict(
            paper.map(|p| (p.value, None)),
            reproduced,
            truth.map(|t| t.value),
        );
        self.push_with(quantity, unit, paper, reproduced, truth, key, v);
    }

    #[allow(clippy::too_many_arguments)]
    fn push_with(
        &mut self,
        quantity: String,
        unit: &str,
        paper: Option<Value>,
        reproduced: Option<Value>,
        truth: Option<Value>,
        key: &str,
        verdict: Option<String>,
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
                verdict,
            });
        }
    }

    /// A row whose paper value is a printed median with a population "±" (its SE from n).
    #[allow(clippy::too_many_arguments)]
    fn push_median(
        &mut self,
        quantity: String,
        unit: &str,
        printed: Option<&Printed>,
        scale: f64,
        reproduced: Option<Value>,
        truth: Option<f64>,
        key: &str,
    ) {
        let paper = printed.map(|p| p.as_value());
        let se_p = printed.and_then(Printed::median_se);
        let v = verdict(
            printed.map(|p| (p.value, se_p)),
            reproduced,
            truth.map(|t| t / scale),
        );
        self.push_with(
            quantity,
            unit,
            paper,
            reproduced,
            truth.map(|t| Value::exact(t / scale)),
            key,
            v,
        );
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

    /// The block of one species; paper columns only where the paper has the species. The
    /// reproduced ± is a standard error: bootstrap where the step reports one, from the
    /// quartiles and n for B, by the delta method from Lc's for f (f ∝ Lc⁻³).
    fn species_rows(
        &mut self,
        id: &str,
        name: &str,
        paper: Option<&PaperSpecies>,
        t: Option<&SpeciesTruth>,
    ) {
        let results: &Json = self.view.results;
        let get = |q, st| get(results, &keys::species(id, q, st));
        let median = |q| keys::species(id, q, Stat::Median);
        let b = match (
            get(Quantity::BendingModulus, Stat::Median),
            get(Quantity::BendingModulus, Stat::Q1),
            get(Quantity::BendingModulus, Stat::Q3),
            get(Quantity::BendingModulus, Stat::NFilaments),
        ) {
            (Some(m), Some(q1), Some(q3), Some(n)) => Some(Value::with_error(
                m / 1e-16,
                median_se_from_iqr(q1, q3, n) / 1e-16,
            )),
            _ => None,
        };
        self.push_median(
            format!("Bending modulus B, {name} (median ± SE; paper: median ± half IQR)"),
            "10⁻¹⁶ J m",
            paper.map(|p| &p.bending_modulus_1e16_Jm),
            1e-16,
            b,
            t.map(|t| t.bending_modulus_sample_median_Jm),
            &median(Quantity::BendingModulus),
        );
        let lc = get(Quantity::CriticalLength, Stat::Median);
        let lc_se = get(Quantity::CriticalLength, Stat::MedianSe);
        self.push_median(
            format!("Critical length Lc, {name} (median ± bootstrap SE; paper: Lc ± ΔLc)"),
            "µm",
            paper.map(|p| &p.critical_length_um),
            1.0,
            lc.zip(lc_se).map(|(m, s)| Value::with_error(m, s)),
            t.map(|t| t.critical_length_um.logistic_median),
            &median(Quantity::CriticalLength),
        );
        let k = keys::species(id, Quantity::CriticalLength, Stat::Width);
        let width = self
            .value(&k)
            .zip(get(Quantity::CriticalLength, Stat::WidthSe));
        self.push(
            format!("Width ΔLc of the critical lengths, {name} (± bootstrap SE)"),
            "µm",
            paper.map(|p| Value::exact(p.critical_length_um.plus_minus.unwrap_or(f64::NAN))),
            width.map(|(m, s)| Value::with_error(m, s)),
            t.map(|t| Value::exact(t.critical_length_um.logistic_width)),
            &k,
        );
        let k = keys::species(id, Quantity::CriticalLength, Stat::NEvents);
        self.push(
            format!("Collision events, {name}"),
            "–",
            paper.map(|p| p.collision_events.as_value()),
            self.value(&k).map(Value::exact),
            t.map(|t| Value::exact(t.n_collision_events as f64)),
            &k,
        );
        let eta =
            get(Quantity::Friction, Stat::Median).zip(get(Quantity::Friction, Stat::MedianSe));
        self.push_median(
            format!("Friction η, {name} (median ± bootstrap SE; paper: median ± half IQR)"),
            "nN s/µm²",
            paper.map(|p| &p.friction_nNs_per_um2),
            1.0,
            eta.map(|(m, s)| Value::with_error(m, s)),
            t.map(|t| t.friction_logistic_median_nNs_per_um2),
            &median(Quantity::Friction),
        );
        let f = get(Quantity::ActiveForce, Stat::Median);
        let f_se = f.zip(lc.zip(lc_se)).map(|(f, (l, s))| 3.0 * f * s / l);
        self.push_median(
            format!(
                "Active force density f, {name} (median ± SE from Lc's; paper: median ± half IQR)"
            ),
            "nN/µm",
            paper.map(|p| &p.active_force_nN_per_um),
            1.0,
            f.zip(f_se).map(|(m, s)| Value::with_error(m, s)),
            t.map(|t| t.active_force_logistic_nN_per_um),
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
        for (q, label) in [
            (
                ProfileFit::FMedianAbsRelError,
                "Profile fits, median |f_fit/f_true − 1| (own B)",
            ),
            (
                ProfileFit::EtaMedianAbsRelError,
                "Profile fits, median |η_fit/η⊥ − 1| (own B)",
            ),
            (
                ProfileFit::GammaWithinInterval,
                "Profile fits, truth Γ inside the fit's interval",
            ),
            (
                ProfileFit::T0WithinInterval,
                "Profile fits, truth t₀ inside the fit's interval",
            ),
        ] {
            let k = keys::profile_fits(id, q);
            self.push_with(
                format!("{label}, {name}"),
                "–",
                None,
                self.value(&k).map(Value::exact),
                None,
                &k,
                None,
            );
        }
        self.claims(id, name, t);
    }

    /// The paper's qualitative claims about one species, as checks with their statistic.
    fn claims(&mut self, id: &str, name: &str, t: Option<&SpeciesTruth>) {
        let Ok(paper) = paper_values() else {
            return;
        };
        let k = keys::profile_fits(id, ProfileFit::FrictionAnisotropyMedian);
        let ratio = self.value(&k);
        self.push_with(
            format!("Claim f/v ≈ η: median η_profile/(f/v0), {name}"),
            "–",
            Some(paper.claim_friction_isotropic.as_value()),
            ratio.map(Value::exact),
            t.and_then(|t| t.friction_anisotropy).map(Value::exact),
            &k,
            ratio.map(|r| check(r, 0.75, 1.33)),
        );
        // only when the workflow asked for the refits with tangential friction ε·η⊥
        let ka = keys::profile_fits(id, ProfileFit::AnisotropicFrictionAnisotropyMedian);
        if let Some(r) = self.value(&ka) {
            self.push_with(
                format!("Claim f/v ≈ η, refitted with η∥ ≠ η⊥: median η⊥/(f/v0), {name}"),
                "–",
                Some(paper.claim_friction_isotropic.as_value()),
                Some(Value::exact(r)),
                t.and_then(|t| t.friction_anisotropy).map(Value::exact),
                &ka,
                Some(check(r, 0.75, 1.33)),
            );
        }
        let kp = keys::profile_fits(id, ProfileFit::ActiveForceMedian);
        let centred = self
            .value(&kp)
            .zip(self.value(&keys::species(id, Quantity::ActiveForce, Stat::Median)))
            .map(|(a, b)| a / b);
        self.push_with(
            format!("Claim: profile fits centred on the logistic f (ratio of medians), {name}"),
            "–",
            Some(paper.claim_profile_centred.as_value()),
            centred.map(Value::exact),
            None,
            &kp,
            centred.map(|r| check(r, 0.5, 2.0)),
        );
        let kl = keys::species(id, Quantity::CriticalLength, Stat::Median);
        let peak = crate::steps::data::dataset_of(self.view.engine)
            .ok()
            .and_then(|d| d.species(id))
            .and_then(|s| s.lengths.as_ref())
            .and_then(|rows| {
                // Lognormal mode exp(μ − σ²) of ln L: a histogram peak is too noisy.
                let logs: Vec<f64> = rows.iter().map(|r| r.length_um.ln()).collect();
                let n = logs.len() as f64;
                (n > 2.0).then(|| {
                    let mu = logs.iter().sum::<f64>() / n;
                    let var = logs.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (n - 1.0);
                    (mu - var).exp()
                })
            });
        let offset = match (
            self.value(&kl),
            self.value(&keys::species(id, Quantity::CriticalLength, Stat::Width)),
            peak,
        ) {
            (Some(lc), Some(w), Some(p)) if w > 0.0 => Some((lc - p) / w),
            _ => None,
        };
        self.push_with(
            format!("Claim Lc near the length peak: (Lc − peak)/ΔLc, {name}"),
            "–",
            Some(paper.claim_lc_at_length_peak.as_value()),
            offset.map(Value::exact),
            t.and_then(|t| {
                t.length_mode_um.map(|m| {
                    (t.critical_length_um.logistic_median - m) / t.critical_length_um.logistic_width
                })
            })
            .map(Value::exact),
            &kl,
            offset.map(|x| check(x, -1.0, 1.0)),
        );
    }

    /// Numbers of the paper's experiments that the data must reproduce: filaments and tests
    /// per filament (Fig. 2b), the velocity range, the bead counts of figure S6.
    fn design_rows(&mut self, paper: &PaperValues) {
        let mut filaments = 0.0;
        let mut tests: Vec<usize> = Vec::new();
        let mut key = None;
        for (id, a) in &self.view.outcome.artifacts {
            if a.kind == "bending_moduli"
                && let Ok(b) =
                    serde_json::from_value::<crate::steps::bending::BendingOutput>(a.record.clone())
            {
                filaments += b.bending.filaments.len() as f64;
                tests.extend(b.bending.filaments.iter().map(|f| f.n_measurements));
                key.get_or_insert_with(|| {
                    keys::species(&b.species, Quantity::BendingModulus, Stat::NFilaments)
                });
                let _ = id;
            }
        }
        if let Some(k) = key {
            let eq =
                |p: &Printed, r: f64| verdict(Some((p.value, None)), Some(Value::exact(r)), None);
            self.push_with(
                "Bending tests: filaments, both species (Fig. 2b)".into(),
                "–",
                Some(paper.bending_filaments.as_value()),
                Some(Value::exact(filaments)),
                None,
                &k,
                eq(&paper.bending_filaments, filaments),
            );
            let (lo, hi) = (
                tests.iter().copied().min().unwrap_or(0) as f64,
                tests.iter().copied().max().unwrap_or(0) as f64,
            );
            self.push_with(
                "Bending tests per filament, fewest".into(),
                "–",
                Some(paper.bending_tests_min.as_value()),
                Some(Value::exact(lo)),
                None,
                &k,
                Some(check(
                    lo,
                    paper.bending_tests_min.value,
                    paper.bending_tests_max.value,
                )),
            );
            self.push_with(
                "Bending tests per filament, most".into(),
                "–",
                Some(paper.bending_tests_max.as_value()),
                Some(Value::exact(hi)),
                None,
                &k,
                Some(check(
                    hi,
                    paper.bending_tests_min.value,
                    paper.bending_tests_max.value,
                )),
            );
        }
        if let Ok(d) = crate::steps::data::dataset_of(self.view.engine) {
            let v: Vec<f64> = d
                .species
                .iter()
                .flat_map(|s| s.buckling.iter().map(|r| r.velocity_um_s))
                .collect();
            if !v.is_empty() {
                let (lo, hi) = (
                    v.iter().copied().fold(f64::INFINITY, f64::min),
                    v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                );
                let (plo, phi) = (paper.velocity_min_um_s.value, paper.velocity_max_um_s.value);
                // The paper's range is "characteristic": measured speeds may stray by their
                // 5 % measurement scatter.
                let k = keys::species(
                    &d.species[0].entry.id,
                    Quantity::CriticalLength,
                    Stat::NEvents,
                );
                self.push_with(
                    "Free gliding velocity v0, slowest event".into(),
                    "µm/s",
                    Some(paper.velocity_min_um_s.as_value()),
                    Some(Value::exact(lo)),
                    None,
                    &k,
                    Some(check(lo, 0.9 * plo, phi)),
                );
                self.push_with(
                    "Free gliding velocity v0, fastest event".into(),
                    "µm/s",
                    Some(paper.velocity_max_um_s.as_value()),
                    Some(Value::exact(hi)),
                    None,
                    &k,
                    Some(check(hi, plo, 1.1 * phi)),
                );
            }
        }
        if let Some(a) = self.view.outcome.artifacts.get("bead_chain_runs")
            && let Ok(r) =
                serde_json::from_value::<crate::simulate::runs::PaperRuns>(a.record.clone())
        {
            for (run, &paper_beads) in r.paper_chains().iter().zip(&paper.bead_chain_beads) {
                self.push_with(
                    format!("Figure S6a chain: beads (L = {:.0}σ)", run.length_sigma),
                    "–",
                    Some(Value::exact(paper_beads as f64)),
                    Some(Value::exact(run.beads as f64)),
                    None,
                    keys::BEAD_CHAIN_ANALYTIC_LC,
                    verdict(
                        Some((paper_beads as f64, None)),
                        Some(Value::exact(run.beads as f64)),
                        None,
                    ),
                );
            }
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
    table.design_rows(paper);
    Ok(table.rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_printed_number_covers_what_rounds_to_it() {
        assert!((printed_half_unit(30.5722) - 5e-5).abs() < 1e-18);
        assert!((printed_half_unit(6.87e-3) - 5e-6).abs() < 1e-18);
        assert!((printed_half_unit(35.0) - 0.5).abs() < 1e-15);
        let v = verdict(Some((30.5722, None)), Some(Value::exact(30.572185)), None);
        assert_eq!(v.as_deref(), Some("paper: equal to its printed digits"));
        let v = verdict(Some((30.5722, None)), Some(Value::exact(30.5725)), None);
        assert!(v.is_some_and(|v| v.starts_with("paper: differs by")));
    }
}
