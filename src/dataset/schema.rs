//! The typed rows of the dataset, one struct per CSV file of `../shared/DESIGN.md` ("Data").
//!
//! These types are the contract between the loader (which validates and fills them) and every
//! analysis step (which trusts them). Units are in the field names, as in the CSV headers.

use serde::{Deserialize, Serialize};

/// One row of `calibration.csv`: an evaporating droplet's weight against the pipette deflection.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationRow {
    pub droplet: String,
    pub time_s: f64,
    pub weight_nN: f64,
    pub deflection_um: f64,
}

/// Direction of the pipette ramp in a three-point bending measurement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    Push,
    Retract,
}

/// One row of `<id>/bending.csv`: one frame of a three-point bending ramp.
/// Force on the filament is `pipette_k × pipette_deflection_um`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BendingRow {
    pub filament: String,
    pub measurement: String,
    pub direction: Direction,
    pub speed_um_s: f64,
    /// Distance between the two pillars, Δx in `B = Δx³/48 · dP/dd`.
    pub span_um: f64,
    /// Filament deflection d at the pipette tip.
    pub deflection_um: f64,
    pub pipette_deflection_um: f64,
}

/// One row of `<id>/buckling.csv`: one collision of a filament with an obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BucklingRow {
    pub event: String,
    pub filament: String,
    pub length_um: f64,
    pub velocity_um_s: f64,
    pub buckled: bool,
    pub obstacle: String,
    /// `1/N_i`, N_i = number of events of this filament in the file (computed by the loader).
    pub weight: f64,
}

/// One row of `<id>/contours.csv`: one point of one frame's contour, `point` counted from the
/// head (0); `time_s` relative to the head's first contact.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContourRow {
    pub event: String,
    pub frame: u32,
    pub time_s: f64,
    pub point: u32,
    pub x_um: f64,
    pub y_um: f64,
}

/// One row of `<id>/lengths.csv`: a natural filament length from a colony census.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LengthRow {
    pub filament: String,
    pub length_um: f64,
}

/// A species entry of `data/manifest.yaml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeciesEntry {
    pub id: String,
    pub name: String,
    #[serde(default)]
    pub strain: Option<String>,
}

/// All validated measurements of one species.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeciesData {
    pub entry: SpeciesEntry,
    pub bending: Vec<BendingRow>,
    pub buckling: Vec<BucklingRow>,
    /// `None` when the species has no contours.csv (profile fits skip it).
    pub contours: Option<Vec<ContourRow>>,
    /// `None` when the species has no lengths.csv (figure S4 skips it).
    pub lengths: Option<Vec<LengthRow>>,
}
