// Fuzz target: arbitrary field values (raw bytes read as doubles and floats: NaN, infinities, denormals, huge
// numbers) through the validation the DDS readers apply to every received sample
// (blocks/controller/failsafe/failsafe.h), and through the command gate and the joystick fail-safe. Promises
// checked: whatever an accepted sample carries is finite and within the limits it was checked against, and what
// the gate lets through is finite and within the command limits (zero when a stop is requested).
#include <array>
#include <cmath>
#include <numbers>

#include "blocks/controller/failsafe/failsafe.h"
#include "fuzz/fuzz_entries.h"
#include "fuzz/support.h"

namespace trellis::fuzz {
namespace {

namespace fs = failsafe;

bool within(double v, double limit) { return std::isfinite(v) && std::abs(v) <= limit; }

void pose(ByteReader& in) {
  std::array<double, 7> v{};
  for (double& x : v) x = in.take<double>();
  const fs::PoseLimits limits;
  fs::PlanarPose out;
  if (fs::check_pose(v[0], v[1], v[2], v[3], v[4], v[5], v[6], limits, out) == fs::Verdict::accepted) {
    require(within(out.x, limits.max_abs_xy) && within(out.y, limits.max_abs_xy), "pose x, y within limits");
    require(within(out.psi, std::numbers::pi + 1e-12), "pose heading finite and wrapped");
  }
}

void twist(ByteReader& in) {
  std::array<double, 6> v{};
  for (double& x : v) x = in.take<double>();
  const fs::TwistLimits limits;
  if (fs::check_twist(v, limits) == fs::Verdict::accepted) {
    require(fs::all_finite(std::span<const double>(v)), "an accepted twist is finite");
    require(within(v[0], limits.max_abs_u) && within(v[5], limits.max_abs_r), "twist u, r within limits");
  }
}

void stick(ByteReader& in) {
  const auto layout = in.take<std::uint8_t>();
  fs::StickAxes config;
  config.axis_u = layout & 7;
  config.axis_r = (layout >> 3) & 7;
  config.sign_u = (layout & 64) != 0 ? -1.0 : 1.0;
  config.sign_r = (layout & 128) != 0 ? -1.0 : 1.0;
  std::array<float, 8> axes{};
  const std::size_t count = in.take<std::uint8_t>() % (axes.size() + 1);  // Joy.axes may be short
  for (float& a : axes) a = in.take<float>();
  double u = 0.0, r = 0.0;
  if (fs::check_stick(std::span<const float>(axes.data(), count), config, u, r) == fs::Verdict::accepted) {
    require(within(u, 1.0) && within(r, 1.0), "stick axes finite in [-1, 1]");
  }
  const fs::StickDecision d =
      fs::stick_failsafe((layout & 1) != 0, u, r, in.take<double>(), in.take<double>(),
                         (layout & 2) != 0 ? fs::LinkLossAction::stop : fs::LinkLossAction::release);
  require(std::isfinite(d.u_joy) && std::isfinite(d.r_joy), "the fail-safe's stick reading is finite");
}

void obstacle(ByteReader& in) {
  std::array<double, 5> v{};
  for (double& x : v) x = in.take<double>();
  const fs::ObstacleLimits limits;
  if (fs::check_obstacle(v[0], v[1], v[2], v[3], v[4], limits) == fs::Verdict::accepted) {
    require(within(v[0], limits.max_abs_xy) && within(v[1], limits.max_abs_xy), "obstacle position in limits");
    require(within(v[2], limits.max_speed) && within(v[3], limits.max_speed), "obstacle speed in limits");
    require(within(v[4], limits.max_radius) && v[4] >= 0.0, "obstacle radius in limits");
  }
}

void force_feedback(ByteReader& in) {
  std::array<double, 4> v{};
  for (double& x : v) x = in.take<double>();
  if (fs::check_force_feedback(v[0], v[1], v[2], v[3]) == fs::Verdict::accepted) {
    require(within(v[0], 1.05) && within(v[1], 1.05), "force-feedback target within tolerance");
    require(std::isfinite(v[2]) && v[2] >= 0.0 && std::isfinite(v[3]) && v[3] >= 0.0, "stiffness finite, >= 0");
  }
}

void delay(ByteReader& in) {
  const double stamp = in.take<double>(), now = in.take<double>(), max_delay = in.take<double>();
  fs::check_delay(stamp, now, max_delay);
  fs::is_fresh(fs::sample_age(true, now, stamp), max_delay);
}

void gate(ByteReader& in) {
  std::array<double, 4> stop{};
  for (double& s : stop) s = in.take<double>();
  const std::uint32_t reasons = fs::stop_mask(stop);
  const double u = in.take<double>(), r = in.take<double>();
  const fs::CommandLimits limits;
  const fs::GateResult g = fs::gate_command(u, r, reasons, limits);
  require(within(g.u, limits.max_abs_u) && within(g.r, limits.max_abs_r), "gated command finite within limits");
  if (reasons != 0) require(g.u == 0.0 && g.r == 0.0 && g.stopped, "a stop request gives a zero command");
}

}  // namespace

int fuzz_failsafe(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  // The first byte orders the checks, so that every one of them sees the bytes that matter most to it.
  const auto first = in.take<std::uint8_t>();
  void (*const checks[])(ByteReader&) = {pose, twist, stick, obstacle, force_feedback, delay, gate};
  constexpr std::size_t n = std::size(checks);
  for (std::size_t i = 0; i < n; ++i) checks[(i + first) % n](in);
  return 0;
}

}  // namespace trellis::fuzz
