//! A `buckle` binary with small test-only step kinds instead of the paper's, for the CLI and
//! Slurm integration tests (they find it at target/<profile>/examples/test_kinds).

use std::any::Any;
use std::path::Path;
use std::sync::Arc;

use buckle::workflow::App;
use buckle::workflow::{Registry, StepContext, StepKind, StepOutput};
use serde::{Deserialize, Serialize};

/// A number, plus the number in its declared data file, after an optional sleep.
struct Constant;
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstantParams {
    value: f64,
    #[serde(default)]
    file: Option<String>,
    #[serde(default)]
    sleep_ms: u64,
}
impl StepKind for Constant {
    type Params = ConstantParams;
    type Output = f64;
    const NAME: &'static str = "constant";
    const VERSION: u32 = 1;
    fn reads(p: &ConstantParams, _species: Option<&str>) -> Vec<String> {
        p.file.iter().cloned().collect()
    }
    fn run(p: &ConstantParams, ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
        std::thread::sleep(std::time::Duration::from_millis(p.sleep_ms));
        let mut x = p.value;
        if let Some(f) = &p.file {
            let text = std::fs::read_to_string(ctx.data_path(f)?)
                .map_err(|e| buckle::Error::input(format!("{f}: {e}")))?;
            x += text
                .trim()
                .parse::<f64>()
                .map_err(|e| buckle::Error::input(format!("{f}: {e}")))?;
        }
        let key = format!("values.{}", ctx.instance.replace('/', "_"));
        Ok(StepOutput::new(x).result(key, x))
    }
}

/// The sum of its inputs' records.
struct Sum;
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SumParams {}
impl StepKind for Sum {
    type Params = SumParams;
    type Output = f64;
    const NAME: &'static str = "sum";
    const VERSION: u32 = 1;
    fn run(_: &SumParams, ctx: &StepContext) -> buckle::Result<StepOutput<f64>> {
        let mut total = 0.0;
        for id in ctx.input_ids() {
            let a = ctx.input_artifact(id)?;
            total += a.record.as_f64().unwrap_or(0.0);
        }
        let key = format!("values.{}", ctx.instance.replace('/', "_"));
        Ok(StepOutput::new(total).result(key, total))
    }
}

/// Always fails, saying so on stderr first (the Slurm test looks for it in the job's log).
struct Fail;
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FailParams {
    #[serde(default)]
    message: String,
}
impl StepKind for Fail {
    type Params = FailParams;
    type Output = ();
    const NAME: &'static str = "fail";
    const VERSION: u32 = 1;
    fn run(p: &FailParams, ctx: &StepContext) -> buckle::Result<StepOutput<()>> {
        eprintln!("test-kind fail: {} ({})", p.message, ctx.instance);
        Err(buckle::Error::failed(format!(
            "failed on purpose: {}",
            p.message
        )))
    }
}

fn registry() -> Registry {
    let mut r = Registry::default();
    r.register::<Constant>()
        .register::<Sum>()
        .register::<Fail>();
    r
}

fn environment(_data: &Path) -> buckle::Result<Arc<dyn Any + Send + Sync>> {
    Ok(Arc::new(()))
}

/// As in the `buckle` binary: per-step peak memory in the run record.
#[global_allocator]
static ALLOCATOR: buckle::workflow::memory::TrackingAllocator =
    buckle::workflow::memory::TrackingAllocator;

fn main() {
    let app = App {
        registry,
        environment,
        report: None,
        stamp: |_| String::new(),
    };
    std::process::exit(buckle::cli::main(app, std::env::args_os()));
}
