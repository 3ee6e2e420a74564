#!/usr/bin/env python3
"""The README's swarm-scale table (issue 11): robot-s/s for 2 to 10,000 robots, each controller on 1 and 2
threads, and the fitted exponent b of the cost per simulated second against the robots (cost ~ robots^b).

Run: python3 bench/swarm_table.py build/stigmergy [--repeats 3]
Sizes 2, 20, 200 and 2,000 are `--robots N --scale` (arena and pucks at the paper's densities), 10,000 is
data/scenarios/swarm-10k.toml. Prints a Markdown table; every figure is the median of --repeats repeats.
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# (robots, simulated seconds per repeat): about a second of wall each on one core.
SIZES = [(2, 10000), (20, 1500), (200, 150), (2000, 20), (10000, 6)]


def robot_seconds_per_second(binary, controller, robots, seconds, threads, repeats):
    where = (["--scenario", str(ROOT / "data/scenarios/swarm-10k.toml")] if robots == 10000
             else ["--robots", str(robots), "--scale"])
    out = subprocess.run([binary, "bench", "--controller", controller, *where, "--threads", str(threads),
                          "--sim-seconds", str(seconds), "--repeats", str(repeats)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out.splitlines()[-1])["robot_seconds_per_second"]


def fitted_exponent(robots, speeds):
    """Least squares of log(cost per simulated second) = log(robots / speed) against log(robots)."""
    xs = [math.log(n) for n in robots]
    ys = [math.log(n / v) for n, v in zip(robots, speeds)]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("binary")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print("| controller | threads | " + " | ".join(f"{n:,}" for n, _ in SIZES) + " | b |")
    print("|---|---|" + "---|" * len(SIZES) + "---|")
    for controller in ["random", "rules", "immune"]:
        for threads in [1, 2]:
            speeds = [robot_seconds_per_second(args.binary, controller, n, s, threads, args.repeats)
                      for n, s in SIZES]
            b = fitted_exponent([n for n, _ in SIZES], speeds)
            cells = " | ".join(f"{round(v, -2):,.0f}" for v in speeds)
            print(f"| {controller} | {threads} | {cells} | {b:.2f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
