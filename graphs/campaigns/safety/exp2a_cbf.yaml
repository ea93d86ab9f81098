# The safety campaigns' family (b) (issue 14, item 4; graphs/campaigns/safety_exp2a_operator.yaml): Exp 2A's scene
# (graphs/exp2a.yaml: shared control with the paper's CBF as shipped, two moving obstacles, the operator model)
# with the monitors the campaign counts: mission progress, stalls and the no-passage classification
# (monitor.mission_progress), and the limits of the command and of the executed input (monitor.limits). The
# campaign replaces the operator's intents by random ones. The controllers of the campaign are variants of this
# file: exp2a_filter.yaml, exp2a_nmpc.yaml.
#   trellis run graphs/campaigns/safety/exp2a_cbf.yaml -o out/safety_exp2a_cbf
base: ../../exp2a.yaml
name: safety_exp2a_cbf
blocks:
  limits:                          # a command held at a limit may round above it: 1e-9 is not a violation
    type: monitor.limits
    params: {tolerance: 1.0e-9}
  mission:
    type: monitor.mission_progress
    params: {reference: ../../orchards/lido_serpentine.csv, scene: ../../orchards/lido_exp2a.yaml}
wires:
  - robot.pose -> mission.pose
  - obstacles.obstacles -> mission.obstacles
  - controller.finished -> mission.finished
  - base_limiter.u -> mission.u, limits.executed   # what the plant executes: the base's limiter's output
metrics:
  yaw_limit_exceeded_s: {signal: "limits.exceeded[1]", reduce: time_nonzero}
  executed_limits_exceeded_s: {signal: "limits.executed_exceeded[0]", reduce: time_nonzero}
  executed_yaw_limit_exceeded_s: {signal: "limits.executed_exceeded[1]", reduce: time_nonzero}
  progress_m: {signal: "mission.progress[0]", reduce: last}
  stalls: {signal: "mission.stalled[0]", reduce: count_rising}
  stall_s: {signal: "mission.stalled[0]", reduce: time_nonzero}
  blocked_s: {signal: "mission.blocked[0]", reduce: time_nonzero}
  unfinished_feasible: {signal: "mission.unfinished_feasible[0]", reduce: last}
  no_passage: {signal: "mission.no_passage[0]", reduce: last}
  no_passage_moving: {signal: "mission.no_passage_moving[0]", reduce: last}
