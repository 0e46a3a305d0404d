// libFuzzer target: fitting a GPDF to arbitrary points and querying it. A fit is refused
// with std::invalid_argument or succeeds; a fitted field gives a finite distance and a
// finite gradient at every finite query within the map's scale.
#include <cmath>
#include <memory>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "memnav/field/gpdf.hpp"

using memnav::fuzz::FuzzInput;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  memnav::GpdfConfig config;
  config.length_scale = in.within(0.05, 1.0);
  config.noise = in.flag() ? 1e-6 : in.within(0.0, 0.01);
  const int n = in.integer(0, 120);
  memnav::PointsXY points(n, 2);
  const double spread = in.flag() ? 3.0 : 300.0;
  for (int i = 0; i < n; ++i) points.row(i) = memnav::Vec2(in.value(-spread, spread), in.value(-spread, spread));
  std::unique_ptr<memnav::Gpdf> field;
  try {
    field = std::make_unique<memnav::Gpdf>(points, config);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (int k = 0; k < 8 && !in.exhausted(); ++k) {
    const memnav::Vec2 q(in.within(-2.0 * spread, 2.0 * spread), in.within(-2.0 * spread, 2.0 * spread));
    const memnav::FieldValue v = field->evaluate(q);
    if (!std::isfinite(v.distance) || !v.gradient.allFinite()) {
      memnav::fuzz::violated("a fitted GPDF gave a distance or gradient that is not finite at a finite query");
    }
    if (!std::isfinite(field->distance(q))) memnav::fuzz::violated("Gpdf::distance is not finite at a finite query");
  }
  return 0;
}
