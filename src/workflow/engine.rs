//! The engine's core: a parsed workflow bound to its species, cache and environment, with the
//! overrides (`--set`, `--force`) applied, and the plan it implies. Running lives in
//! [`super::run`], so the executors depend on this module and not the other way round.

use std::any::Any;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Arc;

use super::cache::{Cache, CacheLock};
use super::graph::Graph;
use super::kind::{self, Registry};
use super::plan::{self, PlanRow};
use super::spec::Spec;
use crate::error::{Error, Result};

/// A parsed workflow bound to its species, cache and environment.
pub struct Engine {
    pub registry: Registry,
    pub spec: Spec,
    pub graph: Graph,
    pub cache: Cache,
    pub data_dir: PathBuf,
    /// What steps may read beyond their inputs (the validated dataset), by downcast.
    pub env: Arc<dyn Any + Send + Sync>,
    forced: BTreeSet<usize>,
    /// `--set` overrides as applied, `STEP.PARAM` → value: inputs, so they are recorded in
    /// the run record, the report and results.json (`provenance.overrides`).
    pub overrides: BTreeMap<String, serde_json::Value>,
    /// The cache lock, when the caller took it before binding (so the data were read under
    /// it); otherwise each run takes it for itself.
    lock: Option<CacheLock>,
}

impl Engine {
    /// Bind `spec` to the manifest's `species`, the cache at `cache_dir` and `data_dir`.
    pub fn new(
        registry: Registry,
        spec: Spec,
        species: &[String],
        cache_dir: PathBuf,
        data_dir: PathBuf,
        env: Arc<dyn Any + Send + Sync>,
    ) -> Result<Engine> {
        let graph = Graph::build(&spec, species)?;
        let cache = Cache::open(cache_dir)?;
        Ok(Engine {
            registry,
            spec,
            graph,
            cache,
            data_dir,
            env,
            forced: BTreeSet::new(),
            overrides: BTreeMap::new(),
            lock: None,
        })
    }

    /// Keep `lock` for the engine's lifetime: runs then do not take it again.
    pub fn holding(mut self, lock: Option<CacheLock>) -> Engine {
        self.lock = lock;
        self
    }

    /// Whether the engine already holds the cache lock.
    pub fn holds_lock(&self) -> bool {
        self.lock.is_some()
    }

    /// Apply `--set STEP.PARAM=VALUE` (VALUE is read as YAML: `3`, `0.5`, `true`, `[1, 2]`).
    pub fn set_param(&mut self, assignment: &str) -> Result<()> {
        let bad = || Error::input(format!("--set '{assignment}': expected STEP.PARAM=VALUE"));
        let (lhs, value) = assignment.split_once('=').ok_or_else(bad)?;
        let (step_id, path) = lhs.split_once('.').ok_or_else(bad)?;
        let value: serde_yaml::Value = serde_yaml::from_str(value)
            .map_err(|e| Error::input(format!("--set '{assignment}': value is not YAML: {e}")))?;
        kind::reject_non_finite(&value)
            .map_err(|e| Error::input(format!("--set '{assignment}': {e}")))?;
        let value = serde_json::to_value(&value)
            .map_err(|e| Error::input(format!("--set '{assignment}': {e}")))?;
        let step = self
            .spec
            .steps
            .iter_mut()
            .find(|s| s.id == step_id)
            .ok_or_else(|| Error::input(format!("--set '{assignment}': no step '{step_id}'")))?;
        let kind = self
            .registry
            .get(&step.kind)
            .ok_or_else(|| Error::input(format!("--set '{assignment}': unknown kind")))?;
        let mut params = step.params.clone();
        let mut slot = &mut params;
        for part in path.split('.') {
            if !slot.is_object() {
                *slot = serde_json::Value::Object(Default::default());
            }
            slot = slot
                .as_object_mut()
                .map(|m| m.entry(part.to_string()).or_insert(serde_json::Value::Null))
                .ok_or_else(bad)?;
        }
        *slot = value;
        step.params = kind
            .check_params(&params)
            .map_err(|e| Error::input(format!("--set '{assignment}': {e}")))?;
        // The value as the kind reads it (after its own canonicalisation).
        let applied = path
            .split('.')
            .try_fold(&step.params, |v, k| v.get(k))
            .cloned()
            .unwrap_or(serde_json::Value::Null);
        self.overrides.insert(lhs.to_string(), applied);
        Ok(())
    }

    /// Mark a step (all its instances) or one instance to be recomputed even if cached.
    pub fn force(&mut self, target: &str) -> Result<()> {
        let ids = self.graph.resolve(&self.spec, target)?;
        self.forced.extend(ids);
        Ok(())
    }

    /// Each closure instance's state, in topological order.
    pub fn plan(&self, targets: &[String]) -> Result<Vec<PlanRow>> {
        let closure = self.graph.closure(&self.spec, targets)?;
        plan::plan(
            &self.spec,
            &self.graph,
            &self.registry,
            &self.cache,
            &self.data_dir,
            &closure,
            &self.forced,
        )
    }
}
