#!/usr/bin/env bash
# Runs each libFuzzer target for SECONDS (default 60) from the shipped seed corpus and replays
# the kept regression inputs. Needs the fuzz build: cmake -S . -B build-fuzz
#   -DCMAKE_CXX_COMPILER=clang++-14 -DNR_FUZZ=ON && cmake --build build-fuzz -j2
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
for target in problem_file plan_file; do
  bin=build-fuzz/bin/fuzz_$target
  work=build-fuzz/corpus_$target
  mkdir -p "$work" build-fuzz/crashes
  cp tests/fuzz/corpus/$target/* "$work"/
  # Kept crashers must stay fixed: each runs once and must not crash.
  if compgen -G "tests/fuzz/regressions/$target/*" > /dev/null; then
    "$bin" tests/fuzz/regressions/$target/* > /dev/null 2>&1 || { echo "fuzz: a kept regression input of $target crashes again"; exit 1; }
  fi
  echo "fuzz: $target for ${seconds}s"
  "$bin" "$work" -max_total_time="$seconds" -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix=build-fuzz/crashes/"$target"- -print_final_stats=1 2>&1 | tail -n 12
done
