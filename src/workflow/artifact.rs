//! What a step produced: a JSON record, result entries, notes, and Parquet tables.

use std::collections::BTreeMap;
use std::fmt;
use std::sync::{Arc, Mutex, OnceLock};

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
    pub tables: BTreeMap<String, LazyTable>,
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

/// A table of an artifact, built when first read. Only two things read a step's tables: the
/// cache, when it writes a *new* entry, and the steps that depend on it. So a forced rerun
/// whose entry exists (`--force`: the entry keeps its bytes, `Cache::store`) never builds
/// them. The forced 30-Γ sweep spent a millisecond or two building its 1,920 × 68 snapshot
/// table only to drop it (issue 16).
#[derive(Clone)]
pub struct LazyTable(Arc<LazyInner>);

type Build = Box<dyn FnOnce() -> Result<Table, String> + Send>;

struct LazyInner {
    table: OnceLock<Result<Table, String>>,
    /// Taken by the one build, so what it was made from is freed once the table exists.
    build: Mutex<Option<Build>>,
}

impl LazyTable {
    /// A table that is built already (one read from the cache, or a small one).
    pub fn ready(table: Table) -> Self {
        LazyTable(Arc::new(LazyInner {
            table: OnceLock::from(Ok(table)),
            build: Mutex::new(None),
        }))
    }

    /// A table that `build` makes on first use (at most once; its error is kept and repeated).
    pub fn deferred(build: impl FnOnce() -> Result<Table, String> + Send + 'static) -> Self {
        LazyTable(Arc::new(LazyInner {
            table: OnceLock::new(),
            build: Mutex::new(Some(Box::new(build))),
        }))
    }

    /// The table, built now if it was deferred.
    pub fn get(&self) -> Result<&Table, String> {
        let inner = &self.0;
        inner
            .table
            .get_or_init(|| {
                let build = inner.build.lock().ok().and_then(|mut b| b.take());
                match build {
                    Some(build) => build(),
                    // only after a builder panicked (a bug, reported as the step's failure)
                    None => Err("its builder failed".to_string()),
                }
            })
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Whether the table has been built (for tests of what stays unbuilt).
    pub fn is_built(&self) -> bool {
        self.0.table.get().is_some()
    }
}

impl From<Table> for LazyTable {
    fn from(table: Table) -> Self {
        LazyTable::ready(table)
    }
}

/// Equal when both build and the tables are equal, however each was made; a table that
/// fails to build equals nothing, itself included, so a comparison never passes unchecked.
impl PartialEq for LazyTable {
    fn eq(&self, other: &Self) -> bool {
        matches!((self.get(), other.get()), (Ok(a), Ok(b)) if a == b)
    }
}

impl fmt::Debug for LazyTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.table.get() {
            Some(t) => t.fmt(f),
            None => f.write_str("LazyTable(not built yet)"),
        }
    }
}

impl Artifact {
    /// Table `name`, built now if it was deferred.
    pub fn table(&self, name: &str) -> Result<&Table, String> {
        self.tables
            .get(name)
            .ok_or_else(|| format!("no table '{name}'"))?
            .get()
            .map_err(|why| format!("table '{name}': {why}"))
    }

    pub fn summary(&self) -> Summary {
        Summary {
            kind: self.kind.clone(),
            results: self.results.clone(),
            notes: self.notes.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use polars::prelude::{Column, DataFrame};
    use std::sync::atomic::{AtomicUsize, Ordering};

    fn table(v: f64) -> Table {
        DataFrame::new(1, vec![Column::new("x".into(), vec![v])]).unwrap()
    }

    /// Built once, on first read, whichever clone reads it; a builder's error is kept and
    /// repeated; equality is by content, built or not.
    #[test]
    fn a_deferred_table_is_built_once_and_compares_by_content() {
        let calls = Arc::new(AtomicUsize::new(0));
        let counted = calls.clone();
        let lazy = LazyTable::deferred(move || {
            counted.fetch_add(1, Ordering::SeqCst);
            Ok(table(2.0))
        });
        let other = lazy.clone();
        assert!(!lazy.is_built());
        assert_eq!(
            calls.load(Ordering::SeqCst),
            0,
            "nothing built before a read"
        );
        assert_eq!(other.get().unwrap(), &table(2.0));
        assert_eq!(lazy.get().unwrap(), &table(2.0));
        assert!(lazy.is_built());
        assert_eq!(calls.load(Ordering::SeqCst), 1, "one build for both clones");
        assert_eq!(lazy, LazyTable::ready(table(2.0)));
        assert_ne!(lazy, LazyTable::ready(table(3.0)));
        let failing = LazyTable::deferred(|| Err("no snapshots".to_string()));
        assert_eq!(failing.get().unwrap_err(), "no snapshots");
        assert_eq!(failing.get().unwrap_err(), "no snapshots");
        assert_ne!(failing, failing.clone(), "a failed table equals nothing");
        let artifact = Artifact {
            kind: "k".into(),
            record: Value::Null,
            results: BTreeMap::new(),
            tables: [("t".to_string(), failing)].into_iter().collect(),
            notes: vec![],
            measurements: None,
        };
        assert_eq!(artifact.table("t").unwrap_err(), "table 't': no snapshots");
        assert_eq!(artifact.table("u").unwrap_err(), "no table 'u'");
    }
}
