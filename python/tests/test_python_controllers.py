"""Controllers written in Python: the random walk in Python is the C++ one bit for bit; failures are clear."""

import copy
import pickle

import numpy as np
import pytest

import stigmergy


def state(sim):
    return (sim.robots.pose.tolist(), sim.robots.held_puck.tolist(), sim.pucks.position.tolist(),
            sim.pucks.holder.tolist(), sim.counters, sim.steps)


@pytest.mark.parametrize("robots, seed", [(1, 1), (2, 1), (2, 7), (5, 3)])
@pytest.mark.parametrize("form", ["RandomWalk", "BatchedRandomWalk"])
def test_the_python_random_walk_is_the_cpp_one(random_walk_example, robots, seed, form):
    cpp = stigmergy.Simulation(controller="random", robots=robots, seed=seed)
    py = stigmergy.Simulation(controller=getattr(random_walk_example, form), robots=robots, seed=seed)
    a, b = cpp.run(max_minutes=4), py.run(max_minutes=4)
    assert a.pickups > 0
    assert a.minutes.equals(b.minutes) and a.to_dict() == b.to_dict()
    assert state(cpp) == state(py)
    assert py.controller == "python" and py.controller_state(0).behaviour == "python"


def test_a_python_controller_copies_and_pickles(random_walk_example):
    sim = stigmergy.Simulation(controller=random_walk_example.RandomWalk, seed=4)
    sim.step(3333)
    copied, pickled = sim.copy(), pickle.loads(pickle.dumps(sim))
    deep = copy.deepcopy(sim)
    sim.run(max_minutes=3)
    for other in (copied, pickled, deep):
        other.run(max_minutes=3)
        assert state(other) == state(sim)
    cpp = stigmergy.Simulation(controller="random", seed=4)
    cpp.run(max_minutes=3)
    assert state(cpp) == state(sim)


class Raises:
    def __init__(self, scenario):
        self.calls = 0

    def decide(self, readings, rng):
        self.calls += 1
        if readings.robot == 1 and readings.time_s >= 2.0:
            raise ValueError("no idea where to go")
        return stigmergy.track_from(readings.pose, readings.pose.theta_rad, readings.time_s)


def test_a_controller_that_raises_names_the_robot_and_the_time():
    sim = stigmergy.Simulation(controller=Raises, seed=1)
    with pytest.raises(stigmergy.ControllerError) as caught:
        sim.run(max_minutes=1)
    e = caught.value
    assert str(e) == "the Python controller of robot 1 at t = 2.00 s raised ValueError: no idea where to go"
    assert (e.robot, e.time_s) == (1, 2.0)
    assert isinstance(e.__cause__, ValueError) and isinstance(e, RuntimeError)
    assert sim.steps == 201  # the step of the decision at t = 2 s is complete; the world is consistent
    with pytest.raises(stigmergy.ControllerError, match="robot 1 at t = 2.10 s"):
        sim.step(100)  # the simulation can go on (and the controller fails again at its next decision)
    assert sim.steps == 211


@pytest.mark.parametrize("answer, message", [
    (42, r"returned 42 \(int\), not a stigmergy.Command or None"),
    ("forward", r"returned 'forward' \(str\)"),
    (stigmergy.Motion.TRACK, r"returned <Motion.TRACK: 0> \(Motion\)"),
])
def test_a_controller_that_returns_garbage(answer, message):
    class Garbage:
        def __init__(self, scenario):
            pass

        def decide(self, readings, rng):
            return answer

    with pytest.raises(stigmergy.ControllerError, match=r"robot 0 at t = 0.00 s " + message):
        stigmergy.Simulation(controller=Garbage).step(5)


def test_bad_commands_and_a_kept_generator_are_refused():
    kept = []

    class NaNHeading:
        def __init__(self, scenario):
            pass

        def decide(self, readings, rng):
            kept.append(rng)
            return stigmergy.track_from(readings.pose, float("nan"), readings.time_s)

    with pytest.raises(stigmergy.ControllerError, match="raised ValueError: track_from: .*must be finite") as caught:
        stigmergy.Simulation(controller=NaNHeading).step(1)
    assert isinstance(caught.value.__cause__, ValueError)
    with pytest.raises(RuntimeError, match="lent to decide"):
        kept[0].uniform()
    with pytest.raises(ValueError):
        stigmergy.turn_on_spot(float("inf"), 1.0)
    with pytest.raises(TypeError):
        stigmergy.Command()  # commands come from the builders only


def test_a_batched_controller_with_the_wrong_answers():
    class Short:
        def decide_batch(self, batch, rngs):
            assert batch.pose.shape == (len(batch), 3) and len(rngs) == len(batch)
            return [None]

    with pytest.raises(stigmergy.ControllerError, match="decide_batch returned 1 answers for 2 deciding robots"):
        stigmergy.Simulation(controller=Short()).step(1)

    class Raising:
        def decide_batch(self, batch, rngs):
            raise KeyError("x")

    with pytest.raises(stigmergy.ControllerError, match="robot 0 at t = 0.00 s raised KeyError: 'x'"):
        stigmergy.Simulation(controller=Raising()).step(1)


def test_keyboard_interrupt_passes_through():
    class Interrupted:
        def __init__(self, scenario):
            pass

        def decide(self, readings, rng):
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        stigmergy.Simulation(controller=Interrupted).run(max_minutes=1)


def test_what_is_not_a_controller_is_a_type_error():
    with pytest.raises(TypeError, match=r"must be a C\+\+ controller's name"):
        stigmergy.Simulation(controller=object())
    with pytest.raises(TypeError, match="has no decide"):
        stigmergy.Simulation(controller=lambda scenario: object())

    class OnlyBatch:  # a batched controller's class: made once
        made = 0

        def __init__(self, scenario):
            OnlyBatch.made += 1

        def decide_batch(self, batch, rngs):
            return [None] * len(batch)

    stigmergy.Simulation(controller=OnlyBatch, robots=3).step(10)
    assert OnlyBatch.made == 1


def test_the_batch_holds_only_the_deciding_robots(random_walk_example):
    sizes = []

    class Watch(random_walk_example.BatchedRandomWalk):
        def decide_batch(self, batch, rngs):
            sizes.append(len(batch))
            assert list(batch.robot) == sorted(batch.robot)
            assert batch.obstacle.dtype == np.bool_ and batch.concentration.shape == (len(batch), 5)
            return super().decide_batch(batch, rngs)

    sim = stigmergy.Simulation(controller=Watch(stigmergy.Scenario.paper()), seed=2)
    sim.run(max_minutes=3)
    assert max(sizes) == 2 and min(sizes) < 2  # robots backing up after a drop do not decide


def test_the_generator_draws_the_engines_numbers():
    # mt19937_64's 10000th output for the default seed 5489 is 9981545732273789042 (C++ standard,
    # [rand.predef]); uniform() is its top 53 bits over 2^53.
    r = stigmergy.Rng(5489)
    for _ in range(9999):
        r.coin()  # one draw each
    assert r.uniform() == (9981545732273789042 >> 11) * 2.0**-53
    a, b = stigmergy.Rng(3), stigmergy.Rng(3)
    assert [a.uniform(0.0, 2.0) for _ in range(5)] == [2.0 * b.uniform() for _ in range(5)]
    assert stigmergy.Rng(1).below(1) == 0
