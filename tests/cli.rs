//! The command-line contract: exit codes, one-line errors, `plan --json`, `dag`, staleness.

mod common;

use common::*;

const WF: &str = "\
seed: 5
steps:
  - id: base
    kind: constant
    per: species
    params: {value: 1, file: shared.txt}
  - id: total
    kind: sum
    needs: [base]
    panels: [fig1z]
  - id: other
    kind: constant
    params: {value: 7}
";

fn with_shared(p: &tempfile::TempDir) {
    std::fs::write(p.path().join("data/shared.txt"), "3").expect("write");
}

fn states(bin: &std::path::Path, dir: &std::path::Path, extra: &[&str]) -> Vec<(String, String)> {
    let mut args = vec!["plan", "--json"];
    args.extend_from_slice(extra);
    let o = run(bin, dir, &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<serde_json::Value> =
        serde_json::from_slice(&o.stdout).expect("plan --json is one array");
    rows.iter()
        .map(|r| {
            assert!(r["reason"].is_string());
            (
                r["id"].as_str().unwrap_or("").to_string(),
                r["state"].as_str().unwrap_or("").to_string(),
            )
        })
        .collect()
}

#[test]
fn run_then_plan_is_all_fresh_and_set_makes_only_descendants_stale() {
    let p = project(WF);
    with_shared(&p);
    let bin = test_kinds_bin();
    let before = states(&bin, p.path(), &[]);
    assert!(before.iter().all(|(_, s)| s == "missing"), "{before:?}");
    let o = run(&bin, p.path(), &["run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let results: serde_json::Value = serde_json::from_slice(
        &std::fs::read(p.path().join("reports/results.json")).expect("results"),
    )
    .expect("json");
    assert_eq!(results["values"]["total"], 4.0 + 4.0);
    assert!(
        states(&bin, p.path(), &[])
            .iter()
            .all(|(_, s)| s == "fresh")
    );
    let after_set = states(&bin, p.path(), &["--set", "other.value=8"]);
    let stale: Vec<&str> = after_set
        .iter()
        .filter(|(_, s)| s != "fresh")
        .map(|(i, _)| i.as_str())
        .collect();
    assert_eq!(stale, ["other"]);
    let forced = states(&bin, p.path(), &["--force", "base/s2"]);
    let stale: Vec<&str> = forced
        .iter()
        .filter(|(_, s)| s != "fresh")
        .map(|(i, _)| i.as_str())
        .collect();
    assert_eq!(stale, ["base/s2"]);
}

#[test]
fn panel_targets_run_only_their_closure() {
    let p = project(WF);
    with_shared(&p);
    let bin = test_kinds_bin();
    let o = run(&bin, p.path(), &["run", "fig1z"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = states(&bin, p.path(), &[]);
    let other = s
        .iter()
        .find(|(i, _)| i == "other")
        .map(|(_, s)| s.as_str());
    assert_eq!(other, Some("missing"), "fig1z does not need 'other'");
}

#[test]
fn dag_prints_dot_and_mermaid() {
    let p = project(WF);
    let bin = test_kinds_bin();
    let dot = stdout(&run(&bin, p.path(), &["dag"]));
    assert!(dot.starts_with("digraph buckle {"));
    assert!(dot.contains("\"base/s1\" -> \"total\""));
    let mm = stdout(&run(&bin, p.path(), &["dag", "--format", "mermaid"]));
    assert!(mm.starts_with("flowchart LR"));
    assert_eq!(mm.matches("-->").count(), 2);
}

#[test]
fn usage_and_input_errors_exit_2_with_one_line() {
    let bin = test_kinds_bin();
    let cases: &[(&str, &[&str], &str)] = &[
        (
            "seed: 1\nsteps:\n  - {id: a, kind: constant, params: {value: 1}, colour: 2}\n",
            &["run"],
            "workflow.yaml:3:",
        ),
        (
            "seed: 1\nsteps:\n  - {id: a, kind: nope}\n",
            &["plan"],
            "unknown step kind 'nope'",
        ),
        (
            "seed: 1\nsteps:\n  - {id: a, kind: sum, needs: [b]}\n  - {id: b, kind: sum, needs: [a]}\n",
            &["dag"],
            "dependency cycle",
        ),
        (
            "seed: 1\nsteps:\n  - {id: a, kind: constant, params: {value: x}}\n",
            &["run"],
            "workflow.yaml:3:",
        ),
        (
            WF,
            &["run", "no_such_target"],
            "unknown target 'no_such_target'",
        ),
        (
            WF,
            &["plan", "--set", "other.value=abc"],
            "--set 'other.value=abc'",
        ),
        (
            WF,
            &["plan", "--set", "novalue"],
            "expected STEP.PARAM=VALUE",
        ),
        (
            WF,
            &["plan", "--set", "other.value=.nan"],
            "non-finite number",
        ),
        (WF, &["plan", "--force", "ghost"], "unknown target 'ghost'"),
        (WF, &["run", "--jobs"], ""),
        (WF, &["frobnicate"], ""),
        (
            "seed: 1\nsteps:\n  - {id: a, kind: constant, params: {value: 1}, needs: [b/s9]}\n  - {id: b, kind: constant, per: species, params: {value: 1}}\n",
            &["plan"],
            "no such instance",
        ),
    ];
    for (wf, args, want) in cases {
        let p = project(wf);
        let o = run(&bin, p.path(), args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: expected '{want}' in {err}");
        if !want.is_empty() {
            assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
        }
        assert!(
            !p.path().join("reports/results.json").exists(),
            "nothing written on error"
        );
    }
    let o = run(
        &bin,
        std::path::Path::new("/"),
        &["plan", "--workflow", "/nonexistent/workflow.yaml"],
    );
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn a_failing_step_exits_1_and_names_the_step() {
    let wf = "seed: 1\nsteps:\n  - {id: boom, kind: fail, params: {message: x}}\n  - {id: fine, kind: constant, params: {value: 1}}\n";
    let p = project(wf);
    let o = run(&test_kinds_bin(), p.path(), &["run"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("step boom: failed on purpose"),
        "{}",
        stderr(&o)
    );
}
