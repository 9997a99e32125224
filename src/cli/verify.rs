//! `buckle verify`: recompute everything into a private empty cache (or, with `--reuse-cache`,
//! reuse the project's), then compare results.json with the committed
//! `reports/reference/results.json` under the per-key tolerances written there.
//!
//! Reference format: `{"tolerances": {"default": {"rel": r, "abs": a}, "keys": {"pattern":
//! {"rel": r, "abs": a}}}, "results": {…same shape as results.json…}}`. A pattern is a dotted
//! key where `*` stands for one segment; the most specific (fewest `*`) matching pattern wins.
//! A number passes when |actual − ref| ≤ abs + rel·|ref|; strings and booleans must be equal;
//! keys missing on either side are drift (new keys are blessed deliberately, with `--bless`).
//!
//! The reference is a regression snapshot blessed from the code itself (not an independent
//! check: those are the tests). So that it still catches a change, the default tolerance may
//! have no absolute part (an `abs` of 1e-12 is 7000 times a bending modulus of 1.4e-16 J m)
//! and no tolerance may be looser than [`MAX_REL`]: a tenfold change of any non-zero value is
//! always drift (`every_value_times_ten_drifts` checks each key of the committed reference).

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

/// The loosest relative tolerance a reference may state (module doc).
pub const MAX_REL: f64 = 1e-3;

/// The tolerance a new reference gets: relative only.
pub const DEFAULT_TOLERANCE: Tolerance = Tolerance {
    rel: 1e-9,
    abs: 0.0,
};

impl Tolerances {
    /// Refuse tolerances that would let a real change pass (module doc).
    pub fn check(&self) -> std::result::Result<(), String> {
        if self.default.abs != 0.0 {
            return Err(format!(
                "tolerances.default.abs = {:e}: the default must be relative only (an absolute \
                 allowance swamps small quantities); give a per-key abs where one is meant",
                self.default.abs
            ));
        }
        let all = std::iter::once(("default", &self.default))
            .chain(self.keys.iter().map(|(k, t)| (k.as_str(), t)));
        for (name, t) in all {
            if !(t.rel.is_finite() && (0.0..=MAX_REL).contains(&t.rel)) {
                return Err(format!(
                    "tolerances {name}: rel = {:e} is outside 0..={MAX_REL:e}",
                    t.rel
                ));
            }
            if !(t.abs.is_finite() && t.abs >= 0.0) {
                return Err(format!(
                    "tolerances {name}: abs = {:e} is not a size",
                    t.abs
                ));
            }
        }
        Ok(())
    }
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
    crate::workflow::set_quiet(common.quiet);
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
    let (project, engine, mut outcome, mut record) =
        execute(app, common, &[], &crate::workflow::Local)?;
    let code = finish(
        app,
        &project,
        &engine,
        &mut outcome,
        &[],
        &(app.stamp)(&project.root),
        &mut record,
    );
    let saved = record.wait();
    let code = code.and_then(|c| saved.map(|()| c))?;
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
                default: DEFAULT_TOLERANCE,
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
    reference
        .tolerances
        .check()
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
                        rel: 1e-3,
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
        let within = json!({"g": {"gamma": 30.5722}, "s": {"a": {"lc": 100.05}}, "t": "mw"});
        assert!(compare(&r, &within).is_empty(), "0.1 % tolerance on s.*.lc");
        let off = json!({"g": {"gamma": 30.5723}, "s": {"a": {"lc": 100.0}}, "t": "mw"});
        let d = compare(&r, &off);
        assert_eq!(d.len(), 1);
        assert_eq!(d[0].key, "g.gamma");
    }

    /// Every number of `v` in turn multiplied by `factor`, with its dotted place.
    fn each_scaled(v: &Value, factor: f64) -> Vec<(String, Value)> {
        fn walk(
            v: &Value,
            path: String,
            root: &Value,
            factor: f64,
            out: &mut Vec<(String, Value)>,
        ) {
            match v {
                Value::Object(m) => {
                    for (k, x) in m {
                        let p = if path.is_empty() {
                            k.clone()
                        } else {
                            format!("{path}.{k}")
                        };
                        walk(x, p, root, factor, out);
                    }
                }
                Value::Array(a) => {
                    for (i, x) in a.iter().enumerate() {
                        walk(x, format!("{path}[{i}]"), root, factor, out);
                    }
                }
                Value::Number(n) if n.as_f64().is_some_and(|x| x != 0.0) => {
                    let mut changed = root.clone();
                    let mut node = &mut changed;
                    for part in path.split('.') {
                        let (name, index) = match part.split_once('[') {
                            Some((name, rest)) => {
                                (name, rest.trim_end_matches(']').parse::<usize>().ok())
                            }
                            None => (part, None),
                        };
                        node = &mut node[name];
                        if let Some(i) = index {
                            node = &mut node[i];
                        }
                    }
                    *node = json!(n.as_f64().unwrap_or(0.0) * factor);
                    out.push((path, changed));
                }
                _ => {}
            }
        }
        let mut out = Vec::new();
        walk(v, String::new(), v, factor, &mut out);
        out
    }

    /// Issue 20: with the committed reference's own tolerances, a tenfold change of any
    /// non-zero value (a zero stays zero) is drift. Fails if a default abs or a loose rel
    /// comes back.
    #[test]
    fn every_value_times_ten_drifts() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/reports/reference/results.json"
        );
        let bytes = std::fs::read(path).expect("committed reference");
        let reference: Reference = serde_json::from_slice(&bytes).expect("reference json");
        reference
            .tolerances
            .check()
            .expect("committed tolerances are allowed");
        assert!(compare(&reference, &reference.results).is_empty());
        let cases = each_scaled(&reference.results, 10.0);
        assert!(cases.len() > 50, "{} numbers", cases.len());
        for (place, changed) in cases {
            // compare() holds `actual` against the reference: scale the actual side
            assert!(
                !compare(&reference, &changed).is_empty(),
                "{place} x10 passed verify"
            );
        }
    }

    #[test]
    fn loose_or_absolute_default_tolerances_are_refused() {
        let mut t = reference().tolerances;
        assert!(t.check().is_ok());
        t.default.abs = 1e-12;
        assert!(t.check().unwrap_err().contains("relative only"));
        t.default.abs = 0.0;
        t.keys.insert("x".into(), Tolerance { rel: 0.5, abs: 0.0 });
        assert!(t.check().unwrap_err().contains("outside"));
    }

    #[test]
    fn missing_new_and_changed_strings_are_drift() {
        let r = reference();
        let got = json!({"g": {"gamma": 30.5722}, "s": {"a": {"lc": 100.0}}, "t": "welch", "x": 1});
        let keys: Vec<String> = compare(&r, &got).into_iter().map(|d| d.key).collect();
        assert_eq!(keys, vec!["t".to_string(), "x".to_string()]);
    }
}
