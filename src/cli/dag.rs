//! `buckle dag [TARGET...] [--state]`: the instance graph as Graphviz dot or Mermaid, all of it
//! or a target's closure, its nodes optionally coloured by plan state.

use std::collections::BTreeMap;

use super::common::print_stdout;
use super::project::{Bind, Project};
use super::{App, Common};
use crate::error::Result;
use crate::workflow::State;

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Format {
    Dot,
    Mermaid,
}

/// Fill colour of a node in each state (the plan table's words: fresh, stale, missing).
fn colour(state: State) -> &'static str {
    match state {
        State::Fresh => "#b7e4c7",
        State::Stale => "#ffd166",
        State::Missing => "#dddddd",
    }
}

fn name(state: State) -> &'static str {
    match state {
        State::Fresh => "fresh",
        State::Stale => "stale",
        State::Missing => "missing",
    }
}

pub fn dag(
    app: App,
    common: &Common,
    targets: &[String],
    format: Format,
    with_state: bool,
) -> Result<i32> {
    let mut project = Project::locate(common)?;
    let bind = if with_state { Bind::Plan } else { Bind::Graph };
    let engine = project.engine(common, app, bind)?;
    let g = &engine.graph;
    let keep = g.closure(&engine.spec, targets)?;
    let states: BTreeMap<usize, State> = if with_state {
        engine
            .plan(targets)?
            .into_iter()
            .map(|r| (r.index, r.state))
            .collect()
    } else {
        BTreeMap::new()
    };
    let kept: std::collections::BTreeSet<usize> = keep.iter().copied().collect();
    let mut out = String::new();
    match format {
        Format::Dot => {
            out.push_str("digraph buckle {\n  rankdir=LR;\n");
            for &i in &keep {
                let inst = &g.instances[i];
                let kind = &engine.spec.steps[inst.step].kind;
                let style = states.get(&i).map_or(String::new(), |&s| {
                    format!(
                        ", style=filled, fillcolor=\"{}\", tooltip=\"{}\"",
                        colour(s),
                        name(s)
                    )
                });
                out.push_str(&format!(
                    "  \"{}\" [label=\"{}\\n({kind})\"{style}];\n",
                    inst.id, inst.id
                ));
            }
            for &i in &keep {
                for &n in g.instances[i].needs.iter().filter(|n| kept.contains(n)) {
                    out.push_str(&format!(
                        "  \"{}\" -> \"{}\";\n",
                        g.instances[n].id, g.instances[i].id
                    ));
                }
            }
            out.push_str("}\n");
        }
        Format::Mermaid => {
            out.push_str("flowchart LR\n");
            let node = |i: usize| format!("n{i}");
            for &i in &keep {
                out.push_str(&format!("  {}[\"{}\"]\n", node(i), g.instances[i].id));
            }
            for &i in &keep {
                for &n in g.instances[i].needs.iter().filter(|n| kept.contains(n)) {
                    out.push_str(&format!("  {} --> {}\n", node(n), node(i)));
                }
            }
            if with_state {
                for s in [State::Fresh, State::Stale, State::Missing] {
                    out.push_str(&format!("  classDef {} fill:{}\n", name(s), colour(s)));
                }
                for (&i, &s) in &states {
                    out.push_str(&format!("  class {} {}\n", node(i), name(s)));
                }
            }
        }
    }
    print_stdout(&out)?;
    Ok(0)
}
