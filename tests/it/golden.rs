//! Behaviour goldens: digests of what the `gaitmix` CLI writes, taken before a refactor and
//! committed in `tests/golden/digests.toml`, so a change of shape that changes a single bit of
//! behaviour fails here.
//!
//! - `gaitmix run examples/<name>.toml --export` for every example scenario: the FNV-1a 64
//!   digest of the CSV bytes (whole-body motion at 1 ms, every value as shortest round-trip text);
//!   H6's walks, and Tern's (`examples/tern_*.toml`) on `models/tern/` and `patterns/tern/`;
//! - `gaitmix demo --quick --log`: per topic, the digest of every message's log time, publish
//!   time and JSON payload, in file order (the simulated walk on rapier, balancer on);
//! - `patterns/h6/library.gmp`: the digest of its bytes (the rebuild test in
//!   `pattern_library.rs` checks that the builder still writes exactly these bytes).
//!
//! A change that is *meant* to change behaviour regenerates the file with
//! `GAITMIX_BLESS=1 cargo test --release --test it golden` and says why in its commit message.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use gaitmix_core::hash::{FNV_OFFSET, fnv1a64};

const DIGESTS: &str = "tests/golden/digests.toml";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gaitmix-golden-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// Runs the CLI in the repository's root; it must succeed.
pub(super) fn cli(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the CLI starts");
    assert!(
        out.status.success(),
        "gaitmix {args:?}: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
}

fn hex(h: u64) -> String {
    format!("{h:016x}")
}

/// Digests of the CSV export of every example scenario, by file stem.
fn run_exports() -> BTreeMap<String, String> {
    let dir = scratch("run");
    let mut out = BTreeMap::new();
    let mut examples: Vec<PathBuf> = std::fs::read_dir(root().join("examples"))
        .expect("examples/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    examples.sort();
    for ex in examples {
        let stem = ex.file_stem().expect("stem").to_string_lossy().to_string();
        let csv = dir.join(format!("{stem}.csv"));
        let mut args = vec![
            "run",
            ex.to_str().expect("utf-8 path"),
            "--export",
            csv.to_str().expect("utf-8 path"),
        ];
        // An example named for Tern is Tern's walk, on its library and pace families.
        if stem.starts_with("tern_") {
            args.extend([
                "--robot",
                "models/tern/robot.toml",
                "--library",
                "patterns/tern",
            ]);
        }
        cli(&args);
        let bytes = std::fs::read(&csv).expect("the export");
        out.insert(stem, hex(fnv1a64(FNV_OFFSET, &bytes)));
    }
    let _ = std::fs::remove_dir_all(&dir);
    out
}

/// Per-topic digests of the demo's MCAP messages (log time, publish time, payload, in order).
fn demo_messages() -> BTreeMap<String, String> {
    let dir = scratch("demo");
    let log = dir.join("demo.mcap");
    cli(&[
        "demo",
        "--quick",
        "--log",
        log.to_str().expect("utf-8 path"),
    ]);
    let bytes = std::fs::read(&log).expect("the log");
    let mut topics: BTreeMap<String, (u64, u64)> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).expect("a complete MCAP file") {
        let m = m.expect("a readable message");
        let e = topics
            .entry(m.channel.topic.clone())
            .or_insert((FNV_OFFSET, 0));
        e.0 = fnv1a64(e.0, &m.log_time.to_le_bytes());
        e.0 = fnv1a64(e.0, &m.publish_time.to_le_bytes());
        e.0 = fnv1a64(e.0, &(m.data.len() as u64).to_le_bytes());
        e.0 = fnv1a64(e.0, &m.data);
        e.1 += 1;
    }
    let _ = std::fs::remove_dir_all(&dir);
    topics
        .into_iter()
        .map(|(t, (h, n))| (t, format!("{} x{n}", hex(h))))
        .collect()
}

fn library() -> String {
    let bytes = std::fs::read(root().join("patterns/h6/library.gmp")).expect("the H6 library");
    hex(fnv1a64(FNV_OFFSET, &bytes))
}

fn render(sections: &[(&str, BTreeMap<String, String>)]) -> String {
    let mut s = String::from(
        "# Behaviour goldens (tests/it/golden.rs): FNV-1a 64 digests of what the CLI writes.\n\
         # Regenerate only for a change meant to change behaviour:\n\
         #   GAITMIX_BLESS=1 cargo test --release --test it golden\n",
    );
    for (name, map) in sections {
        s.push_str(&format!("\n[{name}]\n"));
        for (k, v) in map {
            s.push_str(&format!("{k:?} = {v:?}\n"));
        }
    }
    s
}

fn parse(text: &str) -> BTreeMap<String, BTreeMap<String, String>> {
    toml::from_str(text).expect("tests/golden/digests.toml is TOML")
}

#[test]
fn cli_outputs_match_the_committed_goldens() {
    let mut lib = BTreeMap::new();
    lib.insert("h6".to_string(), library());
    let sections = [
        ("run_export", run_exports()),
        ("demo_mcap", demo_messages()),
        ("library", lib),
    ];
    let text = render(&sections);
    let path = root().join(DIGESTS);
    if std::env::var_os("GAITMIX_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap_or(Path::new("."))).expect("golden dir");
        std::fs::write(&path, &text).expect("writing the goldens");
        println!("wrote {}", path.display());
        return;
    }
    let committed = std::fs::read_to_string(&path).expect("tests/golden/digests.toml");
    let (want, got) = (parse(&committed), parse(&text));
    let mut diffs = Vec::new();
    for (section, entries) in &want {
        for (k, v) in entries {
            let now = got.get(section).and_then(|m| m.get(k));
            if now != Some(v) {
                diffs.push(format!("[{section}] {k}: committed {v}, now {now:?}"));
            }
        }
    }
    for (section, entries) in &got {
        for k in entries.keys() {
            if want.get(section).is_none_or(|m| !m.contains_key(k)) {
                diffs.push(format!("[{section}] {k}: new, not in the goldens"));
            }
        }
    }
    assert!(diffs.is_empty(), "behaviour changed:\n{}", diffs.join("\n"));
}
