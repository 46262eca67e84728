"""Walk a gaitmix robot in MuJoCo with the gaitmix controller in the loop.

    python examples/mujoco_walk.py examples/forward.toml        # a scenario file
    python examples/mujoco_walk.py --demo                       # examples/demo.toml
    python examples/mujoco_walk.py --demo --no-balancer --friction 0.5 --log walk.csv
    python examples/mujoco_walk.py examples/forward.toml --mass-error 0.1 --com-error-mm 10 \
        --sensor-delay-ms 2 --seed 3                            # what differs on hardware

Needs the ``gaitmix`` module (crates/py, built by maturin) and ``mujoco`` (PyPI, 4.x); both are
in the test environment of scripts/py-env.sh (``target/py-venv/bin/python``). The robot is H6
(models/h6) unless ``--robot`` names another robot.toml; its balancer gains come from that
file's ``[balancer]``. The model, the sensors and the loop are in ``mujoco_h6.py``, beside this
file. Prints the same figures as ``gaitmix sim``, and the servos' steps at their torque and
velocity limits (the URDF's; the servos are clamped to them); exits with status 1 when the robot
fell. ``--sensor-delay-ms``, ``--mass-error``, ``--com-error-mm`` and ``--friction`` make the
simulated robot differ from the controller's model as hardware does (seeded by ``--seed``;
``mujoco_h6.Settings``).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import gaitmix

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mujoco_h6  # noqa: E402

LEGEND = """\
fp mm / fp deg: largest footprint error, the landed swing sole against its command, relative to the stance sole
ZMP mean/p95:   |centre of pressure - reference ZMP|, mm, unfiltered, each foot's exact centre of pressure on its planned sole
offset mm:      largest torso offset of the balancer
torque:         largest applied servo torque over its limit (the URDF effort x [servo] torque_scale), any joint, any tick
demand:         the same for the PD law before the clamp: what a servo without a torque limit would have applied
min h mm:       lowest torso height; tilt deg: largest torso tilt; fell: torso below 80 % of its height or tilted over 15 deg
wall s/s:       wall-clock seconds per simulated second (the loop: controller, servos, sensors and MuJoCo)"""


def print_table(rows: list[tuple[str, mujoco_h6.WalkReport]]) -> None:
    """The run table, one row per walk."""
    print(f"{'run':<24} {'steps':>5} {'fell':>6} {'fp mm':>6} {'fp deg':>6} {'ZMP mean':>8} {'ZMP p95':>8} "
          f"{'offset mm':>9} {'torque':>6} {'demand':>6} {'min h mm':>8} {'tilt deg':>8} {'wall s/s':>8}")
    for name, r in rows:
        fell = f"{r.fell_at:.1f}s" if r.fell else ("cut" if r.cut else "no")
        print(f"{name:<24} {r.steps:>5} {fell:>6} {r.max_footprint_error * 1e3:>6.1f} "
              f"{math.degrees(r.max_footprint_yaw_error):>6.2f} {r.zmp_error_avg * 1e3:>8.1f} "
              f"{r.zmp_error_p95 * 1e3:>8.1f} {r.max_offset * 1e3:>9.1f} {r.max_torque_ratio:>6.2f} "
              f"{r.max_demanded_ratio:>6.2f} {r.min_torso_height * 1e3:>8.0f} {r.max_tilt_deg:>8.2f} "
              f"{r.wall_per_sim_s:>8.3f}")


def print_saturation(rows: list[tuple[str, mujoco_h6.WalkReport]]) -> None:
    """Each walk's servo steps at the torque and velocity limits, the three worst joints."""
    for name, r in rows:
        worst = ", ".join(f"{j} {t} torque / {v} velocity" for j, t, v in r.worst_joints(3)) or "none"
        print(f"servo limits, {name}: joint-steps at the torque limit {sum(r.torque_ticks.values())}, "
              f"at the velocity limit {sum(r.velocity_ticks.values())} (of {round(r.sim_s * 1000)} steps); "
              f"worst: {worst}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("scenario", nargs="?", type=Path, help="a scenario file (the `gaitmix run` format)")
    src.add_argument("--demo", action="store_true", help="the demo timeline, examples/demo.toml")
    ap.add_argument("--robot", type=Path, default=mujoco_h6.H6_TOML, help="robot.toml (default: H6)")
    ap.add_argument("--library", type=Path, help="the robot's pattern library folder (default: the built-in H6 library)")
    ap.add_argument("--no-balancer", action="store_true", help="switch the online balancer off")
    ap.add_argument("--seconds", type=float, default=300.0, help="simulated seconds at most (default 300)")
    ap.add_argument("--friction", type=float, default=1.0, help="sole-floor friction coefficient (default 1.0)")
    ap.add_argument("--sensor-delay-ms", type=int, default=0,
                    help="the controller reads sensors this many ms old (default 0)")
    ap.add_argument("--mass-error", type=float, default=0.0,
                    help="each link's mass and inertia scaled by a seeded factor in [1-E, 1+E] (default 0)")
    ap.add_argument("--com-error-mm", type=float, default=0.0,
                    help="each link's centre of mass shifted by a seeded vector of at most this norm, mm (default 0)")
    ap.add_argument("--seed", type=int, default=0, help="seed of the mass and CoM errors (default 0)")
    ap.add_argument("--cone", choices=("elliptic", "pyramidal"), default="elliptic",
                    help="MuJoCo's friction cone (default elliptic; pyramidal is not mirror-symmetric, mujoco_h6.py)")
    ap.add_argument("--no-torque-limit", action="store_true",
                    help="do not clamp the servo torques to the URDF efforts (to compare with)")
    ap.add_argument("--log", type=Path, help="CSV of every tick (columns: mujoco_h6.LOG_COLUMNS)")
    ap.add_argument("--steps", action="store_true", help="also print every step's footprint")
    ap.add_argument("--engine", choices=("rust", "python"), default="rust",
                    help="step the loop from Rust (default) or in Python, the reference (the same figures, ~4x slower)")
    ap.add_argument("--push-stepping", action="store_true",
                    help="step to catch a push (the scenario's [[push]] entries), as `gaitmix sim --push-stepping` does")
    a = ap.parse_args(argv)
    if a.push_stepping and a.engine != "rust":
        ap.error("--push-stepping runs in the loop stepped from Rust (--engine rust) only")
    if not (a.friction > 0 and a.seconds > 0):
        ap.error("--friction and --seconds must be positive")
    path = mujoco_h6.ROOT / "examples" / "demo.toml" if a.demo else a.scenario
    try:
        scenario = gaitmix.Scenario.read(path)
    except (OSError, gaitmix.ScenarioError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:
        settings = mujoco_h6.Settings(friction=a.friction, sensor_delay_ms=a.sensor_delay_ms,
                                      mass_error=a.mass_error, com_error_mm=a.com_error_mm, seed=a.seed,
                                      torque_limit=not a.no_torque_limit, cone=a.cone)
    except ValueError as e:
        ap.error(str(e))
    r = mujoco_h6.walk(scenario, a.robot, balancer=not a.no_balancer, settings=settings, max_s=a.seconds,
                       log=a.log, library=a.library, engine=a.engine, push_stepping=a.push_stepping)
    name = f"{path.stem}{' no balancer' if a.no_balancer else ''}{f' mu {a.friction:g}' if a.friction != 1 else ''}"
    if a.mass_error or a.com_error_mm or a.sensor_delay_ms:
        name += f" err s{a.seed}"
    if a.steps:
        for f in r.footprints:
            c, d = f.commanded, f.achieved
            print(f"  step {f.index:>3} {f.kind:<11} {f.foot:<5} commanded ({c[0]:+.3f}, {c[1]:+.3f}, "
                  f"{math.degrees(c[2]):+6.1f} deg) achieved ({d[0]:+.3f}, {d[1]:+.3f}, "
                  f"{math.degrees(d[2]):+6.1f} deg)  error {f.error_m * 1e3:.1f} mm")
    print_table([(name, r)])
    print(LEGEND)
    print_saturation([(name, r)])
    for index, fp, why in r.rejected:
        print(f"refused footprint {index} {fp}: {why}")
    for t, asked, made in r.captured:
        to = "kept (at the limits)" if made == asked else f"moved to ({made[0]:+.1f}, {made[1]:+.1f} mm, {made[2]:+.1f} deg)"
        print(f"push stepping at {t:.3f} s: footprint ({asked[0]:+.1f}, {asked[1]:+.1f} mm, {asked[2]:+.1f} deg) {to}")
    if r.ik_failures:
        print(f"{r.ik_failures} controller cycles without an IK solution")
    return 1 if r.fell else 0


if __name__ == "__main__":
    sys.exit(main())
