//! Turning each file's string table into typed rows, checking every cell's range on the way.
//!
//! The column lists here are the schema of `../shared/DESIGN.md` ("Data"); the ranges are the
//! physical ones: lengths, spans, speeds and weights are positive, everything is finite.

use super::csv::{
    CellParser, StringTable, direction, finite, flag, identifier, index, non_negative, positive,
};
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

/// Runs `build` on every row; the rows come back only when no cell was defective, so row `i`
/// of the result is data row `i` of the file (line `i + 2`) for the cross-row checks.
fn collect<T>(
    table: &StringTable,
    mut build: impl FnMut(&mut CellParser<'_>, usize) -> Option<T>,
) -> Result<Vec<T>, Vec<DataIssue>> {
    let mut cells = CellParser::new(table);
    let mut rows = Vec::with_capacity(table.n_rows());
    for row in 0..table.n_rows() {
        if let Some(value) = build(&mut cells, row) {
            rows.push(value);
        }
    }
    let issues = cells.finish();
    if issues.is_empty() {
        Ok(rows)
    } else {
        Err(issues)
    }
}

pub fn calibration_rows(table: &StringTable) -> Result<Vec<CalibrationRow>, Vec<DataIssue>> {
    collect(table, |c, r| {
        let droplet = c.get(r, "droplet", identifier);
        let time_s = c.get(r, "time_s", non_negative);
        let weight_nN = c.get(r, "weight_nN", positive);
        let deflection_um = c.get(r, "deflection_um", finite);
        Some(CalibrationRow {
            droplet: droplet?,
            time_s: time_s?,
            weight_nN: weight_nN?,
            deflection_um: deflection_um?,
        })
    })
}

pub fn bending_rows(table: &StringTable) -> Result<Vec<BendingRow>, Vec<DataIssue>> {
    collect(table, |c, r| {
        let filament = c.get(r, "filament", identifier);
        let measurement = c.get(r, "measurement", identifier);
        let direction = c.get(r, "direction", direction);
        let speed_um_s = c.get(r, "speed_um_s", positive);
        let span_um = c.get(r, "span_um", positive);
        let deflection_um = c.get(r, "deflection_um", finite);
        let pipette_deflection_um = c.get(r, "pipette_deflection_um", finite);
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
pub fn buckling_rows(table: &StringTable) -> Result<Vec<BucklingRow>, Vec<DataIssue>> {
    collect(table, |c, r| {
        let event = c.get(r, "event", identifier);
        let filament = c.get(r, "filament", identifier);
        let length_um = c.get(r, "length_um", positive);
        let velocity_um_s = c.get(r, "velocity_um_s", positive);
        let buckled = c.get(r, "buckled", flag);
        let obstacle = c.get(r, "obstacle", identifier);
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

pub fn contour_rows(table: &StringTable) -> Result<Vec<ContourRow>, Vec<DataIssue>> {
    collect(table, |c, r| {
        let event = c.get(r, "event", identifier);
        let frame = c.get(r, "frame", index);
        // Frames before the head's first contact have negative times, so any finite value.
        let time_s = c.get(r, "time_s", finite);
        let point = c.get(r, "point", index);
        let x_um = c.get(r, "x_um", finite);
        let y_um = c.get(r, "y_um", finite);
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

pub fn length_rows(table: &StringTable) -> Result<Vec<LengthRow>, Vec<DataIssue>> {
    collect(table, |c, r| {
        let filament = c.get(r, "filament", identifier);
        let length_um = c.get(r, "length_um", positive);
        Some(LengthRow {
            filament: filament?,
            length_um: length_um?,
        })
    })
}
