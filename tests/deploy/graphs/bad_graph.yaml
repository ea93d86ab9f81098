# Fails its checks (unknown block type): the launcher must report the child's exit status 2.
name: bad_graph
clock: {base_period: 0.01, duration: forever}
blocks:
  nothing:
    type: no.such_block
