#include "memnav/sim/polygon_world.hpp"

#include <stdexcept>
#include <string>

namespace memnav {

namespace {
constexpr double kBoundarySlack = 1e-6;  // [m]
}  // namespace

double segment_crossing(const Vec2& origin, const Vec2& dir, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double denom = dir.x() * ab.y() - dir.y() * ab.x();
  if (std::abs(denom) < 1e-15) return -1.0;  // parallel
  const Vec2 ao = a - origin;
  const double t = (ao.x() * ab.y() - ao.y() * ab.x()) / denom;
  const double s = (ao.x() * dir.y() - ao.y() * dir.x()) / denom;
  return (s >= 0.0 && s < 1.0) ? t : -1.0;  // half-open: a shared vertex counts once
}

PolygonWorld::PolygonWorld(std::vector<Prism> prisms, double cell) : prisms_(std::move(prisms)), cell_(cell) {
  if (!(cell_ > 0.0)) throw std::invalid_argument("PolygonWorld: cell must be > 0");
  Eigen::AlignedBox2d all;
  for (std::size_t k = 0; k < prisms_.size(); ++k) {
    const Prism& p = prisms_[k];
    if (p.ring.size() < 3) throw std::invalid_argument("PolygonWorld: prism " + std::to_string(k) + " has < 3 points");
    if (!(p.z_max >= p.z_min)) throw std::invalid_argument("PolygonWorld: prism " + std::to_string(k) + " has z_max < z_min");
    Eigen::AlignedBox2d box;
    for (std::size_t i = 0; i < p.ring.size(); ++i) {
      if (!p.ring[i].allFinite()) throw std::invalid_argument("PolygonWorld: non-finite point in prism " + std::to_string(k));
      box.extend(p.ring[i]);
      edges_.push_back({p.ring[i], p.ring[(i + 1) % p.ring.size()], static_cast<int>(k)});
    }
    boxes_.push_back(box);
    all.extend(box);
  }
  if (edges_.empty()) {
    origin_ = Vec2::Zero();
    cell_start_.assign(1, 0);
    return;
  }
  origin_ = all.min().array() - cell_;
  nx_ = static_cast<int>(std::ceil((all.max().x() - origin_.x()) / cell_)) + 2;
  ny_ = static_cast<int>(std::ceil((all.max().y() - origin_.y()) / cell_)) + 2;
  // Each edge goes into every cell its bounding box touches, grown by a hair so that a
  // crossing on a cell boundary is found from either side (a superset of the cells it
  // crosses; trace() filters by the crossing point).
  std::vector<std::vector<int>> per_cell(raster_size(nx_, ny_));
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    const Vec2 lo = (edges_[e].a.cwiseMin(edges_[e].b).array() - kBoundarySlack - origin_.array()) / cell_;
    const Vec2 hi = (edges_[e].a.cwiseMax(edges_[e].b).array() + kBoundarySlack - origin_.array()) / cell_;
    for (int iy = static_cast<int>(lo.y()); iy <= static_cast<int>(hi.y()); ++iy) {
      for (int ix = static_cast<int>(lo.x()); ix <= static_cast<int>(hi.x()); ++ix) {
        per_cell[cell_index(ix, iy)].push_back(static_cast<int>(e));
      }
    }
  }
  cell_start_.reserve(per_cell.size() + 1);
  cell_start_.push_back(0);
  for (const auto& c : per_cell) {
    cell_edges_.insert(cell_edges_.end(), c.begin(), c.end());
    cell_start_.push_back(cell_edges_.size());
  }
}

bool PolygonWorld::inside(std::size_t prism, const Vec2& p) const {
  const auto& ring = prisms_[prism].ring;
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    if ((ring[i].y() > p.y()) != (ring[j].y() > p.y()) &&
        p.x() < (ring[j].x() - ring[i].x()) * (p.y() - ring[i].y()) / (ring[j].y() - ring[i].y()) + ring[i].x()) {
      in = !in;
    }
  }
  return in;
}

double PolygonWorld::clearance(const Vec2& p, double z_lo, double z_hi, double max_distance) const {
  auto in_band = [&](const Prism& q) { return q.z_min <= z_hi && q.z_max >= z_lo; };
  for (std::size_t k = 0; k < prisms_.size(); ++k) {
    if (boxes_[k].contains(p) && in_band(prisms_[k]) && inside(k, p)) {
      // Inside: minus the distance to this prism's boundary.
      double d = std::numeric_limits<double>::infinity();
      for (const Edge& e : edges_) {
        if (e.prism != static_cast<int>(k)) continue;
        const Vec2 ab = e.b - e.a;
        const double t = std::clamp((p - e.a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
        d = std::min(d, (p - (e.a + t * ab)).norm());
      }
      return -d;
    }
  }
  if (nx_ == 0) return max_distance;
  double best2 = max_distance * max_distance;
  const Vec2 lo = (p.array() - max_distance - origin_.array()) / cell_;
  const Vec2 hi = (p.array() + max_distance - origin_.array()) / cell_;
  const int x0 = std::max(0, static_cast<int>(std::floor(lo.x()))), x1 = std::min(nx_ - 1, static_cast<int>(hi.x()));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo.y()))), y1 = std::min(ny_ - 1, static_cast<int>(hi.y()));
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t k = cell_index(ix, iy);
      for (std::size_t i = cell_start_[k]; i < cell_start_[k + 1]; ++i) {
        const Edge& e = edges_[static_cast<std::size_t>(cell_edges_[i])];
        if (!in_band(prisms_[static_cast<std::size_t>(e.prism)])) continue;
        const Vec2 ab = e.b - e.a;
        const double t = std::clamp((p - e.a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
        best2 = std::min(best2, (p - (e.a + t * ab)).squaredNorm());
      }
    }
  }
  return std::sqrt(best2);
}

}  // namespace memnav
