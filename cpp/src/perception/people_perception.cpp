#include "memnav/perception/people_perception.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace memnav {

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

PeoplePerception::PeoplePerception(const LidarDetectorConfig& lidar, const CrossCheckConfig& cross_check,
                                   const TrackerConfig& tracker)
    : detector_(lidar, tracker.max_speed), validator_(cross_check), tracker_(tracker) {}

Tracks PeoplePerception::update(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                                const std::vector<PinholeCamera>& cameras, const std::vector<InstanceMask>& masks,
                                double stamp, const Eigen::VectorXd& lags) {
  auto t0 = std::chrono::steady_clock::now();
  const PointsXYZ moved = lags.size() > 0 ? people_to_stamp(points, sensor_to_world, lags, stamp) : PointsXYZ();
  const PointsXYZ& seen = lags.size() > 0 ? moved : points;
  const LidarDetections& lidar = detector_.detect(seen, sensor_to_world, lags);
  timing_.lidar_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  cross_check_ = validator_.run(seen, sensor_to_world, lidar, cameras, masks);
  timing_.cross_check_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  Tracks out = tracker_.update(cross_check_.detections, stamp);
  timing_.tracker_ms = ms_since(t0);
  return out;
}

PointsXYZ PeoplePerception::people_to_stamp(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                                            const Eigen::VectorXd& lags, double stamp) const {
  if (lags.size() != points.rows()) {
    throw std::invalid_argument("PeoplePerception: " + std::to_string(lags.size()) + " lags for " +
                                std::to_string(points.rows()) + " points");
  }
  PointsXYZ out = points;
  const Tracks tracks = tracker_.published();
  if (tracks.empty() || points.rows() == 0) return out;
  const LidarDetectorConfig& band = detector_.config();
  const Eigen::Matrix3d R = sensor_to_world.topLeftCorner<3, 3>();
  const Vec3 t = sensor_to_world.topRightCorner<3, 1>();
  const double since_tracks = stamp - tracker_.stamp();
  const double reach = band.cluster_tolerance;
  // Only the LiDAR branch and the cross-check read these points, and only those in its
  // band (a return moves by at most the fastest track's speed times the longest lag).
  const double longest_lag = lags.maxCoeff();
  double fastest = 0.0;
  for (const Track& track : tracks) fastest = std::max(fastest, track.velocity.norm());
  const double range = band.max_range + fastest * longest_lag;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec3 p = points.row(i).transpose();
    if (!p.allFinite()) continue;
    const Vec3 w = R * p + t;
    if (w.z() < band.z_min || w.z() > band.z_max || (w.head<2>() - t.head<2>()).norm() > range) continue;
    const Track* nearest = nullptr;
    double nearest_gap = reach;
    for (const Track& track : tracks) {
      // Where the person was when this return was taken.
      const Vec2 then = track.position + (since_tracks - lags[i]) * track.velocity;
      const double gap = (w.head<2>() - then).norm() - track.radius;
      if (gap < nearest_gap) nearest = &track, nearest_gap = gap;
    }
    if (nearest == nullptr) continue;
    const Vec3 shift(lags[i] * nearest->velocity.x(), lags[i] * nearest->velocity.y(), 0.0);
    out.row(i) = (p + R.transpose() * shift).transpose();
  }
  return out;
}

}  // namespace memnav
