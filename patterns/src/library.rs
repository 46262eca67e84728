//! Writing a pattern library (the format is defined and read in `gaitmix_core::library`) and its
//! human-readable manifest, atomically: a file is written beside its target and renamed over it,
//! so an interrupted build never leaves a half-written library.

use std::io::Write;
use std::path::Path;

use gaitmix_core::library::{CHANNELS, ENTRY_LEN, HEADER_LEN, MAGIC, VERSION, checksum};
use serde::Serialize;

use crate::build::{Built, Constants};
use crate::design::{Family, Group};

/// File name of the library inside its folder.
pub const LIBRARY_FILE: &str = "library.gmp";
/// File name of the manifest inside its folder.
pub const MANIFEST_FILE: &str = "manifest.toml";

fn family_code(f: &Family) -> u8 {
    match f {
        Family::Sagittal => 0,
        Family::Lateral => 1,
        Family::Turn { .. } => 2,
    }
}

fn group_code(g: Group) -> u8 {
    match g {
        Group::Start => 0,
        Group::Normal => 1,
        Group::Stop => 2,
    }
}

/// Index into the header's pattern counts.
fn count_slot(b: &Built) -> usize {
    match b.spec.family {
        Family::Sagittal => group_code(b.spec.group) as usize,
        Family::Lateral => 3 + group_code(b.spec.group) as usize,
        Family::Turn { .. } => 6,
    }
}

/// The library bytes for `patterns`, built for the model with hash `model_hash`.
pub fn encode(patterns: &[Built], model_hash: u64, dt: f64, k: &Constants) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(patterns.len() as u32).to_le_bytes());
    out.extend_from_slice(&model_hash.to_le_bytes());
    for v in [dt, k.x_t, k.k_x, k.k_y, k.v_y, k.z_c] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&(CHANNELS as u32).to_le_bytes());
    let mut counts = [0u32; 7];
    for b in patterns {
        counts[count_slot(b)] += 1;
    }
    for c in counts {
        out.extend_from_slice(&c.to_le_bytes());
    }
    out.resize(HEADER_LEN, 0);
    let mut offset = HEADER_LEN + ENTRY_LEN * patterns.len();
    for b in patterns {
        let s = &b.spec;
        let (angle, flags) = match s.family {
            Family::Turn {
                angle,
                backward,
                outer,
            } => (angle, u8::from(backward) | (u8::from(outer) << 1)),
            _ => (0.0, 0),
        };
        out.extend_from_slice(&[
            family_code(&s.family),
            group_code(s.group),
            s.turn_phase,
            flags,
        ]);
        out.extend_from_slice(&(b.motion.len() as u32).to_le_bytes());
        for v in [
            angle,
            s.start.x,
            s.start.y,
            s.start.yaw,
            s.end.x,
            s.end.y,
            s.end.yaw,
        ] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&(offset as u64).to_le_bytes());
        offset += 8 * CHANNELS * b.motion.len();
    }
    for b in patterns {
        let ch = b.motion.channels();
        for i in 0..b.motion.len() {
            for c in &ch {
                out.extend_from_slice(&c[i].to_le_bytes());
            }
        }
    }
    let sum = checksum(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// One pattern in the manifest.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct ManifestPattern {
    /// Index in the library.
    pub index: usize,
    /// Name.
    pub name: String,
    /// `x-z`, `y-z` or `turn`.
    pub family: String,
    /// `start`, `normal`, `stop`, or for turning `start-turn`, `regular-turn`, `end-turn`.
    pub group: String,
    /// Grid corner (mm; for turning, the start or end area corner).
    pub corner_mm: [f64; 2],
    /// Swing footprint at the start: x, y (mm), yaw (deg).
    pub start: [f64; 3],
    /// Swing footprint at the end.
    pub end: [f64; 3],
    /// Duration, s.
    pub duration_s: f64,
    /// Correction iterations.
    pub iterations: usize,
    /// Mean whole-body ZMP error of the cart-table solution before correction, mm.
    pub initial_avg_error_mm: f64,
    /// Mean whole-body ZMP error, mm.
    pub avg_error_mm: f64,
    /// Largest whole-body ZMP error, mm.
    pub max_error_mm: f64,
    /// Smallest margin of the whole-body ZMP to the support polygon's edge, mm.
    pub min_zmp_margin_mm: f64,
    /// Smallest margin of any joint to its limit, deg.
    pub min_joint_margin_deg: f64,
}

/// The manifest.
#[derive(Clone, Debug, Serialize, serde::Deserialize, PartialEq)]
pub struct Manifest {
    /// Robot name.
    pub robot: String,
    /// Model hash, hex.
    pub model_hash: String,
    /// Format version.
    pub format_version: u32,
    /// Sample period, ms.
    pub sample_ms: f64,
    /// Eq. (3) `x_T`, mm.
    pub x_t_mm: f64,
    /// Eq. (5) `K_x`, 1/s.
    pub k_x: f64,
    /// Eq. (6) `K_y`, 1/s.
    pub k_y: f64,
    /// Eq. (6) `V_y`, mm/s.
    pub v_y_mm_s: f64,
    /// Cart-table height, mm.
    pub z_c_mm: f64,
    /// The patterns.
    pub pattern: Vec<ManifestPattern>,
}

fn r(v: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (v * s).round() / s
}

/// The manifest of a built library.
pub fn manifest(
    robot: &str,
    model_hash: u64,
    dt: f64,
    k: &Constants,
    patterns: &[Built],
) -> Manifest {
    let fp = |f: crate::design::Foot| [r(f.x * 1e3, 3), r(f.y * 1e3, 3), r(f.yaw.to_degrees(), 4)];
    Manifest {
        robot: robot.to_string(),
        model_hash: format!("{model_hash:016x}"),
        format_version: VERSION,
        sample_ms: dt * 1e3,
        x_t_mm: r(k.x_t * 1e3, 6),
        k_x: r(k.k_x, 9),
        k_y: r(k.k_y, 9),
        v_y_mm_s: r(k.v_y * 1e3, 6),
        z_c_mm: r(k.z_c * 1e3, 6),
        pattern: patterns
            .iter()
            .enumerate()
            .map(|(index, b)| ManifestPattern {
                index,
                name: b.spec.name.clone(),
                family: match b.spec.family {
                    Family::Sagittal => "x-z",
                    Family::Lateral => "y-z",
                    Family::Turn { .. } => "turn",
                }
                .into(),
                group: match (b.spec.family, b.spec.turn_phase) {
                    (Family::Turn { .. }, 0) => "start-turn".into(),
                    (Family::Turn { .. }, 1) => "regular-turn".into(),
                    (Family::Turn { .. }, _) => "end-turn".into(),
                    _ => b.spec.group.as_str().into(),
                },
                corner_mm: b.spec.corner,
                start: fp(b.spec.start),
                end: fp(b.spec.end),
                duration_s: r((b.motion.len() - 1) as f64 * dt, 6),
                iterations: b.iterations,
                initial_avg_error_mm: r(b.initial_avg_error * 1e3, 6),
                avg_error_mm: r(b.eval.avg_error * 1e3, 6),
                max_error_mm: r(b.eval.max_error * 1e3, 6),
                min_zmp_margin_mm: r(b.eval.min_zmp_margin * 1e3, 3),
                min_joint_margin_deg: r(b.eval.min_joint_margin.to_degrees(), 3),
            })
            .collect(),
    }
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}
