//! `gaitmix run examples/forward.toml --export walk.csv`: the CSV replays the walk. The test reads
//! the file back, recomputes the whole-body ZMP from its columns alone (base pose and joint
//! angles -> forward kinematics -> Eq. (1)-(2)) and matches the figures the runner printed.

use std::collections::HashMap;
use std::process::Command;

use gaitmix::core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix::core::zmp::zmp_of_poses;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

fn printed(stdout: &str, key: &str) -> f64 {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("walk:"))
        .expect("summary line");
    let at = line.find(key).expect("key in summary") + key.len();
    line[at..]
        .split_whitespace()
        .next()
        .expect("value")
        .trim_end_matches([',', ';'])
        .parse()
        .expect("number")
}

#[test]
fn the_exported_csv_replays_the_walk() {
    let dir = std::env::temp_dir().join(format!("gaitmix-run-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let csv_path = dir.join("walk.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_gaitmix"))
        .args([
            "run",
            concat!(env!("CARGO_MANIFEST_DIR"), "/examples/forward.toml"),
            "--export",
        ])
        .arg(&csv_path)
        .output()
        .expect("gaitmix runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "gaitmix run failed: {stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let avg_mm = printed(&stdout, "average ");
    let max_mm = printed(&stdout, "max ");

    let robot = gaitmix_robots::h6::robot().expect("H6");
    let m = &robot.model;
    let text = std::fs::read_to_string(&csv_path).expect("csv written");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    // The export's columns: t, base pose, one column per URDF joint, zmp_ref.
    assert_eq!(
        header[..8],
        [
            "t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"
        ]
    );
    assert_eq!(header[header.len() - 2..], ["zmp_ref_x", "zmp_ref_y"]);
    let col: HashMap<&str, usize> = header.iter().enumerate().map(|(i, h)| (*h, i)).collect();
    assert_eq!(header.len(), 8 + robot.joint_names.len() + 2);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("f64")).collect())
        .collect();
    assert!(
        rows.len() > 5000,
        "a 5-step walk with start and stop is over 5 s at 1 ms"
    );
    let dt = rows[1][0] - rows[0][0];
    assert!((dt - 1e-3).abs() < 1e-12, "1 ms period");
    let mut poses: Vec<LinkPoses<{ gaitmix::core::DEFAULT_CAPACITY }>> =
        Vec::with_capacity(rows.len());
    for r in &rows {
        let q: Vec<f64> = robot
            .joint_names
            .iter()
            .map(|n| r[col[n.as_str()]])
            .collect();
        let rot = UnitQuaternion::new_unchecked(Quaternion::new(r[4], r[5], r[6], r[7]));
        let base = Isometry3::from_parts(Translation3::new(r[1], r[2], r[3]), rot);
        let mut lp = LinkPoses::default();
        forward_kinematics(m, &base, &q, &mut lp).expect("finite");
        poses.push(lp);
    }
    let (mut sum, mut max) = (0.0, 0.0f64);
    let n = rows.len();
    for i in 1..n - 1 {
        let p = zmp_of_poses(
            m,
            [
                &poses[i - 1].poses[..],
                &poses[i].poses[..],
                &poses[i + 1].poses[..],
            ],
            dt,
        )
        .expect("zmp");
        let zr = &rows[i][header.len() - 2..];
        let e = ((p.x - zr[0]).powi(2) + (p.y - zr[1]).powi(2)).sqrt();
        sum += e;
        max = max.max(e);
    }
    let avg = sum / (n - 2) as f64;
    // The runner prints 6 decimals in mm.
    assert!(
        (avg * 1e3 - avg_mm).abs() <= 1e-6,
        "CSV average {} mm vs printed {avg_mm}",
        avg * 1e3
    );
    assert!(
        (max * 1e3 - max_mm).abs() <= 1e-6,
        "CSV max {} mm vs printed {max_mm}",
        max * 1e3
    );
    let _ = std::fs::remove_dir_all(&dir);
}
