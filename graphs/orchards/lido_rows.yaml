# The LIDO orchard of Sec. V-C without obstacles (Exp 1A, 1B, 3, 5, 6). docs/paper.md, "The orchard".
# Five 25 m tree lines 2.7 m apart (tree lines treated as lines), four aisles; the robot starts at the origin
# heading +X in the first aisle and follows lido_serpentine.csv.
name: lido_rows
description: LIDO (Laimburg) test site, five 25 m tree rows 2.7 m apart, no obstacles.
tree_rows:
  - [0, -1.35, 25, -1.35]
  - [0, 1.35, 25, 1.35]
  - [0, 4.05, 25, 4.05]
  - [0, 6.75, 25, 6.75]
  - [0, 9.45, 25, 9.45]
aisle_centres: [0, 2.7, 5.4, 8.1]
reference: lido_serpentine.csv
