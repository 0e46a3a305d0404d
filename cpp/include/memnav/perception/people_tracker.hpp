#pragma once
// Tracks of people from per-scan detections: a constant-velocity Kalman filter per person,
// detections assigned to tracks by an optimal assignment (optimal_assignment) inside a
// Mahalanobis gate. A track is born tentative from an unassigned detection; its second
// detection sets the velocity, the difference of the two positions over their interval
// (the tracker the paper cites starts every track at rest and is late on every person
// that walks); from `confirm_hits` detections on it is published. A track not detected
// for `max_coast`, or for longer than it had been seen, is dropped.

#include <Eigen/Core>
#include <vector>

#include "memnav/core/settings.hpp"
#include "memnav/core/types.hpp"
#include "memnav/perception/cross_validation.hpp"

namespace memnav {

struct TrackerConfig {
  double measurement_std = 0.1;
  double accel_std = 2.0;
  double gate = 3.5;
  double gate_distance = 1.0;
  double max_speed = 2.5;
  int confirm_hits = 2;
  double max_coast = 1.0;
  double radius_gain = 0.2;
  static const Settings<TrackerConfig>& settings();
  void validate() const { settings().check(*this); }
};

inline const Settings<TrackerConfig>& TrackerConfig::settings() {
  static const auto table = Settings<TrackerConfig>("perception", "TrackerConfig")
      .real(MEMNAV_MEMBER(TrackerConfig, measurement_std), "m", Range().gt(0.0).le(5.0), "detection position noise")
      .real(MEMNAV_MEMBER(TrackerConfig, accel_std), "m/s^2", Range().gt(0.0).le(50.0),
            "white-acceleration process noise of the constant-velocity model")
      .real(MEMNAV_MEMBER(TrackerConfig, gate), "sigma", Range().gt(0.0).le(100.0), "Mahalanobis association gate")
      .real(MEMNAV_MEMBER(TrackerConfig, gate_distance), "m", Range().gt(0.0).le(20.0), "and never farther than this")
      .real(MEMNAV_MEMBER(TrackerConfig, max_speed), "m/s", Range().gt(0.0).le(20.0),
            "fastest person, for a track's second detection")
      .integer(MEMNAV_MEMBER(TrackerConfig, confirm_hits), "", Range().ge(1).le(100), "detections before a track is published")
      .real(MEMNAV_MEMBER(TrackerConfig, max_coast), "s", Range().ge(0.0).le(10.0),
            "a track undetected this long, or longer than it had been seen, is dropped")
      .real(MEMNAV_MEMBER(TrackerConfig, radius_gain), "", Range().gt(0.0).le(1.0),
            "smoothing of a track's radius per detection");
  return table;
}

/// A track as published, with its bookkeeping.
struct PersonTrack {
  Track track;                     ///< id, position, velocity, radius at the last update
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();  ///< of (x, y, vx, vy)
  int hits = 0;
  double first_seen = 0.0, last_seen = 0.0;  ///< [s]
};

class PeopleTracker {
 public:
  explicit PeopleTracker(const TrackerConfig& config = TrackerConfig{});
  const TrackerConfig& config() const { return config_; }

  /// Predicts every track to `stamp` [s], assigns the detections, updates, births and
  /// drops tracks, and returns the published ones. Throws std::invalid_argument for a
  /// stamp older than the last one.
  Tracks update(const std::vector<Detection>& detections, double stamp);
  /// The published tracks (confirmed, not dropped) at the last update.
  Tracks published() const;
  const std::vector<PersonTrack>& all() const { return tracks_; }
  /// The stamp of the last update [s], where every track's position is; 0 before the first.
  double stamp() const { return stamp_; }
  void reset();

 private:
  void predict(PersonTrack& t, double dt) const;
  void correct(PersonTrack& t, const Vec2& z) const;
  Eigen::MatrixXd gated_costs(const std::vector<Detection>& detections, double stamp) const;
  void add_detection(PersonTrack& t, const Detection& det, double stamp) const;
  void initialise_velocity(PersonTrack& t, const Vec2& z, double stamp) const;
  void drop_lost_tracks(double stamp);
  void start_track(const Detection& det, double stamp);

  TrackerConfig config_;
  std::vector<PersonTrack> tracks_;
  double stamp_ = 0.0;
  bool started_ = false;
  int next_id_ = 0;
};

}  // namespace memnav
