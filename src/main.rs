//! The `gaitmix` command-line tool. One file per subcommand in `src/commands/`.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod commands;

/// gaitmix: online humanoid walking control by footprint specification.
#[derive(Parser)]
#[command(name = "gaitmix", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Print a robot's summary: mass, height, DOF, CoM at the nominal walking posture.
    Model(commands::model::Args),
    /// Build a robot's typical-pattern library (Sections 4.1, 4.2, 6.2 of the paper).
    BuildPatterns(commands::build_patterns::Args),
    /// Run a step sequence or joystick timeline through the walking pattern generator.
    Run(commands::run::Args),
    /// Reproduce the paper's mixture checks and sweep the footprint domain (whole-body ZMP).
    Verify(commands::verify::Args),
    /// The demo: a Figure 9-like joystick walk on the simulated robot, logged to demo.mcap.
    Demo(commands::sim::DemoArgs),
    /// Run a scenario (the `run` format) on the simulated robot.
    Sim(commands::sim::ScenarioArgs),
    /// Run one module of Figure 8 as its own process (iceoryx2 shared memory).
    Node(commands::node::Args),
    /// Run every module of Figure 8 as its own child process, lockstep or real time.
    Launch(commands::launch::Args),
    /// Draw a simulated walk from its MCAP log as SVG (footprints, torso, ZMP).
    Plot(commands::plot::Args),
    /// Work with a built pattern library.
    #[command(subcommand)]
    Patterns(commands::patterns::Command),
    /// Make a robot.toml for a new robot.
    #[command(subcommand)]
    Robot(commands::robot::Command),
    /// Work with MCAP logs (recover a killed run's log).
    #[command(subcommand)]
    Log(commands::log::Command),
}

/// Exit codes: 0 success; 1 an error (the message says which input and what is wrong); 2 a
/// command line clap refuses; 128 + N a run that signal N stopped (its log finished).
fn main() -> ExitCode {
    // A closed pipe (`gaitmix patterns inspect DIR | head`) ends the process as it does any Unix
    // tool, instead of making println! panic. Rust starts programs with SIGPIPE ignored.
    #[cfg(unix)]
    // SAFETY: called first thing in main, before any thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Model(args) => commands::model::run(&args),
        Command::BuildPatterns(args) => commands::build_patterns::run(&args),
        Command::Patterns(cmd) => commands::patterns::run(&cmd),
        Command::Run(args) => commands::run::run(&args),
        Command::Demo(args) => commands::sim::demo(&args),
        Command::Sim(args) => commands::sim::sim(&args),
        Command::Verify(args) => commands::verify::run(&args),
        Command::Plot(args) => commands::plot::run(&args),
        Command::Robot(cmd) => commands::robot::run(&cmd),
        Command::Log(cmd) => commands::log::run(&cmd),
        Command::Node(args) => commands::node::run(&args),
        Command::Launch(args) => commands::launch::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(i) = e.downcast_ref::<commands::interrupt::Interrupted>() {
                eprintln!("{i}");
                return ExitCode::from(i.exit_code());
            }
            if let Some(r) = e.downcast_ref::<commands::SomeRefused>() {
                eprintln!("{r}");
                return ExitCode::from(commands::SomeRefused::EXIT_CODE);
            }
            eprintln!("Error: {}", error_report(&e));
            ExitCode::FAILURE
        }
    }
}

/// An error and its causes as `fn main() -> anyhow::Result<()>` prints them, without the
/// backtrace anyhow adds when `RUST_BACKTRACE` is set in the user's shell: a CLI error is about
/// the input, and the stack of the program that read it says nothing to whoever gave it.
/// An error's text with every line cut to [`MAX_ERROR_LINE`] characters: a parser quoting its
/// input line quotes all of it (a 20 MB string in a scenario made 120 MB of error text).
fn shorten(text: &str) -> String {
    text.lines()
        .map(|l| match l.char_indices().nth(MAX_ERROR_LINE) {
            Some((cut, _)) => format!("{}… ({} more bytes)", &l[..cut], l.len() - cut),
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The longest line of an error the CLI prints, in characters.
const MAX_ERROR_LINE: usize = 300;

fn error_report(e: &anyhow::Error) -> String {
    let mut out = shorten(&e.to_string());
    let causes: Vec<String> = e.chain().skip(1).map(|c| shorten(&c.to_string())).collect();
    match causes.as_slice() {
        [] => {}
        [one] => out.push_str(&format!("\n\nCaused by:\n    {one}")),
        many => {
            out.push_str("\n\nCaused by:");
            for (i, c) in many.iter().enumerate() {
                out.push_str(&format!("\n    {i}: {c}"));
            }
        }
    }
    out
}
