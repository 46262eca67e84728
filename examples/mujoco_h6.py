"""A gaitmix robot in MuJoCo, and the closed loop of the paper's Figure 8 on it.

The robot comes from the project's own files, nothing else: the URDF through MuJoCo's URDF
import, and robot.toml for the torso link, the legs' joints, the sole frames and the servo gains
(``[servo]``). The loop (``walk``) plays a scenario with ``gaitmix.Walker`` (the project's main
planner, walking pattern generator and sequence manager), gives the reference and the sensor
readings to ``gaitmix.Controller.step`` every 1 ms (the online balancer and both legs' IK, in
Rust), and sends its joint targets *and rates* to PD servos in MuJoCo.

How the model is built (``MujocoRobot``), and why each setting (MuJoCo 4.1, measured on H6):

- ``MjSpec.from_file(urdf)``; ``compiler.fusestatic = False`` keeps the URDF's mass-less sole
  frames as bodies; the torso link (the URDF root) gets a free joint, without which MuJoCo
  welds it to the world.
- The robot's geoms collide with the floor only (contype 2, conaffinity 1): the URDF's bounding
  boxes overlap their grandparents (thigh against hip-yaw link, shank against foot), and with
  self-collision on H6 is thrown over within 0.4 s. gaitmix's rapier simulation filters the
  same way.
- One ``pid`` actuator per revolute joint, ``tau = kp (q_ref - q) + kd (qd_ref - qd)`` with the
  controller's target and rate: the servo law of gaitmix-sim. Legs ``kp_leg``, ``kd_leg``, the
  other joints ``kp_other``, ``kd_other``.
- The ``discrete`` integrator at 1 ms. H6's leg servos (kp 1e5 N m/rad on links of about 1 kg)
  are far beyond the explicit stability limit of ``euler`` and ``implicitfast`` (they treat kp
  explicitly); ``discrete`` is implicit in position too. Under it MuJoCo's actuator force clamp
  acts on the start-of-step force, which carries a phantom ``kp * qd * dt``, and a clamped
  actuator loses its implicit treatment and blows up; so the model has no force limit and
  ``applied_torque`` reports the torque the servos applied, to compare with the URDF efforts.
- Each foot's ground reaction from a ``contact`` sensor (the subtree of the ankle-roll link
  against the floor, net force), turned into the wrench at the sole frame's origin, in the sole
  frame: what a 6-axis force/torque sensor at the sole would read.

The figures the loop measures are those of ``gaitmix sim`` (``gaitmix_sim::report::Report``):
footprint errors relative to the stance sole at the end of each step, and the unfiltered
|centre of pressure - reference ZMP| with each foot's exact centre of pressure placed on the
sole the reference planned for it.
"""

from __future__ import annotations

import csv
import math
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

import gaitmix

ROOT = Path(__file__).resolve().parent.parent
#: H6's robot.toml, the default robot.
H6_TOML = ROOT / "models" / "h6" / "robot.toml"
SIDES = ("left", "right")
GRAVITY = 9.81  # gaitmix_core::GRAVITY
#: A fall, as gaitmix sim counts it: the torso below this share of its nominal height...
FALL_HEIGHT = 0.8
#: ... or tilted beyond this, degrees.
FALL_TILT_DEG = 15.0
#: A foot counts as loaded above this share of the robot's weight (the controller's threshold,
#: gaitmix_core::controller::ControllerParams::for_model).
CONTACT_SHARE = 0.05


@dataclass(frozen=True)
class Settings:
    """The simulation settings a walk may vary."""

    #: Sliding friction of the soles and the floor (gaitmix sim: 1.0).
    friction: float = 1.0
    #: Contact softness, MuJoCo's default (time constant s, damping ratio).
    solref: tuple[float, float] = (0.02, 1.0)


def _yaw(rotation: np.ndarray) -> float:
    """The yaw about z of a rotation matrix (3, 3)."""
    return math.atan2(rotation[1, 0], rotation[0, 0])


def _quat_yaw(yaw: float) -> np.ndarray:
    """The quaternion (w, x, y, z) of a yaw about z."""
    return np.array([math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)])


class MujocoRobot:
    """A robot of robot.toml + URDF compiled into MuJoCo, indexed in gaitmix's joint order.

    ``joint_names`` (the order of ``gaitmix.Robot.joint_names``) maps every joint vector in
    and out of this class onto MuJoCo's qpos, qvel and controls."""

    def __init__(
        self,
        joint_names: list[str],
        robot_toml: Path | str = H6_TOML,
        settings: Settings = Settings(),
        dt: float = 1e-3,
    ):
        robot_toml = Path(robot_toml)
        with open(robot_toml, "rb") as f:
            cfg = tomllib.load(f)
        self.config = cfg
        self.settings = settings
        # Without a [servo] section, gaitmix_core::servo::ServoGains::default.
        servo = cfg.get("servo", {})
        gains_leg = (servo.get("kp_leg", 1e5), servo.get("kd_leg", 1e3))
        gains_other = (servo.get("kp_other", 5e3), servo.get("kd_other", 50.0))
        torque_scale = servo.get("torque_scale", 1.0)
        legs = {s: list(cfg["legs"][s]["joints"]) for s in SIDES}
        leg_joints = {j for s in SIDES for j in legs[s]}

        spec = mujoco.MjSpec.from_file(str(robot_toml.parent / cfg["urdf"]))
        spec.compiler.fusestatic = False
        torso = spec.body(cfg["torso_link"])
        if torso is None or torso.parent.name != "world":
            raise ValueError(f"torso link {cfg['torso_link']} is not the URDF's root")
        torso.add_freejoint(name="root")
        for s in SIDES:
            name = cfg["legs"][s]["sole_frame"]
            body = spec.body(name)
            if body is None:
                raise ValueError(f"sole frame {name} is not a link of the URDF")
            body.add_site(name=name)
        for g in spec.geoms:
            g.friction = [settings.friction, 0.005, 0.0001]
            g.solref = list(settings.solref)
            g.contype, g.conaffinity = 2, 1
        floor = spec.worldbody.add_geom(
            name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[50, 50, 0.1],
            friction=[settings.friction, 0.005, 0.0001], solref=list(settings.solref),
        )
        floor.contype, floor.conaffinity = 1, 2
        hinges = {j.name for j in spec.joints if j.type == mujoco.mjtJoint.mjJNT_HINGE}
        if hinges != set(joint_names):
            raise ValueError(f"the URDF's hinges in MuJoCo differ from the joint vector: {sorted(hinges ^ set(joint_names))}")
        self.joint_names = list(joint_names)
        effort = {}
        for name in self.joint_names:
            j = spec.joint(name)
            kp, kd = gains_leg if name in leg_joints else gains_other
            a = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            a.set_to_pid(kp=kp, kv=kd)
            # The URDF effort arrives as the joint's actuator force range: kept as a figure to
            # compare with, not as a clamp (see the module's header).
            effort[name] = float(j.actfrcrange[1]) * torque_scale
            j.actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE
        fields = sum(1 << int(f) for f in (
            mujoco.mjtConDataField.mjCONDATA_FOUND, mujoco.mjtConDataField.mjCONDATA_FORCE,
            mujoco.mjtConDataField.mjCONDATA_TORQUE, mujoco.mjtConDataField.mjCONDATA_POS,
        ))
        for s in SIDES:
            ankle_roll = spec.joint(legs[s][-1]).parent.name
            sensor = spec.add_sensor(name=f"{s}_foot", type=mujoco.mjtSensor.mjSENS_CONTACT)
            sensor.objtype, sensor.objname = mujoco.mjtObj.mjOBJ_XBODY, ankle_roll  # the foot's subtree
            sensor.reftype, sensor.refname = mujoco.mjtObj.mjOBJ_GEOM, "floor"
            # data: found, force, torque, position; one reduced contact: the net force.
            sensor.intprm = [fields, 3, 1, *([0] * (len(sensor.intprm) - 3))]
        spec.option.timestep = dt
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_DISCRETE
        spec.option.gravity = [0.0, 0.0, -GRAVITY]

        self.model = model = spec.compile()
        self.data = mujoco.MjData(model)
        obj = mujoco.mjtObj
        ids = [mujoco.mj_name2id(model, obj.mjOBJ_JOINT, n) for n in self.joint_names]
        acts = [mujoco.mj_name2id(model, obj.mjOBJ_ACTUATOR, n) for n in self.joint_names]
        self._qpos = model.jnt_qposadr[ids].copy()
        self._dof = model.jnt_dofadr[ids].copy()
        self._ctrl = model.actuator_ctrladr[acts].copy()
        self._kp = -model.actuator_biasprm[acts, 1]
        self._kd = -model.actuator_biasprm[acts, 2]
        self.effort = np.array([effort[n] for n in self.joint_names])
        root = mujoco.mj_name2id(model, obj.mjOBJ_JOINT, "root")
        self._free = int(model.jnt_qposadr[root])
        self._free_dof = int(model.jnt_dofadr[root])
        self._torso = mujoco.mj_name2id(model, obj.mjOBJ_BODY, cfg["torso_link"])
        self._sole = [mujoco.mj_name2id(model, obj.mjOBJ_SITE, cfg["legs"][s]["sole_frame"]) for s in SIDES]
        self._sensor = []
        for s in SIDES:
            sid = mujoco.mj_name2id(model, obj.mjOBJ_SENSOR, f"{s}_foot")
            self._sensor.append(slice(model.sensor_adr[sid], model.sensor_adr[sid] + model.sensor_dim[sid]))
        self.mass = float(model.body_subtreemass[self._torso])

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return float(self.data.time)

    def set_rest(self, torso: tuple[float, float, float, float], q: np.ndarray) -> None:
        """The robot at rest with its torso at ``torso`` (x, y, z, yaw: a level pose) and its
        joints at ``q`` (gaitmix joint order), servos holding that posture."""
        mujoco.mj_resetData(self.model, self.data)
        x, y, z, yaw = torso
        self.data.qpos[self._free:self._free + 3] = (x, y, z)
        self.data.qpos[self._free + 3:self._free + 7] = _quat_yaw(yaw)
        self.data.qpos[self._qpos] = q
        self.command(q, np.zeros_like(q))
        mujoco.mj_forward(self.model, self.data)

    def command(self, targets: np.ndarray, rates: np.ndarray) -> None:
        """The servos' setpoints: joint targets (rad) and their rates (rad/s), gaitmix order."""
        self.data.ctrl[self._ctrl] = targets
        self.data.ctrl[self._ctrl + 1] = rates

    def step(self) -> None:
        """One physics step."""
        mujoco.mj_step(self.model, self.data)

    def q(self) -> np.ndarray:
        """Joint angles, rad, gaitmix order."""
        return self.data.qpos[self._qpos].copy()

    def applied_torque(self) -> np.ndarray:
        """The servo torques of the last step, N m, gaitmix order: the PD law at the step's end
        (under ``discrete`` MuJoCo's ``actuator_force`` is the start-of-step value)."""
        d = self.data
        return (self._kp * (d.ctrl[self._ctrl] - d.qpos[self._qpos])
                + self._kd * (d.ctrl[self._ctrl + 1] - d.qvel[self._dof]))

    def torso_rotation(self) -> np.ndarray:
        """The torso's rotation matrix (3, 3), world frame."""
        return self.data.xmat[self._torso].reshape(3, 3)

    def torso_quat(self) -> tuple[float, float, float, float]:
        """The torso's orientation (w, x, y, z): what an IMU on it reads."""
        return tuple(float(v) for v in self.data.qpos[self._free + 3:self._free + 7])

    def torso_rate(self) -> tuple[float, float, float]:
        """The torso's angular velocity, world frame, rad/s (the free joint's is in the body
        frame)."""
        w = self.torso_rotation() @ self.data.qvel[self._free_dof + 3:self._free_dof + 6]
        return (float(w[0]), float(w[1]), float(w[2]))

    def torso_position(self) -> np.ndarray:
        """The torso link's origin, world frame, m."""
        return self.data.xpos[self._torso].copy()

    def torso_height(self) -> float:
        """Height of the torso link's origin above the floor, m."""
        return float(self.data.xpos[self._torso][2])

    def torso_tilt_deg(self) -> float:
        """Angle between the torso's z axis and the vertical, degrees."""
        return math.degrees(math.acos(min(1.0, max(-1.0, self.torso_rotation()[2, 2]))))

    def sole_frame(self, side: int) -> tuple[np.ndarray, np.ndarray]:
        """The sole frame of foot ``side`` (0 left, 1 right): its origin (3,) and rotation
        matrix (3, 3), world frame."""
        return self.data.site_xpos[self._sole[side]].copy(), self.data.site_xmat[self._sole[side]].reshape(3, 3).copy()

    def sole_pose(self, side: int) -> tuple[float, float, float]:
        """The sole frame of foot ``side`` (0 left, 1 right) on the ground: x, y (m), yaw (rad)."""
        p, r = self.sole_frame(side)
        return (float(p[0]), float(p[1]), _yaw(r))

    def foot_wrench(self, side: int) -> np.ndarray:
        """The ground's force and moment on foot ``side`` (0 left, 1 right) at its sole frame's
        origin, in the sole frame: (fx, fy, fz, mx, my, mz), N and N m. Its centre of pressure
        on the sole plane is (-my / fz, mx / fz), as gaitmix_core::sole::foot_pressure reads it.

        The contact sensor gives the foot's push on the floor (net force and torque about a point
        of the contacts), world frame: negated, moved to the sole origin, rotated into the sole."""
        v = self.data.sensordata[self._sensor[side]]
        if v[0] <= 0:
            return np.zeros(6)
        force, torque, point = -v[1:4], -v[4:7], v[7:10]
        origin, r = self.sole_frame(side)
        moment = torque + np.cross(point - origin, force)
        return np.concatenate([r.T @ force, r.T @ moment])


@dataclass
class Footprint:
    """One step's commanded and achieved landing, both relative to the stance sole."""

    index: int
    foot: str
    kind: str
    #: Commanded: the landing relative to the planned stance sole, (x m, y m, yaw rad).
    commanded: tuple[float, float, float]
    #: Achieved: the simulated swing sole relative to the simulated stance sole at the step's end.
    achieved: tuple[float, float, float]

    @property
    def error_m(self) -> float:
        """Position error, m."""
        return math.hypot(self.commanded[0] - self.achieved[0], self.commanded[1] - self.achieved[1])

    @property
    def yaw_error_rad(self) -> float:
        """Yaw error, rad."""
        d = self.commanded[2] - self.achieved[2]
        return abs(math.atan2(math.sin(d), math.cos(d)))


@dataclass
class WalkReport:
    """What one walk in MuJoCo measured (the figures of ``gaitmix sim``)."""

    steps: int = 0
    kinds: list[str] = field(default_factory=list)
    fell: bool = False
    fell_at: float | None = None
    #: True when the walk stopped at its time limit before the scenario was played.
    cut: bool = True
    footprints: list[Footprint] = field(default_factory=list)
    rejected: list = field(default_factory=list)
    #: Mean |centre of pressure - reference ZMP| over the ticks with a loaded foot, m,
    #: unfiltered, each foot's centre of pressure placed on its planned sole.
    zmp_error_avg: float = 0.0
    #: 95th percentile of the same (nearest rank), m.
    zmp_error_p95: float = 0.0
    ik_failures: int = 0
    min_torso_height: float = math.inf
    max_tilt_deg: float = 0.0
    #: Largest |torso offset| of the balancer, m.
    max_offset: float = 0.0
    #: Largest |applied servo torque| / URDF effort over all joints and ticks.
    max_torque_ratio: float = 0.0
    sim_s: float = 0.0
    wall_s: float = 0.0

    @property
    def max_footprint_error(self) -> float:
        """Largest footprint position error relative to the stance sole, m."""
        return max((f.error_m for f in self.footprints), default=0.0)

    @property
    def max_footprint_yaw_error(self) -> float:
        """Largest footprint yaw error relative to the stance sole, rad."""
        return max((f.yaw_error_rad for f in self.footprints), default=0.0)

    @property
    def wall_per_sim_s(self) -> float:
        """Wall-clock seconds per simulated second."""
        return self.wall_s / self.sim_s if self.sim_s > 0 else 0.0


def percentile(values: list[float], q: float) -> float:
    """The ``q``-quantile (0..1) by nearest rank, as gaitmix_sim::report::percentile."""
    if not values:
        return 0.0
    v = sorted(values)
    rank = math.ceil(min(max(q, 0.0), 1.0) * len(v))
    return v[min(max(rank, 1), len(v)) - 1]


def _relative(base: tuple[float, float, float], pose: tuple[float, float, float]) -> tuple[float, float, float]:
    """``pose`` (x, y, yaw) seen from ``base``."""
    c, s = math.cos(base[2]), math.sin(base[2])
    dx, dy = pose[0] - base[0], pose[1] - base[1]
    d = pose[2] - base[2]
    return (c * dx + s * dy, -s * dx + c * dy, math.atan2(math.sin(d), math.cos(d)))


def cop_on_planned_soles(tick: gaitmix.Tick, wrenches: list[np.ndarray], threshold_n: float):
    """The measured ZMP in the reference's frame (gaitmix_core::sole::cop_on_planned_soles):
    each foot loaded above ``threshold_n`` contributes its centre of pressure (in its sole frame)
    placed on the sole ``tick`` planned for it, weighted by its normal force; None when no foot
    is loaded."""
    x = y = total = 0.0
    for sole, w in zip((tick.left, tick.right), wrenches):
        fz = w[2]
        if not fz > threshold_n:
            continue
        cx, cy = -w[4] / fz, w[3] / fz
        c, s = math.cos(sole[3]), math.sin(sole[3])
        x += fz * (sole[0] + c * cx - s * cy)
        y += fz * (sole[1] + s * cx + c * cy)
        total += fz
    return (x / total, y / total) if total > 0 else None


LOG_COLUMNS = [
    "t", "support", "zmp_ref_x", "zmp_ref_y", "zmp_x", "zmp_y", "offset_x", "offset_y",
    "left_fz", "right_fz", "torso_x", "torso_y", "torso_z", "tilt_deg",
]


def walk(
    scenario: gaitmix.Scenario,
    robot_toml: Path | str = H6_TOML,
    balancer: bool = True,
    settings: Settings = Settings(),
    max_s: float = 300.0,
    log: Path | str | None = None,
    progress=None,
    library: Path | str | None = None,
) -> WalkReport:
    """Plays ``scenario`` on the robot of ``robot_toml`` in MuJoCo with the gaitmix controller
    in the loop (its balancer from robot.toml ``[balancer]``; ``balancer=False``: off) and
    returns what it measured. The walk ends when the scenario has been played and the robot
    rests, at a fall, or after ``max_s`` simulated seconds. ``log``: a CSV file of every tick
    (``LOG_COLUMNS``: time s; the planned support, "left", "right" or "both"; the reference and
    the measured ZMP and the balancer's offset, m; both feet's normal forces, N; the torso's
    position, m, and tilt, degrees). ``progress(t)`` is called every simulated second.
    ``library``: the robot's pattern library (folder or file; None: the built-in H6 library)."""
    robot = gaitmix.Robot(robot_toml)
    walker = gaitmix.Walker(robot, library=library, scenario=scenario)
    dt = walker.dt
    sim = MujocoRobot(robot.joint_names, robot_toml, settings, dt)
    # The robot starts in the walker's rest pose.
    tick = walker.tick()
    q0 = robot.legs_ik(tick.torso, tick.left, tick.right)
    sim.set_rest(tick.torso, q0)
    controller = gaitmix.Controller(robot, q0=q0, dt=dt, balancer=balancer)
    threshold = CONTACT_SHARE * robot.mass * GRAVITY
    nominal_height = robot.torso_height

    report = WalkReport()
    errors: list[float] = []
    current = None  # (index, step, stance side, planned stance sole) of the step playing
    wrenches = [np.zeros(6), np.zeros(6)]  # nothing sensed before the first step
    writer = None
    log_file = open(log, "w", newline="") if log is not None else None
    if log_file is not None:
        writer = csv.writer(log_file)
        writer.writerow(LOG_COLUMNS)
    start = time.perf_counter()
    try:
        for k in range(int(round(max_s / dt))):
            if k > 0:
                tick = walker.tick()
            # A step ended: where the swing sole landed, relative to the stance sole.
            if tick.step_started or (tick.kind is None and current is not None):
                if current is not None:
                    index, step, stance, planned_stance = current
                    swing = 1 - stance
                    report.footprints.append(Footprint(
                        index=index, foot=step.foot, kind=step.kind,
                        commanded=_relative(planned_stance, step.landing),
                        achieved=_relative(sim.sole_pose(stance), sim.sole_pose(swing)),
                    ))
                    current = None
                if tick.step_started and walker.current is not None:
                    step = walker.current
                    report.steps += 1
                    report.kinds.append(step.kind + ("*" if tick.stopping else ""))
                    stance = 1 if step.foot == "left" else 0
                    sole = (tick.left, tick.right)[stance]
                    current = (report.steps, step, stance, (sole[0], sole[1], sole[3]))
            targets, rates, status = controller.step(
                tick, wrenches[0], wrenches[1], torso_quat=sim.torso_quat(),
                torso_rate=sim.torso_rate(), q=sim.q(),
            )
            if status.ik_error is not None:
                report.ik_failures += 1
            sim.command(targets, rates)
            sim.step()
            wrenches = [sim.foot_wrench(0), sim.foot_wrench(1)]
            # Ground truth against this tick's reference.
            zmp = cop_on_planned_soles(tick, wrenches, threshold)
            if zmp is not None:
                errors.append(math.hypot(zmp[0] - tick.zmp[0], zmp[1] - tick.zmp[1]))
            h, tilt = sim.torso_height(), sim.torso_tilt_deg()
            report.min_torso_height = min(report.min_torso_height, h)
            report.max_tilt_deg = max(report.max_tilt_deg, tilt)
            report.max_offset = max(report.max_offset, math.hypot(*status.offset))
            ratio = float(np.max(np.abs(sim.applied_torque()) / sim.effort))
            report.max_torque_ratio = max(report.max_torque_ratio, ratio)
            report.sim_s = (k + 1) * dt
            if writer is not None:
                support = "right" if tick.left[2] > 0 else "left" if tick.right[2] > 0 else "both"
                writer.writerow([
                    f"{k * dt:.3f}", support, *tick.zmp, *(zmp if zmp is not None else ("", "")), *status.offset,
                    wrenches[0][2], wrenches[1][2], *sim.torso_position(), tilt,
                ])
            if progress is not None and k % 1000 == 0:
                progress(k * dt)
            if h < FALL_HEIGHT * nominal_height or tilt > FALL_TILT_DEG:
                report.fell, report.fell_at, report.cut = True, k * dt, False
                break
            if walker.finished and current is None:
                report.cut = False
                break
    finally:
        if log_file is not None:
            log_file.close()
    report.wall_s = time.perf_counter() - start
    report.rejected = walker.rejected
    if errors:
        report.zmp_error_avg = sum(errors) / len(errors)
        report.zmp_error_p95 = percentile(errors, 0.95)
    return report
