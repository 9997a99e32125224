//! Cache keys: a BLAKE3 hash over everything a step's result depends on.
//!
//! Key = H(kind, its manual version, canonical params, the instance's own seed, species, the
//! fingerprints of the source modules the kind's code uses and the toolchain (see
//! [`super::code`]), the keys of its inputs, the content hashes of the data files it reads).
//! The parts are kept, too, so that `plan` can say *what* changed, with values.

use std::collections::BTreeMap;
use std::sync::Arc;

use serde::{Deserialize, Serialize};
use serde_json::Value;

/// Source file → fingerprint, one map per kind shared by all its instances' [`KeyParts`]
/// (a kind's map names every module it uses transitively; cloning it per instance was a fifth
/// of planning).
pub type CodeMap = Arc<BTreeMap<String, String>>;

/// A [`CodeMap`] stored as the plain map it is (serde's `rc` feature, without turning it on
/// for every crate).
mod shared_map {
    use super::{BTreeMap, CodeMap, Deserialize, Serialize};
    use std::sync::Arc;

    pub fn serialize<S: serde::Serializer>(m: &CodeMap, s: S) -> Result<S::Ok, S::Error> {
        m.as_ref().serialize(s)
    }

    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<CodeMap, D::Error> {
        BTreeMap::deserialize(d).map(Arc::new)
    }
}

/// JSON with object keys sorted at every level: one text per value, whatever map order a
/// dependency's serde_json features impose.
pub fn canonical_json(v: &Value) -> String {
    let mut out = Vec::new();
    write_canonical(v, &mut out);
    // only JSON text is ever written, which is UTF-8
    String::from_utf8(out).unwrap_or_default()
}

/// A string as a JSON string literal (serde_json's escaping).
fn push_str_literal(s: &str, out: &mut Vec<u8>) {
    // writing into a Vec cannot fail
    let _ = serde_json::to_writer(&mut *out, s);
}

fn write_canonical(v: &Value, out: &mut Vec<u8>) {
    match v {
        Value::Object(m) => {
            let mut keys: Vec<&String> = m.keys().collect();
            keys.sort();
            out.push(b'{');
            for (i, k) in keys.iter().enumerate() {
                if i > 0 {
                    out.push(b',');
                }
                push_str_literal(k, out);
                out.push(b':');
                write_canonical(&m[*k], out);
            }
            out.push(b'}');
        }
        Value::Array(a) => {
            out.push(b'[');
            for (i, x) in a.iter().enumerate() {
                if i > 0 {
                    out.push(b',');
                }
                write_canonical(x, out);
            }
            out.push(b']');
        }
        other => {
            let _ = serde_json::to_writer(&mut *out, other);
        }
    }
}

/// A map of strings as canonical JSON (a `BTreeMap` iterates in sorted key order already).
fn write_string_map(m: &BTreeMap<String, String>, out: &mut Vec<u8>) {
    out.push(b'{');
    for (i, (k, v)) in m.iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        push_str_literal(k, out);
        out.push(b':');
        push_str_literal(v, out);
    }
    out.push(b'}');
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
    #[serde(with = "shared_map")]
    pub code: CodeMap,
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

/// The hash of a key's canonical bytes up to and including its code map, which comes first
/// and is most of them (~80 files): the same for every instance of a kind, so `plan` hashes it
/// once per kind and each instance only the rest ([`KeyParts::key_after`]; BLAKE3 fed in
/// pieces equals BLAKE3 of the whole, so the keys are the very same).
#[derive(Clone, Debug)]
pub struct CodePrefix {
    code: CodeMap,
    hasher: blake3::Hasher,
}

impl CodePrefix {
    pub fn new(code: CodeMap) -> Self {
        let mut bytes = Vec::with_capacity(8192);
        write_code_prefix(&code, &mut bytes);
        let mut hasher = blake3::Hasher::new();
        hasher.update(&bytes);
        CodePrefix { code, hasher }
    }

    /// The map, to put in the parts whose keys this prefix is for.
    pub fn code(&self) -> CodeMap {
        self.code.clone()
    }
}

fn write_code_prefix(code: &BTreeMap<String, String>, out: &mut Vec<u8>) {
    out.extend_from_slice(b"{\"code\":");
    write_string_map(code, out);
}

impl KeyParts {
    pub fn key(&self) -> String {
        hash_hex(&self.canonical())
    }

    /// [`KeyParts::key`], with the code map's part hashed already. Used only when `prefix`
    /// holds this very map (the same `Arc`); any other prefix is ignored and the key computed
    /// whole, so a mismatched prefix cannot give a wrong key.
    pub fn key_after(&self, prefix: &CodePrefix) -> String {
        if !Arc::ptr_eq(&self.code, &prefix.code) {
            return self.key();
        }
        let mut rest = Vec::with_capacity(512);
        self.write_after_code(&mut rest);
        let mut h = prefix.hasher.clone();
        h.update(&rest);
        h.finalize().to_hex().to_string()
    }

    /// `canonical_json(serde_json::to_value(self))`, written field by field in sorted order
    /// without the intermediate `Value`: planning a 100,000-step workflow spent a fifth of its
    /// time building and dropping those values. The bytes are the same (tested), so keys are.
    fn canonical(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(512);
        write_code_prefix(&self.code, &mut out);
        self.write_after_code(&mut out);
        out
    }

    /// The canonical bytes after the code map.
    fn write_after_code(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(b",\"data\":");
        write_string_map(&self.data, out);
        out.extend_from_slice(b",\"inputs\":");
        write_string_map(&self.inputs, out);
        out.extend_from_slice(b",\"kind\":");
        push_str_literal(&self.kind, out);
        out.extend_from_slice(b",\"params\":");
        write_canonical(&self.params, out);
        out.extend_from_slice(b",\"seed\":");
        push_str_literal(&self.seed, out);
        out.extend_from_slice(b",\"species\":");
        match &self.species {
            Some(s) => push_str_literal(s, out),
            None => out.extend_from_slice(b"null"),
        }
        out.extend_from_slice(b",\"toolchain\":");
        push_str_literal(&self.toolchain, out);
        out.extend_from_slice(format!(",\"version\":{}}}", self.version).as_bytes());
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

    /// The field-by-field writer against the definition it replaces: serialize to a `Value`,
    /// then canonical JSON (escapes, unicode, nesting, both species cases).
    #[test]
    fn direct_canonical_bytes_equal_the_value_route() {
        for species in [None, Some("k_animale-2".to_string())] {
            let parts = KeyParts {
                kind: "fig\"3\\b".into(),
                version: 7,
                params: json!({"z": [1.5, {"b": null, "a": "µm\n"}], "a": true, "n": -3}),
                seed: "00ff".into(),
                species,
                code: Arc::new(BTreeMap::from([
                    ("src/b.rs".into(), "2".into()),
                    ("src/a\tx.rs".into(), "1".into()),
                ])),
                toolchain: "rustc 1.89 (ü)".into(),
                inputs: BTreeMap::from([("logistic/x".into(), "abc".into())]),
                data: BTreeMap::new(),
            };
            let via_value = canonical_json(&serde_json::to_value(&parts).unwrap());
            assert_eq!(String::from_utf8(parts.canonical()).unwrap(), via_value);
        }
    }

    #[test]
    fn key_changes_with_each_part() {
        let base = KeyParts {
            kind: "k".into(),
            version: 1,
            params: json!({"bootstrap": 200, "bin_width_um": 20}),
            seed: "s".into(),
            species: None,
            code: Arc::new(BTreeMap::from([("src/a.rs".into(), "1".into())])),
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
        Arc::make_mut(&mut other.code).insert("src/a.rs".into(), "2".into());
        other.inputs.insert("bending/x".into(), "k".into());
        assert_eq!(other.diff_reason(&base), "code: src/a.rs; input: bending/x");
    }

    /// The key hashed after a per-kind prefix equals the key hashed whole, for parts sharing
    /// the prefix's map; parts with another map (even an equal one) get their own whole key.
    #[test]
    fn a_key_after_the_code_prefix_is_the_whole_key() {
        let code: CodeMap = Arc::new(
            (0..90)
                .map(|i| (format!("src/m{i}.rs"), format!("{i:064x}")))
                .collect(),
        );
        let prefix = CodePrefix::new(code.clone());
        let mut parts = KeyParts {
            kind: "bending".into(),
            version: 3,
            params: json!({"bootstrap": 200, "nested": {"b": [1, 2.5], "a": "µ\"m"}}),
            seed: "ab".into(),
            species: Some("oscillatoria_lutea".into()),
            code: prefix.code(),
            toolchain: "rustc 1.89".into(),
            inputs: BTreeMap::from([("calibration".into(), "k1".into())]),
            data: BTreeMap::from([("x/y.csv".into(), "h".into())]),
        };
        assert_eq!(parts.key_after(&prefix), parts.key());
        parts.species = None;
        parts.params = json!([]);
        assert_eq!(parts.key_after(&prefix), parts.key());
        let whole = parts.key();
        parts.code = Arc::new((*code).clone());
        assert_eq!(
            parts.key_after(&prefix),
            whole,
            "an equal map in another Arc"
        );
        Arc::make_mut(&mut parts.code).insert("src/new.rs".into(), "1".into());
        assert_ne!(
            parts.key_after(&prefix),
            whole,
            "another map: the prefix is not used"
        );
        assert_eq!(parts.key_after(&prefix), parts.key());
    }
}
