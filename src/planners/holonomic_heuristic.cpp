#include "parkbench/planners/holonomic_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <queue>
#include <utility>

#include "parkbench/core/error.hpp"

namespace parkbench {

int GridBox::cell(double coordinate_m) const {
  return static_cast<int>(std::lround(coordinate_m / resolution_m));
}

GridBox GridBox::around(const std::vector<Point2>& points, const std::vector<Point2>& extra,
                        double resolution_m) {
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0))
    throw Error(
        detail::field_message("GridBox", "resolution_m", resolution_m, "must be finite and > 0"));
  GridBox box;
  box.resolution_m = resolution_m;
  bool first = true;
  auto grow = [&](const Point2& p) {
    const int ix = box.cell(p.x), iy = box.cell(p.y);
    if (first) {
      box.min_x = box.max_x = ix;
      box.min_y = box.max_y = iy;
      first = false;
      return;
    }
    box.min_x = std::min(box.min_x, ix);
    box.max_x = std::max(box.max_x, ix);
    box.min_y = std::min(box.min_y, iy);
    box.max_y = std::max(box.max_y, iy);
  };
  for (const Point2& p : points) grow(p);
  for (const Point2& p : extra) grow(p);
  // The loader drops far outliers, but guard the allocation anyway (4M cells = 1 km at 0.5 m).
  const double cells = static_cast<double>(box.width()) * static_cast<double>(box.height());
  if (cells > 4.0e6)
    throw Error("GridBox: " + std::to_string(box.width()) + " x " + std::to_string(box.height()) +
                " cells at " + std::to_string(resolution_m) + " m is too large");
  return box;
}

HolonomicHeuristic::HolonomicHeuristic(const GridBox& box,
                                       const std::vector<Point2>& obstacle_points,
                                       const Point2& goal, double robot_radius_m,
                                       bool value_blocked_border,
                                       std::chrono::steady_clock::time_point deadline)
    : box_(box) {
  if (!(std::isfinite(robot_radius_m) && robot_radius_m >= 0.0))
    throw Error(detail::field_message("HolonomicHeuristic", "robot_radius_m", robot_radius_m,
                                      "must be finite and >= 0"));
  const std::size_t cells =
      static_cast<std::size_t>(box_.width()) * static_cast<std::size_t>(box_.height());
  blocked_.assign(cells, 0);
  cost_.assign(cells, kUnreachable);

  // A cell is blocked when its centre is within the robot radius of an obstacle point (the
  // original's obstacle_map, computed here per point over the cells it can reach).
  const double res = box_.resolution_m;
  const int reach = static_cast<int>(std::ceil(robot_radius_m / res)) + 1;
  const double r2 = robot_radius_m * robot_radius_m;
  for (const Point2& p : obstacle_points) {
    const int cx = box_.cell(p.x), cy = box_.cell(p.y);
    for (int iy = std::max(box_.min_y, cy - reach); iy <= std::min(box_.max_y, cy + reach); ++iy) {
      const double dy = iy * res - p.y;
      for (int ix = std::max(box_.min_x, cx - reach); ix <= std::min(box_.max_x, cx + reach);
           ++ix) {
        const double dx = ix * res - p.x;
        if (dx * dx + dy * dy <= r2) blocked_[static_cast<std::size_t>(flat(ix, iy))] = 1;
      }
    }
  }

  goal_x_ = box_.cell(goal.x);
  goal_y_ = box_.cell(goal.y);
  if (!box_.contains(goal_x_, goal_y_)) return;

  // Dijkstra with lazy deletion; ties popped by the smaller flat index, so the result (and the
  // order of work) is deterministic.
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::vector<unsigned char> closed(cells, 0);
  const int goal_flat = flat(goal_x_, goal_y_);
  cost_[static_cast<std::size_t>(goal_flat)] = 0.0;
  open.push({0.0, goal_flat});
  static constexpr int kDx[8] = {1, 0, -1, 0, -1, -1, 1, 1};
  static constexpr int kDy[8] = {0, 1, 0, -1, -1, 1, -1, 1};
  const double diagonal = std::sqrt(2.0);
  const int width = box_.width();
  constexpr int kPopsPerClockRead = 4096;
  for (int pops = 1; !open.empty(); ++pops) {
    if (pops % kPopsPerClockRead == 0 && std::chrono::steady_clock::now() > deadline) {
      timed_out_ = true;
      return;
    }
    const auto [c, id] = open.top();
    open.pop();
    if (closed[static_cast<std::size_t>(id)]) continue;
    closed[static_cast<std::size_t>(id)] = 1;
    ++reachable_;
    const int x = box_.min_x + id % width, y = box_.min_y + id / width;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (!box_.contains(nx, ny)) continue;
      const auto n = static_cast<std::size_t>(flat(nx, ny));
      if (closed[n]) continue;
      const double nc = c + (k < 4 ? 1.0 : diagonal);
      if (blocked_[n]) {
        if (value_blocked_border && (!blocked_[static_cast<std::size_t>(id)] || id == goal_flat))
          cost_[n] = std::min(cost_[n], nc);
        continue;
      }
      if (nc < cost_[n]) {
        cost_[n] = nc;
        open.push({nc, static_cast<int>(n)});
      }
    }
  }
}

double HolonomicHeuristic::cost(int ix, int iy) const {
  if (!box_.contains(ix, iy)) return kUnreachable;
  return cost_[static_cast<std::size_t>(flat(ix, iy))];
}

bool HolonomicHeuristic::blocked(int ix, int iy) const {
  if (!box_.contains(ix, iy)) return true;
  return blocked_[static_cast<std::size_t>(flat(ix, iy))] != 0;
}

}  // namespace parkbench
