"""The Python bindings: the robot, the walker, their errors, and agreement with the Rust runner.

Run by scripts/test.sh after the wheel is built and installed (maturin); `pytest crates/py/tests`.
"""

import csv
import math
import os
import pathlib
import random
import shutil
import subprocess

import numpy as np
import pytest

import gaitmix

REPO = pathlib.Path(__file__).resolve().parents[3]
COL = {name: i for i, name in enumerate(gaitmix.TICK_COLUMNS)}


def walk(walker, footprints, max_ticks=60_000):
    """Feeds `footprints` as the Rust runner does (the next one when the walker asks and nothing
    is queued) until all are given and the walker is at rest; returns the ticks as one array."""
    rows, nxt = [], 0
    for _ in range(max_ticks):
        row = walker.ticks(1)[0]
        rows.append(row)
        if row[COL["request_next"]] and walker.queued == 0:
            if nxt < len(footprints):
                walker.command(*footprints[nxt])
                nxt += 1
            elif walker.current is None:
                break
    assert nxt == len(footprints), "every footprint was taken"
    return np.array(rows)


def test_the_built_in_robot_is_h6():
    r = gaitmix.Robot()
    assert r.name == "H6"
    assert abs(r.mass - 55.0) <= 0.1
    assert len(r.joint_names) == 32
    assert r.limits == (160.0, 160.0, 140.0, [10.0, 20.0])
    # No turning reach of its own in robot.toml: a turning step reaches as far as a straight one.
    assert r.turn_limits == (160.0, 140.0)
    assert r.torso_height == pytest.approx(0.49, abs=1e-12)


def test_a_walk_matches_the_rust_runner_exactly(tmp_path):
    """examples/forward.toml walked here and by `gaitmix run --export`: the same torso and
    reference ZMP at every tick, to the last bit (the CSV holds shortest round-trip decimals)."""
    # The CLI of this checkout, never a stale binary: scripts/test.sh names the one its
    # `cargo test --workspace --release` has just built (GAITMIX_EXE; building `-p gaitmix` alone
    # would resolve other features and recompile much of the workspace); otherwise build it.
    exe = os.environ.get("GAITMIX_EXE")
    if exe is None:
        subprocess.run(["cargo", "build", "--release", "--locked", "-q", "-p", "gaitmix"], cwd=REPO, check=True)
        exe = REPO / "target" / "release" / "gaitmix"
    out = tmp_path / "walk.csv"
    subprocess.run(
        [str(exe), "run", "examples/forward.toml", "--export", str(out)],
        cwd=REPO,
        check=True,
        capture_output=True,
    )
    with out.open() as f:
        rows = list(csv.DictReader(f))
    ticks = walk(gaitmix.Walker(first="left"), [(60,), (90,), (120,), (160,), (90,)])
    assert len(rows) == len(ticks)
    for row, tick in zip(rows, ticks):
        assert float(row["t"]) == tick[COL["t"]]
        for csv_col, col in [
            ("base_x", "torso_x"),
            ("base_y", "torso_y"),
            ("base_z", "torso_z"),
            ("zmp_ref_x", "zmp_x"),
            ("zmp_ref_y", "zmp_y"),
        ]:
            assert float(row[csv_col]) == tick[COL[col]], (csv_col, row["t"])


def test_a_refused_footprint_changes_nothing():
    w, twin = gaitmix.Walker(), gaitmix.Walker()
    for x in (w, twin):
        x.command(90.0)
        x.ticks(700)
        x.command(120.0, 40.0)
    before = (w.queued, w.mode, [repr(s) for s in w.stopping])
    # 27 deg: beyond the library's 20 (any angle up to it is mixed).
    for bad in [(math.nan,), (900.0,), (100.0, -50.0), (100.0, 0.0, 27.0), (math.inf, 0.0)]:
        with pytest.raises(gaitmix.StepError):
            w.command(*bad)
        assert (w.queued, w.mode, [repr(s) for s in w.stopping]) == before
    assert isinstance(gaitmix.StepError("x"), ValueError)
    # Clamping brings an out-of-range footprint inside the limits instead.
    s = w.command(900.0, clamp=True)
    assert s.footprint[0] == pytest.approx(160.0)
    twin.command(160.0)
    np.testing.assert_array_equal(w.ticks(4000), twin.ticks(4000))


def test_a_random_joystick_walk_is_continuous():
    """40 planned steps from a seeded random joystick: torso, soles and reference ZMP move
    continuously, and the walk ends with the automatic stop. Per 1 ms tick the torso and soles
    move less than 2 mm (2 m/s); the reference ZMP moves fast in double support, so its jumps are
    read from second differences (a jump J shows there as J): below 1 mm, the connection bound of
    the mixer."""
    rng = random.Random(7)
    w = gaitmix.Walker(first="right")
    rows, steps = [], 0
    while steps < 40:
        a = w.ticks(1)
        rows.append(a[0])
        if a[0, COL["request_next"]] and w.queued == 0:
            fp = w.plan(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.choice([0.0, 0.0, 0.6, -1.0]))
            if fp is not None:
                w.command(*fp)
                steps += 1
    rows.extend(w.ticks(5000))
    a = np.array(rows)
    d = np.diff(a, axis=0)
    for body in ("torso", "left", "right"):
        step = np.hypot(d[:, COL[body + "_x"]], d[:, COL[body + "_y"]])
        assert step.max() < 2e-3, (body, step.max())
    d2 = np.diff(a, n=2, axis=0)
    zmp = np.hypot(d2[:, COL["zmp_x"]], d2[:, COL["zmp_y"]])
    assert zmp.max() < 1e-3, zmp.max()
    assert np.isfinite(a).all()
    assert a[:, COL["stopping"]].any(), "the automatic stop played"
    assert w.mode == "rest" and w.current is None


def test_library_and_robot_errors(tmp_path):
    lib = REPO / "patterns" / "h6" / "library.gmp"
    bad = tmp_path / "library.gmp"
    data = bytearray(lib.read_bytes())
    data[len(data) // 2] ^= 0x40
    bad.write_bytes(bytes(data))
    with pytest.raises(gaitmix.LibraryError, match="checksum"):
        gaitmix.Walker(library=str(tmp_path))
    with pytest.raises(gaitmix.LibraryError, match="cannot read"):
        gaitmix.Walker(library=str(tmp_path / "nowhere"))
    with pytest.raises(gaitmix.RobotError):
        gaitmix.Robot(str(tmp_path / "robot.toml"))
    # A file without end is read up to its limit (1 MiB of robot.toml, 1 GiB of library).
    with pytest.raises(gaitmix.RobotError, match="more than 1048576 bytes"):
        gaitmix.Robot("/dev/zero")
    with pytest.raises(gaitmix.LibraryError, match="more than 1073741824 bytes"):
        gaitmix.Walker(library="/dev/zero")
    with pytest.raises(ValueError):
        gaitmix.Walker(first="middle")
    with pytest.raises(ValueError, match="MAX_TICKS"):
        gaitmix.Walker().ticks(gaitmix.MAX_TICKS + 1)
    assert gaitmix.Walker().ticks(0).shape == (0, len(gaitmix.TICK_COLUMNS))
    # The shipped library by path walks exactly like the built-in one.
    shutil.copy(lib, tmp_path / "library.gmp")
    a, b = gaitmix.Walker(library=str(tmp_path)), gaitmix.Walker()
    a.command(90.0)
    b.command(90.0)
    np.testing.assert_array_equal(a.ticks(1500), b.ticks(1500))


def test_legs_ik_of_the_nominal_posture_and_beyond_reach():
    r = gaitmix.Robot()
    names = r.joint_names
    w = 0.088
    q = r.legs_ik((0.0, 0.0, r.torso_height, 0.0), (0.0, w, 0.0, 0.0), (0.0, -w, 0.0, 0.0))
    assert q.shape == (32,)
    knee_l, knee_r = q[names.index("LLEG_KNEE_P")], q[names.index("RLEG_KNEE_P")]
    assert knee_l > 0.5 and knee_l == pytest.approx(knee_r, abs=1e-12)
    with pytest.raises(gaitmix.IkError):
        r.legs_ik((0.0, 0.0, 2.0, 0.0), (0.0, w, 0.0, 0.0), (0.0, -w, 0.0, 0.0))


def test_simulate_walks_h6_in_the_closed_loop(tmp_path):
    """Six footprints on the simulated H6 with the balancer: no fall, the bounds (10 mm
    footprints, 99 % ZMP inside), the refused footprint reported, the log written; the same
    walk twice gives the same report, and the same log bytes."""
    fps = [(90, 0, 0), (120, 0, 0), (900, 0, 0), (100, 40, 0), (60, 0, 0), (0, 0, 0), (90, 0, 0)]
    logs = [tmp_path / "a.mcap", tmp_path / "b.mcap"]
    reports = [gaitmix.simulate(footprints=fps, log=str(p)) for p in logs]
    r = reports[0]
    assert not r.fell and r.fell_at is None
    assert r.steps == 7, r.kinds  # six accepted footprints and the automatic stop
    assert r.kinds[-1] == "Stop*"
    assert r.max_footprint_error <= 0.010
    assert r.zmp_inside >= 0.99
    assert r.min_torso_height > 0.8 * gaitmix.Robot().torso_height
    assert [(i, fp[0]) for i, fp, _ in r.rejected] == [(2, 900.0)]
    assert len(r.footprints) == r.steps and r.log_messages > 100
    assert logs[0].read_bytes() == logs[1].read_bytes()
    a, b = reports
    assert (a.footprints, a.zmp_inside, a.zmp_error_avg) == (b.footprints, b.zmp_inside, b.zmp_error_avg)


def test_simulate_refuses_bad_arguments():
    with pytest.raises(ValueError, match="give one of"):
        gaitmix.simulate()
    with pytest.raises(ValueError, match="give one of"):
        gaitmix.simulate(footprints=[(90, 0, 0)], inputs=[(0.0, 1.0, 0.0, 0.0)])
    with pytest.raises(ValueError, match="max_s"):
        gaitmix.simulate(footprints=[(90, 0, 0)], max_s=math.inf)
    with pytest.raises(ValueError, match="pushes"):
        gaitmix.simulate(footprints=[(90, 0, 0)], pushes=[(1.0, 0.1, math.nan, 0.0, 0.0)])
    # The scenario's bounds on a push (a 1e300 N push and a negative duration were ignored,
    # the walk reported as unpushed).
    for push, key in [
        ((3.5, 0.1, 1e300, 0.0, 0.0), "force_n"),
        ((3.5, -0.1, 200.0, 0.0, 0.0), "duration_s"),
        ((-1.0, 0.1, 200.0, 0.0, 0.0), "t_s"),
    ]:
        with pytest.raises(ValueError, match=f"pushes\\[1\\]: {key}"):
            gaitmix.simulate(footprints=[(90, 0, 0)], pushes=[(1.0, 0.1, 50.0, 0.0, 0.0), push])
    with pytest.raises(gaitmix.SimError):
        gaitmix.simulate(footprints=[(90, 0, 0)], log="/nonexistent/dir/walk.mcap")
    # Push stepping's parameters: out of range or NaN is refused before anything runs.
    for name, bad in [
        ("capture_gain", -1.0),
        ("capture_threshold", math.nan),
        ("capture_growth", 0.5),
        ("capture_lateral", 1.5),
        ("capture_lateral_mid_step", math.nan),
        ("capture_lateral_mid_step", -0.1),
    ]:
        with pytest.raises(ValueError, match=name):
            gaitmix.simulate(footprints=[(90, 0, 0)], push_stepping=True, **{name: bad})
    # What differs on hardware: out of range or NaN is refused too.
    for name, bad in [
        ("friction", 0.0),
        ("friction", math.nan),
        ("sensor_delay_ms", 1001),
        ("mass_error", 1.0),
        ("mass_error", math.nan),
        ("com_error_mm", -1.0),
    ]:
        with pytest.raises(ValueError, match=name):
            gaitmix.simulate(footprints=[(90, 0, 0)], **{name: bad})
    # Standing still: nothing to do, an empty timeline ends at once.
    r = gaitmix.simulate(inputs=[(0.0, 0.0, 0.0, 0.0)])
    assert r.steps == 0 and not r.fell


def test_simulate_reports_the_servo_limits_and_takes_the_hardware_options():
    """Four steps on the simulated H6: the servos' steps at their limits come per joint, in the
    joint vector's order, the torque within the limits; 10 % mass error, 10 mm CoM error and a
    2 ms sensor delay (seed 0) change the run, repeat with the seed, and H6 still walks."""
    fps = [(90, 0, 0)] * 4
    names = gaitmix.Robot().joint_names
    r = gaitmix.simulate(footprints=fps)
    assert [n for n, _, _ in r.saturated_ticks] == names
    assert all(t >= 0 and v >= 0 for _, t, v in r.saturated_ticks)
    assert 0.0 < r.max_torque_ratio <= 1.0 + 1e-9
    errors = dict(mass_error=0.1, com_error_mm=10.0, sensor_delay_ms=2, seed=0)
    a, b = gaitmix.simulate(footprints=fps, **errors), gaitmix.simulate(footprints=fps, **errors)
    assert not a.fell and a.steps == r.steps and a.max_footprint_error <= 0.010
    assert (a.zmp_error_avg, a.saturated_ticks) == (b.zmp_error_avg, b.saturated_ticks)
    assert a.zmp_error_avg != r.zmp_error_avg
    assert gaitmix.simulate(footprints=fps, **{**errors, "seed": 1}).zmp_error_avg != a.zmp_error_avg


def test_plan_refuses_joystick_values_that_are_nan_or_beyond_one():
    """NaN joystick values walked as 0 and values beyond [-1, 1] were clamped; now both are refused."""
    w = gaitmix.Walker(gaitmix.Robot())
    for bad in [(float("nan"), 0.0, 0.0), (0.0, 1.5, 0.0), (0.0, 0.0, float("-inf"))]:
        with pytest.raises(ValueError, match="must be a number in"):
            w.plan(*bad)
    assert w.plan(1.0, 0.0, 0.0) is not None


def test_push_bound_follows_the_walks_timeline_and_refuses_nonsense():
    """`Robot.push_bound` on H6 (1.0 s steps, 0.2 s double support, its 0.6 s pace family): a
    push just after a touchdown (0.901 s into a step) waits 0.639 s for the next one (0.099 s to
    the step's end, then 0.6 s less its 0.06 s of double support); mid-swing a
    sooner touchdown lets a step add more; forwards and backwards reach the same 160 mm, sideways
    the foot in the air lands 176 + 140 mm out (its outer edge 316 mm beyond the stance sole's
    inner one); a diagonal reaches the edge of that rectangle."""
    r = gaitmix.Robot()
    td, reach, late = r.push_bound(0.901, 0.0)
    assert td == pytest.approx(0.639) and reach == pytest.approx(0.16)
    assert r.push_bound(0.901, 180.0) == pytest.approx((td, reach, late))
    assert r.push_bound(0.901, 90.0)[1] == pytest.approx(0.316)
    assert r.push_bound(0.901, 45.0)[1] == pytest.approx(0.16 / math.cos(math.radians(45.0)))
    early = r.push_bound(0.5, 0.0)
    assert early[0] == pytest.approx(0.04) and early[2] > late
    # A longer push of the same force uses more of the margin per newton: it gains less.
    assert r.push_bound(0.901, 0.0, 0.2)[2] < late
    for bad in [(math.nan, 0.0), (0.5, math.inf)]:
        with pytest.raises(ValueError):
            r.push_bound(*bad)
    for push_s in [0.0, 1e-300, 11.0, math.nan]:
        with pytest.raises(ValueError):
            r.push_bound(0.5, 0.0, push_s)
