//! Step kinds: the Rust types that a `kind:` in workflow.yaml names.
//!
//! A kind is a small trait, in the spirit of argmin's `CostFunction`: it separates *what* a step
//! computes (its typed parameters, the data files it reads, its typed output) from *how* the
//! engine schedules, caches and seeds it. The engine only sees the object-safe [`DynKind`],
//! which [`Registry::register`] derives from a [`StepKind`].
//!
//! ```
//! use buckle::workflow::{StepKind, StepContext, StepOutput, Registry};
//! use serde::{Deserialize, Serialize};
//!
//! /// Doubles a number: the smallest possible step.
//! struct Double;
//! #[derive(Serialize, Deserialize)]
//! #[serde(deny_unknown_fields)]
//! struct DoubleParams { x: f64 }
//! impl StepKind for Double {
//!     type Params = DoubleParams;
//!     type Output = f64;
//!     const NAME: &'static str = "double";
//!     const VERSION: u32 = 1;
//!     fn run(p: &DoubleParams, _ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
//!         Ok(StepOutput::new(2.0 * p.x))
//!     }
//! }
//! let mut registry = Registry::default();
//! registry.register::<Double>();
//! assert!(registry.get("double").is_some());
//! ```

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::artifact::{Artifact, LazyTable, Measurements, Table};
use super::code;
use super::context::StepContext;
use super::key::CodePrefix;
use crate::error::{Error, Result};

/// What a step returns: its typed record plus optional tables, result keys and notes.
pub struct StepOutput<T> {
    pub record: T,
    /// Entries for `results.json`, dotted keys (`species.x.critical_length_um.median`).
    pub results: BTreeMap<String, Value>,
    /// Large numeric tables, stored as Parquet.
    pub tables: BTreeMap<String, LazyTable>,
    /// Remarks for the report (skipped species, warnings of a fit).
    pub notes: Vec<String>,
    /// Measurements of the computation itself (wall times): kept out of the cached entry so
    /// equal inputs give byte-identical entries; they go to the run record instead.
    pub measurements: BTreeMap<String, Value>,
}

impl<T> StepOutput<T> {
    pub fn new(record: T) -> Self {
        StepOutput {
            record,
            results: BTreeMap::new(),
            tables: BTreeMap::new(),
            notes: vec![],
            measurements: BTreeMap::new(),
        }
    }
    /// Add one `results.json` entry.
    pub fn result(mut self, key: impl Into<String>, value: impl Serialize) -> Self {
        let v = serde_json::to_value(value).unwrap_or(Value::Null);
        self.results.insert(key.into(), v);
        self
    }
    /// Add one measurement (not cached with the result; see [`StepOutput::measurements`]).
    pub fn measure(mut self, name: impl Into<String>, value: impl Serialize) -> Self {
        let v = serde_json::to_value(value).unwrap_or(Value::Null);
        self.measurements.insert(name.into(), v);
        self
    }
    pub fn note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }
    pub fn table(mut self, name: impl Into<String>, table: Table) -> Self {
        self.tables.insert(name.into(), LazyTable::ready(table));
        self
    }
    /// A table built only when something reads it (`LazyTable`): for a large table derived
    /// from the record, which a forced rerun of a cached entry would build for nothing.
    pub fn table_deferred(
        mut self,
        name: impl Into<String>,
        build: impl FnOnce() -> Result<Table> + Send + 'static,
    ) -> Self {
        let table = LazyTable::deferred(move || build().map_err(|e| e.to_string()));
        self.tables.insert(name.into(), table);
        self
    }
}

/// A step type. Implement this; register it with [`Registry::register`].
pub trait StepKind: Send + Sync + 'static {
    /// Typed parameters; derive `Deserialize` with `#[serde(deny_unknown_fields)]`.
    type Params: Serialize + DeserializeOwned + Send + Sync + 'static;
    /// Typed output record, stored as JSON in the cache and read back by dependants.
    type Output: Serialize + DeserializeOwned + Send + Sync + 'static;
    /// The name used as `kind:` in workflow.yaml.
    const NAME: &'static str;
    /// A manual override, part of every cache key. Keys already follow the code (the
    /// fingerprints of the modules the kind uses, see `workflow::code`); bump this only for a
    /// change those cannot see (a trait impl in a module nothing names, an external file).
    const VERSION: u32;
    /// Rough wall seconds of one instance, the scheduler's weight for a step that has never
    /// been timed (a first run; afterwards the measured time from the run records counts).
    /// It orders work, nothing else: a wrong figure costs time, never a result.
    const EXPECTED_S: f64 = 0.05;
    /// Data files (relative to the data directory) that this step reads, for the cache key.
    /// `species` is the fan-out species, if any.
    fn reads(_params: &Self::Params, _species: Option<&str>) -> Vec<String> {
        Vec::new()
    }
    /// Bounds the params' values must keep beyond their types (a replicate count a run can
    /// finish), checked where the workflow is parsed and for every `--set`: the message names
    /// the parameter and its range (see [`bounded`]).
    fn check(_params: &Self::Params) -> std::result::Result<(), String> {
        Ok(())
    }
    /// Compute. Everything random must come from `ctx.rng()`.
    fn run(params: &Self::Params, ctx: &StepContext) -> Result<StepOutput<Self::Output>>;
}

/// `Err("name = v is out of range lo..=hi")` unless `lo <= v <= hi`.
pub fn bounded<T: PartialOrd + std::fmt::Display>(
    name: &str,
    value: T,
    range: std::ops::RangeInclusive<T>,
) -> std::result::Result<(), String> {
    if range.contains(&value) {
        Ok(())
    } else {
        Err(format!(
            "{name} = {value} is out of range {}..={}",
            range.start(),
            range.end()
        ))
    }
}

/// `Err("a = x must lie below b = y")` unless `x < y`: two parameters that bound one range.
pub fn below(a: &str, x: f64, b: &str, y: f64) -> std::result::Result<(), String> {
    if x < y {
        Ok(())
    } else {
        Err(format!("{a} = {x} must lie below {b} = {y}"))
    }
}

/// [`bounded`] for every element of a list, whose length must be in `1..=max_len` (each element
/// costs a run of its own: a list is a memory-heavy parameter too).
pub fn bounded_each<T: PartialOrd + std::fmt::Display + Copy>(
    name: &str,
    values: &[T],
    max_len: usize,
    range: std::ops::RangeInclusive<T>,
) -> std::result::Result<(), String> {
    bounded(&format!("{name} (its length)"), values.len(), 1..=max_len)?;
    for (i, v) in values.iter().enumerate() {
        bounded(&format!("{name}[{i}]"), *v, range.clone())?;
    }
    Ok(())
}

/// The object-safe face of a [`StepKind`], as the engine stores it.
pub trait DynKind: Send + Sync {
    fn name(&self) -> &'static str;
    fn version(&self) -> u32;
    /// Parse params from the workflow file, keeping the YAML parser's line/column in errors.
    fn parse_params(
        &self,
        d: &mut dyn erased_serde::Deserializer<'_>,
    ) -> std::result::Result<Value, erased_serde::Error>;
    /// Validate params given as JSON (defaults, `--set` overrides); returns the canonical form.
    fn check_params(&self, params: &Value) -> std::result::Result<Value, String>;
    fn reads(&self, params: &Value, species: Option<&str>) -> Vec<String>;
    /// [`StepKind::EXPECTED_S`].
    fn expected_s(&self) -> f64;
    /// Source file → fingerprint of every library module the kind's code uses (its type's
    /// modules and their transitive imports); empty for kinds defined outside this crate.
    fn code(&self) -> BTreeMap<String, String>;
    /// [`Self::code`] as a key prefix (`key::CodePrefix`), made once per registered kind: the
    /// map is a function of the kind's type alone (fingerprints compiled in), and building
    /// and hashing it for each kind in each plan was a sixth of `buckle plan` (issue 16).
    fn code_prefix(&self) -> &CodePrefix;
    fn run(&self, params: &Value, ctx: &StepContext) -> Result<Artifact>;
}

struct Registered<K> {
    code: OnceLock<CodePrefix>,
    kind: std::marker::PhantomData<K>,
}

/// Canonical params are JSON, which has no NaN or infinity: serde_json would quietly write
/// `.nan` as `null`, read back as "absent". Such values are refused instead.
pub(crate) fn reject_non_finite(v: &serde_yaml::Value) -> std::result::Result<(), String> {
    match v {
        serde_yaml::Value::Number(n) if n.as_f64().is_some_and(|x| !x.is_finite()) => {
            Err(format!("non-finite number {n} is not a valid parameter"))
        }
        serde_yaml::Value::Sequence(s) => s.iter().try_for_each(reject_non_finite),
        serde_yaml::Value::Mapping(m) => m.values().try_for_each(reject_non_finite),
        serde_yaml::Value::Tagged(t) => reject_non_finite(&t.value),
        _ => Ok(()),
    }
}

fn typed<K: StepKind>(params: &Value) -> std::result::Result<K::Params, String> {
    K::Params::deserialize(params).map_err(|e| e.to_string())
}

impl<K: StepKind> DynKind for Registered<K> {
    fn name(&self) -> &'static str {
        K::NAME
    }
    fn version(&self) -> u32 {
        K::VERSION
    }
    fn parse_params(
        &self,
        d: &mut dyn erased_serde::Deserializer<'_>,
    ) -> std::result::Result<Value, erased_serde::Error> {
        let p: K::Params = erased_serde::deserialize(d)?;
        K::check(&p).map_err(serde::de::Error::custom)?;
        let yaml = serde_yaml::to_value(&p).map_err(serde::de::Error::custom)?;
        reject_non_finite(&yaml).map_err(serde::de::Error::custom)?;
        serde_json::to_value(&p).map_err(serde::de::Error::custom)
    }
    fn check_params(&self, params: &Value) -> std::result::Result<Value, String> {
        let p = typed::<K>(params)?;
        K::check(&p)?;
        serde_json::to_value(&p).map_err(|e| e.to_string())
    }
    fn expected_s(&self) -> f64 {
        K::EXPECTED_S
    }

    fn reads(&self, params: &Value, species: Option<&str>) -> Vec<String> {
        match typed::<K>(params) {
            Ok(p) => K::reads(&p, species),
            Err(_) => Vec::new(),
        }
    }
    fn code(&self) -> BTreeMap<String, String> {
        code::closure_files(&code::modules_of_type(std::any::type_name::<K>()))
    }
    fn code_prefix(&self) -> &CodePrefix {
        self.code
            .get_or_init(|| CodePrefix::new(Arc::new(self.code())))
    }
    fn run(&self, params: &Value, ctx: &StepContext) -> Result<Artifact> {
        let p = typed::<K>(params).map_err(|e| Error::input(format!("params: {e}")))?;
        let out = K::run(&p, ctx)?;
        let record = serde_json::to_value(&out.record)
            .map_err(|e| Error::failed(format!("output not serialisable: {e}")))?;
        Ok(Artifact {
            kind: K::NAME.to_string(),
            record,
            results: out.results,
            tables: out.tables,
            notes: out.notes,
            // the run id is stamped by the scheduler
            measurements: (!out.measurements.is_empty()).then(|| Measurements {
                run_id: String::new(),
                values: out.measurements,
            }),
        })
    }
}

/// Step kinds by name.
#[derive(Default, Clone)]
pub struct Registry {
    kinds: BTreeMap<&'static str, Arc<dyn DynKind>>,
}

impl Registry {
    pub fn register<K: StepKind>(&mut self) -> &mut Self {
        self.kinds.insert(
            K::NAME,
            Arc::new(Registered::<K> {
                code: OnceLock::new(),
                kind: std::marker::PhantomData,
            }),
        );
        self
    }
    pub fn get(&self, name: &str) -> Option<&Arc<dyn DynKind>> {
        self.kinds.get(name)
    }
    pub fn names(&self) -> Vec<&'static str> {
        self.kinds.keys().copied().collect()
    }
}

// The typed face of a step's inputs needs `StepKind`, which in turn names `StepContext` in its
// `run`: defining these methods here keeps `context` free of `kind` (no import cycle).
impl StepContext {
    /// The typed record of the input `step` (or `step/<my species>`), produced by kind `K`.
    pub fn input<K: StepKind>(&self, step: &str) -> Result<K::Output> {
        let (id, a) = self.find(step).ok_or_else(|| {
            Error::failed(format!(
                "{}: no input '{step}' (add it to needs)",
                self.instance
            ))
        })?;
        decode::<K>(id, a)
    }

    /// All fanned-out inputs `step/<species>`, in species order of the manifest.
    pub fn inputs<K: StepKind>(&self, step: &str) -> Result<Vec<(String, K::Output)>> {
        let prefix = format!("{step}/");
        let mut out = Vec::new();
        for (id, a) in &self.inputs {
            if let Some(sp) = id.strip_prefix(&prefix) {
                out.push((sp.to_string(), decode::<K>(id, a)?));
            }
        }
        Ok(out)
    }
}

fn decode<K: StepKind>(id: &str, a: &Artifact) -> Result<K::Output> {
    if a.kind != K::NAME {
        return Err(Error::failed(format!(
            "input {id} was produced by kind '{}', expected '{}'",
            a.kind,
            K::NAME
        )));
    }
    // Decode from a borrow: the profile library's record is megabytes, not worth a copy.
    K::Output::deserialize(&a.record)
        .map_err(|e| Error::failed(format!("input {id}: record does not decode: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Named by a module of this crate (its type parameter's), so it has a code map.
    struct Probe<T>(std::marker::PhantomData<T>);
    impl StepKind for Probe<crate::workflow::plan::State> {
        type Params = serde_json::Value;
        type Output = f64;
        const NAME: &'static str = "probe";
        const VERSION: u32 = 1;
        fn run(_: &Self::Params, _: &StepContext) -> Result<StepOutput<f64>> {
            Ok(StepOutput::new(1.0))
        }
    }

    /// The code prefix is made once per registered kind (the same map, by pointer, on every
    /// call) and holds that kind's code map; a registry made anew makes its own.
    #[test]
    fn a_kinds_code_prefix_is_made_once_and_is_its_code() {
        type P = Probe<crate::workflow::plan::State>;
        let mut r = Registry::default();
        r.register::<P>();
        let kind = r.get("probe").expect("registered");
        let (a, b) = (kind.code_prefix().code(), kind.code_prefix().code());
        assert!(Arc::ptr_eq(&a, &b), "one map for every plan");
        assert_eq!(*a, kind.code(), "the kind's own code map");
        assert!(
            a.keys().any(|f| f.ends_with("workflow/plan.rs")),
            "the modules its type names, and their imports: {:?}",
            a.keys().collect::<Vec<_>>()
        );
        let mut fresh = Registry::default();
        fresh.register::<P>();
        let other = fresh.get("probe").expect("registered").code_prefix().code();
        assert!(
            !Arc::ptr_eq(&a, &other),
            "a new registry's kind keeps its own"
        );
        assert_eq!(a, other);
    }
}
