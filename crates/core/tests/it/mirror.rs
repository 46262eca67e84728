//! The mirror image of a robot: H6 is its own; Tern is not (its battery); the mirror image's
//! links sit at the mirror images of the robot's at any joint angles, its legs swapped; the
//! mirror of the mirror is the robot.

use gaitmix_core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix_core::mirror::Asymmetry;
use gaitmix_core::model::{JointKind, RobotModel};
use gaitmix_core::rng::SplitMix64;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn mirror(p: &Isometry3<f64>) -> Isometry3<f64> {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    Isometry3::from_parts(
        Translation3::new(t.x, -t.y, t.z),
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(q.w, -q.i, q.j, -q.k)),
    )
}

fn random_q(m: &RobotModel, rng: &mut SplitMix64) -> Vec<f64> {
    let mut q = vec![0.0; m.n_q()];
    for l in m.links() {
        if let (Some(k), JointKind::Revolute { lower, upper, .. }) = (l.q_index, l.joint) {
            q[k] = rng.range(lower.max(-1.0), upper.min(1.0));
        }
    }
    q
}

#[test]
fn h6_is_its_own_mirror_image_and_tern_is_not() {
    let h6 = gaitmix_robots::h6::robot().expect("H6").model;
    assert_eq!(h6.asymmetry(), None);
    let tern = gaitmix_robots::tern::robot().expect("Tern").model;
    // Tern's legs mirror each other (its right axes point the other way, with the limits
    // negated); its battery does not.
    match tern.asymmetry() {
        Some(Asymmetry::CentreOfMass { y }) => {
            assert!((y - 0.01023).abs() < 1e-4, "CoM {y}");
        }
        other => panic!("Tern: {other:?}"),
    }
}

#[test]
fn the_mirror_image_puts_every_link_at_its_mirrored_pose() {
    for robot in [
        gaitmix_robots::h6::robot().expect("H6"),
        gaitmix_robots::tern::robot().expect("Tern"),
    ] {
        let m = &robot.model;
        let mm = m.mirrored().expect("the mirror image is a valid model");
        // Legs swap: the mirror image's left leg is the robot's right leg.
        assert_eq!(
            mm.leg(gaitmix_core::model::Side::Left).links,
            m.leg(gaitmix_core::model::Side::Right).links
        );
        let mut rng = SplitMix64::new(5);
        let (mut a, mut b) = (
            Box::new(LinkPoses::default()),
            Box::new(LinkPoses::default()),
        );
        for _ in 0..50 {
            let q = random_q(m, &mut rng);
            let torso = Isometry3::from_parts(
                Translation3::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), 0.6),
                UnitQuaternion::from_euler_angles(0.1, -0.2, rng.range(-3.0, 3.0)),
            );
            forward_kinematics(m, &torso, &q, &mut a).expect("FK");
            forward_kinematics(&mm, &mirror(&torso), &q, &mut b).expect("FK");
            for i in 0..m.n_links() {
                let want = mirror(&a.poses[i]);
                let d = (want.translation.vector - b.poses[i].translation.vector).norm();
                let r = want.rotation.angle_to(&b.poses[i].rotation);
                assert!(
                    d < 1e-12 && r < 1e-12,
                    "{}: link {i} off by {d} m, {r} rad",
                    m.name
                );
            }
        }
        // Mass properties mirror too: the mirror image's CoM at zero angles is the mirrored CoM.
        let zero = vec![0.0; m.n_q()];
        forward_kinematics(m, &Isometry3::identity(), &zero, &mut a).expect("FK");
        forward_kinematics(&mm, &Isometry3::identity(), &zero, &mut b).expect("FK");
        let (c, cm) = (
            m.com(&a.poses[..m.n_links()]),
            mm.com(&b.poses[..mm.n_links()]),
        );
        assert!((Vector3::new(c.x, -c.y, c.z) - cm.coords).norm() < 1e-12);
        // The mirror of the mirror is the robot.
        let back = mm.mirrored().expect("valid");
        assert_eq!(back.hash(), m.hash(), "{}", m.name);
    }
}
