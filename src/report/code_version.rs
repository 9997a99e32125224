//! "Code version" in the report header: the crate version and the git commit of the project
//! folder, marked `+dirty` when tracked files differ from that commit.

use std::path::Path;

/// `buckle 0.1.0 (git 0123456789ab+dirty)`; without git or outside a repository, the crate
/// version alone (the source fingerprint beside it still names the code exactly).
pub fn describe(project_root: Option<&Path>) -> String {
    let version = env!("CARGO_PKG_VERSION");
    match project_root.and_then(git_state) {
        Some((commit, dirty)) => {
            format!(
                "buckle {version} (git {commit}{})",
                if dirty { "+dirty" } else { "" }
            )
        }
        None => format!("buckle {version}"),
    }
}

/// The checked-out commit (12 hex digits) and whether tracked files differ from it, remembered
/// in `<root>/.buckle/git-state.json` while nothing git looks at changes (`git_state`).
fn git_state(root: &Path) -> Option<(String, bool)> {
    let root = if root.as_os_str().is_empty() {
        Path::new(".")
    } else {
        root
    };
    let memo = root.join(".buckle").join("git-state.json");
    let state = super::git_state::git_state(
        root,
        &memo,
        super::git_state::RACY_NS,
        &super::git_state::run_git,
    )?;
    Some((state.commit[..12].to_string(), state.dirty))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::process::Command;

    #[test]
    fn a_clean_and_an_edited_repository() {
        let dir = tempfile::tempdir().unwrap();
        let run = |args: &[&str]| {
            Command::new("git")
                .arg("-C")
                .arg(dir.path())
                .args(args)
                .output()
                .unwrap()
        };
        if Command::new("git").arg("--version").output().is_err() {
            // git is part of the CI image; without it there is nothing to describe
            assert_eq!(
                describe(Some(dir.path())),
                format!("buckle {}", env!("CARGO_PKG_VERSION"))
            );
            return;
        }
        run(&["init", "-q"]);
        std::fs::write(dir.path().join("a.txt"), "1").unwrap();
        run(&["add", "a.txt"]);
        run(&[
            "-c",
            "user.name=t",
            "-c",
            "user.email=t@t",
            "commit",
            "-qm",
            "a",
        ]);
        let clean = describe(Some(dir.path()));
        let head = run(&["rev-parse", "--short=12", "HEAD"]);
        let head = String::from_utf8_lossy(&head.stdout).trim().to_string();
        assert!(
            clean.contains(&format!("(git {head})")) && !clean.contains("+dirty"),
            "{clean} vs {head}"
        );
        std::fs::write(dir.path().join("a.txt"), "2").unwrap();
        assert!(describe(Some(dir.path())).ends_with("+dirty)"));
        assert_eq!(
            describe(Some(&dir.path().join("nowhere"))),
            format!("buckle {}", env!("CARGO_PKG_VERSION"))
        );
    }
}
