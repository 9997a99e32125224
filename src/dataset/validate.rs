//! Checks that span rows of one file (or two files): unique ids, complete ramps, contiguous
//! contour points, contour events that exist. They run only on files whose cells all parsed,
//! so row `i` is line `i + 2`.

use std::collections::BTreeMap;

use foldhash::{HashMap, HashMapExt, HashSet, HashSetExt};
use std::path::Path;

use super::csv::data_line;
use super::error::DataIssue;
use super::schema::{BendingRow, BucklingRow, CalibrationRow, ContourRow, Direction, LengthRow};

/// `event` ids are unique in buckling.csv.
pub fn check_buckling(file: &Path, rows: &[BucklingRow]) -> Vec<DataIssue> {
    unique_ids(file, "event", rows.iter().map(|r| r.event.as_str()))
}

/// `filament` ids are unique in lengths.csv (one census entry per filament).
pub fn check_lengths(file: &Path, rows: &[LengthRow]) -> Vec<DataIssue> {
    unique_ids(file, "filament", rows.iter().map(|r| r.filament.as_str()))
}

fn unique_ids<'a>(file: &Path, column: &str, ids: impl Iterator<Item = &'a str>) -> Vec<DataIssue> {
    let mut first_line: HashMap<&str, usize> = HashMap::with_capacity(ids.size_hint().0);
    let mut issues = Vec::new();
    for (row, id) in ids.enumerate() {
        let line = data_line(row);
        if let Some(first) = first_line.insert(id, line) {
            first_line.insert(id, first);
            issues.push(DataIssue::at_cell(
                file,
                line,
                column,
                format!("duplicate id {id:?} (first on line {first})"),
            ));
        }
    }
    issues
}

/// Every ramp (filament, measurement, direction) has at least two frames at one span and one
/// speed, and its deflection varies: otherwise the slope dP/dd of `B = Δx³/48 · dP/dd` is
/// undefined.
pub fn check_bending(file: &Path, rows: &[BendingRow]) -> Vec<DataIssue> {
    struct Ramp {
        first_line: usize,
        span_um: f64,
        speed_um_s: f64,
        n: usize,
        d_min: f64,
        d_max: f64,
    }
    let mut ramps: BTreeMap<(&str, &str, u8), Ramp> = BTreeMap::new();
    let mut issues = Vec::new();
    for (row, r) in rows.iter().enumerate() {
        let line = data_line(row);
        let key = (
            r.filament.as_str(),
            r.measurement.as_str(),
            (r.direction == Direction::Push) as u8,
        );
        let ramp = ramps.entry(key).or_insert(Ramp {
            first_line: line,
            span_um: r.span_um,
            speed_um_s: r.speed_um_s,
            n: 0,
            d_min: f64::INFINITY,
            d_max: f64::NEG_INFINITY,
        });
        if r.span_um != ramp.span_um {
            issues.push(DataIssue::at_cell(
                file,
                line,
                "span_um",
                format!(
                    "span changes within a ramp (line {} has {})",
                    ramp.first_line, ramp.span_um
                ),
            ));
        }
        if r.speed_um_s != ramp.speed_um_s {
            issues.push(DataIssue::at_cell(
                file,
                line,
                "speed_um_s",
                format!(
                    "speed changes within a ramp (line {} has {})",
                    ramp.first_line, ramp.speed_um_s
                ),
            ));
        }
        ramp.n += 1;
        ramp.d_min = ramp.d_min.min(r.deflection_um);
        ramp.d_max = ramp.d_max.max(r.deflection_um);
    }
    for ((filament, measurement, push), ramp) in &ramps {
        let direction = if *push == 1 { "push" } else { "retract" };
        if ramp.n < 2 || ramp.d_max <= ramp.d_min {
            issues.push(DataIssue::at_line(
                file,
                ramp.first_line,
                format!(
                    "ramp filament {filament:?} measurement {measurement:?} {direction} needs at \
                     least two frames with different deflection_um (has {})",
                    ramp.n
                ),
            ));
        }
    }
    issues
}

/// Every droplet has at least two samples of different weight (a slope needs two points).
pub fn check_calibration(file: &Path, rows: &[CalibrationRow]) -> Vec<DataIssue> {
    let mut droplets: BTreeMap<&str, (usize, f64, f64)> = BTreeMap::new();
    for (row, r) in rows.iter().enumerate() {
        let entry = droplets.entry(r.droplet.as_str()).or_insert((
            data_line(row),
            f64::INFINITY,
            f64::NEG_INFINITY,
        ));
        entry.1 = entry.1.min(r.weight_nN);
        entry.2 = entry.2.max(r.weight_nN);
    }
    droplets
        .iter()
        .filter(|(_, (_, lo, hi))| hi <= lo)
        .map(|(droplet, (line, _, _))| {
            DataIssue::at_line(
                file,
                *line,
                format!("droplet {droplet:?} needs at least two samples with different weight_nN"),
            )
        })
        .collect()
}

/// Within one (event, frame) the points run 0, 1, 2, … in file order (the head first), one
/// frame has one time, and every event is a collision listed in buckling.csv.
pub fn check_contours(
    file: &Path,
    rows: &[ContourRow],
    buckling_file: &Path,
    buckling: &[BucklingRow],
) -> Vec<DataIssue> {
    let mut events: HashSet<&str> = HashSet::with_capacity(buckling.len());
    events.extend(buckling.iter().map(|r| r.event.as_str()));
    let mut next_point: HashMap<(&str, u32), (u32, f64)> = HashMap::new();
    let mut missing_reported: HashSet<&str> = HashSet::new();
    let mut issues = Vec::new();
    // Rows of one (event, frame) are usually consecutive: the state of the current one is
    // kept here and goes to the map only when another begins (hashing every row cost more
    // than the rest of the check).
    let mut current: Option<(&str, u32)> = None;
    let mut state = (0u32, 0.0f64);
    let mut known_event: Option<&str> = None;
    for (row, r) in rows.iter().enumerate() {
        let line = data_line(row);
        let event = r.event.as_str();
        if known_event != Some(event) {
            if events.contains(event) {
                known_event = Some(event);
            } else if missing_reported.insert(event) {
                issues.push(DataIssue::at_cell(
                    file,
                    line,
                    "event",
                    format!("event {:?} is not in {}", r.event, buckling_file.display()),
                ));
            }
        }
        let key = (event, r.frame);
        if current != Some(key) {
            if let Some(previous) = current {
                next_point.insert(previous, state);
            }
            state = next_point.get(&key).copied().unwrap_or((0, r.time_s));
            current = Some(key);
        }
        let (expected, time_s) = &mut state;
        if r.point != *expected {
            issues.push(DataIssue::at_cell(
                file,
                line,
                "point",
                format!(
                    "points of event {:?} frame {} must run 0,1,2,… from the head: expected {}, got {}",
                    r.event, r.frame, expected, r.point
                ),
            ));
        }
        if r.time_s != *time_s {
            issues.push(DataIssue::at_cell(
                file,
                line,
                "time_s",
                format!(
                    "time changes within event {:?} frame {} (was {})",
                    r.event, r.frame, time_s
                ),
            ));
        }
        *expected = r.point.saturating_add(1);
    }
    issues
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contour(event: &str, frame: u32, point: u32) -> ContourRow {
        ContourRow {
            event: event.into(),
            frame,
            time_s: frame as f64,
            point,
            x_um: 0.0,
            y_um: 0.0,
        }
    }

    fn collision(event: &str) -> BucklingRow {
        BucklingRow {
            event: event.into(),
            filament: "f".into(),
            length_um: 100.0,
            velocity_um_s: 2.0,
            buckled: true,
            obstacle: "v".into(),
            weight: 1.0,
        }
    }

    #[test]
    fn contour_points_must_be_contiguous_and_known() {
        let buckling = vec![collision("e1")];
        let good = vec![
            contour("e1", 0, 0),
            contour("e1", 0, 1),
            contour("e1", 1, 0),
        ];
        assert!(
            check_contours(Path::new("c.csv"), &good, Path::new("b.csv"), &buckling).is_empty()
        );
        let gap = vec![contour("e1", 0, 0), contour("e1", 0, 2)];
        let issues = check_contours(Path::new("c.csv"), &gap, Path::new("b.csv"), &buckling);
        assert_eq!(
            issues[0].to_string().split(": expected").next(),
            Some(
                "c.csv:3: column 'point': points of event \"e1\" frame 0 must run 0,1,2,… from the head"
            )
        );
        let unknown = vec![contour("e2", 0, 0)];
        let issues = check_contours(Path::new("c.csv"), &unknown, Path::new("b.csv"), &buckling);
        assert_eq!(
            issues[0].to_string(),
            "c.csv:2: column 'event': event \"e2\" is not in b.csv"
        );
    }

    #[test]
    fn duplicate_events_name_both_lines() {
        let rows = vec![collision("e1"), collision("e2"), collision("e1")];
        let issues = check_buckling(Path::new("b.csv"), &rows);
        assert_eq!(issues.len(), 1);
        assert_eq!(
            issues[0].to_string(),
            "b.csv:4: column 'event': duplicate id \"e1\" (first on line 2)"
        );
    }
}
