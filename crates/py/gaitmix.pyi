"""gaitmix: online humanoid walking control by footprint specification (Nishiwaki et al.).

Type stubs of the compiled module (crates/py/src/lib.rs). Units: m, rad and s in poses and
times; mm and degrees in footprints, as in robot.toml and the scenario files.
"""

from os import PathLike
from typing import Optional, Union, final

from typing_extensions import Self

import numpy as np
import numpy.typing as npt

__all__ = [
    "Robot",
    "Walker",
    "Step",
    "Tick",
    "SimReport",
    "simulate",
    "export_resolved_urdf",
    "Controller",
    "ControlStatus",
    "MujocoLoop",
    "StepError",
    "LibraryError",
    "RobotError",
    "IkError",
    "SimError",
    "Scenario",
    "ScenarioError",
    "TICK_COLUMNS",
    "MAX_TICKS",
    "__version__",
]

__version__: str

#: Columns of `Walker.ticks`, in order.
TICK_COLUMNS: list[str]
#: Most ticks `Walker.ticks` takes at once (one hour at 1 ms).
MAX_TICKS: int

_Pose4 = tuple[float, float, float, float]
"""(x, y, z, yaw): m and rad, world frame."""

class StepError(ValueError):
    """The walking pattern generator refused a footprint; the walker is unchanged."""

class LibraryError(ValueError):
    """A pattern library is unreadable, corrupted, or built for another robot."""

class RobotError(ValueError):
    """A robot (URDF + robot.toml) does not load."""

class IkError(ValueError):
    """A leg cannot reach the pose asked for."""

class SimError(RuntimeError):
    """A simulation could not be built or its log not written."""

class ScenarioError(ValueError):
    """A scenario file is unreadable or invalid."""

@final
class Scenario:
    """A validated scenario file: footprints or a joystick timeline (the format of `gaitmix run`)."""

    @staticmethod
    def read(path: Union[str, PathLike[str]]) -> Scenario:
        """Reads and validates the file at `path`; raises ScenarioError."""
    @staticmethod
    def parse(text: str) -> Scenario:
        """Parses and validates TOML text; raises ScenarioError."""
    @property
    def first(self) -> str:
        """The foot that swings first, "left" or "right"."""
    @property
    def clamp(self) -> bool:
        """True when out-of-range footprints are clamped instead of refused."""
    @property
    def footprints(self) -> Optional[list[tuple[float, float, float]]]:
        """(forward mm, sideward mm, turn deg) per step, or None for a timeline."""
    @property
    def timeline(self) -> Optional[list[tuple[float, float, float, float]]]:
        """(t s, forward, sideward, turn) per entry, or None for footprints."""
    @property
    def step_ms(self) -> Optional[list[Optional[float]]]:
        """The normal step time of each footprint (``[[step]] step_ms``), ms, None where a
        step takes the nominal one; None for a timeline."""
    @property
    def pushes(
        self,
    ) -> list[tuple[float, float, tuple[float, float, float], Optional[tuple[float, float, float]]]]:
        """(t s, duration s, (fx, fy, fz) N, point in the torso link's frame mm or None for its
        centre of mass) per ``[[push]]`` entry; ``simulate(scenario=...)`` applies them."""
    @property
    def expected_duration(self) -> float:
        """A rough duration, s."""

@final
class Robot:
    """A robot: its URDF model and robot.toml configuration."""

    def __new__(cls, path: Optional[Union[str, PathLike[str]]] = None) -> Self:
        """The robot of the robot.toml at `path`, or the built-in H6 when None."""
    @property
    def name(self) -> str: ...
    @property
    def mass(self) -> float:
        """Total mass, kg."""
    @property
    def joint_names(self) -> list[str]:
        """The URDF's movable joints, in joint-vector order."""
    @property
    def torso_height(self) -> float:
        """Nominal torso height of the walking posture, m."""
    @property
    def limits(self) -> tuple[float, float, float, list[float]]:
        """Forward, backward and sideward step limits (mm) and the supported turns (degrees)."""
    @property
    def turn_limits(self) -> tuple[float, float]:
        """A turning step's reach (mm): forward and backward, sideward; the straight limits when
        robot.toml does not cut them (`limits.turn_forward_mm`, `turn_sideward_mm`)."""
    def push_bound(self, phase_s: float, direction_deg: float, push_s: float = 0.1) -> tuple[float, float, float]:
        """The pendulum's bound on stepping to catch a push of `push_s` s starting `phase_s` s into a
        normal step towards `direction_deg` (0 forwards, 90 left): (first touchdown after the push s,
        a step's reach that way m, the most N stepping adds to the push the balancer alone holds)."""
    def legs_ik(self, torso: _Pose4, left: _Pose4, right: _Pose4) -> npt.NDArray[np.float64]:
        """The joint vector (rad, `joint_names` order) putting the soles at `left` and `right`
        under `torso`; the other joints at the nominal posture. Raises IkError."""

def export_resolved_urdf(urdf: Union[str, PathLike[str]], out_dir: Union[str, PathLike[str]]) -> str:
    """Writes into `out_dir` a copy of the URDF whose every `<mesh filename>` is the absolute
    path of a binary STL in `out_dir/meshes/` (COLLADA, OBJ, ASCII STL converted; binary STL
    copied; `scale` attributes kept, the STL in the source's units), for
    `mujoco.MjSpec.from_file`; returns the written URDF's path. Raises RobotError (a URDF or mesh
    that cannot be read) or OSError (a file that cannot be read or written)."""

@final
class Step:
    """One mixed step, as the generator planned it."""

    kind: str
    """"Start", "Normal", "Stop", "StartTurn", "RegularTurn" or "EndTurn"."""
    foot: str
    """The swing foot, "left" or "right"."""
    footprint: tuple[float, float, float]
    """Forward mm, sideward mm (outward from the neutral stance), turn degrees."""
    landing: tuple[float, float, float]
    """Where the swing sole lands: world x m, y m, yaw rad."""
    samples: int
    """1 ms samples, both boundaries included."""
    duration: float
    """Seconds."""

@final
class Tick:
    """One 1 ms output of the sequence manager."""

    t: float
    torso: _Pose4
    left: _Pose4
    right: _Pose4
    zmp: tuple[float, float]
    """Reference ZMP (x, y), m."""
    kind: Optional[str]
    """Kind of the step playing; None at rest."""
    index: int
    step_started: bool
    request_next: bool
    """True when the walker wants the next footprint (100 ms before a step ends, or at rest)."""
    stopping: bool
    """True while an automatic stopping step plays."""

@final
class Walker:
    """The walking pattern generator and the sequence manager of one robot."""

    def __new__(
        cls,
        robot: Optional[Robot] = None,
        library: Optional[Union[str, PathLike[str]]] = None,
        first: str = "left",
        scenario: Optional[Scenario] = None,
    ) -> Self:
        """A walker at rest: `robot` (built-in H6 when None), `library` a pattern-library folder
        or file (built-in H6 library when None), `first` the foot that swings first; with a
        `scenario`, every tick runs the main planner on it (its first foot is taken)."""
    def command(
        self,
        forward_mm: float,
        sideward_mm: float = 0.0,
        turn_deg: float = 0.0,
        clamp: bool = False,
        step_ms: Optional[float] = None,
    ) -> Step:
        """Queues the step to this footprint of the swing sole relative to the stance sole,
        at normal step time `step_ms` (None: the nominal one; mixed from the library's pace
        families). Raises StepError (walker unchanged); with `clamp`, brings it inside the
        limits first."""
    def plan(self, forward: float, sideward: float = 0.0, turn: float = 0.0) -> Optional[tuple[float, float, float]]:
        """The step planner: the footprint for a joystick input (components in [-1, 1]; NaN or
        anything beyond raises ValueError)."""
    def tick(self) -> Tick:
        """The next 1 ms output."""
    def ticks(self, n: int) -> npt.NDArray[np.float64]:
        """The next `n` outputs as an (n, len(TICK_COLUMNS)) array, flags as 0.0 or 1.0; `n` at
        most MAX_TICKS (ValueError beyond)."""
    @property
    def queued(self) -> int:
        """Steps queued after the one playing."""
    @property
    def current(self) -> Optional[Step]:
        """The step playing; None at rest."""
    @property
    def stopping(self) -> list[Step]:
        """The stopping steps that play if no footprint comes (empty at rest)."""
    @property
    def mode(self) -> str:
        """"rest", "walking" or "turning", after the last queued step."""
    @property
    def dt(self) -> float:
        """Sample period, s."""
    @property
    def finished(self) -> bool:
        """With a scenario: True once it has been played and the walker rests."""
    @property
    def rejected(self) -> list[tuple[int, tuple[float, float, float], str]]:
        """With a scenario: the refused footprints, (index or tick, (fwd mm, side mm, turn deg), reason)."""

_Array = npt.NDArray[np.float64]
_ArrayLike = Union[npt.NDArray[np.float64], list[float], tuple[float, ...]]

@final
class ControlStatus:
    """What one `Controller.step` reports besides the joint targets."""

    zmp_measured: Optional[tuple[float, float]]
    """The measured ZMP (x, y) on the planned soles, unfiltered; None with no foot loaded."""
    zmp_filtered: Optional[tuple[float, float]]
    """The same after the balancer's low-pass filter."""
    offset: tuple[float, float]
    """The torso offset the balancer applied (x, y), m."""
    tilt: tuple[tuple[float, float], tuple[float, float]]
    """The foot compliance's ankle tilts ((roll, pitch) left, (roll, pitch) right), rad."""
    lift: tuple[float, float]
    """The heights the foot compliance added to the planned soles (left, right), m."""
    ik_error: Optional[str]
    """None when both legs were solved; otherwise why a leg was not."""

@final
class Controller:
    """The robot side of Figure 8: the measured ZMP from the feet's force sensors, the online
    balancer, both legs' IK; one call per control period, with the GIL released."""

    def __new__(
        cls,
        robot: Optional[Robot] = None,
        q0: Optional[_Array] = None,
        dt: float = 0.001,
        balancer: bool = True,
    ) -> Self:
        """A controller for `robot` (built-in H6 when None) whose servo holds `q0` (nominal
        posture when None), every `dt` s, with robot.toml's balancer (`balancer=False`: off)."""
    def step(
        self,
        reference: Union[Tick, _ArrayLike],
        left_wrench: Optional[_Array] = None,
        right_wrench: Optional[_Array] = None,
        *,
        left_cells: Optional[_Array] = None,
        right_cells: Optional[_Array] = None,
        torso_quat: Optional[tuple[float, float, float, float]] = None,
        torso_rate: Optional[tuple[float, float, float]] = None,
        q: Optional[_Array] = None,
    ) -> tuple[_Array, _Array, ControlStatus]:
        """One period: the sequence manager's `reference` (a Tick, or torso, left, right as x, y,
        z, yaw and the ZMP x, y) and each foot's wrench (fx, fy, fz, mx, my, mz at the sole frame,
        in the sole frame) or load cells; returns (joint targets rad, their rates rad/s, status)."""
    @property
    def dt(self) -> float:
        """The control period, s."""
    @property
    def offset(self) -> tuple[float, float]:
        """The balancer's torso offset (x, y), m."""
    @property
    def targets(self) -> _Array:
        """The joint targets last computed (rad, joint order)."""

@final
class MujocoLoop:
    """The MuJoCo closed loop of examples/mujoco_h6.py stepped from Rust: the walker, the
    controller and MuJoCo's own mj_step / mj_getState / mj_setState on its arrays in place.
    Built by `MujocoRobot.rust_loop()`; `mujoco_h6.walk` runs it."""

    def __new__(
        cls,
        libmujoco: str,
        model: object,
        data: object,
        arrays: dict[str, _Array],
        servos: dict[str, object],
        sites: dict[str, object],
        torque_limit: bool,
        clamp_passes: int,
        state_sig: int,
        state_size: int,
    ) -> Self:
        """The loop over an MjModel and MjData: the path of the libmujoco the `mujoco` package
        loaded, their NumPy views, the servos' addresses and constants, the sensors' and sites'
        addresses; each checked against the arrays before any step."""
    def run(
        self,
        walker: Walker,
        controller: Controller,
        first: Tick,
        max_ticks: int,
        delay: int,
        threshold: float,
        fall_height: float,
        fall_tilt_deg: float,
        pushes: list[tuple[float, float, tuple[float, float, float], Optional[tuple[float, float, float]]]],
        progress: Optional[object] = None,
        log: bool = False,
        push_stepping: bool = False,
    ) -> dict[str, object]:
        """Plays the walk from the walker's `first` tick for at most `max_ticks` ticks; returns
        the figures of `WalkReport` (and the per-tick `rows` with `log`); with `push_stepping`
        the next footprints move to catch a push, each move in `captured`."""

@final
class SimReport:
    """The outcome of a closed-loop run on the simulated robot."""

    steps: int
    kinds: list[str]
    """Kinds of the steps played; a trailing "*" marks an automatic stopping step."""
    fell: bool
    fell_at: Optional[float]
    zmp_inside: float
    """Share of the ticks with contact whose centre of pressure lies 10 mm or more inside the support polygon."""
    zmp_error_avg: float
    """Mean |centre of pressure - reference ZMP|, m, unfiltered, each foot's on its planned sole."""
    zmp_error_p95: float
    """95th percentile of the same, m."""
    sensed_error_rms: float
    """RMS of |load-cell centre of pressure - exact one|, m: the sensor noise the balancer sees."""
    max_footprint_error: float
    """Largest landed-vs-commanded footprint error relative to the stance sole, m."""
    max_footprint_yaw_error: float
    max_world_drift: float
    min_torso_height: float
    max_tilt: float
    sim_s: float
    wall_s: float
    real_time_factor: float
    footprints: list[tuple[str, tuple[float, float, float], tuple[float, float, float]]]
    """Per step: foot, commanded and achieved world landing (x m, y m, yaw rad)."""
    rejected: list[tuple[int, tuple[float, float, float], str]]
    """Refused footprints: index or tick, (forward mm, sideward mm, turn deg), reason."""
    log_messages: int
    captured: list[tuple[float, tuple[float, float, float], tuple[float, float, float]]]
    """Steps moved to catch a push: time asked s, footprint as asked and as stepped (mm, mm, deg)."""
    max_capture_deviation: float
    """Largest capture point deviation estimated from the torso's lean and rate, m."""
    saturated_ticks: list[tuple[str, int, int]]
    """Per joint (``Robot.joint_names`` order): (name, physics steps whose servo torque was at
    the joint's torque limit, steps at its velocity limit). Joints held welded count nothing."""
    max_torque_ratio: float
    """Largest |servo torque| / torque limit over all joints and steps."""

def simulate(
    footprints: Optional[list[tuple[float, float, float]]] = None,
    inputs: Optional[list[tuple[float, float, float, float]]] = None,
    *,
    scenario: Optional[Scenario] = None,
    robot: Optional[Robot] = None,
    library: Optional[Union[str, PathLike[str]]] = None,
    first: str = "left",
    balancer: bool = True,
    log: Optional[Union[str, PathLike[str]]] = None,
    servo_all: bool = False,
    noise_n: float = 0.0,
    seed: int = 7,
    pushes: Optional[list[tuple[float, float, float, float, float]]] = None,
    max_s: float = 300.0,
    push_stepping: bool = False,
    capture_gain: float = 1.0,
    capture_threshold: float = 0.02,
    capture_growth: float = 12.0,
    capture_mid_step: bool = True,
    capture_quick: bool = True,
    capture_lateral: float = 0.0,
    capture_lateral_mid_step: float = 1.0,
    friction: float = 1.0,
    sensor_delay_ms: int = 0,
    mass_error: float = 0.0,
    com_error_mm: float = 0.0,
) -> SimReport:
    """Runs footprints [(forward mm, sideward mm, turn deg), ...], a joystick timeline
    [(t s, forward, sideward, turn), ...] or a Scenario (its first foot) on the simulated robot in the closed loop (rapier3d, PD
    servo, sole sensors, online balancer); `log` writes an MCAP file for Foxglove; `pushes` are
    (t s, duration s, fx, fy, fz N) on the torso. `push_stepping` lets the step planner move
    the next footprint by `capture_gain` times the capture point deviation (estimated from the
    torso's tilt and rate) when it exceeds `capture_threshold` m, carried forward to touchdown
    as the pendulum diverges by at most `capture_growth`, within the step limits (with
    `capture_quick` at the pace families' shortest step time); with `capture_mid_step` the step
    being played moves too (a quicker step when `capture_quick`); `capture_lateral` scales the
    move across the stance sole for the next footprints, `capture_lateral_mid_step` for the step
    being played (outward only). What differs on hardware: `friction` of the soles,
    `sensor_delay_ms` (the controller reads sensors that many ms old), `mass_error` (each link's
    mass and inertia scaled by a factor in [1 - e, 1 + e]) and `com_error_mm` (each link's centre
    of mass shifted by at most that), both drawn from `seed`.
    Releases the GIL while it runs."""
