#!/usr/bin/env bash
# Installs trellis's build and run dependencies from Debian packages. Idempotent: when every package is
# already installed it does nothing (and needs no network).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev libsundials-dev
  libgtest-dev googletest
  cyclonedds-dev cyclonedds-tools      # idlc lives in cyclonedds-tools
  coinor-libipopt-dev                  # reference solver for the NMPC tests
  zlib1g-dev libfreetype-dev fonts-dejavu-core   # PNG plots
  libopenmpi-dev openmpi-bin           # trellis sweep across an MPI job (optional for the build; tested)
  libcli11-dev                         # the trellis command line's parser (header-only)
  graphviz                             # dot: renders `trellis draw` diagrams (and checks them in a test)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
