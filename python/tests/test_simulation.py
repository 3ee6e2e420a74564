"""Simulation: bit for bit what `stigmergy run` gives, stepping, the GIL released, bad input."""

import threading

import numpy as np
import pytest

import stigmergy
from conftest import cli_run_dir


def final_pucks(pucks_csv):
    """The last record's rows of pucks.csv: (x, y, holder) per puck."""
    rows = [line.split(",") for line in pucks_csv.strip().splitlines()[1:]]
    last = rows[-1][0]
    return [(float(x), float(y), int(h)) for minute, _, x, y, h in rows if minute == last]


@pytest.mark.parametrize("controller, robots, seed", [
    ("random", 2, 1), ("random", 1, 5), ("rules", 2, 1), ("rules", 2, 9), ("immune", 2, 1), ("immune", 1, 3),
    ("immune", 4, 2),
])
def test_run_is_the_command_lines_run(tmp_path, controller, robots, seed):
    minutes_csv, pucks_csv, run_json = cli_run_dir(tmp_path, "--controller", controller, "--robots", robots,
                                                   "--seed", seed, "--max-minutes", 6)
    sim = stigmergy.Simulation(stigmergy.Scenario.paper(), controller=controller, robots=robots, seed=seed)
    outcome = sim.run(max_minutes=6)
    assert outcome.minutes.to_csv(index=False, lineterminator="\n") == minutes_csv
    assert list(outcome.minutes.columns) == ["minute", "clusters", "largest_cluster"]
    assert outcome.to_dict() == {k: run_json[k] for k in outcome.to_dict()}
    assert outcome.minutes_to_single_cluster == run_json["minutes_to_single_cluster"]
    ours = list(zip(sim.pucks.x.tolist(), sim.pucks.y.tolist(), sim.pucks.holder.tolist()))
    assert ours == final_pucks(pucks_csv)  # every coordinate to the last bit (shortest round-trip text)
    # The same scenario, but for the cap that --max-minutes writes into it (run() takes it as an argument).
    ours = sim.scenario.override({"measure.max_minutes": 6}).to_dict()
    if "network" not in run_json["scenario"]:  # run.json has the network only for the immune navigator
        del ours["network"]
    assert ours == run_json["scenario"]


def test_outcome_has_run_jsons_fields(tmp_path):
    """The outcome is the run record of run.json: the same fields in the same order (run.json has the run's
    setting first), each a property too, and run_many's columns after the setting."""
    _, _, run_json = cli_run_dir(tmp_path, "--controller", "rules", "--seed", 5, "--max-minutes", 3)
    setting = ["scenario", "controller", "robots", "seed"]
    assert list(run_json)[:len(setting)] == setting
    outcome = stigmergy.Simulation(controller="rules", seed=5).run(max_minutes=3)
    assert list(outcome.to_dict()) == list(run_json)[len(setting):]
    assert outcome.to_dict() == {k: run_json[k] for k in list(run_json)[len(setting):]}
    assert {k: getattr(outcome, k) for k in outcome.to_dict()} == outcome.to_dict()
    runs = stigmergy.run_many(stigmergy.Scenario.paper(), "rules", seeds=[5], max_minutes=3)
    assert list(runs.columns) == list(run_json)[1:]


def test_a_run_to_one_cluster_stops_there(tmp_path):
    minutes_csv, _, run_json = cli_run_dir(tmp_path, "--controller", "immune", "--seed", 4)
    assert run_json["minutes_to_single_cluster"] is not None
    outcome = stigmergy.Simulation(controller="immune", seed=4).run()
    assert outcome.minutes_to_single_cluster == run_json["minutes_to_single_cluster"]
    assert outcome.minutes.to_csv(index=False, lineterminator="\n") == minutes_csv


def test_step_then_run_continues_the_same_run():
    whole = stigmergy.Simulation(controller="rules", seed=2).run(max_minutes=5)
    sim = stigmergy.Simulation(controller="rules", seed=2)
    sim.step(6000 * 2 + 17)
    assert sim.steps == 12017 and sim.time_s == 12017 * 0.01 and sim.minute == 2
    rest = sim.run(max_minutes=5)
    assert rest.minutes.minute.tolist() == [3, 4, 5]
    assert rest.minutes.reset_index(drop=True).equals(whole.minutes.iloc[3:].reset_index(drop=True))
    assert rest.to_dict() == whole.to_dict()
    again = sim.run(max_minutes=5)  # at the cap already: one record, where it stands
    assert again.minutes.minute.tolist() == [5] and sim.steps == rest.steps


def busy_other_thread(call):
    """Runs `call` in a thread and counts how often this thread gets to run meanwhile."""
    done = threading.Event()

    def work():
        call()
        done.set()

    t = threading.Thread(target=work)
    t.start()
    count = 0
    while not done.is_set():
        count += 1
    t.join()
    return count


def test_run_and_step_release_the_gil():
    # With the GIL held for the whole run, this thread would not run at all until the run ends (C code is
    # not preempted): it would count to about 1.
    sim = stigmergy.Simulation(controller="random", seed=1)
    assert busy_other_thread(lambda: sim.run(max_minutes=40)) > 10_000
    sim = stigmergy.Simulation(controller="random", seed=1)
    assert busy_other_thread(lambda: sim.step(200_000)) > 10_000


def test_two_threads_cannot_step_one_simulation():
    sim = stigmergy.Simulation(controller="random", seed=1)
    errors = []
    t = threading.Thread(target=lambda: sim.run(max_minutes=200))
    t.start()
    while sim.steps == 0:
        pass
    try:
        sim.step(1)
    except RuntimeError as e:
        errors.append(str(e))
    t.join()
    assert errors and "another thread" in errors[0]


def test_bad_arguments_raise_clear_errors():
    with pytest.raises(stigmergy.InputError, match=r'Simulation: controller = nope: one of immune, random, rules'):
        stigmergy.Simulation(controller="nope")
    with pytest.raises(stigmergy.InputError, match=r"Simulation: robots.count = 0"):
        stigmergy.Simulation(robots=0)
    with pytest.raises(stigmergy.InputError, match=r"seed = -1: must be an integer in \[0, 2\^64\)"):
        stigmergy.Simulation(seed=-1)
    with pytest.raises(TypeError, match="seed"):
        stigmergy.Simulation(seed=1.5)
    with pytest.raises(TypeError):
        stigmergy.Simulation("paper.toml")
    with pytest.raises(TypeError, match="controller = 42"):
        stigmergy.Simulation(controller=42)
    sim = stigmergy.Simulation()
    with pytest.raises(ValueError, match="n = -1"):
        sim.step(-1)
    with pytest.raises(stigmergy.InputError, match="max_minutes"):
        sim.run(max_minutes=-1)
    with pytest.raises(stigmergy.InputError, match="max_minutes"):
        sim.run(max_minutes=float("nan"))
    with pytest.raises(stigmergy.InputError, match="width_px"):
        sim.snapshot_png(width_px=10)
    with pytest.raises(IndexError):
        sim.controller_state(2)
    assert sim.steps == 0  # nothing above stepped it


def test_counters_and_clusters():
    sim = stigmergy.Simulation(controller="immune", seed=1)
    assert sim.clusters().count == 49 and sim.clusters().largest == 1
    outcome = sim.run(max_minutes=4)
    c = sim.clusters()
    assert (c.count, c.largest) == (outcome.final_clusters, outcome.final_largest_cluster)
    assert c.labels.shape == (49,) and c.labels.max() + 1 == c.count
    assert sim.counters["pickups"] == outcome.pickups > 0
    assert sim.controller_state(0).behaviour in {"immune-network", "turn-after-backup"}
    assert np.isfinite(sim.controller_state(1).antibody_concentration).all()


def test_invariants_can_be_checked_at_every_step():
    sim = stigmergy.Simulation(controller="rules", seed=3, check_invariants=True)
    checked = sim.run(max_minutes=2)
    assert checked.to_dict() == stigmergy.Simulation(controller="rules", seed=3).run(max_minutes=2).to_dict()
