#!/usr/bin/env bash
# Installs what is missing, builds, and runs the seed's square-wave experiment: 48 s, switch LOW,
# printing per-edge metrics next to the seed's and writing out/hil.csv and out/hil.png.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
build/host/cli/lazo hil "$@"
