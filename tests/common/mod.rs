//! Helpers shared by the integration tests that drive a `buckle` binary.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The binary with test-only step kinds (examples/test_kinds.rs), built by `cargo test`.
pub fn test_kinds_bin() -> PathBuf {
    let exe = std::env::current_exe().expect("test exe");
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("target/<profile>");
    let bin = profile_dir.join("examples").join("test_kinds");
    assert!(
        bin.exists(),
        "{} missing: cargo test builds examples",
        bin.display()
    );
    bin
}

/// The paper's binary.
pub fn buckle_bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_buckle"))
}

/// A project folder with `workflow` and a two-species data folder.
pub fn project(workflow: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::write(dir.path().join("workflow.yaml"), workflow).expect("write workflow");
    let data = dir.path().join("data");
    std::fs::create_dir_all(&data).expect("mkdir");
    std::fs::write(
        data.join("manifest.yaml"),
        "species:\n  - {id: s1, name: First}\n  - {id: s2, name: Second}\n",
    )
    .expect("manifest");
    for (sp, v) in [("s1", "10"), ("s2", "20")] {
        std::fs::create_dir_all(data.join(sp)).expect("mkdir");
        std::fs::write(data.join(sp).join("x.txt"), v).expect("write");
    }
    dir
}

/// Run `bin` in `dir` with `args`.
pub fn run(bin: &Path, dir: &Path, args: &[&str]) -> Output {
    Command::new(bin)
        .args(args)
        .current_dir(dir)
        .output()
        .expect("spawn buckle")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Copy a folder tree.
pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("read_dir").flatten() {
        let dest = to.join(e.file_name());
        if e.path().is_dir() {
            copy_dir(&e.path(), &dest);
        } else {
            std::fs::copy(e.path(), &dest).expect("copy");
        }
    }
}

/// A copy of the real project (workflow.yaml, data/, reports/reference/) in a temp dir.
pub fn paper_project() -> tempfile::TempDir {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::copy(repo.join("workflow.yaml"), dir.path().join("workflow.yaml")).expect("workflow");
    copy_dir(&repo.join("data"), &dir.path().join("data"));
    if repo.join("reports/reference").exists() {
        copy_dir(
            &repo.join("reports/reference"),
            &dir.path().join("reports/reference"),
        );
    }
    dir
}
