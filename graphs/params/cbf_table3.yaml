# The CBF as Table III and the block defaults have it (K 0.08 1/s, C 0.01; D10: k_cbf 1, r_max 1 rad/s; D7:
# rate_fraction 0.5), in place of the orchard tuning of the experiment graphs (K 1, C 0.2, k_cbf 4, r_max 0.5,
# rate_fraction 0.8; docs/paper.md, "Experiments", X2). For comparison:
#   trellis run graphs/exp7.yaml -p graphs/params/cbf_table3.yaml -o out/exp7_table3
# (the turn side stays the graph's). With these values the avoidance starts 4.7 m before a cone and keeps about
# 1 m outside its safe circle, which in the 2.7 m aisles takes the robot across the tree lines.
controller/cbf:
  K: 0.08
  C: 0.01
  k_cbf: 1.0
  r_max: 1.0
  rate_fraction: 0.5
