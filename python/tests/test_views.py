"""The numpy views: shapes and dtypes, read-only, zero-copy and live, and safe after their Simulation is gone."""

import gc
import weakref

import numpy as np
import pytest

import stigmergy


@pytest.fixture
def sim():
    s = stigmergy.Simulation(controller="immune", robots=3, seed=2)
    s.step(3001)
    return s


def views(sim):
    r, p = sim.robots, sim.pucks
    return {"pose": r.pose, "held_puck": r.held_puck, "obstacle": r.obstacle, "concentration": r.concentration,
            "microswitch": r.microswitch, "position": p.position, "x": p.x, "y": p.y, "holder": p.holder,
            "level0": r.antibody_level[0], "concentration0": r.antibody_concentration[0],
            "state_level": sim.controller_state(1).antibody_level}


def test_shapes_and_dtypes(sim):
    v = views(sim)
    expected = {"pose": ((3, 3), np.float64), "held_puck": ((3,), np.int32), "obstacle": ((3, 5), np.bool_),
                "concentration": ((3, 5), np.float64), "microswitch": ((3,), np.bool_),
                "position": ((49, 2), np.float64), "x": ((49,), np.float64), "y": ((49,), np.float64),
                "holder": ((49,), np.int32), "level0": ((12,), np.float64), "concentration0": ((12,), np.float64),
                "state_level": ((12,), np.float64)}
    for name, (shape, dtype) in expected.items():
        assert v[name].shape == shape and v[name].dtype == dtype, name
    assert len(sim.robots) == 3 and len(sim.pucks) == 49
    assert len(sim.robots.antibody_level) == 3


def test_views_are_read_only(sim):
    for name, v in views(sim).items():
        assert not v.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            v[0] = 0
        with pytest.raises(ValueError):
            v.setflags(write=True)


def test_views_are_zero_copy_and_live(sim):
    pose = sim.robots.pose
    assert pose.ctypes.data == sim.robots.pose.ctypes.data  # the same memory each time: the engine's
    assert not pose.flags.owndata and pose.base is sim  # a view, owned by the simulation
    before = pose.copy()
    sim.step(500)
    assert not np.array_equal(pose, before)  # it shows the state now
    np.testing.assert_array_equal(sim.pucks.position, np.column_stack([sim.pucks.x, sim.pucks.y]))
    held = sim.robots.held_puck
    for robot, puck in enumerate(held):
        if puck >= 0:
            assert sim.pucks.holder[puck] == robot
    assert (sim.pucks.holder == -1).sum() == 49 - (held >= 0).sum()


def test_readings_views_match_the_decisions_readings(sim):
    seen = []

    class Spy:  # a Python controller that only records what it is told
        def __init__(self, scenario):
            pass

        def decide(self, readings, rng):
            seen.append((readings.robot, readings.obstacle, readings.concentration, readings.holding))

    spy = stigmergy.Simulation(controller=Spy, robots=3, seed=2)
    spy.step(3001)
    last = {robot: (o, c, h) for robot, o, c, h in seen}
    for robot, (o, c, h) in last.items():
        assert tuple(spy.robots.obstacle[robot]) == o
        assert tuple(spy.robots.concentration[robot]) == c
        assert spy.robots.microswitch[robot] == h
    assert (spy.robots.concentration.sum(axis=1) <= 1 + 1e-12).all()  # D_i = N_i / n over disjoint sectors


def test_antibody_views_follow_the_network(sim):
    level = sim.robots.antibody_level[0]
    st = sim.controller_state(0)
    np.testing.assert_array_equal(level, st.antibody_level)
    assert level.ctypes.data == st.antibody_level.ctypes.data
    before = level.copy()
    sim.step(200)
    assert not np.array_equal(level, before)
    np.testing.assert_array_equal(sim.robots.antibody_concentration[0], sim.controller_state(0).antibody_concentration)
    random = stigmergy.Simulation(controller="random")
    assert all(a.shape == (0,) for a in random.robots.antibody_level)


def test_a_view_outlives_its_simulation():
    s = stigmergy.Simulation(controller="rules", seed=3)
    s.step(1000)
    pose, position, level = s.robots.pose, s.pucks.position, s.controller_state(0).antibody_level
    copies = pose.copy(), position.copy()
    gone = weakref.ref(s)
    del s
    gc.collect()
    assert gone() is not None  # kept alive by its views
    np.testing.assert_array_equal(pose, copies[0])
    np.testing.assert_array_equal(position, copies[1])
    del pose, position, level
    gc.collect()
    assert gone() is None  # and freed with the last of them
