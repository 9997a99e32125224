//! What can go wrong when contours are simulated or fitted, said in terms of the event.

use crate::theory::TheoryError;

/// Errors of the profile fit; each names the event (or the input) and what was wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileFitError {
    /// An input number is out of its physical domain (non-positive length, NaN, …).
    #[error("{what}: {why}")]
    InvalidInput { what: &'static str, why: String },
    /// The contour rows of an event are not in the documented order or are inconsistent.
    #[error("event {event}: contour rows inconsistent: {why}")]
    BadContours { event: String, why: String },
    /// Too few frames for the global fit and its bootstrap (the time scale and the time offset
    /// need two frames, the bootstrap spread a third).
    #[error(
        "event {event}: {n_frames} frame(s), at least {min_frames} needed to fit t0, the time offset and a bootstrap error"
    )]
    TooFewFrames {
        event: String,
        n_frames: usize,
        min_frames: usize,
    },
    /// A frame has too few contour points to fit a shape.
    #[error(
        "event {event}, frame {frame}: {n_points} contour point(s), at least {min_points} needed"
    )]
    TooFewPoints {
        event: String,
        frame: u32,
        n_points: usize,
        min_points: usize,
    },
    /// The measured contour is much longer or shorter than the filament length: wrong L, or a
    /// contour that does not run from head to tail.
    #[error(
        "event {event}, frame {frame}: contour length {contour_um:.1} µm differs from the filament length {length_um:.1} µm by more than {tolerance_percent:.0}%"
    )]
    LengthMismatch {
        event: String,
        frame: u32,
        contour_um: f64,
        length_um: f64,
        tolerance_percent: f64,
    },
    /// The profile library cannot be used for fitting.
    #[error("profile library unusable: {0}")]
    BadLibrary(String),
    /// The filament does not buckle at this activity (Γ ≤ Γc), so there is no profile to fit or
    /// to simulate.
    #[error(
        "Γ = {gamma}: the Kirchhoff run ended {status} instead of buckling to the final head angle"
    )]
    NotBuckling { gamma: f64, status: String },
    /// Every frame lies beyond the library's final head angle (90°): time is not identifiable.
    #[error(
        "event {event}: the fit puts first contact at {contact_fraction:.3} of the time to 90° head angle; the frames lie beyond the profile library"
    )]
    BeyondLibrary {
        event: String,
        contact_fraction: f64,
    },
    /// The minimiser failed or returned a non-finite optimum.
    #[error("event {event}: fit failed: {why}")]
    FitFailed { event: String, why: String },
    /// A theory routine failed.
    #[error(transparent)]
    Theory(#[from] TheoryError),
}
