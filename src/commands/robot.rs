//! `gaitmix robot init URDF`: a first robot.toml for a humanoid URDF, with what was read off the
//! URDF and what was guessed (`gaitmix_robots::init`; docs/robot.md explains every key).
//! `gaitmix robot push-bound`: the pendulum's bound on what stepping can add to the push a
//! robot survives (`gaitmix_mixer::push_bound`).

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
    /// The most stepping can add to the push the balancer alone holds, from the linear inverted
    /// pendulum of the robot's mass and centre of mass, its step limits and its step timing
    /// (normal step, double support, quickest pace family): per direction, for a push at the
    /// worst moment of a step and for a foot that could lift at once; with --balancer-n, what
    /// that makes of the ratio stepping / balancer alone.
    PushBound(PushBoundArgs),
    /// Write a copy of a URDF whose meshes are binary STL files on absolute paths, for tools
    /// that read neither package:// nor COLLADA (MuJoCo).
    ExportUrdf(super::robot_export::Args),
}

/// Arguments of `gaitmix robot push-bound`.
#[derive(clap::Args)]
pub struct PushBoundArgs {
    /// robot.toml of the robot (default: the built-in H6).
    #[arg(long)]
    robot: Option<PathBuf>,
    /// How long the push lasts, s.
    #[arg(long, default_value_t = 0.1)]
    push_s: f64,
    /// The largest push the balancer alone survives, N (measured, e.g. by
    /// `examples/push_sweep.py --modes balancer`).
    #[arg(long)]
    balancer_n: Option<f64>,
    /// The smallest push the balancer alone falls to, N (the balancer's true limit lies below
    /// it); default: --balancer-n.
    #[arg(long)]
    balancer_fails_n: Option<f64>,
    /// What if every step could reach this far, mm, sideways too (default: from the step limits
    /// of robot.toml, `RobotBound::reach`).
    #[arg(long)]
    reach_mm: Option<f64>,
    /// What if the quickest step took this long, s, its phases scaled from the normal step's
    /// (default: the shortest of robot.toml's normal step and `[patterns] step_times_ms`).
    #[arg(long)]
    quick_s: Option<f64>,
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
        Command::PushBound(args) => push_bound(args),
        Command::ExportUrdf(args) => super::robot_export::run(args),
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
    gaitmix::output::write_file(&out, p.toml.as_bytes())
        .with_context(|| format!("writing {}", out.display()))?;
    // What was written loads from where it was written (the URDF path is relative to it).
    let loaded = gaitmix::core::load::load_robot(&out)
        .with_context(|| format!("loading the written {}", out.display()))?;
    let m = &loaded.model;
    outln!(
        "wrote {}: {} ({:.1} kg, {} joints), loads",
        out.display(),
        m.name,
        m.total_mass(),
        m.n_q()
    )?;
    for n in &p.notes {
        outln!("  {n}")?;
    }
    match m.asymmetry() {
        None => outln!("  the robot is its own mirror image")?,
        Some(a) => outln!("  not its own mirror image ({a}): right-foot patterns will be built")?,
    }
    outln!(
        "next: check the GUESSED values, then `gaitmix build-patterns --robot {} --out DIR` (it fits the grid to the robot)",
        out.display()
    )?;
    Ok(())
}

fn push_bound(args: &PushBoundArgs) -> anyhow::Result<()> {
    use gaitmix::mixer::push_bound::RobotBound;

    let push_s = super::check_range("--push-s", args.push_s, 1e-3, 10.0)?;
    let held = args
        .balancer_n
        .map(|f| super::check_range("--balancer-n", f, 1e-3, 1e6))
        .transpose()?;
    let fails = match args.balancer_fails_n {
        None => held,
        Some(f) => {
            let f = super::check_range("--balancer-fails-n", f, 1e-3, 1e6)?;
            match held {
                None => anyhow::bail!("--balancer-fails-n needs --balancer-n"),
                Some(h) if f < h => anyhow::bail!(
                    "--balancer-fails-n {f} is below --balancer-n {h}: the balancer cannot fall to a smaller push than one it survives"
                ),
                Some(_) => Some(f),
            }
        }
    };
    let robot = super::load_robot(args.robot.as_deref())?;
    let mut rb = RobotBound::new(&robot, push_s).context("the robot's pendulum")?;
    if let Some(t) = args.quick_s {
        rb = rb.with_quick(super::check_range("--quick-s", t, 0.01, rb.normal)?);
    }
    let reach_override = args
        .reach_mm
        .map(|r| super::check_range("--reach-mm", r, 0.0, 1e4).map(|r| r * 1e-3))
        .transpose()?;
    let (worst, swing) = (rb.worst_touchdown(), rb.swing());
    let b = rb.pendulum_reaching(reach_override.unwrap_or(rb.reach[0]));
    outln!(
        "{}: {:.1} kg, centre of mass {:.0} mm up (nominal posture): omega = {:.2} /s; a {:.2} s push",
        robot.model.name,
        b.mass,
        b.height * 1e3,
        b.omega(),
        push_s
    )?;
    outln!(
        "steps of {:.2} s with {:.2} s of double support, the quickest pace {:.2} s: the first touchdown after a push comes {:.2} s later at worst (a push just after a touchdown), {:.2} s if a foot lifted at the push",
        rb.normal,
        rb.double_support,
        rb.quick,
        worst,
        swing
    )?;
    outln!()?;
    outln!(
        "{:<10} {:>8} {:>14} {:>14}{}",
        "direction",
        "reach mm",
        "+N worst time",
        "+N lift now",
        if held.is_some() {
            "   stepping <= N   ratio <=   2x needs a touchdown within"
        } else {
            ""
        }
    )?;
    for (name, reach) in [
        ("forward", rb.reach[0]),
        ("backward", rb.reach[1]),
        ("sideward", rb.reach[2]),
    ] {
        let b = rb.pendulum_reaching(reach_override.unwrap_or(reach));
        let (at_worst, at_once) = (b.extra_force(worst), b.extra_force(swing));
        let mut line = format!(
            "{name:<10} {:>8.0} {at_worst:>14.1} {at_once:>14.1}",
            b.reach * 1e3
        );
        if let (Some(h), Some(f)) = (held, fails) {
            let most = f + at_worst;
            let want = 2.0 * h - f;
            let needs = match b.landing_for(want) {
                _ if want <= 0.0 => "no step".to_string(),
                Some(t) => format!("{t:.3} s"),
                None => "none will do".to_string(),
            };
            line += &format!("   {most:>14.0}   {:>8.2}   {needs:>12}", most / h);
        }
        outln!("{line}")?;
    }
    outln!()?;
    outln!("first touchdown and what stepping adds forward, by when in a step the push starts:")?;
    let n = (rb.normal / 0.1).round().max(1.0) as usize;
    for i in 0..n {
        let phase = i as f64 * rb.normal / n as f64;
        let tau = rb.touchdown(phase);
        outln!(
            "  {phase:>5.2} s into the step: touchdown {tau:.2} s later, +{:.1} N",
            b.extra_force(tau)
        )?;
    }
    outln!()?;
    outln!(
        "The bound favours stepping: the centre of pressure at the sole's edge at once, every step at the limit in the push's direction, no swing dynamics (gaitmix_mixer::push_bound)."
    )?;
    if held.is_some() {
        outln!(
            "stepping <= N: the balancer's first failing force plus what stepping adds at the worst time; ratio: that over the balancer's largest survived push; 2x needs: the latest first touchdown for twice it."
        )?;
    }
    Ok(())
}
