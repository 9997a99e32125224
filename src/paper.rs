//! The paper's workflow app, assembled in one place: its computing steps, its panels, the
//! validated dataset they read, and the HTML report. `main.rs` hands this to the command line.

use crate::workflow::{App, Registry};

/// Every step kind that the paper's `workflow.yaml` may name.
pub fn registry() -> Registry {
    let mut r = Registry::default();
    crate::steps::register(&mut r);
    crate::panels::register(&mut r);
    r
}

/// The paper's pipeline: its kinds, the dataset as environment, the report.
pub fn app() -> App {
    App {
        registry,
        environment: crate::steps::environment,
        report: Some(crate::report::render),
        stamp: crate::report::stamp,
    }
}
