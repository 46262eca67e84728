//! The robot side of Figure 8 as one call per 1 ms tick: the sequence manager's body reference
//! and the robot's sensor readings in, joint targets (with their rates, for a servo that takes a
//! feed-forward) and a status out. The same [`Controller::step`] drives the rapier simulation,
//! the balancer's process node, a MuJoCo loop from Python and, one day, hardware.
//!
//! Inside: the measured ZMP from the feet's force sensors ([`crate::sole`]: each loaded foot's
//! centre of pressure placed on the sole the reference planned for it, so a drift of the base in
//! the world does not enter), the online balancer ([`crate::balancer`]: the torso shift) and the
//! foot compliance ([`crate::compliance`]: the soles, when robot.toml switches it on), both legs
//! by IK. No allocation, no lock, no panic: the joint vectors are the caller's slices.

use nalgebra::{UnitQuaternion, Vector3};

use crate::balancer::{Balancer, BalancerParams};
use crate::compliance::FootCompliance;
use crate::model::{Model, Side};
use crate::pose::BodyReference;
use crate::posture::LegsError;
use crate::sole::{FootSensing, foot_pressure, zmp_on_planned_soles};

/// What the robot's sensors read at one tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorReadings<'a> {
    /// The left and the right foot.
    pub feet: [FootSensing; 2],
    /// Torso orientation (an IMU), world frame.
    pub torso_rotation: UnitQuaternion<f64>,
    /// Torso angular velocity, world frame, rad/s.
    pub torso_rate: Vector3<f64>,
    /// Joint angles, rad, in joint-vector order (empty when the robot does not report them).
    pub q: &'a [f64],
}

impl SensorReadings<'_> {
    /// No reading at all (before the robot's first step).
    pub const NONE: SensorReadings<'static> = SensorReadings {
        feet: [FootSensing::None, FootSensing::None],
        torso_rotation: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
            1.0, 0.0, 0.0, 0.0,
        )),
        torso_rate: Vector3::new(0.0, 0.0, 0.0),
        q: &[],
    };

    /// The torso's lean as the IMU reads it: the horizontal part of the torso's up axis (world
    /// x, y) and of its rate of change `ω × up` (1/s), `[up_x, up_y, rate_x, rate_y]`. What push
    /// stepping estimates the capture point from (`gaitmix_mixer::capture::capture_deviation`).
    pub fn lean(&self) -> [f64; 4] {
        let up = self.torso_rotation * Vector3::z();
        let rate = self.torso_rate.cross(&up);
        [up.x, up.y, rate.x, rate.y]
    }
}

/// The controller's parameters (robot.toml `[balancer]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerParams {
    /// The online balancer's gains and limits.
    pub balancer: BalancerParams,
    /// A foot counts as loaded above this normal force, N.
    pub contact_threshold_n: f64,
    /// The control period (the pattern library's sample period), s.
    pub dt: f64,
}

impl ControllerParams {
    /// The balancer's parameters with a contact threshold of 5 % of the robot's weight, at the
    /// control period `dt`.
    pub fn for_model<const N: usize>(model: &Model<N>, balancer: BalancerParams, dt: f64) -> Self {
        ControllerParams {
            balancer,
            contact_threshold_n: 0.05 * model.total_mass() * crate::GRAVITY,
            dt,
        }
    }
}

/// What one controller cycle reports besides the joint targets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlStatus {
    /// The measured ZMP in the reference's frame, unfiltered (`None`: no foot loaded).
    pub zmp_measured: Option<[f64; 2]>,
    /// The measured ZMP after the balancer's low-pass filter.
    pub zmp_filtered: Option<[f64; 2]>,
    /// The torso offset the balancer applied, world frame, m.
    pub offset: [f64; 2],
    /// The ankle tilts of the foot compliance (left, right; roll, pitch in the sole frame), rad.
    pub tilt: [[f64; 2]; 2],
    /// The heights the foot compliance added to the planned soles (left, right), m.
    pub lift: [f64; 2],
    /// Both legs solved, or the leg without a solution (its targets kept their last angles).
    pub legs: Result<(), LegsError>,
}

/// The controller's state: the balancer, the foot compliance and the last targets (for their
/// rates).
#[derive(Clone, Debug, PartialEq)]
pub struct Controller<const N: usize> {
    balancer: Balancer,
    compliance: FootCompliance,
    last: [f64; N],
    n_q: usize,
}

impl<const N: usize> Controller<N> {
    /// A controller whose servo holds `q0` (joint-vector order; at most `N` entries are kept).
    pub fn new(q0: &[f64]) -> Self {
        let mut last = [0.0; N];
        let n_q = q0.len().min(N);
        last[..n_q].copy_from_slice(&q0[..n_q]);
        Controller {
            balancer: Balancer::default(),
            compliance: FootCompliance::default(),
            last,
            n_q,
        }
    }

    /// The balancer's state.
    pub fn balancer(&self) -> &Balancer {
        &self.balancer
    }

    /// The foot compliance's state.
    pub fn compliance(&self) -> &FootCompliance {
        &self.compliance
    }

    /// One tick: `sensors` read after the robot's last step, the sequence manager's next
    /// `reference`; writes the joint targets into `targets` (the legs; other joints untouched)
    /// and their rates over the period into `rates` (both in joint-vector order, at most `N`
    /// long).
    pub fn step(
        &mut self,
        model: &Model<N>,
        params: &ControllerParams,
        reference: &BodyReference,
        sensors: &SensorReadings,
        targets: &mut [f64],
        rates: &mut [f64],
    ) -> ControlStatus {
        let dt = params.dt;
        let b = &params.balancer;
        let pressures = Side::BOTH.map(|side| {
            foot_pressure(
                model.leg(side),
                &sensors.feet[side.index()],
                params.contact_threshold_n,
            )
        });
        let measured = zmp_on_planned_soles(reference, &pressures);
        let filtered = self.balancer.measure(b, measured, dt);
        self.compliance
            .update(model, &b.compliance, b.enabled, reference, &pressures, dt);
        let soles = self.compliance.soles(reference);
        let out = self
            .balancer
            .step_soles(model, b, reference, &soles, dt, targets);
        for (k, (t, r)) in targets.iter().zip(rates.iter_mut()).enumerate() {
            let last = if k < self.n_q { self.last[k] } else { *t };
            *r = if dt > 0.0 { (t - last) / dt } else { 0.0 };
        }
        let n = targets.len().min(N);
        self.last[..n].copy_from_slice(&targets[..n]);
        self.n_q = self.n_q.max(n);
        ControlStatus {
            zmp_measured: measured,
            zmp_filtered: filtered,
            offset: out.offset,
            tilt: self.compliance.tilt,
            lift: self.compliance.lift,
            legs: out.legs,
        }
    }
}
