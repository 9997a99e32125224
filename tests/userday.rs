//! The user's day (issue 17) through the binary: intermediates in hand (`show`, Parquet that
//! polars reads), a cache that can be pruned without losing what is current (`gc`), two runs
//! compared (`diff`), and output that survives a closed pipe.

mod common;

use std::process::{Command, Stdio};

use common::{buckle_bin, paper_project as project, run, stderr, stdout};
use polars::prelude::{ParquetReader, SerReader};

const LOGISTIC: &str = "logistic/oscillatoria_lutea";

#[test]
fn show_prints_a_cached_output_as_json_and_a_table_as_parquet() {
    let p = project();
    let o = run(
        &buckle_bin(),
        p.path(),
        &[
            "run",
            LOGISTIC,
            "kirchhoff_sweep",
            "--set",
            "logistic.bootstrap=20",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(
        &buckle_bin(),
        p.path(),
        &[
            "show",
            LOGISTIC,
            "--format",
            "json",
            "--set",
            "logistic.bootstrap=20",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    assert_eq!(doc["instance"], LOGISTIC);
    assert_eq!(doc["kind"], "buckling_logistic");
    assert!(doc["record"].is_object(), "{doc}");
    let median = &doc["results"]["species.oscillatoria_lutea.critical_length_um.median"];
    assert!(median.as_f64().is_some_and(|v| v > 0.0), "{doc}");

    // Without the override the entry is not the one the workflow now produces: refused.
    let o = run(&buckle_bin(), p.path(), &["show", LOGISTIC]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no fresh entry"), "{}", stderr(&o));
    let o = run(&buckle_bin(), p.path(), &["show", "logistic"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("per species"), "{}", stderr(&o));

    // The profile library is a table: it reads back in polars, as the cache holds it.
    let o = run(&buckle_bin(), p.path(), &["show", "kirchhoff_sweep"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    let table = doc["tables"][0].as_str().expect("a table").to_string();
    let out = p.path().join("library.parquet");
    let o = run(
        &buckle_bin(),
        p.path(),
        &[
            "show",
            "kirchhoff_sweep",
            "--table",
            &table,
            "--out",
            out.to_str().expect("utf8"),
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let df = ParquetReader::new(std::fs::File::open(&out).expect("parquet"))
        .finish()
        .expect("polars reads it");
    assert!(df.height() > 0 && df.width() > 1, "{df:?}");
    let o = run(
        &buckle_bin(),
        p.path(),
        &["show", "kirchhoff_sweep", "--path"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = std::path::PathBuf::from(stdout(&o).trim());
    assert!(dir.join("summary.json").is_file() && dir.join("MANIFEST.json").is_file());
}

#[test]
fn usage_errors_exit_two() {
    let p = project();
    for args in [
        &["run", "--jobs", "0"][..],
        &["clean", "--force", "nonexistent"],
        &["plan", "--no-such-flag"],
    ] {
        let o = run(&buckle_bin(), p.path(), args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
    assert!(
        !p.path().join(".buckle/cache/entries").exists() || {
            std::fs::read_dir(p.path().join(".buckle/cache/entries"))
                .map(|d| d.count() == 0)
                .unwrap_or(true)
        }
    );
    let o = run(&buckle_bin(), p.path(), &["completions", "bash"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("_buckle()"),
        "a bash completion function"
    );
}

#[test]
fn gc_removes_only_what_the_workflow_cannot_reach() {
    let p = project();
    for b in ["20", "21", "22"] {
        let set = format!("logistic.bootstrap={b}");
        let o = run(&buckle_bin(), p.path(), &["run", LOGISTIC, "--set", &set]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let o = run(&buckle_bin(), p.path(), &["run", LOGISTIC]);
    assert!(o.status.success(), "{}", stderr(&o));
    let entries = || {
        std::fs::read_dir(p.path().join(".buckle/cache/entries"))
            .expect("entries")
            .count()
    };
    let before = entries();
    let o = run(&buckle_bin(), p.path(), &["gc", "--dry-run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let listed = stdout(&o).lines().count();
    assert_eq!(listed, 3, "the three --set entries: {}", stdout(&o));
    assert!(stdout(&o).contains("buckling_logistic"), "{}", stdout(&o));
    assert_eq!(entries(), before, "a dry run removes nothing");
    // the last two runs: the current one and bootstrap=22, whose entry is kept for `diff`
    let o = run(
        &buckle_bin(),
        p.path(),
        &["gc", "--dry-run", "--keep-runs", "2"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 2, "{}", stdout(&o));
    // ... unless the cache must fit in a byte: then what the old runs used goes too
    let o = run(
        &buckle_bin(),
        p.path(),
        &["gc", "--dry-run", "--keep-runs", "2", "--max-size", "1B"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().count(), 3, "{}", stdout(&o));
    let o = run(&buckle_bin(), p.path(), &["gc", "--max-size", "12 parsecs"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = run(&buckle_bin(), p.path(), &["gc"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(entries(), before - 3);
    let o = run(&buckle_bin(), p.path(), &["plan", LOGISTIC, "--json"]);
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).expect("plan json");
    assert!(
        rows.iter().all(|r| r["state"] == "fresh"),
        "still all fresh after gc: {rows:?}"
    );
}

#[test]
fn diff_names_the_parameter_and_the_changed_results() {
    let bending = "bending/oscillatoria_lutea";
    let p = project();
    let o = run(&buckle_bin(), p.path(), &["run", bending]);
    assert!(o.status.success(), "{}", stderr(&o));
    // run ids have a one-second resolution: the second run must sort after the first
    std::thread::sleep(std::time::Duration::from_millis(1100));
    let o = run(
        &buckle_bin(),
        p.path(),
        &["run", bending, "--set", "bending.span_um=45"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&buckle_bin(), p.path(), &["diff"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("param   bending.span_um: (unset) -> 45"),
        "{text}"
    );
    assert!(text.contains(&format!("step    {bending}: key")), "{text}");
    assert!(
        text.contains("result  species.oscillatoria_lutea.bending_modulus_Jm.median:"),
        "{text}"
    );
    assert!(
        !text.contains("step    calibration"),
        "unchanged steps are not listed: {text}"
    );
    // the same as JSON, with absolute and relative change of each number
    let o = run(&buckle_bin(), p.path(), &["diff", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let d: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("diff --json");
    assert_eq!(d["params"][0]["name"], "bending.span_um");
    assert_eq!(d["params"][0]["to"], 45.0);
    let step = d["steps"]
        .as_array()
        .expect("steps")
        .iter()
        .find(|s| s["id"] == bending)
        .expect("the bending step");
    let median = step["results"]
        .as_array()
        .expect("results")
        .iter()
        .find(|c| c["name"] == "species.oscillatoria_lutea.bending_modulus_Jm.median")
        .expect("the median");
    let (from, to) = (
        median["from"].as_f64().expect("from"),
        median["to"].as_f64().expect("to"),
    );
    let relative = median["relative"].as_f64().expect("relative");
    assert!(
        (relative - (to - from) / from.abs()).abs() < 1e-12,
        "{median}"
    );
    // B = Δx³/48 · dP/dd: the span enters cubed (45 µm against the 80 µm default)
    assert!(
        (to / from - (45.0f64 / 80.0).powi(3)).abs() < 1e-9,
        "{median}"
    );
}

/// Issue 17's own case: a bootstrap count changes no results.json key (Lc's SE is the
/// information matrix's), so diff names what did change in the step's output.
#[test]
fn diff_of_a_bootstrap_count_lists_the_changed_output() {
    let p = project();
    let o = run(&buckle_bin(), p.path(), &["run", LOGISTIC]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::thread::sleep(std::time::Duration::from_millis(1100));
    let o = run(
        &buckle_bin(),
        p.path(),
        &["run", LOGISTIC, "--set", "logistic.bootstrap=100"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&buckle_bin(), p.path(), &["diff"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("param   logistic.bootstrap: (unset) -> 100"),
        "{text}"
    );
    assert!(
        text.contains("output  analysis.bootstrap.replicates: 200 -> 100 (-1.0000e2, -50.000 %)"),
        "{text}"
    );
    assert!(
        text.contains("output  analysis.bootstrap.median_um.se: "),
        "{text}"
    );
}

#[test]
fn dag_draws_a_targets_closure_coloured_by_state_and_quiet_is_quiet() {
    let p = project();
    let o = run(&buckle_bin(), p.path(), &["run", "--quiet", "fig3b"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o), "", "--quiet says nothing when all is well");
    let o = run(&buckle_bin(), p.path(), &["dag", "fig3c", "--state"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let dot = stdout(&o);
    let nodes: Vec<&str> = dot.lines().filter(|l| l.contains("[label=")).collect();
    assert_eq!(nodes.len(), 2, "fig3c and its logistic fit: {dot}");
    assert!(
        dot.contains("\"logistic/kamptonema_animale\" -> \"fig3c\""),
        "{dot}"
    );
    // fig3b's run made K. animale's fit? No: fig3b is O. lutea's; fig3c's closure is missing
    assert!(
        nodes.iter().all(|n| n.contains("tooltip=\"missing\"")),
        "{dot}"
    );
    let o = run(
        &buckle_bin(),
        p.path(),
        &["dag", "fig3b", "--state", "--format", "mermaid"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("class n"), "{}", stdout(&o));
    assert!(stdout(&o).contains(" fresh\n"), "{}", stdout(&o));
}

#[test]
fn a_closed_pipe_ends_output_quietly() {
    let p = project();
    let mut child = Command::new(buckle_bin())
        .arg("plan")
        .current_dir(p.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // Close the read end at once, as `head -0` would.
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!String::from_utf8_lossy(&out.stderr).contains("panicked"));
}
