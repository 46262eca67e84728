//! `gaitmix robot init`: the proposal for H6's URDF finds what H6's own robot.toml says (legs,
//! toes, sole frames, the 12 load cells, the sole, the stance), and the proposal for Tern's URDF
//! is the committed models/tern/robot.toml up to its one documented edit. The leg search costs a
//! few steps per link (a 20 000-link chain), and a URDF that is not one tree is refused.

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

fn h6_urdf() -> String {
    std::fs::read_to_string(root().join("models/h6/h6.urdf")).expect("H6's URDF")
}

const FEET: [&str; 2] = ["LLEG_LINK5", "RLEG_LINK5"];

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
    // The cost, counted: the pass down the tree, the two scans of the links and the refusal's
    // chain from the lowest link: 4 n - 1 steps onto a link. Building every link's chain up
    // to the root instead would step n (n - 1) / 2 times: 2e8 here.
    for n in [1_000, n] {
        let (steps, feet) = leg_search_steps(&chain_urdf(n));
        assert!(matches!(feet, Err(InitError::NoLegs(_))), "{feet:?}");
        assert_eq!(steps, 4 * n - 1, "{n} links");
    }
}

#[test]
fn the_leg_search_steps_onto_each_link_a_few_times_only() {
    // H6: three visits of each link, and the two feet's chains of six joints.
    let text = h6_urdf();
    let n = text.matches("<link name=").count();
    let (steps, feet) = leg_search_steps(&text);
    assert_eq!(feet.expect("H6's feet"), FEET.map(String::from));
    assert_eq!(steps, 3 * n + 12);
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
    assert_eq!(steps, 3 * n + 12);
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
