# Family (a) of the safety campaigns with the safety filter after the blend (safety.filter in
# subsystems/shared_controller_filtered.yaml, docs/safety.md): exp7_cbf.yaml with the one-line swap of the
# controller, the same tracker, CBF tuning and world; the filter judges the blended command against the obstacles
# (the moving one by its velocity), the scene's five tree lines and the Husky's limits, with the margins of
# graphs/exp7_filtered.yaml for the disturbance and the localisation's error.
#   trellis sweep graphs/campaigns/safety_exp7_field.yaml --graph graphs/campaigns/safety/exp7_filter.yaml -o DIR
base: exp7_cbf.yaml
remove: [{metric: cbf_cancelling_s}]   # the paper's CBF's cancellation metric (D24): this controller has no such output
name: safety_exp7_filter
blocks:
  controller:
    include: ../../subsystems/shared_controller_filtered.yaml
    params:
      tracker/reference.file: ../../orchards/lido_field_serpentine.csv
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left}
      filter:                          # as graphs/exp7_filtered.yaml
        # world.disturbance's bounds (C_d 0.1, surge_share 0.5): |d_u| <= sqrt(0.05) m/s, |d_r| <= sqrt(0.05) rad/s
        disturbance_u: 0.2237
        disturbance_r: 0.2237
        # the localisation's error (RTK GNSS, the IMU's heading; sensors.gnss, sensors.imu_heading): a few cm
        row_margin: 0.1
        obstacle_margin: 0.1
        tree_rows:                     # orchards/lido_field.yaml
          - [0, 1.35, 25, 1.35]
          - [0, -1.35, 25, -1.35]
          - [0, -4.05, 25, -4.05]
          - [0, -6.75, 25, -6.75]
          - [0, -9.45, 25, -9.45]
metrics:
  filter_backup_s: {signal: "controller.filter_backup[0]", reduce: time_nonzero}
