#include "memnav/perception/people_perception.hpp"

#include <chrono>
#include <limits>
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
  if (lags.size() > 0) {
    at_stamp_ = people_to_stamp(points, sensor_to_world, lags, stamp);
  } else {
    at_stamp_.resize(0, 3);
  }
  const PointsXYZ& seen = lags.size() > 0 ? at_stamp_ : points;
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
  const Eigen::Matrix3d R = sensor_to_world.topLeftCorner<3, 3>();
  const Vec3 t = sensor_to_world.topRightCorner<3, 1>();
  const double since_tracks = stamp - tracker_.stamp();
  const double reach = detector_.config().cluster_tolerance;
  // The box every track's disc, grown by `reach`, covers over the sweep: the returns
  // outside it belong to no one.
  const double longest_lag = lags.maxCoeff();
  Eigen::Array2d lo = Eigen::Array2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Track& track : tracks) {
    const double grown = track.radius + reach;
    for (const double lag : {0.0, longest_lag}) {
      const Eigen::Array2d at = (track.position + (since_tracks - lag) * track.velocity).array();
      lo = lo.min(at - grown), hi = hi.max(at + grown);
    }
  }
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const Vec3 p = points.row(i).transpose();
    if (!p.allFinite()) continue;
    const Vec2 xy = (R * p + t).head<2>();
    if ((xy.array() < lo).any() || (xy.array() > hi).any()) continue;
    const Track* nearest = nullptr;
    double nearest_gap = reach;
    for (const Track& track : tracks) {
      // Where the person was when this return was taken.
      const Vec2 then = track.position + (since_tracks - lags[i]) * track.velocity;
      const double gap = (xy - then).norm() - track.radius;
      if (gap < nearest_gap) nearest = &track, nearest_gap = gap;
    }
    if (nearest == nullptr) continue;
    const Vec3 shift(lags[i] * nearest->velocity.x(), lags[i] * nearest->velocity.y(), 0.0);
    out.row(i) = (p + R.transpose() * shift).transpose();
  }
  return out;
}

}  // namespace memnav
