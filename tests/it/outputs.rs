//! What the CLI writes never replaces what it reads: an output that names an input (through any
//! path, a symbolic link or a hard link) is refused before any work, with exit code 1 and a
//! message naming both, the input's bytes unchanged. No folder is made for an output file; what
//! holds no MCAP record is not "recovered" into an empty log; `patterns inspect` prints what the
//! library file holds and refuses a manifest that does not describe it or a broken pace family.

use std::path::{Path, PathBuf};

use super::bad_input::{assert_fails, gaitmix, p, root, scratch};

/// A folder holding a copy of H6's library and manifest (what `patterns compact` reads).
fn library_copy(dir: &Path) -> PathBuf {
    let lib = dir.join("lib");
    std::fs::create_dir_all(&lib).expect("library folder");
    for f in ["library.gmp", "manifest.toml"] {
        std::fs::copy(root().join("patterns/h6").join(f), lib.join(f)).expect("library file");
    }
    lib
}

#[test]
fn an_output_named_as_an_input_is_refused_and_the_input_kept() {
    let dir = scratch("over-input");
    let lib = library_copy(&dir);
    let scenario = dir.join("walk.toml");
    std::fs::copy(root().join("examples/forward.toml"), &scenario).expect("scenario");
    let log = dir.join("walk.mcap");
    std::fs::copy(root().join("fuzz/corpus/mcap_log/walk.mcap"), &log).expect("log");
    let urdf = dir.join("h6.urdf");
    std::fs::copy(root().join("models/h6/h6.urdf"), &urdf).expect("urdf");
    // Other names of the log: a symbolic link and a hard link.
    let symlink = dir.join("link.mcap");
    std::os::unix::fs::symlink(&log, &symlink).expect("symlink");
    let hardlink = dir.join("hard.mcap");
    std::fs::hard_link(&log, &hardlink).expect("hard link");
    let manifest = lib.join("manifest.toml");
    let library = lib.join("library.gmp");
    let cases: Vec<(Vec<&str>, &Path)> = vec![
        (
            vec!["patterns", "compact", p(&lib), "--out", p(&lib)],
            &library,
        ),
        (vec!["plot", p(&log), "-o", p(&log)], &log),
        (vec!["plot", p(&log), "-o", p(&symlink)], &log),
        (vec!["plot", p(&log), "-o", p(&hardlink)], &log),
        (vec!["log", "recover", p(&log), p(&hardlink)], &log),
        (
            vec!["run", p(&scenario), "--export", p(&scenario)],
            &scenario,
        ),
        (vec!["sim", p(&scenario), "--log", p(&scenario)], &scenario),
        (
            vec!["verify", "--library", p(&lib), "--svg", p(&manifest)],
            &manifest,
        ),
        (
            vec!["launch", p(&scenario), "--log", p(&scenario)],
            &scenario,
        ),
        (
            vec!["robot", "init", p(&urdf), "--out", p(&urdf), "--force"],
            &urdf,
        ),
    ];
    for (args, input) in cases {
        let before = std::fs::read(input).expect("input");
        let out = gaitmix(&args);
        let name = input.file_name().and_then(|n| n.to_str()).expect("name");
        assert_fails(&out, 1, &["is the input", name], &args.join(" "));
        assert!(
            std::fs::read(input).expect("input") == before,
            "{}: the input changed",
            args.join(" ")
        );
    }
    // Nothing but the inputs in the folder: no picture, no temporary file.
    let mut left: Vec<String> = std::fs::read_dir(&dir)
        .expect("folder")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(
        left,
        [
            "h6.urdf",
            "hard.mcap",
            "lib",
            "link.mcap",
            "walk.mcap",
            "walk.toml"
        ]
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn log_recover_takes_only_mcap_logs_and_makes_no_folder() {
    let dir = scratch("recover");
    let out_log = dir.join("out.mcap");
    // Not logs: nothing at all, and the MCAP magic followed by seeded garbage.
    let empty = dir.join("empty.mcap");
    std::fs::write(&empty, b"").expect("empty");
    let mut bytes = b"\x89MCAP0\r\n".to_vec();
    let mut rng = gaitmix::core::rng::SplitMix64::new(28);
    bytes.extend((0..300).map(|_| (rng.unit() * 256.0) as u8));
    let garbage = dir.join("garbage.mcap");
    std::fs::write(&garbage, &bytes).expect("garbage");
    for input in [Path::new("/dev/null"), &empty, &garbage] {
        let out = gaitmix(&["log", "recover", p(input), p(&out_log)]);
        assert_fails(&out, 1, &[p(input), "not an MCAP log"], p(input));
        assert!(!out_log.exists(), "{}: nothing written", input.display());
    }
    // A killed run's log into a folder that does not exist: an error, and no folder.
    let killed = root().join("fuzz/corpus/mcap_log/killed.mcap");
    let missing = dir.join("missing").join("out.mcap");
    let out = gaitmix(&["log", "recover", p(&killed), p(&missing)]);
    assert_fails(&out, 1, &["missing", "does not exist"], "missing folder");
    assert!(!dir.join("missing").exists(), "no folder made");
    // The same log into the folder that is there is recovered.
    let out = gaitmix(&["log", "recover", p(&killed), p(&out_log)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out_log.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn patterns_inspect_prints_what_the_library_file_holds() {
    let dir = scratch("inspect-reads");
    let lib = library_copy(&dir);
    let manifest = lib.join("manifest.toml");
    let text = std::fs::read_to_string(&manifest).expect("manifest");
    // The file's own figures: H6's cart height and format, read from library.gmp.
    let h6 = gaitmix::robots::h6::LIBRARY;
    let k = gaitmix::core::library::PatternLibrary::parse(h6)
        .expect("H6 library")
        .constants;
    let out = gaitmix(&["patterns", "inspect", p(&lib)]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("format v1")
            && stdout.contains(&format!("cart height {:.1} mm", k.z_c * 1e3)),
        "{stdout}"
    );
    // A manifest that says another format, or another cart height, is refused, naming the key.
    for (from, to, key) in [
        ("format_version = 1", "format_version = 2", "format v2"),
        (
            "z_c_mm = ",
            "z_c_mm = 9999.0\nold_z_c_mm = ",
            "z_c_mm = 9999",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        std::fs::write(&manifest, text.replacen(from, to, 1)).expect("manifest");
        let out = gaitmix(&["patterns", "inspect", p(&lib)]);
        assert_fails(&out, 1, &["does not describe", key], key);
    }
    std::fs::write(&manifest, &text).expect("manifest");
    // A pace family cut short beside it: named, as `run` refuses the folder.
    let pace = lib.join("pace-800ms.gmp");
    let bytes = std::fs::read(root().join("patterns/h6/pace-800ms.gmp")).expect("pace");
    std::fs::write(&pace, &bytes[..bytes.len() / 2]).expect("pace");
    let out = gaitmix(&["patterns", "inspect", p(&lib)]);
    assert_fails(&out, 1, &["pace-800ms.gmp", "truncated"], "truncated pace");
    let out = gaitmix(&["run", "examples/forward.toml", "--library", p(&lib)]);
    assert_fails(&out, 1, &["truncated"], "run on the same folder");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn names_from_data_stay_one_file_name_in_the_working_folder() {
    use gaitmix::output::file_name_part;
    assert_eq!(file_name_part("../../etc/x"), "______etc_x");
    assert_eq!(file_name_part("h6\nlib v2"), "h6_lib_v2");
    assert_eq!(file_name_part("tern-2_b"), "tern-2_b");
    assert_eq!(file_name_part(&"é".repeat(100)), "_".repeat(64));
}
