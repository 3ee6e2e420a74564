#!/usr/bin/env python3
# %% [markdown]
# # The paper's comparison from Python
#
# Load the paper's scenario, run 20 seeds of each controller with two robots on C++ threads, and plot the
# results with matplotlib. The cells (`# %%`) open as a notebook in Jupyter (jupytext) or VS Code; as a
# script it writes the figures into --out:
#
#     PYTHONPATH=build/python python3 examples/notebook.py --out notebook-out
#
# The random walk's runs take most of the time: most of them go on to the cap of a simulated day. The
# whole script takes about 30 s of CPU (two cores: about 15-30 s of wall time, with the machine's load).

# %%
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # files, no display
import matplotlib.pyplot as plt  # noqa: E402

import stigmergy  # noqa: E402

parser = argparse.ArgumentParser(description="Run 20 seeds of each controller and plot them.")
parser.add_argument("--seeds", type=int, default=20)
parser.add_argument("--robots", type=int, default=2)
parser.add_argument("--max-minutes", type=int, default=None, help="default: the scenario's cap (1440)")
parser.add_argument("--threads", type=int, default=os.cpu_count() or 1)
parser.add_argument("--out", default="notebook-out")
args = parser.parse_args()
os.makedirs(args.out, exist_ok=True)

# %% [markdown]
# ## The runs
# One row per run: the setting, then run.json's fields. `minutes=True` also returns every run's per-minute
# records (minutes.csv of each run, in one long table).

# %%
scenario = stigmergy.Scenario.paper()
controllers = ["random", "rules", "immune"]
runs, minutes = stigmergy.run_many(scenario, controllers, robots=args.robots, seeds=range(1, args.seeds + 1),
                                   threads=args.threads, max_minutes=args.max_minutes, minutes=True)
cap = args.max_minutes if args.max_minutes is not None else scenario.max_minutes
summary = runs.groupby("controller", sort=False).agg(
    runs=("seed", "size"), reached_one_cluster=("minutes_to_single_cluster", "count"),
    median_minutes_of_those=("minutes_to_single_cluster", "median"), mean_pickups=("pickups", "mean"))
print(summary.to_string())

# %% [markdown]
# ## Minutes to one cluster
# Runs still going at the cap are censored: they are drawn at the cap, hollow.

# %%
fig, ax = plt.subplots(figsize=(6, 4))
for x, name in enumerate(controllers):
    done = runs[(runs.controller == name) & runs.minutes_to_single_cluster.notna()]
    censored = runs[(runs.controller == name) & runs.minutes_to_single_cluster.isna()]
    ax.scatter([x] * len(done), done.minutes_to_single_cluster.astype(float), color=f"C{x}", alpha=0.7)
    ax.scatter([x] * len(censored), [cap] * len(censored), facecolors="none", edgecolors=f"C{x}")
    ax.annotate(f"{len(done)}/{len(done) + len(censored)} done", (x, cap), textcoords="offset points",
                xytext=(0, 8), ha="center")
ax.set_xticks(range(len(controllers)), controllers)
ax.set_ylim(0, cap * 1.15)
ax.set_ylabel("minutes to one cluster")
ax.set_title(f"{args.seeds} seeds, {args.robots} robots (hollow: censored at {cap} min)")
fig.tight_layout()
fig.savefig(os.path.join(args.out, "minutes_to_one_cluster.png"), dpi=120)

# %% [markdown]
# ## Clusters over time
# The median number of clusters at each minute, with the 10-90% band, over the runs still recorded then
# (a run stops being recorded when it reaches one cluster; it counts as one cluster from then on).

# %%
fig, ax = plt.subplots(figsize=(6, 4))
for x, name in enumerate(controllers):
    wide = minutes[minutes.controller == name].pivot(index="minute", columns="seed", values="clusters")
    wide = wide.reindex(range(cap + 1)).ffill()  # a finished run stays at one cluster
    ax.plot(wide.index, wide.median(axis=1), color=f"C{x}", label=name)
    ax.fill_between(wide.index, wide.quantile(0.1, axis=1), wide.quantile(0.9, axis=1), color=f"C{x}", alpha=0.2)
ax.set_xscale("symlog", linthresh=10)
ax.set_xlabel("minute")
ax.set_ylabel("clusters")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(args.out, "clusters.png"), dpi=120)

# %% [markdown]
# ## One run, looked at
# A Simulation steps in Python; its state is numpy views, its picture the command line's snapshot.

# %%
sim = stigmergy.Simulation(scenario, controller="immune", robots=args.robots, seed=1)
sim.run(max_minutes=min(cap, 10))
fig, ax = plt.subplots(figsize=(5, 5))
ax.imshow(sim.snapshot_array(width_px=500))
ax.set_axis_off()
fig.tight_layout()
fig.savefig(os.path.join(args.out, "immune_minute_10.png"), dpi=100)
print(f"robots at {sim.robots.pose.round(3).tolist()}; clusters now: {sim.clusters().count}")
print(f"figures in {args.out}/")
