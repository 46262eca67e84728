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
            super::refuse_input(output, std::slice::from_ref(input))?;
            let bytes = gaitmix::core::load::read_at_most(input, gaitmix::sim::log::MAX_LOG_BYTES)
                .with_context(|| format!("reading {}", input.display()))?;
            let (copy, what) =
                recover(&bytes).with_context(|| format!("recovering {}", input.display()))?;
            // What holds no MCAP record is no log to recover, whatever its first bytes: an
            // empty file, /dev/null, the magic and then garbage. (A killed run's log holds at
            // least its header, schemas and channels: every writer writes them first.)
            if what.records == 0 {
                anyhow::bail!(
                    "{}: not an MCAP log ({} bytes, not one MCAP record); nothing written",
                    input.display(),
                    bytes.len()
                );
            }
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
