//! Engine overhead, as `buckle plan` pays it: parse workflow.yaml, fan out over species, hash
//! the data files steps declare, compute every key, look up the cache.
//! Run: `cargo bench --bench engine`.
//!
//! - `plan_fanout_cached`: 1,000 steps (a deep chain with long-range fan-in), every fourth one
//!   `per: species` over three species and reading that species' data file (so ~2,500
//!   instances, 750 distinct data files hashed), all cached.
//! - `plan_chain`: a `needs` chain of 10,000 and 100,000 steps on an empty cache (every state
//!   `missing`): the engine must stay linear in steps and edges (issue 18: 100,000 under 1 s).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use buckle::workflow::{Engine, Registry, Spec, State, StepContext, StepKind, StepOutput};
use serde::{Deserialize, Serialize};

/// The binary's allocator (src/main.rs), so the bench pays what `buckle plan` pays.
#[global_allocator]
static ALLOCATOR: buckle::workflow::memory::TrackingAllocator =
    buckle::workflow::memory::TrackingAllocator;

/// A number; per species, it declares (and so hashes) that species' data file.
struct Unit;
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct UnitParams {
    n: u64,
    #[serde(default)]
    file: Option<String>,
}
impl StepKind for Unit {
    type Params = UnitParams;
    type Output = u64;
    const NAME: &'static str = "unit";
    const VERSION: u32 = 1;
    fn reads(p: &UnitParams, species: Option<&str>) -> Vec<String> {
        match (&p.file, species) {
            (Some(f), Some(sp)) => vec![format!("{sp}/{f}")],
            (Some(f), None) => vec![f.clone()],
            _ => vec![],
        }
    }
    fn run(p: &UnitParams, _: &StepContext) -> buckle::Result<StepOutput<u64>> {
        Ok(StepOutput::new(p.n))
    }
}

fn registry() -> Registry {
    let mut r = Registry::default();
    r.register::<Unit>();
    r
}

const SPECIES: [&str; 3] = ["alpha", "beta", "gamma"];

/// Step i needs steps i−1 and i/2; every fourth step is `per: species` and reads its own
/// file of each species' folder.
fn fanout_workflow(n: usize) -> String {
    let mut s = String::from("seed: 1\nsteps:\n");
    for i in 0..n {
        if i % 4 == 0 {
            s.push_str(&format!(
                "  - id: s{i}\n    kind: unit\n    per: species\n    params: {{n: {i}, file: f{i}.csv}}\n"
            ));
        } else {
            s.push_str(&format!(
                "  - id: s{i}\n    kind: unit\n    params: {{n: {i}}}\n"
            ));
        }
        if i > 0 {
            s.push_str(&format!("    needs: [s{}, s{}]\n", i - 1, i / 2));
        }
    }
    s
}

/// Step i needs step i−1.
fn chain_workflow(n: usize) -> String {
    let mut s = String::from("seed: 1\nsteps:\n  - id: s0\n    kind: unit\n    params: {n: 0}\n");
    for i in 1..n {
        s.push_str(&format!(
            "  - id: s{i}\n    kind: unit\n    params: {{n: {i}}}\n    needs: [s{}]\n",
            i - 1
        ));
    }
    s
}

struct Fixture {
    _dir: tempfile::TempDir,
    text: String,
    species: Vec<String>,
    cache: PathBuf,
    data: PathBuf,
}

fn write_data(data: &Path, n: usize) {
    for sp in SPECIES {
        std::fs::create_dir_all(data.join(sp)).expect("species dir");
        for i in (0..n).step_by(4) {
            let rows: String = (0..200).map(|r| format!("{r},{}\n", r * i)).collect();
            std::fs::write(data.join(sp).join(format!("f{i}.csv")), rows).expect("data file");
        }
    }
}

fn engine(f: &Fixture) -> Engine {
    let spec = Spec::parse("bench.yaml", &f.text, &registry()).expect("parse");
    Engine::new(
        registry(),
        spec,
        &f.species,
        f.cache.clone(),
        f.data.clone(),
        Arc::new(()),
    )
    .expect("engine")
}

fn fixture(text: String, species: &[&str], data_steps: usize, warm: bool) -> Fixture {
    let dir = tempfile::tempdir().expect("tempdir");
    let cache = dir.path().join("cache");
    let data = dir.path().join("data");
    write_data(&data, data_steps);
    let f = Fixture {
        text,
        species: species.iter().map(|s| s.to_string()).collect(),
        cache,
        data,
        _dir: dir,
    };
    if warm {
        engine(&f).run(&[], 2).expect("warm the cache");
    }
    f
}

/// What `buckle plan` does on a cached fan-out workflow: parse, fan out, hash the declared
/// data files, compute keys, look up the cache.
#[divan::bench(sample_count = 20)]
fn plan_fanout_cached(bencher: divan::Bencher) {
    let f = fixture(fanout_workflow(1000), &SPECIES, 1000, true);
    bencher.bench(|| {
        let rows = engine(&f).plan(&[]).expect("plan");
        assert_eq!(rows.len(), 250 * 3 + 750);
        assert!(rows.iter().all(|r| r.state == State::Fresh));
        rows.len()
    });
}

/// A `needs` chain of `n` steps, never run: linear in steps and edges.
#[divan::bench(args = [10_000, 100_000], sample_count = 5)]
fn plan_chain(bencher: divan::Bencher, n: usize) {
    let f = fixture(chain_workflow(n), &[], 0, false);
    bencher.bench(|| {
        let rows = engine(&f).plan(&[]).expect("plan");
        assert_eq!(rows.len(), n);
        assert!(rows.iter().all(|r| r.state == State::Missing));
        rows.len()
    });
}

fn main() {
    divan::main();
}
