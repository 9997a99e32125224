//! The numbers table: every number the paper reports, beside the reproduced value (from
//! results.json) and the synthetic truth (from the `synthetic_truth` step).

use serde_json::Value as Json;

use crate::cli::run::RunView;
use crate::dataset::SyntheticTruth;
use crate::dataset::synth::truth::{Quartiles, SpeciesTruth};
use crate::report::{NumberRow, Value};

/// `a.b.c` in the merged results document.
pub fn get(results: &Json, key: &str) -> Option<f64> {
    key.split('.')
        .try_fold(results, |node, k| node.get(k))
        .and_then(Json::as_f64)
        .filter(|v| v.is_finite())
}

/// The instance whose artifact writes result `key`.
fn writer(view: &RunView, key: &str) -> String {
    view.outcome
        .artifacts
        .iter()
        .find(|(_, a)| a.results.contains_key(key))
        .map(|(id, _)| id.clone())
        .unwrap_or_else(|| key.to_string())
}

/// The paper's values per species: B (10⁻¹⁶ J m), Lc ± ΔLc (µm), η, f, number of events.
struct PaperSpecies {
    b: (f64, f64),
    lc: (f64, f64),
    eta: (f64, f64),
    f: (f64, f64),
    events: f64,
}

fn paper_species(id: &str) -> Option<PaperSpecies> {
    match id {
        "oscillatoria_lutea" => Some(PaperSpecies {
            b: (1.4, 0.4),
            lc: (161.0, 35.0),
            eta: (0.6, 0.4),
            f: (1.0, 0.6),
            events: 388.0,
        }),
        "kamptonema_animale" => Some(PaperSpecies {
            b: (1.0, 0.3),
            lc: (148.0, 18.0),
            eta: (0.8, 0.6),
            f: (1.0, 0.6),
            events: 280.0,
        }),
        _ => None,
    }
}

fn pm(v: (f64, f64)) -> Option<Value> {
    Some(Value::with_error(v.0, v.1))
}

/// Median ± half the inter-quartile distance, scaled.
fn quart(q: &Quartiles, scale: f64) -> Option<Value> {
    Some(Value::with_error(
        q.median / scale,
        (q.q3 - q.q1) / 2.0 / scale,
    ))
}

/// All rows for this run; rows whose reproduced value the run did not compute are left out.
pub fn rows(view: &RunView, truth: Option<&SyntheticTruth>) -> Vec<NumberRow> {
    let r = view.results;
    let mut rows = Vec::new();
    let push = |rows: &mut Vec<NumberRow>,
                quantity: String,
                unit: &str,
                paper: Option<Value>,
                reproduced: Option<Value>,
                truth: Option<Value>,
                key: &str| {
        if reproduced.is_some() {
            rows.push(NumberRow {
                quantity,
                unit: unit.into(),
                paper,
                reproduced,
                synthetic_truth: truth,
                provenance_step: writer(view, key),
            });
        }
    };
    let k = "theory.critical_gamma";
    push(
        &mut rows,
        "Critical activity Γc (smallest root)".into(),
        "–",
        Some(Value::exact(30.5722)),
        get(r, k).map(Value::exact),
        truth.map(|t| Value::exact(t.critical_gamma)),
        k,
    );
    let k = "theory.euler_column_prefactor";
    push(
        &mut rows,
        "Euler's heavy-column prefactor".into(),
        "–",
        Some(Value::exact(7.837)),
        get(r, k).map(Value::exact),
        None,
        k,
    );
    let k = "calibration.pipette_k_nN_per_um.value";
    push(
        &mut rows,
        "Pipette spring constant k (± SE)".into(),
        "nN/µm",
        pm((9.5, 0.3)),
        get(r, k)
            .map(|v| {
                Value::with_error(
                    v,
                    get(r, "calibration.pipette_k_nN_per_um.se").unwrap_or(f64::NAN),
                )
            })
            .filter(|v| v.plus_minus.is_some_and(f64::is_finite)),
        truth.map(|t| Value::with_error(t.pipette_k_nN_per_um, t.pipette_k_sd_nN_per_um)),
        k,
    );
    let k = "comparison.bending_modulus.p_value";
    push(
        &mut rows,
        "p-value, bending moduli of the two species".into(),
        "–",
        Some(Value::exact(6.87e-3)),
        get(r, k).map(Value::exact),
        None,
        k,
    );
    let names = view
        .engine
        .env
        .downcast_ref::<crate::dataset::Dataset>()
        .map(|d| {
            d.manifest
                .species
                .iter()
                .map(|s| {
                    (
                        s.id.clone(),
                        crate::pipeline::panels::panel::short_name(&s.name),
                    )
                })
                .collect::<Vec<_>>()
        })
        .unwrap_or_default();
    for (id, name) in &names {
        let paper = paper_species(id);
        let t: Option<&SpeciesTruth> = truth.and_then(|t| t.species.iter().find(|s| &s.id == id));
        let key = |q: &str| format!("species.{id}.{q}");
        // median ± half IQR from results
        let half_iqr = |base: &str, lo: &str, hi: &str, scale: f64| {
            let m = get(r, &key(&format!("{base}.median")))?;
            let a = get(r, &key(&format!("{base}.{lo}")))?;
            let b = get(r, &key(&format!("{base}.{hi}")))?;
            Some(Value::with_error(m / scale, (b - a) / 2.0 / scale))
        };
        push(
            &mut rows,
            format!("Bending modulus B, {name} (median ± half IQR)"),
            "10⁻¹⁶ J m",
            paper.as_ref().and_then(|p| pm(p.b)),
            half_iqr("bending_modulus_Jm", "q1", "q3", 1e-16),
            t.and_then(|t| quart(&t.bending_modulus_Jm, 1e-16)),
            &key("bending_modulus_Jm.median"),
        );
        let lc = get(r, &key("critical_length_um.median")).and_then(|m| {
            get(r, &key("critical_length_um.width")).map(|w| Value::with_error(m, w))
        });
        push(
            &mut rows,
            format!("Critical length Lc ± ΔLc, {name}"),
            "µm",
            paper.as_ref().and_then(|p| pm(p.lc)),
            lc,
            t.map(|t| Value::with_error(t.critical_length_um.median, t.critical_length_um.width)),
            &key("critical_length_um.median"),
        );
        push(
            &mut rows,
            format!("Collision events, {name}"),
            "–",
            paper.as_ref().map(|p| Value::exact(p.events)),
            get(r, &key("critical_length_um.n_events")).map(Value::exact),
            t.map(|t| Value::exact(t.n_collision_events as f64)),
            &key("critical_length_um.n_events"),
        );
        push(
            &mut rows,
            format!("Friction η, {name} (median ± half IQR)"),
            "nN s/µm²",
            paper.as_ref().and_then(|p| pm(p.eta)),
            half_iqr("friction_nNs_per_um2", "q25", "q75", 1.0),
            t.and_then(|t| quart(&t.friction_nNs_per_um2, 1.0)),
            &key("friction_nNs_per_um2.median"),
        );
        push(
            &mut rows,
            format!("Active force density f, {name} (median ± half IQR)"),
            "nN/µm",
            paper.as_ref().and_then(|p| pm(p.f)),
            half_iqr("active_force_nN_per_um", "q25", "q75", 1.0),
            t.and_then(|t| quart(&t.active_force_nN_per_um, 1.0)),
            &key("active_force_nN_per_um.median"),
        );
        for (q, label, unit) in [
            ("n", "Profile fits, number of events", "–"),
            ("active_force_median", "Profile fits, median f", "nN/µm"),
            ("friction_median", "Profile fits, median η", "nN s/µm²"),
        ] {
            let k = key(&format!("profile_fits.{q}"));
            push(
                &mut rows,
                format!("{label}, {name}"),
                unit,
                None,
                get(r, &k).map(Value::exact),
                None,
                &k,
            );
        }
    }
    let k = "simulation.bead_chain.analytic_lc_sigma";
    push(
        &mut rows,
        "Bead chain: analytic Lc".into(),
        "σ",
        Some(Value::exact(62.37)),
        get(r, k).map(Value::exact),
        None,
        k,
    );
    let k = "simulation.bead_chain.threshold_lc_sigma";
    push(
        &mut rows,
        "Bead chain: numerical buckling threshold".into(),
        "σ",
        None,
        get(r, k).map(Value::exact),
        None,
        k,
    );
    let ratio = get(r, k).and_then(|t| {
        get(r, "simulation.bead_chain.analytic_lc_sigma").map(|a| Value::exact(t / a))
    });
    push(
        &mut rows,
        "Bead chain: threshold / analytic Lc (paper: reproduced, ≈ 1)".into(),
        "–",
        Some(Value::exact(1.0)),
        ratio,
        None,
        k,
    );
    let k = "simulation.bead_chain.growth_zero_lc_sigma";
    push(
        &mut rows,
        "Bead chain: zero of the measured growth rate".into(),
        "σ",
        None,
        get(r, k).map(Value::exact),
        None,
        k,
    );
    rows
}
