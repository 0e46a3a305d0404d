#pragma once
// The distance fields of one perception cycle (paper Sec. III-D, distance field learning).

#include <cstdint>
#include <memory>
#include <vector>

#include "memnav/field/circle_field.hpp"
#include "memnav/field/gpdf.hpp"
#include "memnav/scene/scene_extractor.hpp"

namespace memnav {

enum class FieldKind { Environment, Dynamic };

struct FieldSetConfig {
  GpdfConfig gpdf;
  double min_gpdf_extent = 1.0;
  /// This struct's own keys; gpdf has its own.
  static const Settings<FieldSetConfig>& settings();
  void validate() const;
};

inline const Settings<FieldSetConfig>& FieldSetConfig::settings() {
  static const auto table = Settings<FieldSetConfig>("fields", "FieldSetConfig")
      .real(MEMNAV_MEMBER(FieldSetConfig, min_gpdf_extent), "m", Range().ge(0.0).le(100.0),
            "a dynamic set whose bounding-box diagonal is at least this gets a GPDF; smaller tracks (people) are "
            "circles");
  return table;
}

/// One obstacle's field and what the controller needs to know about it.
struct FieldEntry {
  FieldKind kind = FieldKind::Environment;
  int id = -1;                        ///< environment: scene cluster; dynamic: track id
  Vec2 velocity = Vec2::Zero();       ///< [m/s]; zero for the environment
  std::shared_ptr<const DistanceField> field;
  bool is_circle = false;
  PointsXY points;                    ///< GPDF training points [m] (empty for circles)
  Vec2 points_lo = Vec2::Zero();      ///< lower corner of the points' bounding box [m] (circles: zero)
  Vec2 points_hi = Vec2::Zero();      ///< upper corner [m]
  Vec2 center = Vec2::Zero();         ///< circles [m]
  double radius = 0.0;                ///< circles [m]
  double boundary_length = 0.0;       ///< [m]; 2 pi r for circles
  std::uint64_t boundary_hash = 0;    ///< scene hash of the set (0 for circles)
};

struct FieldSetStats {
  std::size_t fitted = 0;   ///< GPDFs fitted this cycle
  std::size_t reused = 0;   ///< GPDFs taken unchanged from the previous cycle
  std::size_t circles = 0;
};

class FieldSet {
 public:
  FieldSet() = default;

  /// One GPDF per environment set, one per dynamic set at least `min_gpdf_extent` across,
  /// and one circle per remaining track. A set whose boundary hash matches a GPDF of
  /// `previous` reuses that fit instead of refitting.
  static FieldSet from_scene(const Scene& scene, const Tracks& tracks, const FieldSetConfig& config,
                             const FieldSet* previous = nullptr);

  /// Fits and appends a GPDF of `points` [m]; `boundary_length` [m] sets the guidance step.
  void add_gpdf(FieldKind kind, int id, const PointsXY& points, double boundary_length, const Vec2& velocity,
                const GpdfConfig& config);
  /// Appends the circle of a track (dynamic).
  void add_circle(const Track& track);

  /// The set `dt` seconds later: circles moved along their velocity (people between a
  /// scan and the control step). GPDF entries, environment and dynamic, stay: refitting
  /// a moved dynamic GPDF is left to the next scan.
  FieldSet advanced(double dt) const;

  const std::vector<FieldEntry>& entries() const { return entries_; }
  std::vector<FieldEntry>& entries() { return entries_; }
  const FieldSetStats& stats() const { return stats_; }
  std::size_t size() const { return entries_.size(); }

 private:
  std::vector<FieldEntry> entries_;
  FieldSetStats stats_;
};

}  // namespace memnav
