"""stigmergy.calibrate: ABC-SMC over a calibration's parameters (`stigmergy calibrate`), its tables as DataFrames.

The engine runs the calibration exactly as the command line does (the same reader, sampler, seeds, worker
threads, journal and statistics, with the GIL released); this module reads the tables it writes.
"""

import os
import pathlib
import tempfile
from typing import Any, Dict, Mapping, Optional, Union

import pandas as pd

from ._stigmergy import InputError, _calibrate

# The tables a calibration writes, in the order the command line lists them (README, "Calibration").
_TABLES = ("particles", "generations", "posterior", "posterior_summary", "targets")


class CalibrationResult:
    """What stigmergy.calibrate() returns: the calibration's tables as DataFrames, and how it went.

    ``particles`` (every particle of every complete generation: generation, particle, weight, distance, each
    parameter under its key, each target's simulated value under its name), ``generations`` (per generation:
    epsilon, proposed, accepted, acceptance_rate, ess, complete, runs, runs_saved, cpu_s), ``posterior`` (the
    last complete generation, as particles), ``posterior_summary`` (per parameter: its prior, weighted median,
    5% and 95% points, and the value ``calibrated`` sets) and ``targets`` (per target: observed, scale and the
    posterior's simulated values) are the CSV files of the same names; ``calibrated`` is calibrated.toml's text,
    the scenario at the posterior medians (stigmergy.Scenario.parse reads it).
    """

    def __init__(self, outcome: Mapping[str, Any], tables: Dict[str, pd.DataFrame], calibrated: str,
                 out_dir: Optional[str]):
        self.name: str = outcome["name"]
        """The calibration's name (its file's stem unless it sets ``name``; "calibrate" for a dict without one)."""
        self.generations_done: int = outcome["generations"]
        """Complete generations."""
        self.posterior_generation: int = outcome["posterior"]
        """The generation the posterior is: the last complete one."""
        self.stop_reason: str = outcome["stop_reason"]
        """"generations" (as many as asked) or "min_acceptance" (a generation accepted too few)."""
        self.runs: int = outcome["runs"]
        """Runs of the calibration, those found in the journal (resume=True) included."""
        self.resumed_runs: int = outcome["resumed_runs"]
        """Runs found in the journal, not run again."""
        self.computed_runs: int = outcome["computed_runs"]
        """Runs simulated in this call."""
        self.runs_saved: int = outcome["runs_saved"]
        """Runs that early rejection did not need to simulate."""
        self.wall_s: float = outcome["wall_s"]
        """Wall-clock seconds of this call."""
        self.jobs: int = outcome["jobs"]
        """Worker threads used (the results do not depend on it)."""
        self.out_dir: Optional[str] = out_dir
        """Where the files are (out=), or None when they went to a temporary directory, now removed."""
        self.tables: Dict[str, pd.DataFrame] = tables
        """Every table written, by name."""
        self.calibrated: str = calibrated
        """calibrated.toml: the calibration's scenario at the parameters' weighted posterior medians."""

    @property
    def particles(self) -> pd.DataFrame:
        """particles.csv: every particle of every complete generation."""
        return self.tables["particles"]

    @property
    def generations(self) -> pd.DataFrame:
        """generations.csv: one row per generation (cpu_s is measured: the one column that varies)."""
        return self.tables["generations"]

    @property
    def posterior(self) -> pd.DataFrame:
        """posterior.csv: the last complete generation's particles, with their weights."""
        return self.tables["posterior"]

    @property
    def posterior_summary(self) -> pd.DataFrame:
        """posterior_summary.csv: per parameter, its prior and the posterior's median and 90% interval."""
        return self.tables["posterior_summary"]

    @property
    def targets(self) -> pd.DataFrame:
        """targets.csv: per target, observed and scale, and the posterior's simulated values."""
        return self.tables["targets"]

    def __repr__(self) -> str:
        return (f"CalibrationResult(name={self.name!r}, generations={self.generations_done}, runs={self.runs}, "
                f"out_dir={self.out_dir!r})")


def _read(directory: pathlib.Path, outcome: Mapping[str, Any], out_dir: Optional[str]) -> CalibrationResult:
    tables = {name: pd.read_csv(directory / f"{name}.csv") for name in _TABLES}
    calibrated = (directory / "calibrated.toml").read_text()
    return CalibrationResult(outcome, tables, calibrated, out_dir)


def calibrate(calibration: Union[str, "os.PathLike[str]", Mapping[str, Any]], jobs: int = 1,
              out: Union[None, str, "os.PathLike[str]"] = None, resume: bool = False,
              population: Optional[int] = None, generations: Optional[int] = None,
              check_invariants: Optional[bool] = None) -> CalibrationResult:
    """Runs a calibration as `stigmergy calibrate` does and returns its tables as DataFrames.

    ``calibration`` is a calibration file's path (data/calibrations/*.toml), or a dict with the keys such a
    file has, for example::

        stigmergy.calibrate({"replicates": 2, "max_minutes": 20, "abc": {"population": 8, "generations": 2},
                             "parameter": [{"key": "robots.speed_mps", "range": {"from": 0.04, "to": 0.1}}],
                             "target": [{"name": "clusters-10", "statistic": "clusters_at", "minute": 10,
                                         "setting": {"controller": "rules", "robots": 2},
                                         "observed": 12, "scale": 3}]},
                            jobs=2).posterior_summary

    A dict's relative paths (``scenario``) are the working directory's. ``jobs`` worker threads run it with the
    GIL released; the results are the same bits for any ``jobs`` (but generations' cpu_s). ``out`` keeps the
    files (and the journal: ``resume=True`` continues an interrupted calibration there, and `stigmergy plot OUT`
    draws the figures); without it they go to a temporary directory that is removed. ``population`` and
    ``generations`` override the file's, as --population and --generations do. Bad input raises InputError with
    the command line's message; Ctrl-C stops the workers (the runs finished so far stay in ``out``'s journal)
    and raises KeyboardInterrupt.
    """
    if out is not None:
        target = pathlib.Path(os.fspath(out))
        outcome = _calibrate(calibration, jobs, str(target), resume, population, generations, check_invariants)
        return _read(target, outcome, str(target))
    if resume:
        raise InputError("calibrate: resume = True: needs out=, the directory of the interrupted calibration")
    with tempfile.TemporaryDirectory(prefix="stigmergy-calibrate-") as scratch:
        target = pathlib.Path(scratch) / "out"
        outcome = _calibrate(calibration, jobs, str(target), False, population, generations, check_invariants)
        return _read(target, outcome, None)
