//! Progress display: an indicatif bar on a terminal, plain lines otherwise (CI logs).

use std::io::IsTerminal;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

/// `--quiet`: no bar and no line per finished step (failures are still said).
static QUIET: AtomicBool = AtomicBool::new(false);

/// Set by the command line for `--quiet`, before any run starts.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

pub struct Progress {
    bar: Option<ProgressBar>,
    running: Mutex<Vec<String>>,
}

impl Progress {
    pub fn new(total: usize) -> Progress {
        let bar = (!quiet() && std::io::stderr().is_terminal() && total > 0).then(|| {
            let b = ProgressBar::new(total as u64);
            if let Ok(style) =
                ProgressStyle::with_template("{spinner} [{elapsed}] {bar:30} {pos}/{len} {msg}")
            {
                b.set_style(style);
            }
            // Only steps that take more than a moment are worth a moving bar.
            b.enable_steady_tick(Duration::from_millis(120));
            b
        });
        Progress {
            bar,
            running: Mutex::new(Vec::new()),
        }
    }

    fn show(&self) {
        if let (Some(b), Ok(r)) = (&self.bar, self.running.lock()) {
            b.set_message(r.join(", "));
        }
    }

    pub fn start(&self, id: &str) {
        if let Ok(mut r) = self.running.lock() {
            r.push(id.to_string());
        }
        self.show();
    }

    fn stop(&self, id: &str) {
        if let Ok(mut r) = self.running.lock() {
            r.retain(|x| x != id);
        }
        if let Some(b) = &self.bar {
            b.inc(1);
        }
        self.show();
    }

    pub fn finish(&self, id: &str, wall_s: f64) {
        self.stop(id);
        if quiet() {
            return;
        }
        let line = format!("ran {id} ({wall_s:.2} s)");
        match &self.bar {
            Some(b) => b.println(line),
            None => eprintln!("buckle: {line}"),
        }
    }

    pub fn fail(&self, id: &str) {
        self.stop(id);
        let line = format!("FAILED {id}");
        match &self.bar {
            Some(b) => b.println(line),
            None => eprintln!("buckle: {line}"),
        }
    }

    pub fn done(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
