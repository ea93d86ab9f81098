# An open field (Exp 1 and 3: "open field", docs/paper.md, "The orchard"): no tree rows and no obstacles, so
# monitor.tree_rows reports clearance +inf (null in metrics.json) and 0 crossings.
name: open_field
description: An open field, no tree rows, no obstacles.
tree_rows: []
