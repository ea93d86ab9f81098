# The LIDO orchard of the field experiments (Sec. V-C, VI-B) with their obstacle set (Exp 7 coordinates), used by
# Exp 7 and 8. Conversion (docs/paper.md, "The orchard", decision 8): the printed field coordinates are read in
# Fig. 3's NED frame (x north, y east, z down) and converted into our Fig. 2 frame (X forward, Y left, Z up) by
# (x, y) -> (x, -y): the obstacles, the tree lines, the aisles and the serpentine (lido_field_serpentine.csv) are
# lido.yaml mirrored, y -> -y. The robot still starts at the origin heading +X; the second aisle is on its right.
# Three 0.2 m cones with 0.6 m safe circles and one virtual obstacle moving along +X at 0.35 m/s, met first.
name: lido_field
description: LIDO test site with the field obstacle set (Exp 7), printed coordinates read in NED (y -> -y).
tree_rows:
  - [0, 1.35, 25, 1.35]
  - [0, -1.35, 25, -1.35]
  - [0, -4.05, 25, -4.05]
  - [0, -6.75, 25, -6.75]
  - [0, -9.45, 25, -9.45]
aisle_centres: [0, -2.7, -5.4, -8.1]
reference: lido_field_serpentine.csv
obstacles:
  - {name: Obs1, x: 10, y: -2.8, radius: 0.1, safe_radius: 0.6}   # printed (10, 2.8): second aisle (robot going -X), 0.1 m to its left
  - {name: Obs2, x: -1.2, y: -3.8, radius: 0.1, safe_radius: 0.6} # printed (-1.2, 3.8): inside the near (left) headland turn
  - {name: Obs3, x: 10, y: -7.7, radius: 0.1, safe_radius: 0.6}   # printed (10, 7.7): fourth aisle (robot going -X), 0.4 m to its right
moving_obstacles:
  # The paper gives no start for the field's virtual obstacle; the same as Exp 2A's first one (read as (5, 0)).
  - {name: Moving, x: 5, y: 0, vx: 0.35, vy: 0, radius: 0.1, safe_radius: 0.6, t_start: 0}
