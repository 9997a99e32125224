//! The `buckle` command line: argument parsing and one function per subcommand.
//! `main.rs` only calls [`main`]; every error ends here as one line on stderr and an exit code.

mod clean;
mod common;
mod dag;
mod data;
mod diff;
mod gc;
mod plan;
pub mod project;
pub mod run;
mod show;
mod simulate;
mod species;
mod verify;

use std::ffi::OsString;
use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::error::Result;
pub use crate::workflow::App;
pub use common::Common;

/// Regenerate "Quantifying gliding forces of filamentous cyanobacteria by self-buckling".
#[derive(Debug, Parser)]
#[command(name = "buckle", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run what the targets need (all if none); write reports/results.json.
    Run {
        /// Step ids, instances (`step/species`) or panel ids (`fig3b`).
        targets: Vec<String>,
        /// Where steps run: this machine, or Slurm jobs against the shared cache.
        #[arg(long, value_enum, default_value = "local")]
        executor: run::ExecutorChoice,
        #[command(flatten)]
        common: Common,
    },
    /// Run single instances whose inputs are cached (the body of a cluster job).
    RunStep {
        /// Instance ids; with --array-task, the one at index $SLURM_ARRAY_TASK_ID.
        #[arg(required = true)]
        instances: Vec<String>,
        #[arg(long)]
        array_task: bool,
        /// The coordinating run whose measurements this job's are (set by the Slurm executor).
        #[arg(long, default_value = "", hide = true)]
        run_id: String,
        #[command(flatten)]
        common: Common,
    },
    /// Show each needed step's state (fresh, stale, missing) without running.
    Plan {
        targets: Vec<String>,
        /// One JSON array: [{"id","state","reason"}].
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        common: Common,
    },
    /// Print the instance graph.
    Dag {
        /// Only what these targets need (step ids, instances, panel ids); all if none.
        targets: Vec<String>,
        #[arg(long, value_enum, default_value = "dot")]
        format: dag::Format,
        /// Colour each node by its plan state (fresh, stale, missing); validates the data.
        #[arg(long)]
        state: bool,
        #[command(flatten)]
        common: Common,
    },
    /// Recompute (or reuse) everything and compare results.json with the committed reference.
    Verify {
        /// Rewrite the reference values from this run, keeping its tolerances.
        #[arg(long)]
        bless: bool,
        /// Reuse the project's cache instead of recomputing everything into a private, empty
        /// one (faster, but then verify checks the cache as much as the code).
        #[arg(long)]
        reuse_cache: bool,
        #[command(flatten)]
        common: Common,
    },
    /// Generate the synthetic stand-in dataset (deterministic from its seed).
    Synthesize {
        /// The generator's specification, with the truth values and their paper sources.
        #[arg(long, default_value = "data/synthetic.yaml")]
        spec: PathBuf,
        /// Where the CSVs, manifest.yaml and truth.json go (written atomically).
        #[arg(long, default_value = "data")]
        out: PathBuf,
    },
    /// Download the published dataset (Dataverse API), verify checksums, write data/ atomically.
    Fetch(data::FetchArgs),
    /// Work on the dataset itself (`data pin`: re-pin the manifest's checksums).
    Data {
        #[command(subcommand)]
        command: data::DataCommand,
    },
    /// Add a species to the dataset (`species add`), or check one species' data (`species check`).
    Species {
        #[command(subcommand)]
        command: species::SpeciesCommand,
    },
    /// Run one simulation scene outside the workflow and print its cost.
    Simulate {
        scene: PathBuf,
        /// Write the observables (observables.json) here.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the whole output as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Remove the cache (all of it; `gc` removes only what the workflow can no longer reach).
    Clean {
        #[command(flatten)]
        common: Common,
    },
    /// Print a cached step output: the artifact as JSON, its results, or one table (CSV on
    /// stdout, or Parquet with --out).
    Show {
        /// An instance id (`logistic/oscillatoria_lutea`, `kirchhoff_sweep`).
        instance: String,
        #[arg(long, value_enum, default_value = "json")]
        format: show::ShowFormat,
        /// One of the artifact's tables (`buckle show X` lists their names).
        #[arg(long)]
        table: Option<String>,
        /// With --table: write the table to this Parquet file instead of CSV on stdout.
        #[arg(long, requires = "table")]
        out: Option<PathBuf>,
        /// Print the entry's folder in the cache instead (summary.json, record.json, Parquet).
        #[arg(long, conflicts_with_all = ["table", "out"])]
        path: bool,
        #[command(flatten)]
        common: Common,
    },
    /// Remove the cache entries the workflow as it stands (with any --set) cannot reach.
    Gc {
        /// List the unreachable entries and their size; remove nothing.
        #[arg(long)]
        dry_run: bool,
        /// Also keep the entries the last N recorded runs used (for `buckle diff`).
        #[arg(long, default_value_t = 0, value_name = "N")]
        keep_runs: usize,
        /// Then drop entries kept for old runs, oldest first, until the cache fits in SIZE
        /// (500MB, 2GiB); the current plan's entries are always kept.
        #[arg(long, value_name = "SIZE")]
        max_size: Option<String>,
        #[command(flatten)]
        common: Common,
    },
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell) to stdout.
    Completions { shell: clap_complete::Shell },
    /// Compare two recorded runs: overrides, code, steps whose keys differ, changed results.
    Diff {
        /// A run id (or unique prefix) from .buckle/runs/; default: the second newest run.
        a: Option<String>,
        /// Another run id; default: the newest run.
        b: Option<String>,
        /// One JSON object: {from_run, to_run, params, code, steps: [{id, results}]}, each
        /// change with from, to and, for numbers, absolute and relative.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        common: Common,
    },
}

/// Parse `args`, run the command against `app` (the paper's is `crate::paper::app()`; tests
/// build a binary with test-only kinds), print any error; returns the process exit code.
pub fn main(app: App, args: impl IntoIterator<Item = OsString>) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    match dispatch(app, cli.command) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("buckle: {e}");
            e.exit_code()
        }
    }
}

fn dispatch(app: App, command: Command) -> Result<i32> {
    match command {
        Command::Run {
            targets,
            executor,
            common,
        } => run::run(app, &common, &targets, executor),
        Command::RunStep {
            instances,
            array_task,
            run_id,
            common,
        } => run::run_step(app, &common, &instances, array_task, &run_id),
        Command::Plan {
            targets,
            json,
            common,
        } => plan::plan(app, &common, &targets, json),
        Command::Dag {
            targets,
            format,
            state,
            common,
        } => dag::dag(app, &common, &targets, format, state),
        Command::Verify {
            bless,
            reuse_cache,
            common,
        } => verify::verify(app, &common, bless, reuse_cache),
        Command::Clean { common } => clean::clean(&common),
        Command::Show {
            instance,
            format,
            table,
            out,
            path,
            common,
        } => show::show(
            app,
            &common,
            &instance,
            format,
            table.as_deref(),
            out.as_deref(),
            path,
        ),
        Command::Gc {
            dry_run,
            keep_runs,
            max_size,
            common,
        } => gc::gc(app, &common, dry_run, keep_runs, max_size.as_deref()),
        Command::Completions { shell } => {
            use clap::CommandFactory;
            let mut out = Vec::new();
            clap_complete::generate(shell, &mut Cli::command(), "buckle", &mut out);
            common::print_stdout(&String::from_utf8_lossy(&out))?;
            Ok(0)
        }
        Command::Diff { a, b, json, common } => {
            diff::diff(&common, a.as_deref(), b.as_deref(), json)
        }
        Command::Simulate { scene, out, json } => {
            simulate::simulate_cmd(&scene, out.as_deref(), json)
        }
        Command::Synthesize { spec, out } => data::synthesize_cmd(&spec, &out),
        Command::Fetch(args) => data::fetch_cmd(&args),
        Command::Data { command } => data::data_cmd(&command),
        Command::Species { command } => species::species_cmd(&command),
    }
}
