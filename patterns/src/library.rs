//! Encoding a pattern library (the format is defined and read in `gaitmix_core::library`), its
//! compact form and its human-readable manifest. The CLI writes them with
//! `gaitmix::output::write_file` (atomically), so an interrupted build never leaves a
//! half-written library.

use gaitmix_core::library::{
    CHANNELS, ENTRY_LEN, HEADER_LEN, LibraryError, MAGIC, MAX_STRIDE, PatternLibrary, VERSION,
    VERSION_BOTH_FEET, VERSION_SPLINE, VERSION_SPLINE_BOTH_FEET, checksum,
};
use serde::Serialize;

use gaitmix_core::model::Side;

use crate::build::{Built, Constants};
use crate::design::Family;

/// File name of the library inside its folder.
pub const LIBRARY_FILE: &str = "library.gmp";
/// File name of the manifest inside its folder.
pub const MANIFEST_FILE: &str = "manifest.toml";

/// Index into the header's pattern counts.
fn count_slot(b: &Built) -> usize {
    match b.spec.family {
        Family::Sagittal => b.spec.group.code() as usize,
        Family::Lateral => 3 + b.spec.group.code() as usize,
        Family::Turn(_) => 6,
    }
}

/// The library bytes for `patterns`, built for the model with hash `model_hash`.
pub fn encode(patterns: &[Built], model_hash: u64, dt: f64, k: &Constants) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(&MAGIC);
    let both_feet = patterns.iter().any(|b| b.spec.foot == Side::Right);
    let version = if both_feet {
        VERSION_BOTH_FEET
    } else {
        VERSION
    };
    out.extend_from_slice(&version.to_le_bytes());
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
    out.resize(112, 0);
    out.extend_from_slice(&k.y_t.to_le_bytes());
    out.resize(HEADER_LEN, 0);
    let mut offset = HEADER_LEN + ENTRY_LEN * patterns.len();
    for b in patterns {
        let s = &b.spec;
        let (angle, mut flags) = match s.family {
            Family::Turn(t) => (t.angle, u8::from(t.backward) | (u8::from(t.outer) << 1)),
            _ => (0.0, 0),
        };
        if s.foot == Side::Right {
            flags |= 4;
        }
        out.extend_from_slice(&[s.family.code(), s.group.code(), s.turn_phase, flags]);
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

/// Why a library cannot be made compact.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompactError {
    /// The input is not a valid library.
    #[error("input library: {0}")]
    Library(LibraryError),
    /// The input is compact already.
    #[error("the input library is compact already (stride {0}); give the full library")]
    AlreadyCompact(usize),
    /// The stride is out of range.
    #[error("stride {0} is out of range (2 ..= {MAX_STRIDE})")]
    Stride(usize),
    /// A pattern's sample count does not fit the stride.
    #[error("pattern {pattern} has {samples} samples: samples - 1 is not a multiple of {stride}")]
    Samples {
        /// Pattern index.
        pattern: usize,
        /// Its samples.
        samples: usize,
        /// The stride asked for.
        stride: usize,
    },
    /// No stride from 2 up divides every pattern's sample count less one.
    #[error(
        "no stride fits: the patterns' sample counts less one have no common divisor above 1 \
         (pattern {pattern} has {samples} samples); keep this library full"
    )]
    NoStride {
        /// A pattern whose count leaves no common divisor.
        pattern: usize,
        /// Its samples.
        samples: usize,
    },
}

/// The stride of [`compact`] nearest `wanted` that fits every pattern of the full library
/// `full`: a divisor from 2 up of every pattern's `samples − 1`, the finer of two equally near.
/// A pace family's steps last their own whole number of samples (Tern's 981 ms family: 981
/// and 1170 intervals, whose common divisors are 3 and 9), so the stride of the nominal
/// library need not fit it.
pub fn stride_for(full: &[u8], wanted: usize) -> Result<usize, CompactError> {
    let lib = PatternLibrary::parse(full).map_err(CompactError::Library)?;
    if lib.stride != 1 {
        return Err(CompactError::AlreadyCompact(lib.stride));
    }
    if !(2..=MAX_STRIDE).contains(&wanted) {
        return Err(CompactError::Stride(wanted));
    }
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let (mut g, mut last) = (0, (0, 0));
    for i in 0..lib.len() {
        let samples = lib
            .samples_of(i)
            .ok_or(CompactError::Library(LibraryError::BadField("entry")))?;
        g = gcd(g, samples.saturating_sub(1));
        last = (i, samples);
        if g == 1 {
            break;
        }
    }
    (2..=g.min(MAX_STRIDE))
        .filter(|k| g % k == 0)
        .min_by_key(|&k| (k.abs_diff(wanted), k))
        .ok_or(CompactError::NoStride {
            pattern: last.0,
            samples: last.1,
        })
}

/// Second derivatives `M` of the clamped cubic spline through `y` (two knots or more, `h`
/// apart) with end slopes `d0`, `dn`: the tridiagonal system `2M₀ + M₁ = 6/h ((y₁ − y₀)/h − d₀)`,
/// `M_{i−1} + 4M_i + M_{i+1} = 6/h² (y_{i+1} − 2y_i + y_{i−1})`,
/// `M_{n−1} + 2M_n = 6/h (d_n − (y_n − y_{n−1})/h)`, by the Thomas algorithm.
fn clamped_spline(y: &[f64], h: f64, d0: f64, dn: f64) -> Vec<f64> {
    let n = y.len();
    let mut diag = vec![4.0; n];
    let mut rhs = vec![0.0; n];
    diag[0] = 2.0;
    diag[n - 1] = 2.0;
    rhs[0] = 6.0 / h * ((y[1] - y[0]) / h - d0);
    rhs[n - 1] = 6.0 / h * (dn - (y[n - 1] - y[n - 2]) / h);
    for i in 1..n - 1 {
        rhs[i] = 6.0 / (h * h) * (y[i + 1] - 2.0 * y[i] + y[i - 1]);
    }
    // Forward sweep (the off-diagonals are 1), then back substitution.
    for i in 1..n {
        let w = 1.0 / diag[i - 1];
        diag[i] -= w;
        rhs[i] -= w * rhs[i - 1];
    }
    let mut m = vec![0.0; n];
    m[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        m[i] = (rhs[i] - m[i + 1]) / diag[i];
    }
    m
}

/// Spline second derivatives at the knots of one channel `v` (its 1 ms samples), `stride`
/// samples apart, and which intervals are constant. Intervals over which the samples are
/// exactly constant (a sole on the ground, the ZMP held at a sole) are flagged, and the reader
/// returns their stored value; each run of the other intervals gets its own clamped spline, with
/// end slopes from the 1 ms samples (second-order one-sided differences), so a constant stretch
/// neither rings with the curvature of its neighbours nor couples them.
fn knot_moments(v: &[f64], stride: usize, dt: f64) -> (Vec<f64>, Vec<bool>) {
    let knots = (v.len() - 1) / stride + 1;
    let h = stride as f64 * dt;
    let constant: Vec<bool> = (0..knots - 1)
        .map(|j| {
            v[j * stride..=(j + 1) * stride]
                .iter()
                .all(|&x| x == v[j * stride])
        })
        .collect();
    let mut m = vec![0.0; knots];
    let mut j = 0;
    while j < knots - 1 {
        if constant[j] {
            j += 1;
            continue;
        }
        // A run of moving intervals: knots a ..= b.
        let a = j;
        while j < knots - 1 && !constant[j] {
            j += 1;
        }
        let b = j;
        let (sa, sb) = (a * stride, b * stride);
        let d0 = (-3.0 * v[sa] + 4.0 * v[sa + 1] - v[sa + 2]) / (2.0 * dt);
        let dn = (3.0 * v[sb] - 4.0 * v[sb - 1] + v[sb - 2]) / (2.0 * dt);
        let ys: Vec<f64> = (a..=b).map(|k| v[k * stride]).collect();
        m[a..=b].copy_from_slice(&clamped_spline(&ys, h, d0, dn));
    }
    (m, constant)
}

/// A compact copy (format version 2) of the full library `full`: every `stride`-th sample of
/// each pattern as the knots of a cubic spline, its second derivatives stored beside them as
/// `f32` and the constant intervals as bits (`knot_moments`). The header, table and boundary constants are kept; only the
/// version, the stride, the data offsets and the checksum change. See `gaitmix_core::library`
/// for the layout and the evaluation.
pub fn compact(full: &[u8], stride: usize) -> Result<Vec<u8>, CompactError> {
    let lib = PatternLibrary::parse(full).map_err(CompactError::Library)?;
    if lib.stride != 1 {
        return Err(CompactError::AlreadyCompact(lib.stride));
    }
    if !(2..=MAX_STRIDE).contains(&stride) {
        return Err(CompactError::Stride(stride));
    }
    let n = lib.len();
    let table_end = HEADER_LEN + n * ENTRY_LEN;
    let mut out = full[..table_end].to_vec();
    let version = if lib.both_feet {
        VERSION_SPLINE_BOTH_FEET
    } else {
        VERSION_SPLINE
    };
    out[8..12].copy_from_slice(&version.to_le_bytes());
    out[104..108].copy_from_slice(&(stride as u32).to_le_bytes());
    let mut data = Vec::new();
    for i in 0..n {
        let info = lib
            .info(i)
            .ok_or(CompactError::Library(LibraryError::BadField("entry")))?;
        let samples = info.samples;
        if (samples - 1) % stride != 0 || samples < 3 {
            return Err(CompactError::Samples {
                pattern: i,
                samples,
                stride,
            });
        }
        let offset = (table_end + data.len()) as u64;
        let e = HEADER_LEN + i * ENTRY_LEN;
        out[e + 64..e + 72].copy_from_slice(&offset.to_le_bytes());
        let knots = (samples - 1) / stride + 1;
        let mut ys = [const { Vec::new() }; CHANNELS];
        let mut ms = [const { Vec::new() }; CHANNELS];
        let mut flags = vec![0u16; knots];
        for c in 0..CHANNELS {
            let v: Vec<f64> = (0..samples)
                .map(|j| lib.value(&info, j, c).unwrap_or(0.0))
                .collect();
            let (m, constant) = knot_moments(&v, stride, lib.sample_period);
            for (f, _) in flags.iter_mut().zip(&constant).filter(|(_, flat)| **flat) {
                *f |= 1 << c;
            }
            ms[c] = m;
            ys[c] = (0..knots).map(|k| v[k * stride]).collect();
        }
        for k in 0..knots {
            for y in &ys {
                data.extend_from_slice(&y[k].to_le_bytes());
            }
            for m in &ms {
                data.extend_from_slice(&(m[k] as f32).to_le_bytes());
            }
            data.extend_from_slice(&flags[k].to_le_bytes());
        }
    }
    out.extend_from_slice(&data);
    let sum = checksum(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    Ok(out)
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
    /// The lateral torso offset `y_T`, mm (absent: 0, a robot symmetric about its mid-plane).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub y_t_mm: f64,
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

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The manifest of a built library.
pub fn manifest(
    robot: &str,
    model_hash: u64,
    dt: f64,
    k: &Constants,
    patterns: &[Built],
) -> Manifest {
    let fp = |f: gaitmix_core::pose::GroundPose| {
        [r(f.x * 1e3, 3), r(f.y * 1e3, 3), r(f.yaw.to_degrees(), 4)]
    };
    Manifest {
        robot: robot.to_string(),
        model_hash: format!("{model_hash:016x}"),
        format_version: VERSION,
        sample_ms: dt * 1e3,
        x_t_mm: r(k.x_t * 1e3, 6),
        y_t_mm: r(k.y_t * 1e3, 6),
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
                family: b.spec.family.as_str().into(),
                group: match (b.spec.family, b.spec.turn_phase) {
                    (Family::Turn(_), 0) => "start-turn".into(),
                    (Family::Turn(_), 1) => "regular-turn".into(),
                    (Family::Turn(_), _) => "end-turn".into(),
                    _ => b.spec.group.as_str().into(),
                },
                corner_mm: b.spec.corner,
                start: fp(b.spec.start),
                end: fp(b.spec.end),
                duration_s: r((b.motion.len() - 1) as f64 * dt, 6),
                iterations: b.iterations,
                initial_avg_error_mm: r(b.initial_avg_error * 1e3, 6),
                avg_error_mm: r(b.eval.avg * 1e3, 6),
                max_error_mm: r(b.eval.max * 1e3, 6),
                min_zmp_margin_mm: r(b.eval.min_zmp_margin * 1e3, 3),
                min_joint_margin_deg: r(b.eval.min_joint_margin.to_degrees(), 3),
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A clamped cubic spline through the knots of a cubic, with its exact end slopes, is that
    /// cubic: the moments are its second derivative at every knot.
    #[test]
    fn the_clamped_spline_reproduces_a_cubic() {
        let f = |t: f64| 1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t;
        let d = |t: f64| 2.0 - 6.0 * t + 1.5 * t * t;
        let dd = |t: f64| -6.0 + 3.0 * t;
        let h = 0.005;
        let ts: Vec<f64> = (0..41).map(|k| k as f64 * h).collect();
        let y: Vec<f64> = ts.iter().map(|&t| f(t)).collect();
        let m = clamped_spline(&y, h, d(ts[0]), d(ts[40]));
        for (t, m) in ts.iter().zip(&m) {
            assert!((m - dd(*t)).abs() < 1e-6, "M({t}) = {m}, y'' = {}", dd(*t));
        }
    }

    /// A channel that rests, moves, and rests again: the rests are flagged constant and the
    /// moving stretch gets its own spline.
    #[test]
    fn constant_stretches_are_flagged() {
        let dt = 1e-3;
        let v: Vec<f64> = (0..=40)
            .map(|j| {
                let s = ((j as f64 - 10.0) / 20.0).clamp(0.0, 1.0);
                s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
            })
            .collect();
        let (m, constant) = knot_moments(&v, 5, dt);
        assert_eq!(m.len(), 9);
        assert_eq!(
            constant,
            [true, true, false, false, false, false, true, true]
        );
        assert_eq!((m[0], m[1], m[7], m[8]), (0.0, 0.0, 0.0, 0.0));
    }
}
