//! Atomic placement of generated files: everything is written into a hidden temporary
//! directory beside the output directory (same filesystem, so `rename` is atomic), then each
//! file is renamed into place, the manifest last. A run killed before the renames leaves the
//! old data untouched; one killed during them leaves files whose checksums do not match the
//! old manifest, which the loader refuses — never a silently mixed dataset.

use std::path::{Path, PathBuf};

use crate::dataset::error::DatasetError;

/// Writes `files` (relative path → bytes) into `out_dir`; `last` (the manifest) goes last.
pub fn write_atomically(
    out_dir: &Path,
    files: &[(String, Vec<u8>)],
    last: &(String, Vec<u8>),
) -> Result<(), DatasetError> {
    std::fs::create_dir_all(out_dir).map_err(|e| DatasetError::io(out_dir, e))?;
    let staging = staging_dir(out_dir);
    if staging.exists() {
        // Left by a killed run: its content is incomplete by definition.
        std::fs::remove_dir_all(&staging).map_err(|e| DatasetError::io(&staging, e))?;
    }
    let result = stage_and_move(&staging, out_dir, files, last);
    let _ = std::fs::remove_dir_all(&staging);
    result
}

fn staging_dir(out_dir: &Path) -> PathBuf {
    let name = out_dir
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("data");
    let parent = out_dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    parent.join(format!(".{name}.synthesize-tmp"))
}

fn stage_and_move(
    staging: &Path,
    out_dir: &Path,
    files: &[(String, Vec<u8>)],
    last: &(String, Vec<u8>),
) -> Result<(), DatasetError> {
    let all: Vec<&(String, Vec<u8>)> = files.iter().chain(std::iter::once(last)).collect();
    for (rel, bytes) in &all {
        let path = staging.join(rel);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| DatasetError::io(parent, e))?;
        }
        std::fs::write(&path, bytes).map_err(|e| DatasetError::io(&path, e))?;
    }
    for (rel, _) in &all {
        let target = out_dir.join(rel);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| DatasetError::io(parent, e))?;
        }
        std::fs::rename(staging.join(rel), &target).map_err(|e| DatasetError::io(&target, e))?;
    }
    Ok(())
}
