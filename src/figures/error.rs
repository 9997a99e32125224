//! The one error type of the figure toolkit.

use thiserror::Error;

/// Why a panel could not be drawn.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FigureError {
    /// Every point of the panel had a non-finite coordinate (or there were none at all).
    #[error("panel '{panel}': no finite data point to draw")]
    NoFiniteData { panel: &'static str },
    /// A summary value, fit parameter or annotation is NaN or infinite.
    #[error("panel '{panel}': {what} is not finite ({value})")]
    NonFinite {
        panel: &'static str,
        what: String,
        value: f64,
    },
    /// A parameter is out of its meaningful range (e.g. pitch smaller than the pillar diameter).
    #[error("panel '{panel}': invalid parameter: {reason}")]
    InvalidParameter { panel: &'static str, reason: String },
    /// Canvas size of zero or absurdly large.
    #[error("invalid canvas size {width_px}×{height_px} px (each side must be 16..=8000)")]
    InvalidSize { width_px: u32, height_px: u32 },
    /// The plotting backend failed (it writes into a `String`, so this indicates a layout bug).
    #[error("drawing failed: {0}")]
    Drawing(String),
}

/// Maps any plotters drawing error into [`FigureError::Drawing`].
pub(crate) fn draw_err<E: std::fmt::Display>(e: E) -> FigureError {
    FigureError::Drawing(e.to_string())
}

/// Refuses a non-finite scalar with the panel and the quantity's name.
pub(crate) fn finite(panel: &'static str, what: &str, value: f64) -> Result<f64, FigureError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FigureError::NonFinite {
            panel,
            what: what.to_string(),
            value,
        })
    }
}
