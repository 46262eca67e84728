"""The push sweep (examples/push_sweep.py) on a tiny grid: pushes towards +x and +y
of 50 N and 1500 N, one seed, on a local Ray of one CPU (a single-node Ray started by the
script; Ray 2.61 has no in-process local_mode), in the balancer mode and, when the installed
gaitmix.simulate takes `push_stepping`, in the stepping mode too.

A 50 N push of 0.1 s (5 N s on H6's 55 kg) is far below what the balancer alone holds (the
probe runs: 150 N from the side, 200 N forwards); 1500 N for 0.1 s moves the centre of
mass at about 2.7 m/s, whose capture point lies over half a metre away: beyond any one step of
H6's footprint range, so it falls in either mode. The files are read back and checked against
each other: one CSV row per run, the table's largest survived force recomputed from the CSV,
one SVG cell per (mode, direction, force) with the CSV's count.
"""

import csv
import math
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "examples"))
import push_sweep  # noqa: E402

DIRECTIONS = (0.0, 90.0)
FORCES = (50.0, 1500.0)
SEEDS = 1
#: Footprints of the walk in place: the pushed step is the fourth; two more and the stop follow.
STEPS = 6
STEPPING = push_sweep.has_push_stepping()
MODES = ("balancer", "stepping") if STEPPING else ("balancer",)
#: Runs per Ray task: not a divisor of the run count, so one batch is shorter.
BATCH = 3


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """Runs the tiny sweep once; its output folder."""
    out = tmp_path_factory.mktemp("push_sweep")
    status = push_sweep.main([
        "--out", str(out), "--workers", "1", "--steps", str(STEPS), "--modes", ",".join(MODES), "--seeds", str(SEEDS),
        "--directions", ",".join(f"{d:g}" for d in DIRECTIONS), "--forces", ",".join(f"{f:g}" for f in FORCES),
        "--batch", str(BATCH),
    ])
    assert status == 0
    return out


def read_rows(out):
    with open(out / "push_sweep.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_a_weak_push_is_survived_and_a_strong_one_is_not(sweep):
    rows = read_rows(sweep)
    for r in rows:
        print(f"{r['mode']} {r['direction_deg']} deg {r['force_n']} N seed {r['seed']} at {r['push_t_s']} s: "
              f"fell {r['fell']} {r['fell_at_s']}")
        if float(r["force_n"]) == 50.0:
            assert r["fell"] == "0", r
            assert r["fell_at_s"] == ""
            # The walk played out: the Start, the Normal steps and the walker's Stop.
            assert int(r["steps"]) >= STEPS + 1, r
        else:
            assert r["fell"] == "1", r
            # It fell after the push started, within a second of it.
            push = float(r["push_t_s"])
            assert push < float(r["fell_at_s"]) < push + 1.0, r
        # The push starts within the fourth step (Start 1.2 s, then 1 s steps).
        assert 3.2 <= float(r["push_t_s"]) < 4.2


def test_one_csv_row_per_run(sweep):
    rows = read_rows(sweep)
    assert len(rows) == len(DIRECTIONS) * len(FORCES) * SEEDS * len(MODES)
    keys = {(r["mode"], float(r["direction_deg"]), float(r["force_n"]), int(r["seed"])) for r in rows}
    assert keys == {(m, d, f, s) for m in MODES for d in DIRECTIONS for f in FORCES for s in range(SEEDS)}
    assert list(rows[0]) == list(push_sweep.CSV_COLUMNS)


def largest_from_csv(rows, mode, direction):
    """The definition, recomputed: the largest force such that every seed stood there and at
    every smaller force."""
    best = None
    for f in sorted({float(r["force_n"]) for r in rows}):
        cell = [r for r in rows
                if r["mode"] == mode and float(r["direction_deg"]) == direction and float(r["force_n"]) == f]
        assert cell
        if any(r["fell"] == "1" for r in cell):
            break
        best = f
    return best


def test_the_table_agrees_with_the_csv(sweep):
    rows = read_rows(sweep)
    lines = (sweep / "push_sweep.md").read_text().splitlines()
    header = next(l for l in lines if l.startswith("| direction | pushed |"))
    columns = [c.strip() for c in header.strip("|").split("|")]
    table = {}
    for line in lines[lines.index(header) + 2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        table[float(cells[0].rstrip("°"))] = dict(zip(columns, cells))
    assert set(table) == set(DIRECTIONS)
    for d in DIRECTIONS:
        for m in MODES:
            best = largest_from_csv(rows, m, d)
            assert best is not None and best == 50.0  # the weak push stood, the strong fell
            assert table[d][f"{m} N"] == f"{best:g}"
        if STEPPING:
            ratio = largest_from_csv(rows, "stepping", d) / largest_from_csv(rows, "balancer", d)
            assert float(table[d]["stepping / balancer"]) == pytest.approx(ratio, abs=0.005)


def test_the_svg_has_one_cell_per_mode_direction_and_force(sweep):
    rows = read_rows(sweep)
    root = ET.parse(sweep / "push_sweep.svg").getroot()
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    cells = [e for e in root.iter("{http://www.w3.org/2000/svg}rect") if e.get("class") == "cell"]
    assert len(cells) == len(MODES) * len(DIRECTIONS) * len(FORCES)
    seen = set()
    for c in cells:
        key = (c.get("data-mode"), float(c.get("data-direction")), float(c.get("data-force")))
        seen.add(key)
        stood = sum(r["fell"] == "0" for r in rows
                    if (r["mode"], float(r["direction_deg"]), float(r["force_n"])) == key)
        assert int(c.get("data-survived")) == stood
        assert int(c.get("data-seeds")) == SEEDS
    assert seen == {(m, d, f) for m in MODES for d in DIRECTIONS for f in FORCES}
    # No temporary file left beside the outputs.
    assert sorted(p.name for p in sweep.iterdir()) == ["push_sweep.csv", "push_sweep.md", "push_sweep.svg"]


@pytest.mark.skipif(not STEPPING, reason="the installed gaitmix.simulate has no push_stepping keyword "
                                         "(stepping from the capture point); the sweep ran the balancer mode only")
def test_the_stepping_mode_ran(sweep):
    rows = read_rows(sweep)
    assert {r["mode"] for r in rows} == {"balancer", "stepping"}
    assert "stepping / balancer" in (sweep / "push_sweep.md").read_text()


@pytest.mark.skipif(not STEPPING, reason="the pendulum bound needs both modes")
def test_the_pendulum_bound_is_the_balancers_failing_force_plus_a_steps_most(sweep):
    """The balancer alone fell to 1500 N in both directions: the bound is 1500 N plus what
    `Robot.push_bound` says a step adds at the seed's push time; stepping stood at no force above
    it (it stood at 50 N only), and the picture marks it once per direction."""
    rows = read_rows(sweep)
    text = (sweep / "push_sweep.md").read_text()
    lines = text.splitlines()
    header = next(l for l in lines if l.startswith("| direction | pushed |"))
    columns = [c.strip() for c in header.strip("|").split("|")]
    assert columns[-1] == "pendulum bound N"
    robot = push_sweep.gaitmix.Robot()
    start = push_sweep.push_window()[0]
    assert SEEDS == 1  # so a direction's one push time is its bound's
    for line in lines[lines.index(header) + 2:lines.index(header) + 2 + len(DIRECTIONS)]:
        cells = [c.strip() for c in line.strip("|").split("|")]
        d = float(cells[0].rstrip("°"))
        t = next(float(r["push_t_s"]) for r in rows if float(r["direction_deg"]) == d)
        touchdown, reach, extra = robot.push_bound(round(t - start, 6), d, 0.1)
        assert 0.0 <= touchdown <= 0.64 + 1e-9 and 0.0 < reach <= 0.316 + 1e-9 and extra > 0.0
        assert float(cells[-1]) == pytest.approx(1500.0 + extra, abs=0.5)
    assert "Stepping runs that stood above their seed's bound: none." in text
    root = ET.parse(sweep / "push_sweep.svg").getroot()
    bars = [e for e in root.iter("{http://www.w3.org/2000/svg}line") if e.get("class") == "bound"]
    assert sorted(float(b.get("data-direction")) for b in bars) == sorted(DIRECTIONS)


def test_a_run_above_its_seeds_bound_is_listed():
    """A made-up sweep: the balancer fell to 200 N in seed 0; stepping stood at 400 N there,
    beyond 200 N plus what any step adds just after a touchdown (37 N forwards on H6, whose
    quickest step, 0.6 s, lands 0.64 s after it)."""
    window = push_sweep.push_window()
    t = round(window[0] + 0.9, 3)  # just after the fourth step's touchdown
    rows = [{"mode": m, "direction_deg": 0.0, "force_n": f, "seed": 0, "push_t_s": t, "fell": fell,
             "fell_at_s": None, "steps": 7, "sim_s": 1.0}
            for m, f, fell in [("balancer", 200.0, True), ("balancer", 400.0, True),
                               ("stepping", 200.0, False), ("stepping", 400.0, False)]]
    sweep = push_sweep.Sweep(["balancer", "stepping"], [0.0], [200.0, 400.0], [0], rows)
    bounds = push_sweep.pendulum_bounds(sweep, {"window": window, "duration": 0.1})
    assert bounds[0.0][0] == pytest.approx(200.0 + push_sweep.gaitmix.Robot().push_bound(0.9, 0.0)[2])
    assert 235.0 < bounds[0.0][0] < 240.0
    assert [(r["mode"], r["force_n"]) for r in push_sweep.above_bound(sweep, bounds)] == [("stepping", 400.0)]


@pytest.mark.parametrize("args, message", [
    (["--forces", "100,-50"], "a force is a magnitude"),
    (["--forces", ""], "an empty list"),
    (["--forces", "600:50:50"], "ends before it starts"),
    (["--forces", "50:600:0"], "must be positive"),
    (["--directions", "0,north"], "is not a number"),
    (["--directions", "inf"], "is not finite"),
    (["--modes", ""], "an empty list"),
    (["--modes", "balancer,hopping"], "is none of"),
    (["--seeds", "0"], "at least 1"),
    (["--workers", "two"], "is not an integer"),
    (["--steps", "3"], "at least"),
    (["--duration", "0"], "--duration must be in"),
    (["--address", "auto", "--workers", "2"], "a cluster (--address) has its own"),
])
def test_bad_arguments_are_refused(args, message, capsys):
    with pytest.raises(SystemExit) as e:
        push_sweep.main(["--out", "unused", *args])
    assert e.value.code == 2
    assert message in capsys.readouterr().err


def test_ranges_and_lists():
    assert push_sweep.forces_arg("50:200:50") == [50.0, 100.0, 150.0, 200.0]
    assert push_sweep.forces_arg("0.1:0.3:0.1") == [0.1, 0.2, 0.3]
    assert push_sweep.forces_arg("300,100,100") == [100.0, 300.0]
    assert push_sweep.directions_arg("0:315:45") == [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0]
    assert push_sweep.directions_arg("360,-90,90") == [0.0, 90.0, 270.0]


def test_the_seed_sets_the_push_time():
    window = push_sweep.push_window()
    start, length = window
    assert start == pytest.approx(3.2) and length == pytest.approx(1.0)  # Start 1.2 s, Normal 1.0 s
    times = [push_sweep.push_time(s, window) for s in range(20)]
    assert times == [push_sweep.push_time(s, window) for s in range(20)]
    assert all(start <= t < start + length for t in times)
    assert len(set(times)) > 15
    # Every cell and mode of a seed share its push time.
    todo = push_sweep.cases(["balancer", "stepping"], [0.0, 90.0], [50.0, 100.0], [0, 1], 0.1, 8)
    assert len(todo) == 16
    for c in todo:
        assert c.push_t == times[c.seed]


def test_a_failed_write_leaves_no_file(tmp_path):
    target = tmp_path / "push_sweep.csv"
    with pytest.raises(TypeError):
        push_sweep.write_whole(target, None)
    assert list(tmp_path.iterdir()) == []
    push_sweep.write_whole(target, "a\n")
    push_sweep.write_whole(target, "b\n")
    assert target.read_text() == "b\n"
    assert list(tmp_path.iterdir()) == [target]


def test_largest_survived_follows_its_definition():
    """Stood at 100, fell in one seed at 200, stood at 300: the largest survived is 100 (a
    survival above a fall does not count); every force stood: that force, flagged."""
    rows = []
    for f, fell in ((100.0, (False, False)), (200.0, (False, True)), (300.0, (False, False))):
        for seed, x in enumerate(fell):
            rows.append({"mode": "balancer", "direction_deg": 0.0, "force_n": f, "seed": seed, "fell": x})
            rows.append({"mode": "balancer", "direction_deg": 90.0, "force_n": f, "seed": seed, "fell": False})
    s = push_sweep.Sweep(["balancer"], [0.0, 90.0], [100.0, 200.0, 300.0], [0, 1], rows)
    assert push_sweep.largest_survived(s, "balancer", 0.0) == (100.0, False)
    assert push_sweep.largest_survived(s, "balancer", 90.0) == (300.0, True)
    assert push_sweep.survived_text(*push_sweep.largest_survived(s, "balancer", 90.0)) == "≥ 300"
    assert math.isclose(push_sweep.survived_counts(s)[("balancer", 0.0, 200.0)], 1)


def test_batches_take_every_run_once_strided():
    for n in range(1, 40):
        for size in range(1, 12):
            b = push_sweep.batches(n, size)
            assert sorted(i for x in b for i in x) == list(range(n))
            assert all(1 <= len(x) <= size for x in b)
            # Strided: batch k holds k, k + B, ...
            assert all(x == list(range(x[0], n, len(b))) for x in b)
    assert push_sweep.default_batch(576, 2) == 72
    assert push_sweep.default_batch(3, 8) == 1


def test_each_run_has_its_own_wall_time_and_the_table_its_cost(sweep):
    rows = read_rows(sweep)
    walls = [float(r["run_s"]) for r in rows]
    text = (sweep / "push_sweep.md").read_text()
    # On one worker the runs follow one another inside the sweep: each took some time, and
    # together no more than the sweep's wall time (the CSV's times are rounded to 1 ms each,
    # the table's wall time to 0.1 s).
    sweep_s = float(re.search(r"runs in (\d+\.\d) s of wall time", text).group(1))
    assert all(w > 0.0 for w in walls), walls
    assert sum(walls) <= sweep_s + 0.05 + 1e-3 * len(walls), (sum(walls), sweep_s)
    assert f"{BATCH} runs per Ray task" in text
    w = sorted(walls)
    median = w[len(w) // 2] if len(w) % 2 else (w[len(w) // 2 - 1] + w[len(w) // 2]) / 2
    # The table's median is of the unrounded times, the CSV's to the millisecond: 2 decimals
    # agree within half a hundredth and a millisecond.
    m = re.search(r"median (\d+\.\d\d) s", text)
    assert m, text
    assert abs(float(m.group(1)) - median) <= 0.006


def test_a_mujoco_run_is_the_same_walk_and_push_as_a_scenario():
    """The MuJoCo engine plays each run as a scenario file: the scenario_text of a case reads
    back as its walk in place (steps footprints (0, 0, 0), the left foot first) and its one
    push, exactly (the numbers written as Python's shortest round-trip text)."""
    import gaitmix

    rad = math.radians(135.0)
    fx, fy = 321.0 * math.cos(rad), 321.0 * math.sin(rad)
    case = push_sweep.Case("stepping", 135.0, 321.0, 3, 3.517, 0.1, 9, "mujoco")
    sc = gaitmix.Scenario.parse(push_sweep.scenario_text(case, fx, fy))
    assert sc.first == "left"
    assert sc.footprints == [(0.0, 0.0, 0.0)] * 9
    assert sc.pushes == [(3.517, 0.1, (fx, fy, 0.0), None)]
