//! `results.json`: every step's dotted result keys merged into one nested, sorted document.

use std::collections::BTreeMap;

use serde_json::{Map, Value};

use super::run::RunOutcome;
use crate::error::{Error, Result};

/// Merge `species.x.critical_length_um.median`-style keys into nested objects. Two steps
/// claiming the same key, or a key that is both a number and an object, is a workflow bug.
pub fn merge(outcome: &RunOutcome) -> Result<Value> {
    let mut flat: BTreeMap<&str, (&str, &Value)> = BTreeMap::new();
    let decoded = outcome.artifacts.iter().map(|(id, a)| (id, &a.results));
    let summarised = outcome.summaries.iter().map(|(id, s)| (id, &s.results));
    for (id, results) in decoded.chain(summarised) {
        for (k, v) in results {
            if let Some((other, _)) = flat.insert(k.as_str(), (id.as_str(), v)) {
                return Err(Error::failed(format!(
                    "result key '{k}' is written by both {other} and {id}"
                )));
            }
        }
    }
    let mut root = Map::new();
    for (k, (id, v)) in flat {
        let parts: Vec<&str> = k.split('.').collect();
        let mut node = &mut root;
        for p in &parts[..parts.len() - 1] {
            let entry = node
                .entry(p.to_string())
                .or_insert_with(|| Value::Object(Map::new()));
            node = entry.as_object_mut().ok_or_else(|| {
                Error::failed(format!("result key '{k}' (from {id}) nests under a number"))
            })?;
        }
        let last = parts[parts.len() - 1];
        if node.contains_key(last) {
            return Err(Error::failed(format!(
                "result key '{k}' (from {id}) collides with a group"
            )));
        }
        node.insert(last.to_string(), v.clone());
    }
    Ok(sorted(Value::Object(root)))
}

/// Rebuild with keys inserted in sorted order, whatever map flavour serde_json was built with.
fn sorted(v: Value) -> Value {
    match v {
        Value::Object(m) => {
            let b: BTreeMap<String, Value> = m.into_iter().map(|(k, v)| (k, sorted(v))).collect();
            Value::Object(b.into_iter().collect())
        }
        Value::Array(a) => Value::Array(a.into_iter().map(sorted).collect()),
        other => other,
    }
}

/// Flatten a nested results document back to dotted keys (for `verify`).
pub fn flatten(v: &Value) -> BTreeMap<String, Value> {
    fn walk(prefix: &str, v: &Value, out: &mut BTreeMap<String, Value>) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&p, x, out);
                }
            }
            other => {
                out.insert(prefix.to_string(), other.clone());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk("", v, &mut out);
    out
}

/// Add the run's inputs that are not data: `provenance.overrides` (every `--set`, with its
/// value; `{}` when none). A step may not write `provenance.*` itself.
pub fn with_provenance(mut results: Value, overrides: &BTreeMap<String, Value>) -> Result<Value> {
    let Value::Object(root) = &mut results else {
        return Err(Error::failed("results are not an object"));
    };
    if root.contains_key("provenance") {
        return Err(Error::failed(
            "result key 'provenance' is reserved for the run's overrides",
        ));
    }
    let overrides: Map<String, Value> = overrides.clone().into_iter().collect();
    let mut p = Map::new();
    p.insert("overrides".into(), Value::Object(overrides));
    root.insert("provenance".into(), Value::Object(p));
    Ok(results)
}
