#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for a bounded time on a seed corpus
# made from data/, fuzz/corpus/ (a merged corpus of earlier runs) and fuzz/regressions/, with a dictionary of
# the format's tokens (fuzz/toml.dict, fuzz/journal.dict). A crash leaves its input in build-fuzz/crashes/ and
# fails this script; once fixed, the input goes into fuzz/regressions/<target>/, where the test suite replays it.
# FUZZ_MERGE=1 adds the inputs of this run that reach new code to fuzz/corpus/<target>/ (libFuzzer -merge=1),
# to be committed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
# 64 KiB: issue 23's crashes needed a header of 50,000 parts and 1,000 equal values, which 4,096 bytes never
# reach (with -max_len=4096 both were missed).
max_len=${FUZZ_MAX_LEN:-65536}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "${JOBS:-2}" --target fuzz_scenario fuzz_network fuzz_experiment fuzz_calibration fuzz_journal
mkdir -p build-fuzz/crashes
total=0
for target in scenario network experiment calibration journal; do
  corpus=build-fuzz/corpus-$target
  mkdir -p "$corpus"
  dict=-dict=fuzz/toml.dict
  case $target in
    scenario) cp data/scenarios/*.toml "$corpus"/ ;;
    network) cp data/networks/*.toml "$corpus"/ ;;
    experiment) cp data/experiments/*.toml "$corpus"/ ;;
    calibration) cp data/calibrations/*.toml "$corpus"/ ;;
    journal) dict=-dict=fuzz/journal.dict ;;
  esac
  cp fuzz/corpus/$target/* "$corpus"/
  find fuzz/regressions/$target -type f ! -name .gitkeep -exec cp {} "$corpus"/ \;
  echo "fuzz: $target for ${seconds}s"
  log=build-fuzz/fuzz-$target.log
  if ! ./build-fuzz/fuzz_$target "$corpus" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 $dict \
      -artifact_prefix=build-fuzz/crashes/$target- -print_final_stats=1 >"$log" 2>&1; then
    tail -n 40 "$log"
    echo "fuzz: $target crashed; the input is in build-fuzz/crashes/ (fix it, then add it to fuzz/regressions/$target/)" >&2
    exit 1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  total=$((total + runs))
  echo "fuzz: $target: $runs executions, 0 crashes"
  if [ "${FUZZ_MERGE:-0}" = 1 ]; then
    ./build-fuzz/fuzz_$target -merge=1 -max_len="$max_len" fuzz/corpus/$target "$corpus" >>"$log" 2>&1
    echo "fuzz: $target: fuzz/corpus/$target has $(ls fuzz/corpus/$target | wc -l) inputs"
  fi
done
echo "fuzz: $total executions in all, 0 crashes"
