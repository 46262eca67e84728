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
    /// Write a compact copy of a library folder (format v2: every STRIDE-th sample as the knots
    /// of a cubic spline; H6 at stride 5: 7.6 MB -> 2.3 MB, 3.3 times smaller) for controllers
    /// with little memory: library.gmp and every pace family beside it, each with its manifest
    /// holding the compact library's own figures (each pattern played from the compact file and
    /// evaluated on the whole body).
    Compact {
        /// The full library's folder.
        dir: PathBuf,
        /// The folder to write the compact library.gmp, its manifest.toml and the pace families
        /// into.
        #[arg(long)]
        out: PathBuf,
        /// Samples per knot; for a library whose patterns it does not fit (their sample counts
        /// less one are not multiples of it), the nearest stride that fits, said in the output.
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
    let robot_toml = robot;
    let robot = super::load_robot(robot)?;
    // The library and each pace family beside it (`pace-<ms>ms.gmp` with its `.toml`), every
    // one compacted: a folder that held the compact library beside full pace families would
    // not be the compact copy of the folder.
    let mut files = vec![(LIBRARY_FILE.to_string(), MANIFEST_FILE.to_string())];
    for name in pace_files(dir)? {
        let man = name.replace(".gmp", ".toml");
        files.push((name, man));
    }
    // Written over its input, the folder would lose the full library it was made from.
    let read = super::inputs(robot_toml, Some(&robot), Some(dir), &[]);
    for (lib, man) in &files {
        super::refuse_input(&out.join(lib), &read)?;
        super::refuse_input(&out.join(man), &read)?;
    }
    // Every file compacted and measured before any is written: an error leaves `out` as it was.
    let mut made = Vec::with_capacity(files.len());
    for (lib_name, man_name) in &files {
        made.push(compact_one(dir, lib_name, man_name, stride, &robot.model)?);
    }
    std::fs::create_dir_all(out).with_context(|| format!("making the folder {}", out.display()))?;
    for ((lib_name, man_name), c) in files.iter().zip(&made) {
        let dst = out.join(lib_name);
        gaitmix::output::write_file(&dst, &c.bytes)
            .with_context(|| format!("writing {}", dst.display()))?;
        let man_dst = out.join(man_name);
        gaitmix::output::write_file(&man_dst, c.manifest.as_bytes())
            .with_context(|| format!("writing {}", man_dst.display()))?;
        outln!(
            "{}: every pattern of the compact library on the whole body: mean ZMP error <= {:.4} mm, max {:.4} mm",
            man_dst.display(),
            c.worst_avg_mm,
            c.worst_max_mm
        )?;
        let fitted = if c.stride == stride {
            String::new()
        } else {
            format!(
                "; {stride} does not divide its patterns' sample counts less one, {} is the nearest that does",
                c.stride
            )
        };
        outln!(
            "{}: {:.2} MB -> {}: {:.2} MB (stride {}, {:.1}x smaller{fitted})",
            dir.join(lib_name).display(),
            c.full_len as f64 / 1e6,
            dst.display(),
            c.bytes.len() as f64 / 1e6,
            c.stride,
            c.full_len as f64 / c.bytes.len() as f64
        )?;
    }
    Ok(())
}

/// One library of a folder compacted, with its manifest's text and figures.
struct Compacted {
    bytes: Vec<u8>,
    manifest: String,
    stride: usize,
    full_len: usize,
    worst_avg_mm: f64,
    worst_max_mm: f64,
}

/// The compact copy of `dir/lib_name` at the stride nearest `stride` that fits its patterns
/// (`gaitmix_patterns::library::stride_for`), and its manifest `dir/man_name` with the figures
/// measured on the compact copy itself (the same names, corners, footprints, timing and the
/// build's iterations).
fn compact_one(
    dir: &std::path::Path,
    lib_name: &str,
    man_name: &str,
    stride: usize,
    model: &gaitmix::core::model::RobotModel,
) -> anyhow::Result<Compacted> {
    let src = dir.join(lib_name);
    let full = read_library(&src)?;
    let fit = gaitmix_patterns::library::stride_for(&full, stride)
        .with_context(|| format!("compacting {}", src.display()))?;
    let bytes = gaitmix_patterns::library::compact(&full, fit)
        .with_context(|| format!("compacting {}", src.display()))?;
    let man = dir.join(man_name);
    let text = read_manifest(&man)?;
    let mut m: Manifest =
        toml::from_str(&text).with_context(|| format!("parsing {}", man.display()))?;
    let figures = gaitmix_patterns::figures::measure(model, &bytes)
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
    let worst = |f: fn(&gaitmix_patterns::figures::PatternFigures) -> f64| {
        figures.iter().map(f).fold(0.0, f64::max) * 1e3
    };
    Ok(Compacted {
        manifest: toml::to_string(&m).context("serialising the manifest")?,
        stride: fit,
        full_len: full.len(),
        worst_avg_mm: worst(|f| f.avg_error),
        worst_max_mm: worst(|f| f.max_error),
        bytes,
    })
}

/// A library file, of at most [`gaitmix::robots::MAX_LIBRARY_BYTES`].
fn read_library(path: &std::path::Path) -> anyhow::Result<Vec<u8>> {
    gaitmix::core::load::read_at_most(path, gaitmix::robots::MAX_LIBRARY_BYTES)
        .with_context(|| format!("reading {}", path.display()))
}

/// The most a manifest is read of, bytes (H6's is 32 kB).
const MAX_MANIFEST_BYTES: u64 = 64 << 20;

/// A library's manifest, of at most [`MAX_MANIFEST_BYTES`].
fn read_manifest(path: &std::path::Path) -> anyhow::Result<String> {
    gaitmix::core::load::read_text_at_most(path, MAX_MANIFEST_BYTES)
        .with_context(|| format!("reading {}", path.display()))
}

/// A manifest entry's figures, as the manifest rounds them (mm to 6 decimals, margins to 3).
fn compact_figures(p: &mut ManifestPattern, f: &gaitmix_patterns::figures::PatternFigures) {
    let r = |v: f64, digits: i32| (v * 10f64.powi(digits)).round() / 10f64.powi(digits);
    p.avg_error_mm = r(f.avg_error * 1e3, 6);
    p.max_error_mm = r(f.max_error * 1e3, 6);
    p.min_zmp_margin_mm = r(f.min_zmp_margin * 1e3, 3);
    p.min_joint_margin_deg = r(f.min_joint_margin.to_degrees(), 3);
}

/// The format version of a parsed library file (`gaitmix_core::library`): 1 every sample, 2
/// compact; 3 and 4 the same with right-foot patterns of their own.
fn file_version(lib: &PatternLibrary) -> u32 {
    use gaitmix::core::library::{
        VERSION, VERSION_BOTH_FEET, VERSION_SPLINE, VERSION_SPLINE_BOTH_FEET,
    };
    match (lib.stride > 1, lib.both_feet) {
        (false, false) => VERSION,
        (true, false) => VERSION_SPLINE,
        (false, true) => VERSION_BOTH_FEET,
        (true, true) => VERSION_SPLINE_BOTH_FEET,
    }
}

/// Where the manifest `man` does not describe the library `lib` (of format `version`): its
/// format (the manifest counts 1 every sample, 2 compact, both feet or not), model, sample
/// period or boundary constants (to the manifest's rounding); `None` when it does.
fn manifest_disagrees(man: &Manifest, lib: &PatternLibrary, version: u32) -> Option<String> {
    let compact = lib.stride > 1;
    let man_compact = match man.format_version {
        1 | 3 => false,
        2 | 4 => true,
        v => return Some(format!("it says format v{v}, the file is v{version}")),
    };
    if man_compact != compact {
        return Some(format!(
            "it says format v{} ({}), the file is v{version} ({})",
            man.format_version,
            if man_compact {
                "compact"
            } else {
                "every sample"
            },
            if compact { "compact" } else { "every sample" }
        ));
    }
    let hash = format!("{:016x}", lib.model_hash);
    if man.model_hash != hash {
        return Some(format!(
            "it says model {}, the file is for model {hash}",
            man.model_hash
        ));
    }
    let k = lib.constants;
    let mm = |m: f64| m * 1e3;
    for (name, said, is, tol) in [
        ("sample_ms", man.sample_ms, lib.sample_period * 1e3, 1e-9),
        ("x_t_mm", man.x_t_mm, mm(k.x_t), 1e-6),
        ("y_t_mm", man.y_t_mm, mm(k.y_t), 1e-6),
        ("k_x", man.k_x, k.k_x, 1e-9),
        ("k_y", man.k_y, k.k_y, 1e-9),
        ("v_y_mm_s", man.v_y_mm_s, mm(k.v_y), 1e-6),
        ("z_c_mm", man.z_c_mm, mm(k.z_c), 1e-6),
    ] {
        // A NaN in the manifest disagrees too.
        if (said - is).abs().is_nan() || (said - is).abs() > tol {
            return Some(format!("it says {name} = {said}, the file holds {is}"));
        }
    }
    None
}

/// The pace families' files in `dir` (`pace-<ms>ms.gmp`), by step time.
fn pace_files(dir: &std::path::Path) -> anyhow::Result<Vec<String>> {
    let mut found: Vec<(u32, String)> = std::fs::read_dir(dir)
        .with_context(|| format!("reading the folder {}", dir.display()))?
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_str()?.to_string();
            let ms = name
                .strip_prefix("pace-")?
                .strip_suffix("ms.gmp")?
                .parse()
                .ok()?;
            Some((ms, name))
        })
        .collect();
    found.sort();
    Ok(found.into_iter().map(|(_, n)| n).collect())
}

/// What the columns of `patterns inspect` mean (printed under the table).
pub const INSPECT_LEGEND: &str = "\
corner mm: the pattern's grid corner (x1, x2) or (y1, y2): the swing sole's forward / outward offset at lift-off and landing
it: whole-body correction iterations of the build; avg mm / max mm: mean and largest whole-body ZMP error of the pattern (Eq. (2) through IK)
ZMP mrg mm: smallest distance of that ZMP inside the support polygon; joint deg: smallest margin of a leg joint to its limit";

fn inspect(dir: &std::path::Path, robot: Option<&std::path::Path>) -> anyhow::Result<()> {
    let lib_path = dir.join(LIBRARY_FILE);
    let bytes = read_library(&lib_path)?;
    let robot = super::load_robot(robot)?;
    let lib = PatternLibrary::parse_for(&bytes, robot.model.hash())
        .with_context(|| format!("validating {}", lib_path.display()))?;
    // What `run` and `sim` need of it too: every corner pattern the mixer indexes.
    let patterns =
        Patterns::new(lib).with_context(|| format!("validating {}", lib_path.display()))?;
    let man_path = dir.join(MANIFEST_FILE);
    let text = read_manifest(&man_path)?;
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
    // What is printed about the library is read from library.gmp; the manifest (its names and
    // figures, printed below) must describe that file.
    let version = file_version(&lib);
    let k = lib.constants;
    let disagree = manifest_disagrees(&man, &lib, version);
    if let Some(what) = disagree {
        anyhow::bail!(
            "{} does not describe {}: {what}; rebuild the folder (gaitmix build-patterns, or \
             gaitmix patterns compact for a compact one)",
            man_path.display(),
            lib_path.display()
        );
    }
    // The pace families beside it, read and checked as `run` and `sim` read them.
    let pace_names = pace_files(dir)?;
    let mut pace_rows = Vec::with_capacity(pace_names.len());
    for name in &pace_names {
        let path = dir.join(name);
        let pace = read_library(&path)?;
        gaitmix::mixer::walker::patterns_of(&bytes, &[&pace], &robot.model)
            .with_context(|| format!("validating {}", path.display()))?;
        // Validated just above; its stride says how it was compacted (1: every sample).
        let stride = PatternLibrary::parse(&pace).map_or(0, |l| l.stride);
        pace_rows.push(format!(
            "{name} ({}, {:.1} MB)",
            if stride > 1 {
                format!("stride {stride}")
            } else {
                "every sample".to_string()
            },
            pace.len() as f64 / 1e6
        ));
    }
    outln!(
        "{}: {} patterns for {} (model {:016x}), format v{version}, {:.1} ms samples, {:.1} MB",
        lib_path.display(),
        lib.len(),
        man.robot,
        lib.model_hash,
        lib.sample_period * 1e3,
        bytes.len() as f64 / 1e6
    )?;
    outln!(
        "Eqs. (3)-(6): x_T {:+.3} mm, y_T {:+.3} mm, K_x {:.4} 1/s, K_y {:.4} 1/s, V_y {:+.3} mm/s; cart height {:.1} mm",
        k.x_t * 1e3,
        k.y_t * 1e3,
        k.k_x,
        k.k_y,
        k.v_y * 1e3,
        k.z_c * 1e3
    )?;
    if !pace_names.is_empty() {
        outln!(
            "pace families beside it (each read and checked): {}",
            pace_rows.join(", ")
        )?;
    }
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
