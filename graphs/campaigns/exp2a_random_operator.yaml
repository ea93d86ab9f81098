# Campaign (b): Exp 2A's scene (graphs/exp2a.yaml: shared control with CBF, two moving obstacles) with the
# scripted avoidances replaced by three random operator interventions: in each of three windows of the run the
# hand takes the stick for 2 to 10 s at a random pitch (forward speed) and roll (turn), both axes held. The
# interventions are not aimed at the obstacles: this is an operator who acts without regard for them, and the
# campaign measures what the CBF and the blend keep safe under such input. docs/campaigns.md.
#   trellis sweep graphs/campaigns/exp2a_random_operator.yaml
name: exp2a_random_operator
graph: ../exp2a.yaml
seed: 2002
samples: 200
set:
  operator.timeline:
    - {t_start: 20, t_end: 25, pitch: 0, roll: 0, grip: 1}
    - {t_start: 110, t_end: 115, pitch: 0, roll: 0, grip: 1}
    - {t_start: 200, t_end: 205, pitch: 0, roll: 0, grip: 1}
vary:
  operator.timeline[0].t_start: {uniform: [10, 85]}
  operator.timeline[0].t_end: {relative_to: "operator.timeline[0].t_start", offset: {uniform: [2, 10]}}
  operator.timeline[0].pitch: {uniform: [0, 0.7]}
  operator.timeline[0].roll: {uniform: [-0.6, 0.6]}
  operator.timeline[1].t_start: {uniform: [100, 175]}
  operator.timeline[1].t_end: {relative_to: "operator.timeline[1].t_start", offset: {uniform: [2, 10]}}
  operator.timeline[1].pitch: {uniform: [0, 0.7]}
  operator.timeline[1].roll: {uniform: [-0.6, 0.6]}
  operator.timeline[2].t_start: {uniform: [190, 265]}
  operator.timeline[2].t_end: {relative_to: "operator.timeline[2].t_start", offset: {uniform: [2, 10]}}
  operator.timeline[2].pitch: {uniform: [0, 0.7]}
  operator.timeline[2].roll: {uniform: [-0.6, 0.6]}
pass:
  - min_obstacle_clearance >= 0
  - row_crossings == 0
  - limits_exceeded_s == 0
  - finished_s > 0
worst: {min_obstacle_clearance: lowest, row_crossings: highest}
worst_count: 5
keep_logs: 2
plots:
  - {histogram: min_obstacle_clearance}
  - {cdf: min_obstacle_clearance}
  - {histogram: max_abs_u}
  - {scatter: ["operator.timeline[1].roll", min_obstacle_clearance], file: scatter_roll2_clearance.png}
