#include "parkbench/io/detail/polyline_ops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace parkbench::detail {

namespace {
// Even subdivision keeps every gap <= spacing and lands exactly on the next node.
double segment_steps(Point2 a, Point2 b, double spacing_m) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  return length <= 0.0 ? 0.0 : std::max(1.0, std::ceil(length / spacing_m - 1e-9));
}
}  // namespace

double interpolated_point_count(const Polyline& line, double spacing_m) {
  if (line.nodes.empty()) return 0.0;
  double count = 1.0;
  for (std::size_t i = 1; i < line.nodes.size(); ++i)
    count += segment_steps(line.nodes[i - 1], line.nodes[i], spacing_m);
  return count;
}

void interpolate_polyline(const Polyline& line, double spacing_m, std::vector<Point2>& out) {
  const auto& nodes = line.nodes;
  if (nodes.empty()) return;
  out.push_back(nodes.front());
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    const Point2 a = nodes[i - 1], b = nodes[i];
    const double exact_steps = segment_steps(a, b, spacing_m);
    if (exact_steps == 0.0) continue;
    const auto steps = static_cast<std::size_t>(exact_steps);
    for (std::size_t k = 1; k < steps; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(steps);
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
    out.push_back(b);
  }
}

ConvexRegion::ConvexRegion(const Footprint::Vertices& v, double margin_m) : margin_m_(margin_m) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2 a = v[i], b = v[(i + 1) % v.size()];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    a_[i] = a;
    n_[i] = {(b.y - a.y) / len, -(b.x - a.x) / len};  // right of a CCW edge = outward
  }
}

bool ConvexRegion::contains(const Point2& p) const {
  for (std::size_t i = 0; i < a_.size(); ++i)
    if (n_[i].x * (p.x - a_[i].x) + n_[i].y * (p.y - a_[i].y) > margin_m_) return false;
  return true;
}

bool ConvexRegion::clip(const Point2& a, const Point2& b, double& t_in, double& t_out) const {
  // Cyrus-Beck: intersect the half-planes n.(p - a_i) <= margin along p(t) = a + t (b - a).
  t_in = 0.0;
  t_out = 1.0;
  const Point2 d{b.x - a.x, b.y - a.y};
  for (std::size_t i = 0; i < a_.size(); ++i) {
    const double num = margin_m_ - (n_[i].x * (a.x - a_[i].x) + n_[i].y * (a.y - a_[i].y));
    const double den = n_[i].x * d.x + n_[i].y * d.y;
    if (den == 0.0) {
      if (num < 0.0) return false;  // parallel and outside this edge
      continue;
    }
    const double t = num / den;
    if (den > 0.0)
      t_out = std::min(t_out, t);  // leaving the half-plane
    else
      t_in = std::max(t_in, t);  // entering it
    if (t_in > t_out) return false;
  }
  return t_out - t_in > 1e-9;
}

std::size_t cut_polylines(std::vector<Polyline>& lines, const ConvexRegion& region) {
  std::vector<Polyline> result;
  result.reserve(lines.size());
  std::size_t cut = 0;
  for (const Polyline& line : lines) {
    if (line.nodes.size() < 2) {
      if (line.nodes.empty() || !region.contains(line.nodes.front()))
        result.push_back(line);
      else
        ++cut;
      continue;
    }
    bool was_cut = false;
    Polyline current;
    auto flush = [&] {
      if (current.nodes.size() >= 2) result.push_back(std::move(current));
      current = Polyline{};
    };
    for (std::size_t i = 1; i < line.nodes.size(); ++i) {
      const Point2 a = line.nodes[i - 1], b = line.nodes[i];
      double t_in = 0.0, t_out = 0.0;
      if (current.nodes.empty()) current.nodes.push_back(a);
      if (!region.clip(a, b, t_in, t_out)) {
        current.nodes.push_back(b);
        continue;
      }
      was_cut = true;
      const Point2 d{b.x - a.x, b.y - a.y};
      if (t_in > 1e-12) current.nodes.push_back({a.x + t_in * d.x, a.y + t_in * d.y});
      flush();
      if (t_out < 1.0 - 1e-12) {
        current.nodes.push_back({a.x + t_out * d.x, a.y + t_out * d.y});
        current.nodes.push_back(b);
      }
    }
    flush();
    if (was_cut) ++cut;
  }
  lines = std::move(result);
  return cut;
}

}  // namespace parkbench::detail
