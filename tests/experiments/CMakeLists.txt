# Scenario tests of the paper's experiments: the real graphs/exp*.yaml files, run as `trellis run` runs them
# (runtime/run.h: run_simulation), and the paper's claims asserted on their logs and metrics.
trellis_test(experiment_tests SOURCES experiments_test.cpp LIBS trellis_runtime trellis_blocks LABELS experiments)
