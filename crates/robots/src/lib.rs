//! # gaitmix-robots
//!
//! The robots built into gaitmix, so that every crate's tests, the CLI and the Python module
//! share one copy of them: **H6**, the University of Tokyo humanoid of the paper (`models/h6/`:
//! URDF generated from public figures, `robot.toml`; `patterns/h6/library.gmp`: its pattern
//! library, rebuilt by `gaitmix build-patterns`), and **Tern**, a second robot made up for the
//! project to be everything H6 is not (`models/tern/`, `patterns/tern/`).
//!
//! [`init`] proposes a first robot.toml for any humanoid URDF (`gaitmix robot init`). The
//! crate's one error type is [`Error`]: a robot that does not load, a library file that cannot be
//! read, a URDF `init` cannot work with.
//!
//! Without the default feature `load` the crate is `#![no_std]` and gives the files as bytes.
#![no_std]

#[cfg(feature = "load")]
extern crate std;

#[cfg(feature = "load")]
pub mod error;
#[cfg(feature = "load")]
pub mod init;

#[cfg(feature = "load")]
pub use error::{Error, Result};

/// H6: 55 kg, 1361 mm, 35 DOF (the paper's robot).
pub mod h6 {
    /// Its `robot.toml`.
    pub const ROBOT_TOML: &str = include_str!("../../../models/h6/robot.toml");
    /// Its URDF.
    pub const URDF: &str = include_str!("../../../models/h6/h6.urdf");
    /// Its pattern library (format version 1, 1 ms samples).
    pub static LIBRARY: &[u8] = include_bytes!("../../../patterns/h6/library.gmp");
    /// Its other pace families (robot.toml `[patterns] step_times_ms`: 600, 800, 1100 and
    /// 1400 ms beside the 1000 ms of [`LIBRARY`]), ascending: `patterns/h6/pace-<ms>ms.gmp`.
    pub static PACES: &[&[u8]] = &[
        include_bytes!("../../../patterns/h6/pace-600ms.gmp"),
        include_bytes!("../../../patterns/h6/pace-800ms.gmp"),
        include_bytes!("../../../patterns/h6/pace-1100ms.gmp"),
        include_bytes!("../../../patterns/h6/pace-1400ms.gmp"),
    ];

    /// The loaded and validated H6.
    #[cfg(feature = "load")]
    pub fn robot() -> Result<gaitmix_core::load::LoadedRobot, gaitmix_core::load::LoadError> {
        let mut r = gaitmix_core::load::load_robot_from_str(ROBOT_TOML, URDF)?;
        r.urdf_path = "models/h6/h6.urdf (built in)".into();
        Ok(r)
    }
}

/// Tern: 33 kg, 1.18 m, made up for gaitmix (`models/tern/`): numerical IK, right-leg axes not
/// mirrored, the CoM 10 mm off the mid-plane, 52 mm wide feet with +-15 deg of ankle roll. Its
/// library holds right-foot patterns of its own (format version 4, compact), with pace families
/// from 0.98 to 1.53 s.
pub mod tern {
    /// Its `robot.toml` (`gaitmix robot init` + its `[patterns]` section, commented in the file).
    pub const ROBOT_TOML: &str = include_str!("../../../models/tern/robot.toml");
    /// Its URDF.
    pub const URDF: &str = include_str!("../../../models/tern/tern.urdf");
    /// Its pattern library (compact, stride 5, both feet).
    pub static LIBRARY: &[u8] = include_bytes!("../../../patterns/tern/library.gmp");
    /// Its other pace families (robot.toml `[patterns] step_times_ms`: 981, 1199, 1308 and
    /// 1526 ms beside the 1090 ms of [`LIBRARY`]), ascending: `patterns/tern/pace-<ms>ms.gmp`,
    /// compact at strides 3, 11, 4 and 7 (the nearest to 5 that fit their steps' sample counts).
    pub static PACES: &[&[u8]] = &[
        include_bytes!("../../../patterns/tern/pace-981ms.gmp"),
        include_bytes!("../../../patterns/tern/pace-1199ms.gmp"),
        include_bytes!("../../../patterns/tern/pace-1308ms.gmp"),
        include_bytes!("../../../patterns/tern/pace-1526ms.gmp"),
    ];

    /// The loaded and validated Tern.
    #[cfg(feature = "load")]
    pub fn robot() -> Result<gaitmix_core::load::LoadedRobot, gaitmix_core::load::LoadError> {
        let mut r = gaitmix_core::load::load_robot_from_str(ROBOT_TOML, URDF)?;
        r.urdf_path = "models/tern/tern.urdf (built in)".into();
        Ok(r)
    }
}

/// The robot of the `robot.toml` at `path`, or the built-in H6 when `path` is `None`.
#[cfg(feature = "load")]
pub fn load(
    path: Option<&std::path::Path>,
) -> Result<gaitmix_core::load::LoadedRobot, gaitmix_core::load::LoadError> {
    match path {
        Some(p) => gaitmix_core::load::load_robot(p),
        None => h6::robot(),
    }
}

/// The pace families beside the library at `path` (a folder's `pace-<ms>ms.gmp` files, by step
/// time; none for a file), or the built-in H6's when `path` is `None`.
#[cfg(feature = "load")]
pub fn paces(
    path: Option<&std::path::Path>,
) -> Result<std::vec::Vec<std::borrow::Cow<'static, [u8]>>> {
    use std::borrow::Cow;
    let Some(dir) = path.filter(|p| p.is_dir()) else {
        return Ok(match path {
            None => h6::PACES.iter().map(|b| Cow::Borrowed(*b)).collect(),
            Some(_) => std::vec::Vec::new(),
        });
    };
    let err = |source: std::io::Error| Error::Read {
        path: dir.to_path_buf(),
        source,
    };
    let mut found = std::vec::Vec::new();
    for entry in std::fs::read_dir(dir).map_err(err)? {
        let name = entry.map_err(err)?.file_name();
        let Some(name) = name.to_str() else { continue };
        let ms = name
            .strip_prefix("pace-")
            .and_then(|r| r.strip_suffix("ms.gmp"))
            .and_then(|v| v.parse::<u32>().ok());
        if let Some(ms) = ms {
            found.push((ms, dir.join(name)));
        }
    }
    found.sort();
    found
        .into_iter()
        .map(|(_, f)| read(f).map(Cow::Owned))
        .collect()
}

/// The bytes of the file at `path`.
#[cfg(feature = "load")]
fn read(path: std::path::PathBuf) -> Result<std::vec::Vec<u8>> {
    gaitmix_core::load::read_at_most(&path, MAX_LIBRARY_BYTES)
        .map_err(|source| Error::Read { path, source })
}

/// The most a pattern library file is read of, bytes (H6's largest pace family is 11 MB).
#[cfg(feature = "load")]
pub const MAX_LIBRARY_BYTES: u64 = 1 << 30;

/// The pattern library of the folder (its `library.gmp`) or file at `path`, or the built-in H6
/// library when `path` is `None`.
#[cfg(feature = "load")]
pub fn library(path: Option<&std::path::Path>) -> Result<std::borrow::Cow<'static, [u8]>> {
    match path {
        None => Ok(std::borrow::Cow::Borrowed(h6::LIBRARY)),
        Some(p) => {
            let file = if p.is_dir() {
                p.join("library.gmp")
            } else {
                p.to_path_buf()
            };
            read(file).map(std::borrow::Cow::Owned)
        }
    }
}
