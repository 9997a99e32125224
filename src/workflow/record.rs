//! The run record: what each step did this run, how long it took, how much it held.
//! Timings live here, never in results.json, so results stay byte-identical across runs.

use serde::{Deserialize, Serialize};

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
    pub wall_s: f64,
    /// Peak heap held by the step's own thread (a lower bound when the step is parallel inside).
    pub peak_bytes: u64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub started_unix_s: u64,
    pub jobs: usize,
    pub wall_s: f64,
    pub steps: Vec<StepRecord>,
    /// Cache entries that failed verification and were recomputed.
    pub corrupt_entries: Vec<String>,
}
