//! The HTML report: one self-contained `reports/index.html` (inline SVG and CSS, no network,
//! no script) showing every panel with its caption and provenance, the numbers table, the
//! accuracy-versus-time section, the run summary and the notes on skipped items.
//!
//! Rendered with minijinja, HTML auto-escaping on: every string that comes from data (species
//! names, notes, step ids) is escaped; only panel SVG, which the figure toolkit generates and
//! [`crate::figures::check::check_svg`] validates, is inserted verbatim.

pub(crate) mod format;
mod model;
mod render;

pub use model::{
    DataSource, NumberRow, Panel, Provenance, ReportHeader, ReportInput, RunRow, Section,
    StepState, Value,
};
pub use render::{ReportError, render_report};
