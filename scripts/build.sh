#!/usr/bin/env bash
# Configures and builds trellis into build/ (or $TRELLIS_BUILD_DIR). Extra arguments go to cmake's configure step.
# TRELLIS_BUILD_TARGETS names the targets to build (default: all of them, the tests too), e.g. "trellis".
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TRELLIS_BUILD_DIR:-$root/build}
"$root/scripts/setup-deps.sh"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
targets=()
for target in ${TRELLIS_BUILD_TARGETS:-}; do targets+=(--target "$target"); done
cmake --build "$build" -j"$(nproc)" "${targets[@]}"
