//! Figure panels as workflow steps: one module per paper figure; each panel step's output is
//! its SVG and caption, and its upstream closure is only what the panel draws.
//!
//! A panel step's id is the panel id (`fig3b`), so `buckle run fig3b` computes only what that
//! panel needs; its kind is the figure's (`fig3_panel`) with `params.panel` naming the panel.

pub mod fig1;
pub mod fig2;
pub mod fig3;
pub mod fig4;
pub mod figs1;
pub mod figs2;
pub mod figs3;
pub mod figs4;
pub mod figs5;
pub mod figs6;
pub mod panel;
pub mod sim;
pub mod species;

pub use panel::{PanelOutput, PanelParams};

use crate::workflow::Registry;

/// Register every panel kind.
pub fn register(r: &mut Registry) {
    r.register::<fig1::Fig1Panel>()
        .register::<fig2::Fig2Panel>()
        .register::<fig3::Fig3Panel>()
        .register::<fig4::Fig4Panel>()
        .register::<figs1::FigS1Panel>()
        .register::<figs2::FigS2Panel>()
        .register::<figs3::FigS3Panel>()
        .register::<figs4::FigS4Panel>()
        .register::<figs5::FigS5Panel>()
        .register::<figs6::FigS6Panel>()
        .register::<species::SpeciesPanel>();
}

/// Kind names of the panel kinds (the report collects the artifacts of these).
pub const KINDS: [&str; 11] = [
    "fig1_panel",
    "fig2_panel",
    "fig3_panel",
    "fig4_panel",
    "figs1_panel",
    "figs2_panel",
    "figs3_panel",
    "figs4_panel",
    "figs5_panel",
    "figs6_panel",
    "species_panel",
];
