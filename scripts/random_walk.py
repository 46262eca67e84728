#!/usr/bin/env python3
"""Writes a seeded random walk over a robot's whole footprint domain as a scenario file.

    python3 scripts/random_walk.py [--seed N] [--steps N] [--forward MM] [--sideward MM]
                                   [--turn DEG] [--apart MM] > walk.toml

Each footprint: forward in [-forward, forward] mm with consecutive strides at most `apart` mm
apart, sideward in [0, sideward] mm, and, for half of the steps (chosen at random), a turn in
[-turn, turn] deg (at least 1 deg either way); the other half side-step. The first footprint is
straight (a turn commanded at rest starts with a straight start step). The defaults are H6's
limits; `examples/random_walk.toml` is the default output, `examples/random_paced_walk.toml`
the same with `--step-ms 600 1400`, and `examples/tern_random_paced_walk.toml` Tern's (`--forward
160 --sideward 44 --step-ms 990 1520`: whole tens of ms inside its pace families' 981-1526 ms).
"""
import argparse
import random


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=25)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--forward", type=float, default=160.0)
    ap.add_argument("--sideward", type=float, default=140.0)
    ap.add_argument("--turn", type=float, default=20.0)
    ap.add_argument("--apart", type=float, default=160.0)
    ap.add_argument("--step-ms", type=float, nargs=2, metavar=("LO", "HI"), default=None,
                    help="give each step a step time drawn from [LO, HI] ms (whole 10 ms)")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    print(f"# A seeded random walk over the footprint domain (python3 scripts/random_walk.py "
          f"--seed {a.seed} --steps {a.steps} --forward {a.forward:g} --sideward {a.sideward:g} "
          f"--turn {a.turn:g} --apart {a.apart:g}"
          + (f" --step-ms {a.step_ms[0]:g} {a.step_ms[1]:g}" if a.step_ms else "") + "):")
    print("# forward strides at most that far apart, half of the steps turning, the other half")
    print("# side-stepping, in random order. Every footprint is walked as commanded.")
    print('first = "left"')
    turning = set(rng.sample(range(1, a.steps), a.steps // 2))
    prev = 0.0
    for k in range(a.steps):
        lo = max(prev - a.apart, -a.forward)
        hi = min(prev + a.apart, a.forward)
        forward = round(rng.uniform(lo, hi), 1)
        sideward = round(rng.uniform(0.0, a.sideward), 1)
        print("\n[[step]]")
        print(f"forward_mm = {forward}")
        print(f"sideward_mm = {sideward}")
        if a.step_ms is not None:
            print(f"step_ms = {round(rng.uniform(*a.step_ms), -1):.0f}")
        if k in turning:
            turn = round(rng.uniform(1.0, a.turn), 1) * rng.choice([-1, 1])
            print(f"turn_deg = {turn}")
        prev = forward


if __name__ == "__main__":
    main()
