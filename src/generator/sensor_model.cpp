// The sensor model of generated scenes: sensor points, noise, dropout and clutter.
#include "sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "parkbench/core/rng.hpp"
#include "scene_builder.hpp"

namespace parkbench::generator::detail {

namespace {

// Stream tags: one random stream per step, so that turning one step on leaves the others' draws.
constexpr std::uint64_t kNoiseStream = 0x6e6f697365ULL;      // "noise"
constexpr std::uint64_t kDropoutStream = 0x64726f70ULL;      // "drop"
constexpr std::uint64_t kClutterStream = 0x636c75747472ULL;  // "cluttr"

//! The polyline's nodes spaced `spacing` apart along it (its length split evenly), both ends kept.
Polyline resample(const Polyline& line, double spacing) {
  Polyline out;
  for (std::size_t i = 1; i < line.nodes.size(); ++i) {
    const Point2& a = line.nodes[i - 1];
    const Point2& b = line.nodes[i];
    const int pieces = std::max(1, static_cast<int>(std::round(distance(a, b) / spacing)));
    if (i == 1) out.nodes.push_back(a);
    for (int k = 1; k <= pieces; ++k) {
      const double t = static_cast<double>(k) / pieces;
      out.nodes.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  return out;
}

}  // namespace

bool sensor_active(const LevelConfig& l) {
  return l.sensor_spacing_m > 0.0 || l.clutter_points.max > 0.0;
}

void apply_sensor(std::vector<Polyline>& lines, const LevelConfig& l, std::uint64_t key,
                  const ::parkbench::detail::ConvexRegion& target_keep_out,
                  const ::parkbench::detail::ConvexRegion& start_keep_out,
                  double (*round)(double)) {
  if (l.sensor_spacing_m > 0.0) {
    for (Polyline& line : lines) line = resample(line, l.sensor_spacing_m);
    for (Polyline& line : lines)
      for (Point2& p : line.nodes) p = {round(p.x), round(p.y)};
  }
  if (l.point_noise_m > 0.0) {
    Rng rng(mix64(key ^ kNoiseStream));
    const double cap = 3.0 * l.point_noise_m;
    for (Polyline& line : lines)
      for (Point2& p : line.nodes) {
        // Both draws always, so that a point kept clean does not shift the stream.
        const double dx = std::clamp(l.point_noise_m * rng.normal(), -cap, cap);
        const double dy = std::clamp(l.point_noise_m * rng.normal(), -cap, cap);
        const Point2 moved{round(p.x + dx), round(p.y + dy)};
        if (!target_keep_out.contains(moved)) p = moved;
      }
  }
  if (l.point_dropout_prob > 0.0) {
    Rng rng(mix64(key ^ kDropoutStream));
    std::vector<Polyline> kept;
    kept.reserve(lines.size());
    for (const Polyline& line : lines) {
      Polyline piece;
      for (const Point2& p : line.nodes) {
        if (chance(rng, l.point_dropout_prob)) {
          if (piece.nodes.size() >= 2) kept.push_back(std::move(piece));
          piece = Polyline{};
          continue;
        }
        piece.nodes.push_back(p);
      }
      if (piece.nodes.size() >= 2) kept.push_back(std::move(piece));
    }
    lines = std::move(kept);
  }
  if (l.clutter_points.max > 0.0 && !lines.empty()) {
    Rng rng(mix64(key ^ kClutterStream));
    const int count = static_cast<int>(std::round(draw(rng, l.clutter_points)));
    const std::size_t original = lines.size();
    for (int k = 0; k < count; ++k) {
      // Up to 8 tries for a place clear of the target and the start; none found: no point.
      for (int attempt = 0; attempt < 8; ++attempt) {
        const Polyline& host = lines[rng.below(original)];
        const Point2& anchor = host.nodes[rng.below(host.nodes.size())];
        const double angle = rng.uniform(-kPi, kPi);
        const double r = l.clutter_radius_m * std::sqrt(rng.uniform());
        const Point2 p{round(anchor.x + r * std::cos(angle)),
                       round(anchor.y + r * std::sin(angle))};
        // A stray point as a 2 cm polyline: the ParkBench format has no lone points.
        const Point2 q{round(p.x + 0.02 * std::cos(angle)), round(p.y + 0.02 * std::sin(angle))};
        if (target_keep_out.contains(p) || target_keep_out.contains(q) ||
            start_keep_out.contains(p) || start_keep_out.contains(q))
          continue;
        lines.push_back(Polyline{{p, q}});
        break;
      }
    }
  }
}

}  // namespace parkbench::generator::detail
