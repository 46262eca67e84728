//! Bad input at the command line: each bad input or fault ends with exit
//! code 1 (or clap's 2) and a message that names the input and what is wrong; no panic (101),
//! no abort (134), no device node replaced, no temporary file left, no walk cut without a word.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

pub(super) fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh scratch folder for one test.
pub(super) fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gaitmix-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

pub(super) fn gaitmix(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(args)
        .current_dir(root())
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .output()
        .expect("the CLI starts")
}

/// Asserts exit code `code` and a standard error that holds every one of `words`.
pub(super) fn assert_fails(out: &Output, code: i32, words: &[&str], what: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{what}: {stderr}");
    assert!(!stderr.contains("panicked"), "{what}: {stderr}");
    for w in words {
        assert!(stderr.contains(w), "{what}: `{w}` not in {stderr}");
    }
}

pub(super) fn p(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// A copy of H6's robot.toml with one line replaced, beside a copy of its URDF.
fn robot_with(dir: &Path, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("models/h6/robot.toml")).expect("robot.toml");
    assert!(text.contains(from), "{from}");
    std::fs::copy(root().join("models/h6/h6.urdf"), dir.join("h6.urdf")).expect("urdf");
    let path = dir.join("robot.toml");
    std::fs::write(&path, text.replacen(from, to, 1)).expect("robot.toml written");
    path
}

/// An error says what is wrong with the input and why, with its causes, and no backtrace even
/// when the user's shell sets `RUST_BACKTRACE` (anyhow prints one then).
#[test]
fn an_error_has_its_causes_and_no_backtrace_whatever_the_shell_sets() {
    let dir = scratch("backtrace");
    let robot = robot_with(&dir, "front_mm = 110.0", "front_mm = 111.0");
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(["run", "examples/forward.toml", "--robot", p(&robot)])
        .current_dir(root())
        .env("RUST_BACKTRACE", "1")
        .env("RUST_LIB_BACKTRACE", "1")
        .stdin(Stdio::null())
        .output()
        .expect("the CLI starts");
    assert_fails(&out, 1, &["Error: ", "built for another robot"], "run");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("backtrace"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A 20 MB string where a number belongs: the parser quotes the line, and the error was 120 MB.
/// Every line of an error is cut to 300 characters, the number of bytes left said.
#[test]
fn an_error_quoting_a_huge_input_line_stays_short() {
    let dir = scratch("huge-line");
    let scenario = dir.join("huge.toml");
    let huge = "x".repeat(20_000_000);
    std::fs::write(
        &scenario,
        format!("first = \"left\"\n[[step]]\nforward_mm = \"{huge}\"\n"),
    )
    .expect("scenario");
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(["run", p(&scenario)])
        .stdin(Stdio::null())
        .output()
        .expect("the CLI starts");
    assert_fails(&out, 1, &["Error: ", "line 3", "more bytes)"], "run");
    assert!(
        out.stderr.len() < 4_000,
        "{} bytes of error",
        out.stderr.len()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `build-patterns` with `walk.sample_ms = 5000` (or 1000) panicked in the cart-table solver;
/// `1e-6` and `normal_step_ms = 1e9` aborted out of memory.
#[test]
fn build_patterns_refuses_walk_timing_out_of_range() {
    let dir = scratch("timing");
    for (from, to, key) in [
        (
            "sample_ms = 1.0",
            "sample_ms = 5000.0",
            "walk.sample_ms = 5000",
        ),
        (
            "sample_ms = 1.0",
            "sample_ms = 1000.0",
            "walk.sample_ms = 1000",
        ),
        (
            "sample_ms = 1.0",
            "sample_ms = 1e-6",
            "walk.sample_ms = 0.000001",
        ),
        (
            "normal_step_ms = 1000.0",
            "normal_step_ms = 1e9",
            "walk.normal_step_ms = 1000000000",
        ),
    ] {
        let robot = robot_with(&dir, from, to);
        let out = gaitmix(&[
            "build-patterns",
            "--robot",
            p(&robot),
            "--out",
            p(&dir.join("lib")),
        ]);
        assert_fails(&out, 1, &[key, "must be"], to);
        assert!(!dir.join("lib").exists(), "{to}: nothing written");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Any command whose standard output is full (`> /dev/full`) panicked in println!.
#[test]
fn a_full_standard_output_is_an_error_not_a_panic() {
    let forward = root().join("examples/forward.toml");
    for args in [
        vec!["model"],
        vec!["run", p(&forward)],
        vec!["patterns", "inspect", "patterns/h6"],
        vec!["sim", p(&forward)],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
            .args(&args)
            .current_dir(root())
            .env_remove("RUST_BACKTRACE")
            .stdout(full)
            .output()
            .expect("the CLI starts");
        assert_fails(
            &out,
            1,
            &["writing to standard output", "No space left on device"],
            &args.join(" "),
        );
    }
}

/// Every number is range-checked, the option or key named: `--max-s inf` with a joystick
/// timeline grew the tick list without end; `--noise-n nan` was ignored; `--threads 0`
/// reported "on 0 thread(s)"; `verify --grid 0|1` said "checks miss their bounds".
#[test]
fn numbers_out_of_range_are_refused_with_their_name() {
    let joystick = root().join("examples/joystick.toml");
    let forward = root().join("examples/forward.toml");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["run", p(&joystick), "--max-s", "inf"], "--max-s inf"),
        (vec!["run", p(&forward), "--max-s", "nan"], "--max-s NaN"),
        (vec!["run", p(&forward), "--max-s", "0"], "--max-s 0"),
        (
            vec!["run", p(&forward), "--max-s", "1e9"],
            "--max-s 1000000000",
        ),
        (vec!["sim", p(&forward), "--max-s", "inf"], "--max-s inf"),
        (vec!["launch", p(&forward), "--max-s", "nan"], "--max-s NaN"),
        (vec!["launch", p(&forward), "--max-s", "0"], "--max-s 0"),
        (
            vec!["sim", p(&forward), "--noise-n", "nan"],
            "--noise-n NaN",
        ),
        (vec!["sim", p(&forward), "--noise-n=-1"], "--noise-n -1"),
        (vec!["demo", "--noise-n", "inf"], "--noise-n inf"),
        (vec!["build-patterns", "--threads", "0"], "--threads 0"),
        (vec!["verify", "--grid", "0"], "--grid 0"),
        (vec!["verify", "--grid", "1"], "--grid 1"),
        (vec!["verify", "--angle-step", "0"], "--angle-step 0"),
        (
            vec!["robot", "push-bound", "--push-s", "nan"],
            "--push-s NaN",
        ),
        (
            vec!["robot", "push-bound", "--balancer-n=-5"],
            "--balancer-n -5",
        ),
    ];
    for (args, name) in cases {
        let out = gaitmix(&args);
        assert_fails(&out, 1, &[name, "must be"], &args.join(" "));
    }
}

/// A launch refused for its inputs (a time limit out of range, a timeline that never stops)
/// touches no shared memory: it left its namespace's `global_mgmt` file in /dev/shm.
#[test]
fn a_refused_launch_leaves_no_shared_memory_file() {
    let dir = std::env::temp_dir().join(format!("gaitmix-it-{}-refused", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    let endless = dir.join("endless.toml");
    std::fs::write(
        &endless,
        "first = \"left\"\n[[input]]\nt_s = 0.0\nforward = 0.5\n",
    )
    .expect("scenario");
    let forward = root().join("examples/forward.toml");
    let ns = format!("it-{}-refused", std::process::id());
    let cases: [(Vec<&str>, &str); 2] = [
        (
            vec!["launch", p(&forward), "--max-s", "0", "--ns", &ns],
            "--max-s 0",
        ),
        (vec!["launch", p(&endless), "--ns", &ns], "never ends"),
    ];
    for (args, says) in cases {
        let out = gaitmix(&args);
        assert_fails(&out, 1, &[says], &args.join(" "));
        let left = gaitmix_ipc::Namespace::new(&ns).expect("ns").files();
        assert!(left.is_empty(), "{}: files left {left:?}", args.join(" "));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A scenario longer than the limit was cut at 600 s (`run`) or 300 s (`sim`) without a word:
/// refused before it runs, unless `--max-s` asks for the cut, which is then warned about.
#[test]
fn a_scenario_longer_than_the_limit_is_refused_or_cut_with_a_warning() {
    let dir = scratch("limit");
    let long = dir.join("long.toml");
    std::fs::write(&long, "[[step]]\nforward_mm = 90\n".repeat(100_000)).expect("scenario");
    for cmd in ["run", "sim"] {
        let out = gaitmix(&[cmd, p(&long)]);
        assert_fails(&out, 1, &["long.toml", "longer than", "--max-s"], cmd);
    }
    let endless = dir.join("endless.toml");
    std::fs::write(&endless, "[[input]]\nt_s = 0.0\nforward = 1.0\n").expect("scenario");
    for cmd in ["run", "sim", "launch"] {
        let out = gaitmix(&[cmd, p(&endless)]);
        assert_fails(&out, 1, &["endless.toml", "never ends"], cmd);
    }
    let out = gaitmix(&["run", p(&endless), "--max-s", "3"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: ") && stderr.contains("cut at --max-s 3 s"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A scenario whose every footprint is refused exited 0 with `--export` and wrote nothing; a
/// timeline that commands no step said "the generator refused every footprint (above)".
#[test]
fn a_walk_without_a_step_says_why() {
    let dir = scratch("nostep");
    let refused = root().join("crates/mixer/tests/fixtures/all_refused.toml");
    let csv = dir.join("walk.csv");
    let out = gaitmix(&["run", p(&refused), "--export", p(&csv)]);
    assert_fails(
        &out,
        1,
        &["all_refused.toml", "no step played", "refused all"],
        "run",
    );
    assert!(!csv.exists());
    let still = dir.join("still.toml");
    std::fs::write(&still, "[[input]]\nt_s = 0.0\n").expect("scenario");
    let out = gaitmix(&["run", p(&still)]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(stdout.contains("commands none"), "{stdout}");
    assert!(!stdout.contains("refused"), "{stdout}");
    let out = gaitmix(&["run", p(&still), "--export", p(&csv)]);
    assert_fails(&out, 1, &["still.toml", "nothing to export"], "export");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A file-size limit stands for a full disk (`trap '' XFSZ` makes the write fail with EFBIG
/// instead of killing the process): the export fails with its name, the old file stays, and
/// no temporary file is left.
#[cfg(unix)]
#[test]
fn a_failed_export_leaves_the_old_file_and_no_temporary_one() {
    let dir = scratch("full");
    let csv = dir.join("walk.csv");
    std::fs::write(&csv, "old\n").expect("old export");
    let script = format!(
        "trap '' XFSZ; ulimit -f 100; exec '{}' run examples/forward.toml --export '{}'",
        env!("CARGO_BIN_EXE_gaitmix"),
        p(&csv)
    );
    let out = Command::new("sh")
        .args(["-c", &script])
        .current_dir(root())
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("sh runs");
    assert_fails(
        &out,
        1,
        &["writing", "walk.csv", "File too large"],
        "limited",
    );
    assert_eq!(std::fs::read_to_string(&csv).expect("still there"), "old\n");
    let left: Vec<_> = std::fs::read_dir(&dir)
        .expect("dir")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(
        left,
        vec![std::ffi::OsString::from("walk.csv")],
        "no temporary file"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Outputs to a pipe were written to a temporary file renamed over the pipe: now the bytes go
/// through the pipe, which stays a pipe.
#[cfg(unix)]
#[test]
fn an_export_to_a_pipe_goes_through_it() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("fifo");
    let fifo = dir.join("walk.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().expect("mkfifo");
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(&fifo).expect("read the pipe"))
    };
    let out = gaitmix(&["run", "examples/forward.toml", "--export", p(&fifo)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = reader.join().expect("reader");
    assert!(
        bytes.starts_with(b"t,base_x"),
        "the CSV came through the pipe"
    );
    let kind = std::fs::symlink_metadata(&fifo)
        .expect("still there")
        .file_type();
    assert!(kind.is_fifo(), "still a pipe");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Run as root, `--export`, `plot -o` and `verify --svg` to a device replaced the device node
/// by a regular file. Device nodes made here (null and full, as /dev has them) stand for /dev,
/// so a failure cannot damage the machine; without root (no mknod) the pipe test above covers
/// the same path.
#[cfg(unix)]
#[test]
fn outputs_to_a_device_go_through_it_and_a_full_one_fails() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("dev");
    let null = dir.join("null");
    let full = dir.join("full");
    let made = Command::new("mknod")
        .arg(&null)
        .args(["c", "1", "3"])
        .status()
        .is_ok_and(|s| s.success())
        && Command::new("mknod")
            .arg(&full)
            .args(["c", "1", "7"])
            .status()
            .is_ok_and(|s| s.success());
    if !made {
        eprintln!("skipped: mknod needs root");
        return;
    }
    let log = dir.join("walk.mcap");
    let out = gaitmix(&["sim", "examples/forward.toml", "--log", p(&log)]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for args in [
        vec!["run", "examples/forward.toml", "--export", p(&null)],
        vec!["plot", p(&log), "-o", p(&null)],
        vec![
            "verify",
            "--grid",
            "2",
            "--angle-step",
            "10",
            "--svg",
            p(&null),
        ],
    ] {
        let out = gaitmix(&args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = gaitmix(&["run", "examples/forward.toml", "--export", p(&full)]);
    assert_fails(
        &out,
        1,
        &["writing", "full", "No space left on device"],
        "full device",
    );
    for node in [&null, &full] {
        let kind = std::fs::symlink_metadata(node).expect("node").file_type();
        assert!(
            kind.is_char_device(),
            "{} is still a device",
            node.display()
        );
    }
    let left = std::fs::read_dir(&dir).expect("dir").count();
    assert_eq!(
        left, 4,
        "null, full, the log and its picture; no temporary file"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `plot`'s write error named the input log.
#[test]
fn plot_names_the_picture_it_cannot_write() {
    let dir = scratch("plotout");
    let log = dir.join("walk.mcap");
    let out = gaitmix(&["sim", "examples/forward.toml", "--log", p(&log)]);
    assert!(out.status.success());
    let blocker = dir.join("file");
    std::fs::write(&blocker, "").expect("a file");
    let svg = blocker.join("walk.svg");
    let out = gaitmix(&["plot", p(&log), "-o", p(&svg)]);
    assert_fails(&out, 1, &["writing", "file/walk.svg"], "plot -o");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A copy of the H6 library folder whose library bytes went through `change`.
fn library_with(dir: &Path, change: impl Fn(&mut Vec<u8>)) -> PathBuf {
    let lib = dir.join("lib");
    std::fs::create_dir_all(&lib).expect("lib dir");
    let mut bytes = std::fs::read(root().join("patterns/h6/library.gmp")).expect("H6 library");
    change(&mut bytes);
    std::fs::write(lib.join("library.gmp"), &bytes).expect("library");
    std::fs::copy(
        root().join("patterns/h6/manifest.toml"),
        lib.join("manifest.toml"),
    )
    .expect("manifest");
    lib
}

/// `patterns inspect` said OK for libraries that `run` refuses (a corner pattern the mixer
/// needs is missing): both refuse it now, with the same reason.
#[test]
fn patterns_inspect_refuses_a_library_that_run_refuses() {
    use gaitmix::core::library::{ENTRY_LEN, HEADER_LEN, checksum};
    let dir = scratch("inspect");
    let lib = library_with(&dir, |b| {
        // The first stop x-z pattern (family 0, group 2) relabelled a normal one.
        let n = u32::from_le_bytes(b[12..16].try_into().expect("4 bytes")) as usize;
        let e = (0..n)
            .map(|i| HEADER_LEN + i * ENTRY_LEN)
            .find(|&o| b[o] == 0 && b[o + 1] == 2)
            .expect("a stop x-z pattern");
        b[e + 1] = 1;
        let end = b.len() - 8;
        let sum = checksum(&b[..end]);
        b[end..].copy_from_slice(&sum.to_le_bytes());
    });
    let out = gaitmix(&["patterns", "inspect", p(&lib)]);
    assert_fails(&out, 1, &["library.gmp", "lacks the stop x-z"], "inspect");
    let out = gaitmix(&["run", "examples/forward.toml", "--library", p(&lib)]);
    assert_fails(&out, 1, &["lacks the stop x-z"], "run");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A truncated library was reported as a checksum mismatch.
#[test]
fn a_truncated_library_is_reported_as_truncated() {
    let dir = scratch("trunc");
    let lib = library_with(&dir, |b| b.truncate(b.len() / 2));
    let out = gaitmix(&["patterns", "inspect", p(&lib)]);
    assert_fails(&out, 1, &["library.gmp", "truncated"], "inspect");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `plot` drew truncated logs without a warning, and chunks whose CRC fails.
#[test]
fn plot_warns_of_a_killed_log_and_refuses_a_corrupted_one() {
    let dir = scratch("plotlog");
    let log = dir.join("walk.mcap");
    let out = gaitmix(&["sim", "examples/forward.toml", "--log", p(&log)]);
    assert!(out.status.success());
    let bytes = std::fs::read(&log).expect("log");
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).expect("cut log");
    let out = gaitmix(&["plot", p(&cut)]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: ") && stderr.contains("cut.mcap ends without its summary"),
        "{stderr}"
    );
    assert!(dir.join("cut.svg").exists());
    let mut bad = bytes.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x10;
    let corrupt = dir.join("corrupt.mcap");
    std::fs::write(&corrupt, &bad).expect("corrupt log");
    let out = gaitmix(&["plot", p(&corrupt)]);
    assert_fails(&out, 1, &["corrupt.mcap"], "corrupt");
    assert!(!dir.join("corrupt.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `cadence = "natural"` with a library that has no pace families (Tern's library file alone,
/// without the folder's `pace-<ms>ms.gmp` beside it: one step time) is not refused, but it is
/// not quiet either: every step takes the nominal step time, and a warning says so; H6's
/// library (five families) and Tern's folder (four) walk it without the warning.
#[test]
fn a_natural_cadence_without_pace_families_is_warned_about() {
    let dir = scratch("unpaced");
    let sc = dir.join("natural.toml");
    std::fs::write(
        &sc,
        "first = \"left\"\ncadence = \"natural\"\n[[input]]\nt_s = 0.0\nforward = 0.5\n[[input]]\nt_s = 2.5\nforward = 0.0\n",
    )
    .expect("writes");
    let tern = gaitmix(&[
        "run",
        p(&sc),
        "--robot",
        "models/tern/robot.toml",
        "--library",
        "patterns/tern/library.gmp",
    ]);
    assert!(
        tern.status.success(),
        "{}",
        String::from_utf8_lossy(&tern.stderr)
    );
    let err = String::from_utf8_lossy(&tern.stderr);
    assert!(
        err.contains("warning:") && err.contains("no pace families"),
        "{err}"
    );
    let h6 = gaitmix(&["run", p(&sc)]);
    let paced = gaitmix(&[
        "run",
        p(&sc),
        "--robot",
        "models/tern/robot.toml",
        "--library",
        "patterns/tern",
    ]);
    for out in [h6, paced] {
        assert!(out.status.success());
        assert!(
            !String::from_utf8_lossy(&out.stderr).contains("no pace families"),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

/// `/dev/zero` as a scenario, a robot.toml, a URDF or a library was read until memory ran out:
/// each file is read up to a stated size, and beyond it the command ends with exit code 1,
/// naming the file and the size.
#[test]
fn a_file_without_end_is_read_up_to_its_limit_and_refused() {
    let dir = scratch("zero");
    let robot = dir.join("robot.toml");
    let text = std::fs::read_to_string(root().join("models/h6/robot.toml")).expect("robot.toml");
    let urdf_line = text
        .lines()
        .find(|l| l.starts_with("urdf = "))
        .expect("urdf key");
    std::fs::write(&robot, text.replacen(urdf_line, "urdf = \"/dev/zero\"", 1)).expect("robot");
    for (args, words) in [
        (
            vec!["run", "/dev/zero"],
            vec!["/dev/zero", "more than 67108864 bytes"],
        ),
        (
            vec!["run", "examples/forward.toml", "--robot", "/dev/zero"],
            vec!["/dev/zero", "more than 1048576 bytes"],
        ),
        (
            vec!["run", "examples/forward.toml", "--robot", p(&robot)],
            vec!["/dev/zero", "more than 16777216 bytes"],
        ),
        (
            vec!["run", "examples/forward.toml", "--library", "/dev/zero"],
            vec!["/dev/zero", "more than 1073741824 bytes"],
        ),
    ] {
        let out = gaitmix(&args);
        assert_fails(&out, 1, &words, &args.join(" "));
    }
    let _ = std::fs::remove_dir_all(&dir);
}
