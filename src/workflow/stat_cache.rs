//! Content hashes of files (data files, products, a cache entry's tables), re-hashed only
//! when a file's stat changes — the way git's
//! index spares `git status` from reading every file. An entry is trusted when the file's
//! size, modification time and inode are as recorded *and* the file had not been modified in
//! the second before it was hashed (git's "racily clean" rule: an edit within the same
//! timestamp granularity would otherwise go unseen).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

use super::files::{atomic_write, inode};

#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
struct Entry {
    size: u64,
    mtime_ns: u128,
    inode: u64,
    /// When the hash was taken.
    hashed_ns: u128,
    hash: String,
}

/// Persistent path → (stat, hash) map.
pub struct StatCache {
    path: PathBuf,
    entries: BTreeMap<String, Entry>,
    changed: bool,
}

fn ns(t: SystemTime) -> u128 {
    t.duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0)
}

/// Within this of being hashed, a modification time proves nothing.
const RACY_NS: u128 = 1_000_000_000;

impl StatCache {
    /// The cache stored at `path` (empty if absent or unreadable: it only saves work).
    pub fn open(path: PathBuf) -> StatCache {
        let entries = std::fs::read(&path)
            .ok()
            .and_then(|b| serde_json::from_slice(&b).ok())
            .unwrap_or_default();
        StatCache {
            path,
            entries,
            changed: false,
        }
    }

    /// BLAKE3 of `file`'s content, `None` if it does not exist.
    pub fn hash(&mut self, file: &Path) -> std::io::Result<Option<String>> {
        let meta = match std::fs::metadata(file) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(e),
        };
        let name = file.display().to_string();
        let mtime_ns = meta.modified().map(ns).unwrap_or(0);
        let (size, ino) = (meta.len(), inode(&meta));
        if let Some(e) = self.entries.get(&name)
            && e.size == size
            && e.mtime_ns == mtime_ns
            && e.inode == ino
            && mtime_ns + RACY_NS < e.hashed_ns
        {
            return Ok(Some(e.hash.clone()));
        }
        let hashed_ns = ns(SystemTime::now());
        // streamed: a cache entry's table is checked without holding it in memory
        let mut h = blake3::Hasher::new();
        std::io::copy(&mut std::fs::File::open(file)?, &mut h)?;
        let hash = h.finalize().to_hex().to_string();
        self.entries.insert(
            name,
            Entry {
                size,
                mtime_ns,
                inode: ino,
                hashed_ns,
                hash: hash.clone(),
            },
        );
        self.changed = true;
        Ok(Some(hash))
    }

    /// Write the cache back if anything was (re-)hashed; failure only costs work next time.
    pub fn save(&self) {
        if self.changed
            && let Ok(bytes) = serde_json::to_vec(&self.entries)
        {
            let _ = atomic_write(&self.path, &bytes);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workflow::key::hash_hex;

    #[test]
    fn an_edit_is_seen_even_within_the_same_second() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.csv");
        std::fs::write(&file, "x,1\n").unwrap();
        let mut c = StatCache::open(dir.path().join("stat.json"));
        let h1 = c.hash(&file).unwrap().unwrap();
        // same size, written at once: only the racy rule protects this edit
        std::fs::write(&file, "x,2\n").unwrap();
        let h2 = c.hash(&file).unwrap().unwrap();
        assert_ne!(h1, h2);
        assert_eq!(h2, hash_hex(b"x,2\n"));
        assert_eq!(c.hash(&dir.path().join("absent")).unwrap(), None);
    }

    #[test]
    fn a_stable_file_is_not_read_again() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.csv");
        std::fs::write(&file, "x,1\n").unwrap();
        // an old modification time: the file was stable long before it was hashed
        let old = SystemTime::now() - std::time::Duration::from_secs(3600);
        std::fs::File::options()
            .write(true)
            .open(&file)
            .unwrap()
            .set_modified(old)
            .unwrap();
        let mut c = StatCache::open(dir.path().join("stat.json"));
        let h = c.hash(&file).unwrap().unwrap();
        c.save();
        // a cache entry that claims another hash for the same stat is believed: proof that the
        // file was not re-read
        let mut entries: BTreeMap<String, Entry> =
            serde_json::from_slice(&std::fs::read(dir.path().join("stat.json")).unwrap()).unwrap();
        entries.values_mut().for_each(|e| e.hash = "planted".into());
        std::fs::write(
            dir.path().join("stat.json"),
            serde_json::to_vec(&entries).unwrap(),
        )
        .unwrap();
        let mut c = StatCache::open(dir.path().join("stat.json"));
        assert_eq!(c.hash(&file).unwrap().unwrap(), "planted");
        // touching the file (new mtime) makes it re-hashed
        std::fs::File::options()
            .write(true)
            .open(&file)
            .unwrap()
            .set_modified(SystemTime::now() - std::time::Duration::from_secs(60))
            .unwrap();
        assert_eq!(c.hash(&file).unwrap().unwrap(), h);
    }
}
