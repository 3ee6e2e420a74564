from ._stigmergy import (Clusters, Command, ControllerError, ControllerState, InputError, InvariantViolation, Motion,
                         Outcome, Pose, Pucks, Readings, ReadingsBatch, Rng, Robots, Scenario, Simulation,
                         controller_names, run_many, stop, track_from, turn_on_spot)
from ._sweep import SweepResult as SweepResult, sweep as sweep
from ._calibrate import CalibrationResult as CalibrationResult, calibrate as calibrate
from ._stigmergy import BatchController as BatchController, RobotController as RobotController

__version__: str
__all__: list[str]
