#!/usr/bin/env python3
"""The table of docs/sensitivity.md's robustness section from a one-at-a-time sweep's files
(data/experiments/robustness.toml): for each stratum (controller, robots), each varied value's share of runs
reaching one cluster and its Kaplan-Meier median minutes, beside the base point's; and every cliff, a value
whose share is 10% or less where the base point's is 90% or more (issue 22).

  python3 scripts/robustness_table.py results/study-robustness [--markdown]
"""
import csv
import sys
from pathlib import Path


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    if len(sys.argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = Path(sys.argv[1])
    design = {r["point"]: r for r in read(d / "design.csv")}
    points = read(d / "points.csv")
    strata = {}
    for p in points:
        key = (p["controller"], p["robots.count"])
        varied = design[p["point"]]["varied"]
        strata.setdefault(key, []).append((varied, p))
    cliffs = []
    cols = sorted(strata)
    # One row per (factor, value): share and median in every stratum.
    rows = {}
    order = []
    base = {}
    for key in cols:
        for varied, p in strata[key]:
            if varied in ("", "base", "-"):
                base[key] = p
                continue
            row = (varied, p[varied])
            if row not in rows:
                rows[row] = {}
                order.append(row)
            rows[row][key] = p
    def cell(p):
        share = float(p["share_completed"])
        med = p["median_minutes"] or "> cap"
        return f"{round(100 * share)}% ({med})"
    head = "| value changed | " + " | ".join(f"{c} {r}" for c, r in cols) + " |"
    print(head)
    print("|" + "---|" * (len(cols) + 1))
    print("| none (defaults) | " + " | ".join(cell(base[k]) for k in cols) + " |")
    for row in order:
        cells = []
        for k in cols:
            p = rows[row].get(k)
            if p is None:
                cells.append("")
                continue
            cells.append(cell(p))
            if float(base[k]["share_completed"]) >= 0.9 and float(p["share_completed"]) <= 0.1:
                cliffs.append((k, row))
        print(f"| {row[0]} = {row[1]} | " + " | ".join(cells) + " |")
    print()
    if cliffs:
        print("cliffs (base >= 90%, value <= 10%):")
        for k, row in cliffs:
            print(f"  {k[0]} {k[1]} robots: {row[0]} = {row[1]}")
    else:
        print("no cliff: no value takes a stratum's share from 90% or more to 10% or less")
    return 0


if __name__ == "__main__":
    sys.exit(main())
