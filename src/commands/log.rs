//! `gaitmix log recover IN OUT`: a killed run's MCAP log (no summary, index or footer) made a
//! complete, indexed file that every MCAP reader opens.

use std::path::PathBuf;

use anyhow::Context;
use gaitmix::sim::log::{LogEnd, recover};

/// `gaitmix log ...`.
#[derive(clap::Subcommand)]
pub enum Command {
    /// Write a complete, indexed copy of a log whose writer was killed (or of any log): every
    /// message up to the last complete record, with the summary, indexes and footer.
    Recover {
        /// The log to read (left unchanged).
        input: PathBuf,
        /// The complete copy to write (may not be the input).
        output: PathBuf,
    },
}

/// Runs the subcommand.
pub fn run(cmd: &Command) -> anyhow::Result<()> {
    match cmd {
        Command::Recover { input, output } => {
            if same_file(input, output) {
                anyhow::bail!(
                    "{}: give another file as OUT; the input is kept as it is",
                    output.display()
                );
            }
            let bytes =
                std::fs::read(input).with_context(|| format!("reading {}", input.display()))?;
            let (copy, what) =
                recover(&bytes).with_context(|| format!("recovering {}", input.display()))?;
            gaitmix::output::write_file(output, &copy)
                .with_context(|| format!("writing {}", output.display()))?;
            let state = match what.end {
                LogEnd::Complete => "was complete already",
                LogEnd::Truncated => "ended without its footer",
            };
            outln!(
                "{} {state}: {} messages up to t = {:.3} s -> {} ({:.2} MB, indexed)",
                input.display(),
                what.messages,
                what.last_log_time as f64 * 1e-9,
                output.display(),
                copy.len() as f64 / 1e6
            )?;
            Ok(())
        }
    }
}

/// True when both paths name one existing file.
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}
