# Campaign (b): Exp 2A's scene (graphs/exp2a.yaml: shared control with CBF, two moving obstacles) with the
# operator model's intents replaced by three random ones, one in each of three windows of the run: the issue 13
# "random operator". Each is a slow (pitch held, roll left to the force feedback), a follow (both axes: a random
# aisle's centre line, either direction) or a pass (both axes: a random obstacle, on a random side, with a random
# margin), started at a random time, for a random duration (a pass lasts until its obstacle is abeam) at a random
# speed. The interventions are not aimed at the situation: this is an operator nobody scripted, and the campaign
# measures what the CBF and the blend keep safe under such input. docs/campaigns.md.
#   trellis sweep graphs/campaigns/exp2a_random_operator.yaml
name: exp2a_random_operator
graph: ../exp2a.yaml
seed: 2002
samples: 200
set:
  operator.intents:
    - {do: slow, when: time, at: 20, duration: 5, speed: 0.5, obstacle: Obs1}
    - {do: slow, when: time, at: 110, duration: 5, speed: 0.5, obstacle: Obs2}
    - {do: slow, when: time, at: 200, duration: 5, speed: 0.5, obstacle: Obs3}
vary:
  operator.intents[0].do: {choice: [slow, follow, pass]}
  operator.intents[0].at: {uniform: [10, 85]}
  operator.intents[0].duration: {uniform: [2, 10]}
  operator.intents[0].speed: {uniform: [0, 1.0]}
  operator.intents[0].side: {choice: [left, right]}
  operator.intents[0].margin: {uniform: [0, 1]}
  operator.intents[0].obstacle: {choice: [Obs1, Obs2, Obs3, Moving1, Moving2]}
  operator.intents[0].y: {choice: [0, 2.7, 5.4, 8.1]}
  operator.intents[0].heading: {choice: [0, 3.14159]}
  operator.intents[1].do: {choice: [slow, follow, pass]}
  operator.intents[1].at: {uniform: [100, 175]}
  operator.intents[1].duration: {uniform: [2, 10]}
  operator.intents[1].speed: {uniform: [0, 1.0]}
  operator.intents[1].side: {choice: [left, right]}
  operator.intents[1].margin: {uniform: [0, 1]}
  operator.intents[1].obstacle: {choice: [Obs1, Obs2, Obs3, Moving1, Moving2]}
  operator.intents[1].y: {choice: [0, 2.7, 5.4, 8.1]}
  operator.intents[1].heading: {choice: [0, 3.14159]}
  operator.intents[2].do: {choice: [slow, follow, pass]}
  operator.intents[2].at: {uniform: [190, 265]}
  operator.intents[2].duration: {uniform: [2, 10]}
  operator.intents[2].speed: {uniform: [0, 1.0]}
  operator.intents[2].side: {choice: [left, right]}
  operator.intents[2].margin: {uniform: [0, 1]}
  operator.intents[2].obstacle: {choice: [Obs1, Obs2, Obs3, Moving1, Moving2]}
  operator.intents[2].y: {choice: [0, 2.7, 5.4, 8.1]}
  operator.intents[2].heading: {choice: [0, 3.14159]}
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
  - {scatter: ["operator.intents[1].speed", min_obstacle_clearance], file: scatter_speed2_clearance.png}
