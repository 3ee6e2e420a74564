#!/bin/bash
# The overhead of MPI per run (README, "Speed"): a sweep of 1,000 very short runs (one simulated minute, about
# 2 ms each) under `mpirun -np 2` with one thread per rank, against the same sweep with `--jobs 2` in one
# process, alternated REPEATS times (default 5), medians reported. Also each rank's share of the runs.
#
#   scripts/cluster/mpi-overhead.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
build=${1:-build}
repeats=${2:-5}
stigmergy=$(cd "$build" && pwd)/stigmergy
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/short.toml" <<'TOML'
name = "short"
replicates = 1000
max_minutes = 1
[[factor]]
key = "controller"
values = ["rules"]
TOML
root=()
[ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
now() { date +%s.%N; }
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
: >"$work/threads.txt"
: >"$work/mpi.txt"
: >"$work/threads-sweep.txt"
: >"$work/mpi-sweep.txt"
for i in $(seq "$repeats"); do
  rm -rf "$work/t" "$work/m"
  t0=$(now)
  "$stigmergy" sweep "$work/short.toml" --out "$work/t" --jobs 2 --no-figures >"$work/t.out" 2>/dev/null
  t1=$(now)
  mpirun "${root[@]}" --oversubscribe --bind-to none -np 2 "$stigmergy" sweep "$work/short.toml" --out "$work/m" \
    --jobs 1 --no-figures >"$work/m.out" 2>/dev/null
  t2=$(now)
  cmp -s "$work/t/runs.csv" "$work/m/runs.csv" || { echo "mpi-overhead.sh: runs.csv differ" >&2; exit 1; }
  echo "$t1 - $t0" | bc >>"$work/threads.txt"
  echo "$t2 - $t1" | bc >>"$work/mpi.txt"
  # The sweep's own wall time (from the plan to the last run journalled), without process and MPI start-up.
  sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' "$work/t.out" >>"$work/threads-sweep.txt"
  sed -n 's/.* in \([0-9.]*\) s on .*/\1/p' "$work/m.out" >>"$work/mpi-sweep.txt"
  echo "repeat $i: --jobs 2 $(tail -1 "$work/threads.txt") s, mpirun -np 2 $(tail -1 "$work/mpi.txt") s;" \
    "$(grep -o 'runs per rank [0-9, ]*' "$work/m.out")"
done
jt=$(median <"$work/threads.txt")
jm=$(median <"$work/mpi.txt")
st=$(median <"$work/threads-sweep.txt")
sm=$(median <"$work/mpi-sweep.txt")
echo "medians of $repeats, 1000 runs: --jobs 2: ${jt} s whole command (${st} s in the sweep);" \
  "mpirun -np 2 --jobs 1: ${jm} s whole command (${sm} s in the sweep)"
# Seconds over 1000 runs, in milliseconds per run: x 1000 ms / 1000 runs.
runs=1000
echo "overhead per run: $(echo "scale=3; ($sm - $st) * 1000 / $runs" | bc) ms in the sweep," \
  "$(echo "scale=3; ($jm - $jt) * 1000 / $runs" | bc) ms with mpirun's start-up spread over the runs"
