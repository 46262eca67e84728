//! Bad robot input: no panic, no hang, the key named:: robot.toml
//! numbers beyond their ranges, URDFs too large, duplicated, cut short, or with impossible
//! efforts, posture angles the joints cannot take. Each bad input, built by editing the
//! built-in H6 texts, is its own typed error.

use gaitmix_core::load::{LoadError, MAX_URDF_BYTES};
use gaitmix_core::model::{DEFAULT_CAPACITY, ModelError};
use gaitmix_robots::h6::{ROBOT_TOML as H6_ROBOT_TOML, URDF as H6_URDF};

use super::load_errors::{edit, load};

/// Walk timings that once got through (`sample_ms = 5000` crashed the pattern builder, `1e-6` and
/// `normal_step_ms = 1e9` made it allocate without bound): refused at load, the key named.
#[test]
fn walk_timing_out_of_range_names_its_key() {
    for (from, to, key) in [
        ("sample_ms = 1.0", "sample_ms = 5000.0", "walk.sample_ms"),
        ("sample_ms = 1.0", "sample_ms = 1000.0", "walk.sample_ms"),
        ("sample_ms = 1.0", "sample_ms = 1e-6", "walk.sample_ms"),
        ("sample_ms = 1.0", "sample_ms = 50.0", "walk.sample_ms"),
        (
            "normal_step_ms = 1000.0",
            "normal_step_ms = 1e9",
            "walk.normal_step_ms",
        ),
        (
            "start_step_ms = 1200.0",
            "start_step_ms = 700.0",
            "walk.start_step_ms",
        ),
        (
            "stop_step_ms = 1200.0",
            "stop_step_ms = inf",
            "walk.stop_step_ms",
        ),
        (
            "swing_height_mm = 30.0",
            "swing_height_mm = 1e300",
            "walk.swing_height_mm",
        ),
        (
            "turn_deg = [10.0, 20.0]",
            "turn_deg = [10.0, 200.0]",
            "limits.turn_deg",
        ),
        // The turning mixture's two library angles, the smaller first (equal ones built a
        // library `run` refused).
        (
            "turn_deg = [10.0, 20.0]",
            "turn_deg = [10.0, 10.0]",
            "limits.turn_deg",
        ),
        (
            "turn_deg = [10.0, 20.0]",
            "turn_deg = [20.0, 10.0]",
            "limits.turn_deg",
        ),
        ("front_mm = 110.0", "front_mm = nan", "sole.front_mm"),
    ] {
        match load(&edit(H6_ROBOT_TOML, from, to), H6_URDF) {
            Err(e @ LoadError::Model(ModelError::BadParam { key: k, .. })) => {
                assert_eq!(k, key, "{to}");
                let text = e.to_string();
                assert!(text.contains(key), "{to}: {text}");
            }
            other => panic!("{to}: expected BadParam({key}), got {other:?}"),
        }
    }
}

fn chain_urdf(links: usize) -> String {
    let inertial = r#"<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#;
    let mut s = format!("<robot name=\"big\"><link name=\"L0\">{inertial}</link>\n");
    for i in 1..links {
        s.push_str(&format!(
            "<link name=\"L{i}\">{inertial}</link><joint name=\"J{i}\" type=\"fixed\"><parent link=\"L{}\"/><child link=\"L{i}\"/></joint>\n",
            i - 1
        ));
    }
    s.push_str("</robot>\n");
    s
}

/// 20,000 links took 21 s to be refused (the tree checks ran before the capacity check) and
/// 130,000 did not finish: the capacity is checked first, and a text beyond any robot of that
/// capacity is not parsed at all.
#[test]
fn a_urdf_beyond_the_capacity_is_refused_before_the_tree_checks() {
    match load(H6_ROBOT_TOML, &chain_urdf(20_000)) {
        Err(LoadError::Model(ModelError::TooManyLinks { capacity })) => {
            assert_eq!(capacity, DEFAULT_CAPACITY)
        }
        other => panic!("expected TooManyLinks, got {other:?}"),
    }
    let huge = chain_urdf(130_000);
    assert!(huge.len() > MAX_URDF_BYTES);
    match load(H6_ROBOT_TOML, &huge) {
        Err(LoadError::UrdfTooLarge { len }) => assert_eq!(len, huge.len()),
        other => panic!("expected UrdfTooLarge, got {other:?}"),
    }
}

#[test]
fn duplicate_joint_names_are_refused() {
    let urdf = edit(
        H6_URDF,
        r#"<joint name="LARM_ELBOW_P""#,
        r#"<joint name="LLEG_KNEE_P""#,
    );
    match load(H6_ROBOT_TOML, &urdf) {
        Err(LoadError::DuplicateJoint(j)) => assert_eq!(j, "LLEG_KNEE_P"),
        other => panic!("expected DuplicateJoint, got {other:?}"),
    }
}

/// A second link of a name was reported as "some links are not connected to the root".
#[test]
fn a_duplicate_link_is_named() {
    let urdf = edit(
        H6_URDF,
        r#"<link name="LLEG_LINK3">"#,
        r#"<link name="LLEG_LINK3"/><link name="LLEG_LINK3">"#,
    );
    // One link more than joints + 1 would be the tree check; make the counts agree.
    let urdf = edit(
        &urdf,
        r#"<joint name="LARM_ELBOW_P""#,
        r#"<joint name="EXTRA" type="fixed"><parent link="BODY"/><child link="LLEG_LINK3"/></joint><joint name="LARM_ELBOW_P""#,
    );
    match load(H6_ROBOT_TOML, &urdf) {
        Err(LoadError::Model(ModelError::DuplicateLink(n))) => assert_eq!(n.as_str(), "LLEG_LINK3"),
        other => panic!("expected DuplicateLink, got {other:?}"),
    }
}

/// NaN or negative efforts were accepted; the simulator then walked with NaN torque limits.
#[test]
fn nan_or_negative_efforts_are_refused() {
    for effort in ["nan", "-200"] {
        let urdf = edit(
            H6_URDF,
            r#"<limit lower="0" upper="2.61799" effort="200""#,
            &format!(r#"<limit lower="0" upper="2.61799" effort="{effort}""#),
        );
        match load(H6_ROBOT_TOML, &urdf) {
            Err(LoadError::BadEffort { joint, effort: e }) => {
                assert_eq!(joint, "LLEG_KNEE_P");
                assert!(e.is_nan() || e == -200.0);
            }
            other => panic!("effort {effort}: expected BadEffort, got {other:?}"),
        }
    }
}

/// Posture angles beyond the joint limits built a library whose ZMP left the sole; a NaN angle
/// did not name its key.
#[test]
fn posture_angles_outside_the_joint_limits_name_their_key() {
    for angle in ["30.0", "nan"] {
        let cfg = edit(
            H6_ROBOT_TOML,
            "LARM_ELBOW_P = -20.0",
            &format!("LARM_ELBOW_P = {angle}"),
        );
        match load(&cfg, H6_URDF) {
            Err(e @ LoadError::Model(ModelError::NominalOutsideLimits { .. })) => {
                let text = e.to_string();
                assert!(
                    text.contains("posture.joint_deg.LARM_ELBOW_P"),
                    "{angle}: {text}"
                );
            }
            other => panic!("{angle}: expected NominalOutsideLimits, got {other:?}"),
        }
    }
}

/// Half a URDF was reported as the XML parser's "No elements found".
#[test]
fn half_a_urdf_says_it_is_truncated() {
    let mut end = H6_URDF.len() / 2;
    while !H6_URDF.is_char_boundary(end) {
        end -= 1;
    }
    match load(H6_ROBOT_TOML, &H6_URDF[..end]) {
        Err(e @ LoadError::Urdf { truncated, .. }) => {
            assert!(truncated && e.to_string().contains("truncated"), "{e}")
        }
        other => panic!("expected a URDF error, got {other:?}"),
    }
}

/// `turn_deg = [10, 20, 30]` was read as `[10, 20]` (the third angle dropped, the model hash
/// kept): a pair given as any other number of values is refused, the key named.
#[test]
fn a_pair_of_any_other_length_is_refused_not_cut() {
    for (from, to, key) in [
        (
            "turn_deg = [10.0, 20.0]",
            "turn_deg = [10.0, 20.0, 30.0]",
            "turn_deg",
        ),
        ("turn_deg = [10.0, 20.0]", "turn_deg = [10.0]", "turn_deg"),
        (
            "torso_height_range_mm = [",
            "torso_height_range_mm = [1.0, ",
            "torso_height_range_mm",
        ),
    ] {
        match load(&edit(H6_ROBOT_TOML, from, to), H6_URDF) {
            Err(e @ LoadError::Config { .. }) => {
                let text = e.to_string();
                assert!(
                    text.contains(key) && text.contains("exactly two"),
                    "{to}: {text}"
                );
            }
            other => panic!("{to}: expected a Config error, got {other:?}"),
        }
    }
}

/// Only the inertia's diagonal signs were checked: a tensor with a negative principal moment
/// (the simulated H6 tilted 134 degrees at t = 0) or one moment beyond the other two together
/// loaded. Both are refused, the link named; H6's own tensors, rotated into the link frame by
/// their origins, pass.
#[test]
fn an_inertia_no_rigid_body_has_is_refused() {
    let body = r#"<inertia ixx="0.582881" ixy="0" ixz="0" iyy="0.433697" iyz="0" izz="0.351624"/>"#;
    for tensor in [
        // Principal moments 0.582881 +- 0.9 and 0.351624: one negative.
        r#"<inertia ixx="0.582881" ixy="0.9" ixz="0" iyy="0.582881" iyz="0" izz="0.351624"/>"#,
        // Positive, but 2.8 > 0.1 + 0.1.
        r#"<inertia ixx="1" ixy="0.9" ixz="0.9" iyy="1" iyz="0.9" izz="1"/>"#,
        // Diagonal: 2.0 > 0.5 + 0.5.
        r#"<inertia ixx="2.0" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/>"#,
    ] {
        match load(H6_ROBOT_TOML, &edit(H6_URDF, body, tensor)) {
            Err(LoadError::Model(ModelError::BadInertia(link))) => assert_eq!(link, "BODY"),
            other => panic!("{tensor}: expected BadInertia(BODY), got {other:?}"),
        }
    }
    assert!(load(H6_ROBOT_TOML, H6_URDF).is_ok());
}

/// Numbers that are finite but no robot's: a joint origin or a centre of mass 1e308 m away
/// (the CoM became infinite downstream), refused at load, the link named.
#[test]
fn an_origin_or_a_com_beyond_any_robot_is_refused_naming_the_link() {
    for (from, to, what) in [
        (
            r#"<origin xyz="-0.02 0 -0.25" rpy="0 0 0"/>"#,
            r#"<origin xyz="1e308 0 -0.25" rpy="0 0 0"/>"#,
            "joint origin",
        ),
        (
            r#"<origin xyz="-0.005 0 -0.1225" rpy="0 0 0"/>"#,
            r#"<origin xyz="-0.005 0 -101" rpy="0 0 0"/>"#,
            "centre of mass",
        ),
    ] {
        match load(H6_ROBOT_TOML, &edit(H6_URDF, from, to)) {
            Err(e @ LoadError::Model(ModelError::TooFar { .. })) => {
                let text = e.to_string();
                assert!(text.contains("LLEG_LINK3") && text.contains(what), "{text}");
            }
            other => panic!("{to}: expected TooFar, got {other:?}"),
        }
    }
    // 100 m is the bound: 99 m still loads (as a model; it walks nowhere).
    let near = edit(
        H6_URDF,
        r#"<origin xyz="-0.005 0 -0.1225" rpy="0 0 0"/>"#,
        r#"<origin xyz="-0.005 0 -99" rpy="0 0 0"/>"#,
    );
    assert!(load(H6_ROBOT_TOML, &near).is_ok());
}

/// A load cell listed twice counted its force twice (the measured ZMP error grew from 12 to
/// 63 mm in the closed loop); a `<mimic>` on a leg joint couples two of the six joints the IK
/// solves independently; an empty joint name cannot be named in robot.toml. Each refused.
#[test]
fn a_repeated_load_cell_a_mimic_leg_joint_and_an_empty_name_are_refused() {
    let twice = edit(H6_ROBOT_TOML, "\"LLEG_FSENSOR1\",", "\"LLEG_FSENSOR0\",");
    match load(&twice, H6_URDF) {
        Err(LoadError::DuplicateSensor { side, frame }) => {
            assert_eq!((side, frame.as_str()), ("left", "LLEG_FSENSOR0"));
        }
        other => panic!("expected DuplicateSensor, got {other:?}"),
    }
    let mimic = edit(
        H6_URDF,
        r#"<origin xyz="-0.02 0 -0.25" rpy="0 0 0"/>"#,
        r#"<origin xyz="-0.02 0 -0.25" rpy="0 0 0"/><mimic joint="LLEG_HIP_P" multiplier="1"/>"#,
    );
    match load(H6_ROBOT_TOML, &mimic) {
        Err(e @ LoadError::MimicInLeg(_)) => assert!(e.to_string().contains("LLEG_KNEE_P")),
        other => panic!("expected MimicInLeg, got {other:?}"),
    }
    let empty = edit(
        H6_URDF,
        r#"<joint name="HEAD_FIXED_R" type="fixed">"#,
        r#"<joint name="" type="fixed">"#,
    );
    assert!(
        matches!(
            load(H6_ROBOT_TOML, &empty),
            Err(LoadError::EmptyName("joint"))
        ),
        "{:?}",
        load(H6_ROBOT_TOML, &empty).err()
    );
}
