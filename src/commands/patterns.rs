//! `gaitmix patterns inspect DIR`: a pattern library's manifest as a table, after validating the
//! library file itself. `gaitmix patterns compact DIR --out DIR2`: its compact copy.

use std::path::PathBuf;

use anyhow::Context;
use gaitmix::core::library::PatternLibrary;
use gaitmix_patterns::library::{LIBRARY_FILE, MANIFEST_FILE, Manifest};

/// `gaitmix patterns ...`.
#[derive(clap::Subcommand)]
pub enum Command {
    /// Print the manifest of a library folder as a table.
    Inspect {
        /// The library folder (holding library.gmp and manifest.toml).
        dir: PathBuf,
        /// Check the library against this robot (robot.toml); the built-in H6 by default.
        #[arg(long)]
        robot: Option<PathBuf>,
    },
    /// Write a compact copy of a library (format v2: every STRIDE-th sample as the knots of a
    /// cubic spline, about 40/12 times smaller at stride 5) for controllers with little memory.
    Compact {
        /// The full library's folder.
        dir: PathBuf,
        /// The folder to write the compact library.gmp (and a copy of the manifest) into.
        #[arg(long)]
        out: PathBuf,
        /// Samples per knot.
        #[arg(long, default_value_t = 5)]
        stride: usize,
    },
}

/// Runs the subcommand.
pub fn run(cmd: &Command) -> anyhow::Result<()> {
    match cmd {
        Command::Inspect { dir, robot } => inspect(dir, robot.as_deref()),
        Command::Compact { dir, out, stride } => compact(dir, out, *stride),
    }
}

fn compact(dir: &std::path::Path, out: &std::path::Path, stride: usize) -> anyhow::Result<()> {
    let src = dir.join(LIBRARY_FILE);
    let full = std::fs::read(&src).with_context(|| format!("reading {}", src.display()))?;
    let bytes = gaitmix_patterns::library::compact(&full, stride)
        .with_context(|| format!("compacting {}", src.display()))?;
    let dst = out.join(LIBRARY_FILE);
    gaitmix_patterns::library::write_atomic(&dst, &bytes)
        .with_context(|| format!("writing {}", dst.display()))?;
    // The manifest describes the patterns, which are the same (its figures are the full
    // library's; `gaitmix verify --library` measures the compact one); only the format differs.
    let man = dir.join(MANIFEST_FILE);
    if let Ok(text) = std::fs::read_to_string(&man) {
        let mut m: Manifest =
            toml::from_str(&text).with_context(|| format!("parsing {}", man.display()))?;
        m.format_version = gaitmix::core::library::VERSION_SPLINE;
        let text = toml::to_string(&m).context("serialising the manifest")?;
        let dst = out.join(MANIFEST_FILE);
        gaitmix_patterns::library::write_atomic(&dst, text.as_bytes())
            .with_context(|| format!("writing {}", dst.display()))?;
    }
    println!(
        "{}: {:.2} MB -> {}: {:.2} MB (stride {stride}, {:.1}x smaller)",
        src.display(),
        full.len() as f64 / 1e6,
        dst.display(),
        bytes.len() as f64 / 1e6,
        full.len() as f64 / bytes.len() as f64
    );
    Ok(())
}

fn inspect(dir: &std::path::Path, robot: Option<&std::path::Path>) -> anyhow::Result<()> {
    let lib_path = dir.join(LIBRARY_FILE);
    let bytes =
        std::fs::read(&lib_path).with_context(|| format!("reading {}", lib_path.display()))?;
    let robot = gaitmix::robots::load(robot).context("loading the robot")?;
    let lib = PatternLibrary::parse_for(&bytes, robot.model.hash())
        .with_context(|| format!("validating {}", lib_path.display()))?;
    let man_path = dir.join(MANIFEST_FILE);
    let text = std::fs::read_to_string(&man_path)
        .with_context(|| format!("reading {}", man_path.display()))?;
    let man: Manifest =
        toml::from_str(&text).with_context(|| format!("parsing {}", man_path.display()))?;
    if man.pattern.len() != lib.len() {
        anyhow::bail!(
            "{} lists {} patterns, the library holds {}",
            man_path.display(),
            man.pattern.len(),
            lib.len()
        );
    }
    println!(
        "{}: {} patterns for {} (model {}), format v{}, {:.1} ms samples, {:.1} MB",
        lib_path.display(),
        lib.len(),
        man.robot,
        man.model_hash,
        man.format_version,
        man.sample_ms,
        bytes.len() as f64 / 1e6
    );
    println!(
        "Eqs. (3)-(6): x_T {:+.3} mm, y_T {:+.3} mm, K_x {:.4} 1/s, K_y {:.4} 1/s, V_y {:+.3} mm/s; cart height {:.1} mm",
        man.x_t_mm, man.y_t_mm, man.k_x, man.k_y, man.v_y_mm_s, man.z_c_mm
    );
    if let Ok(p) = gaitmix::mixer::mix::Patterns::new(lib) {
        let c = &p.corners;
        println!(
            "grid: forward {:.0} mm, sideward {:.0} mm, stance {:.0} mm, turns {:.0}/{:.0} deg; {}",
            c.x * 1e3,
            c.y * 1e3,
            c.w0 * 1e3,
            c.angles[0].to_degrees(),
            c.angles[1].to_degrees(),
            if p.right.is_some() {
                "right-foot patterns of its own"
            } else {
                "right-foot steps mirror the left-foot patterns"
            }
        );
    }
    println!(
        "{:>3}  {:<34} {:<12} {:>16} {:>4} {:>10} {:>10} {:>10} {:>10}",
        "#", "name", "group", "corner mm", "it", "avg mm", "max mm", "ZMP mrg", "joint deg"
    );
    for p in &man.pattern {
        println!(
            "{:>3}  {:<34} {:<12} {:>16} {:>4} {:>10.5} {:>10.5} {:>10.1} {:>10.2}",
            p.index,
            p.name,
            p.group,
            format!("({:+.0}, {:+.0})", p.corner_mm[0], p.corner_mm[1]),
            p.iterations,
            p.avg_error_mm,
            p.max_error_mm,
            p.min_zmp_margin_mm,
            p.min_joint_margin_deg
        );
    }
    Ok(())
}
