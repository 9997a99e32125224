//! One error type for the whole command line, carrying the exit code it maps to.
//!
//! The design fixes three exit codes: 0 success, 1 verification drift (or a step that failed
//! while computing), 2 usage or input error. Every error is printed as one line by `main`.

use std::fmt;

/// What went wrong, at the granularity of the exit code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// Bad command line, bad workflow.yaml, bad data: the user can fix it. Exit 2.
    Input,
    /// `verify` found results outside their tolerance. Exit 1.
    Drift,
    /// A step failed while computing (numerics, I/O). Exit 1.
    Failed,
}

/// An error with a one-line, human-readable message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    pub kind: ErrorKind,
    pub message: String,
}

impl Error {
    pub fn input(message: impl Into<String>) -> Self {
        Error {
            kind: ErrorKind::Input,
            message: message.into(),
        }
    }
    pub fn failed(message: impl Into<String>) -> Self {
        Error {
            kind: ErrorKind::Failed,
            message: message.into(),
        }
    }
    pub fn drift(message: impl Into<String>) -> Self {
        Error {
            kind: ErrorKind::Drift,
            message: message.into(),
        }
    }
    /// The process exit code the design assigns to this error.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            ErrorKind::Input => 2,
            ErrorKind::Drift | ErrorKind::Failed => 1,
        }
    }
    /// Prefix the message with context, keeping the kind.
    pub fn context(self, prefix: impl fmt::Display) -> Self {
        Error {
            kind: self.kind,
            message: format!("{prefix}: {}", self.message),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// I/O failures on the cache or reports are environment problems, not user input.
impl From<std::io::Error> for Error {
    fn from(e: std::io::Error) -> Self {
        Error::failed(e.to_string())
    }
}

pub type Result<T> = std::result::Result<T, Error>;
