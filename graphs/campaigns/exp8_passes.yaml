# graphs/exp8.yaml with each obstacle's closest approach (clearance to its safe circle, side) as metrics, for the
# campaign robust_exp8.yaml (as graphs/exp2.yaml has them). A variant, not part of exp8.yaml: the deployments bind
# exp8.yaml by block name (graphs/deploy/*.yaml) and their obstacle reader's records carry no cone names.
#   trellis run graphs/campaigns/exp8_passes.yaml -o out/exp8_passes
base: ../exp8.yaml
name: exp8_passes
description: Exp 8 with the closest approach to every obstacle as metrics (the avoidance sides).
blocks:
  pass_moving: {type: monitor.closest_pass, params: {obstacle: Moving}}
  pass_obs1: {type: monitor.closest_pass, params: {obstacle: Obs1}}
  pass_obs2: {type: monitor.closest_pass, params: {obstacle: Obs2}}
  pass_obs3: {type: monitor.closest_pass, params: {obstacle: Obs3}}
wires:
  - robot.pose -> pass_moving.pose, pass_obs1.pose, pass_obs2.pose, pass_obs3.pose
  - obstacles.obstacles -> pass_moving.obstacles, pass_obs1.obstacles, pass_obs2.obstacles, pass_obs3.obstacles
metrics:
  # The closest approach to each obstacle: clearance to its safe circle [m] and side (+1: passed on its right).
  moving_clearance: {signal: "pass_moving.clearance[0]", reduce: last}
  moving_side: {signal: "pass_moving.side[0]", reduce: last}
  obs1_clearance: {signal: "pass_obs1.clearance[0]", reduce: last}
  obs1_side: {signal: "pass_obs1.side[0]", reduce: last}
  obs2_clearance: {signal: "pass_obs2.clearance[0]", reduce: last}
  obs2_side: {signal: "pass_obs2.side[0]", reduce: last}
  obs3_clearance: {signal: "pass_obs3.clearance[0]", reduce: last}
  obs3_side: {signal: "pass_obs3.side[0]", reduce: last}
