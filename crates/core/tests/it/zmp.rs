//! Whole-body ZMP (Eq. (1) of the paper): a static pose, a single rigid body against the closed
//! form and the moment balance, mirror symmetry of a H6 motion, the error cases, and the
//! cart-table ZMP.

use gaitmix_core::posture::nominal_torso;

/// The nominal posture's joint vector.
fn nominal_q(m: &RobotModel) -> Result<Vec<f64>, gaitmix_core::posture::LegsError> {
    let mut q = vec![0.0; m.n_q()];
    gaitmix_core::posture::nominal_q(m, &mut q).map(|_| q)
}
use gaitmix_core::GRAVITY;
use gaitmix_core::ik::leg_ik;
use gaitmix_core::kinematics::{LinkPoses, forward_kinematics};
use gaitmix_core::model::{JointKind, Leg, Link, MAX_SENSORS, Model, RobotModel, Side, name};
use gaitmix_core::zmp::{ZmpError, ZmpSum, angular_momentum_rate, cart_table_zmp, whole_body_zmp};
use gaitmix_robots::h6::robot as default_robot;
use nalgebra::{
    Isometry3, Matrix3, Point3, Quaternion, Translation3, Unit, UnitQuaternion, Vector2, Vector3,
};

type Poses = Box<LinkPoses<{ gaitmix_core::DEFAULT_CAPACITY }>>;

fn fk(model: &RobotModel, base: &Isometry3<f64>, q: &[f64]) -> Poses {
    let mut p = Box::new(LinkPoses::default());
    forward_kinematics(model, base, q, &mut p).expect("FK");
    p
}

// ---------------------------------------------------------------------------------------------
// (a) static pose

#[test]
fn static_pose_zmp_is_the_com_projection() {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let q = nominal_q(m).expect("nominal posture");
    let poses = fk(m, &nominal_torso(m), &q);
    let com = m.com(&poses.poses[..m.n_links()]);
    let p = whole_body_zmp(m, &poses, &poses, &poses, m.params.sample_period).expect("ZMP");
    assert!(
        (p.x - com.x).abs() <= 1e-6,
        "ZMP x {} vs CoM x {}",
        p.x,
        com.x
    );
    assert!(
        (p.y - com.y).abs() <= 1e-6,
        "ZMP y {} vs CoM y {}",
        p.y,
        com.y
    );
    // Sanity: the nominal posture's CoM is above the support area, in the sagittal plane.
    assert!(com.y.abs() < 1e-9 && com.x.abs() < 0.11, "CoM {com}");
}

// ---------------------------------------------------------------------------------------------
// (b) a single rigid body in closed form

/// A rigid body whose CoM moves with constant acceleration and which turns about a fixed axis
/// with constant angular acceleration.
struct Motion {
    mass: f64,
    inertia: Matrix3<f64>,
    /// CoM in the body frame (for the body-frame origin of the hand-built model).
    com_local: Vector3<f64>,
    c0: Vector3<f64>,
    v0: Vector3<f64>,
    a: Vector3<f64>,
    axis: Unit<Vector3<f64>>,
    r0: UnitQuaternion<f64>,
    theta0: f64,
    omega0: f64,
    alpha0: f64,
}

impl Motion {
    fn example() -> Self {
        Motion {
            mass: 12.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(0.35, 0.25, 0.15)),
            com_local: Vector3::new(0.03, -0.02, 0.25),
            c0: Vector3::new(0.10, -0.05, 0.80),
            v0: Vector3::new(0.3, -0.2, 0.1),
            a: Vector3::new(1.5, -0.8, 2.0),
            axis: Unit::new_normalize(Vector3::new(0.3, -0.5, 0.8)),
            r0: UnitQuaternion::from_euler_angles(0.2, -0.1, 0.3),
            theta0: 0.4,
            omega0: 1.2,
            alpha0: 3.0,
        }
    }

    fn com(&self, t: f64) -> Vector3<f64> {
        self.c0 + self.v0 * t + 0.5 * self.a * t * t
    }

    fn rot(&self, t: f64) -> UnitQuaternion<f64> {
        let th = self.theta0 + self.omega0 * t + 0.5 * self.alpha0 * t * t;
        UnitQuaternion::from_axis_angle(&self.axis, th) * self.r0
    }

    /// Body-frame pose: the frame origin is where the CoM minus the rotated local CoM is.
    fn pose(&self, t: f64) -> Isometry3<f64> {
        let r = self.rot(t);
        let o = self.com(t) - r * self.com_local;
        Isometry3::from_parts(Translation3::from(o), r)
    }

    fn omega(&self) -> Vector3<f64> {
        self.axis.into_inner() * self.omega0
    }

    fn alpha(&self) -> Vector3<f64> {
        self.axis.into_inner() * self.alpha0
    }

    /// World inertia at t = 0.
    fn inertia_world(&self) -> Matrix3<f64> {
        let r = self.rot(0.0).to_rotation_matrix().into_inner();
        r * self.inertia * r.transpose()
    }

    /// L̇ = I_w α + ω × I_w ω at t = 0.
    fn ldot(&self) -> Vector3<f64> {
        let iw = self.inertia_world();
        let w = self.omega();
        iw * self.alpha() + w.cross(&(iw * w))
    }

    /// Acceleration of the body-frame origin at t = 0 (CoM acceleration minus the rotating
    /// lever arm's).
    fn origin_accel(&self) -> Vector3<f64> {
        let r = self.rot(0.0) * self.com_local;
        let (w, al) = (self.omega(), self.alpha());
        self.a - (al.cross(&r) + w.cross(&w.cross(&r)))
    }
}

/// One body: mass, CoM, CoM acceleration, L̇ (world frame).
type Body = (f64, Vector3<f64>, Vector3<f64>, Vector3<f64>);

/// Closed-form ZMP of bodies (mass, CoM, CoM acceleration, L̇) at t = 0.
fn analytic_zmp(bodies: &[Body]) -> Vector2<f64> {
    let (mut nx, mut ny, mut d) = (0.0, 0.0, 0.0);
    for (m, c, a, l) in bodies {
        nx += m * c.x * (a.z + GRAVITY) - m * c.z * a.x - l.y;
        ny += m * c.y * (a.z + GRAVITY) - m * c.z * a.y + l.x;
        d += m * (a.z + GRAVITY);
    }
    Vector2::new(nx / d, ny / d)
}

/// Moment about `p` (on the ground) of the inertial forces minus gravity plus L̇:
/// `Σ (r − p) × m (r̈ − G) + L̇`. Its x and y components vanish at the ZMP.
fn moment_about(p: &Vector2<f64>, bodies: &[Body]) -> Vector3<f64> {
    let p3 = Vector3::new(p.x, p.y, 0.0);
    let g = Vector3::new(0.0, 0.0, -GRAVITY);
    bodies
        .iter()
        .map(|(m, c, a, l)| (c - p3).cross(&(*m * (a - g))) + l)
        .sum()
}

#[test]
fn rigid_body_zmp_sum_matches_closed_form_and_moment_balance() {
    let mo = Motion::example();
    let dt = 1e-3;
    let body = [(mo.mass, mo.com(0.0), mo.a, mo.ldot())];
    let p_an = analytic_zmp(&body);

    // The library's sum fed with the exact quantities.
    let mut exact = ZmpSum::default();
    exact.add(mo.mass, &mo.com(0.0), &mo.a, &mo.ldot());
    let p_exact = exact.zmp().expect("ZMP");
    assert!(
        (p_exact - p_an).norm() <= 1e-12,
        "ZmpSum {p_exact} vs closed form {p_an}"
    );

    // Moment balance, independent of the ZMP formula.
    for p in [&p_an, &p_exact] {
        let mom = moment_about(p, &body);
        assert!(
            mom.x.abs() <= 1e-9 && mom.y.abs() <= 1e-9,
            "moment about {p}: {mom}"
        );
    }
    // ... and it does not vanish about some other point (the check can fail).
    let off = moment_about(&(p_an + Vector2::new(0.01, -0.01)), &body);
    assert!(
        off.x.abs() > 1.0 && off.y.abs() > 1.0,
        "moment off the ZMP {off}"
    );

    // Finite differences from three samples.
    let ts = [-dt, 0.0, dt];
    let c = ts.map(|t| mo.com(t));
    let r = ts.map(|t| mo.rot(t));
    let a_fd = (c[2] - 2.0 * c[1] + c[0]) / (dt * dt);
    let l_fd = angular_momentum_rate([&r[0], &r[1], &r[2]], &mo.inertia, dt);
    assert!((a_fd - mo.a).norm() <= 1e-6, "a {a_fd} vs {}", mo.a);
    assert!(
        (l_fd - mo.ldot()).norm() <= 1e-8 * (1.0 + mo.ldot().norm()),
        "L̇ {l_fd} vs {}",
        mo.ldot()
    );
    let mut fd = ZmpSum::default();
    fd.add(mo.mass, &c[1], &a_fd, &l_fd);
    let p_fd = fd.zmp().expect("ZMP");
    assert!(
        (p_fd - p_an).norm() <= 1e-6,
        "finite-difference ZMP {p_fd} vs {p_an}"
    );
    let mom = moment_about(&p_fd, &[(mo.mass, c[1], a_fd, l_fd)]);
    assert!(
        mom.x.abs() <= 1e-9 && mom.y.abs() <= 1e-9,
        "moment about {p_fd}: {mom}"
    );
    // The rotation matters: ignoring L̇ moves the ZMP by more than a millimetre.
    let mut no_rot = ZmpSum::default();
    no_rot.add(mo.mass, &c[1], &a_fd, &Vector3::zeros());
    assert!((no_rot.zmp().expect("ZMP") - p_an).norm() > 1e-3);
}

/// A model of the rigid body as its root link plus two dummy 6-DOF legs of point masses at the
/// root frame's origin (the model requires legs and mass behind every revolute joint).
fn rigid_body_model(mo: &Motion, leg_link_mass: f64) -> Model<16> {
    let params = default_robot().expect("H6 loads").model.params;
    let mut m: Model<16> = Model::new(name("rigid").unwrap(), params);
    let link = |n: &str, j: &str, parent, joint, mass, com, inertia| Link {
        name: name(n).unwrap(),
        joint_name: name(j).unwrap(),
        parent,
        origin: Isometry3::identity(),
        joint,
        q_index: None,
        mass,
        com,
        inertia,
        nominal: 0.0,
    };
    let root = m
        .add_link(link(
            "body",
            "",
            None,
            JointKind::Fixed,
            mo.mass,
            mo.com_local,
            mo.inertia,
        ))
        .expect("root");
    let axes = gaitmix_core::model::ANALYTIC_AXES;
    for side in Side::BOTH {
        let mut links = [0; 6];
        let mut parent = root;
        for (k, axis) in axes.iter().enumerate() {
            let n = format!("{side:?}{k}");
            let joint = JointKind::Revolute {
                axis: *axis,
                lower: -3.0,
                upper: 3.0,
            };
            parent = m
                .add_link(link(
                    &n,
                    &n,
                    Some(parent),
                    joint,
                    leg_link_mass,
                    Vector3::zeros(),
                    Matrix3::zeros(),
                ))
                .expect("leg link");
            links[k] = parent;
        }
        m.set_leg(
            side,
            Leg {
                links,
                toe: None,
                sole: Isometry3::identity(),
                sensors: [Vector3::zeros(); MAX_SENSORS],
                n_sensors: 0,
                analytic: None,
            },
        );
    }
    m.set_torso(root).expect("torso");
    m.finish().expect("the hand-built model is valid");
    m
}

#[test]
fn rigid_body_whole_body_zmp_matches_closed_form() {
    let mo = Motion::example();
    let dt = 1e-3;
    let leg_mass = 0.1;
    let model = rigid_body_model(&mo, leg_mass);
    assert_eq!((model.n_links(), model.n_q()), (13, 12));
    let q = [0.0; 12];
    let samples = [-dt, 0.0, dt].map(|t| {
        let mut p = LinkPoses::<16>::default();
        forward_kinematics(&model, &mo.pose(t), &q, &mut p).expect("FK");
        p
    });
    let p = whole_body_zmp(&model, &samples[0], &samples[1], &samples[2], dt).expect("ZMP");
    let origin = mo.pose(0.0).translation.vector;
    let bodies = [
        (mo.mass, mo.com(0.0), mo.a, mo.ldot()),
        (12.0 * leg_mass, origin, mo.origin_accel(), Vector3::zeros()),
    ];
    let p_an = analytic_zmp(&bodies);
    assert!(
        (p - p_an).norm() <= 1e-6,
        "whole_body_zmp {p} vs closed form {p_an}"
    );
    let mom = moment_about(&p_an, &bodies);
    assert!(
        mom.x.abs() <= 1e-9 && mom.y.abs() <= 1e-9,
        "moment about {p_an}: {mom}"
    );
    // The moment about the library's ZMP, relative to the weight times the ZMP tolerance.
    let mom = moment_about(&p, &bodies);
    let weight = (mo.mass + 12.0 * leg_mass) * GRAVITY;
    assert!(
        mom.x.abs() <= weight * 1e-6 && mom.y.abs() <= weight * 1e-6,
        "moment {mom}"
    );
}

// ---------------------------------------------------------------------------------------------
// (c) mirror symmetry of a H6 motion

/// Reflection in the sagittal plane (y → −y) of a pose.
fn mirror(iso: &Isometry3<f64>) -> Isometry3<f64> {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Isometry3::from_parts(
        Translation3::new(t.x, -t.y, t.z),
        UnitQuaternion::new_unchecked(Quaternion::new(q.w, -q.i, q.j, -q.k)),
    )
}

/// Torso and sole targets (left, right) at time `t`: the torso sways forward and sideways and
/// turns a little, the left foot is lifted and swung forward, the right foot stands.
fn targets(m: &RobotModel, t: f64) -> (Isometry3<f64>, [Isometry3<f64>; 2]) {
    let w = 2.0 * std::f64::consts::PI / 1.3;
    let half = m.params.stance_width / 2.0;
    let torso = Isometry3::from_parts(
        Translation3::new(
            0.03 * (w * t).sin(),
            0.05 * (w * t + 0.4).sin(),
            m.params.torso_height + 0.01 * (2.0 * w * t).sin(),
        ),
        UnitQuaternion::from_euler_angles(
            0.03 * (w * t).sin(),
            0.05 * (w * t).cos(),
            0.1 * (w * t + 0.2).sin(),
        ),
    );
    let left = Isometry3::from_parts(
        Translation3::new(
            0.05 + 0.08 * (w * t).sin(),
            half + 0.01 * (w * t).cos(),
            0.03 * (1.0 - (w * t).cos()),
        ),
        UnitQuaternion::from_euler_angles(
            0.02 * (w * t).sin(),
            0.05 * (w * t).sin(),
            0.1 * (w * t).sin(),
        ),
    );
    let right = Isometry3::translation(0.0, -half, 0.0);
    (torso, [left, right])
}

fn motion_poses(m: &RobotModel, torso: &Isometry3<f64>, soles: &[Isometry3<f64>; 2]) -> Poses {
    let mut q = vec![0.0; m.n_q()];
    for side in Side::BOTH {
        let seed = [0.0, 0.0, -0.4, 0.8, -0.4, 0.0];
        let (leg_q, _) = leg_ik(m, side, torso, &soles[side.index()], &seed).expect("leg IK");
        for (k, &li) in m.leg(side).links.iter().enumerate() {
            q[m.link(li).q_index.expect("leg joints move")] = leg_q[k];
        }
    }
    fk(m, torso, &q)
}

#[test]
fn mirrored_motion_has_mirrored_zmp() {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let dt = m.params.sample_period;
    let mut max_y: f64 = 0.0;
    for k in 0..40 {
        let t0 = k as f64 * 0.033;
        let mut orig = Vec::new();
        let mut mirr = Vec::new();
        for j in -1..=1 {
            let (torso, [l, r]) = targets(m, t0 + j as f64 * dt);
            orig.push(motion_poses(m, &torso, &[l, r]));
            // Mirror every target and swap the legs.
            mirr.push(motion_poses(m, &mirror(&torso), &[mirror(&r), mirror(&l)]));
        }
        let p = whole_body_zmp(m, &orig[0], &orig[1], &orig[2], dt).expect("ZMP");
        let pm = whole_body_zmp(m, &mirr[0], &mirr[1], &mirr[2], dt).expect("mirrored ZMP");
        assert!(
            (p.x - pm.x).abs() <= 1e-9,
            "t {t0}: ZMP x {} vs mirrored {}",
            p.x,
            pm.x
        );
        assert!(
            (p.y + pm.y).abs() <= 1e-9,
            "t {t0}: ZMP y {} vs mirrored {}",
            p.y,
            pm.y
        );
        assert!(
            p.x.abs() < 0.5 && p.y.abs() < 0.5,
            "t {t0}: ZMP {p} is implausible"
        );
        max_y = max_y.max(p.y.abs());
    }
    // The motion is not trivially symmetric: its ZMP leaves the sagittal plane.
    assert!(max_y > 0.01, "largest |ZMP y| {max_y}");
}

// ---------------------------------------------------------------------------------------------
// (d) errors

#[test]
fn free_fall_has_no_vertical_load() {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let q = nominal_q(m).expect("nominal posture");
    let dt = m.params.sample_period;
    let torso = nominal_torso(m);
    // Every body accelerates at −g: the whole robot falls rigidly.
    let s = [-dt, 0.0, dt].map(|t| {
        let fall = Isometry3::translation(0.0, 0.0, -0.5 * GRAVITY * t * t);
        fk(m, &(fall * torso), &q)
    });
    match whole_body_zmp(m, &s[0], &s[1], &s[2], dt) {
        Err(ZmpError::NoVerticalLoad { load }) => {
            assert!(load.abs() <= 1e-6, "load {load} N in free fall")
        }
        other => panic!("expected NoVerticalLoad, got {other:?}"),
    }
    // Falling faster than g (pulled down) is no vertical load either.
    let s = [-dt, 0.0, dt].map(|t| {
        let fall = Isometry3::translation(0.0, 0.0, -0.5 * (GRAVITY + 1.0) * t * t);
        fk(m, &(fall * torso), &q)
    });
    match whole_body_zmp(m, &s[0], &s[1], &s[2], dt) {
        Err(ZmpError::NoVerticalLoad { load }) => {
            let mass = m.total_mass();
            assert!(
                (load + mass).abs() <= 1e-3 * mass,
                "load {load} N, expected −{mass}"
            )
        }
        other => panic!("expected NoVerticalLoad, got {other:?}"),
    }
    assert!(matches!(
        cart_table_zmp(
            &Vector3::new(0.0, 0.0, 0.8),
            &Vector3::new(0.1, 0.0, -GRAVITY)
        ),
        Err(ZmpError::NoVerticalLoad { .. })
    ));
}

#[test]
fn bad_period_is_bad_period() {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let q = nominal_q(m).expect("nominal posture");
    let p = fk(m, &nominal_torso(m), &q);
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert_eq!(
            whole_body_zmp(m, &p, &p, &p, dt),
            Err(ZmpError::BadPeriod),
            "dt {dt}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// (e) cart-table

#[test]
fn cart_table_zmp_of_a_point_mass() {
    let cases = [
        (Vector3::new(0.0, 0.0, 0.8), Vector3::new(0.0, 0.0, 0.0)),
        (Vector3::new(0.05, -0.02, 0.8), Vector3::new(1.0, -0.5, 0.0)),
        (Vector3::new(-0.1, 0.2, 0.6), Vector3::new(-2.0, 3.0, 1.5)),
        (Vector3::new(0.3, 0.1, 1.0), Vector3::new(0.4, 0.2, -4.0)),
    ];
    for (c, a) in cases {
        let p = cart_table_zmp(&c, &a).expect("ZMP");
        let want = Vector2::new(
            c.x - c.z * a.x / (a.z + GRAVITY),
            c.y - c.z * a.y / (a.z + GRAVITY),
        );
        assert!((p - want).norm() <= 1e-12, "c {c} a {a}: {p} vs {want}");
        // A point mass: the ZMP does not depend on the mass.
        let mut s = ZmpSum::default();
        s.add(37.5, &c, &a, &Vector3::zeros());
        assert!((s.zmp().expect("ZMP") - want).norm() <= 1e-12);
    }
    // The familiar number: 0.8 m high, 1 m/s² forward: 81.55 mm behind the CoM.
    let p = cart_table_zmp(&Vector3::new(0.0, 0.0, 0.8), &Vector3::new(1.0, 0.0, 0.0)).unwrap();
    assert!((p.x + 0.8 / GRAVITY).abs() < 1e-15 && p.y == 0.0, "{p}");
}

#[test]
fn static_com_check_uses_the_com_point() {
    // Guard for the helpers above: Model::com of the hand-built body is the body's CoM.
    let mo = Motion::example();
    let model = rigid_body_model(&mo, 1e-3);
    let mut p = LinkPoses::<16>::default();
    forward_kinematics(&model, &mo.pose(0.0), &[0.0; 12], &mut p).expect("FK");
    let c = model.com(&p.poses[..model.n_links()]);
    let total = mo.mass + 12.0 * 1e-3;
    let want = (mo.mass * mo.com(0.0) + 12.0e-3 * mo.pose(0.0).translation.vector) / total;
    assert!((c - Point3::from(want)).norm() < 1e-12, "{c} vs {want}");
}

/// Exact free fall over many poses and periods: the finite-difference vertical load is rounding
/// noise (±1e-9 N against a 540 N weight), so comparing it with 0 exactly returned meaningless
/// ZMPs in about 40 % of these cases; `ZmpSum::zmp` must say `NoVerticalLoad` for all of them.
#[test]
fn free_fall_has_no_vertical_load_for_any_pose() {
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let q = nominal_q(m).expect("nominal posture");
    let mut accepted = Vec::new();
    for k in 0..50 {
        let dt = m.params.sample_period * (1.0 + k as f64 * 0.01);
        let torso = Isometry3::translation(0.001 * k as f64, 0.0, 0.0) * nominal_torso(m);
        let s = [-dt, 0.0, dt].map(|t| {
            let fall = Isometry3::translation(0.0, 0.0, -0.5 * GRAVITY * t * t);
            fk(m, &(fall * torso), &q)
        });
        if let Ok(p) = whole_body_zmp(m, &s[0], &s[1], &s[2], dt) {
            accepted.push((k, p));
        }
    }
    assert!(
        accepted.is_empty(),
        "free fall gave a ZMP in {} of 50 cases: {accepted:?}",
        accepted.len()
    );
}

/// The sliding window (`ZmpTrack`) gives, sample after sample, exactly the ZMP that
/// `whole_body_zmp` gives of the same three samples: every joint and the torso moving (a
/// sinusoid of its own frequency each), 300 samples, and the rigid robot in free fall (no ZMP)
/// alike.
#[test]
fn the_sliding_window_is_bit_for_bit_the_three_sample_zmp() {
    use gaitmix_core::zmp::ZmpTrack;
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let q0 = nominal_q(m).expect("nominal posture");
    let dt = m.params.sample_period;
    for fall in [0.0, GRAVITY] {
        // Falling, the robot moves as one rigid body: no joint, no turn.
        let moving = if fall == 0.0 { 1.0 } else { 0.0 };
        let poses: Vec<Poses> = (0..300)
            .map(|k| {
                let t = k as f64 * dt;
                let q: Vec<f64> = q0
                    .iter()
                    .enumerate()
                    .map(|(j, v)| v + moving * 0.2 * (t * (1.0 + 0.37 * j as f64)).sin())
                    .collect();
                let torso = Isometry3::from_parts(
                    Translation3::new(0.1 * t, 0.02 * (3.0 * t).sin(), -0.5 * fall * t * t),
                    UnitQuaternion::from_euler_angles(
                        moving * 0.1 * (2.0 * t).sin(),
                        moving * 0.05 * t,
                        moving * 0.3 * t,
                    ),
                ) * nominal_torso(m);
                fk(m, &torso, &q)
            })
            .collect();
        let mut track = ZmpTrack::new(dt).expect("a period");
        let mut compared = 0;
        for (k, p) in poses.iter().enumerate() {
            let got = track.push(m, &p.poses[..]);
            if k < 2 {
                assert!(got.is_none(), "sample {k}");
                continue;
            }
            let want = whole_body_zmp(m, &poses[k - 2], &poses[k - 1], &poses[k], dt);
            assert_eq!(got, Some(want), "sample {}", k - 1);
            if want.is_ok() {
                compared += 1;
            }
        }
        assert_eq!(track.len(), 300);
        // Standing on the ground every ZMP exists; in free fall none does.
        assert_eq!(compared, if fall == 0.0 { 298 } else { 0 }, "fall {fall}");
    }
    assert_eq!(ZmpTrack::<8>::new(0.0).err(), Some(ZmpError::BadPeriod));
}

/// Forward kinematics of the links that carry mass (and those on the way to them) is the full
/// forward kinematics bit for bit on those links, for any joint vector; H6's 62 links hold 33
/// such (its 33 bodies with mass, every other link a massless frame at the end of a chain), and
/// the window's ZMP from the pruned poses is the ZMP from the full ones.
#[test]
fn the_links_that_carry_mass_are_computed_as_the_full_kinematics_computes_them() {
    use gaitmix_core::kinematics::{JointCache, forward_kinematics_of, mass_carriers};
    use gaitmix_core::zmp::ZmpTrack;
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let needed = mass_carriers(m);
    let massive = m.links().filter(|l| l.mass > 0.0).count();
    assert_eq!(needed.iter().filter(|&&n| n).count(), 33);
    assert_eq!(massive, 33);
    for (i, l) in m.links().enumerate() {
        // A marked link's parent is marked; every massive link is.
        assert!(
            !needed[i] || l.parent.is_none_or(|p| needed[p]),
            "{}",
            l.name
        );
        assert!(l.mass == 0.0 || needed[i], "{}", l.name);
    }
    let q0 = nominal_q(m).expect("nominal posture");
    let dt = m.params.sample_period;
    let (mut full_track, mut pruned_track) = (
        ZmpTrack::new(dt).expect("a period"),
        ZmpTrack::new(dt).expect("a period"),
    );
    let mut pruned = Box::new(LinkPoses::default());
    let mut joints = Box::new(JointCache::default());
    for k in 0..50 {
        let t = k as f64 * dt;
        // Every third joint held at its angle over a stretch (the cache's transforms reused),
        // the others moving.
        let q: Vec<f64> = q0
            .iter()
            .enumerate()
            .map(|(j, v)| {
                let tj = if j % 3 == 0 { (k / 10) as f64 * dt } else { t };
                v + 0.3 * (tj * (2.0 + 0.61 * j as f64)).sin()
            })
            .collect();
        let torso = Isometry3::from_parts(
            Translation3::new(0.2 * t, 0.01 * t, 0.0),
            UnitQuaternion::from_euler_angles(0.05 * t, -0.02 * t, 0.4 * t),
        ) * nominal_torso(m);
        let full = fk(m, &torso, &q);
        forward_kinematics_of(m, &torso, &q, &needed, &mut joints, &mut pruned).expect("FK");
        for i in (0..m.n_links()).filter(|&i| needed[i]) {
            assert_eq!(pruned.poses[i], full.poses[i], "sample {k}, link {i}");
        }
        assert_eq!(
            pruned_track.push(m, &pruned.poses[..]),
            full_track.push(m, &full.poses[..]),
            "sample {k}"
        );
    }
    // The same refusals as the full kinematics.
    let mut bad = q0.clone();
    bad[0] = f64::NAN;
    assert_eq!(
        forward_kinematics_of(
            m,
            &nominal_torso(m),
            &bad,
            &needed,
            &mut joints,
            &mut pruned
        )
        .err(),
        Some(gaitmix_core::kinematics::FkError::NotFinite)
    );
    assert!(matches!(
        forward_kinematics_of(
            m,
            &nominal_torso(m),
            &q0[..3],
            &needed,
            &mut joints,
            &mut pruned
        ),
        Err(gaitmix_core::kinematics::FkError::WrongLength { .. })
    ));
}

/// The links on the way to a body with mass are marked even without mass of their own (a
/// massless link between the root and a massive one), and massless links past the last massive
/// one are not.
#[test]
fn a_massless_link_on_the_way_to_a_massive_one_is_a_mass_carrier() {
    use gaitmix_core::kinematics::mass_carriers;
    let params = default_robot().expect("H6 loads").model.params;
    let mut m: Model<16> = Model::new(name("chain").unwrap(), params);
    let link = |n: &str, parent, mass| Link {
        name: name(n).unwrap(),
        joint_name: name(n).unwrap(),
        parent,
        origin: Isometry3::identity(),
        joint: JointKind::Fixed,
        q_index: None,
        mass,
        com: Vector3::zeros(),
        inertia: Matrix3::identity() * mass,
        nominal: 0.0,
    };
    // root (1 kg) -> a (0) -> b (0) -> c (2 kg) -> d (0); root -> e (0)
    let root = m.add_link(link("root", None, 1.0)).expect("root");
    let a = m.add_link(link("a", Some(root), 0.0)).expect("a");
    let b = m.add_link(link("b", Some(a), 0.0)).expect("b");
    let c = m.add_link(link("c", Some(b), 2.0)).expect("c");
    m.add_link(link("d", Some(c), 0.0)).expect("d");
    m.add_link(link("e", Some(root), 0.0)).expect("e");
    let need = mass_carriers(&m);
    assert_eq!(&need[..6], &[true, true, true, true, false, false]);
    assert!(need[6..].iter().all(|&n| !n));
}

/// The links outside the legs, at their nominal angles, lumped into the torso
/// (`lumped_outside_legs`) give the whole-body ZMP of all 33 bodies within 10 nm: the legs
/// moving, the torso turning at 1 rad/s and swaying in roll and pitch at 0.5 rad/s. The two
/// differ only in how the rotation of the upper body enters the sums: as its members' CoMs'
/// central differences, or as the composite body's `I ω̇ + ω × I ω` from the same
/// orientations; both are second-order in the 1 ms sample period. 10 nm is a hundredth of the
/// 1 µm the library's manifest prints its errors to, and 1e-5 of `verify`'s 1 mm cell bound.
/// The lumped model keeps the robot's mass; on H6 it sums 15 bodies (the torso with the upper
/// body, six links per leg and what hangs on each foot).
#[test]
fn the_upper_body_lumped_into_the_torso_gives_the_same_zmp() {
    use gaitmix_core::kinematics::lumped_outside_legs;
    use gaitmix_core::zmp::ZmpTrack;
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let lumped = lumped_outside_legs(m);
    assert_eq!(lumped.links().filter(|l| l.mass > 0.0).count(), 15);
    assert!((lumped.total_mass() - m.total_mass()).abs() < 1e-12 * m.total_mass());
    let q0 = nominal_q(m).expect("nominal posture");
    let dt = m.params.sample_period;
    let legs: Vec<usize> = Side::BOTH
        .iter()
        .flat_map(|&s| m.leg(s).links)
        .filter_map(|i| m.link(i).q_index)
        .collect();
    let (mut full, mut lumped_track) = (
        ZmpTrack::new(dt).expect("a period"),
        ZmpTrack::new(dt).expect("a period"),
    );
    let (mut worst, mut compared) = (0.0f64, 0);
    for k in 0..1500 {
        let t = k as f64 * dt;
        let q: Vec<f64> = q0
            .iter()
            .enumerate()
            .map(|(j, v)| {
                if legs.contains(&j) {
                    v + 0.2 * (t * (3.0 + 0.37 * j as f64)).sin()
                } else {
                    *v
                }
            })
            .collect();
        // Yaw at 1 rad/s, roll and pitch swaying at 0.5 rad/s peak.
        let torso = Isometry3::from_parts(
            Translation3::new(0.2 * t, 0.03 * (4.0 * t).sin(), 0.01 * (6.0 * t).sin()),
            UnitQuaternion::from_euler_angles(0.1 * (5.0 * t).sin(), 0.05 * (10.0 * t).sin(), t),
        ) * nominal_torso(m);
        let p = fk(m, &torso, &q);
        let a = full.push(m, &p.poses[..]);
        let b = lumped_track.push(&lumped, &p.poses[..]);
        if let (Some(Ok(a)), Some(Ok(b))) = (a, b) {
            worst = worst.max((a - b).norm());
            compared += 1;
        }
    }
    println!("lumped against every body: largest difference {worst:.3e} m");
    assert_eq!(compared, 1498);
    assert!(worst < 1e-8, "{worst:e} m");
}

/// The half-step rate's series for small turns is the quaternion log to double precision: over
/// turns of 1e-9 to 0.02 rad between samples about random axes, and either sign of the
/// quaternion, within 4e-15 (relative) of nalgebra's general log of the same quaternion; a
/// turn of 1 rad takes the general log itself.
#[test]
fn the_half_step_rate_is_the_rotation_log() {
    use gaitmix_core::rng::SplitMix64;
    use gaitmix_core::zmp::half_step_rate;
    let mut rng = SplitMix64::new(11);
    let dt = 1e-3;
    let mut worst = 0.0f64;
    for k in 0..20_000 {
        let axis = Unit::new_normalize(Vector3::new(rng.normal(), rng.normal(), rng.normal()));
        let angle = if k == 0 {
            1.0
        } else {
            10f64.powf(-9.0 + 7.3 * rng.unit())
        };
        let r0 = UnitQuaternion::from_euler_angles(rng.normal(), rng.normal(), rng.normal());
        let r1 = UnitQuaternion::from_axis_angle(&axis, angle) * r0;
        // The same rotation as the quaternion of the other sign.
        let r1_neg = UnitQuaternion::new_unchecked(-r1.into_inner());
        for r in [r1, r1_neg] {
            let want = (r * r0.inverse()).scaled_axis() / dt;
            let got = half_step_rate(&r0, &r, dt);
            let e = (got - want).norm() / want.norm();
            worst = worst.max(e);
            assert!(e <= 4e-15, "angle {angle:e}: {got} vs {want}");
        }
    }
    println!("half-step rate against the general log: largest relative difference {worst:.2e}");
}

// ---------------------------------------------------------------------------------------------
// The terms of Eq. (1) on plain numbers against the nalgebra expressions they were written from.

/// The expressions `zmp.rs` computed with nalgebra's types before its terms were written on
/// plain numbers; the pattern libraries were built with these, and every term must give their
/// bits.
mod nalgebra_terms {
    use gaitmix_core::GRAVITY;
    use gaitmix_core::model::RobotModel;
    use nalgebra::{Isometry3, Matrix3, Point3, UnitQuaternion, Vector2, Vector3};

    pub fn half_step_rate(
        r0: &UnitQuaternion<f64>,
        r1: &UnitQuaternion<f64>,
        dt: f64,
    ) -> Vector3<f64> {
        let q = r1 * r0.inverse();
        let (w, v) = if q.w < 0.0 {
            (-q.w, -q.imag())
        } else {
            (q.w, q.imag())
        };
        let x2 = v.norm_squared() / (w * w);
        if x2 < 1e-4 {
            let atan_over_x = 1.0 - x2 * (1.0 / 3.0 - x2 * (0.2 - x2 / 7.0));
            v * (2.0 * atan_over_x / (w * dt))
        } else {
            q.scaled_axis() / dt
        }
    }

    pub fn angular_momentum_rate_between(
        w0: &Vector3<f64>,
        w1: &Vector3<f64>,
        rot: &UnitQuaternion<f64>,
        inertia_local: &Matrix3<f64>,
        dt: f64,
    ) -> Vector3<f64> {
        let w = 0.5 * (w0 + w1);
        let wdot = (w1 - w0) / dt;
        let r: Matrix3<f64> = rot.to_rotation_matrix().into_inner();
        let (wb, ab) = (r.tr_mul(&w), r.tr_mul(&wdot));
        r * (inertia_local * ab + wb.cross(&(inertia_local * wb)))
    }

    /// The whole-body ZMP of three samples' poses (`zmp_of_poses` as it was), `None` for no ZMP.
    pub fn zmp(model: &RobotModel, poses: [&[Isometry3<f64>]; 3], dt: f64) -> Option<Vector2<f64>> {
        let (mut num_x, mut num_y, mut den, mut weight) = (0.0, 0.0, 0.0, 0.0);
        for (i, l) in model.links().enumerate() {
            if l.mass == 0.0 {
                continue;
            }
            let com = Point3::from(l.com);
            let c = [0, 1, 2].map(|k| (poses[k][i] * com).coords);
            let a = (c[2] - 2.0 * c[1] + c[0]) / (dt * dt);
            let r = [0, 1, 2].map(|k| poses[k][i].rotation);
            let w0 = half_step_rate(&r[0], &r[1], dt);
            let w1 = half_step_rate(&r[1], &r[2], dt);
            let ldot = angular_momentum_rate_between(&w0, &w1, &r[1], &l.inertia, dt);
            let fz = l.mass * (a.z + GRAVITY);
            num_x += fz * c[1].x - l.mass * c[1].z * a.x - ldot.y;
            num_y += fz * c[1].y - l.mass * c[1].z * a.y + ldot.x;
            den += fz;
            weight += l.mass * GRAVITY;
        }
        (den > gaitmix_core::zmp::MIN_LOAD_FRACTION * weight)
            .then(|| Vector2::new(num_x / den, num_y / den))
    }
}

/// The bits of a vector's components.
fn bits3(v: &Vector3<f64>) -> [u64; 3] {
    [v.x, v.y, v.z].map(f64::to_bits)
}

/// A random unit quaternion, and one a small (or, one time in eight, a large) turn from it.
fn turn_pair(
    rng: &mut gaitmix_core::rng::SplitMix64,
) -> (UnitQuaternion<f64>, UnitQuaternion<f64>) {
    let q = Quaternion::new(
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
    );
    let r0 = UnitQuaternion::from_quaternion(q);
    let size = if rng.below(8) == 0 { 2.0 } else { 0.01 };
    let turn = Vector3::new(
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
    );
    (r0, UnitQuaternion::from_scaled_axis(turn * size) * r0)
}

/// `half_step_rate` and `angular_momentum_rate_between` give the bits of the nalgebra
/// expressions they were written from, for random orientations, turns (the series and, for
/// large turns, the general log), rates with exact zeros in them, inertias with zero products
/// and periods.
#[test]
fn the_rates_are_the_nalgebra_expressions_bit_for_bit() {
    use gaitmix_core::zmp::{angular_momentum_rate_between, half_step_rate};
    let mut rng = gaitmix_core::rng::SplitMix64::new(7);
    let mut general = 0;
    for _ in 0..20_000 {
        let dt = [1e-3, 5e-3, rng.range(1e-4, 1e-2)][rng.below(3) as usize];
        let (r0, r1) = turn_pair(&mut rng);
        let got = half_step_rate(&r0, &r1, dt);
        assert_eq!(
            bits3(&got),
            bits3(&nalgebra_terms::half_step_rate(&r0, &r1, dt))
        );
        let q = r1 * r0.inverse();
        general += usize::from(q.imag().norm_squared() / (q.w * q.w) >= 1e-4);
        let mut v = || {
            let mut v = Vector3::new(
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
                rng.range(-3.0, 3.0),
            );
            if rng.below(4) == 0 {
                v[rng.below(3) as usize] = if rng.below(2) == 0 { 0.0 } else { -0.0 };
            }
            v
        };
        let (w0, w1) = (v(), v());
        let d = Vector3::new(
            rng.range(0.01, 1.0),
            rng.range(0.01, 1.0),
            rng.range(0.01, 1.0),
        );
        let mut inertia = Matrix3::from_diagonal(&d);
        if rng.below(2) == 0 {
            let (a, b, c) = (
                rng.range(-1e-3, 1e-3),
                rng.range(-1e-3, 1e-3),
                rng.range(-1e-3, 1e-3),
            );
            inertia[(0, 1)] = a;
            inertia[(1, 0)] = a;
            inertia[(0, 2)] = b;
            inertia[(2, 0)] = b;
            inertia[(1, 2)] = c;
            inertia[(2, 1)] = c;
        }
        let got = angular_momentum_rate_between(&w0, &w1, &r1, &inertia, dt);
        let want = nalgebra_terms::angular_momentum_rate_between(&w0, &w1, &r1, &inertia, dt);
        assert_eq!(bits3(&got), bits3(&want));
    }
    // Both branches of the half-step rate were taken.
    assert!(general > 1000, "{general} general logs");
}

/// The whole-body ZMP (`whole_body_zmp`, and the window `ZmpTrack` sample after sample) gives
/// the bits of the nalgebra expressions of Eq. (1), on H6 walking with its torso turning and
/// swaying, one joint after another turning fast enough for the general log of the half-step
/// rate.
#[test]
fn the_whole_body_zmp_is_the_nalgebra_expressions_bit_for_bit() {
    use gaitmix_core::zmp::ZmpTrack;
    let robot = default_robot().expect("H6 loads");
    let m = &robot.model;
    let q0 = nominal_q(m).expect("nominal posture");
    let dt = m.params.sample_period;
    let poses: Vec<Poses> = (0..400)
        .map(|k| {
            let t = k as f64 * dt;
            let q: Vec<f64> = q0
                .iter()
                .enumerate()
                .map(|(j, v)| {
                    // Joint j spins at 40 rad/s for a tenth of the motion, so that its link
                    // turns by 0.04 rad a sample (the series holds below 0.02).
                    let fast = if k / 40 == j % 10 { 40.0 * t } else { 0.0 };
                    v + 0.2 * (t * (1.0 + 0.37 * j as f64)).sin() + fast
                })
                .collect();
            let torso = Isometry3::from_parts(
                Translation3::new(0.1 * t, 0.02 * (3.0 * t).sin(), 0.01 * (5.0 * t).sin()),
                UnitQuaternion::from_euler_angles(0.1 * (2.0 * t).sin(), 0.05 * t, 0.3 * t),
            ) * nominal_torso(m);
            fk(m, &torso, &q)
        })
        .collect();
    let mut track = ZmpTrack::new(dt).expect("a period");
    let (mut compared, mut general) = (0, 0);
    for k in 0..poses.len() {
        let got = track.push(m, &poses[k].poses[..]);
        if k < 2 {
            continue;
        }
        let three = [&poses[k - 2], &poses[k - 1], &poses[k]].map(|p| &p.poses[..]);
        let want = nalgebra_terms::zmp(m, three, dt).map(|p| [p.x, p.y].map(f64::to_bits));
        let of = |p: Result<Vector2<f64>, ZmpError>| p.ok().map(|p| [p.x, p.y].map(f64::to_bits));
        let whole = whole_body_zmp(m, &poses[k - 2], &poses[k - 1], &poses[k], dt);
        assert_eq!(of(whole), want, "sample {}", k - 1);
        assert_eq!(got.map(of), Some(want), "sample {}", k - 1);
        compared += usize::from(want.is_some());
        // Links turning too fast for the series of the half-step rate (the general log).
        general += m
            .links()
            .enumerate()
            .filter(|(i, l)| {
                let q = poses[k].poses[*i].rotation * poses[k - 1].poses[*i].rotation.inverse();
                l.mass > 0.0 && q.imag().norm_squared() / (q.w * q.w) >= 1e-4
            })
            .count();
    }
    // A spinning joint lifts the robot off the ground at times (no ZMP there, in both).
    assert!(
        compared > 200 && general > 100,
        "{compared} ZMPs, {general} fast turns"
    );
}

/// A revolute joint's transform is, to the bit, its origin times the joint's rotation as an
/// isometry (`origin * (0, R(axis, q))`), for H6's and random origins (a −0 in a translation
/// too) and angles.
#[test]
fn a_joint_transform_is_the_product_of_isometries_bit_for_bit() {
    use gaitmix_core::kinematics::joint_transform;
    let robot = default_robot().expect("H6 loads");
    let mut rng = gaitmix_core::rng::SplitMix64::new(11);
    let iso_bits = |i: &Isometry3<f64>| {
        let (t, r) = (i.translation.vector, i.rotation.coords);
        [t.x, t.y, t.z, r.x, r.y, r.z, r.w].map(f64::to_bits)
    };
    let mut checked = 0;
    for l in robot.model.links() {
        let JointKind::Revolute { axis, .. } = l.joint else {
            continue;
        };
        for _ in 0..200 {
            let mut origin = l.origin;
            if rng.below(2) == 0 {
                let (r0, _) = turn_pair(&mut rng);
                origin = Isometry3::from_parts(
                    Translation3::new(rng.range(-0.3, 0.3), -0.0, rng.range(-0.3, 0.3)),
                    r0,
                );
            }
            let q = rng.range(-3.0, 3.0);
            let r = UnitQuaternion::from_axis_angle(&Unit::new_unchecked(axis), q);
            let want = origin * Isometry3::from_parts(Translation3::identity(), r);
            assert_eq!(
                iso_bits(&joint_transform(&origin, &l.joint, q)),
                iso_bits(&want)
            );
            checked += 1;
        }
    }
    assert!(checked >= 32 * 200, "{checked}");
}
