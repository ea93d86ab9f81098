#!/usr/bin/env bash
# The main job: installs dependencies, builds, and simulates the paper's shared controller, writing its log,
# metrics and plots to out/<graph>/. Another graph (and trellis run options) may be given:
#   scripts/main.sh [GRAPH.yaml] [trellis run options...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TRELLIS_BUILD_DIR:-$root/build}
"$root/scripts/build.sh"
graph=${1:-$root/graphs/exp2a.yaml}
shift || true
cd "$root"
"$build/apps/trellis/trellis" run "$graph" "$@"
