//! `gaitmix robot init URDF`: a first robot.toml for a humanoid URDF, with what was read off the
//! URDF and what was guessed (`gaitmix_robots::init`; docs/robot.md explains every key).

use std::path::PathBuf;

use anyhow::Context;

/// `gaitmix robot ...`.
#[derive(clap::Subcommand)]
pub enum Command {
    /// Propose a robot.toml for a humanoid URDF: finds the two six-joint leg chains, the sole
    /// frames (or proposes them from the foot geometry), the load cells and the sole rectangle;
    /// guesses the posture, limits, timing and gains from the leg length and the mass; prints
    /// every guess. The result loads; check it, then `gaitmix build-patterns --robot`.
    Init(InitArgs),
}

/// Arguments of `gaitmix robot init`.
#[derive(clap::Args)]
pub struct InitArgs {
    /// The robot's URDF.
    urdf: PathBuf,
    /// Where to write the robot.toml (default: robot.toml beside the URDF). An existing file is
    /// not overwritten unless --force.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Overwrite an existing robot.toml.
    #[arg(long)]
    force: bool,
}

/// Runs `gaitmix robot`.
pub fn run(cmd: &Command) -> anyhow::Result<()> {
    match cmd {
        Command::Init(args) => init(args),
    }
}

fn init(args: &InitArgs) -> anyhow::Result<()> {
    let out = args.out.clone().unwrap_or_else(|| {
        args.urdf
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join("robot.toml")
    });
    if out.exists() && !args.force {
        anyhow::bail!(
            "{} exists; give --force to overwrite it, or --out elsewhere",
            out.display()
        );
    }
    let dir = out.parent().unwrap_or(std::path::Path::new("."));
    let p = gaitmix::robots::init::propose(&args.urdf, dir)
        .with_context(|| format!("proposing a robot.toml for {}", args.urdf.display()))?;
    gaitmix_patterns::library::write_atomic(&out, p.toml.as_bytes())
        .with_context(|| format!("writing {}", out.display()))?;
    // What was written loads from where it was written (the URDF path is relative to it).
    let loaded = gaitmix::core::load::load_robot(&out)
        .with_context(|| format!("loading the written {}", out.display()))?;
    let m = &loaded.model;
    println!(
        "wrote {}: {} ({:.1} kg, {} joints), loads",
        out.display(),
        m.name,
        m.total_mass(),
        m.n_q()
    );
    for n in &p.notes {
        println!("  {n}");
    }
    match m.asymmetry() {
        None => println!("  the robot is its own mirror image"),
        Some(a) => println!("  not its own mirror image ({a}): right-foot patterns will be built"),
    }
    println!(
        "next: check the GUESSED values, then `gaitmix build-patterns --robot {} --out DIR` (it fits the grid to the robot)",
        out.display()
    );
    Ok(())
}
