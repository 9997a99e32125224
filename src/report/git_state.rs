//! The project's git commit and dirty flag, remembered against the stat of everything
//! `git status` looks at, so that a run whose repository has not changed asks no `git`.
//!
//! Every run needs the stamp (it is part of the products key), and `git status` is a process
//! of its own: ~6 ms of a core here, on a two-core machine where the forced Kirchhoff sweep's
//! two compute threads wanted both (issue 16). What `git status --untracked-files=no` answers
//! depends only on HEAD (and the ref it names), the index, the repository's and the user's
//! config and the tracked files; git itself trusts a file unchanged while its `lstat` is (its
//! index's stat data). So the answer is kept with the stat of each of those (size, mtime, ctime, inode, or
//! absence) taken *before* git was asked, and served again only while every one is the same
//! and none had been modified within a second of that snapshot (git's "racily clean" rule:
//! two edits in one timestamp tick would otherwise look alike). A changed index re-lists the
//! tracked files, so a newly added file is watched from then on. A repository with a
//! submodule (whose changes no stat of ours sees) or a tracked name that is not UTF-8 is
//! never remembered: git is asked every time, as before.
//!
//! Reference: git's index stat data and racy-git handling, Documentation/technical/racy-git.txt
//! in the git sources; `tests` check every kind of change against a real repository.

use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};

/// Runs `git -C <dir> <args>`; its stdout when git succeeded.
pub type GitRunner<'a> = &'a dyn Fn(&Path, &[&str]) -> Option<Vec<u8>>;

/// The [`GitRunner`] of a run: `git -C dir args` on the `PATH`.
pub fn run_git(dir: &Path, args: &[&str]) -> Option<Vec<u8>> {
    std::process::Command::new("git")
        .arg("-C")
        .arg(dir)
        .args(args)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| o.stdout)
}

/// The checked-out commit (full hex) and whether tracked files differ from it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct GitState {
    pub commit: String,
    pub dirty: bool,
}

/// Within this of the snapshot, a modification proves nothing (git's racy window is the
/// index file's own timestamp; a second covers file systems with coarse clocks).
pub const RACY_NS: u128 = 1_000_000_000;

/// One watched file's `lstat`, or its absence (a ref may be packed, a file deleted).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
struct Stat {
    size: u64,
    mtime_ns: u128,
    ctime_ns: u128,
    inode: u64,
}

/// What is kept in the memo file.
#[derive(Debug, Serialize, Deserialize)]
struct Memo {
    /// The folder git was asked about, as given.
    root: String,
    state: GitState,
    /// When the snapshot below began.
    taken_ns: u128,
    /// Repository files (absolute) and tracked files (absolute), each with its stat.
    watched: Vec<(PathBuf, Option<Stat>)>,
}

fn now_ns() -> u128 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0)
}

#[cfg(unix)]
fn stat(path: &Path) -> Option<Stat> {
    use std::os::unix::fs::MetadataExt;
    let m = std::fs::symlink_metadata(path).ok()?;
    let ns = |s: i64, n: i64| (s.max(0) as u128) * 1_000_000_000 + n.max(0) as u128;
    Some(Stat {
        size: m.len(),
        mtime_ns: ns(m.mtime(), m.mtime_nsec()),
        ctime_ns: ns(m.ctime(), m.ctime_nsec()),
        inode: m.ino(),
    })
}

#[cfg(not(unix))]
fn stat(path: &Path) -> Option<Stat> {
    let m = std::fs::symlink_metadata(path).ok()?;
    let mtime_ns = m
        .modified()
        .ok()?
        .duration_since(UNIX_EPOCH)
        .ok()?
        .as_nanos();
    Some(Stat {
        size: m.len(),
        mtime_ns,
        ctime_ns: mtime_ns,
        inode: 0,
    })
}

/// The state of the repository holding `root`: from `memo_path` when nothing git looks at has
/// changed since it was written, else from git (and remembered). `None` without git or outside
/// a repository. With `GIT_DIR`, `GIT_WORK_TREE` or `GIT_INDEX_FILE` set, git decides alone.
pub fn git_state(root: &Path, memo_path: &Path, racy_ns: u128, git: GitRunner) -> Option<GitState> {
    let redirected = ["GIT_DIR", "GIT_WORK_TREE", "GIT_INDEX_FILE"]
        .iter()
        .any(|v| std::env::var_os(v).is_some());
    if redirected {
        return status(root, git);
    }
    let key = root.display().to_string();
    if let Some(state) = remembered(memo_path, &key, racy_ns) {
        return Some(state);
    }
    let (state, memo) = ask(root, &key, git)?;
    if let Some(memo) = memo {
        save(memo_path, &memo);
    }
    Some(state)
}

/// The memo's state if it is for `key` and every watched file is as recorded and was not
/// modified within `racy_ns` of the snapshot.
fn remembered(memo_path: &Path, key: &str, racy_ns: u128) -> Option<GitState> {
    let bytes = std::fs::read(memo_path).ok()?;
    let memo: Memo = serde_json::from_slice(&bytes).ok()?;
    if memo.root != key {
        return None;
    }
    let settled = |s: &Stat| s.mtime_ns.max(s.ctime_ns) + racy_ns < memo.taken_ns;
    let same = memo
        .watched
        .iter()
        .all(|(path, was)| was.as_ref().is_none_or(settled) && stat(path) == *was);
    same.then_some(memo.state)
}

/// Ask git, and snapshot what its answer depends on first. If the index changed while this
/// ran (`git status` itself rewrites it when it refreshes racily clean entries), the
/// listing of tracked files may be stale: ask once more, and remember nothing if it changed
/// again.
fn ask(root: &Path, key: &str, git: GitRunner) -> Option<(GitState, Option<Memo>)> {
    let dirs = git(
        root,
        &[
            "rev-parse",
            "--absolute-git-dir",
            "--git-common-dir",
            "--show-toplevel",
        ],
    )?;
    let dirs = String::from_utf8(dirs).ok()?;
    let mut lines = dirs.lines();
    let (git_dir, common, top) = (lines.next()?, lines.next()?, lines.next()?);
    let git_dir = PathBuf::from(git_dir);
    // relative to the folder git ran in
    let common = root.join(common);
    let top = PathBuf::from(top);
    let mut state = None;
    for _ in 0..2 {
        let index_before = stat(&git_dir.join("index"));
        let taken_ns = now_ns();
        let mut watched: Vec<PathBuf> = ["HEAD", "index", "config"]
            .iter()
            .map(|f| git_dir.join(f))
            .collect();
        watched.push(common.join("packed-refs"));
        watched.push(common.join("config"));
        if let Ok(head) = std::fs::read_to_string(git_dir.join("HEAD"))
            && let Some(r) = head.trim().strip_prefix("ref: ")
        {
            watched.push(common.join(r));
        }
        watched.extend(user_config_files());
        let listed = git(&top, &["ls-files", "-z", "--stage"])?;
        let tracked = tracked_files(&listed);
        let rememberable = tracked.is_some();
        watched.extend(tracked.into_iter().flatten().map(|f| top.join(f)));
        let watched: Vec<(PathBuf, Option<Stat>)> =
            watched.into_iter().map(|p| (p.clone(), stat(&p))).collect();
        let now = status(root, git)?;
        if !rememberable {
            return Some((now, None));
        }
        if stat(&git_dir.join("index")) == index_before {
            let memo = Memo {
                root: key.to_string(),
                state: now.clone(),
                taken_ns,
                watched,
            };
            return Some((now, Some(memo)));
        }
        state = Some(now);
    }
    state.map(|s| (s, None))
}

/// The tracked files of `git ls-files -z --stage` output, or `None` if the memo cannot stand
/// for `git status` here: a submodule (its changes are inside another repository, which no
/// stat of ours sees) or a name that is not UTF-8 (kept as text in the memo).
fn tracked_files(listed: &[u8]) -> Option<Vec<String>> {
    listed
        .split(|&b| b == 0)
        .filter(|r| !r.is_empty())
        .map(|record| {
            // "<mode> <object> <stage>\t<path>"
            let record = std::str::from_utf8(record).ok()?;
            let (meta, path) = record.split_once('\t')?;
            (!meta.starts_with("160000")).then(|| path.to_string())
        })
        .collect()
}

/// The user's and the system's git config, which also decide what `git status` reports
/// (`core.autocrlf`, filters): watched like the repository's own.
fn user_config_files() -> Vec<PathBuf> {
    let mut files = vec![PathBuf::from("/etc/gitconfig")];
    if let Some(home) = std::env::var_os("HOME") {
        files.push(Path::new(&home).join(".gitconfig"));
        files.push(Path::new(&home).join(".config").join("git").join("config"));
    }
    if let Some(xdg) = std::env::var_os("XDG_CONFIG_HOME") {
        files.push(Path::new(&xdg).join("git").join("config"));
    }
    files
}

/// One `git status`: porcelain v2 names the commit in its `# branch.oid` header, and every
/// other line is a changed tracked file.
fn status(root: &Path, git: GitRunner) -> Option<GitState> {
    let out = git(
        root,
        &[
            "status",
            "--porcelain=v2",
            "--branch",
            "--untracked-files=no",
        ],
    )?;
    let out = String::from_utf8_lossy(&out);
    let commit = out
        .lines()
        .find_map(|l| l.strip_prefix("# branch.oid "))
        .filter(|oid| oid.len() >= 12 && oid.bytes().all(|b| b.is_ascii_hexdigit()))?;
    Some(GitState {
        commit: commit.to_string(),
        dirty: out.lines().any(|l| !l.starts_with('#')),
    })
}

/// Write the memo by temp file and rename, without fsync: it only saves work, and a torn or
/// lost one is asked of git again.
fn save(memo_path: &Path, memo: &Memo) {
    let Some(dir) = memo_path.parent() else {
        return;
    };
    let Ok(bytes) = serde_json::to_vec(memo) else {
        return;
    };
    let _ = std::fs::create_dir_all(dir).and_then(|()| {
        let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
        std::io::Write::write_all(&mut tmp, &bytes)?;
        tmp.persist(memo_path).map_err(|e| e.error)?;
        Ok(())
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;
    use std::process::Command;

    use super::run_git as real_git;

    /// A repository with one commit of `a.txt` (its mtime long past, so that git's index is
    /// not racy and `git status` leaves it as it is), or `None` where git is missing (it is part of
    /// the CI image).
    fn repository() -> Option<tempfile::TempDir> {
        Command::new("git").arg("--version").output().ok()?;
        let dir = tempfile::tempdir().unwrap();
        let run = |args: &[&str]| real_git(dir.path(), args).expect("git");
        run(&["init", "-q"]);
        edit(&dir.path().join("a.txt"), "1");
        run(&["add", "a.txt"]);
        commit(dir.path());
        Some(dir)
    }

    /// Write `text` to `path` with a modification time no earlier write had: two real edits
    /// a second or more apart differ in it; the tests must not depend on the clock's tick.
    fn edit(path: &Path, text: &str) {
        use std::sync::atomic::{AtomicU64, Ordering};
        static SECONDS: AtomicU64 = AtomicU64::new(1_000_000);
        std::fs::write(path, text).unwrap();
        let at =
            UNIX_EPOCH + std::time::Duration::from_secs(SECONDS.fetch_add(1, Ordering::Relaxed));
        std::fs::File::options()
            .write(true)
            .open(path)
            .unwrap()
            .set_modified(at)
            .unwrap();
    }

    fn commit(dir: &Path) {
        let args = [
            "-c",
            "user.name=t",
            "-c",
            "user.email=t@t",
            "commit",
            "-qam",
            "c",
        ];
        real_git(dir, &args).expect("commit");
    }

    /// The state through the memo (no racy window, so that files just written count as
    /// settled) and how many times git was run for it.
    fn through_memo(dir: &Path) -> (Option<GitState>, usize) {
        let calls = Cell::new(0);
        let git = |d: &Path, a: &[&str]| {
            calls.set(calls.get() + 1);
            real_git(d, a)
        };
        let memo = dir.join(".buckle").join("git-state.json");
        (git_state(dir, &memo, 0, &git), calls.get())
    }

    fn truth(dir: &Path) -> Option<GitState> {
        status(dir, &real_git)
    }

    #[test]
    fn an_unchanged_repository_asks_no_git_and_every_change_is_seen() {
        let Some(repo) = repository() else { return };
        let dir = repo.path();
        let first = through_memo(dir);
        assert!(first.1 >= 3, "rev-parse, ls-files and status on a miss");
        assert_eq!(first.0, truth(dir));
        assert!(!first.0.as_ref().unwrap().dirty);
        assert_eq!(through_memo(dir), (truth(dir), 0), "served from the memo");

        // an edit of a tracked file, the same size
        edit(&dir.join("a.txt"), "2");
        let edited = through_memo(dir);
        assert!(edited.1 > 0 && edited.0.as_ref().unwrap().dirty);
        assert_eq!(edited.0, truth(dir));
        assert_eq!(through_memo(dir), (truth(dir), 0));

        // committed: HEAD's ref and the index change, the commit is new and clean
        commit(dir);
        let committed = through_memo(dir);
        assert_eq!(committed.0, truth(dir));
        assert!(!committed.0.as_ref().unwrap().dirty);
        assert_ne!(committed.0.unwrap().commit, first.0.unwrap().commit);

        // a new file staged: the index changes, and the new file is watched from then on
        edit(&dir.join("b.txt"), "x");
        real_git(dir, &["add", "b.txt"]).unwrap();
        let staged = through_memo(dir);
        assert!(staged.0.as_ref().unwrap().dirty && staged.0 == truth(dir));
        commit(dir);
        assert!(!through_memo(dir).0.unwrap().dirty);
        edit(&dir.join("b.txt"), "y");
        assert!(
            through_memo(dir).0.unwrap().dirty,
            "the added file is watched"
        );

        // deleted
        commit(dir);
        std::fs::remove_file(dir.join("a.txt")).unwrap();
        let deleted = through_memo(dir);
        assert!(deleted.1 > 0 && deleted.0.unwrap().dirty);
    }

    #[test]
    fn a_file_modified_within_the_racy_window_is_not_trusted() {
        let Some(repo) = repository() else { return };
        let dir = repo.path();
        let memo = dir.join(".buckle").join("git-state.json");
        let calls = Cell::new(0);
        let git = |d: &Path, a: &[&str]| {
            calls.set(calls.get() + 1);
            real_git(d, a)
        };
        git_state(dir, &memo, RACY_NS, &git);
        let after_first = calls.get();
        // a.txt was written well within a second of the snapshot
        git_state(dir, &memo, RACY_NS, &git);
        assert!(calls.get() > after_first, "asked git again");
    }

    #[test]
    fn a_submodule_or_a_name_not_utf8_is_never_remembered() {
        let Some(repo) = repository() else { return };
        let dir = repo.path();
        let head = real_git(dir, &["rev-parse", "HEAD"]).unwrap();
        let head = String::from_utf8(head).unwrap();
        // a gitlink entry, as `git submodule add` leaves one
        let link = format!("160000,{},sub", head.trim());
        real_git(dir, &["update-index", "--add", "--cacheinfo", &link]).unwrap();
        through_memo(dir);
        assert!(through_memo(dir).1 > 0, "asked git again");

        #[cfg(unix)]
        {
            use std::os::unix::ffi::OsStrExt;
            let Some(repo) = repository() else { return };
            let dir = repo.path();
            let name = std::ffi::OsStr::from_bytes(b"n\xff.txt");
            edit(&dir.join(name), "1");
            let added = Command::new("git")
                .arg("-C")
                .arg(dir)
                .arg("add")
                .arg(name)
                .status()
                .unwrap();
            assert!(added.success());
            commit(dir);
            through_memo(dir);
            assert!(through_memo(dir).1 > 0, "asked git again");
        }
    }

    #[test]
    fn tracked_files_are_read_from_the_stage_listing() {
        let listed = b"100644 0123 0\ta b.txt\x00100755 4567 0\tdir/x\x00";
        assert_eq!(
            tracked_files(listed),
            Some(vec!["a b.txt".to_string(), "dir/x".to_string()])
        );
        assert_eq!(tracked_files(b"160000 89ab 0\tsub\0"), None);
        assert_eq!(tracked_files(b""), Some(vec![]));
    }

    #[test]
    fn outside_a_repository_there_is_no_state() {
        let dir = tempfile::tempdir().unwrap();
        let memo = dir.path().join("m.json");
        assert_eq!(git_state(dir.path(), &memo, 0, &real_git), None);
        assert!(!memo.exists());
    }

    #[test]
    fn a_memo_for_another_folder_is_not_used() {
        let Some(repo) = repository() else { return };
        let dir = repo.path();
        let memo = dir.join("m.json");
        let state = git_state(dir, &memo, 0, &real_git).unwrap();
        let sub = dir.join("sub");
        std::fs::create_dir(&sub).unwrap();
        let calls = Cell::new(0);
        let git = |d: &Path, a: &[&str]| {
            calls.set(calls.get() + 1);
            real_git(d, a)
        };
        assert_eq!(git_state(&sub, &memo, 0, &git), Some(state));
        assert!(calls.get() > 0);
    }
}
