#include "memnav/planning/route_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "memnav/planning/distance_transform.hpp"

namespace memnav {

void RouteConfig::validate() const {
  settings().check(*this);
  // robot_radius is robot.radius, whose range BarrierConfig's settings give.
  if (!(robot_radius > 0.0 && robot_radius <= 5.0)) throw_bad_setting("robot.radius", robot_radius, "(0, 5] m");
  if (!(tolerance <= robot_radius)) settings().fail(&RouteConfig::tolerance, *this);
}

RoutePlanner::RoutePlanner(const RouteConfig& config) : config_(config) { config_.validate(); }

Eigen::Vector2i RoutePlanner::cell_of(const Vec2& xy) const {
  return {static_cast<int>(std::floor((xy.x() - origin_.x()) / config_.resolution)),
          static_cast<int>(std::floor((xy.y() - origin_.y()) / config_.resolution))};
}

Vec2 RoutePlanner::center_of(int ix, int iy) const {
  return origin_ + config_.resolution * Vec2(ix + 0.5, iy + 0.5);
}

double RoutePlanner::clearance(const Vec2& xy) const {
  const Eigen::Vector2i c = cell_of(xy);
  if (!in_raster(c.x(), c.y())) return std::numeric_limits<double>::infinity();
  return clearance_[index_of(c.x(), c.y())];
}

bool RoutePlanner::segment_clear(const Vec2& a, const Vec2& b, double floor) const {
  const double length = (b - a).norm();
  const int samples = std::max(1, static_cast<int>(std::ceil(length / (0.5 * config_.resolution))));
  for (int i = 0; i <= samples; ++i) {
    if (clearance(a + (b - a) * (static_cast<double>(i) / samples)) < floor) return false;
  }
  return true;
}

void RoutePlanner::mark_shadows(const std::vector<std::uint8_t>& walls, double blind) {
  shadow_.assign(known_.size(), 0);
  if (config_.probe_radius <= 0.0 || visited_.empty()) return;
  const double reach = config_.probe_radius / config_.resolution;
  // Only beside a seen wall: a gap in it up to twice the robot's width lies within this of
  // its ends. Farther out an unseen cell is floor the sensor did not prove (open space under
  // the column rule, where the upward rings return nothing), not a wall it could not see.
  const std::vector<float> to_wall = squared_distance_transform(walls, width_, height_);
  const double beside = std::pow(2.0 * config_.robot_radius / config_.resolution, 2);
  auto shadow = [&](std::size_t k) {
    if (!known_[k] && to_wall[k] <= beside) shadow_[k] = 1;
  };
  if (blind <= 0.0) {
    // Every visited position counts: one distance transform.
    std::vector<std::uint8_t> visited(known_.size(), 0);
    for (const Vec2& p : visited_) {
      const Eigen::Vector2i c = cell_of(p);
      if (in_raster(c.x(), c.y())) visited[index_of(c.x(), c.y())] = 1;
    }
    const std::vector<float> d2 = squared_distance_transform(visited, width_, height_);
    for (std::size_t k = 0; k < known_.size(); ++k) {
      if (d2[k] <= reach * reach) shadow(k);
    }
    return;
  }
  // Only the annulus [blind, blind + probe_radius] around each planning cell the robot stood
  // in: the sensor sees as far past the first cell it can prove free as it does from the floor.
  const double inner = blind / config_.resolution, outer = inner + reach;
  const int cells = static_cast<int>(std::ceil(outer));
  const double inner2 = inner * inner;
  std::unordered_set<std::size_t> stood;
  for (const Vec2& p : visited_) {
    const Eigen::Vector2i c = cell_of(p);
    if (!in_raster(c.x(), c.y()) || !stood.insert(index_of(c.x(), c.y())).second) continue;
    for (int dy = -cells; dy <= cells; ++dy) {
      for (int dx = -cells; dx <= cells; ++dx) {
        const double d2 = static_cast<double>(dx * dx + dy * dy);
        if (d2 > outer * outer || d2 < inner2 || !in_raster(c.x() + dx, c.y() + dy)) continue;
        const std::size_t k = index_of(c.x() + dx, c.y() + dy);
        shadow(k);
      }
    }
  }
}

void RoutePlanner::remember_position(const Vec2& position) {
  if (visited_.empty() || (visited_.back() - position).norm() >= 2.0 * config_.resolution) visited_.push_back(position);
}

std::pair<Vec2, Vec2> RoutePlanner::raster_bounds(const OccupancyGrid& grid, const Vec2& start, const Vec2& goal) const {
  Vec2 lo = start.cwiseMin(goal), hi = start.cwiseMax(goal);
  const CellBox explored = grid.allocated_bounds();
  if (!explored.empty()) {
    lo = lo.cwiseMin(grid.resolution() * Vec2(explored.x_min, explored.y_min));
    hi = hi.cwiseMax(grid.resolution() * Vec2(explored.x_max + 1, explored.y_max + 1));
  }
  return {lo.array() - config_.margin, hi.array() + config_.margin};
}

std::vector<std::uint8_t> RoutePlanner::build_raster(const OccupancyGrid& grid, const Vec2& start, const Vec2& goal,
                                                     const Tracks& tracks) {
  const double res = config_.resolution;
  const CellBox explored = grid.allocated_bounds();
  const auto [lo, hi] = raster_bounds(grid, start, goal);
  origin_ = res * Vec2(std::floor(lo.x() / res), std::floor(lo.y() / res));
  width_ = std::max(1, static_cast<int>(std::ceil((hi.x() - origin_.x()) / res)));
  height_ = std::max(1, static_cast<int>(std::ceil((hi.y() - origin_.y()) / res)));
  const std::size_t cells = raster_size(width_, height_);

  // Grid cells -> planning cells: occupied (not a person) and observed.
  std::vector<std::uint8_t> occupied(cells, 0);
  known_.assign(cells, 0);
  if (!explored.empty()) {
    CellBox box;
    box.x_min = std::max(explored.x_min, grid.cell_of(origin_).x());
    box.y_min = std::max(explored.y_min, grid.cell_of(origin_).y());
    box.x_max = std::min(explored.x_max, grid.cell_of(origin_ + res * Vec2(width_, height_)).x());
    box.y_max = std::min(explored.y_max, grid.cell_of(origin_ + res * Vec2(width_, height_)).y());
    std::vector<float> logodds(box.area());
    grid.read_region(box, logodds.data(), std::numeric_limits<float>::quiet_NaN());
    const float l_init = static_cast<float>(grid.config().l_init);
    const float l_thr = static_cast<float>(grid.config().l_thr);
    std::vector<int> column(box.width());
    for (int i = 0; i < box.width(); ++i) {
      column[i] = std::clamp(cell_of(grid.cell_center(box.x_min + i, 0)).x(), 0, width_ - 1);
    }
    for (int j = 0; j < box.height(); ++j) {
      const int row = std::clamp(cell_of(grid.cell_center(0, box.y_min + j)).y(), 0, height_ - 1);
      const float* l = logodds.data() + raster_offset(0, j, box.width());
      for (int i = 0; i < box.width(); ++i) {
        if (std::isnan(l[i]) || l[i] == l_init) continue;
        const std::size_t k = index_of(column[i], row);
        known_[k] = 1;
        if (l[i] <= l_thr || occupied[k]) continue;
        const Vec2 c = grid.cell_center(box.x_min + i, box.y_min + j);
        const bool person = std::any_of(tracks.begin(), tracks.end(), [&](const Track& t) {
          return (c - t.position).norm() < t.radius + config_.person_clearance;
        });
        if (!person) occupied[k] = 1;
      }
    }
  }
  mark_shadows(occupied, grid.nearest_proof());
  return occupied;
}

void RoutePlanner::measure_clearance(const std::vector<std::uint8_t>& occupied) {
  const std::vector<float> d2 = squared_distance_transform(occupied, width_, height_);
  clearance_.resize(occupied.size());
  for (std::size_t k = 0; k < occupied.size(); ++k) {
    // Centre-to-centre distance less half a cell: the distance to the obstacle cell's side.
    clearance_[k] =
        occupied[k] ? 0.0f : static_cast<float>(std::max(0.0, (std::sqrt(d2[k]) - 0.5) * config_.resolution));
  }
}

void RoutePlanner::search(std::vector<std::uint8_t>& occupied, const Vec2& start, const Vec2& goal) {
  // A*, 8-connected, no corner cutting, cost = length x the mean factor of the two cells.
  const double res = config_.resolution;
  const std::size_t cells = occupied.size();
  auto factor = [&](std::size_t k) {
    const double c = clearance_[k];
    double f;
    if (c < free_floor()) {
      f = config_.tight_cost;
    } else {
      const double short_of_comfort =
          config_.comfort > 0.0 ? std::max(0.0, 1.0 - (c - free_floor()) / config_.comfort) : 0.0;
      f = 1.0 + config_.comfort_weight * short_of_comfort * short_of_comfort;
    }
    if (known_[k]) return f;
    return f * config_.unknown_cost * (shadow_[k] ? config_.shadow_cost : 1.0);
  };
  const Eigen::Vector2i s = cell_of(start), g = cell_of(goal);
  const std::size_t s_k = index_of(s.x(), s.y());
  const std::size_t g_k = index_of(g.x(), g.y());
  if (occupied[g_k]) return;
  occupied[s_k] = 0;  // a robot never stands in a wall; the grid may say so near one
  g_.assign(cells, std::numeric_limits<double>::infinity());
  parent_.assign(cells, -1);
  closed_.assign(cells, 0);
  auto heuristic = [&](int ix, int iy) {
    const double dx = std::abs(ix - g.x()), dy = std::abs(iy - g.y());
    return res * (std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
  };
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  g_[s_k] = 0.0;
  open.push({heuristic(s.x(), s.y()), s_k});
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const std::size_t k = open.top().second;
    open.pop();
    if (closed_[k]) continue;
    closed_[k] = 1;
    ++route_.expanded;
    if (k == g_k) break;
    const int ix = static_cast<int>(k % width_), iy = static_cast<int>(k / width_);
    const double f_k = factor(k);
    for (int n = 0; n < 8; ++n) {
      const int jx = ix + kDx[n], jy = iy + kDy[n];
      if (!in_raster(jx, jy)) continue;
      const std::size_t j = index_of(jx, jy);
      if (occupied[j] || closed_[j]) continue;
      const bool diagonal = n >= 4;
      if (diagonal && (occupied[index_of(jx, iy)] || occupied[index_of(ix, jy)])) continue;
      const double step = (diagonal ? std::sqrt(2.0) : 1.0) * res * 0.5 * (f_k + factor(j));
      if (g_[k] + step < g_[j]) {
        g_[j] = g_[k] + step;
        parent_[j] = static_cast<int>(k);
        open.push({g_[j] + heuristic(jx, jy), j});
      }
    }
  }
  if (!closed_[g_k]) return;
  route_.found = true;
  route_.cost = g_[g_k];
  for (long k = static_cast<long>(g_k); k >= 0; k = parent_[k]) {
    route_.path.push_back(center_of(static_cast<int>(k % width_), static_cast<int>(k / width_)));
  }
  std::reverse(route_.path.begin(), route_.path.end());
  route_.path.front() = start;
  route_.path.back() = goal;
  arc_.assign(route_.path.size(), 0.0);
  for (std::size_t i = 1; i < route_.path.size(); ++i) {
    arc_[i] = arc_[i - 1] + (route_.path[i] - route_.path[i - 1]).norm();
  }
  route_.length = arc_.back();
}

const Route& RoutePlanner::plan(const OccupancyGrid& grid, const Vec2& start, const Vec2& goal, const Tracks& tracks) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!start.allFinite() || !goal.allFinite()) {
    throw std::invalid_argument("route plan: the start and the goal must be finite");
  }
  const auto [lo, hi] = raster_bounds(grid, start, goal);
  if ((hi - lo).maxCoeff() > config_.max_extent) {
    std::ostringstream msg;
    msg << std::setprecision(6) << "route plan: the start, the goal and the explored area span " << (hi - lo).maxCoeff()
        << " m, more than route.max_extent = " << config_.max_extent << " m: is the goal that far, or the pose wrong?";
    throw std::invalid_argument(msg.str());
  }
  route_ = Route{};
  arc_.clear();
  remember_position(start);
  std::vector<std::uint8_t> walls = build_raster(grid, start, goal, tracks);
  // Shadows are walls first; only where that leaves no way to the goal are they crossed, at
  // shadow_cost per metre (the goal itself may lie in one: a corridor behind a seen wall).
  std::vector<std::uint8_t> blocked = walls;
  for (std::size_t k = 0; k < blocked.size(); ++k) blocked[k] |= shadow_[k];
  measure_clearance(blocked);
  search(blocked, start, goal);
  if (!route_.found && blocked != walls) {
    measure_clearance(walls);
    search(walls, start, goal);
  }
  route_.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return route_;
}

Vec2 RoutePlanner::waypoint(const Vec2& position, const Vec2& goal) const {
  if (!route_.found || route_.path.empty()) return goal;
  const auto& path = route_.path;
  std::size_t nearest = 0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double d = (path[i] - position).squaredNorm();
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  // A robot pressed against a wall still sees along the route from where it stands.
  const double floor = std::min(free_floor(), clearance(position));
  std::size_t chosen = std::min(nearest + 1, path.size() - 1);
  for (std::size_t i = nearest + 1; i < path.size() && arc_[i] - arc_[nearest] <= config_.lookahead; ++i) {
    if (!segment_clear(position, path[i], floor)) break;
    chosen = i;
  }
  return chosen + 1 == path.size() ? goal : path[chosen];
}

}  // namespace memnav
