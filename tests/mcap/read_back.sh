#!/usr/bin/env bash
# Runs graphs with MCAP on and reads every message back with @mcap/core (tests/mcap_reader/read_mcap.mjs),
# comparing it with the run's signals.csv; then checks that a run whose MCAP log cannot be written fails (exit 3)
# and leaves no signals.mcap. Usage: read_back.sh PATH/TO/trellis (from the repository root).
set -euo pipefail
trellis=$1
reader_dir=tests/mcap_reader
if [ ! -d "$reader_dir/node_modules/@mcap/core" ]; then
  echo "read_back: @mcap/core is not installed; run scripts/setup-deps.sh (npm ci in $reader_dir)" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# exp2a for 60 s: structured obstacle records, every port the graph logs, and about 3.5 MB, so that the reader
# follows several chunks through their indexes; exp7 (the CBF table graph) in one chunk.
nice -n 10 "$trellis" run graphs/exp2a.yaml -o "$work/exp2a" -q --no-plots --log-format csv,mcap --set clock.duration=60
node "$reader_dir/read_mcap.mjs" "$work/exp2a/signals.mcap" "$work/exp2a/signals.csv" 3
nice -n 10 "$trellis" run graphs/exp7.yaml -o "$work/exp7" -q --no-plots --log-format csv,mcap --set clock.duration=12
node "$reader_dir/read_mcap.mjs" "$work/exp7/signals.mcap" "$work/exp7/signals.csv"

# The comparison can fail: one value changed in a copy of the CSV is caught.
sed '5s/,[^,]*$/,12345.5/' "$work/exp7/signals.csv" >"$work/exp7/changed.csv"
if node "$reader_dir/read_mcap.mjs" "$work/exp7/signals.mcap" "$work/exp7/changed.csv" 2>"$work/changed.err"; then
  echo "read_back: a changed CSV value was not noticed" >&2
  exit 1
fi
echo "read_back: a changed value is caught: $(head -1 "$work/changed.err")"

# The graph's own log: formats key gives the same file as the option.
mkdir -p "$work/yaml"
cat > "$work/yaml/graph.yaml" <<YAML
base: $(pwd)/graphs/exp7.yaml
log: {formats: [csv, mcap]}
YAML
nice -n 10 "$trellis" run "$work/yaml/graph.yaml" -o "$work/yaml/out" -q --no-plots --set clock.duration=3
node "$reader_dir/read_mcap.mjs" "$work/yaml/out/signals.mcap" "$work/yaml/out/signals.csv"

# A log that cannot be written: the partial file is a link to /dev/full (every write fails with ENOSPC).
mkdir -p "$work/full"
ln -s /dev/full "$work/full/signals.mcap.partial"
status=0
nice -n 10 "$trellis" run graphs/exp7.yaml -o "$work/full" -q --no-plots --log-format csv,mcap \
  --set clock.duration=3 2>"$work/full.err" || status=$?
if [ "$status" -ne 3 ] || [ -e "$work/full/signals.mcap" ] || ! grep -q "cannot write.*signals.mcap" "$work/full.err"; then
  echo "read_back: a run whose MCAP log cannot be written exited $status (expected 3):" >&2
  cat "$work/full.err" >&2
  exit 1
fi
echo "read_back: an unwritable signals.mcap fails the run: $(grep -m1 "cannot write" "$work/full.err")"
