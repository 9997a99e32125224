//! The local executor: independent ready steps run in parallel on a rayon pool.
//!
//! The coordinator stays on the calling thread (`in_place_scope`), so even `--jobs 1` never
//! blocks a pool worker waiting for a result. A failed step marks its descendants skipped;
//! independent branches run to the end.

use std::collections::{BTreeMap, BTreeSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::mpsc;
use std::time::Instant;

use super::artifact::Artifact;
use super::cache::Cache;
use super::context::StepContext;
use super::engine::Engine;
use super::executor::{Execution, Executor};
use super::key::KeyParts;
use super::kind::DynKind;
use super::memory;
use super::plan::PlanRow;
use super::progress::Progress;
use super::record::{Outcome, StepRecord};
use super::seed::step_seed;
use crate::error::Error;

struct Done {
    index: usize,
    result: Result<Artifact, Error>,
    wall_s: f64,
    peak_bytes: u64,
}

/// This machine, `jobs` threads.
pub struct Local;

impl Executor for Local {
    fn execute(
        &self,
        engine: &Engine,
        rows: &[PlanRow],
        to_run: &BTreeSet<usize>,
        available: BTreeMap<usize, Arc<Artifact>>,
        jobs: usize,
    ) -> Execution {
        execute(engine, rows, to_run, available, jobs)
    }
}

/// Run the instances `to_run` (a subset of `rows`), with `available` holding every cached
/// artifact they may need.
pub fn execute(
    engine: &Engine,
    rows: &[PlanRow],
    to_run: &BTreeSet<usize>,
    available: BTreeMap<usize, Arc<Artifact>>,
    jobs: usize,
) -> Execution {
    let mut run = Coordinator {
        engine,
        row_of: rows.iter().map(|r| (r.index, r)).collect(),
        to_run,
        exec: Execution {
            artifacts: available,
            records: Vec::new(),
            errors: Vec::new(),
        },
        started: BTreeSet::new(),
        blocked: BTreeSet::new(),
        progress: Progress::new(to_run.len()),
    };
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            run.exec.errors.push(Error::failed(format!(
                "cannot start {jobs} worker threads: {e}"
            )));
            return run.exec;
        }
    };
    let (tx, rx) = mpsc::channel::<Done>();
    pool.in_place_scope(|scope| {
        let mut running = 0usize;
        loop {
            for i in run.ready() {
                run.started.insert(i);
                if let Some(job) = run.job(i) {
                    running += 1;
                    run.progress.start(&job.ctx.instance);
                    let tx = tx.clone();
                    scope.spawn(move |_| {
                        let _ = tx.send(job.compute());
                    });
                }
            }
            if running == 0 {
                break;
            }
            let Ok(done) = rx.recv() else { break };
            running -= 1;
            run.settle(done);
        }
    });
    run.progress.done();
    run.exec.records.sort_by(|a, b| a.id.cmp(&b.id));
    run.exec
}

/// The coordinator's state: what started, what is blocked by a failure, what was recorded.
struct Coordinator<'a> {
    engine: &'a Engine,
    row_of: BTreeMap<usize, &'a PlanRow>,
    to_run: &'a BTreeSet<usize>,
    exec: Execution,
    started: BTreeSet<usize>,
    blocked: BTreeSet<usize>,
    progress: Progress,
}

/// One step instance, ready to compute on a worker: everything it needs is owned.
struct Job {
    index: usize,
    kind: Arc<dyn DynKind>,
    params: serde_json::Value,
    ctx: StepContext,
    cache: Cache,
    key: String,
    parts: Option<KeyParts>,
}

impl Job {
    /// Compute, catch a panic as a bug report, store the entry (and the key parts `plan` diffs
    /// against next time).
    fn compute(self) -> Done {
        let t0 = Instant::now();
        let base = memory::reset_peak();
        let result = catch_unwind(AssertUnwindSafe(|| self.kind.run(&self.params, &self.ctx)))
            .unwrap_or_else(|p| {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "unknown panic".into());
                Err(Error::failed(format!("panicked (a bug): {msg}")))
            })
            .and_then(|a| {
                self.cache.store(&self.key, &self.ctx.instance, &a)?;
                if let Some(parts) = &self.parts {
                    self.cache.set_pointer(&self.ctx.instance, parts)?;
                }
                Ok(a)
            });
        Done {
            index: self.index,
            result,
            wall_s: t0.elapsed().as_secs_f64(),
            peak_bytes: memory::peak_since(base),
        }
    }
}

impl Coordinator<'_> {
    /// Instances not yet started or blocked whose inputs are all available.
    fn ready(&self) -> Vec<usize> {
        self.to_run
            .iter()
            .copied()
            .filter(|i| !self.started.contains(i) && !self.blocked.contains(i))
            .filter(|&i| {
                self.engine.graph.instances[i]
                    .needs
                    .iter()
                    .all(|n| self.exec.artifacts.contains_key(n))
            })
            .collect()
    }

    /// The job of instance `i`: its kind, params, context (seed, declared reads, inputs).
    fn job(&self, i: usize) -> Option<Job> {
        let (spec, graph) = (&self.engine.spec, &self.engine.graph);
        let inst = &graph.instances[i];
        let step = &spec.steps[inst.step];
        let kind = self.engine.registry.get(&step.kind).cloned()?;
        let ctx = StepContext {
            instance: inst.id.clone(),
            species: inst.species.clone(),
            seed: step_seed(spec.seed, &inst.id),
            data_dir: self.engine.data_dir.clone(),
            reads: kind.reads(&step.params, inst.species.as_deref()),
            inputs: inst
                .needs
                .iter()
                .map(|&n| {
                    (
                        graph.instances[n].id.clone(),
                        self.exec.artifacts[&n].clone(),
                    )
                })
                .collect(),
            env: self.engine.env.clone(),
        };
        let row = self.row_of.get(&i);
        Some(Job {
            index: i,
            kind,
            params: step.params.clone(),
            ctx,
            cache: self.engine.cache.clone(),
            key: row.map(|r| r.key.clone()).unwrap_or_default(),
            parts: row.map(|r| r.parts.clone()),
        })
    }

    /// The run record of instance `i` — the one place a step record is built.
    fn record(
        &self,
        i: usize,
        outcome: Outcome,
        wall_s: f64,
        peak_bytes: u64,
        error: Option<String>,
    ) -> StepRecord {
        let inst = &self.engine.graph.instances[i];
        StepRecord {
            id: inst.id.clone(),
            kind: self.engine.spec.steps[inst.step].kind.clone(),
            outcome,
            key: self
                .row_of
                .get(&i)
                .map(|r| r.key.clone())
                .unwrap_or_default(),
            wall_s,
            peak_bytes,
            error,
        }
    }

    /// A finished job: keep its artifact, or record the failure and skip its descendants.
    fn settle(&mut self, done: Done) {
        let id = self.engine.graph.instances[done.index].id.clone();
        match done.result {
            Ok(a) => {
                self.progress.finish(&id, done.wall_s);
                let r = self.record(done.index, Outcome::Ran, done.wall_s, done.peak_bytes, None);
                self.exec.records.push(r);
                self.exec.artifacts.insert(done.index, Arc::new(a));
            }
            Err(e) => {
                self.progress.fail(&id);
                let e = e.context(format!("step {id}"));
                let r = self.record(
                    done.index,
                    Outcome::Failed,
                    done.wall_s,
                    done.peak_bytes,
                    Some(e.message.clone()),
                );
                self.exec.records.push(r);
                self.exec.errors.push(e);
                self.skip_below(done.index, &id);
            }
        }
    }

    fn skip_below(&mut self, failed: usize, failed_id: &str) {
        let below = self.engine.graph.descendants(&BTreeSet::from([failed]));
        for d in below {
            if d != failed && self.to_run.contains(&d) && self.blocked.insert(d) {
                let r = self.record(
                    d,
                    Outcome::Skipped,
                    0.0,
                    0,
                    Some(format!("not run: {failed_id} failed")),
                );
                self.exec.records.push(r);
            }
        }
    }
}
