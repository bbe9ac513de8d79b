// World: a scenario prepared for simulation (collision checker, bounds, obstacle-point grid).
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "parkbench/core/error.hpp"
#include "parkbench/core/limits.hpp"
#include "parkbench/env/parking_env.hpp"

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
    if (ids.empty() || !(range >= 0.0) || !is_finite(p)) return false;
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
  if (!is_finite(scenario.start) || !is_finite(scenario.target))
    throw Error("World: scenario '" + scenario.name + "' has a non-finite start or target");
  // Before the checker and the point grid see them.
  if (!obstacles_finite(scenario))
    throw Error("World: scenario '" + scenario.name + "' has a non-finite obstacle coordinate");
  return scenario;
}
}  // namespace

World::World(Scenario scenario, const EnvConfig& config)
    : scenario_(within_limits(std::move(scenario))),
      checker_(scenario_, config.vehicle, config.collision) {
  // Out-of-bounds box: start, target, every obstacle point and polyline node, grown by the margin.
  bounds_ = {scenario_.start.x, scenario_.start.y, scenario_.start.x, scenario_.start.y};
  grow(bounds_, scenario_.target.x, scenario_.target.y);
  for (const Point2& p : scenario_.obstacle_points) grow(bounds_, p.x, p.y);
  for (const Polyline& line : scenario_.obstacles)
    for (const Point2& p : line.nodes) grow(bounds_, p.x, p.y);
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

namespace {

// fast_atan2 without branches: the quadrant tests are selects, so a loop over points vectorises
// (the branches were taken at random, one misprediction per test). For Real = double it gives
// the same bits as the branchy original (test_sector_points); the float instance serves the
// single-precision pass of sector_keys.
template <class Real>
inline Real atan2_approx(Real y, Real x) {
  const Real ax = std::abs(x), ay = std::abs(y);
  const Real hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  const Real z = lo / (hi == Real(0) ? Real(1) : hi), z2 = z * z;  // (0, 0) gives 0
  // Minimax polynomial for atan on [0, 1], |error| < 2e-5 rad.
  const Real a0 =
      z * (Real(0.9998660) +
           z2 * (Real(-0.3302995) +
                 z2 * (Real(0.1801410) + z2 * (Real(-0.0851330) + z2 * Real(0.0208351)))));
  // Every candidate is computed before it is selected: floating-point operations may not be
  // hoisted out of a branch (-ftrapping-math), but a select of computed values vectorises.
  const Real a0_mirrored = Real(1.5707963267948966) - a0;
  const Real a1 = ay > ax ? a0_mirrored : a0;
  const Real a1_mirrored = Real(3.141592653589793) - a1;
  const Real a2 = x < Real(0) ? a1_mirrored : a1;
  const Real a2_negated = -a2;
  return y < Real(0) ? a2_negated : a2;
}

inline int sector_of(double dx, double dy, int sectors) {
  const double a = atan2_approx<double>(dy, dx);
  const double a_wrapped = a + 6.283185307179586;
  const int k = static_cast<int>((a < 0.0 ? a_wrapped : a) * (sectors / 6.283185307179586));
  return k < 0 ? 0 : (k > sectors - 1 ? sectors - 1 : k);
}

// x86-64: AVX-512 and AVX2 copies beside the baseline one, picked at load time (eight or four
// doubles a lane instead of two). This file is built with -ffp-contract=off, so no copy fuses a
// multiply and an add and all three give the same bits.
#if defined(__x86_64__) && defined(__ELF__) && (defined(__GNUC__) || defined(__clang__))
#define PARKBENCH_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define PARKBENCH_SIMD_CLONES
#endif

//! Marks a point whose sector the single-precision pass leaves to sector_of.
constexpr int kSectorUndecided = -2;

//! The branch-free pass of sector_points over n points: each point's squared distance to the
//! centre and its key, -1 when farther than sqrt(range2) from p, else its sector, or
//! kSectorUndecided when the point lies within `edge_band` (in sector widths) of a sector edge.
//! The single-precision angle differs from sector_of's double one by about 1e-6 rad, so away
//! from the edges both give the same sector; near them the caller asks sector_of.
PARKBENCH_SIMD_CLONES
void sector_keys(const double* xs, const double* ys, std::size_t n, Point2 p, Point2 center,
                 double c, double s, double range2, int sectors, float edge_band, int* key,
                 double* dist2) {
  const float per_rad = static_cast<float>(sectors / 6.283185307179586);
  const float cf = static_cast<float>(c), sf = static_cast<float>(s);
  for (std::size_t i = 0; i < n; ++i) {
    const double px = xs[i] - p.x, py = ys[i] - p.y;
    const double dx = xs[i] - center.x, dy = ys[i] - center.y;
    dist2[i] = dx * dx + dy * dy;
    // The rotation in single precision (twice the lanes): its error is relative to |(dx, dy)|,
    // a few 1e-7 rad of angle at any distance, far inside the edge band.
    const float fx = static_cast<float>(dx), fy = static_cast<float>(dy);
    const float a = atan2_approx<float>(-sf * fx + cf * fy, cf * fx + sf * fy);
    const float a_wrapped = a + 6.2831853f;
    const float t = (a < 0.0f ? a_wrapped : a) * per_rad;  // in [0, sectors]
    const int k = static_cast<int>(t);
    const float frac = t - static_cast<float>(k);
    const bool near_edge = frac < edge_band || frac > 1.0f - edge_band;
    const int sector = near_edge ? kSectorUndecided : k;
    key[i] = px * px + py * py > range2 ? -1 : sector;
  }
}

}  // namespace

double fast_atan2(double y, double x) { return atan2_approx<double>(y, x); }

int angular_sector(double dx, double dy, int sectors) { return sector_of(dx, dy, sectors); }

void World::sector_points(const Point2& p, const Point2& center, double heading_rad, double range,
                          int sectors, std::vector<int>& out) const {
  out.clear();
  const PointGrid& g = *grid_;
  if (sectors <= 0 || !g.in_reach(p, range) || !std::isfinite(center.x) ||
      !std::isfinite(center.y) || !std::isfinite(heading_rad))
    return;
  const double range2 = range * range;

  // Best (squared distance to the centre, index) per sector; thread-local as in nearest_points,
  // and the keys of one block of points on the stack.
  thread_local std::vector<Candidate> best;
  best.assign(static_cast<std::size_t>(sectors), {std::numeric_limits<double>::infinity(), -1});
  constexpr std::size_t kBlock = 256;
  int key[kBlock];
  double dist2[kBlock];
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  // Sector edges within this many sector widths of a point's single-precision angle: 1e-4 rad
  // (about 50 times the angle's rounding) plus the rounding of the product with `sectors`.
  // From about 30,000 sectors on, the band covers every point and the double path decides all.
  const float edge_band = static_cast<float>(1e-4 * sectors / 6.283185307179586 + 1e-6 * sectors);
  const int x0 = std::clamp(static_cast<int>(std::floor((p.x - range - g.origin_x) / kPointCell_m)),
                            0, g.nx - 1);
  const int x1 = std::clamp(static_cast<int>(std::floor((p.x + range - g.origin_x) / kPointCell_m)),
                            0, g.nx - 1);
  const int y0 = std::clamp(static_cast<int>(std::floor((p.y - range - g.origin_y) / kPointCell_m)),
                            0, g.ny - 1);
  const int y1 = std::clamp(static_cast<int>(std::floor((p.y + range - g.origin_y) / kPointCell_m)),
                            0, g.ny - 1);
  for (int iy = y0; iy <= y1; ++iy) {
    const std::size_t row = static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx);
    const auto begin = static_cast<std::size_t>(g.cell_start[row + static_cast<std::size_t>(x0)]);
    const auto end = static_cast<std::size_t>(g.cell_start[row + static_cast<std::size_t>(x1) + 1]);
    // Cells x0..x1 of a row are contiguous. Two passes over blocks of points: a branch-free one
    // that the compiler vectorises gives each point its key and squared distance, then a scalar
    // one keeps the best per sector.
    for (std::size_t block = begin; block < end; block += kBlock) {
      const std::size_t count = std::min(kBlock, end - block);
      sector_keys(g.xs.data() + block, g.ys.data() + block, count, p, center, c, s, range2, sectors,
                  edge_band, key, dist2);
      for (std::size_t i = 0; i < count; ++i) {
        int sector = key[i];
        if (sector == -1) continue;
        if (sector == kSectorUndecided) {  // near an edge: the double-precision answer decides
          const double dx = g.xs[block + i] - center.x, dy = g.ys[block + i] - center.y;
          sector = sector_of(c * dx + s * dy, -s * dx + c * dy, sectors);
        }
        const Candidate cand{dist2[i], g.ids[block + i]};
        Candidate& slot = best[static_cast<std::size_t>(sector)];
        if (slot.second < 0 || cand < slot) slot = cand;
      }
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
