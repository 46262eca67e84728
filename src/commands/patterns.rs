//! `gaitmix patterns inspect DIR`: a pattern library's manifest as a table, after validating the
//! library file itself. `gaitmix patterns compact DIR --out DIR2`: its compact copy.

use std::path::PathBuf;

use anyhow::Context;
use gaitmix::core::library::PatternLibrary;
use gaitmix::mixer::mix::Patterns;
use gaitmix_patterns::library::{LIBRARY_FILE, MANIFEST_FILE, Manifest, ManifestPattern};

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
    /// cubic spline; H6 at stride 5: 7.6 MB -> 2.3 MB, 3.3 times smaller) for controllers with
    /// little memory, and its manifest with the compact library's own figures (each pattern
    /// played from the compact file and evaluated on the whole body).
    Compact {
        /// The full library's folder.
        dir: PathBuf,
        /// The folder to write the compact library.gmp and its manifest.toml into.
        #[arg(long)]
        out: PathBuf,
        /// Samples per knot.
        #[arg(long, default_value_t = 5)]
        stride: usize,
        /// The robot the library is for (robot.toml), to measure the figures; the built-in H6
        /// by default.
        #[arg(long)]
        robot: Option<PathBuf>,
    },
}

/// Runs the subcommand.
pub fn run(cmd: &Command) -> anyhow::Result<()> {
    match cmd {
        Command::Inspect { dir, robot } => inspect(dir, robot.as_deref()),
        Command::Compact {
            dir,
            out,
            stride,
            robot,
        } => compact(dir, out, *stride, robot.as_deref()),
    }
}

fn compact(
    dir: &std::path::Path,
    out: &std::path::Path,
    stride: usize,
    robot: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    let src = dir.join(LIBRARY_FILE);
    let full = std::fs::read(&src).with_context(|| format!("reading {}", src.display()))?;
    let robot = super::load_robot(robot)?;
    let bytes = gaitmix_patterns::library::compact(&full, stride)
        .with_context(|| format!("compacting {}", src.display()))?;
    // The manifest names the same patterns (names, corners, footprints, timing, the build's
    // iterations); its figures are measured on the compact library itself.
    let man = dir.join(MANIFEST_FILE);
    let text =
        std::fs::read_to_string(&man).with_context(|| format!("reading {}", man.display()))?;
    let mut m: Manifest =
        toml::from_str(&text).with_context(|| format!("parsing {}", man.display()))?;
    let figures = gaitmix_patterns::figures::measure(&robot.model, &bytes)
        .with_context(|| format!("measuring the compact copy of {}", src.display()))?;
    if figures.len() != m.pattern.len() {
        anyhow::bail!(
            "{} lists {} patterns, the library holds {}",
            man.display(),
            m.pattern.len(),
            figures.len()
        );
    }
    m.format_version = gaitmix::core::library::VERSION_SPLINE;
    for (p, f) in m.pattern.iter_mut().zip(&figures) {
        compact_figures(p, f);
    }
    let dst = out.join(LIBRARY_FILE);
    gaitmix::output::write_file(&dst, &bytes)
        .with_context(|| format!("writing {}", dst.display()))?;
    let text = toml::to_string(&m).context("serialising the manifest")?;
    let man_dst = out.join(MANIFEST_FILE);
    gaitmix::output::write_file(&man_dst, text.as_bytes())
        .with_context(|| format!("writing {}", man_dst.display()))?;
    let worst = |f: fn(&gaitmix_patterns::figures::PatternFigures) -> f64| {
        figures.iter().map(f).fold(0.0, f64::max) * 1e3
    };
    outln!(
        "{}: every pattern of the compact library on the whole body: mean ZMP error <= {:.4} mm, max {:.4} mm",
        man_dst.display(),
        worst(|f| f.avg_error),
        worst(|f| f.max_error)
    )?;
    outln!(
        "{}: {:.2} MB -> {}: {:.2} MB (stride {stride}, {:.1}x smaller)",
        src.display(),
        full.len() as f64 / 1e6,
        dst.display(),
        bytes.len() as f64 / 1e6,
        full.len() as f64 / bytes.len() as f64
    )?;
    Ok(())
}

/// A manifest entry's figures, as the manifest rounds them (mm to 6 decimals, margins to 3).
fn compact_figures(p: &mut ManifestPattern, f: &gaitmix_patterns::figures::PatternFigures) {
    let r = |v: f64, digits: i32| (v * 10f64.powi(digits)).round() / 10f64.powi(digits);
    p.avg_error_mm = r(f.avg_error * 1e3, 6);
    p.max_error_mm = r(f.max_error * 1e3, 6);
    p.min_zmp_margin_mm = r(f.min_zmp_margin * 1e3, 3);
    p.min_joint_margin_deg = r(f.min_joint_margin.to_degrees(), 3);
}

/// What the columns of `patterns inspect` mean (printed under the table).
pub const INSPECT_LEGEND: &str = "\
corner mm: the pattern's grid corner (x1, x2) or (y1, y2): the swing sole's forward / outward offset at lift-off and landing
it: whole-body correction iterations of the build; avg mm / max mm: mean and largest whole-body ZMP error of the pattern (Eq. (2) through IK)
ZMP mrg mm: smallest distance of that ZMP inside the support polygon; joint deg: smallest margin of a leg joint to its limit";

fn inspect(dir: &std::path::Path, robot: Option<&std::path::Path>) -> anyhow::Result<()> {
    let lib_path = dir.join(LIBRARY_FILE);
    let bytes =
        std::fs::read(&lib_path).with_context(|| format!("reading {}", lib_path.display()))?;
    let robot = super::load_robot(robot)?;
    let lib = PatternLibrary::parse_for(&bytes, robot.model.hash())
        .with_context(|| format!("validating {}", lib_path.display()))?;
    // What `run` and `sim` need of it too: every corner pattern the mixer indexes.
    let patterns =
        Patterns::new(lib).with_context(|| format!("validating {}", lib_path.display()))?;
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
    outln!(
        "{}: {} patterns for {} (model {}), format v{}, {:.1} ms samples, {:.1} MB",
        lib_path.display(),
        lib.len(),
        man.robot,
        man.model_hash,
        man.format_version,
        man.sample_ms,
        bytes.len() as f64 / 1e6
    )?;
    outln!(
        "Eqs. (3)-(6): x_T {:+.3} mm, y_T {:+.3} mm, K_x {:.4} 1/s, K_y {:.4} 1/s, V_y {:+.3} mm/s; cart height {:.1} mm",
        man.x_t_mm,
        man.y_t_mm,
        man.k_x,
        man.k_y,
        man.v_y_mm_s,
        man.z_c_mm
    )?;
    {
        let p = &patterns;
        let c = &p.corners;
        outln!(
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
        )?;
    }
    outln!(
        "{:>3}  {:<34} {:<12} {:>16} {:>4} {:>10} {:>10} {:>10} {:>10}",
        "#",
        "name",
        "group",
        "corner mm",
        "it",
        "avg mm",
        "max mm",
        "ZMP mrg mm",
        "joint deg"
    )?;
    for p in &man.pattern {
        outln!(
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
        )?;
    }
    outln!("{INSPECT_LEGEND}")?;
    Ok(())
}
