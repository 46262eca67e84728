"""Per-call cost of gaitmix.Controller.step from Python (it must fit a 1 ms loop).

Times `Walker.tick()` + `Controller.step(tick, left_wrench, right_wrench)` over a continuous
walk, in batches; prints the median and the 99th percentile per call over the batches. A bench
script, not a test: nothing asserts a time.

    target/py-venv/bin/python crates/py/bench_controller.py
"""

import statistics
import time

import numpy as np

import gaitmix


def main(batches=50, per_batch=1000):
    robot = gaitmix.Robot()
    w = gaitmix.Walker(robot)
    ctl = gaitmix.Controller(robot)
    f = robot.mass * 9.81 / 2
    wrench = np.array([0.0, 0.0, f, 0.0, 0.0, 0.0])
    step_only, both = [], []
    for _ in range(batches):
        t0 = time.perf_counter_ns()
        ticks = []
        for _ in range(per_batch):
            if w.queued == 0 and (fp := w.plan(0.8, 0.0, 0.0)) is not None:
                w.command(*fp)
            ticks.append(w.tick())
        t1 = time.perf_counter_ns()
        for t in ticks:
            ctl.step(t, wrench, wrench)
        t2 = time.perf_counter_ns()
        step_only.append((t2 - t1) / per_batch)
        both.append((t2 - t0) / per_batch)
    for name, v in [("Controller.step", step_only), ("Walker.tick + Controller.step", both)]:
        v = sorted(v)
        p99 = v[min(len(v) - 1, int(0.99 * len(v)))]
        print(f"{name:32s} median {statistics.median(v) / 1e3:6.2f} us   p99 {p99 / 1e3:6.2f} us  ({batches} x {per_batch} calls)")


if __name__ == "__main__":
    main()
