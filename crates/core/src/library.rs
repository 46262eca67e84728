//! The pattern-library file: typical patterns of one robot, read from `&[u8]` without
//! allocation and validated before use.
//!
//! Layout, little-endian throughout (version 1):
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 8 | magic `b"GAITMIX\x02"` (`b"GAITMIX\x01"`: the same layout, FNV-1a checksum) |
//! | 8 | 4 | format version (`u32`, = [`VERSION`]) |
//! | 12 | 4 | number of patterns `P` (`u32`) |
//! | 16 | 8 | model hash (`u64`, [`crate::model::Model::hash`]) |
//! | 24 | 8 | sample period, s (`f64`) |
//! | 32 | 40 | constants `x_T, K_x, K_y, V_y, z_c` (`f64` × 5, Eqs. (3)–(6)) |
//! | 72 | 4 | channels per sample `C` (`u32`, = [`CHANNELS`]) |
//! | 76 | 28 | pattern counts: start/normal/stop x-z, start/normal/stop y-z, turning (`u32` × 7) |
//! | 104 | 8 | reserved, zero (the stride of version 2) |
//! | 112 | 8 | constant `y_T` (`f64`): the torso's lateral offset at rest, 0 for a robot symmetric about its mid-plane |
//! | 120 | 8 | reserved, zero |
//! | 128 | 72 × P | pattern table ([`PatternInfo`]) |
//! | … | 8 × C × Σ n | samples, pattern after pattern, sample-major (`f64`) |
//! | end − 8 | 8 | XXH3-64 checksum of every byte before it (FNV-1a 64 under the `\x01` magic) |
//!
//! Table entry (72 bytes): family `u8` (0 x-z, 1 y-z, 2 turning), group `u8` (0 start,
//! 1 normal, 2 stop), turning phase `u8` (0 start, 1 regular, 2 end), flags `u8` (bit 0
//! backward, bit 1 outer foot), samples `u32`, turn angle rad `f64`, start footprint `x, y, yaw`
//! and end footprint `x, y, yaw` (`f64` × 6), data offset from the file start (`u64`).
//!
//! Channels, in the stance-sole frame of a left step: torso x, y, z, yaw; swing sole x, y, z,
//! yaw; reference ZMP x, y.
//!
//! **Versions 3 and 4** ([`VERSION_BOTH_FEET`], [`VERSION_SPLINE_BOTH_FEET`]) are versions 1 and
//! 2 for a robot that is not its own mirror image: the table holds right-foot patterns too, with
//! flag bit 2 set ([`PatternInfo::foot`]).
//!
//! **Version 2, compact** ([`VERSION_SPLINE`]): the same header and table, with the stride `k`
//! (`u32`, ≥ 2) at offset 104. A pattern of `n` samples stores only every `k`-th one, its
//! `(n − 1)/k + 1` knots (`n − 1` divisible by `k`), each as `C` values (`f64`), the `C` second
//! derivatives `M` of a cubic spline through them (`f32`), and a `u16` whose bit `c` says that
//! channel `c` is constant from this knot to the next: 122 bytes a knot instead of `8 C k`.
//! Reading sample `s = i k + r` of a channel gives `y_i` where its bit is set (a sole on the
//! ground, the ZMP held at a sole stay exactly as stored), and otherwise evaluates the spline
//! (`h = k · dt`, `B = r / k`, `A = 1 − B`):
//!
//! `y = y_i + B (y_{i+1} − y_i) + ((A³ − A) M_i + (B³ − B) M_{i+1}) h² / 6`,
//!
//! exact at the knots, both boundaries included, with a continuous second derivative inside each
//! moving stretch, so the whole-body ZMP of the 1 ms motion (second differences) stays smooth.
//! Every stored value must lie within ±[`MAX_VALUE`] and every `M` within ±[`MAX_MOMENT`]. The
//! writer is `gaitmix_patterns::library::compact`.

use crate::hash::{FNV_OFFSET, fnv1a64};
use crate::pose::GroundPose;

/// File magic of the libraries gaitmix writes: their checksum is XXH3-64.
pub const MAGIC: [u8; 8] = *b"GAITMIX\x02";
/// File magic of the libraries of earlier gaitmix releases: the same layout, an FNV-1a 64
/// checksum (read, never written).
pub const MAGIC_FNV: [u8; 8] = *b"GAITMIX\x01";
/// Format version of a library with every sample stored (`f64`).
pub const VERSION: u32 = 1;
/// Format version of a compact library: every `stride`-th sample and spline second derivatives.
pub const VERSION_SPLINE: u32 = 2;
/// Format version of a library with right-foot patterns of its own (a robot that is not its own
/// mirror image): version 1 with flag bit 2 in the table entries.
pub const VERSION_BOTH_FEET: u32 = 3;
/// The compact form of [`VERSION_BOTH_FEET`]: version 2 with flag bit 2.
pub const VERSION_SPLINE_BOTH_FEET: u32 = 4;
/// Bytes of one knot of a compact library: `CHANNELS` values (`f64`), second derivatives
/// (`f32`), and the constant-interval bits (`u16`).
pub const KNOT_LEN: usize = 12 * CHANNELS + 2;
/// Largest magnitude of a stored sample (m or rad): a library beyond it is refused, so mixing
/// (weights up to ±1, a few terms) stays far from overflow.
pub const MAX_VALUE: f64 = 1e3;
/// Largest magnitude of a stored spline second derivative (m/s² or rad/s²).
pub const MAX_MOMENT: f64 = 1e9;
/// Largest stride of a compact library.
pub const MAX_STRIDE: usize = 1000;
/// Most pace families (normal step times) of one robot: one library file each, the same
/// catalogue on the same grid with the same boundary constants (robot.toml `[patterns]
/// step_times_ms`).
pub const MAX_PACES: usize = 5;
/// Header size, bytes.
pub const HEADER_LEN: usize = 128;
/// Table entry size, bytes.
pub const ENTRY_LEN: usize = 72;
/// Channels per sample.
pub const CHANNELS: usize = 10;

/// Channel indices.
pub mod channel {
    /// Torso x, m.
    pub const TORSO_X: usize = 0;
    /// Torso y, m.
    pub const TORSO_Y: usize = 1;
    /// Torso z, m.
    pub const TORSO_Z: usize = 2;
    /// Torso yaw, rad.
    pub const TORSO_YAW: usize = 3;
    /// Swing sole x, m.
    pub const SWING_X: usize = 4;
    /// Swing sole y, m.
    pub const SWING_Y: usize = 5;
    /// Swing sole z, m.
    pub const SWING_Z: usize = 6;
    /// Swing sole yaw, rad.
    pub const SWING_YAW: usize = 7;
    /// Reference ZMP x, m.
    pub const ZMP_X: usize = 8;
    /// Reference ZMP y, m.
    pub const ZMP_Y: usize = 9;
}

/// Why a library file is rejected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LibraryError {
    /// Shorter than its header, table or data say.
    Truncated {
        /// Bytes needed.
        needed: usize,
        /// Bytes present.
        len: usize,
    },
    /// Not a gaitmix pattern library.
    BadMagic,
    /// Written by another format version.
    UnsupportedVersion(u32),
    /// The checksum does not match the content: the file is corrupted.
    BadChecksum {
        /// Stored checksum.
        stored: u64,
        /// Checksum of the content.
        computed: u64,
    },
    /// Built for another robot model or configuration.
    ModelMismatch {
        /// Hash stored in the library.
        library: u64,
        /// Hash of the model given.
        model: u64,
    },
    /// A header or table field is out of range.
    BadField(&'static str),
}

impl core::fmt::Display for LibraryError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LibraryError::Truncated { needed, len } => {
                write!(
                    f,
                    "pattern library truncated: {len} bytes, at least {needed} needed"
                )
            }
            LibraryError::BadMagic => write!(f, "not a gaitmix pattern library (bad magic)"),
            LibraryError::UnsupportedVersion(v) => {
                write!(
                    f,
                    "pattern library format version {v}, this build reads {VERSION} to {VERSION_SPLINE_BOTH_FEET}"
                )
            }
            LibraryError::BadChecksum { stored, computed } => write!(
                f,
                "pattern library corrupted: checksum {computed:016x}, file says {stored:016x}"
            ),
            LibraryError::ModelMismatch { library, model } => write!(
                f,
                "pattern library built for another robot (model hash {library:016x}, this robot {model:016x}); rebuild it with `gaitmix build-patterns`"
            ),
            LibraryError::BadField(what) => write!(f, "pattern library field out of range: {what}"),
        }
    }
}

impl core::error::Error for LibraryError {}

/// A turning type of Section 6.2, as one pattern belongs to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurnType {
    /// Turn per step, rad (positive).
    pub angle: f64,
    /// Backward turning walk.
    pub backward: bool,
    /// The swing (left) foot is the outer foot of the turn: the robot turns right.
    pub outer: bool,
}

/// Pattern family.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Family {
    /// Motion in the x-z plane (forward and backward steps), Table 1 row 1.
    Sagittal,
    /// Motion in the y-z plane (sideward steps), Table 1 row 2.
    Lateral,
    /// A turning segment of Section 6.2.
    Turn(TurnType),
}

impl Family {
    /// Its code in the library file: 0 x-z, 1 y-z, 2 turning.
    pub fn code(&self) -> u8 {
        match self {
            Family::Sagittal => 0,
            Family::Lateral => 1,
            Family::Turn(_) => 2,
        }
    }

    /// Short name: `x-z`, `y-z` or `turn`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Family::Sagittal => "x-z",
            Family::Lateral => "y-z",
            Family::Turn(_) => "turn",
        }
    }

    /// The turning type of a turning segment.
    pub fn turn(&self) -> Option<TurnType> {
        match self {
            Family::Turn(t) => Some(*t),
            _ => None,
        }
    }
}

/// Pattern group (Section 4.2): the vertical and rotational components and the step time are
/// the same for every pattern of one group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// First step, from rest.
    Start,
    /// A step of continuous walking.
    Normal,
    /// Last step, coming to rest.
    Stop,
}

impl Group {
    /// Its code in the library file: 0 start, 1 normal, 2 stop.
    pub fn code(self) -> u8 {
        match self {
            Group::Start => 0,
            Group::Normal => 1,
            Group::Stop => 2,
        }
    }

    /// Short name: `start`, `normal` or `stop`.
    pub fn as_str(self) -> &'static str {
        match self {
            Group::Start => "start",
            Group::Normal => "normal",
            Group::Stop => "stop",
        }
    }
}

/// The boundary constants of Eqs. (3)–(6) and the cart-table height the library was built with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryConstants {
    /// Eq. (3) `x_T`, m: how far ahead of the soles' midpoint the torso is at a boundary.
    pub x_t: f64,
    /// The lateral counterpart of `x_T`, m (left positive): the torso's offset that puts the
    /// CoM over the soles' midpoint at rest. The paper's robot is symmetric (`y_T = 0`, Eq. (4));
    /// a robot whose mass is off its mid-plane needs it.
    pub y_t: f64,
    /// Eq. (5) `K_x`, 1/s.
    pub k_x: f64,
    /// Eq. (6) `K_y`, 1/s.
    pub k_y: f64,
    /// Eq. (6) `V_y`, m/s.
    pub v_y: f64,
    /// Cart-table height, m.
    pub z_c: f64,
}

/// One table entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PatternInfo {
    /// Family (with the turning type of a turning segment).
    pub family: Family,
    /// Group.
    pub group: Group,
    /// Turning phase (0 start, 1 regular, 2 end); 0 for other families.
    pub turn_phase: u8,
    /// The swing foot the pattern is for: `Left`, or `Right` for the right-foot patterns of a
    /// robot that is not its own mirror image (stored, like every pattern, as a left step:
    /// the left step of the mirrored robot; see `gaitmix_core::mirror`).
    pub foot: crate::leg::Side,
    /// Number of samples.
    pub samples: usize,
    /// Swing sole at the start, relative to the stance sole.
    pub start: GroundPose,
    /// Swing sole at the end, relative to the stance sole.
    pub end: GroundPose,
    offset: usize,
}

/// A validated view of a library file.
#[derive(Clone, Copy, Debug)]
pub struct PatternLibrary<'a> {
    bytes: &'a [u8],
    n: usize,
    /// Hash of the model the library was built for.
    pub model_hash: u64,
    /// Sample period, s.
    pub sample_period: f64,
    /// Boundary constants.
    pub constants: BoundaryConstants,
    /// Pattern counts: start/normal/stop x-z, start/normal/stop y-z, turning.
    pub counts: [u32; 7],
    /// Samples per stored knot: 1 when every sample is stored (versions 1 and 3), the spline
    /// stride of a compact library (versions 2 and 4).
    pub stride: usize,
    /// True when the library holds right-foot patterns of its own (versions 3 and 4).
    pub both_feet: bool,
}

fn u32_at(b: &[u8], o: usize) -> u32 {
    let mut a = [0u8; 4];
    a.copy_from_slice(&b[o..o + 4]);
    u32::from_le_bytes(a)
}

fn u64_at(b: &[u8], o: usize) -> u64 {
    let mut a = [0u8; 8];
    a.copy_from_slice(&b[o..o + 8]);
    u64::from_le_bytes(a)
}

fn f64_at(b: &[u8], o: usize) -> f64 {
    f64::from_bits(u64_at(b, o))
}

fn f32_at(b: &[u8], o: usize) -> f32 {
    f32::from_bits(u32_at(b, o))
}

/// The checksum of a library's content (everything before the checksum itself): XXH3-64, or
/// FNV-1a 64 for content that begins with [`MAGIC_FNV`].
pub fn checksum(content: &[u8]) -> u64 {
    // FNV-1a takes a multiply per byte, one after another (about 55 ms for H6's 37 MB of
    // library and pace families, in every process that loads them); XXH3 reads 32 bytes a
    // step (about 5 ms).
    if content.starts_with(&MAGIC_FNV) {
        fnv1a64(FNV_OFFSET, content)
    } else {
        xxhash_rust::xxh3::xxh3_64(content)
    }
}

/// The file length that the table of a library of `n` patterns asks for (the end of its last
/// pattern's data and the checksum), read before anything is trusted; `None` when a field
/// overflows (garbage, not a short file).
fn data_needed(bytes: &[u8], n: usize, stride: usize) -> Option<usize> {
    let mut end = HEADER_LEN.checked_add(n.checked_mul(ENTRY_LEN)?)?;
    for i in 0..n {
        let o = HEADER_LEN + i * ENTRY_LEN;
        let samples = u32_at(bytes, o + 4) as usize;
        let offset = usize::try_from(u64_at(bytes, o + 64)).ok()?;
        let size = if stride == 1 {
            samples.checked_mul(8 * CHANNELS)?
        } else {
            (samples.saturating_sub(1) / stride + 1).checked_mul(KNOT_LEN)?
        };
        end = end.max(offset.checked_add(size)?);
    }
    end.checked_add(8)
}

impl<'a> PatternLibrary<'a> {
    /// Validates `bytes` as a library (structure and checksum) without checking the model.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, LibraryError> {
        let len = bytes.len();
        if len < HEADER_LEN + 8 {
            return Err(LibraryError::Truncated {
                needed: HEADER_LEN + 8,
                len,
            });
        }
        if bytes[0..8] != MAGIC && bytes[0..8] != MAGIC_FNV {
            return Err(LibraryError::BadMagic);
        }
        let version = u32_at(bytes, 8);
        let both_feet = matches!(version, VERSION_BOTH_FEET | VERSION_SPLINE_BOTH_FEET);
        let stride = match version {
            VERSION | VERSION_BOTH_FEET => 1,
            VERSION_SPLINE | VERSION_SPLINE_BOTH_FEET => {
                let k = u32_at(bytes, 104) as usize;
                if !(2..=MAX_STRIDE).contains(&k) {
                    return Err(LibraryError::BadField("stride"));
                }
                k
            }
            _ => return Err(LibraryError::UnsupportedVersion(version)),
        };
        let n = u32_at(bytes, 12) as usize;
        let table_end = n
            .checked_mul(ENTRY_LEN)
            .and_then(|t| t.checked_add(HEADER_LEN + 8))
            .ok_or(LibraryError::BadField("pattern count"))?;
        if len < table_end {
            return Err(LibraryError::Truncated {
                needed: table_end,
                len,
            });
        }
        let stored = u64_at(bytes, len - 8);
        let computed = checksum(&bytes[..len - 8]);
        if stored != computed {
            // A file cut short fails its checksum too; say so when its own table wants more.
            if let Some(needed) = data_needed(bytes, n, stride)
                && needed > len
            {
                return Err(LibraryError::Truncated { needed, len });
            }
            return Err(LibraryError::BadChecksum { stored, computed });
        }
        if u32_at(bytes, 72) as usize != CHANNELS {
            return Err(LibraryError::BadField("channel count"));
        }
        let sample_period = f64_at(bytes, 24);
        // At most a second: the spline of a compact library squares `stride · dt`.
        if !(sample_period.is_finite() && sample_period > 0.0 && sample_period <= 1.0) {
            return Err(LibraryError::BadField("sample period"));
        }
        let constants = BoundaryConstants {
            x_t: f64_at(bytes, 32),
            y_t: f64_at(bytes, 112),
            k_x: f64_at(bytes, 40),
            k_y: f64_at(bytes, 48),
            v_y: f64_at(bytes, 56),
            z_c: f64_at(bytes, 64),
        };
        // The constants place the torso at every boundary: a NaN here would walk as NaN.
        let c = [
            constants.x_t,
            constants.y_t,
            constants.k_x,
            constants.k_y,
            constants.v_y,
            constants.z_c,
        ];
        if !(c.iter().all(|v| v.is_finite()) && constants.z_c > 0.0) {
            return Err(LibraryError::BadField("boundary constants"));
        }
        let mut counts = [0u32; 7];
        for (k, c) in counts.iter_mut().enumerate() {
            *c = u32_at(bytes, 76 + 4 * k);
        }
        if counts.iter().map(|&c| c as usize).sum::<usize>() != n {
            return Err(LibraryError::BadField("pattern counts"));
        }
        let lib = PatternLibrary {
            bytes,
            n,
            model_hash: u64_at(bytes, 16),
            sample_period,
            constants,
            counts,
            stride,
            both_feet,
        };
        // Every entry must be well-formed and its samples inside the data area.
        let data_end = len - 8;
        for i in 0..n {
            let info = lib.read_info(i)?;
            if info.samples < 5 || (info.samples - 1) % stride != 0 {
                return Err(LibraryError::BadField("samples"));
            }
            let (records, record_len) = if stride == 1 {
                (info.samples, 8 * CHANNELS)
            } else {
                ((info.samples - 1) / stride + 1, KNOT_LEN)
            };
            let size = records
                .checked_mul(record_len)
                .ok_or(LibraryError::BadField("samples"))?;
            let end = info
                .offset
                .checked_add(size)
                .ok_or(LibraryError::BadField("data offset"))?;
            if info.offset < table_end - 8 || end > data_end {
                return Err(LibraryError::BadField("data offset"));
            }
            // A checksum only proves the bytes are as written; refuse non-finite or absurd
            // samples too.
            for r in 0..records {
                let o = info.offset + r * record_len;
                for c in 0..CHANNELS {
                    let y = f64_at(bytes, o + 8 * c);
                    let m = if stride == 1 {
                        0.0
                    } else {
                        f64::from(f32_at(bytes, o + 8 * CHANNELS + 4 * c))
                    };
                    if !(y.abs() <= MAX_VALUE && m.abs() <= MAX_MOMENT) {
                        return Err(LibraryError::BadField("sample out of range"));
                    }
                }
            }
        }
        Ok(lib)
    }

    /// Validates `bytes` and checks that the library was built for the model with hash
    /// `model_hash`.
    pub fn parse_for(bytes: &'a [u8], model_hash: u64) -> Result<Self, LibraryError> {
        let lib = Self::parse(bytes)?;
        if lib.model_hash != model_hash {
            return Err(LibraryError::ModelMismatch {
                library: lib.model_hash,
                model: model_hash,
            });
        }
        Ok(lib)
    }

    /// Number of patterns.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when the library holds no pattern.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    fn read_info(&self, i: usize) -> Result<PatternInfo, LibraryError> {
        let b = self.bytes;
        let o = HEADER_LEN + i * ENTRY_LEN;
        let turn = TurnType {
            angle: f64_at(b, o + 8),
            backward: b[o + 3] & 1 != 0,
            outer: b[o + 3] & 2 != 0,
        };
        let family = match b[o] {
            0 => Family::Sagittal,
            1 => Family::Lateral,
            2 => Family::Turn(turn),
            _ => return Err(LibraryError::BadField("family")),
        };
        let group = match b[o + 1] {
            0 => Group::Start,
            1 => Group::Normal,
            2 => Group::Stop,
            _ => return Err(LibraryError::BadField("group")),
        };
        let turn_phase = b[o + 2];
        // Flag bit 2 (a right-foot pattern) exists from version 3 on.
        let max_flags = if self.both_feet { 7 } else { 3 };
        if turn_phase > 2 || b[o + 3] > max_flags {
            return Err(LibraryError::BadField("turning phase or flags"));
        }
        let foot = if b[o + 3] & 4 != 0 {
            crate::leg::Side::Right
        } else {
            crate::leg::Side::Left
        };
        let fp = |k: usize| GroundPose {
            x: f64_at(b, o + 16 + 8 * k),
            y: f64_at(b, o + 24 + 8 * k),
            yaw: f64_at(b, o + 32 + 8 * k),
        };
        let info = PatternInfo {
            family,
            group,
            turn_phase,
            foot,
            samples: u32_at(b, o + 4) as usize,
            start: fp(0),
            end: fp(3),
            offset: u64_at(b, o + 64) as usize,
        };
        let finite = [
            turn.angle,
            info.start.x,
            info.start.y,
            info.start.yaw,
            info.end.x,
            info.end.y,
            info.end.yaw,
        ];
        if !finite.iter().all(|v| v.is_finite()) {
            return Err(LibraryError::BadField("footprint"));
        }
        Ok(info)
    }

    /// Table entry `i` (`None` past the end).
    pub fn info(&self, i: usize) -> Option<PatternInfo> {
        if i >= self.n {
            return None;
        }
        self.read_info(i).ok()
    }

    /// Value of `channel` at `sample` of pattern `info` (`None` out of range, or for an `info`
    /// that is not this library's).
    pub fn value(&self, info: &PatternInfo, sample: usize, channel: usize) -> Option<f64> {
        if sample >= info.samples || channel >= CHANNELS {
            return None;
        }
        if self.stride == 1 {
            let o = sample
                .checked_mul(CHANNELS)
                .and_then(|v| v.checked_add(channel))
                .and_then(|v| v.checked_mul(8))
                .and_then(|v| v.checked_add(info.offset))?;
            return self
                .bytes
                .get(o..o.checked_add(8)?)
                .map(|_| f64_at(self.bytes, o));
        }
        self.spline(info, sample, channel)
    }

    /// The spline of a compact library at `sample` (see the module docs).
    fn spline(&self, info: &PatternInfo, sample: usize, channel: usize) -> Option<f64> {
        let k = self.stride;
        let (i, r) = (sample / k, sample % k);
        // One bounds check for the knots read (validated at parse for this library's entries;
        // checked here too, so an `info` from elsewhere gives `None`).
        let first = i.checked_mul(KNOT_LEN)?.checked_add(info.offset)?;
        let end = first.checked_add(KNOT_LEN * (1 + usize::from(r != 0)))?;
        self.bytes.get(first..end)?;
        let at = |knot: usize| first + (knot - i) * KNOT_LEN;
        let y0 = f64_at(self.bytes, at(i) + 8 * channel);
        let flags = u16::from_le_bytes([
            self.bytes[at(i) + 12 * CHANNELS],
            self.bytes[at(i) + 12 * CHANNELS + 1],
        ]);
        if r == 0 || flags & (1 << channel) != 0 {
            return Some(y0);
        }
        let y1 = f64_at(self.bytes, at(i + 1) + 8 * channel);
        let m0 = f64::from(f32_at(self.bytes, at(i) + 8 * CHANNELS + 4 * channel));
        let m1 = f64::from(f32_at(self.bytes, at(i + 1) + 8 * CHANNELS + 4 * channel));
        let b = r as f64 / k as f64;
        let a = 1.0 - b;
        let h = k as f64 * self.sample_period;
        Some(y0 + b * (y1 - y0) + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0)
    }

    /// Number of samples of pattern `index` (`None` past the end): read from its table entry
    /// alone, without the rest of a [`PatternInfo`].
    pub fn samples_of(&self, index: usize) -> Option<usize> {
        if index >= self.n {
            return None;
        }
        Some(u32_at(self.bytes, HEADER_LEN + index * ENTRY_LEN + 4) as usize)
    }

    /// All channels of `sample` of pattern `index` (`None` out of range): [`sample`](Self::sample)
    /// without a [`PatternInfo`] at hand (two reads of its table entry, validated at parse).
    pub fn sample_at(&self, index: usize, sample: usize) -> Option<[f64; CHANNELS]> {
        let samples = self.samples_of(index)?;
        let o = HEADER_LEN + index * ENTRY_LEN;
        let offset = usize::try_from(u64_at(self.bytes, o + 64)).ok()?;
        let info = PatternInfo {
            family: Family::Sagittal,
            group: Group::Normal,
            turn_phase: 0,
            foot: crate::leg::Side::Left,
            samples,
            start: GroundPose::default(),
            end: GroundPose::default(),
            offset,
        };
        self.sample(&info, sample)
    }

    /// All channels of `sample` of pattern `info` (`None` as for [`value`](Self::value)).
    pub fn sample(&self, info: &PatternInfo, sample: usize) -> Option<[f64; CHANNELS]> {
        if sample >= info.samples {
            return None;
        }
        let mut out = [0.0; CHANNELS];
        if self.stride != 1 {
            for (c, v) in out.iter_mut().enumerate() {
                *v = self.spline(info, sample, c)?;
            }
            return Some(out);
        }
        let base = sample
            .checked_mul(8 * CHANNELS)
            .and_then(|v| v.checked_add(info.offset))?;
        // One bounds check for the whole sample (validated at parse), then plain reads.
        let bytes = self.bytes.get(base..base.checked_add(8 * CHANNELS)?)?;
        for (v, b) in out.iter_mut().zip(bytes.chunks_exact(8)) {
            let mut a = [0u8; 8];
            a.copy_from_slice(b);
            *v = f64::from_le_bytes(a);
        }
        Some(out)
    }
}
