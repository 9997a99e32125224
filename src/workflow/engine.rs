//! The engine's core: a parsed workflow bound to its species, cache and environment, with the
//! overrides (`--set`, `--force`) applied, and the plan it implies. Running lives in
//! [`super::run`], so the executors depend on this module and not the other way round.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::cache::{Cache, CacheLock};
use super::code;
use super::context::LazyEnv;
pub use super::context::{Env, EnvLoader};
use super::graph::Graph;
use super::kind::{self, Registry};
use super::plan::{self, PlanRow};
use super::spec::Spec;
use super::stat_cache::StatCache;
use super::suggest;
use crate::error::{Error, Result};

/// BLAKE3 over every file under `data_dir` (relative path and content hash, by the stat
/// cache), the source fingerprint and the toolchain: equal means the data validated before
/// are the same data, read by the same code.
fn data_fingerprint(data_dir: &Path, cache: &Cache) -> Result<String> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
        for e in std::fs::read_dir(dir)? {
            let p = e?.path();
            if p.is_dir() {
                walk(&p, out)?;
            } else {
                out.push(p);
            }
        }
        Ok(())
    }
    let mut files = Vec::new();
    if data_dir.is_dir() {
        walk(data_dir, &mut files)
            .map_err(|e| Error::input(format!("{}: {e}", data_dir.display())))?;
    }
    files.sort();
    let mut stat = StatCache::open(cache.root().join("stat.json"));
    let mut h = blake3::Hasher::new();
    h.update(code::source_fingerprint().as_bytes());
    h.update(code::toolchain().as_bytes());
    for f in &files {
        let hash = stat
            .hash(f)
            .map_err(|e| Error::input(format!("{}: {e}", f.display())))?
            .unwrap_or_default();
        let rel = f.strip_prefix(data_dir).unwrap_or(f);
        h.update(format!("{}\0{hash}\n", rel.display()).as_bytes());
    }
    stat.save();
    Ok(h.finalize().to_hex().to_string())
}

/// A parsed workflow bound to its species, cache and environment.
pub struct Engine {
    pub registry: Registry,
    pub spec: Spec,
    pub graph: Graph,
    pub cache: Cache,
    pub data_dir: PathBuf,
    /// What steps may read beyond their inputs (the validated dataset), by downcast: given,
    /// or loaded on first need by `loader` (a run whose steps read no data never loads it).
    env: LazyEnv,
    forced: BTreeSet<usize>,
    /// `--set` overrides as applied, `STEP.PARAM` → value: inputs, so they are recorded in
    /// the run record, the report and results.json (`provenance.overrides`).
    pub overrides: BTreeMap<String, serde_json::Value>,
    /// The cache lock, when the caller took it before binding (so the data were read under
    /// it); otherwise each run takes it for itself.
    lock: Option<CacheLock>,
    /// Where earlier run records are (`.buckle/runs`): the local scheduler reads the steps'
    /// last wall times from them to start the longest remaining path first.
    pub history: Option<PathBuf>,
    /// Keys already computed, by instance, with their parts: a targeted run plans its
    /// closure, then the whole workflow to widen its products (`run::widen`).
    keys: plan::KeyMemo,
}

impl Engine {
    /// Bind `spec` to the manifest's `species`, the cache at `cache_dir` and `data_dir`, with
    /// the environment `env`.
    pub fn new(
        registry: Registry,
        spec: Spec,
        species: &[String],
        cache_dir: PathBuf,
        data_dir: PathBuf,
        env: Env,
    ) -> Result<Engine> {
        let engine = Engine::lazy(registry, spec, species, cache_dir, data_dir, None)?;
        Ok(Engine {
            env: LazyEnv::ready(env),
            ..engine
        })
    }

    /// As [`Engine::new`], the environment loaded from `data_dir` by `loader` when first
    /// needed (see [`Engine::validate_data`] for checking the data up front).
    pub fn lazy(
        registry: Registry,
        spec: Spec,
        species: &[String],
        cache_dir: PathBuf,
        data_dir: PathBuf,
        loader: Option<EnvLoader>,
    ) -> Result<Engine> {
        let cache = Cache::open(cache_dir)?;
        let engine = Engine {
            registry,
            graph: Graph::default(),
            spec,
            cache,
            env: LazyEnv::new(loader, data_dir.clone()),
            data_dir,
            history: None,
            keys: plan::KeyMemo::default(),
            forced: BTreeSet::new(),
            overrides: BTreeMap::new(),
            lock: None,
        };
        // Invalid data are the more basic error: they are named before the workflow's graph
        // (which may need a species the data lack) is checked.
        engine.validate_data()?;
        let graph = Graph::build(&engine.spec, species)?;
        Ok(Engine { graph, ..engine })
    }

    /// The environment, loading it if need be.
    pub fn env(&self) -> Result<&Env> {
        self.env.get()
    }

    /// The environment as the steps get it: loaded by the first that asks.
    pub(crate) fn lazy_env(&self) -> LazyEnv {
        self.env.clone()
    }

    /// Refuse invalid data (exit 2, as a run would; done when the engine is bound), but only load and validate them when
    /// their content or the code changed since they last validated: the files' hashes come
    /// from the stat cache, and a marker per (data content, source fingerprint) records a
    /// pass. Returns whether the data were validated this time.
    pub fn validate_data(&self) -> Result<bool> {
        if !self.env.loads() || self.env.is_loaded() {
            return Ok(false);
        }
        let marker = self
            .cache
            .root()
            .join("validated")
            .join(data_fingerprint(&self.data_dir, &self.cache)?);
        if marker.is_file() {
            return Ok(false);
        }
        self.env()?;
        let _ = super::cache::atomic_write(&marker, b"valid\n");
        Ok(true)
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

    /// Let go of the cache lock now (if the engine holds it), not when the engine is dropped:
    /// for a caller that will not drop it (`cli::run`, about to exit).
    pub fn release_lock(&mut self) {
        self.lock = None;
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
        let Some(step) = self.spec.steps.iter().position(|s| s.id == step_id) else {
            let hint =
                suggest::did_you_mean(step_id, self.spec.steps.iter().map(|s| s.id.as_str()));
            return Err(Error::input(format!(
                "--set '{assignment}': no step '{step_id}'{hint}"
            )));
        };
        let step = &mut self.spec.steps[step];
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
        step.params = kind.check_params(&params).map_err(|e| {
            // The canonical params name every field: a misspelt one gets a suggestion.
            let first = path.split('.').next().unwrap_or(path);
            let known = step
                .params
                .as_object()
                .map(|m| m.keys().map(String::as_str));
            let hint = match known {
                Some(k) if step.params.get(first).is_none() => suggest::did_you_mean(first, k),
                _ => String::new(),
            };
            Error::input(format!("--set '{assignment}': {e}{hint}"))
        })?;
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
            &self.keys,
        )
    }
}
