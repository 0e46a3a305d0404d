#pragma once
// The whole people perception of one scan: LiDAR branch, projection into the cameras and
// the two cross-checks, then the tracker. One object per robot; it keeps the tracks.

#include <vector>

#include "memnav/perception/cross_validation.hpp"
#include "memnav/perception/lidar_detector.hpp"
#include "memnav/perception/people_tracker.hpp"

namespace memnav {

struct PeoplePerceptionTiming {
  double lidar_ms = 0.0, cross_check_ms = 0.0, tracker_ms = 0.0;
  double total_ms() const { return lidar_ms + cross_check_ms + tracker_ms; }
};

class PeoplePerception {
 public:
  PeoplePerception(const LidarDetectorConfig& lidar = LidarDetectorConfig{},
                   const CrossCheckConfig& cross_check = CrossCheckConfig{},
                   const TrackerConfig& tracker = TrackerConfig{});

  /// One scan (sensor frame [m], pose 4 x 4, `stamp` [s]) with the masks of the latest
  /// images (empty `cameras`: LiDAR only). `lags`: per point, how long before `stamp` it
  /// was taken [s] (a sweep de-skewed for the sensor's motion), or empty. With lags, the
  /// returns of each published track (those that would cluster with its disc where it was
  /// when they were taken) are moved along its velocity to `stamp` first, and the LiDAR
  /// branch fits a person across the sweep's seam by them (LidarDetector::detect).
  /// Returns the published tracks (world frame).
  Tracks update(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                const std::vector<PinholeCamera>& cameras, const std::vector<InstanceMask>& masks, double stamp,
                const Eigen::VectorXd& lags = Eigen::VectorXd());

  const LidarDetections& lidar() const { return detector_.last(); }
  const CrossCheckResult& cross_check() const { return cross_check_; }
  const PeopleTracker& tracker() const { return tracker_; }
  const PeoplePerceptionTiming& timing() const { return timing_; }
  /// The points the last update with lags read, the tracked people's returns moved to its
  /// stamp (people_to_stamp): what the memory should integrate too, where the tracks are.
  /// Empty after an update without lags.
  const PointsXYZ& points_at_stamp() const { return at_stamp_; }
  /// `points` (sensor frame, `sensor_to_world`) with the returns of the tracker's published
  /// tracks, at any height, moved to `stamp` [s] by their `lags` [s] (see update).
  PointsXYZ people_to_stamp(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                            const Eigen::VectorXd& lags, double stamp) const;
  void reset() { tracker_.reset(); }

 private:
  LidarDetector detector_;
  CrossValidator validator_;
  PeopleTracker tracker_;
  CrossCheckResult cross_check_;
  PeoplePerceptionTiming timing_;
  PointsXYZ at_stamp_;
};

}  // namespace memnav
