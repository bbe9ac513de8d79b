// The car park around a slot row (LevelConfig's lot fields), in the slot frame of
// generator_config.hpp: past the rows' +x end a cross aisle, beyond the far side a planted island,
// a second aisle and its row of parked cars, and an outer wall with pillars. The aisles stay
// open towards -x, as in a car park that goes on beyond the drawn part.
#include <algorithm>
#include <cmath>
#include <vector>

#include "scene_builder.hpp"

namespace parkbench::generator::detail {

namespace {

//! The straight line a -> b with its interior nodes every ~2 m pushed sideways by up to `jitter`:
//! a kerb or wall as built, not as drawn with a ruler.
std::vector<Point2> wobbly_line(Rng& rng, const Point2& a, const Point2& b, double jitter_m) {
  const double length = distance(a, b);
  const int pieces = std::max(1, static_cast<int>(std::round(length / 2.0)));
  const Point2 normal{-(b.y - a.y) / std::max(length, 1e-9), (b.x - a.x) / std::max(length, 1e-9)};
  std::vector<Point2> nodes;
  for (int k = 0; k <= pieces; ++k) {
    const double t = static_cast<double>(k) / pieces;
    Point2 p{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
    if (k > 0 && k < pieces) p = add(p, scale(normal, symmetric(rng, jitter_m)));
    nodes.push_back(p);
  }
  return nodes;
}

//! An axis-aligned box for overlap tests.
Box aligned_box(double x0, double x1, double y0, double y1) {
  Box box;
  box.center = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
  box.length_m = std::abs(x1 - x0);
  box.width_m = std::abs(y1 - y0);
  return box;
}

//! A bush: an irregular star-shaped outline of 7 to 11 vertices round `center`.
void draw_bush(SceneBuilder& b, const Point2& center, double radius_m) {
  Rng& rng = b.rng();
  const int n = 7 + static_cast<int>(rng.below(5));
  std::vector<Point2> vertices;
  for (int k = 0; k < n; ++k) {
    const double angle = 2.0 * kPi * (k + rng.uniform(-0.3, 0.3)) / n;
    const double r = radius_m * rng.uniform(0.7, 1.25);
    vertices.push_back({center.x + r * std::cos(angle), center.y + r * std::sin(angle)});
  }
  Box box;
  box.center = center;
  box.length_m = box.width_m = 2.5 * radius_m;
  b.draw_polygon(std::move(vertices), box);
}

//! A kerbed island x in [x0, x1], y in [y0, y1], its kerb a wobbly closed outline, with bushes
//! along its length inside it.
void draw_island(SceneBuilder& b, double x0, double x1, double y0, double y1) {
  const LevelConfig& l = b.level();
  Rng& rng = b.rng();
  const double jitter = std::min(l.outline_jitter_m, 0.25 * std::min(x1 - x0, y1 - y0));
  std::vector<Point2> kerb;
  const Point2 corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  for (int side = 0; side < 4; ++side) {
    std::vector<Point2> line = wobbly_line(rng, corners[side], corners[(side + 1) % 4], jitter);
    kerb.insert(kerb.end(), line.begin(), line.end() - 1);
  }
  b.draw_polygon(std::move(kerb), aligned_box(x0, x1, y0, y1));
  // Bushes along the island's long axis; a bush may spill over its kerb a little, as they do.
  const bool along_x = (x1 - x0) >= (y1 - y0);
  const double length = along_x ? x1 - x0 : y1 - y0;
  const double half_width = 0.5 * (along_x ? y1 - y0 : x1 - x0);
  for (double s = 1.5; s < length - 1.0; s += 3.0) {
    if (!chance(rng, l.bush_prob)) continue;
    const double radius = std::min(draw(rng, l.bush_radius_m), half_width + 0.2);
    const double t = s + symmetric(rng, 0.7);
    const Point2 center =
        along_x ? Point2{x0 + t, 0.5 * (y0 + y1)} : Point2{0.5 * (x0 + x1), y0 + t};
    draw_bush(b, center, radius);
  }
}

//! A pillar standing against a wall: a square of pillar_size_m with its corners moved by up to
//! outline_jitter_m / 2, an irregular concrete block rather than a perfect box.
void draw_pillar_at(SceneBuilder& b, const Point2& center) {
  const LevelConfig& l = b.level();
  Rng& rng = b.rng();
  const double half = 0.5 * draw(rng, l.pillar_size_m);
  std::vector<Point2> vertices;
  for (const Point2& c :
       {Point2{half, half}, Point2{-half, half}, Point2{-half, -half}, Point2{half, -half}})
    vertices.push_back({center.x + c.x + symmetric(rng, 0.5 * l.outline_jitter_m),
                        center.y + c.y + symmetric(rng, 0.5 * l.outline_jitter_m)});
  Box box;
  box.center = center;
  box.length_m = box.width_m = 2.0 * half + l.outline_jitter_m;
  b.draw_polygon(std::move(vertices), box);
}

}  // namespace

LotLayout build_lot(SceneBuilder& b, const LocalScene& scene) {
  const LevelConfig& l = b.level();
  Rng& rng = b.rng();
  const double aisle = scene.aisle_width_m;
  const double half = scene.row_half_length_m;
  const double back = scene.back_y_m;
  const double far_back = std::max(scene.far_back_y_m, aisle + 0.3);
  LotLayout lot;
  lot.present = true;
  // The rows end in a kerbed island, then the cross aisle. The island starts 0.3 m past the
  // row so that a parked car standing out of its slot never sits inside it.
  const double end_x0 = half + 0.3;
  const double end_x1 = end_x0 + draw(rng, l.island_width_m);
  lot.cross_x0_m = end_x1;
  lot.cross_width_m = draw(rng, l.cross_aisle_width_m);
  const double wall_x = lot.cross_x0_m + lot.cross_width_m;
  lot.second_y0_m = far_back + draw(rng, l.island_width_m);
  lot.second_width_m = draw(rng, l.second_aisle_width_m);
  const double second_top = lot.second_y0_m + lot.second_width_m;

  draw_island(b, end_x0, end_x1, back, -0.05);
  draw_island(b, end_x0, end_x1, aisle + 0.05, far_back);
  draw_island(b, -half, end_x1, far_back, lot.second_y0_m);

  // The row beyond the second aisle: cars facing it, their back ends at the row's back line.
  const double width = draw(rng, l.slot_width_m);
  const double depth = std::max(draw(rng, l.slot_depth_m), l.car_length_m.max + 0.3);
  for (double x = -half + rng.uniform(0.0, width); x < end_x1 - 0.5 * width; x += width) {
    if (!chance(rng, l.occupied_prob)) continue;
    Box car;
    car.length_m = draw(rng, l.car_length_m);
    car.width_m = draw(rng, l.car_width_m);
    car.yaw_rad = -0.5 * kPi + symmetric(rng, deg_to_rad(l.car_angle_deg));
    const double car_back = second_top + depth - 0.15 - rng.uniform(0.0, l.car_depth_offset_m);
    car.center = {x + symmetric(rng, l.car_offset_m), car_back - 0.5 * car.length_m};
    const double low = car.min_y() - (second_top + 0.05);
    if (low < 0.0) car.center.y -= low;
    b.draw_car(car, -1);
  }
  const double top = second_top + depth + 0.3;

  // The outer wall: behind the far row, along the cross aisle's far side and across its bottom.
  const double jitter = l.outline_jitter_m;
  b.draw_fragments(wobbly_line(rng, {-half, top}, {wall_x, top}, jitter));
  b.draw_fragments(wobbly_line(rng, {wall_x, top}, {wall_x, back - 0.5}, jitter));
  b.draw_fragments(wobbly_line(rng, {wall_x, back - 0.5}, {end_x0, back - 0.5}, jitter));
  // Pillars against the outer wall, one per 7.5 m of it with pillar_prob.
  for (double y = back + 1.0; y < top - 1.0; y += 7.5) {
    if (!chance(rng, l.pillar_prob)) continue;
    const double size = l.pillar_size_m.max;
    draw_pillar_at(b, {wall_x - 0.5 * size - 0.05, y + symmetric(rng, 1.0)});
  }
  return lot;
}

}  // namespace parkbench::generator::detail
