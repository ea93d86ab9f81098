# Scenario tests of the paper's experiments: the real graphs/exp*.yaml files, run as `trellis run` runs them
# (runtime/run.h: run_simulation), and the paper's claims asserted on their logs and metrics.
trellis_test(experiment_tests SOURCES experiments_test.cpp LIBS trellis_runtime trellis_blocks LABELS experiments)

# Exp 1A and 1B over the operator's delay, the tracker's gains and the remnant's seed: the shipped robustness
# campaigns run small through the CLI, every run passing every claim.
trellis_test(experiment_robustness_exp1_tests SOURCES robustness_exp1_test.cpp LABELS experiments)
target_compile_definitions(experiment_robustness_exp1_tests PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
add_dependencies(experiment_robustness_exp1_tests trellis)

# Small versions of the robustness campaigns (graphs/campaigns/robust_exp*.yaml) through the CLI.
trellis_test(robust_experiment_tests SOURCES robust_exp2_test.cpp LABELS experiments)
target_compile_definitions(robust_experiment_tests PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
add_dependencies(robust_experiment_tests trellis)

# The safety goal of issue 14 (graphs/campaigns/safety_*.yaml) on 300 scenarios per family, three shards each, with
# the safety filter. Disabled: the filter does not meet it yet (docs/safety.md, "Campaign evidence"); run with
# `build/tests/experiments/safety_campaign_tests --gtest_also_run_disabled_tests`. Enabled: the predicates it
# meets (limits, no row crossing), on 50 scenarios per family.
trellis_test(safety_campaign_tests SOURCES safety_campaigns_test.cpp LIBS yaml-cpp LABELS experiments)
target_compile_definitions(safety_campaign_tests PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
add_dependencies(safety_campaign_tests trellis)

# The regression graphs of the CBF's repairs (docs/paper.md D24, D25): each failure of the paper's law, run with the
# repaired law, with one repair off and with the law of D7-D9.
trellis_test(cbf_regression_tests SOURCES cbf_regressions_test.cpp LIBS trellis_runtime trellis_blocks LABELS experiments)
