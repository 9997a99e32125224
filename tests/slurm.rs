//! The Slurm executor against a real (single-node) cluster. `.ci/slurm-up` starts one; where
//! no `sbatch` is on the PATH the tests say so and pass, unless BUCKLE_REQUIRE_SLURM is set
//! (CI sets it, so CI cannot skip them).

mod common;

use std::process::Command;
use std::time::{Duration, Instant};

use common::*;

fn slurm_available() -> bool {
    let found = Command::new("sh")
        .args(["-c", "command -v sbatch"])
        .output()
        .map(|o| o.status.success());
    let found = found.unwrap_or(false);
    if !found {
        assert!(
            std::env::var_os("BUCKLE_REQUIRE_SLURM").is_none(),
            "BUCKLE_REQUIRE_SLURM is set but no sbatch is on the PATH"
        );
        eprintln!("SKIPPED: no sbatch on the PATH (run .ci/slurm-up to start a local cluster)");
    }
    found
}

fn queued_named(prefix: &str) -> Vec<String> {
    let out = Command::new("squeue")
        .args(["-h", "-o", "%j"])
        .output()
        .expect("squeue");
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.starts_with(prefix))
        .map(str::to_string)
        .collect()
}

const FANOUT: &str = "\
seed: 3
steps:
  - id: sl_base
    kind: constant
    per: species
    params: {value: 1.5, sleep_ms: 10}
  - id: sl_total
    kind: sum
    needs: [sl_base]
  - id: sl_side
    kind: constant
    params: {value: 4}
";

#[test]
fn slurm_run_is_byte_identical_to_local_and_rerun_submits_nothing() {
    if !slurm_available() {
        return;
    }
    let bin = test_kinds_bin();
    let local = project(FANOUT);
    let cluster = project(FANOUT);
    let o = run(&bin, local.path(), &["run", "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&bin, cluster.path(), &["run", "--executor", "slurm"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("(array)"),
        "the fan-out is one job array: {}",
        stderr(&o)
    );
    let a = std::fs::read(local.path().join("reports/results.json")).expect("local results");
    let b = std::fs::read(cluster.path().join("reports/results.json")).expect("slurm results");
    assert_eq!(a, b);
    let again = run(&bin, cluster.path(), &["run", "--executor", "slurm"]);
    assert!(again.status.success(), "{}", stderr(&again));
    assert!(
        !stderr(&again).contains("submitted"),
        "a fresh rerun submits no job: {}",
        stderr(&again)
    );
    assert!(
        stderr(&again).contains("0 ran, 4 cached"),
        "{}",
        stderr(&again)
    );
}

#[test]
fn failed_job_stops_descendants_shows_stderr_and_spares_independent_branches() {
    if !slurm_available() {
        return;
    }
    let wf = "\
seed: 1
steps:
  - {id: sf_up, kind: constant, params: {value: 1}}
  - {id: sf_bad, kind: fail, needs: [sf_up], params: {message: boom}}
  - {id: sf_child, kind: sum, needs: [sf_bad]}
  - {id: sf_indep, kind: constant, params: {value: 2, sleep_ms: 500}}
";
    let p = project(wf);
    let bin = test_kinds_bin();
    let o = run(&bin, p.path(), &["run", "--executor", "slurm"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("step sf_bad"), "names the step: {err}");
    assert!(
        err.contains("test-kind fail: boom"),
        "shows the job's stderr: {err}"
    );
    let plan = run(&bin, p.path(), &["plan", "--json"]);
    let rows: serde_json::Value = serde_json::from_slice(&plan.stdout).expect("plan json");
    let state = |id: &str| {
        rows.as_array()
            .and_then(|a| a.iter().find(|r| r["id"] == id))
            .map(|r| r["state"].as_str().unwrap_or("").to_string())
            .unwrap_or_default()
    };
    assert_eq!(state("sf_up"), "fresh");
    assert_eq!(state("sf_indep"), "fresh", "independent branch completed");
    assert_eq!(state("sf_child"), "missing", "descendant not run");
    assert!(queued_named("buckle-sf_").is_empty(), "nothing left queued");
}

#[test]
fn interrupting_the_coordinator_cancels_its_jobs() {
    if !slurm_available() {
        return;
    }
    let wf = "\
seed: 1
steps:
  - {id: si_slow, kind: constant, params: {value: 1, sleep_ms: 60000}}
  - {id: si_after, kind: sum, needs: [si_slow]}
";
    let p = project(wf);
    let mut child = Command::new(test_kinds_bin())
        .args(["run", "--executor", "slurm"])
        .current_dir(p.path())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    let t0 = Instant::now();
    while queued_named("buckle-si_").len() < 2 {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "jobs never appeared in squeue"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    let pid = child.id().to_string();
    assert!(
        Command::new("kill")
            .args(["-INT", &pid])
            .status()
            .expect("kill")
            .success()
    );
    let status = child.wait().expect("wait");
    assert!(!status.success(), "an interrupted run fails");
    let t0 = Instant::now();
    while !queued_named("buckle-si_").is_empty() {
        assert!(
            t0.elapsed() < Duration::from_secs(30),
            "jobs left behind: {:?}",
            queued_named("buckle-si_")
        );
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// The whole paper workflow through Slurm gives the local run's results.json, byte for byte.
#[test]
fn the_whole_paper_workflow_through_slurm_matches_local() {
    if !slurm_available() {
        return;
    }
    let local = paper_project();
    let cluster = paper_project();
    let o = run(&buckle_bin(), local.path(), &["run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(
        &buckle_bin(),
        cluster.path(),
        &["run", "--executor", "slurm"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let a = std::fs::read(local.path().join("reports/results.json")).expect("local");
    let b = std::fs::read(cluster.path().join("reports/results.json")).expect("slurm");
    assert_eq!(a, b, "Slurm and local results differ");
    assert!(cluster.path().join("reports/index.html").exists());
}
