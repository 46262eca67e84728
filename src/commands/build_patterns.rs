//! `gaitmix build-patterns`: builds a robot's typical-pattern library offline and writes it with
//! its manifest.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};
use gaitmix::output::write_file;
use gaitmix_patterns::build::{Settings, build_library};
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
}

/// Largest `--threads`.
const MAX_THREADS: usize = 1024;

/// Builds and writes the library.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let robot = gaitmix::robots::load(args.robot.as_deref()).context("loading the robot")?;
    let model = &robot.model;
    let settings = Settings::default();
    let threads = match args.threads {
        Some(n) if (1..=MAX_THREADS).contains(&n) => n,
        Some(n) => bail!("--threads {n}: must be in [1, {MAX_THREADS}]"),
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let total = gaitmix_patterns::build::catalogue(model, &settings.grid).len();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} building patterns [{bar:40}] {pos}/{len} {msg} ({elapsed})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let t0 = Instant::now();
    let lib = build_library(model, &settings, threads, &|done, _, name| {
        bar.set_position(done as u64);
        bar.set_message(name.to_string());
    })
    .context("building the pattern library")?;
    bar.finish_and_clear();
    let elapsed = t0.elapsed();
    let dt = model.params.sample_period;
    let hash = model.hash();
    let bytes = encode(&lib.patterns, hash, dt, &lib.constants);
    let man = manifest(model.name.as_str(), hash, dt, &lib.constants, &lib.patterns);
    let man_text = toml::to_string(&man).context("serialising the manifest")?;
    // A pattern whose whole-body ZMP leaves the support polygon cannot be walked: no library.
    if let Some(b) = lib
        .patterns
        .iter()
        .min_by(|a, b| a.eval.min_zmp_margin.total_cmp(&b.eval.min_zmp_margin))
        .filter(|b| b.eval.min_zmp_margin < 0.0 || b.eval.min_zmp_margin.is_nan())
    {
        bail!(
            "pattern {} leaves its support polygon (ZMP margin {:.1} mm): the robot's posture, \
             limits or timing in {} cannot be walked; nothing written to {}",
            b.spec.name,
            b.eval.min_zmp_margin * 1e3,
            args.robot
                .as_ref()
                .map_or("the built-in robot.toml".into(), |p| p
                    .display()
                    .to_string()),
            args.out.display()
        );
    }
    write_file(&args.out.join(LIBRARY_FILE), &bytes)
        .with_context(|| format!("writing {}", args.out.display()))?;
    write_file(&args.out.join(MANIFEST_FILE), man_text.as_bytes())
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
    outln!(
        "built {} patterns for {} in {:.2} s on {threads} thread(s) -> {} ({:.1} MB)",
        lib.patterns.len(),
        model.name,
        elapsed.as_secs_f64(),
        args.out.join(LIBRARY_FILE).display(),
        bytes.len() as f64 / 1e6
    )?;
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
    if worst_avg > 1e-4 || worst_max > 1e-3 || min_joint < 2f64.to_radians() {
        eprintln!(
            "warning: some patterns miss the quality bounds (avg 0.1 mm, max 1 mm, joints 2 deg); see the manifest"
        );
    }
    Ok(())
}
