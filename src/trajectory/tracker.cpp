#include "parkbench/trajectory/tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "parkbench/core/detail/require.hpp"

namespace parkbench::trajectory {

const char* to_string(TrackerKind kind) { return config::name_of(kind, kTrackerKindNames); }

void TrackerConfig::validate() const {
  const char* owner = "TrackerConfig";
  parkbench::detail::require(std::isfinite(dt_s) && dt_s > 0.0 && dt_s <= 0.1, owner, "dt_s", dt_s,
                             "must be in (0, 0.1]");
  parkbench::detail::require_positive(owner, "lookahead_min_m", lookahead_min_m);
  const struct {
    const char* name;
    double value;
  } gains[] = {{"lookahead_gain_s", lookahead_gain_s},
               {"stanley_gain", stanley_gain},
               {"stanley_soft_mps", stanley_soft_mps},
               {"heading_gain", heading_gain},
               {"speed_gain", speed_gain},
               {"position_gain", position_gain},
               {"settle_s", settle_s}};
  for (const auto& g : gains)
    parkbench::detail::require(std::isfinite(g.value) && g.value >= 0.0, owner, g.name, g.value,
                               "must be finite and >= 0");
}

namespace {

//! The rear axle's projection onto a segment's path, searched near the last one (the path may
//! pass the same place twice, and the car moves little per step).
struct Projection {
  std::size_t index{0};     //!< the path piece [index, index + 1]
  double s_m{0.0};          //!< arc length of the projection
  double lateral_m{0.0};    //!< signed: + left of the direction of travel
  double heading_rad{0.0};  //!< the path's heading there
  double steer_rad{0.0};    //!< the path's steering there
};

Projection project(const SmoothedSegment& path, const Point2& p, std::size_t near) {
  const std::vector<PathPoint>& pts = path.points;
  Projection best;
  if (pts.size() < 2) {
    if (!pts.empty()) best.heading_rad = pts[0].pose.heading_rad;
    return best;
  }
  const std::size_t last = pts.size() - 2;
  // 20 pieces back and 40 ahead (1 m and 2 m at the smoother's 0.05 m): far more than a step
  // moves, and too little to jump to where the path passes again.
  const std::size_t from = near > 20 ? near - 20 : 0, to = std::min(last, near + 40);
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = from; i <= to; ++i) {
    const Pose& a = pts[i].pose;
    const Pose& b = pts[i + 1].pose;
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    if (!(len > 0.0)) continue;
    // The first and last pieces extend beyond the ends, so that the error stays lateral.
    double u = ((p.x - a.x) * dx + (p.y - a.y) * dy) / (len * len);
    u = std::min(u, i == last ? std::numeric_limits<double>::infinity() : 1.0);
    u = std::max(u, i == 0 ? -std::numeric_limits<double>::infinity() : 0.0);
    const double ex = p.x - a.x - u * dx, ey = p.y - a.y - u * dy;
    const double d = std::hypot(ex, ey);
    if (d >= best_d) continue;
    best_d = d;
    const double w = std::clamp(u, 0.0, 1.0);
    best.index = i;
    best.s_m = path.s_m[i] + u * (path.s_m[i + 1] - path.s_m[i]);
    // The pieces run in the direction of travel.
    best.lateral_m = (dx * ey - dy * ex) / len;
    best.heading_rad =
        normalize_angle(a.heading_rad + w * angle_diff(b.heading_rad, a.heading_rad));
    best.steer_rad = pts[i].steer_rad + w * (pts[i + 1].steer_rad - pts[i].steer_rad);
  }
  return best;
}

//! The path point `ahead` metres of arc beyond s; past the end, the path continued at its final
//! curvature (so that a circle stays a circle to its end).
Point2 point_ahead(const SmoothedSegment& path, double s, double ahead) {
  const double target = s + ahead;
  const std::vector<double>& arc = path.s_m;
  if (target >= arc.back()) {
    const Pose& end = path.points.back().pose;
    const double beyond = target - arc.back(), k = path.curvature.back();
    const double turn = path.direction * beyond * k;
    const double chord =
        std::abs(turn) > 1e-12 ? 2.0 * std::sin(0.5 * turn) / (path.direction * k) : beyond;
    const double heading = end.heading_rad + 0.5 * turn;
    return {end.x + path.direction * chord * std::cos(heading),
            end.y + path.direction * chord * std::sin(heading)};
  }
  const auto it = std::upper_bound(arc.begin(), arc.end(), std::max(0.0, target));
  const std::size_t i =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - arc.begin()), 1, arc.size() - 1);
  const double span = arc[i] - arc[i - 1];
  const double u = span > 0.0 ? (target - arc[i - 1]) / span : 0.0;
  const Pose& a = path.points[i - 1].pose;
  const Pose& b = path.points[i].pose;
  return {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)};
}

}  // namespace

TrackResult track(const Trajectory& trajectory, const VehicleParams& vehicle,
                  const MotionLimits& limits, const TrackerConfig& config) {
  vehicle.validate();
  limits.validate();
  config.validate();
  TrackResult out;
  if (trajectory.segments.empty()) return out;
  const std::vector<TrajectorySegment>& segments = trajectory.segments;
  const double dt = config.dt_s, wheelbase = vehicle.wheelbase;
  Pose pose = segments.front().path.points.front().pose;
  double steer = segments.front().path.points.front().steer_rad;
  double speed = 0.0;  // along the direction of travel, >= 0
  std::size_t k = 0, near = 0;
  double error_sum = 0.0;
  const double end_s = trajectory.duration_s();
  const auto steps = static_cast<long>(std::ceil((end_s + config.settle_s) / dt));
  out.driven.push_back({pose, steer, segments.front().path.direction});
  out.times_s.push_back(0.0);
  for (long step = 1; step <= steps; ++step) {
    const double t = step * dt;
    // The next segment starts once its time has come; the car has stopped for the gear change.
    if (k + 1 < segments.size() && t >= segments[k + 1].start_s) {
      ++k;
      near = 0;
      speed = 0.0;
    }
    const TrajectorySegment& seg = segments[k];
    const int gear = seg.path.direction;
    const TrajectoryPoint ref = seg.at(t);
    const Projection here = project(seg.path, {pose.x, pose.y}, near);
    near = here.index;

    // Standing at the end of a piece: brake to rest and turn the wheel to the next piece's start.
    const bool standing = t > seg.end_s();
    // Speed: the profile's acceleration plus feedback on the speed and the along-path position.
    double accel =
        std::clamp(gear * ref.a_mps2 + config.speed_gain * (gear * ref.v_mps - speed) +
                       config.position_gain * (seg.profile.at(t - seg.start_s).s_m - here.s_m),
                   -limits.max_accel_mps2, limits.max_accel_mps2);
    // Standing: close the along-path gap to the piece's end (the car never reverses inside a
    // piece), so that the next piece starts where it was planned to.
    if (standing)
      accel = std::clamp(
          config.position_gain * (seg.path.length_m() - here.s_m) - config.speed_gain * speed,
          -limits.max_accel_mps2, limits.max_accel_mps2);
    const double next_speed = std::clamp(speed + accel * dt, 0.0, limits.max_speed_mps);

    double command = ref.steer_rad;
    if (standing) {
      if (k + 1 < segments.size()) command = segments[k + 1].path.points.front().steer_rad;
    } else if (config.kind == TrackerKind::Stanley) {
      const double heading_error = angle_diff(here.heading_rad, pose.heading_rad);
      const double feedback =
          config.heading_gain * heading_error -
          std::atan(config.stanley_gain * here.lateral_m / (config.stanley_soft_mps + speed));
      command = here.steer_rad + gear * feedback;
    } else {
      const double lookahead = config.lookahead_min_m + config.lookahead_gain_s * speed;
      const Point2 target = to_local(pose, point_ahead(seg.path, here.s_m, lookahead));
      const double x = gear * target.x, y = gear * target.y;  // in the frame of travel
      const double distance = std::hypot(x, y);
      const double kappa_travel = distance > 1e-9 ? 2.0 * y / (distance * distance) : 0.0;
      command = std::atan(gear * wheelbase * kappa_travel);
    }
    const double max_turn = limits.max_steer_rate_radps * dt;
    steer = std::clamp(steer + std::clamp(command - steer, -max_turn, max_turn),
                       -vehicle.max_steer_rad, vehicle.max_steer_rad);

    // The bicycle model in continuous time, integrated over the step as an arc.
    const double ds = gear * 0.5 * (speed + next_speed) * dt;
    const double dtheta = ds * std::tan(steer) / wheelbase;
    pose.x += ds * std::cos(pose.heading_rad + 0.5 * dtheta);
    pose.y += ds * std::sin(pose.heading_rad + 0.5 * dtheta);
    pose.heading_rad = normalize_angle(pose.heading_rad + dtheta);
    speed = next_speed;

    const double error = std::abs(project(seg.path, {pose.x, pose.y}, near).lateral_m);
    out.max_lateral_error_m = std::max(out.max_lateral_error_m, error);
    error_sum += error;
    out.driven.push_back({pose, steer, gear});
    out.times_s.push_back(t);
    if (k + 1 == segments.size() && t >= end_s && speed < 1e-3) {
      out.settled = true;
      break;
    }
  }
  out.duration_s = out.times_s.back();
  if (out.driven.size() > 1)
    out.mean_lateral_error_m = error_sum / static_cast<double>(out.driven.size() - 1);
  return out;
}

}  // namespace parkbench::trajectory
