//! `buckle simulate SCENE.yaml`: one scene outside the workflow; only the effects the scene
//! names are assembled, only the observables it asks for are recorded. `--json` prints the
//! whole [`crate::simulate::SceneOutput`]: steps, wall time, bead-steps per second and, for
//! comparison, the explicit integrator's stability bound and step count.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::simulate::{Scene, SimulateError, run_scene};
use crate::workflow::cache::atomic_write;

pub fn simulate_cmd(scene_path: &Path, out: Option<&Path>, json: bool) -> Result<i32> {
    let file = scene_path.display().to_string();
    let text =
        std::fs::read_to_string(scene_path).map_err(|e| Error::input(format!("{file}: {e}")))?;
    let located = |e: SimulateError| match e {
        SimulateError::SceneSyntax {
            message,
            line,
            column,
        } => Error::input(format!("{file}:{line}:{column}: {message}")),
        SimulateError::SceneValue(m) => Error::input(format!("{file}: {m}")),
        other => Error::failed(format!("{file}: {other}")),
    };
    let scene = Scene::from_yaml(&text).map_err(located)?;
    let output = run_scene(&scene).map_err(located)?;
    let observations = serde_json::to_string_pretty(&output.observations)
        .map_err(|e| Error::failed(e.to_string()))?;
    if let Some(dir) = out {
        atomic_write(&dir.join("observables.json"), observations.as_bytes())?;
    }
    if json {
        let text = serde_json::to_string(&output).map_err(|e| Error::failed(e.to_string()))?;
        print_line(&text)?;
    } else {
        let steps = match (output.rejected_steps, output.tolerance) {
            (Some(rejected), Some(tol)) => format!(
                "{} adaptive steps (tolerance {tol:.1e}, {rejected} rejected; dt {:.3e}…{:.3e}, \
                 mean {:.3e})",
                output.steps,
                output.dt_min.unwrap_or(0.0),
                output.dt_max.unwrap_or(0.0),
                output.dt
            ),
            _ => format!("{} steps of dt = {:.3e}", output.steps, output.dt),
        };
        print_line(&format!(
            "{file}: {} beads, {} integrator, {steps}; explicit bound {:.3e} set by {} \
             ({:.3e} explicit steps); effects: {}",
            output.beads,
            output.integrator,
            output.dt_stability_bound,
            output.stiffest_effect,
            output.explicit_steps,
            output.effects.join(", ")
        ))?;
        print_line(&format!(
            "wall time {:.3} s, {:.3e} bead-steps/s{}",
            output.wall_time_s,
            output.bead_steps_per_s,
            out.map(|d| format!("; observables in {}", d.join("observables.json").display()))
                .unwrap_or_default()
        ))?;
    }
    Ok(0)
}

/// One line on stdout; a closed pipe (`buckle simulate … | head`) ends the output quietly
/// instead of panicking as `println!` would.
fn print_line(line: &str) -> Result<()> {
    match writeln!(std::io::stdout().lock(), "{line}") {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(Error::failed(format!("stdout: {e}")))
        }
        _ => Ok(()),
    }
}
