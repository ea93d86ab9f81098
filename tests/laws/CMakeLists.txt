# Unit tests of the paper's laws (blocks/*: pure functions). Suite names start with "laws_" so that
# `ctest -R laws` selects them; they also carry the label "laws" (`ctest -L laws`).
trellis_test(laws_tests
  SOURCES
    test_angles.cpp
    test_params.cpp
    test_tracking.cpp
    test_lambda.cpp
    test_cbf.cpp
    test_joystick_blend.cpp
    test_stick_model.cpp
    test_time_scaling.cpp
    test_reference.cpp
    test_waypoint_csv.cpp
    test_closed_loop.cpp
  LIBS trellis_laws
  LABELS laws)
