//! `buckle fetch`: download the published dataset from its Dataverse repository, verify every
//! file and the whole layout, and only then replace `data/` — all at once or not at all.
//!
//! Dataverse native API (https://guides.dataverse.org/en/latest/api/native-api.html): the
//! file list comes from `GET {base}/api/datasets/:persistentId/?persistentId=doi:…`
//! ([`listing`]), each file's bytes from `GET {base}/api/access/datafile/{id}`.
//!
//! The order of work, each step able to stop the fetch with `data/` byte-identical:
//! 1. finish a swap that an earlier fetch left interrupted ([`swap`]);
//! 2. list, and check the layout: safe relative paths, none listed twice, no file where
//!    another path needs a folder, no collision with a folder of `data/`, no path through a
//!    symlink ([`layout`]);
//! 3. stage a copy of `data/` in a hidden directory beside it (same filesystem) and download
//!    each file into it, verifying size and checksum as it streams ([`download`]); the
//!    connection has a connect and an idle (no-progress) timeout, no limit on the total;
//! 4. if the fetch brought a `manifest.yaml`, validate the staged tree with the dataset
//!    loader's own checks ([`load_dataset`]);
//! 5. swap the staged tree in by rename, keeping the old `data/` as `data.previous/` until
//!    the swap has succeeded.
//!
//! The published files keep their repository layout (`directoryLabel/filename`) inside
//! `data/`, on top of what `data/` already holds; how that layout maps onto the schema of
//! `data/` is not known yet (no network here), so no mapping is applied.

mod download;
mod layout;
mod listing;
mod swap;

use std::path::{Path, PathBuf};
use std::time::Duration;

use super::error::DatasetError;
use super::load::load_dataset;
use super::manifest::MANIFEST_FILE;
pub use download::FetchProgress;

/// One file placed by a successful fetch.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FetchedFile {
    /// Path inside `data_dir`, `/`-separated.
    pub relative_path: String,
    pub bytes: u64,
    /// As the repository stated it and as verified, e.g. `"MD5:0cc1…"`.
    pub checksum: String,
}

/// How long the fetch waits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FetchOptions {
    /// For name resolution and the TCP (and TLS) connection of each request.
    pub connect_timeout: Duration,
    /// The longest time without a byte arriving (or leaving) before the server counts as
    /// stalled; a transfer that keeps moving may take as long as it needs.
    pub idle_timeout: Duration,
}

impl Default for FetchOptions {
    fn default() -> Self {
        Self {
            connect_timeout: Duration::from_secs(30),
            idle_timeout: Duration::from_secs(30),
        }
    }
}

/// Downloads the dataset `doi` from the Dataverse at `api_base_url` into `data_dir`, with the
/// default timeouts.
pub fn fetch(
    api_base_url: &str,
    doi: &str,
    data_dir: &Path,
) -> Result<Vec<FetchedFile>, DatasetError> {
    fetch_with(
        api_base_url,
        doi,
        data_dir,
        &FetchOptions::default(),
        &mut |_| {},
    )
}

/// As [`fetch`], reporting progress to `progress` (e.g. an indicatif bar in the CLI).
pub fn fetch_with_progress(
    api_base_url: &str,
    doi: &str,
    data_dir: &Path,
    progress: &mut dyn FnMut(FetchProgress<'_>),
) -> Result<Vec<FetchedFile>, DatasetError> {
    fetch_with(
        api_base_url,
        doi,
        data_dir,
        &FetchOptions::default(),
        progress,
    )
}

/// As [`fetch_with_progress`], with the timeouts of `options`.
pub fn fetch_with(
    api_base_url: &str,
    doi: &str,
    data_dir: &Path,
    options: &FetchOptions,
    progress: &mut dyn FnMut(FetchProgress<'_>),
) -> Result<Vec<FetchedFile>, DatasetError> {
    let base = api_base_url.trim_end_matches('/');
    let list_url = format!(
        "{base}/api/datasets/:persistentId/?persistentId=doi:{}",
        bare_doi(doi)
    );
    let unchanged = format!("; {} was not changed", data_dir.display());
    let fail = |url: &str, message: String| DatasetError::Fetch {
        url: url.to_string(),
        message: format!("{message}{unchanged}"),
    };
    // A data folder that is a symlink is worked on where it points, so the staged tree and
    // the swap stay on its filesystem; messages keep the name the user gave.
    let target = match std::fs::symlink_metadata(data_dir) {
        Ok(meta) if meta.file_type().is_symlink() => {
            std::fs::canonicalize(data_dir).map_err(|e| DatasetError::io(data_dir, e))?
        }
        _ => data_dir.to_path_buf(),
    };
    swap::recover_interrupted_swap(&target).map_err(|e| {
        let previous = swap::previous_dir(&target);
        fail(
            &list_url,
            format!(
                "cannot finish the interrupted fetch that left {}: {e}",
                previous.display()
            ),
        )
    })?;

    let agent = download::agent(options.connect_timeout, options.idle_timeout);
    let mut response = agent.get(&list_url).call().map_err(|e| {
        let why = download::describe(&e, options.idle_timeout);
        fail(&list_url, format!("cannot list the dataset: {why}"))
    })?;
    let text = response
        .body_mut()
        .read_to_string()
        .map_err(|e| fail(&list_url, format!("cannot read the file list: {e}")))?;
    let listing = serde_json::from_str(&text)
        .map_err(|e| fail(&list_url, format!("unexpected file list: {e}")))?;
    let files = listing::listed_files(listing).map_err(|m| fail(&list_url, m))?;
    let paths: Vec<&str> = files.iter().map(|f| f.relative_path.as_str()).collect();
    layout::check_listing(&paths).map_err(|m| fail(&list_url, m))?;
    for path in &paths {
        layout::check_against_tree(&target, data_dir, path).map_err(|m| fail(&list_url, m))?;
    }

    // Removed on drop, so every early return below cleans up after itself.
    let staging = stage(&target).map_err(|(path, e)| DatasetError::io(path, e))?;
    let mut fetched = Vec::with_capacity(files.len());
    for (index, file) in files.iter().enumerate() {
        let url = format!("{base}/api/access/datafile/{}", file.id);
        progress(FetchProgress::File {
            index,
            total: files.len(),
            name: &file.relative_path,
            size: file.size,
        });
        let bytes = place(&agent, &url, file, staging.path(), options, progress)
            .map_err(|m| fail(&url, m))?;
        fetched.push(FetchedFile {
            relative_path: file.relative_path.clone(),
            bytes,
            checksum: format!("{}:{}", file.checksum_kind, file.checksum),
        });
    }

    if paths.contains(&MANIFEST_FILE) {
        load_dataset(staging.path()).map_err(|e| {
            let staged = staging.path().display().to_string();
            let issues = e
                .to_string()
                .replace(&staged, &data_dir.display().to_string());
            fail(
                &list_url,
                format!("the fetched {MANIFEST_FILE} does not validate:\n{issues}\n"),
            )
        })?;
    }
    // `data/` may have changed during the download; the layout must still hold.
    for path in &paths {
        layout::check_against_tree(&target, data_dir, path).map_err(|m| fail(&list_url, m))?;
    }
    let staged = staging.keep();
    swap::swap_in(&staged, &target).map_err(|e| {
        fail(
            &list_url,
            format!("cannot move the verified files into place: {e}"),
        )
    })?;
    Ok(fetched)
}

/// A hidden directory beside `target` holding a copy of it (if it exists).
fn stage(target: &Path) -> Result<tempfile::TempDir, (PathBuf, std::io::Error)> {
    let parent = swap::parent_of(target);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "data".into());
    let staging = tempfile::Builder::new()
        .prefix(&format!(".{name}.fetch-"))
        .tempdir_in(&parent)
        .map_err(|e| (parent.clone(), e))?;
    if target.is_dir() {
        swap::copy_tree(target, staging.path()).map_err(|e| (target.to_path_buf(), e))?;
    }
    Ok(staging)
}

/// Downloads `file` into a temporary file of the staged tree and, verified, renames it to its
/// place there (replacing the staged copy of an older version, never writing into it).
fn place(
    agent: &ureq::Agent,
    url: &str,
    file: &listing::Listed,
    staged: &Path,
    options: &FetchOptions,
    progress: &mut dyn FnMut(FetchProgress<'_>),
) -> Result<u64, String> {
    let name = &file.relative_path;
    let mut incoming = tempfile::Builder::new()
        .prefix(".fetch-incoming-")
        .tempfile_in(staged)
        .map_err(|e| format!("{name}: cannot create the staged copy: {e}"))?;
    let bytes = download::download(
        agent,
        url,
        file,
        incoming.as_file_mut(),
        options.idle_timeout,
        progress,
    )?;
    let dest = staged.join(name);
    if let Some(parent) = dest.parent() {
        std::fs::create_dir_all(parent)
            .map_err(|e| format!("{name}: cannot create {}: {e}", parent.display()))?;
    }
    incoming
        .persist(&dest)
        .map_err(|e| format!("{name}: cannot place the staged copy: {}", e.error))?;
    Ok(bytes)
}

fn bare_doi(doi: &str) -> &str {
    let doi = doi.trim();
    for prefix in [
        "doi:",
        "https://doi.org/",
        "http://doi.org/",
        "https://dx.doi.org/",
    ] {
        if let Some(rest) = doi.strip_prefix(prefix) {
            return rest;
        }
    }
    doi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doi_forms() {
        assert_eq!(bare_doi("doi:10.17617/3.QYENUE"), "10.17617/3.QYENUE");
        assert_eq!(
            bare_doi("https://doi.org/10.17617/3.QYENUE"),
            "10.17617/3.QYENUE"
        );
        assert_eq!(bare_doi("10.17617/3.QYENUE"), "10.17617/3.QYENUE");
    }
}
