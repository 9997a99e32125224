//! Reading one CSV file of the dataset into a table of strings, and parsing its cells with
//! errors that name file, line and column.
//!
//! polars reads the file with every column as `String` (`infer_schema_length = 0`), so no
//! value is ever silently coerced; each cell is then parsed here. Before polars sees the
//! bytes, a line scan checks that every record sits on exactly one line with the header's
//! number of fields: this makes "row i" and "line i + 2" the same thing, so the line numbers
//! in errors are true, and ragged rows are reported with their line instead of polars' generic
//! message.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use polars::prelude::{CsvReadOptions, DataFrame, SerReader};

use super::error::DataIssue;
use super::schema::Direction;

/// At most this many defects are reported per file; one more line says how many were cut.
pub const MAX_ISSUES_PER_FILE: usize = 20;

/// A CSV file read as strings, columns in the order the schema lists them.
#[derive(Debug)]
pub struct StringTable {
    /// The file as named in errors (data directory joined with the relative path).
    pub file: PathBuf,
    names: Vec<&'static str>,
    columns: Vec<Vec<Option<String>>>,
    n_rows: usize,
}

impl StringTable {
    pub fn n_rows(&self) -> usize {
        self.n_rows
    }

    /// The file line of data row `row` (0-based); the header is line 1.
    pub fn line(row: usize) -> usize {
        row + 2
    }

    fn cell(&self, row: usize, column: &str) -> Option<&str> {
        let index = self.names.iter().position(|n| *n == column)?;
        self.columns[index][row].as_deref()
    }
}

/// Reads `<data_dir>/<rel>` and checks that its header holds exactly `columns` (any order).
pub fn read_table(
    data_dir: &Path,
    rel: &str,
    columns: &[&'static str],
) -> Result<StringTable, Vec<DataIssue>> {
    let path = data_dir.join(rel);
    let bytes = std::fs::read(&path).map_err(|e| {
        let message = if e.kind() == std::io::ErrorKind::NotFound {
            "file not found (it is required)".to_string()
        } else {
            format!("cannot read: {e}")
        };
        vec![DataIssue::file(&path, message)]
    })?;
    let header = scan_lines(&path, &bytes, columns)?;
    let frame = CsvReadOptions::default()
        .with_has_header(true)
        .with_infer_schema_length(Some(0))
        .into_reader_with_file_handle(Cursor::new(bytes))
        .finish()
        .map_err(|e| vec![DataIssue::file(&path, format!("cannot parse as CSV: {e}"))])?;
    let mut table = StringTable {
        file: path.clone(),
        names: columns.to_vec(),
        columns: Vec::with_capacity(columns.len()),
        n_rows: frame.height(),
    };
    for name in columns {
        table
            .columns
            .push(string_column(&frame, name).map_err(|e| vec![DataIssue::file(&path, e)])?);
    }
    if table.n_rows != header.data_lines {
        return Err(vec![DataIssue::file(
            &path,
            format!(
                "polars read {} rows but the file has {} data lines",
                table.n_rows, header.data_lines
            ),
        )]);
    }
    Ok(table)
}

fn string_column(frame: &DataFrame, name: &str) -> Result<Vec<Option<String>>, String> {
    let column = frame.column(name).map_err(|e| e.to_string())?;
    let strings = column.str().map_err(|e| e.to_string())?;
    Ok(strings.iter().map(|v| v.map(str::to_string)).collect())
}

struct HeaderScan {
    data_lines: usize,
}

/// Checks UTF-8, the header against the schema, and one record per line.
fn scan_lines(path: &Path, bytes: &[u8], columns: &[&str]) -> Result<HeaderScan, Vec<DataIssue>> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|b| **b == b'\n')
            .count()
            + 1;
        vec![DataIssue::at_line(path, line, "not valid UTF-8 text")]
    })?;
    let mut lines: Vec<&str> = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .collect();
    if lines.last() == Some(&"") {
        lines.pop();
    }
    let Some(header) = lines.first() else {
        return Err(vec![DataIssue::file(
            path,
            format!("empty file: expected the header {}", columns.join(",")),
        )]);
    };
    let mut issues = Vec::new();
    let names: Vec<&str> = header.split(',').collect();
    for (i, name) in names.iter().enumerate() {
        if !columns.contains(name) {
            issues.push(DataIssue::at_cell(
                path,
                1,
                name,
                format!("unexpected column (expected exactly {})", columns.join(",")),
            ));
        } else if names[..i].contains(name) {
            issues.push(DataIssue::at_cell(path, 1, name, "column appears twice"));
        }
    }
    for column in columns {
        if !names.contains(column) {
            issues.push(DataIssue::at_cell(
                path,
                1,
                column,
                format!("missing column (expected exactly {})", columns.join(",")),
            ));
        }
    }
    if !issues.is_empty() {
        return Err(issues);
    }
    let mut suppressed = 0usize;
    for (i, line) in lines.iter().enumerate().skip(1) {
        let number = i + 1;
        let problem = if line.is_empty() {
            Some("empty line".to_string())
        } else if line.contains('"') {
            Some("quoted fields are not supported".to_string())
        } else {
            let n = line.split(',').count();
            (n != names.len()).then(|| format!("expected {} fields, found {n}", names.len()))
        };
        if let Some(message) = problem {
            if issues.len() < MAX_ISSUES_PER_FILE {
                issues.push(DataIssue::at_line(path, number, message));
            } else {
                suppressed += 1;
            }
        }
    }
    note_suppressed(&mut issues, path, suppressed);
    if issues.is_empty() {
        Ok(HeaderScan {
            data_lines: lines.len() - 1,
        })
    } else {
        Err(issues)
    }
}

fn note_suppressed(issues: &mut Vec<DataIssue>, path: &Path, suppressed: usize) {
    if suppressed > 0 {
        issues.push(DataIssue::file(
            path,
            format!("{suppressed} further problems not shown"),
        ));
    }
}

/// Parses the cells of one table, collecting located defects instead of stopping at the first.
pub struct CellParser<'a> {
    table: &'a StringTable,
    issues: Vec<DataIssue>,
    suppressed: usize,
}

impl<'a> CellParser<'a> {
    pub fn new(table: &'a StringTable) -> Self {
        Self {
            table,
            issues: Vec::new(),
            suppressed: 0,
        }
    }

    pub fn file(&self) -> &Path {
        &self.table.file
    }

    /// Records a defect found by a cross-row check of the same file.
    pub fn report(&mut self, issue: DataIssue) {
        if self.issues.len() < MAX_ISSUES_PER_FILE {
            self.issues.push(issue);
        } else {
            self.suppressed += 1;
        }
    }

    /// Parses cell (`row`, `column`) with `parse`; on failure records the defect and gives None.
    pub fn get<T>(
        &mut self,
        row: usize,
        column: &str,
        parse: fn(&str) -> Result<T, String>,
    ) -> Option<T> {
        let line = StringTable::line(row);
        let result = match self.table.cell(row, column) {
            None => Err("empty value".to_string()),
            Some(raw) => parse(raw.trim()),
        };
        match result {
            Ok(value) => Some(value),
            Err(message) => {
                let issue = DataIssue::at_cell(&self.table.file, line, column, message);
                self.report(issue);
                None
            }
        }
    }

    /// The collected defects (empty when the file is valid).
    pub fn finish(mut self) -> Vec<DataIssue> {
        let path = self.table.file.clone();
        note_suppressed(&mut self.issues, &path, self.suppressed);
        self.issues
    }
}

/// A non-empty identifier (filament, event, droplet, obstacle).
pub fn identifier(raw: &str) -> Result<String, String> {
    if raw.is_empty() {
        Err("empty value".into())
    } else {
        Ok(raw.to_string())
    }
}

/// A finite number (NaN and ±inf are refused: they would poison every downstream fit).
pub fn finite(raw: &str) -> Result<f64, String> {
    match raw.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("expected a finite number, got {raw:?}")),
        Err(_) => Err(format!("expected a number, got {raw:?}")),
    }
}

/// A finite number > 0 (lengths, spans, speeds, weights).
pub fn positive(raw: &str) -> Result<f64, String> {
    match finite(raw) {
        Ok(v) if v > 0.0 => Ok(v),
        _ => Err(format!("expected a positive number, got {raw:?}")),
    }
}

/// A finite number ≥ 0 (times since the start of a calibration).
pub fn non_negative(raw: &str) -> Result<f64, String> {
    match finite(raw) {
        Ok(v) if v >= 0.0 => Ok(v),
        _ => Err(format!("expected a non-negative number, got {raw:?}")),
    }
}

/// A count from 0 (frame and point indices).
pub fn index(raw: &str) -> Result<u32, String> {
    raw.parse::<u32>()
        .map_err(|_| format!("expected a non-negative integer, got {raw:?}"))
}

/// `buckled`: exactly `0` or `1`.
pub fn flag(raw: &str) -> Result<bool, String> {
    match raw {
        "0" => Ok(false),
        "1" => Ok(true),
        _ => Err(format!("expected 0 or 1, got {raw:?}")),
    }
}

/// `direction`: `push` or `retract`.
pub fn direction(raw: &str) -> Result<Direction, String> {
    match raw {
        "push" => Ok(Direction::Push),
        "retract" => Ok(Direction::Retract),
        _ => Err(format!("expected push or retract, got {raw:?}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) {
        std::fs::write(dir.join(name), text).unwrap();
    }

    #[test]
    fn reads_strings_and_locates_bad_cells() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "t.csv", "b,a\n1,x\n-3,y\nNaN,z\n");
        let table = read_table(dir.path(), "t.csv", &["a", "b"]).unwrap();
        assert_eq!(table.n_rows(), 3);
        let mut cells = CellParser::new(&table);
        assert_eq!(cells.get(0, "b", positive), Some(1.0));
        assert_eq!(cells.get(0, "a", identifier).as_deref(), Some("x"));
        assert_eq!(cells.get(1, "b", positive), None);
        assert_eq!(cells.get(2, "b", finite), None);
        let issues = cells.finish();
        let text: Vec<String> = issues.iter().map(ToString::to_string).collect();
        assert!(text[0].ends_with("t.csv:3: column 'b': expected a positive number, got \"-3\""));
        assert!(text[1].ends_with("t.csv:4: column 'b': expected a finite number, got \"NaN\""));
    }

    #[test]
    fn header_and_ragged_lines_are_located() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "h.csv", "a,c\n1,2\n");
        let issues = read_table(dir.path(), "h.csv", &["a", "b"]).unwrap_err();
        let text: Vec<String> = issues.iter().map(ToString::to_string).collect();
        assert!(
            text.iter()
                .any(|t| t
                    .ends_with("h.csv:1: column 'c': unexpected column (expected exactly a,b)"))
        );
        assert!(
            text.iter()
                .any(|t| t.contains("h.csv:1: column 'b': missing column"))
        );

        write(dir.path(), "r.csv", "a,b\n1,2\n1,2,3\n\n4,5\n");
        let issues = read_table(dir.path(), "r.csv", &["a", "b"]).unwrap_err();
        let text: Vec<String> = issues.iter().map(ToString::to_string).collect();
        assert!(
            text[0].ends_with("r.csv:3: expected 2 fields, found 3"),
            "{text:?}"
        );
        assert!(text[1].ends_with("r.csv:4: empty line"), "{text:?}");
    }

    #[test]
    fn empty_cells_and_crlf() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "e.csv", "a,b\r\n1,\r\n2,3\r\n");
        let table = read_table(dir.path(), "e.csv", &["a", "b"]).unwrap();
        let mut cells = CellParser::new(&table);
        assert_eq!(cells.get(0, "b", finite), None);
        assert_eq!(cells.get(1, "b", finite), Some(3.0));
        let issues = cells.finish();
        assert!(
            issues[0]
                .to_string()
                .ends_with("e.csv:2: column 'b': empty value")
        );
    }

    #[test]
    fn cell_parsers() {
        assert_eq!(flag("1"), Ok(true));
        assert!(flag("yes").is_err());
        assert!(flag("2").is_err());
        assert_eq!(direction("retract"), Ok(Direction::Retract));
        assert!(direction("pull").is_err());
        assert!(positive("0").is_err());
        assert!(positive("inf").is_err());
        assert!(non_negative("-0.1").is_err());
        assert_eq!(non_negative("0"), Ok(0.0));
        assert!(index("-1").is_err());
        assert!(index("1.5").is_err());
        assert!(finite("abc").is_err());
    }
}
