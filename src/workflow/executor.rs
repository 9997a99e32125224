//! The executor seam: who runs the steps a plan says must run.
//!
//! [`Local`] runs them on a rayon pool in this process; `slurm::Slurm` hands each to the
//! cluster as a job that calls `buckle run-step` against the shared cache. Whatever runs a step,
//! the coordinator only believes the cache: an entry whose key and checksums verify.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use super::Engine;
use super::artifact::Artifact;
use super::plan::PlanRow;
use super::scheduler::{self, Execution};

/// Runs the instances `to_run` of a plan; `available` holds the cached artifacts they may need.
pub trait Executor {
    fn execute(
        &self,
        engine: &Engine,
        rows: &[PlanRow],
        to_run: &BTreeSet<usize>,
        available: BTreeMap<usize, Arc<Artifact>>,
        jobs: usize,
    ) -> Execution;
}

/// This machine, `jobs` threads.
pub struct Local;

impl Executor for Local {
    fn execute(
        &self,
        engine: &Engine,
        rows: &[PlanRow],
        to_run: &BTreeSet<usize>,
        available: BTreeMap<usize, Arc<Artifact>>,
        jobs: usize,
    ) -> Execution {
        scheduler::execute(engine, rows, to_run, available, jobs)
    }
}
