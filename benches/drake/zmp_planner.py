#!/usr/bin/env python3
"""Planning one step: gaitmix's mixture against Drake's ZmpPlanner, both measured in one run.

Both take the next footprint of a walk and return a plan of the whole step that can be sampled
at any time afterwards; neither samples it here.

- gaitmix: ``Generator::plan_from``, two criterion benches on H6 (Rust), each from the walk's
  state and the footprint to the step's mixture of typical patterns, its weights and boundary
  state: ``generate_step_mixture`` (90 mm forward, 100 mm outward, the swing foot starting
  60 mm behind and 50 mm out: Eqs. (7)-(11) and the perpendicular mixture of Section 5.2,
  4 + 4 + 1 patterns) and ``generate_step_mixture_turning_displaced`` (from a turning walk at
  10 degrees to 15 degrees at (100, 30) mm: the mixture between the library's angles and the
  straight walk's displacement, the most terms a step plans).
- Drake: ``pydrake.planning.ZmpPlanner.Plan`` (Python, through Drake's own bindings) on the
  same step's designed ZMP: from between the feet to the stance sole in the first double
  support (0.1 s), held through single support (0.8 s), to between the new feet (0.1 s), then
  held 0.5 s so that the plan ends at rest, as the planner expects; the linear inverted
  pendulum at H6's cart height (635.1 mm), the planner's default weights. It solves the
  optimal preview control of the CoM (a Riccati equation and the step's exponential-plus-
  polynomial CoM trajectory).

They do different work for the same job: gaitmix mixes patterns built offline on the whole
multibody model, Drake plans the CoM of a point-mass model online. The ratio says how much
time each leaves the 1 ms control period, not that the two plans are equal.

Rounds alternate (criterion, then Drake) so that both see the machine in the same state; each
round prints both medians and their ratio.

Usage (from the repository's root):
    venv=$(bash scripts/drake-env.sh)
    $venv/bin/python benches/drake/zmp_planner.py [--rounds 3]
"""

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BENCHES = ["generate_step_mixture", "generate_step_mixture_turning_displaced"]
# H6: cart height (`gaitmix patterns inspect patterns/h6`), stance width, the bench's footprint.
Z_C = 0.6351
W0 = 0.176
START = (-0.06, W0 + 0.05)
LAND = (0.09, W0 + 0.10)


def gaitmix_median_ns(bench, measure_s):
    """The criterion median of one run of `bench`, ns."""
    cmd = [
        "cargo", "bench", "--locked", "-p", "gaitmix-benches", "--bench", "mixer", "--",
        "--exact", bench, "--warm-up-time", "1", "--measurement-time", str(measure_s),
        "--noplot",
    ]
    subprocess.run(cmd, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    est = ROOT / "target" / "criterion" / bench / "new" / "estimates.json"
    return json.loads(est.read_text())["median"]["point_estimate"]


def drake_step():
    """The step's designed ZMP as Drake takes it, and the CoM's start state (x, y, vx, vy)."""
    import numpy as np
    from pydrake.trajectories import PiecewisePolynomial

    # The stance (right) sole at the origin; the swing sole from START to LAND.
    mid0 = ((START[0] + 0.0) / 2, START[1] / 2)
    mid1 = ((LAND[0] + 0.0) / 2, LAND[1] / 2)
    t = [0.0, 0.1, 0.9, 1.0, 1.5]
    zmp = np.array([[mid0[0], 0.0, 0.0, mid1[0], mid1[0]], [mid0[1], 0.0, 0.0, mid1[1], mid1[1]]])
    return PiecewisePolynomial.FirstOrderHold(t, zmp), np.array([mid0[0], mid0[1], 0.0, 0.0])


def drake_median_ns(batches, per_batch):
    """The median over `batches` of the mean time of `per_batch` Plan calls, ns."""
    from pydrake.planning import ZmpPlanner

    zmp, x0 = drake_step()
    planner = ZmpPlanner()
    for _ in range(50):
        planner.Plan(zmp, x0, Z_C)
    assert planner.has_planned()
    times = []
    for _ in range(batches):
        t0 = time.perf_counter()
        for _ in range(per_batch):
            planner.Plan(zmp, x0, Z_C)
        times.append((time.perf_counter() - t0) / per_batch * 1e9)
    return statistics.median(times)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3, help="alternated rounds (default 3)")
    ap.add_argument("--measure-s", type=float, default=3.0, help="criterion measurement time")
    args = ap.parse_args()
    if args.rounds < 1 or not args.measure_s > 0:
        ap.error("--rounds must be at least 1 and --measure-s positive")
    try:
        import pydrake  # noqa: F401
    except ImportError:
        sys.exit("pydrake is missing: run with the venv of `bash scripts/drake-env.sh`")
    print("building the benchmark ...", file=sys.stderr)
    subprocess.run(
        ["cargo", "bench", "--locked", "-p", "gaitmix-benches", "--bench", "mixer", "--no-run"],
        cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    print("| round | Drake `ZmpPlanner.Plan` | " + " | ".join(f"`{b}`, ratio" for b in BENCHES) + " |")
    print("|---" * (2 + len(BENCHES)) + "|")
    ratios = {b: [] for b in BENCHES}
    for r in range(1, args.rounds + 1):
        g = {b: gaitmix_median_ns(b, args.measure_s) for b in BENCHES}
        d = drake_median_ns(batches=30, per_batch=100)
        cells = []
        for b in BENCHES:
            ratios[b].append(d / g[b])
            cells.append(f"{g[b]:.0f} ns, {d / g[b]:.0f}x")
        print(f"| {r} | {d / 1e3:.1f} µs | " + " | ".join(cells) + " |", flush=True)
    print()
    for b in BENCHES:
        print(f"{b}: {min(ratios[b]):.0f}x to {max(ratios[b]):.0f}x Drake's median over {args.rounds} rounds")


if __name__ == "__main__":
    main()
