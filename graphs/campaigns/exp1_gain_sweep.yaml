# Campaign (c): the gains of the lambda-scaled Lyapunov tracker (law (18)) on Exp 1 (graphs/exp1.yaml: from a
# 10 m offset onto the serpentine), a grid over k_x, k_psi and the speed bound c, to show the trade-off between
# the peak speed the tracker commands and how fast it converges (the RMS position error over the run, dominated by
# the approach). The unscaled tracker of the same graph keeps its gains. docs/campaigns.md.
#   trellis sweep graphs/campaigns/exp1_gain_sweep.yaml
name: exp1_gain_sweep
graph: ../exp1.yaml
seed: 1001
samples: 1
vary:
  tracker_scaled/lyap.k_x: {grid: [0.55, 0.8, 1.2, 2.0]}
  tracker_scaled/lyap.k_psi: {grid: [0.6, 1.7, 3.0]}
  tracker_scaled.c: {grid: [0.3, 0.5, 0.7, 1.0]}
metrics: [max_abs_u, max_abs_r, max_abs_u_executed, max_abs_r_executed, e_xy_rms, e_xy_rms_after_40s,
          e_xy_max_after_40s, lambda_max, lambda_active_s, limits_exceeded_s]
pass:
  - limits_exceeded_s == 0        # never above the Husky's 1 m/s, 2 rad/s
  - e_xy_max_after_40s <= 0.5     # on the path within 40 s
worst: {e_xy_rms: highest, max_abs_u: highest}
worst_count: 5
plots:
  - {scatter: [max_abs_u, e_xy_rms], file: tradeoff_peak_speed_vs_rms_error.png}
  - {scatter: [tracker_scaled.c, max_abs_u], file: scatter_c_peak_speed.png}
  - {scatter: [tracker_scaled/lyap.k_x, e_xy_rms], file: scatter_kx_rms_error.png}
  - {histogram: e_xy_max_after_40s}
