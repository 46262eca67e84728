//! The shipped H6 pattern library (`patterns/h6/`): structure, whole-body quality of every
//! pattern, the boundary conditions of Eqs. (3)-(6), identical vertical and rotational channels
//! inside each group, and typed errors for corrupted, truncated or mismatched files.

use std::path::Path;

use gaitmix_core::ik::leg_ik;
use gaitmix_core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix_core::library::{
    CHANNELS, Family, Group, LibraryError, MAX_STRIDE, PatternInfo, PatternLibrary, channel,
};
use gaitmix_core::model::{JointKind, RobotModel, Side};
use gaitmix_core::posture::{KNEE_BENT_SEED, fill_nominal, set_leg};
use gaitmix_core::support::SupportPolygon;
use gaitmix_core::zmp::zmp_of_poses;
use gaitmix_robots::h6::robot as default_robot;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2};

const CAP: usize = gaitmix_core::DEFAULT_CAPACITY;

fn library_bytes() -> Vec<u8> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("h6/library.gmp");
    std::fs::read(&p).expect("the shipped library exists")
}

fn pose(x: f64, y: f64, z: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
    )
}

fn samples(lib: &PatternLibrary, info: &PatternInfo) -> Vec<[f64; CHANNELS]> {
    (0..info.samples)
        .map(|i| lib.sample(info, i).expect("in range"))
        .collect()
}

#[test]
fn the_library_holds_table_1_and_the_turning_segments() {
    let robot = default_robot().expect("H6 loads");
    let bytes = library_bytes();
    let lib = PatternLibrary::parse_for(&bytes, robot.model.hash()).expect("valid library for H6");
    // Table 1: 3/7/3 forward-backward, 2/4/2 sideward; Section 6.2: 4 types x 18 turning segments.
    assert_eq!(lib.counts, [3, 7, 3, 2, 4, 2, 72]);
    assert_eq!(lib.len(), 21 + 72);
    assert_eq!(lib.sample_period, 1e-3);
    let mut turning = [[0usize; 3]; 4];
    for i in 0..lib.len() {
        let info = lib.info(i).expect("entry");
        if let Family::Turn(t) = info.family {
            let ty = usize::from(t.backward) * 2 + usize::from(t.angle > 15f64.to_radians());
            turning[ty][info.turn_phase as usize] += 1;
        }
    }
    assert_eq!(
        turning,
        [[8, 2, 8]; 4],
        "start 8 / regular 2 / end 8 for each turning type"
    );
}

/// Evaluates a pattern exactly as a user would: the motion read from the file, legs by IK,
/// every link by FK, the whole-body ZMP (Eq. (1)-(2)) at every interior 1 ms sample.
struct Figures {
    avg: f64,
    max: f64,
    min_margin: f64,
    min_joint: f64,
}

fn evaluate(model: &RobotModel, s: &[[f64; CHANNELS]], dt: f64) -> Figures {
    let mut q = vec![0.0; model.n_q()];
    fill_nominal(model, &mut q);
    let mut poses: Vec<LinkPoses<CAP>> = Vec::with_capacity(s.len());
    let mut min_joint = f64::INFINITY;
    for v in s {
        let torso = pose(
            v[channel::TORSO_X],
            v[channel::TORSO_Y],
            v[channel::TORSO_Z],
            v[channel::TORSO_YAW],
        );
        let swing = pose(
            v[channel::SWING_X],
            v[channel::SWING_Y],
            v[channel::SWING_Z],
            v[channel::SWING_YAW],
        );
        for (side, sole) in [(Side::Left, swing), (Side::Right, Isometry3::identity())] {
            let (lq, _) = leg_ik(model, side, &torso, &sole, &KNEE_BENT_SEED)
                .expect("every sample is reachable");
            set_leg(model, side, &lq, &mut q);
        }
        for l in model.links() {
            if let (Some(k), JointKind::Revolute { lower, upper, .. }) = (l.q_index, l.joint) {
                min_joint = min_joint.min((q[k] - lower).min(upper - q[k]));
            }
        }
        let mut lp = LinkPoses::default();
        forward_kinematics(model, &torso, &q, &mut lp).expect("finite");
        poses.push(lp);
    }
    let rect = model.params.sole;
    let (mut sum, mut max, mut min_margin) = (0.0, 0.0f64, f64::INFINITY);
    for i in 1..s.len() - 1 {
        let p = zmp_of_poses(
            model,
            [
                &poses[i - 1].poses[..],
                &poses[i].poses[..],
                &poses[i + 1].poses[..],
            ],
            dt,
        )
        .expect("the robot is supported");
        let r = Vector2::new(s[i][channel::ZMP_X], s[i][channel::ZMP_Y]);
        let e = (p - r).norm();
        sum += e;
        max = max.max(e);
        let stance = (Side::Right, Isometry3::identity());
        let swing = pose(
            s[i][channel::SWING_X],
            s[i][channel::SWING_Y],
            0.0,
            s[i][channel::SWING_YAW],
        );
        let poly = if s[i][channel::SWING_Z] > 0.0 {
            SupportPolygon::from_soles(&rect, &[stance])
        } else {
            SupportPolygon::from_soles(&rect, &[stance, (Side::Left, swing)])
        }
        .expect("polygon");
        min_margin = min_margin.min(poly.margin(&p).min(poly.margin(&r)));
    }
    Figures {
        avg: sum / (s.len() - 2) as f64,
        max,
        min_margin,
        min_joint,
    }
}

#[test]
fn every_pattern_follows_its_zmp_on_the_whole_body_inside_the_support_and_the_joint_limits() {
    check_every_pattern(&library_bytes());
}

/// The stride `patterns compact` gives a library is the divisor of every pattern's sample
/// count less one nearest the one asked, the finer of two equally near: H6's steps last 1000
/// and 1200 samples less one (start and stop steps 1.2 s, every other 1.0 s), whose common
/// divisors are those of 200; a stride out of range is refused.
#[test]
fn the_compact_stride_is_the_nearest_that_fits_every_pattern() {
    use gaitmix_patterns::library::{CompactError, stride_for};
    let full = library_bytes();
    let lib = PatternLibrary::parse(&full).expect("valid");
    let mut counts: Vec<usize> = (0..lib.len())
        .map(|i| lib.samples_of(i).expect("entry") - 1)
        .collect();
    counts.sort_unstable();
    counts.dedup();
    assert_eq!(counts, [1000, 1200]);
    for (wanted, fits) in [
        (5, 5),
        (7, 8),
        (3, 2),
        (30, 25),
        (2, 2),
        (200, 200),
        (999, 200),
    ] {
        assert_eq!(
            stride_for(&full, wanted).expect("a stride fits"),
            fits,
            "{wanted}"
        );
        assert!(counts.iter().all(|n| n % fits == 0));
        gaitmix_patterns::library::compact(&full, fits).expect("compacts at that stride");
    }
    assert!(matches!(stride_for(&full, 1), Err(CompactError::Stride(1))));
    assert!(matches!(
        stride_for(&full, MAX_STRIDE + 1),
        Err(CompactError::Stride(_))
    ));
    let compact = gaitmix_patterns::library::compact(&full, 5).expect("compacts");
    assert!(matches!(
        stride_for(&compact, 5),
        Err(CompactError::AlreadyCompact(5))
    ));
}

/// The compact copy (every 5th sample + spline, `gaitmix patterns compact`) is held to the same
/// bounds, at a third of the size, and keeps every knot to the bit.
#[test]
fn the_compact_library_meets_the_same_bounds() {
    let full = library_bytes();
    let compact = gaitmix_patterns::library::compact(&full, 5).expect("compacts");
    let (a, b) = (
        PatternLibrary::parse(&full).expect("valid"),
        PatternLibrary::parse(&compact).expect("valid"),
    );
    assert_eq!((a.stride, b.stride), (1, 5));
    assert!(
        compact.len() * 3 < full.len(),
        "{} bytes against {}",
        compact.len(),
        full.len()
    );
    let mut held = 0usize;
    for i in 0..a.len() {
        let (ia, ib) = (a.info(i).expect("entry"), b.info(i).expect("entry"));
        assert_eq!(ia.samples, ib.samples);
        for k in (0..ia.samples).step_by(5) {
            assert_eq!(a.sample(&ia, k), b.sample(&ib, k), "pattern {i} knot {k}");
        }
        // Where the full library holds a channel constant over a knot interval (a sole on the
        // ground, the ZMP at a sole), the compact one gives the very same value at every sample.
        for c in 0..CHANNELS {
            for k0 in (0..ia.samples - 1).step_by(5) {
                let v0 = a.value(&ia, k0, c).expect("in range");
                if (k0..=k0 + 5).all(|j| a.value(&ia, j, c) == Some(v0)) {
                    for j in k0..=k0 + 5 {
                        assert_eq!(
                            b.value(&ib, j, c),
                            Some(v0),
                            "pattern {i} channel {c} sample {j}"
                        );
                    }
                    held += 1;
                }
            }
        }
        // An info of the other library (other offsets) is refused or read in range, never a panic.
        let _ = b.sample(&ia, ia.samples - 1);
    }
    assert!(held > 1000, "{held} constant intervals");
    println!("compact: {} bytes ({} full)", compact.len(), full.len());
    check_every_pattern(&compact);
    check_boundaries(&compact);
}

fn check_every_pattern(bytes: &[u8]) {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let lib = PatternLibrary::parse_for(bytes, m.hash()).expect("valid");
    let mut worst = (0.0f64, 0.0f64, f64::INFINITY, f64::INFINITY);
    for i in 0..lib.len() {
        let info = lib.info(i).expect("entry");
        let f = evaluate(m, &samples(&lib, &info), lib.sample_period);
        // Bounds: average <= 0.1 mm, maximum <= 1.0 mm (Euclidean, ground plane).
        assert!(
            f.avg <= 1e-4,
            "pattern {i}: average ZMP error {:.4} mm",
            f.avg * 1e3
        );
        assert!(
            f.max <= 1e-3,
            "pattern {i}: maximum ZMP error {:.4} mm",
            f.max * 1e3
        );
        assert!(
            f.min_margin > 0.0,
            "pattern {i}: ZMP leaves the support polygon ({:.1} mm)",
            f.min_margin * 1e3
        );
        assert!(
            f.min_joint >= 2f64.to_radians(),
            "pattern {i}: joint margin {:.2} deg",
            f.min_joint.to_degrees()
        );
        worst = (
            worst.0.max(f.avg),
            worst.1.max(f.max),
            worst.2.min(f.min_margin),
            worst.3.min(f.min_joint),
        );
    }
    println!(
        "worst: average {:.5} mm, maximum {:.5} mm, ZMP margin {:.1} mm, joint margin {:.2} deg",
        worst.0 * 1e3,
        worst.1 * 1e3,
        worst.2 * 1e3,
        worst.3.to_degrees()
    );
}

/// Eqs. (3)-(6) at a boundary where the swing sole is at `(x, y, yaw)` from the stance sole.
fn expected_boundary(lib: &PatternLibrary, f: [f64; 3], at_end: bool) -> ([f64; 2], [f64; 2]) {
    let k = lib.constants;
    let h = f[2] / 2.0;
    let (c, s) = (h.cos(), h.sin());
    let pos = [
        f[0] / 2.0 + (c * k.x_t - s * k.y_t),
        f[1] / 2.0 + (s * k.x_t + c * k.y_t),
    ];
    let dx = c * f[0] + s * f[1];
    let dy = (-s * f[0] + c * f[1]).abs();
    let (vf, vl) = if at_end {
        (k.k_x * dx, k.k_y * dy + k.v_y)
    } else {
        (-k.k_x * dx, -(k.k_y * dy + k.v_y))
    };
    // |vf| = K_x |x_l - x_r| (Eq. 5), |vl| = K_y |y_l - y_r| + V_y (Eq. 6), in the feet's frame.
    assert!((vf.abs() - k.k_x * dx.abs()).abs() < 1e-15);
    (pos, [c * vf - s * vl, s * vf + c * vl])
}

#[test]
fn eqs_3_to_6_hold_at_both_boundaries_of_every_pattern() {
    check_boundaries(&library_bytes());
    // Every pace family too, the reshaped 600 and 1400 ms patterns among them: the families
    // meet at the same boundary states (`gaitmix_mixer::pace`).
    for pace in gaitmix_robots::h6::PACES {
        check_boundaries(pace);
    }
}

fn check_boundaries(bytes: &[u8]) {
    let lib = PatternLibrary::parse(bytes).expect("valid");
    let dt = lib.sample_period;
    let (mut worst_p, mut worst_v) = (0.0f64, 0.0f64);
    for i in 0..lib.len() {
        let info = lib.info(i).expect("entry");
        let s = samples(&lib, &info);
        let n = s.len() - 1;
        for (at_end, fp, a, b) in [(false, info.start, 0, 1), (true, info.end, n - 1, n)] {
            let rest =
                (!at_end && info.group == Group::Start) || (at_end && info.group == Group::Stop);
            let (pos, vel) = expected_boundary(&lib, [fp.x, fp.y, fp.yaw], at_end);
            // Rest boundaries (the start of a start step, the end of a stop step): at rest.
            let vel = if rest { [0.0, 0.0] } else { vel };
            let at = if at_end { n } else { 0 };
            for axis in 0..2 {
                let p = s[at][axis];
                let v = (s[b][axis] - s[a][axis]) / dt;
                worst_p = worst_p.max((p - pos[axis]).abs());
                worst_v = worst_v.max((v - vel[axis]).abs());
                assert!(
                    (p - pos[axis]).abs() <= 1e-5,
                    "pattern {i} axis {axis}: position off by {:.2e} m",
                    p - pos[axis]
                );
                assert!(
                    (v - vel[axis]).abs() <= 1e-4,
                    "pattern {i} axis {axis}: velocity off by {:.2e} m/s",
                    v - vel[axis]
                );
            }
            // The swing sole is where the table says, on the ground.
            assert_eq!(
                [
                    s[at][channel::SWING_X],
                    s[at][channel::SWING_Y],
                    s[at][channel::SWING_YAW]
                ],
                [fp.x, fp.y, fp.yaw]
            );
            assert_eq!(s[at][channel::SWING_Z], 0.0);
        }
    }
    println!(
        "worst boundary error: position {:.2e} mm, velocity {:.2e} mm/s",
        worst_p * 1e3,
        worst_v * 1e3
    );
}

#[test]
fn vertical_and_rotational_channels_are_identical_inside_each_group() {
    let bytes = library_bytes();
    let lib = PatternLibrary::parse(&bytes).expect("valid");
    // Groups: start / normal / stop across both planes (the perpendicular mixture needs x-z and
    // y-z patterns of a group to share them), and each turning type, foot and phase.
    let key = |p: &PatternInfo| match p.family {
        Family::Turn(t) => (
            3 + p.turn_phase as u32,
            (t.angle * 1e6) as u32,
            u32::from(t.backward) * 2 + u32::from(t.outer),
        ),
        _ => (p.group as u32, 0, 0),
    };
    let shared = [
        channel::TORSO_Z,
        channel::TORSO_YAW,
        channel::SWING_Z,
        channel::SWING_YAW,
    ];
    let infos: Vec<PatternInfo> = (0..lib.len())
        .map(|i| lib.info(i).expect("entry"))
        .collect();
    let mut compared = 0;
    for (i, a) in infos.iter().enumerate() {
        for b in &infos[i + 1..] {
            if key(a) != key(b) {
                continue;
            }
            assert_eq!(a.samples, b.samples, "same step time inside a group");
            for t in 0..a.samples {
                for &c in &shared {
                    assert_eq!(
                        lib.value(a, t, c),
                        lib.value(b, t, c),
                        "channel {c} sample {t}"
                    );
                }
            }
            compared += 1;
        }
    }
    // 3 + 21 + 3 pairs in start (5 patterns), normal (11), stop (5); 6 + 0 + 6 per turning foot.
    assert_eq!(compared, 10 + 55 + 10 + 8 * (6 + 6));
}

fn mirror(f: [f64; 3]) -> [f64; 3] {
    [f[0], -f[1], -f[2]]
}

fn inverse(f: [f64; 3]) -> [f64; 3] {
    let (c, s) = (f[2].cos(), f[2].sin());
    [-(c * f[0] + s * f[1]), -(-s * f[0] + c * f[1]), -f[2]]
}

#[test]
fn turning_segments_connect_to_each_other_and_to_normal_walking() {
    let bytes = library_bytes();
    let lib = PatternLibrary::parse(&bytes).expect("valid");
    let infos: Vec<PatternInfo> = (0..lib.len())
        .map(|i| lib.info(i).expect("entry"))
        .collect();
    let fp = |f: gaitmix_core::pose::GroundPose| [f.x, f.y, f.yaw];
    let close = |a: [f64; 3], b: [f64; 3]| a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12);
    let turn = |p: &PatternInfo| p.family.turn();
    for (reg, rt) in infos
        .iter()
        .filter_map(|p| turn(p).filter(|_| p.turn_phase == 1).map(|t| (p, t)))
    {
        // The other foot's regular step of the same turn: outer <-> inner, mirrored.
        let other = infos
            .iter()
            .find(|p| {
                turn(p).is_some_and(|t| {
                    t.angle == rt.angle && t.backward == rt.backward && t.outer != rt.outer
                }) && p.turn_phase == 1
            })
            .expect("both feet");
        // After this step, the other foot starts where this one left it (mirrored frame).
        assert!(
            close(mirror(inverse(fp(reg.end))), fp(other.start)),
            "regular turning connects to itself"
        );
        for p in infos.iter().filter(|p| turn(p) == Some(rt)) {
            match p.turn_phase {
                // Start of turning: from parallel feet (normal walking) to the regular footprint.
                0 => {
                    assert_eq!(p.start.yaw, 0.0);
                    assert!(close(fp(p.end), fp(reg.end)));
                }
                // End of turning: from the regular footprint to parallel feet.
                2 => {
                    assert!(close(fp(p.start), fp(reg.start)));
                    assert_eq!(p.end.yaw, 0.0);
                }
                _ => {}
            }
        }
    }
}

/// A small library of two H6 patterns, built here, for exhaustive corruption tests.
fn small_library() -> (Vec<u8>, u64) {
    use gaitmix_patterns::build::{Settings, build_pattern, derive_constants, table1};
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let settings = Settings {
        max_iterations: 0,
        ..Settings::default()
    };
    let k = derive_constants(m, &settings.grid).expect("constants");
    let specs = table1(m, &settings.grid);
    let mut built: Vec<_> = specs
        .iter()
        .take(2)
        .map(|s| build_pattern(m, &k, s, &settings).expect("builds"))
        .collect();
    // Keep the file small: the first 40 samples of each.
    for b in &mut built {
        for c in b
            .motion
            .torso
            .iter_mut()
            .chain(b.motion.swing.iter_mut())
            .chain(b.motion.zmp.iter_mut())
        {
            c.truncate(40);
        }
    }
    (
        gaitmix_patterns::library::encode(&built, m.hash(), m.params.sample_period, &k),
        m.hash(),
    )
}

#[test]
fn corrupting_any_byte_or_truncating_gives_a_typed_error() {
    let (bytes, hash) = small_library();
    PatternLibrary::parse_for(&bytes, hash).expect("the intact file parses");
    for i in 0..bytes.len() {
        for flip in [0x01u8, 0x80] {
            let mut bad = bytes.clone();
            bad[i] ^= flip;
            assert!(
                PatternLibrary::parse_for(&bad, hash).is_err(),
                "byte {i} ^ {flip:#x} went unnoticed"
            );
        }
    }
    for len in 0..bytes.len() {
        let e = PatternLibrary::parse(&bytes[..len]).expect_err("truncated");
        assert!(
            matches!(
                e,
                LibraryError::Truncated { .. } | LibraryError::BadChecksum { .. }
            ),
            "len {len}: {e:?}"
        );
    }
    // The shipped library too, at a spread of positions (header, table, data, checksum).
    let big = library_bytes();
    let n = big.len();
    for i in (0..200).chain((200..n).step_by(n / 97)).chain(n - 8..n) {
        let mut bad = big.clone();
        bad[i] ^= 0x10;
        assert!(
            PatternLibrary::parse(&bad).is_err(),
            "byte {i} of the shipped library"
        );
    }
}

/// A library written by an earlier release (magic `GAITMIX\x01`, FNV-1a checksum) reads as the
/// same library; the new magic with the old checksum, or the old magic with the new, is refused.
#[test]
fn a_library_with_the_earlier_fnv_checksum_reads_the_same() {
    use gaitmix_core::library::{MAGIC, MAGIC_FNV, checksum};
    let (bytes, hash) = small_library();
    assert_eq!(bytes[..8], MAGIC);
    let n = bytes.len() - 8;
    let mut old = bytes.clone();
    old[..8].copy_from_slice(&MAGIC_FNV);
    let fnv = gaitmix_core::hash::fnv1a64(gaitmix_core::hash::FNV_OFFSET, &old[..n]);
    assert_eq!(checksum(&old[..n]), fnv);
    old[n..].copy_from_slice(&fnv.to_le_bytes());
    let (a, b) = (
        PatternLibrary::parse_for(&bytes, hash).expect("the new file parses"),
        PatternLibrary::parse_for(&old, hash).expect("the earlier file parses"),
    );
    assert_eq!(a.len(), b.len());
    for i in 0..a.len() {
        let (ia, ib) = (a.info(i).expect("entry"), b.info(i).expect("entry"));
        assert_eq!(ia, ib);
        assert_eq!(samples(&a, &ia), samples(&b, &ib));
    }
    let mut new_magic_old_sum = old.clone();
    new_magic_old_sum[..8].copy_from_slice(&MAGIC);
    assert!(matches!(
        PatternLibrary::parse(&new_magic_old_sum),
        Err(LibraryError::BadChecksum { .. })
    ));
    let mut old_magic_new_sum = bytes.clone();
    old_magic_new_sum[..8].copy_from_slice(&MAGIC_FNV);
    assert!(matches!(
        PatternLibrary::parse(&old_magic_new_sum),
        Err(LibraryError::BadChecksum { .. })
    ));
}

#[test]
fn a_library_of_another_robot_is_rejected() {
    let bytes = library_bytes();
    // The same URDF with a wider stance is another robot configuration.
    let cfg = gaitmix_robots::h6::ROBOT_TOML
        .replace("stance_width_mm = 176.0", "stance_width_mm = 180.0");
    let other =
        gaitmix_core::load::load_robot_from_str(&cfg, gaitmix_robots::h6::URDF).expect("loads");
    match PatternLibrary::parse_for(&bytes, other.model.hash()) {
        Err(LibraryError::ModelMismatch { library, model }) => {
            assert_ne!(library, model);
            assert_eq!(model, other.model.hash());
        }
        other => panic!("expected ModelMismatch, got {other:?}"),
    }
    // Another URDF (one link heavier) too.
    let urdf = gaitmix_robots::h6::URDF.replacen("<mass value=\"", "<mass value=\"1", 1);
    let heavier = gaitmix_core::load::load_robot_from_str(gaitmix_robots::h6::ROBOT_TOML, &urdf)
        .expect("loads");
    assert!(matches!(
        PatternLibrary::parse_for(&bytes, heavier.model.hash()),
        Err(LibraryError::ModelMismatch { .. })
    ));
}

#[test]
fn rebuilding_the_h6_library_gives_identical_bytes() {
    use gaitmix_patterns::build::{Settings, build_library};
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let settings = Settings::for_robot(&robot);
    assert_eq!(
        settings,
        Settings::default(),
        "H6's robot.toml gives the default settings"
    );
    let lib = build_library(m, &settings, 2, &|_, _, _| {}).expect("builds");
    let bytes = gaitmix_patterns::library::encode(
        &lib.patterns,
        m.hash(),
        m.params.sample_period,
        &lib.constants,
    );
    let shipped = library_bytes();
    assert_eq!(bytes.len(), shipped.len());
    assert!(
        bytes == shipped,
        "rebuilt library differs from patterns/h6/library.gmp; run `gaitmix build-patterns`"
    );
    let man = gaitmix_patterns::library::manifest(
        m.name.as_str(),
        m.hash(),
        m.params.sample_period,
        &lib.constants,
        &lib.patterns,
    );
    let text = toml::to_string(&man).expect("manifest");
    let shipped_man =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("h6/manifest.toml"))
            .expect("manifest exists");
    assert_eq!(text, shipped_man);
    // The pace families (robot.toml `[patterns] step_times_ms`) are the shipped ones too.
    assert_eq!(lib.paces.len(), gaitmix_robots::h6::PACES.len());
    for (pace, shipped) in lib.paces.iter().zip(gaitmix_robots::h6::PACES) {
        let bytes = gaitmix_patterns::library::encode(
            &pace.patterns,
            m.hash(),
            m.params.sample_period,
            &lib.constants,
        );
        assert!(
            bytes == *shipped,
            "rebuilt {} differs from the shipped one; run `gaitmix build-patterns`",
            gaitmix_patterns::build::pace_file(pace.step_time)
        );
    }
}
