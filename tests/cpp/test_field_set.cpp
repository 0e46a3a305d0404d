#include <gtest/gtest.h>

#include "memnav/field/field_set.hpp"

namespace memnav {
namespace {

void fill_box(OccupancyGrid& grid, double x0, double y0, double x1, double y1) {
  const Eigen::Vector2i a = grid.cell_of({x0, y0});
  const Eigen::Vector2i b = grid.cell_of({x1, y1});
  for (int cy = a.y(); cy <= b.y(); ++cy)
    for (int cx = a.x(); cx <= b.x(); ++cx) grid.set_logodds(cx, cy, 3.0f);
}

TEST(FieldSet, FromSceneBuildsGpdfsCirclesAndReusesUnchangedFits) {
  OccupancyGrid grid;
  fill_box(grid, -3.0, 1.0, 3.0, 1.1);    // a wall
  fill_box(grid, 1.5, -2.0, 2.0, -1.5);   // a box
  fill_box(grid, -2.0, -1.7, -1.7, -1.4); // a person-sized blob, tracked
  fill_box(grid, -3.2, -3.05, -2.3, -2.75); // a cart, tracked: its own GPDF
  SceneConfig scene_config;
  scene_config.r_dyn = 0.6;  // the whole cart lies within r_dyn of its track
  SceneExtractor extractor(scene_config);
  const Tracks tracks = {Track{4, {-1.85, -1.55}, {0.5, 0.0}, 0.3}, Track{9, {-2.75, -2.9}, {0.0, 0.2}, 0.5},
                         Track{12, {0.0, -3.0}, {0.0, 1.0}, 0.25}};  // the last one is not in the grid
  const Scene scene = extractor.extract(grid, {0.0, 0.0}, tracks);
  FieldSetConfig config;
  config.min_gpdf_extent = 0.8;  // the cart is 0.9 m long, the person 0.3 m
  const FieldSet fields = FieldSet::from_scene(scene, tracks, config);
  int environment = 0, dynamic_gpdf = 0, circles = 0;
  for (const FieldEntry& e : fields.entries()) {
    ASSERT_TRUE(e.field);
    if (e.kind == FieldKind::Environment) {
      ++environment;
      EXPECT_FALSE(e.is_circle);
      EXPECT_EQ(e.velocity, Vec2::Zero());
      EXPECT_GT(e.boundary_length, 1.0);
      EXPECT_EQ(e.points.rows(), extractor.config().n_s);
    } else if (e.is_circle) {
      ++circles;
      EXPECT_TRUE(e.id == 4 || e.id == 12);
      EXPECT_NEAR(e.field->distance(e.center + Vec2(e.radius + 1.0, 0.0)), 1.0, 1e-12);
    } else {
      ++dynamic_gpdf;
      EXPECT_EQ(e.id, 9);
      EXPECT_EQ(e.velocity, Vec2(0.0, 0.2));
    }
  }
  EXPECT_EQ(environment, 2);
  EXPECT_EQ(dynamic_gpdf, 1);
  EXPECT_EQ(circles, 2);
  EXPECT_EQ(fields.stats().fitted, 3u);

  // Same grid next cycle: every GPDF is reused. Change the box: only it is refitted.
  const FieldSet again = FieldSet::from_scene(extractor.extract(grid, {0.0, 0.0}, tracks), tracks, config, &fields);
  EXPECT_EQ(again.stats().fitted, 0u);
  EXPECT_EQ(again.stats().reused, 3u);
  fill_box(grid, 2.0, -2.0, 2.2, -1.5);
  const FieldSet changed = FieldSet::from_scene(extractor.extract(grid, {0.0, 0.0}, tracks), tracks, config, &again);
  EXPECT_EQ(changed.stats().fitted, 1u);
  EXPECT_EQ(changed.stats().reused, 2u);
}

}  // namespace
}  // namespace memnav
