"""gaitmix.Controller: the robot side of Figure 8 called from Python, one call per 1 ms tick."""

import math

import numpy as np
import pytest

import gaitmix


def _walk(n_steps=4):
    """A walker with a few footprints queued, and its ticks as Tick objects."""
    w = gaitmix.Walker()
    for fp in [(90, 0, 0), (120, 0, 0), (120, 60, 0), (60, 0, 0)][:n_steps]:
        w.command(*fp)
    return w


def _support_wrench(tick, robot_weight):
    """A wrench that puts the whole weight at the reference ZMP, on the sole nearer to it, in
    that sole's frame: the ZMP the balancer then measures is exactly the reference."""
    zx, zy = tick.zmp
    soles = {"left": tick.left, "right": tick.right}
    side = min(soles, key=lambda s: math.hypot(soles[s][0] - zx, soles[s][1] - zy))
    x, y, _, yaw = soles[side]
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = zx - x, zy - y
    lx, ly = c * dx + s * dy, -s * dx + c * dy
    f = robot_weight
    wrench = np.array([0.0, 0.0, f, ly * f, -lx * f, 0.0])
    return side, wrench


def test_without_the_balancer_the_targets_are_the_legs_ik_of_the_reference():
    """Balancer off: the targets are exactly the legs' IK of the planned torso and soles, the
    rates the targets' differences over dt; the measured ZMP is still reported, and a wrench
    that puts the weight at the reference ZMP measures exactly the reference."""
    robot = gaitmix.Robot()
    weight = robot.mass * 9.81
    w = _walk()
    first = w.tick()
    q0 = robot.legs_ik(first.torso, first.left, first.right)
    ctl = gaitmix.Controller(robot, q0=q0, balancer=False)
    assert ctl.dt == pytest.approx(0.001)
    prev = q0
    for _ in range(3000):
        t = w.tick()
        side, wrench = _support_wrench(t, weight)
        kw = {f"{side}_wrench": wrench}
        targets, rates, status = ctl.step(t, **kw)
        assert status.ik_error is None
        assert status.zmp_measured == pytest.approx(t.zmp, abs=1e-12)
        assert status.offset == (0.0, 0.0)
        ik = robot.legs_ik(t.torso, t.left, t.right)
        np.testing.assert_array_equal(targets, ik)
        np.testing.assert_allclose(rates, (targets - prev) / ctl.dt, rtol=0, atol=1e-9)
        prev = targets


def test_a_zmp_error_moves_the_torso_towards_it():
    """The paper's law as gaitmix signs it: a measured ZMP ahead of the reference moves the
    torso forward, at K (p_measured - p_reference) per second at first."""
    robot = gaitmix.Robot()
    ctl = gaitmix.Controller(robot)
    # Standing at rest (the walker's pose before its first step), the reference ZMP between the
    # soles; each sole carries half the weight 10 mm ahead of its centre.
    rest = gaitmix.Walker().tick()
    ref = [*rest.torso, *rest.left, *rest.right, *rest.zmp]
    assert rest.zmp == pytest.approx(((rest.left[0] + rest.right[0]) / 2, (rest.left[1] + rest.right[1]) / 2))
    f = robot.mass * 9.81 / 2
    ahead = 0.01  # 10 mm ahead of the reference on both soles
    wrench = np.array([0.0, 0.0, f, 0.0, -ahead * f, 0.0])
    offsets = []
    for _ in range(100):
        _, _, status = ctl.step(ref, wrench, wrench)
        offsets.append(status.offset[0])
    assert status.zmp_measured == pytest.approx((rest.zmp[0] + ahead, rest.zmp[1]), abs=1e-12)
    # The filtered error rises to 10 mm with the 20 ms filter; the offset grows forward.
    assert all(b > a for a, b in zip(offsets, offsets[1:]))
    assert 0.0 < offsets[-1] < 2.0 * ahead * 0.1  # K = 2 1/s for 0.1 s at most
    assert ctl.offset[0] == offsets[-1]
    # H6's robot.toml leaves the foot compliance off: the soles are the planned ones.
    assert status.tilt == ((0.0, 0.0), (0.0, 0.0)) and status.lift == (0.0, 0.0)


def test_bad_readings_are_refused():
    ctl = gaitmix.Controller()
    t = gaitmix.Walker().tick()
    with pytest.raises(ValueError, match="6 finite numbers"):
        ctl.step(t, np.zeros(5))
    with pytest.raises(ValueError, match="12 finite forces"):
        ctl.step(t, left_cells=np.zeros(3))
    # Every reading finite, the quaternion a unit one, q one angle per joint: a NaN or an inf
    # from a sensor is refused, not fed to the balancer.
    wrench = np.array([0.0, 0.0, 300.0, 0.0, 0.0, 0.0])
    for bad in (math.nan, math.inf):
        w = wrench.copy()
        w[3] = bad
        with pytest.raises(ValueError, match="left_wrench: 6 finite"):
            ctl.step(t, w)
        cells = np.full(12, 25.0)
        cells[7] = bad
        with pytest.raises(ValueError, match="right_cells: 12 finite forces.*not all finite"):
            ctl.step(t, right_cells=cells)
        with pytest.raises(ValueError, match="torso_quat"):
            ctl.step(t, torso_quat=(bad, 0.0, 0.0, 0.0))
        with pytest.raises(ValueError, match="torso_rate"):
            ctl.step(t, torso_rate=(0.0, bad, 0.0))
    with pytest.raises(ValueError, match="torso_quat"):
        ctl.step(t, torso_quat=(0.0, 0.0, 0.0, 0.0))
    n = len(gaitmix.Robot().joint_names)
    with pytest.raises(ValueError, match=f"q: {n} finite joint angles"):
        ctl.step(t, q=np.zeros(n - 1))
    q = np.zeros(n)
    q[0] = math.nan
    with pytest.raises(ValueError, match="not all finite"):
        ctl.step(t, q=q)
    with pytest.raises(ValueError, match="not both"):
        ctl.step(t, np.zeros(6), left_cells=np.zeros(12))
    with pytest.raises(ValueError, match="14"):
        ctl.step([0.0] * 13)
    with pytest.raises(ValueError, match="14 finite"):
        ctl.step([math.nan] * 14)
    with pytest.raises(ValueError, match="dt"):
        gaitmix.Controller(dt=0.0)
    # No foot loaded: no measurement, the legs still follow the reference.
    _, _, status = ctl.step(t)
    assert status.zmp_measured is None and status.ik_error is None


def test_a_walker_plays_a_scenario_with_the_projects_main_planner(tmp_path):
    """Walker(scenario=...) ticks through a scenario file as `gaitmix run` does: the same steps
    and the same refusals, and it says when it is done."""
    text = (
        'first = "right"\n'
        "[[step]]\nforward_mm = 90\n"
        "[[step]]\nforward_mm = 900\n"
        "[[step]]\nforward_mm = 120\n"
    )
    path = tmp_path / "walk.toml"
    path.write_text(text)
    sc = gaitmix.Scenario.read(path)
    assert sc.first == "right" and sc.footprints == [(90.0, 0.0, 0.0), (900.0, 0.0, 0.0), (120.0, 0.0, 0.0)]
    assert sc.timeline is None
    w = gaitmix.Walker(scenario=sc)
    kinds = []
    for _ in range(10_000):
        t = w.tick()
        if t.step_started:
            kinds.append((t.kind, w.current.foot))
        if w.finished:
            break
    assert w.finished
    assert kinds == [("Start", "right"), ("Normal", "left"), ("Stop", "right")]
    assert [(i, fp[0]) for i, fp, _ in w.rejected] == [(1, 900.0)]
    with pytest.raises(gaitmix.ScenarioError, match="step 1: forward_mm"):
        gaitmix.Scenario.parse("[[step]]\nforward_mm = nan\n")
