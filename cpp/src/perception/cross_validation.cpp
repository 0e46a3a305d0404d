#include "memnav/perception/cross_validation.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>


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

// What projecting the band points into the cameras gave.
struct Projection {
  std::vector<int> seen, in_mask;                      // per cluster: points some camera sees, and inside a person mask
  std::vector<Eigen::Index> best_point;                // per mask: band point nearest its centroid in pixels, -1 none
  std::vector<std::vector<Eigen::Index>> mask_points;  // per mask: band points inside it
};

Projection project(const BandPoints& band, const LidarDetections& lidar, const std::vector<PinholeCamera>& cameras,
                   const std::vector<InstanceMask>& masks,
                   const std::vector<std::vector<std::size_t>>& masks_of_camera,
                   CrossCheckResult& out) {
  Projection pr;
  pr.seen.assign(lidar.clusters.size(), 0);
  pr.in_mask.assign(lidar.clusters.size(), 0);
  pr.best_point.assign(masks.size(), -1);
  pr.mask_points.resize(masks.size());
  std::vector<double> best(masks.size(), std::numeric_limits<double>::infinity());
  const Eigen::Index n = band.rows();
  const auto n_points = static_cast<std::size_t>(n);
  std::vector<std::uint8_t> any_camera(n_points, 0), any_mask(n_points, 0);
  Eigen::Matrix<double, Eigen::Dynamic, 2> uvs;
  std::vector<std::uint8_t> inside;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    cameras[k].project(band, uvs, inside);
    for (Eigen::Index b = 0; b < n; ++b) {
      const auto i = static_cast<std::size_t>(b);
      if (!inside[i]) continue;
      const Vec2 uv = uvs.row(b).transpose();
      any_camera[i] = 1;
      ++out.projected;
      for (const std::size_t m : masks_of_camera[k]) {
        if (!masks[m].contains(uv)) continue;
        any_mask[i] = 1;
        pr.mask_points[m].push_back(b);
        const double d = (uv - masks[m].centroid()).squaredNorm();
        if (d < best[m]) {
          best[m] = d;
          pr.best_point[m] = b;
        }
      }
    }
  }
  for (std::size_t i = 0; i < n_points; ++i) {
    const int cluster = lidar.point_cluster[i];
    if (cluster < 0) continue;
    const auto c = static_cast<std::size_t>(cluster);
    pr.seen[c] += any_camera[i];
    pr.in_mask[c] += any_mask[i];
  }
  for (std::size_t m = 0; m < masks.size(); ++m) out.masks[m].points = static_cast<int>(pr.mask_points[m].size());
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

// The band points in the world frame.
struct BandInWorld {
  const BandPoints& band;
  Eigen::Matrix3d R;
  Vec3 t;
  Vec3 operator()(Eigen::Index b) const { return R * band.row(b).transpose() + t; }
};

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
void recover_false_negatives(const CrossCheckConfig& c, const Evidence& e, const Eigen::Matrix4d& sensor_to_world,
                             const std::vector<int>& detection_of_cluster, CrossCheckResult& out) {
  const BandInWorld world{e.band, sensor_to_world.topLeftCorner<3, 3>(), sensor_to_world.topRightCorner<3, 1>()};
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
  const Projection projection = project(band, lidar, cameras, masks, masks_of_camera, out);
  const Evidence evidence{lidar, cameras, masks, band, projection};
  const std::vector<int> detection_of_cluster = suppress_false_positives(config_, evidence, out);
  recover_false_negatives(config_, evidence, sensor_to_world, detection_of_cluster, out);
  return out;
}

}  // namespace memnav
