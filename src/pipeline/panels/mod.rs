//! Figure panels as workflow steps: one module per paper figure; each panel step's output is
//! its SVG and caption, and its upstream closure is only what the panel draws.

use crate::workflow::Registry;

/// Register every panel kind.
pub fn register(_r: &mut Registry) {}
