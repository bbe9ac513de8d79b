#pragma once
// The generator's drawing tools, shared by the family builders (scene_generator.cpp), the car
// park around them (lot_layout.cpp): oriented boxes, the outline drawer and the slot-frame scene.
// Private to src/generator/.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "parkbench/core/footprint.hpp"
#include "parkbench/core/hash.hpp"
#include "parkbench/core/rng.hpp"
#include "parkbench/core/scenario.hpp"
#include "parkbench/generator/generator_config.hpp"
#include "parkbench/io/detail/polyline_ops.hpp"

namespace parkbench::generator::detail {

using ::parkbench::detail::ConvexRegion;

constexpr double kHalfPi = 1.5707963267948966;
//! Obstacles keep this far from the target footprint, so that the loader's clearing of the
//! target (1 mm) never cuts anything and a saved scene loads back unchanged [m].
constexpr double kTargetClearance_m = 0.05;
//! Coordinates are rounded to this grid: short files, and the same text wherever the last bits
//! of sin / cos differ between maths libraries [m, rad].
constexpr double kRound = 1e-4;

//! Rounds a coordinate to the kRound grid.
inline double round_to_grid(double v) { return std::round(v / kRound) * kRound; }

using ::parkbench::mix64;  // core/hash.hpp: distinct (seed, index) give distinct streams

inline double draw(Rng& rng, const Range& r) {
  return r.min == r.max ? r.min : rng.uniform(r.min, r.max);
}
inline double symmetric(Rng& rng, double half_width) {
  return rng.uniform(-half_width, half_width);
}
inline bool chance(Rng& rng, double p) { return rng.uniform() < p; }

inline Point2 rotate(const Point2& p, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * p.x - s * p.y, s * p.x + c * p.y};
}
inline double distance(const Point2& a, const Point2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}
inline Point2 add(const Point2& a, const Point2& b) { return {a.x + b.x, a.y + b.y}; }
inline Point2 scale(const Point2& a, double k) { return {a.x * k, a.y * k}; }

//! A parked car (or pillar) as an oriented box: centre, yaw (+x of the box), length, width.
struct Box {
  Point2 center{};
  double yaw_rad{0.0};
  double length_m{0.0};
  double width_m{0.0};
  bool contains(const Point2& p, double margin_m) const {
    const Point2 local = rotate({p.x - center.x, p.y - center.y}, -yaw_rad);
    return std::abs(local.x) <= 0.5 * length_m + margin_m &&
           std::abs(local.y) <= 0.5 * width_m + margin_m;
  }
  std::array<Point2, 4> corners() const {
    const double hl = 0.5 * length_m, hw = 0.5 * width_m;
    std::array<Point2, 4> out{};
    const Point2 local[4] = {{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}};
    for (int i = 0; i < 4; ++i)
      out[static_cast<std::size_t>(i)] = add(center, rotate(local[i], yaw_rad));
    return out;
  }
  double min_y() const {
    double y = center.y;
    for (const Point2& c : corners()) y = std::min(y, c.y);
    return y;
  }
  double max_y() const {
    double y = center.y;
    for (const Point2& c : corners()) y = std::max(y, c.y);
    return y;
  }
};

inline bool boxes_overlap(const Box& a, const Box& b, double margin_m) {
  for (const Point2& c : a.corners())
    if (b.contains(c, margin_m)) return true;
  for (const Point2& c : b.corners())
    if (a.contains(c, margin_m)) return true;
  return a.contains(b.center, margin_m) || b.contains(a.center, margin_m);
}

//! Parked cars keep this far from the target footprint and from each other [m]; more than
//! kTargetClearance_m, so that no outline fragment of a car is ever dropped near the target.
constexpr double kCarClearance_m = 0.1;

//! Does the box come within the region (a footprint grown by its margin)? Tests the box's edges
//! at 5 cm and the footprint's vertices inside the box.
inline bool box_meets_region(const Box& box, const ConvexRegion& region,
                             const Footprint::Vertices& footprint) {
  const auto c = box.corners();
  for (std::size_t e = 0; e < 4; ++e) {
    const Point2& a = c[e];
    const Point2& b = c[(e + 1) % 4];
    const int steps = static_cast<int>(std::ceil(distance(a, b) / 0.05));
    for (int k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      if (region.contains({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)})) return true;
    }
  }
  for (const Point2& v : footprint)
    if (box.contains(v, kCarClearance_m)) return true;
  return false;
}

//! Builds the scene in the slot frame.
class SceneBuilder {
public:
  SceneBuilder(const LevelConfig& level, const VehicleParams& vehicle, Rng& rng)
      : level_(level), vehicle_(vehicle), rng_(rng) {}

  //! Draws an outline as ParkBench's sensors see it: fragments of segment_length_m with gaps.
  //! `nodes` is an open polyline (repeat the first node at the end for a closed one).
  void draw_fragments(const std::vector<Point2>& nodes) {
    std::vector<double> cum(nodes.size(), 0.0);
    for (std::size_t i = 1; i < nodes.size(); ++i)
      cum[i] = cum[i - 1] + distance(nodes[i - 1], nodes[i]);
    const double total = cum.back();
    if (total <= 0.0) return;
    auto point_at = [&](double s) {
      std::size_t k = 1;
      while (k + 1 < nodes.size() && cum[k] < s) ++k;
      const double seg = cum[k] - cum[k - 1];
      const double t = seg > 0.0 ? (s - cum[k - 1]) / seg : 0.0;
      return Point2{nodes[k - 1].x + t * (nodes[k].x - nodes[k - 1].x),
                    nodes[k - 1].y + t * (nodes[k].y - nodes[k - 1].y)};
    };
    // A random phase, so that fragments and gaps do not always start at the same corner.
    double s = rng_.uniform(0.0, 0.5 * level_.gap_length_m.max);
    while (s < total - 1e-6) {
      const double end = std::min(total, s + draw(rng_, level_.segment_length_m));
      Polyline line;
      line.nodes.push_back(point_at(s));
      for (std::size_t i = 1; i + 1 < nodes.size(); ++i)
        if (cum[i] > s && cum[i] < end) line.nodes.push_back(nodes[i]);
      line.nodes.push_back(point_at(end));
      obstacles_.push_back(std::move(line));
      s = end;
      if (chance(rng_, level_.gap_prob)) s += draw(rng_, level_.gap_length_m);
    }
  }

  //! A parked car's outline with cropped corners; the end facing away from the aisle
  //! (`hidden_end` = +1 the box's +x end, -1 its -x end) is left out with hidden_side_prob.
  //! With facing_outline_prob only what a sensor in the aisle sees is drawn: the end facing the
  //! aisle and the near part of both sides.
  void draw_car(const Box& car, int hidden_end) {
    const double hl = 0.5 * car.length_m, hw = 0.5 * car.width_m;
    const double cl = std::min(0.3, 0.25 * car.length_m), cw = std::min(0.2, 0.25 * car.width_m);
    // Guarded, so that a level without the option draws no extra random number.
    if (level_.facing_outline_prob > 0.0 && chance(rng_, level_.facing_outline_prob)) {
      const double e = hidden_end > 0 ? -1.0 : 1.0;  // the visible end's side of the box
      const double side = std::max(cl + 0.05, draw(rng_, level_.facing_side_share) * car.length_m);
      const std::vector<Point2> local = {{e * (hl - side), -hw}, {e * (hl - cl), -hw},
                                         {e * hl, -hw + cw},     {e * hl, hw - cw},
                                         {e * (hl - cl), hw},    {e * (hl - side), hw}};
      std::vector<Point2> world;
      world.reserve(local.size());
      for (const Point2& p : local) world.push_back(add(car.center, rotate(p, car.yaw_rad)));
      draw_fragments(world);
      boxes_.push_back(car);
      return;
    }
    // Counter-clockwise from the -x end's lower corner, so that the -x end is the last edge.
    std::vector<Point2> local = {{-hl, -hw + cw}, {-hl + cl, -hw}, {hl - cl, -hw}, {hl, -hw + cw},
                                 {hl, hw - cw},   {hl - cl, hw},   {-hl + cl, hw}, {-hl, hw - cw}};
    if (hidden_end > 0) {
      // Start after the +x end instead, so that it is the edge left out.
      std::rotate(local.begin(), local.begin() + 4, local.end());
    }
    if (!chance(rng_, level_.hidden_side_prob)) local.push_back(local.front());
    std::vector<Point2> world;
    world.reserve(local.size());
    for (const Point2& p : local) world.push_back(add(car.center, rotate(p, car.yaw_rad)));
    draw_fragments(world);
    boxes_.push_back(car);
  }

  //! A closed outline (a bush, a kerbed island, an irregular pillar), drawn in fragments; `box`
  //! bounds it for the overlap tests of later obstacles.
  void draw_polygon(std::vector<Point2> vertices, const Box& box) {
    if (vertices.size() < 3) return;
    vertices.push_back(vertices.front());
    draw_fragments(vertices);
    boxes_.push_back(box);
  }

  void draw_pillar(const Box& pillar) {
    const auto c = pillar.corners();
    draw_fragments({c[0], c[1], c[2], c[3], c[0]});
    boxes_.push_back(pillar);
  }

  //! A kerb or wall (solid, fragmented) or fence (dashed) along y = y0 from x0 to x1.
  void draw_line(double x0, double x1, double y0, bool dashed) {
    if (!dashed) {
      draw_fragments({{x0, y0}, {x1, y0}});
      return;
    }
    for (double x = x0; x < x1;) {
      const double end = std::min(x1, x + rng_.uniform(0.8, 2.0));
      obstacles_.push_back(Polyline{{{x, y0}, {end, y0}}});
      x = end + rng_.uniform(0.3, 1.0);
    }
  }

  //! Slides `car` along `away` (a unit vector) in 2 cm steps until it keeps kCarClearance_m from
  //! the target footprint and from every box drawn so far; false when 2 m do not suffice.
  bool make_room(Box& car, const Footprint::Vertices& target, const Point2& away) const {
    const ConvexRegion region(target, kCarClearance_m);
    for (int step = 0; step <= 100; ++step) {
      if (!box_meets_region(car, region, target) && !overlaps_any_box(car, kCarClearance_m))
        return true;
      car.center = add(car.center, scale(away, 0.02));
    }
    return false;
  }

  bool overlaps_any_box(const Box& b, double margin_m) const {
    for (const Box& other : boxes_)
      if (boxes_overlap(b, other, margin_m)) return true;
    return false;
  }

  std::vector<Polyline>& obstacles() { return obstacles_; }
  const LevelConfig& level() const { return level_; }
  const VehicleParams& vehicle() const { return vehicle_; }
  Rng& rng() { return rng_; }

private:
  const LevelConfig& level_;
  const VehicleParams& vehicle_;
  Rng& rng_;
  std::vector<Polyline> obstacles_;
  std::vector<Box> boxes_;
};

struct LocalScene {
  Pose target{};
  double aisle_width_m{0.0};
  double row_half_length_m{0.0};  //!< the slot row spans x in [-this, +this]
  double back_y_m{0.0};           //!< the slot row's back line (< 0)
  double far_back_y_m{0.0};       //!< where the far side of the aisle ends (>= aisle width)
};

//! The car park around a row (LevelConfig's lot fields): what build_lot() drew, for the start.
struct LotLayout {
  bool present{false};
  double cross_x0_m{0.0};  //!< the cross aisle's free width spans x in [x0, x0 + width]
  double cross_width_m{0.0};
  double second_y0_m{0.0};  //!< the second aisle's free width spans y in [y0, y0 + width]
  double second_width_m{0.0};
};

//! The car park around the row: a cross aisle past the rows' +x end, a planted island and a
//! second aisle with its own row of cars beyond the far side, an outer wall with pillars.
//! Drawn after the row and its far side, from the builder's random stream.
LotLayout build_lot(SceneBuilder& b, const LocalScene& scene);

}  // namespace parkbench::generator::detail
