//! `buckle gc [--keep-runs N] [--max-size SIZE] [--dry-run]`: remove the cache entries the
//! workflow, as it now stands (with any `--set` given here), can no longer reach. Reachable are
//! the current keys of every instance; an entry left behind by an earlier parameter, code or
//! data is unreachable (it would be served again only if that state came back, which is what
//! `--set` on `gc` keeps). `--keep-runs N` also keeps what the last N recorded runs used (so
//! `buckle diff` can still compare them), and `--max-size` then lets go of those, oldest run
//! first, until the cache fits; the current plan's entries are never removed. Unlike `clean`,
//! the next `run` is still all fresh. The run lock is held throughout.

use std::collections::{BTreeMap, BTreeSet};

use super::project::{Bind, Project};
use super::{App, Common};
use crate::error::{Error, Result};
use crate::workflow::record::{RunRecord, run_files};

/// `500MB`, `2G`, `1.5GiB`, `4096` (bytes): decimal units by default, binary with `i`.
pub fn parse_size(text: &str) -> std::result::Result<u64, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let value: f64 = number
        .parse()
        .map_err(|_| format!("size '{text}': expected a number with an optional unit (500MB)"))?;
    let factor = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kb" => 1e3,
        "m" | "mb" => 1e6,
        "g" | "gb" => 1e9,
        "t" | "tb" => 1e12,
        "kib" => 1024.0,
        "mib" => 1024.0 * 1024.0,
        "gib" => 1024.0 * 1024.0 * 1024.0,
        "tib" => 1024f64.powi(4),
        u => {
            return Err(format!(
                "size '{text}': unknown unit '{u}' (B, KB, MB, GB, TB, KiB, MiB, GiB, TiB)"
            ));
        }
    };
    let bytes = value * factor;
    if bytes.is_finite() && bytes >= 0.0 && bytes < u64::MAX as f64 {
        Ok(bytes as u64)
    } else {
        Err(format!("size '{text}' is out of range"))
    }
}

/// Entry keys the last `n` recorded runs used, each with its run's age (0 = newest).
fn keys_of_recent_runs(project: &Project, n: usize) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    for (age, path) in run_files(&project.runs_dir())
        .iter()
        .rev()
        .take(n)
        .enumerate()
    {
        let Ok(bytes) = std::fs::read(path) else {
            continue;
        };
        let Ok(run) = serde_json::from_slice::<RunRecord>(&bytes) else {
            continue;
        };
        for s in run.steps {
            out.entry(s.key).or_insert(age);
        }
    }
    out
}

pub fn gc(
    app: App,
    common: &Common,
    dry_run: bool,
    keep_runs: usize,
    max_size: Option<&str>,
) -> Result<i32> {
    let max_bytes = max_size
        .map(parse_size)
        .transpose()
        .map_err(|e| Error::input(format!("gc --max-size: {e}")))?;
    let mut project = Project::locate(common)?;
    // Bind::Run takes the cache lock: no run stores an entry while gc decides.
    let engine = project.engine(common, app, Bind::Run)?;
    let reachable: BTreeSet<String> = engine.plan(&[])?.into_iter().map(|r| r.key).collect();
    let recent = keys_of_recent_runs(&project, keep_runs);
    let sizes: BTreeMap<String, u64> = engine
        .cache
        .entry_keys()
        .into_iter()
        .map(|k| {
            let size = engine.cache.entry_bytes(&k);
            (k, size)
        })
        .collect();
    let mut total: u64 = sizes.values().sum();
    let mut remove: Vec<&String> = sizes
        .keys()
        .filter(|k| !reachable.contains(*k) && !recent.contains_key(*k))
        .collect();
    total -= remove.iter().map(|k| sizes[*k]).sum::<u64>();
    if let Some(limit) = max_bytes {
        // let go of what the oldest kept run used first
        let mut kept_by_runs: Vec<(&String, usize)> = sizes
            .keys()
            .filter(|k| !reachable.contains(*k))
            .filter_map(|k| recent.get(k).map(|&age| (k, age)))
            .collect();
        kept_by_runs.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
        for (k, _) in kept_by_runs {
            if total <= limit {
                break;
            }
            total -= sizes[k];
            remove.push(k);
        }
        if total > limit {
            eprintln!(
                "buckle: gc: the current plan's entries alone take {:.1} MB, more than --max-size",
                total as f64 / 1e6
            );
        }
    }
    let mut freed = 0u64;
    for key in &remove {
        let kind = engine
            .cache
            .summary(key)
            .map(|s| s.kind)
            .unwrap_or_else(|_| "unreadable (an older cache layout, or damaged)".to_string());
        let size = sizes[*key];
        if dry_run {
            println!("{key}  {kind}  {size} B");
        } else {
            engine.cache.remove(key)?;
        }
        freed += size;
    }
    let mb = freed as f64 / 1e6;
    let kept = sizes.len() - remove.len();
    eprintln!(
        "buckle: gc {} {} entries ({mb:.1} MB); kept {kept} ({} of the current plan, the rest \
         used by the last {keep_runs} runs), {:.1} MB",
        if dry_run { "would remove" } else { "removed" },
        remove.len(),
        reachable.len(),
        total as f64 / 1e6
    );
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes_in_decimal_and_binary_units() {
        assert_eq!(parse_size("4096"), Ok(4096));
        assert_eq!(parse_size("500MB"), Ok(500_000_000));
        assert_eq!(parse_size("1.5 GiB"), Ok(1_610_612_736));
        assert_eq!(parse_size("2g"), Ok(2_000_000_000));
        assert!(parse_size("12 parsecs").is_err());
        assert!(parse_size("MB").is_err());
        assert!(parse_size("1e400").is_err());
    }
}
