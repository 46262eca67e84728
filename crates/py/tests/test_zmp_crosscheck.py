"""The whole-body ZMP of an exported walk, cross-checked by another multibody library.

`gaitmix run SCENARIO --export walk.csv` prints its own whole-body ZMP error: the ZMP of the
motion by Eq. (1)-(2) of the paper (crates/core/src/zmp.rs: every link's CoM and orientation
from forward kinematics, central differences of those at 1 ms), against the reference ZMP. Here
the same motion, read back from the CSV, goes through MuJoCo's inverse dynamics instead, on H6
compiled by MuJoCo's own URDF import:

- qpos from each row (the free joint from ``base_*``, the hinges by name); qvel and qacc by
  central differences of the positions in joint space, ``mj_differentiatePos`` between
  neighbouring rows (for the free joint: the linear velocity in the world frame, the angular
  velocity in the body frame from the quaternions), ``qvel_k = (v_{k-1/2} + v_{k+1/2}) / 2``,
  ``qacc_k = (v_{k+1/2} - v_{k-1/2}) / dt``;
- ``mj_inverse`` with every constraint (contacts, joint limits) disabled and no passive forces
  (the URDF has no ``<dynamics>``: no damping, friction loss, armature or springs; zeroed all the
  same): ``qfrc_inverse`` is then the external generalized force the motion needs, and with
  the feet as the only support the free joint's six components are the ground reaction.
- MuJoCo's conventions, from its source and documentation (``doc/overview.rst``, "Floating
  objects": the free joint's linear velocity is in the global frame, its angular velocity in
  the local body frame, and accelerations are in the same space as the velocities;
  ``mj_comPos`` in ``src/engine/engine_core_smooth.c``: the translational dofs move along the
  world axes, the rotational ones turn about the body's own axes, the columns of ``xmat``,
  through the joint's anchor, which for a free joint is the body frame's origin, ``qpos[0:3]``):
  the dual force ``qfrc_inverse[0:3]`` is the force F in the world frame and
  ``qfrc_inverse[3:6]`` the moment about the base origin b in the body frame, so the moment
  about the world origin is ``M_O = R tau + b x F``
  (``test_the_free_joint_force_is_the_wrench_in_mujocos_frames`` checks this reading against
  a known wrench through MuJoCo's forward dynamics).
- The ZMP p = (p_x, p_y, 0) is where the ground reaction's horizontal moment vanishes:
  ``M_O = p x F + (0, 0, M_z)``, whose x and y rows give ``p_x = -M_Oy / F_z``,
  ``p_y = M_Ox / F_z``.

What the two computations share is the motion (the CSV's base pose and joint angles, the same
numbers gaitmix's evaluation uses: shortest round-trip decimals) and the URDF. What differs:
the multibody code (MuJoCo's recursive Newton-Euler with its composite inertias against the
link-by-link sums of Eq. (1)); the URDF parser (masses, CoMs, inertias: the total mass agrees to
1e-12, and H6's and Tern's inertias are diagonal, so MuJoCo's diagonalization of them is exact); and the
derivative scheme (joint-space differences propagated through MuJoCo's kinematics against
differences of each link's CoM position and orientation). For the same sampled motion both are
exact but for the derivative scheme: each is a second-order central difference, off the
continuous motion's ZMP by O(dt^2). The bound of the agreement is that truncation, estimated on
the walk itself rather than fixed in advance: MuJoCo's ZMP again from every other row
(dt = 2 ms) lies ``D`` from the 1 ms one at the same samples. At second order ``D`` is three
times MuJoCo's own 1 ms truncation, so two second-order schemes agree within ``D`` at each
sample as long as gaitmix's truncation is at most twice MuJoCo's, and their mean and largest
errors within the mean and the largest ``D``; plus half a unit in the last digit of the
printed figures (6 decimals of mm).

Measured (MuJoCo 4.1.0): on forward.toml mean D 3.4 um (median 0.2 um), largest 34 um (at the
same phase of successive steps); on random_walk.toml 4.8 um and 132 um; on
random_paced_walk.toml (the same kind of walk, a step time of 600-1400 ms each, mixed from the
pace families) 4.8 um and 203 um. MuJoCo and gaitmix agree far closer than that, to about 1 nm
on the mean error and 25 nm on the largest (the paced walk's): the two
schemes' own difference (on forward.toml, Eq. (1) with gaitmix's link-wise differences on
MuJoCo's kinematics lies 4 nm from mj_inverse on average, 18 nm at most). A wrong frame or
sign is far beyond the bound: with Eq. (1) on MuJoCo's kinematics, dropping the bodies'
angular momentum rates (the I w-dot terms of Eq. (2)) moves forward.toml's mean error by
0.21 mm, flipping their sign (as Eq. (2) is printed) by 0.53 mm. The gyroscopic term w x I w,
which the paper omits, moves the mean by only 0.5 um: within D, so this test does not decide
it (the measured agreement does). A fixed bound such as 0.1 mm would be half the figure being
checked.

The walks also keep the paper's figure by MuJoCo's count: the mean whole-body ZMP error at most
0.6 mm, and no sample beyond 3 mm.
"""

import os
import re
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import mujoco
import numpy as np
import pytest

import gaitmix

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "examples"))
import mujoco_h6  # noqa: E402

#: The export's sample period, s.
DT = 1e-3
#: Half a unit in the last printed digit of gaitmix's figures (6 decimals of mm), m.
PRINTED = 0.5e-9
#: The paper's figure: mean whole-body ZMP error at most this, m ...
PAPER_MEAN = 0.6e-3
#: ... and no sample beyond this, m.
PAPER_MAX = 3e-3
#: gaitmix's summary line of `gaitmix run`.
SUMMARY = re.compile(
    r"whole-body ZMP error over (\d+) samples: "
    r"average ([\d.]+) mm \(x ([\d.]+), y ([\d.]+)\), max ([\d.]+) mm"
)


def _exe() -> Path:
    """The CLI of this checkout: the one scripts/test.sh's `cargo test` built (GAITMIX_EXE), or
    built here."""
    if "GAITMIX_EXE" in os.environ:
        return Path(os.environ["GAITMIX_EXE"])
    subprocess.run(["cargo", "build", "--release", "--locked", "-q", "-p", "gaitmix"], cwd=ROOT, check=True)
    return ROOT / "target/release/gaitmix"


#: The robots of the walks checked: robot.toml and library folder (None: the built-in H6).
ROBOTS = {
    "h6": (mujoco_h6.H6_TOML, None),
    "tern": (ROOT / "models" / "tern" / "robot.toml", ROOT / "patterns" / "tern"),
}


def inverse_model(robot_toml: Path) -> mujoco.MjModel:
    """The robot of ``robot_toml`` in MuJoCo for inverse dynamics: the URDF through MuJoCo's
    import (as examples/mujoco_h6.py reads it), a free joint on the torso link, no actuator, no
    constraint, no passive force."""
    with open(robot_toml, "rb") as f:
        cfg = tomllib.load(f)
    spec = mujoco.MjSpec.from_file(str(mujoco_h6.mujoco_urdf(Path(robot_toml).parent / cfg["urdf"])))
    spec.compiler.fusestatic = False
    torso = spec.body(cfg["torso_link"])
    assert torso.parent.name == "world", "the torso link is the URDF's root"
    torso.add_freejoint(name="root")
    spec.option.gravity = [0.0, 0.0, -mujoco_h6.GRAVITY]  # gaitmix_core::GRAVITY
    m = spec.compile()
    off = mujoco.mjtDisableBit
    m.opt.disableflags |= int(off.mjDSBL_CONSTRAINT) | int(off.mjDSBL_CONTACT)
    m.dof_damping[:] = 0.0
    m.dof_armature[:] = 0.0
    m.dof_frictionloss[:] = 0.0
    m.jnt_stiffness[:] = 0.0
    assert m.nu == 0 and m.neq == 0
    root = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "root")
    assert m.jnt_type[root] == mujoco.mjtJoint.mjJNT_FREE
    assert m.jnt_qposadr[root] == 0 and m.jnt_dofadr[root] == 0, "the free joint comes first"
    # The same robot as gaitmix's: the URDF's mass, read by MuJoCo's parser.
    mass = gaitmix.Robot(robot_toml).mass
    assert m.body_subtreemass[m.jnt_bodyid[root]] == pytest.approx(mass, rel=1e-12)
    return m


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    """H6 in MuJoCo for inverse dynamics (:func:`inverse_model`)."""
    return inverse_model(mujoco_h6.H6_TOML)


def ground_wrench(qfrc: np.ndarray, base: np.ndarray, quat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The free joint's generalized forces ``qfrc`` (n, 6), at base positions ``base`` (n, 3) and
    orientations ``quat`` (n, 4; w, x, y, z), as world-frame forces F and moments M_O about the
    world origin: F = qfrc[:, 0:3] (world frame), M_O = R qfrc[:, 3:6] + b x F (the rotational
    part is the moment about the base origin b in the body frame)."""
    n = len(qfrc)
    rot = np.zeros((n, 9))
    for k in range(n):
        mujoco.mju_quat2Mat(rot[k], quat[k])
    force = qfrc[:, 0:3]
    moment = np.einsum("nij,nj->ni", rot.reshape(n, 3, 3), qfrc[:, 3:6]) + np.cross(base, force)
    return force, moment


def zmp_of_wrench(force: np.ndarray, moment: np.ndarray) -> np.ndarray:
    """The point of the floor z = 0 where the horizontal moment of the wrench (F, M_O about the
    world origin) vanishes: M_O = p x F + (0, 0, M_z) gives p_x = -M_Oy / F_z, p_y = M_Ox / F_z."""
    return np.stack([-moment[:, 1] / force[:, 2], moment[:, 0] / force[:, 2]], axis=1)


def mujoco_zmp(m: mujoco.MjModel, qpos: np.ndarray, dt: float) -> np.ndarray:
    """The whole-body ZMP by MuJoCo's inverse dynamics at the interior samples of the motion
    ``qpos`` (n, nq) sampled every ``dt``: (n - 2, 2), for samples 1 .. n - 2."""
    n = len(qpos)
    half = np.zeros((n - 1, m.nv))  # v_{k+1/2}, from row k to row k + 1
    for k in range(n - 1):
        mujoco.mj_differentiatePos(m, half[k], dt, qpos[k], qpos[k + 1])
    d = mujoco.MjData(m)
    qfrc = np.zeros((n - 2, 6))
    for k in range(1, n - 1):
        d.qpos[:] = qpos[k]
        d.qvel[:] = 0.5 * (half[k - 1] + half[k])
        d.qacc[:] = (half[k] - half[k - 1]) / dt
        mujoco.mj_inverse(m, d)
        qfrc[k - 1] = d.qfrc_inverse[0:6]
    force, moment = ground_wrench(qfrc, qpos[1:-1, 0:3], qpos[1:-1, 3:7])
    assert (force[:, 2] > 0).all(), "the ground carries the robot throughout"
    return zmp_of_wrench(force, moment)


def read_export(m: mujoco.MjModel, path: Path) -> tuple[np.ndarray, np.ndarray]:
    """The exported motion as MuJoCo positions (n, nq) and the reference ZMP (n, 2), m."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert header[:8] == ["t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"]
    assert header[-2:] == ["zmp_ref_x", "zmp_ref_y"]
    joints = header[8:-2]
    hinges = {
        mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j)
        for j in range(m.njnt)
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
    }
    assert hinges == set(joints), f"the CSV's joints are MuJoCo's hinges: {sorted(hinges ^ set(joints))}"
    ids = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name) for name in joints]
    np.testing.assert_allclose(np.diff(data[:, 0]), DT, rtol=0, atol=1e-9)
    qpos = np.zeros((len(data), m.nq))
    qpos[:, 0:7] = data[:, 1:8]  # the free joint: position, quaternion (w, x, y, z)
    qpos[:, m.jnt_qposadr[ids]] = data[:, 8:-2]
    return qpos, data[:, -2:]


def figures(zmp: np.ndarray, ref: np.ndarray) -> dict[str, float]:
    """The error figures of `gaitmix run`: mean |zmp - ref|, mean |x| and |y| errors, largest
    |zmp - ref|, m."""
    e = zmp - ref
    norm = np.hypot(e[:, 0], e[:, 1])
    return {"mean": norm.mean(), "x": np.abs(e[:, 0]).mean(), "y": np.abs(e[:, 1]).mean(), "max": norm.max()}


def test_the_free_joint_force_is_the_wrench_in_mujocos_frames(model):
    """The reading of ``qfrc_inverse[0:6]`` (``ground_wrench``) against MuJoCo itself: a known
    wrench applied at a body's CoM (``xfrc_applied``: world-frame force and torque) in a tilted,
    turned, moving pose; forward dynamics gives the acceleration, inverse dynamics the force
    that produced it, read back as the same wrench, its moment about the world origin."""
    m = model
    d = mujoco.MjData(m)
    rng = np.random.default_rng(7)
    # The torso, and the links the left ankle-roll and right wrist-roll joints move.
    for joint in ("root", "LLEG_ANKLE_R", "RARM_WRIST_R"):
        mujoco.mj_resetData(m, d)
        d.qpos[0:3] = (0.4, -0.3, 0.6)
        quat = rng.normal(size=4)
        d.qpos[3:7] = quat / np.linalg.norm(quat)
        d.qpos[7:] = rng.uniform(-0.5, 0.5, m.nq - 7)
        d.qvel[:] = rng.uniform(-1.0, 1.0, m.nv)
        mujoco.mj_kinematics(m, d)
        body = m.jnt_bodyid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, joint)]
        f, t = rng.normal(size=3) * 100.0, rng.normal(size=3) * 10.0
        d.xfrc_applied[body] = np.concatenate([f, t])
        mujoco.mj_forward(m, d)
        mujoco.mj_inverse(m, d)
        force, moment = ground_wrench(d.qfrc_inverse[None, 0:6], d.qpos[None, 0:3], d.qpos[None, 3:7])
        np.testing.assert_allclose(force[0], f, rtol=0, atol=1e-9)
        np.testing.assert_allclose(moment[0], t + np.cross(d.xipos[body], f), rtol=0, atol=1e-9)


def test_standing_still_the_zmp_is_under_the_centre_of_mass(model):
    """At rest (three equal rows: no velocity, no acceleration) the ZMP is the ground
    projection of the whole-body CoM, MuJoCo's ``subtree_com``."""
    m = model
    d = mujoco.MjData(m)
    d.qpos[3] = 1.0
    d.qpos[0:3] = (0.1, -0.05, 0.49)
    qpos = np.tile(d.qpos, (3, 1))
    zmp = mujoco_zmp(m, qpos, DT)
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    np.testing.assert_allclose(zmp[0], d.subtree_com[m.jnt_bodyid[0], 0:2], rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "robot, scenario",
    [("h6", "forward.toml"), ("h6", "random_paced_walk.toml"), ("tern", "tern_random_paced_walk.toml")],
)
def test_mujoco_inverse_dynamics_agrees_with_gaitmix_zmp(model, robot, scenario, tmp_path):
    """The walk's whole-body ZMP error by MuJoCo's inverse dynamics is gaitmix's printed one
    within the O(dt^2) truncation of the central differences (see the module's header), and
    keeps the paper's figure. Tern's walk is the same kind over its own limits and pace
    families (0.99-1.52 s steps), on its library with right-foot patterns of its own."""
    robot_toml, library = ROBOTS[robot]
    if robot != "h6":
        model = inverse_model(robot_toml)
    out = tmp_path / "walk.csv"
    start = time.perf_counter()
    chosen = [] if library is None else ["--robot", str(robot_toml), "--library", str(library)]
    run = subprocess.run(
        [str(_exe()), "run", str(ROOT / "examples" / scenario), "--export", str(out), *chosen],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    found = SUMMARY.search(run.stdout)
    assert found, f"no summary line in:\n{run.stdout[-2000:]}"
    samples = int(found.group(1))
    gm = {k: float(found.group(i + 2)) * 1e-3 for i, k in enumerate(("mean", "x", "y", "max"))}

    qpos, ref = read_export(model, out)
    assert samples == len(qpos) - 2, "gaitmix's figures are over the interior samples"
    zmp = mujoco_zmp(model, qpos, DT)
    mj = figures(zmp, ref[1:-1])
    # The truncation estimate: MuJoCo's ZMP from every other row (dt = 2 ms), at the same
    # samples as the 1 ms one (rows 2, 4, ...).
    coarse = mujoco_zmp(model, qpos[::2], 2 * DT)
    rows = 2 * np.arange(1, len(coarse) + 1)
    drift = np.hypot(*(coarse - zmp[rows - 1]).T)
    bound = {"mean": drift.mean(), "x": drift.mean(), "y": drift.mean(), "max": drift.max()}

    print(f"\n{scenario}: {samples} samples, {time.perf_counter() - start:.1f} s")
    for k in ("mean", "x", "y", "max"):
        print(
            f"  {k:>4}: gaitmix {gm[k] * 1e3:.6f} mm, MuJoCo {mj[k] * 1e3:.6f} mm, "
            f"difference {(mj[k] - gm[k]) * 1e6:+.4f} um (bound {(bound[k] + PRINTED) * 1e6:.4f} um)"
        )
    for k in ("mean", "x", "y", "max"):
        assert abs(mj[k] - gm[k]) <= bound[k] + PRINTED, k
    # The paper's figure, by MuJoCo's count.
    assert mj["mean"] <= PAPER_MEAN
    assert mj["max"] <= PAPER_MAX
