//! Planning: each instance's cache key and state, without running anything.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::Mutex;

use serde::Serialize;

use super::cache::{Cache, Listing};
use super::code;
use super::graph::Graph;
use super::key::{KeyParts, hash_hex};
use super::kind::Registry;
use super::seed::step_seed;
use super::spec::Spec;
use super::stat_cache::StatCache;
use crate::error::{Error, Result};

/// `fresh` (cached), `stale` (inputs changed since the last run), `missing` (never run).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum State {
    Fresh,
    Stale,
    Missing,
}

/// One row of `buckle plan --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanRow {
    pub id: String,
    pub state: State,
    pub reason: String,
    #[serde(skip)]
    pub index: usize,
    #[serde(skip)]
    pub parts: KeyParts,
    #[serde(skip)]
    pub key: String,
}

/// Content hash of a data file, or `absent` (optional files may be missing).
pub fn data_hash(
    data_dir: &Path,
    rel: &str,
    memo: &mut BTreeMap<String, String>,
    stat: &mut StatCache,
) -> Result<String> {
    if let Some(h) = memo.get(rel) {
        return Ok(h.clone());
    }
    let path = data_dir.join(rel);
    let h = stat
        .hash(&path)
        .map_err(|e| Error::input(format!("{}: {e}", path.display())))?
        .unwrap_or_else(|| "absent".to_string());
    memo.insert(rel.to_string(), h.clone());
    Ok(h)
}

/// Instance → (key parts, key) computed by an earlier `plan` of the same engine.
#[derive(Debug, Default)]
pub struct KeyMemo(Mutex<BTreeMap<usize, (KeyParts, String)>>);

/// Closures smaller than this ask the file system about each instance (a `stat` or two each)
/// rather than list the cache's folders, which hold every entry ever kept: 1,361 in this
/// repository's cache took a millisecond to list, where the forced sweep's whole three-instance
/// plan now takes 0.2 ms.
const LISTING_FROM_INSTANCES: usize = 256;

/// Keys and states for `closure` (topologically ordered instance indices). A key whose parts
/// equal those in `memo` is reused, any other computed and remembered; data hashes and
/// states are always read afresh, so a plan after a data edit sees it.
#[allow(clippy::too_many_arguments)]
pub fn plan(
    spec: &Spec,
    graph: &Graph,
    registry: &Registry,
    cache: &Cache,
    data_dir: &Path,
    closure: &[usize],
    forced: &BTreeSet<usize>,
    memo: &KeyMemo,
) -> Result<Vec<PlanRow>> {
    let mut known = memo
        .0
        .lock()
        .map_err(|_| Error::failed("key memo poisoned"))?;
    let mut keys: BTreeMap<usize, String> = BTreeMap::new();
    let mut memo = BTreeMap::new();
    let mut stat = StatCache::open(cache.root().join("stat.json"));
    let mut rows = Vec::with_capacity(closure.len());
    let listing = if closure.len() >= LISTING_FROM_INSTANCES {
        cache.listing()
    } else {
        Listing::unread()
    };
    for &i in closure {
        let inst = &graph.instances[i];
        let step = &spec.steps[inst.step];
        let kind = registry.get(&step.kind).ok_or_else(|| {
            Error::input(format!(
                "{}: unknown kind '{}'",
                spec.locate(&step.id),
                step.kind
            ))
        })?;
        let mut data = BTreeMap::new();
        for rel in kind.reads(&step.params, inst.species.as_deref()) {
            let h = data_hash(data_dir, &rel, &mut memo, &mut stat)?;
            data.insert(rel, h);
        }
        let inputs = inst
            .needs
            .iter()
            .map(|&n| {
                (
                    graph.instances[n].id.clone(),
                    keys.get(&n).cloned().unwrap_or_default(),
                )
            })
            .collect();
        // the kind's code map and its hashed key prefix, kept by the registered kind itself
        let prefix = kind.code_prefix();
        let parts = KeyParts {
            kind: step.kind.clone(),
            version: kind.version(),
            params: step.params.clone(),
            seed: hash_hex(&step_seed(spec.seed, &inst.id)),
            species: inst.species.clone(),
            code: prefix.code(),
            toolchain: code::toolchain().to_string(),
            inputs,
            data,
        };
        // serialising and hashing the parts is most of planning; equal parts, equal key
        let key = match known.get(&i) {
            Some((was, key)) if *was == parts => key.clone(),
            _ => {
                let key = parts.key_after(prefix);
                known.insert(i, (parts.clone(), key.clone()));
                key
            }
        };
        keys.insert(i, key.clone());
        rows.push(row(cache, &listing, forced, i, &inst.id, parts, key));
    }
    stat.save();
    Ok(rows)
}

/// Instance `i`'s row: its state from the cache listing.
fn row(
    cache: &Cache,
    listing: &Listing,
    forced: &BTreeSet<usize>,
    i: usize,
    id: &str,
    parts: KeyParts,
    key: String,
) -> PlanRow {
    let (state, reason) = if forced.contains(&i) {
        (State::Stale, "forced (--force)".to_string())
    } else if cache.contains_listed(listing, &key) {
        (State::Fresh, "cached".to_string())
    } else {
        match cache.pointer_listed(listing, id) {
            Some(old) => (State::Stale, parts.diff_reason(&old)),
            None => (State::Missing, "never run".to_string()),
        }
    };
    PlanRow {
        id: id.to_string(),
        state,
        reason,
        index: i,
        parts,
        key,
    }
}
