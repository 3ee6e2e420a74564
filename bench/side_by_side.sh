#!/bin/bash
# Two binaries' `stigmergy bench` at the same time, one on each of two cores, swapping cores every round, so
# that both meet the same drift of a shared machine: prints each round's robot-s/s, the median of each binary
# and the median of the rounds' ratios B/A. Runs that use one thread each (the paper's scale, or --threads 1).
#   bench/side_by_side.sh OLD_BINARY NEW_BINARY ROUNDS [bench options...]
#   bench/side_by_side.sh old/stigmergy build/stigmergy 6 --controller immune --robots 2 --sim-seconds 20000
set -euo pipefail
if (( $# < 3 )) || ! [[ $3 =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: bench/side_by_side.sh OLD_BINARY NEW_BINARY ROUNDS [bench options...] (ROUNDS >= 1)" >&2
  exit 2
fi
command -v taskset > /dev/null || { echo "side_by_side.sh: needs taskset (util-linux)" >&2; exit 2; }
A=$1 B=$2 N=$3
shift 3
# Two of the CPUs this process may run on.
read -r cpu0 cpu1 < <(python3 -c "import os; print(*sorted(os.sched_getaffinity(0))[:2])")
if [[ -z ${cpu1:-} ]]; then
  echo "side_by_side.sh: needs two CPUs, has only ${cpu0}" >&2
  exit 2
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
rate() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['robot_seconds_per_second'])" "$1"; }
as=() bs=()
for ((k = 0; k < N; k++)); do
  if (( k % 2 == 0 )); then ca=$cpu0 cb=$cpu1; else ca=$cpu1 cb=$cpu0; fi
  taskset -c "$ca" "$A" bench "$@" > "$out/a.json" &
  pa=$!
  taskset -c "$cb" "$B" bench "$@" > "$out/b.json" &
  pb=$!
  wait "$pa" || { echo "side_by_side.sh: $A bench failed" >&2; exit 1; }
  wait "$pb" || { echo "side_by_side.sh: $B bench failed" >&2; exit 1; }
  as+=("$(rate "$out/a.json")") bs+=("$(rate "$out/b.json")")
  echo "round $((k + 1)): A ${as[-1]}  B ${bs[-1]}"
done
python3 - "${as[*]}" "${bs[*]}" <<'PY'
import statistics, sys
a = [float(x) for x in sys.argv[1].split()]
b = [float(x) for x in sys.argv[2].split()]
r = [y / x for x, y in zip(a, b)]
print(f"median A {statistics.median(a):,.0f}  median B {statistics.median(b):,.0f}  "
      f"median B/A {statistics.median(r):.3f} (rounds {min(r):.3f} to {max(r):.3f})")
PY
