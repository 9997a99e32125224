//! `buckle plan`: each needed instance's state, as a table or one JSON array.

use std::sync::Arc;

use super::Common;
use super::project::Project;
use crate::error::{Error, Result};
use crate::pipeline;

pub fn plan(common: &Common, targets: &[String], json: bool) -> Result<i32> {
    let mut project = Project::locate(common)?;
    // Planning hashes data files but does not need them validated.
    let engine = project.engine(common, pipeline::registry(), Arc::new(()))?;
    let rows = engine.plan(targets)?;
    if json {
        println!("{}", serde_json::to_string(&rows).map_err(|e| Error::failed(e.to_string()))?);
    } else {
        let w = rows.iter().map(|r| r.id.len()).max().unwrap_or(0);
        for r in &rows {
            let state = serde_json::to_value(r.state).ok().and_then(|v| v.as_str().map(str::to_string));
            println!("{:<w$}  {:<7}  {}", r.id, state.unwrap_or_default(), r.reason);
        }
    }
    Ok(0)
}
