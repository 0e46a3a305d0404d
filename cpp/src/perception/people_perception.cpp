#include "memnav/perception/people_perception.hpp"

#include <chrono>

namespace memnav {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

PeoplePerception::PeoplePerception(const LidarDetectorConfig& lidar, const CrossCheckConfig& cross_check,
                                   const TrackerConfig& tracker)
    : detector_(lidar), validator_(cross_check), tracker_(tracker) {}

Tracks PeoplePerception::update(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                                const std::vector<PinholeCamera>& cameras, const std::vector<InstanceMask>& masks,
                                double stamp) {
  auto t0 = std::chrono::steady_clock::now();
  const LidarDetections& lidar = detector_.detect(points, sensor_to_world);
  timing_.lidar_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  cross_check_ = validator_.run(points, sensor_to_world, lidar, cameras, masks);
  timing_.cross_check_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  Tracks out = tracker_.update(cross_check_.detections, stamp);
  timing_.tracker_ms = ms_since(t0);
  return out;
}

}  // namespace memnav
