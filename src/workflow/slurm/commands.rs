//! Thin wrappers over the Slurm command-line tools (`sbatch`, `squeue`, `scontrol`, `scancel`).
//!
//! Without slurmdbd (a single-node set-up has no accounting) `sacct` knows nothing, so a job's
//! end state is read from `scontrol show job`, which keeps finished jobs for `MinJobAge`.

use std::process::Command;

use crate::error::{Error, Result};

fn output(cmd: &mut Command) -> Result<String> {
    let name = format!("{:?}", cmd.get_program());
    let out = cmd
        .output()
        .map_err(|e| Error::failed(format!("cannot run {name}: {e}")))?;
    if !out.status.success() {
        return Err(Error::failed(format!(
            "{name} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Submit with `sbatch --parsable`; returns the job id.
pub fn sbatch(args: &[String]) -> Result<String> {
    let out = output(Command::new("sbatch").arg("--parsable").args(args))?;
    // --parsable prints "jobid" or "jobid;cluster"
    let id = out.trim().split(';').next().unwrap_or("").to_string();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(Error::failed(format!("sbatch printed no job id: {out:?}")));
    }
    Ok(id)
}

/// Task ids (`123` or `123_4`) of the given jobs that are still queued or running.
pub fn squeue_active(job_ids: &[String]) -> Result<Vec<String>> {
    if job_ids.is_empty() {
        return Ok(vec![]);
    }
    let out = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i|%T", "-j", &job_ids.join(",")])
        .output()
        .map_err(|e| Error::failed(format!("cannot run squeue: {e}")))?;
    // squeue fails on ids it no longer knows; then none of them is active.
    if !out.status.success() {
        return Ok(vec![]);
    }
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split('|').next())
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect())
}

/// The end state of one task (`COMPLETED`, `FAILED`, `CANCELLED`, …), if Slurm remembers it.
pub fn job_state(task_id: &str) -> Option<String> {
    let out = Command::new("scontrol")
        .args(["-o", "show", "job", task_id])
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let text = String::from_utf8_lossy(&out.stdout);
    text.split_whitespace()
        .find_map(|f| f.strip_prefix("JobState="))
        .map(str::to_string)
}

/// Cancel jobs; errors are ignored because a job may have ended meanwhile.
pub fn scancel(job_ids: &[String]) {
    if !job_ids.is_empty() {
        let _ = Command::new("scancel").args(job_ids).output();
    }
}

/// Quote for `sbatch --wrap`, which hands the string to `/bin/sh -c`.
pub fn shell_quote(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::shell_quote;

    #[test]
    fn quoting_survives_spaces_and_quotes() {
        assert_eq!(shell_quote("plain/path.yaml"), "plain/path.yaml");
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
    }
}
