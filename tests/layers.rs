//! The house rules of `../shared/DESIGN.md`, checked against the code's own `use` graph (the
//! same analysis the build script uses for cache keys): layers point one way, and no two
//! modules import each other.

#[path = "../build/fingerprint.rs"]
#[allow(dead_code)]
mod fingerprint;

use std::collections::BTreeSet;
use std::path::Path;

fn tree() -> fingerprint::SourceTree {
    fingerprint::analyse(Path::new(env!("CARGO_MANIFEST_DIR"))).expect("the source analyses")
}

fn top(module: &str) -> &str {
    module.split("::").next().unwrap_or("")
}

/// Layer of each top-level module; a module may use only lower layers or its own top-level
/// module. The crate root (`lib.rs`) and `error` sit below everything.
fn layer(top_level: &str) -> Option<u32> {
    Some(match top_level {
        "" | "error" | "libm4" => 0,
        "workflow" => 1,
        "dataset" => 2,
        "theory" | "stats" | "simulate" | "figures" => 3,
        "analysis" | "profile_fit" => 4,
        "synth" => 5,
        "steps" => 6,
        "panels" => 7,
        "report" => 8,
        "paper" => 9,
        "cli" => 10,
        _ => return None,
    })
}

#[test]
fn every_top_level_module_has_a_layer() {
    let t = tree();
    let unknown: BTreeSet<&str> = t
        .modules
        .keys()
        .map(|m| top(m))
        .filter(|m| layer(m).is_none())
        .collect();
    assert!(unknown.is_empty(), "give these a layer: {unknown:?}");
}

#[test]
fn layers_point_one_way() {
    let t = tree();
    let mut bad = Vec::new();
    for (m, info) in &t.modules {
        let (Some(from), own) = (layer(top(m)), top(m)) else {
            continue;
        };
        for d in &info.deps {
            if top(d) == own || m.is_empty() {
                continue;
            }
            if layer(top(d)).is_none_or(|to| to >= from) {
                bad.push(format!("{m} uses {d}"));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "upward or sideways edges:\n{}",
        bad.join("\n")
    );
}

#[test]
fn nothing_but_the_cli_imports_the_cli() {
    let t = tree();
    let users: Vec<&String> = t
        .modules
        .iter()
        .filter(|(m, _)| top(m) != "cli" && !m.is_empty())
        .filter(|(_, i)| i.deps.iter().any(|d| top(d) == "cli"))
        .map(|(m, _)| m)
        .collect();
    assert!(users.is_empty(), "{users:?}");
}

#[test]
fn no_two_modules_import_each_other() {
    let pairs = tree().mutual_pairs();
    assert!(pairs.is_empty(), "mutual imports: {pairs:?}");
}

/// The analysis itself must see edges, or the rules above pass vacuously.
#[test]
fn the_graph_sees_known_edges() {
    let t = tree();
    let deps = |m: &str| &t.modules[m].deps;
    assert!(deps("steps::buckling").contains("analysis::buckling_logistic"));
    // through a re-export: `crate::workflow::StepKind` is `workflow::kind`
    assert!(deps("steps::buckling").contains("workflow::kind"));
    assert!(!deps("steps::buckling").contains("workflow"));
    assert!(deps("report::numbers").contains("steps::keys"));
    assert!(t.closure("steps::theory").contains("theory::critical"));
    assert!(!t.closure("steps::theory").contains("stats::logistic"));
}
