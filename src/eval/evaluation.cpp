#include "parkbench/eval/evaluation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "parkbench/core/collision.hpp"
#include "parkbench/core/error.hpp"
#include "parkbench/core/hash.hpp"

namespace parkbench::eval {

void EvalOptions::validate() const {
  if (threads < 1 || threads > 256)
    throw Error(detail::field_message("EvalOptions", "threads", threads, "must be in [1, 256]"));
  if (!(std::isfinite(plan.time_budget_s) && plan.time_budget_s > 0.0))
    throw Error(detail::field_message("EvalOptions", "plan.time_budget_s", plan.time_budget_s,
                                      "must be finite and > 0"));
  criteria.validate();
  perturbation.validate();
}

std::uint64_t case_key(const std::string& scenario_name) { return fnv1a(scenario_name); }

EvalReport evaluate(const std::vector<Scenario>& scenarios, const PlannerFactory& factory,
                    const EvalOptions& options, const CaseCallback& on_case) {
  options.validate();
  if (!factory) throw Error("evaluate: no planner factory given");
  const std::size_t workers = std::max<std::size_t>(
      1, std::min<std::size_t>(static_cast<std::size_t>(options.threads), scenarios.size()));
  std::vector<std::unique_ptr<Planner>> planners;
  for (std::size_t w = 0; w < workers; ++w) {
    planners.push_back(factory());
    if (!planners.back()) throw Error("evaluate: the planner factory returned no planner");
  }

  EvalReport report;
  report.planner = planners.front()->name();
  report.cases.resize(scenarios.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr error;

  auto work = [&](Planner& planner) {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= scenarios.size()) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (error) return;
      }
      try {
        const Scenario& logged = scenarios[i];
        CaseResult& out = report.cases[i];
        out.scenario = logged.name;
        // Judged against every obstacle of the scenario, whatever subset the planner used; a
        // perturbation only moves the start, so the same checker serves it.
        const CollisionChecker all(logged, options.criteria.vehicle, options.criteria.collision);
        std::optional<score::PerturbedCase> perturbed;
        if (options.perturbation.active())
          perturbed = score::perturb(logged, options.perturbation, case_key(logged.name), all);
        const Scenario& s = perturbed ? perturbed->truth : logged;
        out.start = s.start;
        out.start_kept = perturbed && perturbed->start_kept;
        const auto t0 = std::chrono::steady_clock::now();
        out.plan = planner.plan(perturbed ? perturbed->perceived : s, options.plan);
        const double time_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        out.metrics = score::evaluate_case(s, out.plan, time_s, all, options.criteria);
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (on_case) on_case(done, scenarios.size(), out);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };

  if (workers == 1) {
    work(*planners.front());
  } else {
    std::vector<std::thread> threads;
    for (std::size_t w = 0; w < workers; ++w) threads.emplace_back(work, std::ref(*planners[w]));
    for (std::thread& t : threads) t.join();
  }
  if (error) std::rethrow_exception(error);

  std::vector<score::CaseMetrics> metrics;
  for (const CaseResult& c : report.cases) metrics.push_back(c.metrics);
  report.summary = score::summarize(metrics);
  return report;
}

}  // namespace parkbench::eval
