"""Type stubs of stigmergy's extension module (python/src/*.cpp); the docstrings are the module's own."""

import enum
from typing import Any, Callable, Iterable, Iterator, Mapping, Optional, Protocol, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt
import pandas as pd

Value = Union[bool, int, float, str]


class InputError(ValueError):
    """Bad input: one line per problem, 'where: key = value: allowed', as the command line prints them."""
    problems: list[Tuple[str, str, str, str]]


class ControllerError(RuntimeError):
    """A Python controller raised or answered with something that is not a command; names robot and time."""
    robot: int
    time_s: float


class InvariantViolation(RuntimeError):
    """A broken world invariant (a bug in the simulator, never bad input)."""


class Scenario:
    """Every parameter of an experiment: immutable, validated; read by dotted key, changed by override()."""

    @staticmethod
    def paper() -> Scenario:
        """The paper's scenario (Tsankova et al. 2005) with every default."""
    @staticmethod
    def load(path: str) -> Scenario:
        """Reads a TOML scenario file over the defaults; bad keys or values raise InputError."""
    @staticmethod
    def parse(text: str, path: str = "<string>") -> Scenario:
        """The same from TOML text; `path` names it in messages and anchors a relative network file."""
    def override(self, values: Mapping[str, Value]) -> Scenario:
        """A new scenario with each dotted key set, as `stigmergy run --set KEY=VALUE` sets it."""
    def __getitem__(self, key: str) -> Any:
        """A parameter by its dotted key (e.g. "robots.speed_mps"); KeyError for an unknown key."""
    def to_dict(self) -> dict[str, Any]:
        """Every parameter as nested dicts, as run.json's "scenario" holds them (and the network)."""
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str:
        """The file it came from."""
    @property
    def controller(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def robots(self) -> int:
        """The number of robots."""
    @property
    def pucks(self) -> int:
        """The number of pucks."""
    @property
    def max_minutes(self) -> int:
        """The cap on simulated minutes."""
    def __eq__(self, other: object) -> bool: ...


def controller_names() -> list[str]:
    """The names of the C++ controllers: immune, random, rules."""


class Pose:
    """A pose: x_m, y_m (metres, from the arena's lower left corner) and theta_rad."""
    def __init__(self, x_m: float, y_m: float, theta_rad: float) -> None: ...
    @property
    def x_m(self) -> float: ...
    @property
    def y_m(self) -> float: ...
    @property
    def theta_rad(self) -> float: ...
    def __iter__(self) -> Iterator[float]: ...


class Motion(enum.Enum):
    """What a command makes the robot do."""
    TRACK = 0
    TURN = 1
    REVERSE = 2
    STOP = 3


class Command:
    """The reference a robot follows until the next decision; made by track_from(), turn_on_spot(), stop()."""
    @property
    def motion(self) -> Motion: ...
    @property
    def x0_m(self) -> float: ...
    @property
    def y0_m(self) -> float: ...
    @property
    def t0_s(self) -> float: ...
    @property
    def heading_rad(self) -> float: ...
    @property
    def turn_rate_radps(self) -> float: ...
    @property
    def turn_left_rad(self) -> float: ...
    @property
    def drop_allowed(self) -> bool: ...
    def with_drop_allowed(self, allowed: bool) -> Command:
        """A copy with drop_allowed set."""


def track_from(pose: Pose, heading_rad: float, time_s: float) -> Command:
    """Follow a straight line from `pose` along `heading_rad`, its reference cart leaving at `time_s`."""
def turn_on_spot(rate_radps: float, angle_rad: float = 0.0) -> Command:
    """Turn on the spot at `rate_radps` by `angle_rad` (0, negative or inf: until the next command)."""
def stop() -> Command:
    """Stand still."""


class Rng:
    """The engine's generator (mt19937_64 with stigmergy's conversions); a robot's is lent to decide()."""
    def __init__(self, seed: int = 0) -> None: ...
    def uniform(self, lo: float = ..., hi: float = ...) -> float:
        """uniform(): a double in [0, 1); uniform(lo, hi): lo + (hi - lo) * uniform()."""
    def coin(self) -> bool:
        """True or False, from the top bit of a draw."""
    def below(self, n: int) -> int:
        """An integer in [0, n), by rejection."""


class Readings:
    """A robot's readings at a decision (paper section 2) and the command it is following."""
    @property
    def robot(self) -> int: ...
    @property
    def time_s(self) -> float: ...
    @property
    def pose(self) -> Pose: ...
    @property
    def obstacle(self) -> Tuple[bool, bool, bool, bool, bool]:
        """The IR bits O_1..O_5, S1 far left ... S5 far right."""
    @property
    def concentration(self) -> Tuple[float, float, float, float, float]:
        """D_i = N_i / n (eq. 1); zeros for a controller whose uses_concentration is False."""
    @property
    def holding(self) -> bool:
        """The microswitch: a puck in the gripper."""
    @property
    def backup_ended(self) -> bool:
        """The first decision after Rule 2's back-up."""
    @property
    def command(self) -> Command:
        """The command being followed now."""


class ReadingsBatch:
    """The readings of every robot that decides now, one row each, for decide_batch()."""
    time_s: float
    robot: npt.NDArray[np.int32]
    pose: npt.NDArray[np.float64]
    obstacle: npt.NDArray[np.bool_]
    concentration: npt.NDArray[np.float64]
    holding: npt.NDArray[np.bool_]
    backup_ended: npt.NDArray[np.bool_]
    commands: list[Command]
    def __len__(self) -> int: ...


class RobotController(Protocol):
    """A Python controller, one object per robot (made by a factory such as its class)."""
    def decide(self, readings: Readings, rng: Rng) -> Optional[Command]: ...


class BatchController(Protocol):
    """A batched Python controller: one object, called once per decision for every deciding robot."""
    def decide_batch(self, batch: ReadingsBatch, rngs: Sequence[Rng]) -> Sequence[Optional[Command]]: ...


class Robots:
    """The robots' state as read-only zero-copy numpy views, one row per robot."""
    def __len__(self) -> int: ...
    @property
    def pose(self) -> npt.NDArray[np.float64]:
        """N x 3: x_m, y_m, theta_rad."""
    @property
    def held_puck(self) -> npt.NDArray[np.int32]:
        """N: the puck held, -1 for none."""
    @property
    def obstacle(self) -> npt.NDArray[np.bool_]:
        """N x 5: the IR bits of each robot's last decision."""
    @property
    def concentration(self) -> npt.NDArray[np.float64]:
        """N x 5: D_i of each robot's last decision."""
    @property
    def microswitch(self) -> npt.NDArray[np.bool_]:
        """N: a puck in the gripper, at each robot's last decision."""
    @property
    def antibody_level(self) -> Tuple[npt.NDArray[np.float64], ...]:
        """One view per robot of the immune network's A_i (empty for other controllers)."""
    @property
    def antibody_concentration(self) -> Tuple[npt.NDArray[np.float64], ...]:
        """One view per robot of a_i = sigma(A_i)."""


class Pucks:
    """The pucks as read-only zero-copy numpy views."""
    def __len__(self) -> int: ...
    @property
    def position(self) -> npt.NDArray[np.float64]:
        """M x 2: x_m, y_m."""
    @property
    def x(self) -> npt.NDArray[np.float64]: ...
    @property
    def y(self) -> npt.NDArray[np.float64]: ...
    @property
    def holder(self) -> npt.NDArray[np.int32]:
        """M: the robot holding it, -1 on the floor."""


class ControllerState:
    """What a robot's controller is doing (behaviour, goal sector, the immune network's state)."""
    behaviour: str
    goal_sector: int
    antibody_level: npt.NDArray[np.float64]
    antibody_concentration: npt.NDArray[np.float64]
    winner: int
    obstacle_epitope: int
    goal_epitope: int


class Clusters:
    """The clusters now: count, largest, and each puck's cluster label."""
    count: int
    largest: int
    labels: npt.NDArray[np.int32]


class Outcome:
    """What sim.run() returns: run.json's outcome fields and minutes.csv as a DataFrame."""
    @property
    def minutes(self) -> pd.DataFrame:
        """Columns minute, clusters, largest_cluster: the records of this call."""
    @property
    def minutes_to_single_cluster(self) -> Optional[int]:
        """None for a run censored at the cap."""
    @property
    def minutes_recorded(self) -> int: ...
    @property
    def final_clusters(self) -> int: ...
    @property
    def final_largest_cluster(self) -> int: ...
    @property
    def pickups(self) -> int: ...
    @property
    def drops(self) -> int: ...
    @property
    def wall_contacts(self) -> int: ...
    @property
    def robot_contacts(self) -> int: ...
    @property
    def steps(self) -> int: ...
    @property
    def simulated_s(self) -> float: ...
    def to_dict(self) -> dict[str, Optional[int]]:
        """run.json's outcome fields, in its order."""


ControllerSpec = Union[None, str, BatchController, Callable[[Scenario], RobotController]]


class Simulation:
    """One seeded run of a scenario, stepped from Python; bit for bit `stigmergy run`."""
    def __init__(self, scenario: Optional[Scenario] = None, controller: ControllerSpec = None,
                 robots: Optional[int] = None, seed: Optional[int] = None, run: int = 0,
                 check_invariants: Optional[bool] = None) -> None: ...
    @property
    def scenario(self) -> Scenario: ...
    @property
    def controller(self) -> str:
        """The C++ controller's name, or "python"."""
    @property
    def time_s(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def minute(self) -> int: ...
    @property
    def counters(self) -> dict[str, int]: ...
    @property
    def robots(self) -> Robots: ...
    @property
    def pucks(self) -> Pucks: ...
    def controller_state(self, robot: int) -> ControllerState: ...
    def step(self, n: int = 1) -> None:
        """Advances n physics steps (GIL released)."""
    def run(self, max_minutes: Optional[int] = None) -> Outcome:
        """Steps on until one cluster or the cap, recording every whole minute (GIL released)."""
    def clusters(self) -> Clusters: ...
    def copy(self) -> Simulation:
        """An independent simulation that continues exactly as this one would."""
    def __copy__(self) -> Simulation: ...
    def __deepcopy__(self, memo: Any) -> Simulation: ...
    def snapshot_png(self, width_px: int = 800, sensors: bool = False) -> bytes:
        """The arena now as PNG bytes (the command line's Cairo drawing)."""
    def snapshot_array(self, width_px: int = 800, sensors: bool = False) -> npt.NDArray[np.uint8]:
        """The same picture as H x W x 4 RGBA."""


def run_many(scenario: Scenario, controller: Union[str, Iterable[str]],
             robots: Union[None, int, Iterable[int]] = None, seeds: Iterable[int] = (1,), threads: int = 1,
             max_minutes: Optional[int] = None, check_invariants: Optional[bool] = None,
             minutes: bool = False) -> Union[pd.DataFrame, Tuple[pd.DataFrame, pd.DataFrame]]:
    """Every (controller, robots, seed) on C++ threads, each as `stigmergy run` runs it, into a DataFrame."""
