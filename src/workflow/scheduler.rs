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

use super::Engine;
use super::artifact::Artifact;
use super::cache::Cache;
use super::context::StepContext;
use super::graph::Graph;
use super::memory;
use super::plan::PlanRow;
use super::progress::Progress;
use super::record::{Outcome, StepRecord};
use super::seed::step_seed;
use super::spec::Spec;
use crate::error::Error;

/// What executing a set of steps produced.
pub struct Execution {
    pub artifacts: BTreeMap<usize, Arc<Artifact>>,
    pub records: Vec<StepRecord>,
    pub errors: Vec<Error>,
}

struct Done {
    index: usize,
    result: Result<Artifact, Error>,
    wall_s: f64,
    peak_bytes: u64,
}

/// Run the instances `to_run` (a subset of `rows`), with `available` holding every cached
/// artifact they may need.
pub fn execute(
    engine: &Engine,
    rows: &[PlanRow],
    to_run: &BTreeSet<usize>,
    mut available: BTreeMap<usize, Arc<Artifact>>,
    jobs: usize,
) -> Execution {
    let spec: &Spec = &engine.spec;
    let graph: &Graph = &engine.graph;
    let row_of: BTreeMap<usize, &PlanRow> = rows.iter().map(|r| (r.index, r)).collect();
    let mut records = Vec::new();
    let mut errors = Vec::new();
    let mut started: BTreeSet<usize> = BTreeSet::new();
    let mut blocked: BTreeSet<usize> = BTreeSet::new();
    let progress = Progress::new(to_run.len());
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
    {
        Ok(p) => p,
        Err(e) => {
            errors.push(Error::failed(format!(
                "cannot start {jobs} worker threads: {e}"
            )));
            return Execution {
                artifacts: available,
                records,
                errors,
            };
        }
    };
    let (tx, rx) = mpsc::channel::<Done>();
    pool.in_place_scope(|scope| {
        let mut running = 0usize;
        loop {
            for &i in to_run {
                if started.contains(&i) || blocked.contains(&i) {
                    continue;
                }
                let inst = &graph.instances[i];
                if !inst.needs.iter().all(|n| available.contains_key(n)) {
                    continue;
                }
                started.insert(i);
                running += 1;
                let step = &spec.steps[inst.step];
                let Some(kind) = engine.registry.get(&step.kind).cloned() else {
                    continue;
                };
                let ctx = StepContext {
                    instance: inst.id.clone(),
                    species: inst.species.clone(),
                    seed: step_seed(spec.seed, &inst.id),
                    data_dir: engine.data_dir.clone(),
                    reads: kind.reads(&step.params, inst.species.as_deref()),
                    inputs: inst
                        .needs
                        .iter()
                        .map(|&n| (graph.instances[n].id.clone(), available[&n].clone()))
                        .collect(),
                    env: engine.env.clone(),
                };
                let params = step.params.clone();
                let cache: Cache = engine.cache.clone();
                let key = row_of.get(&i).map(|r| r.key.clone()).unwrap_or_default();
                let parts = row_of.get(&i).map(|r| r.parts.clone());
                let tx = tx.clone();
                progress.start(&inst.id);
                scope.spawn(move |_| {
                    let t0 = Instant::now();
                    let base = memory::reset_peak();
                    let result = catch_unwind(AssertUnwindSafe(|| kind.run(&params, &ctx)))
                        .unwrap_or_else(|p| {
                            let msg = p
                                .downcast_ref::<String>()
                                .cloned()
                                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                                .unwrap_or_else(|| "unknown panic".into());
                            Err(Error::failed(format!("panicked (a bug): {msg}")))
                        })
                        .and_then(|a| {
                            cache.store(&key, &ctx.instance, &a)?;
                            if let Some(parts) = &parts {
                                cache.set_pointer(&ctx.instance, parts)?;
                            }
                            Ok(a)
                        });
                    let peak_bytes = memory::peak_since(base);
                    let _ = tx.send(Done {
                        index: i,
                        result,
                        wall_s: t0.elapsed().as_secs_f64(),
                        peak_bytes,
                    });
                });
            }
            if running == 0 {
                break;
            }
            let Ok(done) = rx.recv() else { break };
            running -= 1;
            let inst = &graph.instances[done.index];
            let kind = spec.steps[inst.step].kind.clone();
            let key = row_of
                .get(&done.index)
                .map(|r| r.key.clone())
                .unwrap_or_default();
            match done.result {
                Ok(a) => {
                    progress.finish(&inst.id, done.wall_s);
                    records.push(StepRecord {
                        id: inst.id.clone(),
                        kind,
                        outcome: Outcome::Ran,
                        key,
                        wall_s: done.wall_s,
                        peak_bytes: done.peak_bytes,
                        error: None,
                    });
                    available.insert(done.index, Arc::new(a));
                }
                Err(e) => {
                    progress.fail(&inst.id);
                    let e = e.context(format!("step {}", inst.id));
                    records.push(StepRecord {
                        id: inst.id.clone(),
                        kind,
                        outcome: Outcome::Failed,
                        key,
                        wall_s: done.wall_s,
                        peak_bytes: done.peak_bytes,
                        error: Some(e.message.clone()),
                    });
                    errors.push(e);
                    let below = graph.descendants(&BTreeSet::from([done.index]));
                    for d in below {
                        if d != done.index && to_run.contains(&d) && blocked.insert(d) {
                            let di = &graph.instances[d];
                            records.push(StepRecord {
                                id: di.id.clone(),
                                kind: spec.steps[di.step].kind.clone(),
                                outcome: Outcome::Skipped,
                                key: row_of.get(&d).map(|r| r.key.clone()).unwrap_or_default(),
                                wall_s: 0.0,
                                peak_bytes: 0,
                                error: Some(format!("not run: {} failed", inst.id)),
                            });
                        }
                    }
                }
            }
        }
    });
    progress.done();
    records.sort_by(|a, b| a.id.cmp(&b.id));
    Execution {
        artifacts: available,
        records,
        errors,
    }
}
