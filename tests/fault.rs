//! The reliability suite (issue 18, item 5), against the real command line: SIGKILL at random
//! moments of cold runs (cache writes included), every entry file of the cache flipped,
//! truncated or deleted, and concurrent runs on one cache. Each case asserts that nothing wrong
//! is served and that the finished run's results.json is byte-identical to a clean run's.
//! The fetch faults (collisions, duplicates, symlink escapes, stalled and lying servers) are in
//! `tests/fetch.rs` against a loopback server; extreme parameters in `tests/bounds.rs`.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use common::{project, run, stderr, test_kinds_bin};

/// Thirteen sleeping steps, one reading a data file (≈ 0.9 s at two jobs), fanned out and gathered, so a kill lands in
/// step bodies, cache writes and the final merge alike.
const WORKFLOW: &str = "seed: 3
steps:
  - {id: a, kind: constant, params: {value: 1, sleep_ms: 60}}
  - {id: b, kind: constant, params: {value: 2, sleep_ms: 90}}
  - {id: per, kind: constant, per: species, params: {value: 3, sleep_ms: 80}}
  - {id: x, kind: constant, params: {value: 8, file: s2/x.txt, sleep_ms: 30}}
  - {id: c, kind: sum, needs: [a, per]}
  - {id: d, kind: constant, params: {value: 4, sleep_ms: 120}}
  - {id: e, kind: sum, needs: [b, c, d]}
  - {id: f, kind: constant, params: {value: 5, sleep_ms: 70}}
  - {id: g, kind: sum, needs: [e, f]}
  - {id: h, kind: constant, params: {value: 6, sleep_ms: 100}}
  - {id: i, kind: sum, needs: [g, h, per]}
  - {id: j, kind: constant, params: {value: 7, sleep_ms: 50}}
  - {id: k, kind: sum, needs: [i, j, x]}
";

fn results(dir: &Path) -> Vec<u8> {
    std::fs::read(dir.join("reports/results.json")).expect("results.json")
}

/// results.json of a clean, uninterrupted run.
fn reference() -> Vec<u8> {
    let p = project(WORKFLOW);
    let o = run(&test_kinds_bin(), p.path(), &["run", "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    results(p.path())
}

/// A deterministic stream of delays (xorshift64), so a failure names a reproducible case.
struct Delays(u64);
impl Delays {
    fn next_ms(&mut self, max: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % max
    }
}

fn cache_files(dir: &Path) -> Vec<PathBuf> {
    fn walk(d: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else {
                out.push(p);
            }
        }
    }
    let mut out = Vec::new();
    walk(&dir.join(".buckle/cache/entries"), &mut out);
    out.sort();
    out
}

#[test]
fn kills_at_random_moments_lose_nothing() {
    let want = reference();
    let p = project(WORKFLOW);
    let mut delays = Delays(0x5eed_1234_abcd_0001);
    for kill in 0..12 {
        let mut child = Command::new(test_kinds_bin())
            .args(["run", "--jobs", "2"])
            .current_dir(p.path())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn");
        let after = delays.next_ms(900);
        std::thread::sleep(Duration::from_millis(after));
        let _ = child.kill();
        let _ = child.wait();
        // whatever the kill left, the cache still plans
        let o = run(&test_kinds_bin(), p.path(), &["plan"]);
        assert!(
            o.status.success(),
            "kill {kill} at {after} ms: {}",
            stderr(&o)
        );
        // every few kills, let a run finish clean, then start killing a cold cache again
        if kill % 4 == 3 {
            let o = run(&test_kinds_bin(), p.path(), &["run", "--jobs", "2"]);
            assert!(o.status.success(), "kill {kill}: {}", stderr(&o));
            assert_eq!(results(p.path()), want, "after kill {kill} at {after} ms");
            let o = run(&test_kinds_bin(), p.path(), &["clean"]);
            assert!(o.status.success(), "{}", stderr(&o));
        }
    }
    let o = run(&test_kinds_bin(), p.path(), &["run", "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(results(p.path()), want);
}

#[test]
fn every_entry_file_flipped_truncated_or_deleted_is_recomputed() {
    let want = reference();
    let p = project(WORKFLOW);
    let o = run(&test_kinds_bin(), p.path(), &["run", "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let files = cache_files(p.path());
    assert!(files.len() >= 14 * 3, "{} entry files", files.len());
    for (n, file) in files.iter().enumerate() {
        let bytes = std::fs::read(file).expect("read");
        let damage = n % 3;
        match damage {
            0 if !bytes.is_empty() => {
                let mut b = bytes.clone();
                let at = b.len() / 2;
                b[at] ^= 0x20;
                std::fs::write(file, b).expect("flip");
            }
            1 => std::fs::write(file, &bytes[..bytes.len() / 2]).expect("truncate"),
            _ => std::fs::remove_file(file).expect("delete"),
        }
        let o = run(&test_kinds_bin(), p.path(), &["run", "--jobs", "2"]);
        assert!(
            o.status.success(),
            "{} (damage {damage}): {}",
            file.display(),
            stderr(&o)
        );
        assert_eq!(
            results(p.path()),
            want,
            "{} (damage {damage}) served",
            file.display()
        );
        // the damaged entry was noticed and rebuilt: the next run computes nothing
        let o = run(&test_kinds_bin(), p.path(), &["run"]);
        assert!(
            stderr(&o).contains(" 0 ran"),
            "{} (damage {damage}): {}",
            file.display(),
            stderr(&o)
        );
    }
}

#[test]
fn concurrent_runs_on_one_cache_agree() {
    let want = reference();
    let p = project(WORKFLOW);
    let spawn = || {
        Command::new(test_kinds_bin())
            .args(["run", "--jobs", "2"])
            .current_dir(p.path())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn")
    };
    let (a, b, c) = (spawn(), spawn(), spawn());
    for child in [a, b, c] {
        let o = child.wait_with_output().expect("wait");
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(results(p.path()), want);
}
