// Tests of the Reeds-Shepp curves: closed cases with known lengths, exactness of every formula on
// random pose pairs, the metric's symmetries and triangle inequality, bounds from below (distance,
// heading change) and from above (an independent Dubins solver, explicit manoeuvres), sampling,
// and a sweep that must produce all 48 words.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "parkbench/core/reeds_shepp.hpp"
#include "parkbench/core/rng.hpp"

using namespace parkbench;
using Catch::Matchers::Contains;

namespace {

constexpr std::uint64_t kSeed = 20240611;

double pose_error(const Pose& a, const Pose& b) {
  return std::max(std::hypot(a.x - b.x, a.y - b.y),
                  std::fabs(angle_diff(a.heading_rad, b.heading_rad)));
}

Pose random_pose(Rng& rng, double half_extent) {
  return {rng.uniform(-half_extent, half_extent), rng.uniform(-half_extent, half_extent),
          rng.uniform(-kPi, kPi)};
}

double shortest_length(const Pose& a, const Pose& b, double r) {
  const auto path = rs::shortest_path(a, b, r);
  REQUIRE(path.has_value());
  return path->total_length;
}

// Forward-only (Dubins) shortest length, an upper bound for Reeds-Shepp. Written independently of
// the code under test from the usual (d, alpha, beta) formulas; each candidate is verified by
// driving it, so a mistake here can only loosen the bound, never fail a correct planner.
double dubins_length(const Pose& a, const Pose& b, double r) {
  const double dx = (b.x - a.x) / r, dy = (b.y - a.y) / r, d = std::hypot(dx, dy);
  const double theta = d > 0.0 ? std::atan2(dy, dx) : 0.0;
  auto mod = [](double x) {
    x = std::fmod(x, 2.0 * kPi);
    return x < 0.0 ? x + 2.0 * kPi : x;
  };
  const double al = mod(a.heading_rad - theta), be = mod(b.heading_rad - theta);
  const double sa = std::sin(al), sb = std::sin(be), ca = std::cos(al), cb = std::cos(be);
  const double cab = std::cos(al - be);
  using rs::SegmentType;
  struct Cand {
    SegmentType t0, t1, t2;
    double l0, l1, l2;
  };
  std::vector<Cand> cands;
  const SegmentType L = SegmentType::Left, S = SegmentType::Straight, R = SegmentType::Right;
  if (double p2 = 2 + d * d - 2 * cab + 2 * d * (sa - sb); p2 >= 0) {  // LSL
    const double tmp = std::atan2(cb - ca, d + sa - sb);
    cands.push_back({L, S, L, mod(-al + tmp), std::sqrt(p2), mod(be - tmp)});
  }
  if (double p2 = 2 + d * d - 2 * cab + 2 * d * (sb - sa); p2 >= 0) {  // RSR
    const double tmp = std::atan2(ca - cb, d - sa + sb);
    cands.push_back({R, S, R, mod(al - tmp), std::sqrt(p2), mod(-be + tmp)});
  }
  if (double p2 = -2 + d * d + 2 * cab + 2 * d * (sa + sb); p2 >= 0) {  // LSR
    const double p = std::sqrt(p2);
    const double tmp = std::atan2(-ca - cb, d + sa + sb) - std::atan2(-2.0, p);
    cands.push_back({L, S, R, mod(-al + tmp), p, mod(-be + tmp)});
  }
  if (double p2 = d * d - 2 + 2 * cab - 2 * d * (sa + sb); p2 >= 0) {  // RSL
    const double p = std::sqrt(p2);
    const double tmp = std::atan2(ca + cb, d - sa - sb) - std::atan2(2.0, p);
    cands.push_back({R, S, L, mod(al - tmp), p, mod(be - tmp)});
  }
  if (double c = (6 - d * d + 2 * cab + 2 * d * (sa - sb)) / 8; std::fabs(c) <= 1) {  // RLR
    const double p = mod(2 * kPi - std::acos(c));
    const double t = mod(al - std::atan2(ca - cb, d - sa + sb) + p / 2);
    cands.push_back({R, L, R, t, p, mod(al - be - t + p)});
  }
  if (double c = (6 - d * d + 2 * cab + 2 * d * (sb - sa)) / 8; std::fabs(c) <= 1) {  // LRL
    const double p = mod(2 * kPi - std::acos(c));
    const double t = mod(-al - std::atan2(ca - cb, d + sa - sb) + p / 2);
    cands.push_back({L, R, L, t, p, mod(be - al - t + p)});
  }
  double best = std::numeric_limits<double>::infinity();
  for (const Cand& c : cands) {
    rs::Path path;
    path.segments = {{{c.t0, c.l0 * r}, {c.t1, c.l1 * r}, {c.t2, c.l2 * r}, {}, {}}};
    path.count = 3;
    if (pose_error(rs::end_pose(path, a, r), b) < 1e-6)
      best = std::min(best, (c.l0 + c.l1 + c.l2) * r);
  }
  return best;
}

// The 48 words of Reeds & Shepp (1990), Table 1, spelled as Path::word() does.
std::vector<std::string> all_48_words() {
  std::vector<std::string> words;
  auto add4 = [&](std::string w) {  // w with its time-flip, reflection and both
    auto flip = [](std::string s) {
      for (char& ch : s) ch = ch == '+' ? '-' : (ch == '-' ? '+' : ch);
      return s;
    };
    auto reflect = [](std::string s) {
      for (char& ch : s) ch = ch == 'L' ? 'R' : (ch == 'R' ? 'L' : ch);
      return s;
    };
    for (const std::string& v : {w, flip(w), reflect(w), flip(reflect(w))}) words.push_back(v);
  };
  for (const char* w : {"L+S+L+", "L+S+R+"}) add4(w);                              // CSC
  for (const char* w : {"L+R-L+", "L+R-L-", "L-R-L+"}) add4(w);                    // CCC
  for (const char* w : {"L+R+L-R-", "L+R-L-R+"}) add4(w);                          // CCCC
  for (const char* w : {"L+R-S-L-", "L+R-S-R-", "L-S-R-L+", "R-S-R-L+"}) add4(w);  // CCSC
  add4("L+R-S-L-R+");                                                              // CCSCC
  return words;
}

}  // namespace

TEST_CASE("straight lines forward and backward", "[reeds_shepp]") {
  const double r = 5.0;
  const Pose start{1.0, 2.0, 0.7};
  const Pose ahead{start.x + 6.0 * std::cos(0.7), start.y + 6.0 * std::sin(0.7), 0.7};
  const Pose behind{start.x - 4.0 * std::cos(0.7), start.y - 4.0 * std::sin(0.7), 0.7};
  auto fwd = rs::shortest_path(start, ahead, r);
  REQUIRE(fwd);
  CHECK(fwd->total_length == Approx(6.0).margin(1e-9));
  CHECK(fwd->word() == "S+");
  auto back = rs::shortest_path(start, behind, r);
  REQUIRE(back);
  CHECK(back->total_length == Approx(4.0).margin(1e-9));
  CHECK(back->word() == "S-");
  auto same = rs::shortest_path(start, start, r);
  REQUIRE(same);
  CHECK(same->count == 0);
  CHECK(same->total_length == 0.0);
  CHECK(same->word().empty());
}

TEST_CASE("quarter turns have length r pi / 2", "[reeds_shepp]") {
  const double r = 4.0;
  const Pose o{0.0, 0.0, 0.0};
  struct Case {
    Pose goal;
    const char* word;
  };
  for (const Case& c : {Case{{r, r, kPi / 2}, "L+"}, Case{{r, -r, -kPi / 2}, "R+"},
                        Case{{-r, r, -kPi / 2}, "L-"}, Case{{-r, -r, kPi / 2}, "R-"}}) {
    CAPTURE(c.word);
    auto path = rs::shortest_path(o, c.goal, r);
    REQUIRE(path);
    CHECK(path->total_length == Approx(r * kPi / 2).epsilon(1e-12));
    CHECK(path->word() == c.word);
  }
}

TEST_CASE("U-turns: a half circle, and turning round on the spot", "[reeds_shepp]") {
  const double r = 3.0;
  const Pose o{0.0, 0.0, 0.0};
  // Heading change pi needs at least r pi of arc, and the half circle achieves it.
  for (const Pose goal : {Pose{0.0, 2 * r, kPi}, Pose{0.0, -2 * r, kPi}}) {
    auto path = rs::shortest_path(o, goal, r);
    REQUIRE(path);
    CHECK(path->total_length == Approx(r * kPi).epsilon(1e-12));
    CHECK(pose_error(rs::end_pose(*path, o, r), goal) < 1e-9);
  }
  auto spot = rs::shortest_path(o, {0.0, 0.0, kPi}, r);
  REQUIRE(spot);
  // Turning round on the spot also meets the bound r pi, with cusps (e.g. L+R-L+, pi/3 each).
  CHECK(spot->total_length == Approx(r * kPi).epsilon(1e-12));
  CHECK(spot->count >= 2);
  CHECK(pose_error(rs::end_pose(*spot, o, r), {0.0, 0.0, kPi}) < 1e-9);
}

TEST_CASE("pure lateral displacement", "[reeds_shepp]") {
  const double r = 5.0;
  const Pose o{0.0, 0.0, 0.0};
  for (double d : {0.3, 1.0, 2.5, 6.0}) {
    CAPTURE(d);
    const double len = shortest_length(o, {0.0, d, 0.0}, r);
    // Explicit manoeuvre: L+ a, R+ a shifts by 2r(1 - cos a) and 2r sin a forward; S- back.
    const double a = std::acos(1.0 - d / (2.0 * r));
    CHECK(len <= 2.0 * r * a + 2.0 * r * std::sin(a) + 1e-9);
    CHECK(len > d);
    CHECK(len == Approx(shortest_length(o, {0.0, -d, 0.0}, r)).epsilon(1e-12));
  }
}

TEST_CASE("metric symmetries: reversal, reflection, rigid motion", "[reeds_shepp]") {
  std::cout << "[reeds_shepp] symmetry seed " << kSeed << '\n';
  Rng rng(kSeed);
  for (int i = 0; i < 500; ++i) {
    const double r = rng.uniform(0.5, 8.0);
    const Pose a = random_pose(rng, 15.0), b = random_pose(rng, 15.0);
    CAPTURE(kSeed, i, a.x, a.y, a.heading_rad, b.x, b.y, b.heading_rad, r);
    const double ab = shortest_length(a, b, r);
    CHECK(shortest_length(b, a, r) == Approx(ab).epsilon(1e-9).margin(1e-9));
    const Pose ra{a.x, -a.y, -a.heading_rad}, rb{b.x, -b.y, -b.heading_rad};
    CHECK(shortest_length(ra, rb, r) == Approx(ab).epsilon(1e-9).margin(1e-9));
    const Pose frame{3.0, -2.0, 1.1};
    const Point2 wa = to_world(frame, {a.x, a.y}), wb = to_world(frame, {b.x, b.y});
    const Pose ma{wa.x, wa.y, normalize_angle(a.heading_rad + 1.1)};
    const Pose mb{wb.x, wb.y, normalize_angle(b.heading_rad + 1.1)};
    CHECK(shortest_length(ma, mb, r) == Approx(ab).epsilon(1e-9).margin(1e-9));
    // Scaling poses and radius together scales the length.
    const Pose sa{2 * a.x, 2 * a.y, a.heading_rad}, sb{2 * b.x, 2 * b.y, b.heading_rad};
    CHECK(shortest_length(sa, sb, 2 * r) == Approx(2 * ab).epsilon(1e-9).margin(1e-9));
  }
}

TEST_CASE("every formula is exact: all candidates end at the goal", "[reeds_shepp]") {
  std::cout << "[reeds_shepp] exactness seed " << kSeed + 1 << '\n';
  Rng rng(kSeed + 1);
  std::size_t total = 0;
  for (int i = 0; i < 2000; ++i) {
    const double r = rng.uniform(0.5, 8.0);
    const Pose a = random_pose(rng, 4.0 * r), b = random_pose(rng, 4.0 * r);
    CAPTURE(kSeed + 1, i, r);
    const auto unchecked = rs::detail::unchecked_paths(a, b, r);
    const auto checked = rs::all_paths(a, b, r);
    REQUIRE(!checked.empty());
    CHECK(checked.size() == unchecked.size());  // the defensive filter dropped nothing
    total += checked.size();
    for (const rs::Path& p : unchecked) {
      CAPTURE(p.word());
      REQUIRE(pose_error(rs::end_pose(p, a, r), b) < 1e-6);
      const auto pts = rs::interpolate(p, a, r, 0.25);
      REQUIRE(pose_error(pts.back().pose, b) < 1e-6);
    }
  }
  CHECK(total >= 2000 * 4);  // on average several words solve each pair
}

TEST_CASE("advance matches numerical integration of the unicycle", "[reeds_shepp]") {
  const double r = 2.5;
  const Pose start{0.5, -1.0, 2.9};
  for (rs::SegmentType type :
       {rs::SegmentType::Left, rs::SegmentType::Straight, rs::SegmentType::Right}) {
    for (double length : {3.7, -5.2, 1e-7}) {
      const int n = 200000;
      const double ds = length / n, kappa = type == rs::SegmentType::Left    ? 1.0 / r
                                            : type == rs::SegmentType::Right ? -1.0 / r
                                                                             : 0.0;
      Pose p = start;
      for (int k = 0; k < n; ++k) {  // midpoint rule
        const double mid = p.heading_rad + 0.5 * ds * kappa;
        p.x += ds * std::cos(mid);
        p.y += ds * std::sin(mid);
        p.heading_rad += ds * kappa;
      }
      CHECK(pose_error(rs::advance(start, {type, length}, r), p) < 1e-8);
    }
  }
}

TEST_CASE("bounds: shortest <= every candidate, >= distance and turning, <= Dubins",
          "[reeds_shepp]") {
  std::cout << "[reeds_shepp] bounds seed " << kSeed + 2 << '\n';
  Rng rng(kSeed + 2);
  int shorter_than_dubins = 0;
  for (int i = 0; i < 1000; ++i) {
    const double r = rng.uniform(0.5, 8.0);
    const Pose a = random_pose(rng, 5.0 * r), b = random_pose(rng, 5.0 * r);
    CAPTURE(kSeed + 2, i, r);
    const auto best = rs::shortest_path(a, b, r);
    REQUIRE(best);
    for (const rs::Path& p : rs::all_paths(a, b, r)) CHECK(best->total_length <= p.total_length);
    const double tol = 1e-9 * (1.0 + best->total_length);
    CHECK(best->total_length + tol >= std::hypot(b.x - a.x, b.y - a.y));
    CHECK(best->total_length + tol >= r * std::fabs(angle_diff(b.heading_rad, a.heading_rad)));
    const double dubins = dubins_length(a, b, r);
    REQUIRE(std::isfinite(dubins));  // the bound is real, not vacuous
    CHECK(best->total_length <= dubins + tol);
    if (best->total_length < dubins - 1e-6) ++shorter_than_dubins;
    // Triangle inequality through a random intermediate pose.
    const Pose c = random_pose(rng, 5.0 * r);
    CHECK(best->total_length <= shortest_length(a, c, r) + shortest_length(c, b, r) + tol);
  }
  CHECK(shorter_than_dubins > 500);  // reversing pays off for most pairs
}

TEST_CASE("interpolation: spacing, continuity, ends, direction and steering", "[reeds_shepp]") {
  std::cout << "[reeds_shepp] interpolation seed " << kSeed + 3 << '\n';
  Rng rng(kSeed + 3);
  const double wheelbase = 3.0;
  for (int i = 0; i < 300; ++i) {
    const double r = rng.uniform(3.0, 8.0), step = rng.uniform(0.05, 0.5);
    const Pose a = random_pose(rng, 20.0), b = random_pose(rng, 20.0);
    CAPTURE(kSeed + 3, i, r, step);
    const auto path = rs::shortest_path(a, b, r);
    REQUIRE(path);
    const auto pts = rs::interpolate(*path, a, r, step, wheelbase);
    REQUIRE(pts.size() >= 2);
    CHECK(pose_error(pts.front().pose, a) < 1e-12);
    CHECK(pose_error(pts.back().pose, rs::end_pose(*path, a, r)) < 1e-9);
    CHECK(pose_error(pts.back().pose, b) < 1e-6);
    int cusps = 0;
    for (std::size_t k = 1; k < pts.size(); ++k) {
      const double chord =
          std::hypot(pts[k].pose.x - pts[k - 1].pose.x, pts[k].pose.y - pts[k - 1].pose.y);
      REQUIRE(chord <= step + 1e-9);
      REQUIRE(std::fabs(angle_diff(pts[k].pose.heading_rad, pts[k - 1].pose.heading_rad)) <=
              step / r + 1e-9);
      REQUIRE(std::fabs(pts[k].pose.heading_rad) <= kPi);
      const double lock = std::atan(wheelbase / r);  // steering is straight or full lock
      REQUIRE((pts[k].steer_rad == 0.0 || std::fabs(std::fabs(pts[k].steer_rad) - lock) < 1e-12));
      if (pts[k].direction != pts[k - 1].direction) ++cusps;
    }
    int expected_cusps = 0;
    for (int s = 1; s < path->count; ++s)
      if ((path->segments[s].length > 0) != (path->segments[s - 1].length > 0)) ++expected_cusps;
    CHECK(cusps == expected_cusps);
  }
  // Steering sign and direction on a known path: R- then S+.
  rs::Path p;
  p.segments[0] = {rs::SegmentType::Right, -1.0};
  p.segments[1] = {rs::SegmentType::Straight, 0.45};
  p.count = 2;
  p.total_length = 1.45;
  const auto pts = rs::interpolate(p, {}, 2.0, 0.1, wheelbase);
  REQUIRE(pts.size() == 1 + 10 + 5);
  CHECK(pts[0].direction == -1);
  CHECK(pts[0].steer_rad == Approx(-std::atan(1.5)));
  CHECK(pts[10].direction == -1);
  CHECK(pts[11].direction == 1);
  CHECK(pts[11].steer_rad == 0.0);
  CHECK(rs::interpolate(p, {}, 2.0, 0.1)[3].steer_rad == 0.0);  // no wheelbase: no steering
  CHECK(rs::interpolate(rs::Path{}, {1.0, 2.0, 0.5}, 2.0, 0.1).size() == 1);
}

TEST_CASE("a random sweep produces all 48 words", "[reeds_shepp]") {
  std::cout << "[reeds_shepp] word sweep seed " << kSeed + 4 << '\n';
  Rng rng(kSeed + 4);
  std::set<std::string> seen, seen_shortest;
  for (int i = 0; i < 20000; ++i) {
    const Pose b = random_pose(rng, 6.0);
    for (const rs::Path& p : rs::all_paths({}, b, 1.0)) seen.insert(p.word());
    seen_shortest.insert(rs::shortest_path({}, b, 1.0)->word());
  }
  std::cout << "[reeds_shepp] distinct words: " << seen.size() << " among candidates, "
            << seen_shortest.size() << " as shortest\n";
  const auto expected = all_48_words();
  REQUIRE(std::set<std::string>(expected.begin(), expected.end()).size() == 48);
  for (const std::string& w : expected) {
    CAPTURE(w);
    CHECK(seen.count(w) == 1);
  }
  CHECK(seen.size() == 48);  // nothing outside the table either
  for (const std::string& w : seen_shortest) {
    CAPTURE(w);
    CHECK(std::find(expected.begin(), expected.end(), w) != expected.end());
  }
}

TEST_CASE("invalid inputs throw parkbench::Error naming the argument", "[reeds_shepp]") {
  const Pose a{}, b{1.0, 1.0, 0.0};
  REQUIRE_THROWS_WITH(rs::shortest_path(a, b, 0.0), Contains("turning_radius = 0"));
  REQUIRE_THROWS_WITH(rs::all_paths(a, b, -1.0), Contains("turning_radius"));
  REQUIRE_THROWS_WITH(rs::shortest_path(a, {std::nan(""), 0.0, 0.0}, 1.0), Contains("not finite"));
  const rs::Path p = *rs::shortest_path(a, b, 1.0);
  REQUIRE_THROWS_WITH(rs::interpolate(p, a, 1.0, 0.0), Contains("step = 0"));
  REQUIRE_THROWS_WITH(rs::interpolate(p, a, 1.0, 0.1, -3.0), Contains("wheelbase"));
  REQUIRE_THROWS_WITH(rs::interpolate(p, a, 1.0, 1e-12), Contains("limit 1e7"));
}
