//! `buckle gc`: remove the cache entries the workflow, as it now stands (with any `--set`
//! given here), can no longer reach. Reachable are the current keys of every instance; an
//! entry left behind by an earlier parameter, code or data is unreachable (it would be served
//! again only if that state came back, which is what `--set` on `gc` keeps). Unlike `clean`,
//! the next `run` is still all fresh.

use super::project::{Bind, Project};
use super::{App, Common};
use crate::error::Result;

pub fn gc(app: App, common: &Common, dry_run: bool) -> Result<i32> {
    let mut project = Project::locate(common)?;
    // Bind::Run takes the cache lock: no run stores an entry while gc decides.
    let engine = project.engine(common, app, Bind::Run)?;
    let reachable: std::collections::BTreeSet<String> =
        engine.plan(&[])?.into_iter().map(|r| r.key).collect();
    let mut removed = 0usize;
    let mut bytes = 0u64;
    for key in engine.cache.entry_keys() {
        if reachable.contains(&key) {
            continue;
        }
        let kind = engine
            .cache
            .summary(&key)
            .map(|s| s.kind)
            .unwrap_or_else(|_| "unreadable (an older cache layout, or damaged)".to_string());
        let size = engine.cache.entry_bytes(&key);
        if dry_run {
            println!("{key}  {kind}  {size} B");
        } else {
            engine.cache.remove(&key)?;
        }
        removed += 1;
        bytes += size;
    }
    let mb = bytes as f64 / 1e6;
    if dry_run {
        eprintln!(
            "buckle: gc would remove {removed} unreachable entries ({mb:.1} MB); {} reachable kept",
            reachable.len()
        );
    } else {
        eprintln!(
            "buckle: gc removed {removed} unreachable entries ({mb:.1} MB); {} reachable kept",
            reachable.len()
        );
    }
    Ok(0)
}
