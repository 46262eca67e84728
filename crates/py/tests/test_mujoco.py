"""The gaitmix controller in a MuJoCo closed loop (examples/mujoco_h6.py): H6 from its URDF
through MuJoCo's import, PD servos in MuJoCo, each foot's wrench from MuJoCo's contacts.

The walk's bounds are the figures measured when the loop was written (2026-12-16, MuJoCo
4.1.0, `python examples/mujoco_walk.py examples/forward.toml`: ZMP mean 12.1 mm, 95th
percentile 30.4 mm) plus 15 % for the simulation's sensitivity to its last bits across
machines, as crates/sim/tests/it/zmp_tracking.rs does for rapier; the footprint bound is
10 mm, the torque bound the URDF efforts.
"""

import math
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

import gaitmix

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "examples"))
import mujoco_h6  # noqa: E402


def test_the_foot_wrench_is_the_contacts_in_the_sole_frame():
    """In the walker's rest pose the imported sole frames lie on the planned soles; standing
    there, the feet carry the weight, and each foot's centre of pressure read from its
    sole-frame wrench as gaitmix reads it, (-my / fz, mx / fz), is the force-weighted mean of
    MuJoCo's own contact points (mj_contactForce), placed back in the world through the
    simulated sole frame."""
    robot = gaitmix.Robot()
    walker = gaitmix.Walker(robot)
    sim = mujoco_h6.MujocoRobot(robot.joint_names)
    assert sim.mass == pytest.approx(robot.mass, rel=1e-12)
    tick = walker.tick()
    q0 = robot.legs_ik(tick.torso, tick.left, tick.right)
    sim.set_rest(tick.torso, q0)
    # MuJoCo's sole frames are where gaitmix's kinematics puts them: on the planned soles.
    for side, planned in enumerate((tick.left, tick.right)):
        origin, rotation = sim.sole_frame(side)
        np.testing.assert_allclose(origin, planned[:3], rtol=0, atol=1e-9)
        assert math.atan2(rotation[1, 0], rotation[0, 0]) == pytest.approx(planned[3], abs=1e-9)
        assert rotation[2, 2] == pytest.approx(1.0, abs=1e-12)
    m, d = sim.model, sim.data
    floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    f6 = np.zeros(6)
    for _ in range(500):
        sim.step()
    wrenches = [sim.foot_wrench(0), sim.foot_wrench(1)]
    weight = robot.mass * 9.81
    assert wrenches[0][2] + wrenches[1][2] == pytest.approx(weight, rel=1e-6)
    # MuJoCo's contacts, foot by foot (the left foot's bodies are named L...): the force of
    # the floor on the foot, world frame, and its force-weighted contact point.
    force = {0: np.zeros(3), 1: np.zeros(3)}
    weighted = {0: np.zeros(2), 1: np.zeros(2)}
    for i in range(d.ncon):
        c = d.contact[i]
        assert floor in (c.geom[0], c.geom[1]), "the robot touches only the floor"
        sign, g = (1.0, c.geom[1]) if c.geom[0] == floor else (-1.0, c.geom[0])
        side = 0 if mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[g]).startswith("L") else 1
        mujoco.mj_contactForce(m, d, i, f6)
        f = sign * (c.frame.reshape(3, 3).T @ f6[:3])  # rows of the frame: normal, tangents
        force[side] += f
        weighted[side] += f[2] * c.pos[:2]
    for side in (0, 1):
        w = wrenches[side]
        origin, rotation = sim.sole_frame(side)
        np.testing.assert_allclose(rotation @ w[:3], force[side], rtol=0, atol=1e-9 * weight)
        cop_contacts = weighted[side] / force[side][2]
        cop_wrench = origin + rotation @ np.array([-w[4] / w[2], w[3] / w[2], 0.0])
        # Within a micrometre (the contact points lie a fraction of a millimetre below the sole
        # plane, where the tangential forces add a tiny moment).
        assert np.hypot(*(cop_wrench[:2] - cop_contacts)) < 1e-6


def held_up(name, r):
    """Prints a MuJoCo walk's figures and checks it ended on its feet with nothing refused."""
    print(
        f"MuJoCo {name}: {r.steps} steps, fell {r.fell}, footprint {r.max_footprint_error * 1e3:.2f} mm "
        f"/ {math.degrees(r.max_footprint_yaw_error):.3f} deg, ZMP mean {r.zmp_error_avg * 1e3:.1f} mm, "
        f"p95 {r.zmp_error_p95 * 1e3:.1f} mm, torque {r.max_torque_ratio:.2f} of the effort, "
        f"{r.wall_per_sim_s:.3f} s per simulated s"
    )
    assert not r.fell, f"fell at {r.fell_at} s"
    assert not r.cut
    assert r.rejected == []
    assert r.ik_failures == 0


def test_the_forward_walk_holds_in_mujoco():
    """examples/forward.toml (five footprints and the stop, 6.4 s) with the controller and its
    balancer in the loop."""
    sc = gaitmix.Scenario.read(ROOT / "examples" / "forward.toml")
    r = mujoco_h6.walk(sc)
    held_up("forward", r)
    assert r.kinds == ["Start", "Normal", "Normal", "Normal", "Normal", "Stop*"]
    assert len(r.footprints) == 6
    # Footprints within 10 mm and 2 degrees of the command, relative to the stance sole.
    assert r.max_footprint_error <= 0.010
    assert r.max_footprint_yaw_error <= math.radians(2.0)
    assert r.zmp_error_avg <= 0.0121 * 1.15
    assert r.zmp_error_p95 <= 0.0304 * 1.15
    # The balancer acted, within its limit (30 mm per axis).
    assert 0.0 < r.max_offset <= 0.030 * math.sqrt(2) + 1e-12
    # The servos stayed within the URDF's efforts (MuJoCo does not clamp them, see mujoco_h6).
    assert r.max_torque_ratio <= 1.0


@pytest.mark.parametrize("walk", ["full_range", "demo"])
def test_side_steps_turns_and_the_demo_hold_in_mujoco(walk):
    """The other two acceptance walks on H6, balancer on: examples/full_range.toml (160 mm strides,
    140 mm side steps while striding, 10 and 20 degree turns forward and backward) and the demo
    timeline (its turns change angle directly). No fall, footprints within 10 mm
    and 2 degrees of the command relative to the stance sole, mean ZMP error within
    20 mm; the 95th percentile printed."""
    sc = gaitmix.Scenario.read(ROOT / "examples" / f"{walk}.toml")
    r = mujoco_h6.walk(sc)
    held_up(walk, r)
    assert r.steps >= 30
    assert r.max_footprint_error <= 0.010
    assert r.max_footprint_yaw_error <= math.radians(2.0)
    assert r.zmp_error_avg <= 0.020


def test_narrow_feet_walk_in_mujoco():
    """Tern (models/tern/: 52 mm wide soles, +-15 deg of ankle roll, numerical IK, its CoM off
    the mid-plane, right-foot patterns of its own) in the same loop: its whole footprint range
    (160 mm strides, its 44 mm side steps, 10 and 20 degree turns forward and backward), no
    fall, footprints within 10 mm; the ZMP within what was measured (mean 19.8 mm, p95 41.2 mm)
    plus 15 %. Its servos pass the URDF efforts at touchdowns (1.96x): reported, not bounded."""
    sc = gaitmix.Scenario.read(ROOT / "crates" / "sim" / "tests" / "fixtures" / "tern_range.toml")
    r = mujoco_h6.walk(sc, ROOT / "models" / "tern" / "robot.toml", library=ROOT / "patterns" / "tern")
    print(
        f"MuJoCo Tern: {r.steps} steps, fell {r.fell}, footprint {r.max_footprint_error * 1e3:.2f} mm, "
        f"ZMP mean {r.zmp_error_avg * 1e3:.1f} mm, p95 {r.zmp_error_p95 * 1e3:.1f} mm, "
        f"torque {r.max_torque_ratio:.2f} of the effort"
    )
    assert not r.fell, f"fell at {r.fell_at} s"
    assert not r.cut and r.rejected == [] and r.ik_failures == 0
    assert r.steps == 18
    assert r.max_footprint_error <= 0.010
    assert r.max_footprint_yaw_error <= math.radians(2.0)
    assert r.zmp_error_avg <= 0.0198 * 1.15
    assert r.zmp_error_p95 <= 0.0412 * 1.15
