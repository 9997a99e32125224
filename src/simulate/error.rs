//! The simulator's vector type and its errors, shared by every part of it.

/// A 2D vector (positions, forces) in units of the scene (σ for lengths).
pub type Vec2 = nalgebra::Vector2<f64>;

/// Everything that can go wrong when building or running a scene.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// The scene YAML does not parse, or names an unknown effect / key. serde's message names
    /// the offending key and already ends with "at line L column C"; `line`/`column` (1-based,
    /// 0 if unknown) are kept for callers that point at the file.
    #[error("scene: {message}")]
    SceneSyntax {
        message: String,
        line: usize,
        column: usize,
    },
    /// The scene parses but a value is out of range.
    #[error("scene: {0}")]
    SceneValue(String),
    /// The state became non-finite: the time step is too large for the forces present.
    #[error("simulation blew up at step {step} (t = {time}): non-finite bead position; dt = {dt}")]
    NonFinite { step: u64, time: f64, dt: f64 },
    /// The implicit integrator could not meet its tolerance with any step above the floor.
    #[error(
        "implicit step size fell to {dt:e} at t = {time} without meeting the tolerance \
         (run.tolerance too small, or an explicit effect too stiff)"
    )]
    StepSizeUnderflow { time: f64, dt: f64 },
    /// The linear system of a fixed implicit step (thermal noise) was singular.
    #[error("singular implicit system at t = {time} (dt = {dt}); try a smaller run.dt")]
    SingularStep { time: f64, dt: f64 },
}
