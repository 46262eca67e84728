//! `gaitmix robot export-urdf URDF --out DIR`: a copy of a URDF for tools that need plain file
//! paths (MuJoCo's URDF import, which reads neither `package://` nor COLLADA): every `<mesh
//! filename>` becomes the absolute path of a binary STL in `DIR/meshes/`
//! (`gaitmix_core::urdf_export::export_resolved`; docs/robot.md).

use std::path::PathBuf;

use anyhow::Context;

/// Arguments of `gaitmix robot export-urdf`.
#[derive(clap::Args)]
pub struct Args {
    /// The robot's URDF.
    urdf: PathBuf,
    /// The folder to write the URDF (under its own file name) and its meshes (`meshes/`) into;
    /// created if missing. Files of the same names there are replaced.
    #[arg(long)]
    out: PathBuf,
}

/// Runs `gaitmix robot export-urdf`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let written = gaitmix::core::urdf_export::export_resolved(&args.urdf, &args.out)
        .with_context(|| format!("exporting {}", args.urdf.display()))?;
    outln!(
        "wrote {}; its meshes are binary STL files in {}",
        written.display(),
        written.with_file_name("meshes").display()
    )?;
    Ok(())
}
