//! The executor seam: who runs the steps a plan says must run.
//!
//! `scheduler::Local` runs them on a rayon pool in this process; `slurm::Slurm` hands each to the
//! cluster as a job that calls `buckle run-step` against the shared cache. Whatever runs a step,
//! the coordinator only believes the cache: an entry whose key and checksums verify.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use super::artifact::Artifact;
use super::engine::Engine;
use super::plan::PlanRow;
use crate::error::Error;

/// What executing a set of steps produced.
pub struct Execution {
    pub artifacts: BTreeMap<usize, Arc<Artifact>>,
    pub records: Vec<super::record::StepRecord>,
    pub errors: Vec<Error>,
}

/// Runs the instances `to_run` of a plan; `available` holds the cached artifacts they may need.
pub trait Executor {
    fn execute(
        &self,
        engine: &Engine,
        rows: &[PlanRow],
        to_run: &BTreeSet<usize>,
        available: BTreeMap<usize, Arc<Artifact>>,
        jobs: usize,
        run_id: &str,
    ) -> Execution;
}
