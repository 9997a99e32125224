//! The run record: what each step did this run, how long it took, how much it held.
//! Timings live here, never in results.json, so results stay byte-identical across runs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::files::{sync_dir, write_renamed};
use crate::error::{Error, Result};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    /// Computed this run.
    Ran,
    /// Served from the cache.
    Cached,
    Failed,
    /// Not run because something it needs failed.
    Skipped,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    pub id: String,
    pub kind: String,
    pub outcome: Outcome,
    pub key: String,
    /// The step's own wall time: it runs on a thread pool of its own, so parallel work inside
    /// it is not interleaved with other steps' work (no stealing across steps).
    pub wall_s: f64,
    /// CPU time of the threads of that pool.
    #[serde(default)]
    pub cpu_s: f64,
    /// Peak heap held by the step's own thread (a lower bound when the step is parallel inside).
    pub peak_bytes: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The declared data files the step read (through `StepContext::touch`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub touched: Vec<String>,
    /// What the step measured about itself (accuracy studies' timings), for computed steps.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub measurements: BTreeMap<String, Value>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    /// `YYYYMMDDTHHMMSSZ-<pid>`: the file name under `.buckle/runs/`.
    #[serde(default)]
    pub run_id: String,
    pub started_unix_s: u64,
    pub jobs: usize,
    pub wall_s: f64,
    pub steps: Vec<StepRecord>,
    /// Cache entries that failed verification and were recomputed.
    pub corrupt_entries: Vec<String>,
    /// `--set` overrides of the run, `STEP.PARAM` → value.
    #[serde(default)]
    pub overrides: BTreeMap<String, Value>,
    /// The library's source fingerprint (`workflow::code`).
    #[serde(default)]
    pub source_fingerprint: String,
}

/// How many runs `.buckle/runs/` keeps.
pub const KEEP_RUNS: usize = 50;

/// Save `record` as `<dir>/<run_id>.json` and `<dir>/last.json`, then remove all but the
/// newest `keep` run files (ids sort chronologically; the one just written always stays).
pub fn save_run(dir: &Path, record: &RunRecord, keep: usize) -> Result<()> {
    let run = write_run(dir, record)?;
    prune_runs(dir, keep, &run);
    Ok(())
}

/// The file of run `run_id` in `dir`.
pub fn run_path(dir: &Path, run_id: &str) -> PathBuf {
    dir.join(format!("{run_id}.json"))
}

/// Write `record` as its run file and make `last.json` that file, both renamed into place
/// and made durable by one fsync of `dir` (not one per rename). Returns the run file. A
/// crash before that fsync may keep either rename without the other; readers take neither
/// file on trust (`recent_durations` skips what does not decode, and last.json is only ever
/// a copy of a run file).
pub fn write_run(dir: &Path, record: &RunRecord) -> Result<PathBuf> {
    let bytes = serde_json::to_vec_pretty(record).map_err(|e| Error::failed(e.to_string()))?;
    write_run_bytes(dir, &record.run_id, &bytes)
}

fn write_run_bytes(dir: &Path, run_id: &str, bytes: &[u8]) -> Result<PathBuf> {
    let run = run_path(dir, run_id);
    write_renamed(&run, bytes)?;
    point_last_at(dir, &run, bytes)?;
    sync_dir(dir);
    Ok(run)
}

/// A run record being saved ([`save_run`], keeping [`KEEP_RUNS`]) on a thread of its own:
/// most of a save is waiting for fsync (4–8 ms on this machine's disk), during which
/// `buckle run` plans the whole workflow and decides whether its products are up to date.
/// [`PendingRun::wait`] before anything is written that should come after the record, and
/// before the process ends.
pub struct PendingRun(Option<std::thread::JoinHandle<Result<()>>>);

impl PendingRun {
    /// Serialise `record` now; write it and prune older runs of `dir` meanwhile.
    pub fn start(dir: PathBuf, record: &RunRecord) -> Result<PendingRun> {
        let bytes = serde_json::to_vec_pretty(record).map_err(|e| Error::failed(e.to_string()))?;
        let run_id = record.run_id.clone();
        let handle = std::thread::spawn(move || {
            let run = write_run_bytes(&dir, &run_id, &bytes)?;
            prune_runs(&dir, KEEP_RUNS, &run);
            Ok(())
        });
        Ok(PendingRun(Some(handle)))
    }

    /// The save's outcome, once it is done; `Ok` on every later call.
    pub fn wait(&mut self) -> Result<()> {
        match self.0.take() {
            None => Ok(()),
            Some(h) => h
                .join()
                .unwrap_or_else(|_| Err(Error::failed("saving the run record panicked"))),
        }
    }
}

/// Remove all but the newest `keep` run files of `dir`, counting `newest` (the run being
/// saved) among them and never removing it, whether or not it is written yet, so the same
/// files stay either way (`cli::run` prunes on a thread of its own once the record is
/// written: unlinking the oldest file took a third of a millisecond).
pub fn prune_runs(dir: &Path, keep: usize, newest: &Path) {
    let others: Vec<PathBuf> = run_files(dir).into_iter().filter(|p| p != newest).collect();
    let keep_others = keep.saturating_sub(1);
    if others.len() > keep_others {
        for old in &others[..others.len() - keep_others] {
            let _ = std::fs::remove_file(old);
        }
    }
}

/// `last.json` becomes the run file `run` (`bytes`): a hard link renamed over it, so it is
/// never half-written and costs no second write and fsync of the same bytes (a forced
/// one-step run spent a millisecond on the two copies). Where the file system has no hard
/// links, a copy written as the run file was. The caller syncs `dir`.
fn point_last_at(dir: &Path, run: &Path, bytes: &[u8]) -> Result<()> {
    let last = dir.join("last.json");
    let link = dir.join(format!(".last-{}.tmp", std::process::id()));
    let _ = std::fs::remove_file(&link);
    let linked = std::fs::hard_link(run, &link).and_then(|()| std::fs::rename(&link, &last));
    if linked.is_ok() {
        return Ok(());
    }
    let _ = std::fs::remove_file(&link);
    write_renamed(&last, bytes)
}

/// The run files of `dir`, oldest first (not `last.json`).
pub fn run_files(dir: &Path) -> Vec<PathBuf> {
    let mut runs: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.path())
                .filter(|p| {
                    p.extension().is_some_and(|x| x == "json")
                        && p.file_stem().is_some_and(|s| s != "last")
                })
                .collect()
        })
        .unwrap_or_default();
    runs.sort();
    runs
}

/// Each instance's most recent measured wall time (seconds) over the newest `max_files` run
/// records of `dir` — how long a step took when it last ran, for the scheduler's critical-path
/// order (`scheduler`). Unreadable records are skipped: this is a hint, never an input.
pub fn recent_durations(dir: &Path, max_files: usize) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for path in run_files(dir).iter().rev().take(max_files) {
        let Some(record) = std::fs::read(path)
            .ok()
            .and_then(|b| serde_json::from_slice::<RunRecord>(&b).ok())
        else {
            continue;
        };
        for s in record.steps {
            if s.outcome == Outcome::Ran && s.wall_s.is_finite() && s.wall_s > 0.0 {
                out.entry(s.id).or_insert(s.wall_s);
            }
        }
    }
    out
}

/// A run id from a Unix time and the process id; ids sort chronologically.
pub fn run_id(unix_s: u64, pid: u32) -> String {
    let days = (unix_s / 86_400) as i64;
    let secs = unix_s % 86_400;
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}{m:02}{d:02}T{:02}{:02}{:02}Z-{pid}",
        secs / 3600,
        secs / 60 % 60,
        secs % 60
    )
}

/// Gregorian date of a day count since 1970-01-01 (H. Hinnant's `civil_from_days`), to keep a
/// date library out of the build for a file name and a report line.
pub fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An empty record of a run started at second 1000 + t.
    fn record_at(t: u64) -> RunRecord {
        RunRecord {
            run_id: run_id(1_000 + t, 1),
            started_unix_s: 1_000 + t,
            jobs: 1,
            wall_s: 0.0,
            steps: vec![],
            corrupt_entries: vec![],
            overrides: BTreeMap::new(),
            source_fingerprint: String::new(),
        }
    }

    #[test]
    fn the_history_keeps_the_newest_runs_and_last() {
        let dir = tempfile::tempdir().unwrap();
        for t in 0..5u64 {
            save_run(dir.path(), &record_at(t), 3).unwrap();
        }
        let kept: Vec<String> = run_files(dir.path())
            .iter()
            .map(|p| p.file_stem().unwrap().to_string_lossy().to_string())
            .collect();
        assert_eq!(
            kept,
            vec![run_id(1_002, 1), run_id(1_003, 1), run_id(1_004, 1)]
        );
        let last: RunRecord =
            serde_json::from_slice(&std::fs::read(dir.path().join("last.json")).unwrap()).unwrap();
        assert_eq!(last.run_id, run_id(1_004, 1));
        let names = std::fs::read_dir(dir.path()).unwrap().count();
        assert_eq!(names, 4, "three runs and last.json, no link left behind");
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            let newest = std::fs::metadata(dir.path().join(format!("{}.json", run_id(1_004, 1))));
            let last = std::fs::metadata(dir.path().join("last.json")).unwrap();
            assert_eq!(
                last.ino(),
                newest.unwrap().ino(),
                "last.json is the newest run file"
            );
        }
    }

    /// `prune_runs` beside `write_run`: pruning before the new run's file exists or after,
    /// the same newest files stay, the new one among them.
    #[test]
    fn pruning_before_or_after_the_write_keeps_the_same_runs() {
        let record = record_at;
        let kept = |before: bool| {
            let dir = tempfile::tempdir().unwrap();
            for t in 0..5 {
                write_run(dir.path(), &record(t)).unwrap();
            }
            let new = record(5);
            let newest = run_path(dir.path(), &new.run_id);
            if before {
                prune_runs(dir.path(), 3, &newest);
                write_run(dir.path(), &new).unwrap();
            } else {
                write_run(dir.path(), &new).unwrap();
                prune_runs(dir.path(), 3, &newest);
            }
            run_files(dir.path())
                .iter()
                .map(|p| p.file_stem().unwrap().to_string_lossy().to_string())
                .collect::<Vec<_>>()
        };
        let want = vec![run_id(1_003, 1), run_id(1_004, 1), run_id(1_005, 1)];
        assert_eq!(kept(true), want);
        assert_eq!(kept(false), want);
    }

    #[test]
    fn run_ids_are_dated_and_sort_in_time() {
        assert_eq!(run_id(0, 7), "19700101T000000Z-7");
        assert_eq!(run_id(951_782_400 + 3_723, 1), "20000229T010203Z-1");
        assert!(run_id(1_797_206_400, 99) < run_id(1_797_206_401, 1));
        assert_eq!(civil_from_days(1_797_206_400 / 86_400), (2026, 12, 14));
    }
}
