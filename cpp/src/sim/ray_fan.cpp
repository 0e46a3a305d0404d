#include "memnav/sim/ray_fan.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace memnav {

namespace {

// Smallest r in [a, b] where h + r tan_e lies in [z_lo, z_hi], or a negative value.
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

// The rays of a fan whose elevations are monotonic (a camera column, a LiDAR's rings in
// order) that can meet a band [z_lo, z_hi] between horizontal distances a and b >= 0: a
// contiguous run, since both ends of each ray's stretch, h + a tan_e and h + b tan_e, move
// the same way along the fan. Found by bisection and widened by one ray each side against
// rounding; first_in_band still decides each ray in it. Unsorted fans try every ray.
class FanRange {
 public:
  explicit FanRange(const std::vector<double>& tan_elevation) : tan_(tan_elevation) {
    const bool up = std::is_sorted(tan_.begin(), tan_.end());
    const bool down = std::is_sorted(tan_.begin(), tan_.end(), std::greater<double>());
    order_ = down ? -1 : up ? 1 : 0;
  }

  std::pair<std::size_t, std::size_t> rays(double a, double b, double h, double z_lo, double z_hi) const {
    const std::size_t n = tan_.size();
    if (order_ == 0 || n < 8) return {0, n};
    const auto top = [&](std::size_t c) { return std::max(h + a * tan_[c], h + b * tan_[c]); };
    const auto bottom = [&](std::size_t c) { return std::min(h + a * tan_[c], h + b * tan_[c]); };
    // Rising along the fan: reaching z_lo holds on a suffix, staying under z_hi on a prefix.
    const auto first = [&](auto&& holds) {  // the first ray where a monotonic predicate turns true
      std::size_t lo = 0, hi = n;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        holds(mid) ? hi = mid : lo = mid + 1;
      }
      return lo;
    };
    std::size_t begin, end;
    if (order_ > 0) {
      begin = first([&](std::size_t c) { return top(c) >= z_lo; });
      end = first([&](std::size_t c) { return bottom(c) > z_hi; });
    } else {
      begin = first([&](std::size_t c) { return bottom(c) <= z_hi; });
      end = first([&](std::size_t c) { return top(c) < z_lo; });
    }
    return {begin > 0 ? begin - 1 : 0, std::min(n, end + 1)};
  }

 private:
  const std::vector<double>& tan_;
  int order_ = 0;
};

}  // namespace

bool disc_span(const Cylinder& cylinder, const Vec2& origin, const Vec2& dir, double& in, double& out) {
  // |origin + r dir - center| = radius
  const Vec2 d = origin - cylinder.center;
  const double bq = d.dot(dir);
  const double disc = bq * bq - (d.squaredNorm() - cylinder.radius * cylinder.radius);
  if (disc < 0.0) return false;
  const double root = std::sqrt(disc);
  in = std::max(0.0, -bq - root);
  out = -bq + root;
  return out > 0.0;
}

void cast_fan(const PolygonWorld& world, const std::vector<Cylinder>& people, const Vec2& origin, double height,
              const Vec2& dir, const std::vector<double>& tan_elevation, const std::vector<double>& horizontal_max,
              std::vector<FanHit>& hits) {
  const std::size_t n = tan_elevation.size();
  hits.assign(n, FanHit{});
  double farthest = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const double t = tan_elevation[c];
    const double floor_r = t < 0.0 ? height / -t : std::numeric_limits<double>::infinity();
    if (floor_r <= horizontal_max[c]) {
      hits[c] = {floor_r, HitKind::Floor, -1};
    } else {
      hits[c] = {horizontal_max[c], HitKind::Nothing, -1};
    }
    farthest = std::max(farthest, hits[c].horizontal);
  }
  const FanRange range(tan_elevation);
  bool changed = true;  // since `worst` below was last taken
  auto offer = [&](double a, double b, double z_lo, double z_hi, HitKind kind, int object) {
    const auto [begin, end] = range.rays(a, b, height, z_lo, z_hi);
    for (std::size_t c = begin; c < end; ++c) {
      const double r = first_in_band(a, b, height, tan_elevation[c], z_lo, z_hi);
      if (r >= 0.0 && r < hits[c].horizontal) hits[c] = {r, kind, object}, changed = true;
    }
  };
  for (const Cylinder& p : people) {
    double r_in, r_out;
    if (!disc_span(p, origin, dir, r_in, r_out)) continue;
    // A torso is open below, between the legs: a ray that rises under its front passes on
    // (to a leg, or to what stands behind), where a table top stops it.
    const auto [begin, end] = range.rays(r_in, r_out, height, p.bottom, p.height);
    for (std::size_t c = begin; c < end; ++c) {
      const double r = first_in_band(r_in, r_out, height, tan_elevation[c], p.bottom, p.height);
      const bool from_below = height + r_in * tan_elevation[c] < p.bottom;
      if (r >= 0.0 && !from_below && r < hits[c].horizontal) hits[c] = {r, HitKind::Person, p.id};
    }
  }
  // Static prisms: intervals between entering and leaving each footprint along the ray.
  thread_local std::vector<std::pair<int, double>> open;  // prisms the fan is inside, and where it entered
  open.clear();
  const std::vector<Prism>& prisms = world.prisms();
  const std::vector<Edge>& edges = world.edges();
  auto offer_prism = [&](double a, double b, int k) {  // prism k, entered at a and left at b
    const Prism& q = prisms[static_cast<std::size_t>(k)];
    offer(a, b, q.z_min, q.z_max, HitKind::Static, k);
  };
  double reached = farthest;
  double worst = farthest;
  world.trace(origin, dir, farthest, [&](int edge, double t) {
    const int k = edges[static_cast<std::size_t>(edge)].prism;
    auto it = std::find_if(open.begin(), open.end(), [k](const auto& o) { return o.first == k; });
    if (it == open.end()) {
      // Past the farthest pending hit nothing new can come first.
      if (changed) {
        worst = 0.0;
        for (const FanHit& h : hits) worst = std::max(worst, h.horizontal);
        changed = false;
      }
      if (t > worst) {
        reached = t;
        return false;
      }
      open.emplace_back(k, t);
    } else {
      offer_prism(it->second, t, k);
      open.erase(it);
    }
    return true;
  });
  for (const auto& [k, r_in] : open) offer_prism(r_in, reached, k);  // still inside when the walk stopped
}

}  // namespace memnav
