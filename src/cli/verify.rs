//! `buckle verify`: recompute everything into a private empty cache (or, with `--reuse-cache`,
//! reuse the project's), then compare results.json with the committed
//! `reports/reference/results.json` under the per-key tolerances written there.
//!
//! Reference format: `{"tolerances": {"default": {"rel": r, "abs": a}, "keys": {"pattern":
//! {"rel": r, "abs": a}}}, "results": {…same shape as results.json…}}`. A pattern is a dotted
//! key where `*` stands for one segment; the most specific (fewest `*`) matching pattern wins.
//! A number passes when |actual − ref| ≤ abs + rel·|ref|; strings and booleans must be equal;
//! keys missing on either side are drift (new keys are blessed deliberately, with `--bless`).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::run::{execute, finish};
use super::{App, Common};
use crate::error::{Error, Result};
use crate::workflow::cache::atomic_write;
use crate::workflow::results::flatten;

#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Tolerance {
    #[serde(default)]
    pub rel: f64,
    #[serde(default)]
    pub abs: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Tolerances {
    pub default: Tolerance,
    #[serde(default)]
    pub keys: BTreeMap<String, Tolerance>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Reference {
    pub tolerances: Tolerances,
    pub results: Value,
}

fn matches(pattern: &str, key: &str) -> bool {
    let p: Vec<&str> = pattern.split('.').collect();
    let k: Vec<&str> = key.split('.').collect();
    p.len() == k.len() && p.iter().zip(&k).all(|(a, b)| *a == "*" || a == b)
}

impl Tolerances {
    pub fn for_key(&self, key: &str) -> Tolerance {
        self.keys
            .iter()
            .filter(|(p, _)| matches(p, key))
            .min_by_key(|(p, _)| p.matches('*').count())
            .map(|(_, t)| *t)
            .unwrap_or(self.default)
    }
}

/// One line of the drift table.
#[derive(Debug, Clone, PartialEq)]
pub struct Drift {
    pub key: String,
    pub reference: String,
    pub actual: String,
    pub allowed: String,
}

/// Compare `actual` (a results document) with `reference`.
pub fn compare(reference: &Reference, actual: &Value) -> Vec<Drift> {
    let want = flatten(&reference.results);
    let got = flatten(actual);
    let mut drifts = Vec::new();
    for (k, w) in &want {
        let tol = reference.tolerances.for_key(k);
        let allowed = format!("abs {:e} + rel {:e}", tol.abs, tol.rel);
        match got.get(k) {
            None => drifts.push(Drift {
                key: k.clone(),
                reference: w.to_string(),
                actual: "(missing)".into(),
                allowed,
            }),
            Some(g) => {
                let ok = match (w.as_f64(), g.as_f64()) {
                    (Some(a), Some(b)) => (a - b).abs() <= tol.abs + tol.rel * a.abs(),
                    _ => w == g,
                };
                if !ok {
                    drifts.push(Drift {
                        key: k.clone(),
                        reference: w.to_string(),
                        actual: g.to_string(),
                        allowed,
                    });
                }
            }
        }
    }
    for (k, g) in &got {
        if !want.contains_key(k) {
            drifts.push(Drift {
                key: k.clone(),
                reference: "(absent)".into(),
                actual: g.to_string(),
                allowed: "new key: bless it".into(),
            });
        }
    }
    drifts
}

/// Recompute everything — into a private, empty cache unless `reuse_cache` — and compare (or,
/// with `bless`, rewrite the reference values).
pub fn verify(app: App, common: &Common, bless: bool, reuse_cache: bool) -> Result<i32> {
    // Removed when verify returns; the project's own cache is never touched.
    let private = if reuse_cache || common.cache_dir.is_some() {
        None
    } else {
        Some(
            tempfile::Builder::new()
                .prefix("buckle-verify-")
                .tempdir()?,
        )
    };
    let mut common = common.clone();
    if let Some(dir) = &private {
        common.cache_dir = Some(dir.path().to_path_buf());
        eprintln!(
            "buckle: verify recomputes into an empty cache ({}; --reuse-cache to reuse the project's)",
            dir.path().display()
        );
    }
    let common = &common;
    let (project, engine, outcome) = execute(app, common, &[], &crate::workflow::Local)?;
    let code = finish(app, &project, &engine, outcome, &[])?;
    if code != 0 {
        return Ok(code);
    }
    let results_path = project.reports_dir.join("results.json");
    let actual: Value = read_json(&results_path)?;
    let ref_path = project.reports_dir.join("reference").join("results.json");
    if bless {
        let tolerances = match std::fs::read(&ref_path) {
            Ok(bytes) => {
                serde_json::from_slice::<Reference>(&bytes)
                    .map_err(|e| Error::input(format!("{}: {e}", ref_path.display())))?
                    .tolerances
            }
            Err(_) => Tolerances {
                default: Tolerance {
                    rel: 1e-9,
                    abs: 1e-12,
                },
                keys: BTreeMap::new(),
            },
        };
        let r = Reference {
            tolerances,
            results: actual,
        };
        let mut text =
            serde_json::to_string_pretty(&r).map_err(|e| Error::failed(e.to_string()))?;
        text.push('\n');
        atomic_write(&ref_path, text.as_bytes())?;
        eprintln!("buckle: blessed {}", ref_path.display());
        return Ok(0);
    }
    let bytes = std::fs::read(&ref_path)
        .map_err(|e| Error::input(format!("{}: {e}", ref_path.display())))?;
    let reference: Reference = serde_json::from_slice(&bytes)
        .map_err(|e| Error::input(format!("{}: {e}", ref_path.display())))?;
    let drifts = compare(&reference, &actual);
    if drifts.is_empty() {
        println!(
            "verify: {} keys match {}",
            flatten(&actual).len(),
            ref_path.display()
        );
        return Ok(0);
    }
    println!(
        "{:<60} {:>24} {:>24}  allowed",
        "key", "reference", "actual"
    );
    for d in &drifts {
        println!(
            "{:<60} {:>24} {:>24}  {}",
            d.key, d.reference, d.actual, d.allowed
        );
    }
    Err(Error::drift(format!(
        "{} result(s) drifted from {}",
        drifts.len(),
        ref_path.display()
    )))
}

fn read_json(path: &std::path::Path) -> Result<Value> {
    let bytes =
        std::fs::read(path).map_err(|e| Error::failed(format!("{}: {e}", path.display())))?;
    serde_json::from_slice(&bytes).map_err(|e| Error::failed(format!("{}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn reference() -> Reference {
        Reference {
            tolerances: Tolerances {
                default: Tolerance {
                    rel: 1e-9,
                    abs: 0.0,
                },
                keys: BTreeMap::from([(
                    "s.*.lc".to_string(),
                    Tolerance {
                        rel: 0.01,
                        abs: 0.0,
                    },
                )]),
            },
            results: json!({"g": {"gamma": 30.5722}, "s": {"a": {"lc": 100.0}}, "t": "mw"}),
        }
    }

    #[test]
    fn equal_results_pass_and_perturbed_ones_drift() {
        let r = reference();
        assert!(compare(&r, &r.results).is_empty());
        let within = json!({"g": {"gamma": 30.5722}, "s": {"a": {"lc": 100.5}}, "t": "mw"});
        assert!(compare(&r, &within).is_empty(), "1 % tolerance on s.*.lc");
        let off = json!({"g": {"gamma": 30.5723}, "s": {"a": {"lc": 100.0}}, "t": "mw"});
        let d = compare(&r, &off);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].key, "g.gamma");
    }

    #[test]
    fn missing_new_and_changed_strings_are_drift() {
        let r = reference();
        let got = json!({"g": {"gamma": 30.5722}, "s": {"a": {"lc": 100.0}}, "t": "welch", "x": 1});
        let keys: Vec<String> = compare(&r, &got).into_iter().map(|d| d.key).collect();
        assert_eq!(keys, vec!["t".to_string(), "x".to_string()]);
    }
}
