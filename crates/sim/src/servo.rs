//! The motor servo of Figure 8 on the simulated robot: PD position control of every simulated
//! joint at the sample period, with the target's rate as a feed-forward, through rapier's joint
//! motors (force-based, limited to the URDF efforts times `[servo] torque_scale`). Gains:
//! [`gaitmix_core::servo::ServoGains`] (robot.toml `[servo]`).
//!
//! Input: the joint targets of the balancer, in joint-vector order, once per tick
//! ([`Servo::set_targets`]); the torques act inside the next physics step.

use rapier3d::prelude::*;

/// The rapier joint behind one servoed joint.
#[derive(Clone, Copy, Debug)]
pub enum ServoJoint {
    /// A joint of the legs' multibody (reduced coordinates).
    Multibody(MultibodyJointHandle),
    /// An impulse joint (arms, head).
    Impulse(ImpulseJointHandle),
}

/// The servo of every simulated joint.
#[derive(Clone, Debug)]
pub struct Servo {
    /// Joint, stiffness N·m/rad, damping N·m·s/rad, joint-vector index.
    joints: Vec<(ServoJoint, f64, f64, usize)>,
    targets: Vec<f64>,
    dt: f64,
}

impl Servo {
    /// A servo holding the joint vector `q0`, run every `dt` seconds.
    pub fn new(q0: &[f64], dt: f64) -> Self {
        Servo {
            joints: Vec::new(),
            targets: q0.to_vec(),
            dt,
        }
    }

    /// Servoes `joint` (joint-vector index `q_index`) with stiffness `kp` and damping `kd`.
    pub fn add(&mut self, joint: ServoJoint, kp: f64, kd: f64, q_index: usize) {
        self.joints.push((joint, kp, kd, q_index));
    }

    /// Moves the multibody, which rapier builds at zero joint coordinates, to the joint vector
    /// `q0`.
    pub fn move_to_start(&self, world: &mut PhysicsWorld, q0: &[f64]) {
        let mut first = None;
        for &(j, _, _, k) in &self.joints {
            let ServoJoint::Multibody(h) = j else {
                continue;
            };
            first.get_or_insert(h);
            if let Some((mb, id)) = world.multibody_joints.get_mut(h)
                && let Some(link) = mb.link_mut(id)
                && let Some(&a) = q0.get(k)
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
    pub fn set_targets(&mut self, world: &mut PhysicsWorld, q: &[f64]) {
        self.command(world, q, None);
    }

    /// Sets the target joint angles and their rates (rad/s; joint-vector order), as a controller
    /// that computes the rates gives them; `None`: the difference from the previous target over
    /// one period, as [`Servo::set_targets`].
    pub fn command(&mut self, world: &mut PhysicsWorld, q: &[f64], rates: Option<&[f64]>) {
        // The multibody's joints first, then the impulse joints: the order in which rapier is
        // told of modified impulse joints is part of a run's determinism.
        for multibody in [true, false] {
            for &(j, kp, kd, k) in &self.joints {
                if matches!(j, ServoJoint::Multibody(_)) != multibody {
                    continue;
                }
                let Some(&t) = q.get(k) else { continue };
                let rate = match rates.and_then(|r| r.get(k)) {
                    Some(&r) => r,
                    None => (t - self.targets[k]) / self.dt,
                };
                self.targets[k] = t;
                let (t, rate, kp, kd) = (t as f32, rate as f32, kp as f32, kd as f32);
                match j {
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

    /// The targets last set (joint-vector order).
    pub fn targets(&self) -> &[f64] {
        &self.targets
    }
}
