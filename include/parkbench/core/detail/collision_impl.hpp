#pragma once
// The inline implementation of core/collision.hpp, which includes this file: the footprint as a
// cropped rectangle and the uniform-grid index behind CollisionChecker::collides(). No
// Boost.Geometry here: only the brute-force reference (core/collision_brute_force.hpp) uses it.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "parkbench/core/error.hpp"
#include "parkbench/core/limits.hpp"

namespace parkbench {
namespace detail::collision {

//! An obstacle segment (or a piece of one); a == b for a degenerate one.
struct Segment {
  Point2 a, b;
};

//! The (grown) footprint as a cropped rectangle centred on its geometric centre: the appendix B
//! octagon is the intersection of four slabs |x| <= hx, |y| <= hy, |cw x +- cl y| <= hd.
//! The safety margin offsets every edge outward by the margin (a mitred offset, the same growth
//! the loader uses to clear the target). The result is again a cropped rectangle with the same
//! chamfer angle, so one set of numbers serves the fast test and the Boost reference alike.
struct Octagon {
  double hx{0.0}, hy{0.0};       //!< half length / half width [m]
  double cl{0.0}, cw{0.0};       //!< crops [m]; both 0 when the shape is a plain rectangle
  double hd{0.0};                //!< half width of the chamfer slabs along (cw, +-cl)
  std::array<Point2, 4> half{};  //!< vertices 0..3 (4..7 are their negatives)

  Octagon(const VehicleParams& v, double margin) {
    hx = 0.5 * v.length + margin;
    hy = 0.5 * v.width + margin;
    if (v.crop_l > 0.0 && v.crop_w > 0.0) {
      // Offsetting the chamfer line by `margin` along its unit normal and the sides by `margin`
      // scales both crops by k (solve the offset line through the grown corner for k).
      const double k = 1.0 + margin * (v.crop_l + v.crop_w - std::hypot(v.crop_l, v.crop_w)) /
                                 (v.crop_l * v.crop_w);
      cl = k * v.crop_l;
      cw = k * v.crop_w;
    }
    hd = hx * cw + (hy - cw) * cl;
    half = {{{-hx + cl, -hy}, {hx - cl, -hy}, {hx, -hy + cw}, {hx, hy - cw}}};
  }

  //! Point in the centred vehicle frame; the boundary counts as inside.
  bool contains(double u, double v) const {
    return std::abs(u) <= hx && std::abs(v) <= hy && std::abs(cw * u + cl * v) <= hd &&
           std::abs(cw * u - cl * v) <= hd;
  }

  //! Segment in the centred vehicle frame; separating-axis test on the four slab normals and the
  //! segment's own normal, which is exact for a segment against a convex polygon. Touching counts.
  bool intersects(double ua, double va, double ub, double vb) const {
    if (std::min(ua, ub) > hx || std::max(ua, ub) < -hx) return false;
    if (std::min(va, vb) > hy || std::max(va, vb) < -hy) return false;
    const double pa = cw * ua + cl * va, pb = cw * ub + cl * vb;
    if (std::min(pa, pb) > hd || std::max(pa, pb) < -hd) return false;
    const double qa = cw * ua - cl * va, qb = cw * ub - cl * vb;
    if (std::min(qa, qb) > hd || std::max(qa, qb) < -hd) return false;
    // Segment normal: the octagon is centrally symmetric, so its support is max |v_i . n| over
    // half the vertices. A zero-length segment has n = 0, leaving the four slabs (point test).
    const double nx = va - vb, ny = ub - ua;
    const double offset = std::abs(nx * ua + ny * va);
    double support = 0.0;
    for (const Point2& h : half) support = std::max(support, std::abs(nx * h.x + ny * h.y));
    return offset <= support;
  }

  //! The eight vertices in the rear-axle frame (centre at x = center_x), counter-clockwise.
  std::array<Point2, 8> vertices(double center_x) const {
    std::array<Point2, 8> out{};
    for (int i = 0; i < 4; ++i) {
      out[i] = {center_x + half[i].x, half[i].y};
      out[i + 4] = {center_x - half[i].x, -half[i].y};
    }
    return out;
  }
};

//! Uniform grid over the obstacle items, compressed-row layout with the items themselves stored
//! in cell order, so that a row of cells is one contiguous range. Every item is registered once,
//! in the cell of its midpoint; a query grows its box by the largest item half-length instead,
//! which removes de-duplication from the hot path. When the extent would need too many cells
//! (a stray far-away obstacle from a direct user), cells are hashed into buckets instead: a
//! bucket shared by two cells only adds candidates, and candidates are tested exactly.
template <class Item>
class Grid {
public:
  void build(std::vector<Item> items, std::vector<Point2> keys, double min_x, double min_y,
             double cell, std::int64_t nx, std::int64_t ny, std::uint64_t buckets) {
    min_x_ = min_x;
    min_y_ = min_y;
    inv_cell_ = 1.0 / cell;
    nx_ = nx;
    ny_ = ny;
    mask_ = buckets == 0 ? 0 : buckets - 1;
    const std::size_t slots = buckets == 0 ? static_cast<std::size_t>(nx * ny) : buckets;
    start_.assign(slots + 1, 0);
    std::vector<std::uint32_t> slot_of(items.size());
    for (std::size_t k = 0; k < items.size(); ++k) {
      slot_of[k] = static_cast<std::uint32_t>(slot(cell_x(keys[k].x), cell_y(keys[k].y)));
      ++start_[slot_of[k] + 1];
    }
    for (std::size_t s = 0; s < slots; ++s) start_[s + 1] += start_[s];
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    items_.resize(items.size());
    for (std::size_t k = 0; k < items.size(); ++k) items_[fill[slot_of[k]]++] = items[k];
  }

  std::int64_t cell_x(double x) const { return clamp_cell((x - min_x_) * inv_cell_, nx_); }
  std::int64_t cell_y(double y) const { return clamp_cell((y - min_y_) * inv_cell_, ny_); }
  bool empty() const { return items_.empty(); }

  //! Calls visit(item) for every item registered in cells [i0, i1] x [j0, j1] until it returns
  //! true. Returns whether one did.
  template <class Visit>
  bool any_in(std::int64_t i0, std::int64_t i1, std::int64_t j0, std::int64_t j1,
              Visit&& visit) const noexcept {
    if (items_.empty()) return false;
    const Item* data = items_.data();
    for (std::int64_t j = j0; j <= j1; ++j) {
      if (mask_ == 0) {
        const std::uint32_t* row = start_.data() + j * nx_;
        for (std::uint32_t k = row[i0], end = row[i1 + 1]; k < end; ++k)
          if (visit(data[k])) return true;
        continue;
      }
      for (std::int64_t i = i0; i <= i1; ++i) {
        const std::uint64_t s = slot(i, j);
        for (std::uint32_t k = start_[s], end = start_[s + 1]; k < end; ++k)
          if (visit(data[k])) return true;
      }
    }
    return false;
  }

private:
  static std::int64_t clamp_cell(double f, std::int64_t n) {
    const double c = std::floor(f);
    if (!(c > 0.0)) return 0;
    return c >= static_cast<double>(n - 1) ? n - 1 : static_cast<std::int64_t>(c);
  }
  std::uint64_t slot(std::int64_t i, std::int64_t j) const {
    if (mask_ == 0) return static_cast<std::uint64_t>(j * nx_ + i);
    const auto h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL ^
                   static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL;
    return (h ^ (h >> 29)) & mask_;
  }

  double min_x_{0.0}, min_y_{0.0}, inv_cell_{1.0};
  std::int64_t nx_{1}, ny_{1};
  std::uint64_t mask_{0};  //!< 0: dense grid; else hashed, buckets - 1
  std::vector<std::uint32_t> start_;
  std::vector<Item> items_;
};

//! Coordinates beyond this are rejected: they would overflow the grid's extent arithmetic.
inline constexpr double kMaxCoordinate = 1e9;  // [m]

inline bool usable(const Point2& p) {
  return std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate;  // false for NaN
}

inline std::string bad_coordinate(const std::string& where, const Point2& p) {
  return "CollisionChecker: " + where + " = (" + std::to_string(p.x) + ", " + std::to_string(p.y) +
         "): must be finite and within 1e9 m of the origin";
}

// The memory bound of a scene (limits.hpp): checked before the index is built.
inline void check_obstacle_count(const std::vector<Polyline>& polylines,
                                 const std::vector<Point2>& points) {
  std::size_t nodes = 0;
  for (const Polyline& line : polylines) nodes += line.nodes.size();
  if (points.size() > kMaxObstaclePoints || nodes > kMaxObstaclePoints)
    throw Error("CollisionChecker: " + std::to_string(points.size()) + " obstacle points and " +
                std::to_string(nodes) + " polyline nodes; each may be at most " +
                std::to_string(kMaxObstaclePoints));
}

}  // namespace detail::collision

struct CollisionChecker::Impl {
  using Octagon = detail::collision::Octagon;
  using Segment = detail::collision::Segment;
  template <class Item>
  using Grid = detail::collision::Grid<Item>;
  Footprint footprint;
  Octagon shape;
  double center_x{0.0};           //!< geometric centre ahead of the rear axle [m]
  std::vector<Segment> segments;  //!< the original segments, for the reference test
  std::vector<Point2> points;
  Grid<Segment> segment_grid;  //!< pieces of at most half a cell
  Grid<Point2> point_grid;
  //! Segments too long to cut into pieces (> kMaxPieces of them): tested on every query, behind
  //! a box check. Real scenes have none; they stop one stray long edge from bloating the index.
  std::vector<Segment> long_segments;
  static constexpr double kMaxPieces = 512.0;
  double min_x{0.0}, max_x{-1.0}, min_y{0.0}, max_y{-1.0};  //!< bounds of the item keys
  double inflate{0.0};                                      //!< largest piece half-length [m]

  Impl(const std::vector<Polyline>& polylines, const std::vector<Point2>& pts,
       const VehicleParams& vehicle, const CollisionConfig& config)
      : footprint(vehicle),
        shape(vehicle, config.safety_margin_m),
        center_x(vehicle.center_offset()),
        points(pts) {
    config.validate();
    for (std::size_t l = 0; l < polylines.size(); ++l) {
      const auto& nodes = polylines[l].nodes;
      for (std::size_t n = 0; n < nodes.size(); ++n)
        if (!detail::collision::usable(nodes[n]))
          throw Error(detail::collision::bad_coordinate(
              "polylines[" + std::to_string(l) + "].nodes[" + std::to_string(n) + "]", nodes[n]));
      // A single-node polyline is a point obstacle: keep it as a zero-length segment.
      if (nodes.size() == 1) segments.push_back({nodes[0], nodes[0]});
      for (std::size_t n = 1; n < nodes.size(); ++n) segments.push_back({nodes[n - 1], nodes[n]});
    }
    for (std::size_t k = 0; k < points.size(); ++k)
      if (!detail::collision::usable(points[k]))
        throw Error(
            detail::collision::bad_coordinate("points[" + std::to_string(k) + "]", points[k]));
    build_index(config.cell_size_m);
  }

  void build_index(double cell_size) {
    // Pieces no longer than half a cell keep the query's growth (inflate) small.
    const double piece_max = 0.5 * cell_size;
    std::vector<Segment> pieces;
    std::vector<Point2> piece_keys;
    for (const Segment& s : segments) {
      const double length = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
      const double steps_d = std::max(1.0, std::ceil(length / piece_max));
      if (steps_d > kMaxPieces) {
        long_segments.push_back(s);
        continue;
      }
      const auto steps = static_cast<std::size_t>(steps_d);
      Point2 from = s.a;
      for (std::size_t k = 1; k <= steps; ++k) {
        const double t = static_cast<double>(k) / static_cast<double>(steps);
        const Point2 to =
            k == steps ? s.b : Point2{s.a.x + t * (s.b.x - s.a.x), s.a.y + t * (s.b.y - s.a.y)};
        pieces.push_back({from, to});
        piece_keys.push_back({0.5 * (from.x + to.x), 0.5 * (from.y + to.y)});
        inflate = std::max(inflate, 0.5 * std::hypot(to.x - from.x, to.y - from.y));
        from = to;
      }
    }
    min_x = min_y = std::numeric_limits<double>::infinity();
    max_x = max_y = -std::numeric_limits<double>::infinity();
    auto extend = [&](const Point2& p) {
      min_x = std::min(min_x, p.x);
      max_x = std::max(max_x, p.x);
      min_y = std::min(min_y, p.y);
      max_y = std::max(max_y, p.y);
    };
    for (const Point2& p : piece_keys) extend(p);
    for (const Point2& p : points) extend(p);
    if (pieces.empty() && points.empty()) {
      min_x = min_y = 0.0;  // empty box; collides() sees empty grids and skips it
      max_x = max_y = -1.0;
      return;
    }

    // Bound the cells one query visits (at most ~64 per axis) and the cell index range.
    const double span = 2.0 * std::hypot(shape.hx, shape.hy);
    const double extent = std::max(max_x - min_x, max_y - min_y);
    const double cell = std::max({cell_size, span / 64.0, extent / 1e12});
    const auto nx = static_cast<std::int64_t>((max_x - min_x) / cell) + 1;
    const auto ny = static_cast<std::int64_t>((max_y - min_y) / cell) + 1;
    const std::size_t total = pieces.size() + points.size();
    const double dense_cap = std::max(65536.0, 16.0 * static_cast<double>(total));
    std::uint64_t buckets = 0;
    if (static_cast<double>(nx) * static_cast<double>(ny) > dense_cap) {
      buckets = 16;
      while (buckets < 2 * total) buckets *= 2;
    }
    segment_grid.build(std::move(pieces), std::move(piece_keys), min_x, min_y, cell, nx, ny,
                       buckets);
    point_grid.build(points, points, min_x, min_y, cell, nx, ny, buckets);
  }

  bool collides(const Pose& pose) const noexcept {
    if (!is_finite(pose)) return true;
    const double c = std::cos(pose.heading_rad), s = std::sin(pose.heading_rad);
    const double cx = pose.x + c * center_x, cy = pose.y + s * center_x;
    // Axis-aligned box of the rotated rectangle that encloses the octagon.
    const double box_x = std::abs(c) * shape.hx + std::abs(s) * shape.hy;
    const double box_y = std::abs(s) * shape.hx + std::abs(c) * shape.hy;
    auto segment_hits = [&](const Segment& seg) {
      const double ax = seg.a.x - cx, ay = seg.a.y - cy, bx = seg.b.x - cx, by = seg.b.y - cy;
      return shape.intersects(c * ax + s * ay, c * ay - s * ax, c * bx + s * by, c * by - s * bx);
    };
    for (const Segment& seg : long_segments) {
      if (std::max(seg.a.x, seg.b.x) < cx - box_x || std::min(seg.a.x, seg.b.x) > cx + box_x ||
          std::max(seg.a.y, seg.b.y) < cy - box_y || std::min(seg.a.y, seg.b.y) > cy + box_y)
        continue;
      if (segment_hits(seg)) return true;
    }
    if (segment_grid.empty() && point_grid.empty()) return false;
    // Grown by `inflate`, since items are registered at their midpoints only.
    const double ex = box_x + inflate, ey = box_y + inflate;
    if (cx + ex < min_x || cx - ex > max_x || cy + ey < min_y || cy - ey > max_y) return false;
    const Grid<Segment>& g = segment_grid;
    const std::int64_t i0 = g.cell_x(cx - ex), i1 = g.cell_x(cx + ex);
    const std::int64_t j0 = g.cell_y(cy - ey), j1 = g.cell_y(cy + ey);
    // Candidates go into the centred vehicle frame once, then meet the octagon's slabs.
    if (segment_grid.any_in(i0, i1, j0, j1, segment_hits)) return true;
    return point_grid.any_in(i0, i1, j0, j1, [&](const Point2& p) {
      const double dx = p.x - cx, dy = p.y - cy;
      return shape.contains(c * dx + s * dy, c * dy - s * dx);
    });
  }
};

inline CollisionChecker::CollisionChecker(const Scenario& scenario, const VehicleParams& vehicle,
                                          const CollisionConfig& config)
    : CollisionChecker(scenario.obstacles, scenario.obstacle_points, vehicle, config) {}

inline CollisionChecker::CollisionChecker(const std::vector<Polyline>& polylines,
                                          const std::vector<Point2>& points,
                                          const VehicleParams& vehicle,
                                          const CollisionConfig& config)
    : impl_((detail::collision::check_obstacle_count(polylines, points),
             std::make_unique<Impl>(polylines, points, vehicle, config))) {}

inline CollisionChecker::~CollisionChecker() = default;
inline CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
inline CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

inline bool CollisionChecker::collides(const Pose& pose) const noexcept {
  return impl_->collides(pose);
}
inline const Footprint& CollisionChecker::footprint() const { return impl_->footprint; }
inline std::size_t CollisionChecker::num_segments() const { return impl_->segments.size(); }
inline std::size_t CollisionChecker::num_points() const { return impl_->points.size(); }

}  // namespace parkbench
