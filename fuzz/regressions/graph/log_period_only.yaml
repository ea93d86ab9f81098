# A log map without 'signals': the loader assigned log["signals"] to a handle of the log node itself, and
# yaml-cpp threw YAML::InvalidNode (found by the graph fuzzer, issue 11).
name: log_period_only
clock: {base_period: 0.1, duration: 1}
blocks:
  c: {type: sources.constant, params: {value: [1.0]}}
log:
  period: 0.2
