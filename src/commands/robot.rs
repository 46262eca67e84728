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
    /// Write the first guess without building and checking its pattern library (by default the
    /// step limits are shrunk from the guess until the library builds and keeps `verify`'s
    /// bounds on both feet: seconds to minutes).
    #[arg(long)]
    no_search: bool,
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
    super::refuse_input(&out, std::slice::from_ref(&args.urdf))?;
    if out.exists() && !args.force {
        anyhow::bail!(
            "{} exists; give --force to overwrite it, or --out elsewhere",
            out.display()
        );
    }
    let dir = out.parent().unwrap_or(std::path::Path::new("."));
    let mut p = gaitmix::robots::init::propose(&args.urdf, dir)
        .with_context(|| format!("proposing a robot.toml for {}", args.urdf.display()))?;
    let mut searched = None;
    if !args.no_search {
        let (q, found) = search(&args.urdf, dir, p)?;
        p = q;
        searched = Some(found);
    }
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
    match searched {
        None => outln!(
            "next: check the GUESSED values, then `gaitmix build-patterns --robot {} --out DIR` (it fits the grid to the robot)",
            out.display()
        )?,
        Some(Ok(found)) => {
            if let Some(why) = &found.guess_failed {
                outln!(
                    "NOTE: the first guess does not build ({why}); the timing and posture above are what the search found instead"
                )?;
            }
            let turning = if found.turn_reach < 1.0 {
                format!(
                    ", turning steps to any footprint within {:.0} % of the step limits",
                    found.turn_reach * 100.0
                )
            } else {
                String::new()
            };
            let mirrored = if m.asymmetry().is_none() {
                " (the right foot's as the mirror image of the left's)"
            } else {
                ""
            };
            outln!(
                "checked: its library builds ({:.1} s; grid {:.0} mm forward, {:.0} mm sideward{turning}) and keeps `verify`'s bounds on both feet{mirrored} at a {SEARCH_GRID} x {SEARCH_GRID} grid (worst cell: mean {:.3} mm, max {:.3} mm)",
                found.build_s,
                found.forward * 1e3,
                found.sideward * 1e3,
                found.worst_avg * 1e3,
                found.worst_max * 1e3,
            )?;
            // The balancer moves the torso by its offset: a joint that the patterns leave near
            // its limit leaves it less room than its largest offset (about the joint margin
            // times the torso's height above the soles, for a hip joint).
            let room = found.joint_margin * m.params.torso_height;
            if let Some(b) = &loaded.balancer
                && room < b.max_offset
            {
                outln!(
                    "WARNING: the patterns leave a leg joint only {:.2} deg from its limit, about {:.0} mm of torso travel at this height, less than the balancer's largest offset ({:.0} mm): where the balancer moves the torso further, the legs' IK fails; a gentler [balancer] gain keeps the offset smaller (docs/results.md, Published robots)",
                    found.joint_margin.to_degrees(),
                    room * 1e3,
                    b.max_offset * 1e3
                )?;
            }
            outln!(
                "next: check the GUESSED values, then `gaitmix build-patterns --robot {} --out DIR`",
                out.display()
            )?
        }
        Some(Err(why)) => outln!(
            "WARNING: the robot.toml written is the first guess: {why}\n(the fixes the builder names are the robot's to choose: they change what it can do)"
        )?,
    }
    Ok(())
}

/// Grid points per axis of the sweeps `robot init` checks a proposal with (the domain's corners,
/// where the mixture errs most, are always among them).
const SEARCH_GRID: usize = 4;

/// Degrees between the turning angles of those sweeps.
const SEARCH_ANGLE_STEP: usize = 10;

/// Each try of `robot init`'s search shrinks the step limits by this factor ...
const REACH_STEP: f64 = 0.9;

/// ... down to this share of the guess.
const MIN_REACH: f64 = 0.5;

/// What `robot init`'s search found.
struct Found {
    /// Why the first guess did not build, when the search chose other timing or posture.
    guess_failed: Option<String>,
    /// The smallest distance of any pattern's leg joint from its limit, rad.
    joint_margin: f64,
    build_s: f64,
    forward: f64,
    sideward: f64,
    /// A turning step's reach as a share of the step limits (1: the same).
    turn_reach: f64,
    worst_avg: f64,
    worst_max: f64,
}

/// The timings `robot init` tries when the first guess's library does not build at the
/// robot's natural stance: normal step time as a share of the guess, double support and the
/// start and stop steps as shares of the normal step (`gaitmix_robots::init::Choices`). Quicker
/// steps sway the centre of mass less (less hip roll in single support), longer double support
/// and start steps move the ZMP between the soles more gently.
const PACES: [f64; 6] = [1.0, 0.8, 0.65, 0.6, 0.55, 0.45];
const DOUBLE_SUPPORTS: [f64; 3] = [0.2, 0.3, 0.4];
const START_STOPS: [f64; 2] = [1.2, 1.5];

/// The postures `robot init` tries, in order, when no timing builds on the one before: the
/// torso's drop below straight legs (a share of the hip-to-ankle length) and the proposed sole
/// frame's move towards the other foot (a share of the sole's half width;
/// `gaitmix_robots::init::Choices`). The first is the guess. The second is for hips short of
/// adduction (Fourier GR1T2: 5.2 degrees): straighter legs carry the pelvis further over the
/// stance foot within the hip's range, and a single-support ZMP nearer the inner edge asks the
/// centre of mass to sway less.
const POSTURES: [(f64, f64); 2] = [(0.06, 0.0), (0.03, 0.6)];

/// `robot init`'s search: first a timing whose library builds (the guess, else the one of
/// [`PACES`] x [`DOUBLE_SUPPORTS`] x [`START_STOPS`] whose fitted grid is largest), then the
/// largest step limits, from that grid down by [`REACH_STEP`] to [`MIN_REACH`], whose library
/// keeps `verify`'s bounds on both feet (the paper's checks and every sweep cell, on a
/// [`SEARCH_GRID`] grid). The proposal it lands on, or the first guess and why nothing helps.
fn search(
    urdf: &std::path::Path,
    dir: &std::path::Path,
    first: gaitmix::robots::init::Proposal,
) -> anyhow::Result<(gaitmix::robots::init::Proposal, Result<Found, String>)> {
    use gaitmix::robots::init::{Choices, propose_with};
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    // 1. A timing that builds.
    let mut choices = Choices::default();
    let mut guess_failed = None;
    eprintln!("robot init: building the library of the first guess ...");
    let (mut fitted, mut build_s) = match build(&first, threads) {
        (Ok(f), t) => (f, t),
        (Err(e), _) => {
            eprintln!(
                "  it does not build: {e}\nrobot init: trying quicker steps, longer double support, then a straighter posture ..."
            );
            guess_failed = Some(e.to_string());
            let mut best: Option<(Choices, gaitmix::patterns::fit::Fitted, f64)> = None;
            let mut tried = 0;
            for (torso_drop, sole_inset) in POSTURES {
                for pace in PACES {
                    for double_support in DOUBLE_SUPPORTS {
                        for start_stop in START_STOPS {
                            let c = Choices {
                                pace,
                                double_support,
                                start_stop,
                                torso_drop,
                                sole_inset,
                                ..Choices::default()
                            };
                            if c == Choices::default() {
                                continue;
                            }
                            tried += 1;
                            let p = propose_with(urdf, dir, &c)?;
                            match build(&p, threads) {
                                (Ok(f), t) => {
                                    let area = f.grid.x * f.grid.y;
                                    eprintln!(
                                        "  torso {:.0} mm, sole frame {:.0} % inwards, step {:.0} ms, double support {:.0} %, start/stop x{start_stop}: builds on a grid of {:.0} x {:.0} mm",
                                        p.robot.model.params.torso_height * 1e3,
                                        sole_inset * 100.0,
                                        p.robot.model.params.normal_step * 1e3,
                                        double_support * 100.0,
                                        f.grid.x * 1e3,
                                        f.grid.y * 1e3
                                    );
                                    if best
                                        .as_ref()
                                        .is_none_or(|(_, b, _)| area > b.grid.x * b.grid.y)
                                    {
                                        best = Some((c, f, t));
                                    }
                                }
                                // Stepping, starting or stopping in place fails: no grid
                                // helps (`build_fitted` builds those first and stops, in
                                // seconds). Most timings that fail fail there; not listed.
                                (Err(gaitmix::patterns::fit::FitError::NotTheGrid { .. }), _) => {}
                                (Err(e), _) => eprintln!(
                                    "  torso {:.0} mm, sole frame {:.0} % inwards, step {:.0} ms, double support {:.0} %, start/stop x{start_stop}: {e}",
                                    p.robot.model.params.torso_height * 1e3,
                                    sole_inset * 100.0,
                                    p.robot.model.params.normal_step * 1e3,
                                    double_support * 100.0,
                                ),
                            }
                        }
                    }
                }
                // A later posture is only for a robot on which this one builds nothing.
                if best.is_some() {
                    break;
                }
            }
            match best {
                Some((c, f, t)) => {
                    choices = c;
                    (f, t)
                }
                None => {
                    return Ok((
                        first,
                        Err(format!(
                            "the first guess's library does not build ({e}), and none of the {tried} other postures and timings tried ({} postures, {} step times, {} double supports, {} start and stop steps) builds either",
                            POSTURES.len(),
                            PACES.len(),
                            DOUBLE_SUPPORTS.len(),
                            START_STOPS.len()
                        )),
                    ));
                }
            }
        }
    };
    if fitted.grid != fitted.requested {
        let g = fitted.grid;
        choices.fitted = Some([g.x, g.y, g.turn_stride]);
    }
    // 2. The largest reach that keeps verify's bounds.
    let mut last_why = String::new();
    while choices.reach >= MIN_REACH - 1e-9 {
        let p = propose_with(urdf, dir, &choices)?;
        if choices.reach < 1.0 {
            eprintln!(
                "robot init: building at {:.0} % of those step limits ...",
                choices.reach * 100.0
            );
            match build(&p, threads) {
                (Ok(f), t) => (fitted, build_s) = (f, t),
                (Err(e), _) => {
                    last_why = e.to_string();
                    choices.reach *= REACH_STEP;
                    continue;
                }
            }
        }
        eprintln!("robot init: checking the library against verify's bounds ...");
        let all = domain_misses(&p.robot.model, &fitted, threads, &|_| true)?;
        let found = |p, turning: &Misses, turn_reach: f64| {
            let g = fitted.grid;
            let joint_margin = fitted
                .library
                .patterns
                .iter()
                .map(|b| b.eval.min_joint_margin)
                .fold(f64::INFINITY, f64::min);
            Ok((
                p,
                Ok(Found {
                    guess_failed: guess_failed.clone(),
                    joint_margin,
                    build_s,
                    forward: g.x,
                    sideward: g.y,
                    turn_reach,
                    worst_avg: all.worst_other.0.max(turning.worst_turning.0),
                    worst_max: all.worst_other.1.max(turning.worst_turning.1),
                }),
            ))
        };
        if all.bad.is_empty() {
            return found(p, &all, 1.0);
        }
        // 3. Where only turning steps to any footprint miss, their own reach shrinks instead
        // (the same library: it does not depend on it), down to MIN_REACH of the step limits,
        // while that helps: when a smaller reach leaves as many cells beyond the bounds and a
        // worst cell no better, the misses are not at the domain's edge and no reach helps.
        if all.bad.iter().all(|b| b.turning) {
            let mut why = all.bad_summary();
            eprintln!("  {why}");
            let mut before = (all.bad.len(), all.worst_turning.0);
            while choices.turn_reach * REACH_STEP >= MIN_REACH - 1e-9 {
                choices.turn_reach *= REACH_STEP;
                let p = propose_with(urdf, dir, &choices)?;
                eprintln!(
                    "robot init: checking turning steps to any footprint at {:.0} % of the step limits ...",
                    choices.turn_reach * 100.0
                );
                let any = gaitmix::patterns::verify::ANY_FOOTPRINT;
                let turning =
                    domain_misses(&p.robot.model, &fitted, threads, &|n| n.contains(any))?;
                if turning.bad.is_empty() {
                    return found(p, &turning, choices.turn_reach);
                }
                why = turning.bad_summary();
                eprintln!("  {why}");
                let now = (turning.bad.len(), turning.worst_turning.0);
                if now.0 >= before.0 && now.1 >= before.1 {
                    eprintln!(
                        "  a smaller turning reach does not help (the worst cell mean {:.2} mm, was {:.2})",
                        now.1 * 1e3,
                        before.1 * 1e3
                    );
                    break;
                }
                before = now;
            }
            last_why = why;
            choices.turn_reach = 1.0;
        } else {
            last_why = all.bad_summary();
            eprintln!("  {last_why}");
        }
        choices.reach *= REACH_STEP;
    }
    Ok((
        first,
        Err(format!(
            "no step limits down to {:.0} % of the fitted grid keep verify's bounds: {last_why}",
            MIN_REACH * 100.0
        )),
    ))
}

/// The proposal's pattern library built (its grid fitted), and the seconds it took.
fn build(
    p: &gaitmix::robots::init::Proposal,
    threads: usize,
) -> (
    Result<gaitmix::patterns::fit::Fitted, gaitmix::patterns::fit::FitError>,
    f64,
) {
    let settings = gaitmix::patterns::build::Settings::for_robot(&p.robot);
    let t0 = std::time::Instant::now();
    let r = gaitmix::patterns::fit::build_fitted(
        &p.robot.model,
        &settings,
        threads,
        false,
        &|_, _, _, _| {},
    );
    (r, t0.elapsed().as_secs_f64())
}

/// A check of `verify` a library misses.
struct Miss {
    /// What and where, with the cell's errors.
    what: String,
    /// A cell of a sweep of turning steps to any footprint (a turning step's own reach).
    turning: bool,
}

/// The checks of `verify` a library misses, and the worst cells' mean and largest errors
/// (turning steps to any footprint apart from the others).
struct Misses {
    bad: Vec<Miss>,
    worst_turning: (f64, f64),
    worst_other: (f64, f64),
}

impl Misses {
    fn bad_summary(&self) -> String {
        format!(
            "{} cell(s) beyond verify's bounds, e.g. {}",
            self.bad.len(),
            self.bad.first().map_or("", |b| b.what.as_str())
        )
    }
}

/// The checks of `verify` that a library misses (the paper's checks on both feet and every
/// cell of the sweeps on a [`SEARCH_GRID`] grid), of the sweeps whose name `keep` accepts
/// (the paper's checks when it accepts every name).
fn domain_misses(
    m: &gaitmix::core::model::RobotModel,
    fitted: &gaitmix::patterns::fit::Fitted,
    threads: usize,
    keep: &dyn Fn(&str) -> bool,
) -> anyhow::Result<Misses> {
    use gaitmix::patterns::verify::{
        ANY_FOOTPRINT, RIGHT_FOOT, check_within_bounds, paper_checks, sweeps_where,
    };
    let lib = &fitted.library;
    let bytes = gaitmix::patterns::library::encode(
        &lib.patterns,
        m.hash(),
        m.params.sample_period,
        &lib.constants,
    );
    let mut out = Misses {
        bad: Vec::new(),
        worst_turning: (0.0, 0.0),
        worst_other: (0.0, 0.0),
    };
    // A robot that is its own mirror image walks its right-foot steps as the mirror images of
    // its left-foot patterns on a mirrored body (Section 6.2; to `SYMMETRY_TOLERANCE`, 1 um):
    // every right-foot check gives its left-foot twin's errors, so only the left foot's are
    // evaluated. `verify` itself evaluates both.
    let both_feet = m.asymmetry().is_some();
    let feet: &[gaitmix::core::model::Side] = if both_feet {
        &gaitmix::core::model::Side::BOTH
    } else {
        &[gaitmix::core::model::Side::Left]
    };
    let keep = |name: &str| keep(name) && (both_feet || !name.starts_with(RIGHT_FOOT));
    if keep("") {
        for &side in feet {
            for e in paper_checks(m, &bytes, side)? {
                if !check_within_bounds(&e) {
                    out.bad.push(Miss {
                        what: format!("{side:?} foot: a check of the paper"),
                        turning: false,
                    });
                }
            }
        }
    }
    let sweeps = sweeps_where(
        m,
        &bytes,
        &[],
        SEARCH_GRID,
        SEARCH_ANGLE_STEP,
        threads,
        &keep,
    )?;
    for s in sweeps {
        let turning = s.name.contains(ANY_FOOTPRINT);
        for c in &s.cells {
            let w = if turning {
                &mut out.worst_turning
            } else {
                &mut out.worst_other
            };
            *w = (w.0.max(c.eval.avg), w.1.max(c.eval.max));
            if !c.within_bounds() {
                out.bad.push(Miss {
                    what: format!(
                        "{} {}: mean {:.2} mm, max {:.2} mm",
                        s.name,
                        c.label,
                        c.eval.avg * 1e3,
                        c.eval.max * 1e3
                    ),
                    turning,
                });
            }
        }
    }
    Ok(out)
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
