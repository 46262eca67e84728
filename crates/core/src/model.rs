//! The immutable robot model: a tree of links of fixed capacity `N`, the two legs the walking
//! controller drives, and the walking parameters of the robot's `robot.toml`.
//!
//! Invariants, established by [`Model::finish`] and never broken afterwards:
//! - links are stored parents-first (`parent < index`), link 0 is the root;
//! - every movable joint has `lower <= upper`, a unit axis, and a joint-vector index
//!   ([`Link::q_index`]) in link order;
//! - mass is finite and `>= 0` everywhere, `> 0` for the root and for every child of a movable joint;
//! - each leg is six revolute joints in one chain that starts on the torso link.
//!
//! The model is built without allocation ([`Model::new`], [`Model::add_link`], [`Model::set_leg`],
//! [`Model::finish`]); the std loader in `load` fills it from URDF + `robot.toml`.

use core::fmt;

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};

use crate::hash::{FNV_OFFSET, fnv1a64};
pub use crate::leg::{KneeGeometry, Leg, LegAnalytic, MAX_SENSORS, Side};
use crate::params::{ParamError, validate_params};
pub use crate::params::{RobotParams, SoleRect};

/// Number of links of the default model capacity ([`RobotModel`]). H6 has 59 links with frames.
pub const DEFAULT_CAPACITY: usize = 96;

/// A link or joint name of at most 48 bytes.
pub type Name = heapless::String<48>;

/// The model of the default capacity, as the std loader builds it.
pub type RobotModel = Model<DEFAULT_CAPACITY>;

/// Makes a [`Name`], or `None` when `s` is longer than its capacity.
pub fn name(s: &str) -> Option<Name> {
    let mut n = Name::new();
    n.push_str(s).ok()?;
    Some(n)
}

/// The joint that connects a link to its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// No relative motion (also the root's "joint").
    Fixed,
    /// Rotation about `axis` (unit, in the child frame at zero angle) within `[lower, upper]` rad.
    Revolute {
        /// Unit rotation axis in the joint frame.
        axis: Vector3<f64>,
        /// Lower joint limit, rad.
        lower: f64,
        /// Upper joint limit, rad.
        upper: f64,
    },
}

impl JointKind {
    /// True for a joint that moves.
    pub fn is_movable(&self) -> bool {
        !matches!(self, JointKind::Fixed)
    }
}

/// One rigid link and the joint that attaches it to its parent.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Link name (URDF `<link name>`).
    pub name: Name,
    /// Name of the joint that attaches this link to its parent (empty for the root).
    pub joint_name: Name,
    /// Index of the parent link; `None` only for the root.
    pub parent: Option<usize>,
    /// Pose of the joint frame in the parent link frame (URDF `<origin>`).
    pub origin: Isometry3<f64>,
    /// The joint.
    pub joint: JointKind,
    /// Index into the joint vector `q` when the joint is movable.
    pub q_index: Option<usize>,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in the link frame, kg·m².
    pub inertia: Matrix3<f64>,
    /// Joint angle of the nominal walking posture for joints the walking controller does not
    /// drive (arms, head, toes), rad; leg joints come from IK.
    pub nominal: f64,
}

/// Why a model is invalid. Link and joint names are carried where they fit.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// More links than the capacity `N`.
    TooManyLinks {
        /// The capacity.
        capacity: usize,
    },
    /// A name is longer than [`Name`]'s capacity.
    NameTooLong,
    /// Two links share a name.
    DuplicateLink(Name),
    /// A link or frame named in the configuration does not exist.
    MissingLink(Name),
    /// A joint named in the configuration does not exist.
    MissingJoint(Name),
    /// A parent index does not point to an earlier link.
    BadParent(Name),
    /// Mass is zero where a body must have mass, negative, or not finite.
    BadMass {
        /// Link name.
        link: Name,
        /// The mass, kg.
        mass: f64,
    },
    /// Inertia is not finite, not symmetric, or not positive semidefinite on its diagonal.
    BadInertia(Name),
    /// A joint axis is zero or not finite.
    BadAxis(Name),
    /// Joint limits with `lower > upper` or not finite.
    InvertedLimits {
        /// Joint name.
        joint: Name,
        /// Lower limit, rad.
        lower: f64,
        /// Upper limit, rad.
        upper: f64,
    },
    /// A nominal posture angle (`posture.joint_deg`) not finite or outside the joint's limits.
    NominalOutsideLimits {
        /// Joint name.
        joint: Name,
        /// The angle, rad.
        angle: f64,
        /// The joint's lower limit, rad.
        lower: f64,
        /// The joint's upper limit, rad.
        upper: f64,
    },
    /// A leg that is not six revolute joints in one chain from the torso.
    LegNotSixDof {
        /// Which leg.
        side: Side,
        /// What is wrong.
        reason: &'static str,
    },
    /// A leg has not been set.
    MissingLeg(Side),
    /// More sensor frames than [`MAX_SENSORS`].
    TooManySensors(Side),
    /// A robot.toml parameter (walking, servo or balancer) is out of its sensible range.
    BadParam {
        /// The key, e.g. `walk.sample_ms`.
        key: &'static str,
        /// The value, in the key's unit.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// Any other non-finite number.
    NotFinite(&'static str),
    /// A length farther from its link than [`MAX_OFFSET`]: finite, but no robot's (its squares
    /// and sums overflow to infinity in the dynamics).
    TooFar {
        /// The link.
        link: Name,
        /// What: the joint origin, the centre of mass.
        what: &'static str,
        /// The largest coordinate, m.
        metres: f64,
    },
}

/// Farthest a joint origin or a centre of mass may lie from its link's frame, m. A humanoid's
/// longest link is under a metre; 100 m leaves room for any robot and keeps every product of
/// the kinematics and dynamics finite.
pub const MAX_OFFSET: f64 = 100.0;

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::TooManyLinks { capacity } => {
                write!(f, "the model has more than {capacity} links (the capacity)")
            }
            ModelError::NameTooLong => write!(f, "a link or joint name is longer than 48 bytes"),
            ModelError::DuplicateLink(n) => write!(f, "two links are named `{n}`"),
            ModelError::MissingLink(n) => write!(f, "no link or frame named `{n}`"),
            ModelError::MissingJoint(n) => write!(f, "no joint named `{n}`"),
            ModelError::BadParent(n) => write!(f, "link `{n}` has no valid parent"),
            ModelError::BadMass { link, mass } => write!(
                f,
                "link `{link}` (with the links fixed to it) has mass {mass} kg; the root and every body behind a movable joint need a finite mass > 0"
            ),
            ModelError::BadInertia(n) => write!(
                f,
                "link `{n}` has an inertia tensor no rigid body has (not symmetric, not finite, a \
                 negative principal moment, or one larger than the other two together)"
            ),
            ModelError::BadAxis(n) => write!(f, "joint `{n}` has a zero or non-finite axis"),
            ModelError::InvertedLimits {
                joint,
                lower,
                upper,
            } => write!(
                f,
                "joint `{joint}` has limits lower {lower} > upper {upper} rad (or non-finite)"
            ),
            ModelError::NominalOutsideLimits {
                joint,
                angle,
                lower,
                upper,
            } => write!(
                f,
                "robot.toml: posture.joint_deg.{joint} = {}° is not inside the joint's limits [{:.2}, {:.2}]°",
                angle.to_degrees(),
                lower.to_degrees(),
                upper.to_degrees()
            ),
            ModelError::LegNotSixDof { side, reason } => {
                write!(
                    f,
                    "{side:?} leg is not a 6-DOF chain from the torso: {reason}"
                )
            }
            ModelError::MissingLeg(s) => write!(f, "the {s:?} leg is not configured"),
            ModelError::TooManySensors(s) => {
                write!(
                    f,
                    "the {s:?} foot has more than {MAX_SENSORS} sensor frames"
                )
            }
            ModelError::BadParam {
                key,
                value,
                expected,
            } => write!(f, "robot.toml: {key} = {} {expected}", significant(*value)),
            ModelError::NotFinite(what) => write!(f, "{what} is not finite"),
            ModelError::TooFar { link, what, metres } => write!(
                f,
                "link `{link}`: {what} lies {metres:e} m from the frame it is given in, more than {MAX_OFFSET} m: not a robot's"
            ),
        }
    }
}

impl core::error::Error for ModelError {}

impl From<ParamError> for ModelError {
    fn from(e: ParamError) -> Self {
        ModelError::BadParam {
            key: e.key,
            value: e.value,
            expected: e.expected,
        }
    }
}

/// `v` rounded to 12 significant digits, so a value converted from the file's unit and back
/// prints as written (`1e-6` ms, not `0.0000010000000000000002`).
fn significant(v: f64) -> f64 {
    if !v.is_finite() || v == 0.0 {
        return v;
    }
    let scale = libm::pow(10.0, 11.0 - libm::floor(libm::log10(libm::fabs(v))));
    if !scale.is_finite() {
        return v;
    }
    libm::round(v * scale) / scale
}

/// An immutable robot model of at most `N` links. See the module docs for its invariants.
#[derive(Clone, Debug)]
pub struct Model<const N: usize> {
    /// Robot name.
    pub name: Name,
    pub(crate) links: [Option<Link>; N],
    pub(crate) n_links: usize,
    n_q: usize,
    torso: usize,
    pub(crate) legs: [Option<Leg>; 2],
    /// Walking parameters.
    pub params: RobotParams,
    finished: bool,
}

impl<const N: usize> Model<N> {
    /// An empty model with its walking parameters; add links, set both legs, then [`finish`].
    ///
    /// [`finish`]: Model::finish
    pub fn new(name: Name, params: RobotParams) -> Self {
        Model {
            name,
            links: [const { None }; N],
            n_links: 0,
            n_q: 0,
            torso: 0,
            legs: [None, None],
            params,
            finished: false,
        }
    }

    /// Appends a link; its parent must already be in the model (`None` only for the first link).
    /// Returns the new link's index. On error the model is unchanged.
    pub fn add_link(&mut self, mut link: Link) -> Result<usize, ModelError> {
        if self.n_links == N {
            return Err(ModelError::TooManyLinks { capacity: N });
        }
        match link.parent {
            None if self.n_links != 0 => return Err(ModelError::BadParent(link.name)),
            Some(p) if p >= self.n_links => return Err(ModelError::BadParent(link.name)),
            _ => {}
        }
        if self.find_link(&link.name).is_some() {
            return Err(ModelError::DuplicateLink(link.name));
        }
        validate_link(&link)?;
        link.q_index = if link.joint.is_movable() {
            self.n_q += 1;
            Some(self.n_q - 1)
        } else {
            None
        };
        self.links[self.n_links] = Some(link);
        self.n_links += 1;
        self.finished = false;
        Ok(self.n_links - 1)
    }

    /// Sets the torso link (the floating base the walking controller moves).
    pub fn set_torso(&mut self, index: usize) -> Result<(), ModelError> {
        if index >= self.n_links {
            return Err(ModelError::BadParent(Name::new()));
        }
        self.torso = index;
        self.finished = false;
        Ok(())
    }

    /// The link that starts the rigid body of link `j`: the nearest of `j` and its ancestors that
    /// is the root or hangs on a movable joint.
    fn body_of(&self, mut j: usize) -> usize {
        while j != 0 && !self.link(j).joint.is_movable() {
            match self.link(j).parent {
                Some(p) => j = p,
                None => break,
            }
        }
        j
    }

    /// Sets a leg. Checked by [`Model::finish`].
    pub fn set_leg(&mut self, side: Side, leg: Leg) {
        self.legs[side.index()] = Some(leg);
        self.finished = false;
    }

    /// Validates the whole model and derives the analytic leg geometry where it applies.
    pub fn finish(&mut self) -> Result<(), ModelError> {
        if self.n_links == 0 {
            return Err(ModelError::MissingLink(name("root").unwrap_or_default()));
        }
        // Every rigid body (the root, or a link behind a movable joint, with the links welded
        // to it by fixed joints: a URDF's mass-less `base_link` frame over its pelvis is one
        // body with the pelvis) needs a mass.
        for i in 0..self.n_links {
            let l = self.link(i);
            if i != 0 && !l.joint.is_movable() {
                continue;
            }
            let mass: f64 = (i..self.n_links)
                .filter(|&j| self.body_of(j) == i)
                .map(|j| self.link(j).mass)
                .sum();
            if !(mass > 0.0) {
                return Err(ModelError::BadMass {
                    link: l.name.clone(),
                    mass,
                });
            }
        }
        validate_params(&self.params)?;
        for side in Side::BOTH {
            let leg = self.legs[side.index()]
                .clone()
                .ok_or(ModelError::MissingLeg(side))?;
            self.check_leg(side, &leg)?;
            let analytic = self.analytic_geometry(&leg);
            if let Some(l) = self.legs[side.index()].as_mut() {
                l.analytic = analytic;
            }
        }
        self.finished = true;
        Ok(())
    }

    fn check_leg(&self, side: Side, leg: &Leg) -> Result<(), ModelError> {
        let bad = |reason| ModelError::LegNotSixDof { side, reason };
        for (k, &li) in leg.links.iter().enumerate() {
            if li >= self.n_links {
                return Err(bad("a leg link index is out of range"));
            }
            let l = self.link(li);
            if !matches!(l.joint, JointKind::Revolute { .. }) {
                return Err(bad("a leg joint is not revolute"));
            }
            let expected_parent = if k == 0 { self.torso } else { leg.links[k - 1] };
            if l.parent != Some(expected_parent) {
                return Err(bad(
                    "the leg joints do not form one chain starting on the torso",
                ));
            }
        }
        if let Some(t) = leg.toe
            && (t >= self.n_links || self.link(t).parent != Some(leg.foot()))
        {
            return Err(bad("the toe link is not a child of the foot link"));
        }
        if leg.n_sensors > MAX_SENSORS {
            return Err(ModelError::TooManySensors(side));
        }
        if !iso_finite(&leg.sole) {
            return Err(ModelError::NotFinite("a sole frame"));
        }
        Ok(())
    }

    /// Analytic geometry of the leg when its structure allows it (see [`LegAnalytic`]).
    fn analytic_geometry(&self, leg: &Leg) -> Option<LegAnalytic> {
        const TOL: f64 = 1e-9;
        let expected = ANALYTIC_AXES;
        let mut signs = [1.0; 6];
        for k in 0..6 {
            let l = self.link(leg.links[k]);
            if l.origin.rotation.angle() > TOL {
                return None;
            }
            let JointKind::Revolute { axis, .. } = l.joint else {
                return None;
            };
            let d = axis.dot(&expected[k]);
            if (d.abs() - 1.0).abs() > TOL {
                return None;
            }
            signs[k] = d.signum();
        }
        let t = |k: usize| self.link(leg.links[k]).origin.translation.vector;
        // Hip roll and pitch on the yaw point; ankle roll on the ankle-pitch point.
        if t(1).norm() > TOL || t(2).norm() > TOL || t(5).norm() > TOL {
            return None;
        }
        let (thigh, shank) = (t(3), t(4));
        if thigh.y.abs() > TOL || shank.y.abs() > TOL {
            return None;
        }
        if leg.sole.rotation.angle() > TOL {
            return None;
        }
        Some(LegAnalytic::new(
            t(0),
            [thigh.x, thigh.z],
            [shank.x, shank.z],
            signs,
            leg.sole.translation.vector,
        ))
    }

    /// True once [`Model::finish`] has validated the model.
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Number of links.
    pub fn n_links(&self) -> usize {
        self.n_links
    }

    /// Number of movable joints (the length of the joint vector `q`).
    pub fn n_q(&self) -> usize {
        self.n_q
    }

    /// The link at `index`. Panics only on an index `>= n_links()`, a caller bug.
    pub fn link(&self, index: usize) -> &Link {
        match &self.links[index] {
            Some(l) => l,
            None => unreachable_link(),
        }
    }

    /// All links, parents first.
    pub fn links(&self) -> impl Iterator<Item = &Link> + '_ {
        self.links[..self.n_links].iter().flatten()
    }

    /// Index of the link called `name`.
    pub fn find_link(&self, name: &str) -> Option<usize> {
        self.links().position(|l| l.name.as_str() == name)
    }

    /// Index of the link whose parent joint is called `joint`.
    pub fn find_joint(&self, joint: &str) -> Option<usize> {
        self.links()
            .position(|l| l.joint_name.as_str() == joint && l.parent.is_some())
    }

    /// The torso link index.
    pub fn torso(&self) -> usize {
        self.torso
    }

    /// A leg. Valid after [`Model::finish`]; before, a missing leg is reported by `finish`.
    pub fn leg(&self, side: Side) -> &Leg {
        match &self.legs[side.index()] {
            Some(l) => l,
            None => unreachable_leg(),
        }
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.links().map(|l| l.mass).sum()
    }

    /// Joint limits `(lower, upper)` of the joint vector entry `q_index`.
    pub fn limits(&self, q_index: usize) -> Option<(f64, f64)> {
        self.links()
            .find(|l| l.q_index == Some(q_index))
            .and_then(|l| match l.joint {
                JointKind::Revolute { lower, upper, .. } => Some((lower, upper)),
                JointKind::Fixed => None,
            })
    }

    /// FNV-1a hash of every number and name in the model and its parameters: two models with the
    /// same hash are, for the pattern library, the same robot.
    pub fn hash(&self) -> u64 {
        let mut h = fnv1a64(FNV_OFFSET, self.name.as_bytes());
        let f = |h: u64, v: f64| fnv1a64(h, &v.to_le_bytes());
        for l in self.links() {
            h = fnv1a64(h, l.name.as_bytes());
            h = fnv1a64(h, l.joint_name.as_bytes());
            h = fnv1a64(h, &(l.parent.map_or(u64::MAX, |p| p as u64)).to_le_bytes());
            for v in l
                .origin
                .translation
                .vector
                .iter()
                .chain(l.origin.rotation.coords.iter())
            {
                h = f(h, *v);
            }
            if let JointKind::Revolute { axis, lower, upper } = l.joint {
                for v in axis.iter().chain([lower, upper].iter()) {
                    h = f(h, *v);
                }
            }
            h = f(h, l.mass);
            h = f(h, l.nominal);
            for v in l.com.iter().chain(l.inertia.iter()) {
                h = f(h, *v);
            }
        }
        for leg in self.legs.iter().flatten() {
            for &i in &leg.links {
                h = fnv1a64(h, &(i as u64).to_le_bytes());
            }
            for v in leg.sole.translation.vector.iter() {
                h = f(h, *v);
            }
        }
        let p = &self.params;
        for v in [
            p.sole.front,
            p.sole.back,
            p.sole.inner,
            p.sole.outer,
            p.torso_height,
            p.torso_height_min,
            p.torso_height_max,
            p.stance_width,
            p.forward_limit,
            p.backward_limit,
            p.sideward_limit,
            p.turn_angles[0],
            p.turn_angles[1],
            p.start_step,
            p.normal_step,
            p.stop_step,
            p.double_support,
            p.swing_height,
            p.sample_period,
        ] {
            h = f(h, v);
        }
        // The turning reach only where it cuts the straight limits: a robot.toml without it
        // (or with it at those limits) keeps the hash its libraries were built for.
        if p.turn_forward_limit < p.forward_limit.max(p.backward_limit)
            || p.turn_sideward_limit < p.sideward_limit
        {
            h = f(h, p.turn_forward_limit);
            h = f(h, p.turn_sideward_limit);
        }
        h
    }

    /// World position of the whole-body centre of mass for the given link poses, m.
    pub fn com(&self, poses: &[Isometry3<f64>]) -> Point3<f64> {
        let mut acc = Vector3::zeros();
        let mut m = 0.0;
        for (l, pose) in self.links().zip(poses) {
            acc += l.mass * (pose * Point3::from(l.com)).coords;
            m += l.mass;
        }
        Point3::from(acc / m)
    }
}

#[cold]
fn unreachable_link() -> ! {
    panic!("link index out of range")
}

#[cold]
fn unreachable_leg() -> ! {
    panic!("leg queried on a model that was not finished")
}

/// The joint axes of a leg the analytic IK solves (hip yaw, hip roll, hip pitch, knee pitch,
/// ankle pitch, ankle roll: z, x, y, y, y, x of the link frames, each up to its sign).
pub const ANALYTIC_AXES: [Vector3<f64>; 6] = [
    Vector3::new(0.0, 0.0, 1.0),
    Vector3::new(1.0, 0.0, 0.0),
    Vector3::new(0.0, 1.0, 0.0),
    Vector3::new(0.0, 1.0, 0.0),
    Vector3::new(0.0, 1.0, 0.0),
    Vector3::new(1.0, 0.0, 0.0),
];

/// Every number of a pose finite.
pub(crate) fn iso_finite(iso: &Isometry3<f64>) -> bool {
    iso.translation
        .vector
        .iter()
        .chain(iso.rotation.coords.iter())
        .all(|v| v.is_finite())
}

/// A rigid body's inertia tensor: its principal moments (the eigenvalues) are not negative and
/// each is at most the sum of the other two (the triangle inequality every mass distribution
/// meets: `I_x = ∫(y² + z²) dm ≤ I_y + I_z = ∫(x² + y² + 2 z²) dm`), both to a tolerance of
/// 1e-6 of the largest moment for the rounding of the figures a URDF prints. A tensor with
/// only its diagonal positive can have a negative principal moment (the simulated body then
/// gains energy and tilts at once).
fn physical_inertia(i: &Matrix3<f64>) -> bool {
    let m = i.symmetric_eigenvalues();
    let largest = m.amax();
    let tol = 1e-6 * largest;
    let sum = m[0] + m[1] + m[2];
    m.iter().all(|&e| e >= -tol && e <= sum - e + tol)
}

fn validate_link(l: &Link) -> Result<(), ModelError> {
    if !iso_finite(&l.origin) {
        return Err(ModelError::NotFinite("a joint origin"));
    }
    let far = |what, v: &Vector3<f64>| match v.amax() {
        m if m > MAX_OFFSET => Err(ModelError::TooFar {
            link: l.name.clone(),
            what,
            metres: m,
        }),
        _ => Ok(()),
    };
    far("its joint origin", &l.origin.translation.vector)?;
    if !l.mass.is_finite() || l.mass < 0.0 {
        return Err(ModelError::BadMass {
            link: l.name.clone(),
            mass: l.mass,
        });
    }
    if !l.com.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NotFinite("a centre of mass"));
    }
    far("its centre of mass", &l.com)?;
    let i = &l.inertia;
    let symmetric = (i - i.transpose()).amax() <= 1e-12 * (1.0 + i.amax());
    if !i.iter().all(|v| v.is_finite())
        || !symmetric
        || i[(0, 0)] < 0.0
        || i[(1, 1)] < 0.0
        || i[(2, 2)] < 0.0
        || !physical_inertia(i)
    {
        return Err(ModelError::BadInertia(l.name.clone()));
    }
    if let JointKind::Revolute { axis, lower, upper } = l.joint {
        if !axis.iter().all(|v| v.is_finite()) || (axis.norm() - 1.0).abs() > 1e-9 {
            return Err(ModelError::BadAxis(l.joint_name.clone()));
        }
        if !(lower <= upper) {
            return Err(ModelError::InvertedLimits {
                joint: l.joint_name.clone(),
                lower,
                upper,
            });
        }
    }
    Ok(())
}
