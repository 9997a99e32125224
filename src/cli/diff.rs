//! `buckle diff [A] [B]`: what changed between two runs (DVC's `params diff` and `metrics
//! diff` in one): the `--set` overrides, the code (source fingerprint), the steps whose keys
//! differ, and for those, every results.json key whose value changed (read from the two cache
//! entries, while the cache still holds them). A and B are run ids from `.buckle/runs/`
//! (or a unique prefix); by default the two newest runs.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::Common;
use super::common::print_stdout;
use super::project::Project;
use crate::error::{Error, Result};
use crate::workflow::Cache;
use crate::workflow::record::{RunRecord, run_files};
use crate::workflow::suggest::did_you_mean;

fn read_run(path: &Path) -> Result<RunRecord> {
    let bytes =
        std::fs::read(path).map_err(|e| Error::input(format!("{}: {e}", path.display())))?;
    serde_json::from_slice(&bytes).map_err(|e| {
        Error::input(format!(
            "{}:{}:{}: {e}",
            path.display(),
            e.line(),
            e.column()
        ))
    })
}

fn find_run(runs: &[PathBuf], id: &str) -> Result<PathBuf> {
    let stem = |p: &PathBuf| {
        p.file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("")
            .to_string()
    };
    let hits: Vec<&PathBuf> = runs.iter().filter(|p| stem(p).starts_with(id)).collect();
    match hits.as_slice() {
        [one] => Ok((*one).clone()),
        [] => {
            let ids: Vec<String> = runs.iter().map(stem).collect();
            let hint = did_you_mean(id, ids.iter().map(String::as_str));
            Err(Error::input(format!("diff: no run '{id}'{hint}")))
        }
        _ => Err(Error::input(format!(
            "diff: '{id}' names {} runs; give more of the id",
            hits.len()
        ))),
    }
}

fn show(v: Option<&Value>) -> String {
    v.map_or("(unset)".to_string(), Value::to_string)
}

pub fn diff(common: &Common, a: Option<&str>, b: Option<&str>) -> Result<i32> {
    let project = Project::locate(common)?;
    let runs = run_files(&project.runs_dir());
    let (pa, pb) = match (a, b) {
        (Some(a), Some(b)) => (find_run(&runs, a)?, find_run(&runs, b)?),
        (Some(a), None) => {
            let newest = runs
                .last()
                .cloned()
                .ok_or_else(|| Error::input("diff: no runs recorded yet"))?;
            (find_run(&runs, a)?, newest)
        }
        _ => match runs.as_slice() {
            [.., x, y] => (x.clone(), y.clone()),
            _ => {
                return Err(Error::input(
                    "diff: needs two recorded runs (.buckle/runs/); run `buckle run` twice",
                ));
            }
        },
    };
    let (ra, rb) = (read_run(&pa)?, read_run(&pb)?);
    let cache = Cache::open(&project.cache_dir)?;
    let mut text = String::new();
    let _ = writeln!(text, "runs {} -> {}", ra.run_id, rb.run_id);
    let names: BTreeSet<&String> = ra.overrides.keys().chain(rb.overrides.keys()).collect();
    for n in names {
        let (x, y) = (ra.overrides.get(n), rb.overrides.get(n));
        if x != y {
            let _ = writeln!(text, "param   {n}: {} -> {}", show(x), show(y));
        }
    }
    if ra.source_fingerprint != rb.source_fingerprint {
        let _ = writeln!(
            text,
            "code    source fingerprint {} -> {}",
            &ra.source_fingerprint.get(..12).unwrap_or(""),
            &rb.source_fingerprint.get(..12).unwrap_or("")
        );
    }
    let key_of = |r: &RunRecord| -> BTreeMap<String, String> {
        r.steps
            .iter()
            .map(|s| (s.id.clone(), s.key.clone()))
            .collect()
    };
    let (ka, kb) = (key_of(&ra), key_of(&rb));
    let ids: BTreeSet<&String> = ka.keys().chain(kb.keys()).collect();
    let mut changed = 0usize;
    for id in ids {
        match (ka.get(id), kb.get(id)) {
            (Some(x), Some(y)) if x == y => {}
            (Some(x), Some(y)) => {
                changed += 1;
                let _ = writeln!(
                    text,
                    "step    {id}: key {} -> {}",
                    &x[..12.min(x.len())],
                    &y[..12.min(y.len())]
                );
                match (cache.summary(x), cache.summary(y)) {
                    (Ok(sx), Ok(sy)) if sx.results == sy.results => {
                        let _ = writeln!(text, "        (its results.json keys are unchanged)");
                    }
                    (Ok(sx), Ok(sy)) => {
                        let keys: BTreeSet<&String> =
                            sx.results.keys().chain(sy.results.keys()).collect();
                        for k in keys {
                            let (vx, vy) = (sx.results.get(k), sy.results.get(k));
                            if vx != vy {
                                let _ = writeln!(text, "result  {k}: {} -> {}", show(vx), show(vy));
                            }
                        }
                    }
                    _ => {
                        let _ = writeln!(
                            text,
                            "        (results not compared: an entry is no longer cached)"
                        );
                    }
                }
            }
            (Some(_), None) => {
                let _ = writeln!(text, "step    {id}: only in {}", ra.run_id);
            }
            (None, Some(_)) => {
                let _ = writeln!(text, "step    {id}: only in {}", rb.run_id);
            }
            (None, None) => {}
        }
    }
    if changed == 0 {
        let _ = writeln!(text, "no step's key differs");
    }
    print_stdout(&text)?;
    Ok(0)
}
