//! Profile fits (Kurjahn et al., Results "Profile analysis", Methods "Numerics and fitting",
//! figure 4): buckling contours simulated from the Kirchhoff theory, and measured contours
//! fitted back to the activity coefficient Γ and the time scale t₀, hence to the active force
//! density f = Γ·B/L³ and the friction coefficient η = t₀·B/L⁴.
//!
//! - [`synth`]: synthetic contour time series of one event, with its truth;
//! - [`contour`]: grouping `contours.csv` rows, arclength and weights of measured points;
//! - [`model`]: the library interpolated in s, t and Γ;
//! - [`procrustes`]: closed-form rotation/translation/reflection;
//! - [`trim`]: the frames the theory describes (from the head's rest on, no outlier frames);
//! - [`frame_fit`], [`global_fit`], [`event`]: per-frame fit, global fit, bootstrap, forces;
//! - [`anisotropy`]: refits with tangential friction ε·η⊥ for the friction ratio;
//! - [`accuracy`]: fit error against synthetic truth versus wall time.

pub mod accuracy;
pub mod anisotropy;
pub mod contour;
mod error;
pub mod event;
pub mod frame_fit;
pub mod global_fit;
mod minimise;
pub mod model;
mod node_lanes;
pub mod procrustes;
mod sums;
pub mod synth;
#[cfg(test)]
mod tests;
pub mod trim;

pub use contour::{EventContours, MeasuredFrame, group_events};
pub use error::ProfileFitError;
pub use event::{
    EventFit, EventInput, FitOptions, FrameOverlay, Interval, active_force_from_gamma, fit_event,
    fit_events, friction_from_time_scale,
};
pub use frame_fit::FrameFit;
pub use model::{ProfileModel, fit_gammas};
pub use synth::{ContourTruth, EventTruthSpec, ImagingSpec, SynthOptions, synthetic_contours};
pub use trim::Trimming;
