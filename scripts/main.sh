#!/usr/bin/env bash
# The main job: installs dependencies, builds the trellis program (not the tests), and simulates the paper's shared
# controller, writing its log, metrics and plots to out/<graph>/. Another graph (and trellis run options) may be given:
#   scripts/main.sh [GRAPH.yaml] [trellis run options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TRELLIS_BUILD_DIR:-$root/build}
# Only the program: the tests are scripts/test.sh's.
TRELLIS_BUILD_TARGETS=trellis "$root/scripts/build.sh"
graph=${1:-$root/graphs/exp2a.yaml}
shift || true
cd "$root"
"$build/apps/trellis/trellis" run "$graph" "$@"
