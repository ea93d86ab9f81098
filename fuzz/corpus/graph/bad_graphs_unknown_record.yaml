# A plot names a record the obstacle list does not have: the error lists the records there are.
clock: {base_period: 0.01, duration: 1}
blocks:
  obstacles:
    type: world.obstacles
    params: {static: [[4, 0, 0.6]], moving: [[0, 3, 1, 0, 0.5, 0]]}
plots:
  - file: o.png
    panels:
      - series:
          - {x: "obstacles.obstacles[moving0].x", y: "obstacles.obstacles[moving1].y"}
