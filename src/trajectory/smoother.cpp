#include "parkbench/trajectory/smoother.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/detail/require.hpp"
#include "parkbench/score/metrics.hpp"

namespace parkbench::trajectory {

void SmootherConfig::validate() const {
  const char* owner = "SmootherConfig";
  parkbench::detail::require_positive(owner, "window_m", window_m);
  parkbench::detail::require(
      std::isfinite(min_window_m) && min_window_m > 0.0 && min_window_m <= window_m, owner,
      "min_window_m", min_window_m, "must be > 0 and <= window_m");
  parkbench::detail::require(std::isfinite(step_m) && step_m > 0.0 && step_m <= 0.1, owner,
                             "step_m", step_m,
                             "must be in (0, 0.1] (planners' paths are at most 0.1 m apart)");
  parkbench::detail::require(std::isfinite(margin_m) && margin_m >= 0.0 && margin_m <= 5.0, owner,
                             "margin_m", margin_m, "must be in [0, 5]");
  parkbench::detail::require(
      std::isfinite(keep_clearance_m) && keep_clearance_m >= 0.0 && keep_clearance_m <= 5.0, owner,
      "keep_clearance_m", keep_clearance_m, "must be in [0, 5]");
  parkbench::detail::require(std::isfinite(min_segment_m) && min_segment_m >= 0.0, owner,
                             "min_segment_m", min_segment_m, "must be finite and >= 0");
  parkbench::detail::require(
      std::isfinite(target_aim_m) && target_aim_m >= 0.0 && target_aim_m <= 1.0, owner,
      "target_aim_m", target_aim_m, "must be in [0, 1]");
  parkbench::detail::require(
      std::isfinite(target_aim_rad) && target_aim_rad >= 0.0 && target_aim_rad <= deg_to_rad(10.0),
      owner, "target_aim_rad", target_aim_rad, "must be in [0, 10 deg]");
}

const char* to_string(SegmentOutcome outcome) {
  return config::name_of(outcome, kSegmentOutcomeNames);
}

std::size_t SmoothedPath::kept() const {
  std::size_t n = 0;
  for (const SmoothedSegment& s : segments) n += s.outcome == SegmentOutcome::Kept ? 1 : 0;
  return n;
}

std::vector<PathPoint> SmoothedPath::path() const {
  std::vector<PathPoint> out;
  for (const SmoothedSegment& s : segments)
    for (std::size_t i = out.empty() ? 0 : 1; i < s.points.size(); ++i) out.push_back(s.points[i]);
  return out;
}

std::vector<std::vector<PathPoint>> split_gear_segments(const std::vector<PathPoint>& path) {
  std::vector<PathPoint> points;
  for (const PathPoint& p : path)
    if (points.empty() ||
        std::hypot(p.pose.x - points.back().pose.x, p.pose.y - points.back().pose.y) > 1e-9)
      points.push_back(p);
  std::vector<std::vector<PathPoint>> segments;
  if (points.size() < 2) return segments;
  int gear = 0;
  for (std::size_t i = 1; i < points.size() && gear == 0; ++i) gear = points[i].direction;
  if (gear == 0) gear = 1;
  points[0].direction = gear;
  segments.push_back({points[0]});
  for (std::size_t i = 1; i < points.size(); ++i) {
    PathPoint p = points[i];
    if (p.direction == 0) p.direction = gear;
    if (p.direction != gear) {  // points[i - 1] is a cusp: it ends one segment, starts the next
      gear = p.direction;
      PathPoint cusp = segments.back().back();
      cusp.direction = gear;
      segments.push_back({cusp});
    }
    segments.back().push_back(p);
  }
  return segments;
}

namespace detail {

namespace {

//! Arc length and curvature of the motion between two poses, taken as a circular arc (exact for
//! a planner that drives arcs): the chord c and heading change phi give s = c (phi/2) / sin(phi/2).
void arc_between(const Pose& a, const Pose& b, int gear, double& s, double& curvature) {
  const double chord = std::hypot(b.x - a.x, b.y - a.y);
  const double phi = angle_diff(b.heading_rad, a.heading_rad);
  s = std::abs(phi) > 1e-9 ? chord * 0.5 * phi / std::sin(0.5 * phi) : chord;
  curvature = s > 0.0 ? gear * phi / s : 0.0;
}

//! Pose after driving `s` metres (>= 0) in `gear` at constant curvature (exact arc).
Pose drive_arc(const Pose& from, double s, double curvature, int gear) {
  const double dtheta = gear * s * curvature;
  const double half = 0.5 * dtheta;
  const double chord = std::abs(half) > 1e-12 ? s * std::sin(half) / half : s;
  const double heading = from.heading_rad + half;
  return {from.x + gear * chord * std::cos(heading), from.y + gear * chord * std::sin(heading),
          normalize_angle(from.heading_rad + dtheta)};
}

//! Distance from p to the polyline through `points`.
double distance_to_polyline(const Point2& p, const std::vector<PathPoint>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Pose& a = points[i].pose;
    const Pose& b = points[i + 1].pose;
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    const double t =
        len2 > 0.0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy));
  }
  if (points.size() == 1) best = std::hypot(p.x - points[0].pose.x, p.y - points[0].pose.y);
  return best;
}

}  // namespace

SmoothedSegment keep_segment(const std::vector<PathPoint>& segment, const VehicleParams& vehicle) {
  SmoothedSegment out;
  out.direction = segment.empty() ? 1 : segment.front().direction;
  out.outcome = SegmentOutcome::Kept;
  out.points = segment;
  out.s_m.assign(segment.size(), 0.0);
  out.curvature.assign(segment.size(), 0.0);
  for (std::size_t i = 1; i < segment.size(); ++i) {
    double s = 0.0, k = 0.0;
    arc_between(segment[i - 1].pose, segment[i].pose, out.direction, s, k);
    out.s_m[i] = out.s_m[i - 1] + s;
    out.curvature[i] = k;  // the curvature of the motion that reached the point, as its steering
    if (i == 1) out.curvature[0] = k;
  }
  for (std::size_t i = 0; i < segment.size(); ++i) {
    out.points[i].direction = out.direction;
    out.points[i].steer_rad = std::atan(vehicle.wheelbase * out.curvature[i]);
  }
  return out;
}

SmoothedSegment smooth_segment(const std::vector<PathPoint>& segment, double window_m,
                               double step_m, const VehicleParams& vehicle, const Pose* end) {
  SmoothedSegment out;
  out.outcome = SegmentOutcome::Smoothed;
  out.window_m = window_m;
  if (segment.size() < 2) return out;
  const int gear = segment.front().direction;
  out.direction = gear;
  // The planner's curvature is piecewise constant between its poses, so its integral K(s) is
  // piecewise linear and the moving average (K(b) - K(a)) / (b - a) is exact.
  const std::size_t n_in = segment.size();
  std::vector<double> s_in(n_in, 0.0), k_in(n_in, 0.0);  // k_in: K at each pose
  for (std::size_t i = 1; i < n_in; ++i) {
    double s = 0.0, k = 0.0;
    arc_between(segment[i - 1].pose, segment[i].pose, gear, s, k);
    s_in[i] = s_in[i - 1] + s;
    k_in[i] = k_in[i - 1] + k * s;
  }
  const double length = s_in.back();
  if (!(length > 0.0)) return out;
  auto integral = [&](double s) {
    const auto it = std::upper_bound(s_in.begin(), s_in.end(), s);
    if (it == s_in.begin()) return 0.0;
    if (it == s_in.end()) return k_in.back();
    const std::size_t i = static_cast<std::size_t>(it - s_in.begin());
    const double span = s_in[i] - s_in[i - 1];
    return k_in[i - 1] + (k_in[i] - k_in[i - 1]) * (span > 0.0 ? (s - s_in[i - 1]) / span : 0.0);
  };
  // 1e-9: a length that is a whole number of steps up to rounding gets exactly that many.
  const int n = std::max(2, static_cast<int>(std::ceil(length / step_m - 1e-9)));
  std::vector<double> filtered(static_cast<std::size_t>(n) + 1);
  for (int j = 0; j <= n; ++j) {
    const double s = length * j / n;
    const double a = std::max(0.0, s - 0.5 * window_m), b = std::min(length, s + 0.5 * window_m);
    filtered[static_cast<std::size_t>(j)] = (integral(b) - integral(a)) / (b - a);
  }

  // Shooting: p = (bump 1, bump 2, change of length) so that the drive ends at the segment's end.
  // First each bump is scaled by the room left below the vehicle's curvature limit, so that
  // |p0| + |p1| <= 1 never exceeds it. Where the filtered curvature is at full lock (Hybrid A*'s
  // full-lock S-bends) that leaves no room, and the second try uses plain bumps clipped at the
  // limit: they can still turn less there. The clip keeps the curvature continuous.
  const double kappa_max = std::tan(vehicle.max_steer_rad) / vehicle.wheelbase;
  std::vector<double> room(filtered.size());
  bool scaled = true;
  const Pose start = segment.front().pose, goal = end ? *end : segment.back().pose;
  auto curvature_at = [&](const Eigen::Vector3d& p, int j) {
    const double u = static_cast<double>(j) / n;
    const auto i = static_cast<std::size_t>(j);
    const double bump = p[0] * std::sin(kPi * u) + p[1] * std::sin(2.0 * kPi * u);
    return std::clamp(filtered[i] + (scaled ? room[i] : kappa_max) * bump, -kappa_max, kappa_max);
  };
  auto drive = [&](const Eigen::Vector3d& p, std::vector<Pose>* poses) {
    const double h = (length + p[2]) / n;
    Pose pose = start;
    if (poses) poses->assign(1, pose);
    for (int j = 0; j < n; ++j) {
      pose = drive_arc(pose, h, 0.5 * (curvature_at(p, j) + curvature_at(p, j + 1)), gear);
      if (poses) poses->push_back(pose);
    }
    return Eigen::Vector3d(pose.x - goal.x, pose.y - goal.y,
                           angle_diff(pose.heading_rad, goal.heading_rad));
  };
  for (std::size_t j = 0; j < filtered.size(); ++j)
    room[j] = std::max(0.0, kappa_max - std::abs(filtered[j]));
  // Gauss-Newton with backtracking: a full step can overshoot where the bumps have little room.
  auto shoot = [&](Eigen::Vector3d& p) {
    p.setZero();
    Eigen::Vector3d r = drive(p, nullptr);
    for (int iteration = 0; iteration < 30 && r.norm() > 1e-9; ++iteration) {
      Eigen::Matrix3d jacobian;
      for (int c = 0; c < 3; ++c) {  // central: the clip has a kink
        Eigen::Vector3d hi = p, lo = p;
        hi[c] += 1e-7;
        lo[c] -= 1e-7;
        jacobian.col(c) = (drive(hi, nullptr) - drive(lo, nullptr)) / 2e-7;
      }
      const Eigen::Vector3d delta = jacobian.colPivHouseholderQr().solve(r);
      if (!delta.allFinite()) return false;
      bool improved = false;
      for (double step = 1.0; step > 1e-3 && !improved; step *= 0.5) {
        const Eigen::Vector3d q = p - step * delta;
        if (std::abs(q[0]) + std::abs(q[1]) > 2.0 || length + q[2] <= 0.0) continue;
        const Eigen::Vector3d rq = drive(q, nullptr);
        if (rq.norm() < r.norm()) {
          p = q;
          r = rq;
          improved = true;
        }
      }
      if (!improved) break;
    }
    return r.norm() <= 1e-7;
  };
  Eigen::Vector3d p;
  if (!shoot(p)) {
    scaled = false;
    if (!shoot(p)) return out;  // not converged: the caller keeps the planner's segment
  }
  std::vector<Pose> poses;
  drive(p, &poses);
  poses.back() = goal;  // the last 1e-7 m, so that the next segment starts exactly here
  const double h = (length + p[2]) / n;
  for (int j = 0; j <= n; ++j) {
    const double k = curvature_at(p, j);
    if (std::abs(k) > kappa_max * (1.0 + 1e-9)) {
      out.points.clear();
      return out;
    }
    const Pose& pose = poses[static_cast<std::size_t>(j)];
    out.points.push_back({pose, std::atan(vehicle.wheelbase * k), gear});
    out.s_m.push_back(h * j);
    out.curvature.push_back(k);
    out.max_deviation_m =
        std::max(out.max_deviation_m, distance_to_polyline({pose.x, pose.y}, segment));
  }
  return out;
}

}  // namespace detail

namespace {

//! A steering change between two consecutive planner poses above which the car stops and steers
//! in place rather than crawl: more than 0.05 rad, or more than 2 rad per metre (which at
//! 0.5 rad/s would hold the whole piece below 0.25 m/s).
constexpr double kSteerJumpRad = 0.05;
constexpr double kSteerJumpRadPerM = 2.0;
//! How often a piece that cannot be smoothed is cut at its largest curvature jump.
constexpr int kMaxSplitDepth = 8;
//! keep_clearance_m, its half and its quarter.
constexpr std::size_t kClearanceLevels = 3;

using Piece = std::vector<PathPoint>;

//! Pieces of `piece` (as kept: `kept`) cut at every steering jump.
std::vector<Piece> cut_at_jumps(const Piece& piece, const SmoothedSegment& kept) {
  std::vector<Piece> out{{piece.front()}};
  for (std::size_t i = 1; i < piece.size(); ++i) {
    out.back().push_back(piece[i]);
    if (i + 1 == piece.size()) break;
    const double turn = std::abs(kept.points[i + 1].steer_rad - kept.points[i].steer_rad);
    if (turn > kSteerJumpRad || turn > kSteerJumpRadPerM * (kept.s_m[i + 1] - kept.s_m[i]))
      out.push_back({piece[i]});
  }
  return out;
}

}  // namespace

SmoothedPath smooth_path(const std::vector<PathPoint>& path, const Scenario& scenario,
                         const VehicleParams& vehicle, const SmootherConfig& config) {
  config.validate();
  vehicle.validate();
  // The obstacles grown by each clearance a piece may have to keep, the largest first; the last
  // is margin_m.
  std::vector<CollisionChecker> grown;
  auto add_checker = [&](double clearance) {
    CollisionConfig c;
    c.safety_margin_m = clearance;
    grown.emplace_back(scenario, vehicle, c);
  };
  for (double c = config.keep_clearance_m; grown.size() < kClearanceLevels && c > config.margin_m;
       c *= 0.5)
    add_checker(c);
  add_checker(config.margin_m);
  auto collides_with = [](const CollisionChecker& checker, const std::vector<PathPoint>& points) {
    for (const PathPoint& p : points)
      if (checker.collides(p.pose)) return true;
    return false;
  };
  const CollisionChecker& margin = grown.back();
  auto collides = [&](const SmoothedSegment& s) { return collides_with(margin, s.points); };
  // The checker a smoothing of `piece` must pass: the largest clearance the plan itself keeps.
  auto kept_by = [&](const Piece& piece) -> const CollisionChecker& {
    for (std::size_t i = 0; i + 1 < grown.size(); ++i)
      if (!collides_with(grown[i], piece)) return grown[i];
    return margin;
  };
  SmoothedPath out;
  bool steer_stop = false;  // the next piece starts with a stop inside its gear segment
  auto push = [&](SmoothedSegment s) {
    s.steer_stop = steer_stop;
    steer_stop = true;
    out.segments.push_back(std::move(s));
  };
  // Kept as planned; cut where its steering jumps, so that the car stops to steer there.
  auto keep = [&](const Piece& piece, SegmentOutcome outcome) {
    for (const Piece& part : cut_at_jumps(piece, detail::keep_segment(piece, vehicle))) {
      SmoothedSegment s = detail::keep_segment(part, vehicle);
      s.outcome = outcome;
      s.collides = collides(s);
      push(std::move(s));
    }
  };
  // The target, where the plan ends within target_aim_m / _rad of it but not on it.
  const Pose* aim = nullptr;
  if (!path.empty()) {
    const Pose& end = path.back().pose;
    const double off_m = score::center_distance(end, scenario.target, vehicle);
    const double off_rad = std::abs(angle_diff(end.heading_rad, scenario.target.heading_rad));
    if (off_m <= config.target_aim_m && off_rad <= config.target_aim_rad &&
        (off_m > 1e-6 || off_rad > 1e-6))
      aim = &scenario.target;
  }
  // Smoothed with the largest window that is clear, ending at `end` (null: the piece's own end);
  // `collided` (if given) is set where a window's curve collided.
  auto smooth_to = [&](const Piece& piece, const CollisionChecker& checker, const Pose* end,
                       bool* collided) {
    // Halving the window until one is clear: a smaller window hugs the planner's path closer.
    for (double w = config.window_m; w >= config.min_window_m * (1.0 - 1e-9); w *= 0.5) {
      SmoothedSegment smoothed = detail::smooth_segment(piece, w, config.step_m, vehicle, end);
      if (smoothed.points.empty()) continue;
      if (collides_with(checker, smoothed.points)) {
        if (collided) *collided = true;
        continue;
      }
      smoothed.outcome = w == config.window_m ? SegmentOutcome::Smoothed : SegmentOutcome::Repaired;
      push(std::move(smoothed));
      return true;
    }
    return false;
  };
  // One piece driven without stopping: smoothed with the largest window that is clear; if no
  // window gives a feasible curve (full-lock S-bends: no continuous curvature within the limit
  // stays close), cut at the largest curvature jump, where the car will stop and steer in place.
  // `last`: the path's last piece, which ends on the target where it can.
  std::function<void(const Piece&, int, bool)> smooth_piece = [&](const Piece& piece, int depth,
                                                                  bool last) {
    const SmoothedSegment kept = detail::keep_segment(piece, vehicle);
    if (kept.length_m() < config.min_segment_m) return keep(piece, SegmentOutcome::Short);
    const CollisionChecker& checker = kept_by(piece);
    // An aimed curve that collides is no reason to cut the piece: its own end is tried next.
    if (last && aim && smooth_to(piece, checker, aim, nullptr)) {
      out.on_target = true;
      return;
    }
    bool collided = false;
    if (smooth_to(piece, checker, nullptr, &collided)) return;
    if (!collided && depth < kMaxSplitDepth) {
      std::size_t cut = 0;
      double jump = 1e-9;
      for (std::size_t i = 1; i + 1 < kept.curvature.size(); ++i)
        if (std::abs(kept.curvature[i + 1] - kept.curvature[i]) > jump) {
          jump = std::abs(kept.curvature[i + 1] - kept.curvature[i]);
          cut = i;
        }
      if (cut > 0) {
        const auto at = piece.begin() + static_cast<std::ptrdiff_t>(cut);
        smooth_piece(Piece(piece.begin(), at + 1), depth + 1, false);
        smooth_piece(Piece(at, piece.end()), depth + 1, last);
        return;
      }
    }
    keep(piece, SegmentOutcome::Kept);
  };
  const std::vector<Piece> segments = split_gear_segments(path);
  for (std::size_t i = 0; i < segments.size(); ++i) {
    steer_stop = false;
    smooth_piece(segments[i], 0, i + 1 == segments.size());
  }
  return out;
}

}  // namespace parkbench::trajectory
