#include "memnav/perception/cross_validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>


namespace memnav {

namespace {
constexpr double kArcTolerance = 0.1;  // [m] a point this far off the fitted circle is not on the person
}  // namespace

void CrossCheckConfig::validate() const {
  settings().check(*this);
  if (!(min_person_width < max_person_width)) settings().fail(&CrossCheckConfig::min_person_width, *this);
}

CrossValidator::CrossValidator(const CrossCheckConfig& config) : config_(config) { config_.validate(); }

namespace {

using BandPoints = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// Per camera, its masks of the person class; throws for a mask naming a missing camera or
// of a size other than its camera's image.
std::vector<std::vector<std::size_t>> person_masks_of_cameras(const std::vector<PinholeCamera>& cameras,
                                                              const std::vector<InstanceMask>& masks,
                                                              int person_class) {
  std::vector<std::vector<std::size_t>> masks_of_camera(cameras.size());
  for (std::size_t m = 0; m < masks.size(); ++m) {
    const InstanceMask& mask = masks[m];
    if (mask.camera() >= static_cast<int>(cameras.size()))
      throw std::invalid_argument("mask " + std::to_string(m) + " names camera " + std::to_string(mask.camera()) +
                                  " of " + std::to_string(cameras.size()));
    const auto camera = static_cast<std::size_t>(mask.camera());
    const PinholeCamera& cam = cameras[camera];
    if (mask.pixels().cols() != cam.width() || mask.pixels().rows() != cam.height())
      throw std::invalid_argument("mask " + std::to_string(m) + " is " + std::to_string(mask.pixels().cols()) + " x " +
                                  std::to_string(mask.pixels().rows()) + ", its camera's image " +
                                  std::to_string(cam.width()) + " x " + std::to_string(cam.height()));
    if (mask.class_id() == person_class && mask.area() > 0)
      masks_of_camera[camera].push_back(m);
  }
  return masks_of_camera;
}

// The band points (sensor frame) in one contiguous block, so that each camera's transform
// of all of them is one vectorised product: that loop is most of the time.
BandPoints gather_band(const PointsXYZ& points, const LidarDetections& lidar) {
  BandPoints band(static_cast<Eigen::Index>(lidar.band_points.size()), 3);
  Eigen::Index b = 0;
  for (const int i : lidar.band_points) band.row(b++) = points.row(i);
  return band;
}

// The band points in the world frame.
struct BandInWorld {
  const BandPoints& band;
  Eigen::Matrix3d R;
  Vec3 t;
  Vec3 operator()(Eigen::Index b) const { return R * band.row(b).transpose() + t; }
};

// What projecting the band points into the cameras gave.
struct Projection {
  std::vector<int> seen, in_mask;                      // per cluster: points some camera sees, and inside a person mask
  std::vector<Eigen::Index> best_point;                // per mask: band point nearest its centroid in pixels, -1 none
  std::vector<std::vector<Eigen::Index>> mask_points;  // per mask: band points inside it, as its person's
};

// Every band point inside some camera's image (`any_camera`), and per mask the band points
// inside it with their squared pixel distance to its centroid.
void points_in_masks(const BandPoints& band, const std::vector<PinholeCamera>& cameras,
                     const std::vector<InstanceMask>& masks, const std::vector<std::vector<std::size_t>>& masks_of_camera,
                     std::vector<std::uint8_t>& any_camera, std::vector<std::vector<std::pair<Eigen::Index, double>>>& in,
                     CrossCheckResult& out) {
  Eigen::Matrix<double, Eigen::Dynamic, 2> uvs;
  std::vector<std::uint8_t> inside;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    cameras[k].project(band, uvs, inside);
    for (Eigen::Index b = 0; b < band.rows(); ++b) {
      if (!inside[static_cast<std::size_t>(b)]) continue;
      const Vec2 uv = uvs.row(b).transpose();
      any_camera[static_cast<std::size_t>(b)] = 1;
      ++out.projected;
      for (const std::size_t m : masks_of_camera[k]) {
        if (masks[m].contains(uv)) in[m].emplace_back(b, (uv - masks[m].centroid()).squaredNorm());
      }
    }
  }
}

// The person a mask shows, as the LiDAR sees them: the nearest candidate of which the mask
// holds at least min_mask_points points and the share tau of those some camera sees. The
// share keeps a person in front, whose edge the mask overlaps, from passing for the mask's
// own person. None when no candidate qualifies (a person the geometry merged into a wall).
struct MaskPerson {
  bool found = false;
  Vec2 centre = Vec2::Zero();  // world xy [m]
  double behind = std::numeric_limits<double>::infinity();  // range [m] past which points lie behind them
  double half_angle = 0.0;     // [rad] half the bearing extent of their disc
};

MaskPerson mask_person(const CrossCheckConfig& c, const LidarDetections& lidar, const BandInWorld& world,
                       const std::vector<int>& seen, const std::vector<std::pair<Eigen::Index, double>>& in) {
  std::vector<int> count(lidar.clusters.size(), 0);
  for (const auto& [b, d2] : in) {
    const int cluster = lidar.point_cluster[static_cast<std::size_t>(b)];
    if (cluster >= 0) ++count[static_cast<std::size_t>(cluster)];
  }
  MaskPerson person;
  for (const int k : lidar.candidates()) {
    const auto i = static_cast<std::size_t>(k);
    if (count[i] < c.min_mask_points || count[i] < c.tau * seen[i]) continue;
    const CircleFit& circle = lidar.clusters[i].circle;
    const double range = (circle.center - world.t.head<2>()).norm();
    if (person.found && range - circle.radius + c.mask_depth >= person.behind) continue;
    person.found = true;
    person.centre = circle.center;
    person.behind = range - circle.radius + c.mask_depth;
    person.half_angle = std::asin(std::min(1.0, circle.radius / std::max(range, circle.radius)));
  }
  return person;
}

// Where a band point inside a person's mask lies against that person.
enum class InMask { OnPerson, HiddenBehind, Beside };

// On the person (not farther than `behind`); else hidden behind them from the camera (within
// their bearing extent: the LiDAR saw it between their legs), or beside them, where the
// camera saw past the edge that the mask overhangs.
InMask place_in_mask(const MaskPerson& person, const Vec2& sensor, const Vec2& point) {
  const Vec2 ray = point - sensor;
  if (ray.norm() <= person.behind) return InMask::OnPerson;
  const Vec2 to_person = (person.centre - sensor).normalized();
  const double off = std::acos(std::clamp(ray.normalized().dot(to_person), -1.0, 1.0));
  return off <= person.half_angle ? InMask::HiddenBehind : InMask::Beside;
}

// Per cluster, how many of its band points `flags` marks.
std::vector<int> count_per_cluster(const LidarDetections& lidar, const std::vector<std::uint8_t>& flags) {
  std::vector<int> count(lidar.clusters.size(), 0);
  for (std::size_t i = 0; i < flags.size(); ++i) {
    const int cluster = lidar.point_cluster[i];
    if (cluster >= 0) count[static_cast<std::size_t>(cluster)] += flags[i];
  }
  return count;
}

Projection project(const CrossCheckConfig& c, const BandPoints& band, const BandInWorld& world,
                   const LidarDetections& lidar, const std::vector<PinholeCamera>& cameras,
                   const std::vector<InstanceMask>& masks,
                   const std::vector<std::vector<std::size_t>>& masks_of_camera, CrossCheckResult& out) {
  const auto n_points = static_cast<std::size_t>(band.rows());
  std::vector<std::uint8_t> any_camera(n_points, 0), any_mask(n_points, 0), hidden(n_points, 0);
  std::vector<std::vector<std::pair<Eigen::Index, double>>> in(masks.size());
  points_in_masks(band, cameras, masks, masks_of_camera, any_camera, in, out);
  const std::vector<int> seen_before = count_per_cluster(lidar, any_camera);
  Projection pr;
  pr.best_point.assign(masks.size(), -1);
  pr.mask_points.resize(masks.size());
  const Vec2 sensor = world.t.head<2>();
  for (std::size_t m = 0; m < masks.size(); ++m) {
    const MaskPerson person = mask_person(c, lidar, world, seen_before, in[m]);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& [b, d2] : in[m]) {
      const InMask where = place_in_mask(person, sensor, world(b).head<2>());
      hidden[static_cast<std::size_t>(b)] |= where == InMask::HiddenBehind;
      if (where != InMask::OnPerson) continue;
      any_mask[static_cast<std::size_t>(b)] = 1;
      pr.mask_points[m].push_back(b);
      if (d2 < best) {
        best = d2;
        pr.best_point[m] = b;
      }
    }
    out.masks[m].points = static_cast<int>(pr.mask_points[m].size());
  }
  // A point hidden behind one mask's person and on no mask's person no camera saw.
  for (std::size_t i = 0; i < n_points; ++i) any_camera[i] &= static_cast<std::uint8_t>(!(hidden[i] && !any_mask[i]));
  pr.seen = count_per_cluster(lidar, any_camera);
  pr.in_mask = count_per_cluster(lidar, any_mask);
  return pr;
}

// A recovered person's centre: a circle of `radius` through the `arc` points near p_image,
// started a radius behind p_image as the sensor at `sensor` sees it, refitted once without
// the points off that circle (a wall the mask bled onto).
Vec2 recovered_centre(const Vec2& p_image, const Vec2& sensor, const std::vector<Vec2>& arc, double radius) {
  const Vec2 away = p_image - sensor;
  const double range = away.norm();
  const Vec2 start = range > 1e-9 ? Vec2(p_image + away / range * radius) : p_image;
  CircleFit fit = fit_circle_of_radius(arc, radius, start);
  if (fit.valid) {
    std::vector<Vec2> on_circle;
    for (const Vec2& a : arc)
      if (std::abs((a - fit.center).norm() - radius) <= kArcTolerance) on_circle.push_back(a);
    if (on_circle.size() >= 2) fit = fit_circle_of_radius(on_circle, radius, fit.center);
  }
  return fit.valid && (fit.center - start).norm() <= radius ? fit.center : start;
}

// One run's inputs, with the band points gathered and projected: what both cross-checks read.
struct Evidence {
  const LidarDetections& lidar;
  const std::vector<PinholeCamera>& cameras;
  const std::vector<InstanceMask>& masks;
  const BandPoints& band;
  const BandInWorld& world;
  const Projection& projection;
};

// False-positive suppression. Returns the detection kept for each cluster, -1 for none.
std::vector<int> suppress_false_positives(const CrossCheckConfig& c, const Evidence& e, CrossCheckResult& out) {
  std::vector<int> detection_of_cluster(e.lidar.clusters.size(), -1);
  for (const int k : e.lidar.candidates()) {
    const auto cluster = static_cast<std::size_t>(k);
    const LidarCluster& cl = e.lidar.clusters[cluster];
    Detection d;
    d.position = cl.circle.center;
    d.radius = cl.circle.radius;
    d.cluster = k;
    const int seen = e.projection.seen[cluster];
    if (e.cameras.empty() || seen < c.min_seen_points) {
      if (!c.keep_unverified && !e.cameras.empty()) {
        ++out.suppressed;
        continue;
      }
      d.source = DetectionSource::Unverified;
    } else {
      d.mask_fraction = static_cast<double>(e.projection.in_mask[cluster]) / seen;
      if (d.mask_fraction < c.tau) {
        ++out.suppressed;
        continue;
      }
      d.source = DetectionSource::Fused;
    }
    detection_of_cluster[cluster] = static_cast<int>(out.detections.size());
    out.detections.push_back(d);
  }
  return detection_of_cluster;
}

// Of the first `count` detections, the one nearest p within max_distance (the last of
// equals); -1 for none.
int nearest_detection(const std::vector<Detection>& detections, std::size_t count, const Vec2& p,
                      double max_distance) {
  int match = -1;
  double nearest = max_distance;
  for (std::size_t d = 0; d < count; ++d) {
    const double dist = (detections[d].position - p).norm();
    if (dist <= nearest) {
      nearest = dist;
      match = static_cast<int>(d);
    }
  }
  return match;
}

// Whether the mask is too wide or too narrow for a person at the depth of its p_image.
bool implausible_width(const CrossCheckConfig& c, const InstanceMask& mask, const PinholeCamera& cam,
                       const Vec3& p_image_sensor) {
  const double depth = cam.depth(p_image_sensor);
  const double width = mask.width() * depth / cam.K()(0, 0);  // the mask's width at p_image [m]
  return width > c.max_person_width || (width < c.min_person_width && !mask.touches_side());
}

// The mask's band points within `reach` of p, world xy.
std::vector<Vec2> arc_near(const Vec2& p, const std::vector<Eigen::Index>& mask_points, const BandInWorld& world,
                           double reach) {
  std::vector<Vec2> arc;
  for (const Eigen::Index i : mask_points) {
    const Vec2 w = world(i).head<2>();
    if ((w - p).norm() <= reach) arc.push_back(w);
  }
  return arc;
}

// The recovered detection at `centre`: the first one after the kept candidates within
// merge_distance, moved to the mean of the centres merged into it, or a new one.
int merge_or_add(const CrossCheckConfig& c, const Vec2& centre, std::size_t kept_candidates,
                 std::vector<int>& merged_count, CrossCheckResult& out) {
  for (std::size_t d = kept_candidates; d < out.detections.size(); ++d) {
    if ((out.detections[d].position - centre).norm() <= c.merge_distance) {
      const int n = ++merged_count[d - kept_candidates];
      out.detections[d].position += (centre - out.detections[d].position) / n;
      return static_cast<int>(d);
    }
  }
  Detection d;
  d.position = centre;
  d.radius = c.person_radius;
  d.source = DetectionSource::Recovered;
  d.mask_fraction = 1.0;
  out.detections.push_back(d);
  merged_count.push_back(1);
  ++out.recovered;
  return static_cast<int>(out.detections.size()) - 1;
}

// False-negative recovery, after the suppression has left its kept candidates in `out`.
void recover_false_negatives(const CrossCheckConfig& c, const Evidence& e, const std::vector<int>& detection_of_cluster,
                             CrossCheckResult& out) {
  const BandInWorld& world = e.world;
  const std::size_t kept_candidates = out.detections.size();
  std::vector<int> merged_count;  // per recovered detection: masks merged into it
  for (std::size_t m = 0; m < e.masks.size(); ++m) {
    MaskOutcome& mo = out.masks[m];
    const Eigen::Index b = e.projection.best_point[m];
    if (b < 0 || mo.points < c.min_mask_points) continue;
    mo.has_p_image = true;
    mo.p_image = world(b);
    const Vec2 p = mo.p_image.head<2>();
    const int cluster = e.lidar.point_cluster[static_cast<std::size_t>(b)];
    const int kept = cluster >= 0 ? detection_of_cluster[static_cast<std::size_t>(cluster)] : -1;
    mo.detection = kept >= 0 ? kept : nearest_detection(out.detections, kept_candidates, p, c.match_distance);
    if (mo.detection >= 0) continue;
    const InstanceMask& mask = e.masks[m];
    if (implausible_width(c, mask, e.cameras[static_cast<std::size_t>(mask.camera())], e.band.row(b).transpose())) {
      mo.implausible = true;
      ++out.implausible;
      continue;
    }
    const std::vector<Vec2> arc = arc_near(p, e.projection.mask_points[m], world, 2.0 * c.person_radius);
    const Vec2 centre = recovered_centre(p, world.t.head<2>(), arc, c.person_radius);
    mo.detection = merge_or_add(c, centre, kept_candidates, merged_count, out);
  }
}

}  // namespace

CrossCheckResult CrossValidator::run(const PointsXYZ& points, const Eigen::Matrix4d& sensor_to_world,
                                     const LidarDetections& lidar, const std::vector<PinholeCamera>& cameras,
                                     const std::vector<InstanceMask>& masks) const {
  CrossCheckResult out;
  const std::vector<std::vector<std::size_t>> masks_of_camera =
      person_masks_of_cameras(cameras, masks, config_.person_class);
  out.masks.resize(masks.size());
  const BandPoints band = gather_band(points, lidar);
  const BandInWorld world{band, sensor_to_world.topLeftCorner<3, 3>(), sensor_to_world.topRightCorner<3, 1>()};
  const Projection projection = project(config_, band, world, lidar, cameras, masks, masks_of_camera, out);
  const Evidence evidence{lidar, cameras, masks, band, world, projection};
  const std::vector<int> detection_of_cluster = suppress_false_positives(config_, evidence, out);
  recover_false_negatives(config_, evidence, detection_of_cluster, out);
  return out;
}

}  // namespace memnav
