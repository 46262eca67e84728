//! `gaitmix build-patterns`: builds a robot's typical-pattern library offline and writes it with
//! its manifest.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};
use gaitmix::output::write_file;
use gaitmix_patterns::build::{Settings, pace_file};
use gaitmix_patterns::fit::build_fitted;
use gaitmix_patterns::library::{LIBRARY_FILE, MANIFEST_FILE, encode, manifest};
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
    /// Worker threads, 1 to 1024 (default: the machine's cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Write the library even when patterns miss the quality bounds (ZMP margin, joint margin,
    /// ZMP error), instead of shrinking the grid's corners for them; the misses are listed.
    #[arg(long)]
    allow_quality_misses: bool,
}

/// Largest `--threads`.
const MAX_THREADS: usize = 1024;

/// Builds and writes the library.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = super::load_robot(args.robot.as_deref())?;
    let model = &robot.model;
    let settings = Settings::for_robot(&robot);
    let threads = match args.threads {
        Some(n) if (1..=MAX_THREADS).contains(&n) => n,
        Some(n) => bail!("--threads {n}: must be in [1, {MAX_THREADS}]"),
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let models = gaitmix_patterns::build::Models::of(model).context("the robot's mirror image")?;
    if let Some(a) = &models.asymmetry {
        outln!(
            "{} is not its own mirror image ({a}): building right-foot patterns too",
            model.name
        )?;
    }
    let total = models.catalogue(&settings.grid).len() * (1 + settings.other_paces(model).len());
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
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("making the folder {}", args.out.display()))?;
    write_file(&args.out.join(LIBRARY_FILE), &bytes)
        .with_context(|| format!("writing {}", args.out.display()))?;
    write_file(&args.out.join(MANIFEST_FILE), man_text.as_bytes())
        .with_context(|| format!("writing {}", args.out.display()))?;
    // Each other pace family: its own library file and manifest beside the nominal one.
    let mut pace_bytes = 0;
    for pace in &lib.paces {
        let file = pace_file(pace.step_time);
        let bytes = encode(&pace.patterns, hash, dt, &lib.constants);
        let man = manifest(
            model.name.as_str(),
            hash,
            dt,
            &lib.constants,
            &pace.patterns,
        );
        let text = toml::to_string(&man).context("serialising the manifest")?;
        write_file(&args.out.join(&file), &bytes)
            .with_context(|| format!("writing {}", args.out.display()))?;
        write_file(
            &args.out.join(file.replace(".gmp", ".toml")),
            text.as_bytes(),
        )
        .with_context(|| format!("writing {}", args.out.display()))?;
        pace_bytes += bytes.len();
    }
    let all: Vec<&gaitmix_patterns::build::Built> = lib
        .patterns
        .iter()
        .chain(lib.paces.iter().flat_map(|p| p.patterns.iter()))
        .collect();
    let worst_avg = all.iter().map(|b| b.eval.avg).fold(0.0, f64::max);
    let worst_max = all.iter().map(|b| b.eval.max).fold(0.0, f64::max);
    let min_zmp = all
        .iter()
        .map(|b| b.eval.min_zmp_margin)
        .fold(f64::INFINITY, f64::min);
    let min_joint = all
        .iter()
        .map(|b| b.eval.min_joint_margin)
        .fold(f64::INFINITY, f64::min);
    let k = &lib.constants;
    outln!(
        "built {} patterns for {} in {:.2} s on {threads} thread(s) -> {} ({:.1} MB)",
        lib.patterns.len(),
        model.name,
        elapsed.as_secs_f64(),
        args.out.join(LIBRARY_FILE).display(),
        bytes.len() as f64 / 1e6
    )?;
    if !lib.paces.is_empty() {
        let times: Vec<String> = lib
            .paces
            .iter()
            .map(|p| format!("{:.0}", p.step_time * 1e3))
            .collect();
        outln!(
            "pace families at {} ms beside the {:.0} ms of [walk]: {} x {} patterns -> pace-<ms>ms.gmp ({:.1} MB)",
            times.join(", "),
            model.params.normal_step * 1e3,
            lib.paces.len(),
            lib.patterns.len(),
            pace_bytes as f64 / 1e6
        )?;
    }
    outln!(
        "constants: x_T {:+.3} mm, K_x {:.4} 1/s, K_y {:.4} 1/s, V_y {:+.3} mm/s, z_c {:.1} mm",
        k.x_t * 1e3,
        k.k_x,
        k.k_y,
        k.v_y * 1e3,
        k.z_c * 1e3
    )?;
    outln!(
        "whole-body ZMP error: worst average {:.5} mm, worst maximum {:.5} mm; min ZMP margin {:.1} mm; min joint margin {:.2} deg",
        worst_avg * 1e3,
        worst_max * 1e3,
        min_zmp * 1e3,
        min_joint.to_degrees()
    )?;
    let (g, r) = (&fitted.grid, &fitted.requested);
    outln!(
        "grid: forward {:.0} mm, sideward {:.0} mm, turning stride {:.0} mm ({} attempt(s))",
        g.x * 1e3,
        g.y * 1e3,
        g.turn_stride * 1e3,
        fitted.attempts
    )?;
    for s in &fitted.shrinks {
        outln!(
            "  {} {:.0} -> {:.0} mm: {}: {}",
            s.axis.key(),
            s.from * 1e3,
            s.to * 1e3,
            s.pattern,
            s.reason
        )?;
    }
    if g != r {
        outln!(
            "the grid was fitted: put `[patterns] forward_mm = {:.0}`, `sideward_mm = {:.0}`, `turn_stride_mm = {:.0}` in robot.toml to build it at once",
            g.x * 1e3,
            g.y * 1e3,
            g.turn_stride * 1e3
        )?;
    }
    for (name, m) in &fitted.misses {
        eprintln!("warning: {name} misses the quality bounds: {m}");
    }
    Ok(())
}
