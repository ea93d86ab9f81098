# Unit tests of the paper's laws (blocks/*: pure functions). Suite names start with "laws_" so that
# `ctest -R laws` selects them; they also carry the label "laws" (`ctest -L laws`).
trellis_test(laws_tests
  SOURCES
    angles_test.cpp
    params_test.cpp
    tracking_test.cpp
    lambda_test.cpp
    cbf_test.cpp
    joystick_blend_test.cpp
    stick_model_test.cpp
    time_scaling_test.cpp
    reference_test.cpp
    waypoint_csv_test.cpp
    closed_loop_test.cpp
    base_limiter_test.cpp
  LIBS trellis_laws
  LABELS laws)
