#!/usr/bin/env python3
"""Isolated approaches of an empty robot to one puck (issue 22): how Rule 3 (or the immune navigator's
goal following) brings the gripper to a lone puck, and whether the gripper takes it.

One robot, one puck at the arena's centre, the robot placed at a seeded random distance (0.2-0.35 m) and
bearing from the puck with a random heading. Each physics step the puck is seen in the robot's frame; an
approach is a pass of the scoop centre g within --window of the puck, and its closest distance |p - g|,
the puck's bearing from the robot's centre and its lateral offset at that moment are recorded, with
whether the puck was taken during the pass.

  PYTHONPATH=build/python python3 scripts/approaches.py --controller rules --trials 100 \
      --set motion.decision_period_s=0.1 [--set robots.speed_mps=0.05 ...] [--csv FILE]
"""
import argparse
import csv
import math
import sys

import stigmergy


def scenario_text(x, y, theta_deg):
    return f"""
name = "one-puck"
[pucks]
count = 1
[robots]
count = 1
[[robots.pose]]
x_m = {x!r}
y_m = {y!r}
theta_deg = {theta_deg!r}
"""


def trial(controller, overrides, seed, window_m, max_s):
    rng = stigmergy.Rng(seed)
    dist = rng.uniform(0.2, 0.35)
    bearing = rng.uniform(-math.pi, math.pi)
    heading = rng.uniform(-180.0, 180.0)
    x, y = 0.45 + dist * math.cos(bearing), 0.45 + dist * math.sin(bearing)
    sc = stigmergy.Scenario.parse(scenario_text(x, y, heading)).override(overrides)
    R, r = sc["robots.radius_m"], sc["pucks.radius_m"]
    sim = stigmergy.Simulation(sc, controller=controller, robots=1, seed=seed)
    dt = sc["motion.dt_s"]
    px, py = sim.pucks.position[0]
    passes = []
    cur = None  # the pass under way: [d_min, bearing_deg, lateral_m, taken]
    steps = int(round(max_s / dt))
    for _ in range(steps):
        sim.step(1)
        held = sim.pucks.holder[0] >= 0
        xr, yr, th = sim.robots.pose[0]
        c, s = math.cos(th), math.sin(th)
        lx = c * (px - xr) + s * (py - yr)     # the puck in the robot's frame: ahead
        ly = -s * (px - xr) + c * (py - yr)    # and to the left
        d = math.hypot(lx - (R + r), ly)       # from the scoop centre g
        if held:
            if cur is None:
                cur = [d, math.degrees(math.atan2(ly, lx)), ly, True]
            cur[3] = True
            passes.append(cur)
            return passes, True
        if d <= window_m:
            if cur is None or d < cur[0]:
                b = math.degrees(math.atan2(ly, lx))
                cur = [d, b, ly, False] if cur is None else [d, b, ly, cur[3]]
        elif cur is not None:
            passes.append(cur)
            cur = None
    if cur is not None:
        passes.append(cur)
    return passes, False


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--controller", default="rules")
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--window", type=float, default=0.04, help="a pass: g within this of the puck (m)")
    ap.add_argument("--max-seconds", type=float, default=60.0)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--csv", help="one row per pass")
    a = ap.parse_args()
    overrides = {}
    for kv in a.set:
        k, v = kv.split("=", 1)
        try:
            overrides[k] = int(v)
        except ValueError:
            try:
                overrides[k] = float(v)
            except ValueError:
                overrides[k] = {"true": True, "false": False}.get(v, v)
    rows, first_taken, taken, n_pass = [], 0, 0, 0
    for t in range(a.trials):
        passes, got = trial(a.controller, overrides, a.seed + t, a.window, a.max_seconds)
        taken += got
        if passes:
            first_taken += passes[0][3]
        n_pass += len(passes)
        for k, p in enumerate(passes):
            rows.append((a.seed + t, k, p[0], p[1], p[2], int(p[3])))
    first = [r for r in rows if r[1] == 0]
    def med(v):
        v = sorted(v)
        return v[len(v) // 2] if v else float("nan")
    print(f"trials {a.trials}: taken within {a.max_seconds:g} s {taken}; first pass takes {first_taken}/{len(first)};"
          f" passes {n_pass}, of which take {sum(r[5] for r in rows)};"
          f" first pass: median closest |p-g| {1000 * med([r[2] for r in first]):.1f} mm,"
          f" median |bearing| {med([abs(r[3]) for r in first]):.1f} deg,"
          f" median |lateral| {1000 * med([abs(r[4]) for r in first]):.1f} mm")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["trial_seed", "pass", "closest_m", "bearing_deg", "lateral_m", "taken"])
            w.writerows(rows)


if __name__ == "__main__":
    sys.exit(main())
