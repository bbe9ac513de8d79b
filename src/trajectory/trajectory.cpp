#include "parkbench/trajectory/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "parkbench/core/detail/require.hpp"

namespace parkbench::trajectory {

void TrajectoryConfig::validate() const {
  const char* owner = "TrajectoryConfig";
  parkbench::detail::require(std::isfinite(dt_s) && dt_s > 0.0 && dt_s <= 1.0, owner, "dt_s", dt_s,
                             "must be in (0, 1]");
  parkbench::detail::require(std::isfinite(min_stop_s) && min_stop_s >= 0.0 && min_stop_s <= 60.0,
                             owner, "min_stop_s", min_stop_s, "must be in [0, 60]");
}

TrajectoryPoint TrajectorySegment::at(double t_s) const {
  const ProfileSample p = profile.at(t_s - start_s);
  TrajectoryPoint out;
  out.t_s = t_s;
  out.gear = path.direction;
  out.v_mps = path.direction * p.v_mps;
  out.a_mps2 = path.direction * p.a_mps2;
  const std::vector<double>& s = path.s_m;
  if (s.empty()) return out;
  const auto it = std::upper_bound(s.begin(), s.end(), p.s_m);
  const std::size_t i =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - s.begin()), 1, s.size() - 1);
  const double span = s[i] - s[i - 1];
  const double u =
      s.size() < 2 ? 0.0 : std::clamp(span > 0.0 ? (p.s_m - s[i - 1]) / span : 0.0, 0.0, 1.0);
  const PathPoint& a = path.points[s.size() < 2 ? 0 : i - 1];
  const PathPoint& b = path.points[s.size() < 2 ? 0 : i];
  out.pose = {
      a.pose.x + u * (b.pose.x - a.pose.x), a.pose.y + u * (b.pose.y - a.pose.y),
      normalize_angle(a.pose.heading_rad + u * angle_diff(b.pose.heading_rad, a.pose.heading_rad))};
  out.steer_rad = a.steer_rad + u * (b.steer_rad - a.steer_rad);
  const std::size_t ka = s.size() < 2 ? 0 : i - 1, kb = s.size() < 2 ? 0 : i;
  out.curvature = path.curvature[ka] + u * (path.curvature[kb] - path.curvature[ka]);
  return out;
}

namespace {

//! The one speed that keeps every limit everywhere on the segment (see trajectory.hpp).
double cruise_speed(const SmoothedSegment& path, const MotionLimits& limits) {
  double v = limits.max_speed_mps;
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const double k = std::abs(path.curvature[i]);
    if (k > 0.0) v = std::min(v, std::sqrt(limits.max_lateral_accel_mps2 / k));
    if (i == 0) continue;
    const double ds = path.s_m[i] - path.s_m[i - 1];
    const double dsteer = std::abs(path.points[i].steer_rad - path.points[i - 1].steer_rad);
    if (dsteer > 0.0 && ds > 0.0) v = std::min(v, limits.max_steer_rate_radps * ds / dsteer);
  }
  return std::max(v, 1e-3);  // a steering jump at a kept segment: crawl, never stand still
}

}  // namespace

Trajectory make_trajectory(const SmoothedPath& path, const VehicleParams& vehicle,
                           const MotionLimits& limits, const TrajectoryConfig& config) {
  vehicle.validate();
  limits.validate();
  config.validate();
  Trajectory out;
  double t = 0.0;
  for (const SmoothedSegment& s : path.segments) {
    if (s.points.empty()) continue;
    TrajectorySegment segment;
    segment.path = s;
    segment.cruise_mps = cruise_speed(s, limits);
    segment.profile =
        SpeedProfile(s.length_m(), segment.cruise_mps, limits.max_accel_mps2, limits.max_jerk_mps3);
    segment.start_s = t;
    out.segments.push_back(std::move(segment));
    t += out.segments.back().profile.duration_s();
  }
  // Stand still at each gear change until the steering has turned to the next segment's.
  for (std::size_t k = 0; k + 1 < out.segments.size(); ++k) {
    TrajectorySegment& seg = out.segments[k];
    const double turn = std::abs(out.segments[k + 1].path.points.front().steer_rad -
                                 seg.path.points.back().steer_rad);
    seg.stop_s = std::max(config.min_stop_s, turn / limits.max_steer_rate_radps);
    for (std::size_t later = k + 1; later < out.segments.size(); ++later)
      out.segments[later].start_s += seg.stop_s;
  }
  for (std::size_t k = 0; k < out.segments.size(); ++k) {
    const TrajectorySegment& seg = out.segments[k];
    const double end = seg.end_s();
    for (double local = 0.0; seg.start_s + local < end - 1e-9; local += config.dt_s) {
      out.points.push_back(seg.at(seg.start_s + local));
      out.points.back().segment = k;
    }
    out.points.push_back(seg.at(end));
    out.points.back().segment = k;
    if (k + 1 == out.segments.size()) break;
    // The stand-still: the pose held, the steering turning at the rate limit.
    const double from = seg.path.points.back().steer_rad;
    const double to = out.segments[k + 1].path.points.front().steer_rad;
    for (double local = config.dt_s; local < seg.stop_s - 1e-9; local += config.dt_s) {
      TrajectoryPoint p = out.points.back();
      p.t_s = end + local;
      p.v_mps = p.a_mps2 = 0.0;
      const double turned = std::min(std::abs(to - from), limits.max_steer_rate_radps * local);
      p.steer_rad = from + std::copysign(turned, to - from);
      p.curvature = std::tan(p.steer_rad) / vehicle.wheelbase;
      out.points.push_back(p);
    }
  }
  return out;
}

bool LimitUsage::within(const MotionLimits& limits, const VehicleParams& vehicle,
                        double tolerance) const {
  auto ok = [&](double used, double limit) { return used <= limit * (1.0 + tolerance) + 1e-9; };
  return ok(max_speed_mps, limits.max_speed_mps) && ok(max_accel_mps2, limits.max_accel_mps2) &&
         ok(max_jerk_mps3, limits.max_jerk_mps3) && ok(max_steer_rad, vehicle.max_steer_rad) &&
         ok(max_steer_rate_radps, limits.max_steer_rate_radps) &&
         ok(max_lateral_accel_mps2, limits.max_lateral_accel_mps2);
}

LimitUsage limit_usage(const Trajectory& trajectory) {
  LimitUsage u;
  const std::vector<TrajectoryPoint>& p = trajectory.points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    u.max_speed_mps = std::max(u.max_speed_mps, std::abs(p[i].v_mps));
    u.max_accel_mps2 = std::max(u.max_accel_mps2, std::abs(p[i].a_mps2));
    u.max_steer_rad = std::max(u.max_steer_rad, std::abs(p[i].steer_rad));
    u.max_lateral_accel_mps2 =
        std::max(u.max_lateral_accel_mps2, p[i].v_mps * p[i].v_mps * std::abs(p[i].curvature));
    if (i == 0) continue;
    const double dt = p[i].t_s - p[i - 1].t_s;
    if (!(dt > 1e-9)) continue;
    u.max_jerk_mps3 = std::max(u.max_jerk_mps3, std::abs(p[i].a_mps2 - p[i - 1].a_mps2) / dt);
    u.max_steer_rate_radps =
        std::max(u.max_steer_rate_radps, std::abs(p[i].steer_rad - p[i - 1].steer_rad) / dt);
  }
  return u;
}

}  // namespace parkbench::trajectory
