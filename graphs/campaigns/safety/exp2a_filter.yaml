# Family (b) of the safety campaigns with the safety filter after the blend (safety.filter in
# subsystems/shared_controller_filtered.yaml, docs/safety.md): exp2a_cbf.yaml with the one-line swap of the
# controller, the same tracker, c and CBF tuning; the filter judges the blended command, the operator's included,
# against the obstacles (the moving ones by their velocity), the scene's five tree lines and the Husky's limits.
#   trellis sweep graphs/campaigns/safety_exp2a_operator.yaml --graph graphs/campaigns/safety/exp2a_filter.yaml -o DIR
base: exp2a_cbf.yaml
remove: [{metric: cbf_cancelling_s}]   # the paper's CBF's cancellation metric (D24): this controller has no such output
name: safety_exp2a_filter
blocks:
  controller:
    include: ../../subsystems/shared_controller_filtered.yaml
    params:
      tracker/reference.file: ../../orchards/lido_serpentine.csv
      c: 0.7
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left}
      filter:                          # as graphs/exp2a_filtered.yaml
        tree_rows:                     # orchards/lido_exp2a.yaml
          - [0, -1.35, 25, -1.35]
          - [0, 1.35, 25, 1.35]
          - [0, 4.05, 25, 4.05]
          - [0, 6.75, 25, 6.75]
          - [0, 9.45, 25, 9.45]
metrics:
  filter_backup_s: {signal: "controller.filter_backup[0]", reduce: time_nonzero}
