"""stigmergy.sweep: an experiment of one's own (`stigmergy sweep`), its tables as pandas DataFrames.

The engine runs the experiment exactly as the command line does (the same reader, design, seeds, worker
threads, journal and statistics, with the GIL released); this module reads the tables it writes.
"""

import os
import pathlib
import tempfile
from typing import Any, Dict, Mapping, Optional, Union

import pandas as pd

from ._stigmergy import InputError, _sweep

# The tables each kind of report writes, in the order the command line lists them (README, "stigmergy sweep").
_TABLES = {
    "sweep": ("design", "runs", "points", "effects", "response", "claims", "main_effects", "interaction"),
    "reproduce": ("runs", "curves", "summary", "comparisons", "sample_runs"),
}


class SweepResult:
    """What stigmergy.sweep() returns: the sweep's tables as DataFrames, and how the sweep went.

    ``runs`` (one row per run: point, replicate, seed, the factors' values, then the run's outcome),
    ``points`` (per design point: the survival statistics of the minutes to one cluster) and ``effects``
    (Morris designs: mu, mu*, sigma and mu*'s interval per factor and metric) are runs.csv, points.csv and
    effects.csv; ``design``, ``response`` and ``claims`` are design.csv, response.csv and claims.csv. A table
    the experiment does not write is None (``effects`` outside a Morris design). ``tables`` holds every
    table by name, with a grid's main_effects.csv (each factor ranked by the range of its pooled restricted
    mean) and interaction.csv (the two ranked first, together). An experiment with ``report = "reproduce"`` (data/experiments/paper.toml) writes
    reproduce's tables instead: runs, curves, summary, comparisons and sample_runs.
    """

    def __init__(self, outcome: Mapping[str, Any], tables: Dict[str, pd.DataFrame], out_dir: Optional[str]):
        self.name: str = outcome["name"]
        """The experiment's name (its file's stem unless it sets ``name``; "sweep" for a dict without one)."""
        self.report: str = outcome["report"]
        """"sweep", or "reproduce" for an experiment that writes reproduce's tables."""
        self.total_runs: int = outcome["total_runs"]
        """Design points x replicates."""
        self.resumed_runs: int = outcome["resumed_runs"]
        """Runs found in the journal (resume=True), not run again."""
        self.computed_runs: int = outcome["computed_runs"]
        """Runs computed in this call."""
        self.wall_s: float = outcome["wall_s"]
        """Wall-clock seconds of the runs in this call."""
        self.jobs: int = outcome["jobs"]
        """Worker threads used (the results do not depend on it)."""
        self.out_dir: Optional[str] = out_dir
        """Where the files are (out=), or None when they went to a temporary directory, now removed."""
        self.tables: Dict[str, pd.DataFrame] = tables
        """Every table written, by name (runs, points, ...)."""

    def _table(self, name: str) -> Optional[pd.DataFrame]:
        return self.tables.get(name)

    @property
    def runs(self) -> Optional[pd.DataFrame]:
        """runs.csv: one row per run (``minutes_to_single_cluster`` is <NA> when the run reached the cap)."""
        return self._table("runs")

    @property
    def points(self) -> Optional[pd.DataFrame]:
        """points.csv: per design point, the runs, completed share, Kaplan-Meier median and restricted mean."""
        return self._table("points")

    @property
    def effects(self) -> Optional[pd.DataFrame]:
        """effects.csv (Morris designs, else None): mu, mu*, sigma and mu*'s interval per factor and metric."""
        return self._table("effects")

    @property
    def design(self) -> Optional[pd.DataFrame]:
        """design.csv: one row per design point, the factors' values."""
        return self._table("design")

    @property
    def response(self) -> Optional[pd.DataFrame]:
        """response.csv (grid and one-at-a-time designs): the response to each factor, as the figures draw it."""
        return self._table("response")

    @property
    def claims(self) -> Optional[pd.DataFrame]:
        """claims.csv (``claims = true``, else None): the paper's claims at every combination of the other factors."""
        return self._table("claims")

    def __repr__(self) -> str:
        return (f"SweepResult(name={self.name!r}, runs={self.total_runs}, tables={sorted(self.tables)}, "
                f"out_dir={self.out_dir!r})")


def _read_tables(directory: pathlib.Path, report: str) -> Dict[str, pd.DataFrame]:
    tables = {}
    for name in _TABLES[report]:
        path = directory / f"{name}.csv"
        if path.exists():
            tables[name] = pd.read_csv(path)
    runs = tables.get("runs")
    if runs is not None and "minutes_to_single_cluster" in runs:
        # Empty for a censored run: a nullable integer, as run_many gives it.
        runs["minutes_to_single_cluster"] = runs["minutes_to_single_cluster"].astype("Int64")
    return tables


def sweep(experiment: Union[str, "os.PathLike[str]", Mapping[str, Any]], jobs: int = 1,
          out: Union[None, str, "os.PathLike[str]"] = None, resume: bool = False,
          replicates: Optional[int] = None, max_minutes: Optional[int] = None,
          check_invariants: Optional[bool] = None) -> SweepResult:
    """Runs an experiment as `stigmergy sweep` does and returns its tables as DataFrames (a SweepResult).

    ``experiment`` is an experiment file's path (data/experiments/*.toml), or a dict with the keys such a
    file has, for example::

        stigmergy.sweep({"replicates": 5, "max_minutes": 60,
                         "factor": [{"key": "controller", "values": ["rules", "immune"]},
                                    {"key": "robots.speed_mps", "range": {"from": 0.04, "to": 0.08, "levels": 3}}]},
                        jobs=2).points

    A dict's relative paths (``scenario``, ``network``) are the working directory's. ``jobs`` worker threads
    run it with the GIL released; the results are the same bits for any ``jobs``. ``out`` keeps the files
    (runs.csv, points.csv, ..., and the journal: ``resume=True`` continues an interrupted sweep there, and
    `stigmergy plot OUT` draws the figures); without it they go to a temporary directory that is removed.
    ``replicates`` and ``max_minutes`` override the experiment's, as --replicates and --max-minutes do. Bad
    input raises InputError with the command line's message; Ctrl-C stops the workers (the runs finished
    so far stay in ``out``'s journal) and raises KeyboardInterrupt.
    """
    if out is not None:
        target = pathlib.Path(os.fspath(out))
        outcome = _sweep(experiment, jobs, str(target), resume, replicates, max_minutes, check_invariants)
        return SweepResult(outcome, _read_tables(target, outcome["report"]), str(target))
    if resume:
        raise InputError("sweep: resume = True: needs out=, the directory of the interrupted sweep")
    with tempfile.TemporaryDirectory(prefix="stigmergy-sweep-") as scratch:
        target = pathlib.Path(scratch) / "out"
        outcome = _sweep(experiment, jobs, str(target), False, replicates, max_minutes, check_invariants)
        return SweepResult(outcome, _read_tables(target, outcome["report"]), None)
