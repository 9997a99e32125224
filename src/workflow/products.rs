//! The run's products (`results.json`, the HTML report), treated as cached outputs: their key
//! is a BLAKE3 over every instance key of the run's closure (each already covering code, data,
//! params and seed), the run id of each entry's measurements (timings an accuracy table
//! shows), the `--set` overrides, the source fingerprint and toolchain, and the app's stamp
//! (what the report shows beyond the keys: the git commit and dirty flag). A run whose
//! products key matches the last one written, with the files on disk still as written,
//! rewrites nothing: it neither decodes the cached entries nor renders the report (as `make`
//! leaves an up-to-date target alone). That holds when a step was forced too: an entry is
//! never replaced under its key (`Cache::store`), so the products show what they showed, and
//! their run summary stays that of the run that rendered them; a forced step that measures
//! (an accuracy table) has new measurements, hence a new products key. The record lives in
//! the cache folder (`products.json`), so a private cache (`verify`) always writes its
//! products. Whether the files are still as written is decided from their stat where it is
//! unchanged (`StatCache`, `products-stat.json`), as git's index does, re-hashed otherwise.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::cache::{Cache, atomic_write};
use super::code;
use super::key::hash_hex;
use super::run::RunOutcome;
use super::stat_cache::StatCache;
use crate::error::{Error, Result};

const RECORD_FILE: &str = "products.json";
/// Stat and hash of each product file when last checked (`StatCache`).
const STAT_FILE: &str = "products-stat.json";

#[derive(Serialize, Deserialize, PartialEq, Debug)]
struct Record {
    key: String,
    /// Product path → BLAKE3 of its bytes as written.
    files: BTreeMap<PathBuf, String>,
}

/// The products key of `outcome` (module doc).
pub fn key(
    outcome: &RunOutcome,
    cache: &Cache,
    overrides: &BTreeMap<String, serde_json::Value>,
    stamp: &str,
) -> String {
    let mut h = blake3::Hasher::new();
    let mut rows: Vec<(&str, &str)> = outcome
        .rows
        .iter()
        .map(|r| (r.id.as_str(), r.key.as_str()))
        .collect();
    rows.sort_unstable();
    for (id, key) in rows {
        let measured = cache
            .measurements(key)
            .map(|m| m.run_id)
            .unwrap_or_default();
        h.update(format!("{id}\0{key}\0{measured}\n").as_bytes());
    }
    let overrides = serde_json::to_string(overrides).unwrap_or_default();
    for part in [
        overrides.as_str(),
        code::source_fingerprint(),
        code::toolchain(),
        stamp,
    ] {
        h.update(part.as_bytes());
        h.update(b"\0");
    }
    h.finalize().to_hex().to_string()
}

/// Whether `files` are the products of `key`, as last written and unchanged since — they and
/// every other file written with them (the report's panel downloads).
pub fn up_to_date(cache_root: &Path, key: &str, files: &[PathBuf]) -> bool {
    let Ok(bytes) = std::fs::read(cache_root.join(RECORD_FILE)) else {
        return false;
    };
    let Ok(record) = serde_json::from_slice::<Record>(&bytes) else {
        return false;
    };
    if record.key != key || !files.iter().all(|f| record.files.contains_key(f)) {
        return false;
    }
    let mut stat = StatCache::open(cache_root.join(STAT_FILE));
    let same = record
        .files
        .iter()
        .all(|(f, want)| stat.hash(f).is_ok_and(|h| h.as_ref() == Some(want)));
    stat.save();
    same
}

/// Record `files` as the products of `key` (after they were written).
pub fn save(cache_root: &Path, key: &str, files: &[PathBuf]) -> Result<()> {
    let mut hashes = BTreeMap::new();
    for f in files {
        let b = std::fs::read(f).map_err(|e| Error::failed(format!("{}: {e}", f.display())))?;
        hashes.insert(f.clone(), hash_hex(&b));
    }
    let record = Record {
        key: key.to_string(),
        files: hashes,
    };
    let text = serde_json::to_vec_pretty(&record).map_err(|e| Error::failed(e.to_string()))?;
    atomic_write(&cache_root.join(RECORD_FILE), &text)
}

/// Forget the products record (a failed or partial run leaves the files as they were, but
/// they are no longer known to match anything).
pub fn forget(cache_root: &Path) {
    let _ = std::fs::remove_file(cache_root.join(RECORD_FILE));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_changed_or_missing_product_is_not_up_to_date() {
        let dir = tempfile::tempdir().expect("tempdir");
        let f = dir.path().join("results.json");
        std::fs::write(&f, "{}\n").expect("write");
        let files = vec![f.clone()];
        assert!(!up_to_date(dir.path(), "k", &files), "no record yet");
        save(dir.path(), "k", &files).expect("save");
        assert!(up_to_date(dir.path(), "k", &files));
        assert!(!up_to_date(dir.path(), "other", &files), "another key");
        std::fs::write(&f, "{\"edited\": 1}\n").expect("edit");
        assert!(!up_to_date(dir.path(), "k", &files), "edited by hand");
        save(dir.path(), "k", &files).expect("save");
        std::fs::remove_file(&f).expect("rm");
        assert!(!up_to_date(dir.path(), "k", &files), "deleted");
        forget(dir.path());
        assert!(!dir.path().join(RECORD_FILE).exists());
    }
}
