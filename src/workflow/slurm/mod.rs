//! The Slurm executor: each step that must run becomes a cluster job that calls
//! `buckle run-step` against the shared cache; a fanned-out step becomes one job array.
//!
//! Jobs are chained with `--dependency=afterok:…` and `--kill-on-invalid-dep=yes`, so Slurm
//! itself cancels the descendants of a failed job. The coordinator polls with backoff and, when
//! a job has ended, trusts only the cache: the entry must exist under the expected key and pass
//! its checksums. An interrupt (the caller's Ctrl-C handler sets a flag) cancels every job this
//! run submitted.

mod commands;

use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use super::artifact::Artifact;
use super::engine::Engine;
use super::executor::Execution;
use super::executor::Executor;
use super::plan::PlanRow;
use super::record::{Outcome, StepRecord};
use crate::error::{Error, Result};

pub use commands::shell_quote;

/// Submit steps to Slurm.
pub struct Slurm {
    /// The `buckle` binary the jobs run (this one).
    exe: PathBuf,
    /// Arguments after `run-step`: workflow, cache, overrides.
    args: Vec<String>,
    /// Working directory of the jobs.
    chdir: PathBuf,
    /// Set by the caller's Ctrl-C / SIGTERM handler.
    interrupted: Arc<AtomicBool>,
}

/// One submission: a job, or a job array over a fanned-out step's instances.
struct Submission {
    job_id: String,
    /// instance index per array task (one entry for a plain job)
    instances: Vec<usize>,
    array: bool,
    log_dir: PathBuf,
}

impl Slurm {
    /// Jobs run `exe run-step ARGS… INSTANCE…` in `chdir`; `args` carry the workflow, cache and
    /// `--set` overrides of the coordinating run (absolute paths: jobs may start elsewhere).
    /// Setting `interrupted` (the caller's signal handler does) cancels every submitted job.
    pub fn new(
        exe: PathBuf,
        args: Vec<String>,
        chdir: PathBuf,
        interrupted: Arc<AtomicBool>,
    ) -> Slurm {
        Slurm {
            exe,
            args,
            chdir,
            interrupted,
        }
    }

    fn submit(
        &self,
        engine: &Engine,
        step: usize,
        instances: &[usize],
        deps: &[String],
        run_id: &str,
    ) -> Result<Submission> {
        let spec = &engine.spec.steps[step];
        let ids: Vec<String> = instances
            .iter()
            .map(|&i| engine.graph.instances[i].id.clone())
            .collect();
        let log_dir = engine.cache.root().join("slurm");
        std::fs::create_dir_all(&log_dir)?;
        let array = ids.len() > 1;
        let mut cmd = vec![
            shell_quote(&self.exe.display().to_string()),
            "run-step".to_string(),
        ];
        cmd.extend(self.args.iter().map(|a| shell_quote(a)));
        cmd.extend(["--jobs".to_string(), spec.resources.cpus.to_string()]);
        // measurements made by the job are stamped with the coordinating run
        cmd.extend(["--run-id".to_string(), shell_quote(run_id)]);
        if array {
            cmd.push("--array-task".to_string());
        }
        cmd.extend(ids.iter().map(|a| shell_quote(a)));
        let pattern = if array { "%A_%a" } else { "%j" };
        let mut args = vec![
            format!("--job-name=buckle-{}", spec.id),
            format!("--cpus-per-task={}", spec.resources.cpus),
            format!("--mem={}", spec.resources.mem_mb),
            format!("--time={}", spec.resources.time_min),
            format!("--chdir={}", self.chdir.display()),
            format!("--output={}/{}-{pattern}.out", log_dir.display(), spec.id),
            format!("--error={}/{}-{pattern}.err", log_dir.display(), spec.id),
            "--kill-on-invalid-dep=yes".to_string(),
        ];
        if array {
            args.push(format!("--array=0-{}", ids.len() - 1));
        }
        if !deps.is_empty() {
            args.push(format!("--dependency=afterok:{}", deps.join(":")));
        }
        args.push(format!("--wrap={}", cmd.join(" ")));
        let job_id = commands::sbatch(&args)?;
        eprintln!(
            "buckle: submitted {} as Slurm job {job_id}{}",
            spec.id,
            if array { " (array)" } else { "" }
        );
        Ok(Submission {
            job_id,
            instances: instances.to_vec(),
            array,
            log_dir,
        })
    }
}

impl Submission {
    fn task_id(&self, k: usize) -> String {
        if self.array {
            format!("{}_{k}", self.job_id)
        } else {
            self.job_id.clone()
        }
    }
    fn stderr_tail(&self, engine: &Engine, k: usize) -> String {
        let step = &engine.spec.steps[engine.graph.instances[self.instances[k]].step].id;
        let file = if self.array {
            format!("{step}-{}_{k}.err", self.job_id)
        } else {
            format!("{step}-{}.err", self.job_id)
        };
        let text = std::fs::read_to_string(self.log_dir.join(&file)).unwrap_or_default();
        let lines: Vec<&str> = text.lines().collect();
        let tail = lines[lines.len().saturating_sub(15)..].join(" | ");
        if tail.is_empty() {
            "(empty stderr)".to_string()
        } else {
            tail
        }
    }
}

/// The jobs of one run: submissions, and which job computes each instance.
struct Submitted {
    subs: Vec<Submission>,
    job_of: BTreeMap<usize, String>,
}

impl Slurm {
    /// Submit `to_run` grouped by step (a fan-out becomes one array), in dependency order, each
    /// job depending on the jobs of its inputs. On a failed submission, cancels what was
    /// submitted.
    fn submit_all(
        &self,
        engine: &Engine,
        to_run: &BTreeSet<usize>,
        run_id: &str,
    ) -> Result<Submitted> {
        let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
        for &i in to_run {
            groups
                .entry(engine.graph.instances[i].step)
                .or_default()
                .push(i);
        }
        let mut done = Submitted {
            subs: Vec::new(),
            job_of: BTreeMap::new(),
        };
        let mut pending: Vec<(usize, Vec<usize>)> = groups.into_iter().collect();
        while !pending.is_empty() {
            let before = pending.len();
            let mut rest = Vec::new();
            for (step, insts) in pending {
                let needs: BTreeSet<usize> = insts
                    .iter()
                    .flat_map(|&i| engine.graph.instances[i].needs.iter().copied())
                    .filter(|n| to_run.contains(n))
                    .collect();
                if !needs.iter().all(|n| done.job_of.contains_key(n)) {
                    rest.push((step, insts));
                    continue;
                }
                let deps: Vec<String> = needs
                    .iter()
                    .map(|n| done.job_of[n].clone())
                    .collect::<BTreeSet<_>>()
                    .into_iter()
                    .collect();
                match self.submit(engine, step, &insts, &deps, run_id) {
                    Ok(sub) => {
                        for &i in &insts {
                            done.job_of.insert(i, sub.job_id.clone());
                        }
                        done.subs.push(sub);
                    }
                    Err(e) => {
                        commands::scancel(&done.job_ids());
                        return Err(e.context(format!("submitting {}", engine.spec.steps[step].id)));
                    }
                }
            }
            if rest.len() == before {
                commands::scancel(&done.job_ids());
                return Err(Error::failed(
                    "internal: unsubmittable steps (dependency order)",
                ));
            }
            pending = rest;
        }
        Ok(done)
    }

    /// Poll with backoff until every task has ended (or the run is interrupted), settling each
    /// ended task against the cache.
    fn poll(
        &self,
        engine: &Engine,
        key_of: &BTreeMap<usize, &str>,
        submitted: &Submitted,
        exec: &mut Execution,
    ) {
        let subs = &submitted.subs;
        let mut open: BTreeMap<String, (usize, usize)> = BTreeMap::new(); // task id → (sub, k)
        for (si, s) in subs.iter().enumerate() {
            for k in 0..s.instances.len() {
                open.insert(s.task_id(k), (si, k));
            }
        }
        let started = Instant::now();
        let mut delay = Duration::from_millis(200);
        while !open.is_empty() {
            if self.interrupted.load(Ordering::SeqCst) {
                let ids = submitted.job_ids();
                commands::scancel(&ids);
                exec.errors.push(Error::failed(format!(
                    "interrupted: cancelled Slurm jobs {}",
                    ids.join(", ")
                )));
                break;
            }
            std::thread::sleep(delay);
            delay = (delay.mul_f64(1.5)).min(Duration::from_secs(3));
            let Ok(active) = commands::squeue_active(&submitted.job_ids()) else {
                continue;
            };
            let active: BTreeSet<String> = active.into_iter().collect();
            // An array whose tasks have not been split off yet shows as `123_[0-3]`.
            let unsplit: BTreeSet<&str> = active
                .iter()
                .filter(|t| t.contains('['))
                .filter_map(|t| t.split('_').next())
                .collect();
            let ended: Vec<String> = open
                .keys()
                .filter(|t| {
                    !active.contains(*t) && !unsplit.contains(t.split('_').next().unwrap_or(""))
                })
                .cloned()
                .collect();
            for task in ended {
                let Some((si, k)) = open.remove(&task) else {
                    continue;
                };
                let wall_s = started.elapsed().as_secs_f64();
                settle(engine, key_of, &subs[si], k, &task, wall_s, exec);
            }
        }
    }
}

impl Submitted {
    fn job_ids(&self) -> Vec<String> {
        self.subs.iter().map(|s| s.job_id.clone()).collect()
    }
}

/// Record one ended task: ran if Slurm says COMPLETED *and* the cache holds a verified entry
/// under the expected key; skipped if Slurm cancelled it after an upstream failure; otherwise
/// failed, with the tail of its stderr.
fn settle(
    engine: &Engine,
    key_of: &BTreeMap<usize, &str>,
    sub: &Submission,
    k: usize,
    task: &str,
    wall_s: f64,
    exec: &mut Execution,
) {
    let i = sub.instances[k];
    let inst = &engine.graph.instances[i];
    let state = commands::job_state(task).unwrap_or_else(|| "UNKNOWN".into());
    let key = key_of.get(&i).copied().unwrap_or("");
    let verified = engine.cache.load(key);
    let record = |outcome, error, measurements| StepRecord {
        id: inst.id.clone(),
        kind: engine.spec.steps[inst.step].kind.clone(),
        outcome,
        key: key.to_string(),
        // as seen by the coordinator: queueing included
        wall_s,
        cpu_s: 0.0,
        peak_bytes: 0,
        error,
        touched: vec![],
        measurements,
    };
    match (state.as_str(), verified) {
        ("COMPLETED", Ok(a)) => {
            let m = a
                .measurements
                .as_ref()
                .map(|m| m.values.clone())
                .unwrap_or_default();
            exec.artifacts.insert(i, Arc::new(a));
            exec.records.push(record(Outcome::Ran, None, m));
        }
        ("COMPLETED", Err(_)) => {
            let e = Error::failed(format!(
                "step {}: Slurm job {task} completed but left no verified cache entry",
                inst.id
            ));
            exec.records.push(record(
                Outcome::Failed,
                Some(e.message.clone()),
                BTreeMap::new(),
            ));
            exec.errors.push(e);
        }
        (_, _) if state == "CANCELLED" && !exec.errors.is_empty() => {
            // cancelled by Slurm because an upstream job failed
            exec.records.push(record(
                Outcome::Skipped,
                Some("not run: an upstream job failed".into()),
                BTreeMap::new(),
            ));
        }
        (state, _) => {
            let e = Error::failed(format!(
                "step {}: Slurm job {task} ended {state}; stderr: {}",
                inst.id,
                sub.stderr_tail(engine, k)
            ));
            exec.records.push(record(
                Outcome::Failed,
                Some(e.message.clone()),
                BTreeMap::new(),
            ));
            exec.errors.push(e);
        }
    }
}

impl Executor for Slurm {
    fn execute(
        &self,
        engine: &Engine,
        rows: &[PlanRow],
        to_run: &BTreeSet<usize>,
        available: BTreeMap<usize, Arc<Artifact>>,
        _jobs: usize,
        run_id: &str,
    ) -> Execution {
        let key_of: BTreeMap<usize, &str> =
            rows.iter().map(|r| (r.index, r.key.as_str())).collect();
        let mut exec = Execution {
            artifacts: available,
            records: Vec::new(),
            errors: Vec::new(),
        };
        match self.submit_all(engine, to_run, run_id) {
            Ok(submitted) => self.poll(engine, &key_of, &submitted, &mut exec),
            Err(e) => exec.errors.push(e),
        }
        exec.records.sort_by(|a, b| a.id.cmp(&b.id));
        exec
    }
}
