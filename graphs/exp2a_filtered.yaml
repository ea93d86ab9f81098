# Exp 2A (exp2a.yaml) with the safety filter after the blend (subsystems/shared_controller_filtered.yaml,
# docs/safety.md): the operator's two manual avoidances and the automatic command alike are filtered against the
# three cones, the two moving obstacles (by their velocities) and the scene's five tree lines
# (orchards/lido_exp2a.yaml) under the Husky's limits.
#   trellis run graphs/exp2a_filtered.yaml -o out/exp2a_filtered
base: exp2a.yaml
blocks:
  controller:
    include: subsystems/shared_controller_filtered.yaml
    params:
      tracker/reference.file: orchards/lido_serpentine.csv
      c: 0.7
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left}
      filter:
        tree_rows:                     # orchards/lido_exp2a.yaml
          - [0, -1.35, 25, -1.35]
          - [0, 1.35, 25, 1.35]
          - [0, 4.05, 25, 4.05]
          - [0, 6.75, 25, 6.75]
          - [0, 9.45, 25, 9.45]
log:
  signals: [controller.u_blend, controller.filter_active, controller.filter_backup, controller.filter_slack,
            controller.filter_min_barrier]
metrics:
  filter_active_s: {signal: "controller.filter_active[0]", reduce: time_nonzero}
  filter_backup_s: {signal: "controller.filter_backup[0]", reduce: time_nonzero}
  min_filter_barrier: {signal: "controller.filter_min_barrier[0]", reduce: min}
  max_abs_u_blend: {signal: "controller.u_blend[0]", reduce: max_abs}
