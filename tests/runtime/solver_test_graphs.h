#pragma once
// Graphs that several solver tests integrate (tests/runtime/scheduler_test.cpp, erk_solver_test.cpp).

namespace trellis::testing {

// A unicycle driven by a smoothly varying surge and yaw-rate command, integrated by a tight CVODE (the
// reference the other solvers are compared with; --set solver.type=... switches it).
inline constexpr const char* kSmoothlyVaryingCommandGraph = R"(
clock: {base_period: 0.01, duration: 30}
solver: {type: cvode, rtol: 1.0e-11, atol: 1.0e-13}
blocks:
  surge: {type: sources.sine, sample_time: continuous, params: {amplitude: [0.5], frequency: [0.05], bias: [1.0]}}
  turn: {type: sources.sine, sample_time: continuous, params: {amplitude: [0.4], frequency: [0.03]}}
  command: {type: math.mux, params: {widths: [1, 1]}}
  robot: {type: plant.unicycle}
wires:
  - surge.y -> command.u1
  - turn.y -> command.u2
  - command.y -> robot.u
)";

}  // namespace trellis::testing
