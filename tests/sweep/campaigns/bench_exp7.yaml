# The campaign of the sweep benchmark (tests/sweep/sweep_bench.cpp): 60 s runs of Exp 7's scene, the CBF gain
# and the moving obstacle's speed drawn per run. Sized by the benchmark with --samples.
name: bench_exp7
graph: ../../../graphs/exp7.yaml
set: {clock.duration: 60}
seed: 60
samples: 8
vary:
  controller/cbf.K: {uniform: [0.8, 1.2]}
  controller/tracker/lyap.k_x: {uniform: [0.55, 0.9]}
pass: ["min_obstacle_clearance >= 0"]
