//! Engine overhead: planning a synthetic 1,000-step DAG whose steps are all cached.
//! Run: `cargo bench --bench engine`.

use std::sync::Arc;

use buckle::workflow::{Engine, Registry, Spec, StepContext, StepKind, StepOutput};
use serde::{Deserialize, Serialize};

struct Unit;
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct UnitParams {
    n: u64,
}
impl StepKind for Unit {
    type Params = UnitParams;
    type Output = u64;
    const NAME: &'static str = "unit";
    const VERSION: u32 = 1;
    fn run(p: &UnitParams, _: &StepContext) -> buckle::Result<StepOutput<u64>> {
        Ok(StepOutput::new(p.n))
    }
}

fn registry() -> Registry {
    let mut r = Registry::default();
    r.register::<Unit>();
    r
}

/// Step i needs steps i−1 and i/2: a deep chain with long-range fan-in.
fn workflow(n: usize) -> String {
    let mut s = String::from("seed: 1\nsteps:\n");
    for i in 0..n {
        s.push_str(&format!(
            "  - id: s{i}\n    kind: unit\n    params: {{n: {i}}}\n"
        ));
        if i > 0 {
            s.push_str(&format!("    needs: [s{}, s{}]\n", i - 1, i / 2));
        }
    }
    s
}

struct Fixture {
    _dir: tempfile::TempDir,
    text: String,
    cache: std::path::PathBuf,
    data: std::path::PathBuf,
}

fn fixture() -> Fixture {
    let dir = tempfile::tempdir().expect("tempdir");
    let text = workflow(1000);
    let cache = dir.path().join("cache");
    let data = dir.path().join("data");
    let spec = Spec::parse("bench.yaml", &text, &registry()).expect("parse");
    let e = Engine::new(
        registry(),
        spec,
        &[],
        cache.clone(),
        data.clone(),
        Arc::new(()),
    )
    .expect("engine");
    e.run(&[], 2).expect("warm the cache");
    Fixture {
        _dir: dir,
        text,
        cache,
        data,
    }
}

/// What `buckle plan` does: parse, fan out, hash keys, look up the cache.
#[divan::bench(sample_count = 20)]
fn plan_1000_fresh_steps(bencher: divan::Bencher) {
    let f = fixture();
    bencher.bench(|| {
        let spec = Spec::parse("bench.yaml", &f.text, &registry()).expect("parse");
        let e = Engine::new(
            registry(),
            spec,
            &[],
            f.cache.clone(),
            f.data.clone(),
            Arc::new(()),
        )
        .expect("engine");
        let rows = e.plan(&[]).expect("plan");
        assert!(
            rows.iter()
                .all(|r| r.state == buckle::workflow::State::Fresh)
        );
        rows.len()
    });
}

fn main() {
    divan::main();
}
