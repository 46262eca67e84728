//! The sensors of the simulated robot, read after each physics step: the load cells under each
//! sole plate (robot.toml `sensor_frames`), the torso's orientation and rate (an IMU), the joint
//! angles; and, as ground truth for reports, each foot's exact contact wrench and the world
//! centre of pressure.
//!
//! Each contact force between a sole and the ground is split among the foot's load cells as a
//! rigid plate on equal springs splits it ([`gaitmix_core::sole::load_cell_forces`]: the cells'
//! centre of pressure is the contact's own); the optional seeded noise ([`SensorNoise`]) is added
//! to every cell. The controller sees the cells ([`Sensors::cells`]), never the truth.

use gaitmix_core::load::LoadedRobot;
use gaitmix_core::model::{MAX_SENSORS, RobotModel, Side};
use gaitmix_core::rng::SplitMix64;
use gaitmix_core::sole::{FootSensing, load_cell_forces};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use crate::convert::iso;

/// Seeded noise on the sole sensors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorNoise {
    /// Seed of the generator.
    pub seed: u64,
    /// Standard deviation of the noise on each sensor force, N.
    pub force_std: f64,
}

/// The force under one sole, read at its sensor points.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SoleReading {
    /// Normal force at each sensor point (load cell), N, noise included.
    pub forces: Vec<f64>,
    /// World position of each sensor point, m.
    pub points: Vec<[f64; 3]>,
    /// Total normal force of the contacts, N (no noise).
    pub total: f64,
}

/// What the sensors read after a step.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Sensors {
    /// Left and right soles.
    pub soles: [SoleReading; 2],
    /// What the controller reads: each foot's load cells (noise included), or, for a foot with
    /// fewer than three sensor frames, a 6-axis force/torque sensor at its sole frame.
    pub cells: [FootSensing; 2],
    /// Ground truth: each foot's exact contact wrench at its sole frame, in the sole frame.
    pub truth: [FootSensing; 2],
    /// Ground truth: the centre of pressure of all sole contacts, world x, y (m); `None`
    /// without ground contact.
    pub cop_world: Option<[f64; 2]>,
    /// Torso orientation (like an IMU).
    pub torso_rotation: UnitQuaternion<f64>,
    /// Torso angular velocity, world frame, rad/s.
    pub torso_rate: Vector3<f64>,
    /// Joint angles, rad (joint-vector order).
    pub q: Vec<f64>,
}

/// The sensor hardware of the simulated robot: which colliders are soles, where the sensor
/// points sit on each foot, and the noise generator.
pub struct SensorSet {
    feet: [Vec<ColliderHandle>; 2],
    ground: ColliderHandle,
    foot_link: [usize; 2],
    points_local: [Vec<Vector3<f64>>; 2],
    noise: Option<(SensorNoise, SplitMix64)>,
}

impl SensorSet {
    /// The sensors of `model` with the sole colliders `feet` (left, right) on `ground`.
    pub fn new(
        model: &RobotModel,
        feet: [Vec<ColliderHandle>; 2],
        ground: ColliderHandle,
        noise: Option<SensorNoise>,
    ) -> Self {
        let points_local = [Side::Left, Side::Right].map(|s| {
            let leg = model.leg(s);
            leg.sensors[..leg.n_sensors].to_vec()
        });
        SensorSet {
            feet,
            ground,
            foot_link: [model.leg(Side::Left).foot(), model.leg(Side::Right).foot()],
            points_local,
            noise: noise.map(|n| (n, SplitMix64::new(n.seed))),
        }
    }
}

impl SensorSet {
    /// Reads the sensors of `robot` after a physics step of `dt` s in `world`: sole forces at
    /// the sensor points, the centre of pressure, the IMU of the `torso` body, the joint angles
    /// `q` (read from the bodies by the caller); `poses` the links' world poses.
    pub(crate) fn read(
        &mut self,
        world: &PhysicsWorld,
        torso: RigidBodyHandle,
        robot: &LoadedRobot,
        poses: &[Isometry3<f64>],
        dt: f64,
        q: Vec<f64>,
    ) -> Sensors {
        let set = self;
        let mut soles: [SoleReading; 2] = Default::default();
        let mut cells = [FootSensing::None; 2];
        let mut truth = [FootSensing::None; 2];
        // The centre of pressure from the contact points themselves (exact).
        let (mut cx, mut cy, mut ct) = (0.0, 0.0, 0.0);
        for side in Side::BOTH {
            let k = side.index();
            let leg = robot.model.leg(side);
            let foot = poses[set.foot_link[k]];
            let sole = foot * leg.sole;
            let pts: Vec<Vector3<f64>> = set.points_local[k]
                .iter()
                .map(|p| (foot * Point3::from(*p)).coords)
                .collect();
            let mut forces = [0.0; MAX_SENSORS];
            let (mut fz, mut mx, mut my) = (0.0, 0.0, 0.0);
            for &c in &set.feet[k] {
                let Some(pair) = world.narrow_phase.contact_pair(c, set.ground) else {
                    continue;
                };
                let Some(col) = world.colliders.get(c) else {
                    continue;
                };
                let flip = pair.collider1 != c;
                for mf in pair.solver_manifolds() {
                    for pt in &mf.points {
                        let f = pt.data.impulse as f64 / dt;
                        if f <= 0.0 {
                            continue;
                        }
                        // The contact point on the foot, in the foot collider's frame: `local_p1`
                        // when the foot is the pair's first collider (rapier orders a pair by
                        // collider index, and the ground is inserted after the robot's, so it is),
                        // `local_p2` otherwise; either way the foot's pose maps it to the world.
                        let local = if flip { pt.local_p2 } else { pt.local_p1 };
                        let wp = *col.position() * local;
                        let wp = Vector3::new(wp.x as f64, wp.y as f64, wp.z as f64);
                        cx += f * wp.x;
                        cy += f * wp.y;
                        ct += f;
                        // The contact on the sole plate: the load cells and the exact wrench.
                        let on_foot = foot.inverse() * Point3::from(wp);
                        load_cell_forces(leg, &on_foot.coords, f, &mut forces);
                        let r = sole.inverse() * Point3::from(wp);
                        let force = sole.rotation.inverse() * Vector3::new(0.0, 0.0, f);
                        let m = r.coords.cross(&force);
                        fz += force.z;
                        mx += m.x;
                        my += m.y;
                    }
                }
            }
            let n = leg.n_sensors.min(MAX_SENSORS);
            truth[k] = FootSensing::Wrench {
                force: [0.0, 0.0, fz],
                moment: [mx, my, 0.0],
            };
            if n >= 3 {
                if let Some((noise, rng)) = &mut set.noise {
                    for f in forces.iter_mut().take(n) {
                        *f += noise.force_std * rng.normal();
                    }
                }
                cells[k] = FootSensing::LoadCells(forces);
            } else {
                // A foot without load cells has a 6-axis force/torque sensor at its sole frame;
                // its noise: the cells' on the force, and on the moments that force times
                // 50 mm.
                let (mut fz, mut mx, mut my) = (fz, mx, my);
                if let Some((noise, rng)) = &mut set.noise {
                    fz += noise.force_std * rng.normal();
                    mx += 0.05 * noise.force_std * rng.normal();
                    my += 0.05 * noise.force_std * rng.normal();
                }
                cells[k] = FootSensing::Wrench {
                    force: [0.0, 0.0, fz],
                    moment: [mx, my, 0.0],
                };
            }
            soles[k] = SoleReading {
                forces: forces[..n].to_vec(),
                points: pts.iter().map(|p| [p.x, p.y, p.z]).collect(),
                total: fz,
            };
        }
        let cop_world = if ct > 1.0 {
            Some([cx / ct, cy / ct])
        } else {
            None
        };
        let (rot, rate) = match world.bodies.get(torso) {
            Some(rb) => {
                let w = rb.angvel();
                (
                    iso(rb.position()).rotation,
                    Vector3::new(w.x as f64, w.y as f64, w.z as f64),
                )
            }
            None => (UnitQuaternion::identity(), Vector3::zeros()),
        };
        Sensors {
            soles,
            cells,
            truth,
            cop_world,
            torso_rotation: rot,
            torso_rate: rate,
            q,
        }
    }
}
