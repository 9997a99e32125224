//! `buckle plan`: each needed instance's state, as a table or one JSON array.

use super::project::{Bind, Project};
use super::{App, Common};
use crate::error::{Error, Result};

pub fn plan(app: App, common: &Common, targets: &[String], json: bool) -> Result<i32> {
    let mut project = Project::locate(common)?;
    let engine = project.engine(common, app, Bind::Plan)?;
    let rows = engine.plan(targets)?;
    if json {
        println!(
            "{}",
            serde_json::to_string(&rows).map_err(|e| Error::failed(e.to_string()))?
        );
    } else {
        let w = rows.iter().map(|r| r.id.len()).max().unwrap_or(0);
        for r in &rows {
            let state = serde_json::to_value(r.state)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string));
            println!(
                "{:<w$}  {:<7}  {}",
                r.id,
                state.unwrap_or_default(),
                r.reason
            );
        }
    }
    Ok(0)
}
