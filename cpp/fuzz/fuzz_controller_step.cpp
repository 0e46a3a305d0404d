// libFuzzer target: the MCBF-QP controller's step over a few cycles with arbitrary states,
// goals, last commands and fields (people as circles, walls as GPDFs). A step is refused
// with std::invalid_argument or gives a finite command within the robot's velocity limits,
// to the QP's feasibility tolerance (qp.feasibility_tol, 1e-6): an accepted answer meets its
// bounds to that, as it meets its rows (the fuzzer found ProxQP 2.4e-9 rad/s past omega_max).
#include <cmath>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "memnav/control/mcbf_controller.hpp"
#include "memnav/field/field_set.hpp"

using memnav::fuzz::FuzzInput;

namespace {

memnav::FieldSet fields_of(FuzzInput& in) {
  memnav::FieldSet fields;
  const int people = in.integer(0, 5);
  for (int k = 0; k < people; ++k) {
    memnav::Track t;
    t.id = k;
    t.position = memnav::Vec2(in.value(-6.0, 6.0), in.value(-6.0, 6.0));
    t.velocity = memnav::Vec2(in.value(-1.6, 1.6), in.value(-1.6, 1.6));
    t.radius = in.within(0.1, 0.5);
    try {
      fields.add_circle(t);
    } catch (const std::invalid_argument&) {
    }
  }
  const int walls = in.integer(0, 2);
  for (int k = 0; k < walls; ++k) {
    const int n = in.integer(1, 24);
    memnav::PointsXY points(n, 2);
    const memnav::Vec2 start(in.value(-6.0, 6.0), in.value(-6.0, 6.0));
    const memnav::Vec2 step(in.within(-0.2, 0.2), in.within(-0.2, 0.2));
    for (int i = 0; i < n; ++i) points.row(i) = start + i * step + memnav::Vec2(in.within(-0.05, 0.05), 0.0);
    try {
      fields.add_gpdf(memnav::FieldKind::Environment, 100 + k, points, (n - 1) * step.norm(), memnav::Vec2::Zero(),
                      memnav::GpdfConfig{});
    } catch (const std::invalid_argument&) {
    }
  }
  return fields;
}

memnav::ControllerConfig config_of(FuzzInput& in) {
  memnav::ControllerConfig config;
  config.preview.enabled = in.flag();
  config.preview.evasion = in.flag();
  config.use_stages = in.byte() % 4 != 0;
  config.use_modulation = in.byte() % 4 != 0;
  return config;
}

void check(const memnav::Command& u, const memnav::ControllerConfig& config) {
  const memnav::UnicycleLimits& limits = config.limits;
  const double tol = config.qp.feasibility_tol;
  if (!std::isfinite(u.v) || !std::isfinite(u.omega)) memnav::fuzz::violated("a command is not finite");
  if (u.v < limits.v_min - tol || u.v > limits.v_max + tol || std::abs(u.omega) > limits.omega_max + tol) {
    memnav::fuzz::violated("a command leaves the robot's velocity limits");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const memnav::ControllerConfig config = config_of(in);
  memnav::McbfController controller(config);
  memnav::UnicycleState s{in.value(-8.0, 8.0), in.value(-8.0, 8.0), in.value(-4.0, 4.0)};
  memnav::Command last{in.value(config.limits.v_min, config.limits.v_max),
                       in.value(-config.limits.omega_max, config.limits.omega_max)};
  const memnav::Vec2 goal(in.value(-10.0, 10.0), in.value(-10.0, 10.0));
  const memnav::FieldSet fields = fields_of(in);
  const int steps = in.integer(1, 6);
  for (int k = 0; k < steps; ++k) {
    memnav::Command u;
    try {
      u = controller.step(s, last, goal, fields.advanced(config.dt * k)).command;
    } catch (const std::invalid_argument&) {
      return 0;
    }
    check(u, config);
    s = memnav::unicycle_step(s, u, config.dt);
    last = u;
  }
  return 0;
}
