//! What a step produced: a JSON record, result entries, notes, and Parquet tables.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

/// A table artifact. Polars gives us Parquet with a stable layout for the large arrays
/// (profile libraries, simulated trajectories) that would bloat JSON.
pub type Table = polars::prelude::DataFrame;

/// A step's result as the engine holds it in memory and in the cache.
#[derive(Debug, Clone, PartialEq)]
pub struct Artifact {
    /// The kind that produced it: dependants check it before decoding the record.
    pub kind: String,
    pub record: Value,
    pub results: BTreeMap<String, Value>,
    pub tables: BTreeMap<String, Table>,
    pub notes: Vec<String>,
    /// What the computation measured about itself (wall times of an accuracy study): not part
    /// of the cached entry, whose bytes depend only on the inputs, but kept beside it with the
    /// run that measured them.
    pub measurements: Option<Measurements>,
}

/// Measurements of one computation and the run that made them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measurements {
    /// The run (`.buckle/runs/<run_id>.json`) that computed the entry, or last re-measured
    /// it (`--force`).
    pub run_id: String,
    pub values: BTreeMap<String, Value>,
}

/// The small part of an artifact, written to `summary.json` beside the record: what
/// `results.json` and the report's notes need, without decoding the (possibly large) record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub kind: String,
    pub results: BTreeMap<String, Value>,
    pub notes: Vec<String>,
}

impl Artifact {
    pub fn summary(&self) -> Summary {
        Summary {
            kind: self.kind.clone(),
            results: self.results.clone(),
            notes: self.notes.clone(),
        }
    }
}
