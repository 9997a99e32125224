//! The dataset layer through the paper's binary: an intended data edit is refused by `plan`
//! and `run` alike (checksum mismatch naming the file) until `buckle data pin` re-pins it;
//! a UTF-8 byte-order mark is accepted; a YAML alias bomb in the manifest is refused with its
//! location.

mod common;

use std::path::Path;

use common::{buckle_bin, copy_dir, paper_project, run, stderr, stdout};

const EDITED: &str = "oscillatoria_lutea/buckling.csv";

/// Changes the velocity of the first collision by 0.001 µm/s: still valid data, another hash.
fn edit_one_value(data: &Path) {
    let path = data.join(EDITED);
    let text = std::fs::read_to_string(&path).expect("read");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut fields: Vec<String> = lines[1].split(',').map(str::to_string).collect();
    let velocity: f64 = fields[3].parse().expect("velocity");
    fields[3] = format!("{:.3}", velocity + 0.001);
    lines[1] = fields.join(",");
    std::fs::write(&path, lines.join("\n") + "\n").expect("write");
}

#[test]
fn an_edit_is_refused_by_plan_and_run_until_pinned() {
    let p = paper_project();
    let data = p.path().join("data");
    let manifest_before = std::fs::read_to_string(data.join("manifest.yaml")).expect("manifest");
    edit_one_value(&data);

    for args in [&["plan"][..], &["run", "calibration"][..]] {
        let o = run(&buckle_bin(), p.path(), args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&format!("data/{EDITED}: checksum mismatch")),
            "{args:?}: {err}"
        );
    }

    let o = run(&buckle_bin(), p.path(), &["data", "pin"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(
        out.starts_with(&format!("changed  {EDITED}  sha256:")),
        "{out}"
    );
    assert_eq!(
        out.lines().count(),
        1,
        "only the edited file changes: {out}"
    );
    // Only that checksum line of the manifest changed; its comment and layout stayed.
    let manifest_after = std::fs::read_to_string(data.join("manifest.yaml")).expect("manifest");
    let differing: Vec<(&str, &str)> = manifest_before
        .lines()
        .zip(manifest_after.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(
        manifest_before.lines().count(),
        manifest_after.lines().count()
    );
    assert_eq!(differing.len(), 1, "{differing:?}");
    assert!(differing[0].1.starts_with(&format!("  {EDITED}: sha256:")));

    let o = run(&buckle_bin(), p.path(), &["run", "calibration"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&buckle_bin(), p.path(), &["data", "pin"]);
    assert!(
        o.status.success() && stdout(&o).is_empty(),
        "{}",
        stdout(&o)
    );
    assert!(stderr(&o).contains("nothing changed"), "{}", stderr(&o));
}

#[test]
fn pin_refuses_a_manifest_that_does_not_parse() {
    let p = paper_project();
    let manifest = p.path().join("data/manifest.yaml");
    let text = std::fs::read_to_string(&manifest).expect("manifest") + "colour: blue\n";
    std::fs::write(&manifest, &text).expect("write");
    let o = run(&buckle_bin(), p.path(), &["data", "pin"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("unknown field `colour`"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&manifest).expect("manifest"), text);
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let dir = tempfile::tempdir().expect("tempdir");
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    copy_dir(&repo.join("tests/data/valid_minimal"), dir.path());
    let plain = buckle::dataset::load_dataset(dir.path()).expect("valid");
    for rel in ["alpha/buckling.csv", "calibration.csv"] {
        let path = dir.path().join(rel);
        let mut bytes = b"\xEF\xBB\xBF".to_vec();
        bytes.extend(std::fs::read(&path).expect("read"));
        std::fs::write(&path, bytes).expect("write");
    }
    let with_bom = buckle::dataset::load_dataset(dir.path()).expect("a BOM is accepted");
    assert_eq!(with_bom, plain);
}

/// Nine levels of nine aliases (9⁹ `lol`s if expanded) under `key`.
fn alias_bomb(key: &str) -> String {
    let mut bomb = format!("{key}:\n  - &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n");
    for (name, inner) in ["b", "c", "d", "e", "f", "g", "h", "i"]
        .iter()
        .zip(["a", "b", "c", "d", "e", "f", "g", "h"])
    {
        let refs = vec![format!("*{inner}"); 9].join(", ");
        bomb.push_str(&format!("  - &{name} [{refs}]\n"));
    }
    bomb
}

/// The manifest is parsed into its typed form, which refuses the bomb before expanding it:
/// under an unknown key, or where a species entry belongs; `plan` and `run` say where.
#[test]
fn an_alias_bomb_in_the_manifest_is_refused_with_its_location() {
    let p = paper_project();
    let manifest = p.path().join("data/manifest.yaml");
    let original = std::fs::read_to_string(&manifest).expect("manifest");
    let cases = [
        (
            alias_bomb("defs") + &original,
            ["data/manifest.yaml:1: ", "unknown field `defs`"],
        ),
        (
            "dataset: x\nsource: {kind: synthetic}\n".to_string() + &alias_bomb("species"),
            ["data/manifest.yaml:4", "species[0]: invalid type: sequence"],
        ),
    ];
    for (text, expect) in cases {
        std::fs::write(&manifest, text).expect("write");
        for args in [&["plan"][..], &["run", "calibration"][..]] {
            let o = run(&buckle_bin(), p.path(), args);
            assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
            for e in expect {
                assert!(stderr(&o).contains(e), "{args:?}: {}", stderr(&o));
            }
        }
    }
}
