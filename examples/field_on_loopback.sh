#!/bin/sh
# The field setup on one machine: robot, operator station and simulated Husky as three processes on loopback.
#   examples/field_on_loopback.sh [SECONDS] [BUILD_DIR]      (default 60 s, build/; Ctrl-C stops earlier)
# Run it from the repository root after building the trellis target with DDS (TRELLIS_WITH_DDS=ON, the default):
#   cmake -S . -B build && cmake --build build --target trellis
# Logs: out/field_on_loopback/<process>/{signals.csv,metrics.json,graph.yaml,console.log}. docs/deploy.md.
set -eu
seconds=${1:-60}
build=${2:-build}
trellis=${TRELLIS:-$build/apps/trellis/trellis}
if [ ! -x "$trellis" ]; then
  echo "no trellis executable at $trellis: build it first, or set TRELLIS=/path/to/trellis" >&2
  exit 1
fi
status=0
"$trellis" launch examples/field_on_loopback.launch.yaml --duration "$seconds" || status=$?
out=out/field_on_loopback
metric() {  # metric FILE NAME: one number from a metrics.json
  sed -n "s/.*\"$2\": *\([-0-9.eE+]*\|null\).*/\1/p" "$1" | head -n 1
}
if [ -f "$out/robot/metrics.json" ]; then
  m="$out/robot/metrics.json"
  echo
  echo "robot: $(metric "$m" rt_ticks) ticks, $(metric "$m" rt_overruns) overruns, tick jitter p99 $(metric "$m" rt_jitter_ns_p99) ns"
  echo "  tracking error (measured pose): max $(metric "$m" e_xy_max) m, rms $(metric "$m" e_xy_rms) m"
  echo "  fail-safes: pose stale $(metric "$m" dds.pose.stale_events)x, joystick link lost $(metric "$m" dds.joy.link_lost_events)x," \
       "stopped $(metric "$m" dds.cmd_vel.stopped_s) s, messages rejected: pose $(metric "$m" dds.pose.rejected)," \
       "joy $(metric "$m" dds.joy.rejected), obstacles $(metric "$m" dds.obstacles.rejected)"
  echo "  last command zero on shutdown: sent $(metric "$m" dds.cmd_vel.final_zero_sent), acknowledged $(metric "$m" dds.cmd_vel.final_zero_acked)"
  echo "logs in $out/"
fi
exit $status
