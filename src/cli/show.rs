//! `buckle show INSTANCE`: a cached step output in hand, as targets' `tar_read` or `dvc get`
//! give one: the whole artifact as JSON (record, results, notes, table names), or one of its
//! tables as CSV on stdout or as the Parquet file the cache holds (readable by polars, pandas,
//! Arrow). Only a fresh entry is shown: a stale one is not what the workflow now produces.

use std::path::Path;

use clap::ValueEnum;
use polars::prelude::{CsvWriter, ParquetWriter, SerWriter};
use serde_json::json;

use super::common::print_stdout;
use super::project::{Bind, Project};
use super::{App, Common};
use crate::error::{Error, Result};
use crate::workflow::State;
use crate::workflow::suggest::did_you_mean;

/// `--format`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ShowFormat {
    /// The whole artifact: {instance, kind, key, record, results, notes, tables}.
    Json,
    /// Only its results.json keys, one `key = value` per line.
    Results,
}

pub fn show(
    app: App,
    common: &Common,
    instance: &str,
    format: ShowFormat,
    table: Option<&str>,
    out: Option<&Path>,
    path: bool,
) -> Result<i32> {
    let mut project = Project::locate(common)?;
    let engine = project.engine(common, app, Bind::Plan)?;
    if !engine.graph.index.contains_key(instance) {
        let per: Vec<&str> = engine
            .graph
            .instances
            .iter()
            .map(|i| i.id.as_str())
            .filter(|id| {
                id.strip_prefix(instance)
                    .is_some_and(|r| r.starts_with('/'))
            })
            .collect();
        return Err(Error::input(if per.is_empty() {
            let hint = did_you_mean(instance, engine.graph.index.keys().map(String::as_str));
            format!("show: no instance '{instance}'{hint}")
        } else {
            format!(
                "show: '{instance}' runs per species; name one instance: {}",
                per.join(", ")
            )
        }));
    }
    let rows = engine.plan(&[instance.to_string()])?;
    let row = rows
        .iter()
        .find(|r| r.id == instance)
        .ok_or_else(|| Error::failed(format!("show: {instance} is not in its own plan")))?;
    if row.state != State::Fresh {
        return Err(Error::input(format!(
            "show: {instance} has no fresh entry ({}); `buckle run {instance}` computes it",
            row.reason
        )));
    }
    if path {
        let dir = engine.cache.entry_path(&row.key);
        let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
        print_stdout(&format!("{}\n", dir.display()))?;
        return Ok(0);
    }
    let artifact = engine
        .cache
        .load(&row.key)
        .map_err(|e| Error::failed(format!("show: cache entry of {instance}: {e:?}")))?;
    if let Some(name) = table {
        let Some(table) = artifact.tables.get(name) else {
            let names: Vec<&str> = artifact.tables.keys().map(String::as_str).collect();
            return Err(Error::input(format!(
                "show: {instance} has no table '{name}' (tables: {})",
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            )));
        };
        let mut df = table
            .get()
            .map_err(|why| Error::failed(format!("show: {instance}, table '{name}': {why}")))?
            .clone();
        match out {
            Some(path) => {
                let file = std::fs::File::create(path)
                    .map_err(|e| Error::input(format!("{}: {e}", path.display())))?;
                ParquetWriter::new(file)
                    .finish(&mut df)
                    .map_err(|e| Error::failed(format!("{}: {e}", path.display())))?;
                eprintln!("buckle: wrote {} ({} rows)", path.display(), df.height());
            }
            None => {
                let mut bytes = Vec::new();
                CsvWriter::new(&mut bytes)
                    .finish(&mut df)
                    .map_err(|e| Error::failed(format!("table {name} as CSV: {e}")))?;
                print_stdout(&String::from_utf8_lossy(&bytes))?;
            }
        }
        return Ok(0);
    }
    let text = match format {
        ShowFormat::Json => {
            let doc = json!({
                "instance": instance,
                "kind": artifact.kind,
                "key": row.key,
                "record": artifact.record,
                "results": artifact.results,
                "notes": artifact.notes,
                "tables": artifact.tables.keys().collect::<Vec<_>>(),
            });
            let mut t =
                serde_json::to_string_pretty(&doc).map_err(|e| Error::failed(e.to_string()))?;
            t.push('\n');
            t
        }
        ShowFormat::Results => artifact
            .results
            .iter()
            .map(|(k, v)| format!("{k} = {v}\n"))
            .collect(),
    };
    print_stdout(&text)?;
    Ok(0)
}
