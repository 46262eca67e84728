//! Where the published URDFs of `scripts/fetch-robots.sh` are, for the tests of the crates that
//! read them (this crate's `published.rs`, gaitmix-core's `urdf_export.rs`, by `#[path]`).

use std::path::{Path, PathBuf};

/// `rel` under `target/published-robots/`, which must exist.
pub fn published(rel: &str) -> PathBuf {
    let root = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../target/published-robots"
    ));
    let p = root.join(rel);
    assert!(
        p.is_file(),
        "{} is missing: run `bash scripts/fetch-robots.sh` first (scripts/test.sh does)",
        p.display()
    );
    p
}
