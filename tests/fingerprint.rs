//! Issue "Trust", code-aware keys: the fingerprints the build script compiles into every cache
//! key follow code, not text. Checked on a copy of `src/`, with the build script's own analysis
//! (`build/fingerprint.rs`): a new item in `stats/logistic.rs` changes the closure of the
//! logistic step and not that of `critical_gamma`; a comment, a doc comment or a `rustfmt`
//! with another line width changes nothing.

#[path = "../build/fingerprint.rs"]
#[allow(dead_code)]
mod fingerprint;

use std::collections::BTreeMap;
use std::path::Path;

use fingerprint::SourceTree;

fn copy_dir(from: &Path, to: &Path) {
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

/// A copy of the crate's sources to edit.
fn source_copy() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("tempdir");
    copy_dir(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &dir.path().join("src"),
    );
    dir
}

fn analyse(dir: &Path) -> SourceTree {
    fingerprint::analyse(dir).expect("analyses")
}

/// File → fingerprint over the closure of `module`, as a step kind's key sees it.
fn closure(tree: &SourceTree, module: &str) -> BTreeMap<String, String> {
    tree.closure(module)
        .into_iter()
        .map(|m| {
            let info = &tree.modules[&m];
            (info.file.clone(), info.fingerprint.clone())
        })
        .collect()
}

fn append(dir: &Path, file: &str, text: &str) {
    let path = dir.join(file);
    let mut s = std::fs::read_to_string(&path).expect("read");
    s.push_str(text);
    std::fs::write(path, s).expect("write");
}

/// The modules of the two step kinds in the acceptance: the logistic fit and Γc.
const LOGISTIC: &str = "steps::buckling";
const CRITICAL: &str = "steps::theory";

#[test]
fn a_new_item_in_logistic_touches_the_logistic_step_only() {
    let before = analyse(source_copy().path());
    let copy = source_copy();
    append(
        copy.path(),
        "src/stats/logistic.rs",
        "\npub const PROBE: f64 = 1.0;\n",
    );
    let after = analyse(copy.path());
    let (lb, la) = (closure(&before, LOGISTIC), closure(&after, LOGISTIC));
    let changed: Vec<&String> = la.keys().filter(|f| lb.get(*f) != la.get(*f)).collect();
    assert_eq!(changed, vec!["src/stats/logistic.rs"], "named by file");
    assert_eq!(
        closure(&before, CRITICAL),
        closure(&after, CRITICAL),
        "critical_gamma does not use stats::logistic"
    );
}

#[test]
fn comments_and_doc_comments_change_no_fingerprint() {
    let before = analyse(source_copy().path());
    let copy = source_copy();
    append(
        copy.path(),
        "src/theory/critical.rs",
        "\n// a remark\n/* and another */\n",
    );
    let path = copy.path().join("src/theory/critical.rs");
    let text = std::fs::read_to_string(&path).expect("read");
    std::fs::write(&path, text.replacen("//!", "//! Reworded.\n//!", 1)).expect("write");
    let after = analyse(copy.path());
    for (m, info) in &before.modules {
        assert_eq!(info.fingerprint, after.modules[m].fingerprint, "{m}");
    }
}

#[test]
fn rustfmt_at_other_widths_changes_no_fingerprint() {
    for width in [60, 200] {
        rustfmt_at(width);
    }
}

fn rustfmt_at(width: usize) {
    let before = analyse(source_copy().path());
    let copy = source_copy();
    // Narrow lines make rustfmt wrap calls, add and drop trailing commas, turn long match
    // arms into blocks and reorder nothing it would not reorder anyway.
    let files: Vec<String> = before
        .modules
        .values()
        .map(|m| copy.path().join(&m.file).display().to_string())
        .collect();
    let status = std::process::Command::new("rustfmt")
        .args([
            "--edition",
            "2024",
            "--config",
            &format!("max_width={width}"),
        ])
        .args(&files)
        .status()
        .expect("rustfmt is part of the toolchain (CI runs cargo fmt)");
    assert!(status.success(), "rustfmt failed");
    let after = analyse(copy.path());
    let mut differ = Vec::new();
    for (m, info) in &before.modules {
        if info.fingerprint != after.modules[m].fingerprint {
            differ.push(m.clone());
        }
    }
    // rustfmt must really have rewritten something, or this passes vacuously
    let rewritten = before.modules.values().any(|m| {
        std::fs::read(copy.path().join(&m.file)).ok()
            != std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join(&m.file)).ok()
    });
    assert!(rewritten, "rustfmt at width {width} changed no file");
    if let Some(m) = differ.first() {
        // show where the canonical texts part, to see which rewrite was not normalised
        let file = &before.modules[m].file;
        let a = fingerprint::canonical_text(
            &std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap(),
        )
        .unwrap();
        let b =
            fingerprint::canonical_text(&std::fs::read_to_string(copy.path().join(file)).unwrap())
                .unwrap();
        let at = a.chars().zip(b.chars()).take_while(|(x, y)| x == y).count();
        let ctx = |s: &str| {
            s.chars()
                .skip(at.saturating_sub(80))
                .take(200)
                .collect::<String>()
        };
        panic!(
            "fingerprints changed by formatting at width {width}: {differ:?}\nfirst: {file}\nbefore: …{}\nafter:  …{}",
            ctx(&a),
            ctx(&b)
        );
    }
}

#[test]
fn a_code_change_changes_the_fingerprint() {
    let before = analyse(source_copy().path());
    let copy = source_copy();
    let path = copy.path().join("src/theory/critical.rs");
    let text = std::fs::read_to_string(&path).expect("read");
    let edited = text.replacen("1.0e-15", "1.0e-14", 1);
    assert!(edited != text, "the probe edit must apply");
    std::fs::write(&path, edited).expect("write");
    let after = analyse(copy.path());
    assert_ne!(
        before.modules["theory::critical"].fingerprint,
        after.modules["theory::critical"].fingerprint
    );
    assert_ne!(closure(&before, CRITICAL), closure(&after, CRITICAL));
}
