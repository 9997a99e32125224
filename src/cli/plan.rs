//! `buckle plan`: each needed instance's state, as a table or one JSON array.

use std::fmt::Write;

use super::common::print_stdout;
use super::project::{Bind, Project};
use super::{App, Common};
use crate::error::{Error, Result};

pub fn plan(app: App, common: &Common, targets: &[String], json: bool) -> Result<i32> {
    let mut project = Project::locate(common)?;
    let engine = project.engine(common, app, Bind::Plan)?;
    let rows = engine.plan(targets)?;
    let mut text = String::new();
    if json {
        text = serde_json::to_string(&rows).map_err(|e| Error::failed(e.to_string()))?;
        text.push('\n');
    } else {
        let w = rows.iter().map(|r| r.id.len()).max().unwrap_or(0);
        for r in &rows {
            let state = serde_json::to_value(r.state)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string));
            let _ = writeln!(
                text,
                "{:<w$}  {:<7}  {}",
                r.id,
                state.unwrap_or_default(),
                r.reason
            );
        }
    }
    print_stdout(&text)?;
    Ok(0)
}
