#!/usr/bin/env python3
"""The random walk of Beckers, Holland and Deneubourg (1994), the paper's baseline, written in Python.

It is src/control/random_walk.cpp and Rule 5 of src/control/obstacle_avoidance.cpp line for line: the same
decisions, the same draws from the robot's own generator in the same order, the same floating-point
operations in the same order, and the commands made by the engine's own builders. So it reproduces the C++
random walk bit for bit for the same seed, which this script checks (exit status 1 if it does not):

    PYTHONPATH=build/python python3 examples/random_walk.py --seeds 1 2 3 --minutes 10

It also prints how long each took. Rules 1 and 2 (take a puck that fits the gripper; drop it when the
microswitch touches another, then back up) are the gripper's, in the engine's step, for every controller.
"""

import argparse
import math
import sys
import time

import stigmergy


class ObstacleAvoidance:
    """Rule 5: on an obstacle ahead, turn on the spot away from it until the front sectors are clear, then
    on by a random extra angle; in a corner, after a full turn, a clear S3 suffices (SPEC 3)."""

    IDLE, UNTIL_CLEAR, EXTRA_TURN = 0, 1, 2

    def __init__(self, scenario):
        self.turn_rate_radps = scenario["behaviour.turn_rate_radps"]
        self.extra_turn_max_rad = scenario["behaviour.extra_turn_max_deg"] * math.pi / 180.0
        self.corner_escape = scenario["behaviour.corner_escape"]
        self.phase = self.IDLE
        self.direction = 1.0  # +1 counter-clockwise (left), -1 clockwise (right)
        self.turned_rad = 0.0  # turned in this avoidance episode
        self.last_heading_rad = 0.0
        self.escaping = False

    def update(self, readings, rng, command):
        """Returns (True, command) while Rule 5 commands the robot, else (False, command)."""
        o = readings.obstacle
        front = o[1] or o[2] or o[3]  # "ahead": S2, S3, S4
        theta = readings.pose.theta_rad
        if self.phase != self.IDLE:
            self.turned_rad += abs(math.remainder(theta - self.last_heading_rad, 2.0 * math.pi))
        self.last_heading_rad = theta
        if not front:
            self.escaping = False
        if self.corner_escape and self.turned_rad >= 2.0 * math.pi:
            self.escaping = True
        blocked = o[2] if self.escaping else front
        if self.phase == self.IDLE:
            if not blocked:
                self.turned_rad = 0.0
                return False, command
            left, right = o[0] + o[1], o[3] + o[4]
            if left > right:
                self.direction = -1.0
            elif left < right:
                self.direction = 1.0
            else:
                self.direction = 1.0 if rng.coin() else -1.0
            command = stigmergy.turn_on_spot(self.direction * self.turn_rate_radps, 0.0)
            self.phase = self.UNTIL_CLEAR
        elif self.phase == self.UNTIL_CLEAR:
            if not blocked:
                if self.escaping:
                    self.phase = self.IDLE
                    return False, command
                extra = rng.uniform(0.0, self.extra_turn_max_rad)
                command = stigmergy.turn_on_spot(self.direction * self.turn_rate_radps, extra)
                self.phase = self.EXTRA_TURN
        else:  # EXTRA_TURN
            if command.turn_left_rad <= 0.0:
                self.phase = self.IDLE
                return self.update(readings, rng, command)  # a new obstacle ahead starts a new avoidance
        return True, command.with_drop_allowed(False)  # Rule 5 outranks Rule 2


class RandomWalk:
    """Rules 1, 2, 5 and "go forward"; a random turn after Rule 2's back-up. One object per robot."""

    uses_concentration = False  # no puck-concentration detectors: the engine skips computing them

    def __init__(self, scenario):
        self.turn_rate_radps = scenario["behaviour.turn_rate_radps"]
        self.extra_turn_max_deg = scenario["behaviour.extra_turn_max_deg"]
        self.avoidance = ObstacleAvoidance(scenario)
        self.forward = False
        self.turning = False  # the random turn after a back-up is under way

    def random_turn(self, rng):
        side = 1.0 if rng.coin() else -1.0
        angle = rng.uniform(0.0, self.extra_turn_max_deg * math.pi / 180.0)
        return stigmergy.turn_on_spot(side * self.turn_rate_radps, angle)

    def decide(self, readings, rng):
        avoiding, command = self.avoidance.update(readings, rng, readings.command)  # Rule 5 first
        if avoiding:
            self.forward = self.turning = False
            return command
        if readings.backup_ended:  # after Rule 2's back-up: turn by a random angle
            self.forward = False
            self.turning = True
            return self.random_turn(rng)
        if self.turning and command.turn_left_rad > 0.0:
            return None  # finish the random turn: keep the command
        self.turning = False
        if not self.forward:  # go forward: a straight reference from where the robot now stands
            command = stigmergy.track_from(readings.pose, readings.pose.theta_rad, readings.time_s)
            self.forward = True
        return command.with_drop_allowed(True)


class BatchedRandomWalk:
    """The same walk in the batched form: decide_batch is called once per decision for every deciding robot."""

    uses_concentration = False

    def __init__(self, scenario):
        self.walks = [RandomWalk(scenario) for _ in range(scenario.robots)]

    def decide_batch(self, batch, rngs):
        # A vectorised controller would work on the batch's numpy arrays directly; this one hands each row
        # to its robot's walk, so that both forms run the same logic.
        return [self.walks[int(i)].decide(_Row(batch, k), rng) for k, (i, rng) in enumerate(zip(batch.robot, rngs))]


class _Row:
    """One robot's row of a ReadingsBatch, with the attributes of stigmergy.Readings that RandomWalk reads."""

    def __init__(self, batch, k):
        x, y, theta = batch.pose[k]
        self.pose = stigmergy.Pose(float(x), float(y), float(theta))
        self.obstacle = tuple(bool(b) for b in batch.obstacle[k])
        self.backup_ended = bool(batch.backup_ended[k])
        self.time_s = batch.time_s
        self.command = batch.commands[k]


def state(sim):
    """Everything the two runs must agree on, as plain values."""
    return (sim.robots.pose.tolist(), sim.robots.held_puck.tolist(), sim.pucks.position.tolist(),
            sim.pucks.holder.tolist(), sim.counters, sim.steps)


def compare(seed, robots, minutes, controller):
    scenario = stigmergy.Scenario.paper()
    cpp = stigmergy.Simulation(scenario, controller="random", robots=robots, seed=seed)
    py = stigmergy.Simulation(scenario, controller=controller, robots=robots, seed=seed)
    start = time.perf_counter()
    a = cpp.run(max_minutes=minutes)
    cpp_s = time.perf_counter() - start
    start = time.perf_counter()
    b = py.run(max_minutes=minutes)
    py_s = time.perf_counter() - start
    same = a.minutes.equals(b.minutes) and a.to_dict() == b.to_dict() and state(cpp) == state(py)
    return same, cpp_s, py_s, a


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--robots", type=int, default=2)
    parser.add_argument("--minutes", type=int, default=10)
    args = parser.parse_args()
    stigmergy.Simulation().run(max_minutes=0)  # the first outcome imports pandas: not part of the timings
    ok = True
    for name, controller in (("per robot", RandomWalk), ("batched", BatchedRandomWalk)):
        for seed in args.seeds:
            same, cpp_s, py_s, outcome = compare(seed, args.robots, args.minutes, controller)
            ok &= same
            print(f"seed {seed}, {args.robots} robots, {args.minutes} min, {name}: "
                  f"{'identical' if same else 'DIFFERENT'} to the C++ random walk "
                  f"({outcome.final_clusters} clusters, {outcome.pickups} pick-ups); "
                  f"C++ {cpp_s:.3f} s, Python {py_s:.3f} s ({py_s / cpp_s:.1f}x)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
