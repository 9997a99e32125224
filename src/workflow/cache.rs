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
//! A run that only needs to know an entry is sound (`check`) re-hashes its files only when
//! their stat (size, modification time, inode) differs from what `verified/<key>.json`
//! recorded when they last hashed right, or when they were modified within a second of that
//! hashing — git's index and its "racily clean" rule (`stat_cache`). A byte flipped in place
//! changes the modification time, so it is still found; a no-op run no longer reads every
//! table it does not use. `load` always hashes what it reads.

use std::collections::BTreeMap;
use std::fs::{self, File};
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use polars::prelude::{ParquetReader, ParquetWriter, SerReader};
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::artifact::{Artifact, Measurements, Summary};
use super::key::{KeyParts, hash_hex};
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

/// A file's stat when it last hashed right (`Cache::check`).
#[derive(Serialize, Deserialize, PartialEq, Debug)]
struct FileStat {
    size: u64,
    mtime_ns: u128,
    inode: u64,
    hashed_ns: u128,
}

/// The file's inode (0 where there is none): part of the stat both stat checks compare.
#[cfg(unix)]
pub(super) fn inode(m: &fs::Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::ino(m)
}
#[cfg(not(unix))]
pub(super) fn inode(_: &fs::Metadata) -> u64 {
    0
}

/// Within this of being hashed, a modification time proves nothing (as `stat_cache`).
const RACY_NS: u128 = 1_000_000_000;

fn now_ns() -> u128 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos())
}

impl FileStat {
    fn of(m: &fs::Metadata, hashed_ns: u128) -> Option<FileStat> {
        let mtime_ns = m
            .modified()
            .ok()?
            .duration_since(std::time::UNIX_EPOCH)
            .ok()?
            .as_nanos();
        Some(FileStat {
            size: m.len(),
            mtime_ns,
            inode: inode(m),
            hashed_ns,
        })
    }

    /// Modified within `RACY_NS` of the hashing: an edit in the same tick would look clean.
    fn racy(&self) -> bool {
        self.mtime_ns + RACY_NS >= self.hashed_ns
    }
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

fn sync_dir(path: &Path) {
    // Directory fsync makes the rename durable; not all filesystems allow it, hence no error.
    if let Ok(d) = File::open(path) {
        let _ = d.sync_all();
    }
}

fn escape_instance(instance: &str) -> String {
    instance.replace('/', "__")
}

/// The names in a cache's `entries/` and `state/`, read once (see [`Cache::listing`]).
#[derive(Debug, Default)]
pub struct Listing {
    entries: std::collections::HashSet<String>,
    state: std::collections::HashSet<String>,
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
            entries: names(&self.root.join("entries")),
            state: names(&self.root.join("state")),
        }
    }

    /// [`Cache::contains`], asked of `listing` first.
    pub fn contains_listed(&self, listing: &Listing, key: &str) -> bool {
        listing.entries.contains(key) && self.contains(key)
    }

    /// [`Cache::pointer`], asked of `listing` first.
    pub fn pointer_listed(&self, listing: &Listing, instance: &str) -> Option<KeyParts> {
        if listing
            .state
            .contains(&format!("{}.json", escape_instance(instance)))
        {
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
        if self.known_sound(key, &manifest) {
            return Ok(summary);
        }
        let hashed_ns = now_ns();
        for (name, want) in manifest
            .files
            .iter()
            .filter(|(n, _)| n.as_str() != SUMMARY_FILE)
        {
            // streamed: a no-op run holds no table in memory to check it
            let path = self.entry_dir(key).join(name);
            let mut h = blake3::Hasher::new();
            File::open(&path)
                .and_then(|mut f| std::io::copy(&mut f, &mut h))
                .map_err(|e| LoadError::Corrupt(format!("{name}: {e}")))?;
            if &h.finalize().to_hex().to_string() != want {
                return Err(LoadError::Corrupt(format!("{name}: checksum mismatch")));
            }
        }
        self.remember_sound(key, &manifest, hashed_ns);
        Ok(summary)
    }

    /// Load and verify a whole entry.
    pub fn load(&self, key: &str) -> std::result::Result<Artifact, LoadError> {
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
                tables.insert(table.to_string(), df);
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

    /// Whether every file of `manifest` (but the summary) is as it was when it last hashed to
    /// its checksum (module doc); false when unknown.
    fn known_sound(&self, key: &str, manifest: &Manifest) -> bool {
        let Some(seen) = fs::read(self.verified_path(key))
            .ok()
            .and_then(|b| serde_json::from_slice::<BTreeMap<String, FileStat>>(&b).ok())
        else {
            return false;
        };
        manifest
            .files
            .keys()
            .filter(|n| n.as_str() != SUMMARY_FILE)
            .all(|name| {
                seen.get(name).is_some_and(|was| {
                    fs::metadata(self.entry_dir(key).join(name))
                        .ok()
                        .and_then(|m| FileStat::of(&m, was.hashed_ns))
                        .is_some_and(|now| now == *was && !was.racy())
                })
            })
    }

    /// Record the stat of entry `key`'s files as hashed at `hashed_ns`. Not synced: a lost
    /// record costs one re-hash.
    fn remember_sound(&self, key: &str, manifest: &Manifest, hashed_ns: u128) {
        let seen: Option<BTreeMap<String, FileStat>> = manifest
            .files
            .keys()
            .filter(|n| n.as_str() != SUMMARY_FILE)
            .map(|name| {
                let m = fs::metadata(self.entry_dir(key).join(name)).ok()?;
                Some((name.clone(), FileStat::of(&m, hashed_ns)?))
            })
            .collect();
        let (Some(seen), Ok(dir)) = (
            seen,
            fs::create_dir_all(self.root.join("verified")).map(|_| self.root.join("verified")),
        ) else {
            return;
        };
        if let (Ok(bytes), Ok(mut tmp)) = (
            serde_json::to_vec(&seen),
            tempfile::NamedTempFile::new_in(&dir),
        ) && tmp.write_all(&bytes).is_ok()
        {
            let _ = tmp.persist(self.verified_path(key));
        }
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
            return Ok(());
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
        for (name, df) in &artifact.tables {
            if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(Error::failed(format!(
                    "{instance}: table name '{name}' is not [A-Za-z0-9_]+"
                )));
            }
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

    pub fn set_pointer(&self, instance: &str, parts: &KeyParts) -> Result<()> {
        let dir = self.root.join("state");
        let bytes = serde_json::to_vec_pretty(parts).map_err(|e| Error::failed(e.to_string()))?;
        atomic_write(
            &dir.join(format!("{}.json", escape_instance(instance))),
            &bytes,
        )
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

/// Write a file by temp + fsync + rename, so readers never see a partial file.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    fs::create_dir_all(dir)?;
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    sync_dir(dir);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, SystemTime};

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
        let old = SystemTime::now() - Duration::from_secs(3600);
        File::options()
            .write(true)
            .open(&record)
            .and_then(|f| f.set_modified(old))
            .expect("age the file");
        (key, record)
    }

    /// `check` trusts an unchanged stat after one good hash (proof: a same-size edit with the
    /// old modification time restored passes `check`), `load` still hashes and refuses it,
    /// and an in-place edit that moves the modification time is found by `check` too.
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
        assert!(
            matches!(cache.load(&key), Err(LoadError::Corrupt(_))),
            "load hashes what it decodes"
        );
        File::options()
            .write(true)
            .open(&record)
            .and_then(|f| f.set_modified(SystemTime::now() - Duration::from_secs(60)))
            .expect("touch");
        assert!(
            matches!(cache.check(&key), Err(LoadError::Corrupt(_))),
            "a new modification time is re-hashed"
        );
    }
}
