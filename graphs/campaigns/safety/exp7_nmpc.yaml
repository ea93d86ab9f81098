# Family (a) of the safety campaigns with the paper's NMPC baseline (Sec. IV-E, its obstacle constraints (46)) as
# the automatic controller in place of the Lyapunov tracker and the CBF: exp7_cbf.yaml with the one-line swap of
# docs/nmpc.md (graphs/exp4.yaml does the same to Exp 2). The CBF block stays disabled, for its logged outputs.
#   trellis sweep graphs/campaigns/safety_exp7_field.yaml --graph graphs/campaigns/safety/exp7_nmpc.yaml -o DIR
base: exp7_cbf.yaml
remove: [{metric: cbf_cancelling_s}]   # the paper's CBF's cancellation metric (D24): this controller has no such output
name: safety_exp7_nmpc
blocks:
  controller:
    include: ../../subsystems/nmpc_shared_controller.yaml
    params:
      tracker/reference.file: ../../orchards/lido_field_serpentine.csv
      tracker/nmpc.enforce_time_budget: false
      # the base's 0.1 s hold and its rate limits in the NMPC's model (docs/nmpc.md, 2: "The robot base")
      tracker/nmpc.base_hold: true
      tracker/nmpc.max_du: 3.0
      tracker/nmpc.max_dr: 6.0
      cbf: {K: 1.0, C: 0.2, k_cbf: 4.0, r_max: 0.5, rate_fraction: 0.8, turn_side: left, enabled: false}
