//! The schema of each table: its columns, and how each cell becomes a typed, range-checked
//! value of its row (read by [`read_table`] in one pass).
//!
//! The column lists here are the schema of `../shared/DESIGN.md` ("Data"); the ranges are the
//! physical ones: lengths, spans, speeds and weights are positive, everything is finite.

use std::path::Path;

use super::csv::{direction, finite, flag, identifier, index, non_negative, positive, read_table};
use super::error::DataIssue;
use super::schema::{BendingRow, BucklingRow, CalibrationRow, ContourRow, LengthRow};

pub const CALIBRATION_COLUMNS: &[&str] = &["droplet", "time_s", "weight_nN", "deflection_um"];
pub const BENDING_COLUMNS: &[&str] = &[
    "filament",
    "measurement",
    "direction",
    "speed_um_s",
    "span_um",
    "deflection_um",
    "pipette_deflection_um",
];
pub const BUCKLING_COLUMNS: &[&str] = &[
    "event",
    "filament",
    "length_um",
    "velocity_um_s",
    "buckled",
    "obstacle",
];
pub const CONTOUR_COLUMNS: &[&str] = &["event", "frame", "time_s", "point", "x_um", "y_um"];
pub const LENGTH_COLUMNS: &[&str] = &["filament", "length_um"];

pub fn calibration_rows(data_dir: &Path, rel: &str) -> Result<Vec<CalibrationRow>, Vec<DataIssue>> {
    read_table(data_dir, rel, CALIBRATION_COLUMNS, |c| {
        let droplet = c.get("droplet", identifier);
        let time_s = c.get("time_s", non_negative);
        let weight_nN = c.get("weight_nN", positive);
        let deflection_um = c.get("deflection_um", finite);
        Some(CalibrationRow {
            droplet: droplet?,
            time_s: time_s?,
            weight_nN: weight_nN?,
            deflection_um: deflection_um?,
        })
    })
}

pub fn bending_rows(data_dir: &Path, rel: &str) -> Result<Vec<BendingRow>, Vec<DataIssue>> {
    read_table(data_dir, rel, BENDING_COLUMNS, |c| {
        let filament = c.get("filament", identifier);
        let measurement = c.get("measurement", identifier);
        let direction = c.get("direction", direction);
        let speed_um_s = c.get("speed_um_s", positive);
        let span_um = c.get("span_um", positive);
        let deflection_um = c.get("deflection_um", finite);
        let pipette_deflection_um = c.get("pipette_deflection_um", finite);
        Some(BendingRow {
            filament: filament?,
            measurement: measurement?,
            direction: direction?,
            speed_um_s: speed_um_s?,
            span_um: span_um?,
            deflection_um: deflection_um?,
            pipette_deflection_um: pipette_deflection_um?,
        })
    })
}

/// Rows of buckling.csv with `weight` still 0; the loader fills it in (see `weights`).
pub fn buckling_rows(data_dir: &Path, rel: &str) -> Result<Vec<BucklingRow>, Vec<DataIssue>> {
    read_table(data_dir, rel, BUCKLING_COLUMNS, |c| {
        let event = c.get("event", identifier);
        let filament = c.get("filament", identifier);
        let length_um = c.get("length_um", positive);
        let velocity_um_s = c.get("velocity_um_s", positive);
        let buckled = c.get("buckled", flag);
        let obstacle = c.get("obstacle", identifier);
        Some(BucklingRow {
            event: event?,
            filament: filament?,
            length_um: length_um?,
            velocity_um_s: velocity_um_s?,
            buckled: buckled?,
            obstacle: obstacle?,
            weight: 0.0,
        })
    })
}

pub fn contour_rows(data_dir: &Path, rel: &str) -> Result<Vec<ContourRow>, Vec<DataIssue>> {
    read_table(data_dir, rel, CONTOUR_COLUMNS, |c| {
        let event = c.get("event", identifier);
        let frame = c.get("frame", index);
        // Frames before the head's first contact have negative times, so any finite value.
        let time_s = c.get("time_s", finite);
        let point = c.get("point", index);
        let x_um = c.get("x_um", finite);
        let y_um = c.get("y_um", finite);
        Some(ContourRow {
            event: event?,
            frame: frame?,
            time_s: time_s?,
            point: point?,
            x_um: x_um?,
            y_um: y_um?,
        })
    })
}

pub fn length_rows(data_dir: &Path, rel: &str) -> Result<Vec<LengthRow>, Vec<DataIssue>> {
    read_table(data_dir, rel, LENGTH_COLUMNS, |c| {
        let filament = c.get("filament", identifier);
        let length_um = c.get("length_um", positive);
        Some(LengthRow {
            filament: filament?,
            length_um: length_um?,
        })
    })
}
