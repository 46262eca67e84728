//! Progress of a simulated run on standard error, in seconds of simulated time: a bar on a
//! terminal, or, when standard error is a file or a pipe (a logged or scripted run), a line
//! every [`LINE_EVERY_S`] simulated seconds and one at the end, so a long run is never silent.

use std::io::{IsTerminal, Write};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

/// Simulated seconds between two progress lines when standard error is not a terminal.
pub const LINE_EVERY_S: f64 = 5.0;

/// How progress shows.
enum Shown {
    /// A bar on the terminal, its position in ms of simulated time.
    Bar(ProgressBar),
    /// Lines; the simulated time of the last one, s.
    Lines { last: f64 },
}

/// The progress of one run, told the simulated time as it goes ([`Progress::at`]).
pub struct Progress {
    label: String,
    end_s: f64,
    started: Instant,
    shown: Shown,
}

impl Progress {
    /// Progress of the run `label`, expected to last `end_s` simulated seconds.
    pub fn new(label: &str, end_s: f64) -> Self {
        let shown = if std::io::stderr().is_terminal() {
            let bar = ProgressBar::new((end_s * 1e3).max(1.0) as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} {prefix} [{bar:40}] {msg} simulated ({elapsed} wall)",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            bar.set_prefix(label.to_string());
            bar.set_message(format!("0.0 / {end_s:.1} s"));
            Shown::Bar(bar)
        } else {
            Shown::Lines { last: 0.0 }
        };
        Progress {
            label: label.to_string(),
            end_s,
            started: Instant::now(),
            shown,
        }
    }

    /// The run has reached `t` s of simulated time.
    pub fn at(&mut self, t: f64) {
        match &mut self.shown {
            Shown::Bar(bar) => {
                bar.set_position((t * 1e3) as u64);
                bar.set_message(format!("{t:.1} / {:.1} s", self.end_s));
            }
            Shown::Lines { last } => {
                if t >= *last + LINE_EVERY_S {
                    *last = t;
                    self.line(&format!(
                        "t = {t:.1} s simulated (of ~{:.1} s expected)",
                        self.end_s
                    ));
                }
            }
        }
    }

    /// The run ended at `t` s of simulated time.
    pub fn finish(self, t: f64) {
        match &self.shown {
            Shown::Bar(bar) => bar.finish_and_clear(),
            Shown::Lines { .. } => self.line(&format!("ended at t = {t:.1} s simulated")),
        }
    }

    fn line(&self, what: &str) {
        // Progress is best effort: a closed standard error does not stop the run.
        let _ = writeln!(
            std::io::stderr().lock(),
            "{}: {what} ({:.1} s wall)",
            self.label,
            self.started.elapsed().as_secs_f64()
        );
    }
}
