#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit and HIL) with ctest; then prints
# how long each step took (docs/build.md has the figures of a fresh clone).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
tools/setup.sh
built=$(date +%s)
# Two tests per core: many wait rather than compute (paced simulations, sockets, the browser),
# and at one per core the 2 cores were busy 56 % of the run (docs/build.md).
status=0
ctest --test-dir build --output-on-failure -j"$((2 * $(nproc)))" "$@" || status=$?
end=$(date +%s)
echo "test-all: setup and build $((built - start)) s, tests $((end - built)) s, ctest exit $status"
exit $status
