//! buckle — a workflow engine for reproducible research, and the paper it was built to
//! reproduce: Kurjahn et al., "Quantifying gliding forces of filamentous cyanobacteria by
//! self-buckling".
//!
//! Layers point one way: [`cli`] → the paper ([`paper`] assembles [`steps`], [`panels`] and
//! [`report`]) → the science ([`theory`], [`stats`], [`analysis`], [`profile_fit`],
//! [`simulate`], [`synth`]) and the presentation primitives ([`figures`]) → the data
//! ([`dataset`]) → the engine ([`workflow`], which knows nothing above it); [`libm4`] (libm four
//! lanes at a time) sits below them all. `tests/layers.rs`
//! checks these rules against the code's own `use` graph.

// Units are part of names where values cross a boundary (`bending_modulus_Jm`, `force_nN`).
#![allow(non_snake_case)]

pub mod analysis;
pub mod cli;
pub mod dataset;
pub mod error;
pub mod figures;
pub mod libm4;
pub mod panels;
pub mod paper;
pub mod profile_fit;
pub mod report;
pub mod simulate;
pub mod stats;
pub mod steps;
pub mod synth;
pub mod theory;
pub mod workflow;

pub use error::{Error, ErrorKind, Result};
