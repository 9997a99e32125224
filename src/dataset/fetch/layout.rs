//! Checks of the whole layout of a fetch before anything is downloaded or moved: no path is
//! listed twice, no listed file sits where another listed path needs a directory, and no path
//! collides with what `data/` holds or passes through a symlink in it.
//!
//! Why no symlink at all, not only those that point outside: a write through a symlink lands
//! wherever the link points at the moment of the write, so "inside" cannot be guaranteed by a
//! check made earlier; refusing every symlink on a listed path is the contained rule.

use std::collections::{HashMap, HashSet};
use std::path::Path;

/// Refuses the listing if two paths are the same (or the same but for letter case, which
/// collide on case-insensitive filesystems), or one is a file that another puts files in.
pub(super) fn check_listing(paths: &[&str]) -> Result<(), String> {
    let mut seen: HashMap<String, &str> = HashMap::new();
    for path in paths {
        if let Some(first) = seen.insert(path.to_lowercase(), path) {
            return Err(if first == *path {
                format!("the file list names {path:?} twice")
            } else {
                format!(
                    "the file list names {first:?} and {path:?}, which differ only in letter \
                     case and would be one file on a case-insensitive filesystem"
                )
            });
        }
    }
    let files: HashSet<&str> = paths.iter().copied().collect();
    for path in paths {
        for (i, _) in path.match_indices('/') {
            let dir = &path[..i];
            if files.contains(dir) {
                return Err(format!(
                    "the file list has a file {dir:?} and also {path:?} inside it"
                ));
            }
        }
    }
    Ok(())
}

/// Refuses `rel` if placing it in `data_dir` would replace a directory, put a file inside an
/// existing file, or pass through a symlink. `shown` is `data_dir` as the user named it.
pub(super) fn check_against_tree(data_dir: &Path, shown: &Path, rel: &str) -> Result<(), String> {
    let components: Vec<&str> = rel.split('/').collect();
    let mut here = data_dir.to_path_buf();
    let mut named = shown.to_path_buf();
    for (i, component) in components.iter().enumerate() {
        here.push(component);
        named.push(component);
        let last = i + 1 == components.len();
        let meta = match std::fs::symlink_metadata(&here) {
            Ok(meta) => meta,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(format!("{}: {e}", named.display())),
        };
        if meta.file_type().is_symlink() {
            let target = std::fs::read_link(&here)
                .map(|t| t.display().to_string())
                .unwrap_or_else(|_| "?".into());
            let escapes = match (
                std::fs::canonicalize(&here),
                std::fs::canonicalize(data_dir),
            ) {
                (Ok(resolved), Ok(root)) => !resolved.starts_with(root),
                _ => true,
            };
            let whereto = if escapes {
                format!("outside {}", shown.display())
            } else {
                "inside the data directory".to_string()
            };
            return Err(format!(
                "{rel}: {} is a symlink to {target} ({whereto}); fetch never writes through a \
                 symlink",
                named.display()
            ));
        }
        if last && meta.is_dir() {
            return Err(format!(
                "{rel}: {} is an existing directory; the listed file would collide with it",
                named.display()
            ));
        }
        if !last && !meta.is_dir() {
            return Err(format!(
                "{rel}: {} is an existing file; the file list puts a file inside it",
                named.display()
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_case_twins_and_file_directory_clashes_are_refused() {
        assert!(check_listing(&["a/x.csv", "b/x.csv", "x.csv"]).is_ok());
        assert!(
            check_listing(&["a/x.csv", "a/x.csv"])
                .unwrap_err()
                .contains("twice")
        );
        assert!(
            check_listing(&["a/X.csv", "a/x.csv"])
                .unwrap_err()
                .contains("letter case")
        );
        let err = check_listing(&["a", "a/b/c.csv"]).unwrap_err();
        assert!(err.contains("a file \"a\" and also \"a/b/c.csv\""), "{err}");
    }

    #[test]
    fn existing_directories_files_and_symlinks_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let data = dir.path().join("data");
        std::fs::create_dir_all(data.join("species")).unwrap();
        std::fs::write(data.join("notes.txt"), "n").unwrap();
        std::fs::create_dir_all(dir.path().join("outside")).unwrap();
        std::os::unix::fs::symlink(dir.path().join("outside"), data.join("evil")).unwrap();
        std::os::unix::fs::symlink("species", data.join("alias")).unwrap();
        let shown = Path::new("data");
        assert!(check_against_tree(&data, shown, "species/new.csv").is_ok());
        assert!(check_against_tree(&data, shown, "notes.txt").is_ok());
        assert!(check_against_tree(&data, shown, "fresh/deep/x.csv").is_ok());
        let err = check_against_tree(&data, shown, "species").unwrap_err();
        assert!(
            err.contains("data/species is an existing directory"),
            "{err}"
        );
        let err = check_against_tree(&data, shown, "notes.txt/x").unwrap_err();
        assert!(err.contains("data/notes.txt is an existing file"), "{err}");
        let err = check_against_tree(&data, shown, "evil/x.csv").unwrap_err();
        assert!(
            err.contains("data/evil is a symlink") && err.contains("outside data"),
            "{err}"
        );
        let err = check_against_tree(&data, shown, "alias/x.csv").unwrap_err();
        assert!(err.contains("inside the data directory"), "{err}");
    }
}
