#!/usr/bin/env bash
# Holds every function of src/ and tools/ to at most 80 lines, as clang-tidy's
# readability-function-size counts them (blank lines and comments included), and fails naming
# each one past it. Needs the compile commands of a build (CMAKE_EXPORT_COMPILE_COMMANDS=ON,
# which scripts/test.sh sets).
#   bash scripts/function_size.sh [BUILD_DIR [FILE...]]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ $# -gt 0 ] && shift
files=("$@")
[ ${#files[@]} -gt 0 ] || files=(src/*/*.cpp src/*/*/*.cpp tools/*.cpp)
config='{CheckOptions: [{key: readability-function-size.LineThreshold, value: 80}]}'
found=$(printf '%s\n' "${files[@]}" |
  xargs -P2 -I{} clang-tidy -p "$build" --quiet --header-filter='/src/' \
    --checks='-*,readability-function-size' --config="$config" {} 2>/dev/null |
  grep -E "readability-function-size|lines including" | sort -u || true)
if [ -n "$found" ]; then
  echo "$found"
  echo "function size: the functions above are longer than 80 lines"
  exit 1
fi
echo "function size: every function in ${#files[@]} files is at most 80 lines"
