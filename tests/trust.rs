//! Issue "Trust": the three ways the cache served a wrong result, as regression tests (each fails
//! on the code before the fix), and the provenance of a run: overrides in the report, results
//! and run record, reasons with values, byte-identical cache entries from two cold runs.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::{buckle_bin, paper_project as project, run, stderr};
use serde_json::Value;

fn results(dir: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(dir.join("reports/results.json")).expect("results"))
        .expect("json")
}

fn pipette_k(dir: &Path) -> f64 {
    results(dir)["calibration"]["pipette_k_nN_per_um"]["value"]
        .as_f64()
        .expect("k")
}

/// Scale every droplet weight of `data_dir/calibration.csv` by 1.1 (k scales with it) and
/// re-pin the manifest's checksums, as a user would after an intended edit.
fn heavier_droplets(project: &Path, data_dir: &str) {
    let path = project.join(data_dir).join("calibration.csv");
    let text = std::fs::read_to_string(&path).expect("calibration");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    let col = header
        .split(',')
        .position(|c| c == "weight_nN")
        .expect("weight column");
    let mut out = format!("{header}\n");
    for l in lines {
        let mut cells: Vec<String> = l.split(',').map(str::to_string).collect();
        let w: f64 = cells[col].parse().expect("weight");
        cells[col] = format!("{}", w * 1.1);
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    std::fs::write(&path, out).expect("write");
    let o = run(&buckle_bin(), project, &["data", "pin", "--data", data_dir]);
    assert!(o.status.success(), "pin: {}", stderr(&o));
}

fn plan_rows(dir: &Path, args: &[&str]) -> Vec<Value> {
    let mut a = vec!["plan", "--json"];
    a.extend_from_slice(args);
    let o = run(&buckle_bin(), dir, &a);
    assert!(o.status.success(), "plan: {}", stderr(&o));
    serde_json::from_slice::<Vec<Value>>(&o.stdout).expect("plan json")
}

fn state_of<'a>(rows: &'a [Value], id: &str) -> &'a str {
    rows.iter()
        .find(|r| r["id"] == id)
        .and_then(|r| r["state"].as_str())
        .unwrap_or("absent")
}

/// Wrong result 1a: the dataset was loaded from `./data` whatever `data:` said, while the keys
/// hashed the files under `data:`.
#[test]
fn runs_read_the_data_folder_the_workflow_names() {
    let p = project();
    common::copy_dir(&p.path().join("data"), &p.path().join("data2"));
    heavier_droplets(p.path(), "data2");
    let o = run(&buckle_bin(), p.path(), &["run", "calibration"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let k_data = pipette_k(p.path());
    let wf = std::fs::read_to_string(p.path().join("workflow.yaml")).expect("workflow");
    std::fs::write(
        p.path().join("workflow.yaml"),
        wf.replacen("\ndata: data\n", "\ndata: data2\n", 1),
    )
    .expect("write");
    let o = run(&buckle_bin(), p.path(), &["run", "calibration"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let k_data2 = pipette_k(p.path());
    assert!(
        (k_data2 / k_data - 1.1).abs() < 1e-6,
        "k from data2 must be 1.1× k from data: {k_data2} vs {k_data}"
    );
}

/// Wrong result 1b: a run that waited on the lock computed from the data as they were before
/// the wait, and stored that under the key of the data after it.
#[test]
fn a_run_that_waits_on_the_lock_reads_the_data_after_the_wait() {
    let p = project();
    let reference = project();
    heavier_droplets(reference.path(), "data");
    let o = run(&buckle_bin(), reference.path(), &["run", "calibration"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let k_edited = pipette_k(reference.path());

    let cache = p.path().join(".buckle/cache");
    std::fs::create_dir_all(&cache).expect("cache");
    let lock = std::fs::File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(cache.join("LOCK"))
        .expect("lock file");
    lock.lock().expect("hold the lock");
    let child = std::process::Command::new(buckle_bin())
        .args(["run", "calibration"])
        .current_dir(p.path())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    // The waiting run says so; edit the data only once it is waiting.
    std::thread::sleep(std::time::Duration::from_millis(1500));
    heavier_droplets(p.path(), "data");
    drop(lock);
    let out = child.wait_with_output().expect("wait");
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("waiting"),
        "the run must have waited: {}",
        stderr(&out)
    );
    assert_eq!(
        pipette_k(p.path()),
        k_edited,
        "computed from the data after the wait"
    );
    // and the entry is filed under the key of those data
    let rows = plan_rows(p.path(), &["calibration"]);
    assert_eq!(state_of(&rows, "calibration"), "fresh");
}

/// A workflow with the `logistic` step only, under `id`.
fn logistic_only(dir: &Path, id: &str) {
    let wf = std::fs::read_to_string(dir.join("workflow.yaml")).expect("workflow");
    let block = wf
        .split("\n  - id: ")
        .find(|b| b.starts_with("logistic\n"))
        .expect("logistic block");
    let body: Vec<&str> = block
        .lines()
        .skip(1)
        .take_while(|l| l.starts_with("    "))
        .collect();
    std::fs::write(
        dir.join("workflow.yaml"),
        format!(
            "seed: 1\ndata: data\nsteps:\n  - id: {id}\n{}\n",
            body.join("\n")
        ),
    )
    .expect("write");
}

/// Wrong result 2: the key omitted the instance id, but the RNG seed derives from it, so a
/// renamed step was served the bootstrap of the old name.
#[test]
fn a_renamed_step_draws_its_own_random_numbers() {
    let p = project();
    // the filament bootstrap's interval of Lc, from the entry the last run stored
    let bootstrap = |id: &str| {
        let record: Value = serde_json::from_slice(
            &std::fs::read(p.path().join(".buckle/runs/last.json")).expect("run record"),
        )
        .expect("json");
        let key = record["steps"]
            .as_array()
            .expect("steps")
            .iter()
            .find(|s| s["id"] == id)
            .and_then(|s| s["key"].as_str())
            .expect("step ran")
            .to_string();
        let entry: Value = serde_json::from_slice(
            &std::fs::read(
                p.path()
                    .join(".buckle/cache/entries")
                    .join(key)
                    .join("record.json"),
            )
            .expect("entry"),
        )
        .expect("json");
        entry["analysis"]["bootstrap"]["median_um"].clone()
    };
    logistic_only(p.path(), "logistic");
    let o = run(&buckle_bin(), p.path(), &["run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = bootstrap("logistic/oscillatoria_lutea");
    assert!(before.is_object(), "{before}");
    logistic_only(p.path(), "renamed_logistic");
    let rows = plan_rows(p.path(), &[]);
    assert_ne!(
        state_of(&rows, "renamed_logistic/oscillatoria_lutea"),
        "fresh",
        "a new id is a new seed: {rows:?}"
    );
    let o = run(&buckle_bin(), p.path(), &["run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let after = bootstrap("renamed_logistic/oscillatoria_lutea");
    assert_ne!(before, after, "another seed, another bootstrap");
}

/// Wrong result 3: panels read the manifest (species names) without declaring it, so a renamed
/// species kept its old name in the labels until the panels were forced.
#[test]
fn panels_follow_a_renamed_species() {
    let p = project();
    let o = run(&buckle_bin(), p.path(), &["run", "fig3b"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let manifest = p.path().join("data/manifest.yaml");
    let text = std::fs::read_to_string(&manifest).expect("manifest");
    assert!(text.contains("Oscillatoria lutea"), "{text}");
    std::fs::write(
        &manifest,
        text.replace("Oscillatoria lutea", "Oscillatoria nova"),
    )
    .expect("w");
    let rows = plan_rows(p.path(), &["fig3b"]);
    let fig = rows.iter().find(|r| r["id"] == "fig3b").expect("fig3b");
    assert_eq!(fig["state"], "stale", "{fig}");
    assert!(
        fig["reason"]
            .as_str()
            .unwrap_or("")
            .contains("manifest.yaml"),
        "{fig}"
    );
    let o = run(&buckle_bin(), p.path(), &["run", "fig3b"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(p.path().join("reports/index.html")).expect("report");
    assert!(html.contains("O. nova"), "the new name is drawn");
}

#[test]
fn an_override_is_recorded_everywhere_and_plan_names_old_and_new_values() {
    let p = project();
    let o = run(
        &buckle_bin(),
        p.path(),
        &["run", "logistic", "--set", "logistic.bootstrap=137"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(p.path().join("reports/index.html")).expect("report");
    assert!(html.contains("logistic.bootstrap = 137"), "report header");
    assert_eq!(
        results(p.path())["provenance"]["overrides"],
        serde_json::json!({"logistic.bootstrap": 137})
    );
    let record: Value = serde_json::from_slice(
        &std::fs::read(p.path().join(".buckle/runs/last.json")).expect("run record"),
    )
    .expect("json");
    assert_eq!(record["overrides"]["logistic.bootstrap"], 137);
    let rows = plan_rows(p.path(), &["--set", "logistic.bootstrap=99"]);
    for sp in ["oscillatoria_lutea", "kamptonema_animale"] {
        let r = rows
            .iter()
            .find(|r| r["id"] == format!("logistic/{sp}"))
            .expect("row");
        let why = r["reason"].as_str().unwrap_or("");
        assert!(
            why.contains("bootstrap") && why.contains("137") && why.contains("99"),
            "{why}"
        );
    }
    // no override: an empty block, so results.json stays byte-identical for equal inputs
    let o = run(&buckle_bin(), p.path(), &["run", "logistic"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        results(p.path())["provenance"]["overrides"],
        serde_json::json!({})
    );
}

/// Every file of every entry, by relative path.
fn entries(cache: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).expect("read_dir").flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).expect("inside").display().to_string();
                out.insert(rel, std::fs::read(&p).expect("read"));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(&cache.join("entries"), &cache.join("entries"), &mut out);
    out
}

/// The steps that measure wall times (accuracy studies, bead-chain runs) and some random ones:
/// two cold runs into two caches give the same entries, byte for byte; the timings went to
/// the run record's measurements.
#[test]
fn two_cold_runs_give_byte_identical_cache_entries() {
    let steps = [
        "kirchhoff_accuracy",
        "bead_chain_runs",
        "bead_chain_sweep",
        "logistic",
        "calibration",
    ];
    let (a, b) = (project(), project());
    for p in [&a, &b] {
        let mut args = vec!["run"];
        args.extend_from_slice(&steps);
        let o = run(&buckle_bin(), p.path(), &args);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (ea, eb) = (
        entries(&a.path().join(".buckle/cache")),
        entries(&b.path().join(".buckle/cache")),
    );
    assert!(ea.len() >= 2 * steps.len(), "{} files", ea.len());
    assert_eq!(
        ea.keys().collect::<Vec<_>>(),
        eb.keys().collect::<Vec<_>>(),
        "same entries"
    );
    for (name, bytes) in &ea {
        assert!(&eb[name] == bytes, "{name} differs between two cold runs");
    }
    let record: Value = serde_json::from_slice(
        &std::fs::read(a.path().join(".buckle/runs/last.json")).expect("run record"),
    )
    .expect("json");
    let acc = record["steps"]
        .as_array()
        .expect("steps")
        .iter()
        .find(|s| s["id"] == "kirchhoff_accuracy")
        .expect("kirchhoff_accuracy ran");
    let walls = acc["measurements"]["method_of_lines.wall_time_s"]
        .as_array()
        .expect("timings in the run record");
    assert!(walls.iter().all(|w| w.as_f64().is_some_and(|t| t > 0.0)));
    // ... and a second run (served from the cache) still draws them, saying which run
    // measured them
    let measured_by = record["run_id"].as_str().expect("run id").to_string();
    // (an unchanged report is not rewritten: remove it, so this run renders it from the cache)
    std::fs::remove_file(a.path().join("reports/index.html")).expect("rm report");
    let o = run(&buckle_bin(), a.path(), &["run", "kirchhoff_accuracy"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(a.path().join("reports/index.html")).expect("report");
    assert!(
        html.contains(&format!("Wall times as measured by run {measured_by}")),
        "the cached accuracy panel names the run that measured it"
    );
}
