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
  explicitly; measured: ``implicitfast`` at 1 ms throws H6 over within 0.2 s, with or without
  force limits); ``discrete`` is implicit in position too. Under it MuJoCo's own actuator force
  clamp (``forcelimited``) acts on the start-of-step force, which carries a phantom
  ``kp * qd * dt``, and a clamped actuator loses its implicit treatment and blows up (measured:
  Tern falls at 1.95 s with servo forces read back at 1200 times its efforts).
- So the servo's torque limit is the loop's own, exact for the implicit law (``step``): the step
  is taken; every servo whose PD law at the step's end, ``kp (q_ref - q') + kd (qd_ref - qd')``
  (the torque ``discrete`` applied), lies beyond the URDF effort (times ``[servo]
  torque_scale``) is switched, for this step, from its PD actuator to a constant torque at the
  limit (``qfrc_applied``; the actuator's gains zeroed), the step taken again from the saved
  state; a clamped servo whose law comes back within the limit is released; until nothing
  changes (at most ``CLAMP_PASSES`` passes). This is the implicit PD law clamped, as rapier's
  motors solve it in gaitmix-sim; steps without a servo at its limit cost nothing extra.
- The URDF velocity limits (read from the URDF: MuJoCo's import drops them): the servo's velocity
  command, ``(kp (q_ref - q) + kd qd_ref) / (kp dt + kd)`` (the law is ``(kp dt + kd)`` times
  its difference from the step's end rate), is clamped to the limit by moving the rate target,
  before every step: the torque falls to zero as the joint reaches its limit and brakes beyond
  it, implicitly (gaitmix-sim's servo does the same).
- Elliptic friction cones (``cone = elliptic``; MuJoCo's default is pyramidal, kept as
  ``Settings.cone = "pyramidal"`` to reproduce the figures measured with it). Under the
  ``discrete`` integrator the pyramidal cone is not symmetric about the world's x-z plane:
  H6, its own mirror image, standing at rest in the walker's rest pose with its servos holding
  it, settles on 228 N under the left foot and 312 N under the right (a copy of GR1T2 made
  exactly symmetric: 255 and 280 N); the robot turned by 180 degrees about z takes the larger
  load on its left foot, turned by 90 degrees both feet carry the same. In the walk the foot on
  the world's -y side then lands early: GR1T2 on ``examples/limits75.toml`` (``[balancer] gain
  = 1.0``) stood on its swing foot alone in 1 039 ticks of planned left single support against
  361 of right, a mean |CoP - reference ZMP| of 33.1 against 22.9 mm. With the elliptic cone
  both feet carry the same load to the last bits and the two supports measure 24.2 and 23.8 mm.
- Each foot's ground reaction from a ``contact`` sensor (the subtree of the ankle-roll link
  against the floor, net force), turned into the wrench at the sole frame's origin, in the sole
  frame: what a 6-axis force/torque sensor at the sole would read.

The figures the loop measures are those of ``gaitmix sim`` (``gaitmix_sim::report::Report``):
footprint errors relative to the stance sole at the end of each step, and the unfiltered
|centre of pressure - reference ZMP| with each foot's exact centre of pressure placed on the
sole the reference planned for it; and, per joint, the steps its servo spent at the torque
limit and at the velocity limit.

What differs on hardware (``Settings``, all off by default; seeded, so a run is reproducible):

- ``sensor_delay_ms``: the controller reads sensors (feet wrenches, torso orientation and rate,
  joint angles) that many ms old, whole ticks (a real robot's bus and filters).
- ``mass_error``: each link's mass (and its inertia with it) scaled by a factor drawn uniformly
  in [1 - e, 1 + e]; the controller keeps the URDF's model.
- ``com_error_mm``: each link's centre of mass shifted by a vector drawn uniformly in the ball of
  that radius, mm.
- ``friction``: the soles' and the floor's sliding friction.
- ``seed``: the draws of the mass and CoM errors (two streams of ``numpy.random.default_rng``,
  one per error, so switching one error on or off leaves the other's draws as they were).
- ``torque_limit``: False drops the torque clamp (the servos apply their PD law unclamped), to
  compare with.
"""

from __future__ import annotations

import csv
import hashlib
import math
import time
import tomllib
import xml.etree.ElementTree as ET
from collections import deque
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
#: The torque clamp's passes over one step at most (``MujocoRobot.step``).
CLAMP_PASSES = 4


@dataclass(frozen=True)
class Settings:
    """The simulation settings a walk may vary."""

    #: Sliding friction of the soles and the floor (gaitmix sim: 1.0).
    friction: float = 1.0
    #: Contact softness, MuJoCo's default (time constant s, damping ratio).
    solref: tuple[float, float] = (0.02, 1.0)
    #: The controller reads sensors this many ms old (whole ticks).
    sensor_delay_ms: int = 0
    #: Each link's mass and inertia scaled by a seeded factor in [1 - e, 1 + e].
    mass_error: float = 0.0
    #: Each link's centre of mass shifted by a seeded vector of at most this norm, mm.
    com_error_mm: float = 0.0
    #: Seed of the mass and CoM errors.
    seed: int = 0
    #: Clamp the servo torques to the URDF efforts times ``[servo] torque_scale``.
    torque_limit: bool = True
    #: MuJoCo's friction cone, "elliptic" or "pyramidal" (MuJoCo's default; not mirror-symmetric
    #: under the ``discrete`` integrator, see the module's header; the figures measured before
    #: 2026-12-24 are the pyramidal cone's).
    cone: str = "elliptic"

    def __post_init__(self):
        if not (self.friction > 0 and math.isfinite(self.friction)):
            raise ValueError(f"friction must be positive, not {self.friction}")
        if not (isinstance(self.sensor_delay_ms, int) and 0 <= self.sensor_delay_ms <= 1000):
            raise ValueError(f"sensor_delay_ms must be a whole number of ms in [0, 1000], not {self.sensor_delay_ms}")
        if not 0.0 <= self.mass_error < 1.0:
            raise ValueError(f"mass_error must be in [0, 1), not {self.mass_error}")
        if not (0.0 <= self.com_error_mm and math.isfinite(self.com_error_mm)):
            raise ValueError(f"com_error_mm must be finite and >= 0, not {self.com_error_mm}")
        if self.cone not in ("elliptic", "pyramidal"):
            raise ValueError(f"cone must be 'elliptic' or 'pyramidal', not {self.cone!r}")


def mujoco_urdf(urdf: Path) -> Path:
    """The URDF MuJoCo is to read: ``urdf`` itself when it names no mesh, else a copy whose
    meshes are binary STL files on absolute paths (``gaitmix.export_resolved_urdf``: MuJoCo reads
    neither ``package://`` nor COLLADA), exported once into ``target/mujoco/`` beside the
    project and again when the URDF is newer than the copy."""
    text = urdf.read_text()
    if "<mesh" not in text:
        return urdf
    key = hashlib.sha1(str(urdf.resolve()).encode()).hexdigest()[:12]
    out = ROOT / "target" / "mujoco" / f"{urdf.stem}-{key}"
    done = out / urdf.name
    if not done.exists() or done.stat().st_mtime < urdf.stat().st_mtime:
        return Path(gaitmix.export_resolved_urdf(str(urdf), str(out)))
    return done


def urdf_velocity_limits(urdf: Path | str) -> dict[str, float]:
    """Each joint's ``<limit velocity>``, rad/s, infinite where the URDF gives 0 or nothing (as
    gaitmix_core::load reads it)."""
    limits = {}
    for j in ET.parse(urdf).getroot().iter("joint"):
        lim = j.find("limit")
        v = float(lim.get("velocity", 0.0)) if lim is not None else 0.0
        limits[j.get("name")] = v if v > 0 else math.inf
    return limits


def _cross(a, b) -> np.ndarray:
    """``np.cross`` of two 3-vectors, the same products and differences (bit for bit) without
    its axis bookkeeping, which cost more than the physics step in the loop below."""
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0))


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

        spec = mujoco.MjSpec.from_file(str(mujoco_urdf(robot_toml.parent / cfg["urdf"])))
        spec.compiler.fusestatic = False
        torso = spec.body(cfg["torso_link"])
        if torso is None or torso.parent.name != "world":
            raise ValueError(f"torso link {cfg['torso_link']} is not the URDF's root")
        torso.add_freejoint(name="root")
        sole_sites = []
        for s in SIDES:
            leg = cfg["legs"][s]
            if "sole_frame" in leg:
                name = leg["sole_frame"]
                body = spec.body(name)
                if body is None:
                    raise ValueError(f"sole frame {name} is not a link of the URDF")
                body.add_site(name=name)
            else:
                # sole_origin_mm: the sole frame's origin in the foot link (the child of the
                # leg's sixth joint), its axes the foot link's.
                name = f"{s}_sole"
                foot = spec.joint(leg["joints"][-1]).parent
                foot.add_site(name=name, pos=[v / 1000.0 for v in leg["sole_origin_mm"]])
            sole_sites.append(name)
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
        # Mirror-symmetric friction (see the module's header): the pyramidal cone is not.
        spec.option.cone = (mujoco.mjtCone.mjCONE_ELLIPTIC if settings.cone == "elliptic"
                            else mujoco.mjtCone.mjCONE_PYRAMIDAL)
        spec.option.gravity = [0.0, 0.0, -GRAVITY]

        self.model = model = spec.compile()
        self.data = mujoco.MjData(model)
        obj = mujoco.mjtObj
        ids = [mujoco.mj_name2id(model, obj.mjOBJ_JOINT, n) for n in self.joint_names]
        acts = [mujoco.mj_name2id(model, obj.mjOBJ_ACTUATOR, n) for n in self.joint_names]
        self._qpos = model.jnt_qposadr[ids].copy()
        self._dof = model.jnt_dofadr[ids].copy()
        self._ctrl = model.actuator_ctrladr[acts].copy()
        self._acts = np.array(acts)
        self._kp = -model.actuator_biasprm[acts, 1]
        self._kd = -model.actuator_biasprm[acts, 2]
        self._bias = model.actuator_biasprm[acts, 1:3].copy()
        #: Each joint's torque limit, N m: the URDF effort times ``[servo] torque_scale``.
        self.effort = np.array([effort[n] for n in self.joint_names])
        velocity = urdf_velocity_limits(robot_toml.parent / cfg["urdf"])
        #: Each joint's velocity limit, rad/s (the URDF's; infinite: none).
        self.velocity_limit = np.array([velocity.get(n, math.inf) for n in self.joint_names])
        self._dt = dt
        # The velocity clamp's constants (see ``step``): the PD law's denominator for the
        # velocity command over one step, and which servos have damping to clamp through.
        self._den = self._kp * dt + self._kd
        self._damped = self._kd > 0
        n = len(self.joint_names)
        self._targets, self._rates = np.zeros(n), np.zeros(n)
        #: After each step: the servo torques applied, N m; the PD law's torque before the
        #: clamp (what an unlimited servo would have applied); the joints at the torque limit
        #: (+1, -1: at +effort, -effort; 0: not); the joints whose velocity command the limit
        #: clamped.
        self.torque = np.zeros(n)
        self.demanded = np.zeros(n)
        self.clamped = np.zeros(n)
        self.velocity_clamped = np.zeros(n, dtype=bool)
        self._state_spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self._state = np.zeros(mujoco.mj_stateSize(model, self._state_spec))
        self._any_held = True  # until the first _clamp has set every servo
        self._no_signs = np.zeros(n)
        self._apply_errors(settings)
        root = mujoco.mj_name2id(model, obj.mjOBJ_JOINT, "root")
        self._free = int(model.jnt_qposadr[root])
        self._free_dof = int(model.jnt_dofadr[root])
        self._torso = mujoco.mj_name2id(model, obj.mjOBJ_BODY, cfg["torso_link"])
        self._sole = [mujoco.mj_name2id(model, obj.mjOBJ_SITE, name) for name in sole_sites]
        self._sensor = []
        for s in SIDES:
            sid = mujoco.mj_name2id(model, obj.mjOBJ_SENSOR, f"{s}_foot")
            self._sensor.append(slice(model.sensor_adr[sid], model.sensor_adr[sid] + model.sensor_dim[sid]))
        self.mass = float(model.body_subtreemass[self._torso])

    def rust_loop(self) -> "gaitmix.MujocoLoop":
        """This robot's loop stepped from Rust (``gaitmix.MujocoLoop``): the same servos,
        clamps and sensors as ``step`` and ``foot_wrench``, on this model and data in place."""
        m, d = self.model, self.data
        libs = sorted(Path(mujoco.__file__).parent.glob("libmujoco.so*"))
        if not libs:
            raise RuntimeError(f"no libmujoco.so beside {mujoco.__file__}")
        arrays = {name: getattr(d, name) for name in (
            "qpos", "qvel", "ctrl", "qfrc_applied", "xfrc_applied", "sensordata", "site_xpos",
            "site_xmat", "xpos", "xmat", "xipos",
        )}
        arrays["actuator_biasprm"] = m.actuator_biasprm
        servos = {
            "qpos": self._qpos.tolist(), "dof": self._dof.tolist(), "ctrl": self._ctrl.tolist(),
            "acts": self._acts.tolist(), "kp": self._kp.tolist(), "kd": self._kd.tolist(),
            "den": self._den.tolist(), "bias": self._bias.tolist(), "effort": self.effort.tolist(),
            "velocity_limit": self.velocity_limit.tolist(),
        }
        sites = {
            "sensor_adr": [s.start for s in self._sensor], "sole_site": list(self._sole),
            "torso": int(self._torso), "free_qpos": self._free, "free_dof": self._free_dof,
        }
        return gaitmix.MujocoLoop(
            str(libs[0]), m, d, arrays, servos, sites, self.settings.torque_limit, CLAMP_PASSES,
            int(self._state_spec), len(self._state),
        )

    def _apply_errors(self, settings: Settings) -> None:
        """Each link's mass, inertia and centre of mass off the URDF's by the seeded errors of
        ``settings`` (``mass_error``, ``com_error_mm``); the derived constants recomputed."""
        m = self.model
        bodies = [b for b in range(1, m.nbody) if m.body_mass[b] > 0]
        rng_mass = np.random.default_rng([settings.seed, 0])
        rng_com = np.random.default_rng([settings.seed, 1])
        #: Per link with mass (MuJoCo body order): the mass factor and the CoM shift, m.
        self.mass_factors = 1.0 + settings.mass_error * rng_mass.uniform(-1.0, 1.0, len(bodies))
        directions = rng_com.normal(size=(len(bodies), 3))
        directions /= np.linalg.norm(directions, axis=1, keepdims=True)
        radii = settings.com_error_mm * 1e-3 * rng_com.uniform(0.0, 1.0, len(bodies)) ** (1.0 / 3.0)
        self.com_shifts = directions * radii[:, None]
        if settings.mass_error == 0 and settings.com_error_mm == 0:
            return
        for b, f, shift in zip(bodies, self.mass_factors, self.com_shifts):
            m.body_mass[b] *= f
            m.body_inertia[b] *= f
            # body_ipos is the CoM in the body's frame; the shift is drawn in that frame.
            m.body_ipos[b] += shift
        mujoco.mj_setConst(m, self.data)

    def _clamp(self, signs: np.ndarray) -> None:
        """The servos with ``signs`` != 0 apply a constant torque ``signs * effort`` this step
        (their PD actuator's gains zeroed); the others their PD law."""
        m, d = self.model, self.data
        if not (self._any_held or signs.any()):
            return  # nothing held, nothing to hold
        held = signs != 0
        m.actuator_biasprm[self._acts, 1:3] = np.where(held[:, None], 0.0, self._bias)
        d.qfrc_applied[self._dof] = signs * self.effort
        self._any_held = bool(held.any())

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
        self._clamp(np.zeros(len(q)))
        self.command(q, np.zeros_like(q))
        mujoco.mj_forward(self.model, self.data)

    def command(self, targets: np.ndarray, rates: np.ndarray) -> None:
        """The servos' setpoints: joint targets (rad) and their rates (rad/s), gaitmix order.
        The next ``step`` holds each rate within the joint's velocity limit."""
        self._targets = np.asarray(targets, dtype=float).copy()
        self._rates = np.asarray(rates, dtype=float).copy()
        self.data.ctrl[self._ctrl] = self._targets
        self.data.ctrl[self._ctrl + 1] = self._rates

    def _pd(self) -> np.ndarray:
        """The servos' PD law at the present state, N m, gaitmix order."""
        d = self.data
        return (self._kp * (d.ctrl[self._ctrl] - d.qpos[self._qpos])
                + self._kd * (d.ctrl[self._ctrl + 1] - d.qvel[self._dof]))

    def step(self) -> None:
        """One physics step of the servos within their limits (see the module's header): the
        velocity command clamped to the velocity limit, the torque to the effort."""
        m, d = self.model, self.data
        kp, kd, den = self._kp, self._kd, self._den
        err = self._targets - d.qpos[self._qpos]
        command = (kp * err + kd * self._rates) / den
        limit = self.velocity_limit
        self.velocity_clamped = over = (np.abs(command) > limit) & self._damped
        if over.any():
            held = (den * np.clip(command, -limit, limit) - kp * err) / np.where(self._damped, kd, 1.0)
            d.ctrl[self._ctrl + 1] = np.where(over, held, self._rates)
        else:
            d.ctrl[self._ctrl + 1] = self._rates
        signs = self._no_signs
        if not self.settings.torque_limit:
            mujoco.mj_step(m, d)
            self.torque = self.demanded = self._pd()
            self.clamped = signs
            return
        mujoco.mj_getState(m, d, self._state, self._state_spec)
        for attempt in range(CLAMP_PASSES):
            if attempt > 0:
                mujoco.mj_setState(m, d, self._state, self._state_spec)
            self._clamp(signs)
            mujoco.mj_step(m, d)
            law = self._pd()
            if attempt == 0:
                self.demanded = law
            held = signs != 0
            new = np.where(held & (signs * law < self.effort), 0.0, signs)
            new = np.where(~held & (np.abs(law) > self.effort), np.sign(law), new)
            if (new == signs).all() or attempt == CLAMP_PASSES - 1:
                # Settled, or out of passes: the step stands as taken (a servo that the last
                # pass left unclamped beyond its limit shows in ``torque``).
                break
            signs = new
        self.clamped = signs
        self.torque = np.where(signs != 0, signs * self.effort, law)

    def push(self, pushes: list[tuple[np.ndarray, np.ndarray | None]]) -> None:
        """The forces on the torso for the next steps: each (force N, world frame; point m in
        the torso link's frame, or None for its centre of mass), as one wrench at the centre of
        mass (``xfrc_applied``); an empty list: none."""
        wrench = np.zeros(6)
        com = self.data.xipos[self._torso]
        for force, point in pushes:
            wrench[:3] += force
            if point is not None:
                at = self.data.xpos[self._torso] + self.torso_rotation() @ point
                wrench[3:] += _cross(at - com, force)
        self.data.xfrc_applied[self._torso] = wrench

    def q(self) -> np.ndarray:
        """Joint angles, rad, gaitmix order."""
        return self.data.qpos[self._qpos].copy()

    def applied_torque(self) -> np.ndarray:
        """The servo torques of the last step, N m, gaitmix order: the PD law at the step's end
        (under ``discrete`` MuJoCo's ``actuator_force`` is the start-of-step value), or the
        limit where the servo was clamped."""
        return self.torque.copy()

    def qd(self) -> np.ndarray:
        """Joint rates, rad/s, gaitmix order."""
        return self.data.qvel[self._dof].copy()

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
        moment = torque + _cross(point - origin, force)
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
    #: Largest |applied servo torque| / torque limit over all joints and ticks (at most 1 with
    #: the torque limit on).
    max_torque_ratio: float = 0.0
    #: Largest |PD law before the clamp| / torque limit: what an unlimited servo would apply.
    max_demanded_ratio: float = 0.0
    #: Largest |joint rate| / velocity limit over all joints and ticks.
    max_velocity_ratio: float = 0.0
    #: Per joint (gaitmix order): physics steps whose servo torque was at the torque limit.
    torque_ticks: dict[str, int] = field(default_factory=dict)
    #: Per joint: physics steps at the velocity limit (the servo's velocity command clamped to
    #: it, or the joint's rate at or beyond it).
    velocity_ticks: dict[str, int] = field(default_factory=dict)
    sim_s: float = 0.0
    wall_s: float = 0.0
    #: Footprints moved by push stepping (``push_stepping=True``): (tick time s, the footprint
    #: asked, the footprint made, each (forward mm, sideward mm, turn deg)).
    captured: list = field(default_factory=list)

    def worst_joints(self, n: int = 3) -> list[tuple[str, int, int]]:
        """The ``n`` joints that spent the most steps at a limit (torque and velocity steps
        together, ties in joint order): (name, torque steps, velocity steps); only joints that
        reached one."""
        rows = [(j, t, self.velocity_ticks.get(j, 0)) for j, t in self.torque_ticks.items()]
        rows = [r for r in rows if r[1] + r[2] > 0]
        rows.sort(key=lambda r: -(r[1] + r[2]))  # stable: joint order among ties
        return rows[:n]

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


SUPPORT_NAMES = ("both", "left", "right")


def _walk_in_rust(sim, walker, controller, tick, max_s, delay, threshold, fall_height, pushes,
                  progress, log, report: WalkReport, push_stepping: bool = False) -> WalkReport:
    """``walk``'s loop stepped from Rust (``gaitmix.MujocoLoop.run``), its figures in ``report``
    and its ticks in the CSV ``log``."""
    dt = walker.dt
    pushes = [(a, b, tuple(float(v) for v in f), None if p is None else tuple(float(v) for v in p))
              for a, b, f, p in pushes]
    start = time.perf_counter()
    r = sim.rust_loop().run(
        walker, controller, tick, int(round(max_s / dt)), delay, threshold, fall_height,
        FALL_TILT_DEG, pushes, progress=progress, log=log is not None, push_stepping=push_stepping,
    )
    report.wall_s = time.perf_counter() - start
    report.footprints = [Footprint(index=i, foot=foot, kind=kind, commanded=c, achieved=a)
                         for i, foot, kind, c, a in r["footprints"]]
    for key in ("steps", "kinds", "fell", "fell_at", "cut", "ik_failures", "min_torso_height",
                "max_tilt_deg", "max_offset", "max_torque_ratio", "max_demanded_ratio",
                "max_velocity_ratio", "sim_s"):
        setattr(report, key, r[key])
    names = sim.joint_names
    report.rejected = walker.rejected
    report.captured = list(r["captured"])
    report.torque_ticks = {n: int(c) for n, c in zip(names, r["torque_ticks"])}
    report.velocity_ticks = {n: int(c) for n, c in zip(names, r["velocity_ticks"])}
    errors = r["errors"].tolist()
    if errors:
        report.zmp_error_avg = sum(errors) / len(errors)
        report.zmp_error_p95 = percentile(errors, 0.95)
    if log is not None:
        with open(log, "w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(LOG_COLUMNS)
            for row in r["rows"]:
                k, support, rx, ry, zx, zy, *rest = row.tolist()
                zmp = ("", "") if math.isnan(zx) else (zx, zy)
                writer.writerow([f"{k * dt:.3f}", SUPPORT_NAMES[int(support)], rx, ry, *zmp, *rest])
    return report


def walk(
    scenario: gaitmix.Scenario,
    robot_toml: Path | str = H6_TOML,
    balancer: bool = True,
    settings: Settings = Settings(),
    max_s: float = 300.0,
    log: Path | str | None = None,
    progress=None,
    library: Path | str | None = None,
    engine: str = "rust",
    push_stepping: bool = False,
) -> WalkReport:
    """Plays ``scenario`` on the robot of ``robot_toml`` in MuJoCo with the gaitmix controller
    in the loop (its balancer from robot.toml ``[balancer]``; ``balancer=False``: off) and
    returns what it measured. The walk ends when the scenario has been played and the robot
    rests, at a fall, or after ``max_s`` simulated seconds. ``log``: a CSV file of every tick
    (``LOG_COLUMNS``: time s; the planned support, "left", "right" or "both"; the reference and
    the measured ZMP and the balancer's offset, m; both feet's normal forces, N; the torso's
    position, m, and tilt, degrees). ``progress(t)`` is called every simulated second.
    ``library``: the robot's pattern library (folder or file; None: the built-in H6 library).
    ``engine``: "rust" steps the loop from Rust (``gaitmix.MujocoLoop``, MuJoCo's own functions
    on its arrays in place: the physics' speed); "python", the same loop in Python, tick by tick
    through ``MujocoRobot.step`` and ``foot_wrench`` (the reference the tests compare with).
    ``push_stepping``: step to catch a push, as ``gaitmix sim --push-stepping`` does (the step
    planner moves the next footprints from the capture point of the torso's lean; the moves in
    ``WalkReport.captured``); the Rust loop only."""
    if engine not in ("rust", "python"):
        raise ValueError(f"engine: \"rust\" or \"python\", not {engine!r}")
    if push_stepping and engine != "rust":
        raise ValueError("push_stepping runs in the loop stepped from Rust (engine=\"rust\") only")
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
    names = sim.joint_names
    # The scenario's pushes (``[[push]]``): (start s, end s, force N, point m or None).
    pushes = [
        (t, t + duration, np.asarray(force, dtype=float),
         None if point is None else np.asarray(point, dtype=float) * 1e-3)
        for t, duration, force, point in scenario.pushes
    ]
    torque_ticks = np.zeros(len(names), dtype=np.int64)
    velocity_ticks = np.zeros(len(names), dtype=np.int64)
    errors: list[float] = []
    current = None  # (index, step, stance side, planned stance sole) of the step playing
    wrenches = [np.zeros(6), np.zeros(6)]  # nothing sensed before the first step
    # What the sensors read after each step, oldest first: the controller reads the one
    # ``sensor_delay_ms`` old (the oldest until there is one that old).
    delay = int(round(settings.sensor_delay_ms * 1e-3 / dt))
    if engine == "rust":
        return _walk_in_rust(sim, walker, controller, tick, max_s, delay, threshold,
                             FALL_HEIGHT * nominal_height, pushes, progress, log, report, push_stepping)
    readings = deque([(wrenches, sim.torso_quat(), sim.torso_rate(), sim.q())], maxlen=delay + 1)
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
            sensed, quat, rate, q = readings[0]
            targets, rates, status = controller.step(
                tick, sensed[0], sensed[1], torso_quat=quat, torso_rate=rate, q=q,
            )
            if status.ik_error is not None:
                report.ik_failures += 1
            sim.command(targets, rates)
            if pushes:
                t = k * dt
                sim.push([(f, p) for start, end, f, p in pushes if start <= t < end])
            sim.step()
            wrenches = [sim.foot_wrench(0), sim.foot_wrench(1)]
            readings.append((wrenches, sim.torso_quat(), sim.torso_rate(), sim.q()))
            # Ground truth against this tick's reference.
            zmp = cop_on_planned_soles(tick, wrenches, threshold)
            if zmp is not None:
                errors.append(math.hypot(zmp[0] - tick.zmp[0], zmp[1] - tick.zmp[1]))
            h, tilt = sim.torso_height(), sim.torso_tilt_deg()
            report.min_torso_height = min(report.min_torso_height, h)
            report.max_tilt_deg = max(report.max_tilt_deg, tilt)
            report.max_offset = max(report.max_offset, math.hypot(*status.offset))
            ratio = float((np.abs(sim.torque) / sim.effort).max())
            report.max_torque_ratio = max(report.max_torque_ratio, ratio)
            ratio = float((np.abs(sim.demanded) / sim.effort).max())
            report.max_demanded_ratio = max(report.max_demanded_ratio, ratio)
            qd = np.abs(sim.qd())
            report.max_velocity_ratio = max(report.max_velocity_ratio, float((qd / sim.velocity_limit).max()))
            torque_ticks += (sim.clamped != 0) | (np.abs(sim.torque) >= sim.effort)
            velocity_ticks += sim.velocity_clamped | (qd >= sim.velocity_limit)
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
    report.torque_ticks = {n: int(c) for n, c in zip(names, torque_ticks)}
    report.velocity_ticks = {n: int(c) for n, c in zip(names, velocity_ticks)}
    if errors:
        report.zmp_error_avg = sum(errors) / len(errors)
        report.zmp_error_p95 = percentile(errors, 0.95)
    return report
