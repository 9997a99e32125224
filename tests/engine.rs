//! The workflow engine end to end, with small test-only step kinds (the paper's kinds are
//! tested elsewhere): caching, staleness, corruption, kill-safety, fan-out, failures, seeds.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use buckle::workflow::{
    Engine, Outcome, Registry, Spec, State, StepContext, StepKind, StepOutput, Table,
};
use polars::prelude::{Column, DataFrame};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// Reads a number from its data file (if any) and adds `value`.
struct Source;
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SourceParams {
    value: f64,
    #[serde(default)]
    file: Option<String>,
}
impl StepKind for Source {
    type Params = SourceParams;
    type Output = f64;
    const NAME: &'static str = "source";
    const VERSION: u32 = 1;
    fn reads(p: &SourceParams, species: Option<&str>) -> Vec<String> {
        let mut v: Vec<String> = p.file.iter().cloned().collect();
        if let Some(sp) = species {
            v.push(format!("{sp}/x.txt"));
        }
        v
    }
    fn run(p: &SourceParams, ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
        let mut x = p.value;
        for rel in Self::reads(p, ctx.species.as_deref()) {
            let text = std::fs::read_to_string(ctx.data_path(&rel)?)
                .map_err(|e| buckle::Error::input(e.to_string()))?;
            x += text
                .trim()
                .parse::<f64>()
                .map_err(|e| buckle::Error::input(format!("{rel}: {e}")))?;
        }
        Ok(StepOutput::new(x).result(format!("values.{}", ctx.instance.replace('/', "_")), x))
    }
}

/// Sums its inputs of kind `source` or `sum`, plus a random draw from its own stream.
struct Sum;
#[derive(Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct SumParams {
    #[serde(default)]
    noise: bool,
    #[serde(default)]
    fail: bool,
}
impl StepKind for Sum {
    type Params = SumParams;
    type Output = f64;
    const NAME: &'static str = "sum";
    const VERSION: u32 = 1;
    fn run(p: &SumParams, ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
        if p.fail {
            return Err(buckle::Error::failed("asked to fail"));
        }
        let mut total = 0.0;
        for (id, a) in input_ids(ctx) {
            let _ = id;
            total += a;
        }
        if p.noise {
            total += ctx.rng().random::<f64>();
        }
        let mut table = DataFrame::new(
            3,
            vec![Column::new(
                "x".into(),
                vec![total, 2.0 * total, 3.0 * total],
            )],
        )
        .map_err(|e| buckle::Error::failed(e.to_string()))?;
        let _ = &mut table;
        Ok(StepOutput::new(total).table("triple", table as Table))
    }
}

fn input_ids(ctx: &StepContext) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    for id in ["a", "b", "c", "per", "mid"] {
        if let Ok(v) = ctx.input::<Source>(id) {
            out.push((id.to_string(), v));
        } else if let Ok(v) = ctx.input::<Sum>(id) {
            out.push((id.to_string(), v));
        } else if let Ok(all) = ctx.inputs::<Source>(id) {
            out.extend(all);
        }
    }
    out
}

fn registry() -> Registry {
    let mut r = Registry::default();
    r.register::<Source>().register::<Sum>();
    r
}

const WORKFLOW: &str = "\
seed: 7
steps:
  - id: a
    kind: source
    params: {value: 1.0, file: a.txt}
  - id: b
    kind: source
    params: {value: 2.0}
  - id: per
    kind: source
    per: species
    params: {value: 0.5}
  - id: mid
    kind: sum
    needs: [a, per]
    params: {noise: true}
  - id: top
    kind: sum
    needs: [mid, b]
    panels: [fig9z]
";

struct Project {
    dir: tempfile::TempDir,
}

impl Project {
    fn new(workflow: &str) -> Project {
        let dir = tempfile::tempdir().expect("tempdir");
        std::fs::write(dir.path().join("workflow.yaml"), workflow).expect("write workflow");
        let data = dir.path().join("data");
        for sp in ["s1", "s2"] {
            std::fs::create_dir_all(data.join(sp)).expect("mkdir");
            std::fs::write(data.join(sp).join("x.txt"), "10\n").expect("write");
        }
        std::fs::write(data.join("a.txt"), "100\n").expect("write");
        Project { dir }
    }
    fn path(&self) -> &Path {
        self.dir.path()
    }
    fn engine(&self) -> Engine {
        let text = std::fs::read_to_string(self.path().join("workflow.yaml")).expect("read");
        let spec = Spec::parse("workflow.yaml", &text, &registry()).expect("parse");
        Engine::new(
            registry(),
            spec,
            &["s1".to_string(), "s2".to_string()],
            self.path().join(".buckle/cache"),
            self.path().join("data"),
            Arc::new(()),
        )
        .expect("engine")
    }
    fn states(&self, engine: &Engine) -> BTreeMap<String, State> {
        engine
            .plan(&[])
            .expect("plan")
            .into_iter()
            .map(|r| (r.id, r.state))
            .collect()
    }
}

fn stale_set(states: &BTreeMap<String, State>) -> Vec<String> {
    states
        .iter()
        .filter(|(_, s)| **s != State::Fresh)
        .map(|(k, _)| k.clone())
        .collect()
}

#[test]
fn second_run_recomputes_nothing() {
    let p = Project::new(WORKFLOW);
    let e = p.engine();
    let first = e.run(&[], 2).expect("run");
    assert!(first.errors.is_empty());
    assert!(first.record.steps.iter().all(|s| s.outcome == Outcome::Ran));
    assert_eq!(stale_set(&p.states(&e)), Vec::<String>::new());
    let second = p.engine().run(&[], 2).expect("run");
    assert!(
        second
            .record
            .steps
            .iter()
            .all(|s| s.outcome == Outcome::Cached),
        "{:?}",
        second.record.steps
    );
    assert_eq!(first.artifacts, second.artifacts);
}

#[test]
fn fan_out_and_gathering() {
    let p = Project::new(WORKFLOW);
    let e = p.engine();
    let ids: Vec<&str> = e.graph.instances.iter().map(|i| i.id.as_str()).collect();
    assert_eq!(ids, ["a", "b", "per/s1", "per/s2", "mid", "top"]);
    let out = e.run(&["top".to_string()], 1).expect("run");
    // a = 1 + 100, per/s = 0.5 + 10 each, mid = a + per/s1 + per/s2 + U(0,1), top = mid + b
    let mid: f64 = serde_json::from_value(out.artifacts["mid"].record.clone()).expect("f64");
    assert!(mid > 122.0 && mid < 123.0, "mid = {mid}");
    let top: f64 = serde_json::from_value(out.artifacts["top"].record.clone()).expect("f64");
    assert_eq!(top, mid + 2.0);
}

#[test]
fn set_makes_exactly_the_step_and_descendants_stale() {
    let p = Project::new(WORKFLOW);
    p.engine().run(&[], 2).expect("run");
    let mut e = p.engine();
    e.set_param("b.value=3.5").expect("set");
    assert_eq!(stale_set(&p.states(&e)), ["b", "top"]);
    let reason = e
        .plan(&[])
        .expect("plan")
        .into_iter()
        .find(|r| r.id == "b")
        .map(|r| r.reason);
    assert_eq!(reason.as_deref(), Some("params: value 2.0 → 3.5"));
    assert!(
        e.set_param("b.value=abc").is_err(),
        "type-checked against the kind's params"
    );
    assert!(
        e.set_param("b.nonsense=1").is_err(),
        "unknown params are refused"
    );
}

#[test]
fn editing_a_data_byte_makes_exactly_its_readers_stale() {
    let p = Project::new(WORKFLOW);
    p.engine().run(&[], 2).expect("run");
    std::fs::write(p.path().join("data/s2/x.txt"), "11\n").expect("write");
    let e = p.engine();
    assert_eq!(stale_set(&p.states(&e)), ["mid", "per/s2", "top"]);
    std::fs::write(p.path().join("data/a.txt"), "101\n").expect("write");
    assert_eq!(stale_set(&p.states(&e)), ["a", "mid", "per/s2", "top"]);
}

#[test]
fn demand_closure_runs_only_ancestors() {
    let p = Project::new(WORKFLOW);
    let e = p.engine();
    let out = e.run(&["per/s1".to_string()], 2).expect("run");
    let ran: Vec<&str> = out.record.steps.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(ran, ["per/s1"]);
    let out = e.run(&["fig9z".to_string()], 2).expect("panel target");
    assert_eq!(out.record.steps.len(), 6);
    assert!(e.run(&["nope".to_string()], 1).is_err());
}

#[test]
fn corrupted_entry_is_detected_and_recomputed() {
    let p = Project::new(WORKFLOW);
    let e = p.engine();
    let first = e.run(&[], 2).expect("run");
    let key = e
        .plan(&[])
        .expect("plan")
        .into_iter()
        .find(|r| r.id == "mid")
        .map(|r| r.key)
        .expect("mid");
    let entry = p.path().join(".buckle/cache/entries").join(&key);
    for file in ["record.json", "triple.parquet"] {
        let path = entry.join(file);
        let mut bytes = std::fs::read(&path).expect("read entry");
        let n = bytes.len() / 2;
        bytes[n] ^= 0x01;
        std::fs::write(&path, bytes).expect("write");
        let again = p.engine().run(&[], 2).expect("run");
        assert_eq!(
            again.record.corrupt_entries.len(),
            1,
            "{file}: {:?}",
            again.record.corrupt_entries
        );
        let mid = again
            .record
            .steps
            .iter()
            .find(|s| s.id == "mid")
            .expect("mid");
        assert_eq!(mid.outcome, Outcome::Ran);
        assert_eq!(again.artifacts["mid"], first.artifacts["mid"]);
    }
}

#[test]
fn failure_stops_descendants_but_not_independent_branches() {
    let wf = WORKFLOW.replace("params: {noise: true}", "params: {noise: true, fail: true}");
    let p = Project::new(&wf);
    let out = p.engine().run(&[], 2).expect("run");
    let outcome: BTreeMap<&str, Outcome> = out
        .record
        .steps
        .iter()
        .map(|s| (s.id.as_str(), s.outcome))
        .collect();
    assert_eq!(outcome["mid"], Outcome::Failed);
    assert_eq!(outcome["top"], Outcome::Skipped);
    for done in ["a", "b", "per/s1", "per/s2"] {
        assert_eq!(outcome[done], Outcome::Ran);
    }
    assert_eq!(out.errors.len(), 1);
    assert!(
        out.errors[0].message.starts_with("step mid: asked to fail"),
        "{}",
        out.errors[0]
    );
}

fn entries(cache: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let root = cache.join("entries");
    for e in std::fs::read_dir(&root).expect("entries").flatten() {
        for f in std::fs::read_dir(e.path()).expect("entry").flatten() {
            let rel = format!(
                "{}/{}",
                e.file_name().to_string_lossy(),
                f.file_name().to_string_lossy()
            );
            out.insert(rel, std::fs::read(f.path()).expect("read"));
        }
    }
    out
}

#[test]
fn jobs_one_and_two_give_byte_identical_artifacts() {
    let p1 = Project::new(WORKFLOW);
    let p2 = Project::new(WORKFLOW);
    p1.engine().run(&[], 1).expect("run");
    p2.engine().run(&[], 2).expect("run");
    let a = entries(&p1.path().join(".buckle/cache"));
    let b = entries(&p2.path().join(".buckle/cache"));
    assert_eq!(
        a.len(),
        6 * 3 + 2,
        "summary + record + manifest per entry, plus two tables"
    );
    assert_eq!(a, b);
}

/// Child half of the kill test: runs the workflow with a stalled cache write. Not a test of
/// its own (it asserts nothing): ignored, and run only by `sigkill_mid_write_leaves_nothing_served`
/// in a subprocess with `--ignored`.
#[test]
#[ignore = "the child process of sigkill_mid_write_leaves_nothing_served"]
fn child_run_for_kill_test() {
    let Ok(dir) = std::env::var("BUCKLE_TEST_KILL_DIR") else {
        return;
    };
    let p = Project {
        dir: tempfile::TempDir::new_in(&dir).expect("dir"),
    };
    let _ = p.dir.path();
    let dir = PathBuf::from(dir);
    let text = std::fs::read_to_string(dir.join("workflow.yaml")).expect("read");
    let spec = Spec::parse("workflow.yaml", &text, &registry()).expect("parse");
    let e = Engine::new(
        registry(),
        spec,
        &["s1".into(), "s2".into()],
        dir.join(".buckle/cache"),
        dir.join("data"),
        Arc::new(()),
    )
    .expect("engine");
    let _ = e.run(&["a".to_string()], 1);
}

#[test]
fn sigkill_mid_write_leaves_nothing_served() {
    let p = Project::new(WORKFLOW);
    let exe = std::env::current_exe().expect("exe");
    let mut child = std::process::Command::new(exe)
        .args([
            "--exact",
            "child_run_for_kill_test",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("BUCKLE_TEST_KILL_DIR", p.path())
        .env("BUCKLE_FAULT_PAUSE_MS", "30000")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn child");
    // Wait until the child is inside the stalled write (its temp dir holds record.json).
    let tmp = p.path().join(".buckle/cache/tmp");
    let mut inside = false;
    for _ in 0..600 {
        if let Ok(rd) = std::fs::read_dir(&tmp)
            && rd.flatten().any(|e| e.path().join("record.json").exists())
        {
            inside = true;
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.kill().expect("SIGKILL");
    let _ = child.wait();
    assert!(inside, "child never reached the stalled write");
    let e = p.engine();
    let states = p.states(&e);
    assert_eq!(
        states["a"],
        State::Missing,
        "a half-written entry must not count as cached"
    );
    let out = e.run(&["a".to_string()], 1).expect("run after kill");
    assert_eq!(out.record.steps[0].outcome, Outcome::Ran);
    assert_eq!(
        std::fs::read_dir(&tmp).expect("tmp").count(),
        0,
        "the dead run's temp dir is swept"
    );
}

#[test]
fn same_seed_same_draws_other_seed_other_draws() {
    let p1 = Project::new(WORKFLOW);
    let p2 = Project::new(&WORKFLOW.replace("seed: 7", "seed: 8"));
    let a = p1.engine().run(&["mid".to_string()], 1).expect("run");
    let b = p2.engine().run(&["mid".to_string()], 2).expect("run");
    let c = Project::new(WORKFLOW)
        .engine()
        .run(&["mid".to_string()], 2)
        .expect("run");
    assert_ne!(a.artifacts["mid"], b.artifacts["mid"]);
    assert_eq!(a.artifacts["mid"], c.artifacts["mid"]);
}

#[test]
fn a_second_run_waits_for_the_cache_lock() {
    let p = Project::new(WORKFLOW);
    let cache = buckle::workflow::Cache::open(p.path().join(".buckle/cache")).expect("cache");
    let held = cache.lock().expect("first lock");
    let engine = p.engine();
    let (tx, rx) = std::sync::mpsc::channel();
    let worker = std::thread::spawn(move || {
        let out = engine.run(&[], 1).map(|o| o.errors.len());
        let _ = tx.send(());
        out
    });
    assert!(
        rx.recv_timeout(std::time::Duration::from_millis(400))
            .is_err(),
        "the second run must wait while the lock is held"
    );
    drop(held);
    assert_eq!(worker.join().expect("join").expect("run"), 0);
}

/// Appends its instance id to the file `log` when it runs (the order steps start in).
struct Stamp;
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StampParams {
    log: String,
}
impl StepKind for Stamp {
    type Params = StampParams;
    type Output = f64;
    const NAME: &'static str = "stamp";
    const VERSION: u32 = 1;
    fn run(p: &StampParams, ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
        use std::io::Write;
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&p.log)
            .map_err(|e| buckle::Error::failed(e.to_string()))?;
        writeln!(f, "{}", ctx.instance).map_err(|e| buckle::Error::failed(e.to_string()))?;
        Ok(StepOutput::new(0.0))
    }
}

/// A stamp its kind expects to take ten seconds (`StepKind::EXPECTED_S`).
struct SlowStamp;
impl StepKind for SlowStamp {
    type Params = StampParams;
    type Output = f64;
    const NAME: &'static str = "slow_stamp";
    const VERSION: u32 = 1;
    const EXPECTED_S: f64 = 10.0;
    fn run(p: &StampParams, ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
        Stamp::run(p, ctx)
    }
}

/// Critical-path order: on one job, a three-step chain declared after an independent step
/// starts first on a first run (equal expected times: the path counts steps); the independent
/// step starts first once the history says it takes longer than the whole chain, and on a
/// first run when its kind expects it to.
#[test]
fn the_longest_remaining_path_starts_first() {
    let p = Project::new("");
    let log = p.path().join("order.log");
    let stamp = format!("kind: stamp\n    params: {{log: {}}}", log.display());
    let workflow = format!(
        "seed: 1\nsteps:\n  - id: solo\n    {stamp}\n  - id: c1\n    {stamp}\n  \
         - id: c2\n    needs: [c1]\n    {stamp}\n  - id: c3\n    needs: [c2]\n    {stamp}\n"
    );
    let mut r = Registry::default();
    r.register::<Stamp>();
    let engine = |cache: &str, history: Option<PathBuf>| {
        let spec = Spec::parse("workflow.yaml", &workflow, &r).expect("parse");
        let mut e = Engine::new(
            r.clone(),
            spec,
            &[],
            p.path().join(cache),
            p.path().join("data"),
            Arc::new(()),
        )
        .expect("engine");
        e.history = history;
        e
    };
    let order = || -> Vec<String> {
        let text = std::fs::read_to_string(&log).expect("log");
        std::fs::remove_file(&log).expect("clear log");
        text.lines().map(str::to_string).collect()
    };
    let runs = p.path().join("runs");
    std::fs::create_dir_all(&runs).expect("mkdir");
    let first = engine("cache1", Some(runs.clone()))
        .run(&[], 1)
        .expect("run");
    assert!(first.errors.is_empty(), "{:?}", first.errors);
    assert_eq!(order(), ["c1", "c2", "solo", "c3"]);

    let mut record = first.record.clone();
    for s in &mut record.steps {
        s.wall_s = if s.id == "solo" { 10.0 } else { 1.0 };
    }
    let json = serde_json::to_vec(&record).expect("record");
    std::fs::write(runs.join("20260101T000000Z-1.json"), json).expect("write record");
    let second = engine("cache2", Some(runs)).run(&[], 1).expect("run");
    assert!(second.errors.is_empty());
    assert_eq!(order(), ["solo", "c1", "c2", "c3"]);

    let slow = workflow.replacen("kind: stamp", "kind: slow_stamp", 1);
    let mut r = Registry::default();
    r.register::<Stamp>().register::<SlowStamp>();
    let spec = Spec::parse("workflow.yaml", &slow, &r).expect("parse");
    let e = Engine::new(
        r,
        spec,
        &[],
        p.path().join("cache3"),
        p.path().join("data"),
        Arc::new(()),
    )
    .expect("engine");
    assert!(e.run(&[], 1).expect("run").errors.is_empty());
    assert_eq!(
        order(),
        ["solo", "c1", "c2", "c3"],
        "no history: the kind's hint"
    );
}

static LOADS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

fn counting_loader(_: &Path) -> buckle::Result<buckle::workflow::Env> {
    LOADS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    Ok(Arc::new(42u32))
}

/// Reads the environment (as the dataset steps do).
struct ReadsEnv;
impl StepKind for ReadsEnv {
    type Params = SumParams;
    type Output = f64;
    const NAME: &'static str = "reads_env";
    const VERSION: u32 = 1;
    fn run(_: &SumParams, ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
        Ok(StepOutput::new(f64::from(*ctx.env::<u32>()?)))
    }
}

/// The environment is loaded when the data are first validated, and afterwards only by a
/// run with a step that reads it: not by one whose steps never ask (issue 16).
#[test]
fn the_environment_loads_only_for_a_step_that_reads_it() {
    let p = Project::new("");
    let workflow = "seed: 1\nsteps:\n  - id: plain\n    kind: source\n    params: {value: 1.0}\n  \
                    - id: data\n    kind: reads_env\n";
    let mut r = registry();
    r.register::<ReadsEnv>();
    let engine = || {
        let spec = Spec::parse("workflow.yaml", workflow, &r).expect("parse");
        Engine::lazy(
            r.clone(),
            spec,
            &[],
            p.path().join("cache"),
            p.path().join("data"),
            Some(counting_loader),
        )
        .expect("engine")
    };
    let loads = || LOADS.load(std::sync::atomic::Ordering::SeqCst);
    let e = engine();
    assert_eq!(loads(), 1, "validated on first sight of the data");
    let o = e.run(&["plain".to_string()], 2).expect("run");
    assert!(o.errors.is_empty(), "{:?}", o.errors);
    let mut again = engine();
    again.force("plain").expect("force");
    let o = again.run(&["plain".to_string()], 2).expect("run");
    assert!(o.errors.is_empty());
    assert_eq!(o.record.steps[0].outcome, Outcome::Ran);
    assert_eq!(
        loads(),
        1,
        "validated before; the step that ran did not read it"
    );
    let o = engine().run(&[], 2).expect("run");
    assert!(o.errors.is_empty(), "{:?}", o.errors);
    assert_eq!(loads(), 2, "the step that reads it loads it");
}

static TABLE_BUILDS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// A table built from its record only when read (`StepOutput::table_deferred`), counted.
struct Deferred;
impl StepKind for Deferred {
    type Params = SourceParams;
    type Output = f64;
    const NAME: &'static str = "deferred";
    const VERSION: u32 = 1;
    fn run(p: &SourceParams, _: &StepContext) -> buckle::Result<StepOutput<f64>> {
        let v = p.value;
        Ok(StepOutput::new(v).table_deferred("tab", move || {
            TABLE_BUILDS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            DataFrame::new(2, vec![Column::new("x".into(), vec![v, 2.0 * v])])
                .map_err(|e| buckle::Error::failed(e.to_string()))
        }))
    }
}

/// Sums the deferred table of its input `t`.
struct ReadsTable;
impl StepKind for ReadsTable {
    type Params = SumParams;
    type Output = f64;
    const NAME: &'static str = "reads_table";
    const VERSION: u32 = 1;
    fn run(_: &SumParams, ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
        let table = ctx
            .input_artifact("t")?
            .table("tab")
            .map_err(buckle::Error::failed)?;
        let x = table
            .column("x")
            .map_err(|e| buckle::Error::failed(e.to_string()))?;
        let x = x.f64().map_err(|e| buckle::Error::failed(e.to_string()))?;
        Ok(StepOutput::new(x.iter().flatten().sum::<f64>()))
    }
}

/// A deferred table is built for a new entry (and stored whole), for a dependant that reads
/// it, and never for a forced rerun whose entry exists (issue 16: the forced sweep built its
/// snapshot table only to drop it).
#[test]
fn a_deferred_table_is_built_only_when_stored_or_read() {
    let p = Project::new("");
    let workflow = "seed: 1\nsteps:\n  - id: t\n    kind: deferred\n    params: {value: 3.0}\n  \
                    - id: u\n    kind: reads_table\n    needs: [t]\n";
    let mut r = registry();
    r.register::<Deferred>().register::<ReadsTable>();
    let engine = || {
        let spec = Spec::parse("workflow.yaml", workflow, &r).expect("parse");
        Engine::new(
            r.clone(),
            spec,
            &[],
            p.path().join("cache"),
            p.path().join("data"),
            Arc::new(()),
        )
        .expect("engine")
    };
    let builds = || TABLE_BUILDS.load(std::sync::atomic::Ordering::SeqCst);
    let o = engine().run(&["t".to_string()], 2).expect("run");
    assert!(o.errors.is_empty(), "{:?}", o.errors);
    assert_eq!(builds(), 1, "built to be stored");
    let key = o.rows[0].key.clone();
    let mut forced = engine();
    forced.force("t").expect("force");
    let o = forced.run(&["t".to_string()], 2).expect("run");
    assert_eq!(o.record.steps[0].outcome, Outcome::Ran);
    assert_eq!(
        builds(),
        1,
        "a forced rerun of a cached entry builds nothing"
    );
    let stored = engine().cache.load(&key).expect("load");
    let x = stored.table("tab").expect("stored table");
    let stored_x: Vec<f64> = x
        .column("x")
        .unwrap()
        .f64()
        .unwrap()
        .iter()
        .flatten()
        .collect();
    assert_eq!(stored_x, [3.0, 6.0]);
    let mut both = engine();
    both.force("t").expect("force");
    both.force("u").expect("force");
    let o = both.run(&["u".to_string()], 2).expect("run");
    assert!(o.errors.is_empty(), "{:?}", o.errors);
    assert_eq!(builds(), 2, "built once more, for the dependant");
    let u = o.artifacts.get("u").expect("u ran");
    assert_eq!(u.record, serde_json::json!(9.0));
    let t = o.artifacts.get("t").expect("t ran");
    assert_eq!(
        t.table("tab").expect("t's table"),
        x,
        "the same table as stored"
    );
    assert_eq!(builds(), 2, "and kept, not built again");
}

/// `widen` takes the whole workflow's plan made beforehand (`cli::run::execute` makes it
/// while the run record is written) in place of its own, and an error of that plan is its
/// error: rows, keys and states are the same either way.
#[test]
fn widen_uses_a_whole_plan_made_beforehand() {
    let p = Project::new(WORKFLOW);
    let e = p.engine();
    let targets = ["mid".to_string()];
    let mut own = e
        .run_lazy(&targets, 2, &buckle::workflow::Local)
        .expect("run");
    e.widen(&mut own, false).expect("widen");
    let mut given = e
        .run_lazy(&targets, 2, &buckle::workflow::Local)
        .expect("run");
    given.whole_plan = Some(Ok(e.plan(&[]).expect("plan")));
    e.widen(&mut given, false).expect("widen");
    let rows = |o: &buckle::workflow::RunOutcome| -> Vec<(String, String, State)> {
        o.rows
            .iter()
            .map(|r| (r.id.clone(), r.key.clone(), r.state))
            .collect()
    };
    assert_eq!(rows(&given), rows(&own));
    assert!(given.whole_plan.is_none(), "taken");
    let mut failed = e
        .run_lazy(&targets, 2, &buckle::workflow::Local)
        .expect("run");
    failed.whole_plan = Some(Err(buckle::Error::input(
        "data/x.csv: row 3, column 2: bad",
    )));
    let err = e.widen(&mut failed, false).expect_err("the plan's error");
    assert!(err.to_string().contains("row 3, column 2"), "{err}");
}
