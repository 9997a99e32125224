//! Running a plan: load what is cached, hand the rest to an executor, collect the run record.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use std::time::{Instant, SystemTime, UNIX_EPOCH};

use super::artifact::{Artifact, Summary};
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
    /// Instance id → artifact, for every instance of the closure that has one (after
    /// [`Engine::run_lazy`]: those computed and those loaded as inputs; see `summaries`).
    pub artifacts: BTreeMap<String, Arc<Artifact>>,
    /// Instance id → summary of the cached entries [`Engine::run_lazy`] verified but did not
    /// decode (no step that ran needed them); [`Engine::load_all`] loads them.
    pub summaries: BTreeMap<String, Summary>,
    pub record: RunRecord,
    pub errors: Vec<Error>,
    /// The whole workflow's plan, if made already (`cli::run::execute` makes it while the run
    /// record is written); [`Engine::widen`] uses it instead of planning again.
    pub whole_plan: Option<Result<Vec<PlanRow>>>,
}

/// Fewer fresh entries than this are checked on the calling thread (a check is a manifest
/// read and a few stats, ~20 µs).
const PARALLEL_CHECKS_FROM: usize = 16;

impl Engine {
    /// Run what `targets` need (all if empty) with `jobs` threads on this machine.
    pub fn run(&self, targets: &[String], jobs: usize) -> Result<RunOutcome> {
        self.run_with(targets, jobs, &Local)
    }

    /// Run what `targets` need with the given executor, every artifact of the closure loaded.
    pub fn run_with(
        &self,
        targets: &[String],
        jobs: usize,
        executor: &dyn Executor,
    ) -> Result<RunOutcome> {
        let mut outcome = self.run_lazy(targets, jobs, executor)?;
        self.load_all(&mut outcome)?;
        Ok(outcome)
    }

    /// Widen a targeted run's outcome to the whole workflow, as far as the cache holds it: every
    /// other instance whose entry is fresh joins, so results.json and the report stay whole
    /// after `buckle run fig3b`; instances never computed stay absent. With `verify`, each
    /// joins as a verified summary (an entry that fails is left out here and recomputed by the
    /// next run that needs it); without, only its row joins — enough for the products key,
    /// which decides whether the summaries are needed at all (`cli::run::finish`).
    pub fn widen(&self, outcome: &mut RunOutcome, verify: bool) -> Result<()> {
        let rows = match outcome.whole_plan.take() {
            Some(rows) => rows?,
            None => self.plan(&[])?,
        };
        let mut listed = BTreeSet::new();
        for r in &rows {
            if outcome.artifacts.contains_key(&r.id) || outcome.summaries.contains_key(&r.id) {
                listed.insert(r.id.clone());
            } else if r.state == State::Fresh {
                if !verify {
                    listed.insert(r.id.clone());
                } else if let Ok(summary) = self.cache.check(&r.key) {
                    outcome.summaries.insert(r.id.clone(), summary);
                    listed.insert(r.id.clone());
                }
            }
        }
        outcome.rows = rows
            .into_iter()
            .filter(|r| listed.contains(&r.id))
            .collect();
        Ok(())
    }

    /// Decode the cached entries a lazy run only verified (for the report).
    pub fn load_all(&self, outcome: &mut RunOutcome) -> Result<()> {
        let pending = std::mem::take(&mut outcome.summaries);
        for r in outcome.rows.iter().filter(|r| pending.contains_key(&r.id)) {
            let a = self.cache.load(&r.key).map_err(|e| {
                Error::failed(format!(
                    "cache entry of {} failed verification ({}); it was discarded: run again \
                     to recompute it",
                    r.id,
                    match e {
                        cache::LoadError::Missing => "it vanished".to_string(),
                        cache::LoadError::Corrupt(why) => why,
                    }
                ))
            })?;
            outcome.artifacts.insert(r.id.clone(), Arc::new(a));
        }
        Ok(())
    }

    /// Run what `targets` need with the given executor. Every cached entry of the closure is
    /// verified (`Cache::check`: checksums, re-hashed where the stat changed), but only those a
    /// step that runs reads are decoded (and hashed in full): a run with
    /// nothing to compute decodes nothing. Holds the cache lock throughout; the executor's jobs
    /// write entries without it (entries are keyed and renamed into place).
    pub fn run_lazy(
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
        let mut summaries = BTreeMap::new();
        let mut to_run = BTreeSet::new();
        let mut records = Vec::new();
        let mut corrupt_entries = Vec::new();
        let mut corrupt = |r: &PlanRow, e: cache::LoadError, to_run: &mut BTreeSet<usize>| {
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
        };
        let mut checked = BTreeMap::new();
        // The fresh entries checked, in parallel (the order of the results, and so
        // of everything after, is the plan's) where there are enough to share out: the pool's
        // threads, once started, spin for a while after the work, and on two cores they took
        // turns with a one-step run's own compute threads.
        let check = |r: &PlanRow| {
            (r.state == State::Fresh).then(|| {
                let t = Instant::now();
                (self.cache.check(&r.key), t.elapsed().as_secs_f64())
            })
        };
        let fresh = rows.iter().filter(|r| r.state == State::Fresh).count();
        let checks: Vec<_> = if fresh >= PARALLEL_CHECKS_FROM {
            use rayon::prelude::*;
            rows.par_iter().map(check).collect()
        } else {
            rows.iter().map(check).collect()
        };
        for (r, check) in rows.iter().zip(checks) {
            match check {
                None => {
                    to_run.insert(r.index);
                }
                Some((Ok(summary), wall_s)) => {
                    summaries.insert(r.index, summary);
                    checked.insert(r.index, wall_s);
                }
                Some((Err(e), _)) => corrupt(r, e, &mut to_run),
            }
        }
        // Decode the cached inputs of what will run; an entry that fails now is recomputed,
        // and then its own inputs are needed too.
        let row_of: BTreeMap<usize, &PlanRow> = rows.iter().map(|r| (r.index, r)).collect();
        let mut wanted: Vec<usize> = to_run
            .iter()
            .flat_map(|&i| self.graph.instances[i].needs.iter().copied())
            .collect();
        while let Some(i) = wanted.pop() {
            if to_run.contains(&i) || available.contains_key(&i) {
                continue;
            }
            let Some(r) = row_of.get(&i) else { continue };
            let t = Instant::now();
            match self.cache.load(&r.key) {
                Ok(a) => {
                    available.insert(i, Arc::new(a));
                    summaries.remove(&i);
                    *checked.entry(i).or_default() += t.elapsed().as_secs_f64();
                }
                Err(e) => {
                    summaries.remove(&i);
                    checked.remove(&i);
                    corrupt(r, e, &mut to_run);
                    wanted.extend(self.graph.instances[i].needs.iter().copied());
                }
            }
        }
        for (i, wall_s) in &checked {
            let r = row_of[i];
            records.push(StepRecord {
                id: r.id.clone(),
                kind: r.parts.kind.clone(),
                outcome: Outcome::Cached,
                key: r.key.clone(),
                wall_s: *wall_s,
                cpu_s: 0.0,
                peak_bytes: 0,
                error: None,
                touched: vec![],
                measurements: BTreeMap::new(),
            });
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
        let summaries = summaries
            .into_iter()
            .map(|(i, s)| (self.graph.instances[i].id.clone(), s))
            .collect();
        Ok(RunOutcome {
            rows,
            artifacts,
            summaries,
            record,
            errors: exec.errors,
            whole_plan: None,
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
            summaries: BTreeMap::new(),
            record,
            errors: exec.errors,
            whole_plan: None,
        })
    }
}
