#!/usr/bin/env bash
# A cold build with every compile and link timed (no ccache), then its report: the files by CPU
# seconds, the totals, the wall time and the critical path (tools/build_times.py).
# Usage: tools/build-times.sh [--main] [--dir DIR] [--jobs N] [--top N] [-- CMAKE_OPTION...]
#   --main    what the main job builds: a tree without tests and benchmarks, target lazo
#             (default: the whole tree with the tests and benchmarks, as tools/test-all.sh)
#   --dir     the build folder, removed first (default build-timing)
#   --jobs    parallel jobs (default 2: the 2 cores the figures in docs/build.md are for)
#   --top     how many files the report lists (default 15)
#   -- ...    more options for the configure (-DCMAKE_UNITY_BUILD=OFF, ...)
# Another build on the machine skews the wall figures (the CPU figures less): run it alone.
set -euo pipefail
cd "$(dirname "$0")/.."
main=0
dir=build-timing
jobs=2
top=15
while (($#)); do
  case "$1" in
    --main) main=1 ;;
    --dir) dir=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --top) top=$2; shift ;;
    --) shift; break ;;
    -h | --help) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "build-times: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
launcher=$PWD/tools/time-compile.sh
rm -rf "$dir"
mkdir -p "$dir"
export LAZO_COMPILE_LOG=$PWD/$dir/compile-times.log
: >"$LAZO_COMPILE_LOG"
testing=ON
target=()
if ((main)); then testing=OFF; target=(--target lazo); fi
# The custom targets (the AVR sub-build) in the dependency graph too.
echo 'set(GRAPHVIZ_CUSTOM_TARGETS TRUE)' >"$dir/CMakeGraphVizOptions.cmake"
start=$(date +%s.%N)
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=$testing \
  -DLAZO_BENCHMARKS=$testing -DCMAKE_CXX_COMPILER_LAUNCHER="$launcher" \
  -DCMAKE_C_COMPILER_LAUNCHER="$launcher" -DCMAKE_CXX_LINKER_LAUNCHER="$launcher" \
  --graphviz="$dir/graph/targets.dot" "$@" >/dev/null
configured=$(date +%s.%N)
cmake --build "$dir" -j"$jobs" "${target[@]}" >"$dir/build-output.txt"
built=$(date +%s.%N)
python3 tools/build_times.py "$LAZO_COMPILE_LOG" --graph "$dir/graph/targets.dot" --top "$top" \
  --configure "$(awk -v a="$start" -v b="$configured" 'BEGIN { print b - a }')" \
  --wall "$(awk -v a="$configured" -v b="$built" 'BEGIN { print b - a }')" \
  ${target:+--target lazo}
