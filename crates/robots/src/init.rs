//! A first `robot.toml` for a humanoid URDF (`gaitmix robot init URDF`): what can be read off the
//! URDF is read (the two six-joint leg chains, the sole frames, the load cells, the sole
//! rectangle, the stance width), the rest is guessed from the leg length and the mass (posture,
//! step limits, step timing, servo and balancer gains), and every guess is listed so a person can
//! check it. The result loads (it is checked with the project's loader before it is returned).
//!
//! How each value is found (docs/robot.md has the same, key by key):
//!
//! - **torso**: the URDF's root link;
//! - **legs**: on each side (y > 0 left, at zero angles), the lowest link that ends a chain of
//!   exactly six revolute joints from the torso (through fixed joints, in any order of axes) and
//!   ends it where the side is lowest (the link, a toe of it or a link fixed to either lies
//!   within 10 mm of the side's lowest link at zero angles: not an arm, nor a toe after a
//!   five-joint leg) is the foot; a revolute joint below the foot is its toe. One pass down the
//!   link tree and one back up find them (the cost is linear in the number of links);
//! - **sole frame**: a link fixed to the foot whose name contains `sole`; otherwise the centre of
//!   the foot's lowest points (below), as `sole_origin_mm`;
//! - **load cells**: the links fixed to the foot whose names contain `sensor` or `force`, when
//!   there are at least three (fewer is a 6-axis force/torque sensor: the foot is read as one);
//! - **sole rectangle**: the extent, about the sole frame (inner: towards the other foot), of the
//!   foot's lowest points: of the geometry of the foot, its toe and the links fixed to it
//!   (collision elements, or visual ones where a link has none: boxes, cylinders, capsules,
//!   spheres, meshes), the points within 2 mm of the lowest at zero angles (box corners, sphere
//!   bottoms, each cylinder rim's lowest point, mesh vertices). Mesh files are found as ROS tools
//!   find them (`gaitmix_core::mesh::resolve`);
//! - **posture**: the torso `0.06 L` lower than with straight legs (`L` the hip-to-ankle length at
//!   zero angles), the stance width of the sole frames at zero angles; `robot init`'s search may
//!   straighten the legs and move a proposed sole frame towards the other foot
//!   ([`Choices::torso_drop`], [`Choices::sole_inset`]);
//! - **limits**: forward and backward `0.3 L`, sideward `0.15 L`, turns 10 and 20 degrees;
//! - **timing**: H6's (1.2 s start and stop, 1.0 s normal, 0.2 s double support) scaled by
//!   `sqrt(L / 0.5 m)`, the swing height `0.06 L`;
//! - **servo**: H6's gains scaled by the mass (`kp = 1e5 N m/rad × m / 55 kg` for the legs),
//!   the legs' no stiffer than the weakest leg joint's effort over 2 mrad (H6's servos reach
//!   their torque limit at 2 mrad of error; stiffer, a weak ankle saturates at every touchdown);
//!   **balancer**: H6's law with the largest offset scaled by `L / 0.5 m`.

use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::string::{String, ToString};
use std::vec::Vec;
use std::{format, vec};

use gaitmix_core::load::{LowestRect, MeshCache, Shape, contact_elements};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// Why no robot.toml could be proposed.
#[derive(Debug)]
pub enum InitError {
    /// The URDF could not be read or parsed.
    Urdf(String),
    /// No pair of six-joint leg chains was found.
    NoLegs(String),
    /// A search choice is out of its range ([`Choices`]).
    Choices(Choices),
    /// A foot's mesh file could not be found or read.
    Mesh {
        /// The link whose geometry names it.
        link: String,
        /// Why.
        source: gaitmix_core::mesh::MeshError,
    },
    /// A foot (with its toe and the links fixed to it) has no collision or visual geometry.
    NoGeometry(String),
    /// A foot's lowest points make no sole.
    NoSole {
        /// The foot link.
        link: String,
        /// What was found.
        message: String,
    },
    /// The proposal does not load (a bug of the proposer, or a URDF the loader refuses).
    Load(gaitmix_core::load::LoadError),
}

impl core::fmt::Display for InitError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            InitError::Urdf(m) => write!(f, "URDF: {m}"),
            InitError::NoLegs(m) => write!(f, "no legs found: {m}"),
            InitError::Choices(c) => write!(f, "choices out of range: {c:?}"),
            InitError::Mesh { link, source } => write!(f, "foot link `{link}`: {source}"),
            InitError::NoGeometry(l) => write!(
                f,
                "foot link `{l}` (with its toe and the links fixed to it) has no collision or visual geometry to find its sole from"
            ),
            InitError::NoSole { link, message } => {
                write!(f, "foot link `{link}`: no sole found: {message}")
            }
            InitError::Load(e) => write!(f, "the proposed robot.toml does not load: {e}"),
        }
    }
}

impl core::error::Error for InitError {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            InitError::Mesh { source, .. } => Some(source),
            InitError::Load(e) => Some(e),
            _ => None,
        }
    }
}

/// A proposed robot.toml, with what was read and what was guessed.
#[derive(Debug)]
pub struct Proposal {
    /// The robot.toml text.
    pub toml: String,
    /// One line per value, saying where it comes from.
    pub notes: Vec<String>,
    /// The loaded robot (the proposal loads).
    pub robot: gaitmix_core::load::LoadedRobot,
}

struct Tree {
    links: Vec<String>,
    /// Each link's index in `links` (and in `robot.links`).
    index: BTreeMap<String, usize>,
    parent: BTreeMap<String, (String, usize)>,
    children: BTreeMap<String, Vec<usize>>,
    joints: Vec<urdf_rs::Joint>,
    robot: urdf_rs::Robot,
    /// The URDF's path, against which mesh files are resolved.
    path: PathBuf,
    meshes: RefCell<MeshCache>,
    /// How many times the leg search has stepped onto a link ([`Tree::step`]): its cost, which
    /// [`leg_search_steps`] gives the tests that bound it.
    steps: Cell<usize>,
}

/// What one pass down the tree from the root ([`Tree::survey`]) finds of every link, by link
/// index.
struct Survey {
    /// The link's world pose at zero joint angles, the root at the origin.
    pose: Vec<Isometry3<f64>>,
    /// How many revolute (or continuous) joints lie between the root and the link.
    revolute: Vec<usize>,
    /// Per side ([`side_of`]): the least z at zero angles among the links that would make the
    /// link's foot, were it a leg's end (the link, its revolute children, and the links fixed
    /// to either, as [`find_foot`] reads them); infinite when none of them is on that side.
    foot_lowest: Vec<[f64; 2]>,
}

fn iso(o: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(o.xyz[0], o.xyz[1], o.xyz[2]),
        UnitQuaternion::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
    )
}

impl Tree {
    /// The tree of `robot`'s joints; a URDF that is not a tree of distinct link names (a link
    /// that two joints name as their child, two links of one name) is refused here, before
    /// anything walks it.
    fn new(robot: urdf_rs::Robot, path: &Path) -> Result<Self, InitError> {
        let mut index = BTreeMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if index.insert(l.name.clone(), i).is_some() {
                return Err(InitError::Urdf(format!("two links are named `{}`", l.name)));
            }
        }
        let mut parent = BTreeMap::new();
        let mut children: BTreeMap<String, Vec<usize>> = BTreeMap::new();
        for (k, j) in robot.joints.iter().enumerate() {
            if let Some((_, first)) =
                parent.insert(j.child.link.clone(), (j.parent.link.clone(), k))
            {
                return Err(InitError::Urdf(format!(
                    "link `{}` is the child of two joints, `{}` and `{}` (a URDF is a tree)",
                    j.child.link, robot.joints[first].name, j.name
                )));
            }
            children.entry(j.parent.link.clone()).or_default().push(k);
        }
        Ok(Tree {
            links: robot.links.iter().map(|l| l.name.clone()).collect(),
            index,
            parent,
            children,
            joints: robot.joints.clone(),
            robot,
            path: path.to_path_buf(),
            meshes: RefCell::new(MeshCache::default()),
            steps: Cell::new(0),
        })
    }

    /// The index of the root link: the first that is no joint's child.
    fn root(&self) -> Option<usize> {
        self.links.iter().position(|l| !self.parent.contains_key(l))
    }

    /// Counts one step of the leg search onto a link (see `steps`).
    fn step(&self) {
        self.steps.set(self.steps.get() + 1);
    }

    /// The joints whose parent is `link`, in URDF order.
    fn children_of(&self, link: &str) -> &[usize] {
        self.children.get(link).map_or(&[], |v| v.as_slice())
    }

    /// One pass down the tree from `root` (an explicit stack, each link visited once), then one
    /// back up it: every link's pose at zero angles, its count of revolute joints from the root
    /// and the lowest z of the links that would make its foot. Refuses a URDF with a joint to an
    /// undefined link or a link not connected to the root: the walk cannot place such a link.
    fn survey(&self, root: usize) -> Result<Survey, InitError> {
        let n = self.links.len();
        let mut pose: Vec<Option<Isometry3<f64>>> = vec![None; n];
        let mut revolute = vec![0; n];
        // The parent of each link and the joint to it, and the links in the order visited
        // (each after its parent).
        let mut up: Vec<Option<(usize, usize)>> = vec![None; n];
        let mut order = Vec::with_capacity(n);
        let mut stack = vec![(root, Isometry3::identity(), 0, None)];
        while let Some((l, p, r, from)) = stack.pop() {
            self.step();
            // Each link has at most one parent (`Tree::new`) and the root none, so no link is
            // reached twice; checked all the same, so that no URDF can make the walk loop.
            if pose[l].is_some() {
                return Err(InitError::Urdf(format!(
                    "link `{}` is reached twice from the root",
                    self.links[l]
                )));
            }
            pose[l] = Some(p);
            revolute[l] = r;
            up[l] = from;
            order.push(l);
            for &k in self.children_of(&self.links[l]) {
                let j = &self.joints[k];
                let Some(&c) = self.index.get(&j.child.link) else {
                    return Err(InitError::Urdf(format!(
                        "joint `{}` names the child link `{}`, which the URDF does not define",
                        j.name, j.child.link
                    )));
                };
                let r = r + usize::from(self.revolute(k));
                stack.push((c, p * iso(&j.origin), r, Some((l, k))));
            }
        }
        let pose: Vec<Isometry3<f64>> = match pose.iter().position(Option::is_none) {
            Some(l) => {
                return Err(InitError::Urdf(format!(
                    "link `{}` is not connected to the root link `{}` (a URDF is one tree)",
                    self.links[l], self.links[root]
                )));
            }
            None => pose.into_iter().flatten().collect(),
        };
        // Back up the tree (children before parents): the lowest z per side of each link with
        // the links fixed below it, and of its revolute children (toes) with theirs.
        let own = |l: usize| {
            let mut z = [f64::INFINITY; 2];
            if let Some(s) = side_of(&pose[l]) {
                z[s] = pose[l].translation.vector.z;
            }
            z
        };
        let mut fixed: Vec<[f64; 2]> = (0..n).map(own).collect();
        let mut toes = vec![[f64::INFINITY; 2]; n];
        for &l in order.iter().rev() {
            self.step();
            let Some((u, k)) = up[l] else { continue };
            let below = fixed[l];
            let into = if matches!(self.joints[k].joint_type, urdf_rs::JointType::Fixed) {
                &mut fixed[u]
            } else if self.revolute(k) {
                &mut toes[u]
            } else {
                continue;
            };
            for s in 0..2 {
                into[s] = into[s].min(below[s]);
            }
        }
        let foot_lowest = fixed
            .iter()
            .zip(&toes)
            .map(|(f, t)| [f[0].min(t[0]), f[1].min(t[1])])
            .collect();
        Ok(Survey {
            pose,
            revolute,
            foot_lowest,
        })
    }

    fn revolute(&self, k: usize) -> bool {
        matches!(
            self.joints[k].joint_type,
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous
        )
    }

    /// The revolute joints from `root` down to `link`, or None when `link` is not below it.
    fn chain(&self, root: &str, link: &str) -> Option<Vec<usize>> {
        let mut out = Vec::new();
        let mut l = link.to_string();
        while l != root {
            self.step();
            let (p, k) = self.parent.get(&l)?;
            if self.revolute(*k) {
                out.push(*k);
            }
            l = p.clone();
        }
        out.reverse();
        Some(out)
    }

    /// Links fixed to `link` (through fixed joints only), with their poses in its frame.
    fn fixed_below(&self, link: &str) -> Vec<(String, Isometry3<f64>)> {
        let mut out = Vec::new();
        let mut stack = vec![(link.to_string(), Isometry3::identity())];
        while let Some((l, p)) = stack.pop() {
            for &k in self.children.get(&l).map(|v| v.as_slice()).unwrap_or(&[]) {
                let j = &self.joints[k];
                if matches!(j.joint_type, urdf_rs::JointType::Fixed) {
                    let q = p * iso(&j.origin);
                    out.push((j.child.link.clone(), q));
                    stack.push((j.child.link.clone(), q));
                }
            }
        }
        out
    }

    /// The geometry `robot init` reads a foot's sole off: the link's collision elements, or its
    /// visual elements when it has none (the loader does the same for feet), as shapes.
    fn shapes(&self, link: &str) -> Result<Vec<(Isometry3<f64>, Shape)>, InitError> {
        let Some(l) = self.index.get(link).map(|&i| &self.robot.links[i]) else {
            return Ok(Vec::new());
        };
        let parts = contact_elements(l);
        let mut out = Vec::new();
        for (o, g) in parts {
            let shape = self
                .meshes
                .borrow_mut()
                .shape(g, &self.path)
                .map_err(|source| InitError::Mesh {
                    link: link.to_string(),
                    source,
                })?;
            out.push((iso(o), shape));
        }
        Ok(out)
    }

    /// Candidates for the lowest points of `link`'s geometry with the link at `pose` (world, zero
    /// angles), [`Shape::lowest_candidates`] of each shape.
    fn lowest_points(
        &self,
        link: &str,
        pose: &Isometry3<f64>,
    ) -> Result<Vec<Point3<f64>>, InitError> {
        Ok(self
            .shapes(link)?
            .iter()
            .flat_map(|(o, s)| s.lowest_candidates(&(pose * o)))
            .collect())
    }

    fn mass(&self) -> f64 {
        self.robot.links.iter().map(|l| l.inertial.mass.value).sum()
    }
}

struct LegFound {
    joints: Vec<String>,
    foot: String,
    toe: Option<String>,
    sole: Isometry3<f64>,
    sole_frame: Option<String>,
    sensors: Vec<String>,
    /// Sole extents about the sole frame: front, back, left, right, m.
    extent: [f64; 4],
    /// How many of the foot's lowest points make the sole.
    contacts: usize,
    /// The rectangle of those points (length, width), before the ankle's reach clips it, m.
    geometric: [f64; 2],
    /// How far from the ankle (x, y) its efforts hold the robot's weight, m.
    reach: [f64; 2],
}

/// The foot `link` at the end of the leg `chain`: its sole off its geometry and that of its toe
/// and of the links fixed to it.
fn find_foot(
    tree: &Tree,
    link: &str,
    chain: &[usize],
    poses: &BTreeMap<String, Isometry3<f64>>,
) -> Result<LegFound, InitError> {
    let pose = poses[link];
    let mut points = tree.lowest_points(link, &pose)?;
    let mut toe = None;
    for &k in tree.children.get(link).map(|v| v.as_slice()).unwrap_or(&[]) {
        if tree.revolute(k) {
            let child = &tree.joints[k].child.link;
            toe = Some(tree.joints[k].name.clone());
            points.extend(tree.lowest_points(child, &poses[child])?);
        }
    }
    let fixed = tree.fixed_below(link);
    for (l, p) in &fixed {
        points.extend(tree.lowest_points(l, &(pose * p))?);
    }
    let Some(LowestRect {
        bottom,
        mut lo,
        mut hi,
        points: contacts,
    }) = LowestRect::of(&points)
    else {
        return Err(InitError::NoGeometry(link.to_string()));
    };
    let geometric = [hi[0] - lo[0], hi[1] - lo[1]];
    // The sole the ankle can use: where its effort holds the weight (below).
    let (c, reach) = ankle_reach(tree, chain, poses);
    if geometric[0] > 0.01 && geometric[1] > 0.01 {
        let r = reach;
        for k in 0..2 {
            lo[k] = lo[k].max(c[k] - r[k]);
            hi[k] = hi[k].min(c[k] + r[k]);
        }
    }
    if !(hi[0] - lo[0] > 0.01 && hi[1] - lo[1] > 0.01) {
        return Err(InitError::NoSole {
            link: link.to_string(),
            message: format!(
                "its {contacts} lowest point(s) (within {:.0} mm of z = {:.1} mm at zero angles) span {:.1} x {:.1} mm; a sole needs at least 10 x 10 mm (is the foot level at zero angles?)",
                gaitmix_core::load::SOLE_TOLERANCE * 1e3,
                bottom * 1e3,
                (hi[0] - lo[0]) * 1e3,
                (hi[1] - lo[1]) * 1e3
            ),
        });
    }
    let sole_named = fixed
        .iter()
        .find(|(l, _)| l.to_lowercase().contains("sole"))
        .cloned();
    let (sole_world, sole_frame) = match &sole_named {
        Some((l, p)) => (pose * p, Some(l.clone())),
        None => (
            Isometry3::from_parts(
                Translation3::new((lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, bottom),
                UnitQuaternion::identity(),
            ),
            None,
        ),
    };
    let s = sole_world.translation.vector;
    let sensors: Vec<String> = fixed
        .iter()
        .filter(|(l, _)| {
            let l = l.to_lowercase();
            l.contains("sensor") || l.contains("force")
        })
        .map(|(l, _)| l.clone())
        .collect();
    Ok(LegFound {
        joints: chain.iter().map(|&k| tree.joints[k].name.clone()).collect(),
        foot: link.to_string(),
        toe,
        sole: pose.inverse() * sole_world,
        sole_frame,
        // Fewer than three load cells cannot place a centre of pressure: such frames are a
        // 6-axis force/torque sensor's, and the foot is read as one.
        sensors: if sensors.len() >= 3 {
            sensors
        } else {
            Vec::new()
        },
        extent: [hi[0] - s.x, s.x - lo[0], hi[1] - s.y, s.y - lo[1]],
        contacts,
        geometric,
        reach,
    })
}

/// The position error at which a leg servo of the proposed stiffness reaches its joint's torque
/// limit, at least: H6's (an effort of 200 N m at kp = 1e5 N m/rad), rad.
const SERVO_SATURATION_RAD: f64 = 2e-3;

/// Share of an ankle joint's effort that holds the robot's weight on the sole's edge; the
/// rest is left for the swing's dynamics and the balancer.
const ANKLE_EFFORT_SHARE: f64 = 0.8;

/// Where the ankle of the leg `chain` can hold the robot: the centre of pressure of the whole
/// weight `m g` on one foot lies at most `ANKLE_EFFORT_SHARE × effort / (m g)` from the ankle
/// axis along x for the joint whose axis is most nearly y (pitch), along y for the one most
/// nearly x (roll), among the last two. The ankle's world (x, y) at zero angles and those two
/// reaches, m; a reach is infinite without such a joint or with effort 0 (unlimited).
fn ankle_reach(
    tree: &Tree,
    chain: &[usize],
    poses: &BTreeMap<String, Isometry3<f64>>,
) -> ([f64; 2], [f64; 2]) {
    let weight = tree.mass() * gaitmix_core::GRAVITY;
    let mut centre = [0.0; 2];
    let mut reach = [f64::INFINITY; 2];
    for &k in chain.iter().rev().take(2) {
        let j = &tree.joints[k];
        let Some(frame) = poses.get(&j.child.link) else {
            continue;
        };
        let axis = frame.rotation * Vector3::from(j.axis.xyz.0);
        let effort = j.limit.effort;
        // Pitch (axis along y) limits the centre of pressure along x, roll along y.
        let along = usize::from(axis.x.abs() > axis.y.abs());
        if effort > 0.0 && weight > 0.0 {
            reach[along] = reach[along].min(ANKLE_EFFORT_SHARE * effort / weight);
        }
        centre = [frame.translation.vector.x, frame.translation.vector.y];
    }
    (centre, reach)
}

/// The side of a link at zero angles: 0 left (y > 0), 1 right (y < 0), none on the mid-plane.
fn side_of(pose: &Isometry3<f64>) -> Option<usize> {
    let y = pose.translation.vector.y;
    (y != 0.0).then_some(usize::from(y < 0.0))
}

/// How far above its side's lowest link (at zero angles) the lowest of a leg's foot links may
/// lie, m: a leg ends in a foot, and the foot is where the side is lowest. Link frames only (the
/// geometry is read later, off the foot found): a sole frame or a load cell is that low on a
/// foot that has them, the foot's own frame (its ankle) otherwise.
const FOOT_REGION_TOLERANCE: f64 = 0.01;

/// The end of a leg found by [`find_legs`]: the foot link and the revolute joints from the
/// root down to it.
type LegEnd = (String, Vec<usize>);

/// The legs' ends, left then right, or for a side why it has none: on each side, of the links
/// that end a chain of exactly six revolute joints from `root` and whose foot (the link, its
/// revolute children and the links fixed to either) reaches within [`FOOT_REGION_TOLERANCE`]
/// of the side's lowest link, the lowest (the first in URDF order of equals). An arm's six
/// joints, a toe at the end of a five-joint leg or the top of a long chain end where the side
/// is not lowest: not legs. One scan of the links (`survey` has the counts and heights), then a
/// chain built for each foot found.
fn find_legs(tree: &Tree, root: usize, survey: &Survey) -> [Result<LegEnd, InitError>; 2] {
    let z = |l: usize| survey.pose[l].translation.vector.z;
    // Each side's lowest link: the first of the least z (`total_cmp`).
    let mut lowest: [Option<usize>; 2] = [None, None];
    for l in 0..tree.links.len() {
        tree.step();
        if let Some(s) = side_of(&survey.pose[l])
            && lowest[s].is_none_or(|b| z(l).total_cmp(&z(b)).is_lt())
        {
            lowest[s] = Some(l);
        }
    }
    let mut found: [Option<usize>; 2] = [None, None];
    for (l, name) in tree.links.iter().enumerate() {
        tree.step();
        let ends_in_revolute = tree
            .parent
            .get(name)
            .is_some_and(|&(_, k)| tree.revolute(k));
        if survey.revolute[l] != 6 || !ends_in_revolute {
            continue;
        }
        let Some(side) = side_of(&survey.pose[l]) else {
            continue;
        };
        let reaches = lowest[side]
            .is_some_and(|b| survey.foot_lowest[l][side] <= z(b) + FOOT_REGION_TOLERANCE);
        if reaches && found[side].is_none_or(|f| z(l) < z(f)) {
            found[side] = Some(l);
        }
    }
    let root = &tree.links[root];
    [0, 1].map(|side| {
        found[side]
            .and_then(|l| {
                let foot = &tree.links[l];
                tree.chain(root, foot).map(|chain| (foot.clone(), chain))
            })
            .ok_or_else(|| no_leg(tree, root, lowest[side], side))
    })
}

/// How many joint names a refusal lists before it elides the middle of a long chain.
const NAMES_LISTED: usize = 12;

/// The error for a side without a leg, naming that side's `lowest` link and the revolute joints
/// above it (the middle of a long chain elided).
fn no_leg(tree: &Tree, root: &str, lowest: Option<usize>, side: usize) -> InitError {
    let name = ["left (y > 0)", "right (y < 0)"][side];
    InitError::NoLegs(match lowest.map(|l| &tree.links[l]) {
        Some(l) => {
            let joints: Vec<&str> = tree
                .chain(root, l)
                .unwrap_or_default()
                .iter()
                .map(|&k| tree.joints[k].name.as_str())
                .collect();
            let listed = if joints.len() <= NAMES_LISTED {
                joints.join(", ")
            } else {
                format!(
                    "{}, ... {} more ..., {}",
                    joints[..6].join(", "),
                    joints.len() - 9,
                    joints[joints.len() - 3..].join(", ")
                )
            };
            format!(
                "no chain of six revolute joints from {root} on the {name} side; its lowest link, `{l}`, is {} revolute joint(s) below {root} ({listed}); a leg needs six (hip, knee, ankle)",
                joints.len(),
            )
        }
        None => format!("no link on the {name} side of {root} at zero angles"),
    })
}

fn mm(v: f64) -> f64 {
    (v * 1e3 * 10.0).round() / 10.0
}

/// Proposes a robot.toml for the URDF at `urdf_path` (its `urdf` key is the path relative to
/// `toml_dir`, where the robot.toml is to be written).
pub fn propose(urdf_path: &Path, toml_dir: &Path) -> Result<Proposal, InitError> {
    propose_with(urdf_path, toml_dir, &Choices::default())
}

/// What `gaitmix robot init`'s search may change of the first guess, each as a share of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choices {
    /// The step limits as a share of the guessed ones (`0.3 L` forward and backward, `0.15 L`
    /// sideward), in (0, 1].
    pub reach: f64,
    /// A turning step's reach as a share of the step limits (robot.toml
    /// `limits.turn_forward_mm` and `turn_sideward_mm`; 1: the same, not written), in (0, 1].
    /// The turning walk displaced onto a commanded footprint (Section 6.2 with Section 5.2's
    /// mixtures) errs most at the corners of the domain; cutting its reach keeps the straight
    /// steps' limits whole.
    pub turn_reach: f64,
    /// The normal step time as a share of the guessed one (H6's 1.0 s × `sqrt(L / 0.5 m)`), in
    /// [0.3, 2].
    pub pace: f64,
    /// Double support as a share of the normal step time (guess 0.2), in [0.1, 0.45].
    pub double_support: f64,
    /// The start and stop steps as a share of the normal step time (guess 1.2), in [1, 2.5].
    pub start_stop: f64,
    /// The grid the pattern builder fitted (forward, sideward, turning stride, m): the limits
    /// are then these (times `reach`), and `[patterns] turn_stride_mm` the stride.
    pub fitted: Option<[f64; 3]>,
    /// How far the walking torso stands below straight legs, as a share of the hip-to-ankle
    /// length `L` (guess 0.06), in [0.01, 0.15]. Straighter legs lengthen the lever of the hip
    /// roll: the stance hip can then carry the pelvis further over the foot within its range.
    pub torso_drop: f64,
    /// A proposed sole frame (a foot without a `*sole*` frame) moved towards the other foot by
    /// this share of the sole's half width (guess 0), in [0, 0.8]. In single support the
    /// designed ZMP stays at the sole frame (`gaitmix_patterns::design`): moved inwards, the
    /// centre of mass sways less towards the stance foot, which a hip short of adduction needs.
    /// The rectangle itself stays where the foot is.
    pub sole_inset: f64,
}

impl Default for Choices {
    fn default() -> Self {
        Choices {
            reach: 1.0,
            turn_reach: 1.0,
            pace: 1.0,
            double_support: 0.2,
            start_stop: 1.2,
            fitted: None,
            torso_drop: 0.06,
            sole_inset: 0.0,
        }
    }
}

impl Choices {
    fn check(&self) -> Result<(), InitError> {
        let within = |v: f64, lo: f64, hi: f64| v >= lo && v <= hi;
        let fitted_ok = self
            .fitted
            .is_none_or(|f| f.iter().all(|v| v.is_finite() && *v > 0.0 && *v < 2.0));
        if within(self.reach, f64::MIN_POSITIVE, 1.0)
            && within(self.turn_reach, f64::MIN_POSITIVE, 1.0)
            && within(self.pace, 0.3, 2.0)
            && within(self.double_support, 0.1, 0.45)
            && within(self.start_stop, 1.0, 2.5)
            && within(self.torso_drop, 0.01, 0.15)
            && within(self.sole_inset, 0.0, 0.8)
            && fitted_ok
        {
            Ok(())
        } else {
            Err(InitError::Choices(*self))
        }
    }
}

/// [`propose`] with the search's `choices` in place of the first guess's.
pub fn propose_with(
    urdf_path: &Path,
    toml_dir: &Path,
    choices: &Choices,
) -> Result<Proposal, InitError> {
    choices.check()?;
    let reach = choices.reach;
    let text =
        gaitmix_core::load::read_text_at_most(urdf_path, gaitmix_core::load::MAX_URDF_BYTES as u64)
            .map_err(|e| InitError::Urdf(format!("{}: {e}", urdf_path.display())))?;
    // The loader's parse: its errors say where in the text urdf-rs's complaint is.
    let robot = gaitmix_core::load::parse_urdf(&text, urdf_path)
        .map_err(|e| InitError::Urdf(e.to_string()))?;
    let name = robot.name.clone();
    let tree = Tree::new(robot, urdf_path)?;
    let root_index = tree
        .root()
        .ok_or_else(|| InitError::Urdf("no root link".into()))?;
    let root = tree.links[root_index].clone();
    let survey = tree.survey(root_index)?;
    let poses: BTreeMap<String, Isometry3<f64>> = tree
        .links
        .iter()
        .cloned()
        .zip(survey.pose.iter().copied())
        .collect();
    let mut notes = vec![format!("torso_link = {root:?}: the URDF's root link")];
    let mut legs: Vec<LegFound> = Vec::new();
    for (side, end) in find_legs(&tree, root_index, &survey)
        .into_iter()
        .enumerate()
    {
        let (link, chain) = end?;
        let mut leg = find_foot(&tree, &link, &chain, &poses)?;
        if leg.sole_frame.is_none() && choices.sole_inset > 0.0 {
            // Towards the other foot: -y for the left foot, +y for the right one.
            let half = (leg.extent[2] + leg.extent[3]) / 2.0;
            let dy = choices.sole_inset * half * if side == 0 { -1.0 } else { 1.0 };
            let foot = poses[&leg.foot];
            let mut world = foot * leg.sole;
            world.translation.vector.y += dy;
            leg.sole = foot.inverse() * world;
            leg.extent[2] -= dy;
            leg.extent[3] += dy;
        }
        legs.push(leg);
    }
    let (left, right) = (&legs[0], &legs[1]);
    // Lengths at zero angles: a joint's frame is its child link's frame there.
    let joint_at = |name: &str| {
        tree.joints
            .iter()
            .find(|j| j.name == name)
            .and_then(|j| poses.get(&j.child.link))
            .map_or(Vector3::zeros(), |p| p.translation.vector)
    };
    let hip = joint_at(&left.joints[0]);
    let ankle = joint_at(&left.joints[4]);
    let sole_l = (poses[&left.foot] * left.sole).translation.vector;
    let sole_r = (poses[&right.foot] * right.sole).translation.vector;
    let leg_len = (hip - ankle).norm();
    let straight = -sole_l.z;
    let torso_drop = choices.torso_drop;
    let torso_h = straight - torso_drop * leg_len;
    let stance = sole_l.y - sole_r.y;
    let mass = tree.mass();
    let scale_t = (leg_len / 0.5).sqrt();
    notes.push(format!(
        "legs: {} .. {} and {} .. {} (six revolute joints each, feet {} and {})",
        left.joints[0], left.joints[5], right.joints[0], right.joints[5], left.foot, right.foot
    ));
    notes.push(format!(
        "hip-to-ankle length L = {:.1} mm, soles {:.1} mm below the torso at zero angles",
        leg_len * 1e3,
        straight * 1e3
    ));
    let mut t = String::new();
    let _ = writeln!(
        t,
        "# robot.toml proposed by `gaitmix robot init` for {name}; check every value (docs/robot.md)."
    );
    let _ = writeln!(t, "name = {name:?}");
    let rel = pathdiff(urdf_path, toml_dir);
    let _ = writeln!(t, "urdf = {rel:?}");
    let _ = writeln!(t, "torso_link = {root:?}\n");
    for (side, leg, other_sign) in [("left", left, 1.0), ("right", right, -1.0)] {
        let _ = writeln!(t, "[legs.{side}]");
        let _ = writeln!(t, "joints = {:?}", leg.joints);
        if let Some(toe) = &leg.toe {
            let _ = writeln!(t, "toe_joint = {toe:?}");
        }
        match &leg.sole_frame {
            Some(f) => {
                let _ = writeln!(t, "sole_frame = {f:?}");
            }
            None => {
                let v = leg.sole.translation.vector;
                let _ = writeln!(
                    t,
                    "sole_origin_mm = [{}, {}, {}]   # in the foot link {}: {}",
                    mm(v.x),
                    mm(v.y),
                    mm(v.z),
                    leg.foot,
                    if choices.sole_inset > 0.0 {
                        "moved inwards from the centre of its lowest points"
                    } else {
                        "the centre of its lowest points"
                    }
                );
                notes.push(if choices.sole_inset > 0.0 {
                    format!(
                        "{side} sole: no frame named *sole* on {}; PROPOSED sole_origin_mm {:.0} % of the sole's half width from the centre of its {} lowest points towards the other foot (the single-support ZMP stands there: the hips cannot carry the centre of mass over the foot's centre)",
                        leg.foot,
                        choices.sole_inset * 100.0,
                        leg.contacts
                    )
                } else {
                    format!(
                        "{side} sole: no frame named *sole* on {}; PROPOSED sole_origin_mm at the centre of its {} lowest points",
                        leg.foot, leg.contacts
                    )
                });
            }
        }
        if !leg.sensors.is_empty() {
            let _ = writeln!(t, "sensor_frames = {:?}", leg.sensors);
        }
        let _ = writeln!(t);
        let _ = other_sign;
    }
    if left.sensors.is_empty() || right.sensors.is_empty() {
        notes.push(
            "load cells: fewer than three frames named *sensor* or *force* on a foot; each foot is read as a 6-axis force/torque sensor at its sole frame".into(),
        );
    } else {
        notes.push(format!(
            "load cells: {} and {} frames named *sensor*/*force* on the feet",
            left.sensors.len(),
            right.sensors.len()
        ));
    }
    // Sole rectangle: front, back; inner = towards the other foot (right for the left foot).
    let e = left.extent;
    // A sole frame outside the rectangle of the foot's lowest points (a foot whose geometry is
    // all on its toe, say) leaves a side of the rectangle at or behind it: the loader refuses a
    // sole extent that is not positive as written (to 0.1 mm), so it is refused here, naming
    // the foot and its frame.
    if e.iter().map(|&v| mm(v)).any(|v| v.is_nan() || v <= 0.0) {
        return Err(InitError::NoSole {
            link: left.foot.clone(),
            message: format!(
                "its sole frame{} is not inside the rectangle of its {} lowest point(s) at zero angles (front {:.1}, back {:.1}, outer {:.1}, inner {:.1} mm about it); the sole frame must lie on the sole",
                left.sole_frame
                    .as_ref()
                    .map_or(String::new(), |f| format!(" `{f}`")),
                left.contacts,
                e[0] * 1e3,
                e[1] * 1e3,
                e[2] * 1e3,
                e[3] * 1e3
            ),
        });
    }
    let _ = writeln!(t, "[sole]");
    let _ = writeln!(t, "front_mm = {}", mm(e[0]));
    let _ = writeln!(t, "back_mm = {}", mm(e[1]));
    let _ = writeln!(t, "inner_mm = {}", mm(e[3]));
    let _ = writeln!(t, "outer_mm = {}\n", mm(e[2]));
    let g = left.geometric;
    let clipped = ((e[0] + e[1]) - g[0]).abs() > 1e-6 || ((e[2] + e[3]) - g[1]).abs() > 1e-6;
    notes.push(if clipped {
        format!(
            "sole: {:.0} x {:.0} mm: the left foot's lowest points span {:.0} x {:.0} mm, but its ankle holds the robot's weight with {:.0} % of its efforts only within {:.0} mm fore and aft and {:.0} mm sideways of the ankle axes (the sole frame at the centre of what is left{})",
            (e[0] + e[1]) * 1e3,
            (e[2] + e[3]) * 1e3,
            g[0] * 1e3,
            g[1] * 1e3,
            ANKLE_EFFORT_SHARE * 100.0,
            left.reach[0] * 1e3,
            left.reach[1] * 1e3,
            if left.sole_frame.is_none() && choices.sole_inset > 0.0 {
                ", then moved inwards"
            } else {
                ""
            }
        )
    } else {
        format!(
            "sole: {:.0} x {:.0} mm, the extent of the left foot's lowest points (within 2 mm of its lowest, collision geometry or else visual)",
            (e[0] + e[1]) * 1e3,
            (e[2] + e[3]) * 1e3
        )
    });
    let _ = writeln!(t, "[posture]");
    let _ = writeln!(t, "torso_height_mm = {}", mm(torso_h));
    let _ = writeln!(
        t,
        "torso_height_range_mm = [{}, {}]",
        mm(torso_h - 0.03),
        mm((torso_h + 0.03).min(straight - 0.005))
    );
    let _ = writeln!(t, "stance_width_mm = {}\n", mm(stance));
    notes.push(format!(
        "posture: torso {:.0} mm above the soles ({torso_drop:.2} L lower than straight legs), stance {:.0} mm (the sole frames at zero angles){}",
        torso_h * 1e3,
        stance * 1e3,
        if torso_drop == 0.06 { ": GUESSED" } else { "" }
    ));
    let (base_fwd, base_side) = match choices.fitted {
        Some([f, s, _]) => (f, s),
        None => (0.3 * leg_len, 0.15 * leg_len),
    };
    let (fwd, side) = (mm(reach * base_fwd).round(), mm(reach * base_side).round());
    let _ = writeln!(t, "[limits]");
    let _ = writeln!(t, "forward_mm = {fwd}");
    let _ = writeln!(t, "backward_mm = {fwd}");
    let _ = writeln!(t, "sideward_mm = {side}");
    let turn_reach = choices.turn_reach;
    let mut turn_note = None;
    if turn_reach < 1.0 {
        let _ = writeln!(t, "turn_deg = [10.0, 20.0]");
        let (tf, ts) = ((turn_reach * fwd).round(), (turn_reach * side).round());
        let _ = writeln!(
            t,
            "turn_forward_mm = {tf}   # a turning step's reach ({turn_reach:.2} of the limits above)"
        );
        let _ = writeln!(t, "turn_sideward_mm = {ts}\n");
        turn_note = Some(format!(
            "turning steps to any footprint: {tf:.0} mm forward and backward, {ts:.0} mm sideward ({turn_reach:.2} of the step limits; the turning walk's own footprints always)"
        ));
    } else {
        let _ = writeln!(t, "turn_deg = [10.0, 20.0]\n");
    }
    notes.push(if let Some([f, s, _]) = choices.fitted {
        format!(
            "limits: {fwd:.0} mm forward and backward, {side:.0} mm sideward ({reach:.2} of the grid the pattern builder fitted, {:.0} and {:.0} mm), turns 10/20 deg",
            f * 1e3,
            s * 1e3
        )
    } else if reach == 1.0 {
        format!(
            "limits: {fwd:.0} mm forward and backward (0.3 L), {side:.0} mm sideward (0.15 L), turns 10/20 deg: GUESSED; `gaitmix build-patterns` shrinks the grid to what the robot can do"
        )
    } else {
        format!(
            "limits: {fwd:.0} mm forward and backward, {side:.0} mm sideward ({reach:.2} of 0.3 L and 0.15 L), turns 10/20 deg"
        )
    });
    notes.extend(turn_note);
    let ms = |v: f64| (v * scale_t * 1e3 / 10.0).round() * 10.0;
    let (pace, ds, ss) = (choices.pace, choices.double_support, choices.start_stop);
    let _ = writeln!(t, "[walk]");
    let _ = writeln!(t, "start_step_ms = {:.1}", ms(ss * pace));
    let _ = writeln!(t, "normal_step_ms = {:.1}", ms(pace));
    let _ = writeln!(t, "stop_step_ms = {:.1}", ms(ss * pace));
    let _ = writeln!(t, "double_support_ms = {:.1}", ms(ds * pace));
    let _ = writeln!(t, "swing_height_mm = {}", mm(0.06 * leg_len).round());
    let _ = writeln!(t, "sample_ms = 1.0\n");
    notes.push(if (pace, ds, ss) == (1.0, 0.2, 1.2) {
        format!(
            "timing: H6's step times x sqrt(L / 0.5 m) = x {scale_t:.2}, swing height 0.06 L: GUESSED"
        )
    } else {
        format!(
            "timing: normal step {:.0} ms ({pace:.2} of H6's 1.0 s x sqrt(L / 0.5 m)), double support {:.0} % of it, start and stop steps {ss:.2} times it, swing height 0.06 L",
            ms(pace),
            ds * 100.0
        )
    });
    if let Some([_, _, stride]) = choices.fitted {
        let _ = writeln!(t, "[patterns]");
        let _ = writeln!(
            t,
            "turn_stride_mm = {}   # the turning stride the pattern builder fitted\n",
            mm(reach * stride).round()
        );
    }
    let m = mass / 55.0;
    // The legs' stiffness: H6's scaled by the mass, but never so stiff that a servo reaches its
    // joint's torque limit at a smaller position error than H6's do (200 N m at 1e5 N m/rad:
    // 2 mrad). Stiffer than that, the weakest joints (an ankle roll, usually) saturate at every
    // touchdown and the PD law works as a bang-bang one.
    let weakest = legs
        .iter()
        .flat_map(|l| &l.joints)
        .filter_map(|n| tree.joints.iter().find(|j| &j.name == n))
        .map(|j| j.limit.effort)
        .filter(|e| e.is_finite() && *e > 0.0)
        .fold(f64::INFINITY, f64::min);
    let kp_mass = 1e5 * m;
    let kp_leg = kp_mass.min(weakest / SERVO_SATURATION_RAD);
    let _ = writeln!(t, "[servo]");
    let _ = writeln!(t, "kp_leg = {:.1}", kp_leg.round());
    let _ = writeln!(t, "kd_leg = {:.1}", (kp_leg / 100.0).round());
    let _ = writeln!(t, "kp_other = {:.1}", (5e3 * m).round());
    let _ = writeln!(t, "kd_other = {:.1}", (50.0 * m).round());
    let _ = writeln!(t, "torque_scale = 1.0\n");
    let _ = writeln!(t, "[balancer]");
    let _ = writeln!(t, "gain = 2.0");
    let _ = writeln!(t, "max_offset_mm = {}", mm(0.03 * leg_len / 0.5).round());
    let _ = writeln!(t, "leak_s = 0.5");
    let servo = if kp_leg < kp_mass {
        format!(
            "legs' kp {kp_leg:.0} N m/rad (kd a hundredth): the weakest leg joint's effort, {weakest:.1} N m, at {:.0} mrad of error, as H6's servos reach theirs (H6's gains x {m:.2} for the mass would be {kp_mass:.0}); the other joints H6's gains x {m:.2}",
            SERVO_SATURATION_RAD * 1e3
        )
    } else {
        format!("H6's gains x {m:.2} (the mass, {mass:.1} kg, over H6's 55 kg)")
    };
    notes.push(format!(
        "servo: {servo}; balancer: H6's law, largest offset {:.0} mm: GUESSED",
        0.03 * leg_len / 0.5 * 1e3
    ));
    let robot = gaitmix_core::load::load_robot_from_str_at(&t, &text, urdf_path)
        .map_err(InitError::Load)?;
    Ok(Proposal {
        toml: t,
        notes,
        robot,
    })
}

/// The cost of the leg search on the URDF `text`, for the tests that bound it: how many times it
/// stepped onto a link (the pass down the tree and back up, the scans of the links, the chains
/// built), and the feet it found (left, right) or its error. Not an interface: [`propose`] is.
#[doc(hidden)]
pub fn leg_search_steps(text: &str) -> (usize, Result<[String; 2], InitError>) {
    let tree = match urdf_rs::read_from_string(text)
        .map_err(|e| InitError::Urdf(e.to_string()))
        .and_then(|robot| Tree::new(robot, Path::new("")))
    {
        Ok(t) => t,
        Err(e) => return (0, Err(e)),
    };
    let feet = (|| {
        let root = tree
            .root()
            .ok_or_else(|| InitError::Urdf("no root link".into()))?;
        let survey = tree.survey(root)?;
        let [left, right] = find_legs(&tree, root, &survey);
        Ok([left?.0, right?.0])
    })();
    (tree.steps.get(), feet)
}

/// `path` relative to `dir` when it lies below it, else absolute.
fn pathdiff(path: &Path, dir: &Path) -> String {
    let (p, d) = (
        std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()),
        std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf()),
    );
    p.strip_prefix(&d)
        .map(|r| r.display().to_string())
        .unwrap_or_else(|_| p.display().to_string())
}
