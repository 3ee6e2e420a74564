#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for a bounded time on a seed corpus
# made from data/. A crash leaves its input in build-fuzz/crashes/ and fails this script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "${JOBS:-2}"
mkdir -p build-fuzz/crashes
for target in scenario network; do
  corpus=build-fuzz/corpus-$target
  mkdir -p "$corpus"
  if [ "$target" = scenario ]; then cp data/scenarios/*.toml "$corpus"/; else cp data/networks/*.toml "$corpus"/ 2>/dev/null || true; fi
  cp fuzz/corpus/$target/* "$corpus"/ 2>/dev/null || true
  echo "fuzz: $target for ${seconds}s"
  ./build-fuzz/fuzz_$target "$corpus" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
    -artifact_prefix=build-fuzz/crashes/$target- -print_final_stats=1 2>&1 | tail -n 12
done
