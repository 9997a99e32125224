//! `buckle run` and `buckle run-step`: run what the targets need, then write results.json and
//! the run record.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use super::Common;
use super::project::{Bind, Project, jobs};
use crate::error::{Error, ErrorKind, Result};
use crate::workflow::cache::atomic_write;
use crate::workflow::record::PendingRun;
use crate::workflow::slurm::Slurm;
use crate::workflow::{
    App, Engine, Executor, Local, Outcome, RunOutcome, RunView, products, results,
};

/// `--executor`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum ExecutorChoice {
    Local,
    Slurm,
}

pub fn run(app: App, common: &Common, targets: &[String], choice: ExecutorChoice) -> Result<i32> {
    crate::workflow::set_quiet(common.quiet);
    // The code stamp (a `git status`, milliseconds) is only needed at the end: it runs
    // meanwhile, on a thread of its own.
    let root = Project::locate(common)?.root;
    let stamp = std::thread::spawn(move || (app.stamp)(&root));
    let (project, engine, outcome, mut record) = match choice {
        ExecutorChoice::Local => execute(app, common, targets, &Local)?,
        ExecutorChoice::Slurm => {
            let slurm = slurm_for(common)?;
            execute(app, common, targets, &slurm)?
        }
    };
    let stamp = stamp.join().unwrap_or_else(|_| (app.stamp)(&project.root));
    let (mut engine, mut outcome) = (engine, outcome);
    let code = finish(
        app,
        &project,
        &engine,
        &mut outcome,
        targets,
        &stamp,
        &mut record,
    );
    // the record is saved whatever became of the products (a failed run's too)
    let saved = record.wait();
    let code = code.and_then(|c| saved.map(|()| c));
    // The process exits with this code (`cli::main` is the body of one, `main.rs`), and the
    // kernel takes its memory back at once: freeing the engine's and the outcome's thousands
    // of allocations one by one was half a millisecond of a forced sweep. The cache lock is
    // let go of first, so that a second call in one process would not wait on its own lock;
    // nothing else they own does anything when dropped.
    engine.release_lock();
    std::mem::forget((project, engine, outcome));
    code
}

/// A Slurm executor that re-invokes this binary with the same workflow, cache and `--set`
/// overrides, and cancels its jobs on Ctrl-C or SIGTERM.
fn slurm_for(common: &Common) -> Result<Slurm> {
    let exe = std::env::current_exe()
        .map_err(|e| Error::failed(format!("cannot find own binary: {e}")))?;
    let abs = |p: &std::path::Path| {
        std::path::absolute(p).map_err(|e| Error::input(format!("{}: {e}", p.display())))
    };
    let mut args = vec![
        "--workflow".to_string(),
        abs(&common.workflow)?.display().to_string(),
    ];
    if let Some(c) = &common.cache_dir {
        args.extend(["--cache-dir".to_string(), abs(c)?.display().to_string()]);
    }
    for s in &common.sets {
        args.extend(["--set".to_string(), s.clone()]);
    }
    let chdir = std::env::current_dir().map_err(|e| Error::failed(e.to_string()))?;
    let interrupted = Arc::new(AtomicBool::new(false));
    let flag = interrupted.clone();
    // A second Ctrl-C still kills us the default way only after cleanup, which is the point.
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    Ok(Slurm::new(exe, args, chdir, interrupted))
}

/// Run, and start saving the run record (the caller waits for it); shared with `verify`.
pub fn execute(
    app: App,
    common: &Common,
    targets: &[String],
    executor: &dyn Executor,
) -> Result<(Project, Engine, RunOutcome, PendingRun)> {
    let mut project = Project::locate(common)?;
    let engine = project.engine(common, app, Bind::Run)?;
    let mut outcome = engine.run_lazy(targets, jobs(common), executor)?;
    // A targeted run's products need the whole workflow's plan (`Engine::widen`). It is made
    // here, as `widen` would make it, while the run record is saved on a thread of its own
    // (which mostly waits on fsync, and plans read no run records): one after the other,
    // they were a tenth of the forced sweep (issue 16).
    let record = PendingRun::start(project.runs_dir(), &outcome.record)?;
    if !targets.is_empty() && outcome.errors.is_empty() {
        outcome.whole_plan = Some(engine.plan(&[]));
    }
    Ok((project, engine, outcome, record))
}

/// Report errors, or write results.json and the HTML report (unless they are the products of
/// exactly these keys already, `workflow::products`); return the exit code. A targeted run
/// writes them whole: what it did not compute comes from the cache where fresh there.
pub fn finish(
    app: App,
    project: &Project,
    engine: &Engine,
    outcome: &mut RunOutcome,
    targets: &[String],
    stamp: &str,
    record: &mut PendingRun,
) -> Result<i32> {
    let ran = outcome
        .record
        .steps
        .iter()
        .filter(|s| s.outcome == Outcome::Ran)
        .count();
    let cached = outcome
        .record
        .steps
        .iter()
        .filter(|s| s.outcome == Outcome::Cached)
        .count();
    if !outcome.errors.is_empty() {
        for e in &outcome.errors {
            eprintln!("buckle: {e}");
        }
        // results.json is not written from a partial run: a reader could not tell it is partial.
        let input = outcome.errors.iter().any(|e| e.kind == ErrorKind::Input);
        return Ok(if input { 2 } else { 1 });
    }
    if !targets.is_empty() {
        engine.widen(outcome, false)?;
    }
    let results_path = project.reports_dir.join("results.json");
    let mut files = vec![results_path.clone()];
    if app.report.is_some() {
        files.push(project.reports_dir.join("index.html"));
    }
    let cache_root = engine.cache.root();
    let mut products_key = products::key(outcome, &engine.cache, &engine.overrides, stamp);
    // also after `--force`: the entries keep their keys and content (`workflow::products`)
    if products::up_to_date(cache_root, &products_key, &files) {
        if crate::workflow::quiet() {
            return Ok(0);
        }
        let why = if ran > 0 {
            " (the entries they show are unchanged)"
        } else {
            ""
        };
        eprintln!(
            "buckle: {ran} ran, {cached} cached, {:.2} s; {} and the report are up to date{why}",
            outcome.record.wall_s,
            results_path.display()
        );
        return Ok(0);
    }
    if !targets.is_empty() {
        // the entries the products are made of, verified now that they are to be made
        engine.widen(outcome, true)?;
        products_key = products::key(outcome, &engine.cache, &engine.overrides, stamp);
    }
    // The products come after the record of the run that made them.
    record.wait()?;
    // Written below: until both are, they are the products of no known key.
    products::forget(cache_root);
    let merged = results::with_provenance(results::merge(outcome)?, &engine.overrides)?;
    let mut text =
        serde_json::to_string_pretty(&merged).map_err(|e| Error::failed(e.to_string()))?;
    text.push('\n');
    if let Some(report) = app.report {
        engine.load_all(outcome)?;
        let view = RunView {
            engine,
            outcome,
            results: &merged,
            data_dir: &project.data_dir,
        };
        let rendered = report(&view)?;
        for (rel, bytes) in &rendered.files {
            let path = project.reports_dir.join(rel);
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir)
                    .map_err(|e| Error::failed(format!("{}: {e}", dir.display())))?;
            }
            atomic_write(&path, bytes)?;
            files.push(path);
        }
        atomic_write(
            &project.reports_dir.join("index.html"),
            rendered.html.as_bytes(),
        )?;
    }
    atomic_write(&results_path, text.as_bytes())?;
    products::save(cache_root, &products_key, &files)?;
    if !crate::workflow::quiet() {
        // results.json and the report by name; the panel downloads beside it by number
        let mut written: Vec<String> = files
            .iter()
            .take(2)
            .map(|f| f.display().to_string())
            .collect();
        if files.len() > 2 {
            let n = files.len() - 2;
            written.push(format!(
                "{n} panel SVG{} in {}",
                if n == 1 { "" } else { "s" },
                project.reports_dir.join("panels").display()
            ));
        }
        eprintln!(
            "buckle: {ran} ran, {cached} cached, {:.2} s; wrote {}",
            outcome.record.wall_s,
            written.join(", ")
        );
    }
    Ok(0)
}

/// `buckle run-step`: compute single instances against the cache, as a cluster job does.
pub fn run_step(
    app: App,
    common: &Common,
    instances: &[String],
    array_task: bool,
    run_id: &str,
) -> Result<i32> {
    let chosen: Vec<String> = if array_task {
        let task = std::env::var("SLURM_ARRAY_TASK_ID")
            .ok()
            .and_then(|v| v.parse::<usize>().ok())
            .ok_or_else(|| {
                Error::input("--array-task: SLURM_ARRAY_TASK_ID is not set to an index")
            })?;
        let one = instances.get(task).ok_or_else(|| {
            Error::input(format!(
                "--array-task: index {task} beyond {} instances",
                instances.len()
            ))
        })?;
        vec![one.clone()]
    } else {
        instances.to_vec()
    };
    let mut project = Project::locate(common)?;
    // The coordinating run holds the lock; a job only reads what it was given.
    let engine = project.engine(common, app, Bind::Plan)?;
    for id in &chosen {
        let out = engine.run_step(id, jobs(common), run_id)?;
        if let Some(e) = out.errors.into_iter().next() {
            return Err(e);
        }
        eprintln!("buckle: run-step {id} done");
    }
    Ok(0)
}
