#include "memnav/field/field_set.hpp"

#include <cmath>
#include <unordered_map>

#include "memnav/core/point_sets.hpp"

namespace memnav {

void FieldSetConfig::validate() const {
  gpdf.validate();
  settings().check(*this);
}

namespace {

double extent(const PointsXY& points) {
  if (points.rows() == 0) return 0.0;
  return (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
}

// The entry's training points and their bounding box, which the controller's tests of
// which clusters come near which read every cycle.
void set_points(FieldEntry& e, const PointsXY& points) {
  e.points = points;
  if (points.rows() == 0) return;
  e.points_lo = points.colwise().minCoeff().transpose();
  e.points_hi = points.colwise().maxCoeff().transpose();
}

}  // namespace

FieldSet FieldSet::from_scene(const Scene& scene, const Tracks& tracks, const FieldSetConfig& config,
                              const FieldSet* previous) {
  config.validate();
  FieldSet out;
  std::unordered_map<std::uint64_t, std::shared_ptr<const DistanceField>> cache;
  if (previous) {
    for (const FieldEntry& e : previous->entries_) {
      if (!e.is_circle) cache.emplace(e.boundary_hash, e.field);
    }
  }
  auto gpdf_entry = [&](const ObstacleSet& set, FieldKind kind, int id, const Vec2& velocity) {
    FieldEntry e;
    e.kind = kind;
    e.id = id;
    e.velocity = velocity;
    set_points(e, set.points);
    e.boundary_length = set.boundary_length;
    e.boundary_hash = set.boundary_hash;
    const auto hit = cache.find(set.boundary_hash);
    if (hit != cache.end()) {
      e.field = hit->second;
      ++out.stats_.reused;
    } else {
      e.field = std::make_shared<Gpdf>(set.points, config.gpdf);
      ++out.stats_.fitted;
    }
    out.entries_.push_back(std::move(e));
  };

  for (const ObstacleSet& set : scene.environment) gpdf_entry(set, FieldKind::Environment, set.cluster, Vec2::Zero());

  std::unordered_map<int, const ObstacleSet*> large_dynamic;
  for (const ObstacleSet& set : scene.dynamic) {
    if (extent(set.boundary) >= config.min_gpdf_extent) large_dynamic.emplace(set.track_id, &set);
  }
  for (const Track& track : tracks) {
    const auto large = large_dynamic.find(track.id);
    if (large != large_dynamic.end()) {
      gpdf_entry(*large->second, FieldKind::Dynamic, track.id, track.velocity);
      continue;
    }
    out.add_circle(track);
  }
  return out;
}

void FieldSet::add_gpdf(FieldKind kind, int id, const PointsXY& points, double boundary_length, const Vec2& velocity,
                        const GpdfConfig& config) {
  FieldEntry e;
  e.kind = kind;
  e.id = id;
  e.velocity = velocity;
  set_points(e, points);
  e.boundary_length = boundary_length;
  e.boundary_hash = hash_points(points);
  e.field = std::make_shared<Gpdf>(points, config);
  ++stats_.fitted;
  entries_.push_back(std::move(e));
}

void FieldSet::add_circle(const Track& track) {
  FieldEntry e;
  e.kind = FieldKind::Dynamic;
  e.id = track.id;
  e.velocity = track.velocity;
  e.is_circle = true;
  e.center = track.position;
  e.radius = track.radius;
  e.boundary_length = 2.0 * M_PI * track.radius;
  e.field = std::make_shared<CircleField>(track.position, track.radius);
  ++stats_.circles;
  entries_.push_back(std::move(e));
}

FieldSet FieldSet::advanced(double dt) const {
  FieldSet out;
  out.stats_ = stats_;
  out.entries_.reserve(entries_.size());
  for (const FieldEntry& e : entries_) {
    if (!e.is_circle) {
      out.entries_.push_back(e);
      continue;
    }
    FieldEntry moved = e;
    moved.center = e.center + dt * e.velocity;
    moved.field = std::make_shared<CircleField>(moved.center, e.radius);
    out.entries_.push_back(std::move(moved));
  }
  return out;
}

}  // namespace memnav
