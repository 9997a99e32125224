//! The dataset's error type: every refusal names the file and, where there is one, the line
//! (header = line 1) and the column, so a user can open the file and fix it.

use std::fmt;
use std::path::PathBuf;

/// One thing wrong with the input, located as precisely as the defect allows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DataIssue {
    /// The file as the user names it: the data directory joined with the relative path.
    pub file: PathBuf,
    /// 1-based line number (the CSV header is line 1), when the defect sits on one line.
    pub line: Option<usize>,
    /// Column name (CSV) or key (YAML), when the defect sits in one.
    pub column: Option<String>,
    /// 1-based character position in the line, where only a position names the defect
    /// (e.g. the first alias of a YAML alias bomb): shown as `file:line:position`.
    pub position: Option<usize>,
    pub message: String,
}

impl DataIssue {
    pub fn file(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            line: None,
            column: None,
            position: None,
            message: message.into(),
        }
    }

    pub fn at_line(file: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            line: Some(line),
            column: None,
            position: None,
            message: message.into(),
        }
    }

    /// A defect at line `line`, character `position` (both 1-based).
    pub fn at_position(
        file: impl Into<PathBuf>,
        line: usize,
        position: usize,
        message: impl Into<String>,
    ) -> Self {
        Self {
            position: Some(position),
            ..Self::at_line(file, line, message)
        }
    }

    pub fn at_cell(
        file: impl Into<PathBuf>,
        line: usize,
        column: &str,
        message: impl Into<String>,
    ) -> Self {
        Self {
            file: file.into(),
            line: Some(line),
            column: Some(column.to_string()),
            position: None,
            message: message.into(),
        }
    }
}

impl fmt::Display for DataIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(position) = self.position {
                write!(f, ":{position}")?;
            }
        }
        if let Some(column) = &self.column {
            write!(f, ": column '{column}'")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// Everything that can go wrong while reading, generating or fetching the dataset.
#[derive(Debug, thiserror::Error)]
pub enum DatasetError {
    /// The data were read but are not valid; one entry per defect found (at least the first
    /// per file, at most [`crate::dataset::MAX_ISSUES_PER_FILE`] per file).
    #[error("{}", join_issues(.0))]
    Invalid(Vec<DataIssue>),
    #[error("{}: {source}", .path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The synthetic-data spec is unusable (bad YAML, or values outside their physical range).
    #[error("{}: {message}", .path.display())]
    Spec { path: PathBuf, message: String },
    /// Download or verification of the published dataset failed; `data/` was not touched.
    #[error("fetch {url}: {message}")]
    Fetch { url: String, message: String },
}

impl DatasetError {
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }

    pub fn spec(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self::Spec {
            path: path.into(),
            message: message.into(),
        }
    }

    /// The located defects, empty for I/O, spec and fetch errors.
    pub fn issues(&self) -> &[DataIssue] {
        match self {
            Self::Invalid(issues) => issues,
            _ => &[],
        }
    }
}

fn join_issues(issues: &[DataIssue]) -> String {
    let lines: Vec<String> = issues.iter().map(ToString::to_string).collect();
    lines.join("\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_file_line_and_column() {
        let issue = DataIssue::at_cell(
            "data/kamptonema_animale/buckling.csv",
            17,
            "length_um",
            "expected a positive number, got \"-3\"",
        );
        assert_eq!(
            issue.to_string(),
            "data/kamptonema_animale/buckling.csv:17: column 'length_um': expected a positive \
             number, got \"-3\""
        );
        let err = DatasetError::Invalid(vec![issue, DataIssue::file("data/x.csv", "missing")]);
        assert_eq!(err.to_string().lines().count(), 2);
        assert_eq!(err.issues().len(), 2);
    }
}
