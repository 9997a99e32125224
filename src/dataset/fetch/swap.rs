//! The staged tree and the swap: the new `data/` is built beside the old one (same parent, so
//! the same filesystem) as a copy of it with the fetched files renamed into place, then put
//! in with renames: `data` → `data.previous`, staged → `data`, and only then is
//! `data.previous` removed. A crash between the two renames leaves `data.previous` whole,
//! and the next fetch puts it back before it starts.

use std::io;
use std::path::{Path, PathBuf};

/// `data.previous` beside `target`.
pub(super) fn previous_dir(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "data".into());
    target.with_file_name(format!("{name}.previous"))
}

/// The parent directory of `target` ("." for a bare name).
pub(super) fn parent_of(target: &Path) -> PathBuf {
    target
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf()
}

/// Finishes a swap that was interrupted: `data.previous` without `data` is put back;
/// `data.previous` beside a `data` is what a completed swap had not yet removed.
pub(super) fn recover_interrupted_swap(target: &Path) -> io::Result<()> {
    let previous = previous_dir(target);
    let Ok(meta) = std::fs::symlink_metadata(&previous) else {
        return Ok(());
    };
    if !meta.is_dir() {
        return Ok(());
    }
    if std::fs::symlink_metadata(target).is_err() {
        std::fs::rename(&previous, target)
    } else {
        std::fs::remove_dir_all(&previous)
    }
}

/// Copies the tree `from` into the existing empty directory `to`: files as hard links where
/// the filesystem allows (nothing ever writes into them: fetched files replace them by
/// rename), else as copies; symlinks as symlinks; directories with their permissions.
pub(super) fn copy_tree(from: &Path, to: &Path) -> io::Result<()> {
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let source = entry.path();
        let dest = to.join(entry.file_name());
        let kind = entry.file_type()?;
        if kind.is_symlink() {
            copy_symlink(&source, &dest)?;
        } else if kind.is_dir() {
            std::fs::create_dir(&dest)?;
            copy_tree(&source, &dest)?;
            std::fs::set_permissions(&dest, entry.metadata()?.permissions())?;
        } else if kind.is_file() && std::fs::hard_link(&source, &dest).is_err() {
            std::fs::copy(&source, &dest)?;
        }
    }
    Ok(())
}

#[cfg(unix)]
fn copy_symlink(source: &Path, dest: &Path) -> io::Result<()> {
    std::os::unix::fs::symlink(std::fs::read_link(source)?, dest)
}

#[cfg(not(unix))]
fn copy_symlink(source: &Path, _dest: &Path) -> io::Result<()> {
    Err(io::Error::other(format!(
        "{}: symlinks in the data directory are not supported here",
        source.display()
    )))
}

/// Puts the staged tree `staged` in place of `target` (see the module doc). On error,
/// `target` is as it was and `staged` is removed.
pub(super) fn swap_in(staged: &Path, target: &Path) -> io::Result<()> {
    let previous = previous_dir(target);
    let had_old = std::fs::symlink_metadata(target).is_ok();
    if had_old && let Err(e) = std::fs::rename(target, &previous) {
        let _ = std::fs::remove_dir_all(staged);
        return Err(e);
    }
    if let Err(e) = std::fs::rename(staged, target) {
        if had_old {
            std::fs::rename(&previous, target)?;
        }
        let _ = std::fs::remove_dir_all(staged);
        return Err(e);
    }
    // Make the renames durable before the old tree goes.
    if let Ok(dir) = std::fs::File::open(parent_of(target)) {
        let _ = dir.sync_all();
    }
    if had_old {
        std::fs::remove_dir_all(&previous)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interrupted_swaps_are_recovered() {
        let dir = tempfile::tempdir().unwrap();
        let data = dir.path().join("data");
        let previous = previous_dir(&data);
        assert_eq!(previous, dir.path().join("data.previous"));
        // Killed between the two renames: the old tree comes back.
        std::fs::create_dir_all(&previous).unwrap();
        std::fs::write(previous.join("a.csv"), "old").unwrap();
        recover_interrupted_swap(&data).unwrap();
        assert_eq!(std::fs::read_to_string(data.join("a.csv")).unwrap(), "old");
        assert!(!previous.exists());
        // Killed after the swap, before the cleanup: the new tree stays.
        std::fs::create_dir_all(&previous).unwrap();
        recover_interrupted_swap(&data).unwrap();
        assert!(!previous.exists() && data.join("a.csv").exists());
    }

    #[test]
    fn copy_keeps_files_symlinks_and_folders() {
        let dir = tempfile::tempdir().unwrap();
        let from = dir.path().join("from");
        std::fs::create_dir_all(from.join("sub")).unwrap();
        std::fs::write(from.join("sub/x"), "x").unwrap();
        std::os::unix::fs::symlink("sub/x", from.join("link")).unwrap();
        let to = dir.path().join("to");
        std::fs::create_dir(&to).unwrap();
        copy_tree(&from, &to).unwrap();
        assert_eq!(std::fs::read_to_string(to.join("sub/x")).unwrap(), "x");
        assert_eq!(
            std::fs::read_link(to.join("link")).unwrap(),
            Path::new("sub/x")
        );
        swap_in(&to, &from).unwrap();
        assert!(!to.exists() && !previous_dir(&from).exists());
        assert_eq!(std::fs::read_to_string(from.join("sub/x")).unwrap(), "x");
    }
}
