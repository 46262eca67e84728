//! The `gaitmix` command-line tool. One file per subcommand in `src/commands/`.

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
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Model(args) => commands::model::run(&args),
    }
}
