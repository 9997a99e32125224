//! Issue "Trust", declared reads only: every kind of the paper's workflow runs on the committed
//! data, and the run record's per-step `touched` list (what `StepContext::touch` and the typed
//! accessors of `steps::data` recorded) must lie inside what the kind declared — the data files
//! in its cache key. The data sit under a folder name no step could guess (`data: measured`),
//! and the binary runs from an empty directory, so a step that reached for `data/…` by a path
//! of its own would fail instead of passing unseen.

mod common;

use std::collections::BTreeSet;

use common::{buckle_bin, copy_dir, stderr};
use serde_json::Value;

#[test]
fn every_kind_reads_only_what_it_declared() {
    let repo = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let project = tempfile::tempdir().expect("tempdir");
    let elsewhere = tempfile::tempdir().expect("tempdir");
    let wf = std::fs::read_to_string(repo.join("workflow.yaml")).expect("workflow");
    assert!(
        wf.contains("\ndata: data\n"),
        "the workflow names its data folder"
    );
    std::fs::write(
        project.path().join("workflow.yaml"),
        wf.replacen("\ndata: data\n", "\ndata: measured\n", 1),
    )
    .expect("write");
    copy_dir(&repo.join("data"), &project.path().join("measured"));
    let workflow = project.path().join("workflow.yaml");
    let o = std::process::Command::new(buckle_bin())
        .arg("run")
        .arg("--workflow")
        .arg(&workflow)
        .current_dir(elsewhere.path())
        .output()
        .expect("spawn");
    assert!(o.status.success(), "{}", stderr(&o));

    let record: Value = serde_json::from_slice(
        &std::fs::read(project.path().join(".buckle/runs/last.json")).expect("run record"),
    )
    .expect("json");
    let steps = record["steps"].as_array().expect("steps");
    let mut reading = 0;
    for s in steps {
        let id = s["id"].as_str().expect("id");
        let state = project
            .path()
            .join(".buckle/cache/state")
            .join(format!("{}.json", id.replace('/', "__")));
        let parts: Value =
            serde_json::from_slice(&std::fs::read(&state).expect("key parts")).expect("json");
        let declared: BTreeSet<&str> = parts["data"]
            .as_object()
            .expect("data")
            .keys()
            .map(String::as_str)
            .collect();
        let touched: BTreeSet<&str> = s["touched"]
            .as_array()
            .map(|t| t.iter().filter_map(Value::as_str).collect())
            .unwrap_or_default();
        let undeclared: Vec<&&str> = touched.difference(&declared).collect();
        assert!(
            undeclared.is_empty(),
            "{id} read {undeclared:?} without declaring it (declared {declared:?})"
        );
        reading += usize::from(!touched.is_empty());
    }
    // the recorder must see the reads, or the check above passes vacuously
    assert!(
        reading >= 10,
        "only {reading} of {} steps recorded a data read",
        steps.len()
    );
    for id in [
        "calibration",
        "bending/oscillatoria_lutea",
        "fig3b",
        "truth",
    ] {
        let s = steps.iter().find(|s| s["id"] == id).expect("step ran");
        assert!(
            s["touched"].as_array().is_some_and(|t| !t.is_empty()),
            "{id} reads data: {s}"
        );
    }
}
