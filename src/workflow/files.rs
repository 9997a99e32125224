//! Writing files so that a reader never sees half of one, and the stat both stat caches
//! compare (`stat_cache`, and through it the cache's entry checks).

use std::fs::{self, File};
use std::io::Write;
use std::path::Path;

use crate::error::Result;

/// Write a file by temp + fsync + rename, so readers never see a partial file.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<()> {
    write_renamed(path, bytes)?;
    sync_dir(path.parent().unwrap_or(Path::new(".")));
    Ok(())
}

/// [`atomic_write`] without the directory fsync that makes the rename durable: for a caller
/// that renames more into the same folder and then syncs it once (`record::write_run`).
pub(super) fn write_renamed(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    fs::create_dir_all(dir)?;
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Directory fsync makes a rename durable; not all filesystems allow it, hence no error.
pub(super) fn sync_dir(path: &Path) {
    if let Ok(d) = File::open(path) {
        let _ = d.sync_all();
    }
}

/// The file's inode (0 where there is none).
#[cfg(unix)]
pub(super) fn inode(m: &fs::Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::ino(m)
}
#[cfg(not(unix))]
pub(super) fn inode(_: &fs::Metadata) -> u64 {
    0
}
