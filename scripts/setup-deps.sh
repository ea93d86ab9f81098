#!/usr/bin/env bash
# Installs trellis's build and run dependencies from Debian packages, and the npm packages of the MCAP read-back
# test (tests/mcap_reader). Idempotent: when everything is already installed it does nothing (and needs no
# network).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libyaml-cpp-dev libsundials-dev
  libgtest-dev googletest
  cyclonedds-dev cyclonedds-tools      # idlc lives in cyclonedds-tools
  openssl libssl-dev                   # DDS Security: scripts/make-security.sh, and io/dds/security.cpp checks the files
  coinor-libipopt-dev                  # reference solver for the NMPC tests
  libcairo2-dev fonts-dejavu-core      # plots (PNG, SVG, PDF) with DejaVu Sans
  libopenmpi-dev openmpi-bin           # trellis sweep across an MPI job (optional for the build; tested)
  libcli11-dev                         # the trellis command line's parser (header-only)
  graphviz                             # dot: renders `trellis draw` diagrams (and checks them in a test)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm run the MCAP read-back test with the official reader (@mcap/core). A node that is already on the
# PATH (e.g. a packaged Node.js that bundles npm) is used as it is; Debian's packages only when there is none.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then missing+=(nodejs npm); fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup-deps: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi

# The reader's exact versions, from the committed package-lock.json; skipped when they are installed already.
reader="$repo/tests/mcap_reader"
if [ ! -f "$reader/node_modules/@mcap/core/package.json" ]; then
  echo "setup-deps: npm ci in tests/mcap_reader"
  (cd "$reader" && npm ci --no-audit --no-fund)
fi
