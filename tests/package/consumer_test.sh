#!/usr/bin/env bash
# The CMake package as a user meets it: installs the build into a fresh prefix (cmake --install), then
#   1. builds tests/package/consumer with find_package(trellis) and runs its graph (its own block between built-in
#      ones) in its own program;
#   2. builds the example plugin (the installed copy, share/doc/trellis/examples/plugin) against the prefix and runs
#      its graph with the installed trellis;
#   3. configures tests/package/subdirectory_consumer, which adds this source tree with add_subdirectory(), and
#      compiles the consumer's sources there (the include paths must come from the targets).
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

fail() {
  echo "consumer_test: $*" >&2
  exit 1
}

# "name": value of a flat metrics.json, as printed.
metric() {
  sed -n "s/^ *\"$2\": *\([^,]*\),\{0,1\}$/\1/p" "$1"
}

prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log" || { cat "$work/install.log"; fail "cmake --install failed"; }
package_dir=$(dirname "$(find "$prefix" -name trellisConfig.cmake | head -1)")
[ -f "$package_dir/trellisConfig.cmake" ] || fail "no trellisConfig.cmake under $prefix"

# 1. find_package(trellis) and a block of the consumer's own.
cmake -S "$source/tests/package/consumer" -B "$work/consumer" -DCMAKE_BUILD_TYPE=Release -Dtrellis_DIR="$package_dir" \
  "${launcher[@]}" >"$work/consumer-configure.log" || { cat "$work/consumer-configure.log"; fail "consumer: configure failed"; }
cmake --build "$work/consumer" -j2 >"$work/consumer-build.log" || { cat "$work/consumer-build.log"; fail "consumer: build failed"; }
"$work/consumer/trellis_consumer" "$source/tests/package/consumer/consumer.yaml" "$work/consumer-out" \
  || fail "consumer: its graph did not run"
metrics=$work/consumer-out/metrics.json
[ "$(metric "$metrics" status)" = '"completed"' ] || { cat "$metrics"; fail "consumer: run not completed"; }
# (0 + 0.5) * 2 before the step, (1 + 0.5) * 2 after it.
[ "$(metric "$metrics" low)" = 1 ] || { cat "$metrics"; fail "consumer: low is not 1"; }
[ "$(metric "$metrics" high)" = 3 ] || { cat "$metrics"; fail "consumer: high is not 3"; }
echo "consumer: ran its graph with consumer.offset (low 1, high 3)"

# 2. The installed example plugin, built against the prefix, run by the installed trellis.
example=$prefix/share/doc/trellis/examples/plugin
cmake -S "$example" -B "$work/plugin" -DCMAKE_BUILD_TYPE=Release -Dtrellis_DIR="$package_dir" "${launcher[@]}" \
  >"$work/plugin-configure.log" || { cat "$work/plugin-configure.log"; fail "plugin: configure failed"; }
cmake --build "$work/plugin" >"$work/plugin-build.log" || { cat "$work/plugin-build.log"; fail "plugin: build failed"; }
TRELLIS_PLUGINS=$work/plugin/libtrellis_example_plugin.so "$prefix/bin/trellis" run "$example/deadband.yaml" -q \
  --no-plots -o "$work/plugin-out" || fail "plugin: the installed trellis did not run the example graph"
metrics=$work/plugin-out/metrics.json
[ "$(metric "$metrics" peak)" = 0.75 ] || { cat "$metrics"; fail "plugin: peak is not 0.75"; }
echo "plugin: the installed trellis ran example.deadband (peak 0.75)"

# The installed graphs find the files they name (subsystems, orchards) beside them.
"$prefix/bin/trellis" check "$prefix/share/trellis/graphs/exp2a.yaml" >/dev/null || fail "installed exp2a.yaml does not check"

# 3. add_subdirectory(trellis): configure, and compile the consumer's own sources (not the whole tree).
cmake -S "$source/tests/package/subdirectory_consumer" -B "$work/subdirectory" -DTRELLIS_SOURCE_DIR="$source" \
  -DTRELLIS_BUILD_TESTS=OFF -DTRELLIS_BUILD_BENCH=OFF "${launcher[@]}" >"$work/subdirectory-configure.log" \
  || { cat "$work/subdirectory-configure.log"; fail "subdirectory consumer: configure failed"; }
# The Makefile of the consumer's folder builds one object file without the targets it links.
make -C "$work/subdirectory/consumer" main.cpp.o offset_block.cpp.o >"$work/subdirectory-build.log" \
  || { cat "$work/subdirectory-build.log"; fail "subdirectory consumer: its sources do not compile"; }
echo "subdirectory consumer: configured and compiled"
