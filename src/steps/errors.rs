//! Mapping science errors to the engine's exit-code classes.

use crate::analysis::AnalysisError;
use crate::error::Error;

/// Data that cannot support the analysis is the user's input problem (exit 2); anything else
/// is a failed computation (exit 1).
pub fn analysis(e: AnalysisError) -> Error {
    match e {
        AnalysisError::Empty { .. }
        | AnalysisError::OneOutcome { .. }
        | AnalysisError::TooLittleWeight { .. }
        | AnalysisError::BadEventValue { .. }
        | AnalysisError::BadSpringConstant(_) => Error::input(e.to_string()),
        _ => Error::failed(e.to_string()),
    }
}

pub fn theory(e: crate::theory::TheoryError) -> Error {
    Error::failed(e.to_string())
}
