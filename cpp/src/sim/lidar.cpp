#include "memnav/sim/lidar.hpp"

#include <cmath>

#include "memnav/core/config_error.hpp"

namespace memnav {

void LidarConfig::validate() const {
  if (channels < 1 || channels > 512) throw_bad_config("lidar", "channels", channels, "[1, 512]");
  if (horizontal_rays < 1 || horizontal_rays > 16384) {
    throw_bad_config("lidar", "horizontal_rays", horizontal_rays, "[1, 16384]");
  }
  if (!(elevation_min >= -1.5 && elevation_min <= elevation_max && elevation_max <= 1.5)) {
    throw_bad_config("lidar", "elevation_min", elevation_min, "[-1.5, elevation_max] rad");
  }
  if (!(max_range > 0.0 && max_range <= 300.0)) throw_bad_config("lidar", "max_range", max_range, "(0, 300] m");
  if (!(min_range >= 0.0 && min_range < max_range)) throw_bad_config("lidar", "min_range", min_range, "[0, max_range) m");
  if (!(range_noise >= 0.0 && range_noise <= 1.0)) throw_bad_config("lidar", "range_noise", range_noise, "[0, 1] m");
  if (!(mount_height > 0.0 && mount_height <= 10.0)) throw_bad_config("lidar", "mount_height", mount_height, "(0, 10] m");
}

double first_in_band(double a, double b, double h, double tan_e, double z_lo, double z_hi) {
  const double za = h + a * tan_e;
  if (za >= z_lo && za <= z_hi) return a;
  if (tan_e == 0.0) return -1.0;
  // z is monotonic in r: the band is entered through the bound it approaches.
  const double target = za < z_lo ? z_lo : z_hi;
  if ((za < z_lo) != (tan_e > 0.0)) return -1.0;  // moving away from the band
  const double r = (target - h) / tan_e;
  return r <= b ? r : -1.0;
}

Lidar::Lidar(const LidarConfig& config) : config_(config) {
  config_.validate();
  for (int c = 0; c < config_.channels; ++c) {
    const double e = config_.channels == 1 ? 0.5 * (config_.elevation_min + config_.elevation_max)
                                           : config_.elevation_min + (config_.elevation_max - config_.elevation_min) *
                                                                         c / (config_.channels - 1);
    tan_elevation_.push_back(std::tan(e));
    cos_elevation_.push_back(std::cos(e));
    sin_elevation_.push_back(std::sin(e));
  }
  for (int j = 0; j < config_.horizontal_rays; ++j) {
    const double b = -M_PI + (j + 0.5) * 2.0 * M_PI / config_.horizontal_rays;
    bearings_.push_back(b);
    bearing_cos_.push_back(std::cos(b));
    bearing_sin_.push_back(std::sin(b));
  }
}

LidarScan Lidar::scan(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& position, double yaw,
                      Rng& rng) const {
  const int nc = config_.channels;
  const double h = config_.mount_height;
  const std::vector<Prism>& prisms = world.prisms();
  const std::vector<Edge>& edges = world.edges();
  // Per channel: the nearest horizontal distance found so far and what it hit.
  std::vector<double> best(static_cast<std::size_t>(nc));
  std::vector<HitKind> best_kind(static_cast<std::size_t>(nc));
  std::vector<int> best_object(static_cast<std::size_t>(nc));
  std::vector<std::pair<int, double>> open;  // prisms the ray is inside, and where it entered
  LidarScan out;
  std::vector<Vec3> points;
  points.reserve(static_cast<std::size_t>(nc) * bearings_.size());

  auto offer = [&](double a, double b, double z_lo, double z_hi, HitKind kind, int object) {
    for (int c = 0; c < nc; ++c) {
      const double r = first_in_band(a, b, h, tan_elevation_[static_cast<std::size_t>(c)], z_lo, z_hi);
      if (r >= 0.0 && r < best[static_cast<std::size_t>(c)]) {
        best[static_cast<std::size_t>(c)] = r;
        best_kind[static_cast<std::size_t>(c)] = kind;
        best_object[static_cast<std::size_t>(c)] = object;
      }
    }
  };

  for (std::size_t j = 0; j < bearings_.size(); ++j) {
    const double ca = std::cos(yaw), sa = std::sin(yaw);
    const Vec2 dir(ca * bearing_cos_[j] - sa * bearing_sin_[j], sa * bearing_cos_[j] + ca * bearing_sin_[j]);
    double farthest = 0.0;
    for (int c = 0; c < nc; ++c) {
      const double horizontal_max = config_.max_range * cos_elevation_[static_cast<std::size_t>(c)];
      const double t = tan_elevation_[static_cast<std::size_t>(c)];
      const double floor_r = t < 0.0 ? h / -t : std::numeric_limits<double>::infinity();
      const bool floor = floor_r <= horizontal_max;
      best[static_cast<std::size_t>(c)] = floor ? floor_r : horizontal_max;
      best_kind[static_cast<std::size_t>(c)] = HitKind::Floor;
      best_object[static_cast<std::size_t>(c)] = floor ? -1 : -2;  // -2: no return
      farthest = std::max(farthest, best[static_cast<std::size_t>(c)]);
    }
    for (const Cylinder& p : people) {
      // |position + r dir - center| = radius
      const Vec2 d = position - p.center;
      const double bq = d.dot(dir);
      const double disc = bq * bq - (d.squaredNorm() - p.radius * p.radius);
      if (disc < 0.0) continue;
      const double root = std::sqrt(disc);
      const double r_in = std::max(0.0, -bq - root), r_out = -bq + root;
      if (r_out <= 0.0) continue;
      offer(r_in, r_out, 0.0, p.height, HitKind::Person, p.id);
    }
    // Static prisms: intervals between entering and leaving each footprint along the ray.
    open.clear();
    double reached = farthest;
    world.trace(position, dir, farthest, [&](int edge, double t) {
      const int k = edges[static_cast<std::size_t>(edge)].prism;
      auto it = std::find_if(open.begin(), open.end(), [k](const auto& o) { return o.first == k; });
      if (it == open.end()) {
        // Past the farthest pending return nothing new can come first.
        double worst = 0.0;
        for (double b : best) worst = std::max(worst, b);
        if (t > worst) {
          reached = t;
          return false;
        }
        open.emplace_back(k, t);
      } else {
        const Prism& q = prisms[static_cast<std::size_t>(k)];
        offer(it->second, t, q.z_min, q.z_max, HitKind::Static, k);
        open.erase(it);
      }
      return true;
    });
    for (const auto& [k, r_in] : open) {  // still inside when the walk stopped
      const Prism& q = prisms[static_cast<std::size_t>(k)];
      offer(r_in, reached, q.z_min, q.z_max, HitKind::Static, k);
    }
    for (int c = 0; c < nc; ++c) {
      if (best_object[static_cast<std::size_t>(c)] == -2 && best_kind[static_cast<std::size_t>(c)] == HitKind::Floor) {
        continue;  // nothing within range
      }
      double range = best[static_cast<std::size_t>(c)] / cos_elevation_[static_cast<std::size_t>(c)];
      if (config_.range_noise > 0.0) range += config_.range_noise * rng.normal();
      if (range < config_.min_range || range > config_.max_range) continue;
      const double horizontal = range * cos_elevation_[static_cast<std::size_t>(c)];
      points.emplace_back(horizontal * bearing_cos_[j], horizontal * bearing_sin_[j],
                          range * sin_elevation_[static_cast<std::size_t>(c)]);
      out.kind.push_back(best_kind[static_cast<std::size_t>(c)]);
      out.object.push_back(best_object[static_cast<std::size_t>(c)]);
    }
  }
  out.points.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) out.points.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return out;
}

}  // namespace memnav
