//! Hardening (issue 18): parameters a run could never finish and step ids that could be paths
//! are refused up front, exit 2, naming the value's range or the workflow's line and column.

mod common;

use buckle::workflow::Spec;
use common::{buckle_bin, paper_project as project, run, stderr};
use serde_json::{Value, json};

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

/// Every numeric leaf of a canonical params value, as (path of keys and indices, value), and
/// the path of every list.
fn walk(
    v: &Value,
    path: &mut Vec<String>,
    out: &mut Vec<(Vec<String>, Value)>,
    lists: &mut Vec<Vec<String>>,
) {
    match v {
        Value::Number(_) => out.push((path.clone(), v.clone())),
        Value::Object(m) => {
            for (k, x) in m {
                path.push(k.clone());
                walk(x, path, out, lists);
                path.pop();
            }
        }
        Value::Array(a) => {
            lists.push(path.clone());
            for (i, x) in a.iter().enumerate() {
                path.push(i.to_string());
                walk(x, path, out, lists);
                path.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a Value, path: &[String]) -> &'a Value {
    path.iter().fold(v, |v, k| match v {
        Value::Object(m) => &m[k],
        Value::Array(a) => &a[k.parse::<usize>().expect("index")],
        _ => v,
    })
}

fn replaced(v: &Value, path: &[String], with: Value) -> Value {
    let mut out = v.clone();
    let mut at = &mut out;
    for k in path {
        at = match at {
            Value::Object(m) => m.get_mut(k).expect("key"),
            Value::Array(a) => &mut a[k.parse::<usize>().expect("index")],
            _ => unreachable!("a path through scalars"),
        };
    }
    *at = with;
    out
}

/// Values no parameter may take: far beyond any run this machine finishes, or negative.
fn extremes(v: &Value) -> Vec<Value> {
    if v.is_u64() || v.is_i64() {
        vec![json!(u64::MAX), json!(1_000_000_000_000u64), json!(-1)]
    } else {
        vec![json!(1e308), json!(-1e308), json!(1e12), json!(-1.0)]
    }
}

/// Issue 18: every numeric parameter of every kind the paper's workflow uses — the ones it sets
/// and the defaults behind them (the canonical params list them all) — has a documented range
/// that refuses values a run could not finish (or would allocate without limit for), and every
/// list of numbers a length limit. This sweeps the extremes through the kinds' own checks, the
/// ones `--set` and workflow.yaml go through; the message names the parameter.
#[test]
fn every_numeric_parameter_of_every_kind_is_bounded() {
    let registry = buckle::paper::registry();
    let repo = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(repo.join("workflow.yaml")).expect("workflow");
    let spec = Spec::parse("workflow.yaml", &text, &registry).expect("parse");
    let mut unbounded = Vec::new();
    let mut unnamed = Vec::new();
    let mut swept = 0;
    let mut variants: Vec<(&str, &str, Value)> = spec
        .steps
        .iter()
        .map(|s| (s.id.as_str(), s.kind.as_str(), s.params.clone()))
        .collect();
    // An optional block left out of the workflow is swept too, with its default filled in.
    for (id, kind, params) in variants.clone() {
        if params.get("setup") == Some(&Value::Null) {
            let mut filled = params.clone();
            filled["setup"] =
                serde_json::to_value(buckle::profile_fit::accuracy::AccuracySetup::default())
                    .expect("setup");
            variants.push((id, kind, filled));
        }
    }
    for (id, kind_name, params) in &variants {
        let kind = registry.get(kind_name).expect("kind");
        let (mut leaves, mut lists) = (Vec::new(), Vec::new());
        walk(params, &mut Vec::new(), &mut leaves, &mut lists);
        for (path, value) in &leaves {
            // any u64 is a seed
            if path.last().is_some_and(|k| k == "seed") {
                continue;
            }
            for extreme in extremes(value) {
                swept += 1;
                let at = format!("{id}.{} = {extreme}", path.join("."));
                match kind.check_params(&replaced(params, path, extreme.clone())) {
                    Ok(_) => unbounded.push(at),
                    Err(msg) => {
                        // the innermost named key (a list's name for its elements)
                        let name = path.iter().rev().find(|k| k.parse::<usize>().is_err());
                        let typed = msg.contains("invalid value") || msg.contains("invalid type");
                        if !typed && !name.is_some_and(|n| msg.contains(n.as_str())) {
                            unnamed.push(format!("{at}: {msg}"));
                        }
                    }
                }
            }
        }
        // no list can grow without limit either (fixed-size pairs aside)
        for path in &lists {
            let list = at(params, path).as_array().expect("a list").clone();
            if list.is_empty() || list.len() == 2 && list.iter().all(Value::is_f64) {
                continue;
            }
            let long: Vec<Value> = list.iter().cycle().take(100_000).cloned().collect();
            swept += 1;
            if kind
                .check_params(&replaced(params, path, Value::Array(long)))
                .is_ok()
            {
                unbounded.push(format!("{id}.{}: 100,000 elements", path.join(".")));
            }
        }
    }
    assert!(swept > 100, "only {swept} values swept");
    assert!(unbounded.is_empty(), "accepted:\n{}", unbounded.join("\n"));
    assert!(
        unnamed.is_empty(),
        "refused without naming the parameter:\n{}",
        unnamed.join("\n")
    );
}
