# The LIDO orchard with the obstacles of Exp 2A (Sec. VI-A5): Obs1 moved to the end of the first row (27, 1.8),
# Obs2 and Obs3 as in the field set, and two moving obstacles. docs/paper.md, "The orchard", for the two
# readings: moving obstacle 1 printed "from (0, 5)" is taken as (5, 0), and moving obstacle 2 waits at
# (-10, 2.6) until t_start = 38 s so that the robot meets it head-on in the second aisle after Obs1.
name: lido_exp2a
description: LIDO test site with the Exp 2A obstacle set (two moving obstacles).
tree_rows:
  - [0, -1.35, 25, -1.35]
  - [0, 1.35, 25, 1.35]
  - [0, 4.05, 25, 4.05]
  - [0, 6.75, 25, 6.75]
  - [0, 9.45, 25, 9.45]
aisle_centres: [0, 2.7, 5.4, 8.1]
reference: lido_serpentine.csv
obstacles:
  - {name: Obs1, x: 27, y: 1.8, radius: 0.1, safe_radius: 0.6}    # far headland turn, 0.25 m inside the path
  - {name: Obs2, x: -1.2, y: 3.8, radius: 0.1, safe_radius: 0.6}  # near headland turn
  - {name: Obs3, x: 10, y: 7.7, radius: 0.1, safe_radius: 0.6}    # fourth aisle
moving_obstacles:
  - {name: Moving1, x: 5, y: 0, vx: 0.35, vy: 0, radius: 0.1, safe_radius: 0.6, t_start: 0}     # same direction
  - {name: Moving2, x: -10, y: 2.6, vx: 1.0, vy: 0, radius: 0.1, safe_radius: 0.6, t_start: 38} # towards the robot
