#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer build of trellis in build-asan/, then the test suite under it.
# Every report is fatal (-fno-sanitize-recover=all, halt_on_error), so a test that triggers one fails.
#
# The allocation-counting tests are neither built nor run: they replace malloc/free for the whole process
# (tests/support/allocation_counter.cpp, io/dds/testing/alloc_counter.cpp), which clashes with ASan's allocator.
# They are the executables named *_alloc_test, *_alloc_tests and *_allocation_tests (runtime_, controller_,
# world_blocks_, drivers_allocation_tests; nmpc_alloc_tests; dds_, deploy_alloc_test), matched by `excluded`
# below, which also excludes their tests from ctest.
#
# Usage: scripts/sanitize.sh [CTEST_ARGS...]   (e.g. -R runtime_tests). Compiler: $CXX (default g++).
# Not run by CI (it takes several times longer than the normal build).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${TRELLIS_ASAN_BUILD_DIR:-$root/build-asan}
jobs=${TRELLIS_JOBS:-2}
excluded='_alloc(ation)?_tests?$'

flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g"
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRELLIS_BUILD_BENCH=OFF \
  -DCMAKE_CXX_COMPILER="${CXX:-g++}" -DCMAKE_C_COMPILER="${CC:-gcc}" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" "${launcher[@]}" >/dev/null

# Every target but the allocation-counting executables (GoogleTest discovery runs each test executable as it is
# built, and those would fail under ASan).
targets=$(cmake --build "$build" --target help | sed -n 's/^\.\.\. \([A-Za-z0-9_]*\).*/\1/p' |
  grep -Ev "$excluded|^(all|clean|depend|edit_cache|rebuild_cache|install|list_install_components|test)$" |
  grep -Ev '^(install/|.*\.(o|i|s)$)' || true)
# shellcheck disable=SC2086
cmake --build "$build" -j"$jobs" --target $targets

export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
cd "$root"
# Their tests, and the placeholder CTest adds for an executable that was not built (NAME_NOT_BUILT).
ctest --test-dir "$build" -E "${excluded%\$}(\\.|_NOT_BUILT)" --output-on-failure -j"$jobs" --timeout 1800 "$@"
