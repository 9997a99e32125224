//! Figure panels of the paper, drawn as standalone SVG strings from plain data.
//!
//! The science modules hand over slices of `f64` and the small structs defined here; nothing in
//! this module knows about steps, caches or CSV files, so every panel can be tested in isolation
//! and wired to any upstream result.
//!
//! Policy for bad numbers (checked by the tests): individual data points with a non-finite
//! coordinate are *skipped* (they cannot be placed on an axis), a panel left with no finite point
//! is *refused* with [`FigureError::NoFiniteData`], and summary statistics, fit parameters and
//! geometry parameters that are non-finite are *refused* — a NaN is never drawn and never
//! silently turned into a number.
//!
//! Text: plotters' SVG backend writes `<text>` elements and leaves glyph rendering to the
//! viewer, so no font file is read at run time; with no `ttf`/`ab_glyph` feature plotters uses
//! its built-in width estimate (`style/font/naive.rs`) for layout, which is all an SVG needs.

pub mod charts;
pub mod check;
pub mod compose;
pub mod error;
pub mod micrograph;
pub mod raster;
pub mod schematics;
pub mod style;

pub use error::FigureError;
