//! The robot as a rapier3d multibody on a ground plane: 1 ms fixed step, gravity (0, 0, −9.81),
//! one rigid body per link with mass (fixed children merged into their parent), box colliders
//! from the URDF, revolute multibody joints driven by the motor servo (PD position control within
//! the torque and velocity limits of the URDF), contacts only between the robot and the ground.
//!
//! The simulation runs in rapier's f32; everything it reports is converted to f64. The motor
//! servo lives in [`crate::servo`], the sensors in [`crate::sensors`].

use gaitmix_core::kinematics::joint_transform;
use gaitmix_core::load::{LoadedRobot, LowestRect, Shape};
use gaitmix_core::model::{JointKind, RobotModel, Side};
use gaitmix_core::rng::SplitMix64;
use gaitmix_core::servo::ServoGains;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use crate::convert::{iso, pose, v3};
use crate::sensors::{SensorNoise, SensorSet, Sensors};
use crate::servo::{JointLimits, Servo, ServoJoint};

/// Simulation settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    /// Time step, s (1 ms).
    pub dt: f64,
    /// Sole-ground friction coefficient.
    pub friction: f64,
    /// Servo gains and torque scale (robot.toml `[servo]`).
    pub gains: ServoGains,
    /// Solver iterations per step.
    pub solver_iterations: usize,
    /// Natural frequency of the sole-ground contact constraint, Hz.
    pub contact_hz: f64,
    /// Velocity-solver (PGS) iterations inside each solver iteration.
    pub pgs_iterations: usize,
    /// Optional sensor noise: Gaussian on every sole sensor force, seeded (deterministic).
    pub noise: Option<SensorNoise>,
    /// Weld the joints outside the six-DOF legs (toes, arms, head) at their initial angles, as an
    /// ideally stiff servo would hold them, instead of servoing each on its own joint. Walking
    /// never moves them (the patterns keep the soles flat); welding halves the cost of a step.
    pub weld_upper_body: bool,
    /// The controller reads the sensors this many ticks old (0: those of the last step), as a
    /// real robot's bus and filters delay them ([`crate::plant::Plant::readings`]).
    pub sensor_delay: usize,
    /// Optional model error: the simulated links' masses and centres of mass off the URDF's,
    /// which the controller keeps.
    pub model_error: Option<ModelError>,
}

/// Seeded errors of the simulated robot's mass properties against its URDF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelError {
    /// Seed of the draws.
    pub seed: u64,
    /// Each link's mass and inertia scaled by a factor drawn uniformly in `[1 - mass, 1 + mass]`.
    pub mass: f64,
    /// Each link's centre of mass shifted by a vector drawn uniformly in the ball of this
    /// radius, m (in the link's frame).
    pub com: f64,
}

impl ModelError {
    /// Each link's (mass factor, centre-of-mass shift), model link order: two generators of the
    /// seed, one per error, so that one error's draws do not depend on the other's size.
    pub fn draws(&self, n_links: usize) -> Vec<(f64, Vector3<f64>)> {
        let mut mass = SplitMix64::new(self.seed ^ 0x6d61_7373);
        let mut com = SplitMix64::new(self.seed ^ 0x636f_6d00);
        (0..n_links)
            .map(|_| {
                let f = 1.0 + self.mass * mass.range(-1.0, 1.0);
                // Uniform in the ball: a direction by rejection in the cube, a radius r u^(1/3).
                let dir = loop {
                    let v = Vector3::new(
                        com.range(-1.0, 1.0),
                        com.range(-1.0, 1.0),
                        com.range(-1.0, 1.0),
                    );
                    let n = v.norm();
                    if n > 1e-6 && n <= 1.0 {
                        break v / n;
                    }
                };
                (f, dir * self.com * com.unit().cbrt())
            })
            .collect()
    }
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            dt: 1e-3,
            friction: 1.0,
            gains: ServoGains::default(),
            solver_iterations: 1,
            contact_hz: 200.0,
            pgs_iterations: 16,
            noise: None,
            weld_upper_body: true,
            sensor_delay: 0,
            model_error: None,
        }
    }
}

impl SimConfig {
    /// The defaults with the robot's own `[servo]` section, if its robot.toml has one.
    pub fn for_robot(robot: &LoadedRobot) -> Self {
        SimConfig {
            gains: robot.servo.unwrap_or_default(),
            ..SimConfig::default()
        }
    }
}

/// Why the simulation cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A link's mesh has no convex hull (all its vertices on a plane or a line).
    #[error("link `{0}`: its mesh has no convex hull (flat or degenerate)")]
    Geometry(String),
    /// A foot has no geometry that can touch the ground.
    #[error("foot link `{0}` has no collision or visual geometry to stand on")]
    FootWithoutGeometry(String),
    /// A joint could not be added to the multibody.
    #[error("joint `{0}` cannot be added to the multibody")]
    Joint(String),
    /// The initial joint vector has the wrong length.
    #[error("initial joint vector has {got} entries, the model {expected}")]
    JointVector {
        /// Model.
        expected: usize,
        /// Given.
        got: usize,
    },
}

/// A mesh foot's contact shape: the box, 10 mm high and level in the foot link's frame, over
/// the rectangle of the mesh's lowest points (those within [`gaitmix_core::load::SOLE_TOLERANCE`]
/// of its lowest, with the mesh placed in the link by `origin`): the sole that `gaitmix robot
/// init` proposes and the walk plans on. Its centre and half extents in the link frame, m.
///
/// Why not the mesh's convex hull: rapier's contact points of a tessellated hull against the
/// floor place the centre of pressure poorly (JVRC-1's straight walk: mean |CoP - reference ZMP|
/// 64 mm on the hull, 10 mm on this box), and the walk is flat-footed. A sole whose flat part is
/// not a rectangle (a chamfered toe) is covered by its bounding rectangle.
fn sole_box(points: &[Point3<f64>], origin: &Isometry3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let placed: Vec<Point3<f64>> = points.iter().map(|p| origin * p).collect();
    let h = 0.005;
    // A mesh has at least one vertex (the loader refuses an empty one).
    let r = LowestRect::of(&placed).unwrap_or(LowestRect {
        bottom: 0.0,
        lo: [0.0; 2],
        hi: [0.0; 2],
        points: 0,
    });
    (
        Vector3::new(
            (r.lo[0] + r.hi[0]) / 2.0,
            (r.lo[1] + r.hi[1]) / 2.0,
            r.bottom + h,
        ),
        Vector3::new((r.hi[0] - r.lo[0]) / 2.0, (r.hi[1] - r.lo[1]) / 2.0, h),
    )
}

/// The simulated robot.
pub struct Sim {
    pub(crate) world: PhysicsWorld,
    /// Rigid body of each model link's body, and the link's pose in that body's frame.
    pub(crate) link_body: Vec<(RigidBodyHandle, Isometry3<f64>)>,
    /// The motor servo of every simulated joint.
    pub(crate) servo: Servo,
    /// The sole sensors and the IMU.
    pub(crate) sensors: SensorSet,
    pub(crate) torso: RigidBodyHandle,
    /// The torso link's frame in its body's.
    torso_rel: Isometry3<f64>,
    n_q: usize,
    dt: f64,
}

impl Sim {
    /// The robot standing with its torso at `base` and joint angles `q0`.
    pub fn new(
        robot: &LoadedRobot,
        cfg: &SimConfig,
        base: &Isometry3<f64>,
        q0: &[f64],
    ) -> Result<Sim, SimError> {
        let m: &RobotModel = &robot.model;
        if q0.len() != m.n_q() {
            return Err(SimError::JointVector {
                expected: m.n_q(),
                got: q0.len(),
            });
        }
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -gaitmix_core::GRAVITY as f32);
        world.integration_parameters.dt = cfg.dt as f32;
        world.integration_parameters.num_solver_iterations = cfg.solver_iterations;
        world.integration_parameters.num_internal_pgs_iterations = cfg.pgs_iterations;
        // Stiff sole contacts: rapier's defaults are tuned for piles of objects (soft, creeping);
        // a sole on a floor must not slide or sink.
        let f = cfg.contact_hz as f32;
        world.integration_parameters.contact_softness = SpringCoefficients::new(f, 1.0);
        world.integration_parameters.static_contact_softness = SpringCoefficients::new(f, 1.0);
        // Poses of every link at q0.
        let mut poses = vec![Isometry3::identity(); m.n_links()];
        for (i, l) in m.links().enumerate() {
            let a = l.q_index.map_or(0.0, |k| q0[k]);
            poses[i] = match l.parent {
                None => *base,
                Some(p) => poses[p] * joint_transform(&l.origin, &l.joint, a),
            };
        }
        // Which body carries each link: movable-joint children and the root get their own body;
        // fixed children ride on their parent's.
        let in_legs = |i: usize| Side::BOTH.iter().any(|s| m.leg(*s).links.contains(&i));
        let mut owner = vec![0usize; m.n_links()];
        for (i, l) in m.links().enumerate() {
            owner[i] = match l.parent {
                Some(p) if !l.joint.is_movable() => owner[p],
                Some(p) if cfg.weld_upper_body && !in_legs(i) => owner[p],
                _ => i,
            };
        }
        let errors = cfg.model_error.map(|e| e.draws(m.n_links()));
        let mut bodies: Vec<Option<RigidBodyHandle>> = vec![None; m.n_links()];
        let mut link_body = Vec::with_capacity(m.n_links());
        for (i, _) in m.links().enumerate() {
            if owner[i] != i {
                continue;
            }
            // Mass properties of this body: its link and every fixed child riding on it.
            let mut mp = MassProperties::default();
            for (j, lj) in m.links().enumerate() {
                if owner[j] == i && lj.mass > 0.0 {
                    let (f, shift) = errors.as_ref().map_or((1.0, Vector3::zeros()), |e| e[j]);
                    let rel = poses[i].inverse() * poses[j];
                    let com = rel * Point3::from(lj.com + shift);
                    let r = rel.rotation.to_rotation_matrix().into_inner();
                    let inertia = r * (lj.inertia * f) * r.transpose();
                    let mat = Matrix::from_cols(
                        Vector::new(
                            inertia[(0, 0)] as f32,
                            inertia[(1, 0)] as f32,
                            inertia[(2, 0)] as f32,
                        ),
                        Vector::new(
                            inertia[(0, 1)] as f32,
                            inertia[(1, 1)] as f32,
                            inertia[(2, 1)] as f32,
                        ),
                        Vector::new(
                            inertia[(0, 2)] as f32,
                            inertia[(1, 2)] as f32,
                            inertia[(2, 2)] as f32,
                        ),
                    );
                    mp += MassProperties::with_inertia_matrix(
                        v3(&com.coords),
                        (lj.mass * f) as f32,
                        mat,
                    );
                }
            }
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose(&poses[i]))
                .additional_mass_properties(mp)
                .can_sleep(false)
                .build();
            bodies[i] = Some(world.bodies.insert(rb));
        }
        for (i, _) in m.links().enumerate() {
            let o = owner[i];
            let h = bodies[o].unwrap_or_else(RigidBodyHandle::invalid);
            link_body.push((h, poses[o].inverse() * poses[i]));
        }
        // Colliders: robot in group 1, ground in group 2; the robot touches only the ground.
        let robot_groups =
            InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);
        let ground_groups =
            InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
        let mut feet: [Vec<ColliderHandle>; 2] = [Vec::new(), Vec::new()];
        let foot_link = [m.leg(Side::Left).foot(), m.leg(Side::Right).foot()];
        let toes = [m.leg(Side::Left).toe, m.leg(Side::Right).toe];
        for g in &robot.geometry {
            let (h, rel) = &link_body[g.link];
            // rapier's cylinder stands along its y axis, URDF's along z: turn it by +90° about x.
            let mut place = rel * g.origin;
            let shape = match &g.shape {
                Shape::Box([x, y, z]) => {
                    ColliderBuilder::cuboid(*x as f32 / 2.0, *y as f32 / 2.0, *z as f32 / 2.0)
                }
                Shape::Cylinder { radius, length } => {
                    place *= UnitQuaternion::from_axis_angle(
                        &Vector3::x_axis(),
                        core::f64::consts::FRAC_PI_2,
                    );
                    ColliderBuilder::cylinder(*length as f32 / 2.0, *radius as f32)
                }
                Shape::Capsule { radius, length } => {
                    ColliderBuilder::capsule_z(*length as f32 / 2.0, *radius as f32)
                }
                Shape::Sphere(r) => ColliderBuilder::ball(*r as f32),
                // A mesh collides as its convex hull: exact for a convex foot sole, and the
                // robot touches nothing but the ground.
                Shape::Mesh(points)
                    if (0..2).any(|s| g.link == foot_link[s] || Some(g.link) == toes[s]) =>
                {
                    let (centre, half) = sole_box(points, &g.origin);
                    place = rel * Isometry3::translation(centre.x, centre.y, centre.z);
                    ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32)
                }
                // Elsewhere a mesh collides as its convex hull (the robot touches nothing but
                // the ground, and a link other than a foot only when the robot falls).
                Shape::Mesh(points) => {
                    let p: Vec<Vector> = points
                        .iter()
                        .map(|p| Vector::new(p.x as f32, p.y as f32, p.z as f32))
                        .collect();
                    ColliderBuilder::convex_hull(&p)
                        .ok_or_else(|| SimError::Geometry(m.link(g.link).name.to_string()))?
                }
            };
            let c = shape
                .position(pose(&place))
                .density(0.0)
                .friction(cfg.friction as f32)
                .collision_groups(robot_groups)
                .build();
            let ch = world.colliders.insert_with_parent(c, *h, &mut world.bodies);
            for side in 0..2 {
                if g.link == foot_link[side] || Some(g.link) == toes[side] {
                    feet[side].push(ch);
                }
            }
        }
        for side in 0..2 {
            if feet[side].is_empty() {
                return Err(SimError::FootWithoutGeometry(
                    m.link(foot_link[side]).name.to_string(),
                ));
            }
        }
        let ground = world.colliders.insert(
            ColliderBuilder::cuboid(50.0, 50.0, 0.5)
                .translation(Vector::new(0.0, 0.0, -0.5))
                .friction(cfg.friction as f32)
                .collision_groups(ground_groups)
                .build(),
        );
        // Revolute joints, parents first, motors on the joint's own axis (local x of the frames).
        let mut servo = Servo::new(q0, cfg.dt);
        for (i, l) in m.links().enumerate() {
            let (Some(p), JointKind::Revolute { axis, lower, upper }) = (l.parent, l.joint) else {
                continue;
            };
            let Some(k) = l.q_index else { continue };
            if owner[i] != i {
                continue; // welded to its parent's body
            }
            let (pb, prel) = &link_body[p];
            let (cb, crel) = &link_body[i];
            let basis =
                UnitQuaternion::rotation_between(&Vector3::x(), &axis).unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), core::f64::consts::PI)
                });
            let f1 = prel * l.origin * Isometry3::from_parts(Translation3::identity(), basis);
            let f2 = crel * Isometry3::from_parts(Translation3::identity(), basis);
            let leg = Side::BOTH.iter().any(|s| m.leg(*s).links.contains(&i));
            let (kp, kd) = if leg {
                (cfg.gains.kp_leg, cfg.gains.kd_leg)
            } else {
                (cfg.gains.kp_other, cfg.gains.kd_other)
            };
            let effort = robot.effort.get(k).copied().unwrap_or(100.0) * cfg.gains.torque_scale;
            let limits = JointLimits {
                torque: effort,
                velocity: robot.velocity.get(k).copied().unwrap_or(f64::INFINITY),
            };
            let mut joint = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(pose(&f1))
                .local_frame2(pose(&f2))
                .motor_model(JointAxis::AngX, MotorModel::ForceBased)
                .motor_position(JointAxis::AngX, q0[k] as f32, kp as f32, kd as f32)
                .motor_max_force(JointAxis::AngX, effort as f32)
                .build();
            if lower.is_finite() && upper.is_finite() {
                joint.set_limits(JointAxis::AngX, [lower as f32, upper as f32]);
            }
            // Legs (and toes) form the multibody with the torso: exact reduced coordinates where
            // the walk happens. Arms and head hang on impulse joints: still servoed, far cheaper
            // (the multibody's cost grows with the square of its degrees of freedom).
            let in_leg = leg || Side::BOTH.iter().any(|s| m.leg(*s).toe == Some(i));
            if in_leg {
                let h = world
                    .multibody_joints
                    .insert(*pb, *cb, joint, true)
                    .ok_or_else(|| SimError::Joint(l.joint_name.to_string()))?;
                servo.add(ServoJoint::Multibody(h), kp, kd, k, limits);
            } else {
                let h = world.impulse_joints.insert(*pb, *cb, joint, true);
                servo.add(ServoJoint::Impulse(h), kp, kd, k, limits);
            }
        }
        servo.move_to_start(&mut world, q0);
        let sensors = SensorSet::new(m, feet, ground, cfg.noise);
        let (torso, torso_rel) = link_body[m.torso()];
        let mut sim = Sim {
            world,
            link_body,
            servo,
            sensors,
            torso,
            torso_rel,
            n_q: m.n_q(),
            dt: cfg.dt,
        };
        sim.set_targets(q0);
        Ok(sim)
    }

    /// Sets the servo's target joint angles (joint-vector order); see [`Servo::set_targets`].
    pub fn set_targets(&mut self, q: &[f64]) {
        self.servo.set_targets(q);
    }

    /// Sets the servo's target joint angles and their rates (rad/s), joint-vector order; see
    /// [`Servo::command`].
    pub fn command(&mut self, q: &[f64], rates: &[f64]) {
        self.servo.command(q, Some(rates));
    }

    /// The servo targets last set.
    pub fn targets(&self) -> &[f64] {
        self.servo.targets()
    }

    /// Applies a force at the torso's centre of mass for the next step, N (world frame).
    pub fn push_torso(&mut self, force: &Vector3<f64>) {
        if let Some(rb) = self.world.bodies.get_mut(self.torso) {
            rb.add_force(v3(force), true);
        }
    }

    /// [`push_torso`](Self::push_torso) at the point `at` (m, in the torso link's frame): the
    /// force at the torso body's centre of mass and its moment about it.
    ///
    /// rapier 0.36.1 takes a user torque on the multibody's root link (the torso) as 1/dt times
    /// too strong: measured standing, 0.01 N·m moved the centre of pressure 19 mm (statics:
    /// 0.02 mm) while a force of 100 N adds its 100 N to the soles. The moment is given scaled
    /// by dt so that it acts as it should; `a_push_at_a_point_is_a_force_and_its_moment`
    /// (crates/sim/tests/it/sim.rs) checks the statics and fails if rapier changes.
    pub fn push_torso_at(&mut self, force: &Vector3<f64>, at: &Vector3<f64>) {
        let dt = self.dt;
        if let Some(rb) = self.world.bodies.get_mut(self.torso) {
            let point = iso(rb.position()) * self.torso_rel * Point3::from(*at);
            let c = rb.center_of_mass();
            let com = Vector3::new(f64::from(c.x), f64::from(c.y), f64::from(c.z));
            rb.add_force(v3(force), true);
            rb.add_torque(v3(&((point.coords - com).cross(force) * dt)), true);
        }
    }

    /// The motor servo: its torques, rates and ticks at the actuator limits.
    pub fn servo(&self) -> &Servo {
        &self.servo
    }

    /// One step of the simulation (the servo acts inside it).
    pub fn step(&mut self) {
        self.servo.before_step(&mut self.world);
        self.world.step();
        self.servo.after_step(&self.world);
        if let Some(rb) = self.world.bodies.get_mut(self.torso) {
            rb.reset_forces(false);
        }
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// World pose of every model link.
    pub fn link_poses(&self) -> Vec<Isometry3<f64>> {
        self.link_body
            .iter()
            .map(|(h, rel)| {
                self.world
                    .bodies
                    .get(*h)
                    .map_or(Isometry3::identity(), |rb| iso(rb.position()) * rel)
            })
            .collect()
    }

    /// Reads the sensors: sole forces at the sensor points, the centre of pressure, the torso
    /// IMU, the joints.
    pub fn sensors(&mut self, robot: &LoadedRobot) -> Sensors {
        let poses = self.link_poses();
        let q = self.joint_angles(robot);
        self.sensors
            .read(&self.world, self.torso, robot, &poses, self.dt, q)
    }

    /// Joint angles from the bodies' relative orientations (joint-vector order).
    pub fn joint_angles(&self, robot: &LoadedRobot) -> Vec<f64> {
        let m = &robot.model;
        let poses = self.link_poses();
        let mut q = vec![0.0; self.n_q];
        for (i, l) in m.links().enumerate() {
            let (Some(p), Some(k), JointKind::Revolute { axis, .. }) =
                (l.parent, l.q_index, l.joint)
            else {
                continue;
            };
            let rel = (poses[p] * l.origin).rotation.inverse() * poses[i].rotation;
            let v = rel.quaternion().vector();
            let w = rel.quaternion().scalar();
            q[k] = 2.0 * v.dot(&axis).atan2(w);
            q[k] = gaitmix_core::math::wrap_angle(q[k]);
        }
        q
    }
}
