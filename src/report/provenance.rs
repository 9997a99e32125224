//! What a panel was computed from: the upstream closure of its instance, its cache key and the
//! data files read anywhere in that closure.

use std::collections::BTreeSet;

use crate::report::html::Provenance;
use crate::workflow::{Engine, RunOutcome};

/// Instance ids upstream of `id` (inclusive), in topological order.
pub fn closure(engine: &Engine, id: &str) -> Vec<String> {
    let Some(&start) = engine.graph.index.get(id) else {
        return vec![id.to_string()];
    };
    let mut keep = BTreeSet::new();
    let mut stack = vec![start];
    while let Some(i) = stack.pop() {
        if keep.insert(i) {
            stack.extend(engine.graph.instances[i].needs.iter().copied());
        }
    }
    keep.into_iter()
        .map(|i| engine.graph.instances[i].id.clone())
        .collect()
}

/// Provenance of instance `id`: steps of its closure, its cache key, the data files.
pub fn of(engine: &Engine, outcome: &RunOutcome, id: &str) -> Provenance {
    let steps = closure(engine, id);
    let mut data = BTreeSet::new();
    for s in &steps {
        if let Some(row) = outcome.rows.iter().find(|r| &r.id == s) {
            data.extend(row.parts.data.keys().map(|k| format!("data/{k}")));
        }
    }
    let key = outcome
        .rows
        .iter()
        .find(|r| r.id == id)
        .map(|r| format!("blake3:{}", r.key))
        .unwrap_or_else(|| "unknown".into());
    Provenance {
        instance: id.to_string(),
        steps,
        parameter_hash: key,
        data_files: data.into_iter().collect(),
    }
}
