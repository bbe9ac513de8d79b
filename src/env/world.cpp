// World: a scenario prepared for simulation (collision checker, bounds, obstacle-point grid).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "parkbench/env.hpp"
#include "parkbench/error.hpp"
#include "parkbench/limits.hpp"

namespace parkbench {
namespace {

//! Edge of a point-grid cell [m]. ParkBench points lie 0.1 m apart along the contours, so a 2 m
//! cell holds a few tens of them: the 64 nearest are usually found within two rings of cells.
constexpr double kPointCell_m = 2.0;

void grow(Bounds& box, double x, double y) {
  box.min_x = std::min(box.min_x, x);
  box.min_y = std::min(box.min_y, y);
  box.max_x = std::max(box.max_x, x);
  box.max_y = std::max(box.max_y, y);
}

//! (squared distance, point index): compared lexicographically, so ties in distance are broken
//! by the smaller index and the k nearest form a unique, visit-order-independent set.
using Candidate = std::pair<double, int>;

}  // namespace

//! Uniform grid over the obstacle points in compressed-row form: the points of cell c are
//! xs/ys/ids[cell_start[c] .. cell_start[c + 1]), each cell's points in increasing index order.
struct World::PointGrid {
  double origin_x{0.0}, origin_y{0.0};  //!< lower-left corner of cell (0, 0) [m]
  double max_x{0.0}, max_y{0.0};        //!< upper-right corner of the points' box [m]
  int nx{0}, ny{0};
  std::vector<int> cell_start;
  std::vector<double> xs, ys;
  std::vector<int> ids;

  explicit PointGrid(const std::vector<Point2>& points) {
    if (points.empty()) return;
    origin_x = max_x = points[0].x;
    origin_y = max_y = points[0].y;
    for (const Point2& p : points) {
      origin_x = std::min(origin_x, p.x);
      origin_y = std::min(origin_y, p.y);
      max_x = std::max(max_x, p.x);
      max_y = std::max(max_y, p.y);
    }
    nx = static_cast<int>((max_x - origin_x) / kPointCell_m) + 1;
    ny = static_cast<int>((max_y - origin_y) / kPointCell_m) + 1;
    const std::size_t cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    if (cells > (std::size_t{1} << 22))
      throw Error("World: obstacle points span " + std::to_string(max_x - origin_x) + " x " +
                  std::to_string(max_y - origin_y) + " m, too large for the point grid");
    std::vector<int> cell_of(points.size());
    cell_start.assign(cells + 1, 0);
    for (std::size_t i = 0; i < points.size(); ++i) {
      cell_of[i] = cell_index(points[i].x, points[i].y);
      ++cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start[c + 1] += cell_start[c];
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    xs.resize(points.size());
    ys.resize(points.size());
    ids.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto slot = static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++);
      xs[slot] = points[i].x;
      ys[slot] = points[i].y;
      ids[slot] = static_cast<int>(i);
    }
  }

  //! True when some point may lie within `range` of p: p and range are valid and the points'
  //! box is within reach (which also keeps the callers' cell arithmetic bounded).
  bool in_reach(const Point2& p, double range) const {
    if (ids.empty() || !(range >= 0.0) || !std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    const double gap_x = std::max({origin_x - p.x, p.x - max_x, 0.0});
    const double gap_y = std::max({origin_y - p.y, p.y - max_y, 0.0});
    return gap_x * gap_x + gap_y * gap_y <= range * range;
  }

  int cell_index(double x, double y) const {
    const int cx = std::clamp(static_cast<int>((x - origin_x) / kPointCell_m), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((y - origin_y) / kPointCell_m), 0, ny - 1);
    return cy * nx + cx;
  }
};

namespace {
// Checked before the collision checker and the point grid are built from the points.
Scenario within_limits(Scenario scenario) {
  if (scenario.obstacle_points.size() > kMaxObstaclePoints)
    throw Error("World: scenario '" + scenario.name + "' has " +
                std::to_string(scenario.obstacle_points.size()) +
                " obstacle points, more than the limit of " + std::to_string(kMaxObstaclePoints));
  return scenario;
}
}  // namespace

World::World(Scenario scenario, const EnvConfig& config)
    : scenario_(within_limits(std::move(scenario))),
      checker_(scenario_, config.vehicle, config.collision) {
  if (!is_finite(scenario_.start) || !is_finite(scenario_.target))
    throw Error("World: scenario '" + scenario_.name + "' has a non-finite start or target");

  // Out-of-bounds box: start, target, every obstacle point and polyline node, grown by the margin.
  bounds_ = {scenario_.start.x, scenario_.start.y, scenario_.start.x, scenario_.start.y};
  grow(bounds_, scenario_.target.x, scenario_.target.y);
  for (const Point2& p : scenario_.obstacle_points) grow(bounds_, p.x, p.y);
  for (const Polyline& line : scenario_.obstacles)
    for (const Point2& p : line.nodes) grow(bounds_, p.x, p.y);
  if (!std::isfinite(bounds_.min_x + bounds_.min_y + bounds_.max_x + bounds_.max_y))
    throw Error("World: scenario '" + scenario_.name + "' has a non-finite obstacle coordinate");
  bounds_.min_x -= config.bounds_margin_m;
  bounds_.min_y -= config.bounds_margin_m;
  bounds_.max_x += config.bounds_margin_m;
  bounds_.max_y += config.bounds_margin_m;
  grid_ = std::make_shared<const PointGrid>(scenario_.obstacle_points);
}

void World::nearest_points(const Point2& p, double range, int max_count,
                           std::vector<int>& out) const {
  out.clear();
  const PointGrid& g = *grid_;
  if (max_count <= 0 || !g.in_reach(p, range)) return;
  const double range2 = range * range;

  // Thread-local scratch: the World is shared read-only between threads. It is reserved for
  // every point of the scene, so once a thread has queried its largest scene it never allocates.
  thread_local std::vector<Candidate> found;
  found.clear();
  if (found.capacity() < g.ids.size()) found.reserve(g.ids.size());
  const auto count = static_cast<std::size_t>(max_count);
  double bound2 = range2;  // candidates beyond this cannot make the result

  const int cx = static_cast<int>(std::floor((p.x - g.origin_x) / kPointCell_m));
  const int cy = static_cast<int>(std::floor((p.y - g.origin_y) / kPointCell_m));
  auto visit = [&](int ix, int iy) {
    const std::size_t c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx) +
                          static_cast<std::size_t>(ix);
    const auto end = static_cast<std::size_t>(g.cell_start[c + 1]);
    for (auto k = static_cast<std::size_t>(g.cell_start[c]); k < end; ++k) {
      const double dx = g.xs[k] - p.x, dy = g.ys[k] - p.y;
      const double d2 = dx * dx + dy * dy;
      if (d2 <= bound2) found.emplace_back(d2, g.ids[k]);  // ties kept: the index decides
    }
  };
  // Keeps the `count` best candidates; their worst bounds all later ones.
  auto trim = [&] {
    if (found.size() < count) return;
    if (found.size() > count) {
      std::nth_element(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(count - 1),
                       found.end());
      found.resize(count);
    }
    bound2 = std::max_element(found.begin(), found.end())->first;
  };
  // Visit square rings of cells around p's cell. Every point in ring r >= 1 lies farther than
  // r - 1 cells plus p's distance to its own cell's nearest edge, so once `count` candidates
  // are nearer than that, no farther ring can contribute (the slack absorbs rounding).
  const double cell_x0 = g.origin_x + cx * kPointCell_m, cell_y0 = g.origin_y + cy * kPointCell_m;
  const double edge = std::max(0.0, std::min({p.x - cell_x0, cell_x0 + kPointCell_m - p.x,
                                              p.y - cell_y0, cell_y0 + kPointCell_m - p.y}));
  for (int r = 0;; ++r) {
    const double lower = r == 0 ? 0.0 : (r - 1) * kPointCell_m + edge - 1e-9;
    if (lower > range) break;
    if (r > 0) {
      trim();
      if (found.size() == count && bound2 < lower * lower) break;
    }
    const int y0 = std::max(cy - r, 0), y1 = std::min(cy + r, g.ny - 1);
    const int x0 = std::max(cx - r, 0), x1 = std::min(cx + r, g.nx - 1);
    for (int iy = y0; iy <= y1; ++iy) {
      if (iy == cy - r || iy == cy + r) {
        for (int ix = x0; ix <= x1; ++ix) visit(ix, iy);
      } else {
        if (cx - r >= 0 && cx - r < g.nx) visit(cx - r, iy);
        if (cx + r >= 0 && cx + r < g.nx) visit(cx + r, iy);
      }
    }
  }
  trim();
  std::sort(found.begin(), found.end());
  for (const Candidate& cand : found) out.push_back(cand.second);
}

double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay);
  if (hi == 0.0) return 0.0;
  const double z = std::min(ax, ay) / hi, z2 = z * z;
  // Minimax polynomial for atan on [0, 1], |error| < 2e-5 rad.
  double a = z * (0.9998660 + z2 * (-0.3302995 + z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
  if (ay > ax) a = 1.5707963267948966 - a;
  if (x < 0.0) a = 3.141592653589793 - a;
  return y < 0.0 ? -a : a;
}

int angular_sector(double dx, double dy, int sectors) {
  double a = fast_atan2(dy, dx);
  if (a < 0.0) a += 6.283185307179586;
  const int k = static_cast<int>(a * (sectors / 6.283185307179586));
  return std::clamp(k, 0, sectors - 1);
}

void World::sector_points(const Point2& p, const Point2& center, double heading_rad, double range,
                          int sectors, std::vector<int>& out) const {
  out.clear();
  const PointGrid& g = *grid_;
  if (sectors <= 0 || !g.in_reach(p, range) || !std::isfinite(center.x) ||
      !std::isfinite(center.y) || !std::isfinite(heading_rad))
    return;
  const double range2 = range * range;

  // Best (squared distance to the centre, index) per sector; thread-local as in nearest_points.
  thread_local std::vector<Candidate> best;
  best.assign(static_cast<std::size_t>(sectors), {std::numeric_limits<double>::infinity(), -1});
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  const int x0 = std::clamp(static_cast<int>(std::floor((p.x - range - g.origin_x) / kPointCell_m)), 0, g.nx - 1);
  const int x1 = std::clamp(static_cast<int>(std::floor((p.x + range - g.origin_x) / kPointCell_m)), 0, g.nx - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor((p.y - range - g.origin_y) / kPointCell_m)), 0, g.ny - 1);
  const int y1 = std::clamp(static_cast<int>(std::floor((p.y + range - g.origin_y) / kPointCell_m)), 0, g.ny - 1);
  for (int iy = y0; iy <= y1; ++iy) {
    const std::size_t row = static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx);
    const auto begin = static_cast<std::size_t>(g.cell_start[row + static_cast<std::size_t>(x0)]);
    const auto end = static_cast<std::size_t>(g.cell_start[row + static_cast<std::size_t>(x1) + 1]);
    for (std::size_t k = begin; k < end; ++k) {  // cells x0..x1 of a row are contiguous
      const double px = g.xs[k] - p.x, py = g.ys[k] - p.y;
      if (px * px + py * py > range2) continue;
      const double dx = g.xs[k] - center.x, dy = g.ys[k] - center.y;
      const Candidate cand {dx * dx + dy * dy, g.ids[k]};
      Candidate& slot = best[static_cast<std::size_t>(
          angular_sector(c * dx + s * dy, -s * dx + c * dy, sectors))];
      if (slot.second < 0 || cand < slot) slot = cand;
    }
  }
  for (const Candidate& cand : best)
    if (cand.second >= 0) out.push_back(cand.second);
}

WorldSet make_worlds(const std::vector<Scenario>& scenarios, const EnvConfig& config) {
  WorldSet worlds;
  worlds.reserve(scenarios.size());
  for (const Scenario& s : scenarios) worlds.push_back(std::make_shared<const World>(s, config));
  return worlds;
}

}  // namespace parkbench
