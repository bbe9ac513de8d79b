#include "parkbench/trajectory/tracked_evaluation.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/eval/report.hpp"

namespace parkbench::trajectory {

void TrackingOptions::validate() const {
  smoother.validate();
  limits.validate();
  trajectory.validate();
  tracker.validate();
}

TrackedCase track_case(const Scenario& scenario, const PlanResult& plan,
                       const score::SuccessCriteria& criteria, const TrackingOptions& options) {
  criteria.validate();
  options.validate();
  TrackedCase out;
  out.scenario = scenario.name;
  const CollisionChecker all(scenario, criteria.vehicle, criteria.collision);
  out.planned = score::evaluate_case(scenario, plan, 0.0, all, criteria).success;
  if (!out.planned) return out;
  const SmoothedPath smoothed =
      smooth_path(plan.path, scenario, criteria.vehicle, options.smoother);
  const std::vector<PathPoint> smoothed_path = smoothed.path();
  out.smoothed_collides = score::first_collision(smoothed_path, all) != smoothed_path.size();
  out.segments = smoothed.segments.size();
  out.kept_segments = smoothed.kept();
  out.on_target = smoothed.on_target;
  const Trajectory trajectory =
      make_trajectory(smoothed, criteria.vehicle, options.limits, options.trajectory);
  out.within_limits = limit_usage(trajectory).within(options.limits, criteria.vehicle);
  out.trajectory_s = trajectory.duration_s();
  TrackResult drive = track(trajectory, criteria.vehicle, options.limits, options.tracker);
  if (drive.driven.empty()) {  // a plan that does not move: the car stays where it stands
    drive.driven = {plan.path.front()};
    drive.settled = true;
  }
  PlanResult driven;
  driven.status = PlanStatus::Success;
  driven.path = drive.driven;
  out.driven = score::evaluate_case(scenario, driven, plan.time_s, all, criteria);
  // A car still rolling when the time is up has not parked, wherever it is.
  out.settled = drive.settled;
  out.driven.success = out.driven.success && drive.settled;
  out.max_lateral_error_m = drive.max_lateral_error_m;
  out.mean_lateral_error_m = drive.mean_lateral_error_m;
  out.manoeuvre_s = drive.duration_s;
  out.trajectory = trajectory;
  return out;
}

double TrackSummary::tracked_rate() const {
  return planned > 0 ? static_cast<double>(tracked) / static_cast<double>(planned) : 0.0;
}

TrackSummary summarize_tracking(const std::vector<TrackedCase>& cases) {
  TrackSummary s;
  s.n = cases.size();
  double mean_sum = 0.0;
  for (const TrackedCase& c : cases) {
    if (!c.planned) continue;
    ++s.planned;
    s.smoothed_collisions += c.smoothed_collides ? 1 : 0;
    s.kept_segments += c.kept_segments;
    s.segments += c.segments;
    s.outside_limits += c.within_limits ? 0 : 1;
    s.max_lateral_error_m = std::max(s.max_lateral_error_m, c.max_lateral_error_m);
    mean_sum += c.mean_lateral_error_m;
    if (!c.success()) continue;
    ++s.tracked;
    s.mean_manoeuvre_s += c.manoeuvre_s;
  }
  if (s.planned > 0) s.mean_lateral_error_m = mean_sum / static_cast<double>(s.planned);
  if (s.tracked > 0) s.mean_manoeuvre_s /= static_cast<double>(s.tracked);
  return s;
}

std::vector<TrackedCase> track_report(const std::vector<Scenario>& scenarios,
                                      const eval::EvalReport& report,
                                      const score::SuccessCriteria& criteria,
                                      const TrackingOptions& options, int threads) {
  if (scenarios.size() != report.cases.size())
    throw Error("track_report: " + std::to_string(scenarios.size()) + " scenarios for " +
                std::to_string(report.cases.size()) + " cases");
  options.validate();
  criteria.validate();
  std::vector<TrackedCase> out(report.cases.size());
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto work = [&] {
    for (std::size_t i = next.fetch_add(1); i < out.size(); i = next.fetch_add(1)) {
      try {
        const eval::CaseResult& c = report.cases[i];
        if (c.metrics.success) {
          out[i] = track_case(scenarios[i], c.plan, criteria, options);
        } else {
          out[i].scenario = c.scenario;
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  const std::size_t workers = std::max<std::size_t>(
      1, std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), out.size()));
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

std::string track_column(const TrackSummary& s) {
  return eval::tracked_cell(s.tracked, s.planned, s.max_lateral_error_m);
}

std::string format_track_table(const std::vector<std::pair<std::string, TrackSummary>>& rows,
                               const std::string& first_column) {
  std::string out = "| " + first_column +
                    " | Planned | Tracked (%) | Max lat. (m) | Mean lat. (m) | Manoeuvre (s) | "
                    "Smoothed coll. | Kept seg. | Outside limits |\n"
                    "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char numbers[256];
  for (const auto& [label, s] : rows) {
    std::snprintf(
        numbers, sizeof numbers, " | %zu | %.1f | %.3f | %.3f | %.1f | %zu | %zu/%zu | %zu |\n",
        s.planned, 100.0 * s.tracked_rate(), s.max_lateral_error_m, s.mean_lateral_error_m,
        s.mean_manoeuvre_s, s.smoothed_collisions, s.kept_segments, s.segments, s.outside_limits);
    out += "| " + label + numbers;
  }
  return out;
}

std::string format_track_failures(const std::vector<TrackedCase>& cases) {
  std::string out;
  char line[256];
  for (const TrackedCase& c : cases) {
    if (!c.planned || c.success()) continue;
    std::string why;
    if (!c.driven.collision_free) why = "collides";
    if (!c.driven.reached) {
      std::snprintf(line, sizeof line, "misses the goal (%.3f m, %.2f deg)",
                    c.driven.final_position_error_m, rad_to_deg(c.driven.final_heading_error_rad));
      why += (why.empty() ? "" : ", ") + std::string(line);
    }
    if (!c.settled) why += (why.empty() ? "" : ", ") + std::string("still moving");
    std::snprintf(line, sizeof line, " (max lateral error %.3f m)", c.max_lateral_error_m);
    out += "  " + c.scenario + "  " + why + line + "\n";
  }
  return out;
}

std::string tracking_to_json(const TrackSummary& s, const std::vector<TrackedCase>& cases) {
  using nlohmann::json;
  json list = json::array();
  for (const TrackedCase& c : cases)
    list.push_back({{"scenario", c.scenario},
                    {"planned", c.planned},
                    {"success", c.success()},
                    {"reached", c.driven.reached},
                    {"collision_free", c.driven.collision_free},
                    {"max_lateral_error_m", c.max_lateral_error_m},
                    {"mean_lateral_error_m", c.mean_lateral_error_m},
                    {"manoeuvre_s", c.manoeuvre_s},
                    {"trajectory_s", c.trajectory_s},
                    {"kept_segments", c.kept_segments},
                    {"on_target", c.on_target},
                    {"within_limits", c.within_limits},
                    {"final_position_error_m", c.driven.final_position_error_m},
                    {"final_heading_error_deg", rad_to_deg(c.driven.final_heading_error_rad)}});
  const json j{{"n", s.n},
               {"planned", s.planned},
               {"tracked", s.tracked},
               {"tracked_rate", s.tracked_rate()},
               {"max_lateral_error_m", s.max_lateral_error_m},
               {"mean_lateral_error_m", s.mean_lateral_error_m},
               {"mean_manoeuvre_s", s.mean_manoeuvre_s},
               {"smoothed_collisions", s.smoothed_collisions},
               {"kept_segments", s.kept_segments},
               {"segments", s.segments},
               {"outside_limits", s.outside_limits},
               {"cases", std::move(list)}};
  return j.dump(2) + "\n";
}

}  // namespace parkbench::trajectory
