# The LIDO orchard of the field experiments without obstacles (Exp 5, 6). Conversion (docs/paper.md, "The
# orchard", decision 8): the field's coordinates read in Fig. 3's NED frame (x north, y east, z down) and converted
# into our Fig. 2 frame (X forward, Y left, Z up) by (x, y) -> (x, -y), so this is lido_rows.yaml mirrored,
# y -> -y. Five 25 m tree lines 2.7 m apart, four aisles; the robot starts at the origin heading +X in the first
# aisle and follows lido_field_serpentine.csv, turning right at the far headland.
name: lido_field_rows
description: LIDO (Laimburg) test site of the field experiments, no obstacles, printed frame read as NED (y -> -y).
tree_rows:
  - [0, 1.35, 25, 1.35]
  - [0, -1.35, 25, -1.35]
  - [0, -4.05, 25, -4.05]
  - [0, -6.75, 25, -6.75]
  - [0, -9.45, 25, -9.45]
aisle_centres: [0, -2.7, -5.4, -8.1]
reference: lido_field_serpentine.csv
