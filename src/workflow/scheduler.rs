//! The local executor: independent ready steps run in parallel on a rayon pool.
//!
//! The coordinator stays on the calling thread and starts at most `jobs` steps at once, each
//! on a thread of its own with a rayon pool of its own, so one step's parallel work never runs
//! inside another's wall time. A failed step marks its descendants skipped; independent
//! branches run to the end.
//!
//! Of the ready steps, the one heading the longest remaining path starts first (critical-path
//! list scheduling, as Ninja 1.12 orders its edges from `.ninja_log`): a step's weight is its
//! wall time when it last ran (`record::recent_durations`), or its kind's
//! `StepKind::EXPECTED_S` if it was never timed (a fresh clone's first run). Declaration
//! order alone started the short, heavy accuracy studies before the long frames → midlines →
//! profile fits chain and left one core idle at the end of a cold run (issue 16). The order
//! changes when steps run, never what they compute.

use std::collections::{BTreeMap, BTreeSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use super::artifact::Artifact;
use super::cache::Cache;
use super::context::{LazyEnv, StepContext};
use super::cputime;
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
    cpu_s: f64,
    peak_bytes: u64,
    touched: Vec<String>,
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
        run_id: &str,
    ) -> Execution {
        execute(engine, rows, to_run, available, jobs, run_id)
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
    run_id: &str,
) -> Execution {
    let mut run = Coordinator {
        engine,
        jobs: jobs.max(1),
        run_id,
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
        priority: BTreeMap::new(),
    };
    if to_run.is_empty() {
        return run.exec;
    }
    if to_run.len() > run.jobs {
        let durations = engine
            .history
            .as_deref()
            .map(|dir| super::record::recent_durations(dir, HISTORY_RUNS))
            .unwrap_or_default();
        run.priority = critical_path(engine, to_run, &durations);
    }
    // The environment (the dataset) is loaded once, here, if a step to run declares data reads
    // (the only way to the dataset): one error for all of them, timed outside the steps. A run
    // of steps that read none (the Kirchhoff sweep, the bead-chain studies) never loads it.
    let reads_data = to_run.iter().any(|&i| {
        let inst = &engine.graph.instances[i];
        let step = &engine.spec.steps[inst.step];
        engine
            .registry
            .get(&step.kind)
            .is_some_and(|k| !k.reads(&step.params, inst.species.as_deref()).is_empty())
    });
    if reads_data && let Err(e) = engine.env() {
        run.exec.errors.push(e);
        return run.exec;
    }
    let env = engine.lazy_env();
    let (tx, rx) = mpsc::channel::<Done>();
    // Steps run on plain threads, at most `jobs` at once, each with a rayon pool of its own
    // (`Job::compute`): a rayon worker waiting on another pool would steal unrelated steps'
    // work meanwhile, and its step's wall time would include theirs.
    std::thread::scope(|scope| {
        let mut running = 0usize;
        loop {
            for i in run.ready() {
                if running >= run.jobs {
                    break;
                }
                run.started.insert(i);
                if let Some(job) = run.job(i, env.clone()) {
                    running += 1;
                    run.progress.start(&job.ctx.instance);
                    let tx = tx.clone();
                    scope.spawn(move || {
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
    /// Threads of each step's own pool.
    jobs: usize,
    run_id: &'a str,
    row_of: BTreeMap<usize, &'a PlanRow>,
    to_run: &'a BTreeSet<usize>,
    exec: Execution,
    started: BTreeSet<usize>,
    blocked: BTreeSet<usize>,
    progress: Progress,
    /// Length of the longest path from each instance through what is to run (module doc).
    priority: BTreeMap<usize, f64>,
}

/// Run records read for the steps' last wall times.
const HISTORY_RUNS: usize = 20;

/// For each instance of `to_run`: its weight plus the longest weighted path through the
/// instances of `to_run` that need it, directly or not (module doc). Instances are numbered
/// in a topological order (`Graph`), so one pass from the last settles every path.
fn critical_path(
    engine: &Engine,
    to_run: &BTreeSet<usize>,
    durations: &BTreeMap<String, f64>,
) -> BTreeMap<usize, f64> {
    let instances = &engine.graph.instances;
    let expected = |i: usize| {
        let step = &engine.spec.steps[instances[i].step];
        engine
            .registry
            .get(&step.kind)
            .map_or(1.0, |k| k.expected_s())
    };
    let mut dependents: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for &i in to_run {
        for &n in instances[i].needs.iter().filter(|n| to_run.contains(n)) {
            dependents.entry(n).or_default().push(i);
        }
    }
    let mut length = BTreeMap::new();
    for &i in to_run.iter().rev() {
        let tail = dependents
            .get(&i)
            .into_iter()
            .flatten()
            .filter_map(|d| length.get(d).copied())
            .fold(0.0, f64::max);
        let weight = durations
            .get(&instances[i].id)
            .copied()
            .unwrap_or_else(|| expected(i));
        length.insert(i, weight + tail);
    }
    length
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
    jobs: usize,
    run_id: String,
}

impl Job {
    /// Compute on a thread pool of the step's own (so its parallel work is not interleaved
    /// with other steps' and its wall time is its own), catch a panic as a bug report, store
    /// the entry (and the key parts `plan` diffs against next time).
    fn compute(self) -> Done {
        let t0 = Instant::now();
        let cpu_ns = AtomicU64::new(0);
        let mut peak_bytes = 0;
        let pooled = rayon::ThreadPoolBuilder::new()
            .num_threads(self.jobs)
            .build_scoped(
                |thread| {
                    let c0 = cputime::thread_cpu_s();
                    thread.run();
                    let used = (cputime::thread_cpu_s() - c0).max(0.0);
                    cpu_ns.fetch_add((used * 1e9) as u64, Ordering::Relaxed);
                },
                |pool| {
                    pool.install(|| {
                        let base = memory::reset_peak();
                        let r = catch_unwind(AssertUnwindSafe(|| {
                            let a = self.kind.run(&self.params, &self.ctx)?;
                            // A new entry's deferred tables are built here, in the step's
                            // measured time, CPU and memory, as if the step had built them;
                            // a forced rerun of a cached entry skips them (`LazyTable`).
                            if !self.cache.contains(&self.key) {
                                for table in a.tables.values() {
                                    let _ = table.get();
                                }
                            }
                            Ok(a)
                        }));
                        peak_bytes = memory::peak_since(base);
                        r
                    })
                },
            );
        let result = match pooled {
            Err(e) => Err(Error::failed(format!(
                "cannot start the step's threads: {e}"
            ))),
            Ok(Err(p)) => {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "unknown panic".into());
                Err(Error::failed(format!("panicked (a bug): {msg}")))
            }
            Ok(Ok(r)) => r,
        }
        .and_then(|mut a| {
            if let Some(m) = &mut a.measurements {
                m.run_id = self.run_id.clone();
            }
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
            cpu_s: cpu_ns.load(Ordering::Relaxed) as f64 * 1e-9,
            peak_bytes,
            touched: self.ctx.touched(),
        }
    }
}

impl Coordinator<'_> {
    /// Instances not yet started or blocked whose inputs are all available.
    /// Longest remaining path first (module doc), then declaration order.
    fn ready(&self) -> Vec<usize> {
        let mut ready: Vec<usize> = self
            .to_run
            .iter()
            .copied()
            .filter(|i| !self.started.contains(i) && !self.blocked.contains(i))
            .filter(|&i| {
                self.engine.graph.instances[i]
                    .needs
                    .iter()
                    .all(|n| self.exec.artifacts.contains_key(n))
            })
            .collect();
        let length = |i: &usize| self.priority.get(i).copied().unwrap_or(0.0);
        ready.sort_by(|a, b| length(b).total_cmp(&length(a)).then(a.cmp(b)));
        ready
    }

    /// The job of instance `i`: its kind, params, context (seed, declared reads, inputs).
    fn job(&self, i: usize, env: LazyEnv) -> Option<Job> {
        let (spec, graph) = (&self.engine.spec, &self.engine.graph);
        let inst = &graph.instances[i];
        let step = &spec.steps[inst.step];
        let kind = self.engine.registry.get(&step.kind).cloned()?;
        let ctx = StepContext::new(
            inst.id.clone(),
            inst.species.clone(),
            step_seed(spec.seed, &inst.id),
            self.engine.data_dir.clone(),
            kind.reads(&step.params, inst.species.as_deref()),
            inst.needs
                .iter()
                .map(|&n| {
                    (
                        graph.instances[n].id.clone(),
                        self.exec.artifacts[&n].clone(),
                    )
                })
                .collect(),
            env,
        );
        let row = self.row_of.get(&i);
        Some(Job {
            index: i,
            kind,
            params: step.params.clone(),
            ctx,
            cache: self.engine.cache.clone(),
            key: row.map(|r| r.key.clone()).unwrap_or_default(),
            parts: row.map(|r| r.parts.clone()),
            jobs: self.jobs,
            run_id: self.run_id.to_string(),
        })
    }

    /// The run record of instance `i` — the one place a step record is built.
    fn record(
        &self,
        i: usize,
        outcome: Outcome,
        done: Option<&Done>,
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
            wall_s: done.map_or(0.0, |d| d.wall_s),
            cpu_s: done.map_or(0.0, |d| d.cpu_s),
            peak_bytes: done.map_or(0, |d| d.peak_bytes),
            error,
            touched: done.map(|d| d.touched.clone()).unwrap_or_default(),
            measurements: done
                .and_then(|d| d.result.as_ref().ok())
                .and_then(|a| a.measurements.as_ref())
                .map(|m| m.values.clone())
                .unwrap_or_default(),
        }
    }

    /// A finished job: keep its artifact, or record the failure and skip its descendants.
    fn settle(&mut self, done: Done) {
        let id = self.engine.graph.instances[done.index].id.clone();
        match &done.result {
            Ok(_) => {
                self.progress.finish(&id, done.wall_s);
                let r = self.record(done.index, Outcome::Ran, Some(&done), None);
                self.exec.records.push(r);
                if let Ok(a) = done.result {
                    self.exec.artifacts.insert(done.index, Arc::new(a));
                }
            }
            Err(e) => {
                self.progress.fail(&id);
                let e = e.clone().context(format!("step {id}"));
                let r = self.record(
                    done.index,
                    Outcome::Failed,
                    Some(&done),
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
                    None,
                    Some(format!("not run: {failed_id} failed")),
                );
                self.exec.records.push(r);
            }
        }
    }
}
