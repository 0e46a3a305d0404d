#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "memnav/control/barrier.hpp"
#include "memnav/control/stage.hpp"
#include "memnav/core/settings.hpp"
#include "memnav/mapping/occupancy_grid.hpp"

namespace memnav {
namespace {

std::string error_of(const GridConfig& config) {
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Settings, RangeEndsAreOpenOrClosedAndNeverNaN) {
  const Range r = Range().gt(0.0).le(1.0);
  EXPECT_FALSE(r.contains(0.0));
  EXPECT_TRUE(r.contains(1e-300));
  EXPECT_TRUE(r.contains(1.0));
  EXPECT_FALSE(r.contains(std::nextafter(1.0, 2.0)));
  EXPECT_FALSE(r.contains(std::nan("")));
  EXPECT_FALSE(Range().contains(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(r.text("m"), "(0, 1] m");
  EXPECT_EQ(Range().ge(-10.0).text(""), "[-10, inf)");
}

TEST(Settings, EveryGridKeyIsCheckedAgainstItsRangeAndNamedInTheError) {
  for (const auto& entry : GridConfig::settings().entries()) {
    if (!std::isfinite(entry.info.range.hi)) continue;
    GridConfig config;
    const double beyond = entry.info.range.hi + 1.0;
    std::visit(
        [&](auto m) {
          if constexpr (std::is_member_object_pointer_v<decltype(m)>) config.*m = beyond;
        },
        entry.member);
    const std::string why = error_of(config);
    EXPECT_EQ(why.rfind(entry.info.name() + " = ", 0), 0u) << entry.info.name() << ": " << why;
  }
}

TEST(Settings, RelationsNameTheKeyOfTheTable) {
  GridConfig config;
  config.z_min = 2.0;
  EXPECT_EQ(error_of(config), "grid.z_min = 2 is out of range: allowed < grid.z_max");
  EXPECT_EQ(GridConfig::settings().name(&GridConfig::l_thr), "grid.l_thr");
}

TEST(Settings, DefaultsComeFromTheStructAndKeysFromTheTable) {
  bool found = false;
  for (const auto& info : BarrierConfig::settings().describe()) {
    if (info.member == "robot_radius") {
      EXPECT_EQ(info.name(), "robot.radius");
      EXPECT_EQ(std::get<double>(info.default_value), BarrierConfig{}.robot_radius);
      found = true;
    }
    if (info.member == "form") {
      EXPECT_EQ(info.name(), "control.barrier");
      EXPECT_EQ(std::get<std::string>(info.default_value), "heading_bounded");
    }
  }
  EXPECT_TRUE(found);
}

TEST(Settings, StageParamsFollowTheFlatKeys) {
  StageConfig config;
  config.narrow_gain = 3.0;
  config.narrow_margin = 0.01;
  EXPECT_EQ(config.params(Stage::Narrow).gain, 3.0);
  EXPECT_EQ(config.params(Stage::Narrow).margin, 0.01);
  EXPECT_EQ(config.params(Stage::Dynamic).gain, config.dynamic_gain);
}

}  // namespace
}  // namespace memnav
