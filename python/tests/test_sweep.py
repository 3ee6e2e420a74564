"""stigmergy.sweep: the command line's sweep, its tables as DataFrames; files and dicts; bad input."""

import _thread
import subprocess
import sys
import threading
import time

import pandas as pd
import pytest

import stigmergy
from stigmergy._sweep import _read_tables
from conftest import SOURCE, run_cli
from test_simulation import busy_other_thread

# Short runs (12 simulated minutes, 2 replicates), as the C++ sweep tests use them.
GRID = """name = "grid"
replicates = 5
max_minutes = 30
[[factor]]
key = "controller"
values = ["rules", "immune"]
[[factor]]
key = "robots.speed_mps"
range = { from = 0.04, to = 0.08, levels = 3 }
"""
# Under rules the network's constants are never read: their elementary effects must be exactly 0.
MORRIS = {
    "name": "screen", "design": "morris", "replicates": 2, "max_minutes": 12, "seed": 3,
    "morris": {"trajectories": 3, "levels": 4},
    "factor": [
        {"key": "controller", "values": ["rules"], "cross": True},
        {"key": "robots.speed_mps", "range": {"from": 0.04, "to": 0.08}},
        {"key": "network.alpha", "range": {"from": 1.0, "to": 3.0}},
    ],
}
MORRIS_TOML = """name = "screen"
design = "morris"
replicates = 2
max_minutes = 12
seed = 3
[morris]
trajectories = 3
levels = 4
[[factor]]
key = "controller"
values = ["rules"]
cross = true
[[factor]]
key = "robots.speed_mps"
range = { from = 0.04, to = 0.08 }
[[factor]]
key = "network.alpha"
range = { from = 1.0, to = 3.0 }
"""


def cli_sweep(tmp_path, text, *extra):
    experiment = tmp_path / "experiment.toml"
    experiment.write_text(text)
    out = tmp_path / "cli"
    status, _, err = run_cli("sweep", experiment, "--out", out, "--no-figures", "--jobs", 1, *extra)
    assert status == 0, err
    return experiment, out


def test_a_file_gives_the_command_lines_files_and_tables(tmp_path):
    # --replicates and --max-minutes as the command line's (the file says 5 and 30).
    experiment, cli = cli_sweep(tmp_path, GRID, "--replicates", 2, "--max-minutes", 12)
    result = stigmergy.sweep(experiment, jobs=2, out=tmp_path / "py", replicates=2, max_minutes=12)
    assert result.out_dir == str(tmp_path / "py") and result.name == "grid" and result.report == "sweep"
    assert (result.total_runs, result.computed_runs, result.resumed_runs, result.jobs) == (12, 12, 0, 2)
    assert sorted(result.tables) == ["design", "interaction", "main_effects", "points", "response", "runs"]
    for name in result.tables:  # the same bytes whatever the threads, and the same as the command line's
        assert (tmp_path / "py" / f"{name}.csv").read_bytes() == (cli / f"{name}.csv").read_bytes(), name
    runs = pd.read_csv(cli / "runs.csv")
    runs["minutes_to_single_cluster"] = runs["minutes_to_single_cluster"].astype("Int64")
    pd.testing.assert_frame_equal(result.runs, runs)
    pd.testing.assert_frame_equal(result.points, pd.read_csv(cli / "points.csv"))
    assert result.effects is None and result.claims is None
    assert list(result.runs.columns[:5]) == ["point", "replicate", "seed", "controller", "robots.speed_mps"]
    assert len(result.runs) == 12 and len(result.points) == 6
    assert result.points.runs.tolist() == [2] * 6
    assert set(result.runs["robots.speed_mps"]) == {0.04, 0.06, 0.08}


def test_a_dict_is_the_experiment_its_file_would_be(tmp_path):
    _, cli = cli_sweep(tmp_path, MORRIS_TOML)
    result = stigmergy.sweep(MORRIS, jobs=2)  # no out: a temporary directory, removed
    assert result.out_dir is None and result.name == "screen"
    for name in ("design", "runs", "points", "effects"):
        pd.testing.assert_frame_equal(result.tables[name], _read_tables(cli, "sweep")[name])
    effects = result.effects
    assert {"factor", "metric", "mu", "mu_star", "sigma"} <= set(effects.columns)
    alpha = effects[effects.factor == "network.alpha"]
    assert len(alpha) > 0 and (alpha.mu_star == 0).all() and (alpha.sigma == 0).all()
    speed = effects[effects.factor == "robots.speed_mps"]
    assert (speed.mu_star > 0).any()


def test_the_gil_is_released_while_it_sweeps():
    assert busy_other_thread(lambda: stigmergy.sweep(MORRIS, jobs=1)) > 10_000


def test_resume_continues_from_the_journal(tmp_path):
    first = stigmergy.sweep(MORRIS, out=tmp_path / "s")
    again = stigmergy.sweep(MORRIS, out=tmp_path / "s", resume=True)
    assert (again.resumed_runs, again.computed_runs) == (first.total_runs, 0)
    pd.testing.assert_frame_equal(again.runs, first.runs)


def test_bad_input_raises_the_command_lines_messages(tmp_path):
    with pytest.raises(stigmergy.InputError, match=r"^sweep: bogus = .*"):
        stigmergy.sweep({**MORRIS, "bogus": 1})
    bad_value = {**MORRIS, "factor": [{"key": "robots.speed_mps", "values": [0.05, -1.0]}], "design": "grid"}
    bad_value.pop("morris")
    with pytest.raises(stigmergy.InputError) as error:  # a dict has no lines to name
        stigmergy.sweep(bad_value)
    assert str(error.value) == "sweep: robots.speed_mps = -1: must be a finite number in (0, 100]"
    with pytest.raises(stigmergy.InputError, match=r"^sweep: replicates = 0: must be an integer in \[1, 100000\]"):
        stigmergy.sweep({**MORRIS, "replicates": 0})
    with pytest.raises(stigmergy.InputError, match=r"sweep: design = \"square\": one of grid, one-at-a-time, morris"):
        stigmergy.sweep({**MORRIS, "design": "square"})
    with pytest.raises(stigmergy.InputError) as error:
        stigmergy.sweep({**MORRIS, "max_minutes": float("nan")})
    assert str(error.value) == "sweep: max_minutes = nan: must be an integer"
    with pytest.raises(stigmergy.InputError, match=r"sweep: jobs = 0: must be in \[1, 1024\]"):
        stigmergy.sweep(MORRIS, jobs=0)
    with pytest.raises(stigmergy.InputError, match=r"sweep: replicates = -3"):
        stigmergy.sweep(MORRIS, replicates=-3)
    with pytest.raises(stigmergy.InputError, match=r"sweep: max_minutes = 0"):
        stigmergy.sweep(MORRIS, max_minutes=0)
    with pytest.raises(stigmergy.InputError, match=r"resume = True: needs out="):
        stigmergy.sweep(MORRIS, resume=True)
    missing = tmp_path / "nope.toml"
    with pytest.raises(stigmergy.InputError, match=str(missing)):
        stigmergy.sweep(missing)
    bad_file = tmp_path / "bad.toml"
    bad_file.write_text(MORRIS_TOML.replace("levels = 4", "levels = 3"))
    with pytest.raises(stigmergy.InputError, match=str(bad_file) + r": morris.levels = 3: must be an even integer"):
        stigmergy.sweep(bad_file)


def test_wrong_types_are_type_errors():
    with pytest.raises(TypeError, match=r"sweep: experiment = 42: must be an experiment file's path"):
        stigmergy.sweep(42)
    with pytest.raises(TypeError, match=r"sweep: seed = \{1\}: must be a bool, int, float or str"):
        stigmergy.sweep({**MORRIS, "seed": {1}})
    with pytest.raises(TypeError, match=r"the key 3 in morris must be a str"):
        stigmergy.sweep({**MORRIS, "morris": {3: 4}})
    with pytest.raises(TypeError):
        stigmergy.sweep(MORRIS, jobs="two")


def test_another_experiments_out_is_refused_unless_forced(tmp_path):
    out = tmp_path / "out"
    stigmergy.sweep(MORRIS, out=out)
    assert (out / "effects.csv").exists()
    grid = {"name": "g", "replicates": 1, "max_minutes": 2, "factor": [{"key": "controller", "values": ["rules"]}]}
    with pytest.raises(stigmergy.InputError, match=r"^--out = .*: holds another experiment's results \(\"screen\""):
        stigmergy.sweep(grid, out=out)
    assert (out / "effects.csv").exists()
    result = stigmergy.sweep(grid, out=out, force=True)
    assert result.effects is None and not (out / "effects.csv").exists()


def in_a_child(code):
    """Runs `code` in a fresh interpreter (so that a crash fails this test alone); its status and stderr."""
    p = subprocess.run([sys.executable, "-c", "import stigmergy\n" + code], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stderr


def test_a_dict_that_holds_itself_is_a_value_error():
    # Issue 23: these recursed without end and segfaulted the interpreter.
    status, err = in_a_child(
        "d = {}\nd['me'] = d\n"
        "try:\n    stigmergy.sweep(d)\nexcept ValueError as e:\n    print(e, file=__import__('sys').stderr)\n")
    assert status == 0, err
    assert err == ("sweep: me: holds itself (a dict or list inside itself): the keys are a tree, "
                   "as in a file\n")
    looped = {**MORRIS, "factor": list(MORRIS["factor"])}
    looped["factor"].append(looped["factor"])
    with pytest.raises(stigmergy.InputError, match=r"^sweep: factor\[3\]: holds itself"):
        stigmergy.sweep(looped)
    # The same dict twice side by side is a tree, not a cycle.
    shared = {"from": 0.04, "to": 0.08}
    twice = {**MORRIS, "factor": [MORRIS["factor"][0], {"key": "robots.speed_mps", "range": shared},
                                  {"key": "network.alpha", "range": shared}]}
    assert stigmergy.sweep(twice).total_runs == 2 * 3 * 3


def test_a_dict_nested_too_deep_is_a_value_error():
    status, err = in_a_child(
        "d = {}\ninner = d\nfor _ in range(100000):\n    inner['a'] = {}\n    inner = inner['a']\n"
        "try:\n    stigmergy.sweep(d)\nexcept ValueError as e:\n    print(e, file=__import__('sys').stderr)\n")
    assert status == 0, err
    assert err == "sweep: " + ".".join(["a"] * 65) + (": nested more than 64 levels deep (dicts and lists): at most "
                                                      "64, as in a file\n")
    deep = 0
    for _ in range(70):
        deep = [deep]
    with pytest.raises(stigmergy.InputError, match=r"^sweep: seed(\[0\]){64}: nested more than 64 levels deep"):
        stigmergy.sweep({**MORRIS, "seed": deep})


def test_a_file_nested_too_deep_is_a_value_error(tmp_path):
    deep = tmp_path / "deep.toml"
    deep.write_text("[" + ".".join(["a"] * 50000) + "]\n")
    status, err = in_a_child(
        f"try:\n    stigmergy.sweep({str(deep)!r})\nexcept ValueError as e:\n    print(e, file=__import__('sys').stderr)\n")
    assert status == 0, err
    assert err == f"{deep}:1: nested more than 64 levels deep (tables, arrays and the parts of dotted keys count a level each)\n"


def test_an_experiment_with_reproduces_report_gives_its_tables():
    result = stigmergy.sweep(SOURCE / "data" / "experiments" / "paper.toml", jobs=2, replicates=1, max_minutes=5)
    assert result.report == "reproduce" and result.total_runs == 6
    assert sorted(result.tables) == ["comparisons", "curves", "runs", "sample_runs", "summary"]
    assert result.points is None and result.effects is None
    assert sorted(set(result.runs.controller)) == ["immune", "random", "rules"]


def interrupt_when(ready):
    """Ctrl-C (as the terminal sends it: the main thread's KeyboardInterrupt) once ready() holds."""
    def wait():
        deadline = time.monotonic() + 60
        while not ready() and time.monotonic() < deadline:
            time.sleep(0.01)
        _thread.interrupt_main()

    t = threading.Thread(target=wait)
    t.start()
    return t


def test_ctrl_c_stops_a_sweep_and_keeps_its_journal(tmp_path):
    journal = tmp_path / "s" / ".journal.jsonl"
    long = {**MORRIS, "replicates": 100, "max_minutes": 240}  # 900 runs of four simulated hours: a minute of work

    def some_runs_done():
        return journal.exists() and len(journal.read_text().splitlines()) > 2

    t = interrupt_when(some_runs_done)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        stigmergy.sweep(long, jobs=2, out=tmp_path / "s")
    t.join()
    assert time.monotonic() - start < 30
    done = len(journal.read_text().splitlines()) - 1  # the header, then one line per finished run
    assert 1 < done < 900 and not (tmp_path / "s" / "runs.csv").exists()


def test_ctrl_c_stops_a_run():
    sim = stigmergy.Simulation(controller="random", robots=2, seed=1)
    t = interrupt_when(lambda: sim.steps > 0)
    with pytest.raises(KeyboardInterrupt):
        sim.run(max_minutes=100_000)
    t.join()
    assert 0 < sim.minute < 100_000
    sim.step(1)  # the simulation is still usable
