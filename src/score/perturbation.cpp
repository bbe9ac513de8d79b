#include "parkbench/score/perturbation.hpp"

#include <cmath>

#include "parkbench/core/error.hpp"
#include "parkbench/core/footprint.hpp"
#include "parkbench/core/rng.hpp"

namespace parkbench::score {
namespace {
constexpr int kMaxStartDraws = 100;

void require_range(const char* field, double value, double lo, double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi))
    throw Error(detail::field_message(
        "Perturbation", field, value,
        "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"));
}
}  // namespace

void Perturbation::validate() const {
  require_range("start_position_m", start_position_m, 0.0, 10.0);
  require_range("start_heading_deg", start_heading_deg, 0.0, 180.0);
  require_range("point_noise_sigma_m", point_noise_sigma_m, 0.0, 2.0);
  if (!(std::isfinite(keep_fraction) && keep_fraction > 0.0 && keep_fraction <= 1.0))
    throw Error(
        detail::field_message("Perturbation", "keep_fraction", keep_fraction, "must be in (0, 1]"));
}

PerturbedCase perturb(const Scenario& scenario, const Perturbation& p, std::uint64_t case_index,
                      const VehicleParams& vehicle, const CollisionConfig& collision) {
  return perturb(scenario, p, case_index, CollisionChecker(scenario, vehicle, collision));
}

PerturbedCase perturb(const Scenario& scenario, const Perturbation& p, std::uint64_t case_index,
                      const CollisionChecker& checker) {
  p.validate();
  // Separate streams for the start and the points, so adding noise leaves the starts unchanged.
  Rng start_rng(p.seed * 0x9E3779B97F4A7C15ULL + 2 * case_index + 1);
  Rng point_rng(p.seed * 0xD1B54A32D192ED03ULL + 2 * case_index + 2);
  PerturbedCase out;
  out.truth = scenario;
  if (p.shifts_start()) {
    const double dpsi = deg_to_rad(p.start_heading_deg);
    out.start_kept = true;
    while (out.start_draws < kMaxStartDraws) {
      ++out.start_draws;
      Pose s = scenario.start;
      s.x += start_rng.uniform(-p.start_position_m, p.start_position_m);
      s.y += start_rng.uniform(-p.start_position_m, p.start_position_m);
      s.heading_rad = normalize_angle(s.heading_rad + start_rng.uniform(-dpsi, dpsi));
      if (!checker.collides(s)) {
        out.truth.start = s;
        out.start_kept = false;
        break;
      }
    }
  }
  out.perceived = out.truth;
  if (p.changes_points()) {
    const Footprint& footprint = checker.footprint();
    out.perceived.obstacles.clear();
    std::vector<Point2>& points = out.perceived.obstacle_points;
    points.clear();
    for (const Point2& q : scenario.obstacle_points) {
      if (p.keep_fraction < 1.0 && point_rng.uniform() >= p.keep_fraction) continue;
      Point2 seen = q;
      if (p.point_noise_sigma_m > 0.0) {
        seen.x += p.point_noise_sigma_m * point_rng.normal();
        seen.y += p.point_noise_sigma_m * point_rng.normal();
      }
      if (!footprint.contains_local(to_local(scenario.target, seen))) points.push_back(seen);
    }
  }
  return out;
}

}  // namespace parkbench::score
