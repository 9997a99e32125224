//! `buckle run`: run what the targets need, then write results.json and the run record.

use super::Common;
use super::project::{Project, jobs};
use crate::error::{Error, ErrorKind, Result};
use crate::pipeline;
use crate::workflow::cache::atomic_write;
use crate::workflow::{Outcome, RunOutcome, results};

pub fn run(common: &Common, targets: &[String]) -> Result<i32> {
    let (project, outcome) = execute(common, targets)?;
    finish(&project, &outcome)
}

/// Run and write the run record; shared with `verify`.
pub fn execute(common: &Common, targets: &[String]) -> Result<(Project, RunOutcome)> {
    let mut project = Project::locate(common)?;
    let env = pipeline::environment(&project.root, &project.workflow)?;
    let engine = project.engine(common, pipeline::registry(), env)?;
    let outcome = engine.run(targets, jobs(common))?;
    let record = serde_json::to_vec_pretty(&outcome.record).map_err(|e| Error::failed(e.to_string()))?;
    atomic_write(&project.cache_dir.join("..").join("runs").join("last.json"), &record)?;
    Ok((project, outcome))
}

/// Report errors, or write results.json; return the exit code.
pub fn finish(project: &Project, outcome: &RunOutcome) -> Result<i32> {
    let ran = outcome.record.steps.iter().filter(|s| s.outcome == Outcome::Ran).count();
    let cached = outcome.record.steps.iter().filter(|s| s.outcome == Outcome::Cached).count();
    if !outcome.errors.is_empty() {
        for e in &outcome.errors {
            eprintln!("buckle: {e}");
        }
        // results.json is not written from a partial run: a reader could not tell it is partial.
        let input = outcome.errors.iter().any(|e| e.kind == ErrorKind::Input);
        return Ok(if input { 2 } else { 1 });
    }
    let merged = results::merge(&outcome.artifacts)?;
    let mut text = serde_json::to_string_pretty(&merged).map_err(|e| Error::failed(e.to_string()))?;
    text.push('\n');
    atomic_write(&project.reports_dir.join("results.json"), text.as_bytes())?;
    eprintln!(
        "buckle: {ran} ran, {cached} cached, {:.2} s; wrote {}",
        outcome.record.wall_s,
        project.reports_dir.join("results.json").display()
    );
    Ok(0)
}
