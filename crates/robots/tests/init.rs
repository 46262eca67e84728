//! `gaitmix robot init`: the proposal for H6's URDF finds what H6's own robot.toml says (legs,
//! toes, sole frames, the 12 load cells, the sole, the stance), and the proposal for Tern's URDF
//! is the committed models/tern/robot.toml up to its one documented edit. Legs are found by their
//! feet (variants of H6 whose feet have no geometry, spheres or a mesh, whose arms have six joints,
//! whose knees are welded), and the leg search costs a few steps per link (a 20 000-link chain).

use std::path::Path;

use gaitmix_core::model::Side;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn h6s_urdf_gives_h6s_legs_soles_and_sensors() {
    let p =
        gaitmix_robots::init::propose(&root().join("models/h6/h6.urdf"), &root().join("models/h6"))
            .expect("proposes");
    let mine = gaitmix_robots::h6::robot().expect("H6");
    let (a, b) = (&p.robot.model, &mine.model);
    for side in Side::BOTH {
        let (la, lb) = (a.leg(side), b.leg(side));
        for k in 0..6 {
            assert_eq!(
                a.link(la.links[k]).joint_name,
                b.link(lb.links[k]).joint_name
            );
        }
        assert_eq!(
            la.toe.map(|t| a.link(t).joint_name.clone()),
            lb.toe.map(|t| b.link(t).joint_name.clone())
        );
        assert_eq!(la.n_sensors, 12);
        assert!((la.sole.translation.vector - lb.sole.translation.vector).norm() < 1e-12);
    }
    let (pa, pb) = (&a.params, &b.params);
    assert!(
        (pa.stance_width - pb.stance_width).abs() < 1e-9,
        "stance {}",
        pa.stance_width
    );
    for (x, y) in [
        (pa.sole.front, pb.sole.front),
        (pa.sole.back, pb.sole.back),
        (pa.sole.inner, pb.sole.inner),
        (pa.sole.outer, pb.sole.outer),
    ] {
        assert!((x - y).abs() < 1e-6, "sole {x} vs {y}");
    }
    assert!(
        (a.total_mass() - b.total_mass()).abs() < 1e-12 && (a.total_mass() - 55.0).abs() < 1e-4
    );
    assert!(p.notes.iter().any(|n| n.contains("GUESSED")));
}

#[test]
fn terns_robot_toml_is_the_proposal_plus_its_patterns_section() {
    let p = gaitmix_robots::init::propose(
        &root().join("models/tern/tern.urdf"),
        &root().join("models/tern"),
    )
    .expect("proposes");
    let committed = gaitmix_robots::tern::ROBOT_TOML;
    let edit = committed
        .find("\n# The edits after")
        .expect("the edits are marked");
    assert_eq!(committed[..edit].trim_end(), p.toml.trim_end());
    assert!(committed[edit..].contains("[patterns]"));
}

// ---------------------------------------------------------------------------------------------
// Which links are legs, and what the leg search costs.

use gaitmix_robots::init::{InitError, Proposal, leg_search_steps, propose};

/// A fresh folder under the system's temp dir for one test's URDFs.
fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("gaitmix-init-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// `robot init`'s proposal (or its error) for the URDF `text`, written as `robot.urdf` into a
/// fresh temp dir with the `files` beside it (name, bytes).
fn propose_text(name: &str, text: &str, files: &[(&str, Vec<u8>)]) -> Result<Proposal, InitError> {
    let dir = temp_dir(name);
    for (f, bytes) in files {
        std::fs::write(dir.join(f), bytes).expect("write a file");
    }
    let urdf = dir.join("robot.urdf");
    std::fs::write(&urdf, text).expect("write the URDF");
    let p = propose(&urdf, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    p
}

/// Both legs' joints of a proposal, left then right, as the URDF chains them from the torso.
fn legs(p: &Proposal) -> [Vec<String>; 2] {
    let m = &p.robot.model;
    Side::BOTH.map(|side| {
        m.leg(side)
            .links
            .iter()
            .map(|&l| m.link(l).joint_name.to_string())
            .collect()
    })
}

/// H6's leg joints, left then right.
fn h6_legs() -> [Vec<String>; 2] {
    ["LLEG", "RLEG"].map(|s| {
        ["HIP_Y", "HIP_R", "HIP_P", "KNEE_P", "ANKLE_P", "ANKLE_R"]
            .iter()
            .map(|j| format!("{s}_{j}"))
            .collect()
    })
}

fn h6_urdf() -> String {
    std::fs::read_to_string(root().join("models/h6/h6.urdf")).expect("H6's URDF")
}

/// The span of `<link name="NAME">` .. `</link>` in `s`.
fn link_span(s: &str, name: &str) -> std::ops::Range<usize> {
    let a = s
        .find(&format!("<link name=\"{name}\">"))
        .unwrap_or_else(|| panic!("no link {name}"));
    let b = a + s[a..].find("</link>").expect("</link>") + "</link>".len();
    a..b
}

/// `s` with the link `name`'s visual and collision elements replaced by `geometry` (XML put
/// just before `</link>`; empty: the link has no geometry).
fn with_geometry(s: &str, name: &str, geometry: &str) -> String {
    let span = link_span(s, name);
    let mut link = s[span.clone()].to_string();
    for tag in ["visual", "collision"] {
        while let Some(a) = link.find(&format!("<{tag}>")) {
            let b = a + link[a..].find(&format!("</{tag}>")).expect("closed") + tag.len() + 3;
            link.replace_range(a..b, "");
        }
    }
    let end = link.len() - "</link>".len();
    link.insert_str(end, geometry);
    format!("{}{link}{}", &s[..span.start], &s[span.end..])
}

/// `s` with the revolute joint `name` made fixed.
fn welded(s: &str, name: &str) -> String {
    let from = format!("<joint name=\"{name}\" type=\"revolute\">");
    assert!(s.contains(&from), "no revolute joint {name}");
    s.replace(&from, &format!("<joint name=\"{name}\" type=\"fixed\">"))
}

const FEET: [&str; 2] = ["LLEG_LINK5", "RLEG_LINK5"];
const TOES: [&str; 2] = ["LLEG_TOE", "RLEG_TOE"];

/// H6 with both feet (and, with `toes`, both toes) stripped of their geometry.
fn h6_bare_feet(toes: bool) -> String {
    let mut s = h6_urdf();
    for l in FEET.iter().chain(if toes { &TOES[..] } else { &[] }) {
        s = with_geometry(&s, l, "");
    }
    s
}

/// H6 with arms of six revolute joints (wrist roll and gripper welded): the hand ends a chain
/// of six, as the feet do.
fn six_joint_arms(mut s: String) -> String {
    for side in ["LARM", "RARM"] {
        s = welded(&s, &format!("{side}_WRIST_R"));
        s = welded(&s, &format!("{side}_GRIPPER"));
    }
    s
}

#[test]
fn feet_without_geometry_are_refused_naming_the_foot_not_replaced_by_arms() {
    // Feet and toes bare: nothing to read a sole off.
    match propose_text("bare", &h6_bare_feet(true), &[]) {
        Err(InitError::NoGeometry(l)) => assert_eq!(l, "LLEG_LINK5"),
        other => panic!("{other:?}"),
    }
    // Arms of six revolute joints as well: still the feet, still refused.
    match propose_text("bare-arms6", &six_joint_arms(h6_bare_feet(true)), &[]) {
        Err(InitError::NoGeometry(l)) => assert_eq!(l, "LLEG_LINK5"),
        other => panic!("{other:?}"),
    }
    // The feet bare, their toes not: the toe's points lie ahead of the sole frame LLEG_SOLE,
    // which is then outside the sole (the loader would refuse the sole's negative back).
    match propose_text("bare-feet", &h6_bare_feet(false), &[]) {
        Err(InitError::NoSole { link, message }) => {
            assert_eq!(link, "LLEG_LINK5");
            assert!(
                message.contains("sole frame `LLEG_SOLE` is not inside"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn feet_of_spheres_or_a_mesh_are_h6s_feet() {
    // Four spheres under each foot's corners, the toes bare.
    let mut s = h6_bare_feet(true);
    let spheres: String = [(-0.08, -0.05), (-0.08, 0.05), (0.095, -0.05), (0.095, 0.05)]
        .iter()
        .map(|(x, y)| {
            format!(
                "<collision><origin xyz=\"{x} {y} -0.0595\" rpy=\"0 0 0\"/><geometry><sphere radius=\"0.02\"/></geometry></collision>"
            )
        })
        .collect();
    for f in FEET {
        s = with_geometry(&s, f, &spheres);
    }
    let p = propose_text("spheres", &s, &[]).expect("four spheres make a sole");
    assert_eq!(legs(&p), h6_legs());
    // One sphere under each foot, the toes bare: one lowest point, no sole, naming the foot.
    let mut s = h6_bare_feet(true);
    for f in FEET {
        s = with_geometry(
            &s,
            f,
            "<collision><origin xyz=\"0.0175 0 -0.0445\" rpy=\"0 0 0\"/><geometry><sphere radius=\"0.035\"/></geometry></collision>",
        );
    }
    match propose_text("sphere", &s, &[]) {
        Err(InitError::NoSole { link, message }) => {
            assert_eq!(link, "LLEG_LINK5");
            assert!(message.contains("its 1 lowest point(s)"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // The foot's box as a binary STL mesh beside the URDF, arms of six joints, toes bare.
    let mut s = six_joint_arms(h6_bare_feet(true));
    for f in FEET {
        s = with_geometry(
            &s,
            f,
            "<collision><origin xyz=\"0.0175 0 -0.0245\" rpy=\"0 0 0\"/><geometry><mesh filename=\"foot.stl\"/></geometry></collision>",
        );
    }
    let p = propose_text("mesh", &s, &[("foot.stl", box_stl([0.195, 0.14, 0.111]))])
        .expect("a mesh foot makes a sole");
    assert_eq!(legs(&p), h6_legs());
    // The arms of six joints with H6's feet as they are.
    let p = propose_text("arms6", &six_joint_arms(h6_urdf()), &[]).expect("H6 with short arms");
    assert_eq!(legs(&p), h6_legs());
}

#[test]
fn a_toe_after_a_five_joint_leg_is_not_a_foot() {
    // Knees welded: the toe ends six revolute joints but the sole frame (fixed to the ankle
    // link, below the toe's frame) is where the side is lowest.
    let mut s = h6_urdf();
    for side in ["LLEG", "RLEG"] {
        s = welded(&s, &format!("{side}_KNEE_P"));
    }
    match propose_text("five", &s, &[]) {
        Err(InitError::NoLegs(m)) => assert!(
            m.contains(
                "its lowest link, `LLEG_SOLE`, is 5 revolute joint(s) below BODY (LLEG_HIP_Y, LLEG_HIP_R, LLEG_HIP_P, LLEG_ANKLE_P, LLEG_ANKLE_R)"
            ),
            "{m}"
        ),
        other => panic!("{other:?}"),
    }
}

/// A binary STL of a box of `size` (m) centred on its origin: 12 triangles.
fn box_stl(size: [f32; 3]) -> Vec<u8> {
    let h = size.map(|v| v / 2.0);
    let corner = |i: usize| [0, 1, 2].map(|a| if i >> a & 1 == 1 { h[a] } else { -h[a] });
    // Each face: the four corners with one axis at one sign, as two triangles.
    let mut triangles = Vec::new();
    for axis in 0..3 {
        for sign in 0..2 {
            let c: Vec<usize> = (0..8).filter(|i| i >> axis & 1 == sign).collect();
            // c[0], c[1], c[3], c[2] go round the face (they differ in the other two axes).
            triangles.push([c[0], c[1], c[3]]);
            triangles.push([c[0], c[3], c[2]]);
        }
    }
    let mut out = vec![0u8; 80];
    out.extend((triangles.len() as u32).to_le_bytes());
    for t in &triangles {
        out.extend([0f32; 3].iter().flat_map(|v| v.to_le_bytes()));
        for &i in t {
            out.extend(corner(i).iter().flat_map(|v| v.to_le_bytes()));
        }
        out.extend(0u16.to_le_bytes());
    }
    out
}

/// A URDF of one chain of `n` links, each 1 mm left of and below the one before on a revolute
/// joint: the left side's lowest link is `n - 1` joints down the chain.
fn chain_urdf(n: usize) -> String {
    chain_urdf_at(n, "0 0.001 -0.001")
}

/// [`chain_urdf`] with each link at `xyz` (m) from the one before.
fn chain_urdf_at(n: usize, xyz: &str) -> String {
    let mut s =
        String::from("<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n<link name=\"l0\"/>\n");
    for k in 1..n {
        s += &format!(
            "<link name=\"l{k}\"/><joint name=\"j{k}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{k}\"/><origin xyz=\"{xyz}\" rpy=\"0 0 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/></joint>\n",
            k - 1
        );
    }
    s + "</robot>\n"
}

#[test]
fn a_chain_of_20000_links_is_refused_with_no_legs_in_linear_steps() {
    let n = 20_000;
    let text = chain_urdf(n);
    match propose_text("chain", &text, &[]) {
        Err(InitError::NoLegs(m)) => assert!(
            m.contains("its lowest link, `l19999`, is 19999 revolute joint(s) below l0 (j1, j2, j3, j4, j5, j6, ... 19990 more ..., j19997, j19998, j19999)"),
            "{}",
            &m[..m.len().min(400)]
        ),
        other => panic!("{:?}", other.map(|p| p.toml)),
    }
    // The cost, counted: the pass down the tree and back up, the two scans of the links and
    // the refusal's chain from the lowest link: 5 n - 1 steps onto a link. Building every link's chain up
    // to the root instead would step n (n - 1) / 2 times: 2e8 here.
    for n in [1_000, n] {
        let (steps, feet) = leg_search_steps(&chain_urdf(n));
        assert!(matches!(feet, Err(InitError::NoLegs(_))), "{feet:?}");
        assert_eq!(steps, 5 * n - 1, "{n} links");
    }
}

#[test]
fn the_leg_search_steps_onto_each_link_a_few_times_only() {
    // H6: four visits of each link, and the two feet's chains of six joints.
    let text = h6_urdf();
    let n = text.matches("<link name=").count();
    let (steps, feet) = leg_search_steps(&text);
    assert_eq!(feet.expect("H6's feet"), FEET.map(String::from));
    assert_eq!(steps, 4 * n + 12);
    // H6 with a 20 000-link chain rising to its left off its head: its seventh link ends six
    // revolute joints, on the left, but well above the feet. The same feet, still linear.
    let chain = chain_urdf_at(20_000, "0 0.001 0.001");
    let body = &chain[chain.find("<link name=\"l0\"/>").unwrap()..chain.find("</robot>").unwrap()];
    let tail = format!(
        "{body}<joint name=\"tail\" type=\"fixed\"><parent link=\"HEAD_LINK1\"/><child link=\"l0\"/><origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/></joint>\n</robot>"
    );
    let text = text.replace("</robot>", &tail);
    let n = text.matches("<link name=").count();
    let (steps, feet) = leg_search_steps(&text);
    assert_eq!(feet.expect("H6's feet"), FEET.map(String::from));
    assert_eq!(steps, 4 * n + 12);
}

#[test]
fn a_urdf_that_is_not_one_tree_is_refused_not_walked_forever() {
    let urdf = |joints: &str| {
        format!(
            "<robot name=\"t\"><link name=\"r\"/><link name=\"a\"/><link name=\"b\"/>{joints}</robot>"
        )
    };
    let joint = |name: &str, parent: &str, child: &str| {
        format!(
            "<joint name=\"{name}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{child}\"/><origin xyz=\"0 0.1 -0.1\"/></joint>"
        )
    };
    for (joints, want) in [
        // a and b each other's parent, off the root: a walk up from either never ends.
        (
            joint("ab", "a", "b") + &joint("ba", "b", "a"),
            "link `a` is not connected to the root link `r` (a URDF is one tree)",
        ),
        // The same loop entered from the root.
        (
            joint("ra", "r", "a") + &joint("ab", "a", "b") + &joint("ba", "b", "a"),
            "link `a` is the child of two joints, `ra` and `ba` (a URDF is a tree)",
        ),
        // b hangs from nothing: no pose to place it at.
        (
            joint("ra", "r", "a"),
            "link `b` is not connected to the root link `r` (a URDF is one tree)",
        ),
    ] {
        let text = urdf(&joints);
        match propose_text("not-a-tree", &text, &[]) {
            Err(InitError::Urdf(m)) => assert_eq!(m, want),
            other => panic!("{text}: {other:?}"),
        }
        match leg_search_steps(&text).1 {
            Err(InitError::Urdf(m)) => assert_eq!(m, want),
            other => panic!("{text}: {other:?}"),
        }
    }
}
