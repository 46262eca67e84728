//! `gaitmix robot init`: the proposal for H6's URDF finds what H6's own robot.toml says (legs,
//! toes, sole frames, the 12 load cells, the sole, the stance), and the proposal for Tern's URDF
//! is the committed models/tern/robot.toml up to its one documented edit.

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
