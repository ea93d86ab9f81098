# The safety filter after the blend (blocks/controller/safety/filter*, docs/safety.md): its barriers against finite
# differences and one-tick simulations, its QP against a brute-force grid, the guarantee in closed loop on seeded
# random scenes. Label "safety" (`ctest -L safety`).
trellis_test(safety_filter_tests
  SOURCES filter_barriers_test.cpp filter_qp_test.cpp filter_closed_loop_test.cpp
  LIBS trellis_laws
  LABELS safety)

