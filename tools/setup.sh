#!/usr/bin/env bash
# Installs what lazo needs from Debian's packages (through sudo when not root) and builds the host
# tree in build/ (which builds the AVR firmware tree in build/avr as well).
# Usage: tools/setup.sh [--no-build]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake make g++ pkg-config gcc-avr binutils-avr avr-libc simavr libsimavr-dev libelf-dev
          libeigen3-dev libcli11-dev nlohmann-json3-dev libgtest-dev googletest libbenchmark-dev
          python3 python3-matplotlib avrdude clang-format libglpk-dev arduino-builder
          arduino-core-avr libcpp-httplib-dev libjs-chart.js chromium nodejs clang
          libclang-rt-14-dev)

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
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

[ "${1:-}" = "--no-build" ] && exit 0
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
