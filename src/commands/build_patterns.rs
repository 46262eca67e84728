//! `gaitmix build-patterns`: builds a robot's typical-pattern library offline and writes it with
//! its manifest.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use gaitmix_patterns::build::Settings;
use gaitmix_patterns::fit::build_fitted;
use gaitmix_patterns::library::{LIBRARY_FILE, MANIFEST_FILE, encode, manifest, write_atomic};
use indicatif::{ProgressBar, ProgressStyle};

/// Arguments of `gaitmix build-patterns`.
#[derive(clap::Args)]
pub struct Args {
    /// The robot's robot.toml; the built-in H6 when omitted.
    #[arg(long)]
    robot: Option<PathBuf>,
    /// Output folder (library.gmp and manifest.toml are written into it).
    #[arg(long, default_value = "patterns/h6")]
    out: PathBuf,
    /// Worker threads (default: the machine's cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Write the library even when patterns miss the quality bounds (ZMP margin, joint margin,
    /// ZMP error), instead of shrinking the grid's corners for them; the misses are listed.
    #[arg(long)]
    allow_quality_misses: bool,
}

/// Builds and writes the library.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = gaitmix::robots::load(args.robot.as_deref()).context("loading the robot")?;
    let model = &robot.model;
    let settings = Settings::for_robot(&robot);
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let models = gaitmix_patterns::build::Models::of(model).context("the robot's mirror image")?;
    if let Some(a) = &models.asymmetry {
        println!(
            "{} is not its own mirror image ({a}): building right-foot patterns too",
            model.name
        );
    }
    let total = models.catalogue(&settings.grid).len();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} building patterns [{bar:40}] {pos}/{len} {msg} ({elapsed})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let t0 = Instant::now();
    let fitted = build_fitted(
        model,
        &settings,
        threads,
        args.allow_quality_misses,
        &|attempt, done, _, name| {
            bar.set_position(done as u64);
            bar.set_message(if attempt > 1 {
                format!("(attempt {attempt}) {name}")
            } else {
                name.to_string()
            });
        },
    )
    .context("building the pattern library")?;
    bar.finish_and_clear();
    let lib = &fitted.library;
    let elapsed = t0.elapsed();
    let dt = model.params.sample_period;
    let hash = model.hash();
    let bytes = encode(&lib.patterns, hash, dt, &lib.constants);
    let man = manifest(model.name.as_str(), hash, dt, &lib.constants, &lib.patterns);
    let man_text = toml::to_string(&man).context("serialising the manifest")?;
    write_atomic(&args.out.join(LIBRARY_FILE), &bytes)
        .with_context(|| format!("writing {}", args.out.display()))?;
    write_atomic(&args.out.join(MANIFEST_FILE), man_text.as_bytes())
        .with_context(|| format!("writing {}", args.out.display()))?;
    let worst_avg = lib.patterns.iter().map(|b| b.eval.avg).fold(0.0, f64::max);
    let worst_max = lib.patterns.iter().map(|b| b.eval.max).fold(0.0, f64::max);
    let min_zmp = lib
        .patterns
        .iter()
        .map(|b| b.eval.min_zmp_margin)
        .fold(f64::INFINITY, f64::min);
    let min_joint = lib
        .patterns
        .iter()
        .map(|b| b.eval.min_joint_margin)
        .fold(f64::INFINITY, f64::min);
    let k = &lib.constants;
    println!(
        "built {} patterns for {} in {:.2} s on {threads} thread(s) -> {} ({:.1} MB)",
        lib.patterns.len(),
        model.name,
        elapsed.as_secs_f64(),
        args.out.join(LIBRARY_FILE).display(),
        bytes.len() as f64 / 1e6
    );
    println!(
        "constants: x_T {:+.3} mm, K_x {:.4} 1/s, K_y {:.4} 1/s, V_y {:+.3} mm/s, z_c {:.1} mm",
        k.x_t * 1e3,
        k.k_x,
        k.k_y,
        k.v_y * 1e3,
        k.z_c * 1e3
    );
    println!(
        "whole-body ZMP error: worst average {:.5} mm, worst maximum {:.5} mm; min ZMP margin {:.1} mm; min joint margin {:.2} deg",
        worst_avg * 1e3,
        worst_max * 1e3,
        min_zmp * 1e3,
        min_joint.to_degrees()
    );
    let (g, r) = (&fitted.grid, &fitted.requested);
    println!(
        "grid: forward {:.0} mm, sideward {:.0} mm, turning stride {:.0} mm ({} attempt(s))",
        g.x * 1e3,
        g.y * 1e3,
        g.turn_stride * 1e3,
        fitted.attempts
    );
    for s in &fitted.shrinks {
        println!(
            "  {} {:.0} -> {:.0} mm: {}: {}",
            s.axis.key(),
            s.from * 1e3,
            s.to * 1e3,
            s.pattern,
            s.reason
        );
    }
    if g != r {
        println!(
            "the grid was fitted: put `[patterns] forward_mm = {:.0}`, `sideward_mm = {:.0}`, `turn_stride_mm = {:.0}` in robot.toml to build it at once",
            g.x * 1e3,
            g.y * 1e3,
            g.turn_stride * 1e3
        );
    }
    for (name, m) in &fitted.misses {
        eprintln!("warning: {name} misses the quality bounds: {m}");
    }
    Ok(())
}
