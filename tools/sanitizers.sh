#!/usr/bin/env bash
# The whole test suite under ASan + UBSan (float-cast-overflow included) + LeakSanitizer, in one
# command: configure, build and run ctest with CMakePresets.json's `sanitizers` presets, in
# build-sanitizers/. Arguments after the options go to ctest (e.g. -R HilFault, -L unit).
set -euo pipefail

usage() {
  cat <<'EOF'
usage: tools/sanitizers.sh [-j N] [--no-build] [--] [ctest arguments...]

Configures (cmake --preset sanitizers), builds (cmake --build --preset sanitizers) and runs
the suite (ctest --preset sanitizers) under AddressSanitizer, UndefinedBehaviorSanitizer with
float-cast-overflow (every report fatal) and LeakSanitizer (simavr's own leaks suppressed by
tests/sanitizers/lsan.supp), in build-sanitizers/. ccache is used when installed.
Exit status: ctest's (0 when every test passed).

  -j N        parallel build jobs and tests (default: the number of cores)
  --no-build  run ctest on the tree as built
  -h, --help  this text

Example: tools/sanitizers.sh -j 2 -- -L unit
EOF
}

jobs=$(nproc)
build=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    -h | --help)
      usage
      exit 0
      ;;
    -j)
      [[ $# -ge 2 && "$2" =~ ^[1-9][0-9]*$ ]] || {
        echo "sanitizers.sh: -j needs a positive number of jobs" >&2
        exit 2
      }
      jobs=$2
      shift 2
      ;;
    --no-build)
      build=0
      shift
      ;;
    --)
      shift
      break
      ;;
    *)
      echo "sanitizers.sh: unknown argument '$1' (ctest arguments go after --)" >&2
      exit 2
      ;;
  esac
done

cd "$(dirname "$0")/.."
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
start=$(date +%s)
if [[ $build -eq 1 ]]; then
  cmake --preset sanitizers "${launcher[@]}"
  cmake --build --preset sanitizers -j"$jobs"
fi
built=$(date +%s)
status=0
ctest --preset sanitizers -j"$jobs" "$@" || status=$?
end=$(date +%s)
echo "sanitizers.sh: build $((built - start)) s, tests $((end - built)) s, ctest exit $status"
exit $status
