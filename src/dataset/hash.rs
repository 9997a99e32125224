//! sha256 content hashes of data files: for the manifest's checksums and for the workflow
//! cache key (a step's key includes the hashes of the data files it reads).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::Read;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use sha2::{Digest, Sha256};

use super::error::DatasetError;

/// Lowercase hex sha256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// Lowercase hex sha256 of the file at `path`, read in 64 KiB pieces (a large file never
/// sits in memory whole).
pub fn sha256_file(path: &Path) -> Result<String, DatasetError> {
    let mut file = std::fs::File::open(path).map_err(|e| DatasetError::io(path, e))?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 1 << 16];
    loop {
        let n = file
            .read(&mut buffer)
            .map_err(|e| DatasetError::io(path, e))?;
        if n == 0 {
            break;
        }
        hasher.update(&buffer[..n]);
    }
    Ok(hex(&hasher.finalize()))
}

fn hex(digest: &[u8]) -> String {
    let mut hex = String::with_capacity(2 * digest.len());
    for byte in digest {
        // Writing to a String cannot fail.
        let _ = write!(hex, "{byte:02x}");
    }
    hex
}

/// sha256 of every regular file under `data_dir`, keyed by its `/`-separated path relative to
/// `data_dir`, sorted. Hidden entries (names starting with `.`, e.g. temporary directories of
/// an interrupted write) are skipped.
pub fn data_file_hashes(data_dir: &Path) -> Result<BTreeMap<String, String>, DatasetError> {
    let mut files = Vec::new();
    walk(data_dir, "", &mut files)?;
    files
        .into_par_iter()
        .map(|(rel, path)| Ok((rel, sha256_file(&path)?)))
        .collect()
}

/// The files [`data_file_hashes`] would hash, as sorted relative paths.
pub fn data_files(data_dir: &Path) -> Result<Vec<String>, DatasetError> {
    let mut files = Vec::new();
    walk(data_dir, "", &mut files)?;
    Ok(files.into_iter().map(|(rel, _)| rel).collect())
}

/// Every regular file below `dir` (symlinks followed), as (relative path, path), sorted.
fn walk(dir: &Path, prefix: &str, out: &mut Vec<(String, PathBuf)>) -> Result<(), DatasetError> {
    let entries = std::fs::read_dir(dir).map_err(|e| DatasetError::io(dir, e))?;
    let mut names = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| DatasetError::io(dir, e))?;
        names.push(entry.file_name());
    }
    names.sort();
    for name in names {
        let Some(name) = name.to_str().map(str::to_string) else {
            continue;
        };
        if name.starts_with('.') {
            continue;
        }
        let path = dir.join(&name);
        let rel = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}/{name}")
        };
        let meta = std::fs::metadata(&path).map_err(|e| DatasetError::io(&path, e))?;
        if meta.is_dir() {
            walk(&path, &rel, out)?;
        } else if meta.is_file() {
            out.push((rel, path));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FIPS 180-2 Appendix B.1 test vector: sha256("abc").
    #[test]
    fn sha256_matches_the_fips_vector() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn hashes_are_relative_sorted_and_skip_hidden() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("b")).unwrap();
        std::fs::create_dir_all(dir.path().join(".tmp")).unwrap();
        std::fs::write(dir.path().join("b/x.csv"), "abc").unwrap();
        std::fs::write(dir.path().join("a.yaml"), "").unwrap();
        std::fs::write(dir.path().join(".tmp/y"), "").unwrap();
        let hashes = data_file_hashes(dir.path()).unwrap();
        let keys: Vec<&str> = hashes.keys().map(String::as_str).collect();
        assert_eq!(keys, ["a.yaml", "b/x.csv"]);
        assert_eq!(hashes["b/x.csv"], sha256_hex(b"abc"));
    }
}
