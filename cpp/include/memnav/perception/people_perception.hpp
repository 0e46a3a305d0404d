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
  /// images (empty `cameras`: LiDAR only). Returns the published tracks (world frame).
  Tracks update(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                const std::vector<PinholeCamera>& cameras, const std::vector<InstanceMask>& masks, double stamp);

  const LidarDetections& lidar() const { return detector_.last(); }
  const CrossCheckResult& cross_check() const { return cross_check_; }
  const PeopleTracker& tracker() const { return tracker_; }
  const PeoplePerceptionTiming& timing() const { return timing_; }
  void reset() { tracker_.reset(); }

 private:
  LidarDetector detector_;
  CrossValidator validator_;
  PeopleTracker tracker_;
  CrossCheckResult cross_check_;
  PeoplePerceptionTiming timing_;
};

}  // namespace memnav
