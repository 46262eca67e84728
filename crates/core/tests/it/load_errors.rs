//! Typed load errors: each bad input, built by editing the built-in H6 texts, yields its own
//! `LoadError` / `ModelError` variant, and nothing panics.

use gaitmix_core::load::{LoadError, LoadedRobot, load_robot_from_str};
use gaitmix_core::model::{ModelError, Side};
use gaitmix_robots::h6::{ROBOT_TOML as H6_ROBOT_TOML, URDF as H6_URDF};

/// Replaces the first occurrence of `from` (which must exist) by `to`.
pub(super) fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` not in the H6 text");
    text.replacen(from, to, 1)
}

/// Loads a robot from its texts; a panic of the loader fails the test.
pub(super) fn load(config: &str, urdf: &str) -> Result<LoadedRobot, LoadError> {
    std::panic::catch_unwind(|| load_robot_from_str(config, urdf)).expect("the loader panicked")
}

#[test]
fn unmodified_h6_loads() {
    let r = load(H6_ROBOT_TOML, H6_URDF).expect("the H6 texts load");
    assert_eq!(r.model.n_q(), 32);
}

#[test]
fn truncated_urdf_is_a_urdf_error() {
    for cut in [H6_URDF.len() / 2, H6_URDF.len() - 20, 200] {
        let mut end = cut;
        while !H6_URDF.is_char_boundary(end) {
            end -= 1;
        }
        match load(H6_ROBOT_TOML, &H6_URDF[..end]) {
            Err(e @ LoadError::Urdf { .. }) => assert!(!e.to_string().is_empty()),
            other => panic!("truncated at {end}: expected LoadError::Urdf, got {other:?}"),
        }
    }
}

/// `line L, column C` (from 1, the column in characters) of the one occurrence of `needle` in
/// `text`.
fn place_of(text: &str, needle: &str) -> String {
    assert_eq!(
        text.matches(needle).count(),
        1,
        "`{needle}` is not once in the text"
    );
    let at = text.find(needle).expect("found above");
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {column}")
}

/// The message of the URDF error of `urdf` (loaded with the H6 config), checked to be located.
fn located_urdf_error(urdf: &str) -> String {
    match load(H6_ROBOT_TOML, urdf) {
        Err(e @ LoadError::Urdf { at: Some(_), .. }) => e.to_string(),
        other => panic!("expected a located LoadError::Urdf, got {other:?}"),
    }
}

/// urdf-rs says what is wrong with an element but not where; the error says where the element
/// is (line and column of the element, or of the attribute that is not numbers), which element
/// and in which link or joint.
#[test]
fn urdf_errors_say_where_the_element_is() {
    for (from, to, at, says) in [
        // A mesh without its file, in the torso's visual.
        (
            r#"<box size="0.2505 0.394 0.454"/>"#,
            "<mesh/>",
            "<mesh/>",
            r#"<mesh> in link "BODY" has no `filename` attribute (urdf-rs: missing field `filename`)"#,
        ),
        (
            r#"<box size="0.125 0.068 0.1115"/>"#,
            "<box/>",
            "<box/>",
            r#"<box> in link "LLEG_LINK0" has no `size` attribute (urdf-rs: missing field `size`)"#,
        ),
        (
            r#"<joint name="LLEG_HIP_R" type="revolute">"#,
            r#"<joint name="LLEG_HIP_R">"#,
            r#"<joint name="LLEG_HIP_R">"#,
            r#"<joint> "LLEG_HIP_R" has no `type` attribute (urdf-rs: missing field `type`)"#,
        ),
        (
            r#"<mass value="1.98458"/>"#,
            "<mass/>",
            "<mass/>",
            r#"<mass> in link "LLEG_LINK3" has no `value` attribute (urdf-rs: missing field `value`)"#,
        ),
        // Not numbers: the place is the attribute's.
        (
            r#"<box size="0.062 0.074 0.062"/>"#,
            r#"<box size="0.062 a 0.062"/>"#,
            r#"size="0.062 a 0.062""#,
            r#"<box> in link "LLEG_LINK1" has size="0.062 a 0.062", not 3 numbers (urdf-rs: Wrong vector element count, expected 3 found 2 for [0.062 a 0.062])"#,
        ),
        (
            r#"<origin xyz="-0.02 0 -0.25" rpy="0 0 0"/>"#,
            r#"<origin xyz="-0.02 0 -0.25" rpy="0 x 0"/>"#,
            r#"rpy="0 x 0""#,
            r#"<origin> in joint "LLEG_KNEE_P" has rpy="0 x 0", not 3 numbers"#,
        ),
        (
            r#"<mass value="1.98458"/>"#,
            r#"<mass value="1.98x"/>"#,
            r#"value="1.98x""#,
            r#"<mass> in link "LLEG_LINK3" has value="1.98x", not a number (urdf-rs: invalid float literal)"#,
        ),
        // A limit without its velocity (which urdf-rs requires before URDF 1.2).
        (
            r#"<limit lower="0" upper="2.61799" effort="200" velocity="10"/>"#,
            r#"<limit lower="0" upper="2.61799" effort="200"/>"#,
            r#"<limit lower="0" upper="2.61799" effort="200"/>"#,
            r#"<limit> in joint "LLEG_KNEE_P" has no `velocity` attribute"#,
        ),
        (
            r#"<joint name="LLEG_HIP_R" type="revolute">"#,
            r#"<joint name="LLEG_HIP_R" type="hinge">"#,
            r#"type="hinge""#,
            r#"<joint> "LLEG_HIP_R" has type="hinge", not one of revolute, continuous"#,
        ),
        (
            r#"<origin xyz="-0.02 0 -0.25" rpy="0 0 0"/>"#,
            r#"<origin xyz="-0.02 0 -0.25" rpy="0 0 0"/><origin/>"#,
            "<origin/>",
            r#"<origin> in joint "LLEG_KNEE_P" is the second of its kind here; urdf-rs reads one (urdf-rs: duplicate field `origin`)"#,
        ),
        // A visual's material is in its link.
        (
            r#"<material name="grey">"#,
            "<material>",
            "<material><color",
            r#"<material> in link "BODY" has no `name` attribute"#,
        ),
        (
            r#"<geometry><box size="0.126 0.105 0.317"/></geometry>"#,
            "<geometry></geometry>",
            "<geometry></geometry>",
            r#"<geometry> in link "LLEG_LINK3" holds no shape"#,
        ),
    ] {
        let urdf = edit(H6_URDF, from, to);
        let message = located_urdf_error(&urdf);
        let place = place_of(&urdf, at);
        assert!(
            message.contains(&format!("{place}: {says}")),
            "{to}: expected `{place}: {says}` in `{message}`"
        );
    }
    // A valid URDF that urdf-rs 0.10 refuses: a link's visuals on both sides of its inertial.
    let urdf = edit(
        H6_URDF,
        "<link name=\"LLEG_LINK0\">\n    <inertial>",
        "<link name=\"LLEG_LINK0\">\n    <visual name=\"first\"><geometry><sphere radius=\"0.01\"/></geometry></visual>\n    <inertial>",
    );
    let urdf = edit(
        &urdf,
        "</inertial>\n    <visual>\n      <origin xyz=\"-0.0175 0 0.02475\"",
        "</inertial>\n    <visual name=\"second\">\n      <origin xyz=\"-0.0175 0 0.02475\"",
    );
    let message = located_urdf_error(&urdf);
    let says = r#"<visual> in link "LLEG_LINK0" is apart from the earlier ones of its kind, after <inertial>; urdf-rs reads them only when they are adjacent (urdf-rs: duplicate field `visual`)"#;
    let place = place_of(&urdf, r#"<visual name="second">"#);
    assert!(
        message.contains(&format!("{place}: {says}")),
        "expected `{place}: {says}` in `{message}`"
    );
}

/// The whole message, for a URDF of a few lines (urdf-rs's words were only ``custom: missing
/// field `filename` ``).
#[test]
fn urdf_error_message_in_full() {
    let urdf = r#"<robot name="r">
  <link name="base_link">
    <visual><geometry><mesh/></geometry></visual>
  </link>
</robot>
"#;
    let path = std::path::Path::new("/tmp/u/bad.urdf");
    let result = std::panic::catch_unwind(|| {
        gaitmix_core::load::load_robot_from_str_at(H6_ROBOT_TOML, urdf, path)
    })
    .expect("the loader panicked");
    match result {
        Err(e @ LoadError::Urdf { .. }) => assert_eq!(
            e.to_string(),
            "malformed URDF /tmp/u/bad.urdf: line 3, column 23: <mesh> in link \"base_link\" has no `filename` attribute (urdf-rs: missing field `filename`)"
        ),
        other => panic!("expected LoadError::Urdf, got {other:?}"),
    }
    // The column counts characters, not bytes, and the place is the first break in urdf-rs's
    // order: a link's collisions after its visuals, every link before any joint.
    let urdf = r#"<robot name="r">
  <joint name="j" type="fixed"><parent link="Fuß"/><child link="b"/><origin rpy="a"/></joint>
  <link name="Fuß"><collision><geometry><box size="1"/></geometry></collision><visual><geometry><box size="ä 1 1"/></geometry></visual></link>
  <link name="b"/>
</robot>
"#;
    let message = located_urdf_error(urdf);
    assert!(
        message
            .contains(r#"line 3, column 102: <box> in link "Fuß" has size="ä 1 1", not 3 numbers"#),
        "{message}"
    );
}

/// A text that is not well-formed XML: where urdf-rs's XML reader says no position, roxmltree's
/// is given.
#[test]
fn not_well_formed_urdf_says_where() {
    let urdf = edit(H6_URDF, "    </inertial>\n    <visual>", "    <visual>");
    let message = located_urdf_error(&urdf);
    assert!(
        message.contains("the XML is not well-formed: ")
            && message.ends_with("(urdf-rs: Elements not properly nested)"),
        "{message}"
    );
}

/// An urdf-rs error the search does not know reads as before (urdf-rs's URDF 1.2 checks name
/// the joint themselves); a URDF that urdf-rs reads but the loader refuses:
/// `prismatic_joint_is_unsupported`.
#[test]
fn other_urdf_errors_are_unchanged() {
    let urdf = edit(
        &edit(
            H6_URDF,
            r#"<robot name="h6">"#,
            r#"<robot name="h6" version="1.2">"#,
        ),
        r#"<limit lower="0" upper="2.61799""#,
        r#"<limit lower="zero" upper="2.61799""#,
    );
    match load(H6_ROBOT_TOML, &urdf) {
        Err(e @ LoadError::Urdf { at: None, .. }) => assert_eq!(
            e.to_string(),
            "malformed URDF <string>: joint [LLEG_KNEE_P]: lower value (zero) is not a valid float"
        ),
        other => panic!("expected an unlocated LoadError::Urdf, got {other:?}"),
    }
}

#[test]
fn five_leg_joints_is_leg_not_six_dof() {
    let cfg = edit(H6_ROBOT_TOML, r#", "LLEG_ANKLE_R"]"#, "]");
    match load(&cfg, H6_URDF) {
        Err(LoadError::Model(ModelError::LegNotSixDof { side, .. })) => {
            assert_eq!(side, Side::Left)
        }
        other => panic!("expected LegNotSixDof, got {other:?}"),
    }
    // Seven joints (the toe added) is just as wrong, on the right leg.
    let cfg = edit(
        H6_ROBOT_TOML,
        r#""RLEG_ANKLE_R"]"#,
        r#""RLEG_ANKLE_R", "RLEG_TOE_P"]"#,
    );
    match load(&cfg, H6_URDF) {
        Err(LoadError::Model(ModelError::LegNotSixDof { side, .. })) => {
            assert_eq!(side, Side::Right)
        }
        other => panic!("expected LegNotSixDof, got {other:?}"),
    }
}

#[test]
fn unknown_joint_is_missing_joint() {
    let cfg = edit(H6_ROBOT_TOML, r#""LLEG_KNEE_P""#, r#""LLEG_KNEE_X""#);
    match load(&cfg, H6_URDF) {
        Err(LoadError::Model(ModelError::MissingJoint(n))) => assert_eq!(n.as_str(), "LLEG_KNEE_X"),
        other => panic!("expected MissingJoint, got {other:?}"),
    }
    let cfg = edit(
        H6_ROBOT_TOML,
        r#"toe_joint = "RLEG_TOE_P""#,
        r#"toe_joint = "RLEG_HEEL_P""#,
    );
    match load(&cfg, H6_URDF) {
        Err(LoadError::Model(ModelError::MissingJoint(n))) => assert_eq!(n.as_str(), "RLEG_HEEL_P"),
        other => panic!("expected MissingJoint, got {other:?}"),
    }
}

#[test]
fn unknown_torso_is_missing_link() {
    let cfg = edit(
        H6_ROBOT_TOML,
        r#"torso_link = "BODY""#,
        r#"torso_link = "TORSO""#,
    );
    match load(&cfg, H6_URDF) {
        Err(LoadError::Model(ModelError::MissingLink(n))) => assert_eq!(n.as_str(), "TORSO"),
        other => panic!("expected MissingLink, got {other:?}"),
    }
}

/// The H6 URDF with the mass of LLEG_LINK3 (the shank, behind LLEG_KNEE_P) set to `mass`.
fn shank_mass(mass: &str) -> String {
    edit(
        H6_URDF,
        r#"<mass value="1.98458"/>"#,
        &format!(r#"<mass value="{mass}"/>"#),
    )
}

#[test]
fn massless_link_behind_a_revolute_joint_is_bad_mass() {
    match load(H6_ROBOT_TOML, &shank_mass("0")) {
        Err(LoadError::Model(ModelError::BadMass { link, mass })) => {
            assert_eq!(link.as_str(), "LLEG_LINK3");
            assert_eq!(mass, 0.0);
        }
        other => panic!("expected BadMass, got {other:?}"),
    }
}

#[test]
fn negative_mass_is_bad_mass() {
    match load(H6_ROBOT_TOML, &shank_mass("-1.5")) {
        Err(LoadError::Model(ModelError::BadMass { link, mass })) => {
            assert_eq!(link.as_str(), "LLEG_LINK3");
            assert_eq!(mass, -1.5);
        }
        other => panic!("expected BadMass, got {other:?}"),
    }
    // Also on a fixed-joint frame link, where zero is allowed but negative is not.
    let urdf = edit(
        H6_URDF,
        r#"<link name="DOF35_LINK"/>"#,
        r#"<link name="DOF35_LINK"><inertial><mass value="-0.1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>"#,
    );
    match load(H6_ROBOT_TOML, &urdf) {
        Err(LoadError::Model(ModelError::BadMass { link, mass })) => {
            assert_eq!(link.as_str(), "DOF35_LINK");
            assert_eq!(mass, -0.1);
        }
        other => panic!("expected BadMass, got {other:?}"),
    }
}

#[test]
fn inverted_limits_are_inverted_limits() {
    let urdf = edit(
        H6_URDF,
        r#"lower="0" upper="2.61799""#,
        r#"lower="2.7" upper="2.61799""#,
    );
    match load(H6_ROBOT_TOML, &urdf) {
        Err(LoadError::Model(ModelError::InvertedLimits {
            joint,
            lower,
            upper,
        })) => {
            assert_eq!(joint.as_str(), "LLEG_KNEE_P");
            assert_eq!((lower, upper), (2.7, 2.61799));
        }
        other => panic!("expected InvertedLimits, got {other:?}"),
    }
}

#[test]
fn unknown_config_key_is_a_config_error() {
    let cases = [
        edit(
            H6_ROBOT_TOML,
            "dof_paper = 35",
            "dof_paper = 35\ncolour = \"white\"",
        ),
        edit(
            H6_ROBOT_TOML,
            "front_mm = 110.0",
            "front_mm = 110.0\nheel_mm = 10.0",
        ),
        edit(
            H6_ROBOT_TOML,
            r#"toe_joint = "LLEG_TOE_P""#,
            r#"toe_joints = "LLEG_TOE_P""#,
        ),
    ];
    for cfg in &cases {
        match load(cfg, H6_URDF) {
            Err(LoadError::Config { source, .. }) => {
                let message = source.to_string();
                assert!(message.contains("unknown field"), "message: {message}")
            }
            other => panic!("expected LoadError::Config, got {other:?}"),
        }
    }
}

#[test]
fn prismatic_joint_is_unsupported() {
    let urdf = edit(
        H6_URDF,
        r#"<joint name="LARM_GRIPPER" type="revolute">"#,
        r#"<joint name="LARM_GRIPPER" type="prismatic">"#,
    );
    match load(H6_ROBOT_TOML, &urdf) {
        Err(LoadError::UnsupportedJoint { joint, kind }) => {
            assert_eq!(joint, "LARM_GRIPPER");
            assert_eq!(kind, "prismatic");
        }
        other => panic!("expected UnsupportedJoint, got {other:?}"),
    }
}

#[test]
fn sole_frame_behind_a_revolute_joint_is_not_on_foot() {
    // The URDF's sole joint made revolute.
    let urdf = edit(
        H6_URDF,
        r#"<joint name="LLEG_SOLE_FIXED" type="fixed">"#,
        r#"<joint name="LLEG_SOLE_FIXED" type="revolute"><axis xyz="0 1 0"/><limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>"#,
    );
    // The config naming the toe link (behind the revolute toe joint) as the sole frame, and a
    // sensor frame on the other foot (not on this foot either).
    let toe = edit(
        H6_ROBOT_TOML,
        r#"sole_frame = "RLEG_SOLE""#,
        r#"sole_frame = "RLEG_TOE""#,
    );
    let sensor = edit(
        H6_ROBOT_TOML,
        r#""LLEG_FSENSOR11","#,
        r#""RLEG_FSENSOR11","#,
    );
    for (cfg, urdf, want) in [
        (H6_ROBOT_TOML, urdf.as_str(), ("LLEG_SOLE", "LLEG_LINK5")),
        (toe.as_str(), H6_URDF, ("RLEG_TOE", "RLEG_LINK5")),
        (sensor.as_str(), H6_URDF, ("RLEG_FSENSOR11", "LLEG_LINK5")),
    ] {
        match load(cfg, urdf) {
            Err(LoadError::NotOnFoot { frame, foot }) => {
                assert_eq!((frame.as_str(), foot.as_str()), want)
            }
            other => panic!("expected NotOnFoot {want:?}, got {other:?}"),
        }
    }
}

#[test]
fn non_finite_or_negative_servo_and_balancer_numbers_are_bad_params() {
    for (from, to, param) in [
        ("kp_leg = 100000.0", "kp_leg = nan", "servo.kp_leg"),
        ("kd_leg = 1000.0", "kd_leg = -1.0", "servo.kd_leg"),
        ("kp_other = 5000.0", "kp_other = inf", "servo.kp_other"),
        ("kd_other = 50.0", "kd_other = nan", "servo.kd_other"),
        (
            "torque_scale = 1.0",
            "torque_scale = 0.0",
            "servo.torque_scale",
        ),
        ("gain = 2.0", "gain = nan", "balancer.gain"),
        (
            "max_offset_mm = 30.0",
            "max_offset_mm = -30.0",
            "balancer.max_offset_mm",
        ),
        ("leak_s = 0.5", "leak_s = 0.0", "balancer.leak_s"),
        ("kp_leg = 100000.0", "kp_leg = 1e300", "servo.kp_leg"),
        ("gain = 2.0", "gain = 1e12", "balancer.gain"),
        (
            "leak_s = 0.5",
            "leak_s = 0.5\nankle_gain = -1e-3",
            "balancer.ankle_gain",
        ),
        (
            "leak_s = 0.5",
            "leak_s = 0.5\nankle_leak_ms = 0",
            "balancer.ankle_leak_ms",
        ),
        (
            "leak_s = 0.5",
            "leak_s = 0.5\nankle_max_deg = 90",
            "balancer.ankle_max_deg",
        ),
        (
            "leak_s = 0.5",
            "leak_s = 0.5\nankle_margin_mm = nan",
            "balancer.ankle_margin_mm",
        ),
        (
            "leak_s = 0.5",
            "leak_s = 0.5\nlanding_release_ms = -5",
            "balancer.landing_release_ms",
        ),
        (
            "leak_s = 0.5",
            "leak_s = 0.5\nforce_gain = inf",
            "balancer.force_gain",
        ),
        (
            "leak_s = 0.5",
            "leak_s = 0.5\nforce_leak_ms = 0",
            "balancer.force_leak_ms",
        ),
        (
            "leak_s = 0.5",
            "leak_s = 0.5\nforce_max_mm = 100",
            "balancer.force_max_mm",
        ),
    ] {
        match load(&edit(H6_ROBOT_TOML, from, to), H6_URDF) {
            Err(LoadError::Model(ModelError::BadParam { key, .. })) => assert_eq!(key, param),
            other => panic!("{to}: expected BadParam({param}), got {other:?}"),
        }
    }
}

/// `[patterns] step_times_ms` (the pace families: a step time per step): H6's five, ascending; a list that
/// is empty, too long, unordered, without `walk.normal_step_ms`, out of [100, 10000] ms, NaN, or
/// that scales a `[walk]` time to a fraction of a sample is `BadParam`; without the key, the one
/// family of `[walk]`.
#[test]
fn pace_family_step_times_are_checked() {
    let key = "step_times_ms = [600.0, 800.0, 1000.0, 1100.0, 1400.0]";
    let r = load(H6_ROBOT_TOML, H6_URDF).expect("H6 loads");
    // Milliseconds to seconds as the loader takes them (1400 × 1e-3 is not the literal 1.4).
    let h6 = [600.0, 800.0, 1000.0, 1100.0, 1400.0].map(|ms: f64| ms * 1e-3);
    assert_eq!(r.patterns.step_times(), &h6);
    let r = load(&edit(H6_ROBOT_TOML, key, ""), H6_URDF).expect("loads without the key");
    assert_eq!(r.patterns.step_times(), &[1.0]);
    for bad in [
        "step_times_ms = []",
        "step_times_ms = [600.0, 700.0, 800.0, 900.0, 1000.0, 1100.0]",
        "step_times_ms = [1000.0, 800.0]",
        "step_times_ms = [800.0, 1000.0, 1000.0]",
        "step_times_ms = [800.0, 900.0]",
        "step_times_ms = [50.0, 1000.0]",
        "step_times_ms = [1000.0, 20000.0]",
        "step_times_ms = [nan, 1000.0]",
        "step_times_ms = [1000.0, 1000.5]",
        "step_times_ms = [1000.0, 1001.0]",
    ] {
        match load(&edit(H6_ROBOT_TOML, key, bad), H6_URDF) {
            Err(LoadError::Model(ModelError::BadParam { key, .. })) => {
                assert_eq!(key, "patterns.step_times_ms", "{bad}")
            }
            other => panic!("{bad}: expected BadParam, got {other:?}"),
        }
    }
}
