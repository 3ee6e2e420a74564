"""Scenario: loading, dotted keys, overrides with the command line's keys, values and messages, pickling."""

import math
import pickle

import numpy as np
import pytest

import stigmergy
from conftest import SOURCE, run_cli


def test_paper_and_load_agree_with_the_defaults():
    paper = stigmergy.Scenario.paper()
    loaded = stigmergy.Scenario.load(str(SOURCE / "data" / "scenarios" / "paper.toml"))
    assert paper.robots == loaded.robots == 2 and paper.pucks == loaded.pucks == 49
    assert paper["robots.speed_mps"] == 0.05
    assert paper["arena.width_m"] == 0.9
    assert paper["network.alpha"] == 2.0  # the network is there whatever the controller
    assert paper.to_dict()["robots"]["radius_m"] == 0.036
    assert loaded.source.endswith("paper.toml")
    with pytest.raises(KeyError):
        paper["robots.speeed"]


def test_override_returns_a_new_scenario_and_leaves_the_old_one():
    paper = stigmergy.Scenario.paper()
    fast = paper.override({"robots.speed_mps": 0.08, "controller": "immune", "network.alpha": 1.5,
                           "robots.count": np.int64(3), "behaviour.corner_escape": np.bool_(False)})
    assert fast["robots.speed_mps"] == 0.08 and fast.controller == "immune" and fast["network.alpha"] == 1.5
    assert fast.robots == 3 and fast["behaviour.corner_escape"] is False
    assert paper["robots.speed_mps"] == 0.05 and paper.controller == "random" and paper.robots == 2
    assert fast != paper and paper == stigmergy.Scenario.paper()


def cli_lines(key_value):
    """The command line's message lines for `run --set KEY=VALUE`, with its `--set` where."""
    status, _, err = run_cli("run", "--set", key_value, "--max-minutes", "0")
    assert status == 2, err
    return [line.removeprefix("stigmergy: error: ") for line in err.strip().splitlines()]


@pytest.mark.parametrize("values, key_value", [
    ({"robots.speeed_mps": 0.08}, "robots.speeed_mps=0.08"),
    ({"robots.speed_mps": -1.0}, "robots.speed_mps=-1.0"),
    ({"robots.speed_mps": math.nan}, "robots.speed_mps=nan"),
    ({"robots.count": "four"}, "robots.count=four"),
    ({"pucks.layout": "spiral"}, "pucks.layout=spiral"),
    ({"network.alpha": -2}, "network.alpha=-2"),
    ({"controller": "nope"}, "controller=nope"),
])
def test_bad_overrides_raise_the_command_lines_message(values, key_value):
    with pytest.raises(stigmergy.InputError) as caught:
        stigmergy.Scenario.paper().override(values)
    assert isinstance(caught.value, ValueError)
    ours = str(caught.value).splitlines()
    theirs = cli_lines(key_value)
    assert [line.removeprefix("override") for line in ours] == [line.removeprefix("--set") for line in theirs]
    assert all(line.startswith("override: ") for line in ours)
    assert caught.value.problems[0][0] == "override"


def test_wrong_python_types_are_type_errors():
    paper = stigmergy.Scenario.paper()
    with pytest.raises(TypeError, match=r"robots.speed_mps = \[1\]: must be a bool, int, float or str"):
        paper.override({"robots.speed_mps": [1]})
    with pytest.raises(TypeError, match="must be a str"):
        paper.override({3: 1})
    with pytest.raises(TypeError):
        paper.override("robots.speed_mps=1")
    with pytest.raises(stigmergy.InputError, match="out of range"):
        paper.override({"robots.count": 2**80})


def test_a_bad_file_is_input_error_naming_it(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[robots]\nspeed_mps = -3\n")
    with pytest.raises(stigmergy.InputError, match=r"bad.toml: robots.speed_mps = -3"):
        stigmergy.Scenario.load(str(bad))
    with pytest.raises(stigmergy.InputError):
        stigmergy.Scenario.load(str(tmp_path / "missing.toml"))
    with pytest.raises(stigmergy.InputError):
        stigmergy.Scenario.parse("this is = = not toml")
    # Issue 23: 50,000 parts overflowed toml++'s stack and segfaulted the interpreter.
    with pytest.raises(ValueError, match=r"^deep.toml:2: nested more than 64 levels deep"):
        stigmergy.Scenario.parse("seed = 1\n" + ".".join(["a"] * 50000) + " = 1\n", "deep.toml")
    with pytest.raises(ValueError, match=r"unknown key"):  # an override's dotted key makes as many tables
        stigmergy.Scenario.paper().override({".".join(["a"] * 50000): 1})


def test_scenarios_pickle_with_every_parameter():
    s = stigmergy.Scenario.parse(
        '[robots]\ncount = 3\n[[robots.pose]]\nx_m = 0.2\ny_m = 0.2\ntheta_deg = 30\n'
        '[[robots.pose]]\nx_m = 0.5\ny_m = 0.5\n[[robots.pose]]\nx_m = 0.7\ny_m = 0.3\n', "three.toml")
    s = s.override({"network.natural_death_scale": 1.5, "controller": "immune"})
    back = pickle.loads(pickle.dumps(s))
    assert back == s and back.to_dict() == s.to_dict() and back.source == "three.toml"
    with pytest.raises(stigmergy.InputError, match="saved scenario"):
        pickle.loads(pickle.dumps(s).replace(b"SGTS", b"XXXX"))
