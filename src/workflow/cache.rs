//! The content-addressed artifact store under `.buckle/cache/`.
//!
//! Layout:
//! ```text
//! entries/<key>/summary.json      the artifact's kind, results and notes (small)
//! entries/<key>/record.json       the artifact's typed output as JSON
//! entries/<key>/<table>.parquet   its tables
//! entries/<key>/MANIFEST.json     BLAKE3 of every file above; written last
//! state/<instance>.json           key parts of the instance's latest entry (for `plan`)
//! measurements/<key>.json         what computing the entry measured (timings), and in which run
//! verified/<key>.json             stat of the entry's files when they last hashed right
//! tmp/                            entries being written
//! LOCK                            held by the running `buckle`
//! ```
//! An entry is written into `tmp/`, every file fsynced, then the directory is renamed into
//! `entries/` — a rename is atomic, so a reader sees a whole entry or none, and a killed run
//! leaves only a `tmp/` directory, which the next run removes. Every load verifies the
//! checksums; a mismatch is reported and the entry discarded, never served.
//!
//! A run that only needs to know an entry is sound (`check`) re-hashes its tables only when
//! their stat differs from what `verified/<key>.json` (a `StatCache`) recorded when they last
//! hashed right, or when they were modified within a second of that hashing (git's "racily
//! clean" rule). A byte flipped in place moves the modification time, so it is still found;
//! an edit that restores the modification time is not, until `load`, which always hashes
//! what it decodes — and discards an entry that fails, so the next run recomputes it.

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use polars::prelude::{ParquetReader, ParquetWriter, SerReader};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::artifact::{Artifact, Measurements, Summary};
pub use super::files::atomic_write;
use super::files::sync_dir;
use super::key::{KeyParts, hash_hex};
use super::stat_cache::StatCache;
use crate::error::{Error, Result};

/// The kind, results and notes of an entry (small; read without the record).
const SUMMARY_FILE: &str = "summary.json";
/// The step's typed output as JSON.
const RECORD_FILE: &str = "record.json";

#[derive(Serialize, Deserialize)]
struct Manifest {
    key: String,
    instance: String,
    files: BTreeMap<String, String>,
}

/// Why a cache entry could not be served.
#[derive(Debug)]
pub enum LoadError {
    Missing,
    Corrupt(String),
}

/// A handle on the cache directory.
#[derive(Debug, Clone)]
pub struct Cache {
    root: PathBuf,
}

/// Held for the duration of a run; dropping it releases the lock.
pub struct CacheLock {
    _file: File,
}

/// Write `bytes` to `path` and force them to disk.
fn write_synced(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = File::create(path)?;
    f.write_all(bytes)?;
    f.sync_all()?;
    Ok(())
}

fn escape_instance(instance: &str) -> String {
    instance.replace('/', "__")
}

/// The names in a cache's `entries/` and `state/`, read once (see [`Cache::listing`]), or
/// not read at all ([`Listing::unread`]: every question goes to the file system).
#[derive(Debug, Default)]
pub struct Listing {
    entries: Option<std::collections::HashSet<String>>,
    state: Option<std::collections::HashSet<String>>,
}

impl Listing {
    /// A listing that knows nothing, so rules nothing out.
    pub fn unread() -> Listing {
        Listing::default()
    }
}

fn names(dir: &Path) -> std::collections::HashSet<String> {
    fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .filter_map(|e| e.file_name().into_string().ok())
                .collect()
        })
        .unwrap_or_default()
}

impl Cache {
    /// What `entries/` and `state/` hold now. `plan` asks about every instance; on a cold
    /// cache each question was a failed `stat` (a 100,000-step chain: two syscalls per step,
    /// most of planning's time), now a set lookup, with the file checks only where there is
    /// something to find.
    pub fn listing(&self) -> Listing {
        Listing {
            entries: Some(names(&self.root.join("entries"))),
            state: Some(names(&self.root.join("state"))),
        }
    }

    /// [`Cache::contains`], asked of `listing` first.
    pub fn contains_listed(&self, listing: &Listing, key: &str) -> bool {
        listing.entries.as_ref().is_none_or(|e| e.contains(key)) && self.contains(key)
    }

    /// [`Cache::pointer`], asked of `listing` first.
    pub fn pointer_listed(&self, listing: &Listing, instance: &str) -> Option<KeyParts> {
        let name = format!("{}.json", escape_instance(instance));
        if listing.state.as_ref().is_none_or(|s| s.contains(&name)) {
            self.pointer(instance)
        } else {
            None
        }
    }

    pub fn open(root: impl Into<PathBuf>) -> Result<Cache> {
        let root = root.into();
        for sub in ["entries", "state", "tmp", "measurements"] {
            fs::create_dir_all(root.join(sub)).map_err(|e| {
                Error::failed(format!("cannot create cache {}: {e}", root.display()))
            })?;
        }
        Ok(Cache { root })
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Take the run lock. A second `buckle` waits for the first, saying so once.
    pub fn lock(&self) -> Result<CacheLock> {
        let path = self.root.join("LOCK");
        let file = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                eprintln!(
                    "buckle: another run holds {}; waiting for it to finish",
                    path.display()
                );
                file.lock()?;
            }
            Err(fs::TryLockError::Error(e)) => return Err(e.into()),
        }
        // With the lock held, whatever is in tmp/ belongs to a run that died.
        if let Ok(rd) = fs::read_dir(self.root.join("tmp")) {
            for e in rd.flatten() {
                let _ = fs::remove_dir_all(e.path());
            }
        }
        Ok(CacheLock { _file: file })
    }

    fn entry_dir(&self, key: &str) -> PathBuf {
        self.root.join("entries").join(key)
    }

    /// The folder of entry `key` (`buckle show --path`).
    pub fn entry_path(&self, key: &str) -> PathBuf {
        self.entry_dir(key)
    }

    /// Whether a complete entry exists (its manifest is written last).
    pub fn contains(&self, key: &str) -> bool {
        self.entry_dir(key).join("MANIFEST.json").is_file()
    }

    /// The entry's manifest (file → checksum), checked to name `key`.
    fn manifest(&self, key: &str) -> std::result::Result<Manifest, LoadError> {
        let bytes =
            fs::read(self.entry_dir(key).join("MANIFEST.json")).map_err(|_| LoadError::Missing)?;
        let manifest: Manifest = serde_json::from_slice(&bytes)
            .map_err(|e| LoadError::Corrupt(format!("manifest unreadable: {e}")))?;
        if manifest.key != key {
            return Err(LoadError::Corrupt("manifest names another key".into()));
        }
        Ok(manifest)
    }

    /// One file of entry `key`, verified against the manifest.
    fn verified(
        &self,
        key: &str,
        manifest: &Manifest,
        name: &str,
    ) -> std::result::Result<Vec<u8>, LoadError> {
        let want = manifest
            .files
            .get(name)
            .ok_or_else(|| LoadError::Corrupt(format!("{name} missing from the manifest")))?;
        let bytes = fs::read(self.entry_dir(key).join(name))
            .map_err(|e| LoadError::Corrupt(format!("{name}: {e}")))?;
        if &hash_hex(&bytes) != want {
            return Err(LoadError::Corrupt(format!("{name}: checksum mismatch")));
        }
        Ok(bytes)
    }

    /// The small part of an entry (kind, results, notes), verified, without its record or
    /// tables: what results.json and the report's notes need.
    pub fn summary(&self, key: &str) -> std::result::Result<Summary, LoadError> {
        let manifest = self.manifest(key)?;
        let bytes = self.verified(key, &manifest, SUMMARY_FILE)?;
        serde_json::from_slice(&bytes)
            .map_err(|e| LoadError::Corrupt(format!("{SUMMARY_FILE}: {e}")))
    }

    /// Verify every file of entry `key` against its manifest (BLAKE3 over the bytes, nothing
    /// decoded) and return its summary: what a run needs of an entry it does not compute from.
    pub fn check(&self, key: &str) -> std::result::Result<Summary, LoadError> {
        let manifest = self.manifest(key)?;
        let bytes = self.verified(key, &manifest, SUMMARY_FILE)?;
        let summary = serde_json::from_slice(&bytes)
            .map_err(|e| LoadError::Corrupt(format!("{SUMMARY_FILE}: {e}")))?;
        let mut seen = StatCache::open(self.verified_path(key));
        for (name, want) in manifest
            .files
            .iter()
            .filter(|(n, _)| n.as_str() != SUMMARY_FILE)
        {
            match seen.hash(&self.entry_dir(key).join(name)) {
                Ok(Some(h)) if &h == want => {}
                Ok(Some(_)) => {
                    return Err(LoadError::Corrupt(format!("{name}: checksum mismatch")));
                }
                Ok(None) => return Err(LoadError::Corrupt(format!("{name}: missing"))),
                Err(e) => return Err(LoadError::Corrupt(format!("{name}: {e}"))),
            }
        }
        seen.save();
        Ok(summary)
    }

    /// Load and verify a whole entry; a corrupt one is discarded (never served, and the next
    /// run that needs it recomputes it).
    pub fn load(&self, key: &str) -> std::result::Result<Artifact, LoadError> {
        let loaded = self.load_verified(key);
        if let Err(LoadError::Corrupt(_)) = &loaded {
            self.discard(key);
        }
        loaded
    }

    fn load_verified(&self, key: &str) -> std::result::Result<Artifact, LoadError> {
        let manifest = self.manifest(key)?;
        let summary: Summary =
            serde_json::from_slice(&self.verified(key, &manifest, SUMMARY_FILE)?)
                .map_err(|e| LoadError::Corrupt(format!("{SUMMARY_FILE}: {e}")))?;
        let record: Value = serde_json::from_slice(&self.verified(key, &manifest, RECORD_FILE)?)
            .map_err(|e| LoadError::Corrupt(format!("{RECORD_FILE}: {e}")))?;
        let mut tables = BTreeMap::new();
        for name in manifest.files.keys() {
            if let Some(table) = name.strip_suffix(".parquet") {
                let bytes = self.verified(key, &manifest, name)?;
                let df = ParquetReader::new(Cursor::new(bytes))
                    .finish()
                    .map_err(|e| LoadError::Corrupt(format!("{name}: {e}")))?;
                tables.insert(table.to_string(), df.into());
            }
        }
        Ok(Artifact {
            kind: summary.kind,
            record,
            results: summary.results,
            tables,
            notes: summary.notes,
            measurements: self.measurements(key),
        })
    }

    fn verified_path(&self, key: &str) -> PathBuf {
        self.root.join("verified").join(format!("{key}.json"))
    }

    fn measurements_path(&self, key: &str) -> PathBuf {
        self.root.join("measurements").join(format!("{key}.json"))
    }

    /// The measurements kept beside entry `key`, if any (unreadable ones count as none: they
    /// are timings, never results).
    pub fn measurements(&self, key: &str) -> Option<Measurements> {
        let bytes = fs::read(self.measurements_path(key)).ok()?;
        serde_json::from_slice(&bytes).ok()
    }

    /// Move a bad entry out of the way so it is never served again.
    pub fn discard(&self, key: &str) {
        let _ = fs::remove_dir_all(self.entry_dir(key));
        let _ = fs::remove_file(self.verified_path(key));
    }

    /// Store an artifact under `key`, atomically.
    pub fn store(&self, key: &str, instance: &str, artifact: &Artifact) -> Result<()> {
        if self.contains(key) {
            // the entry stays as it is (its bytes depend only on its key); what a forced
            // rerun measured is new, and the products key follows it (`products`)
            return self.store_measurements(key, artifact);
        }
        // Removed on drop if anything below fails; kept (renamed into place) on success.
        let staging = tempfile::Builder::new()
            .prefix(&format!("{key}-"))
            .tempdir_in(self.root.join("tmp"))?;
        let tmp = staging.path();
        let mut files = BTreeMap::new();
        for (name, bytes) in [
            (SUMMARY_FILE, serde_json::to_vec(&artifact.summary())),
            (RECORD_FILE, serde_json::to_vec(&artifact.record)),
        ] {
            let bytes = bytes.map_err(|e| Error::failed(e.to_string()))?;
            write_synced(&tmp.join(name), &bytes)?;
            files.insert(name.to_string(), hash_hex(&bytes));
        }
        for (name, table) in &artifact.tables {
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(Error::failed(format!(
                    "{instance}: table name '{name}' is not [A-Za-z0-9_]+"
                )));
            }
            let df = table.get().map_err(|why| {
                Error::failed(format!("{instance}: building table {name}: {why}"))
            })?;
            let mut buf = Vec::new();
            ParquetWriter::new(&mut buf)
                .finish(&mut df.clone())
                .map_err(|e| Error::failed(format!("{instance}: writing table {name}: {e}")))?;
            let file = format!("{name}.parquet");
            write_synced(&tmp.join(&file), &buf)?;
            files.insert(file, hash_hex(&buf));
        }
        fault_injection_pause();
        let manifest = Manifest {
            key: key.to_string(),
            instance: instance.to_string(),
            files,
        };
        let manifest_bytes =
            serde_json::to_vec_pretty(&manifest).map_err(|e| Error::failed(e.to_string()))?;
        write_synced(&tmp.join("MANIFEST.json"), &manifest_bytes)?;
        sync_dir(tmp);
        let dest = self.entry_dir(key);
        if dest.exists() {
            // A leftover without manifest (or a corrupt one we discard now): replace it.
            fs::remove_dir_all(&dest)?;
        }
        fs::rename(staging.keep(), &dest)?;
        sync_dir(&self.root.join("entries"));
        self.store_measurements(key, artifact)
    }

    fn store_measurements(&self, key: &str, artifact: &Artifact) -> Result<()> {
        if let Some(m) = &artifact.measurements {
            let bytes = serde_json::to_vec_pretty(m).map_err(|e| Error::failed(e.to_string()))?;
            atomic_write(&self.measurements_path(key), &bytes)?;
        }
        Ok(())
    }

    /// Key parts of the instance's latest successful run.
    pub fn pointer(&self, instance: &str) -> Option<KeyParts> {
        let bytes = fs::read(
            self.root
                .join("state")
                .join(format!("{}.json", escape_instance(instance))),
        )
        .ok()?;
        serde_json::from_slice(&bytes).ok()
    }

    /// Records `parts` as `instance`'s latest. Bytes equal to those already there are not
    /// written again: a forced step with an unchanged key would spend two fsyncs (a
    /// millisecond) on rewriting them.
    pub fn set_pointer(&self, instance: &str, parts: &KeyParts) -> Result<()> {
        let dir = self.root.join("state");
        let bytes = serde_json::to_vec_pretty(parts).map_err(|e| Error::failed(e.to_string()))?;
        let path = dir.join(format!("{}.json", escape_instance(instance)));
        if fs::read(&path).is_ok_and(|was| was == bytes) {
            return Ok(());
        }
        atomic_write(&path, &bytes)
    }

    /// The key of every entry folder, complete or not, sorted.
    pub fn entry_keys(&self) -> Vec<String> {
        let mut keys: Vec<String> = fs::read_dir(self.root.join("entries"))
            .map(|rd| {
                rd.flatten()
                    .filter(|e| e.path().is_dir())
                    .filter_map(|e| e.file_name().to_str().map(str::to_string))
                    .collect()
            })
            .unwrap_or_default();
        keys.sort();
        keys
    }

    /// Bytes on disk of entry `key` and its measurements.
    pub fn entry_bytes(&self, key: &str) -> u64 {
        let files = fs::read_dir(self.entry_dir(key))
            .map(|rd| {
                rd.flatten()
                    .filter_map(|e| e.metadata().ok())
                    .map(|m| m.len())
                    .sum()
            })
            .unwrap_or(0);
        files + fs::metadata(self.measurements_path(key)).map_or(0, |m| m.len())
    }

    /// Remove entry `key` and its measurements (`buckle gc`).
    pub fn remove(&self, key: &str) -> Result<()> {
        let dir = self.entry_dir(key);
        if dir.exists() {
            fs::remove_dir_all(&dir)?;
        }
        for f in [self.measurements_path(key), self.verified_path(key)] {
            if f.exists() {
                fs::remove_file(f)?;
            }
        }
        Ok(())
    }

    /// Remove everything.
    pub fn clean(&self) -> Result<()> {
        if self.root.exists() {
            fs::remove_dir_all(&self.root)?;
        }
        Ok(())
    }
}

/// Test-only fault injection: `BUCKLE_FAULT_PAUSE_MS` stalls a cache write after the data
/// files and before the manifest, so a test can SIGKILL the process mid-write.
fn fault_injection_pause() {
    if let Some(ms) = std::env::var("BUCKLE_FAULT_PAUSE_MS")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, SystemTime};

    /// Sets `path`'s modification time an hour back; returns it.
    fn backdate(path: &Path) -> SystemTime {
        let old = SystemTime::now() - Duration::from_secs(3600);
        File::options()
            .write(true)
            .open(path)
            .and_then(|f| f.set_modified(old))
            .expect("backdate the file");
        old
    }

    fn entry(cache: &Cache) -> (String, PathBuf) {
        let key = "k".repeat(64);
        let artifact = Artifact {
            kind: "demo".into(),
            record: serde_json::json!({"x": [1.0, 2.0, 3.0]}),
            results: BTreeMap::new(),
            tables: BTreeMap::new(),
            notes: Vec::new(),
            measurements: None,
        };
        cache.store(&key, "demo", &artifact).expect("store");
        let record = cache.entry_dir(&key).join(RECORD_FILE);
        // written long ago: not racily clean once hashed
        backdate(&record);
        (key, record)
    }

    /// A listing read from the folders and one never read (small plans) answer alike, for an
    /// entry and a pointer that exist and for ones that do not; and rewriting an unchanged
    /// pointer leaves its file untouched, while a changed one is written.
    #[test]
    fn listed_and_unread_lookups_agree_and_unchanged_pointers_stay() {
        let dir = tempfile::tempdir().expect("tempdir");
        let cache = Cache::open(dir.path().join("c")).expect("open");
        let (key, _) = entry(&cache);
        let mut parts = KeyParts {
            kind: "demo".into(),
            version: 1,
            params: serde_json::json!({}),
            seed: "s".into(),
            species: None,
            code: std::sync::Arc::new(BTreeMap::new()),
            toolchain: "t".into(),
            inputs: BTreeMap::new(),
            data: BTreeMap::new(),
        };
        cache.set_pointer("demo/x", &parts).expect("pointer");
        for listing in [cache.listing(), Listing::unread()] {
            assert!(cache.contains_listed(&listing, &key));
            assert!(!cache.contains_listed(&listing, &"0".repeat(64)));
            assert_eq!(
                cache.pointer_listed(&listing, "demo/x"),
                Some(parts.clone())
            );
            assert_eq!(cache.pointer_listed(&listing, "demo/y"), None);
        }
        let path = dir.path().join("c/state/demo__x.json");
        let old = backdate(&path);
        let modified = || {
            fs::metadata(&path)
                .and_then(|m| m.modified())
                .expect("mtime")
        };
        cache.set_pointer("demo/x", &parts).expect("same pointer");
        assert_eq!(modified(), old, "an unchanged pointer is not rewritten");
        parts.version = 2;
        cache.set_pointer("demo/x", &parts).expect("new pointer");
        assert_ne!(modified(), old);
        assert_eq!(cache.pointer("demo/x"), Some(parts));
    }

    /// A second store under an existing key keeps the entry but takes the new measurements
    /// (a forced accuracy step re-measures; its report must show the new timings).
    #[test]
    fn storing_again_keeps_the_entry_and_takes_the_new_measurements() {
        let dir = tempfile::tempdir().expect("tempdir");
        let cache = Cache::open(dir.path()).expect("cache");
        let (key, record) = entry(&cache);
        let before = fs::read(&record).expect("read");
        let mut again = cache.load(&key).expect("load");
        again.record = serde_json::json!({"x": [9.0]});
        again.measurements = Some(Measurements {
            run_id: "second".into(),
            values: BTreeMap::new(),
        });
        cache.store(&key, "demo", &again).expect("store again");
        assert_eq!(fs::read(&record).expect("read"), before, "entry unchanged");
        assert_eq!(cache.measurements(&key).expect("measured").run_id, "second");
    }

    /// `check` trusts an unchanged stat after one good hash (proof: a same-size edit with the
    /// old modification time restored passes `check`); once the modification time moves it
    /// re-hashes and finds the edit; `load` hashes too, and discards the entry it refuses.
    #[test]
    fn check_rehashes_only_what_changed_stat() {
        let dir = tempfile::tempdir().expect("tempdir");
        let cache = Cache::open(dir.path()).expect("cache");
        let (key, record) = entry(&cache);
        assert!(cache.check(&key).is_ok(), "first check hashes");
        assert!(cache.verified_path(&key).is_file());
        let meta = fs::metadata(&record).expect("stat");
        let mut bytes = fs::read(&record).expect("read");
        let at = bytes.iter().position(|&b| b == b'1').expect("a digit");
        bytes[at] = b'7';
        File::options()
            .write(true)
            .open(&record)
            .and_then(|mut f| f.write_all(&bytes))
            .expect("edit in place");
        File::options()
            .write(true)
            .open(&record)
            .and_then(|f| f.set_modified(meta.modified().expect("mtime")))
            .expect("restore mtime");
        assert!(cache.check(&key).is_ok(), "same stat: trusted, not re-read");
        File::options()
            .write(true)
            .open(&record)
            .and_then(|f| f.set_modified(SystemTime::now() - Duration::from_secs(60)))
            .expect("touch");
        assert!(
            matches!(cache.check(&key), Err(LoadError::Corrupt(_))),
            "a new modification time is re-hashed"
        );
        assert!(
            matches!(cache.load(&key), Err(LoadError::Corrupt(_))),
            "load hashes what it decodes"
        );
        assert!(
            matches!(cache.check(&key), Err(LoadError::Missing)),
            "and discards what fails, so the next run recomputes it"
        );
        assert!(!cache.verified_path(&key).exists());
    }
}
