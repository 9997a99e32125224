//! Cache keys: a BLAKE3 hash over everything a step's result depends on.
//!
//! Key = H(kind, kind version, canonical params, workflow seed, species, the keys of its
//! inputs, the content hashes of the data files it reads). The parts are kept, too, so that
//! `plan` can say *why* a step is stale.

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
    pub version: u32,
    pub params_hash: String,
    pub seed: u64,
    pub species: Option<String>,
    /// input instance id → its key
    pub inputs: BTreeMap<String, String>,
    /// data file (relative) → content hash, or "absent"
    pub data: BTreeMap<String, String>,
}

impl KeyParts {
    pub fn key(&self) -> String {
        let v = serde_json::to_value(self).unwrap_or(Value::Null);
        hash_hex(canonical_json(&v).as_bytes())
    }

    /// Why `self` (now) differs from `old` (last run), in a few words.
    pub fn diff_reason(&self, old: &KeyParts) -> String {
        let mut why = Vec::new();
        if self.kind != old.kind || self.version != old.version {
            why.push(format!(
                "kind {} v{} (was {} v{})",
                self.kind, self.version, old.kind, old.version
            ));
        }
        if self.params_hash != old.params_hash {
            why.push("params changed".to_string());
        }
        if self.seed != old.seed {
            why.push("seed changed".to_string());
        }
        for (f, h) in &self.data {
            if old.data.get(f) != Some(h) {
                why.push(format!("data {f} changed"));
            }
        }
        for (i, k) in &self.inputs {
            if old.inputs.get(i) != Some(k) {
                why.push(format!("input {i} changed"));
            }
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
            params_hash: "p".into(),
            seed: 1,
            species: None,
            inputs: BTreeMap::new(),
            data: BTreeMap::new(),
        };
        let mut other = base.clone();
        other.version = 2;
        assert_ne!(base.key(), other.key());
        let mut other = base.clone();
        other.data.insert("a.csv".into(), "h".into());
        assert_ne!(base.key(), other.key());
        assert!(other.diff_reason(&base).contains("data a.csv changed"));
    }
}
