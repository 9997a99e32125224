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
