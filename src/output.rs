//! The one writer of every output file of the CLI (CSV exports, pictures, pattern libraries and
//! manifests, recovered logs): [`write_file`].
//!
//! - A **regular file** (or a path that does not exist yet) is written atomically: the bytes go
//!   to a new temporary file beside the target, are synced, and the temporary file is renamed
//!   over the target. A reader sees the old file or the new one, never half of one; on any error
//!   (a full disk, a file-size limit, a failed rename) the temporary file is removed and the
//!   target is left as it was. A symbolic link is followed: the file it points to is replaced,
//!   the link stays.
//! - Anything else, a **device** (`/dev/null`, `/dev/full`, a terminal), a **pipe** or a
//!   **socket**, and every existing path under `/dev/` or `/proc/` (`/dev/stdout` is a link to
//!   whatever standard output is, a regular file too), is opened and written directly, in
//!   append mode: renaming over it would replace the device node, the pipe, or what the shell
//!   redirected standard output to.
//!
//! The streaming MCAP log of a run is the one output that is not written here: it is written
//! in place as the run goes (see `gaitmix_sim::log`), so that a killed run leaves its messages.
//!
//! No output is written over one of the command's inputs ([`refuse_input`], checked before any
//! work): `plot walk.mcap -o walk.mcap` or `patterns compact DIR --out DIR` would replace the
//! log or the library they read. And no folder is made for a file: a misspelt folder is an
//! error, not a new tree (the commands that write into a folder, `build-patterns --out` and
//! `patterns compact --out`, make that folder themselves).

use std::fs::{self, File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// An output that names one of the command's inputs (the same file, through any path, link or
/// hard link).
#[derive(Debug, thiserror::Error)]
#[error("{output} is the input {input}; give another output (the input is kept as it is)")]
pub struct OverwritesInput {
    /// The output, as given.
    pub output: PathBuf,
    /// The input it names, as given.
    pub input: PathBuf,
}

/// Refuses an `output` that is one of `inputs` (compared as files: device and inode, so a
/// relative path, a symbolic link or a hard link to an input is caught too). Paths that do not
/// exist are no input; a device (`/dev/null`) given as both is no overwrite.
pub fn refuse_input<P: AsRef<Path>>(output: &Path, inputs: &[P]) -> Result<(), OverwritesInput> {
    if matches!(is_special(output), Ok(true)) {
        return Ok(());
    }
    for input in inputs {
        let input = input.as_ref();
        if same_file::is_same_file(output, input).unwrap_or(false) {
            return Err(OverwritesInput {
                output: output.to_path_buf(),
                input: input.to_path_buf(),
            });
        }
    }
    Ok(())
}

/// `text` (a robot's name from its URDF, a folder's name) as part of a file name in the working
/// folder: ASCII letters, digits, `-` and `_` kept, anything else (a `/`, `..`, a newline, a
/// space) made `_`, at most 64 characters: a robot named `../../etc/x` makes `gaitmix demo`
/// log to `demo-______etc_x.mcap` in the working folder, not outside it.
pub fn file_name_part(text: &str) -> String {
    text.chars()
        .take(64)
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Writes `bytes` to `path`: atomically for a regular file, directly for a device or a pipe
/// (see the module docs). The folder it goes into must exist.
pub fn write_file(path: &Path, bytes: &[u8]) -> io::Result<()> {
    if is_special(path)? {
        return write_direct(path, bytes);
    }
    // Replace the file a symbolic link points to, not the link.
    let target = match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => fs::canonicalize(path)?,
        _ => path.to_path_buf(),
    };
    write_atomic(&target, bytes)
}

/// True for a path to write directly: an existing file that is not a regular one, or an
/// existing one under `/dev/` or `/proc/` (`/dev/stdout` redirected to a file).
fn is_special(path: &Path) -> io::Result<bool> {
    match fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            "is a directory",
        )),
        Ok(m) => Ok(!m.is_file() || path.starts_with("/dev") || path.starts_with("/proc")),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(e),
    }
}

fn write_direct(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut f = OpenOptions::new().append(true).open(path)?;
    f.write_all(bytes)?;
    f.flush()
}

/// A temporary file beside the target, removed on drop unless it was renamed.
struct TempFile {
    path: PathBuf,
    renamed: bool,
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.renamed {
            // Nothing more can be done about a temporary file that cannot be removed; the
            // error that got us here is the one to report.
            let _ = fs::remove_file(&self.path);
        }
    }
}

fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(io::Error::new(
            io::ErrorKind::NotFound,
            format!("the folder {} does not exist", dir.display()),
        ));
    }
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "not a file name"))?
        .to_string_lossy()
        .into_owned();
    let (file, mut tmp) = create_temp(dir, &name)?;
    write_synced(file, bytes)?;
    fs::rename(&tmp.path, path)?;
    tmp.renamed = true;
    Ok(())
}

/// A new file `.NAME.tmp<pid>-<k>` in `dir` (never an existing one).
fn create_temp(dir: &Path, name: &str) -> io::Result<(File, TempFile)> {
    let pid = std::process::id();
    let mut k = 0u32;
    loop {
        let path = dir.join(format!(".{name}.tmp{pid}-{k}"));
        match OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(f) => {
                return Ok((
                    f,
                    TempFile {
                        path,
                        renamed: false,
                    },
                ));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && k < 100 => k += 1,
            Err(e) => return Err(e),
        }
    }
}

fn write_synced(mut f: File, bytes: &[u8]) -> io::Result<()> {
    f.write_all(bytes)?;
    f.sync_all()
}
