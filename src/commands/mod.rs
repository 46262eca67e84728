//! Subcommands of the `gaitmix` CLI, and what they share: printing that fails instead of
//! panicking ([`outln!`]), the checks of numeric arguments, the time limit of a walk.
//!
//! **Time limits.** `run` and `sim` play a scenario for at most `--max-s` seconds. Without
//! `--max-s`, a scenario whose walk may be longer than the command's default limit (its
//! [`Scenario::duration_bound`]: a step per footprint of the longest step time, or of its own
//! `step_ms`, plus the stopping steps) is refused before anything runs, and so is a timeline
//! whose last input never stops the walk; with `--max-s`, the walk is cut there deliberately
//! and the command warns on standard error when it was. A walk is never cut without a word.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use gaitmix::core::model::RobotParams;
use gaitmix::mixer::scenario::Scenario;

/// `println!` that returns an error instead of panicking when standard output cannot be
/// written (a full disk, `> /dev/full`). A closed pipe still ends the process by SIGPIPE.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)
            .map_err(|e| anyhow::Error::new(e).context("writing to standard output"))
    }};
}

pub mod build_patterns;
pub mod interrupt;
pub mod launch;
pub mod live;
pub mod log;
pub mod model;
pub mod node;
pub mod patterns;
pub mod plot;
pub mod progress;
pub mod robot;
pub mod robot_export;
pub mod run;
pub mod sim;
pub mod sim_args;
pub mod table;
pub mod verify;

/// The robot of `--robot PATH` (its robot.toml), or the built-in H6; an error names which.
pub fn load_robot(path: Option<&Path>) -> anyhow::Result<gaitmix::core::load::LoadedRobot> {
    gaitmix::robots::load(path).with_context(|| match path {
        Some(p) => format!("loading the robot {}", p.display()),
        None => "loading the built-in H6".to_string(),
    })
}

/// The files a command reads, for [`gaitmix::output::refuse_input`]: the robot's robot.toml
/// and URDF (none for the built-in H6), the pattern library (a file, or every file of its
/// folder: the library, its manifest, the pace families) and `others` (a scenario, a log).
pub fn inputs(
    robot_toml: Option<&Path>,
    robot: Option<&gaitmix::core::load::LoadedRobot>,
    library: Option<&Path>,
    others: &[&Path],
) -> Vec<PathBuf> {
    let mut all: Vec<PathBuf> = others.iter().map(|p| p.to_path_buf()).collect();
    if let Some(t) = robot_toml {
        all.push(t.to_path_buf());
        if let Some(r) = robot {
            all.push(r.urdf_path.clone());
        }
    }
    if let Some(lib) = library {
        match std::fs::read_dir(lib) {
            Ok(entries) => all.extend(entries.flatten().map(|e| e.path())),
            Err(_) => all.push(lib.to_path_buf()),
        }
    }
    all
}

/// Refuses an output that is one of the command's `inputs` ([`inputs`]), before any work.
pub fn refuse_input(output: &Path, inputs: &[PathBuf]) -> anyhow::Result<()> {
    gaitmix::output::refuse_input(output, inputs).map_err(Into::into)
}

/// Checks that the value of option `name` is finite and in `[lo, hi]`.
pub fn check_range(name: &str, value: f64, lo: f64, hi: f64) -> anyhow::Result<f64> {
    if !(value.is_finite() && (lo..=hi).contains(&value)) {
        bail!("{name} {value}: must be a number in [{lo}, {hi}]");
    }
    Ok(value)
}

/// The time limit of playing `sc` (from the file `path`), s: `--max-s` as given (in
/// `(0, max]`), or `default` when the walk fits in it (see the module docs).
pub fn time_limit(
    sc: &Scenario,
    path: &Path,
    params: &RobotParams,
    given: Option<f64>,
    default: f64,
    max: f64,
) -> anyhow::Result<f64> {
    if let Some(s) = given {
        if !(s.is_finite() && s > 0.0 && s <= max) {
            bail!("--max-s {s}: must be a number of seconds in (0, {max}]");
        }
        return Ok(s);
    }
    match sc.duration_bound(params) {
        None => bail!(
            "{}: the timeline's last input keeps walking, so the walk never ends; end the \
             timeline with an input in the dead zone (all components 0), or give --max-s to \
             cut the walk there",
            path.display()
        ),
        Some(d) if d > default => bail!(
            "{}: the walk may take up to {:.0} s, longer than the {default} s limit; give \
             --max-s {:.0} (at most {max}) to play it whole, or a smaller --max-s to cut it",
            path.display(),
            d,
            d.ceil()
        ),
        Some(_) => Ok(default),
    }
}

/// A walk that went on without some of its footprints: every output was written and the
/// refusals listed; the process exits with [`SomeRefused::EXIT_CODE`] so that a script notices
/// the walk is not the one commanded.
#[derive(Debug, thiserror::Error)]
#[error("{scenario}: {what} refused (listed above); the walk went on without them")]
pub struct SomeRefused {
    /// The scenario file, as text.
    pub scenario: String,
    /// What was refused: "3 footprint(s)".
    pub what: String,
}

impl SomeRefused {
    /// The exit code of a walk with refused footprints (1 is an error, 2 a bad command line).
    pub const EXIT_CODE: u8 = 3;
}

/// After a walk that played: `Err(SomeRefused)` when the generator refused any footprint.
pub fn check_refused(refused: usize, scenario: &Path) -> anyhow::Result<()> {
    if refused == 0 {
        return Ok(());
    }
    Err(SomeRefused {
        scenario: scenario.display().to_string(),
        what: format!("{refused} footprint(s)"),
    }
    .into())
}

/// After a walk: a cut one is an error unless `--max-s` asked for the limit (then a warning).
pub fn check_cut(cut: bool, path: &Path, limit: f64, given: bool) -> anyhow::Result<()> {
    if !cut {
        return Ok(());
    }
    if given {
        eprintln!(
            "warning: {}: the walk was cut at --max-s {limit} s before the scenario was played",
            path.display()
        );
        Ok(())
    } else {
        bail!(
            "{}: the walk did not end within the {limit} s limit; give --max-s to play it longer",
            path.display()
        )
    }
}

/// Warns when a scenario asks for the natural cadence of a library without pace families: every
/// step then takes the nominal step time (the walk is still valid, but not what was asked).
pub(crate) fn warn_unpaced(
    scenario: impl std::fmt::Display,
    cadence: gaitmix::mixer::planner::Cadence,
    paces: usize,
) {
    if cadence == gaitmix::mixer::planner::Cadence::Natural && paces == 0 {
        eprintln!(
            "warning: {}: cadence = \"natural\", but the pattern library has no pace families \
             (robot.toml [patterns] step_times_ms): every step takes the nominal step time",
            scenario
        );
    }
}
