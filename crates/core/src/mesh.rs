//! Mesh files named by a URDF's `<mesh filename>`: where they are (`package://`, `file://`,
//! absolute and relative paths, found the way ROS tools find them) and their vertices (STL binary
//! and ASCII, COLLADA, OBJ, read with `mesh-loader`). Feature `std`.
//!
//! gaitmix needs a mesh only as a cloud of points: its convex hull is the link's contact shape in
//! the simulator, and its lowest points make the sole that `gaitmix robot init` proposes. So a
//! mesh is read once, scaled by the URDF's `scale`, its vertices deduplicated, and nothing else
//! (faces, normals, materials) is kept.

use std::path::{Path, PathBuf};
use std::string::{String, ToString};
use std::vec::Vec;

use nalgebra::Point3;

/// Largest mesh file read, bytes: a foot mesh of a published humanoid is well under 10 MB.
pub const MAX_MESH_BYTES: u64 = 64 << 20;

/// Most vertices kept of one mesh (after deduplication); more is refused, not cut.
pub const MAX_MESH_VERTICES: usize = 1 << 20;

/// Why a mesh could not be found or read.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// No file exists at any place the URI can mean.
    #[error("mesh `{uri}` not found; looked at: {}", list(tried))]
    NotFound {
        /// The URDF's `filename`.
        uri: String,
        /// Every path that was tried, in order.
        tried: Vec<PathBuf>,
    },
    /// A URI scheme other than `package://` and `file://`.
    #[error("mesh `{uri}`: the scheme `{scheme}://` is not supported (package:// and file:// are)")]
    Scheme {
        /// The URDF's `filename`.
        uri: String,
        /// Its scheme.
        scheme: String,
    },
    /// The file could not be read or parsed.
    #[error("mesh {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the reader said.
        source: std::io::Error,
    },
    /// The path is not a regular file (a folder, a device).
    #[error("mesh {}: not a regular file", path.display())]
    NotAFile {
        /// The path.
        path: PathBuf,
    },
    /// The file is larger than [`MAX_MESH_BYTES`].
    #[error("mesh {} is {len} bytes, more than {MAX_MESH_BYTES}", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its length, bytes.
        len: u64,
    },
    /// The file holds no vertex, a vertex that is NaN or infinite, or more than
    /// [`MAX_MESH_VERTICES`].
    #[error("mesh {}: {message}", path.display())]
    Bad {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The URDF's `scale` is not three finite, positive numbers.
    #[error("mesh `{uri}`: scale {scale:?} must be three finite numbers > 0")]
    Scale {
        /// The URDF's `filename`.
        uri: String,
        /// The scale.
        scale: [f64; 3],
    },
}

fn list(paths: &[PathBuf]) -> String {
    let v: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
    v.join(", ")
}

/// The places `package://NAME` may mean, in the order ROS tools look: every folder of
/// `ROS_PACKAGE_PATH` (the folder `NAME` in it, or the folder itself when it is named `NAME`),
/// `share/NAME` under every folder of `AMENT_PREFIX_PATH` (ROS 2), then the folders above the
/// URDF: each one that is named `NAME`, and a folder `NAME` beside each (a package's `urdf/`
/// folder sits in the package; a description unpacked from a Python wheel sits beside its own
/// name).
pub fn package_roots(name: &str, urdf_path: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let env_dirs = |var: &str| -> Vec<PathBuf> {
        std::env::var_os(var)
            .map(|v| {
                std::env::split_paths(&v)
                    .filter(|p| !p.as_os_str().is_empty())
                    .collect()
            })
            .unwrap_or_default()
    };
    for dir in env_dirs("ROS_PACKAGE_PATH") {
        if dir.file_name().is_some_and(|n| n == name) {
            out.push(dir.clone());
        }
        out.push(dir.join(name));
    }
    for dir in env_dirs("AMENT_PREFIX_PATH") {
        out.push(dir.join("share").join(name));
    }
    let start = urdf_path
        .parent()
        .map(|p| {
            if p.as_os_str().is_empty() {
                Path::new(".")
            } else {
                p
            }
        })
        .unwrap_or(Path::new("."));
    let start = std::fs::canonicalize(start).unwrap_or_else(|_| start.to_path_buf());
    for dir in start.ancestors() {
        if dir.file_name().is_some_and(|n| n == name) {
            out.push(dir.to_path_buf());
        }
        out.push(dir.join(name));
    }
    out
}

/// The file a URDF `filename` names, for a URDF read from `urdf_path`: `package://NAME/REST`
/// under the first of [`package_roots`] that has `REST`, `file://PATH` and absolute paths as
/// they are, other paths relative to the URDF's folder.
pub fn resolve(uri: &str, urdf_path: &Path) -> Result<PathBuf, MeshError> {
    let dir = urdf_path.parent().unwrap_or(Path::new("."));
    let mut tried = Vec::new();
    if let Some(rest) = uri.strip_prefix("package://") {
        let (name, rel) = rest.split_once('/').unwrap_or((rest, ""));
        for root in package_roots(name, urdf_path) {
            let p = root.join(rel);
            if p.is_file() {
                return Ok(p);
            }
            if !tried.contains(&p) {
                tried.push(p);
            }
        }
    } else if let Some(path) = uri.strip_prefix("file://") {
        let p = PathBuf::from(path);
        if p.is_file() {
            return Ok(p);
        }
        tried.push(p);
    } else if let Some((scheme, _)) = uri.split_once("://") {
        return Err(MeshError::Scheme {
            uri: uri.to_string(),
            scheme: scheme.to_string(),
        });
    } else {
        let p = dir.join(uri);
        if p.is_file() {
            return Ok(p);
        }
        tried.push(p);
    }
    Err(MeshError::NotFound {
        uri: uri.to_string(),
        tried,
    })
}

/// The vertices of the mesh file at `path`, each multiplied by `scale`, without duplicates, in
/// the mesh's own frame (the URDF `<origin>` of the geometry places it in the link), m.
pub fn vertices(path: &Path, scale: [f64; 3]) -> Result<Vec<Point3<f64>>, MeshError> {
    let meta = std::fs::metadata(path).map_err(|source| MeshError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if !meta.is_file() {
        return Err(MeshError::NotAFile {
            path: path.to_path_buf(),
        });
    }
    let len = meta.len();
    if len > MAX_MESH_BYTES {
        return Err(MeshError::TooLarge {
            path: path.to_path_buf(),
            len,
        });
    }
    // Read at most one byte past the cap, whatever the metadata said (a file that grows, or
    // one whose length the file system does not know).
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| {
            std::io::Read::read_to_end(&mut std::io::Read::take(f, MAX_MESH_BYTES + 1), &mut bytes)
        })
        .map_err(|source| MeshError::Read {
            path: path.to_path_buf(),
            source,
        })?;
    if bytes.len() as u64 > MAX_MESH_BYTES {
        return Err(MeshError::TooLarge {
            path: path.to_path_buf(),
            len: bytes.len() as u64,
        });
    }
    let loader = mesh_loader::Loader::default().merge_meshes(true);
    let scene = loader
        .load_from_slice(&bytes, path)
        .map_err(|source| MeshError::Read {
            path: path.to_path_buf(),
            source,
        })?;
    let bad = |message: String| MeshError::Bad {
        path: path.to_path_buf(),
        message,
    };
    let mut raw: Vec<[f32; 3]> = Vec::new();
    for m in &scene.meshes {
        raw.extend(m.vertices.iter().copied());
    }
    if raw.iter().flatten().any(|v| !v.is_finite()) {
        return Err(bad("a vertex is NaN or infinite".into()));
    }
    raw.sort_by(|a, b| {
        a[0].total_cmp(&b[0])
            .then(a[1].total_cmp(&b[1]))
            .then(a[2].total_cmp(&b[2]))
    });
    raw.dedup();
    if raw.is_empty() {
        return Err(bad("no vertices".into()));
    }
    if raw.len() > MAX_MESH_VERTICES {
        return Err(bad(std::format!(
            "{} vertices, more than {MAX_MESH_VERTICES}",
            raw.len()
        )));
    }
    Ok(raw
        .iter()
        .map(|v| {
            Point3::new(
                v[0] as f64 * scale[0],
                v[1] as f64 * scale[1],
                v[2] as f64 * scale[2],
            )
        })
        .collect())
}
