"""stigmergy.calibrate: the command line's calibration, its tables as DataFrames; files and dicts; bad input."""

import pandas as pd
import pytest

import stigmergy
from conftest import run_cli

# Short runs (20 simulated minutes, 2 replicates), as the C++ calibration tests use them.
SMALL = {
    "name": "small", "seed": 5, "replicates": 2, "max_minutes": 20,
    "abc": {"population": 6, "generations": 2, "quantile": 0.5, "min_acceptance": 0.05},
    "parameter": [{"key": "robots.speed_mps", "range": {"from": 0.04, "to": 0.1}}],
    "target": [{"name": "rules-clusters-20", "statistic": "clusters_at", "minute": 20,
                "setting": {"controller": "rules", "robots": 2}, "observed": 20, "scale": 4},
               {"name": "immune-median", "statistic": "median_minutes",
                "setting": {"controller": "immune", "robots": 2}, "observed": 18, "scale": 3}],
}
SMALL_TOML = """name = "small"
seed = 5
replicates = 2
max_minutes = 20
[abc]
population = 6
generations = 2
quantile = 0.5
min_acceptance = 0.05
[[parameter]]
key = "robots.speed_mps"
range = { from = 0.04, to = 0.1 }
[[target]]
name = "rules-clusters-20"
statistic = "clusters_at"
minute = 20
setting = { controller = "rules", robots = 2 }
observed = 20
scale = 4
[[target]]
name = "immune-median"
statistic = "median_minutes"
setting = { controller = "immune", robots = 2 }
observed = 18
scale = 3
"""
FILES = ("particles", "posterior", "posterior_summary", "targets")


def without_cpu(frame):
    return frame.drop(columns=["cpu_s"])


def test_a_dict_and_its_file_give_the_command_lines_tables(tmp_path):
    calibration = tmp_path / "small.toml"
    calibration.write_text(SMALL_TOML)
    status, _, err = run_cli("calibrate", calibration, "--out", tmp_path / "cli", "--no-figures", "--jobs", 1)
    assert status == 0, err
    from_dict = stigmergy.calibrate(SMALL, jobs=2)
    from_file = stigmergy.calibrate(calibration, jobs=1, out=tmp_path / "py")
    assert from_dict.out_dir is None and from_file.out_dir == str(tmp_path / "py")
    assert (from_dict.name, from_dict.generations_done, from_dict.posterior_generation) == ("small", 2, 1)
    assert from_dict.stop_reason == "generations" and from_dict.runs == from_file.runs > 0
    for name in FILES:  # the same bytes whatever the threads, and the same as the command line's
        assert (tmp_path / "py" / f"{name}.csv").read_bytes() == (tmp_path / "cli" / f"{name}.csv").read_bytes(), name
        pd.testing.assert_frame_equal(from_dict.tables[name], from_file.tables[name])
    pd.testing.assert_frame_equal(without_cpu(from_dict.generations), without_cpu(from_file.generations))
    assert list(from_dict.particles.columns) == ["generation", "particle", "weight", "distance", "robots.speed_mps",
                                                 "rules-clusters-20", "immune-median"]
    assert len(from_dict.posterior) == 6 and abs(from_dict.posterior["weight"].sum() - 1) < 1e-5
    assert list(from_dict.generations["accepted"]) == [6, 6]
    assert from_file.calibrated == (tmp_path / "cli" / "calibrated.toml").read_text()
    scenario = stigmergy.Scenario.parse(from_dict.calibrated)
    speed = from_dict.posterior_summary.set_index("parameter").loc["robots.speed_mps", "calibrated"]
    assert scenario.to_dict()["robots"]["speed_mps"] == pytest.approx(speed, rel=1e-12)


def test_resume_continues_in_out_and_bad_input_raises(tmp_path):
    first = stigmergy.calibrate(SMALL, jobs=2, out=tmp_path / "out", generations=1)
    again = stigmergy.calibrate(SMALL, jobs=2, out=tmp_path / "out", resume=True)
    assert (first.generations_done, again.generations_done) == (1, 2)
    assert again.resumed_runs == first.runs and again.computed_runs == again.runs - first.runs
    with pytest.raises(stigmergy.InputError, match=r"calibrate: abc.population = 0: must be an integer in \[2, 100000\]"):
        stigmergy.calibrate({**SMALL, "abc": {"population": 0}})
    with pytest.raises(stigmergy.InputError, match=r"calibrate: population = 1: must be an integer in \[2, 100000\]"):
        stigmergy.calibrate(SMALL, population=1)
    with pytest.raises(stigmergy.InputError, match="needs out="):
        stigmergy.calibrate(SMALL, resume=True)
    with pytest.raises(TypeError, match="the key 3 in abc must be a str"):
        stigmergy.calibrate({**SMALL, "abc": {3: 4}})
    with pytest.raises(TypeError, match="must be a calibration file's path"):
        stigmergy.calibrate(42)
