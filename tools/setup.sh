#!/usr/bin/env bash
# Installs what lazo needs from Debian's packages (through sudo when not root) and builds it in
# build/ (the AVR firmware tree in build/avr as well).
# Usage: tools/setup.sh [--main] [--no-build]
#   --main      only what the main job needs (`lazo hil` on the real image): its packages, then
#               the lazo program and the firmware images; no tests, benchmarks or browser
#   (default)   everything: the test suite's packages too (GoogleTest, Google Benchmark, Chromium,
#               clang's fuzzer, arduino-builder, ...), and the whole tree
#   --no-build  install only
set -euo pipefail
cd "$(dirname "$0")/.."

main=0
build=1
for arg in "$@"; do
  case "$arg" in
    --main) main=1 ;;
    --no-build) build=0 ;;
    -h | --help)
      sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "setup: unknown option $arg (see --help)" >&2
      exit 2
      ;;
  esac
done

# The main job's: the host compiler, CMake and Ninja, the AVR toolchain, simavr, the host libraries the
# lazo program links, matplotlib for its plots, and Debian's Arduino core (the source of the UNO's
# bootloader, which the simulated UNO runs); avrdude and Chart.js for `lazo flash` and
# `lazo dashboard`, which are small.
packages=(cmake make ninja-build g++ pkg-config gcc-avr binutils-avr avr-libc simavr libsimavr-dev libelf-dev
          libeigen3-dev libcli11-dev nlohmann-json3-dev libglpk-dev libcpp-httplib-dev python3
          python3-matplotlib arduino-core-avr avrdude libjs-chart.js)
# The tests' and benchmarks' only.
if ((main == 0)); then
  packages+=(libgtest-dev googletest libbenchmark-dev clang-format arduino-builder chromium nodejs
             clang libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: not root and no sudo: install ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  # The main job's packages alone need none of their recommendations (python3-tk, ...).
  recommends=()
  ((main == 0)) || recommends=(--no-install-recommends)
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${recommends[@]}" \
    "${missing[@]}" >/dev/null
fi

((build)) || exit 0
# A fresh tree is configured for Ninja, which compiles a library's files without waiting for the
# libraries it links (make's Makefiles wait: one core idled at each step of that chain,
# docs/build.md); a tree configured before keeps its generator.
generator=()
[ -f build/CMakeCache.txt ] || generator=(-G Ninja)
if ((main)); then
  # A fresh tree without the tests and benchmarks; one configured for them before keeps them.
  # Either way only the program and the images are built.
  if [ -f build/CMakeCache.txt ]; then
    cmake -S . -B build >/dev/null
  else
    cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF \
      -DLAZO_BENCHMARKS=OFF >/dev/null
  fi
  cmake --build build -j"$(nproc)" --target lazo
else
  cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON \
    -DLAZO_BENCHMARKS=ON >/dev/null
  cmake --build build -j"$(nproc)"
fi
