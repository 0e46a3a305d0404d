#include "memnav/perception/people_tracker.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "memnav/perception/hungarian.hpp"

namespace memnav {

PeopleTracker::PeopleTracker(const TrackerConfig& config) : config_(config) { config_.validate(); }

void PeopleTracker::reset() {
  tracks_.clear();
  started_ = false;
  stamp_ = 0.0;
  next_id_ = 0;
}

void PeopleTracker::predict(PersonTrack& t, double dt) const {
  if (dt <= 0.0) return;
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  const double q = config_.accel_std * config_.accel_std;
  const double a = q * dt * dt * dt * dt / 4.0, b = q * dt * dt * dt / 2.0, c = q * dt * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = a;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = b;
  Q(2, 2) = Q(3, 3) = c;
  t.track.position += dt * t.track.velocity;
  t.covariance = F * t.covariance * F.transpose() + Q;
}

void PeopleTracker::correct(PersonTrack& t, const Vec2& z) const {
  const double r = config_.measurement_std * config_.measurement_std;
  const Eigen::Matrix2d S = t.covariance.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> K = t.covariance.leftCols<2>() * S.inverse();
  const Vec2 innovation = z - t.track.position;
  Eigen::Vector4d x;
  x << t.track.position, t.track.velocity;
  x += K * innovation;
  t.track.position = x.head<2>();
  t.track.velocity = x.tail<2>();
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H(0, 0) = H(1, 1) = 1.0;
  t.covariance = (Eigen::Matrix4d::Identity() - K * H) * t.covariance;
  t.covariance = 0.5 * (t.covariance + t.covariance.transpose());
}

namespace {
constexpr double kForbidden = 1e18;  // the cost of a pair outside the gate
}  // namespace

Tracks PeopleTracker::update(const std::vector<Detection>& detections, double stamp) {
  if (started_ && stamp < stamp_)
    throw std::invalid_argument("tracker stamp " + std::to_string(stamp) + " s is older than the last, " +
                                std::to_string(stamp_) + " s");
  const double dt = started_ ? stamp - stamp_ : 0.0;
  started_ = true;
  stamp_ = stamp;
  for (PersonTrack& t : tracks_)
    if (t.hits >= 2) predict(t, dt);
  const std::vector<int> assigned = optimal_assignment(gated_costs(detections, stamp), kForbidden);
  std::vector<char> used(detections.size(), 0);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (assigned[i] < 0) continue;
    const auto j = static_cast<std::size_t>(assigned[i]);
    used[j] = 1;
    add_detection(tracks_[i], detections[j], stamp);
  }
  drop_lost_tracks(stamp);
  for (std::size_t j = 0; j < detections.size(); ++j)
    if (!used[j]) start_track(detections[j], stamp);
  return published();
}

// Cost: squared Mahalanobis distance. A one-detection track has no velocity yet: its
// gate is the distance a person can walk since, spread as a 1-sigma disc of gate sigma.
Eigen::MatrixXd PeopleTracker::gated_costs(const std::vector<Detection>& detections, double stamp) const {
  const TrackerConfig& c = config_;
  const double r = c.measurement_std * c.measurement_std;
  const auto n = static_cast<Eigen::Index>(tracks_.size()), m = static_cast<Eigen::Index>(detections.size());
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n, m, kForbidden);
  for (Eigen::Index i = 0; i < n; ++i) {
    const PersonTrack& t = tracks_[static_cast<std::size_t>(i)];
    Eigen::Matrix2d S;
    double reach = c.gate_distance;
    if (t.hits >= 2) {
      S = t.covariance.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
    } else {
      const double walk = c.max_speed * (stamp - t.last_seen) + 3.0 * c.measurement_std;
      const double s = walk / c.gate;
      S = (s * s + r) * Eigen::Matrix2d::Identity();
      reach = std::min(reach, walk);
    }
    const Eigen::Matrix2d S_inv = S.inverse();
    for (Eigen::Index j = 0; j < m; ++j) {
      const Vec2 d = detections[static_cast<std::size_t>(j)].position - t.track.position;
      const double d2 = d.dot(S_inv * d);
      if (d2 <= c.gate * c.gate && d.norm() <= reach) cost(i, j) = d2;
    }
  }
  return cost;
}

// Track t's assigned detection.
void PeopleTracker::add_detection(PersonTrack& t, const Detection& det, double stamp) const {
  if (t.hits == 1) {
    initialise_velocity(t, det.position, stamp);
  } else {
    correct(t, det.position);
  }
  if (det.source != DetectionSource::Recovered) t.track.radius += config_.radius_gain * (det.radius - t.track.radius);
  ++t.hits;
  t.last_seen = stamp;
}

// Second detection: position and velocity from the two, with their covariance.
void PeopleTracker::initialise_velocity(PersonTrack& t, const Vec2& z, double stamp) const {
  const double r = config_.measurement_std * config_.measurement_std;
  const double span = stamp - t.last_seen;
  if (span > 1e-6) {
    t.track.velocity = (z - t.track.position) / span;
    t.covariance.setZero();
    t.covariance(0, 0) = t.covariance(1, 1) = r;
    t.covariance(0, 2) = t.covariance(2, 0) = t.covariance(1, 3) = t.covariance(3, 1) = r / span;
    t.covariance(2, 2) = t.covariance(3, 3) = 2.0 * r / (span * span);
  }
  t.track.position = z;
}

// A track coasts at most as long as it has been seen: a person tracked for seconds
// keeps its track through a second of occlusion, a flicker on a wall corner does not
// linger as a phantom.
void PeopleTracker::drop_lost_tracks(double stamp) {
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const PersonTrack& t) {
                                 const double coast = std::min(config_.max_coast, t.last_seen - t.first_seen);
                                 return stamp - t.last_seen > coast + 1e-9;
                               }),
                tracks_.end());
}

void PeopleTracker::start_track(const Detection& det, double stamp) {
  const double r = config_.measurement_std * config_.measurement_std;
  PersonTrack t;
  t.track = Track{next_id_++, det.position, Vec2::Zero(), det.radius};
  t.covariance = Eigen::Matrix4d::Zero();
  t.covariance(0, 0) = t.covariance(1, 1) = r;
  t.hits = 1;
  t.first_seen = t.last_seen = stamp;
  tracks_.push_back(t);
}

Tracks PeopleTracker::published() const {
  Tracks out;
  for (const PersonTrack& t : tracks_)
    if (t.hits >= config_.confirm_hits) out.push_back(t.track);
  return out;
}

}  // namespace memnav
