# Scene drawn under the trajectory of shared_control_line.yaml: one cone on the line (0.1 m radius, 0.6 m safe).
tree_rows: []
obstacles:
  - {name: cone, x: 22, y: 0, radius: 0.1, safe_radius: 0.6}
