#!/usr/bin/env python3
"""The cost of the Python layer, measured side by side (alternating, medians; the machine's load printed).

1. sim.run() against `stigmergy run` for the paper scenario: the same runs, the command line's own "s wall"
   (run_experiment alone, without process start; printed to 10 ms, hence several seeds summed) against the
   wall time of sim.run() in Python, including the DataFrame of its minutes.
2. The random walk in Python (examples/random_walk.py, per robot and batched) against the C++ one, both
   through sim.run().

    PYTHONPATH=build/python python3 bench/python_bench.py [--binary build/stigmergy] [--repeats 5]
"""

import argparse
import os
import pathlib
import re
import statistics
import subprocess
import sys
import time

import stigmergy

ROOT = pathlib.Path(__file__).resolve().parents[1]


def cli_seconds(binary, controller, robots, seed, minutes):
    out = subprocess.run([binary, "run", "--controller", controller, "--robots", str(robots), "--seed", str(seed),
                          "--max-minutes", str(minutes)], capture_output=True, text=True, check=True).stdout
    return float(re.search(r"([0-9.]+) s wall", out).group(1)), out


def python_seconds(controller, robots, seed, minutes):
    sim = stigmergy.Simulation(controller=controller, robots=robots, seed=seed)
    start = time.perf_counter()
    outcome = sim.run(max_minutes=minutes)
    return time.perf_counter() - start, outcome


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", default=str(ROOT / "build" / "stigmergy"))
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--minutes", type=int, default=1440, help="the cap in simulated minutes (part 1)")
    parser.add_argument("--seeds", type=int, default=6, help="seeds per controller (part 1)")
    parser.add_argument("--walk-minutes", type=int, default=30, help="simulated minutes per run (part 2)")
    args = parser.parse_args()
    sys.path.insert(0, str(ROOT / "examples"))
    import random_walk  # noqa: E402

    print(f"load average before: {os.getloadavg()}; {os.cpu_count()} cores; {args.repeats} alternating repeats")
    python_seconds("random", 2, 1, 1)  # imports pandas once, outside the timings

    seeds = range(1, args.seeds + 1)
    print(f"\n1. sim.run() vs stigmergy run, paper scenario (cap {args.minutes} min), 2 robots, seeds 1-{args.seeds}"
          " (the sum over the seeds of each run's wall time)")
    print("| controller | stigmergy run (s, median) | sim.run (s, median) | overhead |")
    print("|---|---|---|---|")
    for controller in ("random", "rules", "immune"):
        cli, py = [], []
        for _ in range(args.repeats):
            c_sum = p_sum = 0.0
            for seed in seeds:
                c, out = cli_seconds(args.binary, controller, 2, seed, args.minutes)
                p, outcome = python_seconds(controller, 2, seed, args.minutes)
                assert f"pickups={outcome.pickups} " in out, (out, outcome)  # the same run
                c_sum += c
                p_sum += p
            cli.append(c_sum)
            py.append(p_sum)
        c, p = statistics.median(cli), statistics.median(py)
        print(f"| {controller} | {c:.2f} | {p:.2f} | {100 * (p / c - 1):+.1f}% |")

    print(f"\n2. the random walk in Python vs C++, paper scenario, 2 robots, seed 1, {args.walk_minutes} minutes")
    print("| controller | s (median) | robot-s per s | vs C++ |")
    print("|---|---|---|---|")
    forms = {"C++ random": "random", "Python RandomWalk": random_walk.RandomWalk,
             "Python BatchedRandomWalk": random_walk.BatchedRandomWalk}
    times = {name: [] for name in forms}
    for _ in range(args.repeats):
        for name, controller in forms.items():
            times[name].append(python_seconds(controller, 2, 1, args.walk_minutes)[0])
    base = statistics.median(times["C++ random"])
    for name in forms:
        t = statistics.median(times[name])
        print(f"| {name} | {t:.3f} | {2 * 60 * args.walk_minutes / t:,.0f} | {t / base:.1f}x |")
    print(f"\nload average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
