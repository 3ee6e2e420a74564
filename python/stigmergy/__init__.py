"""stigmergy: robots that gather pucks by stigmergy (Tsankova et al. 2005), from Python.

A thin layer over the C++ engine that the ``stigmergy`` command line uses::

    import stigmergy
    scenario = stigmergy.Scenario.paper().override({"robots.speed_mps": 0.08})
    sim = stigmergy.Simulation(scenario, controller="immune", robots=2, seed=1)
    outcome = sim.run(max_minutes=60)      # the GIL is released while it runs
    outcome.minutes                        # pandas.DataFrame, minutes.csv's columns
    sim.robots.pose                        # read-only numpy view (N x 3) over the engine's memory

Controllers can be written in Python (see examples/random_walk.py); many runs go to C++ threads with
run_many(); experiments of one's own (`stigmergy sweep`) give DataFrames with sweep(), and calibrations
(`stigmergy calibrate`) with calibrate(). Everything here is documented in README.md, section "Python".
"""

import importlib.util as _importlib_util
import os as _os
import sys as _sys

from . import _build

__version__ = "0.1.0"


def _find_numpy_and_pandas():
    """Makes Debian's numpy and pandas importable when this interpreter does not see them.

    The extension is built for one CPython (_build.PYTHON, Debian's /usr/bin/python3 by default), whose numpy
    and pandas come from apt (python3-numpy, python3-pandas). Another CPython of the same version (the same
    cache tag, e.g. a pyenv 3.11) can load the extension but does not look in Debian's dist-packages: when it
    cannot find numpy or pandas itself, that directory is appended to sys.path (last, so that the
    interpreter's own packages still come first).
    """
    if all(_importlib_util.find_spec(name) is not None for name in ("numpy", "pandas")):
        return
    if (_build.PACKAGES and _sys.implementation.cache_tag == _build.CACHE_TAG
            and _os.path.isdir(_build.PACKAGES) and _build.PACKAGES not in _sys.path):
        _sys.path.append(_build.PACKAGES)
    missing = [name for name in ("numpy", "pandas") if _importlib_util.find_spec(name) is None]
    if missing:
        raise ImportError(
            f"stigmergy needs {' and '.join(missing)}: `make deps` installs Debian's python3-numpy and "
            f"python3-pandas for {_build.PYTHON}")


_find_numpy_and_pandas()

try:
    from ._stigmergy import (  # noqa: E402
        Clusters, Command, ControllerError, ControllerState, InputError, InvariantViolation, Motion, Outcome,
        Pose, Pucks, Readings, ReadingsBatch, Rng, Robots, Scenario, Simulation, controller_names, run_many,
        stop, track_from, turn_on_spot)
except ImportError as error:
    if _sys.implementation.cache_tag != _build.CACHE_TAG:
        raise ImportError(
            f"stigmergy's extension was built for {_build.CACHE_TAG} ({_build.PYTHON}); this is "
            f"{_sys.implementation.cache_tag} ({_sys.executable}). Run it with {_build.PYTHON}, or rebuild "
            f"with cmake -DPython_EXECUTABLE=<this interpreter>") from error
    raise

from ._sweep import SweepResult, sweep  # noqa: E402
from ._calibrate import CalibrationResult, calibrate  # noqa: E402

__all__ = [
    "Clusters", "Command", "ControllerError", "ControllerState", "InputError", "InvariantViolation", "Motion",
    "Outcome", "Pose", "Pucks", "Readings", "ReadingsBatch", "Rng", "Robots", "Scenario", "Simulation",
    "controller_names", "run_many", "stop", "track_from", "turn_on_spot", "SweepResult", "sweep",
    "CalibrationResult", "calibrate",
]
