#pragma once
// Reeds-Shepp curves (Reeds & Shepp 1990), the inline implementation of core/reeds_shepp.hpp,
// which includes this file. The formula numbers 8.1-8.11 are those of the paper's section 8; the
// candidate set (each formula with time-flip, reflection, both, and the backwards variant for CCC
// and CCSC) follows the usual OMPL arrangement, which yields all 48 words.

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "parkbench/core/error.hpp"

namespace parkbench::rs {
namespace detail {

inline constexpr double kHalfPi = 0.5 * kPi;
// Slack on the formulas' sign conditions (t >= 0, u <= 0, ...), as in the common implementations:
// a length that is zero up to rounding must not discard the candidate.
inline constexpr double kSignSlack = 10.0 * std::numeric_limits<double>::epsilon();
// Segments shorter than this (unit radius) are dropped: they are rounding noise of a degenerate
// word, e.g. the zero-length arcs of LSL for a straight line.
inline constexpr double kTinySegment = 1e-10;
// A candidate must reach the goal this closely [m] and [rad]; a defence against a formula applied
// outside its domain, not a tolerance the formulas need.
inline constexpr double kGoalTolerance = 1e-6;

inline constexpr SegmentType L = SegmentType::Left;
inline constexpr SegmentType S = SegmentType::Straight;
inline constexpr SegmentType R = SegmentType::Right;

//! Wraps into [-pi, pi] (the formulas' mod2pi).
inline double mod2pi(double a) { return normalize_angle(a); }

inline void polar(double x, double y, double& rho, double& theta) {
  rho = std::sqrt(x * x + y * y);
  theta = std::atan2(y, x);
}

//! The goal in the start frame at unit radius, with the sine and cosine every formula needs.
struct Goal {
  double x, y, phi, sin_phi, cos_phi;
};

//! A candidate in unit-radius lengths, before symmetry transforms.
struct Word {
  std::array<SegmentType, 5> types{};
  std::array<double, 5> lengths{};
  int count{0};
};

inline Word make_word(std::initializer_list<SegmentType> types,
                      std::initializer_list<double> lengths) {
  Word word;
  std::copy(types.begin(), types.end(), word.types.begin());
  std::copy(lengths.begin(), lengths.end(), word.lengths.begin());
  word.count = static_cast<int>(types.size());
  return word;
}

// ---- The formulas. Each solves for the base word from (0,0,0) to the goal, unit radius. ----

// 8.1: L+ S+ L+
inline bool lp_sp_lp(const Goal& g, double& t, double& u, double& v) {
  polar(g.x - g.sin_phi, g.y - 1.0 + g.cos_phi, u, t);
  if (t < -kSignSlack) return false;
  v = mod2pi(g.phi - t);
  return v >= -kSignSlack;
}

// 8.2: L+ S+ R+
inline bool lp_sp_rp(const Goal& g, double& t, double& u, double& v) {
  double rho = 0.0, theta = 0.0;
  polar(g.x + g.sin_phi, g.y - 1.0 - g.cos_phi, rho, theta);
  const double rho_sq = rho * rho;
  if (rho_sq < 4.0) return false;
  u = std::sqrt(rho_sq - 4.0);
  t = mod2pi(theta + std::atan2(2.0, u));
  v = mod2pi(t - g.phi);
  return t >= -kSignSlack && v >= -kSignSlack;
}

// 8.3 / 8.4 (the paper has a typo here; this is the corrected form): L+ R- L(either sign)
inline bool lp_rm_l(const Goal& g, double& t, double& u, double& v) {
  double rho = 0.0, theta = 0.0;
  polar(g.x - g.sin_phi, g.y - 1.0 + g.cos_phi, rho, theta);
  if (rho > 4.0) return false;
  u = -2.0 * std::asin(0.25 * rho);
  t = mod2pi(theta + 0.5 * u + kPi);
  v = mod2pi(g.phi - t + u);
  return t >= -kSignSlack && u <= kSignSlack;
}

//! Shared step of 8.7 and 8.8: the first and last arcs once the middle arcs u, v are known.
inline void tau_omega(double u, double v, double xi, double eta, double phi, double& tau,
                      double& omega) {
  const double delta = mod2pi(u - v);
  const double a = std::sin(u) - std::sin(delta);
  const double b = std::cos(u) - std::cos(delta) - 1.0;
  const double t1 = std::atan2(eta * a - xi * b, xi * a + eta * b);
  const double t2 = 2.0 * (std::cos(delta) - std::cos(v) - std::cos(u)) + 3.0;
  tau = t2 < 0.0 ? mod2pi(t1 + kPi) : mod2pi(t1);
  omega = mod2pi(tau - u + v - phi);
}

// 8.7: L+ R+(u) L-(u) R-
inline bool lp_rup_lum_rm(const Goal& g, double& t, double& u, double& v) {
  const double xi = g.x + g.sin_phi, eta = g.y - 1.0 - g.cos_phi;
  const double rho = 0.25 * (2.0 + std::sqrt(xi * xi + eta * eta));
  if (rho > 1.0) return false;
  u = std::acos(rho);
  tau_omega(u, -u, xi, eta, g.phi, t, v);
  return t >= -kSignSlack && v <= kSignSlack;
}

// 8.8: L+ R-(u) L-(u) R+
inline bool lp_rum_lum_rp(const Goal& g, double& t, double& u, double& v) {
  const double xi = g.x + g.sin_phi, eta = g.y - 1.0 - g.cos_phi;
  const double rho = (20.0 - xi * xi - eta * eta) / 16.0;
  if (rho < 0.0 || rho > 1.0) return false;
  u = -std::acos(rho);
  if (u < -kHalfPi) return false;
  tau_omega(u, u, xi, eta, g.phi, t, v);
  return t >= -kSignSlack && v >= -kSignSlack;
}

// 8.9: L+ R-(pi/2) S- L-
inline bool lp_rm_sm_lm(const Goal& g, double& t, double& u, double& v) {
  double rho = 0.0, theta = 0.0;
  polar(g.x - g.sin_phi, g.y - 1.0 + g.cos_phi, rho, theta);
  if (rho < 2.0) return false;
  const double r = std::sqrt(rho * rho - 4.0);
  u = 2.0 - r;
  t = mod2pi(theta + std::atan2(r, -2.0));
  v = mod2pi(g.phi - kHalfPi - t);
  return t >= -kSignSlack && u <= kSignSlack && v <= kSignSlack;
}

// 8.10: L+ R-(pi/2) S- R-
inline bool lp_rm_sm_rm(const Goal& g, double& t, double& u, double& v) {
  double rho = 0.0, theta = 0.0;
  const double xi = g.x + g.sin_phi, eta = g.y - 1.0 - g.cos_phi;
  polar(-eta, xi, rho, theta);
  if (rho < 2.0) return false;
  t = theta;
  u = 2.0 - rho;
  v = mod2pi(t + kHalfPi - g.phi);
  return t >= -kSignSlack && u <= kSignSlack && v <= kSignSlack;
}

// 8.11 (typo in the paper; corrected form): L+ R-(pi/2) S- L-(pi/2) R+
inline bool lp_rm_s_lm_rp(const Goal& g, double& t, double& u, double& v) {
  double rho = 0.0, theta = 0.0;
  const double xi = g.x + g.sin_phi, eta = g.y - 1.0 - g.cos_phi;
  polar(xi, eta, rho, theta);
  if (rho < 2.0) return false;
  u = 4.0 - std::sqrt(rho * rho - 4.0);
  if (u > kSignSlack) return false;
  t = mod2pi(std::atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta));
  v = mod2pi(t - g.phi);
  return t >= -kSignSlack && v >= -kSignSlack;
}

// ---- Symmetries ----

inline SegmentType reflected(SegmentType type) { return type == L ? R : (type == R ? L : S); }

//! Applies `formula` to the goal under the four symmetries of the paper's section 7 and emits
//! each solution mapped back: time-flip (x, y, phi) -> (-x, y, -phi) reverses every length;
//! reflection (x, -y, -phi) swaps L and R; both -> (-x, -y, phi). With `backwards`, the goal is
//! first replaced by the start seen from the goal, and the word is emitted in reverse order.
template <class Formula, class Make, class Emit>
void with_symmetries(Formula formula, Make make, const Goal& goal, bool backwards, Emit& emit) {
  Goal base = goal;
  if (backwards) {
    base.x = goal.x * goal.cos_phi + goal.y * goal.sin_phi;
    base.y = goal.x * goal.sin_phi - goal.y * goal.cos_phi;
  }
  for (int variant = 0; variant < 4; ++variant) {
    const bool flip = (variant & 1) != 0, reflect = (variant & 2) != 0;
    const bool negate_phi = flip != reflect;
    const Goal g{flip ? -base.x : base.x, reflect ? -base.y : base.y,
                 negate_phi ? -base.phi : base.phi, negate_phi ? -base.sin_phi : base.sin_phi,
                 base.cos_phi};
    double t = 0.0, u = 0.0, v = 0.0;
    if (!formula(g, t, u, v)) continue;
    Word word = make(t, u, v);
    for (int i = 0; i < word.count; ++i) {
      if (flip) word.lengths[i] = -word.lengths[i];
      if (reflect) word.types[i] = reflected(word.types[i]);
    }
    if (backwards) {
      std::reverse(word.types.begin(), word.types.begin() + word.count);
      std::reverse(word.lengths.begin(), word.lengths.begin() + word.count);
    }
    emit(word);
  }
}

// The base words, in unit lengths, of each formula's solution (t, u, v).
inline Word lsl(double t, double u, double v) { return make_word({L, S, L}, {t, u, v}); }
inline Word lsr(double t, double u, double v) { return make_word({L, S, R}, {t, u, v}); }
inline Word lrl(double t, double u, double v) { return make_word({L, R, L}, {t, u, v}); }
inline Word lrlr_cusp_middle(double t, double u, double v) {
  return make_word({L, R, L, R}, {t, u, -u, v});
}
inline Word lrlr_two_cusps(double t, double u, double v) {
  return make_word({L, R, L, R}, {t, u, u, v});
}
inline Word lrsl(double t, double u, double v) {
  return make_word({L, R, S, L}, {t, -kHalfPi, u, v});
}
inline Word lrsr(double t, double u, double v) {
  return make_word({L, R, S, R}, {t, -kHalfPi, u, v});
}
inline Word lrslr(double t, double u, double v) {
  return make_word({L, R, S, L, R}, {t, -kHalfPi, u, -kHalfPi, v});
}

//! Calls emit(Word) for every candidate of the five families, in a fixed order.
template <class Emit>
void for_each_candidate(const Goal& g, Emit& emit) {
  // CSC, formulas 8.1 and 8.2.
  with_symmetries(lp_sp_lp, lsl, g, false, emit);
  with_symmetries(lp_sp_rp, lsr, g, false, emit);
  // CCC, formulas 8.3 / 8.4, forwards and backwards (C|C|C, C|CC, CC|C).
  with_symmetries(lp_rm_l, lrl, g, false, emit);
  with_symmetries(lp_rm_l, lrl, g, true, emit);
  // CCCC, formulas 8.7 (CCu|CuC) and 8.8 (C|CuCu|C).
  with_symmetries(lp_rup_lum_rm, lrlr_cusp_middle, g, false, emit);
  with_symmetries(lp_rum_lum_rp, lrlr_two_cusps, g, false, emit);
  // CCSC, formulas 8.9 and 8.10, forwards (C|C(pi/2)SC) and backwards (CSC(pi/2)|C).
  with_symmetries(lp_rm_sm_lm, lrsl, g, false, emit);
  with_symmetries(lp_rm_sm_rm, lrsr, g, false, emit);
  with_symmetries(lp_rm_sm_lm, lrsl, g, true, emit);
  with_symmetries(lp_rm_sm_rm, lrsr, g, true, emit);
  // CCSCC, formula 8.11 (C|C(pi/2)SC(pi/2)|C).
  with_symmetries(lp_rm_s_lm_rp, lrslr, g, false, emit);
}

//! Scales to metres, drops rounding-noise segments and merges neighbours of equal type and sign.
inline Path to_path(const Word& word, double radius) {
  Path path;
  for (int i = 0; i < word.count; ++i) {
    if (std::fabs(word.lengths[i]) < kTinySegment) continue;
    const double length = word.lengths[i] * radius;
    if (path.count > 0) {
      Segment& last = path.segments[path.count - 1];
      if (last.type == word.types[i] && (last.length > 0.0) == (length > 0.0)) {
        last.length += length;
        path.total_length += std::fabs(length);
        continue;
      }
    }
    path.segments[path.count++] = {word.types[i], length};
    path.total_length += std::fabs(length);
  }
  return path;
}

//! Goal in the start frame, divided by the radius: the formulas' (x, y, phi).
inline Goal unit_goal(const Pose& start, const Pose& goal, double radius) {
  const Point2 local = to_local(start, {goal.x, goal.y});
  const double phi = angle_diff(goal.heading_rad, start.heading_rad);
  return {local.x / radius, local.y / radius, phi, std::sin(phi), std::cos(phi)};
}

inline bool reaches(const Path& path, const Pose& start, const Pose& goal, double radius) {
  const Pose end = end_pose(path, start, radius);
  return std::hypot(end.x - goal.x, end.y - goal.y) <= kGoalTolerance &&
         std::fabs(angle_diff(end.heading_rad, goal.heading_rad)) <= kGoalTolerance;
}

inline void check_inputs(const Pose& start, const Pose& goal, double radius, const char* function) {
  if (!(std::isfinite(radius) && radius > 0.0))
    throw Error(std::string("rs::") + function + ": turning_radius = " + std::to_string(radius) +
                " (must be finite and > 0)");
  if (!is_finite(start) || !is_finite(goal))
    throw Error(std::string("rs::") + function + ": start or goal pose is not finite");
}

}  // namespace detail

inline std::string Path::word() const {
  std::string out;
  out.reserve(2 * static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    out.push_back(static_cast<char>(segments[i].type));
    out.push_back(segments[i].length >= 0.0 ? '+' : '-');
  }
  return out;
}

inline Pose advance(const Pose& start, const Segment& segment, double turning_radius) {
  Pose end = start;
  const double h = start.heading_rad;
  if (segment.type == SegmentType::Straight) {
    end.x += segment.length * std::cos(h);
    end.y += segment.length * std::sin(h);
    return end;
  }
  const double sign = segment.type == SegmentType::Left ? 1.0 : -1.0;
  const double dtheta = sign * segment.length / turning_radius;
  // sin(h + d) - sin(h) and cos(h) - cos(h + d) in product form: well conditioned for small d.
  const double chord = 2.0 * std::sin(0.5 * dtheta);
  const double mid = h + 0.5 * dtheta;
  end.x += sign * turning_radius * chord * std::cos(mid);
  end.y += sign * turning_radius * chord * std::sin(mid);
  end.heading_rad = normalize_angle(h + dtheta);
  return end;
}

inline Pose end_pose(const Path& path, const Pose& start, double turning_radius) {
  Pose pose = start;
  for (int i = 0; i < path.count; ++i) pose = advance(pose, path.segments[i], turning_radius);
  pose.heading_rad = normalize_angle(pose.heading_rad);
  return pose;
}

inline std::vector<Path> all_paths(const Pose& start, const Pose& goal, double turning_radius) {
  using namespace detail;
  check_inputs(start, goal, turning_radius, "all_paths");
  const Goal g = unit_goal(start, goal, turning_radius);
  std::vector<Path> paths;
  auto emit = [&](const Word& word) {
    Path path = to_path(word, turning_radius);
    if (reaches(path, start, goal, turning_radius)) paths.push_back(path);
  };
  for_each_candidate(g, emit);
  return paths;
}

inline std::vector<Path> detail::unchecked_paths(const Pose& start, const Pose& goal,
                                                 double turning_radius) {
  check_inputs(start, goal, turning_radius, "unchecked_paths");
  const Goal g = unit_goal(start, goal, turning_radius);
  std::vector<Path> paths;
  auto emit = [&](const Word& word) { paths.push_back(to_path(word, turning_radius)); };
  for_each_candidate(g, emit);
  return paths;
}

inline std::optional<Path> shortest_path(const Pose& start, const Pose& goal,
                                         double turning_radius) {
  using namespace detail;
  check_inputs(start, goal, turning_radius, "shortest_path");
  const Goal g = unit_goal(start, goal, turning_radius);
  std::optional<Path> best;
  // Compared on the same metre lengths that all_paths reports, so that shortest <= every
  // candidate holds exactly; only a candidate that would win pays for the end-pose check.
  auto emit = [&](const Word& word) {
    const Path path = to_path(word, turning_radius);
    if (best && !(path.total_length < best->total_length)) return;
    if (!reaches(path, start, goal, turning_radius)) return;
    best = path;
  };
  for_each_candidate(g, emit);
  return best;
}

inline std::vector<PathPoint> interpolate(const Path& path, const Pose& start,
                                          double turning_radius, double step, double wheelbase) {
  if (!(std::isfinite(turning_radius) && turning_radius > 0.0))
    throw Error("rs::interpolate: turning_radius = " + std::to_string(turning_radius) +
                " (must be finite and > 0)");
  if (!(std::isfinite(step) && step > 0.0))
    throw Error("rs::interpolate: step = " + std::to_string(step) + " (must be finite and > 0)");
  if (!(std::isfinite(wheelbase) && wheelbase >= 0.0))
    throw Error("rs::interpolate: wheelbase = " + std::to_string(wheelbase) +
                " (must be finite and >= 0)");
  if (path.count < 0 || path.count > 5)
    throw Error("rs::interpolate: path.count = " + std::to_string(path.count) + " (must be 0..5)");

  const double full_steer = wheelbase > 0.0 ? std::atan(wheelbase / turning_radius) : 0.0;
  auto pieces_of = [&](const Segment& seg) {
    return std::max(1, static_cast<int>(std::ceil(std::fabs(seg.length) / step)));
  };
  auto steer_of = [&](SegmentType type) {
    return type == SegmentType::Left ? full_steer
                                     : (type == SegmentType::Right ? -full_steer : 0.0);
  };

  // Bounded before any cast to int, so an absurd step is an error rather than an overflow.
  constexpr double kMaxPoints = 1e7;
  double wanted = 1.0;
  for (int i = 0; i < path.count; ++i) wanted += std::fabs(path.segments[i].length) / step + 1.0;
  if (!(wanted <= kMaxPoints))
    throw Error("rs::interpolate: step = " + std::to_string(step) + " gives " +
                std::to_string(wanted) + " points for a path of " +
                std::to_string(path.total_length) + " m (limit 1e7)");
  std::size_t total = 1;
  for (int i = 0; i < path.count; ++i)
    total += static_cast<std::size_t>(pieces_of(path.segments[i]));
  std::vector<PathPoint> points;
  points.reserve(total);

  Pose seg_start = start;
  seg_start.heading_rad = normalize_angle(start.heading_rad);
  PathPoint first;
  first.pose = seg_start;
  if (path.count > 0) {
    first.direction = path.segments[0].length >= 0.0 ? 1 : -1;
    first.steer_rad = steer_of(path.segments[0].type);
  }
  points.push_back(first);
  for (int i = 0; i < path.count; ++i) {
    const Segment& seg = path.segments[i];
    const int pieces = pieces_of(seg);
    PathPoint point;
    point.direction = seg.length >= 0.0 ? 1 : -1;
    point.steer_rad = steer_of(seg.type);
    // Every sample is computed from the segment start, so rounding does not accumulate.
    for (int k = 1; k <= pieces; ++k) {
      const double length = k == pieces ? seg.length : seg.length * k / pieces;
      point.pose = advance(seg_start, {seg.type, length}, turning_radius);
      points.push_back(point);
    }
    seg_start = points.back().pose;
  }
  return points;
}

}  // namespace parkbench::rs
