//! Running a plan: load what is cached, hand the rest to an executor, collect the run record.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

use super::artifact::Artifact;
use super::cache;
use super::code;
use super::engine::Engine;
use super::executor::Executor;
use super::plan::{PlanRow, State};
use super::record::{Outcome, RunRecord, StepRecord, run_id};
use super::scheduler::Local;
use crate::error::{Error, Result};

/// The outcome of [`Engine::run`].
pub struct RunOutcome {
    pub rows: Vec<PlanRow>,
    /// Instance id → artifact, for every instance of the closure that has one.
    pub artifacts: BTreeMap<String, Arc<Artifact>>,
    pub record: RunRecord,
    pub errors: Vec<Error>,
}

impl Engine {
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
        let _lock = if self.holds_lock() {
            None
        } else {
            Some(self.cache.lock()?)
        };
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
                        cpu_s: 0.0,
                        peak_bytes: 0,
                        error: None,
                        touched: vec![],
                        measurements: BTreeMap::new(),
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
        let run_id = run_id(started_unix_s, std::process::id());
        let exec = executor.execute(self, &rows, &to_run, available, jobs, &run_id);
        records.extend(exec.records);
        records.sort_by(|a, b| a.id.cmp(&b.id));
        let artifacts = exec
            .artifacts
            .into_iter()
            .map(|(i, a)| (self.graph.instances[i].id.clone(), a))
            .collect();
        let record = RunRecord {
            run_id,
            started_unix_s,
            jobs,
            wall_s: t0.elapsed().as_secs_f64(),
            steps: records,
            corrupt_entries,
            overrides: self.overrides.clone(),
            source_fingerprint: code::source_fingerprint().to_string(),
        };
        Ok(RunOutcome {
            rows,
            artifacts,
            record,
            errors: exec.errors,
        })
    }

    /// Run exactly one instance whose inputs are all cached: the body of a cluster job
    /// (`buckle run-step`). Takes no lock: the coordinating run (`run_id`) holds it.
    pub fn run_step(&self, instance: &str, jobs: usize, run_id: &str) -> Result<RunOutcome> {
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
        let exec = Local.execute(self, &rows, &to_run, available, jobs, run_id);
        records.extend(exec.records);
        let artifacts = exec
            .artifacts
            .into_iter()
            .map(|(i, a)| (self.graph.instances[i].id.clone(), a))
            .collect();
        let record = RunRecord {
            run_id: run_id.to_string(),
            started_unix_s: 0,
            jobs,
            wall_s: t0.elapsed().as_secs_f64(),
            steps: records,
            corrupt_entries: vec![],
            overrides: self.overrides.clone(),
            source_fingerprint: code::source_fingerprint().to_string(),
        };
        Ok(RunOutcome {
            rows,
            artifacts,
            record,
            errors: exec.errors,
        })
    }
}
