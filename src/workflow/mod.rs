//! The workflow engine: a declared DAG of typed steps, content-addressed caching, demand-driven
//! parallel execution and per-step seeds. Nothing in here knows about cyanobacteria; the paper's
//! steps plug in as [`StepKind`]s (see `crate::pipeline`).

pub mod artifact;
pub mod cache;
pub mod context;
pub mod executor;
pub mod graph;
pub mod key;
pub mod kind;
pub mod memory;
pub mod plan;
mod progress;
pub mod record;
pub mod results;
pub mod scheduler;
pub mod seed;
pub mod slurm;
pub mod spec;

use std::any::Any;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

pub use artifact::{Artifact, Table};
pub use cache::Cache;
pub use context::StepContext;
pub use executor::{Executor, Local};
pub use graph::Graph;
pub use kind::{DynKind, Registry, StepKind, StepOutput};
pub use plan::{PlanRow, State};
pub use record::{Outcome, RunRecord, StepRecord};
pub use spec::Spec;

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
}

/// The outcome of [`Engine::run`].
pub struct RunOutcome {
    pub rows: Vec<PlanRow>,
    /// Instance id → artifact, for every instance of the closure that has one.
    pub artifacts: BTreeMap<String, Arc<Artifact>>,
    pub record: RunRecord,
    pub errors: Vec<Error>,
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
        })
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

    /// Run what `targets` need (all if empty) with `jobs` threads on this machine.
    pub fn run(&self, targets: &[String], jobs: usize) -> Result<RunOutcome> {
        self.run_with(targets, jobs, &Local)
    }

    /// Run what `targets` need with the given executor. Holds the cache lock throughout; the
    /// executor's jobs write entries without it (entries are keyed and renamed into place).
    pub fn run_with(
        &self,
        targets: &[String],
        jobs: usize,
        executor: &dyn Executor,
    ) -> Result<RunOutcome> {
        let t0 = Instant::now();
        let started_unix_s = SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| d.as_secs())
            .unwrap_or(0);
        let _lock = self.cache.lock()?;
        let rows = self.plan(targets)?;
        let mut available = BTreeMap::new();
        let mut to_run = BTreeSet::new();
        let mut records = Vec::new();
        let mut corrupt_entries = Vec::new();
        for r in &rows {
            if r.state != State::Fresh {
                to_run.insert(r.index);
                continue;
            }
            let t = Instant::now();
            match self.cache.load(&r.key) {
                Ok(a) => {
                    available.insert(r.index, Arc::new(a));
                    records.push(StepRecord {
                        id: r.id.clone(),
                        kind: r.parts.kind.clone(),
                        outcome: Outcome::Cached,
                        key: r.key.clone(),
                        wall_s: t.elapsed().as_secs_f64(),
                        peak_bytes: 0,
                        error: None,
                    });
                }
                Err(e) => {
                    let why = match e {
                        cache::LoadError::Missing => "entry vanished".to_string(),
                        cache::LoadError::Corrupt(why) => why,
                    };
                    eprintln!(
                        "buckle: cache entry of {} failed verification ({why}); recomputing",
                        r.id
                    );
                    self.cache.discard(&r.key);
                    corrupt_entries.push(format!("{}: {why}", r.id));
                    to_run.insert(r.index);
                }
            }
        }
        let exec = executor.execute(self, &rows, &to_run, available, jobs);
        records.extend(exec.records);
        records.sort_by(|a, b| a.id.cmp(&b.id));
        let artifacts = exec
            .artifacts
            .into_iter()
            .map(|(i, a)| (self.graph.instances[i].id.clone(), a))
            .collect();
        let record = RunRecord {
            started_unix_s,
            jobs,
            wall_s: t0.elapsed().as_secs_f64(),
            steps: records,
            corrupt_entries,
        };
        Ok(RunOutcome {
            rows,
            artifacts,
            record,
            errors: exec.errors,
        })
    }

    /// Run exactly one instance whose inputs are all cached: the body of a cluster job
    /// (`buckle run-step`). Takes no lock: the coordinating run holds it.
    pub fn run_step(&self, instance: &str, jobs: usize) -> Result<RunOutcome> {
        let &idx = self
            .graph
            .index
            .get(instance)
            .ok_or_else(|| Error::input(format!("run-step: no instance '{instance}'")))?;
        let t0 = Instant::now();
        let rows = self.plan(&[instance.to_string()])?;
        let mut available = BTreeMap::new();
        let mut records = Vec::new();
        let wanted: BTreeSet<usize> = self.graph.instances[idx]
            .needs
            .iter()
            .copied()
            .chain([idx])
            .collect();
        for r in rows.iter().filter(|r| wanted.contains(&r.index)) {
            if r.state != State::Fresh {
                if r.index == idx {
                    continue;
                }
                return Err(Error::failed(format!(
                    "run-step {instance}: input {} is not cached ({})",
                    r.id, r.reason
                )));
            }
            match self.cache.load(&r.key) {
                Ok(a) => {
                    available.insert(r.index, Arc::new(a));
                }
                Err(_) if r.index == idx => {}
                Err(_) => {
                    return Err(Error::failed(format!(
                        "run-step {instance}: input {} failed verification",
                        r.id
                    )));
                }
            }
        }
        let to_run: BTreeSet<usize> = if available.contains_key(&idx) {
            BTreeSet::new()
        } else {
            BTreeSet::from([idx])
        };
        let exec = Local.execute(self, &rows, &to_run, available, jobs);
        records.extend(exec.records);
        let artifacts = exec
            .artifacts
            .into_iter()
            .map(|(i, a)| (self.graph.instances[i].id.clone(), a))
            .collect();
        let record = RunRecord {
            started_unix_s: 0,
            jobs,
            wall_s: t0.elapsed().as_secs_f64(),
            steps: records,
            corrupt_entries: vec![],
        };
        Ok(RunOutcome {
            rows,
            artifacts,
            record,
            errors: exec.errors,
        })
    }
}
