//! A first `robot.toml` for a humanoid URDF (`gaitmix robot init URDF`): what can be read off the
//! URDF is read (the two six-joint leg chains, the sole frames, the load cells, the sole
//! rectangle, the stance width), the rest is guessed from the leg length and the mass (posture,
//! step limits, step timing, servo and balancer gains), and every guess is listed so a person can
//! check it. The result loads (it is checked with the project's loader before it is returned).
//!
//! How each value is found (docs/robot.md has the same, key by key):
//!
//! - **torso**: the URDF's root link;
//! - **legs**: every chain of revolute joints from the torso (through fixed joints) to a link;
//!   a leg is a chain of exactly six revolute joints whose end link (the foot) carries the
//!   lowest collision geometry of its subtree, one on each side (y > 0 left). A revolute joint
//!   below the foot is its toe;
//! - **sole frame**: a link fixed to the foot whose name contains `sole`; otherwise the centre of
//!   the bottom face of the foot's lowest collision box, as `sole_origin_mm`;
//! - **load cells**: the links fixed to the foot whose names contain `sensor` or `force`;
//! - **sole rectangle**: the extent of the foot's and toe's collision boxes at the sole plane, about
//!   the sole frame (inner: towards the other foot);
//! - **posture**: the torso `0.06 L` lower than with straight legs (`L` the hip-to-ankle length at
//!   zero angles), the stance width of the sole frames at zero angles;
//! - **limits**: forward and backward `0.3 L`, sideward `0.15 L`, turns 10 and 20 degrees;
//! - **timing**: H6's (1.2 s start and stop, 1.0 s normal, 0.2 s double support) scaled by
//!   `sqrt(L / 0.5 m)`, the swing height `0.06 L`;
//! - **servo**: H6's gains scaled by the mass (`kp = 1e5 N m/rad × m / 55 kg` for the legs);
//!   **balancer**: H6's law with the largest offset scaled by `L / 0.5 m`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::string::{String, ToString};
use std::vec::Vec;
use std::{format, vec};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// Why no robot.toml could be proposed.
#[derive(Debug)]
pub enum InitError {
    /// The URDF could not be read or parsed.
    Urdf(String),
    /// No pair of six-joint leg chains was found.
    NoLegs(String),
    /// The proposal does not load (a bug of the proposer, or a URDF the loader refuses).
    Load(gaitmix_core::load::LoadError),
}

impl core::fmt::Display for InitError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            InitError::Urdf(m) => write!(f, "URDF: {m}"),
            InitError::NoLegs(m) => write!(f, "no legs found: {m}"),
            InitError::Load(e) => write!(f, "the proposed robot.toml does not load: {e}"),
        }
    }
}

impl core::error::Error for InitError {}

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
    parent: BTreeMap<String, (String, usize)>,
    children: BTreeMap<String, Vec<usize>>,
    joints: Vec<urdf_rs::Joint>,
    robot: urdf_rs::Robot,
}

fn iso(o: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(o.xyz[0], o.xyz[1], o.xyz[2]),
        UnitQuaternion::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
    )
}

impl Tree {
    fn new(robot: urdf_rs::Robot) -> Self {
        let mut parent = BTreeMap::new();
        let mut children: BTreeMap<String, Vec<usize>> = BTreeMap::new();
        for (k, j) in robot.joints.iter().enumerate() {
            parent.insert(j.child.link.clone(), (j.parent.link.clone(), k));
            children.entry(j.parent.link.clone()).or_default().push(k);
        }
        Tree {
            links: robot.links.iter().map(|l| l.name.clone()).collect(),
            parent,
            children,
            joints: robot.joints.clone(),
            robot,
        }
    }

    fn root(&self) -> Option<&String> {
        self.links.iter().find(|l| !self.parent.contains_key(*l))
    }

    /// World pose of every link at zero joint angles, the root at the origin.
    fn zero_poses(&self) -> BTreeMap<String, Isometry3<f64>> {
        let mut out = BTreeMap::new();
        let Some(root) = self.root() else { return out };
        let mut stack = vec![(root.clone(), Isometry3::identity())];
        while let Some((l, p)) = stack.pop() {
            for &k in self.children.get(&l).map(|v| v.as_slice()).unwrap_or(&[]) {
                let j = &self.joints[k];
                stack.push((j.child.link.clone(), p * iso(&j.origin)));
            }
            out.insert(l, p);
        }
        out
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

    /// Collision boxes of `link` as (world centre, world half extents) at zero angles (boxes
    /// only; the world frame is axis-aligned with every link at zero angles in most URDFs, and a
    /// rotated box is taken by its rotated corners).
    fn boxes(&self, link: &str, pose: &Isometry3<f64>) -> Vec<([f64; 3], [f64; 3])> {
        let Some(l) = self.robot.links.iter().find(|x| x.name == link) else {
            return Vec::new();
        };
        l.collision
            .iter()
            .filter_map(|c| match &c.geometry {
                urdf_rs::Geometry::Box { size } => {
                    let p = pose * iso(&c.origin);
                    let h = [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0];
                    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
                    for sx in [-1.0, 1.0] {
                        for sy in [-1.0, 1.0] {
                            for sz in [-1.0, 1.0] {
                                let w = p * Point3::new(sx * h[0], sy * h[1], sz * h[2]);
                                for k in 0..3 {
                                    lo[k] = lo[k].min(w[k]);
                                    hi[k] = hi[k].max(w[k]);
                                }
                            }
                        }
                    }
                    Some((
                        [
                            (lo[0] + hi[0]) / 2.0,
                            (lo[1] + hi[1]) / 2.0,
                            (lo[2] + hi[2]) / 2.0,
                        ],
                        [
                            (hi[0] - lo[0]) / 2.0,
                            (hi[1] - lo[1]) / 2.0,
                            (hi[2] - lo[2]) / 2.0,
                        ],
                    ))
                }
                _ => None,
            })
            .collect()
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
}

fn mm(v: f64) -> f64 {
    (v * 1e3 * 10.0).round() / 10.0
}

/// Proposes a robot.toml for the URDF at `urdf_path` (its `urdf` key is the path relative to
/// `toml_dir`, where the robot.toml is to be written).
pub fn propose(urdf_path: &Path, toml_dir: &Path) -> Result<Proposal, InitError> {
    let text = std::fs::read_to_string(urdf_path).map_err(|e| InitError::Urdf(format!("{e}")))?;
    let robot = urdf_rs::read_from_string(&text).map_err(|e| InitError::Urdf(e.to_string()))?;
    let name = robot.name.clone();
    let tree = Tree::new(robot);
    let root = tree
        .root()
        .cloned()
        .ok_or_else(|| InitError::Urdf("no root link".into()))?;
    let poses = tree.zero_poses();
    let mut notes = vec![format!("torso_link = {root:?}: the URDF's root link")];
    // Candidate feet: links at the end of exactly six revolute joints.
    let mut legs: Vec<LegFound> = Vec::new();
    for link in &tree.links {
        let Some(chain) = tree.chain(&root, link) else {
            continue;
        };
        if chain.len() != 6 || !tree.revolute(tree.parent[link].1) {
            continue;
        }
        let pose = poses.get(link).copied().unwrap_or_else(Isometry3::identity);
        // The foot's geometry and the toe's (a revolute child of the foot).
        let mut boxes = tree.boxes(link, &pose);
        let mut toe = None;
        for &k in tree.children.get(link).map(|v| v.as_slice()).unwrap_or(&[]) {
            if tree.revolute(k) {
                let child = &tree.joints[k].child.link;
                toe = Some(tree.joints[k].name.clone());
                boxes.extend(tree.boxes(child, &poses[child]));
            }
        }
        for (l, p) in tree.fixed_below(link) {
            boxes.extend(tree.boxes(&l, &(pose * p)));
        }
        if boxes.is_empty() {
            continue;
        }
        let bottom = boxes
            .iter()
            .map(|(c, h)| c[2] - h[2])
            .fold(f64::INFINITY, f64::min);
        let at_bottom: Vec<_> = boxes
            .iter()
            .filter(|(c, h)| (c[2] - h[2] - bottom).abs() < 0.005)
            .collect();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (c, h) in &at_bottom {
            for k in 0..2 {
                lo[k] = lo[k].min(c[k] - h[k]);
                hi[k] = hi[k].max(c[k] + h[k]);
            }
        }
        let fixed = tree.fixed_below(link);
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
        let sensors = fixed
            .iter()
            .filter(|(l, _)| {
                let l = l.to_lowercase();
                l.contains("sensor") || l.contains("force")
            })
            .map(|(l, _)| l.clone())
            .collect();
        legs.push(LegFound {
            joints: chain.iter().map(|&k| tree.joints[k].name.clone()).collect(),
            foot: link.clone(),
            toe,
            sole: pose.inverse() * sole_world,
            sole_frame,
            sensors,
            extent: [hi[0] - s.x, s.x - lo[0], hi[1] - s.y, s.y - lo[1]],
        });
    }
    let world_y = |l: &LegFound| poses[&l.foot].translation.vector.y;
    let left = legs.iter().filter(|l| world_y(l) > 0.0).min_by(|a, b| {
        poses[&a.foot]
            .translation
            .vector
            .z
            .total_cmp(&poses[&b.foot].translation.vector.z)
    });
    let right = legs.iter().filter(|l| world_y(l) < 0.0).min_by(|a, b| {
        poses[&a.foot]
            .translation
            .vector
            .z
            .total_cmp(&poses[&b.foot].translation.vector.z)
    });
    let (Some(left), Some(right)) = (left, right) else {
        return Err(InitError::NoLegs(format!(
            "{} chain(s) of six revolute joints from {root} to a link with collision boxes; a leg is needed on each side (y > 0 left)",
            legs.len()
        )));
    };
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
    let torso_h = straight - 0.06 * leg_len;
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
                    "sole_origin_mm = [{}, {}, {}]   # in the foot link {}: the bottom face of its lowest collision box",
                    mm(v.x),
                    mm(v.y),
                    mm(v.z),
                    leg.foot
                );
                notes.push(format!(
                    "{side} sole: no frame named *sole* on {}; sole_origin_mm from its collision boxes",
                    leg.foot
                ));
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
            "load cells: none named *sensor* or *force* on a foot; the simulator then gives each foot a 6-axis force/torque sensor".into(),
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
    let _ = writeln!(t, "[sole]");
    let _ = writeln!(t, "front_mm = {}", mm(e[0]));
    let _ = writeln!(t, "back_mm = {}", mm(e[1]));
    let _ = writeln!(t, "inner_mm = {}", mm(e[3]));
    let _ = writeln!(t, "outer_mm = {}\n", mm(e[2]));
    notes.push(format!(
        "sole: {:.0} x {:.0} mm from the left foot's collision boxes at the sole plane",
        (e[0] + e[1]) * 1e3,
        (e[2] + e[3]) * 1e3
    ));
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
        "posture: torso {:.0} mm above the soles (0.06 L lower than straight legs), stance {:.0} mm (the sole frames at zero angles): GUESSED",
        torso_h * 1e3,
        stance * 1e3
    ));
    let _ = writeln!(t, "[limits]");
    let _ = writeln!(t, "forward_mm = {}", mm(0.3 * leg_len).round());
    let _ = writeln!(t, "backward_mm = {}", mm(0.3 * leg_len).round());
    let _ = writeln!(t, "sideward_mm = {}", mm(0.15 * leg_len).round());
    let _ = writeln!(t, "turn_deg = [10.0, 20.0]\n");
    notes.push(format!(
        "limits: {:.0} mm forward and backward (0.3 L), {:.0} mm sideward (0.15 L), turns 10/20 deg: GUESSED; `gaitmix build-patterns` shrinks the grid to what the robot can do",
        0.3 * leg_len * 1e3,
        0.15 * leg_len * 1e3
    ));
    let ms = |v: f64| (v * scale_t * 1e3 / 10.0).round() * 10.0;
    let _ = writeln!(t, "[walk]");
    let _ = writeln!(t, "start_step_ms = {:.1}", ms(1.2));
    let _ = writeln!(t, "normal_step_ms = {:.1}", ms(1.0));
    let _ = writeln!(t, "stop_step_ms = {:.1}", ms(1.2));
    let _ = writeln!(t, "double_support_ms = {:.1}", ms(0.2));
    let _ = writeln!(t, "swing_height_mm = {}", mm(0.06 * leg_len).round());
    let _ = writeln!(t, "sample_ms = 1.0\n");
    notes.push(format!(
        "timing: H6's step times x sqrt(L / 0.5 m) = x {scale_t:.2}, swing height 0.06 L: GUESSED"
    ));
    let m = mass / 55.0;
    let _ = writeln!(t, "[servo]");
    let _ = writeln!(t, "kp_leg = {:.1}", (1e5 * m).round());
    let _ = writeln!(t, "kd_leg = {:.1}", (1e3 * m).round());
    let _ = writeln!(t, "kp_other = {:.1}", (5e3 * m).round());
    let _ = writeln!(t, "kd_other = {:.1}", (50.0 * m).round());
    let _ = writeln!(t, "torque_scale = 1.0\n");
    let _ = writeln!(t, "[balancer]");
    let _ = writeln!(t, "gain = 2.0");
    let _ = writeln!(t, "max_offset_mm = {}", mm(0.03 * leg_len / 0.5).round());
    let _ = writeln!(t, "leak_s = 0.5");
    notes.push(format!(
        "servo: H6's gains x {m:.2} (the mass, {mass:.1} kg, over H6's 55 kg); balancer: H6's law, largest offset {:.0} mm: GUESSED",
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
