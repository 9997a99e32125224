//! Hardening (issue 18): parameters a run could never finish and step ids that could be paths
//! are refused up front, exit 2, naming the value's range or the workflow's line and column.

mod common;

use common::{buckle_bin, paper_project as project, run, stderr};

#[test]
fn a_replicate_count_beyond_its_range_is_refused() {
    let p = project();
    for v in ["1000000000000", "18446744073709551615", "0"] {
        let set = format!("logistic.bootstrap={v}");
        let o = run(&buckle_bin(), p.path(), &["plan", "--set", &set]);
        assert_eq!(o.status.code(), Some(2), "{v}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("out of range 1..=100000"),
            "{v}: {}",
            stderr(&o)
        );
    }
    let o = run(
        &buckle_bin(),
        p.path(),
        &["plan", "--set", "logistic.bootstrap=100"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn step_ids_that_could_be_paths_are_refused_with_their_place() {
    let p = project();
    let path = p.path().join("workflow.yaml");
    let text = std::fs::read_to_string(&path).expect("workflow");
    assert!(text.contains("  - id: calibration\n"));
    for bad in ["../x", "a/b", "9lives"] {
        std::fs::write(
            &path,
            text.replace("  - id: calibration\n", &format!("  - id: '{bad}'\n")),
        )
        .expect("write");
        let o = run(&buckle_bin(), p.path(), &["plan"]);
        assert_eq!(o.status.code(), Some(2), "{bad}: {}", stderr(&o));
        let err = stderr(&o);
        assert!(err.contains("is not allowed"), "{bad}: {err}");
        let line = text
            .lines()
            .position(|l| l == "  - id: calibration")
            .expect("line")
            + 1;
        assert!(
            err.contains(&format!("workflow.yaml:{line}:")),
            "{bad}: {err}"
        );
    }
}
