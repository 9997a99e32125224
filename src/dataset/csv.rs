//! Reading one CSV table of the dataset straight into typed rows, with errors that name file,
//! line and column.
//!
//! The dialect is deliberately strict: UTF-8 (a leading byte-order mark is accepted and
//! skipped, as spreadsheet programs write one), a header row naming exactly the schema's
//! columns in any order, one record per line (`\n` or `\r\n`), `,` between fields, no quoting.
//! One record per line makes "data row i" and "line i + 2" the same thing, so every line
//! number in an error is the true one.
//!
//! Why this is written by hand on `std::io::BufRead` rather than with the `csv` crate or
//! polars: for this dialect the parser is `read_until(b'\n')` plus `split(',')`, and what
//! matters is the location of each defect. The `csv` crate silently skips blank lines and
//! stamps a record with the position where reading started (before the skipped lines), so an
//! error after a blank line would name the wrong line, and it ends records at a lone `\r`;
//! polars with a typed schema coerces or fails with a message that names neither line nor
//! column. Here each line is read once, its fields are borrowed, and each row is built
//! directly from them by the table's schema (no table of strings in between), streaming: a
//! million-row file never sits in memory as text.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};

use super::error::DataIssue;
use super::schema::Direction;

/// At most this many defects are reported per file; one more line says how many were cut.
pub const MAX_ISSUES_PER_FILE: usize = 20;

/// The widest table of the schema has 7 columns; a header must match the schema exactly, so
/// no valid line has more fields than this.
const MAX_COLUMNS: usize = 8;

const UTF8_BOM: &[u8] = b"\xEF\xBB\xBF";

/// The file line of data row `row` (0-based) of a file without defects; the header is line 1.
pub fn data_line(row: usize) -> usize {
    row + 2
}

/// A file's defects: at most [`MAX_ISSUES_PER_FILE`] kept, the rest counted.
pub struct Issues {
    file: PathBuf,
    list: Vec<DataIssue>,
    suppressed: usize,
}

impl Issues {
    pub fn new(file: &Path) -> Self {
        Self {
            file: file.to_path_buf(),
            list: Vec::new(),
            suppressed: 0,
        }
    }

    pub fn push(&mut self, issue: DataIssue) {
        if self.list.len() < MAX_ISSUES_PER_FILE {
            self.list.push(issue);
        } else {
            self.suppressed += 1;
        }
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// The defects, with a last line saying how many more were found, if any.
    pub fn finish(mut self) -> Vec<DataIssue> {
        if self.suppressed > 0 {
            let message = format!("{} further problems not shown", self.suppressed);
            self.list.push(DataIssue::file(&self.file, message));
        }
        self.list
    }
}

/// The cells of one data line, parsed by column name; a defective cell is recorded with its
/// file, line and column and gives `None`.
pub struct Cells<'a> {
    file: &'a Path,
    line: usize,
    /// The line's fields in file (header) order.
    fields: &'a [&'a str],
    /// Schema column names and, for each, its field index in the file.
    names: &'a [&'static str],
    order: &'a [usize],
    /// The schema index the next `get` is expected to ask for.
    cursor: usize,
    /// How `get` finds a column: see [`Lookup`].
    lookup: Lookup,
    issues: &'a mut Issues,
}

/// A table's build function asks for the same columns in the same order on every line. The
/// names are compared on the first line only; when they came in schema order, later lines
/// take the columns by position (comparing names on every cell cost a tenth of the load).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Lookup {
    /// First line: compare each name with the schema's next; `in_order` says if all matched.
    Verify { in_order: bool },
    /// The first line asked in schema order: take the next column.
    Trust,
    /// Out of order: find each name in the schema.
    Search,
}

impl Cells<'_> {
    /// Parses the cell of `column` (a column of the table's schema) with `parse`.
    pub fn get<T>(&mut self, column: &str, parse: fn(&str) -> Result<T, String>) -> Option<T> {
        let k = match self.lookup {
            Lookup::Trust => self.cursor,
            Lookup::Verify { .. } => {
                if self.names.get(self.cursor) == Some(&column) {
                    self.cursor
                } else {
                    self.lookup = Lookup::Verify { in_order: false };
                    self.names.iter().position(|n| *n == column)?
                }
            }
            Lookup::Search => self.names.iter().position(|n| *n == column)?,
        };
        self.cursor = k + 1;
        let raw = self.fields.get(self.order[k]).copied().unwrap_or("");
        let bytes = raw.as_bytes();
        let result = match (bytes.first(), bytes.last()) {
            (None, _) => Err("empty value".to_string()),
            // Most cells have nothing to trim, and `trim` costs as much as a number's parse.
            (Some(first), Some(last)) if first.is_ascii_graphic() && last.is_ascii_graphic() => {
                parse(raw)
            }
            _ => parse(raw.trim()),
        };
        match result {
            Ok(value) => Some(value),
            Err(message) => {
                let issue = DataIssue::at_cell(self.file, self.line, column, message);
                self.issues.push(issue);
                None
            }
        }
    }
}

/// Reads `<data_dir>/<rel>`, whose header must hold exactly `columns` (any order), building
/// one row per data line with `build`. The rows come back only when the file has no defect,
/// so row `i` is line [`data_line`]`(i)` for the cross-row checks; otherwise every defect
/// found (up to [`MAX_ISSUES_PER_FILE`]) comes back, in line order.
pub fn read_table<T>(
    data_dir: &Path,
    rel: &str,
    columns: &[&'static str],
    mut build: impl FnMut(&mut Cells<'_>) -> Option<T>,
) -> Result<Vec<T>, Vec<DataIssue>> {
    let path = data_dir.join(rel);
    let file = File::open(&path).map_err(|e| {
        let message = if e.kind() == std::io::ErrorKind::NotFound {
            "file not found (it is required)".to_string()
        } else {
            format!("cannot read: {e}")
        };
        vec![DataIssue::file(&path, message)]
    })?;
    let read_error = |e: std::io::Error| vec![DataIssue::file(&path, format!("cannot read: {e}"))];
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let mut buf = Vec::with_capacity(256);

    if reader.read_until(b'\n', &mut buf).map_err(read_error)? == 0 {
        return Err(vec![DataIssue::file(
            &path,
            format!("empty file: expected the header {}", columns.join(",")),
        )]);
    }
    let header_bytes = without_eol(&buf);
    let header_bytes = header_bytes.strip_prefix(UTF8_BOM).unwrap_or(header_bytes);
    let header = std::str::from_utf8(header_bytes)
        .map_err(|_| vec![DataIssue::at_line(&path, 1, "not valid UTF-8 text")])?;
    let names: Vec<&str> = header.split(',').collect();
    let header_issues = check_header(&path, &names, columns);
    if !header_issues.is_empty() {
        return Err(header_issues);
    }
    // The header holds exactly the schema's columns, so every lookup succeeds.
    let order: Vec<usize> = columns
        .iter()
        .map(|c| names.iter().position(|n| n == c).unwrap_or(0))
        .collect();
    let width = names.len();
    drop(names);

    let mut issues = Issues::new(&path);
    let mut rows = Vec::new();
    let mut line = 1;
    let mut lookup = Lookup::Verify { in_order: true };
    loop {
        buf.clear();
        if reader.read_until(b'\n', &mut buf).map_err(read_error)? == 0 {
            break;
        }
        line += 1;
        let Ok(text) = std::str::from_utf8(without_eol(&buf)) else {
            // Past invalid UTF-8 the rest of the file cannot be trusted to be text.
            issues.push(DataIssue::at_line(&path, line, "not valid UTF-8 text"));
            return Err(issues.finish());
        };
        let problem = if text.is_empty() {
            Some("empty line".to_string())
        } else if text.contains('"') {
            Some("quoted fields are not supported".to_string())
        } else {
            None
        };
        if let Some(message) = problem {
            issues.push(DataIssue::at_line(&path, line, message));
            continue;
        }
        let (fields, n) = split_fields(text);
        if n != width {
            let message = format!("expected {width} fields, found {n}");
            issues.push(DataIssue::at_line(&path, line, message));
            continue;
        }
        let mut cells = Cells {
            file: &path,
            line,
            fields: &fields[..n],
            names: columns,
            order: &order,
            cursor: 0,
            lookup,
            issues: &mut issues,
        };
        let row = build(&mut cells);
        lookup = match cells.lookup {
            Lookup::Verify { in_order: true } => Lookup::Trust,
            Lookup::Verify { in_order: false } => Lookup::Search,
            settled => settled,
        };
        // Rows of a file with a defect are never returned, so they are not kept.
        if let Some(row) = row
            && issues.is_empty()
        {
            rows.push(row);
        }
    }
    if issues.is_empty() {
        Ok(rows)
    } else {
        Err(issues.finish())
    }
}

/// The `,`-separated fields of `text` (the first [`MAX_COLUMNS`]) and their count. A plain
/// byte loop: fields are a few bytes long, where `str::split` spends more on its searcher
/// than on the search.
fn split_fields(text: &str) -> ([&str; MAX_COLUMNS], usize) {
    let mut fields = [""; MAX_COLUMNS];
    let mut n = 0;
    let mut start = 0;
    for (i, byte) in text.bytes().enumerate() {
        if byte == b',' {
            if let Some(slot) = fields.get_mut(n) {
                // `,` is ASCII, so both ends are character boundaries.
                *slot = &text[start..i];
            }
            n += 1;
            start = i + 1;
        }
    }
    if let Some(slot) = fields.get_mut(n) {
        *slot = &text[start..];
    }
    (fields, n + 1)
}

fn without_eol(line: &[u8]) -> &[u8] {
    let line = line.strip_suffix(b"\n").unwrap_or(line);
    line.strip_suffix(b"\r").unwrap_or(line)
}

/// The header names each schema column exactly once and nothing else.
fn check_header(path: &Path, names: &[&str], columns: &[&str]) -> Vec<DataIssue> {
    let mut issues = Vec::new();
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
    issues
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

    fn write(dir: &Path, name: &str, text: &[u8]) {
        std::fs::write(dir.join(name), text).unwrap();
    }

    /// Reads a two-column table (`a` an identifier, `b` a positive number) into pairs.
    fn pairs(dir: &Path, name: &str) -> Result<Vec<(String, f64)>, Vec<String>> {
        read_table(dir, name, &["a", "b"], |c| {
            let a = c.get("a", identifier);
            let b = c.get("b", positive);
            Some((a?, b?))
        })
        .map_err(|issues| issues.iter().map(ToString::to_string).collect())
    }

    #[test]
    fn reads_in_any_column_order_and_locates_bad_cells() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "ok.csv", b"b,a\n1,x\n2.5,y\n");
        assert_eq!(
            pairs(dir.path(), "ok.csv").unwrap(),
            [("x".to_string(), 1.0), ("y".to_string(), 2.5)]
        );
        write(dir.path(), "t.csv", b"b,a\n1,x\n-3,y\nNaN,\n");
        let text = pairs(dir.path(), "t.csv").unwrap_err();
        assert!(text[0].ends_with("t.csv:3: column 'b': expected a positive number, got \"-3\""));
        assert!(
            text[1].ends_with("t.csv:4: column 'a': empty value"),
            "{text:?}"
        );
        assert!(text[2].ends_with("t.csv:4: column 'b': expected a positive number, got \"NaN\""));
        assert!(finite("NaN").unwrap_err().contains("finite"));
    }

    #[test]
    fn header_and_ragged_lines_are_located() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "h.csv", b"a,c\n1,2\n");
        let text = pairs(dir.path(), "h.csv").unwrap_err();
        assert!(
            text.iter()
                .any(|t| t
                    .ends_with("h.csv:1: column 'c': unexpected column (expected exactly a,b)"))
        );
        assert!(
            text.iter()
                .any(|t| t.contains("h.csv:1: column 'b': missing column"))
        );

        write(dir.path(), "r.csv", b"a,b\nx,2\nx,2,3\n\n\"y\",5\nz,1");
        let text = pairs(dir.path(), "r.csv").unwrap_err();
        assert_eq!(text.len(), 3, "{text:?}");
        assert!(text[0].ends_with("r.csv:3: expected 2 fields, found 3"));
        assert!(text[1].ends_with("r.csv:4: empty line"));
        assert!(text[2].ends_with("r.csv:5: quoted fields are not supported"));
    }

    #[test]
    fn crlf_bom_and_missing_final_newline() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "e.csv", b"\xEF\xBB\xBFa,b\r\nx,1\r\ny,3");
        assert_eq!(pairs(dir.path(), "e.csv").unwrap().len(), 2);
        write(dir.path(), "u.csv", b"a,b\nx,1\ny,\xff\n");
        let text = pairs(dir.path(), "u.csv").unwrap_err();
        assert_eq!(text.len(), 1);
        assert!(text[0].ends_with("u.csv:3: not valid UTF-8 text"));
        write(dir.path(), "empty.csv", b"");
        let text = pairs(dir.path(), "empty.csv").unwrap_err();
        assert!(text[0].ends_with("empty.csv: empty file: expected the header a,b"));
    }

    #[test]
    fn issues_are_capped_and_the_rest_counted() {
        let dir = tempfile::tempdir().unwrap();
        let mut text = b"a,b\n".to_vec();
        for _ in 0..MAX_ISSUES_PER_FILE + 5 {
            text.extend_from_slice(b"x,-1\n");
        }
        write(dir.path(), "many.csv", &text);
        let text = pairs(dir.path(), "many.csv").unwrap_err();
        assert_eq!(text.len(), MAX_ISSUES_PER_FILE + 1);
        assert!(text[MAX_ISSUES_PER_FILE].ends_with("5 further problems not shown"));
    }

    /// A build function that asks out of schema order still gets the right cells.
    #[test]
    fn columns_asked_out_of_order_are_found_by_name() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "o.csv", b"a,b\nx,1\ny,2\n");
        let rows = read_table(dir.path(), "o.csv", &["a", "b"], |c| {
            let b = c.get("b", positive);
            let a = c.get("a", identifier);
            Some((a?, b?))
        })
        .unwrap();
        assert_eq!(rows, [("x".to_string(), 1.0), ("y".to_string(), 2.0)]);
        assert_eq!(split_fields("a,,b").1, 3);
        assert_eq!(split_fields("").1, 1);
        assert_eq!(split_fields("1,2,3,4,5,6,7,8,9").1, 9);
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
