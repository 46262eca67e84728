"""The balancer variants of gaitmix_core::compliance side by side, on the same walks, in MuJoCo
(mujoco_h6.walk) and in the project's rapier simulation (gaitmix.simulate, the loop of
`gaitmix sim`): the balancer-variants table of docs/results.md.

    python examples/compare_balancers.py                 # every variant, friction 1.0 (~10 min)
    python examples/compare_balancers.py --friction 0.5 --engines mujoco
    python examples/compare_balancers.py --variants "torso shift" "landing hold"

Each variant is H6's robot.toml with extra `[balancer]` keys (written to a temporary folder,
its `urdf` pointing back at models/h6/h6.urdf). Prints one markdown row per variant: per walk,
"mean / p95" of |centre of pressure - reference ZMP| in mm, or when it fell.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import gaitmix

sys.path.insert(0, str(Path(__file__).resolve().parent))
import mujoco_h6  # noqa: E402

#: Name -> the [balancer] keys added to H6's robot.toml.
VARIANTS: dict[str, dict[str, object]] = {
    "torso shift": {},
    "+ ankle 3e-4": {"ankle_gain": 3e-4},
    "+ ankle 1e-3": {"ankle_gain": 1e-3},
    "+ ankle 3e-3": {"ankle_gain": 3e-3},
    "+ landing hold": {"landing_hold": True},
    "+ force 3e-6": {"force_gain": 3e-6},
    "+ force 3e-5": {"force_gain": 3e-5},
    "+ ankle 3e-4, landing hold, force 3e-6": {"ankle_gain": 3e-4, "landing_hold": True, "force_gain": 3e-6},
}
WALKS = ("forward", "full_range", "demo")


def variant_toml(path: Path, keys: dict[str, object]) -> Path:
    """H6's robot.toml with `keys` added to its [balancer] (its last section), written to
    `path`."""
    text = mujoco_h6.H6_TOML.read_text()
    if not text[text.rindex("\n["):].startswith("\n[balancer]"):
        raise ValueError("[balancer] is not the last section of H6's robot.toml")
    text = text.replace('urdf = "h6.urdf"', f'urdf = "{mujoco_h6.H6_TOML.parent / "h6.urdf"}"', 1)
    for k, v in keys.items():
        text += f"\n{k} = {str(v).lower() if isinstance(v, bool) else v}"
    path.write_text(text.rstrip("\n") + "\n")
    return path


def cell(fell: bool, fell_at: float | None, mean: float, p95: float) -> str:
    """One table cell."""
    return f"falls {fell_at:.1f} s" if fell else f"{mean * 1e3:.1f} / {p95 * 1e3:.1f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--friction", type=float, default=1.0, help="MuJoCo's sole-floor friction (rapier: 1.0)")
    ap.add_argument("--engines", nargs="+", default=["mujoco", "rapier"], choices=["mujoco", "rapier"])
    ap.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    a = ap.parse_args()
    scenarios = {w: gaitmix.Scenario.read(mujoco_h6.ROOT / "examples" / f"{w}.toml") for w in WALKS}
    header = " | ".join(f"{e} {w}" for e in a.engines for w in WALKS)
    print(f"| variant | {header} |")
    print("|---" * (1 + len(a.engines) * len(WALKS)) + "|")
    with tempfile.TemporaryDirectory() as tmp:
        for i, name in enumerate(a.variants):
            toml = variant_toml(Path(tmp) / f"robot{i}.toml", VARIANTS[name])
            cells = []
            for engine in a.engines:
                for w in WALKS:
                    if engine == "mujoco":
                        r = mujoco_h6.walk(scenarios[w], toml, settings=mujoco_h6.Settings(friction=a.friction))
                        cells.append(cell(r.fell, r.fell_at, r.zmp_error_avg, r.zmp_error_p95))
                    else:
                        r = gaitmix.simulate(scenario=scenarios[w], robot=gaitmix.Robot(toml))
                        cells.append(cell(r.fell, r.fell_at, r.zmp_error_avg, r.zmp_error_p95))
            print(f"| {name} | " + " | ".join(cells) + " |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
