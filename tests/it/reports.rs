//! What the CLI reports, checked against itself and the physics: `sim`'s per-step footprints
//! relative to the stance sole, its progress lines when standard error is not a terminal, the
//! demo's file names per run, and the compact library's manifest holding its own figures.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gaitmix-reports-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// Runs the CLI in `dir` with standard output and error piped (not terminals).
fn gaitmix(dir: &Path, args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the CLI runs");
    assert!(
        out.status.success(),
        "gaitmix {args:?}: {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The numbers in `s`, in order (signs kept).
fn numbers(s: &str) -> Vec<f64> {
    s.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+'))
        .filter_map(|w| w.trim_start_matches('+').parse().ok())
        .collect()
}

/// The value of column `name` in the row of the run table whose first cell starts with `row`.
fn table_cell(stdout: &str, row: &str, name: &str) -> String {
    let mut lines = stdout.lines();
    let header = lines.next().expect("a header");
    let start = header.find(name).expect("the column") + name.len();
    let line = lines.find(|l| l.starts_with(row)).expect("the row");
    // Columns are right-aligned to their header's end.
    let cell = &line[..start.min(line.len())];
    cell.rsplit(' ').next().unwrap_or("").to_string()
}

#[test]
fn sim_reports_each_footprint_relative_to_the_stance_sole_and_its_progress() {
    let dir = scratch("sim");
    let scenario = root().join("examples/forward.toml");
    let out = gaitmix(
        &dir,
        &[
            "sim",
            scenario.to_str().expect("utf-8"),
            "--log",
            "fwd.mcap",
        ],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    // The scenario's footprints, then the stopping step's (0 forward).
    let text = std::fs::read_to_string(&scenario).expect("scenario");
    let forward: Vec<f64> = text
        .lines()
        .filter_map(|l| l.strip_prefix("forward_mm = "))
        .map(|v| v.trim().parse().expect("a number"))
        .chain([0.0])
        .collect();
    let steps: Vec<&str> = stdout
        .lines()
        .filter(|l| l.trim_start().starts_with("step "))
        .collect();
    assert_eq!(steps.len(), forward.len(), "{stdout}");
    let mut width = None;
    let mut largest = 0.0f64;
    for (line, fwd) in steps.iter().zip(&forward) {
        // step N foot (cx, cy mm, cyaw deg) achieved (ax, ay mm, ayaw deg) error e mm y deg
        let v = numbers(line);
        let [_, cx, cy, _, ax, ay, _, err, _] = v[..] else {
            panic!("{line}: {v:?}")
        };
        // Commanded: the footprint itself, straight ahead of the stance sole, at the stance
        // width on the swing foot's side.
        assert_eq!(cx, *fwd, "{line}");
        let left = line.contains(" Left ");
        assert_eq!(cy > 0.0, left, "{line}");
        let w = *width.get_or_insert(cy.abs());
        assert_eq!(cy.abs(), w, "{line}");
        // The error printed is the distance between the two printed footprints (each rounded
        // to 0.05 mm, the error too).
        let d = (cx - ax).hypot(cy - ay);
        assert!((d - err).abs() <= 0.15, "{line}: |c - a| = {d:.3} mm");
        largest = largest.max(err);
    }
    // The table's largest footprint error is the largest of the steps'.
    let fp: f64 = table_cell(&stdout, "scenario", "fp mm")
        .parse()
        .expect("fp mm");
    assert_eq!(fp, largest, "{stdout}");
    // Progress on a standard error that is no terminal: a line every 5 s simulated, and one at
    // the end, whose time is the run's (as its picture's title gives it).
    let progress: Vec<f64> = stderr
        .lines()
        .filter_map(|l| l.strip_prefix("simulating: t = "))
        .map(|l| numbers(l)[0])
        .collect();
    assert!(!progress.is_empty(), "stderr: {stderr}");
    for (k, t) in progress.iter().enumerate() {
        assert!(*t >= 5.0 * (k + 1) as f64 - 1e-9, "{progress:?}");
    }
    let end = stderr
        .lines()
        .find_map(|l| l.strip_prefix("simulating: ended at t = "))
        .map(|l| numbers(l)[0])
        .expect("an end line");
    assert!(progress.iter().all(|t| *t <= end));
    let svg = std::fs::read_to_string(dir.join("fwd.svg")).expect("the picture");
    assert!(
        svg.contains(&format!(
            "balancer on, {} steps, t = {end:.1} s",
            steps.len()
        )),
        "title of {}",
        dir.join("fwd.svg").display()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn each_demo_run_writes_its_own_files_and_says_how_it_ended() {
    let dir = scratch("demo");
    let out = gaitmix(&dir, &["demo", "--no-balancer", "--quick"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(dir.join("demo-no-balancer.mcap").exists(), "{stdout}");
    assert!(dir.join("demo-no-balancer.svg").exists());
    assert!(!dir.join("demo.mcap").exists() && !dir.join("demo.svg").exists());
    // The picture's title says what ran and how it ended, as the table does.
    let svg = std::fs::read_to_string(dir.join("demo-no-balancer.svg")).expect("the picture");
    assert!(svg.contains("balancer off"));
    let fell = table_cell(&stdout, "demo, balancer off", "fell");
    let steps = table_cell(&stdout, "demo, balancer off", "steps");
    match fell.strip_suffix('s') {
        Some(t) => assert!(
            svg.contains(&format!("fell at step {steps} / t = {t} s")),
            "fell at {t} s, step {steps}: title not found"
        ),
        None => assert!(svg.contains(&format!("balancer off, {steps} steps"))),
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_compact_manifest_holds_the_compact_librarys_own_figures() {
    let dir = scratch("compact");
    let full = root().join("patterns/h6");
    gaitmix(
        &dir,
        &[
            "patterns",
            "compact",
            full.to_str().expect("utf-8"),
            "--out",
            "c",
        ],
    );
    let read = |p: &Path| -> gaitmix::patterns::library::Manifest {
        toml::from_str(&std::fs::read_to_string(p.join("manifest.toml")).expect("manifest"))
            .expect("parses")
    };
    let (full_man, compact_man) = (read(&full), read(&dir.join("c")));
    let bytes = std::fs::read(dir.join("c/library.gmp")).expect("library");
    let robot = gaitmix::robots::h6::robot().expect("H6");
    let fresh = gaitmix::patterns::figures::measure(&robot.model, &bytes).expect("measures");
    assert_eq!(fresh.len(), compact_man.pattern.len());
    let mut differ = 0;
    for ((p, f), q) in compact_man
        .pattern
        .iter()
        .zip(&fresh)
        .zip(&full_man.pattern)
    {
        let round = |v: f64, d: i32| (v * 10f64.powi(d)).round() / 10f64.powi(d);
        assert_eq!(p.avg_error_mm, round(f.avg_error * 1e3, 6), "{}", p.name);
        assert_eq!(p.max_error_mm, round(f.max_error * 1e3, 6), "{}", p.name);
        assert_eq!(p.min_zmp_margin_mm, round(f.min_zmp_margin * 1e3, 3));
        assert_eq!(
            p.min_joint_margin_deg,
            round(f.min_joint_margin.to_degrees(), 3)
        );
        // The same patterns, within the compact library's bounds (mean 0.1 mm, max 1 mm).
        assert_eq!((&p.name, p.corner_mm), (&q.name, q.corner_mm));
        assert!(p.avg_error_mm <= 0.1 && p.max_error_mm <= 1.0, "{}", p.name);
        differ += usize::from(p.avg_error_mm != q.avg_error_mm);
    }
    // Not the full library's figures: the spline moves almost every pattern's.
    assert!(
        differ * 2 > fresh.len(),
        "{differ} of {} differ",
        fresh.len()
    );
    // Every pace family beside the library is compacted too (H6's steps of 0.6 to 1.4 s all
    // fit the stride 5), each with its manifest of its own figures, every pattern within the
    // bounds `verify` sets a mixed step (the quicker the steps, the larger the spline's error
    // at the same stride: H6's 600 ms family measures 0.096 mm mean and 1.50 mm at most).
    let mut paces = 0;
    for entry in std::fs::read_dir(&full).expect("the folder") {
        let name = entry.expect("entry").file_name();
        let name = name.to_str().expect("utf-8");
        if !(name.starts_with("pace-") && name.ends_with(".gmp")) {
            continue;
        }
        paces += 1;
        let bytes = std::fs::read(dir.join("c").join(name)).expect("compacted");
        let lib = gaitmix::core::library::PatternLibrary::parse(&bytes).expect("valid");
        assert_eq!(lib.stride, 5, "{name}");
        let man: gaitmix::patterns::library::Manifest = toml::from_str(
            &std::fs::read_to_string(dir.join("c").join(name.replace(".gmp", ".toml")))
                .expect("its manifest"),
        )
        .expect("parses");
        assert_eq!(man.pattern.len(), lib.len(), "{name}");
        use gaitmix::patterns::verify::{CELL_AVG_MM, CELL_MAX_MM};
        assert!(
            man.pattern
                .iter()
                .all(|p| p.avg_error_mm <= CELL_AVG_MM && p.max_error_mm <= CELL_MAX_MM),
            "{name}"
        );
    }
    assert_eq!(paces, gaitmix::robots::h6::PACES.len());
    // `patterns inspect` shows them, and each pace family's stride.
    let out = gaitmix(&dir, &["patterns", "inspect", "c"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("pace-600ms.gmp (stride 5, 1.4 MB)"),
        "{stdout}"
    );
    let p = &compact_man.pattern[0];
    assert!(
        stdout.contains(&format!(
            "{:>10.5} {:>10.5}",
            p.avg_error_mm, p.max_error_mm
        )),
        "{stdout}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `robot push-bound` on H6: the touchdown timeline it reports is H6's robot.toml (1.0 s steps,
/// 0.2 s of double support, the 0.6 s pace family: 0.1 + 0.6 - 0.06 = 0.64 s at worst, 0.48 s of
/// quick single support), each row's bound is its own columns' sum and ratio, what stepping adds
/// falls as the touchdown recedes (the pendulum's `e^(-ω τ)`), and a balancer limit below the
/// survived push is refused.
#[test]
fn push_bound_reports_h6s_timeline_and_rows_that_add_up() {
    let out = gaitmix(
        &root(),
        &[
            "robot",
            "push-bound",
            "--balancer-n",
            "200",
            "--balancer-fails-n",
            "250",
        ],
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let line = |start: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with(start))
            .unwrap_or_else(|| panic!("no line starting {start:?} in\n{text}"))
    };
    let head = numbers(line("steps of"));
    // steps of 1.00 s, 0.20 s double support, quickest 0.60 s: 0.64 s at worst, 0.48 s at once.
    assert_eq!(head, vec![1.0, 0.2, 0.6, 0.64, 0.48], "{text}");
    for dir in ["forward", "backward", "sideward"] {
        let v = numbers(line(dir));
        let [reach, worst, at_once, most, ratio, needs] = v[..] else {
            panic!("{dir}: {v:?}")
        };
        assert!(reach > 0.0 && worst > 0.0, "{dir}: {v:?}");
        assert!(
            at_once > worst,
            "{dir}: a sooner touchdown adds more: {v:?}"
        );
        assert!((most - (250.0 + worst)).abs() <= 0.5, "{dir}: {v:?}");
        assert!((ratio - most / 200.0).abs() <= 0.006, "{dir}: {v:?}");
        assert!(needs > 0.0 && needs < 0.64, "{dir}: {v:?}");
    }
    // The phase table: touchdown and added force, by push time; the force falls as τ grows.
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| l.contains("s into the step"))
        .map(numbers)
        .collect();
    assert_eq!(rows.len(), 10, "{text}");
    for a in &rows {
        for b in &rows {
            if a[1] < b[1] - 1e-9 {
                assert!(a[2] > b[2], "{a:?} vs {b:?}");
            }
        }
    }
    let longest = rows.iter().map(|r| r[1]).fold(0.0, f64::max);
    assert!((longest - 0.64).abs() < 1e-9, "{text}");

    let refused = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args([
            "robot",
            "push-bound",
            "--balancer-n",
            "200",
            "--balancer-fails-n",
            "150",
        ])
        .output()
        .expect("the CLI runs");
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(1), "{err}");
    assert!(
        err.contains("--balancer-fails-n 150 is below --balancer-n 200"),
        "{err}"
    );
}
