#!/usr/bin/env bash
# The Debian package: builds it with CPack from the build folder, checks its control fields (dpkg-deb) and its
# files (dpkg -x into a temporary folder, where the extracted trellis runs Exp 2A); then, when run as root, installs
# it into the system with apt-get, runs /usr/bin/trellis on /usr/share/trellis/graphs/exp2a.yaml and removes the
# package again unless it was installed before (docs/packaging.md). TRELLIS_DEB_TEST_SYSTEM=0 skips the system
# install. Usage: deb_test.sh BUILD_DIR VERSION
set -euo pipefail
build=$(cd "$1" && pwd)
version=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

fail() {
  echo "deb_test: $*" >&2
  exit 1
}

# Runs Exp 2A with the trellis and graphs of one installation and checks that the run completed.
run_exp2a() {
  local trellis=$1 graphs=$2 out=$3
  "$trellis" run "$graphs/exp2a.yaml" -o "$out" -q --no-plots || fail "$trellis run $graphs/exp2a.yaml failed"
  grep -q '"status": "completed"' "$out/metrics.json" || { cat "$out/metrics.json"; fail "$out: run not completed"; }
  grep -q '"min_obstacle_clearance"' "$out/metrics.json" || fail "$out/metrics.json has no min_obstacle_clearance"
}

(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/cpack" >"$work/cpack.log") \
  || { cat "$work/cpack.log"; fail "cpack failed"; }
deb=$(find "$work/cpack" -maxdepth 1 -name "trellis_${version}_*.deb" | head -1)
[ -n "$deb" ] || { ls "$work/cpack"; fail "no trellis_${version}_*.deb"; }

# The control fields.
[ "$(dpkg-deb -f "$deb" Package)" = trellis ] || fail "Package is not trellis"
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "Version is not $version"
[ "$(dpkg-deb -f "$deb" Architecture)" = "$(dpkg --print-architecture)" ] || fail "Architecture is not this machine's"
depends=$(dpkg-deb -f "$deb" Depends)
for dependency in libyaml-cpp libsundials-cvode libstdc++6 fonts-dejavu-core; do
  [[ $depends == *"$dependency"* ]] || fail "Depends lacks $dependency: $depends"
done
echo "deb: $(basename "$deb"), Depends: $depends"

# The files, extracted without installing.
root=$work/root
dpkg -x "$deb" "$root"
for file in usr/bin/trellis usr/share/trellis/graphs/exp2a.yaml usr/include/trellis/runtime/block.h \
            usr/include/trellis/runtime/plugin.h usr/lib/trellis/libtrellis_runtime.a usr/share/doc/trellis/README.md \
            usr/share/doc/trellis/packaging.md usr/share/doc/trellis/examples/plugin/CMakeLists.txt; do
  [ -f "$root/$file" ] || fail "the package has no /$file"
done
[ -n "$(find "$root/usr/lib" -name trellisConfig.cmake)" ] || fail "the package has no trellisConfig.cmake"
run_exp2a "$root/usr/bin/trellis" "$root/usr/share/trellis/graphs" "$work/extracted-out"
echo "deb: the extracted trellis ran exp2a.yaml"

if [ "$(id -u)" -ne 0 ] || [ "${TRELLIS_DEB_TEST_SYSTEM:-1}" = 0 ]; then
  echo "deb: not installed into the system (needs root; TRELLIS_DEB_TEST_SYSTEM=${TRELLIS_DEB_TEST_SYSTEM:-1})"
  exit 0
fi

# Into the system, one test at a time on this machine (other build folders may run this test too).
exec 9>/var/lock/trellis-deb-test.lock
flock 9
installed_before=$(dpkg-query -W -f='${Status}' trellis 2>/dev/null || true)
apt_get() { DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=600 -y "$@"; }
if ! apt_get install "$deb" >"$work/apt.log" 2>&1; then
  # A fresh machine may not have the package lists yet for a dependency.
  apt_get update >>"$work/apt.log" 2>&1 && apt_get install "$deb" >>"$work/apt.log" 2>&1 \
    || { cat "$work/apt.log"; fail "apt-get install $deb failed"; }
fi
if [[ $installed_before != *"install ok installed"* ]]; then
  trap 'apt_get purge trellis >/dev/null 2>&1; rm -rf "$work"' EXIT
fi
[ "$(dpkg-query -W -f='${Version}' trellis)" = "$version" ] || fail "dpkg does not list trellis $version"
run_exp2a /usr/bin/trellis /usr/share/trellis/graphs "$work/system-out"
echo "deb: apt-get installed it; /usr/bin/trellis ran /usr/share/trellis/graphs/exp2a.yaml"
