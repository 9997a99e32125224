//! The code a step kind's results depend on, for its cache key: the token-level fingerprints of
//! the library modules its implementation uses, transitively (computed by the build script from
//! the crate's own `use` graph; see `build/fingerprint.rs`), plus the toolchain and
//! `Cargo.lock`. A `cargo fmt` or a comment edit changes no fingerprint; any code change in a
//! module a kind uses makes that kind's steps stale, naming the file.

use std::collections::{BTreeMap, BTreeSet};

/// One library module as the build script saw it.
#[derive(Debug)]
pub struct SourceModule {
    /// `stats::logistic` (crate root: `""`).
    pub path: &'static str,
    /// `src/stats/logistic.rs`.
    pub file: &'static str,
    pub fingerprint: &'static str,
    /// Embedded files (`include_str!`): path and hash.
    pub includes: &'static [(&'static str, &'static str)],
    /// Indices into [`MODULES`] of the modules this one's code names.
    pub deps: &'static [usize],
}

include!(concat!(env!("OUT_DIR"), "/code_fingerprints.rs"));

/// The module paths inside this crate that a type name mentions:
/// `buckle::panels::panel::Fig<buckle::panels::fig3::X>` gives `panels::panel`,
/// `panels::fig3`. Types of other crates give none.
pub fn modules_of_type(type_name: &str) -> Vec<String> {
    let prefix = concat!(env!("CARGO_CRATE_NAME"), "::");
    let mut out = Vec::new();
    for part in type_name.split(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')) {
        if let Some(rest) = part.strip_prefix(prefix) {
            // drop the type's own name
            if let Some((module, _)) = rest.rsplit_once("::") {
                out.push(module.to_string());
            } else {
                out.push(String::new());
            }
        }
    }
    out
}

/// Source file → fingerprint for `modules` and everything they use, transitively (embedded
/// files included). Unknown modules (another crate's kinds) contribute nothing.
pub fn closure_files(modules: &[String]) -> BTreeMap<String, String> {
    let mut seen = BTreeSet::new();
    let mut stack: Vec<usize> = modules
        .iter()
        .filter_map(|m| MODULES.iter().position(|s| s.path == m))
        .collect();
    while let Some(i) = stack.pop() {
        if seen.insert(i) {
            stack.extend(MODULES[i].deps.iter().copied());
        }
    }
    let mut files = BTreeMap::new();
    for i in seen {
        let m = &MODULES[i];
        files.insert(m.file.to_string(), m.fingerprint.to_string());
        for (f, h) in m.includes {
            files.insert(f.to_string(), h.to_string());
        }
    }
    files
}

/// The toolchain part of every key: rustc version and `Cargo.lock`.
pub fn toolchain() -> &'static str {
    TOOLCHAIN
}

/// One hash over all of the library's source: the report's "source fingerprint".
pub fn source_fingerprint() -> &'static str {
    SOURCE_FINGERPRINT
}
