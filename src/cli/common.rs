//! The options every graph-building command shares.

use std::path::PathBuf;

use clap::Args;

/// Options shared by the commands that build the workflow graph.
#[derive(Debug, Args, Clone)]
pub struct Common {
    /// The workflow file; its folder is the project root (data/, reports/, .buckle/).
    #[arg(long, default_value = "workflow.yaml", global = true)]
    pub workflow: PathBuf,
    /// Cache directory (default: <root>/.buckle/cache).
    #[arg(long, global = true)]
    pub cache_dir: Option<PathBuf>,
    /// Override a parameter: STEP.PARAM=VALUE (VALUE read as YAML). Repeatable.
    #[arg(long = "set", value_name = "STEP.PARAM=VALUE", global = true)]
    pub sets: Vec<String>,
    /// Recompute a step (or instance) even if cached. Repeatable.
    #[arg(long = "force", value_name = "STEP", global = true)]
    pub forces: Vec<String>,
    /// Worker threads, at least 1 (default: all cores).
    #[arg(long, global = true, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,
    /// Say only what went wrong: no progress, no line per step, no summary.
    #[arg(long, short, global = true)]
    pub quiet: bool,
}

/// Write `text` to stdout. A reader that closed the pipe (`buckle plan | head -1`) wanted no
/// more: that ends the output quietly, as for `cat`, instead of panicking in `println!`.
pub fn print_stdout(text: &str) -> crate::error::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(crate::error::Error::failed(format!("stdout: {e}"))),
    }
}
