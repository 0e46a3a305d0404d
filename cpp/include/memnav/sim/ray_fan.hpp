#pragma once
// A vertical fan of rays: one origin, one horizontal direction, several elevations. The
// LiDAR casts one fan per bearing, a camera one per image column. Each ray's first hit
// among the floor (z = 0), the prisms of a PolygonWorld (within their height bands: a ray
// can pass over a low table or hit its top from above) and people (upright cylinders:
// a whole person, or a torso and two legs).

#include <cstdint>
#include <vector>

#include "memnav/sim/polygon_world.hpp"

namespace memnav {

/// A person, or one part of a person, seen by the sensors: an upright cylinder.
struct Cylinder {
  Vec2 center = Vec2::Zero();  ///< [m, world]
  double radius = 0.3;         ///< [m]
  double height = 1.7;         ///< top above the floor [m]
  int id = -1;
  double bottom = 0.0;         ///< above the floor [m]: a torso starts at the hips
};

enum class HitKind : std::uint8_t { Floor = 0, Static = 1, Person = 2, Nothing = 3 };

struct FanHit {
  double horizontal = 0.0;  ///< horizontal distance to the hit [m]
  HitKind kind = HitKind::Nothing;
  int object = -1;          ///< prism index (Static), person id (Person), else -1
};

/// Where the horizontal ray from `origin` along the unit direction `dir` runs through a
/// cylinder's disc: the horizontal distances [m] in and out, `in` clamped to 0 when the
/// origin lies inside. False when the ray misses the disc or it lies behind.
bool disc_span(const Cylinder& cylinder, const Vec2& origin, const Vec2& dir, double& in, double& out);

/// Casts the fan from `origin` at `height` [m] above the floor along the unit horizontal
/// direction `dir`; ray i rises by tan_elevation[i] per metre and ends at horizontal
/// distance horizontal_max[i]. Writes one FanHit per ray into `hits`.
void cast_fan(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& origin, double height,
              const Vec2& dir, const std::vector<double>& tan_elevation, const std::vector<double>& horizontal_max,
              std::vector<FanHit>& hits);

}  // namespace memnav
