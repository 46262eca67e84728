"""Push recovery of the closed loop (gaitmix.simulate) swept on Ray: directions x forces x seeds
x modes, one Ray task per run; writes push_sweep.csv, push_sweep.md and push_sweep.svg.

    python examples/push_sweep.py --out sweep                          # a local Ray, 2 workers
    python examples/push_sweep.py --out sweep --workers 1 --modes balancer
    python examples/push_sweep.py --out sweep --directions 0,90 --forces 100:400:100 --seeds 2
    python examples/push_sweep.py --out sweep --scaling 1,2 --forces 150:400:50   # 1 vs 2 workers
    python examples/push_sweep.py --out sweep --address auto           # a cluster this machine is in
    python examples/push_sweep.py --out sweep --address ray://head:10001   # a remote cluster (Ray Client)

The walk: H6 (the built-in robot and library) steps in place, ``--steps`` footprints (0, 0, 0)
(a Start step, Normal steps, the walker's own Stop), balancer on. The push: one, at the torso,
``--duration`` s (0.1), horizontal, of force F N in direction D degrees in the world frame, in
which the robot starts at the origin facing +x: D = 0 pushes it forwards (towards +x, a push
from behind), 90 to its left (+y, from its right side), 180 backwards (-x, from the front),
270 to its right (-y). The seed sets the push's start time: uniform over the fourth step (the
third Normal one; the first three let the walk settle), drawn from ``random.Random(seed)``, so
seed k pushes at the same instant in every cell and every mode, and a sweep is reproducible.
The step durations come from ``gaitmix.Walker`` (H6: Start 1.2 s, then 1.0 s steps, so the push
starts in [3.2, 4.2) s). Fell: the simulation's own test (torso below 80 % of its height or
tilted over 15 degrees).

Engines (``--engine``): ``rapier``, ``gaitmix.simulate``'s closed loop (the default); ``mujoco``,
the same walk and push as a scenario (``[[step]]`` and ``[[push]]`` entries) played by
``examples/mujoco_h6.py``'s ``walk`` (MuJoCo, the loop stepped from Rust, torques clamped), which
needs the ``mujoco`` package beside gaitmix (on a cluster: on every node, with this repository's
``examples/`` at the same path).

Modes: ``balancer``, the online balancer alone (``push_stepping`` not passed: its default,
False); ``stepping``, ``gaitmix.simulate(..., push_stepping=True)``, where the step planner
moves the next footprint from the capture point when pushed. A gaitmix without the keyword
runs ``balancer`` only; asking it for ``stepping`` is an error before anything runs.

Largest survived, per mode and direction: the largest force F of the sweep such that the robot
stood in every seed at F and at every smaller force of the sweep ("none" when it fell at the
smallest; "≥ F" when it stood at every force swept, so the limit lies beyond the sweep).
push_sweep.md has that table, the ratio stepping / balancer per direction and, per mode, the
seeds survived in every cell; push_sweep.svg the same cells as a heat map, one panel per mode;
push_sweep.csv one row per run. Each file is written whole or not at all (a temporary file in
``--out``, then renamed).

Ray: without ``--address`` the script starts a single-node Ray on this machine with
``ray.init(num_cpus=WORKERS, include_dashboard=False)`` and stops it at the end. The runs go to
Ray in batches, one task per batch (``--batch`` runs each; by default enough batches for four
per CPU, so a worker that draws short runs takes another batch instead of idling at the end),
each task one CPU, so WORKERS batches go at once; batch k holds runs k, k + B, k + 2B, ... of
the sweep's order, so each mixes pushes that fall at once with walks that play out. Every run's
own wall time inside its worker is kept (the CSV's ``run_s``); the table says the per-run cost
(median and mean wall seconds per run, simulated seconds per wall second) beside the sweep's
wall time. ``--scaling 1,2`` runs the same sweep once per worker count, one after another, and
reports each wall time and the speed-up over the first (the files are those of the last). (Ray's processes listen on ports of their choosing on every
interface and address each other by the machine's own IP: Ray turns 127.0.0.1 into it.) That is what "Ray's local mode" means
for the tests (crates/py/tests/test_push_sweep.py, one CPU): the real scheduler, worker
processes and object store, on one machine. Ray's old serial in-process mode
(``ray.init(local_mode=True)``) no longer exists: Ray 2.61 raises RuntimeError for it. With
``--address`` (``auto``, ``HOST:6379``, ``ray://HOST:10001``) the tasks go to that cluster, as
many at once as it has CPUs; every node needs the same gaitmix installed in its Python, since a
task calls ``gaitmix.simulate``. The local Ray's usage statistics are off
(``RAY_USAGE_STATS_ENABLED=0``, unless set otherwise in the environment). Prints a progress line
per finished batch, then the sweep's wall time and the worker count; exits with 2 on a bad
argument.
"""

from __future__ import annotations

import argparse
import csv
import io
import logging
import math
import os
import random
import sys
import time
from pathlib import Path
from typing import Any, NamedTuple, Optional
from xml.sax.saxutils import escape

import gaitmix

MODES = ("balancer", "stepping")
ENGINES = ("rapier", "mujoco")
#: This file's folder: examples/mujoco_h6.py beside it plays the MuJoCo runs.
EXAMPLES = str(Path(__file__).resolve().parent)
#: Steps that let the walk settle before the pushed one (the Start and two Normal steps).
SETTLE_STEPS = 3
#: Longest simulated run, s (a walk of --steps ends by itself well before).
MAX_S = 120.0
CSV_COLUMNS = ("mode", "direction_deg", "force_n", "seed", "push_t_s", "fell", "fell_at_s", "steps", "sim_s", "run_s")
#: Batches per CPU when --batch is not given.
BATCHES_PER_CPU = 4


class Case(NamedTuple):
    """One run of the sweep."""

    mode: str
    direction: float
    """Degrees, world frame: 0 = +x (forwards), 90 = +y (left)."""
    force: float
    """N."""
    seed: int
    push_t: float
    """Start of the push, s."""
    duration: float
    """Of the push, s."""
    steps: int
    """Footprints (0, 0, 0)."""
    engine: str = "rapier"
    """The closed loop's physics: "rapier" or "mujoco"."""


class Sweep(NamedTuple):
    """What a sweep ran: its axes and every run's result (CSV_COLUMNS), in case order."""

    modes: list[str]
    directions: list[float]
    forces: list[float]
    seeds: list[int]
    rows: list[dict]


def has_push_stepping() -> bool:
    """Whether the installed gaitmix.simulate takes `push_stepping`. The call below has no walk,
    so a module that takes the keyword refuses it with ValueError and runs nothing; one that
    does not raises TypeError on the keyword first."""
    try:
        gaitmix.simulate(push_stepping=False)
    except TypeError as e:
        if "push_stepping" in str(e):
            return False
        raise
    except ValueError:
        return True
    return True


def run_case(case: Case) -> dict:
    """One closed-loop run: its CSV row (``run_s``: the run's wall time, s)."""
    t0 = time.perf_counter()
    rad = math.radians(case.direction)
    fx, fy = case.force * math.cos(rad), case.force * math.sin(rad)
    if case.engine == "mujoco":
        return {**run_in_mujoco(case, fx, fy), "run_s": time.perf_counter() - t0}
    extra: dict[str, Any] = {"push_stepping": True} if case.mode == "stepping" else {}
    try:
        r = gaitmix.simulate(
            footprints=[(0.0, 0.0, 0.0)] * case.steps,
            pushes=[(case.push_t, case.duration, fx, fy, 0.0)],
            balancer=True,
            max_s=MAX_S,
            **extra,
        )
    except TypeError as e:
        if extra and "push_stepping" in str(e):
            raise RuntimeError(f"the gaitmix of this Ray worker ({gaitmix.__file__}) has no push_stepping") from e
        raise
    return {
        "mode": case.mode,
        "direction_deg": case.direction,
        "force_n": case.force,
        "seed": case.seed,
        "push_t_s": case.push_t,
        "fell": r.fell,
        "fell_at_s": r.fell_at,
        "steps": r.steps,
        "sim_s": r.sim_s,
        "run_s": time.perf_counter() - t0,
    }


def scenario_text(case: Case, fx: float, fy: float) -> str:
    """The run as a scenario file: the walk in place and its push (at the torso's centre of
    mass), for the MuJoCo loop, which plays scenarios."""
    steps = "[[step]]\n" * case.steps
    return (f'first = "left"\n\n{steps}\n[[push]]\nt_s = {case.push_t!r}\nduration_s = {case.duration!r}\n'
            f"force_n = [{fx!r}, {fy!r}, 0.0]\n")


def run_in_mujoco(case: Case, fx: float, fy: float) -> dict:
    """One run in MuJoCo (``mujoco_h6.walk``): its CSV row but the wall time."""
    if EXAMPLES not in sys.path:
        sys.path.insert(0, EXAMPLES)
    import mujoco_h6

    r = mujoco_h6.walk(gaitmix.Scenario.parse(scenario_text(case, fx, fy)), max_s=MAX_S,
                       push_stepping=case.mode == "stepping")
    return {"mode": case.mode, "direction_deg": case.direction, "force_n": case.force, "seed": case.seed,
            "push_t_s": case.push_t, "fell": r.fell, "fell_at_s": r.fell_at, "steps": r.steps, "sim_s": r.sim_s}


def run_batch(batch: list[Case]) -> list[dict]:
    """One Ray task: the runs of `batch`, one after another; their rows in the same order."""
    return [run_case(c) for c in batch]


def batches(n: int, size: int) -> list[list[int]]:
    """The run indices 0..n-1 in batches of at most `size`: batch k of B holds k, k + B, k + 2B, ...
    (strided, so that a batch mixes runs of every part of the sweep's order)."""
    count = max(1, -(-n // max(1, size)))
    return [list(range(k, n, count)) for k in range(min(count, n))]


def default_batch(runs: int, cpus: int) -> int:
    """Runs per task for BATCHES_PER_CPU batches per CPU (at least one run)."""
    return max(1, -(-runs // (max(1, cpus) * BATCHES_PER_CPU)))


def push_window() -> tuple[float, float]:
    """Start and length, s, of the step a push falls in: the one after SETTLE_STEPS steps of the
    walk in place, from the walker's own step durations."""
    w = gaitmix.Walker(gaitmix.Robot())
    durations = [w.command(0.0, 0.0, 0.0).duration for _ in range(SETTLE_STEPS + 1)]
    return sum(durations[:SETTLE_STEPS]), durations[SETTLE_STEPS]


def push_time(seed: int, window: tuple[float, float]) -> float:
    """Seed -> the push's start, uniform over the window, on a 1 ms tick (so below its end)."""
    start, length = window
    return round(start + math.floor(random.Random(seed).random() * length * 1000) / 1000, 3)


def cases(modes: list[str], directions: list[float], forces: list[float], seeds: list[int],
          duration: float, steps: int, engine: str = "rapier") -> list[Case]:
    """Every run, ordered by mode, direction, force, seed."""
    window = push_window()
    at = {s: push_time(s, window) for s in seeds}
    return [Case(m, d, f, s, at[s], duration, steps, engine)
            for m in modes for d in directions for f in forces for s in seeds]


# ---------------------------------------------------------------------------------------------
# Arguments


def number_list(text: str) -> list[float]:
    """"a,b,c" or "start:stop:step" (stop included when the steps land on it) -> finite
    numbers, in the order given, duplicates dropped."""
    text = text.strip()
    if not text:
        raise argparse.ArgumentTypeError(f"an empty list")
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise argparse.ArgumentTypeError(f"a range is start:stop:step, got {text!r}")
        start, stop, step = (parse_number(p) for p in parts)
        if step <= 0:
            raise argparse.ArgumentTypeError(f"the step of {text!r} must be positive")
        if stop < start:
            raise argparse.ArgumentTypeError(f"the range {text!r} ends before it starts")
        n = math.floor((stop - start) / step + 1e-9)
        if n > 10_000:
            raise argparse.ArgumentTypeError(f"{text!r} has over 10000 values")
        values = [round(start + i * step, 9) for i in range(n + 1)]
    else:
        values = [parse_number(p) for p in text.split(",")]
    return list(dict.fromkeys(values))


def parse_number(text: str) -> float:
    """One finite number."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text.strip()!r} is not a number") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"{text.strip()!r} is not finite")
    return v


def forces_arg(text: str) -> list[float]:
    """--forces: N, each >= 0, sorted."""
    values = number_list(text)
    negative = [v for v in values if v < 0]
    if negative:
        raise argparse.ArgumentTypeError(f"a force is a magnitude (>= 0 N), got {negative[0]:g}")
    return sorted(values)


def directions_arg(text: str) -> list[float]:
    """--directions: degrees, taken modulo 360, sorted, duplicates dropped."""
    return sorted(dict.fromkeys(v % 360.0 for v in number_list(text)))


def modes_arg(text: str) -> list[str]:
    """--modes: names from MODES, comma separated."""
    names = [p.strip() for p in text.split(",") if p.strip()]
    if not names:
        raise argparse.ArgumentTypeError("an empty list")
    bad = [n for n in names if n not in MODES]
    if bad:
        raise argparse.ArgumentTypeError(f"{bad[0]!r} is none of {', '.join(MODES)}")
    return list(dict.fromkeys(names))


def positive_int(text: str, *, least: int) -> int:
    """An integer >= least."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if v < least:
        raise argparse.ArgumentTypeError(f"at least {least}, got {v}")
    return v


def parser() -> argparse.ArgumentParser:
    """The command line."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="folder for push_sweep.csv, .md and .svg (made if missing)")
    ap.add_argument("--address",
                    help="a running Ray cluster: auto, HOST:6379 or ray://HOST:10001 (default: start a local Ray)")
    ap.add_argument("--workers", type=lambda t: positive_int(t, least=1),
                    help="CPUs of the local Ray, so runs at once (default 2; not with --address)")
    ap.add_argument("--directions", type=directions_arg, default=directions_arg("0:315:45"),
                    help="push directions, degrees: 0 = +x (forwards), 90 = +y (left); a,b,c or start:stop:step "
                         "(default 0:315:45)")
    ap.add_argument("--forces", type=forces_arg, default=forces_arg("50:600:50"),
                    help="push forces, N; a,b,c or start:stop:step (default 50:600:50)")
    ap.add_argument("--seeds", type=lambda t: positive_int(t, least=1), default=3,
                    help="seeds 0..K-1, each a push start time within the fourth step (default 3)")
    ap.add_argument("--modes", type=modes_arg, default=list(MODES),
                    help="balancer (the balancer alone) and/or stepping (push_stepping=True) (default both)")
    ap.add_argument("--steps", type=lambda t: positive_int(t, least=SETTLE_STEPS + 3), default=8,
                    help=f"footprints (0, 0, 0) of the walk in place (default 8, at least {SETTLE_STEPS + 3})")
    ap.add_argument("--duration", type=parse_number, default=0.1,
                    help="of the push, s (default 0.1)")
    ap.add_argument("--engine", choices=ENGINES, default="rapier",
                    help="the closed loop's physics: rapier (gaitmix.simulate, default) or mujoco (examples/mujoco_h6.py)")
    ap.add_argument("--batch", type=lambda t: positive_int(t, least=1),
                    help=f"runs per Ray task (default: {BATCHES_PER_CPU} batches per CPU)")
    ap.add_argument("--scaling", type=lambda t: [positive_int(p, least=1) for p in t.split(",")],
                    help="worker counts, e.g. 1,2: the same sweep on a local Ray of each, one after another, "
                         "and the speed-up (not with --address or --workers)")
    return ap


# ---------------------------------------------------------------------------------------------
# Ray


def start_ray(address: Optional[str], workers: int) -> int:
    """Connects to the cluster at `address`, or starts a local one of `workers` CPUs; returns the
    number of runs that go at once (the cluster's CPUs)."""
    import ray

    if address is None:
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        ray.init(num_cpus=workers, include_dashboard=False, logging_level=logging.WARNING,
                 object_store_memory=100 * 1024 * 1024)
        return workers
    ray.init(address=address, logging_level=logging.WARNING)
    return int(ray.cluster_resources().get("CPU", 0))


def run_on_ray(todo: list[Case], *, batch: int = 1, progress=print) -> list[dict]:
    """The cases in Ray tasks of `batch` runs each (one CPU per task, [`batches`]); a progress
    line as each batch comes in. Returns the rows in case order."""
    import ray
    from ray import cloudpickle

    # Tasks are shipped by value: a Ray worker cannot import this file as a module.
    if __name__ != "__main__":
        cloudpickle.register_pickle_by_value(sys.modules[__name__])
    task = ray.remote(num_cpus=1)(run_batch)
    t0 = time.monotonic()
    index = {}
    for b in batches(len(todo), batch):
        index[task.remote([todo[i] for i in b])] = b
    rows: list[Optional[dict]] = [None] * len(todo)
    pending = list(index)
    done = 0
    while pending:
        ready, pending = ray.wait(pending, num_returns=1)
        for ref in ready:
            b = index[ref]
            got = ray.get(ref)
            if len(got) != len(b):
                raise RuntimeError(f"a Ray task returned {len(got)} rows for {len(b)} runs")
            stood = 0
            for i, row in zip(b, got):
                rows[i] = row
                stood += not row["fell"]
            done += len(b)
            first = todo[b[0]]
            progress(f"[{done}/{len(todo)}] {time.monotonic() - t0:7.1f} s  a batch of {plural(len(b), 'run')} "
                     f"(from {first.mode} {first.direction:g} deg {first.force:g} N seed {first.seed}): "
                     f"{stood} stood, {len(b) - stood} fell, {sum(r['run_s'] for r in got):.1f} s of runs")
    return rows  # type: ignore[return-value]


def run_cost(rows: list[dict]) -> dict:
    """The per-run cost: median and mean wall seconds per run inside the workers, and the
    simulated seconds per wall second over all runs."""
    walls = sorted(r["run_s"] for r in rows)
    n = len(walls)
    median = walls[n // 2] if n % 2 else 0.5 * (walls[n // 2 - 1] + walls[n // 2])
    total = sum(walls)
    return {"median_s": median, "mean_s": total / n, "rtf": sum(r["sim_s"] for r in rows) / total if total else 0.0}


# ---------------------------------------------------------------------------------------------
# Results


def survived_counts(sweep: Sweep) -> dict[tuple[str, float, float], int]:
    """(mode, direction, force) -> seeds in which the robot stood."""
    n = {(m, d, f): 0 for m in sweep.modes for d in sweep.directions for f in sweep.forces}
    for r in sweep.rows:
        if not r["fell"]:
            n[(r["mode"], r["direction_deg"], r["force_n"])] += 1
    return n


def largest_survived(sweep: Sweep, mode: str, direction: float) -> tuple[Optional[float], bool]:
    """The largest force F of the sweep such that every seed stood at F and at every smaller
    force (None if it fell at the smallest), and whether that is every force swept."""
    n = survived_counts(sweep)
    best = None
    for f in sweep.forces:
        if n[(mode, direction, f)] < len(sweep.seeds):
            return best, False
        best = f
    return best, True


def pendulum_bounds(sweep: Sweep, meta: dict) -> Optional[dict[float, dict[int, float]]]:
    """Direction -> seed -> the largest push stepping could stand by the pendulum's bound
    (`gaitmix.Robot.push_bound`, `gaitmix robot push-bound`): the smallest force the balancer
    alone fell to in that seed and direction (its limit lies below it) plus the most a step adds
    for that seed's push time. A seed in which the balancer alone never fell has no bound. None
    without both modes or with a gaitmix that has no push_bound."""
    if not ("balancer" in sweep.modes and "stepping" in sweep.modes and hasattr(gaitmix.Robot, "push_bound")):
        return None
    robot = gaitmix.Robot()
    start = meta["window"][0]
    at = {r["seed"]: r["push_t_s"] for r in sweep.rows}
    out: dict[float, dict[int, float]] = {}
    for d in sweep.directions:
        out[d] = {}
        for s in sweep.seeds:
            fails = [r["force_n"] for r in sweep.rows
                     if r["mode"] == "balancer" and r["direction_deg"] == d and r["seed"] == s and r["fell"]]
            if fails and s in at:
                # On the push's 1 ms tick: 4.1 - 3.2 is 0.8999999999999995 in floating point.
                _, _, extra = robot.push_bound(round(at[s] - start, 6), d, meta["duration"])
                out[d][s] = min(fails) + extra
    return out


def above_bound(sweep: Sweep, bounds: dict[float, dict[int, float]]) -> list[dict]:
    """The stepping runs that stood at a force above their seed's pendulum bound: none, unless the
    simulation or the bound is wrong."""
    return [r for r in sweep.rows
            if r["mode"] == "stepping" and not r["fell"] and r["seed"] in bounds.get(r["direction_deg"], {})
            and r["force_n"] > bounds[r["direction_deg"]][r["seed"]]]


def survived_text(value: Optional[float], every: bool) -> str:
    """A largest-survived cell."""
    if value is None:
        return "none"
    return f"≥ {value:g}" if every else f"{value:g}"


def direction_name(d: float) -> str:
    """What a direction pushes the robot towards."""
    names = {0: "forwards (+x)", 45: "forwards left", 90: "left (+y)", 135: "backwards left", 180: "backwards (-x)",
             225: "backwards right", 270: "right (-y)", 315: "forwards right"}
    return names.get(int(d), "") if float(d).is_integer() else ""


def axis_text(values: list[float], unit: str) -> str:
    """A sweep axis in words."""
    if len(values) > 2:
        steps = {round(b - a, 9) for a, b in zip(values, values[1:])}
        if len(steps) == 1:
            return f"{values[0]:g}-{values[-1]:g} {unit} every {steps.pop():g} {unit}"
    return ", ".join(f"{v:g}" for v in values) + f" {unit}"


def markdown(sweep: Sweep, meta: dict) -> str:
    """push_sweep.md: the largest survived per mode and direction, then every cell."""
    out = io.StringIO()
    w = meta["window"]
    out.write("# Push sweep\n\n")
    engine = {"rapier": "rapier (gaitmix.simulate)", "mujoco": "MuJoCo (examples/mujoco_h6.py)"}[meta.get("engine", "rapier")]
    out.write(f"H6 stepping in place in {engine} ({meta['steps']} footprints (0, 0, 0), balancer on); one push of "
              f"{meta['duration']:g} s at the torso, starting within [{w[0]:g}, {w[0] + w[1]:g}) s as each seed "
              f"draws it; directions {axis_text(sweep.directions, 'deg')} (0 = towards +x, forwards; 90 = towards +y, "
              f"left); forces {axis_text(sweep.forces, 'N')}; seeds {', '.join(map(str, sweep.seeds))}. "
              f"{len(sweep.rows)} runs in {meta['wall_s']:.1f} s of wall time on "
              f"{plural(meta['workers'], 'Ray worker')} "
              f"({meta['where']}), {plural(meta['batch'], 'run')} per Ray task. Per run (inside the workers): "
              f"median {meta['cost']['median_s']:.2f} s, mean {meta['cost']['mean_s']:.2f} s of wall time, "
              f"{meta['cost']['rtf']:.1f} simulated seconds per wall second.\n\n")
    if len(meta.get("scaling", [])) > 1:
        base = meta["scaling"][0]
        out.write("The same sweep on each worker count, one after another (wall time of the runs, Ray's start "
                  "excluded):\n\n| workers | wall s | speed-up over " + plural(base["workers"], "worker") + " | "
                  "per-run median s |\n|---|---|---|---|\n")
        for sc in meta["scaling"]:
            out.write(f"| {sc['workers']} | {sc['wall_s']:.1f} | {base['wall_s'] / sc['wall_s']:.2f}x | "
                      f"{sc['cost']['median_s']:.2f} |\n")
        out.write("\n")
    out.write("Largest survived, N: the largest force F of the sweep such that the robot stood in every seed at "
              "F and at every smaller force of the sweep (none: it fell at the smallest; ≥: it stood at every "
              "force swept).\n\n")
    both = "balancer" in sweep.modes and "stepping" in sweep.modes
    bounds = pendulum_bounds(sweep, meta)
    head = (["direction", "pushed"] + [f"{m} N" for m in sweep.modes] + (["stepping / balancer"] if both else [])
            + (["pendulum bound N"] if bounds is not None else []))
    out.write("| " + " | ".join(head) + " |\n" + "|---" * len(head) + "|\n")
    for d in sweep.directions:
        best = {m: largest_survived(sweep, m, d) for m in sweep.modes}
        cells = [f"{d:g}°", direction_name(d)] + [survived_text(*best[m]) for m in sweep.modes]
        if both:
            (b, _), (s, s_every) = best["balancer"], best["stepping"]
            cells.append("n/a" if not b else ("≥ " if s_every else "") + f"{(s or 0.0) / b:.2f}")
        if bounds is not None:
            cells.append(f"{min(bounds[d].values()):.0f}" if bounds[d] else "n/a")
        out.write("| " + " | ".join(cells) + " |\n")
    if bounds is not None:
        beyond = above_bound(sweep, bounds)
        out.write("\nPendulum bound, N: the largest push stepping could stand in every seed by the linear inverted "
                  "pendulum (`gaitmix robot push-bound`): per seed, the smallest force the balancer alone fell to plus "
                  "the most a step adds at that seed's push time, the smallest over the seeds (n/a: the balancer "
                  "alone never fell). Stepping runs that stood above their seed's bound: "
                  + (", ".join(f"{r['direction_deg']:g}° {r['force_n']:g} N seed {r['seed']}" for r in beyond)
                     if beyond else "none") + ".\n")
    n = survived_counts(sweep)
    for m in sweep.modes:
        out.write(f"\n{m}: seeds survived of {len(sweep.seeds)}, by direction (rows) and force N (columns)\n\n")
        out.write("| direction | " + " | ".join(f"{f:g}" for f in sweep.forces) + " |\n")
        out.write("|---" * (1 + len(sweep.forces)) + "|\n")
        for d in sweep.directions:
            out.write(f"| {d:g}° | " + " | ".join(str(n[(m, d, f)]) for f in sweep.forces) + " |\n")
    return out.getvalue()


def cell_colour(fraction: float) -> str:
    """Red (fell in every seed) through yellow to green (stood in every seed)."""
    red, green = (215, 48, 39), (26, 152, 80)
    mid = (254, 224, 139)
    a, b, t = (red, mid, fraction * 2) if fraction <= 0.5 else (mid, green, fraction * 2 - 1)
    return "#" + "".join(f"{round(x + (y - x) * t):02x}" for x, y in zip(a, b))


def force_x(forces: list[float], f: float) -> float:
    """Where force `f` falls on a row of cells of `forces` (cell j spans [j, j + 1), its force at
    its middle), linear between cell middles and clipped to the row."""
    if f <= forces[0]:
        return 0.5 if f == forces[0] else 0.0
    for j in range(len(forces) - 1):
        if forces[j] <= f <= forces[j + 1]:
            return j + 0.5 + (f - forces[j]) / (forces[j + 1] - forces[j])
    return float(len(forces))


def svg(sweep: Sweep, meta: dict) -> str:
    """push_sweep.svg: per mode a grid of direction (rows) by force (columns), each cell coloured by
    the share of seeds that stood, the largest survived force outlined; in the stepping panel a
    bar where the pendulum's bound falls (`pendulum_bounds`)."""
    cw, ch, left, top, gap = 38, 24, 150, 70, 40
    panel_w = left + cw * len(sweep.forces)
    width = max(panel_w * len(sweep.modes) + gap * (len(sweep.modes) - 1) + 20, 820)
    height = top + ch * len(sweep.directions) + 70
    n = survived_counts(sweep)
    k = len(sweep.seeds)
    bounds = pendulum_bounds(sweep, meta)
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="11">',
        f'<rect width="{width}" height="{height}" fill="white"/>',
        f'<text x="10" y="18" font-size="14">Push survival: H6 stepping in place in '
        f'{"MuJoCo" if meta.get("engine") == "mujoco" else "rapier"}, {meta["duration"]:g} s at the torso, '
        f'{k} seed{"s" if k > 1 else ""} per cell ({escape(meta["where"])}, {meta["wall_s"]:.0f} s)</text>',
    ]
    for p, m in enumerate(sweep.modes):
        x0 = p * (panel_w + gap)
        parts.append(f'<g class="panel" data-mode="{m}">')
        parts.append(f'<text x="{x0 + left}" y="{top - 34}" font-size="13" font-weight="bold">{m}</text>')
        parts.append(f'<text x="{x0 + left}" y="{top - 20}">force, N</text>')
        for j, f in enumerate(sweep.forces):
            parts.append(f'<text x="{x0 + left + j * cw + cw / 2}" y="{top - 5}" text-anchor="middle">{f:g}</text>')
        for i, d in enumerate(sweep.directions):
            y = top + i * ch
            label = f"{d:g}° {direction_name(d)}".strip()
            parts.append(f'<text x="{x0 + left - 6}" y="{y + ch / 2 + 4}" text-anchor="end">{escape(label)}</text>')
            best, _ = largest_survived(sweep, m, d)
            for j, f in enumerate(sweep.forces):
                s = n[(m, d, f)]
                x = x0 + left + j * cw
                parts.append(
                    f'<rect class="cell" data-mode="{m}" data-direction="{d:g}" data-force="{f:g}" '
                    f'data-survived="{s}" data-seeds="{k}" x="{x}" y="{y}" width="{cw}" height="{ch}" '
                    f'fill="{cell_colour(s / k)}" stroke="white">'
                    f'<title>{m}, {d:g}°, {f:g} N: stood in {s} of {k}</title></rect>'
                )
                if k > 1:
                    parts.append(f'<text x="{x + cw / 2}" y="{y + ch / 2 + 4}" text-anchor="middle">{s}/{k}</text>')
                if best is not None and f == best:
                    parts.append(f'<rect x="{x + 1.5}" y="{y + 1.5}" width="{cw - 3}" height="{ch - 3}" fill="none" '
                                 f'stroke="black" stroke-width="2"/>')
            if m == "stepping" and bounds is not None and bounds[d]:
                bx = x0 + left + force_x(sweep.forces, min(bounds[d].values())) * cw
                parts.append(f'<line class="bound" data-direction="{d:g}" x1="{bx:.1f}" y1="{y + 1}" x2="{bx:.1f}" '
                             f'y2="{y + ch - 1}" stroke="#2b2bd9" stroke-width="3"/>')
        parts.append("</g>")
    y = top + ch * len(sweep.directions) + 22
    for i, (frac, text) in enumerate([(0.0, "fell in every seed"), (0.5, "some seeds"), (1.0, "stood in every seed")]):
        x = 10 + i * 170
        parts.append(f'<rect x="{x}" y="{y}" width="14" height="14" fill="{cell_colour(frac)}"/>')
        parts.append(f'<text x="{x + 20}" y="{y + 11}">{text}</text>')
    parts.append(f'<rect x="{10 + 3 * 170}" y="{y}" width="14" height="14" fill="none" stroke="black" '
                 'stroke-width="2"/>')
    parts.append(f'<text x="{30 + 3 * 170}" y="{y + 11}">largest survived</text>')
    if bounds is not None:
        parts.append(f'<line x1="{10 + 4 * 170 + 7}" y1="{y}" x2="{10 + 4 * 170 + 7}" y2="{y + 14}" stroke="#2b2bd9" '
                     'stroke-width="3"/>')
        parts.append(f'<text x="{30 + 4 * 170}" y="{y + 11}">pendulum bound</text>')
    parts.append(f'<text x="10" y="{y + 34}">direction: 0° pushes towards +x (forwards), 90° towards +y (left), '
                 '180° towards -x (backwards), 270° towards -y (right)</text>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def csv_text(sweep: Sweep) -> str:
    """push_sweep.csv: one row per run."""
    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=CSV_COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in sweep.rows:
        w.writerow({**r, "fell": int(r["fell"]), "fell_at_s": "" if r["fell_at_s"] is None else f"{r['fell_at_s']:.3f}",
                    "direction_deg": f"{r['direction_deg']:g}", "force_n": f"{r['force_n']:g}",
                    "push_t_s": f"{r['push_t_s']:.3f}", "sim_s": f"{r['sim_s']:.3f}", "run_s": f"{r['run_s']:.3f}"})
    return out.getvalue()


def write_whole(path: Path, text: str) -> None:
    """Writes `path` through a temporary file beside it, renamed over it once complete."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "x", encoding="utf-8", newline="") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def plural(n: int, word: str) -> str:
    """"1 seed", "3 seeds"."""
    return f"{n} {word}{'' if n == 1 else 's'}"


def main(argv: Optional[list[str]] = None) -> int:
    ap = parser()
    a = ap.parse_args(argv)
    if not 0 < a.duration <= 10:
        ap.error("--duration must be in (0, 10] s")
    if a.address is not None and a.workers is not None:
        ap.error("--workers sets the CPUs of a local Ray; a cluster (--address) has its own")
    if "stepping" in a.modes and not has_push_stepping():
        ap.error(f"--modes stepping needs gaitmix.simulate(push_stepping=...), which the installed gaitmix "
                 f"({gaitmix.__file__}) does not take: install a newer wheel, or run --modes balancer")
    if a.scaling is not None and (a.address is not None or a.workers is not None):
        ap.error("--scaling starts a local Ray of each worker count; not with --address or --workers")
    counts = a.scaling if a.scaling is not None else [a.workers or 2]
    seeds = list(range(a.seeds))
    if a.engine == "mujoco":
        try:
            import mujoco  # noqa: F401
        except ImportError:
            ap.error("--engine mujoco needs the mujoco package in this Python (pip install mujoco)")
    todo = cases(a.modes, a.directions, a.forces, seeds, a.duration, a.steps, a.engine)
    a.out.mkdir(parents=True, exist_ok=True)
    import ray

    scaling = []
    for count in counts:
        t0 = time.monotonic()
        workers = start_ray(a.address, count)
        started = time.monotonic() - t0
        batch = a.batch or default_batch(len(todo), workers)
        where = f"a local Ray of {plural(workers, 'CPU')}" if a.address is None else f"the Ray cluster at {a.address}"
        print(f"{len(todo)} runs ({plural(len(a.modes), 'mode')} x {plural(len(a.directions), 'direction')} x "
              f"{plural(len(a.forces), 'force')} x {plural(len(seeds), 'seed')}) on {where}, "
              f"{plural(batch, 'run')} per task; Ray started in {started:.1f} s",
              flush=True)
        try:
            t1 = time.monotonic()
            rows = run_on_ray(todo, batch=batch, progress=lambda line: print(line, flush=True))
            wall = time.monotonic() - t1
        finally:
            ray.shutdown()
        scaling.append({"workers": workers, "wall_s": wall, "cost": run_cost(rows)})
    sweep = Sweep(a.modes, a.directions, a.forces, seeds, rows)
    meta = {"steps": a.steps, "duration": a.duration, "window": push_window(), "wall_s": wall, "workers": workers,
            "engine": a.engine,
            "where": where, "batch": batch, "cost": run_cost(rows), "scaling": scaling}
    write_whole(a.out / "push_sweep.csv", csv_text(sweep))
    table = markdown(sweep, meta)
    write_whole(a.out / "push_sweep.md", table)
    write_whole(a.out / "push_sweep.svg", svg(sweep, meta))
    print(table)
    c = meta["cost"]
    print(f"sweep: {len(todo)} runs in {wall:.1f} s of wall time on {plural(workers, 'Ray worker')} ({where}); "
          f"per run: median {c['median_s']:.2f} s, mean {c['mean_s']:.2f} s; wrote {a.out / 'push_sweep.csv'}, .md, .svg")
    for sc in scaling[1:]:
        print(f"scaling: {plural(sc['workers'], 'worker')} {sc['wall_s']:.1f} s against "
              f"{plural(scaling[0]['workers'], 'worker')} {scaling[0]['wall_s']:.1f} s: "
              f"{scaling[0]['wall_s'] / sc['wall_s']:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
