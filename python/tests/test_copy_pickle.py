"""copy() and pickle: an independent snapshot that continues exactly as the original would."""

import copy
import multiprocessing
import pickle

import pytest

import stigmergy


def state(sim):
    return (sim.robots.pose.tolist(), sim.robots.held_puck.tolist(), sim.pucks.position.tolist(),
            sim.pucks.holder.tolist(), sim.counters, sim.steps, [a.tolist() for a in sim.robots.antibody_level])


@pytest.mark.parametrize("controller", ["random", "rules", "immune"])
@pytest.mark.parametrize("how", ["copy", "copy.copy", "copy.deepcopy", "pickle"])
def test_a_copy_continues_identically(controller, how):
    sim = stigmergy.Simulation(controller=controller, robots=3, seed=5)
    sim.step(4567)  # between decisions, some robots holding, turning or backing up
    other = {"copy": lambda s: s.copy(), "copy.copy": copy.copy, "copy.deepcopy": copy.deepcopy,
             "pickle": lambda s: pickle.loads(pickle.dumps(s))}[how](sim)
    assert other is not sim and state(other) == state(sim)
    a = sim.run(max_minutes=4)
    assert state(other) != state(sim)  # independent
    b = other.run(max_minutes=4)
    assert state(other) == state(sim)
    assert a.minutes.equals(b.minutes) and a.to_dict() == b.to_dict()
    assert other.scenario == sim.scenario and other.controller == sim.controller


def continue_in_child(pickled):
    sim = pickle.loads(pickled)
    sim.run(max_minutes=3)
    return state(sim)


def test_a_pickled_simulation_continues_in_another_process():
    sim = stigmergy.Simulation(controller="immune", seed=8)
    sim.step(777)
    pickled = pickle.dumps(sim)
    with multiprocessing.get_context("fork").Pool(1) as pool:
        theirs = pool.apply(continue_in_child, (pickled,))
    sim.run(max_minutes=3)
    assert theirs == state(sim)


def test_a_corrupt_pickle_is_refused():
    sim = stigmergy.Simulation(controller="rules")
    sim.step(100)
    fmt, scenario, world, *rest = sim.__getstate__()
    bad = stigmergy.Simulation.__new__(stigmergy.Simulation)
    with pytest.raises(stigmergy.InputError, match="saved world"):
        bad.__setstate__((fmt, scenario, world[:-10], *rest))
    with pytest.raises(RuntimeError, match="not a pickled"):
        bad.__setstate__((99, scenario, world, *rest))
    # Issue 23: a controller's name that the saved scenario does not have was accepted.
    run, check, _, objects = rest
    with pytest.raises(stigmergy.InputError,
                       match=r"^pickled Simulation: controller = 'nope': must be \"rules\", the saved scenario's"):
        bad.__setstate__((fmt, scenario, world, run, check, "nope", objects))
    with pytest.raises(stigmergy.InputError, match=r"controller = 'python': must be \"rules\""):
        bad.__setstate__((fmt, scenario, world, run, check, "python", objects))
    three = stigmergy.Scenario.paper().override({"robots.count": 3})
    with pytest.raises(stigmergy.InputError, match="robot count"):
        bad.__setstate__((fmt, pickle.loads(pickle.dumps(three)).__getstate__(), world, *rest))
