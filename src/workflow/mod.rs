//! The workflow engine: a declared DAG of typed steps, content-addressed caching, demand-driven
//! parallel execution and per-step seeds. Nothing in here knows about cyanobacteria, the
//! dataset or the command line; the paper's steps plug in as [`StepKind`]s through an [`App`]
//! (see `crate::paper`).
//!
//! Rooms: [`spec`] (workflow.yaml) → [`graph`] (instances, fan-out, closure) → [`key`] and
//! [`plan`] (what changed) → [`cache`] (content-addressed entries) → [`run`], [`scheduler`] and
//! [`slurm`] (who computes what must run) → [`record`] (what happened).

pub mod app;
pub mod artifact;
pub mod cache;
pub mod code;
pub mod context;
pub mod cputime;
pub mod engine;
pub mod executor;
mod files;
pub mod graph;
pub mod key;
pub mod kind;
pub mod memory;
pub mod plan;
pub mod products;
mod progress;
pub mod record;
pub mod results;
pub mod run;
pub mod scheduler;
pub mod seed;
pub mod slurm;
pub mod spec;
pub mod stat_cache;
pub mod suggest;

pub use app::{App, Report, RunView};
pub use artifact::{Artifact, LazyTable, Measurements, Summary, Table};
pub use cache::Cache;
pub use context::StepContext;
pub use engine::{Engine, Env, EnvLoader};
pub use executor::{Execution, Executor};
pub use graph::Graph;
pub use kind::{DynKind, Registry, StepKind, StepOutput};
pub use plan::{PlanRow, State};
pub use progress::{quiet, set_quiet};
pub use record::{Outcome, RunRecord, StepRecord};
pub use run::RunOutcome;
pub use scheduler::Local;
pub use spec::Spec;
