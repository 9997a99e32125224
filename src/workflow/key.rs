//! Cache keys: a BLAKE3 hash over everything a step's result depends on.
//!
//! Key = H(kind, its manual version, canonical params, the instance's own seed, species, the
//! fingerprints of the source modules the kind's code uses and the toolchain (see
//! [`super::code`]), the keys of its inputs, the content hashes of the data files it reads).
//! The parts are kept, too, so that `plan` can say *what* changed, with values.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

/// JSON with object keys sorted at every level: one text per value, whatever map order a
/// dependency's serde_json features impose.
pub fn canonical_json(v: &Value) -> String {
    let mut out = String::new();
    write_canonical(v, &mut out);
    out
}

fn write_canonical(v: &Value, out: &mut String) {
    match v {
        Value::Object(m) => {
            let mut keys: Vec<&String> = m.keys().collect();
            keys.sort();
            out.push('{');
            for (i, k) in keys.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                out.push_str(&Value::String((*k).clone()).to_string());
                out.push(':');
                write_canonical(&m[*k], out);
            }
            out.push('}');
        }
        Value::Array(a) => {
            out.push('[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_canonical(x, out);
            }
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}

pub fn hash_hex(bytes: &[u8]) -> String {
    blake3::hash(bytes).to_hex().to_string()
}

/// The parts of a key, stored beside each instance's latest entry.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct KeyParts {
    pub kind: String,
    /// The kind's manual override (`StepKind::VERSION`), for changes the fingerprints miss.
    pub version: u32,
    /// Canonical parameters (kept whole, so `plan` can say which value changed).
    pub params: Value,
    /// The instance's own RNG seed (hex), derived from the workflow seed and the instance id:
    /// two instances with equal inputs but different ids draw different numbers.
    pub seed: String,
    pub species: Option<String>,
    /// Source file → token-level fingerprint, for every module the kind's code uses.
    pub code: BTreeMap<String, String>,
    /// rustc version and `Cargo.lock` hash.
    pub toolchain: String,
    /// input instance id → its key
    pub inputs: BTreeMap<String, String>,
    /// data file (relative) → content hash, or "absent"
    pub data: BTreeMap<String, String>,
}

/// Leaves of a JSON value as dotted paths with their values as text (`{"a": {"b": 1}}` →
/// `a.b = 1`), by the flattening results.json's keys use.
fn leaves(v: &Value) -> BTreeMap<String, String> {
    super::results::flatten(v)
        .into_iter()
        .map(|(k, v)| (k, v.to_string()))
        .collect()
}

/// `what: a, b` for the keys whose values differ (added and removed count as changed).
fn changed<'a>(
    now: &'a BTreeMap<String, String>,
    old: &'a BTreeMap<String, String>,
) -> Vec<&'a str> {
    let mut out: Vec<&str> = now
        .iter()
        .filter(|(k, v)| old.get(*k) != Some(*v))
        .map(|(k, _)| k.as_str())
        .collect();
    out.extend(
        old.keys()
            .filter(|k| !now.contains_key(*k))
            .map(String::as_str),
    );
    out.sort_unstable();
    out.dedup();
    out
}

impl KeyParts {
    pub fn key(&self) -> String {
        let v = serde_json::to_value(self).unwrap_or(Value::Null);
        hash_hex(canonical_json(&v).as_bytes())
    }

    /// Why `self` (now) differs from `old` (last run), naming what changed:
    /// `params: bootstrap 200 → 100; code: src/stats/logistic.rs; input: bending/x`.
    pub fn diff_reason(&self, old: &KeyParts) -> String {
        let mut why = Vec::new();
        if self.kind != old.kind {
            why.push(format!("kind: {} → {}", old.kind, self.kind));
        }
        if self.version != old.version {
            why.push(format!("version: {} → {}", old.version, self.version));
        }
        if self.params != old.params {
            let (now, was) = (leaves(&self.params), leaves(&old.params));
            let absent = "(unset)".to_string();
            let list: Vec<String> = changed(&now, &was)
                .into_iter()
                .map(|k| {
                    format!(
                        "{k} {} → {}",
                        was.get(k).unwrap_or(&absent),
                        now.get(k).unwrap_or(&absent)
                    )
                })
                .collect();
            why.push(format!("params: {}", list.join(", ")));
        }
        if self.seed != old.seed {
            why.push("seed: changed (workflow seed or instance id)".to_string());
        }
        let code = changed(&self.code, &old.code);
        if !code.is_empty() {
            why.push(format!("code: {}", code.join(", ")));
        }
        if self.toolchain != old.toolchain {
            why.push(format!("toolchain: {}", self.toolchain));
        }
        let data = changed(&self.data, &old.data);
        if !data.is_empty() {
            why.push(format!("data: {}", data.join(", ")));
        }
        let inputs = changed(&self.inputs, &old.inputs);
        if !inputs.is_empty() {
            why.push(format!("input: {}", inputs.join(", ")));
        }
        if why.is_empty() {
            why.push("dependencies changed".to_string());
        }
        why.join("; ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn canonical_json_sorts_keys_at_every_level() {
        let a = json!({"b": 1, "a": {"y": [1, {"d": 2, "c": 3}], "x": null}});
        assert_eq!(
            canonical_json(&a),
            r#"{"a":{"x":null,"y":[1,{"c":3,"d":2}]},"b":1}"#
        );
    }

    #[test]
    fn key_changes_with_each_part() {
        let base = KeyParts {
            kind: "k".into(),
            version: 1,
            params: json!({"bootstrap": 200, "bin_width_um": 20}),
            seed: "s".into(),
            species: None,
            code: BTreeMap::from([("src/a.rs".into(), "1".into())]),
            toolchain: "rustc".into(),
            inputs: BTreeMap::new(),
            data: BTreeMap::new(),
        };
        let mut other = base.clone();
        other.version = 2;
        assert_ne!(base.key(), other.key());
        let mut other = base.clone();
        other.data.insert("a.csv".into(), "h".into());
        assert_ne!(base.key(), other.key());
        assert_eq!(other.diff_reason(&base), "data: a.csv");
        let mut other = base.clone();
        other.seed = "t".into();
        assert_ne!(base.key(), other.key());
        let mut other = base.clone();
        other.params = json!({"bootstrap": 100, "bin_width_um": 20});
        assert_ne!(base.key(), other.key());
        assert_eq!(other.diff_reason(&base), "params: bootstrap 200 → 100");
        let mut other = base.clone();
        other.code.insert("src/a.rs".into(), "2".into());
        other.inputs.insert("bending/x".into(), "k".into());
        assert_eq!(other.diff_reason(&base), "code: src/a.rs; input: bending/x");
    }
}
