//! `buckle dag`: the instance graph as Graphviz dot or Mermaid.

use super::project::{Bind, Project};
use super::{App, Common};
use crate::error::Result;

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Format {
    Dot,
    Mermaid,
}

pub fn dag(app: App, common: &Common, format: Format) -> Result<i32> {
    let mut project = Project::locate(common)?;
    let engine = project.engine(common, app, Bind::Graph)?;
    let g = &engine.graph;
    let mut out = String::new();
    match format {
        Format::Dot => {
            out.push_str("digraph buckle {\n  rankdir=LR;\n");
            for inst in &g.instances {
                let kind = &engine.spec.steps[inst.step].kind;
                out.push_str(&format!(
                    "  \"{}\" [label=\"{}\\n({kind})\"];\n",
                    inst.id, inst.id
                ));
            }
            for inst in &g.instances {
                for &n in &inst.needs {
                    out.push_str(&format!(
                        "  \"{}\" -> \"{}\";\n",
                        g.instances[n].id, inst.id
                    ));
                }
            }
            out.push_str("}\n");
        }
        Format::Mermaid => {
            out.push_str("flowchart LR\n");
            let node = |i: usize| format!("n{i}");
            for (i, inst) in g.instances.iter().enumerate() {
                out.push_str(&format!("  {}[\"{}\"]\n", node(i), inst.id));
            }
            for (i, inst) in g.instances.iter().enumerate() {
                for &n in &inst.needs {
                    out.push_str(&format!("  {} --> {}\n", node(n), node(i)));
                }
            }
        }
    }
    print!("{out}");
    Ok(0)
}
