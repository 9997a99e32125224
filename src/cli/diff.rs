//! `buckle diff [A] [B]`: what changed between two runs (DVC's `params diff` and `metrics
//! diff` in one): the `--set` overrides, the code (source fingerprint), the steps whose keys
//! differ, and for those, every results.json key whose value changed (read from the two cache
//! entries, while the cache still holds them). A and B are run ids from `.buckle/runs/`
//! (or a unique prefix); by default the two newest runs. Numbers that changed carry their
//! absolute and relative change; so do the first numbers of each step's own output that
//! changed (bootstrap intervals, curves: what results.json does not carry); `--json` prints
//! the same as one object.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::path::{Path, PathBuf};

use serde::Serialize;
use serde_json::Value;

use super::Common;
use super::common::print_stdout;
use super::project::Project;
use crate::error::{Error, Result};
use crate::workflow::Cache;
use crate::workflow::record::{RunRecord, run_files};
use crate::workflow::results::flatten;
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

/// One value that differs between the runs; for two numbers, the absolute change and the
/// relative one (to the first, when it is not zero).
#[derive(Debug, Serialize)]
struct Change {
    name: String,
    from: Option<Value>,
    to: Option<Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    absolute: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    relative: Option<f64>,
}

impl Change {
    fn new(name: &str, from: Option<&Value>, to: Option<&Value>) -> Change {
        let (x, y) = (from.and_then(Value::as_f64), to.and_then(Value::as_f64));
        let absolute = x.zip(y).map(|(x, y)| y - x);
        let relative = x
            .zip(absolute)
            .and_then(|(x, d)| (x != 0.0).then(|| d / x.abs()));
        Change {
            name: name.to_string(),
            from: from.cloned(),
            to: to.cloned(),
            absolute,
            relative,
        }
    }

    /// `name: from -> to (+d, +r %)`.
    fn line(&self) -> String {
        let mut out = format!(
            "{}: {} -> {}",
            self.name,
            show(self.from.as_ref()),
            show(self.to.as_ref())
        );
        match (self.absolute, self.relative) {
            (Some(d), Some(r)) => out.push_str(&format!(" ({d:+.4e}, {:+.3} %)", 100.0 * r)),
            (Some(d), None) => out.push_str(&format!(" ({d:+.4e})")),
            _ => {}
        }
        out
    }
}

/// A step whose key differs, or that only one run has.
#[derive(Debug, Serialize)]
struct StepChange {
    id: String,
    from_key: Option<String>,
    to_key: Option<String>,
    /// `None`: an entry is no longer cached, so the results were not compared.
    results: Option<Vec<Change>>,
    /// Numbers of the step's output record that changed (bootstrap intervals, fitted curves:
    /// what results.json does not carry), the first [`MAX_OUTPUT_CHANGES`] of them.
    outputs: Vec<Change>,
    /// How many changed output numbers there are in all.
    outputs_changed: usize,
}

/// Changed output numbers listed per step; the rest are counted.
const MAX_OUTPUT_CHANGES: usize = 8;

/// The numeric leaves of two cached records that differ, by dotted path.
fn output_changes(cache: &Cache, x: &str, y: &str) -> (Vec<Change>, usize) {
    let (Ok(ax), Ok(ay)) = (cache.load(x), cache.load(y)) else {
        return (Vec::new(), 0);
    };
    let (fx, fy) = (flatten(&ax.record), flatten(&ay.record));
    let changed: Vec<Change> = fx
        .iter()
        .filter(|(k, v)| v.is_number() && fy.get(*k).is_some_and(|w| w.is_number() && w != *v))
        .map(|(k, v)| Change::new(k, Some(v), fy.get(k)))
        .collect();
    let n = changed.len();
    (changed.into_iter().take(MAX_OUTPUT_CHANGES).collect(), n)
}

/// Everything `buckle diff` reports, as text or as `--json`.
#[derive(Debug, Serialize)]
struct RunDiff {
    from_run: String,
    to_run: String,
    params: Vec<Change>,
    /// The source fingerprints, when they differ.
    code: Option<[String; 2]>,
    steps: Vec<StepChange>,
}

fn compare(ra: &RunRecord, rb: &RunRecord, cache: &Cache) -> RunDiff {
    let names: BTreeSet<&String> = ra.overrides.keys().chain(rb.overrides.keys()).collect();
    let params = names
        .into_iter()
        .filter(|n| ra.overrides.get(*n) != rb.overrides.get(*n))
        .map(|n| Change::new(n, ra.overrides.get(n), rb.overrides.get(n)))
        .collect();
    let code = (ra.source_fingerprint != rb.source_fingerprint)
        .then(|| [ra.source_fingerprint.clone(), rb.source_fingerprint.clone()]);
    let key_of = |r: &RunRecord| -> BTreeMap<String, String> {
        r.steps
            .iter()
            .map(|s| (s.id.clone(), s.key.clone()))
            .collect()
    };
    let (ka, kb) = (key_of(ra), key_of(rb));
    let ids: BTreeSet<&String> = ka.keys().chain(kb.keys()).collect();
    let mut steps = Vec::new();
    for id in ids {
        let (x, y) = (ka.get(id), kb.get(id));
        if x == y {
            continue;
        }
        let (outputs, outputs_changed) = match (x, y) {
            (Some(x), Some(y)) => output_changes(cache, x, y),
            _ => (Vec::new(), 0),
        };
        let results = match (x, y) {
            (Some(x), Some(y)) => match (cache.summary(x), cache.summary(y)) {
                (Ok(sx), Ok(sy)) => {
                    let keys: BTreeSet<&String> =
                        sx.results.keys().chain(sy.results.keys()).collect();
                    Some(
                        keys.into_iter()
                            .filter(|k| sx.results.get(*k) != sy.results.get(*k))
                            .map(|k| Change::new(k, sx.results.get(k), sy.results.get(k)))
                            .collect(),
                    )
                }
                _ => None,
            },
            _ => None,
        };
        steps.push(StepChange {
            id: id.clone(),
            from_key: x.cloned(),
            to_key: y.cloned(),
            results,
            outputs,
            outputs_changed,
        });
    }
    RunDiff {
        from_run: ra.run_id.clone(),
        to_run: rb.run_id.clone(),
        params,
        code,
        steps,
    }
}

fn text_of(d: &RunDiff) -> String {
    let short = |k: &str| k.get(..12).unwrap_or(k).to_string();
    let mut text = String::new();
    let _ = writeln!(text, "runs {} -> {}", d.from_run, d.to_run);
    for c in &d.params {
        let _ = writeln!(text, "param   {}", c.line());
    }
    if let Some([a, b]) = &d.code {
        let _ = writeln!(
            text,
            "code    source fingerprint {} -> {}",
            short(a),
            short(b)
        );
    }
    let mut changed = 0usize;
    for s in &d.steps {
        match (&s.from_key, &s.to_key) {
            (Some(x), Some(y)) => {
                changed += 1;
                let _ = writeln!(text, "step    {}: key {} -> {}", s.id, short(x), short(y));
                match &s.results {
                    Some(r) if r.is_empty() => {
                        let _ = writeln!(text, "        (its results.json keys are unchanged)");
                    }
                    Some(r) => {
                        for c in r {
                            let _ = writeln!(text, "result  {}", c.line());
                        }
                    }
                    None => {
                        let _ = writeln!(
                            text,
                            "        (results not compared: an entry is no longer cached)"
                        );
                    }
                }
                for c in &s.outputs {
                    let _ = writeln!(text, "output  {}", c.line());
                }
                if s.outputs_changed > s.outputs.len() {
                    let _ = writeln!(
                        text,
                        "        … and {} more output numbers",
                        s.outputs_changed - s.outputs.len()
                    );
                }
            }
            (Some(_), None) => {
                let _ = writeln!(text, "step    {}: only in {}", s.id, d.from_run);
            }
            (None, Some(_)) => {
                let _ = writeln!(text, "step    {}: only in {}", s.id, d.to_run);
            }
            (None, None) => {}
        }
    }
    if changed == 0 {
        let _ = writeln!(text, "no step's key differs");
    }
    text
}

pub fn diff(common: &Common, a: Option<&str>, b: Option<&str>, json: bool) -> Result<i32> {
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
    let d = compare(&ra, &rb, &cache);
    let text = if json {
        let mut t = serde_json::to_string_pretty(&d).map_err(|e| Error::failed(e.to_string()))?;
        t.push('\n');
        t
    } else {
        text_of(&d)
    };
    print_stdout(&text)?;
    Ok(0)
}
