//! The dataset: its schema, loading and validation, the re-pinning of its checksums, new
//! species folders (`scaffold`), and the download of the published data (`../shared/DESIGN.md`, "Data"). The synthetic stand-in
//! generator lives above it, in `crate::synth`.
//!
//! Everything an analysis step reads comes through [`load_dataset`], which refuses malformed
//! input with the file, line and column of each defect.

// Units are part of the names (`weight_nN`, `bending_modulus_Jm`), as the project's style asks.
#![allow(non_snake_case)]

pub mod csv;
pub mod error;
pub mod fetch;
pub mod frames;
pub mod hash;
pub mod load;
pub mod manifest;
pub mod pin;
pub mod rows;
pub mod scaffold;
pub mod schema;
pub mod validate;
pub mod weights;

pub use csv::MAX_ISSUES_PER_FILE;
pub use error::{DataIssue, DatasetError};
pub use fetch::{FetchOptions, FetchProgress, FetchedFile, fetch, fetch_with, fetch_with_progress};
pub use hash::data_file_hashes;
pub use load::{Dataset, load_dataset, load_one_species};
pub use manifest::{Manifest, Source, SourceKind};
pub use pin::{PinReport, pin_checksums};
