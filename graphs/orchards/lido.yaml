# The LIDO orchard of Sec. V-C with the obstacles of the field experiments (Sec. VI, "unless otherwise stated";
# Exp 7 coordinates): three 0.2 m cones with 0.6 m safe circles and one virtual obstacle moving along +X at
# 0.35 m/s, met first. Used by Exp 2, 4, 7 and 8. docs/paper.md, "The orchard".
name: lido
description: LIDO test site with the field obstacle set (Exp 7).
tree_rows:
  - [0, -1.35, 25, -1.35]
  - [0, 1.35, 25, 1.35]
  - [0, 4.05, 25, 4.05]
  - [0, 6.75, 25, 6.75]
  - [0, 9.45, 25, 9.45]
aisle_centres: [0, 2.7, 5.4, 8.1]
reference: lido_serpentine.csv
obstacles:
  - {name: Obs1, x: 10, y: 2.8, radius: 0.1, safe_radius: 0.6}    # second aisle (robot going -X), 0.1 m off centre
  - {name: Obs2, x: -1.2, y: 3.8, radius: 0.1, safe_radius: 0.6}  # near headland turn, 0.12 m inside the path
  - {name: Obs3, x: 10, y: 7.7, radius: 0.1, safe_radius: 0.6}    # fourth aisle (robot going -X), 0.4 m off centre
moving_obstacles:
  # The paper gives no start for the field's virtual obstacle; the same as Exp 2A's first one (read as (5, 0)).
  - {name: Moving, x: 5, y: 0, vx: 0.35, vy: 0, radius: 0.1, safe_radius: 0.6, t_start: 0}
