//! The motor servo of Figure 8 on the simulated robot: PD position control of every simulated
//! joint at the sample period, with the target's rate as a feed-forward, through rapier's joint
//! motors (force-based), within the joint's actuator limits: the torque limited to the URDF
//! effort times `[servo] torque_scale`, the commanded motion to the URDF velocity limit. Gains:
//! [`gaitmix_core::servo::ServoGains`] (robot.toml `[servo]`).
//!
//! Input: the joint targets of the balancer, in joint-vector order, once per tick
//! ([`Servo::set_targets`]); the torques act inside the next physics step.
//!
//! # The limits
//!
//! Rapier's force-based motor solves, implicitly in the step's end velocity `v'`, the PD law
//! `tau = kp (q_t + dt v_t - q') + kd (v_t - v')` with `q' = q + dt v'`, i.e.
//! `tau = (dt kp + kd) (v_c - v')` with the velocity command `v_c = v_t + kp / (dt kp + kd)
//! (q_t - q)`, and clamps `tau` to the motor's max force: the torque limit is rapier's own.
//!
//! Rapier's motors have no velocity limit. The servo limits the velocity command instead:
//! before every step `v_c` is clamped to the joint's velocity limit (by moving the rate target
//! `v_t`; the position target stays). A servo amplifier with a speed limit does the same: its
//! position loop's output, a speed command, saturates at the limit. The torque then falls to
//! zero as the joint's rate reaches the limit and brakes beyond it, with the servo's full
//! damping `dt kp + kd` and within the torque limit: a torque-speed law, solved implicitly like
//! the PD law itself. A law that scaled the torque limit down as `|qd|` nears the limit would
//! need an asymmetric bound (full torque to brake, none to speed up), which rapier's motors
//! cannot take, and would act a step late, explicitly.
//!
//! # What it measured
//!
//! After every step the servo reads each joint's torque back: for an impulse joint the motor
//! impulse rapier's solver wrote back; for a multibody joint (rapier writes nothing back for
//! them) the PD law above at the step's end state, clamped to the limit, which is the motor's
//! torque wherever the solver converged: a law beyond the limit means the clamp acted. The
//! ticks at either limit, per joint, are [`Saturation`].

use nalgebra::{UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use crate::report::Saturation;

/// The rapier joint behind one servoed joint.
#[derive(Clone, Copy, Debug)]
pub enum ServoJoint {
    /// A joint of the legs' multibody (reduced coordinates).
    Multibody(MultibodyJointHandle),
    /// An impulse joint (arms, head).
    Impulse(ImpulseJointHandle),
}

/// The actuator limits of one joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Largest torque, N·m (the URDF effort times `[servo] torque_scale`); the motor's max force.
    pub torque: f64,
    /// Largest rate the servo commands, rad/s (the URDF velocity limit; infinite: none).
    pub velocity: f64,
}

/// A ticks at a limit counts when the torque reaches this share of the limit (rapier runs in
/// f32: a clamped motor's torque reads back a few ulps off the bound).
const AT_LIMIT: f64 = 1.0 - 1e-5;

#[derive(Clone, Debug)]
struct Joint {
    joint: ServoJoint,
    /// Stiffness N·m/rad, damping N·m·s/rad.
    kp: f64,
    kd: f64,
    /// Joint-vector index.
    k: usize,
    limits: JointLimits,
    /// The velocity command of the step under way, rad/s, and whether the limit clamped it.
    command: f64,
    clamped: bool,
}

/// The servo of every simulated joint.
#[derive(Clone, Debug)]
pub struct Servo {
    joints: Vec<Joint>,
    targets: Vec<f64>,
    rates: Vec<f64>,
    /// The torque of the last step, N·m, joint-vector order (0 for a joint not servoed).
    torques: Vec<f64>,
    /// The joint rates after the last step, rad/s, joint-vector order (0 for a joint not
    /// servoed).
    velocities: Vec<f64>,
    saturation: Saturation,
    dt: f64,
}

/// Angle and rate of an impulse joint about its frames' local x axis.
fn impulse_state(world: &PhysicsWorld, h: ImpulseJointHandle) -> Option<(f64, f64)> {
    let j = world.impulse_joints.get(h)?;
    let b1 = world.bodies.get(j.body1())?;
    let b2 = world.bodies.get(j.body2())?;
    let f1 = crate::convert::iso(b1.position()) * crate::convert::iso(&j.data.local_frame1);
    let f2 = crate::convert::iso(b2.position()) * crate::convert::iso(&j.data.local_frame2);
    let rel: UnitQuaternion<f64> = f1.rotation.inverse() * f2.rotation;
    let angle = 2.0 * rel.quaternion().vector().x.atan2(rel.quaternion().scalar());
    let w = |v: Vector| Vector3::new(v.x as f64, v.y as f64, v.z as f64);
    let axis = f1.rotation * Vector3::x();
    let rate = (w(b2.angvel()) - w(b1.angvel())).dot(&axis);
    Some((gaitmix_core::math::wrap_angle(angle), rate))
}

/// Angle and rate of a multibody joint (its angular coordinate about local x).
fn multibody_state(world: &PhysicsWorld, h: MultibodyJointHandle) -> Option<(f64, f64)> {
    let (mb, id) = world.multibody_joints.get(h)?;
    let link = mb.link(id)?;
    let v = mb.joint_velocity(link);
    Some((link.joint().coords()[3] as f64, *v.get(0)? as f64))
}

impl Servo {
    /// A servo holding the joint vector `q0`, run every `dt` seconds.
    pub fn new(q0: &[f64], dt: f64) -> Self {
        Servo {
            joints: Vec::new(),
            targets: q0.to_vec(),
            rates: vec![0.0; q0.len()],
            torques: vec![0.0; q0.len()],
            velocities: vec![0.0; q0.len()],
            saturation: Saturation::new(q0.len()),
            dt,
        }
    }

    /// Servoes `joint` (joint-vector index `q_index`) with stiffness `kp` and damping `kd`,
    /// within `limits`.
    pub fn add(
        &mut self,
        joint: ServoJoint,
        kp: f64,
        kd: f64,
        q_index: usize,
        limits: JointLimits,
    ) {
        self.joints.push(Joint {
            joint,
            kp,
            kd,
            k: q_index,
            limits,
            command: 0.0,
            clamped: false,
        });
    }

    /// Moves the multibody, which rapier builds at zero joint coordinates, to the joint vector
    /// `q0`.
    pub fn move_to_start(&self, world: &mut PhysicsWorld, q0: &[f64]) {
        let mut first = None;
        for j in &self.joints {
            let ServoJoint::Multibody(h) = j.joint else {
                continue;
            };
            first.get_or_insert(h);
            if let Some((mb, id)) = world.multibody_joints.get_mut(h)
                && let Some(link) = mb.link_mut(id)
                && let Some(&a) = q0.get(j.k)
            {
                link.joint.apply_displacement(&[a as f32]);
            }
        }
        if let Some(h0) = first
            && let Some((mb, _)) = world.multibody_joints.get_mut(h0)
        {
            mb.forward_kinematics(&world.bodies, true);
            mb.update_rigid_bodies(&mut world.bodies, true);
        }
    }

    /// Sets the target joint angles (joint-vector order). The PD servo tracks the target's rate
    /// too (the difference from the previous target over one period), so a moving target is
    /// followed without the lag `kd/kp · q̇` of a pure position target.
    pub fn set_targets(&mut self, q: &[f64]) {
        self.command(q, None);
    }

    /// Sets the target joint angles and their rates (rad/s; joint-vector order), as a controller
    /// that computes the rates gives them; `None`: the difference from the previous target over
    /// one period, as [`Servo::set_targets`]. They reach the motors at the next
    /// [`Servo::before_step`].
    pub fn command(&mut self, q: &[f64], rates: Option<&[f64]>) {
        for j in &self.joints {
            let k = j.k;
            let Some(&t) = q.get(k) else { continue };
            self.rates[k] = match rates.and_then(|r| r.get(k)) {
                Some(&r) => r,
                None => (t - self.targets[k]) / self.dt,
            };
            self.targets[k] = t;
        }
    }

    /// The motors' setpoints for the next physics step: the targets with their rates, each
    /// rate moved so that the velocity command stays within the joint's velocity limit (see the
    /// module's header).
    pub fn before_step(&mut self, world: &mut PhysicsWorld) {
        // The multibody's joints first, then the impulse joints: the order in which rapier is
        // told of modified impulse joints is part of a run's determinism.
        for multibody in [true, false] {
            for j in &mut self.joints {
                if matches!(j.joint, ServoJoint::Multibody(_)) != multibody {
                    continue;
                }
                let (t, mut rate) = (self.targets[j.k], self.rates[j.k]);
                let den = self.dt * j.kp + j.kd;
                let g = if den > 0.0 { j.kp / den } else { 0.0 };
                let state = match j.joint {
                    ServoJoint::Multibody(h) => multibody_state(world, h),
                    ServoJoint::Impulse(h) => impulse_state(world, h),
                };
                let q = state.map_or(t, |s| s.0);
                let command = rate + g * (t - q);
                let v = j.limits.velocity;
                j.clamped = command.abs() > v;
                j.command = command.clamp(-v, v);
                if j.clamped {
                    rate = j.command - g * (t - q);
                }
                let (t, rate, kp, kd) = (t as f32, rate as f32, j.kp as f32, j.kd as f32);
                match j.joint {
                    ServoJoint::Multibody(h) => {
                        if let Some((mb, id)) = world.multibody_joints.get_mut(h)
                            && let Some(link) = mb.link_mut(id)
                        {
                            link.joint.data.set_motor(JointAxis::AngX, t, rate, kp, kd);
                        }
                    }
                    ServoJoint::Impulse(h) => {
                        if let Some(joint) = world.impulse_joints.get_mut(h, true) {
                            joint.data.set_motor(JointAxis::AngX, t, rate, kp, kd);
                        }
                    }
                }
            }
        }
    }

    /// Reads every joint's torque and rate after a physics step and counts the ticks at a limit.
    pub fn after_step(&mut self, world: &PhysicsWorld) {
        let s = &mut self.saturation;
        s.ticks += 1;
        for j in &self.joints {
            let k = j.k;
            let (torque, rate, at_torque) = match j.joint {
                ServoJoint::Multibody(h) => {
                    let Some((_, v)) = multibody_state(world, h) else {
                        continue;
                    };
                    let law = (self.dt * j.kp + j.kd) * (j.command - v);
                    let at = law.abs() >= j.limits.torque * AT_LIMIT;
                    (law.clamp(-j.limits.torque, j.limits.torque), v, at)
                }
                ServoJoint::Impulse(h) => {
                    let Some((_, v)) = impulse_state(world, h) else {
                        continue;
                    };
                    let impulse = world
                        .impulse_joints
                        .get(h)
                        .map_or(0.0, |jt| jt.data.motors[JointAxis::AngX as usize].impulse)
                        as f64;
                    let tau = impulse / self.dt;
                    (tau, v, tau.abs() >= j.limits.torque * AT_LIMIT)
                }
            };
            self.torques[k] = torque;
            self.velocities[k] = rate;
            let lim = j.limits;
            if at_torque {
                s.torque_ticks[k] += 1;
            }
            if j.clamped || rate.abs() >= lim.velocity {
                s.velocity_ticks[k] += 1;
            }
            if lim.torque > 0.0 {
                s.max_torque_ratio[k] = s.max_torque_ratio[k].max(torque.abs() / lim.torque);
            }
            if lim.velocity.is_finite() && lim.velocity > 0.0 {
                s.max_velocity_ratio[k] = s.max_velocity_ratio[k].max(rate.abs() / lim.velocity);
            }
        }
    }

    /// The targets last set (joint-vector order).
    pub fn targets(&self) -> &[f64] {
        &self.targets
    }

    /// The servo torque of the last physics step, N·m (joint-vector order; 0 for a joint not
    /// servoed): within each joint's torque limit by construction of rapier's motor (see the
    /// module's header for how it is read).
    pub fn torques(&self) -> &[f64] {
        &self.torques
    }

    /// The joint rates after the last physics step, rad/s (joint-vector order; 0 for a joint not
    /// servoed).
    pub fn velocities(&self) -> &[f64] {
        &self.velocities
    }

    /// The ticks at each joint's limits so far.
    pub fn saturation(&self) -> &Saturation {
        &self.saturation
    }

    /// The actuator limits of the servoed joint `q_index`, if it is servoed.
    pub fn limits(&self, q_index: usize) -> Option<JointLimits> {
        self.joints
            .iter()
            .find(|j| j.k == q_index)
            .map(|j| j.limits)
    }
}
