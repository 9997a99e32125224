//! buckle — a workflow engine for reproducible research, and the paper it was built to
//! reproduce: Kurjahn et al., "Quantifying gliding forces of filamentous cyanobacteria by
//! self-buckling".
//!
//! Rooms by concern: [`workflow`] (spec, graph, cache, scheduler), `dataset`, `theory`,
//! `stats`, `analysis`, `simulate`, `figures`, `report`, and [`cli`], which wires them to the
//! `buckle` command.

// Units are part of names where values cross a boundary (`bending_modulus_Jm`, `force_nN`).
#![allow(non_snake_case)]

pub mod analysis;
pub mod cli;
pub mod dataset;
pub mod error;
pub mod figures;
pub mod pipeline;
pub mod profile_fit;
pub mod report;
pub mod simulate;
pub mod stats;
pub mod theory;
pub mod workflow;

pub use error::{Error, ErrorKind, Result};

/// Every allocation is counted per thread so the run record can show each step's peak memory.
#[global_allocator]
static ALLOCATOR: workflow::memory::TrackingAllocator = workflow::memory::TrackingAllocator;
