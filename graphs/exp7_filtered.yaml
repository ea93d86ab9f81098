# Exp 7 (exp7.yaml) with the safety filter after the blend (subsystems/shared_controller_filtered.yaml,
# docs/safety.md): the same world, gains and CBF, the command filtered against the field obstacle set (the moving
# obstacle by its velocity) and the scene's five tree lines (orchards/lido_field.yaml) under the Husky's limits,
# robust to the world's velocity disturbance by its bounds (docs/safety.md, "Disturbance").
#   trellis run graphs/exp7_filtered.yaml -o out/exp7_filtered
base: exp7.yaml
blocks:
  controller:
    include: subsystems/shared_controller_filtered.yaml
    params:
      tracker/reference.file: orchards/lido_field_serpentine.csv
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left}
      filter:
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
log:
  signals: [controller.u_blend, controller.filter_active, controller.filter_backup, controller.filter_slack,
            controller.filter_min_barrier]
metrics:
  filter_active_s: {signal: "controller.filter_active[0]", reduce: time_nonzero}
  filter_backup_s: {signal: "controller.filter_backup[0]", reduce: time_nonzero}
  min_filter_barrier: {signal: "controller.filter_min_barrier[0]", reduce: min}
  max_abs_u_blend: {signal: "controller.u_blend[0]", reduce: max_abs}
