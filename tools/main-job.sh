#!/usr/bin/env bash
# Installs what the main job needs, builds the lazo program and the firmware images, and runs the
# seed's square-wave experiment: 48 s, switch LOW,
# printing per-edge metrics next to the seed's and writing out/hil.csv and out/hil.png.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh --main
# Without arguments: the seed's PI and the image's state feedback side by side, each edge against
# the time-optimal bound.
if [ $# -eq 0 ]; then set -- --versus state-feedback; fi
build/host/cli/lazo hil "$@"
