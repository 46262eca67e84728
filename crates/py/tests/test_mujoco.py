"""The gaitmix controller in a MuJoCo closed loop (examples/mujoco_h6.py): H6 from its URDF
through MuJoCo's import, PD servos in MuJoCo, each foot's wrench from MuJoCo's contacts.

The walk's bounds are the figures measured with the elliptic friction cone (2026-12-24, MuJoCo
4.1.0, `python examples/mujoco_walk.py examples/forward.toml`: ZMP mean 13.3 mm, 95th
percentile 36.2 mm; with the pyramidal cone of the loop's first version, 12.1 and 30.4 mm)
plus 15 % for the simulation's sensitivity to its last bits across machines, as
crates/sim/tests/it/zmp_tracking.rs does for rapier; the footprint bound is 10 mm, the torque
bound the URDF efforts (the servos are clamped to them; the clamp's own tests are below).
"""

import dataclasses
import math
import shutil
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


def test_a_robot_that_is_its_own_mirror_image_stands_symmetrically():
    """H6 is its own mirror image and its rest pose is symmetric about the sagittal plane, so
    standing there (servos holding the rest pose, 2 s) each foot carries half the weight and
    the two feet's centres of pressure in their sole frames are mirror images: x equal, y
    opposite. Checked facing +x and, turned by 180 degrees about z, facing -x (the same
    standing, the feet swapped in the world). MuJoCo's pyramidal friction cone breaks this
    (left 228 N, right 312 N); the elliptic one keeps it to the solver's last bits."""
    robot = gaitmix.Robot()
    walker = gaitmix.Walker(robot)
    tick = walker.tick()
    q0 = robot.legs_ik(tick.torso, tick.left, tick.right)
    weight = robot.mass * 9.81
    for yaw in (0.0, math.pi):
        sim = mujoco_h6.MujocoRobot(robot.joint_names)
        x, y, z, _ = tick.torso
        sim.set_rest((x, y, z, yaw), q0)
        for _ in range(2000):
            sim.step()
        left, right = sim.foot_wrench(0), sim.foot_wrench(1)
        assert left[2] + right[2] == pytest.approx(weight, rel=1e-6)
        assert abs(left[2] - right[2]) <= 1e-6 * weight, (
            f"facing {yaw:.2f} rad: {left[2]:.3f} N left, {right[2]:.3f} N right")
        cop_left = np.array([-left[4], left[3]]) / left[2]
        cop_right = np.array([-right[4], right[3]]) / right[2]
        np.testing.assert_allclose(cop_left, cop_right * [1.0, -1.0], rtol=0, atol=1e-6)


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
    assert r.zmp_error_avg <= 0.0133 * 1.15
    assert r.zmp_error_p95 <= 0.0362 * 1.15
    # The balancer acted, within its limit (30 mm per axis).
    assert 0.0 < r.max_offset <= 0.030 * math.sqrt(2) + 1e-12
    # The servos stayed within the URDF's efforts without being clamped (H6's forward walk
    # asks a third of them at most).
    assert r.max_demanded_ratio <= 1.0
    assert r.max_torque_ratio <= 1.0
    assert sum(r.torque_ticks.values()) == 0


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
    fall, footprints within 10 mm; the ZMP within what was measured (mean 9.9 mm, p95 24.1 mm,
    with the leg servos at kp 20 000 N·m/rad; 19.8 / 41.2 mm at 60 000) plus 15 %. The servos
    are clamped to the URDF efforts; the walk asks at most 0.49 of them (0.91 at 60 000, 1.96x
    before turning steps landed on the footprints commanded), so the clamp itself is checked by
    the free-fall tests below."""
    sc = gaitmix.Scenario.read(ROOT / "crates" / "sim" / "tests" / "fixtures" / "tern_range.toml")
    r = mujoco_h6.walk(sc, ROOT / "models" / "tern" / "robot.toml", library=ROOT / "patterns" / "tern")
    print(
        f"MuJoCo Tern: {r.steps} steps, fell {r.fell}, footprint {r.max_footprint_error * 1e3:.2f} mm, "
        f"ZMP mean {r.zmp_error_avg * 1e3:.1f} mm, p95 {r.zmp_error_p95 * 1e3:.1f} mm, "
        f"torque {r.max_torque_ratio:.2f} of the effort (asked {r.max_demanded_ratio:.2f}), "
        f"at the limits: {r.worst_joints(3)}"
    )
    assert not r.fell, f"fell at {r.fell_at} s"
    assert not r.cut and r.rejected == [] and r.ik_failures == 0
    assert r.steps == 18
    assert r.max_footprint_error <= 0.010
    assert r.max_footprint_yaw_error <= math.radians(2.0)
    assert r.zmp_error_avg <= 0.0099 * 1.15
    assert r.zmp_error_p95 <= 0.0241 * 1.15
    # No servo beyond its effort.
    assert r.max_torque_ratio <= 1.0 + 1e-12


def free_fall(settings=mujoco_h6.Settings(), steps=(("LLEG_HIP_P", -0.8), ("LARM_SHOULDER_P", -1.0)),
              velocity_limit=True):
    """H6 in MuJoCo 0.3 m above the floor, falling freely (no contact, no gravity load on the
    joints), its servos holding the walker's rest posture except ``steps`` (joint, target offset
    rad): 150 steps of 1 ms. Returns the simulation and, per stepped joint, the largest |applied
    torque| and |rate| and the steps at the torque and velocity limits; checks on every step
    that the torque applied is the servo's own (the PD actuator's gains zeroed where clamped, the
    constant torque in qfrc_applied)."""
    robot = gaitmix.Robot()
    walker = gaitmix.Walker(robot)
    sim = mujoco_h6.MujocoRobot(robot.joint_names, settings=settings)
    if not velocity_limit:
        sim.velocity_limit[:] = math.inf
    tick = walker.tick()
    q0 = robot.legs_ik(tick.torso, tick.left, tick.right)
    x, y, z, yaw = tick.torso
    sim.set_rest((x, y, z + 0.3, yaw), q0)
    index = [robot.joint_names.index(n) for n, _ in steps]
    targets = np.array(q0, dtype=float)
    for k, (_, d) in zip(index, steps):
        targets[k] += d
    seen = {n: dict(torque=0.0, rate=0.0, torque_ticks=0, velocity_ticks=0) for n, _ in steps}
    dof = sim._dof
    for _ in range(150):
        sim.command(targets, np.zeros_like(targets))
        sim.step()
        assert sim.data.ncon == 0
        held = sim.clamped != 0
        np.testing.assert_array_equal(sim.data.qfrc_applied[dof], sim.clamped * sim.effort)
        np.testing.assert_array_equal(sim.model.actuator_biasprm[sim._acts[held], 1:3], 0.0)
        for (n, _), k in zip(steps, index):
            s = seen[n]
            s["torque"] = max(s["torque"], abs(sim.torque[k]))
            s["rate"] = max(s["rate"], abs(sim.qd()[k]))
            s["torque_ticks"] += int(sim.clamped[k] != 0)
            s["velocity_ticks"] += int(sim.velocity_clamped[k] or abs(sim.qd()[k]) >= sim.velocity_limit[k])
    return sim, seen


def test_a_huge_target_step_saturates_within_the_effort_and_the_velocity_limit():
    """A hip pitch (0.8 rad) and a shoulder pitch (1.0 rad) off their targets, one at a time (the
    other's reaction on the floating torso is a load of its own): the PD law asks far more than
    the effort (kp 1e5 x 0.8 rad), the servo applies the effort and no more, and the velocity
    command held at the URDF limit (10 rad/s) keeps the joint within 10 % of it: beyond the
    limit the servo brakes with its damping (kp dt + kd: 1100 N m s/rad on the hip, 55 on the
    shoulder) and nothing else loads a joint in free fall."""
    for step in (("LLEG_HIP_P", -0.8), ("LARM_SHOULDER_P", -1.0)):
        sim, seen = free_fall(steps=(step,))
        name = step[0]
        k = sim.joint_names.index(name)
        s = seen[name]
        print(f"MuJoCo {name}: torque {s['torque']:.2f} N m (effort {sim.effort[k]:g}), rate {s['rate']:.2f} rad/s "
              f"(limit {sim.velocity_limit[k]:g}), {s['torque_ticks']} steps at the torque limit, "
              f"{s['velocity_ticks']} at the velocity limit")
        assert s["torque"] <= sim.effort[k] * (1 + 1e-12)
        assert s["torque"] == pytest.approx(sim.effort[k], rel=1e-12)
        assert s["torque_ticks"] >= 5
        assert math.isfinite(sim.velocity_limit[k])
        assert s["velocity_ticks"] >= 5
        assert s["rate"] <= 1.1 * sim.velocity_limit[k]


def test_without_the_limits_the_same_step_goes_beyond_them():
    """The same step with the torque clamp off and no velocity limit: the servos apply more than
    the effort and the joints run faster than the URDF limit, so the bounds above can fail."""
    steps = (("LLEG_HIP_P", -0.8), ("LARM_SHOULDER_P", -1.0))
    sim, seen = free_fall(mujoco_h6.Settings(torque_limit=False), steps, velocity_limit=False)
    urdf = mujoco_h6.urdf_velocity_limits(ROOT / "models" / "h6" / "h6.urdf")
    for name, _ in steps:
        k = sim.joint_names.index(name)
        assert seen[name]["torque"] > 2 * sim.effort[k]
        assert seen[name]["rate"] > 1.5 * urdf[name]
        assert seen[name]["torque_ticks"] == seen[name]["velocity_ticks"] == 0


def test_mass_and_com_errors_are_seeded_and_within_their_bounds():
    """Each link's mass factor lies in [0.9, 1.1] and its CoM shift within 10 mm; the same seed
    gives the same draws, another seed others; the compiled model carries them (the robot's mass
    is the sum of the scaled masses); each error's draws do not depend on whether the other is
    on; bad settings are refused."""
    names = gaitmix.Robot().joint_names
    nominal = mujoco_h6.MujocoRobot(names)
    st = mujoco_h6.Settings(mass_error=0.1, com_error_mm=10.0, seed=3)
    a, b = mujoco_h6.MujocoRobot(names, settings=st), mujoco_h6.MujocoRobot(names, settings=st)
    other = mujoco_h6.MujocoRobot(names, settings=mujoco_h6.Settings(mass_error=0.1, com_error_mm=10.0, seed=4))
    mass_only = mujoco_h6.MujocoRobot(names, settings=mujoco_h6.Settings(mass_error=0.1, seed=3))
    assert np.all(np.abs(a.mass_factors - 1.0) <= 0.1) and np.ptp(a.mass_factors) > 0.05
    assert np.all(np.linalg.norm(a.com_shifts, axis=1) <= 0.010 + 1e-15)
    np.testing.assert_array_equal(a.mass_factors, b.mass_factors)
    np.testing.assert_array_equal(a.model.body_ipos, b.model.body_ipos)
    assert not np.array_equal(a.mass_factors, other.mass_factors)
    np.testing.assert_array_equal(a.mass_factors, mass_only.mass_factors)
    np.testing.assert_array_equal(mass_only.model.body_ipos, nominal.model.body_ipos)
    moved = nominal.model.body_mass > 0
    np.testing.assert_allclose(a.model.body_mass[moved], nominal.model.body_mass[moved] * a.mass_factors, rtol=1e-15)
    np.testing.assert_allclose(a.model.body_ipos[moved] - nominal.model.body_ipos[moved], a.com_shifts, atol=1e-15)
    assert a.mass == pytest.approx(float(np.sum(a.model.body_mass)), rel=1e-12)
    assert a.mass != pytest.approx(nominal.mass, rel=1e-4)
    for bad in (dict(mass_error=1.0), dict(com_error_mm=-1.0), dict(sensor_delay_ms=-1), dict(sensor_delay_ms=1.5),
                dict(cone="round")):
        with pytest.raises(ValueError):
            mujoco_h6.Settings(**bad)


def test_h6_walks_with_model_errors_and_a_sensor_delay():
    """examples/forward.toml on an H6 whose links weigh up to 10 % off the controller's model,
    their centres of mass up to 10 mm off, read by the controller 2 ms late (seed 0): it walks
    and stops without falling, every footprint within 10 mm of its command."""
    sc = gaitmix.Scenario.read(ROOT / "examples" / "forward.toml")
    st = mujoco_h6.Settings(mass_error=0.1, com_error_mm=10.0, sensor_delay_ms=2, seed=0)
    r = mujoco_h6.walk(sc, settings=st)
    held_up("forward, 10 % mass, 10 mm CoM, 2 ms delay", r)
    assert r.steps == 6
    assert r.max_footprint_error <= 0.010
    assert r.max_torque_ratio <= 1.0 + 1e-12


def test_a_push_on_the_torso_is_carried_by_the_feet():
    """`MujocoRobot.push`: standing at rest, 100 N pressing the torso down at a point P 100 mm
    in front of the torso's centre of mass (P given in the torso link's frame) is carried by the
    feet: their normal forces sum to the weight plus 100 N once settled, and their centre of
    pressure moves towards P by statics, 100 N (x_P - x_0) / (m g + 100 N) from where it stood
    (x_0), to the solver's settling."""
    robot = gaitmix.Robot()
    walker = gaitmix.Walker(robot)
    sim = mujoco_h6.MujocoRobot(robot.joint_names)
    tick = walker.tick()
    sim.set_rest(tick.torso, robot.legs_ik(tick.torso, tick.left, tick.right))

    def settled():
        for _ in range(1500):
            sim.step()
        forces, cop = 0.0, np.zeros(2)
        for side in (0, 1):
            origin, rotation = sim.sole_frame(side)
            w = sim.foot_wrench(side)
            local = np.array([-w[4] / w[2], w[3] / w[2], 0.0])
            cop += w[2] * (origin + rotation @ local)[:2]
            forces += w[2]
        return forces, cop / forces

    weight = robot.mass * 9.81
    f0, cop0 = settled()
    assert f0 == pytest.approx(weight, rel=1e-4)
    com = sim.data.xipos[sim._torso].copy()
    # The point 100 mm ahead of the torso's centre of mass, in the torso link's frame.
    ahead = sim.torso_rotation().T @ (com + np.array([0.1, 0.0, 0.0]) - sim.data.xpos[sim._torso])
    sim.push([(np.array([0.0, 0.0, -100.0]), ahead)])
    f1, cop1 = settled()
    assert f1 == pytest.approx(weight + 100.0, rel=1e-4)
    expected = 100.0 * (com[0] + 0.1 - cop0[0]) / (weight + 100.0)
    assert cop1[0] - cop0[0] == pytest.approx(expected, abs=1e-3)
    assert abs(cop1[1] - cop0[1]) < 1e-3
    sim.push([])
    f2, _ = settled()
    assert f2 == pytest.approx(weight, rel=1e-4)


def test_the_scenarios_pushes_reach_the_mujoco_walk():
    """examples/push.toml (stepping in place, 250 N forwards for 0.1 s at 3.85 s, more than the
    balancer alone holds in rapier): its `[[push]]` is applied by `walk`. The pushed walk tilts
    the torso further than the same walk without the push (25 N s on 55 kg is 0.45 m/s of the
    centre of mass), or falls."""
    text = (ROOT / "examples" / "push.toml").read_text()
    pushed = mujoco_h6.walk(gaitmix.Scenario.parse(text))
    calm = mujoco_h6.walk(gaitmix.Scenario.parse(text.split("[[push]]")[0]))
    assert not calm.fell
    assert gaitmix.Scenario.parse(text).pushes == [(3.85, 0.1, (250.0, 0.0, 0.0), None)]
    assert pushed.fell or pushed.max_tilt_deg > calm.max_tilt_deg + 1.0, (
        pushed.max_tilt_deg, calm.max_tilt_deg)


def test_the_loop_stepped_from_rust_is_the_python_loop_bit_for_bit(tmp_path):
    """`walk` steps its loop from Rust (gaitmix.MujocoLoop: the walker, the controller and
    MuJoCo's own functions on its arrays, no Python per tick); the same loop in Python
    (`engine="python"`, through `MujocoRobot.step` and `foot_wrench`) is the reference. On a
    walk that exercises every part of it (two pushes, one at a point of the torso, one at its
    centre of mass; 2 ms of sensor delay; masses and centres of mass off the URDF's; a touchdown
    at a torque limit) every figure of the two reports and every byte of the two tick logs are
    the same: the same operations on the same numbers, in the same order."""
    text = (ROOT / "examples" / "forward.toml").read_text() + (
        "\n[[push]]\nt_s = 2.0\nduration_s = 0.1\nforce_n = [60, 40, 0]\npoint_mm = [0, 0, 100]\n"
        "\n[[push]]\nt_s = 3.5\nduration_s = 0.05\nforce_n = [-50, 0, 0]\n"
    )
    sc = gaitmix.Scenario.parse(text)
    settings = mujoco_h6.Settings(mass_error=0.1, com_error_mm=10.0, sensor_delay_ms=2, seed=4)
    reports, logs = {}, {}
    for engine in ("python", "rust"):
        logs[engine] = tmp_path / f"{engine}.csv"
        r = mujoco_h6.walk(sc, settings=settings, log=logs[engine], engine=engine)
        reports[engine] = dataclasses.asdict(r)
        reports[engine].pop("wall_s")
    assert reports["rust"]["steps"] >= 6 and not reports["rust"]["fell"]
    assert reports["rust"] == reports["python"]
    assert logs["rust"].read_bytes() == logs["python"].read_bytes()
    # The torque clamp's passes (MujocoRobot.step): H6 with 0.3 of its URDF efforts reaches
    # them thousands of times on the same walk, in both loops alike.
    shutil.copy(ROOT / "models" / "h6" / "h6.urdf", tmp_path / "h6.urdf")
    toml = (ROOT / "models" / "h6" / "robot.toml").read_text()
    assert "torque_scale = 1.0" in toml
    (tmp_path / "robot.toml").write_text(toml.replace("torque_scale = 1.0", "torque_scale = 0.3"))
    weak = {}
    for engine in ("python", "rust"):
        r = mujoco_h6.walk(gaitmix.Scenario.read(ROOT / "examples" / "forward.toml"),
                           tmp_path / "robot.toml", engine=engine)
        weak[engine] = dataclasses.asdict(r)
        weak[engine].pop("wall_s")
    assert sum(weak["rust"]["torque_ticks"].values()) > 1000
    assert weak["rust"] == weak["python"]


def test_a_loop_over_arrays_that_are_not_mujocos_is_refused():
    """`MujocoLoop` takes MuJoCo's own arrays and addresses and checks them before any step: a
    library that is not loaded, a missing or non-float array, an address beyond an array are
    errors that name what is wrong."""
    robot = gaitmix.Robot()
    sim = mujoco_h6.MujocoRobot(robot.joint_names)
    good = sim.rust_loop()
    assert good is not None
    with pytest.raises(RuntimeError, match="not loaded"):
        gaitmix.MujocoLoop("/nonexistent/libmujoco.so", sim.model, sim.data, {}, {}, {}, True, 4, 0, 0)
    lib = str(sorted(Path(mujoco.__file__).parent.glob("libmujoco.so*"))[0])
    with pytest.raises(ValueError, match="arrays: no qpos"):
        gaitmix.MujocoLoop(lib, sim.model, sim.data, {}, {}, {}, True, 4, 0, 0)
    arrays = {n: getattr(sim.data, n) for n in (
        "qpos", "qvel", "ctrl", "qfrc_applied", "xfrc_applied", "sensordata", "site_xpos",
        "site_xmat", "xpos", "xmat", "xipos")}
    arrays["actuator_biasprm"] = sim.model.actuator_biasprm
    bad = dict(arrays, qpos=np.zeros(3, dtype=np.int64))
    with pytest.raises(ValueError, match="qpos: a float64"):
        gaitmix.MujocoLoop(lib, sim.model, sim.data, bad, {}, {}, True, 4, 0, 0)
    n = len(robot.joint_names)
    servos = {"qpos": [10_000] * n, "dof": [0] * n, "ctrl": [0] * n, "acts": [0] * n,
              "kp": [1.0] * n, "kd": [1.0] * n, "den": [1.0] * n, "bias": [[0.0, 0.0]] * n,
              "effort": [1.0] * n, "velocity_limit": [1.0] * n}
    sites = {"sensor_adr": [0, 0], "sole_site": [0, 0], "torso": 1, "free_qpos": 0, "free_dof": 0}
    with pytest.raises(ValueError, match="beyond MuJoCo's arrays"):
        gaitmix.MujocoLoop(lib, sim.model, sim.data, arrays, servos, sites, True, 4, 0, 0)
    with pytest.raises(ValueError, match="servos"):
        gaitmix.MujocoLoop(lib, sim.model, sim.data, arrays, dict(servos, kd=[1.0]), sites, True, 4, 0, 0)
    with pytest.raises(ValueError, match="engine"):
        mujoco_h6.walk(gaitmix.Scenario.read(ROOT / "examples" / "forward.toml"), engine="c")


def test_push_stepping_in_mujoco_catches_what_the_balancer_alone_does_not():
    """examples/push.toml in MuJoCo: 250 N forwards for 0.1 s at 3.85 s, late in the fourth step.
    The balancer alone falls; with `push_stepping` the step planner moves the next footprints
    forwards (the push's direction), within H6's forward limit, and the walk stands to its end.
    Without a push, push stepping moves nothing and the walk is the same walk to the last bit of
    its figures (push stepping only acts on a push)."""
    text = (ROOT / "examples" / "push.toml").read_text()
    scenario = gaitmix.Scenario.parse(text)
    alone = mujoco_h6.walk(scenario)
    stepping = mujoco_h6.walk(scenario, push_stepping=True)
    assert alone.fell and alone.fell_at > 3.85
    assert not stepping.fell and not stepping.cut
    assert stepping.captured, "no footprint moved"
    limit_mm = gaitmix.Robot().limits[0]  # forward, mm
    for t, asked, made in stepping.captured:
        assert t >= 3.85
        assert made[0] >= asked[0], (asked, made)  # forwards, the way it was pushed (or kept)
        assert made[0] <= limit_mm + 1e-9
        assert abs(made[1] - asked[1]) < 5.0 and made[2] == pytest.approx(asked[2], abs=1e-9)
    assert any(made[0] > asked[0] + 10.0 for _, asked, made in stepping.captured)
    calm_text = text.split("[[push]]")[0]
    calm = mujoco_h6.walk(gaitmix.Scenario.parse(calm_text))
    calm_stepping = mujoco_h6.walk(gaitmix.Scenario.parse(calm_text), push_stepping=True)
    assert calm_stepping.captured == []
    for key in ("steps", "zmp_error_avg", "zmp_error_p95", "max_tilt_deg", "max_offset", "sim_s"):
        assert getattr(calm_stepping, key) == getattr(calm, key), key
    assert [f.achieved for f in calm_stepping.footprints] == [f.achieved for f in calm.footprints]


def test_push_stepping_needs_the_loop_stepped_from_rust():
    with pytest.raises(ValueError, match="push_stepping"):
        mujoco_h6.walk(gaitmix.Scenario.parse('first = "left"\n[[step]]\n'), engine="python", push_stepping=True)
