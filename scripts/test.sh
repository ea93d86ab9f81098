#!/usr/bin/env bash
# Installs dependencies, builds, and runs the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TRELLIS_BUILD_DIR:-$root/build}
"$root/scripts/build.sh" -DTRELLIS_BUILD_BENCH=OFF  # benchmarks are run by hand, not by the tests
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 600
