#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang into build-fuzz/ and runs them, one after the other, each on
# one core (-workers=1).
#
# Usage: scripts/fuzz.sh [TARGET|all] [SECONDS]   TARGET: graph, nmea, xsens, can_map, failsafe (default all);
#        SECONDS per target (default 60).
#
# Each target runs on a working copy of its seed corpus, build-fuzz/corpus/<target>/ (created from
# fuzz/corpus/<target>/ on the first run, kept between runs), so new inputs never go into the repository. Crashes,
# timeouts and out-of-memory inputs are written to build-fuzz/findings/<target>/; add each one to
# fuzz/regressions/<target>/ when it is fixed, so that tests/fuzz_regressions replays it. The log of a run is
# build-fuzz/logs/<target>.log. Runs from the repository root: the graph target reads graphs/ for includes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-fuzz
targets=(graph nmea xsens can_map failsafe)
which=${1:-all}
seconds=${2:-60}
if [[ $which != all ]]; then
  [[ " ${targets[*]} " == *" $which "* ]] || { echo "fuzz.sh: unknown target '$which' (${targets[*]})" >&2; exit 2; }
  targets=("$which")
fi

# Clang 16 or later: clang 14 (Debian 12's default `clang`) rejects lambdas that capture structured bindings, a
# C++20 feature the runtime uses. $FUZZ_CLANG (a clang++ binary) overrides the choice.
find_clang() {
  for v in 19 18 17 16; do
    if command -v "clang++-$v" >/dev/null; then echo "clang++-$v"; return; fi
  done
}
cxx=${FUZZ_CLANG:-$(find_clang)}
if [[ -z $cxx ]]; then
  echo "fuzz.sh: installing clang 16 (Debian packages clang-16, libclang-rt-16-dev, libomp-16-dev)" >&2
  apt-get install -y clang-16 libclang-rt-16-dev libomp-16-dev >/dev/null
  cxx=clang++-16
fi
cc=${cxx/clang++/clang}

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
  -DTRELLIS_BUILD_FUZZERS=ON -DTRELLIS_BUILD_TESTS=OFF -DTRELLIS_BUILD_BENCH=OFF -DTRELLIS_WITH_DDS=OFF \
  "${launcher[@]}" >/dev/null
cmake --build "$build" -j"${TRELLIS_JOBS:-2}" --target "${targets[@]/%/_fuzzer}"

# Per-input limits: graphs are capped by the entry function (fuzz/entry_graph.cpp) at 64 KiB.
declare -A max_len=([graph]=65536 [nmea]=4096 [xsens]=4096 [can_map]=16384 [failsafe]=512)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
cd "$root"
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t findings=$build/findings/$t
  mkdir -p "$corpus" "$findings" "$build/logs"
  if [[ -z $(ls -A "$corpus") ]]; then cp "$root/fuzz/corpus/$t/"* "$corpus/"; fi
  echo "== $t: ${seconds} s, corpus $(ls "$corpus" | wc -l) files"
  status=0
  "$build/fuzz/${t}_fuzzer" "$corpus" -max_total_time="$seconds" -workers=1 -timeout=10 -rss_limit_mb=2048 \
    -max_len="${max_len[$t]}" -artifact_prefix="$findings/" -print_final_stats=1 >"$build/logs/$t.log" 2>&1 || status=$?
  grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::average_exec_per_sec)' "$build/logs/$t.log" || true
  echo "   corpus now $(ls "$corpus" | wc -l) files; findings: $(ls "$findings" | wc -l) (exit $status)"
done
