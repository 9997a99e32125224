//! What a workflow binary is made of: its step kinds, the environment its steps read, and the
//! report it renders from a finished run. The paper assembles one in `crate::paper`; a test
//! binary assembles its own from test-only kinds. The command line only receives an [`App`].

use std::any::Any;
use std::path::Path;
use std::sync::Arc;

use super::engine::Engine;
use super::kind::Registry;
use super::run::RunOutcome;
use crate::error::Result;

/// The step kinds and environment a binary is built with.
#[derive(Clone, Copy)]
pub struct App {
    pub registry: fn() -> Registry,
    /// Load (and validate) what steps read besides their inputs, from the data folder.
    pub environment: fn(&Path) -> Result<Arc<dyn Any + Send + Sync>>,
    /// Render reports/index.html (and the files it links to) from a finished run (None: no
    /// report).
    pub report: Option<fn(&RunView) -> Result<Report>>,
    /// What the report shows of a run beyond its steps' keys (the code version with its dirty
    /// flag), given the project root: part of the products key (`workflow::products`), so a
    /// commit re-renders a report that names the commit.
    pub stamp: fn(&Path) -> String,
}

/// A rendered report: the HTML and the files beside it that it links to, as paths relative to
/// the reports folder (`panels/fig3b.svg`) with their bytes.
pub struct Report {
    pub html: String,
    pub files: Vec<(String, Vec<u8>)>,
}

/// What a report builder sees after a successful run.
pub struct RunView<'a> {
    pub engine: &'a Engine,
    pub outcome: &'a RunOutcome,
    /// The merged results.json document.
    pub results: &'a serde_json::Value,
    pub data_dir: &'a Path,
}
