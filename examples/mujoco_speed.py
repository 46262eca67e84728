"""How fast the MuJoCo closed loop runs against MuJoCo's own physics, on one robot, in one run.

    python examples/mujoco_speed.py [SCENARIO] [--robot ROBOT_TOML --library LIB]

Three figures, each in wall seconds per simulated second (lower is faster), measured one after
the other in this process:

- ``bare``: ``mujoco.mj_step`` alone on the same compiled model (``MujocoRobot``), as many steps
  as the walk takes, from the walker's rest pose with the servos holding it;
- ``rust``: ``mujoco_h6.walk`` stepped from Rust (``engine="rust"``, the default): the walker,
  the controller, the servos' clamps, the sensors and the figures of every tick;
- ``python``: the same loop in Python (``engine="python"``), the reference.

and the ratios rust / bare and python / bare. Default scenario: examples/demo.toml on H6.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import mujoco

import gaitmix

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mujoco_h6  # noqa: E402


def bare_s_per_s(robot_toml: Path, library, steps: int) -> float:
    """Wall seconds per simulated second of ``mj_step`` alone on the walk's model."""
    robot = gaitmix.Robot(robot_toml)
    walker = gaitmix.Walker(robot, library=library)
    sim = mujoco_h6.MujocoRobot(robot.joint_names, robot_toml, mujoco_h6.Settings(), walker.dt)
    tick = walker.tick()
    q0 = robot.legs_ik(tick.torso, tick.left, tick.right)
    sim.set_rest(tick.torso, q0)
    sim.command(q0, q0 * 0.0)
    m, d = sim.model, sim.data
    start = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    return (time.perf_counter() - start) / (steps * walker.dt)


def main() -> None:
    root = Path(__file__).resolve().parent.parent
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", type=Path, default=root / "examples" / "demo.toml")
    ap.add_argument("--robot", type=Path, default=mujoco_h6.H6_TOML)
    ap.add_argument("--library", type=Path, default=None)
    a = ap.parse_args()
    sc = gaitmix.Scenario.read(a.scenario)
    figures = {}
    steps = None
    for engine in ("rust", "python"):
        r = mujoco_h6.walk(sc, a.robot, library=a.library, engine=engine)
        figures[engine] = r.wall_per_sim_s
        steps = round(r.sim_s / 1e-3)
    figures["bare"] = bare_s_per_s(a.robot, a.library, steps)
    bare = figures["bare"]
    print(f"{a.scenario.name}: {steps} steps of 1 ms on {a.robot.parent.name}, MuJoCo {mujoco.__version__}")
    for name in ("bare", "rust", "python"):
        ratio = "" if name == "bare" else f"  ({figures[name] / bare:.2f}x bare)"
        print(f"  {name:6s} {figures[name]:.4f} s per simulated second, {1 / figures[name]:.1f}x real time{ratio}")


if __name__ == "__main__":
    main()
